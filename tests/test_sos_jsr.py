"""The vertex-JSR argument behind the coverage of a polynomial certificate, and proved JSR upper bounds for
general rational matrix sets (any n)."""

import json
from fractions import Fraction

import numpy as np
import pytest
from _strategies import fractions
from hypothesis import given, settings
from hypothesis import strategies as st

from certify.engine.frozen import has_root_outside
from certify.engine.linalg import matmul
from certify.engine.sos.certificate import loads
from certify.engine.sos.check import check_polynomial_certificate
from certify.engine.sos.jsr_bound import certify_jsr_sos, jsr_upper_bound_sos
from certify.engine.system import SampledSystem

F = Fraction
PAPER = SampledSystem.paper()
GOLDEN = [[[1, 1], [0, 1]], [[1, 0], [1, 1]]]  # JSR = golden ratio (attained by the product A1 A2)


def convex(A, B, lam):
    return tuple(tuple((1 - lam) * a + lam * b for a, b in zip(ra, rb)) for ra, rb in zip(A, B))


def product(matrices):
    out = matrices[0]
    for M in matrices[1:]:
        out = matmul(M, out)
    return out


def no_root_outside_2x2(M, r):
    """Exactly: every eigenvalue of the 2x2 M has modulus < r (Jury on p(r z) / r^2 = z^2 + a z + b)."""
    a, b = -(M[0][0] + M[1][1]) / r, (M[0][0] * M[1][1] - M[0][1] * M[1][0]) / r**2
    return abs(b) < 1 and 1 + a + b > 0 and 1 - a + b > 0


@pytest.fixture(scope="module")
def paper_bound():
    """JSR{A_d(0.1), A_d(4)} < gamma at degree 4, Tc-scaled."""
    bound = jsr_upper_bound_sos([PAPER.A_exact("0.1"), PAPER.A_exact("4")], 4, scale=PAPER.Tc, rel_width=1e-7)
    assert bound.proved
    return bound


@pytest.fixture(scope="module")
def golden_bound():
    bound = jsr_upper_bound_sos(GOLDEN, 4)
    assert bound.proved
    return bound


rhos = fractions(min_value=F(1, 100), max_value=200, max_denominator=10**6)


@settings(max_examples=60, deadline=None)
@given(
    k1=fractions(F(1, 10), 100, max_denominator=100),
    k2=fractions(F(1, 10), 1000, max_denominator=100),
    Tc=st.sampled_from([F(1, 10**3), F(1, 10**4), F(1, 10**6), F(7, 10**5)]),
    lo=rhos,
    width=rhos,
    lam=fractions(0, 1, max_denominator=10**6),
)
def test_A_d_is_exactly_the_convex_combination_of_the_vertex_matrices(k1, k2, Tc, lo, width, lam):
    """(Ad) is affine in rho, so A_d(rho) for rho in [lo, hi] is in the convex hull of A_d(lo), A_d(hi)."""
    system = SampledSystem(k1, k2, Tc)
    hi = lo + width
    rho = lo + lam * (hi - lo)
    assert system.A_exact(rho) == convex(system.A_exact(lo), system.A_exact(hi), lam)


@settings(max_examples=40, deadline=None)
@given(
    lams=st.lists(
        st.one_of(st.sampled_from([F(0), F(1)]), fractions(0, 1, max_denominator=1000)), min_size=1, max_size=6
    )
)
def test_products_of_interior_matrices_respect_the_vertex_jsr_bound(paper_bound, lams):
    """Every product of k matrices A_d(rho), rho in [0.1, 4], has all eigenvalues of modulus < gamma^k (exact)."""
    A_lo, A_hi = PAPER.A_exact("0.1"), PAPER.A_exact("4")
    M = product([convex(A_lo, A_hi, lam) for lam in lams])
    k = len(lams)
    assert not has_root_outside(M, paper_bound.gamma**k)
    radius = max(abs(np.linalg.eigvals(np.array(M, dtype=float))))
    assert radius ** (1 / k) <= paper_bound.verification.jsr_upper * (1 + 1e-12)


@settings(max_examples=40, deadline=None)
@given(
    lams=st.lists(
        st.one_of(st.sampled_from([F(0), F(1)]), fractions(0, 1, max_denominator=1000)), min_size=1, max_size=8
    )
)
def test_products_in_the_convex_hull_of_a_general_set_respect_its_bound(golden_bound, lams):
    A, B = [tuple(tuple(F(x) for x in row) for row in M) for M in GOLDEN]
    M = product([convex(A, B, lam) for lam in lams])
    assert no_root_outside_2x2(M, golden_bound.gamma ** len(lams))


def test_golden_ratio_bound_is_sound_and_tight(golden_bound):
    g = golden_bound.gamma
    assert g * g - g - 1 > 0  # g > (1 + sqrt 5)/2 = JSR, exactly: nothing below the JSR can be proved
    assert float(g) < (1 + 5**0.5) / 2 + 1e-5
    assert certify_jsr_sos(GOLDEN, 4, "1.618") is None  # below the JSR: no certificate can pass
    cert = golden_bound.certificate
    assert cert.system is None and len(cert.matrices) == 2 and "convex hull" in cert.coverage
    again = loads(json.dumps(cert.to_json()))
    assert check_polynomial_certificate(again).valid
    tampered = cert.to_json()
    tampered["matrices"][0][0][1] = "1.001"
    assert not check_polynomial_certificate(loads(json.dumps(tampered))).valid


def test_a_four_by_four_set_at_degree_4():
    A1 = [[F(1, 2), F(1, 3), 0, 0], [0, F(1, 2), F(1, 4), 0], [0, 0, F(-1, 2), F(1, 5)], [F(1, 7), 0, 0, F(1, 3)]]
    A2 = [[F(1, 3), 0, F(1, 2), 0], [F(-1, 4), F(1, 2), 0, 0], [0, F(1, 3), F(1, 3), 0], [0, 0, F(1, 6), F(-2, 3)]]
    bound = jsr_upper_bound_sos([A1, A2], 4, rel_width=1e-4)
    assert bound.proved and check_polynomial_certificate(bound.certificate).valid
    worst = max(
        max(abs(np.linalg.eigvals(np.array(M, dtype=float)))) ** (1 / k)
        for k, M in ((1, A1), (1, A2), (2, matmul(A1, A2)), (3, matmul(A1, matmul(A2, A2))))
    )
    assert worst < bound.verification.jsr_upper <= float(bound.gamma)
