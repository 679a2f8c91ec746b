"""Properties of rate-bounded certificates (hypothesis): the affine-in-rho' reduction (ratewindow) and the
completeness of the pieces, the engine's matrices against the derivations (ratedecrease), the solver's
Tc-scaled maps against the exact condition, Sturm against sympy, soundness of the interval positivity,
the quadratic lift for Tc down to 1e-6 and any delta, and the slew bound (rateslew)."""

from __future__ import annotations

from fractions import Fraction as F
from functools import lru_cache

import numpy as np
import pytest
import sympy as sp
from _strategies import fractions
from certify.derivations import Derivation, get
from certify.derivations import rate as rate_derivation
from certify.derivations.symbols import Tc as Tc_symbol
from certify.derivations.symbols import k1 as k1_symbol
from certify.derivations.symbols import k2 as k2_symbol
from certify.derivations.symbols import rho as rho_symbol
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from certify.codegen import to_function
from certify.engine.decide import certify_interval
from certify.engine.linalg import is_positive_definite, matmul, transpose
from certify.engine.lmi import SCALING, to_original
from certify.engine.rate.certificate import RateCertificate
from certify.engine.rate.check import check_rate_certificate
from certify.engine.rate.decrease import decrease_at, decrease_matrix
from certify.engine.rate.definite import positive_definite_on
from certify.engine.rate.parametrisation import Parametrisation, from_affine, uniform_grid
from certify.engine.rate.pieces import decrease_pieces
from certify.engine.rate.polynomial import evaluate_matrix, poly
from certify.engine.rate.roots import positive_on
from certify.engine.rate.slew import exact_supremum, rate_bound
from certify.engine.rate.solve import piece_maps, vertex_maps
from certify.engine.system import SampledSystem
from certify.verdict import Verdict

FAST = settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
SLOW = settings(max_examples=6, deadline=None, suppress_health_check=[HealthCheck.too_slow])

small = fractions(min_value=-5, max_value=5, max_denominator=20)
positive_small = fractions(min_value=F(1, 1000), max_value=3, max_denominator=1000)
periods = st.sampled_from(["1e-3", "3e-4", "1e-4", "1e-5", "1e-6"])


@st.composite
def symmetric(draw, diagonal_floor=F(0)):
    a, b, c = (draw(small) for _ in range(3))
    d, e, f = (draw(small) for _ in range(3))
    # diagonally dominant: positive definite when diagonal_floor > 0
    s = abs(a) + abs(b) + abs(c)
    return (
        (s + diagonal_floor + abs(d), a, b),
        (a, s + diagonal_floor + abs(e), c),
        (b, c, s + diagonal_floor + abs(f)),
    )


@st.composite
def rate_setting(draw):
    """(system, rho, delta, parametrisation): rho near the ends of the frozen interval, small or large delta."""
    system = SampledSystem("10", "100", draw(periods))
    limit = 1 + (1 - system.Tc * 10) / (system.Tc * 100)
    lo = draw(st.sampled_from([F(1, 10), F(1, 100), limit / 3]))
    hi = limit * draw(st.sampled_from([F(1, 2), F(9, 10), F(999, 1000), F(1)]))
    assume(lo < hi)
    cells = draw(st.integers(1, 4))
    delta = (hi - lo) * draw(st.sampled_from([F(0), F(1, 10**6), F(1, 1000), F(1, 7), F(1, 2), F(1), F(3)]))
    grid = uniform_grid(lo, hi, cells)
    vertices = tuple(draw(symmetric(F(1, 10))) for _ in grid)
    return system, (lo, hi), delta, Parametrisation(grid, vertices)


# ---------------------------------------------------------------------------------------------- (ratewindow)
def _reduced_points(rho, delta, grid, r):
    """E(r): the ends of the window and the grid points in it."""
    lo, hi = max(rho[0], r - delta), min(rho[1], r + delta)
    return sorted({lo, hi, *(g for g in grid if lo <= g <= hi)})


@FAST
@given(rate_setting(), fractions(0, 1, max_denominator=97), fractions(0, 1, max_denominator=89))
def test_every_admissible_pair_is_a_convex_combination_of_checked_pairs(setting, u, v):
    system, rho, delta, param = setting
    r = rho[0] + (rho[1] - rho[0]) * u
    points = _reduced_points(rho, delta, param.grid, r)
    r_next = points[0] + (points[-1] - points[0]) * v  # any rho' of the window
    left = max(p for p in points if p <= r_next)
    right = min(p for p in points if p >= r_next)
    M = decrease_at(system, param, r, r_next)
    if left != right:  # affine in rho' between consecutive points of E(r): an exact convex combination
        lam = (right - r_next) / (right - left)
        ML, MR = decrease_at(system, param, r, left), decrease_at(system, param, r, right)
        assert tuple(tuple(lam * a + (1 - lam) * b for a, b in zip(x, y)) for x, y in zip(ML, MR)) == M
    # completeness: every point of E(r) is the successor of r on some piece that holds r
    pieces = decrease_pieces(rho, delta, param.grid)
    for e in points:
        assert any(p.lo <= r <= p.hi and p.successor(r) == e for p in pieces), (r, e)


@FAST
@given(rate_setting(), fractions(0, 1, max_denominator=50))
def test_the_piece_polynomial_is_the_pointwise_condition(setting, u):
    system, rho, delta, param = setting
    for piece in decrease_pieces(rho, delta, param.grid)[:6]:
        r = piece.lo + (piece.hi - piece.lo) * u
        assert evaluate_matrix(decrease_matrix(system, param, piece), r) == decrease_at(
            system, param, r, piece.successor(r)
        )


# ---------------------------------------------------------------------------------------------- engine against the derivation
S = tuple(tuple(F(x) for x in row) for row in SCALING)


@lru_cache(maxsize=1)
def derived_scaled_decrease():
    """The derived (ratedecrease) matrix compiled to exact Python (certify.codegen: Fractions in, Fractions out)."""
    args = (
        Tc_symbol,
        k1_symbol,
        k2_symbol,
        rho_symbol,
        rate_derivation.rho_next,
        *rate_derivation.Q0,
        *rate_derivation.Q1,
    )
    return to_function(tuple(rate_derivation.rate_decrease().result), args, "scaled_decrease")


@FAST
@given(st.sampled_from(["1e-3", "1e-4", "1e-6"]), symmetric(F(1)), symmetric(), positive_small, positive_small)
def test_the_exact_condition_is_the_derived_scaled_decrease(Tc, Q0, Q1, r, r_next):
    """(ratedecrease): S^-T M(rho, rho') S^-1 / Tc (engine, xi) = the derived expression in eta."""
    system = SampledSystem("10", "100", Tc)
    param = from_affine(to_original(Q0), to_original(Q1), (F(1, 100), F(4)))
    r, r_next = r + F(1, 100), r_next + F(1, 100)  # inside [1/100, 4]
    scaled = matmul(transpose(S), matmul(decrease_at(system, param, r, r_next), S))  # S^-1 = S
    flat = [x for row in Q0 for x in row] + [x for row in Q1 for x in row]
    derived = derived_scaled_decrease()(system.Tc, system.k1, system.k2, r, r_next, *flat)
    assert tuple(x / system.Tc for row in scaled for x in row) == tuple(derived)


@FAST
@given(rate_setting(), fractions(0, 1, max_denominator=31))
def test_the_solver_maps_are_the_tc_scaled_condition(setting, u):
    """The solver's cubic in s (piece_maps, floats) against the exact condition in eta divided by Tc."""
    system, rho, delta, param = setting
    maps = vertex_maps(system)
    eta_vertices = [
        np.array([[float(x) for x in row] for row in matmul(transpose(S), matmul(V, S))]) for V in param.vertices
    ]
    for piece in decrease_pieces(rho, delta, param.grid)[:4]:
        coefficients = piece_maps(system, param.grid, piece, maps)
        s = float(u)
        vec = sum(
            s**m * sum(K @ eta_vertices[j].reshape(9, order="F") for j, K in c.items())
            for m, c in enumerate(coefficients)
            if c
        )
        r = piece.lo + (piece.hi - piece.lo) * u
        exact = matmul(transpose(S), matmul(decrease_at(system, param, r, piece.successor(r)), S))
        expected = np.array([[float(x / system.Tc) for x in row] for row in exact])
        got = vec.reshape(3, 3, order="F")
        assert np.allclose((got + got.T) / 2, expected, rtol=1e-6, atol=1e-6 * max(1.0, np.abs(expected).max()))


# ---------------------------------------------------------------------------------------------- Sturm and interval positivity
polynomials = st.lists(fractions(min_value=-50, max_value=50, max_denominator=9), min_size=1, max_size=10)


@FAST
@given(polynomials, fractions(-10, 10, max_denominator=7), fractions(0, 10, max_denominator=5))
def test_positive_on_agrees_with_sympy(coefficients, a, width):
    p, b = poly(coefficients), a + width
    assume(p)
    x = sp.Symbol("x")
    P = sp.Poly([sp.Rational(c.numerator, c.denominator) for c in reversed(p)], x)
    expected = P.eval(sp.Rational(a.numerator, a.denominator)) > 0 and (P.degree() == 0 or P.count_roots(a, b) == 0)
    assert positive_on(p, a, b) is bool(expected)


@FAST
@given(
    st.lists(polynomials, min_size=6, max_size=6),
    fractions(-3, 3, max_denominator=7),
    fractions(0, 4, max_denominator=5),
)
def test_interval_positivity_is_sound(entries, a, width):
    b = a + width
    p = [poly(c) for c in entries]
    M = ((p[0], p[1], p[2]), (p[1], p[3], p[4]), (p[2], p[4], p[5]))
    if positive_definite_on(M, a, b):
        for k in range(21):
            assert is_positive_definite(evaluate_matrix(M, a + (b - a) * F(k, 20)))


# ---------------------------------------------------------------------------------------------- small Tc, any delta
@SLOW
@given(
    periods, st.sampled_from([F(1, 2), F(9, 10), F(1)]), st.sampled_from([F(0), F(1, 10**6), F(1, 3), F(1), F(10**6)])
)
def test_a_quadratic_certificate_lifts_for_any_delta_down_to_tc_1e6(Tc, position, delta_fraction):
    system = SampledSystem("10", "100", Tc)
    quadratic_end = F(6648, 100) * F(1, 10**4) / system.Tc  # ~ the quadratic end scales like 1/Tc
    hi = F(1, 10) + (quadratic_end * F(9, 10) - F(1, 10)) * position
    quadratic = certify_interval(system, "0.1", hi)
    assume(quadratic.verdict is Verdict.CERTIFIED)
    P = quadratic.certificate.P
    zero = tuple(tuple(F(0) for _ in row) for row in P)
    delta = (hi - F(1, 10)) * delta_fraction
    assert check_rate_certificate(RateCertificate(system, (F(1, 10), hi), delta, "affine", (P, zero))).valid


# ---------------------------------------------------------------------------------------------- (rateslew)
@FAST
@given(
    fractions(F(1, 100), 2, max_denominator=100),
    fractions(0, 3, max_denominator=100),
    fractions(0, 1000, max_denominator=10),
    fractions(F(1, 10), 3, max_denominator=10),
    fractions(0, 20, max_denominator=10),
    fractions(0, 1, max_denominator=100),
    periods,
)
def test_the_slew_bound(a_min, a_span, a_rate, alpha_L, alpha_span, slew, Tc):
    alpha_span = alpha_span + F(1, 10)
    bound = rate_bound(Tc, [a_min, a_min + a_span], a_rate, [alpha_L, alpha_L + alpha_span], slew)
    a_max, alpha_U, step = a_min + a_span, alpha_L + alpha_span, bound.a_step
    assert step == F(Tc) * a_rate and bound.simple_bound == step * alpha_U + a_max * slew
    assert bound.delta <= bound.simple_bound
    if a_span >= step and alpha_span >= slew:
        assert bound.delta == step * alpha_U + a_max * slew - step * slew  # the closed form of the supremum
    # attained or exceeded by no admissible pair: random pairs stay below
    for t in (F(0), F(1, 3), F(1)):
        a0 = a_min + (a_span - min(a_span, step)) * t
        a1 = a0 + min(a_span, step)
        b0 = alpha_L + (alpha_span - min(alpha_span, slew)) * t
        b1 = b0 + min(alpha_span, slew)
        assert abs(a1 * b1 - a0 * b0) <= bound.delta


def test_the_slew_bound_for_the_paper_domain():
    # a in [0.1, 0.9] at |da/dt| <= 100 1/s (audits/paper.toml), clip (0.5, 12), slew 0.01 per sample, Tc = 1e-4
    bound = rate_bound("1e-4", ["0.1", "0.9"], "100", ["0.5", "12"], "0.01")
    assert bound.simple_bound == F(129, 1000) and bound.delta == F(1289, 10000)
    assert rate_bound("1e-4", ["0.1", "0.9"], "100", ["0.5", "12"], "0").delta == F(12, 100)  # Tc a_rate alpha_U
    assert exact_supremum((F(1), F(1)), F(0), (F(1), F(2)), F(1, 2)) == F(1, 2)  # a known: a_max s


def test_derived_slew_bound_is_the_engine_formula():
    d = rate_derivation.rate_slew()
    assert d.holds() and d.relation == "<="
    value = d.result.subs(
        {
            rate_derivation.a_rate: 100,
            rate_derivation.alpha_U: 12,
            rate_derivation.a_max: sp.Rational(9, 10),
            rate_derivation.slew: sp.Rational(1, 100),
            Tc_symbol: sp.Rational(1, 10**4),
        }
    )
    assert value == sp.Rational(129, 1000)


@pytest.mark.parametrize("label", ["ratedecrease", "ratewindow", "ratepivots", "rateslew"])
def test_the_rate_derivations_are_computed_not_typed(label):
    d = get(label)
    off = sp.Symbol("perturbation", positive=True)
    paper = d.paper + off * sp.ones(*d.paper.shape) if isinstance(d.paper, sp.MatrixBase) else d.paper + off
    assert (
        d.holds()
        and not Derivation(
            d.label, d.title, d.assumptions, d.steps, d.lhs, d.result, paper, d.notes, d.relation
        ).holds()
    )
