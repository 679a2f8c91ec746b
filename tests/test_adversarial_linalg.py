"""Adversarial data for certify.engine.linalg: symmetric matrices on which the float lambda_min lies.

Every "proved" number certify prints about a matrix comes from two steps of ``linalg``: an exact LDL^T
decides M > 0 (``is_positive_definite``), and ``min_eig_lower_bound`` turns a float estimate into a
rational t with M - t I > 0 proved the same way.  A test protects these steps only if it contains a
matrix on which the float estimate is *wrong in the dangerous direction*: above the true lambda_min
(so the estimate, or the estimate minus a small backoff, is not a lower bound) or positive for a
matrix that is not positive definite.  Each construction below says why floats lie on it, asserts
that they do (the premise; if a future LAPACK stopped lying there the test fails loudly instead of
passing vacuously), and checks the engine's answer against a yardstick that does not use the code
under test (Sylvester minors or mpmath at 60 digits, tests/_adversarial.py).
"""

from fractions import Fraction

import mpmath
import numpy as np
import pytest
import sympy
from _adversarial import ETA, Q_DOWN, Q_UP, givens, leading_minors, rotated, scaled, shift, sylvester_pd, true_min_eig
from hypothesis import example, given, settings
from hypothesis import strategies as st

from certify.engine import linalg
from certify.engine.linalg import (
    congruence,
    integer_form,
    is_positive_definite,
    ldl_pivots,
    leading_minors_positive,
    matmul,
    min_eig_estimate,
    min_eig_lower_bound,
    safe_float,
    scaled_float,
    stein,
    subtract,
    to_float,
    transpose,
)

F = Fraction
SCALES = [F(1, 2**60), F(1), F(2**60)]  # powers of two: exact in binary, so floats lie identically at every scale


def _first_backoff_candidate(M) -> Fraction:
    """The bound a float-only verifier would print: the estimate stepped down by the engine's first, 1e-9
    relative backoff (what min_eig_lower_bound tries first), in the same 12 significant digits."""
    est = min_eig_estimate(M)
    return F(f"{est - abs(est) * 1e-9:.11e}")


# --- ill-conditioned: the estimate is above the truth by far more than the 1e-9 backoff ----------------
# M = Q diag(eps, 1, 2) Q^T with Q a rational rotation (3/5, 4/5): the entries are exact rationals with
# denominator 25, which float64 rounds; eigvalsh then has an absolute error of ~1e-16 |M|, i.e. a
# *relative* error of 1e-16/eps in lambda_min = eps.  For eps = 1e-12 ... 1e-14 that is 1e-4 ... 1e-2,
# far more than the 1e-9 first backoff, and on these three matrices it errs upwards.
ILL = [F(1, 10**12), F(1, 10**14), F(-1, 10**13)]


@pytest.mark.parametrize("scale", SCALES, ids=["2^-60", "1", "2^60"])
@pytest.mark.parametrize("eps", ILL, ids=["1e-12", "1e-14", "-1e-13"])
def test_ill_conditioned_estimate_above_the_truth_gives_a_proved_bound_anyway(eps, scale):
    M = scaled(rotated(givens(3, 4, 5, (0, 1)), (eps, 1, 2)), scale)
    true = eps * scale  # the exact lambda_min, by construction
    est = F(min_eig_estimate(M))
    assert est > true, "premise: float64 overestimates lambda_min on this matrix"
    naive = _first_backoff_candidate(M)
    assert not sylvester_pd(shift(M, naive)), "premise: the float path's bound would be false here"
    t = min_eig_lower_bound(M)
    assert sylvester_pd(shift(M, t)) and t < true  # proved, independently of linalg's LDL^T
    # and still informative: within 25% of |lambda_min| (the fourth backoff, 1e-1, is the one that holds)
    assert true - t <= abs(true) / 4


@pytest.mark.parametrize("eps", ILL, ids=["1e-12", "1e-14", "-1e-13"])
def test_power_of_two_scaling_changes_nothing_but_the_exponent(eps):
    # min_eig_lower_bound works on M 2^-e (scaled_float), so M 2^60 and M 2^-60 must give exactly t 2^60
    # and t 2^-60: the estimate is taken on the identical float matrix and t is scaled back exactly.
    M = rotated(givens(3, 4, 5, (0, 1)), (eps, 1, 2))
    t = min_eig_lower_bound(M)
    for s in SCALES:
        assert min_eig_lower_bound(scaled(M, s)) == t * s


# --- rounding up: the estimate is exactly a float above the truth --------------------------------------
@pytest.mark.parametrize("scale", SCALES, ids=["2^-60", "1", "2^60"])
def test_diagonal_entry_rounded_up_to_the_float_above(scale):
    # 1 - 2^-60 is not a float; float64 rounds it to 1.0, and eigvalsh of a diagonal matrix returns its
    # diagonal exactly, so the estimate is exactly 1 * scale, strictly above the true lambda_min.
    M = tuple(tuple(F(x) * scale for x in row) for row in ((1 - F(1, 2**60), 0, 0), (0, 2, 0), (0, 0, 3)))
    true = (1 - F(1, 2**60)) * scale
    est = F(min_eig_estimate(M))
    assert est == scale > true  # premise
    assert not sylvester_pd(shift(M, est))  # "lambda_min >= estimate" would be false
    t = min_eig_lower_bound(M)
    assert t < true and sylvester_pd(shift(M, t))
    assert true - t <= true * F(1, 10**8)  # tight: the 1e-9 backoff already holds here


def test_underflow_hides_a_negative_eigenvalue():
    # scaled_float normalises the largest entry to ~1; an entry 2^-1200 times smaller is below the
    # smallest subnormal (2^-1074) and becomes -0.0, so the float matrix is PSD with estimate 0 while
    # M has the eigenvalue -2^-1200: a float verifier would call it "positive semidefinite".
    M = ((F(1), 0, 0), (0, F(1, 2**600), 0), (0, 0, -F(1, 2**1200)))
    assert min_eig_estimate(M) == 0.0  # premise
    assert not is_positive_definite(M)
    t = min_eig_lower_bound(M)
    assert t < -F(1, 2**1200) and sylvester_pd(shift(M, t))


# --- the sign flips: float says "positive definite" and is wrong, and the reverse ------------------
def test_float_positive_estimate_on_an_indefinite_matrix():
    # Q_UP diag(-2^-70, 2, 5) Q_UP^T: exactly indefinite (lambda_min = -2^-70), but its float rounding is
    # (to 1e-16) Q_UP diag(0, 2, 5) Q_UP^T rounded, whose eigvalsh is +6.7e-16: numpy sees M > 0.
    M = shift(rotated(Q_UP, (0, 2, 5)), ETA)
    assert min_eig_estimate(M) > 0, "premise: float64 calls this matrix positive definite"
    assert leading_minors(M)[2] < 0 and not sylvester_pd(M)
    assert is_positive_definite(M) is False
    assert len(ldl_pivots(M)) == 3 and ldl_pivots(M)[2] < 0  # the last pivot carries the sign
    t = min_eig_lower_bound(M)
    assert t < -ETA and sylvester_pd(shift(M, t))
    # the float path's bound (the estimate less 1e-9 of itself) is positive, hence false here
    assert not sylvester_pd(shift(M, _first_backoff_candidate(M)))


def test_float_negative_estimate_on_a_positive_definite_matrix():
    # the reverse: Q_DOWN diag(2^-70, 2, 5) Q_DOWN^T is exactly positive definite, its float estimate is
    # -9e-16.  The exact test says PD, and the proved bound is a valid (negative) lower bound.
    M = shift(rotated(Q_DOWN, (0, 2, 5)), -ETA)
    assert min_eig_estimate(M) < 0, "premise: float64 calls this matrix indefinite"
    assert sylvester_pd(M) and is_positive_definite(M) is True
    t = min_eig_lower_bound(M)
    assert t < ETA and sylvester_pd(shift(M, t))


def test_singular_psd_with_positive_float_estimate_is_not_positive_definite():
    # exactly singular (eigenvalue 0, the last LDL^T pivot is exactly 0) while float64 says +6.7e-16
    M = rotated(Q_UP, (0, 2, 5))
    assert min_eig_estimate(M) > 0  # premise
    pivots = ldl_pivots(M)
    assert len(pivots) == 3 and pivots[2] == 0 and pivots[0] > 0 and pivots[1] > 0
    assert is_positive_definite(M) is False
    # a zero pivot in the middle: stop there (continuing would divide by it)
    assert ldl_pivots(((F(1), F(1), 0), (F(1), F(1), F(1)), (0, F(1), F(1)))) == (1, 0)
    assert is_positive_definite(((F(1), F(1), 0), (F(1), F(1), F(1)), (0, F(1), F(1)))) is False
    # a negative first pivot stops at once
    assert ldl_pivots(((F(-1), 0, 0), (0, F(1), 0), (0, 0, F(1)))) == (-1,)


def test_pivots_are_ratios_of_leading_minors():
    # d_k = D_k / D_{k-1} (D_k the k-th leading minor): an independent formula for every pivot of a dense
    # matrix, which catches any slip in the elimination loop (indices, the mirrored upper triangle, the factor)
    for M in (
        rotated(givens(3, 4, 5, (0, 1)), (F(1, 7), 2, 3)),
        rotated(givens(5, 12, 13, (1, 2)), (F(3), F(1, 3), 11)),
        tuple(tuple(F(1, i + j + 1) for j in range(3)) for i in range(3)),
    ):
        m1, m2, m3 = leading_minors(M)
        assert ldl_pivots(M) == (m1, m2 / m1, m3 / m2)
        assert is_positive_definite(M) is True


def test_asymmetry_is_rejected_even_when_the_pivots_are_positive():
    # LDL^T reads one triangle per step; [[1, 5, 0], [0, 1, 0], [0, 0, 1]] has pivots 1, 1, 1
    M = ((F(1), F(5), 0), (F(0), F(1), 0), (0, 0, F(1)))
    assert is_positive_definite(M) is False
    N = ((F(2), 0, 0), (0, F(2), F(1)), (0, F(1, 2), F(2)))  # asymmetric only in the last row
    assert is_positive_definite(N) is False


def test_estimator_that_lies_grossly_still_gives_a_rigorous_bound(monkeypatch):
    # If the float eigensolver were wrong by far more than every backoff (a broken LAPACK), the
    # documented fallback is Gershgorin minus 1: still a proved lower bound.  M has lambda_min exactly
    # -2 ((1 - sqrt(25)) / 2); the lying estimate +5 makes every backoff candidate >= 0 fail.
    M = ((F(-1), F(2), 0), (F(2), F(2), 0), (0, 0, F(3)))
    monkeypatch.setattr(linalg, "_scaled_min_eig", lambda _M: (5.0, 0))
    t = min_eig_lower_bound(M)
    gershgorin = min(M[i][i] - sum(abs(M[i][j]) for j in range(3) if j != i) for i in range(3)) - 1
    assert t == gershgorin == -4
    assert t < -2 and sylvester_pd(shift(M, t))


def test_estimate_is_lambda_min_not_another_eigenvalue_and_is_accurate():
    M = rotated(givens(5, 12, 13, (0, 2)), (F(3, 7), 2, 9))
    assert abs(min_eig_estimate(M) - 3 / 7) < 1e-15  # well conditioned: float64 is accurate to ~1e-16 |M|
    t = min_eig_lower_bound(M)
    assert F(3, 7) - F(3, 7) * F(1, 10**8) < t < F(3, 7)  # tight to the first (1e-9) backoff
    huge = scaled(M, F(10) ** 400)  # beyond the float range: estimates saturate, the proof does not
    assert min_eig_estimate(huge) == np.inf
    assert min_eig_estimate(scaled(M, -(F(10) ** 400))) == -np.inf
    assert sylvester_pd(shift(huge, min_eig_lower_bound(huge)))
    assert F(3, 7) * F(10) ** 400 * (1 - F(1, 10**8)) < min_eig_lower_bound(huge) < F(3, 7) * F(10) ** 400


def test_exact_helpers_against_hand_computation():
    A = ((F(1), F(2), 0), (0, F(1), F(3)), (F(4), 0, F(1)))  # not symmetric: transposition mistakes show
    P = ((F(2), F(1), 0), (F(1), F(3), F(1)), (0, F(1), F(4)))
    assert transpose(A) == ((1, 0, 4), (2, 1, 0), (0, 3, 1))
    assert matmul(A, P) == ((4, 7, 2), (1, 6, 13), (8, 5, 4))
    AtPA = tuple(
        tuple(sum(A[k][i] * P[k][m] * A[m][j] for k in range(3) for m in range(3)) for j in range(3)) for i in range(3)
    )
    assert congruence(A, P) == AtPA
    assert subtract(P, A) == ((1, -1, 0), (1, 2, -2), (-4, 1, 3))
    assert matmul(((F(1), F(2)),), ((F(3),), (F(4),))) == ((11,),)  # non-square shapes


def test_matmul_over_common_denominators_equals_the_fraction_sum():
    # matmul puts each row of X and column of Y over one denominator (the lcm): entries with different, shared and
    # coprime denominators, zeros, negatives and ints, against the plain sum of Fraction products written here
    X = ((F(1, 6), F(-3, 4), 0), (F(5, 9), F(2), F(-7, 10)), (F(0), F(1, 3), F(11, 12)))
    Y = ((F(-2, 15), F(1, 8)), (F(3), F(-5, 6)), (F(7, 4), F(0)))
    plain = tuple(tuple(sum((X[i][k] * Y[k][j] for k in range(3)), F(0)) for j in range(2)) for i in range(3))
    assert matmul(X, Y) == plain
    assert matmul(X, Y)[0][0] == F(1, 6) * F(-2, 15) + F(-3, 4) * 3  # = -1/45 - 9/4, by hand
    assert all(type(x) is F for row in matmul(X, Y) for x in row)


def test_float_conversions_at_the_edge_of_the_range():
    assert safe_float(F(10) ** 400) == np.inf and safe_float(-(F(10) ** 400)) == -np.inf
    assert safe_float(F(1, 3)) == 1 / 3
    with pytest.raises(OverflowError):
        to_float(((F(10) ** 400,),))
    for M in (((F(10) ** 320, F(1)), (F(1), F(3) * F(10) ** 310)), ((F(1, 10**330), 0), (0, F(-2, 10**325)))):
        Ms, e = scaled_float(M)
        biggest = max(abs(x) for row in M for x in row)
        assert F(1, 2) <= F(max(abs(float(x)) for x in Ms.ravel())) <= 2
        assert abs(F(float(Ms[0][0])) * F(2) ** e - M[0][0]) <= abs(M[0][0]) * F(1, 2**52)  # exact power-of-two scaling
        assert F(2) ** e <= 2 * biggest and biggest <= 2 * F(2) ** e
    Z, e = scaled_float(((F(0), F(0)), (F(0), F(0))))
    assert e == 0 and not Z.any()


def test_mpmath_yardstick_agrees_on_the_constructions():
    # the yardstick itself: mpmath at 60 digits returns the constructed eigenvalue
    M = shift(rotated(Q_UP, (0, 2, 5)), ETA)
    with mpmath.workdps(60):
        assert abs(true_min_eig(M) + mpmath.mpf(1) / 2**70) < mpmath.mpf(10) ** -50


# --- the fraction-free decision (Bareiss) against two independent yardsticks ----------------------------
# M = s L D L^T with L unit lower-triangular: the k-th leading minor is s^k d_1 ... d_k, so M > 0 exactly when
# every d_i > 0, whatever L mixes in.  D's entries reach a zero or negative pivot at any position (the last
# included), tiny positive pivots, and s a scale with a 30-digit denominator.
PIVOTS = st.sampled_from([F(-1), F(0), F(1, 10**30), F(1), F(7, 3), F(10**20)])
SCALES_FREE = st.sampled_from([F(1), F(1, 3), F(1, 10**30), F(2**70, 3**40)])


@st.composite
def ldl_products(draw, max_n: int = 6):
    """(M, D): M = s L D L^T exactly, with D's pivots (the answer: M > 0 iff all of D > 0)."""
    n = draw(st.integers(1, max_n))
    D = [draw(PIVOTS) for _ in range(n)]
    L = [[F(1) if i == j else F(draw(st.integers(-3, 3))) if j < i else F(0) for j in range(n)] for i in range(n)]
    s = draw(SCALES_FREE)
    M = tuple(tuple(s * sum(L[i][k] * D[k] * L[j][k] for k in range(n)) for j in range(n)) for i in range(n))
    return M, D


@settings(max_examples=300, deadline=None)
@given(ldl_products())
@example(case=(((F(1), F(1), F(0)), (F(1), F(1), F(1)), (F(0), F(1), F(1))), [F(1), F(0), F(1)]))  # zero 2nd pivot
def test_the_integer_decision_is_the_sign_of_every_pivot(case):
    M, D = case
    expected = all(d > 0 for d in D)
    assert is_positive_definite(M) is expected
    pivots = ldl_pivots(M)  # the Fraction LDL^T: the same decision by another elimination
    assert (len(pivots) == len(M) and all(d > 0 for d in pivots)) is expected


@settings(max_examples=200, deadline=None)
@given(ldl_products(max_n=4), st.integers(-3, 3), st.integers(0, 3))
def test_the_integer_decision_agrees_with_sympys_minors_near_singular(case, bump, where):
    """A pivot moved off zero by 10^-40 at one entry: the answer is no longer known by construction, so it is
    decided independently from sympy's exact leading minors (no code of certify in that yardstick)."""
    M, _ = case
    n = len(M)
    i = where % n
    M = tuple(
        tuple(x + (F(bump, 10**40) if (r, c) == (i, i) else 0) for c, x in enumerate(row)) for r, row in enumerate(M)
    )
    S = sympy.Matrix([[sympy.Rational(x.numerator, x.denominator) for x in row] for row in M])
    expected = all(S[:k, :k].det() > 0 for k in range(1, n + 1))
    assert is_positive_definite(M) is expected


def test_the_integer_form_is_exact_and_its_denominator_the_least():
    M = ((F(1, 6), F(-3, 4)), (F(5), 2))
    N, d = integer_form(M)
    assert d == 12 and N == [[2, -9], [60, 24]]
    assert integer_form(((0.5, 1), (F(1, 3), -0.25)))[1] == 12  # floats are converted exactly
    assert leading_minors_positive([[2, 1], [1, 1]]) and not leading_minors_positive([[2, 2], [2, 2]])
    assert leading_minors_positive([])  # the empty matrix, as ldl_pivots (no pivot to fail)


RATIONALS = st.builds(F, st.integers(-(10**8), 10**8), st.integers(1, 10**12))  # not st.fractions: 10x cheaper


@settings(max_examples=150, deadline=None)
@given(
    st.integers(1, 4).flatmap(
        lambda n: st.lists(st.lists(RATIONALS, min_size=n, max_size=n), min_size=2 * n, max_size=2 * n)
    )
)
def test_stein_and_congruence_over_integers_equal_the_fraction_products(rows):
    n = len(rows) // 2
    A, P = tuple(map(tuple, rows[:n])), tuple(map(tuple, rows[n:]))
    APA = tuple(
        tuple(sum((A[k][i] * P[k][m] * A[m][j] for k in range(n) for m in range(n)), F(0)) for j in range(n))
        for i in range(n)
    )
    assert congruence(A, P) == APA
    assert stein(A, P) == subtract(P, APA)


@settings(max_examples=200, deadline=None)
@given(
    st.lists(
        st.one_of(
            st.builds(F, st.integers(-(10**400), 10**400), st.integers(1, 10**400)),
            st.builds(F, st.integers(-(10**6), 10**6), st.integers(1, 10**6)),
            st.integers(-(10**30), 10**30),
            st.floats(allow_nan=False, allow_infinity=False),
        ),
        min_size=1,
        max_size=9,
    )
)
def test_scaled_float_is_the_float_of_each_exactly_scaled_entry(entries):
    """One integer division per entry gives float(Fraction(x) * 2^-e), the correctly rounded scaled value."""
    M = (tuple(entries),)
    scaled, e = scaled_float(M)
    if all(x == 0 for x in entries):
        assert e == 0 and not scaled.any()
        return
    expected = [float(F(x) * F(2) ** -e) for x in entries]
    assert scaled.tolist() == [expected] and 0.5 <= float(np.abs(scaled).max()) <= 2


def test_the_elimination_stops_between_its_rows_when_the_budget_is_spent():
    """A file's 400-digit entries make each elimination row cost seconds: each row is a checkpoint of the command's
    budget (certify verify --budget), and without an active budget the same test completes."""
    from certify.engine.budget import Budget, BudgetSpent

    N = [[2, 1], [1, 2]]
    with Budget(0).bounding(), pytest.raises(BudgetSpent):
        linalg.leading_minors_positive(N)
    assert linalg.leading_minors_positive(N)


def _distinct_denominators(count: int) -> list[Fraction]:
    """1 / (10^399 + 2k + 1): pairwise (almost) coprime 400-digit denominators, each within the readers' limit."""
    return [Fraction(1, 10**399 + 2 * k + 1) for k in range(count)]


def _off_diagonal(m: int, entries: list[Fraction]) -> list[list[Fraction]]:
    Q = [[Fraction(int(i == j)) for j in range(m)] for i in range(m)]
    pairs = [(r, c) for r in range(m) for c in range(r + 1, m)]
    for (i, j), x in zip(pairs, entries):
        Q[i][j] = Q[j][i] = x
    return Q


def test_a_common_denominator_past_the_size_limit_decides_nothing():
    """55 distinct 400-digit denominators in a 12 x 12 matrix: their lcm has about 73,000 bits, past the limit of
    2^16: the check decides nothing (a spent budget to every command), and the same numbers over one shared
    denominator, or a denominator of exactly 2^16 bits, are decided."""
    from certify.engine.budget import BudgetSpent, SizeLimitReached

    with pytest.raises(SizeLimitReached, match="12 x 12 matrix has more than 65536 bits") as refused:
        linalg.is_positive_definite(_off_diagonal(12, _distinct_denominators(55)))
    assert isinstance(refused.value, BudgetSpent)  # every command reads it as a spent budget: nothing decided
    assert linalg.is_positive_definite(_off_diagonal(12, [Fraction(1, 10**399)] * 66))
    near = _off_diagonal(3, [Fraction(1, 2**65535)])  # bits(lcm) = 65536 exactly: at the limit, not past it
    assert linalg.integer_form(near)[1] == 2**65535 and linalg.is_positive_definite(near)
    # the fold itself at the limit: 3 divides q = 2^65535 + 1 (odd, 65536 bits), so the lcm is q, exactly at it
    q = 2**65535 + 1
    odd = _off_diagonal(3, [Fraction(1, q), Fraction(1, 3)])
    assert linalg.integer_form(odd)[1] == q and linalg.is_positive_definite(odd)


def test_the_lcm_of_many_denominators_stops_at_the_limit(monkeypatch):
    """A crafted convex file (Q 120 x 120 over 1890 distinct 400-digit denominators) took 150-190 s and 1.3-1.6 GB:
    the lcm fold never holds more than the limit's worth of denominators and stops there, before any integer of the
    elimination exists."""
    import math

    from certify.engine.budget import SizeLimitReached

    folds = []
    lcm = math.lcm

    def bounded_lcm(*args: int) -> int:
        folds.append(args)
        assert sum(a.bit_length() for a in args) <= linalg.MAX_DENOMINATOR_BITS + 2 * 1330, "an unbounded lcm"
        assert len(folds) <= linalg.MAX_DENOMINATOR_BITS // 1328 + 2, "the fold went on past the limit"
        return lcm(*args)

    monkeypatch.setattr(math, "lcm", bounded_lcm)
    with pytest.raises(SizeLimitReached):
        linalg.is_positive_definite(_off_diagonal(60, _distinct_denominators(1770)))


def test_an_elimination_past_the_size_limit_decides_nothing():
    """n^3 b <= 2^35: the widest Bareiss step holds about n^3 b / 13.5 bits (b the entries' bits)."""
    from certify.engine.budget import SizeLimitReached

    n = 32
    limit_bits = linalg.MAX_ELIMINATION_BITS // n**3  # 2^20 bits per entry for n = 32
    N = [[int(i == j) for j in range(n)] for i in range(n)]
    N[n - 1][n - 1] = 2 ** (limit_bits - 1)  # bit length limit_bits: at the limit (the pivots before it are 1)
    assert linalg.leading_minors_positive(N)
    N[n - 1][n - 1] = 2**limit_bits  # one bit more
    # 32^3 * 1048577 / (13.5 * 8 * 2^20) = 303.4: the message says MB in whole numbers
    with pytest.raises(SizeLimitReached, match="32 x 32 matrix of 1048577-bit integers would hold about 303 MB at"):
        linalg.leading_minors_positive(N)
    N[n - 1][n - 1] = -(2**limit_bits)  # a negative entry counts by its size too
    with pytest.raises(SizeLimitReached):
        linalg.leading_minors_positive(N)


def test_a_congruence_stops_between_its_rows_when_the_budget_is_spent():
    from certify.engine.budget import Budget, BudgetSpent

    A, P = [[Fraction(1, 2), Fraction(0)], [Fraction(1, 3), Fraction(1)]], [[Fraction(2), 0], [0, Fraction(1)]]
    with Budget(0).bounding(), pytest.raises(BudgetSpent):
        linalg.congruence(A, P)
    assert linalg.congruence(A, P) == linalg.matmul(linalg.transpose(A), linalg.matmul(P, A))
