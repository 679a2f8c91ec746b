"""The declared domain of the deployed loop, exact and validated: a-range, d-range, clip, u_max.

* a in [a_min, a_max] with a_min > 0 (the input gain of (plant)); a_min = a_max is a known gain;
* d in [d_min, d_max] (finite);
* the clip (alpha_L, alpha_U) of (alphaout), 0 < alpha_L < alpha_U, so every estimate
  alphahat = exp(clip(f(z), log alpha_L, log alpha_U)) lies in [alpha_L, alpha_U];
* u_max > 0, the actuator limit of (studentlaw).

From these, rho = a alphahat (wrho) lies in the box [a_min alpha_L, a_max alpha_U] for any
network and any input: coverage by construction.  Bad values raise
:class:`certify.errors.ParameterError` with one line naming the value.
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction
from typing import Any

from certify.display import Displayed
from certify.errors import ParameterError
from certify.numbers import PARAMETER_MAX, PARAMETER_MIN, format_exact, parse_exact, positive, short_text

Pair = tuple[Fraction, Fraction]


def _pair(value: Any, name: str) -> tuple[Any, Any]:
    if isinstance(value, (str, bytes)) or not hasattr(value, "__len__") or len(value) != 2:
        raise ParameterError(f"{name} must be a pair [low, high], got {value!r}")
    return value[0], value[1]


def gain_range(value: Any, name: str = "a_range") -> Pair:
    """[a_min, a_max] with 0 < a_min <= a_max."""
    lo_raw, hi_raw = _pair(value, name)
    lo, hi = parse_exact(lo_raw, f"{name} a_min"), parse_exact(hi_raw, f"{name} a_max")
    if lo <= 0:
        raise ParameterError(f"{name}: a_min must be > 0, got {format_exact(lo)}")
    if lo > hi:
        raise ParameterError(f"{name}: a_min must be <= a_max, got [{format_exact(lo)}, {format_exact(hi)}]")
    return lo, hi


def disturbance_range(value: Any, name: str = "d_range") -> Pair:
    """[d_min, d_max], finite, d_min <= d_max."""
    lo_raw, hi_raw = _pair(value, name)
    lo, hi = parse_exact(lo_raw, f"{name} d_min"), parse_exact(hi_raw, f"{name} d_max")
    if lo > hi:
        raise ParameterError(f"{name}: d_min must be <= d_max, got [{format_exact(lo)}, {format_exact(hi)}]")
    return lo, hi


def clip_range(value: Any, name: str = "clip") -> Pair:
    """(alpha_L, alpha_U) of (alphaout) with 0 < alpha_L < alpha_U."""
    lo_raw, hi_raw = _pair(value, name)
    lo, hi = parse_exact(lo_raw, f"{name} alpha_L"), parse_exact(hi_raw, f"{name} alpha_U")
    if lo <= 0:
        raise ParameterError(f"{name}: alpha_L must be > 0, got {format_exact(lo)}")
    if hi <= lo:
        raise ParameterError(f"{name}: alpha_L must be < alpha_U, got ({format_exact(lo)}, {format_exact(hi)})")
    return lo, hi


def actuator_limit(value: Any) -> Fraction:
    """u_max > 0."""
    return positive(value, "u_max")


def rho_box(a_range: Any, clip: Any) -> Pair:
    """[a_min alpha_L, a_max alpha_U]: every rho = a alphahat of the clipped loop lies in it (exact)."""
    (a_lo, a_hi), (al, au) = gain_range(a_range), clip_range(clip)
    return a_lo * al, a_hi * au


def check_rho_box(a_range: Pair, clip: Pair, name: str = "a_range x clip") -> Pair:
    """The rho box of an a range and a clip, which must lie in the supported range of rho (checked up front, so a
    domain no engine can search is refused before any work, not by the first solve past 1e9)."""
    lo, hi = a_range[0] * clip[0], a_range[1] * clip[1]
    if not (lo >= PARAMETER_MIN and hi <= PARAMETER_MAX):
        raise ParameterError(
            f"{name}: the rho box [a_min alpha_L, a_max alpha_U] = [{short_text(lo)}, {short_text(hi)}] is outside "
            "the supported range [1e-9, 1e9]"
        )
    return lo, hi


@dataclass(frozen=True, repr=False)
class Domain(Displayed):
    """The validated domain; construct with :meth:`of` from any exact-parsable values."""

    a_range: Pair
    d_range: Pair
    clip: Pair
    u_max: Fraction

    @classmethod
    def of(cls, a_range: Any, d_range: Any, clip: Any, u_max: Any) -> Domain:
        a, c = gain_range(a_range), clip_range(clip)
        check_rho_box(a, c)
        return cls(a, disturbance_range(d_range), c, actuator_limit(u_max))

    @property
    def rho_box(self) -> Pair:
        return self.a_range[0] * self.clip[0], self.a_range[1] * self.clip[1]

    @property
    def s_range(self) -> Pair:
        """[1/a_max, 1/a_min]: the range of s = 1/a of (cornerbound)."""
        return 1 / self.a_range[1], 1 / self.a_range[0]

    @property
    def d_abs_max(self) -> Fraction:
        return max(abs(self.d_range[0]), abs(self.d_range[1]))

    @property
    def x2_rest_max(self) -> Fraction:
        """max |x2| over the rest states x2 = -d/a of the domain (reststep): max|d| / a_min."""
        return self.d_abs_max / self.a_range[0]

    def with_clip(self, clip: Any) -> Domain:
        return Domain(self.a_range, self.d_range, clip_range(clip), self.u_max)

    def as_dict(self) -> dict[str, Any]:
        f = format_exact
        return {
            "a_range": [f(x) for x in self.a_range],
            "d_range": [f(x) for x in self.d_range],
            "clip": [f(x) for x in self.clip],
            "u_max": f(self.u_max),
            "rho_box": [f(x) for x in self.rho_box],
        }


__all__ = [
    "Domain",
    "Pair",
    "gain_range",
    "disturbance_range",
    "clip_range",
    "actuator_limit",
    "rho_box",
    "check_rho_box",
]
