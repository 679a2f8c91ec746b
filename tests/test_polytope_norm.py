"""The polytope-norm building blocks: real algebraic numbers, exact arithmetic in Q(lambda), the invariance checker.

Every expected value below is derived by hand in its comment (or by an independent exact computation in the
test), never copied from the code's output.
"""

from __future__ import annotations

import math
from fractions import Fraction

import pytest
from _strategies import fractions
from hypothesis import given, settings
from hypothesis import strategies as st

from certify.engine.polytope.algebraic import RealAlgebraic, is_irreducible, polynomial_text
from certify.engine.polytope.field import NumberField
from certify.engine.polytope.growth import GrowthLimits, grow_invariant_polytope
from certify.engine.polytope.norm import InvarianceCheck, PolytopeNorm, check_invariance, spans
from certify.engine.witness.ball_product import lower_end, upper_end

F = Fraction
SQRT2 = RealAlgebraic((F(-2), F(0), F(1)), F(1), F(2))  # x^2 - 2: one root in (1, 2)
GOLDEN = RealAlgebraic((F(-1), F(-1), F(1)), F(1), F(2))  # x^2 - x - 1: (1 + sqrt 5)/2 = 1.618...
ONE = RealAlgebraic((F(-1), F(1)), F(0), F(2))  # x - 1: lambda = 1, every element rational


def test_polynomial_text_and_irreducibility():
    assert polynomial_text((F(-36), F(0), F(-13), F(0), F(1))) == "x^4 - 13*x^2 - 36"
    assert polynomial_text((F(4, 5), F(-2), F(1))) == "x^2 - 2*x + 4/5"
    assert is_irreducible(SQRT2.polynomial) and not is_irreducible((F(2), F(-3), F(1)))  # (x - 1)(x - 2)


# ------------------------------------------------------------------------------------------------ algebraic numbers
def test_a_valid_isolation_and_its_refinement_contain_the_root():
    assert SQRT2.problems() == []
    for steps in (0, 1, 10, 80):
        lo, hi = SQRT2.interval(steps)
        assert lo * lo < 2 < hi * hi and hi - lo == F(1, 2**steps)  # sqrt 2 strictly inside, width halves each step
    lo, hi = SQRT2.enclosure(25)
    assert hi - lo <= F(2, 10**25) and lo * lo < 2 < hi * hi


def test_a_rational_root_hit_by_a_midpoint_is_found_exactly():
    root = RealAlgebraic((F(-3, 2), F(1)), F(1), F(2))  # x - 3/2: the first midpoint is the root
    assert root.problems() == [] and root.interval(5) == (F(3, 2), F(3, 2))


@pytest.mark.parametrize(
    "root, message",
    [
        (RealAlgebraic((F(-2), F(0), F(3)), F(0), F(1)), "the polynomial must be monic, its leading coefficient is 3"),
        (RealAlgebraic((F(3),), F(1), F(2)), "the polynomial must have degree 1 to 64, got 0"),
        (
            RealAlgebraic((F(-2),) + (F(0),) * 64 + (F(1),), F(1), F(2)),
            "the polynomial must have degree 1 to 64, got 65",
        ),
        (
            RealAlgebraic((F(-2), F(0), F(1)), F(2), F(1)),
            "the isolating interval must satisfy 0 <= low < high, got (2, 1)",
        ),
        (
            RealAlgebraic((F(-2), F(0), F(1)), F(1), F(1)),
            "the isolating interval must satisfy 0 <= low < high, got (1, 1)",
        ),
        (
            RealAlgebraic((F(-2), F(0), F(1)), F(-2), F(-1)),
            "the isolating interval must satisfy 0 <= low < high, got (-2, -1)",
        ),
        (RealAlgebraic((F(-1), F(1)), F(1), F(2)), "the polynomial vanishes at an end of the isolating interval"),
        (
            RealAlgebraic((F(-2), F(0), F(1)), F(2), F(3)),
            "the polynomial has the same sign at both ends of the isolating interval",
        ),
        # (x - 1)(x - 2)(x - 3) changes sign over (1/2, 7/2) but has three roots there
        (
            RealAlgebraic((F(-6), F(11), F(-6), F(1)), F(1, 2), F(7, 2)),
            "the polynomial has 3 distinct roots in the isolating interval, not exactly one",
        ),
    ],
)
def test_isolation_problems_are_named(root, message):
    assert root.problems() == [message]


def test_the_largest_degree_is_accepted():
    root = RealAlgebraic((F(-2),) + (F(0),) * 63 + (F(1),), F(1), F(2))  # x^64 - 2: 2^(1/64) = 1.0109...
    assert root.degree == 64 and root.problems() == []


def test_the_enclosure_takes_the_first_multiple_of_16_bisections_within_its_width():
    """Widths after s bisections are (high - low) / 2^s; the enclosure stops at the first s in 0, 16, 32, ...
    with width <= 10^-digits max(1, high).  sqrt 2 in (1, 2), digits 5: 2^-16 <= 2e-5 (and 2^0 is not);
    sqrt(1/2) in (0, 1), digits 5: 2^-16 = 1.5e-5 > 1e-5, so 2^-32."""
    lo, hi = SQRT2.enclosure(5)
    assert hi - lo == F(1, 2**16) and lo * lo < 2 < hi * hi
    half = RealAlgebraic((F(-1, 2), F(0), F(1)), F(0), F(1))
    lo, hi = half.enclosure(5)
    assert hi - lo == F(1, 2**32) and 2 * lo * lo < 1 < 2 * hi * hi
    assert half.enclosure(0) == (F(0), F(1))  # width 1 <= 10^0: no bisection at all (the bound is inclusive)


@settings(max_examples=40, deadline=None)
@given(
    fractions(min_value=F(1, 1000), max_value=50, max_denominator=10**6),
    fractions(min_value=F(1, 10**12), max_value=10, max_denominator=10**12),
    fractions(min_value=F(1, 10**12), max_value=10, max_denominator=10**12),
)
def test_the_middle_of_three_close_roots_is_isolated_and_refined(r2, gap_low, gap_high):
    """q = (x - r1)(x - r2)(x - r3) with neighbours as close as 1e-12: the interval between them isolates r2."""
    r1, r3 = r2 - gap_low, r2 + gap_high
    c = [-r1 * r2 * r3, r1 * r2 + r1 * r3 + r2 * r3, -(r1 + r2 + r3), F(1)]
    root = RealAlgebraic(tuple(c), max(r2 - gap_low / 2, F(0)), r2 + gap_high / 2)  # r1 and r3 outside
    assert root.problems() == []
    lo, hi = root.interval(40)
    assert lo <= r2 <= hi


# ------------------------------------------------------------------------------------------------ the number field
def test_arithmetic_modulo_the_polynomial():
    K = NumberField(SQRT2)
    x = K.generator
    assert K.mul(x, x) == K.rational(2)  # sqrt 2 * sqrt 2 = 2
    assert K.inverse(x) == (F(0), F(1, 2))  # 1 / sqrt 2 = sqrt 2 / 2
    assert K.power(x, 5) == (F(0), F(4))  # sqrt 2^5 = 4 sqrt 2
    assert K.inverse(K.zero) is None
    G = NumberField(GOLDEN)
    phi = G.generator
    assert G.mul(phi, phi) == G.add(phi, G.one)  # phi^2 = phi + 1


def test_signs_that_floats_cannot_see_are_decided_by_refinement():
    K = NumberField(SQRT2)
    # 665857/470832 is a continued-fraction convergent of sqrt 2 from above: 1.6e-12 above it
    assert K.sign(K.sub(K.generator, K.rational(F(665857, 470832)))) == -1
    # convergents p/q of sqrt 2 alternate sides (p^2 - 2 q^2 = +-1) and lie within 1/(2 sqrt 2 q^2) of it: from
    # q = 10^12 on that is far below a float's resolution, so no float (and no fixed precision) gets them all
    p, q, checked = 1, 1, 0
    while q < 10**40:
        p, q = p + 2 * q, p + q
        if q > 10**12:
            expected = 1 if p * p - 2 * q * q < 0 else -1  # sqrt 2 - p/q > 0 iff p^2 < 2 q^2
            assert K.sign(K.sub(K.generator, K.rational(F(p, q)))) == expected
            checked += 1
    assert checked > 20 and math.sqrt(2) - p / q == 0.0  # in floats the last difference is exactly 0
    assert K.sign(K.zero) == 0 and K.sign(K.rational(F(-1, 3))) == -1


def test_an_element_zero_at_lambda_of_a_reducible_modulus_is_undecided_never_guessed():
    K = NumberField(RealAlgebraic((F(2), F(-3), F(1)), F(3, 2), F(3)))  # (x - 1)(x - 2), lambda = 2
    vanishing = K.sub(K.generator, K.rational(2))  # the polynomial x - 2 is not 0, its value at lambda is
    assert not K.is_zero(vanishing) and K.sign(vanishing) is None
    assert K.inverse(vanishing) is None  # it shares the factor x - 2 with q


def test_a_ball_that_is_exactly_zero_decides_no_sign():
    """q = (x - 1)(x - 2) on (3/2, 5/2): the first midpoint is the root 2 itself, so lambda's ball is the point 2
    and the ball of x - 2 is exactly 0: 'certainly >= 0' holds, 'certainly > 0' does not; the sign stays
    undecided (the value is 0 although the polynomial is not)."""
    K = NumberField(RealAlgebraic((F(2), F(-3), F(1)), F(3, 2), F(5, 2)))
    assert K.root.interval(1) == (F(2), F(2))
    assert K.sign(K.sub(K.generator, K.rational(2))) is None
    assert K.sign(K.sub(K.generator, K.rational(1))) == 1 and K.sign(K.sub(K.rational(1), K.generator)) == -1


small = st.integers(-20, 20)


@settings(max_examples=60, deadline=None)
@given(small, small, small, small)
def test_field_products_and_inverses_agree_with_real_arithmetic(a0, a1, b0, b1):
    K = NumberField(SQRT2)
    a, b = K.element([a0, a1]), K.element([b0, b1])
    r = math.sqrt(2)
    product = K.mul(a, b)
    assert K.mul(a, b) == K.mul(b, a)
    assert math.isclose(K.to_float(product), (a0 + a1 * r) * (b0 + b1 * r), rel_tol=1e-12, abs_tol=1e-9)
    if a0 or a1:  # every nonzero element of Q(sqrt 2) is invertible
        assert K.mul(a, K.inverse(a)) == K.one
        assert K.sign(a) == (1 if a0 + a1 * r > 0 else -1)


# ------------------------------------------------------------------------------------------------ the invariance check
def _norm(field, vertices, basis=None):
    vs = tuple(tuple(field.rational(x) for x in v) for v in vertices)
    return PolytopeNorm(field, vs, tuple(range(len(vs[0]))) if basis is None else basis)


def _terms(field, pairs):
    return tuple((k, field.rational(c)) for k, c in pairs)


ANDO_SHIH = ([[1, 0], [1, 0]], [[0, 1], [0, -1]])  # JSR 1 (Ando & Shih 1998)


def _ando_shih(field):
    """V = {(1, 1), (1, -1)}: A0 maps both to v0, A1 maps v0 to v1 and v1 to -v1 (by hand)."""
    norm = _norm(field, [(1, 1), (1, -1)])
    coefficients = (
        (_terms(field, [(0, 1)]), _terms(field, [(0, 1)])),
        (_terms(field, [(1, 1)]), _terms(field, [(1, -1)])),
    )
    return norm, coefficients


def _matrices(rows):
    return tuple(tuple(tuple(F(x) for x in r) for r in A) for A in rows)


def test_the_ando_shih_polytope_is_invariant_and_every_image_is_on_its_boundary():
    K = NumberField(ONE)
    norm, coefficients = _ando_shih(K)
    check = check_invariance(_matrices(ANDO_SHIH), K.one, norm, coefficients)
    assert check.valid and check.pairs == 4 and check.tight == 4  # every image is +-(a vertex): sum |c| = 1


def test_a_wrong_identity_at_the_last_matrix_is_caught():
    K = NumberField(ONE)
    norm, (first, _) = _ando_shih(K)
    wrong = (first, (_terms(K, [(0, 1)]), _terms(K, [(1, -1)])))  # claims A1 v0 = v0; it is v1
    check = check_invariance(_matrices(ANDO_SHIH), K.one, norm, wrong)
    assert not check.valid and check.reasons == ("matrix 1, vertex 0: A_i v_j != c * sum_k c_ijk v_k",)


def test_a_wrong_identity_at_the_last_vertex_is_caught():
    K = NumberField(ONE)
    norm, (first, second) = _ando_shih(K)
    wrong = (first, (second[0], _terms(K, [(1, 1)])))  # claims A1 v1 = v1; it is -v1
    check = check_invariance(_matrices(ANDO_SHIH), K.one, norm, wrong)
    assert not check.valid and check.reasons == ("matrix 1, vertex 1: A_i v_j != c * sum_k c_ijk v_k",)


def test_a_sum_a_hair_above_one_is_invalid():
    """A1 e1 = (1 + 10^-30) e1: the coefficient 1 + 10^-30 exceeds 1 by far less than any float epsilon."""
    K = NumberField(ONE)
    hair = 1 + F(1, 10**30)
    matrices = _matrices(([[1, 0], [0, 1]], [[hair, 0], [0, 1]]))
    norm = _norm(K, [(1, 0), (0, 1)])
    coefficients = (
        (_terms(K, [(0, 1)]), _terms(K, [(1, 1)])),
        (_terms(K, [(0, hair)]), _terms(K, [(1, 1)])),
    )
    check = check_invariance(matrices, K.one, norm, coefficients)
    assert not check.valid and check.reasons == ("matrix 1, vertex 0: sum_k |c_ijk| > 1",)
    exact_one = (coefficients[0], (_terms(K, [(0, 1)]), _terms(K, [(1, 1)])))  # on the boundary: valid
    assert check_invariance(_matrices(([[1, 0], [0, 1]],) * 2), K.one, norm, exact_one).valid


def test_negative_coefficients_count_by_their_absolute_value():
    """A1 e1 = e1 - e2/2: the signed sum is 1/2, the sum of |c| is 3/2 > 1 (A1 is a shear: no invariant norm)."""
    K = NumberField(ONE)
    matrices = _matrices(([[1, 0], [0, 1]], [[1, 0], [F(-1, 2), 1]]))
    norm = _norm(K, [(1, 0), (0, 1)])
    identity = (_terms(K, [(0, 1)]), _terms(K, [(1, 1)]))
    coefficients = (identity, (_terms(K, [(0, 1), (1, F(-1, 2))]), _terms(K, [(1, 1)])))
    check = check_invariance(matrices, K.one, norm, coefficients)
    assert not check.valid and check.reasons == ("matrix 1, vertex 0: sum_k |c_ijk| > 1",)


def test_irrational_coefficients_and_factor():
    """{B}, B = [[0, 1], [1, 1]], V = {e1, e2}: B e1 = e2 = c (e2 / c) and B e2 = e1 + e2 = c (e1 / c + e2 / c).

    The worst sum of |coefficients| is 2 / c: 2 / phi^2 = 0.76 <= 1 for c = phi + 1 = phi^2 (valid), but
    2 / phi = 1.24 > 1 for c = phi (invalid; the 1-norm of B is 2 > phi).
    """
    K = NumberField(GOLDEN)
    phi = K.generator
    matrices = _matrices(([[0, 1], [1, 1]],))
    norm = PolytopeNorm(K, ((K.one, K.zero), (K.zero, K.one)), (0, 1))
    for factor, valid in ((K.add(phi, K.one), True), (phi, False)):
        inv = K.inverse(factor)
        coefficients = (((1, inv),), ((0, inv), (1, inv)))
        check = check_invariance(matrices, factor, norm, (coefficients,))
        assert check.valid is valid, check.reasons


def test_the_vertices_must_span_and_the_factor_must_be_positive():
    K = NumberField(ONE)
    matrices = _matrices(([[1, 0], [0, 0]],))
    flat = _norm(K, [(1, 0), (2, 0)], basis=(0, 1))  # both on the first axis: no norm on R^2
    coefficients = ((_terms(K, [(0, 1)]), _terms(K, [(1, 1)])),)
    assert "do not span" in check_invariance(matrices, K.one, flat, coefficients).reasons[0]
    norm = _norm(K, [(1, 0), (0, 1)])
    ok = ((_terms(K, [(0, 1)]), ()),)  # A e2 = 0: the empty combination
    assert check_invariance(matrices, K.one, norm, ok).valid
    assert check_invariance(matrices, K.zero, norm, ok).reasons[0] == "the factor c must be proved > 0"
    for basis in ((0, 0), (0, 2), (0,)):  # a repeated index, an index one past the last vertex, too few
        check = check_invariance(matrices, K.one, _norm(K, [(1, 0), (0, 1)], basis), ok)
        assert check.reasons == (f"basis must name 2 distinct vertices among 2, got {list(basis)}",)
    assert check_invariance(matrices, K.one, norm, ((),)) == InvarianceCheck(
        False, ("coefficients must list 2 vertices for each of 1 matrices",), 0, 0
    )
    empty = PolytopeNorm(K, (), ())
    assert check_invariance(matrices, K.one, empty, ((),)) == InvarianceCheck(
        False, ("the polytope has no vertex",), 0, 0
    )
    beyond = ((_terms(K, [(2, 1)]), ()),)  # names vertex 2 of 2
    assert check_invariance(matrices, K.one, norm, beyond).reasons == (
        "matrix 0, vertex 0: a coefficient names a vertex that does not exist",
    )


def test_spans_decides_exactly():
    K = NumberField(ONE)
    vec = lambda *xs: tuple(K.rational(x) for x in xs)
    assert spans(K, [vec(1, 1), vec(1, -1)])
    assert not spans(K, [vec(1, 1), vec(2, 2)])  # dependent: the second row vanishes only after elimination
    assert not spans(K, [vec(1, 2, 3), vec(2, 3, 4), vec(3, 4, 5)])  # v1 - 2 v2 + v3 = 0
    assert spans(K, [vec(0, 1, 2), vec(1, 0, 3), vec(4, -3, 8)])  # a pivot needs a row swap; det = -2
    assert not spans(K, [vec(1, 0), vec(0, 1, 0)])  # not n vectors of length n
    G = NumberField(GOLDEN)
    phi = G.generator
    assert not spans(G, [(G.one, phi), (phi, G.add(phi, G.one))])  # (phi, phi^2) = phi (1, phi)


def test_undecidable_signs_fail_the_check_and_are_named():
    """q = (x - 1)(x - 2) is reducible and lambda = 2: x - 2 is a nonzero polynomial whose value there is 0, so
    no ball ever decides its sign.  V = {(1), (1)}, factor x (x^-1 = (3 - x)/2 in the ring, value 1/2)."""
    K = NumberField(RealAlgebraic((F(2), F(-3), F(1)), F(3, 2), F(3)))
    x = K.generator
    norm = PolytopeNorm(K, ((K.one,), (K.one,)), (0,))
    half = K.scale(K.sub(K.rational(3), x), F(1, 2))  # x * half = 1 in the ring
    zero_at_lambda = K.sub(x, K.rational(2))
    one = _matrices(([[1]],))  # A v = 1 = x (c1 + c2): c1 + c2 = half
    undecided_c = ((((0, zero_at_lambda), (1, K.sub(half, zero_at_lambda))), ((1, half),)),)
    check = check_invariance(one, x, norm, undecided_c)
    assert check.reasons == ("matrix 0, vertex 0: the sign of a coefficient is undecided",) and check.pairs == 1
    two = _matrices(([[2]],))  # A v = 2 = x (c1 + c2): c1 + c2 = 2 half = 3 - x, so 1 - sum = x - 2
    undecided_sum = ((((0, half), (1, half)), ((1, K.scale(half, F(2))),)),)
    assert check_invariance(two, x, norm, undecided_sum).reasons == (
        "matrix 0, vertex 0: the sign of 1 - sum_k |c_ijk| is undecided",
        "matrix 0, vertex 1: the sign of 1 - sum_k |c_ijk| is undecided",
    )


def test_reasons_are_listed_up_to_six_and_the_rest_counted():
    """Eight wrong pairs (four matrices, two vertices, every identity false): six named, two counted."""
    K = NumberField(ONE)
    matrices = _matrices(([[2, 0], [0, 2]],) * 4)
    norm = _norm(K, [(1, 0), (0, 1)])
    wrong = tuple((_terms(K, [(0, 1)]), _terms(K, [(1, 1)])) for _ in range(4))  # claims A e_i = e_i; it is 2 e_i
    check = check_invariance(matrices, K.one, norm, wrong)
    assert len(check.reasons) == 7 and check.pairs == 0
    six = check_invariance(matrices[:3], K.one, norm, wrong[:3])  # exactly six: all named, nothing counted
    assert len(six.reasons) == 6 and not any(r.startswith("...") for r in six.reasons)
    assert check.reasons[5] == "matrix 2, vertex 1: A_i v_j != c * sum_k c_ijk v_k"
    assert check.reasons[6] == "... and 2 more (matrix, vertex) pairs fail"


def test_a_polytopic_lyapunov_norm_with_a_rational_factor_below_one():
    """The reusable side: {(4/5) R} with R the rotation [[3/5, -4/5], [4/5, 3/5]] (angle not a rational multiple
    of pi) has an invariant polytope for c = 9/10 > 4/5; the iteration finds one and the checker proves it."""
    K = NumberField(RealAlgebraic((F(-9, 10), F(1)), F(0), F(1)))  # x - 9/10: every element rational
    R = _matrices(([[F(12, 25), F(-16, 25)], [F(16, 25), F(12, 25)]],))
    start = [(K.one, K.zero)]
    growth = grow_invariant_polytope(R, K, K.generator, start, GrowthLimits(max_vertices=200))
    assert growth.closed, growth.reason
    check = check_invariance(R, K.generator, growth.norm, growth.coefficients)
    assert check.valid and check.pairs == len(growth.norm.vertices)
    # 4/5 is the spectral radius: no polytope is invariant for c = 4/5 (images rotate on a circle forever)
    K2 = NumberField(RealAlgebraic((F(-4, 5), F(1)), F(0), F(1)))
    stuck = grow_invariant_polytope(R, K2, K2.generator, [(K2.one, K2.zero)], GrowthLimits(max_vertices=40))
    assert not stuck.closed and "more than 40 vertices" in stuck.reason


def test_the_exact_checker_loads_no_solver_and_no_sympy():
    import subprocess
    import sys

    code = (
        "import sys, json; import certify.engine.jsr.polytope_check, certify.engine.polytope.norm; "
        "print(json.dumps(sorted(m for m in ('cvxpy', 'clarabel', 'sympy', 'scipy', 'matplotlib') if m in sys.modules)))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]"


CUBE_ROOT_2 = RealAlgebraic((F(-2), F(0), F(0), F(1)), F(1), F(2))  # x^3 - 2, irreducible: 2^(1/3) = 1.2599...


@settings(max_examples=60, deadline=None)
@given(st.tuples(small, small, small), st.tuples(small, small, small))
def test_products_inverses_and_balls_in_a_cubic_field(a_coeffs, b_coeffs):
    """Q(2^(1/3)): products reduce with x^3 = 2 (by hand: x * x^2 = 2), every nonzero element has an inverse
    (the extended Euclidean algorithm takes two or three steps here), balls contain the value (50 digits)."""
    import decimal

    K = NumberField(CUBE_ROOT_2)
    a, b = K.element(a_coeffs), K.element(b_coeffs)
    assert K.mul(K.generator, K.mul(K.generator, K.generator)) == K.rational(2)
    with decimal.localcontext() as context:
        context.prec = 50
        r = decimal.Decimal(2) ** (decimal.Decimal(1) / 3)
        value = lambda e: sum(
            decimal.Decimal(c.numerator) / decimal.Decimal(c.denominator) * r**t for t, c in enumerate(e)
        )
        va, vb, vab = value(a), value(b), value(K.mul(a, b))
        assert abs(vab - va * vb) < decimal.Decimal(10) ** -40
    if any(a_coeffs):
        inverse = K.inverse(a)
        assert inverse is not None and K.mul(a, inverse) == K.one
        ball = K.ball(a, 64)
        lo, hi = lower_end(ball), upper_end(ball)
        assert F(str(va)) - F(1, 10**12) <= hi and lo <= F(str(va)) + F(1, 10**12)  # the ball holds the value
        assert K.sign(a) == (1 if va > 0 else -1)


def test_a_matrix_vector_product_stops_when_the_budget_is_spent():
    """The exact-JSR product multiplies the entries' sizes at each step: each row is a checkpoint of the budget."""
    from certify.engine.budget import Budget, BudgetSpent

    K = NumberField(SQRT2)
    A, v = ((F(1), F(2)), (F(3), F(4))), (K.rational(1), K.rational(1))
    with Budget(0).bounding(), pytest.raises(BudgetSpent):
        K.image(A, v)
    assert K.image(A, v) == (K.rational(3), K.rational(7))
