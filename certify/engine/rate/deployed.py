"""The rate bound of the deployed loop and what it certifies: the audit's ``rate`` item.

The declared domain (a in [a_min, a_max] with |da/dt| <= a_rate, the output clip, an optional slew
limit s on alphahat per sample) bounds |rho_{k+1} - rho_k| by delta (:func:`certify.engine.rate.slew.rate_bound`,
derivation ``rateslew``).  Without a slew limit alphahat may jump anywhere in the clip, so s is the
clip's width.  The rho box a_range x clip is then decided by the rate class at that delta.

The recursion (augrec)/(Ad) is derived for a constant a: a rate-bounded P(rho) proves xi_{k+1} =
A_d(rho_k) xi_k for every rho sequence of that rate, which is the deployed loop while a is held and
alphahat moves.  A changing a adds the jump v_k = Delta w h + Tc Delta a u e_2 of (jumpdir), which the
rate class does not cover (the dwell theorem budgets it), although the a-rate is part of delta.  So the
result speaks of rho sequences, not of a varying plant, and :data:`CONSTANT_GAIN_CAVEAT` says so wherever
the figure is shown.
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction
from typing import Any

from certify.engine.rate.decide import RateResult, certify_rate
from certify.engine.rate.slew import SlewBound, rate_bound
from certify.engine.system import SampledSystem

Pair = tuple[Fraction, Fraction]

#: the caveat of every rate figure of the deployed loop (audit item, report, CLI): what (Ad) assumes
CONSTANT_GAIN_CAVEAT = (
    "for xi_(k+1) = A_d(rho_k) xi_k of (Ad), which holds while a is constant (rho moving through alphahat); "
    "a changing a adds the (jumpdir) term Delta w h + Tc Delta a u e_2, not covered by this class, "
    "although the a-rate is part of delta"
)


@dataclass(frozen=True)
class DomainRate:
    """delta implied by the domain (``bound``), whether a slew limit was declared, and the rate verdict on the box."""

    bound: SlewBound
    slew_declared: bool
    box: Pair
    result: RateResult

    def to_json(self) -> dict[str, Any]:
        return {
            "bound": self.bound.to_json(),
            "slew_declared": self.slew_declared,
            "rho_box": [str(x) for x in self.box],
            "verdict": self.result.verdict.value,
            "reason": self.result.reason or None,
            "certificate_sha256": None if self.result.certificate is None else self.result.certificate.sha256(),
            "covers": CONSTANT_GAIN_CAVEAT,
        }


def domain_rate(
    system: SampledSystem, a_range: Pair, a_rate: Fraction, clip: Pair, slew: Fraction | None
) -> DomainRate:
    """The domain's delta and the rate class's verdict on the rho box [a_min alpha_L, a_max alpha_U] at that delta."""
    step = clip[1] - clip[0] if slew is None else slew
    bound = rate_bound(system.Tc, a_range, a_rate, clip, step)
    box = (a_range[0] * clip[0], a_range[1] * clip[1])
    return DomainRate(bound, slew is not None, box, certify_rate(system, box[0], box[1], bound.delta))


__all__ = ["CONSTANT_GAIN_CAVEAT", "DomainRate", "domain_rate"]
