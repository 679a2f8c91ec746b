"""Exact homogeneous polynomials in n variables: monomial bases, Gram forms, linear substitution.

The polynomial Lyapunov functions of :mod:`certify.engine.sos.solve` are forms
V(x) = z_d(x)^T Q z_d(x), where z_d(x) lists every monomial x^a of degree d in
the n state variables.  This module holds the exact arithmetic behind them and
nothing else (no solver, no certificate):

* a form is a ``dict`` {exponent tuple: Fraction} with zero coefficients dropped;
* :func:`monomial_basis` is the full basis of a degree in one fixed order
  (descending lexicographic: x_1^d first, x_n^d last);
* :func:`gram_form` expands z^T G z; :func:`gram_groups` lists, per monomial m of
  degree 2d, the entries (i, j) of G with z_i z_j = x^m -- coefficient matching is
  linear in G and decouples over these groups;
* :func:`substitute` computes p(A x) exactly and :func:`substitution_matrix`
  the matrix of the linear map p -> p(A x) on the coefficients of degree-k forms.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from fractions import Fraction
from functools import cache

from certify.engine.budget import checkpoint

Exponent = tuple[int, ...]
Form = dict[Exponent, Fraction]


@cache
def monomial_basis(variables: int, degree: int) -> tuple[Exponent, ...]:
    """Every exponent tuple of ``variables`` entries summing to ``degree``, descending lexicographic."""
    if variables < 1 or degree < 0:
        raise ValueError(f"a monomial basis needs variables >= 1 and degree >= 0, got {variables}, {degree}")
    if variables == 1:
        return ((degree,),)
    out: list[Exponent] = []
    for first in range(degree, -1, -1):
        out.extend((first,) + rest for rest in monomial_basis(variables - 1, degree - first))
    return tuple(out)


def add_exponents(a: Exponent, b: Exponent) -> Exponent:
    return tuple(x + y for x, y in zip(a, b))


@cache
def _groups(basis: tuple[Exponent, ...]) -> tuple[tuple[Exponent, tuple[tuple[int, int], ...]], ...]:
    groups: dict[Exponent, list[tuple[int, int]]] = {}
    for i, a in enumerate(basis):
        for j, b in enumerate(basis):
            groups.setdefault(add_exponents(a, b), []).append((i, j))
    return tuple((m, tuple(entries)) for m, entries in groups.items())


def gram_groups(basis: Sequence[Exponent]) -> dict[Exponent, tuple[tuple[int, int], ...]]:
    """{m: every ordered pair (i, j) with basis[i] + basis[j] = m}: the entries of a Gram matrix that
    together make the coefficient of x^m in z^T G z (each pair counted once, so (i, j) and (j, i) both)."""
    return dict(_groups(tuple(tuple(a) for a in basis)))


def gram_form(G: Sequence[Sequence[Fraction]], basis: Sequence[Exponent]) -> Form:
    """The coefficients of z(x)^T G z(x) for the monomial vector z of ``basis`` (exact)."""
    out: Form = {}
    for m, entries in gram_groups(basis).items():
        c = sum((Fraction(G[i][j]) for i, j in entries), Fraction(0))
        if c:
            out[m] = c
    return out


def multiply(p: Mapping[Exponent, Fraction], q: Mapping[Exponent, Fraction]) -> Form:
    """The product of two forms, exactly."""
    out: Form = {}
    for a, ca in p.items():
        for b, cb in q.items():
            m = add_exponents(a, b)
            out[m] = out.get(m, Fraction(0)) + ca * cb
    return {m: c for m, c in out.items() if c}


def _linear_forms(A: Sequence[Sequence[Fraction]]) -> tuple[Form, ...]:
    """Row k of A as the linear form (A x)_k."""
    n = len(A)

    def unit(j: int) -> Exponent:
        return tuple(int(i == j) for i in range(n))

    return tuple({unit(j): Fraction(A[k][j]) for j in range(n) if A[k][j]} for k in range(n))


def monomial_images(A: Sequence[Sequence[Fraction]], degree: int) -> dict[Exponent, Form]:
    """{m: (A x)^m} for every monomial m of ``degree``, exactly.

    Built degree by degree, (A x)^m = (A x)^(m - e_k) (A x)_k with k the first variable of m, so each
    image costs one product with a linear form.
    """
    n = len(A)
    rows = _linear_forms(A)
    images: dict[Exponent, Form] = {tuple([0] * n): {tuple([0] * n): Fraction(1)}}
    for k in range(1, degree + 1):
        for m in monomial_basis(n, k):
            checkpoint()  # each image is a product of big forms (12 variables, degree 4: ~0.1 s each)
            first = next(i for i, e in enumerate(m) if e)
            lower = tuple(e - (i == first) for i, e in enumerate(m))
            images[m] = multiply(images[lower], rows[first])
    return {m: images[m] for m in monomial_basis(n, degree)}


def substitute(p: Mapping[Exponent, Fraction], A: Sequence[Sequence[Fraction]]) -> Form:
    """p(A x) for a form p, exactly."""
    if not p:
        return {}
    degree = sum(next(iter(p)))
    images = monomial_images(A, degree)
    out: Form = {}
    for m, c in p.items():
        for mono, d in images[m].items():
            out[mono] = out.get(mono, Fraction(0)) + c * d
    return {m: c for m, c in out.items() if c}


def substitution_matrix(A: Sequence[Sequence[Fraction]], degree: int) -> tuple[tuple[Fraction, ...], ...]:
    """M with coefficients(p(A x)) = M coefficients(p) on the basis :func:`monomial_basis` (n, degree).

    Column j holds the coefficients of (A x)^(basis[j]); exact.
    """
    basis = monomial_basis(len(A), degree)
    index = {m: i for i, m in enumerate(basis)}
    columns = monomial_images(A, degree)
    M = [[Fraction(0)] * len(basis) for _ in basis]
    for j, m in enumerate(basis):
        for mono, c in columns[m].items():
            M[index[mono]][j] = c
    return tuple(tuple(row) for row in M)


def coefficient_vector(p: Mapping[Exponent, Fraction], basis: Sequence[Exponent]) -> tuple[Fraction, ...]:
    """The coefficients of p on ``basis`` (p must not have other monomials)."""
    extra = set(p) - set(basis)
    if extra:
        raise ValueError(f"the form has monomials outside the basis, e.g. {sorted(extra)[0]}")
    return tuple(Fraction(p.get(m, 0)) for m in basis)


__all__ = [
    "Exponent",
    "Form",
    "monomial_basis",
    "add_exponents",
    "gram_groups",
    "gram_form",
    "multiply",
    "monomial_images",
    "substitute",
    "substitution_matrix",
    "coefficient_vector",
]
