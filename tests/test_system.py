"""SampledSystem evaluates A_d(rho) of (Ad) from the derivation, exactly and in floats."""

from fractions import Fraction

import numpy as np
import pytest
from _strategies import fractions
from hypothesis import given
from hypothesis import strategies as st

from certify.engine.system import SampledSystem
from certify.errors import ParameterError

gains = fractions(min_value=Fraction(1, 100), max_value=1000, max_denominator=1000)
periods = st.sampled_from(
    [Fraction(1, 10**6), Fraction(1, 10**5), Fraction(1, 10**4), Fraction(1, 1000), Fraction(1, 100)]
) | fractions(min_value=Fraction(1, 10**6), max_value=Fraction(1, 100), max_denominator=10**6)
rhos = fractions(min_value=Fraction(1, 1000), max_value=20, max_denominator=1000)


def test_paper_system_is_exact_from_decimal_strings():
    s = SampledSystem.paper()
    assert (s.k1, s.k2, s.Tc) == (10, 100, Fraction(1, 10000))
    A = s.A_exact("0.1")
    # Row 2 of (Ad) at rho = 1/10: [Tc k1 k2 rho, 1 - Tc k2, Tc k2 (1 - rho)] = [1/100, 99/100, 9/1000]
    assert A[1] == (Fraction(1, 100), Fraction(99, 100), Fraction(9, 1000))
    assert all(isinstance(x, Fraction) for row in A for x in row)


@given(gains, gains, periods, rhos)
def test_float_and_exact_evaluation_agree_and_A_is_I_plus_Tc_F(k1, k2, Tc, rho):
    s = SampledSystem(k1, k2, Tc)
    A = s.A_exact(rho)
    F = s.F_exact(rho)
    for i in range(3):
        for j in range(3):
            assert A[i][j] == (1 if i == j else 0) + Tc * F[i][j]
    np.testing.assert_allclose(s.A(float(rho)), np.array(A, dtype=float), rtol=1e-12, atol=1e-300)


@pytest.mark.parametrize(
    "name, args",
    [("k1", ("0", "1", "1e-4")), ("k2", ("1", "-5", "1e-4")), ("Tc", ("1", "1", "0")), ("Tc", ("1", "1", "nan"))],
)
def test_constructor_names_the_bad_parameter(name, args):
    with pytest.raises(ParameterError, match=name):
        SampledSystem(*args)


def test_rho_must_be_positive():
    with pytest.raises(ParameterError, match="rho"):
        SampledSystem.paper().A_exact("0")
