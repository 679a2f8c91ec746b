"""certify.engine.frozen_affine: the exact frozen Schur set of any affine family, against known answers."""

from __future__ import annotations

from fractions import Fraction as F

import numpy as np
import pytest
from _strategies import fractions
from hypothesis import example, given, settings
from hypothesis import strategies as st

from certify.engine.affine import AffineSystem
from certify.engine.frozen import frozen_interval
from certify.engine.frozen_affine import (
    RootInterval,
    _real_balls,
    _real_roots,
    determinant,
    frozen_set,
    guardian_polynomials,
    second_compound,
)
from certify.engine.system import SampledSystem


def diagonal(a0, a1) -> AffineSystem:
    n = len(a0)
    return AffineSystem(
        [[a0[i] if i == j else 0 for j in range(n)] for i in range(n)],
        [[a1[i] if i == j else 0 for j in range(n)] for i in range(n)],
    )


def ends(piece):
    lo, hi = piece
    return (None if lo is None else float(lo), None if hi is None else float(hi))


def test_scalar_family_is_the_interval_where_the_modulus_is_below_one():
    # a(rho) = 1/2 + rho/4: |a| < 1 iff -6 < rho < 2
    fs = frozen_set(AffineSystem([[F(1, 2)]], [[F(1, 4)]]))
    assert [ends(p) for p in fs.pieces] == [(-6.0, 2.0)]
    ((lo, hi),) = fs.pieces
    assert lo.lo == lo.hi == -6 and hi.lo == hi.hi == 2  # rational roots are found exactly


def test_block_diagonal_is_the_intersection_of_its_blocks():
    # blocks 1/2 + rho/4 (stable on (-6, 2)) and -rho/3 (stable on (-3, 3)): stable on (-3, 2)
    fs = frozen_set(diagonal([F(1, 2), F(0)], [F(1, 4), F(-1, 3)]))
    assert [ends(p) for p in fs.pieces] == [(-3.0, 2.0)]


def test_a_complex_pair_crossing_the_circle_is_found():
    # rho * R(theta) with cos = 3/5, sin = 4/5: eigenvalues rho e^(+-i theta), Schur iff |rho| < 1;
    # g_+ and g_- have no real root there, only the pair guardian det(C_2 - I) = rho^2 - 1 does
    fs = frozen_set(AffineSystem([[0, 0], [0, 0]], [[F(3, 5), F(-4, 5)], [F(4, 5), F(3, 5)]]))
    assert [ends(p) for p in fs.pieces] == [(-1.0, 1.0)]


def test_an_irrational_end_is_isolated_in_a_tight_rational_interval():
    # a(rho) = rho^2-free family: diag(rho, 0) + [[0, 1], [1/2, 0]] has eigenvalues (rho +- sqrt(rho^2 + 2))/2
    fs = frozen_set(AffineSystem([[0, 1], [F(1, 2), 0]], [[1, 0], [0, 0]]))
    for piece in fs.pieces:
        for end in piece:
            if end is not None:
                assert end.hi - end.lo <= F(1, 10**12)
    # numerically: Schur iff |rho| < 1/2 (the larger root reaches 1 at rho = 1/2)
    assert [ends(p) for p in fs.pieces] == [(-0.5, 0.5)]


def test_a_guardian_that_vanishes_identically_means_never_schur():
    fs = frozen_set(AffineSystem([[1, 0], [0, 0]], [[0, 0], [0, 1]]))  # eigenvalue 1 for every rho
    assert fs.never and fs.pieces == ()


def test_the_paper_family_matches_the_closed_form_jury_interval():
    system = SampledSystem("10", "100", "1e-4")
    general = frozen_set(system.affine())
    closed = frozen_interval(system)
    piece = general.piece_containing(F(1))
    assert piece is not None
    lo, hi = piece
    assert float(lo) == pytest.approx(0.0, abs=1e-12) and abs(float(hi) - closed.upper_float) < 1e-9
    assert hi.lo <= F(1009, 10) <= hi.hi  # 1 + (1 - Tc k1)/(Tc k2) = 100.9 exactly


def test_determinant_and_second_compound_on_known_matrices():
    M = ((F(2), F(1), F(0)), (F(0), F(3), F(1)), (F(1), F(0), F(1)))
    assert determinant([list(r) for r in M]) == 7
    C2 = second_compound(M)
    # eigenvalues of C_2 are the pairwise products: its determinant is det(M)^(n - 1) = 49
    assert determinant(C2) == 49


@settings(max_examples=30, deadline=None)
@given(
    a0=st.lists(fractions(-2, 2, max_denominator=5), min_size=1, max_size=4),
    a1=st.lists(fractions(-2, 2, max_denominator=5), min_size=1, max_size=4),
    probe=fractions(-10, 10, max_denominator=97),
)
@example(  # four states whose float-converted coefficients have 17-digit numerators: sympy's isolation took minutes
    a0=[F(1), F(2, 3), F(-1), F(1)], a1=[F(2), F(1, 4), F(3, 2), F(-1, 2)], probe=F(1, 2)
)
def test_membership_agrees_with_float_eigenvalues(a0, a1, probe):
    n = min(len(a0), len(a1))
    # a random dense family, made by a rational similarity of a diagonal one (known eigenvalues a0 + rho a1)
    T = [[F(int(i == j) + (1 if j == i + 1 else 0)) for j in range(n)] for i in range(n)]  # unit upper bidiagonal
    T_inv = np.linalg.inv(np.array(T, dtype=float)).round().astype(int).tolist()
    D0, D1 = (np.diag([float(x) for x in v[:n]]) for v in (a0, a1))
    system = AffineSystem(
        (np.array(T, dtype=float) @ D0 @ np.array(T_inv, dtype=float)).tolist(),
        (np.array(T, dtype=float) @ D1 @ np.array(T_inv, dtype=float)).tolist(),
    )
    radius = max(abs(float(x) + float(probe) * float(y)) for x, y in zip(a0[:n], a1[:n]))
    if abs(radius - 1) > 1e-9:
        assert (frozen_set(system).piece_containing(probe) is not None) == (radius < 1)


def _sympy_real_roots(polys):
    """The independent reference: sympy's exact real roots (CRootOf) of the product, distinct and sorted."""
    import sympy as sp

    x = sp.Symbol("x")
    product = sp.Integer(1)
    for coeffs in polys:
        product *= sum(sp.Rational(c.numerator, c.denominator) * x**k for k, c in enumerate(coeffs))
    return sorted(set(sp.Poly(product, x).real_roots()), key=lambda r: sp.N(r, 50))


@settings(max_examples=30, deadline=None)
@given(
    polys=st.lists(
        st.lists(fractions(-9, 9, max_denominator=6), min_size=2, max_size=6).filter(lambda c: c[-1] != 0),
        min_size=1,
        max_size=3,
    ),
    shared=st.sampled_from([None, F(4, 3), F(0), F(-1, 7)]),
)
def test_real_roots_are_sympys_each_in_its_own_narrow_interval(polys, shared):
    """FLINT's isolation (:func:`_real_roots`) against sympy's exact real roots: the same distinct roots, each inside
    its own interval (exact when rational), the intervals sorted, disjoint and narrower than the width."""
    import sympy as sp

    polys = [tuple(p) for p in polys] + ([] if shared is None else [(-shared, F(1)), (-shared, F(1))])
    width = F(1, 10**12)
    found = _real_roots(tuple(polys), width)
    truth = _sympy_real_roots(polys)
    assert len(found) == len(truth)
    for interval, root in zip(found, truth):
        if root.is_Rational:
            assert interval.lo == interval.hi == F(int(root.p), int(root.q))
        else:
            assert sp.Rational(interval.lo.numerator, interval.lo.denominator) < root
            assert root < sp.Rational(interval.hi.numerator, interval.hi.denominator)
        assert interval.hi - interval.lo < width
    assert all(left.hi < right.lo for left, right in zip(found, found[1:]))


def test_roots_of_different_factors_a_hair_apart_get_disjoint_intervals():
    # x - 4/3 and x^2 - (4/3 + 10^-30)^2: roots 10^-30 apart, from a linear and a quadratic factor
    r = F(4, 3) + F(1, 10**30)
    roots = _real_roots(((F(-4, 3), F(1)), (-r * r, F(0), F(1))), F(1, 10**12))
    assert [float(x) for x in roots] == pytest.approx([-4 / 3, 4 / 3, 4 / 3])
    assert roots[1] == RootInterval(F(4, 3), F(4, 3)) and F(4, 3) < roots[2].lo <= r <= roots[2].hi


def _significant_digits(x: F) -> int | None:
    """Significant decimal digits of x if x is a finite decimal, else None."""
    for k in range(60):
        if (x * 10**k).denominator == 1:
            n = abs((x * 10**k).numerator)
            return len(str(n).rstrip("0")) if n else 0
    return None


def test_isolating_intervals_are_short_decimals_that_still_isolate():
    """The README's 4-state family: the Arb ends (binary fractions with 20-digit numerators) are widened to short
    decimals, each interval still narrower than the width and disjoint from its neighbours."""
    A0 = [["3/10", "-2/5", "0", "0"], ["2/5", "3/10", "0", "0"], ["0", "0", "0.65", "0.65"], ["0", "0", "0", "0.65"]]
    A1 = [["3/20", "-1/5", "0", "0"], ["1/5", "3/20", "0", "0"], ["0", "0", "0", "-0.65"], ["0", "0", "0.65", "0"]]
    boundary = frozen_set(AffineSystem(A0, A1)).boundary
    assert [float(r) for r in boundary] == pytest.approx([-6, -0.77156, 1.77156, 2], abs=1e-5)
    for root in boundary:
        assert root.hi - root.lo < F(1, 10**12)
        digits = [_significant_digits(x) for x in (root.lo, root.hi)]
        assert all(d is not None and d <= 15 for d in digits), (root, digits)
    assert all(left.hi < right.lo for left, right in zip(boundary, boundary[1:]))


class _WrongBalls:
    """An integer polynomial whose root isolation returns a ball beside its root (x^2 - 2: a ball around 1.5)."""

    def __init__(self):
        from flint import fmpz_poly

        self.poly = fmpz_poly([-2, 0, 1])

    def complex_roots(self):
        from flint import acb, arb

        return [(acb(arb("1.5 +/- 0.01")), 1)]

    def __call__(self, x):
        return self.poly(x)


def test_a_root_ball_without_a_sign_change_is_refused():
    with pytest.raises(ArithmeticError, match="does not bracket a sign change"):
        _real_balls(_WrongBalls(), 64)


def test_guardian_degrees():
    system = diagonal([F(1, 2)] * 4, [F(1, 3)] * 4)
    plus, minus, pair = guardian_polynomials(system)
    assert (len(plus) - 1, len(minus) - 1, len(pair) - 1) == (4, 4, 12)
