"""The rho rate bound per sample implied by an a-rate limit and an alphahat slew limit (rateslew).

With rho_k = a_k alphahat_k (wrho), a in [a_min, a_max] (a_min > 0) rate-limited,
|da/dt| <= a_rate [1/s], so |a_{k+1} - a_k| <= Tc a_rate over one sample (mean value theorem), and
alphahat in the clip [alpha_L, alpha_U] (alpha_L > 0) slew-limited, |alphahat_{k+1} - alphahat_k| <= s:

    rho_{k+1} - rho_k = (a_{k+1} - a_k) alphahat_{k+1} + a_k (alphahat_{k+1} - alphahat_k)     (exact)
    |rho_{k+1} - rho_k| <= Tc a_rate alpha_U + a_max s                                         (the simple bound)

and the exact supremum over the declared box is smaller: f = a' alpha' - a alpha is bilinear in
(a, a') and (alpha, alpha'), so its maximum over the product of the two polygons
{|a' - a| <= Tc a_rate} n box and {|alpha' - alpha| <= s} n box is attained at a pair of vertices
(:func:`exact_supremum` enumerates them in Fractions).  When both ranges are wide enough
(a_max - a_min >= Tc a_rate, alpha_U - alpha_L >= s) it equals
Tc a_rate alpha_U + a_max s - Tc a_rate s, attained at a = a_max - Tc a_rate, a' = a_max,
alpha = alpha_U - s, alpha' = alpha_U.

Caveat, stated and left alone: (augrec)/(Ad) are derived for constant a (w_k = a x_{2,k} + d); a
time-varying a adds terms to the recursion that this bound does not cover.
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction
from typing import Any

from certify.engine.region.domain import Domain, clip_range, gain_range
from certify.engine.system import SampledSystem
from certify.numbers import format_exact, nonnegative, positive

Pair = tuple[Fraction, Fraction]


def pair_vertices(box: Pair, step: Fraction) -> list[Pair]:
    """The vertices of {(x, x') in box^2 : |x' - x| <= step} (exact; duplicates removed)."""
    lo, hi = box
    candidates = [
        (lo, lo),
        (hi, hi),
        (lo, hi),
        (hi, lo),
        (lo, lo + step),
        (hi - step, hi),
        (lo + step, lo),
        (hi, hi - step),
    ]
    inside = [(x, y) for x, y in candidates if lo <= x <= hi and lo <= y <= hi and abs(y - x) <= step]
    return list(dict.fromkeys(inside))


def exact_supremum(a_range: Pair, a_step: Fraction, clip: Pair, slew: Fraction) -> Fraction:
    """max |a' alpha' - a alpha| over the two polygons (a bilinear function: a vertex pair attains it)."""
    return max(
        abs(a1 * b1 - a0 * b0) for a0, a1 in pair_vertices(a_range, a_step) for b0, b1 in pair_vertices(clip, slew)
    )


@dataclass(frozen=True)
class SlewBound:
    """delta = the exact supremum of |rho_{k+1} - rho_k| per sample; ``simple_bound`` = Tc a_rate alpha_U + a_max s."""

    delta: Fraction
    simple_bound: Fraction
    a_step: Fraction  # Tc a_rate: the largest |a_{k+1} - a_k|
    a_range: Pair
    clip: Pair
    slew: Fraction
    Tc: Fraction

    @property
    def rate_per_second(self) -> Fraction:
        return self.delta / self.Tc

    def to_json(self) -> dict[str, Any]:
        f = format_exact
        return {
            "delta": f(self.delta),
            "delta_float": float(self.delta),
            "simple_bound": f(self.simple_bound),
            "a_step": f(self.a_step),
            "a_range": [f(x) for x in self.a_range],
            "clip": [f(x) for x in self.clip],
            "slew": f(self.slew),
            "Tc": f(self.Tc),
        }


def rate_bound(Tc: Any, a_range: Any, a_rate: Any, clip: Any, slew: Any) -> SlewBound:
    """The rate bound delta per sample of rho = a alphahat from |da/dt| <= a_rate and |Delta alphahat| <= slew."""
    period = positive(Tc, "Tc")
    a_box, alpha_box = gain_range(a_range), clip_range(clip)
    a_step = period * nonnegative(a_rate, "a_rate")
    s = nonnegative(slew, "slew")
    simple = a_step * alpha_box[1] + a_box[1] * s
    return SlewBound(exact_supremum(a_box, a_step, alpha_box, s), simple, a_step, a_box, alpha_box, s, period)


def rate_bound_of_domain(system: SampledSystem, domain: Domain, a_rate: Any, slew: Any) -> SlewBound:
    """:func:`rate_bound` for a declared :class:`certify.engine.region.domain.Domain` (its a_range and clip)."""
    return rate_bound(system.Tc, domain.a_range, a_rate, domain.clip, slew)


__all__ = ["SlewBound", "exact_supremum", "pair_vertices", "rate_bound", "rate_bound_of_domain"]
