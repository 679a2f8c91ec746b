"""Exact polynomial arithmetic behind the SOS certificates: hand cases and algebraic identities."""

from fractions import Fraction

import pytest
from _strategies import fractions
from hypothesis import given, settings
from hypothesis import strategies as st

from certify.engine.linalg import matmul
from certify.engine.sos.gram import decrease_form, gram_mismatch, gram_product, project_gram
from certify.engine.sos.polynomial import (
    coefficient_vector,
    gram_form,
    gram_groups,
    monomial_basis,
    multiply,
    substitute,
    substitution_matrix,
)

F = Fraction
rationals = fractions(min_value=-3, max_value=3, max_denominator=50)


def matrices(n):
    return st.lists(st.lists(rationals, min_size=n, max_size=n), min_size=n, max_size=n).map(
        lambda rows: tuple(tuple(F(x) for x in r) for r in rows)
    )


def forms(n, degree):
    basis = monomial_basis(n, degree)
    return st.lists(rationals, min_size=len(basis), max_size=len(basis)).map(
        lambda cs: {m: F(c) for m, c in zip(basis, cs) if c}
    )


def test_monomial_basis_is_complete_and_ordered():
    assert monomial_basis(2, 2) == ((2, 0), (1, 1), (0, 2))
    assert monomial_basis(3, 1) == ((1, 0, 0), (0, 1, 0), (0, 0, 1))
    for n, d, size in ((3, 2, 6), (3, 3, 10), (3, 4, 15), (3, 5, 21), (4, 3, 20)):
        basis = monomial_basis(n, d)
        assert len(basis) == len(set(basis)) == size and all(sum(e) == d for e in basis)


def test_gram_form_hand_case():
    # z = (x, y): [[1, 2], [2, 3]] -> x^2 + 4 x y + 3 y^2
    assert gram_form([[F(1), F(2)], [F(2), F(3)]], monomial_basis(2, 1)) == {(2, 0): 1, (1, 1): 4, (0, 2): 3}
    groups = gram_groups(monomial_basis(2, 2))  # z = (x^2, xy, y^2): x^2 y^2 comes from (0,2), (2,0) and (1,1)
    assert sorted(groups[(2, 2)]) == [(0, 2), (1, 1), (2, 0)]


def test_substitute_hand_case():
    # p = x^2 - y^2 at (x + y, y) = x^2 + 2 x y
    assert substitute({(2, 0): F(1), (0, 2): F(-1)}, [[F(1), F(1)], [F(0), F(1)]]) == {(2, 0): 1, (1, 1): 2}


def test_arithmetic_over_common_denominators_hand_cases():
    # the products run in integers over common denominators: rows and coefficients with different denominators
    # p = x^2 + y^2/7 at (x/2 + y/3, y/5) = x^2/4 + x y/3 + (1/9 + 1/175) y^2
    p = {(2, 0): F(1), (0, 2): F(1, 7)}
    A = [[F(1, 2), F(1, 3)], [F(0), F(1, 5)]]
    assert substitute(p, A) == {(2, 0): F(1, 4), (1, 1): F(1, 3), (0, 2): F(1, 9) + F(1, 175)}
    # (x/6 - y/4)(2 x/3 + y/10) = x^2/9 + (1/60 - 1/6) x y - y^2/40
    product = multiply({(1, 0): F(1, 6), (0, 1): F(-1, 4)}, {(1, 0): F(2, 3), (0, 1): F(1, 10)})
    assert product == {(2, 0): F(1, 9), (1, 1): F(1, 60) - F(1, 6), (0, 2): F(-1, 40)}
    assert multiply({(1, 0): F(1, 2)}, {(1, 0): F(2)}) == {(2, 0): 1}  # a cancelled denominator
    assert substitute({(1, 1): F(1)}, [[F(0), F(0)], [F(0), F(1, 3)]]) == {}  # a zero row: the image is 0


def test_decrease_form_hand_case():
    # V = x^2, A = 1/2, gamma = 1, scale = 1/4: (x^2 - x^2/4) / (1/4) = 3 x^2
    assert decrease_form({(2,): F(1)}, [[F(1, 2)]], F(1), F(1, 4)) == {(2,): 3}


@settings(max_examples=40, deadline=None)
@given(data=st.data(), n=st.integers(1, 3), degree=st.integers(1, 4))
def test_substitution_matrix_and_composition(data, n, degree):
    A, B = data.draw(matrices(n)), data.draw(matrices(n))
    p = data.draw(forms(n, degree))
    basis = monomial_basis(n, degree)
    M = substitution_matrix(A, degree)
    v = coefficient_vector(p, basis)
    image = tuple(sum((M[i][j] * v[j] for j in range(len(basis))), F(0)) for i in range(len(basis)))
    assert image == coefficient_vector(substitute(p, A), basis)
    # p(A (B x)) = (p o A)(B x)
    assert substitute(substitute(p, A), B) == substitute(p, matmul(A, B))


@settings(max_examples=40, deadline=None)
@given(data=st.data(), n=st.integers(1, 3), d1=st.integers(0, 2), d2=st.integers(0, 2))
def test_gram_product_is_the_product_of_forms(data, n, d1, d2):
    b1, b2 = monomial_basis(n, d1), monomial_basis(n, d2)
    G1 = [[F(0)] * len(b1) for _ in b1]
    G2 = [[F(0)] * len(b2) for _ in b2]
    for G in (G1, G2):
        for i in range(len(G)):
            for j in range(i, len(G)):
                G[i][j] = G[j][i] = data.draw(rationals)
    product = gram_product(G1, b1, G2, b2, monomial_basis(n, d1 + d2))
    assert gram_form(product, monomial_basis(n, d1 + d2)) == multiply(gram_form(G1, b1), gram_form(G2, b2))


@settings(max_examples=40, deadline=None)
@given(data=st.data(), n=st.integers(2, 3), d=st.integers(1, 3))
def test_projection_is_exact_and_frobenius_nearest(data, n, d):
    basis = monomial_basis(n, d)
    N = len(basis)
    G0 = [[F(0)] * N for _ in range(N)]
    for i in range(N):
        for j in range(i, N):
            G0[i][j] = G0[j][i] = data.draw(rationals)
    target = data.draw(forms(n, 2 * d))
    G = project_gram(G0, basis, target)
    assert gram_mismatch(G, basis, target) == [] and all(G[i][j] == G[j][i] for i in range(N) for j in range(N))
    assert project_gram(G, basis, target) == G  # a projection: idempotent
    # G - G0 is orthogonal to the Gram null space, spanned by E_ab - E_cd with z_a z_b = z_c z_d
    for entries in gram_groups(basis).values():
        (a, b), rest = entries[0], entries[1:]
        for c, e in rest:
            assert (G[a][b] - G0[a][b]) - (G[c][e] - G0[c][e]) == 0


def test_projection_rejects_foreign_monomials():
    with pytest.raises(ValueError):
        project_gram([[F(1)]], monomial_basis(2, 1)[:1], {(0, 2): F(1)})
