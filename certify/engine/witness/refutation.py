"""Structured switching refutation of (Ad) on [rho_L, rho_U]: long block products, proved in ball arithmetic.

If some product of endpoint matrices A_d(rho_L), A_d(rho_U) of (Ad) has spectral radius > 1, the
periodic switching sequence diverges and no certificate of any kind exists for arbitrary
switching on [rho_L, rho_U].  With A_d close to the identity (Tc small) the fastest growing
products are thousands of steps long (e.g. A_U^3 A_L^2259 at rho_L = 0.05), beyond the short
words and capped grids of :mod:`certify.engine.switching`.  Here:

* **search** (floats, :func:`certify.engine.witness.block_search.search_patterns`): frozen letters, short
  words, a two-block grid up to the slowest time scale, integer hill climbing on block lengths,
  longer block patterns; bounded by a :class:`SearchBudget` -- a search never hangs;
* **proof** (:mod:`certify.engine.witness.radius_proof`): the exact rational A_d(rho_i) as ball matrices,
  the product by repeated squaring, Schur-Cohn on charpoly(r z) with every comparison certain,
  for a rational r > 1.  Its cost is O(log length) small ball products, whatever the digits of rho
  (a rho_L with 400 digits costs what 0.1 costs).  An unproved candidate is never reported.

:func:`refutation_frontier` bisects for the smallest rho_U with a proved witness (fixed rho_L);
every interval [rho_L, rho_U'] with rho_U' >= that rho_U is refuted by the same witness, since
A_d is affine in rho (so A_d(rho_U) lies on the segment of the larger interval's endpoints).
:func:`refutation_frontier_lower` is its twin for the largest rho_L with rho_U fixed.  This is certify's
only refutation path for switching (:mod:`certify.engine.switching` holds the data types).
"""

from __future__ import annotations

import math
import time
from collections.abc import Sequence
from fractions import Fraction
from typing import Any

from certify.engine.bisection import bisect
from certify.engine.budget import active, active_remaining
from certify.engine.family import System, frozen_upper_cap, is_family, rho_interval, rho_point
from certify.engine.frozen import frozen_interval
from certify.engine.switching import RefutationThreshold
from certify.engine.witness.block_search import Pattern, SearchBudget, search_patterns
from certify.engine.witness.radius_proof import RadiusProof, prove_best_radius
from certify.engine.witness.structured import StructuredWitness
from certify.numbers import PARAMETER_MAX, PARAMETER_MIN

DEFAULT_BUDGET = SearchBudget(seconds=5.0, evaluations=200_000)
#: where a spent command budget is recorded when it stops a witness search
WHERE = "the switching-witness search"
#: candidates whose float radius is below 1 by more than this are not worth a proof attempt
FLOAT_SLACK = 1e-9


def refute_structured(
    system: Any,
    rho_lo: Any,
    rho_hi: Any,
    budget: SearchBudget = DEFAULT_BUDGET,
    seeds: Sequence[Pattern] = (),
) -> StructuredWitness | None:
    """A proved switching witness on [rho_lo, rho_hi] of (Ad), or None (which refutes nothing).

    ``system``: the paper's loop or any affine family (:class:`certify.engine.affine.AffineSystem`): the letters
    are the vertex matrices A(rho_lo), A(rho_hi), whatever n.

    ``seeds``: patterns over letters 0 = rho_lo, 1 = rho_hi to climb first (e.g. the witness
    of a neighbouring interval).  The search and the proofs together stay within about
    ``budget.seconds`` (proofs of already found candidates may finish past it), and within what the
    command's active budget (:func:`certify.engine.budget.active`) has left; a spent command budget
    returns None at once and records "the switching-witness search" as where it ran out.
    """
    start = time.perf_counter()
    lo, hi = rho_interval(system, rho_lo, rho_hi)
    if _command_spent():
        return None
    letters = (lo, hi)
    candidates = search_patterns([system.A(float(r)) for r in letters], budget, seeds)
    exact = [system.A_exact(r) for r in letters]
    deadline = start + min(2 * budget.seconds, active_remaining())
    for candidate in candidates:
        if candidate.log_growth * candidate.length < -FLOAT_SLACK:
            break  # ranked best first: the rest are further from rho > 1
        blocks = [(exact[i], n) for i, n in candidate.pattern]
        proof = prove_best_radius(blocks, floor=Fraction(1), deadline=deadline)
        if proof is not None:
            return _witness(system, letters, candidate.pattern, proof, time.perf_counter() - start)
        if time.perf_counter() > deadline:
            break
    _command_spent()  # a search the command's budget cut short says so (budget.spent_in)
    return None


def _command_spent() -> bool:
    """Has the command's active budget run out (then recorded as spent in the witness search)?"""
    budget = active()
    return budget is not None and budget.expired(WHERE)


def _witness(
    system: System, letters: tuple[Fraction, Fraction], pattern: Pattern, proof: RadiusProof, seconds: float
) -> StructuredWitness:
    length = sum(n for _, n in pattern)
    estimate = proof.estimate
    growth = math.exp(math.log(estimate) / length) if 0 < estimate < math.inf else estimate
    return StructuredWitness(
        rho=letters,
        blocks=tuple((letters[i], n) for i, n in pattern),
        length=length,
        spectral_radius=estimate,
        growth_per_step=growth,
        radius=proof.radius,
        system=system,
        precision_bits=proof.precision_bits,
        search={"seconds": round(seconds, 4), "pattern": [[i, n] for i, n in pattern]},
    )


def _frozen_stop(system: Any, lo: Fraction) -> Fraction | None:
    """Just past the frozen limit (where A_d(stop) alone is a witness), but never past the supported range of rho:
    a frozen limit beyond PARAMETER_MAX caps the search there (:func:`search_cap_note` says so).  A family's limit
    is the end of its stable range above ``lo``; without one the search starts 10^6 max(|lo|, 1) above lo."""
    if is_family(system):
        cap = frozen_upper_cap(system, lo)
        if not math.isfinite(cap):
            return min(lo + 10**6 * max(abs(lo), Fraction(1)), PARAMETER_MAX)
        return min(Fraction(f"{cap + 1e-3 * max(abs(cap), 1.0):.6e}"), PARAMETER_MAX)
    upper = frozen_interval(system).upper_float
    return None if upper is None else min(Fraction(f"{upper * (1 + 1e-3):.6e}"), PARAMETER_MAX)


def search_cap_note(system: Any, lo: Fraction | None = None) -> str:
    """Why the upward witness search stops short of the frozen limit ("" when it does not)."""
    if is_family(system):
        cap = frozen_upper_cap(system, lo if lo is not None else Fraction(0))
        upper = cap if math.isfinite(cap) else None
    else:
        upper = frozen_interval(system).upper_float
    if upper is None or upper * (1 + 1e-3) <= float(PARAMETER_MAX):
        return ""
    return (
        f"the switching search stops at rho = 1e9, the end of the supported range [1e-9, 1e9]; the frozen limit "
        f"{upper:.10g} lies beyond it"
    )


def refutation_frontier(
    system: Any,
    rho_lo: Any,
    start: Any | None = None,
    stop: Any | None = None,
    rel_width: float = 1e-4,
    budget: SearchBudget = DEFAULT_BUDGET,
    max_steps: int = 60,
) -> RefutationThreshold | None:
    """The smallest rho_U (rho_L fixed) with a proved structured witness, by bisection.

    ``start``: a rho_U where no witness is assumed (default rho_lo itself); ``stop``: where the
    search begins (default just past the frozen-rho Schur limit, where a one-matrix witness
    exists).  Each probe is seeded with the last witness found.  Returns the
    :class:`RefutationThreshold` of :mod:`certify.engine.switching` with a :class:`StructuredWitness`,
    or None if nothing is proved at ``stop``.  Below ``bracket[0]`` nothing is claimed.
    """
    lo = rho_point(system, rho_lo, "rho_lo")
    good = lo if start is None else rho_point(system, start, "start")
    bad = _frozen_stop(system, lo) if stop is None else rho_point(system, stop, "stop")
    if bad is None or not bad > good or not bad > lo:
        return None
    witness = refute_structured(system, lo, bad, budget)
    if witness is None:
        return None
    last = [witness]

    def probe(mid: Fraction) -> StructuredWitness | None:
        found = refute_structured(system, lo, mid, budget, seeds=[last[0].pattern])
        if found is not None:
            last[0] = found
        return found

    bad, good, found, steps = bisect(
        bad, good, probe, rel_width=rel_width, digits=7, midpoint="mixed", max_steps=max_steps, budget=active()
    )
    witness = found if found is not None else witness
    return RefutationThreshold(rho_lo=lo, rho_hi=bad, witness=witness, bracket=(good, bad), iterations=steps)


def refutation_frontier_lower(
    system: Any,
    rho_hi: Any,
    start: Any,
    stop: Any,
    rel_width: float = 1e-3,
    budget: SearchBudget = DEFAULT_BUDGET,
    max_steps: int = 60,
) -> RefutationThreshold | None:
    """The largest rho_L (rho_U fixed) with a proved structured witness on [rho_L, rho_hi], in [stop, start).

    ``start``: a rho_L where no witness is assumed (e.g. a certified rho_L); ``stop``: a smaller rho_L where the
    search begins.  Bisection in log rho, each probe seeded with the last witness.  The returned ``rho_lo`` is
    the witness's own lower end, ``bracket`` = (no witness found, witness found); None if nothing is proved at
    ``stop``.  Every [rho_L', rho_hi] with rho_L' <= rho_lo is refuted by the same witness (A_d is affine in rho).
    """
    hi = rho_point(system, rho_hi, "rho_hi")
    good = rho_point(system, start, "start")
    floor = -PARAMETER_MAX if is_family(system) else PARAMETER_MIN
    bad = max(rho_point(system, stop, "stop"), floor)  # never below the supported range of rho
    if not bad < good < hi:
        return None
    witness = refute_structured(system, bad, hi, budget)
    if witness is None:
        return None
    last = [witness]

    def probe(mid: Fraction) -> StructuredWitness | None:
        found = refute_structured(system, mid, hi, budget, seeds=[last[0].pattern])
        if found is not None:
            last[0] = found
        return found

    midpoint = "arithmetic" if is_family(system) else "geometric"
    bad, good, found, steps = bisect(
        bad, good, probe, rel_width=rel_width, digits=7, midpoint=midpoint, max_steps=max_steps, budget=active()
    )
    witness = found if found is not None else witness
    return RefutationThreshold(rho_lo=bad, rho_hi=hi, witness=witness, bracket=(good, bad), iterations=steps)


__all__ = [
    "DEFAULT_BUDGET",
    "WHERE",
    "SearchBudget",
    "refutation_frontier",
    "refutation_frontier_lower",
    "refute_structured",
    "search_cap_note",
]
