"""Hypothesis strategies shared by the property tests.

``fractions`` is ``hypothesis.strategies.fractions`` without its ``flatmap``: the same two draws (a denominator,
then a numerator in the bounds scaled to it) and the same ``limit_denominator``, in one ``@composite`` function.
``st.fractions`` builds and validates a new ``builds(Fraction, integers(...), just(d))`` strategy on every draw,
which cost about 0.8 ms per example, about 14 CPU-s of the fast tier.  The values are those st.fractions can
draw; the shrinking is not always the same (a derandomised run shrank one case to 1667/500000 here and to
1099/224061 with st.fractions).  tests/test_strategies.py checks the bounds, the variety and both ends.
"""

from __future__ import annotations

import math
from fractions import Fraction
from typing import Any

from hypothesis import strategies as st


def _bounds(denom: int, lo: Fraction | None, hi: Fraction | None) -> tuple[int | None, int | None, int]:
    """(least numerator, greatest numerator, denominator) of st.fractions' ``dm_func`` for one drawn denominator."""
    if lo is None and hi is None:
        return None, None, denom
    if lo is None:
        assert hi is not None
        return None, denom * hi.numerator, denom * hi.denominator
    if hi is None:
        return denom * lo.numerator, None, denom * lo.denominator
    low, high = lo.numerator * hi.denominator, hi.numerator * lo.denominator
    scale = lo.denominator * hi.denominator
    div = math.gcd(scale, math.gcd(low, high))  # removed, as hypothesis does, to draw fewer bytes
    return denom * low // div, denom * high // div, denom * scale // div


def fractions(min_value: Any = None, max_value: Any = None, *, max_denominator: int | None = None) -> Any:
    """``st.fractions(min_value, max_value, max_denominator=...)``, drawing as it does (see the module docstring)."""
    lo = None if min_value is None else Fraction(min_value)
    hi = None if max_value is None else Fraction(max_value)
    if lo is not None and hi is not None and lo > hi:
        raise ValueError(f"min_value {lo} > max_value {hi}")
    if lo is not None and lo == hi:
        return st.just(lo)
    denominators = st.integers(min_value=1) if max_denominator is None else st.integers(1, max_denominator)

    @st.composite
    def draw_fraction(draw: Any) -> Fraction:
        least, greatest, denom = _bounds(draw(denominators), lo, hi)
        value = Fraction(draw(st.integers(min_value=least, max_value=greatest)), denom)
        return value if max_denominator is None else value.limit_denominator(max_denominator)

    return draw_fraction()
