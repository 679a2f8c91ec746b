"""frozen_upper_float (the search cap and sweep column) agrees with the exact closed form of frozen_interval."""

from fractions import Fraction

from hypothesis import given, settings
from hypothesis import strategies as st

from certify import derived
from certify.engine.frozen import JURY_DEGREE, _jury_polynomials, frozen_interval, frozen_upper_float
from certify.engine.system import SampledSystem

decades = st.integers(min_value=-6, max_value=0).map(lambda e: Fraction(10) ** e)
gains = st.sampled_from(["0.5", "1", "5", "10", "20", "77", "100", "1000", "1e5"]).map(Fraction)


@settings(max_examples=60, deadline=None)
@given(k1=gains, k2=gains, Tc=decades, mantissa=st.sampled_from([1, 2, 5]))
def test_fast_cap_matches_the_closed_form(k1, k2, Tc, mantissa):
    system = SampledSystem(k1, k2, Tc * mantissa)
    exact, fast = frozen_interval(system).upper_float, frozen_upper_float(system)
    if exact is None or fast is None or exact == float("inf"):
        assert fast == exact
    else:
        assert abs(fast - exact) <= 1e-8 * exact


@given(
    rho=st.builds(Fraction, st.integers(0, 10**10), st.integers(1, 10**6)),
    k1=gains,
    k2=gains,
    Tc=decades,
    mantissa=st.sampled_from([1, 3, 7]),
)
def test_interpolated_jury_polynomials_are_the_conditions(rho, k1, k2, Tc, mantissa):
    """Every coefficient exact: the polynomials equal the five conditions at any rational rho, for any loop."""
    system = SampledSystem(k1, k2, Tc * mantissa)
    polys = _jury_polynomials(system)
    assert all(len(p) == JURY_DEGREE + 1 for p in polys)
    values = derived.frozen_jury(system.k1, system.k2, system.Tc, rho)
    assert [sum(c * rho**m for m, c in enumerate(p)) for p in polys] == list(values)


def test_paper_limit():
    assert abs(frozen_upper_float(SampledSystem.paper()) - 100.9) < 1e-9
