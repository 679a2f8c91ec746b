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

import math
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


def _over_common_denominator(forms: Sequence[Mapping[Exponent, Fraction]]) -> tuple[list[dict[Exponent, int]], int]:
    """The forms' coefficients as integers over one denominator d (the lcm of all of theirs): c = n / d exactly."""
    d = math.lcm(*[Fraction(c).denominator for form in forms for c in form.values()])
    return [{m: Fraction(c).numerator * (d // Fraction(c).denominator) for m, c in form.items()} for form in forms], d


def _to_form(numerators: Mapping[Exponent, int], d: int) -> Form:
    return {m: Fraction(n, d) for m, n in numerators.items() if n}


def multiply(p: Mapping[Exponent, Fraction], q: Mapping[Exponent, Fraction]) -> Form:
    """The product of two forms, exactly (integer numerators over the product of the common denominators)."""
    (ip,), dp = _over_common_denominator([p])
    (iq,), dq = _over_common_denominator([q])
    out: dict[Exponent, int] = {}
    for a, ca in ip.items():
        for b, cb in iq.items():
            m = add_exponents(a, b)
            out[m] = out.get(m, 0) + ca * cb
    return _to_form(out, dp * dq)


def _linear_forms(A: Sequence[Sequence[Fraction]]) -> tuple[Form, ...]:
    """Row k of A as the linear form (A x)_k."""
    n = len(A)

    def unit(j: int) -> Exponent:
        return tuple(int(i == j) for i in range(n))

    return tuple({unit(j): Fraction(A[k][j]) for j in range(n) if A[k][j]} for k in range(n))


def monomial_images(A: Sequence[Sequence[Fraction]], degree: int) -> dict[Exponent, Form]:
    """{m: (A x)^m} for every monomial m of ``degree``, exactly.

    Built degree by degree, (A x)^m = (A x)^(m - e_k) (A x)_k with k the first variable of m, so each
    image costs one product with a linear form; in integers: A = N / d with d the lcm of A's denominators,
    (A x)^m = (N x)^m / d^degree.
    """
    n = len(A)
    rows, d = _over_common_denominator(_linear_forms(A))  # every row over one denominator
    images: dict[Exponent, dict[Exponent, int]] = {tuple([0] * n): {tuple([0] * n): 1}}
    for k in range(1, degree + 1):
        for m in monomial_basis(n, k):
            checkpoint()  # each image is a product of big forms (12 variables, degree 4: ~0.1 s each)
            first = next(i for i, e in enumerate(m) if e)
            lower = tuple(e - (i == first) for i, e in enumerate(m))
            product: dict[Exponent, int] = {}
            for a, ca in images[lower].items():
                for b, cb in rows[first].items():
                    mono = add_exponents(a, b)
                    product[mono] = product.get(mono, 0) + ca * cb
            images[m] = {mono: c for mono, c in product.items() if c}
    scale = d**degree
    out: dict[Exponent, Form] = {}
    for m in monomial_basis(n, degree):
        checkpoint()  # each image's Fractions reduce its integers by d^degree (one gcd per coefficient)
        out[m] = _to_form(images[m], scale)
    return out


def substitute(p: Mapping[Exponent, Fraction], A: Sequence[Sequence[Fraction]]) -> Form:
    """p(A x) for a form p, exactly."""
    if not p:
        return {}
    degree = sum(next(iter(p)))
    images = monomial_images(A, degree)
    (coefficients,), dp = _over_common_denominator([p])
    terms = list(p)
    integer_images, di = _over_common_denominator([images[m] for m in terms])
    out: dict[Exponent, int] = {}
    for m, image in zip(terms, integer_images):
        c = coefficients[m]
        for mono, d in image.items():
            out[mono] = out.get(mono, 0) + c * d
    return _to_form(out, dp * di)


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
