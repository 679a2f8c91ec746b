"""Exact rational verification: LDL^T hand cases, rigorous eigenvalue bounds, the paper's P, rejections."""

from fractions import Fraction

import numpy as np
import pytest
from _strategies import fractions
from hypothesis import given, settings
from hypothesis import strategies as st

from certify.engine.certificate import Certificate
from certify.engine.exact import check_matrix, endpoint_matrices, verify
from certify.engine.linalg import congruence, is_positive_definite, ldl_pivots, min_eig_lower_bound
from certify.engine.supplied import paper_certificate
from certify.engine.system import SampledSystem

F = Fraction


def test_ldl_hand_cases():
    assert ldl_pivots([[F(2), F(1)], [F(1), F(2)]]) == (2, F(3, 2))  # 2 - 1/2
    assert is_positive_definite([[F(2), F(1)], [F(1), F(2)]])
    assert not is_positive_definite([[F(1), F(2)], [F(2), F(1)]])  # det -3
    assert not is_positive_definite([[F(1), F(1)], [F(1), F(1)]])  # singular PSD is not PD
    assert not is_positive_definite([[F(1), F(0)], [F(1), F(1)]])  # not symmetric
    hilbert = [[F(1, i + j + 1) for j in range(3)] for i in range(3)]
    assert is_positive_definite(hilbert)  # PD, with lambda_min ~ 2.7e-3
    # M - t I is PD exactly when t < lambda_min: the boundary is sharp on a diagonal matrix
    diag = [[F(1, 3), 0, 0], [0, F(5), 0], [0, 0, F(7)]]
    assert is_positive_definite(
        [[diag[i][j] - (F(1, 3) - F(1, 10**30) if i == j else 0) for j in range(3)] for i in range(3)]
    )
    assert not is_positive_definite([[diag[i][j] - (F(1, 3) if i == j else 0) for j in range(3)] for i in range(3)])


small = fractions(min_value=-50, max_value=50, max_denominator=97)


@settings(max_examples=60, deadline=None)
@given(st.lists(small, min_size=6, max_size=6), st.integers(min_value=-6, max_value=6))
def test_min_eig_lower_bound_is_rigorous_and_tight(entries, exponent):
    a, b, c, d, e, f = entries
    scale = F(10) ** exponent  # reaches tiny and huge matrices
    M = [[a * scale, b * scale, c * scale], [b * scale, d * scale, e * scale], [c * scale, e * scale, f * scale]]
    t = min_eig_lower_bound(M)
    true = np.linalg.eigvalsh(np.array(M, dtype=float))[0]
    # rigorous: M - t I is PD exactly, so t < lambda_min.  Checked independently of the LDL^T code under
    # test: Sylvester's criterion with the three leading principal minors of the exact shifted matrix
    S = [[M[i][j] - (t if i == j else 0) for j in range(3)] for i in range(3)]
    minors = (
        S[0][0],
        S[0][0] * S[1][1] - S[0][1] * S[1][0],
        S[0][0] * (S[1][1] * S[2][2] - S[1][2] * S[2][1])
        - S[0][1] * (S[1][0] * S[2][2] - S[1][2] * S[2][0])
        + S[0][2] * (S[1][0] * S[2][1] - S[1][1] * S[2][0]),
    )
    assert all(m > 0 for m in minors)
    assert is_positive_definite(S)
    # tight: within 1e-6 of the spread of M (float eigvalsh is accurate to ~1e-15 of |M|)
    spread = max(abs(float(x)) for row in M for x in row) or 1.0
    assert true - float(t) <= 1e-6 * spread + 1e-300


def test_paper_P_is_exactly_valid_with_bounds_below_the_estimates():
    cert = paper_certificate()
    result = verify(cert)
    assert result.valid and result.reasons == ()
    assert 0 < result.lambda_min_P_lower < F(repr(result.lambda_min_P))
    for low, est in zip(result.endpoint_margin_lower, result.endpoint_margins):
        assert 0 < low < F(repr(est))
        assert est - float(low) < 1e-6 * est  # the lower bound is tight to 1e-6 relative (first backoff 1e-9)
    # gamma upper bound is proved: g2 P - A^T P A > 0 exactly at both ends
    g2 = result.gamma_squared_upper
    for r in cert.rho:
        APA = congruence(cert.system.A_exact(r), cert.P)
        assert is_positive_definite([[g2 * cert.P[i][j] - APA[i][j] for j in range(3)] for i in range(3)])
    assert result.gamma <= result.gamma_upper < 1


def test_endpoint_matrices_use_exact_Ad():
    s = SampledSystem.paper()
    P = ((F(1), 0, 0), (0, F(1), 0), (0, 0, F(1)))
    M0, _ = endpoint_matrices(s, (F(1, 10), F(4)), P)
    A = s.A_exact("0.1")
    # (I - A^T A)_{00} = 1 - (1 + (Tc k1 k2 rho)^2) = -(1/100)^2 exactly
    assert M0[0][0] == 1 - sum(A[k][0] ** 2 for k in range(3)) == -F(1, 10000)


def test_valid_for_one_endpoint_only_is_rejected_naming_the_endpoint():
    cert = paper_certificate()
    wide = Certificate(cert.system, (F(1, 10), F(90)), cert.P)
    result = verify(wide)
    assert not result.valid
    assert len(result.reasons) == 1 and "rho = 90" in result.reasons[0]
    assert result.endpoint_margin_lower[0] > 0 > result.endpoint_margins[1]


@pytest.mark.parametrize("entry", [(0, 1), (0, 2), (1, 2)])
def test_every_off_diagonal_pair_is_compared_for_symmetry(entry):
    """check_matrix takes any P (the supplied-P audit, the API): one changed entry of the upper triangle, its mirror
    left alone, is "not symmetric", whichever pair it is (a check of one column would miss (1, 2))."""
    cert = paper_certificate()
    P = [list(row) for row in cert.P]
    i, j = entry
    P[i][j] += 1
    result = check_matrix(cert.system, cert.rho, P)
    assert not result.valid and "P is not symmetric" in result.reasons


def test_single_entry_perturbation_breaks_it():
    cert = paper_certificate()
    P = [list(row) for row in cert.P]
    # the w_{k-1} weight: adding 1e5 (0.7% of P[2][2]) breaks an endpoint LMI, while P stays > 0
    P[2][2] += 10**5
    result = check_matrix(cert.system, cert.rho, P)
    assert not result.valid and result.gamma_squared_upper is None
    assert result.lambda_min_P_lower > 0 and all("not positive definite at rho" in r for r in result.reasons)


def test_non_positive_definite_P_is_rejected():
    s = SampledSystem.paper()
    negative = ((F(-1), 0, 0), (0, F(-1), 0), (0, 0, F(-1)))
    result = check_matrix(s, (F(1, 10), F(4)), negative)
    assert not result.valid and any("P is not positive definite" in r for r in result.reasons)


@pytest.mark.parametrize("exponent", [-300, -60, 60, 300])
def test_scale_invariance_of_the_verdict_and_rigorous_bounds_beyond_the_float_range(exponent):
    # P > 0 and P - A^T P A > 0 are invariant under P -> s P, s > 0; s = 10^300 puts A^T P A past the
    # float range (1.8e308) and s = 10^-300 below it, where a float round trip overflows or flushes to 0.
    cert = paper_certificate()
    s = F(10) ** exponent
    P = tuple(tuple(s * x for x in row) for row in cert.P)
    base, scaled = verify(cert), check_matrix(cert.system, cert.rho, P)
    assert scaled.valid and scaled.reasons == ()
    assert is_positive_definite(
        [[P[i][j] - (scaled.lambda_min_P_lower if i == j else 0) for j in range(3)] for i in range(3)]
    )
    for M, low, low_base in zip(
        endpoint_matrices(cert.system, cert.rho, P), scaled.endpoint_margin_lower, base.endpoint_margin_lower
    ):
        assert is_positive_definite([[M[i][j] - (low if i == j else 0) for j in range(3)] for i in range(3)])
        assert low > 0 and abs(low / s - low_base) <= F(1, 10**6) * low_base  # as tight as unscaled (1e-9 backoff)
    assert scaled.gamma == pytest.approx(base.gamma, rel=1e-12)  # gamma does not depend on the scale of P


@settings(max_examples=80, deadline=None)
@given(st.lists(small, min_size=6, max_size=6), st.sampled_from([F(0), F(1, 10**6), F(-1, 10**6)]))
def test_exact_definiteness_agrees_with_eigenvalues_away_from_singular(entries, nudge):
    a, b, c, d, e, f = entries
    # diagonal shifts of the PSD rank-one b b^T reach matrices within 1e-6 of singular (the hard case)
    M = (
        [[a * a + nudge, a * b, a * c], [a * b, b * b + nudge, b * c], [a * c, b * c, c * c + nudge]]
        if d == 0
        else [[a, b, c], [b, d, e], [c, e, f]]
    )
    lam = np.linalg.eigvalsh(np.array(M, dtype=float))[0]
    spread = max(abs(float(x)) for row in M for x in row) or 1.0
    if abs(lam) > 1e-12 * spread:  # float eigvalsh is accurate to ~1e-15 of |M|; closer to 0 it cannot decide
        assert is_positive_definite(M) == (lam > 0)
    else:
        assert not is_positive_definite(M) or lam > -1e-12 * spread
