"""A proved enclosure lower <= JSR <= upper of the joint spectral radius of a finite set of rational matrices.

* **lower** -- the fastest growing products found by :func:`certify.engine.witness.block_search.search_patterns`
  (floats: words, block grids, hill climbing) are proved in ball arithmetic to have rho(Pi) >= value^k
  (as rho(product of A_i / value) >= 1, :func:`certify.engine.witness.radius_proof.prove_growth_at_least`),
  so JSR >= rho(Pi)^{1/k} >= value.
* **upper** -- every strategy of a list (:class:`certify.engine.jsr.bounds.UpperBoundStrategy`;
  default: the quadratic norm of :mod:`certify.engine.jsr.ellipsoidal` and the polynomial (SOS)
  certificates of :mod:`certify.engine.jsr.polynomial_bound` up to the requested degree) proposes a
  certificate, which is re-checked exactly; the smallest proved value is reported.

Nothing float decides: a lower bound exists only with its proof, an upper bound only with its
exactly checked certificate, and a lower bound above an upper bound is a bug (raised, never shown).
"""

from __future__ import annotations

import math
import time
from collections.abc import Sequence
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

from certify.engine.budget import BudgetSpent, active, active_remaining
from certify.engine.jsr.bounds import LowerBound, UpperBound, UpperBoundStrategy
from certify.engine.jsr.ellipsoidal import QuadraticNormBound
from certify.engine.jsr.matrix_set import MatrixSet
from certify.engine.jsr.polynomial_bound import PolynomialBound
from certify.engine.linalg import ExactMatrix, safe_float
from certify.engine.witness.block_search import Pattern, SearchBudget, search_patterns
from certify.engine.witness.radius_proof import METHOD, prove_best_growth, prove_growth_at_least
from certify.errors import ParameterError
from certify.numbers import format_exact, json_upper_float, lower_bound_float

SCHEMA = "certify.jsr/1"
DEFAULT_SEARCH = SearchBudget(seconds=3.0, evaluations=50_000, word_length=10, keep=6, restarts=4)
#: proved lower bounds within this relative distance of the best count as ties (the shortest product wins)
TIE = Fraction(1, 10**8)


def default_strategies(degree: int = 2) -> list[UpperBoundStrategy]:
    """The quadratic norm (degree 2) and the polynomial (SOS) bounds of degree 4, 6, ... up to ``degree``."""
    if degree < 2 or degree % 2:
        raise ParameterError(f"degree must be an even integer >= 2, got {degree}")
    return [QuadraticNormBound()] + [PolynomialBound(d) for d in range(4, degree + 1, 2)]


def _blocks(matrices: MatrixSet, pattern: Pattern) -> list[tuple[ExactMatrix, int]]:
    return [(matrices.matrices[i], n) for i, n in pattern]


def lower_bound(matrices: MatrixSet, budget: SearchBudget = DEFAULT_SEARCH, attempts: int = 3) -> LowerBound:
    """The best proved lower bound among the single matrices and the ``attempts`` fastest-growing products found.

    Values within a relative TIE of the best go to the shortest product; 0 (the trivial bound) if nothing proves.
    """
    floats, _ = matrices.scaled_floats()  # scaling by 2^-e changes no ranking of growth rates
    deadline = time.perf_counter() + min(2 * budget.seconds, active_remaining())  # the command's budget bounds proofs
    patterns = [c.pattern for c in search_patterns(floats, budget)[:attempts]]
    patterns += [((i, 1),) for i in range(len(matrices))]
    proved = []
    for pattern in patterns:
        found = prove_best_growth(_blocks(matrices, pattern), deadline=deadline)
        if found is not None:
            proved.append(LowerBound(found[0], pattern, found[1], METHOD))
    if not proved:
        return LowerBound(Fraction(0), method="trivial: JSR >= 0")
    top = max(p.value for p in proved)
    return min((p for p in proved if p.value >= top * (1 - TIE)), key=lambda p: (p.length, -p.value))


def check_lower_bound(matrices: MatrixSet, lower: LowerBound) -> bool:
    """Re-prove a lower bound from its data alone (product, value): rho(product of A_i / value) >= 1."""
    if lower.value == 0:
        return True
    if not lower.pattern or lower.value < 0:
        return False
    if any(not 0 <= i < len(matrices) or n < 1 for i, n in lower.pattern):
        return False
    bits = prove_growth_at_least(_blocks(matrices, lower.pattern), lower.value, start_bits=lower.precision_bits or 128)
    return bits is not None


@dataclass(frozen=True)
class JsrEnclosure:
    """lower.value <= JSR(matrices) <= upper.value (upper None: no upper bound was proved)."""

    matrices: MatrixSet
    lower: LowerBound
    upper: UpperBound | None
    proved_uppers: tuple[UpperBound, ...]
    seconds: float
    stopped: str = ""  # the command's budget ran out before every strategy had its say (its reason), else ""

    def to_json(self) -> dict[str, Any]:
        up = self.upper
        return {
            "schema": SCHEMA,
            "input": {
                "dimension": self.matrices.dimension,
                "count": len(self.matrices),
                "origin": dict(self.matrices.origin),
            },
            "lower": format_exact(self.lower.value),
            "upper": None if up is None else format_exact(up.value),
            "lower_float": lower_bound_float(self.lower.value),
            "upper_float": None if up is None else json_upper_float(up.value),
            "witness": self.lower.to_json(),
            "certificate": None if up is None else up.to_json(),
            "upper_bounds": [u.to_json() for u in self.proved_uppers],
            "seconds": self.seconds,
            "stopped": self.stopped or None,
        }


def jsr_enclosure(
    matrices: MatrixSet,
    strategies: Sequence[UpperBoundStrategy] | None = None,
    degree: int = 2,
    budget: SearchBudget = DEFAULT_SEARCH,
) -> JsrEnclosure:
    """Proved lower bound, then every strategy's upper bound re-checked exactly; the best of each.

    Within the command's active budget (:func:`certify.engine.budget.active`): a strategy it stops (before or
    during its solves and exact checks) proves nothing, and ``stopped`` says so.
    """
    start = time.perf_counter()
    chosen = list(default_strategies(degree) if strategies is None else strategies)
    lower = lower_bound(matrices, budget)
    hint = safe_float(lower.value) if lower.value > 0 else None
    proved, stopped = [], ""
    for strategy in chosen:
        command = active()
        try:
            if command is not None and command.expired(f"the {strategy.name} upper bound"):
                raise BudgetSpent(command.reason())
            upper = strategy.bound(matrices, None if hint is None or not math.isfinite(hint) else hint)
            if upper is not None and strategy.check(matrices, upper):
                proved.append(upper)
        except BudgetSpent as spent:
            stopped = str(spent)
            break
    best = min(proved, key=lambda u: u.value) if proved else None
    command = active()
    if best is None and not stopped and command is not None and command.expired("the upper bounds"):
        stopped = command.reason()  # a strategy ran out of the command's time without raising: say so
    if best is not None and best.value < lower.value:
        raise RuntimeError(
            f"proved lower bound {lower.value} exceeds proved upper bound {best.value}: a bug in a proof"
        )
    return JsrEnclosure(matrices, lower, best, tuple(proved), time.perf_counter() - start, stopped)


__all__ = [
    "DEFAULT_SEARCH",
    "SCHEMA",
    "TIE",
    "JsrEnclosure",
    "check_lower_bound",
    "default_strategies",
    "jsr_enclosure",
    "lower_bound",
]
