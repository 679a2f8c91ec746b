"""certify.engine.schur: exact characteristic polynomials and the Schur-Cohn test, against sympy and numpy."""

from __future__ import annotations

from fractions import Fraction as F

import numpy as np
import pytest
import sympy as sp
from _strategies import fractions
from hypothesis import given, settings
from hypothesis import strategies as st

from certify.engine.schur import charpoly, has_eigenvalue_outside, is_schur, is_schur_matrix

small = fractions(min_value=-3, max_value=3, max_denominator=7)


def matrices(n_max: int = 5):
    return st.integers(1, n_max).flatmap(
        lambda n: st.lists(st.lists(small, min_size=n, max_size=n), min_size=n, max_size=n)
    )


@settings(max_examples=60, deadline=None)
@given(M=matrices())
def test_charpoly_is_sympys_exactly(M):
    # yardstick: sympy's Berkowitz characteristic polynomial on the same rationals
    expected = sp.Matrix([[sp.Rational(x.numerator, x.denominator) for x in row] for row in M]).charpoly().all_coeffs()
    assert charpoly(tuple(map(tuple, M))) == tuple(F(int(c.p), int(c.q)) for c in reversed(expected))


@settings(max_examples=120, deadline=None)
@given(M=matrices())
def test_schur_test_agrees_with_float_eigenvalues_away_from_the_circle(M):
    radius = max(abs(np.linalg.eigvals(np.array(M, dtype=float))))
    if abs(radius - 1) > 1e-6:  # floats decide only away from the circle (their error is ~1e-12 here)
        assert is_schur_matrix(tuple(map(tuple, M))) == (radius < 1)


@pytest.mark.parametrize(
    ("roots", "schur"),
    [
        ((F(1, 2), F(-1, 2)), True),
        ((F(1),), False),  # on the circle: not in the open disc
        ((F(-1),), False),
        ((F(999, 1000), F(-999, 1000), F(0)), True),
        ((F(1001, 1000),), False),
        ((F(1, 3), F(1, 3), F(1, 3), F(1, 3)), True),  # a repeated root
    ],
)
def test_real_roots_on_both_sides_of_the_circle(roots, schur):
    x = sp.Symbol("x")
    poly = sp.Poly(sp.prod([x - sp.Rational(r.numerator, r.denominator) for r in roots]), x)
    assert is_schur([F(int(c.p), int(c.q)) for c in reversed(poly.all_coeffs())]) is schur


def test_complex_pairs_exactly_on_and_just_inside_the_circle():
    assert not is_schur((F(1), F(0), F(1)))  # z^2 + 1: roots +-i on the circle
    assert is_schur((F(99, 100), F(0), F(1)))  # |z|^2 = 0.99
    assert not is_schur((F(101, 100), F(0), F(1)))
    # z^2 - z + 1: roots exp(+-i pi/3), on the circle although |c0| = |c2| is the only hint
    assert not is_schur((F(1), F(-1), F(1)))


def test_leading_zeros_are_dropped_and_the_zero_polynomial_is_refused():
    assert is_schur((F(1, 2), F(1), F(0)))  # z + 1/2
    with pytest.raises(ValueError):
        is_schur((F(0), F(0)))


@settings(max_examples=60, deadline=None)
@given(M=matrices(4), r=fractions(min_value=F(1, 10), max_value=3, max_denominator=10))
def test_eigenvalue_outside_a_radius(M, r):
    radius = max(abs(np.linalg.eigvals(np.array(M, dtype=float))))
    if abs(radius - float(r)) > 1e-6:
        assert has_eigenvalue_outside(tuple(map(tuple, M)), r) == (radius >= float(r))
