"""The largest rho_U certified under a fixed rate bound delta: the ``rate`` class of ``certify interval``.

For fixed rho_L and delta, a rate-bounded certificate of [rho_L, rho_U] restricts to every
[rho_L, rho_U'] with rho_U' < rho_U (:meth:`certify.engine.rate.parametrisation.Parametrisation.restricted`),
so the certified rho_U form an interval, found by bisection with a solve *and* an exact check at every
probe.  Nothing is certified at or past the frozen limit 1 + (1 - Tc k1)/(Tc k2): the constant
sequence rho_k = rho_U is admissible at every delta, and A_d(rho_U) is not Schur there (exact Jury
test), so the frozen limit is this class's refuted-from end.
"""

from __future__ import annotations

import time
from fractions import Fraction
from typing import Any

from certify.engine.bisection import bisect, bracket_outwards, round_digits
from certify.engine.budget import Budget
from certify.engine.family import frozen_upper_cap, is_family, rho_point
from certify.engine.frozen import frozen_schur_exact
from certify.engine.interval import IntervalSearch, _magnitude
from certify.engine.rate.certificate import RateCertificate
from certify.engine.rate.check import RateVerification
from certify.engine.rate.decide import attempt
from certify.engine.rate.search import frozen_limit
from certify.engine.rate.solve import DEFAULT_CELLS
from certify.numbers import PARAMETER_MAX, nonnegative
from certify.tolerances import RHO_DIGITS

#: relative width of the final rho_U bracket (each probe is a rate solve and an exact check)
RHO_REL_WIDTH = 1e-3
#: fractions of the way from rho_L to the frozen limit probed outwards, nearest first
START_FRACTIONS = (Fraction(1, 10**4), Fraction(1, 10**2), Fraction(1, 10), Fraction(1, 2), Fraction(9, 10))


def max_upper_rate(
    system: Any,
    rho_lo: Any,
    delta: Any,
    cells: int = DEFAULT_CELLS,
    rel_width: float = RHO_REL_WIDTH,
    budget: Budget | None = None,
) -> IntervalSearch:
    """The largest rho_U with an exactly verified rate-bounded certificate on [rho_lo, rho_U] at ``delta``."""
    start = time.perf_counter()
    lo, rate = rho_point(system, rho_lo, "rho_lo"), nonnegative(delta, "delta")
    limit = _family_limit(system, lo) if is_family(system) else frozen_limit(system)

    def result(
        good: Fraction | None,
        best: tuple[RateCertificate, RateVerification] | None,
        bracket: tuple[Fraction, Fraction] | None,
        probes: int,
    ) -> IntervalSearch:
        cert, check = best if best is not None else (None, None)
        stopped = budget.reason() if budget is not None and budget.spent_in else ""
        return IntervalSearch(
            "upper", lo, good, cert, check, bracket, probes, float(limit), time.perf_counter() - start, stopped
        )

    if limit <= lo or not frozen_schur_exact(system, lo):
        return result(None, None, None, 0)

    def probe(hi: Fraction) -> tuple[RateCertificate, RateVerification] | None:
        _, cert, check = attempt(system, (lo, hi), rate, cells)
        return (cert, check) if cert is not None and check is not None and check.valid else None

    cap = min(limit, PARAMETER_MAX)  # past the supported range of rho nothing is searched
    candidates = [round_digits(float(lo + f * (cap - lo)), RHO_DIGITS + 2) for f in START_FRACTIONS]
    good, best, bad, probes = bracket_outwards([c for c in candidates if lo < c < cap], probe, cap, budget)
    if good is None:
        return result(None, None, None, probes)
    good, bad, found, probes = bisect(
        good, bad, probe, rel_width=rel_width, digits=RHO_DIGITS, midpoint="arithmetic", steps=probes, budget=budget
    )
    return result(good, found if found is not None else best, (good, bad), probes)


def _family_limit(system: Any, lo: Fraction) -> Fraction:
    """A family's frozen cap above lo as a rational (a float estimate: the exact check decides every probe), or a
    wide finite range without one."""
    cap = frozen_upper_cap(system, lo)
    if cap == float("inf"):
        return lo + Fraction(10**6) * Fraction(_magnitude(lo))
    return Fraction(f"{cap:.12g}")


__all__ = ["RHO_REL_WIDTH", "max_upper_rate"]
