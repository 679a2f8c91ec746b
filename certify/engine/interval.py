"""Maximal certifiable intervals for the endpoint certificate class of Theorem 1 (eq. lmi).

For fixed rho_L the set of rho_U for which (lmi) has a solution is an interval
(a certificate of [rho_L, rho_U] certifies every sub-interval, by the Lemma),
so the largest rho_U is found by bisection on the sign of the maximised
normalised margin of :func:`certify.engine.lmi.solve_endpoint_lmi`.  A bisection point
counts as certified only when its rounded P passes :func:`certify.engine.exact.verify`;
the reported end carries that exactly verified certificate and the bracket
(certified, failed) where the bisection stopped.  The frozen-rho Schur limit
(:func:`certify.engine.frozen.frozen_upper_float`, a float estimate) caps the search: past it no
certificate can exist.  Symmetrically for the smallest rho_L given rho_U
(bisection in log rho, since rho = 0 is always on the stability boundary), and
the frontier rho_U*(rho_L) is max_interval over a list of rho_L.

Bisection points are rounded to RHO_DIGITS significant digits so certificates
carry short exact decimals.

The same searches run for any affine family A(rho) = A0 + rho A1 (:class:`certify.engine.affine.AffineSystem`):
its rho may be any real (bisection arithmetic where the bracket reaches 0), and its frozen caps are the stable
range of A(rho) around the fixed end (:func:`certify.engine.family.frozen_upper_cap`,
:func:`certify.engine.family.frozen_lower_cap`; floats that only cap, every end reported is verified exactly).
The paper's loop keeps its closed-form cap.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

from certify.display import Displayed
from certify.engine import exact, lmi
from certify.engine.bisection import bisect, bracket_outwards, round_digits
from certify.engine.budget import Budget
from certify.engine.certificate import Certificate
from certify.engine.exact import ExactVerification
from certify.engine.family import System, frozen_lower_cap, frozen_upper_cap, is_family, rho_point
from certify.engine.frozen import frozen_schur_exact, frozen_upper_float
from certify.numbers import PARAMETER_MAX, PARAMETER_MIN, format_optional, format_value, positive
from certify.tolerances import BISECTION_REL_WIDTH, RHO_DIGITS


@dataclass(frozen=True, repr=False)
class IntervalSearch(Displayed):
    """The result of one bisection.  ``rho_lo``/``rho_hi`` is the reported certified interval.

    ``bracket = (certified, failed)``: the moving end was exactly certified at the
    first value and not at the second (None if nothing was certified).
    ``limit`` is the frozen-rho Schur limit in the searched direction (float).
    """

    direction: str  # "upper" (rho_L fixed) or "lower" (rho_U fixed)
    rho_lo: Fraction | None
    rho_hi: Fraction | None
    certificate: Any | None
    verification: Any | None
    bracket: tuple[Fraction, Fraction] | None
    iterations: int
    limit: float | None
    seconds: float
    stopped: str = ""  # why the search stopped early (a spent budget), else ""

    @property
    def certified(self) -> bool:
        return self.certificate is not None and self.verification is not None and self.verification.valid

    @property
    def certified_interval(self) -> tuple[Fraction, Fraction] | None:
        """(rho_lo, rho_hi) when :attr:`certified`, else None."""
        if not self.certified or self.rho_lo is None or self.rho_hi is None:
            return None
        return self.rho_lo, self.rho_hi

    def to_json(self) -> dict[str, Any]:
        f = format_optional
        return {
            "direction": self.direction,
            "rho_L": f(self.rho_lo),
            "rho_U": f(self.rho_hi),
            "rho_L_float": None if self.rho_lo is None else float(self.rho_lo),
            "rho_U_float": None if self.rho_hi is None else float(self.rho_hi),
            "bracket": None if self.bracket is None else [f(self.bracket[0]), f(self.bracket[1])],
            "iterations": self.iterations,
            "limit": self.limit if self.limit is not None and math.isfinite(self.limit) else None,  # JSON has no inf
            "seconds": self.seconds,
            "certificate_sha256": None if self.certificate is None else self.certificate.sha256(),
            "stopped": self.stopped or None,
        }

    def _summary(self) -> str:
        lo = "?" if self.rho_lo is None else format_value(self.rho_lo, 8)
        hi = "?" if self.rho_hi is None else format_value(self.rho_hi, 8)
        state = "exactly verified" if self.certified else "nothing certified"
        bracket = (
            f", bracket ({format_value(self.bracket[0], 8)}, {format_value(self.bracket[1], 8)})"
            if self.bracket
            else ""
        )
        return f"{self.direction}: [{lo}, {hi}] {state}{bracket}, {self.iterations} probes, {self.seconds:.2f} s"


Best = tuple[Certificate, ExactVerification | None]  # a search's end: its certificate, verified in full or not yet
IntervalOf = Callable[[Fraction], tuple[Fraction, Fraction]]


def _exactly_valid(cert: Certificate) -> bool:
    """The decision of :func:`certify.engine.exact.verify` without its bounds (lambda_min, gamma).

    The search's probes need only the decision; the one end it reports is verified in full
    (:func:`_verified`), so every number a search returns still comes from ``exact.verify``.
    """
    return exact.decide(cert.system, cert.rho, cert.P).valid


def _verified(best: Best) -> tuple[Certificate, ExactVerification]:
    """(certificate, full exact verification) of a search's end."""
    return best[0], exact.verify(best[0])


def _attempt(system: System, lo: Fraction, hi: Fraction) -> Best | None:
    """(certificate, None) if [lo, hi] is exactly certified by a maximised-margin P, else None.

    Near the edge the solver's margin is of its own accuracy and may come out negative for an interval
    whose rounded P still passes: any finite candidate is checked, whatever its status and the sign of its
    margin, and the retries of :func:`certify.engine.lmi.solve_until` run when the direct one fails without a
    clean convergence (``retry_converged=False``: a search's probes past the edge fail by design).
    """

    def check(solution: lmi.LmiSolution) -> tuple[bool, Certificate]:
        return _exact_candidate(system, solution)

    tried = lmi.solve_until(system, lo, hi, check, retry_converged=False)
    return (tried.outcome, None) if tried.accepted else None


def _exact_candidate(system: System, solution: lmi.LmiSolution) -> tuple[bool, Certificate]:
    """(exactly valid, certificate) of a solver's candidate (the decision only, see :func:`_exactly_valid`)."""
    cert = lmi.candidate_certificate(system, solution)
    return _exactly_valid(cert), cert


def _candidate(system: System, lo: Fraction, hi: Fraction) -> lmi.LmiSolution | None:
    """The maximised-margin solution for [lo, hi] if the solver reports a positive margin (a hint only).

    The first finite candidate of :func:`certify.engine.lmi.solve_until` is taken, whatever its status (the
    retries run only when the direct solve returns nothing finite); the exact check comes later, on the one end
    a bisection reaches, so only that end is rounded into a certificate (:func:`_rounded`).
    """
    tried = lmi.solve_until(system, lo, hi, lambda solution: (True, None))
    if not tried.accepted or not tried.solution.margin > 0:
        return None
    return tried.solution


def _rounded(system: System, solution: lmi.LmiSolution | None) -> Certificate | None:
    """The rationalised certificate of a steered search's last success (None: there was none)."""
    return None if solution is None else lmi.candidate_certificate(system, solution)


def _bracket(
    system: System,
    candidates: Sequence[Fraction],
    interval_of: IntervalOf,
    missing: Fraction,
    budget: Budget | None,
) -> tuple[Fraction | None, Best | None, Fraction, int]:
    """``bracket_outwards`` steered by the solver's margin, with the exact check on the last success only.

    Returns (exactly verified end or None, (certificate, verification), first failure, probes).  If that end's
    rounded P fails the exact check, the bracket is redone with an exact check at every probe, so the end
    returned is always exactly verified (the hint only saves the checks of the ends passed on the way).
    """
    good, solution, bad, steps = bracket_outwards(
        candidates, lambda x: _candidate(system, *interval_of(x)), missing, budget
    )
    cert = _rounded(system, solution)
    if cert is not None and _exactly_valid(cert):
        return good, (cert, None), bad, steps
    good, best, bad, more = bracket_outwards(candidates, lambda x: _attempt(system, *interval_of(x)), missing, budget)
    return good, best, bad, steps + more


def _search(
    system: System,
    interval_of: IntervalOf,
    good: Fraction,
    best: Best,
    bad: Fraction,
    *,
    width: float,
    digits: int,
    midpoint: str,
    steps: int,
    budget: Budget | None = None,
) -> tuple[Fraction, Fraction, Best, int]:
    """Bisect between ``good`` (exactly verified, ``best`` = (certificate, verification)) and ``bad``.

    The bisection is steered by the solver's margin; the exact check runs once, on the end it reaches.
    Successful probes move monotonically towards ``bad``, so if that end fails the exact check (the
    rounded P can lose a margin of solver size near the edge), the search resumes with an exact check
    at every probe from the last exactly verified end.  Then :func:`_push_exactly` looks past the
    solver's edge.  The result is always exactly verified.
    """
    g, b, solution, steps = bisect(
        good,
        bad,
        lambda x: _candidate(system, *interval_of(x)),
        rel_width=width,
        digits=digits,
        midpoint=midpoint,
        steps=steps,
        budget=budget,
    )
    cert = _rounded(system, solution)
    if cert is None:
        return g, b, best, steps
    if _exactly_valid(cert):
        best = (cert, None)
    else:
        # the hinted end is not exactly certified: it bounds the search from the bad side
        g, b, found, steps = bisect(
            good,
            g,
            lambda x: _attempt(system, *interval_of(x)),
            rel_width=width,
            digits=digits,
            midpoint=midpoint,
            steps=steps,
            budget=budget,
        )
        best = found if found is not None else best
    return _push_exactly(
        system, interval_of, g, best, b, width=width, digits=digits, midpoint=midpoint, steps=steps, budget=budget
    )


def _push_exactly(
    system: System,
    interval_of: IntervalOf,
    good: Fraction,
    best: Best,
    bad: Fraction,
    *,
    width: float,
    digits: int,
    midpoint: str,
    steps: int,
    budget: Budget | None,
    doublings: int = 6,
) -> tuple[Fraction, Fraction, Best, int]:
    """Past the solver's edge: exact probes at the failed end and beyond (doubling the step), then an exact bisection.

    The solver's margin stops the steered bisection where it becomes of solver accuracy, which can be short of
    where the exact check stops (Tc = 1e-6: the maximised-margin P of [0.1, 6659.06] fails after rounding while
    the one of [0.1, 6660] passes).  A certificate of a wider interval certifies every narrower one (the Lemma),
    so every probe is tried, the widest exactly certified one is kept, and the bisection resumes above it.
    Every end reported is exactly verified.
    """
    geometric = midpoint == "geometric"
    origin, up = good, bad > good
    failed: list[Fraction] = []
    for k in range(doublings):
        if budget is not None and budget.expired("the exact continuation"):
            break
        # origin + 2^k (bad - origin), arithmetically, or origin (bad/origin)^(2^k) in log rho
        x = origin * (bad / origin) ** (2**k) if geometric and k < 4 else origin + (bad - origin) * 2**k
        x = round_digits(float(x), digits)
        if (not x > 0 and not is_family(system)) or not _before_limit(system, interval_of, x):
            break
        steps += 1
        result = _attempt(system, *interval_of(x))
        if result is None:
            failed.append(x)
        elif _farther(x, good, up):
            good, best = x, result
    beyond = [x for x in failed if _farther(x, good, up)]
    if not beyond:
        return good, bad, best, steps
    nearest = min(beyond, key=lambda x: abs(x - good))
    g, b, found, steps = bisect(
        good,
        nearest,
        lambda x: _attempt(system, *interval_of(x)),
        rel_width=width,
        digits=digits,
        midpoint=midpoint,
        steps=steps,
        budget=budget,
    )
    return g, b, (found if found is not None else best), steps


def _farther(x: Fraction, good: Fraction, up: bool) -> bool:
    """Is x beyond ``good`` in the search direction (``up``: towards larger rho)?"""
    return x > good if up else x < good


def _before_limit(system: Any, interval_of: IntervalOf, x: Fraction) -> bool:
    """Is [lo, hi] of this probe inside the frozen-stable range (past it no certificate exists)?"""
    lo, hi = interval_of(x)
    if is_family(system):
        return lo < hi and frozen_lower_cap(system, hi) < float(lo) and float(hi) < frozen_upper_cap(system, lo)
    return lo < hi and float(hi) < _frozen_upper(system) and lo >= PARAMETER_MIN


def _frozen_upper(system: System) -> float:
    """The frozen cap of a SampledSystem as a float, inf when there is none (frozen_upper_float remembers it)."""
    upper = frozen_upper_float(system)  # a cap only: the exact check decides every certified end
    return math.inf if upper is None else upper


def _magnitude(x: Fraction) -> float:
    """The size the searches' first steps are relative to: |x|, or 1 at x = 0 (a family's rho may be 0)."""
    return abs(float(x)) or 1.0


def max_interval(
    system: System,
    rho_lo: Any,
    rho_hi_max: Any | None = None,
    rel_width: float | None = None,
    budget: Budget | None = None,
) -> IntervalSearch:
    """The largest rho_U with an exactly verified certificate on [rho_lo, rho_U] (bisection; ``budget`` bounds it)."""
    start = time.perf_counter()
    lo = rho_point(system, rho_lo, "rho_lo")
    width = BISECTION_REL_WIDTH if rel_width is None else rel_width
    limit = frozen_upper_cap(system, lo) if is_family(system) else _frozen_upper(system)
    cap = limit if rho_hi_max is None else min(limit, float(rho_point(system, rho_hi_max, "rho_hi_max")))
    if not math.isfinite(cap):
        cap = float(lo) + 1e6 * _magnitude(lo)  # no frozen limit: search a wide but finite range
    cap = min(cap, float(PARAMETER_MAX))  # beyond the supported domain nothing is searched
    if cap <= float(lo):
        return IntervalSearch("upper", lo, None, None, None, None, 0, limit, time.perf_counter() - start)
    # bracket from the fixed end outwards: the certifiable range may be very short (small rho_lo)
    m = _magnitude(lo)
    steps = [m * 1e-6, m * 1e-4, m * 1e-2, m * 0.3]
    steps += [f * (cap - float(lo)) for f in (1e-3, 1e-2, 1e-1)]
    candidates = [h for h in (round_digits(float(lo) + step, RHO_DIGITS + 4) for step in sorted(steps)) if lo < h < cap]
    good, best, bad, iterations = _bracket(system, candidates, lambda hi: (lo, hi), Fraction(cap), budget)
    if good is None or best is None:  # best comes with good
        return IntervalSearch(
            "upper", lo, None, None, None, None, iterations, limit, time.perf_counter() - start, _stopped(budget)
        )
    # geometric midpoints while the bracket spans more than a factor 2, then arithmetic
    good, bad, best, iterations = _search(
        system,
        lambda mid: (lo, mid),
        good,
        best,
        bad,
        width=width,
        digits=RHO_DIGITS,
        midpoint="mixed",
        steps=iterations,
        budget=budget,
    )
    best = _verified(best)
    return IntervalSearch(
        "upper",
        lo,
        good,
        best[0],
        best[1],
        (good, bad),
        iterations,
        limit,
        time.perf_counter() - start,
        _stopped(budget),
    )


def _stopped(budget: Budget | None) -> str:
    return budget.reason() if budget is not None and budget.spent_in else ""


def min_lower(
    system: System,
    rho_hi: Any,
    floor: Any = None,
    rel_width: float | None = None,
    budget: Budget | None = None,
) -> IntervalSearch:
    """The smallest rho_L with an exactly verified certificate on [rho_L, rho_hi] (bisection in log rho).

    ``floor`` bounds the search from below (default 1e-8 for the paper's loop; for a family the lower end of its
    frozen-stable range); if it is certified the result says so (bracket (floor, 0)).
    """
    start = time.perf_counter()
    hi = rho_point(system, rho_hi, "rho_hi")
    width = BISECTION_REL_WIDTH if rel_width is None else rel_width
    if is_family(system):  # the stable range's lower end (a float cap), else a wide finite range below hi
        limit = frozen_lower_cap(system, hi)
        fl = _family_floor(system, hi, limit, floor)
    else:
        fl = positive("1e-8" if floor is None else floor, "floor")
        limit = 0.0  # rho = 0 is always on the frozen boundary (p(1) = Tc^2 k1 k2 rho)
    if not frozen_schur_exact(system, hi) or fl >= hi:
        return IntervalSearch("lower", None, hi, None, None, None, 0, limit, time.perf_counter() - start)
    # bracket from the fixed end outwards (nearest first), stop at the first failure
    fractions = (
        Fraction(1) - Fraction(1, 10**6),
        Fraction(1) - Fraction(1, 10**4),
        Fraction(99, 100),
        Fraction(9, 10),
        Fraction(1, 2),
    )
    if is_family(system):  # the same fractions of the span (hi - floor) above the floor
        candidates = [round_digits(float(fl + (hi - fl) * frac), RHO_DIGITS + 4) for frac in fractions]
        candidates = [c for c in candidates if fl < c < hi]
    else:
        candidates = [c for c in (round_digits(float(hi * frac), RHO_DIGITS + 4) for frac in fractions) if c < hi]
    good, best, bad, iterations = _bracket(system, candidates, lambda lo: (lo, hi), fl, budget)
    if good is None or best is None:  # best comes with good
        return IntervalSearch(
            "lower", None, hi, None, None, None, iterations, limit, time.perf_counter() - start, _stopped(budget)
        )
    if bad == fl:  # every bracketing point was certified: try the floor itself
        iterations += 1
        if (found := _attempt(system, fl, hi)) is not None:
            result = _verified(found)
            return IntervalSearch(
                "lower", fl, hi, result[0], result[1], (fl, Fraction(0)), iterations, limit, time.perf_counter() - start
            )
    good, bad, best, iterations = _search(
        system,
        lambda mid: (mid, hi),
        good,
        best,
        bad,
        width=width,
        digits=RHO_DIGITS,
        midpoint="arithmetic" if is_family(system) else "geometric",
        steps=iterations,
        budget=budget,
    )
    best = _verified(best)
    return IntervalSearch(
        "lower",
        good,
        hi,
        best[0],
        best[1],
        (good, bad),
        iterations,
        limit,
        time.perf_counter() - start,
        _stopped(budget),
    )


def _family_floor(system: Any, hi: Fraction, limit: float, floor: Any) -> Fraction:
    """Where a family's downward search stops: its stable range's lower end (a rational just inside it), else
    ``floor`` when given below hi, else 10^6 max(|hi|, 1) below hi; never below -1e9."""
    if math.isfinite(limit):
        inside = Fraction(limit) + Fraction(1, 10**9) * Fraction(_magnitude(Fraction(limit)))
        return max(inside, -PARAMETER_MAX)
    default = hi - Fraction(10**6) * Fraction(_magnitude(hi))
    given = default if floor is None else rho_point(system, floor, "floor")
    return max(given if given < hi else default, -PARAMETER_MAX)


def frontier(
    system: System, rho_lo_values: Sequence[Any], rel_width: float | None = None, budget: Budget | None = None
) -> list[IntervalSearch]:
    """rho_U*(rho_L) for each rho_L: the curve along which the two ends trade against each other."""
    return [max_interval(system, r, rel_width=rel_width, budget=budget) for r in rho_lo_values]


#: the name before :mod:`certify.engine.registry` (one name per concept: ``max_interval``)
max_upper = max_interval

__all__ = ["IntervalSearch", "max_interval", "max_upper", "min_lower", "frontier"]
