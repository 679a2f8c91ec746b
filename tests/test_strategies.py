"""tests/_strategies.py's ``fractions``: every draw in its bounds, varied, and reaching both ends."""

from fractions import Fraction

import pytest
from _strategies import fractions
from hypothesis import HealthCheck, find, given, settings

F = Fraction
CASES = [
    dict(min_value=F(1, 2), max_value=200, max_denominator=20),
    dict(min_value=F(1, 10**6), max_value=F(1, 100), max_denominator=10**6),
    dict(min_value=0, max_value=10**4, max_denominator=10**6),
    dict(min_value=-3, max_value=F(7, 3)),
    dict(min_value=F(-5, 2), max_denominator=100),
    dict(max_value=F(1, 3), max_denominator=9),
    dict(max_denominator=50),
    dict(),
]
IDS = [str(i) for i in range(len(CASES))]


@pytest.mark.parametrize("kwargs", CASES, ids=IDS)
def test_every_draw_is_in_the_bounds_and_the_draws_vary(kwargs):
    seen = set()
    lo, hi, md = kwargs.get("min_value"), kwargs.get("max_value"), kwargs.get("max_denominator")

    # derandomised: the same 150 draws in every run, so the reach below is checked on a fixed sample, not by luck
    @settings(max_examples=150, deadline=None, database=None, derandomize=True, suppress_health_check=list(HealthCheck))
    @given(fractions(**kwargs))
    def draw(x):
        assert isinstance(x, Fraction)
        assert (lo is None or x >= lo) and (hi is None or x <= hi) and (md is None or x.denominator <= md)
        seen.add(x)

    draw()
    assert len(seen) > 30
    if lo is not None and hi is not None:  # both ends are reached (the cases near rho_L and rho_U)
        width = F(hi) - F(lo)
        assert min(seen) <= F(lo) + width / 10 and max(seen) >= F(hi) - width / 10


def test_equal_bounds_give_the_one_value_and_crossed_bounds_fail():
    assert find(fractions(F(1, 3), F(1, 3)), lambda x: True) == F(1, 3)
    with pytest.raises(ValueError, match="min_value 1 > max_value 0"):
        fractions(1, 0)
