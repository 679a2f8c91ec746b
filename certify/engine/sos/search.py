"""Verdicts and interval searches with polynomial (SOS) Lyapunov certificates for the paper's system.

:func:`certify_switching_sos` decides one interval [rho_L, rho_U] for arbitrary
switching rho_k in it (Theorem 1's setting) with a degree-2d certificate:

* **refuted** -- an endpoint A_d(rho_i) of (Ad) is not Schur (exact Jury test), or
  :func:`certify.engine.witness.refutation.refute_structured` proves a switching witness (ball arithmetic);
* **certified** -- a certificate passes
  :func:`certify.engine.sos.check.check_polynomial_certificate` (the only way): first
  the rounded and projected SOS candidate, then, as a fallback, V = (x^T P x)^d
  lifted from an exactly verified (lmi) certificate (so nothing the quadratic
  engine certifies is lost);
* **inconclusive** -- anything else.

Coverage: the certificate proves JSR{A_d(rho_L), A_d(rho_U)} < 1; since A_d is
affine in rho (Ad), every A_d(rho), rho in the interval, is in the convex hull
of the two vertices, whose JSR is the same, so every rho sequence in the
interval is uniformly exponentially stable.  V is not convex: this vertex-JSR
argument, not convexity of V, covers the interior.

:func:`max_upper_sos` is the bisection of :func:`certify.engine.interval.max_upper`
for this class: start at the quadratic engine's exactly verified end (lifted),
steer by the solver margin, check exactly at the reached end, fall back to exact
checks at every probe if that end fails.
"""

from __future__ import annotations

import functools
import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any

from certify.engine import interval as quadratic_interval
from certify.engine import lmi
from certify.engine.bisection import bisect, bracket_outwards, round_digits
from certify.engine.budget import Budget, BudgetSpent
from certify.engine.decide import certify_interval
from certify.engine.frozen import frozen_interval, frozen_schur_exact
from certify.engine.interval import IntervalSearch
from certify.engine.sos.candidate import SosAttempt, lifted_certificate, paper_scaling, sos_attempt
from certify.engine.sos.certificate import PolynomialCertificate
from certify.engine.sos.check import PolynomialVerification, check_polynomial_certificate
from certify.engine.sos.coordinates import dyadic_balancing, identity, transform
from certify.engine.sos.solve import SosCandidate, solve_sos
from certify.engine.system import SampledSystem
from certify.engine.witness.refutation import refute_structured
from certify.errors import ParameterError
from certify.numbers import PARAMETER_MAX, format_exact, interval, positive
from certify.tolerances import BISECTION_REL_WIDTH, RHO_DIGITS
from certify.verdict import Verdict


@dataclass(frozen=True)
class SosResult:
    """Verdict on [rho_L, rho_U] at one degree: "certified" only with an exactly valid verification."""

    verdict: Verdict
    rho: tuple[Fraction, Fraction]
    degree: int
    certificate: PolynomialCertificate | None
    verification: PolynomialVerification | None
    candidate: SosCandidate | None
    reason: str = ""
    source: str = ""  # "sos" or "quadratic lift" for a certified result
    refutation: Any | None = field(default=None)

    def __post_init__(self) -> None:
        object.__setattr__(self, "verdict", Verdict(self.verdict))
        if self.verdict is Verdict.CERTIFIED and (self.verification is None or not self.verification.valid):
            raise ValueError("a 'certified' result needs an exactly valid verification")

    def to_json(self) -> dict:
        return {
            "verdict": str(self.verdict),
            "rho": [format_exact(r) for r in self.rho],
            "degree": self.degree,
            "source": self.source,
            "reason": self.reason,
            "solver_margin": None if self.candidate is None else self.candidate.margin,
            "verification": None if self.verification is None else self.verification.to_json(),
            "certificate_sha256": None if self.certificate is None else self.certificate.sha256(),
            "coverage": None if self.certificate is None else self.certificate.coverage,
            "refutation": self.refutation,
        }


#: the balancing's quadratic comes from [lo, lo + BALANCING_SHRINK^k (hi - lo)], the first k with a positive margin
BALANCING_SHRINK = Fraction(4, 5)
#: an (lmi) margin below -BALANCING_SCREEN (a thousand times the solver's tolerance LMI_SOLVER_EPS) shows that no
#: degree-2 candidate has a positive margin on that interval, so its SOS solve is skipped
BALANCING_SCREEN = 1e-6


def _balancing_ends(lo: Fraction, hi: Fraction, tries: int) -> list[Fraction]:
    """hi, then lo + 0.8 (h - lo) rounded, each while it stays above lo: the ends the balancing tries in turn."""
    ends, h = [hi], hi
    while len(ends) < tries:
        h = round_digits(float(lo + (h - lo) * BALANCING_SHRINK), RHO_DIGITS)
        if not h > lo:
            break
        ends.append(h)
    return ends


def _quadratic_hopeless(system: SampledSystem, lo: Fraction, h: Fraction) -> bool:
    """Has (lmi) on [lo, h] a margin clearly below 0 (one direct solve, ~1 ms)?

    The degree-2 SOS problem of :func:`interval_balancing` is (lmi) in the same coordinates with Q >= t I added:
    a positive SOS margin t makes Q > 0, so (Q, t) is feasible for (lmi) and its margin is >= t.  An (lmi)
    optimum below -BALANCING_SCREEN therefore leaves the SOS solve nothing positive to find.
    """
    try:
        solution = lmi.solve_endpoint_lmi(system, lo, h)
    except ParameterError:  # an interval (lmi) does not pose (e.g. empty): no screening, the SOS solve runs
        return False
    return solution.status == "optimal" and solution.margin < -BALANCING_SCREEN


@functools.lru_cache(
    maxsize=64
)  # deterministic (no warm start); sos4, sos6 and sos8 of one ladder balance the same box
def interval_balancing(system: SampledSystem, lo: Fraction, hi: Fraction, tries: int = 12):
    """Dyadic R from the max-margin quadratic (degree-2) candidate on the largest interval [lo, h], h = lo +
    0.8^k (hi - lo), where that candidate has a positive margin (else from the last candidate found).

    Past the quadratic class the max-margin quadratic of [lo, hi] itself is a poor balancing: with it the
    degree-6 margin on [0.1, 95] (Tc = 1e-4) was 1.5e-4 and Tc = 1e-6 stopped near rho_U = 7200 at degrees 6
    and 8; with the quadratic of a certifiable sub-interval the margin is 0.05 and Tc = 1e-6 reaches 8927
    (degree 6) and 9898 (degree 8) (measured).  An end whose (lmi) margin is clearly negative
    (:func:`_quadratic_hopeless`) gets no SOS solve (12 of them, 0.5 s, on the audit's clip box [0.05, 10.8]).
    """
    S = paper_scaling()
    solved: dict[Fraction, SosCandidate] = {}

    def solve(h: Fraction) -> SosCandidate:
        solved[h] = solve_sos([transform(S, S, system.A_exact(r)) for r in (lo, h)], 2, scale=system.Tc)
        return solved[h]

    ends = _balancing_ends(lo, hi, tries)
    for h in ends:
        if not _quadratic_hopeless(system, lo, h) and solve(h).ok:
            return dyadic_balancing(solved[h].Q)
    for h in reversed(ends):  # none has a positive margin: the last end with a candidate, as if each was solved
        candidate = solved[h] if h in solved else solve(h)
        if candidate.Q is not None:
            return dyadic_balancing(candidate.Q)
    return identity(3)


def system_attempt(system: SampledSystem, lo: Fraction, hi: Fraction, degree: int) -> SosAttempt:
    """One SOS attempt on the vertices A_d(lo), A_d(hi), Tc-scaled (scale = Tc), in y = R S xi."""
    rho = (lo, hi)
    return sos_attempt(
        [system.A_exact(r) for r in rho],
        degree,
        scaling=paper_scaling(),
        scale=system.Tc,
        system=system,
        rho=rho,
        balancing=interval_balancing(system, lo, hi),
    )


def exact_attempt(system: SampledSystem, lo: Fraction, hi: Fraction, degree: int):
    """(certificate, verification) if the SOS attempt on [lo, hi] passes the exact check, else None."""
    cert = system_attempt(system, lo, hi, degree).certificate
    if cert is None:
        return None
    check = check_polynomial_certificate(cert)
    return (cert, check) if check.valid else None


def lifted_attempt(system: SampledSystem, lo: Fraction, hi: Fraction, degree: int):
    """(certificate, verification) of V = (x^T P x)^d if (lmi) certifies [lo, hi] exactly, else None."""
    quadratic = certify_interval(system, lo, hi, refute=False)
    if quadratic.certificate is None:
        return None
    cert = lifted_certificate(quadratic.certificate, degree)
    check = check_polynomial_certificate(cert)
    return (cert, check) if check.valid else None


def _frozen_refutation(system: SampledSystem, lo: Fraction, hi: Fraction, degree: int) -> SosResult | None:
    for r in (lo, hi):
        if not frozen_schur_exact(system, r):
            return SosResult(
                Verdict.REFUTED,
                (lo, hi),
                degree,
                None,
                None,
                None,
                reason=f"A_d(rho) is not Schur stable at the endpoint rho = {format_exact(r)} (exact Jury test)",
                refutation={"kind": "frozen", "rho": format_exact(r)},
            )
    return None


def certify_switching_sos(
    system: SampledSystem, rho_lo: Any, rho_hi: Any, degree: int = 6, *, refute: bool = True, lift: bool = True
) -> SosResult:
    """Decide [rho_lo, rho_hi] for arbitrary switching with a degree-``degree`` polynomial certificate.

    ``refute``: test the endpoints (exact Jury) and search switching witnesses when nothing is certified;
    ``lift``: fall back to the exact lift of an (lmi) certificate.
    """
    lo, hi = interval(rho_lo, rho_hi, "rho")
    if refute and (frozen := _frozen_refutation(system, lo, hi, degree)) is not None:
        return frozen
    attempt = system_attempt(system, lo, hi, degree)
    reason = attempt.reason
    if attempt.certificate is not None:
        check = check_polynomial_certificate(attempt.certificate)
        if check.valid:
            return SosResult(
                Verdict.CERTIFIED, (lo, hi), degree, attempt.certificate, check, attempt.candidate, source="sos"
            )
        reason = "exact check failed: " + "; ".join(check.reasons)
    if lift and (lifted := lifted_attempt(system, lo, hi, degree)) is not None:
        return SosResult(
            Verdict.CERTIFIED, (lo, hi), degree, lifted[0], lifted[1], attempt.candidate, source="quadratic lift"
        )
    if refute and (witness := refute_structured(system, lo, hi)) is not None:
        return SosResult(
            Verdict.REFUTED,
            (lo, hi),
            degree,
            None,
            None,
            attempt.candidate,
            reason="a switching product has spectral radius > 1 (proved in ball arithmetic)",
            refutation={**witness.to_json(), "kind": "switching"},
        )
    return SosResult(Verdict.INCONCLUSIVE, (lo, hi), degree, None, None, attempt.candidate, reason=reason)


def _steer(system: SampledSystem, lo: Fraction, degree: int) -> Callable[[Fraction], Any]:
    """Bisection probe: the (unchecked) candidate certificate on [lo, hi] if the solver margin is positive."""
    return lambda hi: system_attempt(system, lo, hi, degree).certificate


def _start(system: SampledSystem, lo: Fraction, degree: int, cap: float, budget: Budget | None = None):
    """(good, best, bad, iterations): the quadratic engine's verified end lifted to degree 2d, else an outward
    bracket of exact SOS attempts from lo (the certifiable range may be very short)."""
    quadratic = quadratic_interval.max_upper(system, lo, rho_hi_max=cap, budget=budget)
    if quadratic.certified:
        cert = lifted_certificate(quadratic.certificate, degree)
        check = check_polynomial_certificate(cert)
        if check.valid:
            return quadratic.rho_hi, (cert, check), Fraction(cap), quadratic.iterations
    steps = sorted(
        [float(lo) * f for f in (1e-6, 1e-4, 1e-2, 0.3)] + [f * (cap - float(lo)) for f in (1e-3, 1e-2, 1e-1)]
    )
    candidates = [h for h in (round_digits(float(lo) + s, RHO_DIGITS + 4) for s in steps) if lo < h < cap]
    return bracket_outwards(candidates, lambda hi: exact_attempt(system, lo, hi, degree), Fraction(cap))


def max_upper_sos(
    system: SampledSystem,
    rho_lo: Any,
    degree: int = 6,
    rho_hi_max: Any | None = None,
    rel_width: float | None = None,
    budget: Budget | None = None,
) -> IntervalSearch:
    """The largest rho_U with an exactly verified degree-``degree`` certificate on [rho_lo, rho_U] (bisection).

    Capped by the frozen-rho Schur limit (past it A_d(rho_U) is unstable) or ``rho_hi_max``.  The result's
    certificate is exactly verified; ``bracket`` = (certified, failed) where the bisection stopped.
    """
    start = time.perf_counter()
    lo = positive(rho_lo, "rho_lo")
    width = BISECTION_REL_WIDTH if rel_width is None else rel_width
    upper = frozen_interval(system).upper_float
    limit = math.inf if upper is None else upper
    cap = limit if rho_hi_max is None else min(limit, float(positive(rho_hi_max, "rho_hi_max")))
    cap = cap if math.isfinite(cap) else 1e6 * float(lo)
    cap = min(cap, float(PARAMETER_MAX))  # past the supported range of rho nothing is searched
    if cap <= float(lo):
        return IntervalSearch("upper", lo, None, None, None, None, 0, limit, time.perf_counter() - start)
    try:
        good, best, bad, steps = _start(system, lo, degree, cap, budget)
    except BudgetSpent as spent:  # the lifted start's exact check did not finish: nothing verified yet
        return IntervalSearch("upper", lo, None, None, None, None, 0, limit, time.perf_counter() - start, str(spent))
    if good is None:
        return IntervalSearch(
            "upper", lo, None, None, None, None, steps, limit, time.perf_counter() - start, _stopped(budget)
        )
    try:
        return _bisect_sos(system, lo, degree, (good, best, bad, steps), width, limit, start, budget)
    except BudgetSpent as spent:  # a final exact check did not finish: the last verified end stands
        return IntervalSearch(
            "upper", lo, good, best[0], best[1], (good, bad), steps, limit, time.perf_counter() - start, str(spent)
        )


def _bisect_sos(system, lo, degree, state, width, limit, start, budget) -> IntervalSearch:
    """The steered bisection of :func:`max_upper_sos` from its verified start ``state`` = (good, best, bad, steps)."""
    good, best, bad, steps = state
    g, b, cert, steps = bisect(
        good,
        bad,
        _steer(system, lo, degree),
        rel_width=width,
        digits=RHO_DIGITS,
        midpoint="arithmetic",
        steps=steps,
        budget=budget,
    )
    if cert is not None:
        check = check_polynomial_certificate(cert)
        if check.valid:
            return IntervalSearch(
                "upper", lo, g, cert, check, (g, b), steps, limit, time.perf_counter() - start, _stopped(budget)
            )
        # the steered end failed the exact check: bisect again between the last verified end and it, exactly
        good2, b, found, steps = bisect(
            good,
            g,
            lambda hi: exact_attempt(system, lo, hi, degree),
            rel_width=width,
            digits=RHO_DIGITS,
            midpoint="arithmetic",
            steps=steps,
            budget=budget,
        )
        good, best = (good2, found) if found is not None else (good, best)
    return IntervalSearch(
        "upper", lo, good, best[0], best[1], (good, b), steps, limit, time.perf_counter() - start, _stopped(budget)
    )


def _stopped(budget: Budget | None) -> str:
    return budget.reason() if budget is not None and budget.spent_in else ""


__all__ = [
    "BALANCING_SHRINK",
    "SosResult",
    "certify_switching_sos",
    "max_upper_sos",
    "interval_balancing",
    "system_attempt",
    "exact_attempt",
    "lifted_attempt",
]
