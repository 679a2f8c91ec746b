"""Adversarial data for the rate-bounded checker (``certify.rate/1``): P(rho) under |rho_{k+1} - rho_k| <= delta.

``check_rate_certificate`` says "valid" only if every grid value P_j > 0 and, on every piece of
(ratewindow), M(rho) = P(rho) - A_d(rho)^T P(rho') A_d(rho) > 0 is proved: exact LDL^T at the two
ends of the piece and a determinant without a root inside (Sturm, integers).  The constructions:

* **an interior dip the floats do not see**: a piecewise-affine P(rho) on [0.1, 4] (paper gains,
  delta = 0) blended between the paper's P and the two endpoint Stein solutions, so that M(rho) is
  exactly positive definite at both ends *and* at every float sample the checker takes to choose
  its margin, yet indefinite on a band near rho = 1.93.  Only the determinant's Sturm count sees it;
* **the paper's P as a rate certificate** (a common quadratic P is one for every delta) with every
  proved number compared with a yardstick computed here: mpmath eigenvalues, Sylvester minors of
  M(rho) - t I and of gamma^2 P - A^T P A at the ends and near them (the smallest margin sits at
  rho_L, the last piece checked sits at rho_U);
* hand lists of the pieces of (ratewindow), Sturm counts against sympy (repeated roots, a root on
  an end, degree gaps in the remainder chain), and the strict file format (error texts name the
  field, a tampered or extra field never reads as something else).

Yardsticks: the paper's (Ad) typed here, P(rho) interpolated here, ``tests/_adversarial.py``
(Sylvester minors, mpmath), sympy.  Nothing here calls a solver.
"""

from __future__ import annotations

import copy
import hashlib
import json
from fractions import Fraction
from types import MappingProxyType

import mpmath
import numpy as np
import pytest
import sympy as sp
from _adversarial import congruence, stein_solve, sub, sylvester_pd, true_min_eig
from hypothesis import given, settings
from hypothesis import strategies as st

from certify.engine.rate import certificate as rate_file
from certify.engine.rate.check import RateVerification, check_parametrisation, check_rate_certificate
from certify.engine.rate.decrease import affine_dynamics, decrease_matrix
from certify.engine.rate.definite import MARGIN_SAMPLES, margin_candidates, positive_definite_on, proved_margin
from certify.engine.rate.parametrisation import AFFINE, PIECEWISE_AFFINE, Parametrisation, from_affine
from certify.engine.rate.pieces import DOWN, FROZEN, UP, VERTEX, _split, decrease_pieces
from certify.engine.rate.polynomial import determinant, evaluate_matrix, poly, shift_diagonal
from certify.engine.rate.roots import (
    distinct_roots_between,
    negated_remainder,
    positive_on,
    primitive,
    sign_at,
    sturm_sequence,
)
from certify.engine.system import SampledSystem
from certify.errors import CertificateFormatError
from certify.numbers import format_exact

F = Fraction
PAPER = SampledSystem.paper()
LO, HI = F(1, 10), F(4)
I3 = tuple(tuple(F(int(i == j)) for j in range(3)) for i in range(3))
#: the paper's printed P (Pnum, x 1e6 and integer): a common quadratic certificate on [0.1, 4], typed here
PAPER_P = tuple(
    tuple(F(x) for x in row)
    for row in ((197464300, -10083700, 373200), (-10083700, 14766000, -13573200), (373200, -13573200, 13571600))
)
#: the blend weight of the dip certificate: just past the weight where M(rho) first loses definiteness
DIP_WEIGHT = F(99902, 100000)


def printed_A(k1, k2, Tc, r):
    """(Ad) as printed in the paper, typed here (independent of certify.derived)."""
    k1, k2, Tc, r = F(k1), F(k2), F(Tc), F(r)
    return ((F(1), -Tc, F(0)), (Tc * k1 * k2 * r, 1 - Tc * k2, Tc * k2 * (1 - r)), (F(0), F(1), F(0)))


def interpolate(grid, vertices, x):
    """P(x) by linear interpolation of the vertex values (written here)."""
    for a, b, Va, Vb in zip(grid, grid[1:], vertices, vertices[1:]):
        if a <= x <= b:
            w = (x - a) / (b - a)
            return tuple(tuple((1 - w) * Va[i][j] + w * Vb[i][j] for j in range(3)) for i in range(3))
    raise AssertionError(f"{x} outside the grid")


def pair_matrix(system, grid, vertices, r, r_next):
    """M(rho, rho') = P(rho) - A(rho)^T P(rho') A(rho), exactly, from the typed (Ad)."""
    A = printed_A(system.k1, system.k2, system.Tc, r)
    return sub(interpolate(grid, vertices, r), congruence(A, interpolate(grid, vertices, r_next)))


def as_float(M):
    return np.array([[float(x) for x in row] for row in M])


def mpq(x):
    """An exact rational as a 60-digit mpmath number (to compare with the mpmath eigenvalues)."""
    with mpmath.workdps(60):
        return mpmath.mpf(x.numerator) / x.denominator


def lam_max(M):
    return -true_min_eig(tuple(tuple(-x for x in row) for row in M))


def dip_parametrisation() -> Parametrisation:
    """(1 - s) Pnum + s X(rho) with X the linear interpolation of the Stein solutions X_i - A_i^T X_i A_i = I."""
    X_lo, X_hi = (stein_solve(printed_A(10, 100, F(1, 10000), r), I3) for r in (LO, HI))
    blend = lambda X: tuple(
        tuple((1 - DIP_WEIGHT) * PAPER_P[i][j] + DIP_WEIGHT * X[i][j] for j in range(3)) for i in range(3)
    )
    return Parametrisation((LO, HI), (blend(X_lo), blend(X_hi)))


# ---------------------------------------------------------------------------------------------- the interior dip
def test_an_interior_dip_between_the_float_samples_is_caught_by_the_determinant_alone():
    param = dip_parametrisation()
    grid, vertices = param.grid, param.vertices
    # premise: P > 0 at the grid, M(rho) > 0 exactly at both ends and the floats see M > 0 at every sample ...
    assert all(sylvester_pd(V) for V in vertices)
    assert sylvester_pd(pair_matrix(PAPER, grid, vertices, LO, LO)) and sylvester_pd(
        pair_matrix(PAPER, grid, vertices, HI, HI)
    )
    samples = [LO + (HI - LO) * F(i, MARGIN_SAMPLES - 1) for i in range(MARGIN_SAMPLES)]
    assert all(np.linalg.eigvalsh(as_float(pair_matrix(PAPER, grid, vertices, r, r))).min() > 0 for r in samples)
    # ... yet the certificate is false: M(1.935) is exactly indefinite (frozen rho = 1.935 is admissible at delta = 0)
    assert not sylvester_pd(pair_matrix(PAPER, grid, vertices, F(1935, 1000), F(1935, 1000)))
    check = check_parametrisation(PAPER, (LO, HI), F(0), param)
    assert check.valid is False
    assert check.reasons == ("the decrease condition is not proved for rho in [1/10, 4] (frozen: rho' = rho)",)
    assert check.pieces == 1 and check.decrease_margin_lower is None and check.gamma_squared_upper is None
    M = decrease_matrix(PAPER, param, decrease_pieces((LO, HI), F(0), grid)[0])
    assert not positive_definite_on(M, LO, HI) and proved_margin(M, LO, HI) is None
    # the ends alone would have said yes: LDL^T at LO and HI is exactly what the dip hides from
    assert positive_definite_on(M, LO, LO) and positive_definite_on(M, HI, HI)


def test_the_same_blend_a_hair_earlier_is_valid_and_its_margin_is_proved():
    """Control: the construction is not invalid by accident (weight 0.999 < the first weight of the dip)."""
    X_lo, X_hi = (stein_solve(printed_A(10, 100, F(1, 10000), r), I3) for r in (LO, HI))
    s = F(999, 1000)
    blend = lambda X: tuple(tuple((1 - s) * PAPER_P[i][j] + s * X[i][j] for j in range(3)) for i in range(3))
    param = Parametrisation((LO, HI), (blend(X_lo), blend(X_hi)))
    check = check_parametrisation(PAPER, (LO, HI), F(0), param)
    assert check.valid is True and check.pieces == 1
    t = check.decrease_margin_lower
    assert t > 0
    for k in range(41):
        r = LO + (HI - LO) * F(k, 40)
        assert sylvester_pd(
            sub(pair_matrix(PAPER, param.grid, param.vertices, r, r), tuple(tuple(t * e for e in row) for row in I3))
        )


# ---------------------------------------------------------------------------------------------- proved numbers
def constant_paper_param(grid=(LO, Fraction(1), HI)) -> Parametrisation:
    return Parametrisation(tuple(grid), tuple(PAPER_P for _ in grid))


NEAR_ENDS = (LO, LO + F(1, 10**12), F(1, 2), F(2), HI - F(1, 10**12), HI)


def test_the_papers_P_is_a_rate_certificate_and_every_proved_number_is_a_bound():
    param = constant_paper_param()
    check = check_parametrisation(PAPER, (LO, HI), F(1, 2), param, sha256_matches=True)
    assert check.valid is True and check.reasons == () and check.pieces == 10 and check.sha256_matches is True
    true_min, true_max = true_min_eig(PAPER_P), lam_max(PAPER_P)
    low, high = mpq(check.lambda_min_P_lower), mpq(check.lambda_max_P_upper)
    assert 0 < low <= true_min and low >= true_min * (1 - mpmath.mpf(10) ** -3)
    assert true_max <= high <= true_max * (1 + mpmath.mpf(10) ** -3)
    t = check.decrease_margin_lower
    # the margin is a bound everywhere, and it is the smallest piece's (the smallest sits at rho_L; the
    # last piece checked is the vertex window at rho_U, whose margin is three times larger)
    for r in NEAR_ENDS:
        M = pair_matrix(PAPER, param.grid, param.vertices, r, r)
        assert sylvester_pd(sub(M, tuple(tuple(t * e for e in row) for row in I3))), r
    assert mpq(t) >= mpmath.mpf("0.9") * true_min_eig(pair_matrix(PAPER, param.grid, param.vertices, LO, LO))
    assert check.scaled_margin_lower == t / PAPER.Tc
    g2 = check.gamma_squared_upper
    assert g2 == 1 - t / check.lambda_max_P_upper and 0 < g2 < 1
    for r in NEAR_ENDS:  # V decreases by g2 per step: g2 P - A^T P A >= 0 (constant P, any rho')
        A = printed_A(10, 100, PAPER.Tc, r)
        assert sylvester_pd(sub(tuple(tuple(g2 * x for x in row) for row in PAPER_P), congruence(A, PAPER_P)))
    assert 0 <= check.seconds < 600


def test_the_verification_json_and_repr_are_the_proved_numbers():
    check = check_parametrisation(PAPER, (LO, HI), F(0), constant_paper_param((LO, HI)))
    f = format_exact
    assert check.to_json() == {
        "valid": True,
        "reasons": [],
        "pieces": 1,
        "lambda_min_P_lower": f(check.lambda_min_P_lower),
        "lambda_max_P_upper": f(check.lambda_max_P_upper),
        "decrease_margin_lower": f(check.decrease_margin_lower),
        "scaled_margin_lower": f(check.scaled_margin_lower),
        "gamma_squared_upper": f(check.gamma_squared_upper),
        "sha256_matches": None,
        "seconds": check.seconds,
    }
    text = repr(check)
    prefix = "<RateVerification VALID: 1 pieces, Tc-scaled decrease margin >= "
    assert text.startswith(prefix) and text.endswith(">")
    printed = F(text[len(prefix) : -1])
    scaled = check.scaled_margin_lower
    assert printed <= scaled < printed * (1 + F(1, 10**5))  # rounded down to 6 digits
    assert len(text[len(prefix) : -1].split("e")[0].replace(".", "").lstrip("0")) == 6  # "1.98817e+06"
    bad = check_parametrisation(PAPER, (LO, HI), F(0), dip_parametrisation())
    assert repr(bad) == "<RateVerification INVALID: " + "; ".join(bad.reasons) + ">"
    assert bad.to_json()["reasons"] == list(bad.reasons) and bad.to_json()["decrease_margin_lower"] is None


def test_every_grid_point_where_P_is_not_positive_definite_is_named():
    N = tuple(tuple(F(-1) if i == j == 2 else I3[i][j] for j in range(3)) for i in range(3))  # diag(1, 1, -1)
    grid = (LO, F(1), F(2), HI)
    check = check_parametrisation(PAPER, (LO, HI), F(1, 2), Parametrisation(grid, (PAPER_P, N, PAPER_P, N)))
    assert check.valid is False and check.pieces == 0
    assert check.reasons == tuple(
        f"P(rho) is not positive definite at the grid point rho = {g} (an LDL^T pivot is <= 0)" for g in ("1", "4")
    )
    assert (
        check.lambda_min_P_lower,
        check.lambda_max_P_upper,
        check.decrease_margin_lower,
        check.scaled_margin_lower,
        check.gamma_squared_upper,
    ) == (None,) * 5


def test_a_failed_later_piece_leaves_no_proved_number_of_the_pieces_before_it():
    """P = Pnum on [0.1, 1] (whose piece is proved, with a margin), then towards I on [1, 4] (P > 0 at every grid
    point, but I - A^T A is not > 0 at rho = 4): the check stops at the second piece.  The margin, its Tc scaling,
    gamma^2 and the P bounds were computed on the way, but they bound nothing for an invalid certificate: a report
    must not print them (a reader of the JSON would take a non-null margin for a proof)."""
    param = Parametrisation((LO, F(1), HI), (PAPER_P, PAPER_P, I3))
    pieces = decrease_pieces((LO, HI), F(0), param.grid)
    assert [(p.lo, p.hi) for p in pieces] == [(LO, F(1)), (F(1), HI)]
    first = proved_margin(decrease_matrix(PAPER, param, pieces[0]), LO, F(1))
    assert first is not None and first > 0  # premise: a margin was proved before the failure
    assert not sylvester_pd(sub(I3, congruence(printed_A(10, 100, PAPER.Tc, HI), I3)))
    check = check_parametrisation(PAPER, (LO, HI), F(0), param)
    assert check.valid is False and check.pieces == 2
    assert check.reasons == ("the decrease condition is not proved for rho in [1, 4] (frozen: rho' = rho)",)
    assert (
        check.lambda_min_P_lower,
        check.lambda_max_P_upper,
        check.decrease_margin_lower,
        check.scaled_margin_lower,
        check.gamma_squared_upper,
    ) == (None,) * 5


def test_when_every_float_candidate_fails_the_proved_margin_is_zero_not_none_nor_more():
    """M(rho) = diag((rho - 1/8)^2 + 1e-6, 1, 1) on [0, 1]: M > 0 everywhere, but its minimum 1e-6 sits between the
    float samples (0, 1/4, ...), where lambda_min ~ 1/64: every candidate t (0.99, 0.5, 0.01 of 1/64) is refused by
    Sturm, and only t = 0 is proved.  The margin is then exactly 0 (valid, no decay rate claimed): not None (a true
    decrease refused) and not any positive number (a margin nobody proved)."""
    q = poly([F(1, 64) + F(1, 10**6), F(-1, 4), 1])
    M = ((q, (), ()), ((), poly([1]), ()), ((), (), poly([1])))
    assert positive_definite_on(M, F(0), F(1))
    candidates = margin_candidates(M, F(0), F(1))
    assert candidates and all(c > F(1, 10**4) for c in candidates)  # premise: the floats aim far above the minimum
    assert not any(positive_definite_on(shift_diagonal(M, c), F(0), F(1)) for c in candidates)
    t = proved_margin(M, F(0), F(1))
    assert t == 0 and type(t) is Fraction


def test_both_ends_must_pass_ldlt_even_where_the_determinant_never_vanishes():
    """(ratepivots) needs M(a) > 0 *and* M(b) > 0 from LDL^T; the root-free determinant carries definiteness across
    [a, b] only for a symmetric M.  M(rho) = [[1, rho, 0], [0, 1, 0], [0, 0, 1]] is I (symmetric, > 0) at rho = 0,
    has det = 1 everywhere, and is not symmetric for rho > 0: one good end and the determinant would say "M > 0
    on [0, 1]" for a matrix that is no symmetric positive definite matrix at rho = 1."""
    one, zero = poly([1]), ()
    M = ((one, poly([0, 1]), zero), (zero, one, zero), (zero, zero, one))
    assert determinant(M) == one and positive_on(determinant(M), F(0), F(1))  # premise: det alone would pass
    assert positive_definite_on(M, F(0), F(0)) is True
    assert positive_definite_on(M, F(0), F(1)) is False and positive_definite_on(M, F(1), F(2)) is False
    # the mirror case: the good end on the right, [[1, 1 - rho, 0], ...] is I at rho = 1 only
    mirror = ((one, poly([1, -1]), zero), (zero, one, zero), (zero, zero, one))
    assert determinant(mirror) == one and positive_definite_on(mirror, F(1), F(1)) is True
    assert positive_definite_on(mirror, F(0), F(1)) is False


def test_a_grid_that_does_not_span_the_interval_is_invalid_not_an_error():
    param = constant_paper_param((LO, F(2)))
    check = check_parametrisation(PAPER, (LO, HI), F(1, 2), param)
    assert check.valid is False and check.pieces == 0
    assert check.reasons == ("the grid of P(rho) does not span the certified interval",)


def test_check_rate_certificate_reads_the_file_fields():
    cert = rate_file.RateCertificate(
        system=PAPER,
        rho=("1/10", "4"),
        delta="1/2",
        kind=PIECEWISE_AFFINE,
        matrices=[PAPER_P] * 3,
        grid=["1/10", "1", "4"],
    )
    check = check_rate_certificate(cert)
    assert isinstance(check, RateVerification) and check.valid is True and check.pieces == 10
    assert check.sha256_matches is None
    tampered = rate_file.from_json({**cert.to_json(), "sha256": "0" * 64})
    assert check_rate_certificate(tampered).sha256_matches is False
    assert check_rate_certificate(rate_file.from_json(cert.to_json())).sha256_matches is True


# ---------------------------------------------------------------------------------------------- (ratewindow) by hand
def _rows(pieces):
    return [(p.family, p.lo, p.hi, p.slope, p.offset) for p in pieces]


def test_the_pieces_of_ratewindow_by_hand():
    grid = (F(1), F(5), F(11))
    # delta = 3 < rho_U - rho_L: up on [1, 8] cut at 2 (= 5 - 3) and 5; down on [4, 11] cut at 5 and 8 (= 5 + 3);
    # rho' = g_j on [g_j - 3, g_j + 3] n I, cut at the grid
    assert _rows(decrease_pieces((F(1), F(11)), F(3), grid)) == [
        (UP, F(1), F(2), 1, F(3)),
        (UP, F(2), F(5), 1, F(3)),
        (UP, F(5), F(8), 1, F(3)),
        (DOWN, F(4), F(5), 1, F(-3)),
        (DOWN, F(5), F(8), 1, F(-3)),
        (DOWN, F(8), F(11), 1, F(-3)),
        (VERTEX, F(1), F(4), 0, F(1)),
        (VERTEX, F(2), F(5), 0, F(5)),
        (VERTEX, F(5), F(8), 0, F(5)),
        (VERTEX, F(8), F(11), 0, F(11)),
    ]
    # delta = rho_U - rho_L and delta between rho_U - rho_L and rho_U + rho_L: every rho' admissible, vertices only
    for delta in (F(10), F(11)):
        assert _rows(decrease_pieces((F(1), F(11)), delta, grid)) == [
            (VERTEX, F(1), F(5), 0, g) if k == 0 else (VERTEX, F(5), F(11), 0, g) for g in grid for k in (0, 1)
        ]
    assert _rows(decrease_pieces((F(1), F(11)), F(0), grid)) == [
        (FROZEN, F(1), F(5), 1, F(0)),
        (FROZEN, F(5), F(11), 1, F(0)),
    ]
    with pytest.raises(ValueError, match="grid must start"):
        decrease_pieces((F(1), F(11)), F(3), (F(1), F(5), F(12)))
    with pytest.raises(ValueError, match="grid must start"):
        decrease_pieces((F(1), F(11)), F(3), (F(0), F(5), F(11)))
    with pytest.raises(ValueError, match=">= 0"):
        decrease_pieces((F(1), F(11)), F(-1), grid)
    assert _split(F(2), F(2), [F(1), F(2), F(3)]) == [(F(2), F(2))]  # a point interval stays one piece
    assert _split(F(1), F(3), [F(1), F(2), F(3), F(4)]) == [(F(1), F(2)), (F(2), F(3))]


# ---------------------------------------------------------------------------------------------- P(rho) and M(rho)
def test_the_parametrisation_validates_and_picks_the_left_cell():
    V = (I3, I3, I3)
    param = Parametrisation((F(0), F(1), F(2)), V)
    assert [param.cell_of(x) for x in (F(0), F(1, 2), F(1), F(3, 2), F(2))] == [0, 0, 0, 1, 1]
    with pytest.raises(ValueError, match="outside"):
        param.cell_of(F(21, 10))
    for grid, vertices in (((F(0),), (I3,)), ((F(0), F(1)), (I3,)), ((F(0), F(1), F(1)), V), ((F(1), F(0)), (I3, I3))):
        with pytest.raises(ValueError):
            Parametrisation(grid, vertices)
    with pytest.raises(ValueError, match="one cell"):
        Parametrisation((F(0), F(1), F(2)), V, AFFINE)
    affine = from_affine(I3, I3, (F(1), F(3)))
    assert affine.kind == AFFINE and affine.vertices == (
        tuple(tuple(2 * x for x in row) for row in I3),
        tuple(tuple(4 * x for x in row) for row in I3),
    )


TCS = st.sampled_from([F(1, 10**3), F(1, 10**5), F(1, 10**7), F(1, 10**9)])


@settings(max_examples=25, deadline=None)
@given(
    TCS,
    st.sampled_from([(F(1, 10), F(4)), (F(1, 1000), F(1, 100)), (F(50), F(100))]),
    st.sampled_from([F(0), F(1, 10**6), F(1, 3), F(1), F(10**3)]),
    st.integers(1, 3),
    st.sampled_from([F(0), F(1, 10**9), F(1, 2), 1 - F(1, 10**9), F(1)]),
    st.integers(0, 2**31),
)
def test_the_piece_polynomial_is_the_typed_condition_near_the_ends(Tc, rho, delta_fraction, cells, u, seed):
    """M(rho) of every piece, evaluated exactly at rho near (and at) the piece's ends, equals P(rho) - A^T P(rho') A
    computed here from the typed (Ad) and the interpolation written here (small Tc, rho near the interval ends)."""
    system = SampledSystem(F(10), F(100), Tc)
    lo, hi = rho
    grid = tuple(lo + (hi - lo) * F(i, cells) for i in range(cells + 1))
    rng = np.random.default_rng(seed)
    vertices = tuple(
        tuple(tuple(F(int(x)) for x in row) for row in (lambda G: G + G.T)(rng.integers(-9, 10, (3, 3)))) for _ in grid
    )
    param = Parametrisation(grid, vertices)
    delta = (hi - lo) * delta_fraction
    dynamics = affine_dynamics(system)
    r_test = lo + (hi - lo) * u
    assert sub(printed_A(10, 100, Tc, r_test), dynamics[0]) == tuple(
        tuple(r_test * x for x in row) for row in dynamics[1]
    )
    for piece in decrease_pieces(rho, delta, grid):
        M = decrease_matrix(system, param, piece, dynamics)
        r = piece.lo + (piece.hi - piece.lo) * u
        assert evaluate_matrix(M, r) == pair_matrix(system, grid, vertices, r, piece.successor(r)), piece


def test_on_cell_is_the_affine_piece_through_both_vertex_values():
    grid = (F(1, 10), F(7, 3), F(4))
    Va = tuple(tuple(F(i + 2 * j + 1) for j in range(3)) for i in range(3))
    Va = tuple(tuple(Va[i][j] + Va[j][i] for j in range(3)) for i in range(3))
    param = Parametrisation(grid, (I3, Va, PAPER_P))
    for i in range(2):
        C0, C1 = param.on_cell(i)
        for g, V in ((grid[i], param.vertices[i]), (grid[i + 1], param.vertices[i + 1])):
            assert tuple(tuple(C0[r][c] + g * C1[r][c] for c in range(3)) for r in range(3)) == V


def test_a_one_by_one_determinant_is_its_entry():
    assert determinant(((poly([3, 1]),),)) == poly([3, 1])
    x = sp.Symbol("x")
    entries = [
        [poly([1, 2]), poly([0, 1, 1]), poly([5])],
        [poly([0, 1, 1]), poly([2, 0, 3]), poly([1, -1])],
        [poly([5]), poly([1, -1]), poly([7, 1, 0, 2])],
    ]
    for n in (2, 3):
        M = tuple(tuple(entries[i][j] for j in range(n)) for i in range(n))
        symbolic = sp.Matrix(n, n, lambda i, j, M=M: sum(sp.Rational(c) * x**k for k, c in enumerate(M[i][j]))).det()
        assert sp.Poly(sp.expand(symbolic), x).all_coeffs()[::-1] == [sp.Rational(c) for c in determinant(M)]


# ---------------------------------------------------------------------------------------------- Sturm, by hand and against sympy
def test_sturm_hand_cases_where_a_shortcut_would_lie():
    assert sign_at((), F(3)) == 0 and sign_at((F(-2), F(1)), F(2)) == 0 and sign_at((F(-2), F(1)), F(3, 2)) == -1
    assert primitive((F(1, 3), F(1))) == (1, 3) and primitive((F(-2, 3), F(0), F(4, 9))) == (-3, 0, 2)
    assert primitive(()) == ()
    # a root exactly on an end: p(a) = 0 or p(b) = 0 is not "p > 0 on [a, b]"
    assert positive_on(poly([0, 1]), F(0), F(1)) is False
    assert positive_on(poly([1, -1]), F(0), F(1)) is False
    assert positive_on(poly([0, 0, 1]), F(0), F(1)) is False
    assert positive_on(poly([F(1, 4), -1, 1]), F(0), F(1)) is False  # (x - 1/2)^2: a double root inside
    assert positive_on(poly([F(1, 4) + F(1, 10**30), -1, 1]), F(0), F(1)) is True
    assert distinct_roots_between(poly([-1, 2]), F(0), F(1)) == 1
    assert distinct_roots_between(poly([F(1, 4), -1, 1]), F(0), F(1)) == 1
    assert sturm_sequence((5,)) == [(5,)] and sturm_sequence((-1, 2)) == [(-1, 2), (1,)]


def _positive_multiple(ours, theirs) -> bool:
    """ours = c * theirs with c > 0 (coefficient tuples, constant first)."""
    if len(ours) != len(theirs):
        return False
    ratios = {F(a) / F(b) for a, b in zip(ours, theirs) if b} | ({F(1)} if not any(theirs) else set())
    return len(ratios) == 1 and next(iter(ratios)) > 0 and all((a == 0) == (b == 0) for a, b in zip(ours, theirs))


@pytest.mark.parametrize(
    "A, B",
    [
        ((1, 2, 3, 4, 5), (1, -2)),  # deg A - deg B = 3: four pseudo-division steps, lc(B) < 0
        ((0, 1, 0, 2), (3, 0, -1)),  # a gap of 1, lc(B) < 0
        ((7, 0, 0, 0, 0, 1), (0, 1, -3)),  # k = 4
        ((2, -1, 5), (4, 3)),
    ],
)
def test_negated_remainder_is_a_positive_multiple_of_minus_rem(A, B):
    x = sp.Symbol("x")
    rem = sp.rem(sp.Poly(list(A)[::-1], x), sp.Poly(list(B)[::-1], x))
    expected = tuple(-c for c in rem.all_coeffs()[::-1])
    while expected and expected[-1] == 0:
        expected = expected[:-1]
    assert _positive_multiple(negated_remainder(A, B), expected)


@settings(max_examples=60, deadline=None)
@given(
    st.lists(st.integers(-3, 3), min_size=1, max_size=3),
    st.lists(st.integers(-5, 5), min_size=0, max_size=3),
    st.integers(-4, 4),
    st.integers(1, 8),
)
def test_sturm_counts_and_positivity_agree_with_sympy(roots, extra, a_num, width):
    """p = c prod (x - r_i)^m_i (x^2 + ...): repeated roots, roots on the ends; counts against sympy's real roots."""
    x = sp.Symbol("x")
    expr = sp.Integer(1 if len(extra) % 2 else -1)
    for r in roots:
        expr *= 2 * x - r  # roots at r/2, possibly repeated
    for e in extra:
        expr *= x**2 + e * x + 7  # no real root for |e| < 5
    coefficients = tuple(F(int(c)) for c in sp.Poly(sp.expand(expr), x).all_coeffs()[::-1])
    a, b = F(a_num, 2), F(a_num, 2) + F(width, 3)
    real = set(sp.Poly(expr, x).real_roots())
    inside = [r for r in real if a < r < b]
    on_ends = [r for r in real if r in (a, b)]
    value_a = sp.Poly(expr, x).eval(sp.Rational(a.numerator, a.denominator))
    value_b = sp.Poly(expr, x).eval(sp.Rational(b.numerator, b.denominator))
    assert positive_on(coefficients, a, b) is (bool(value_a > 0) and bool(value_b > 0) and not inside)
    if not on_ends:
        assert distinct_roots_between(coefficients, a, b) == len(inside)
    else:
        with pytest.raises(ValueError):
            distinct_roots_between(coefficients, a, b)


# ---------------------------------------------------------------------------------------------- the strict file
def small_certificate(**changes) -> dict:
    obj = {
        "schema": "certify.rate/1",
        "system": {"k1": "10", "k2": "100", "Tc": "1/10000"},
        "rho": ["1/10", "4"],
        "delta": "1/2",
        "parametrisation": {"kind": "piecewise-affine", "grid": ["1/10", "1", "4"]},
        "P": [[[str(int(x)) for x in row] for row in PAPER_P]] * 3,
        "coordinates": "xi = [e_k, w_k, w_{k-1}]",
    }
    obj.update(changes)
    return copy.deepcopy(obj)


def test_canonical_json_and_sha256_are_pinned():
    cert = rate_file.from_json(small_certificate())
    core = small_certificate()
    expected = json.dumps(core, sort_keys=True, separators=(",", ":"))
    assert expected.startswith('{"P":[[["197464300","-10083700","373200"]')  # sorted keys, no whitespace
    assert cert.canonical_json() == expected
    assert cert.sha256() == hashlib.sha256(expected.encode("ascii")).hexdigest()
    out = cert.to_json()
    assert out["sha256"] == cert.sha256() and out["sha256_covers"] == rate_file.SHA256_COVERS
    assert "meta" not in out
    assert rate_file.from_json({**out, "meta": {"note": "x"}}).to_json()["meta"] == {"note": "x"}


def test_a_file_without_meta_or_sha256_loads_and_meta_is_kept_as_written():
    text = json.dumps(small_certificate())
    cert = rate_file.loads(text)
    assert cert.meta == {} and cert.stored_sha256 is None and cert.sha256_matches is None
    with_meta = rate_file.loads(json.dumps(small_certificate(meta={"solver": "x", "n": 0.5})))
    assert with_meta.meta == {"solver": "x", "n": 0.5}
    with pytest.raises(CertificateFormatError, match="sha256 must be a hex string"):
        rate_file.from_json(small_certificate(sha256=5))
    with pytest.raises(CertificateFormatError, match="meta must be an object"):
        rate_file.from_json(small_certificate(meta=[1]))


def test_direct_construction_normalises_and_copies():
    meta = {"a": 1}
    cert = rate_file.RateCertificate(
        system=PAPER,
        rho=["1/10", "4"],
        delta="0.5",
        kind=PIECEWISE_AFFINE,
        matrices=[PAPER_P] * 3,
        grid=["0.1", "1", "4"],
        meta=MappingProxyType(meta),
    )
    assert cert.rho == (F(1, 10), F(4)) and cert.delta == F(1, 2) and cert.grid == (F(1, 10), F(1), F(4))
    assert type(cert.meta) is dict and cert.meta == {"a": 1}
    meta["a"] = 2
    assert cert.meta == {"a": 1}


@pytest.mark.parametrize(
    "change, message",
    [
        ({"rho": ["1/10", "x"]}, r"rho\[1\]"),
        ({"rho": ["x", "4"]}, r"rho\[0\]"),
        ({"rho": ["1/10", "4", "5"]}, "rho must be a list"),
        ({"delta": "x"}, "delta"),
        ({"delta": "-1"}, "delta must be >= 0"),
        ({"system": {"k1": "x", "k2": "100", "Tc": "1/10000"}}, r"system\.k1"),
        ({"system": {"k1": "10", "k2": "100"}}, r"system\.Tc"),
        ({"parametrisation": {"grid": ["1/10", "4"]}}, "with a 'kind'"),
        ({"parametrisation": {"kind": "piecewise-affine"}}, "parametrisation.grid"),
        ({"parametrisation": {"kind": "piecewise-affine", "grid": ["1/10", "1", "4"], "x": 1}}, "unknown field"),
        ({"parametrisation": {"kind": "piecewise-affine", "grid": ["1/10", "x", "4"]}}, r"parametrisation\.grid\[1\]"),
        (
            {"parametrisation": {"kind": "piecewise-affine", "grid": ["1/10", "1", "3"]}},
            "start at rho_L and end at rho_U",
        ),
        (
            {"parametrisation": {"kind": "piecewise-affine", "grid": ["1/5", "1", "4"]}},
            "start at rho_L and end at rho_U",
        ),
        ({"parametrisation": {"kind": "piecewise-affine", "grid": ["1/10", "1", "1", "4"]}}, "strictly increasing"),
        ({"parametrisation": {"kind": "affine", "grid": ["1/10", "4"]}}, "no grid"),
        ({"parametrisation": {"kind": "quadratic"}}, "kind must be one of"),
        ({"P": [[["1", "x", "0"], ["0", "1", "0"], ["0", "0", "1"]]] * 3}, r"P\[0\]\[0\]\[1\]"),
        ({"P": [[["1", "0", "0"], ["0", "1", "0"], ["0", "0", "1"]]] * 2}, "P must hold 3 matrices"),
        ({"P": "I"}, "P must be a list"),
        ({"coordinates": "eta"}, "coordinates must be"),
        ({"schema": "certify.rate/2"}, "schema must be"),
    ],
)
def test_malformed_fields_are_named_in_one_line(change, message):
    with pytest.raises(CertificateFormatError, match=message) as info:
        rate_file.from_json(small_certificate(**change))
    assert "\n" not in str(info.value)


def test_the_grid_size_cap_is_64_cells_and_two_points_are_enough():
    def grid_file(points: int) -> dict:
        grid = [format_exact(LO + (HI - LO) * F(i, points - 1)) for i in range(points)]
        return small_certificate(
            parametrisation={"kind": "piecewise-affine", "grid": grid}, P=[small_certificate()["P"][0]] * points
        )

    assert len(rate_file.from_json(grid_file(rate_file.MAX_CELLS + 1)).grid) == 65
    assert len(rate_file.from_json(grid_file(2)).grid) == 2
    with pytest.raises(CertificateFormatError, match="2 to 65 points"):
        rate_file.from_json(grid_file(rate_file.MAX_CELLS + 2))
    with pytest.raises(CertificateFormatError, match="2 to 65 points"):
        rate_file.from_json(
            small_certificate(
                parametrisation={"kind": "piecewise-affine", "grid": ["1/10"]}, P=[small_certificate()["P"][0]]
            )
        )


def test_direct_construction_refuses_a_rho_of_three_numbers_and_a_foreign_system():
    with pytest.raises(CertificateFormatError, match=r"rho must be a pair"):
        rate_file.RateCertificate(
            system=PAPER, rho=(F(1, 10), F(4), F(5)), delta=F(0), kind=AFFINE, matrices=[PAPER_P] * 2
        )
    with pytest.raises(CertificateFormatError, match="SampledSystem"):
        rate_file.RateCertificate(
            system={"k1": 10}, rho=(F(1, 10), F(4)), delta=F(0), kind=AFFINE, matrices=[PAPER_P] * 2
        )


def test_load_names_the_file_and_reads_it_strictly(tmp_path):
    path = tmp_path / "rate.json"
    path.write_text(json.dumps(small_certificate())[:-1], encoding="utf-8")
    with pytest.raises(CertificateFormatError, match=f"^{path} is not valid JSON"):
        rate_file.load(path)
    with pytest.raises(CertificateFormatError, match="^certificate is not valid JSON"):
        rate_file.loads("{")
    path.write_text(json.dumps(small_certificate()), encoding="utf-8")
    assert rate_file.load(path) == rate_file.from_json(small_certificate())
    with pytest.raises(CertificateFormatError, match="cannot read"):
        rate_file.load(tmp_path / "missing.json")


def test_a_large_determinant_stops_between_its_interpolation_points_when_the_budget_is_spent():
    """det M(rho) past 3 x 3 is interpolated from deg + 1 exact determinants (49 for a 16-state file): each point
    reads the command's budget, and without one the same determinant is the cofactor expansion's."""
    from certify.engine.budget import Budget, BudgetSpent

    M = tuple(tuple(poly([Fraction(i == j), Fraction(1, 1 + i + j)]) for j in range(4)) for i in range(4))
    with Budget(0).bounding(), pytest.raises(BudgetSpent):
        determinant(M)
    rho = sp.Symbol("rho")
    expected = sp.Matrix(4, 4, lambda i, j: int(i == j) + sp.Rational(1, 1 + i + j) * rho).det()
    got = determinant(M)
    assert sp.expand(sum(sp.Rational(c.numerator, c.denominator) * rho**k for k, c in enumerate(got)) - expected) == 0
