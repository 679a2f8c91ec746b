"""``certify jsr`` at its defaults: the exact value if an invariant polytope proves one, else a ladder of certificates.

Within one time budget (``seconds``):

1. the proved lower bound of the witness search (:func:`certify.engine.jsr.enclosure.lower_bound`);
2. the exact value: the invariant polytope of the best candidate product (:func:`certify.engine.jsr.exact.exact_jsr`),
   JSR = lambda proved by a ``certify.jsr_polytope/1`` certificate;
3. the Lyapunov-certificate ladder of :func:`certify.engine.jsr.enclosure.default_strategies`: the common
   quadratic norm (always, so the enclosure of earlier releases is still reported), then SOS degrees 4, 6, ...
   It stops at the first of: the exact value proved (after the quadratic rung); the relative gap
   (upper - lower) / lower <= :data:`GAP`; the next rung's predicted cost exceeding what is left of the budget;
   the top of the ladder (degree 12, or the largest whose Gram matrix a file can hold).

With an explicit ``degree`` every rung up to it runs (the behaviour of ``certify jsr --degree D``), whatever the
gap and the budget.  Each rung's bound is proved by its own exact check; the reported enclosure is the tightest
proved lower and upper end, and a lower end above an upper end is a bug (raised, never shown).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, replace
from fractions import Fraction
from typing import Any

from certify.engine.budget import BudgetSpent, active
from certify.engine.jsr import enclosure
from certify.engine.jsr.bounds import UpperBound, UpperBoundStrategy
from certify.engine.jsr.ellipsoidal import QuadraticNormBound
from certify.engine.jsr.exact import ExactJsr, exact_jsr
from certify.engine.jsr.matrix_set import MatrixSet
from certify.engine.jsr.polynomial_bound import PolynomialBound
from certify.engine.linalg import safe_float
from certify.engine.sos.certificate import MAX_GRAM_SIZE
from certify.engine.witness.block_search import Pattern
from certify.numbers import format_exact, lower_bound_float, upper_bound_float

#: the ladder stops once (upper - lower) / lower is at most this
GAP = Fraction(1, 10**6)
#: the default budget of ``certify jsr`` [s]: the published families of tests/test_jsr_exact.py take at most a
#: quarter of it on 2 busy cores
DEFAULT_SECONDS = 60.0
#: shares of the budget (and caps, seconds) of the witness search and of the exact attempt; the search gets at
#: least min(budget, 1 s), so a short budget still finds the products of earlier releases
SEARCH_SHARE, SEARCH_CAP = 0.1, 3.0
EXACT_SHARE, EXACT_CAP = 0.4, 30.0
#: bisection width of the SOS rungs (below GAP, so the solver's accuracy, not the bisection, limits the gap)
REL_WIDTH = 1e-7
#: seconds ~ SOS_COST * (Gram size)^4 for the first SOS rung; later rungs scale the previous one by (size ratio)^4
#: (measured on 2 cores: n = 4, degrees 4 / 6 / 8 took 2.9 / 45 / 455 s for Gram sizes 10 / 20 / 35)
SOS_COST = 3e-4
MAX_AUTO_DEGREE = 12


@dataclass(frozen=True)
class Rung:
    """One step of the ladder: its bound (None: nothing proved) or why it was skipped."""

    strategy: str
    degree: int
    seconds: float
    upper: Fraction | None
    skipped: str = ""

    def to_json(self) -> dict[str, Any]:
        return {
            "strategy": self.strategy,
            "degree": self.degree,
            "seconds": self.seconds,
            "upper": None if self.upper is None else format_exact(self.upper),
            "upper_float": None if self.upper is None else safe_float(self.upper),
            "skipped": self.skipped,
        }


def gram_size(n: int, degree: int) -> int:
    """Monomials of degree degree/2 in n variables (the Gram matrix of a degree-``degree`` form)."""
    return math.comb(n + degree // 2 - 1, degree // 2)


def auto_degree(n: int) -> int:
    """The top of the default ladder: the largest even degree <= 12 whose Gram matrix a file can hold."""
    return max(d for d in range(2, MAX_AUTO_DEGREE + 1, 2) if d == 2 or gram_size(n, d) <= MAX_GRAM_SIZE)


@dataclass(frozen=True)
class JsrResult:
    """The whole answer: the enclosure of the certificate ladder, the exact attempt, the rungs and why it stopped.

    ``lower`` / ``upper``: the tightest proved ends (the exact value's interval when it is proved); the
    enclosure keeps the witness bound and the best Lyapunov certificate, as in earlier releases.
    """

    enclosure: enclosure.JsrEnclosure
    exact: ExactJsr
    rungs: tuple[Rung, ...]
    stopped: str
    budget: float
    lower: Fraction
    upper: Fraction | None

    @property
    def gap(self) -> Fraction | None:
        """(upper - lower) / lower, None without an upper bound or with lower = 0."""
        if self.upper is None or not self.lower > 0:
            return None
        return (self.upper - self.lower) / self.lower

    def to_json(self) -> dict[str, Any]:
        out = self.enclosure.to_json()
        gap = self.gap
        out.update(  # the keys of earlier releases keep their meaning (witness and Lyapunov certificate)
            best_lower=format_exact(self.lower),
            best_upper=None if self.upper is None else format_exact(self.upper),
            best_lower_float=lower_bound_float(self.lower),
            best_upper_float=None if self.upper is None else upper_bound_float(self.upper),
            exact=self.exact.to_json(),
            ladder=[r.to_json() for r in self.rungs],
            stopped=self.stopped,
            gap=None if gap is None else format_exact(gap),
            gap_float=None if gap is None else safe_float(gap),
            budget_seconds=self.budget,
        )
        return out


def _predicted(strategy: UpperBoundStrategy, n: int, rungs: list[Rung]) -> float:
    """Seconds the rung will take (the cost model of SOS_COST); 0 for the quadratic rung (it always runs)."""
    if not isinstance(strategy, PolynomialBound):
        return 0.0
    size = gram_size(n, strategy.degree)
    previous = [r for r in rungs if r.degree >= 4 and not r.skipped]
    if not previous:
        return SOS_COST * size**4
    last = previous[-1]
    return last.seconds * (size / gram_size(n, last.degree)) ** 4


def _tuned(strategy: UpperBoundStrategy, seconds: float) -> UpperBoundStrategy:
    """The ladder's settings of a default strategy: a finer SOS bisection, the quadratic bisection within the budget."""
    if isinstance(strategy, PolynomialBound):
        return PolynomialBound(strategy.degree, REL_WIDTH)
    if isinstance(strategy, QuadraticNormBound):
        return QuadraticNormBound(seconds=max(seconds, 1.0))
    return strategy


def _relative_gap(lower: Fraction, upper: Fraction | None) -> Fraction | None:
    return None if upper is None or not lower > 0 else (upper - lower) / lower


def _spent() -> str:
    """The command's budget reason ("budget of 10 s spent ... (raise it with --seconds)"), or a plain one."""
    budget = active()
    return budget.reason() if budget is not None else "budget spent"


def _climb(
    matrices: MatrixSet, lower: Fraction, exact: ExactJsr, degree: int | None, deadline: float
) -> tuple[list[Rung], list[UpperBound], str]:
    """Run the rungs; (rungs, proved upper bounds, why the ladder stopped)."""
    top = auto_degree(matrices.dimension) if degree is None else degree
    hint = safe_float(lower) if lower > 0 else None
    exact_upper = exact.verification.upper if exact.proved and exact.verification is not None else None
    rungs: list[Rung] = []
    proved: list[UpperBound] = []
    for strategy in enclosure.default_strategies(top):
        best = min([u.value for u in proved] + ([exact_upper] if exact_upper is not None else []), default=None)
        if degree is None and rungs:
            if exact.proved:
                return rungs, proved, "exact: JSR = lambda, proved by an invariant polytope"
            gap = _relative_gap(lower, best)
            if gap is not None and gap <= GAP:
                return rungs, proved, f"relative gap {float(gap):.3g} <= {float(GAP):.0e} at degree {rungs[-1].degree}"
            left = deadline - time.perf_counter()
            need = _predicted(strategy, matrices.dimension, rungs)
            if need > left:
                rungs.append(
                    Rung(
                        strategy.name, strategy.degree, 0.0, None, f"predicted {need:.3g} s, {max(left, 0):.3g} s left"
                    )
                )
                return (
                    rungs,
                    proved,
                    f"{_spent()}: degree {strategy.degree} would take about {need:.3g} s, {max(left, 0):.3g} s are left",
                )
        tuned = _tuned(strategy, deadline - time.perf_counter())
        began = time.perf_counter()
        try:
            upper = tuned.bound(matrices, hint if hint is None or math.isfinite(hint) else None)
            ok = upper is not None and tuned.check(matrices, upper)
        except BudgetSpent as spent:  # the command's budget or a size limit stopped an exact step: nothing proved
            rungs.append(Rung(tuned.name, tuned.degree, time.perf_counter() - began, None, str(spent)))
            return rungs, proved, f"{spent} at degree {tuned.degree}"
        rungs.append(
            Rung(
                tuned.name, tuned.degree, time.perf_counter() - began, upper.value if ok and upper is not None else None
            )
        )
        if ok and upper is not None:
            proved.append(upper)
    if degree is not None:
        return rungs, proved, f"every degree up to {degree} (--degree)"
    if exact.proved and rungs:
        return rungs, proved, "exact: JSR = lambda, proved by an invariant polytope"
    return rungs, proved, f"top of the ladder (degree {top})"


def _exact_attempt(matrices: MatrixSet, extra: list[Pattern], seconds: float) -> ExactJsr:
    """The exact attempt within its share; a long exact step the command's budget cuts short proves nothing, and the
    enclosure is still reported (not an error in place of the lower bound already proved)."""
    began = time.perf_counter()
    try:
        return exact_jsr(matrices, extra, seconds=min(EXACT_CAP, EXACT_SHARE * seconds))
    except BudgetSpent as spent:  # its own reason: the budget's, or the size limit's (SizeLimitReached)
        return ExactJsr(None, None, f"the exact attempt stopped: {spent}", None, time.perf_counter() - began)


def jsr_ladder(matrices: MatrixSet, seconds: float = DEFAULT_SECONDS, degree: int | None = None) -> JsrResult:
    """The exact value or the tightest enclosure within ``seconds`` (module docstring); ``degree`` fixes the ladder."""
    start = time.perf_counter()
    deadline = start + seconds
    search = replace(enclosure.DEFAULT_SEARCH, seconds=min(SEARCH_CAP, max(SEARCH_SHARE * seconds, min(seconds, 1.0))))
    lower = enclosure.lower_bound(matrices, search)
    extra = [lower.pattern] if lower.pattern else []
    exact = _exact_attempt(matrices, extra, seconds)
    rungs, proved, stopped = _climb(matrices, lower.value, exact, degree, deadline)
    best = min(proved, key=lambda u: u.value) if proved else None
    low, high = lower.value, None if best is None else best.value
    v = exact.verification
    if exact.proved and v is not None and v.lower is not None and v.upper is not None:  # proved: both are set
        low, high = max(low, v.lower), v.upper if high is None else min(high, v.upper)
    if high is not None and high < low:
        raise RuntimeError(f"proved lower bound {low} exceeds proved upper bound {high}: a bug in a proof")
    cover = enclosure.JsrEnclosure(matrices, lower, best, tuple(proved), time.perf_counter() - start)
    return JsrResult(cover, exact, tuple(rungs), stopped, seconds, low, high)


__all__ = ["DEFAULT_SECONDS", "GAP", "JsrResult", "Rung", "auto_degree", "gram_size", "jsr_ladder"]
