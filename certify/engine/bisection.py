"""Bisection on a bracket of exact rationals with short decimal midpoints (a leaf beside the budget).

Used by the interval searches (:mod:`certify.engine.interval`) and the refutation
thresholds (:mod:`certify.engine.switching`).  A probe returns a value (a verified
certificate, a proved witness) or None; only the probe decides, the bisection
only chooses where to look next.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from fractions import Fraction
from typing import Any

from certify.engine.budget import Budget, BudgetSpent


def round_digits(x: float, digits: int) -> Fraction:
    return Fraction(f"{x:.{digits - 1}e}")


def _midpoint(a: Fraction, b: Fraction, digits: int, kind: str) -> Fraction:
    """A short decimal strictly between a and b: geometric, arithmetic, or "mixed" (geometric while hi > 2 lo).

    Geometric midpoints need lo > 0; a bracket that reaches 0 or below (an affine family's rho may be any real)
    is bisected arithmetically.
    """
    lo, hi = min(a, b), max(a, b)
    geometric = lo > 0 and (kind == "geometric" or (kind == "mixed" and hi > 2 * lo))
    mid = round_digits(math.sqrt(float(lo) * float(hi)) if geometric else float(lo + hi) / 2, digits)
    return mid if lo < mid < hi else (lo + hi) / 2


def bracket_outwards(
    candidates: Sequence[Fraction], probe: Callable[[Fraction], Any], missing: Fraction, budget: Budget | None = None
) -> tuple[Fraction | None, Any, Fraction, int]:
    """Probe ``candidates`` in order until the first failure: (last success or None, its value, first failure
    or ``missing``, probes made).  A spent ``budget`` stops it as if the next probe had failed; so does a probe the
    command's active budget cut short (:class:`certify.engine.budget.BudgetSpent`)."""
    found = value = None
    for steps, x in enumerate(candidates, 1):
        if budget is not None and budget.expired("bracketing"):
            return found, value, x, steps - 1
        try:
            result = probe(x)
        except BudgetSpent:  # the probe did not finish: it decides nothing, the search stops here
            return found, value, x, steps - 1
        if result is None:
            return found, value, x, steps
        found, value = x, result
    return found, value, missing, len(candidates)


def bisect(
    found: Fraction,
    missing: Fraction,
    probe: Callable[[Fraction], Any],
    *,
    rel_width: float,
    digits: int,
    midpoint: str = "mixed",
    steps: int = 0,
    max_steps: int = 80,
    budget: Budget | None = None,
) -> tuple[Fraction, Fraction, Any, int]:
    """Shrink the bracket between ``found`` (probe succeeded) and ``missing`` (it did not), in either order.

    ``probe(x)`` returns a value (e.g. a verified certificate or a proved witness) or None.  Stops when
    |found - missing| <= rel_width * max(found, missing), after ``max_steps`` probes counted from
    ``steps`` (the width is relative to max(|found|, |missing|)), or when ``budget`` is spent (the bracket is then wider, never wrong).  Returns
    (found, missing, value of the last successful probe or None, steps).  A probe the command's active budget cut
    short (:class:`certify.engine.budget.BudgetSpent`) is not counted: the bracket stays where it was.
    """
    value = None
    while abs(found - missing) > rel_width * max(abs(found), abs(missing)) and steps < max_steps:
        if budget is not None:
            if budget.expired("bisection"):
                break
            budget.tick(
                f"bisection step {steps}, bracket [{float(min(found, missing)):.6g}, {float(max(found, missing)):.6g}]"
            )
        mid = _midpoint(found, missing, digits, midpoint)
        steps += 1
        try:
            result = probe(mid)
        except BudgetSpent:  # an unfinished probe is neither a success nor a failure
            break
        if result is not None:
            found, value = mid, result
        else:
            missing = mid
    return found, missing, value, steps


__all__ = ["bisect", "bracket_outwards", "round_digits"]
