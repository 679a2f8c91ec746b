"""Univariate polynomials and 3x3 polynomial matrices with exact rational coefficients.

A polynomial in rho is a tuple of ``Fraction`` coefficients, constant term first, without
trailing zeros (the zero polynomial is ``()``).  A polynomial matrix is a tuple of rows of
polynomials.  These carry M(rho) = P(rho) - A_d(rho)^T P(rho') A_d(rho) of (ratedecrease) on one
piece, whose entries have degree <= 3 and whose determinant has degree <= 9.

No float and no solver here.
"""

from __future__ import annotations

from collections.abc import Sequence
from fractions import Fraction
from typing import Any

from certify.engine.budget import checkpoint
from certify.engine.linalg import ExactMatrix, Matrix

Poly = tuple[Fraction, ...]
PolyMatrix = tuple[tuple[Poly, ...], ...]


def poly(coefficients: Sequence[Any]) -> Poly:
    """The polynomial with these coefficients (constant first), trailing zeros dropped."""
    coeffs = [Fraction(c) for c in coefficients]
    while coeffs and coeffs[-1] == 0:
        coeffs.pop()
    return tuple(coeffs)


def degree(p: Poly) -> int:
    """The degree; -1 for the zero polynomial."""
    return len(p) - 1


def add(p: Poly, q: Poly) -> Poly:
    n = max(len(p), len(q))
    return poly([(p[i] if i < len(p) else 0) + (q[i] if i < len(q) else 0) for i in range(n)])


def subtract(p: Poly, q: Poly) -> Poly:
    return add(p, scale(q, -1))


def scale(p: Poly, c: Fraction | int) -> Poly:
    return poly([c * x for x in p])


def multiply(p: Poly, q: Poly) -> Poly:
    if not p or not q:
        return ()
    out = [Fraction(0)] * (len(p) + len(q) - 1)
    for i, x in enumerate(p):
        if x:
            for j, y in enumerate(q):
                out[i + j] += x * y
    return poly(out)


def evaluate(p: Poly, x: Fraction) -> Fraction:
    """p(x) by Horner's rule, exactly."""
    value = Fraction(0)
    for c in reversed(p):
        value = value * x + c
    return value


def affine_matrix(C0: Matrix, C1: Matrix) -> PolyMatrix:
    """The polynomial matrix C0 + rho C1."""
    return tuple(tuple(poly([C0[i][j], C1[i][j]]) for j in range(len(C0[0]))) for i in range(len(C0)))


def matrix_multiply(X: PolyMatrix, Y: PolyMatrix) -> PolyMatrix:
    n, m, p = len(X), len(Y), len(Y[0])
    out = []
    for i in range(n):
        row = []
        for j in range(p):
            entry: Poly = ()
            for k in range(m):
                entry = add(entry, multiply(X[i][k], Y[k][j]))
            row.append(entry)
        out.append(tuple(row))
    return tuple(out)


def matrix_transpose(X: PolyMatrix) -> PolyMatrix:
    return tuple(tuple(X[i][j] for i in range(len(X))) for j in range(len(X[0])))


def matrix_subtract(X: PolyMatrix, Y: PolyMatrix) -> PolyMatrix:
    return tuple(tuple(subtract(X[i][j], Y[i][j]) for j in range(len(X[0]))) for i in range(len(X)))


def congruence(A: PolyMatrix, X: PolyMatrix) -> PolyMatrix:
    """A^T X A of polynomial matrices."""
    return matrix_multiply(matrix_transpose(A), matrix_multiply(X, A))


def shift_diagonal(M: PolyMatrix, t: Fraction) -> PolyMatrix:
    """M(rho) - t I."""
    return tuple(
        tuple(subtract(M[i][j], poly([t])) if i == j else M[i][j] for j in range(len(M))) for i in range(len(M))
    )


def evaluate_matrix(M: PolyMatrix, x: Fraction) -> ExactMatrix:
    """M(x), exactly."""
    return tuple(tuple(evaluate(p, x) for p in row) for row in M)


def determinant(M: PolyMatrix) -> Poly:
    """det M(rho) of an n x n polynomial matrix, exactly: cofactor expansion up to 3x3, past that the exact
    determinants (Bareiss) at deg + 1 rational points interpolated (deg <= the sum of each row's largest degree)."""
    n = len(M)
    if n == 1:
        return M[0][0]
    if n == 2:
        return subtract(multiply(M[0][0], M[1][1]), multiply(M[0][1], M[1][0]))
    if n != 3:
        return _interpolated_determinant(M)
    total: Poly = ()
    for j, sign in ((0, 1), (1, -1), (2, 1)):
        minor = tuple(tuple(M[i][k] for k in range(3) if k != j) for i in (1, 2))
        total = add(total, scale(multiply(M[0][j], determinant(minor)), sign))
    return total


def _interpolated_determinant(M: PolyMatrix) -> Poly:
    from certify.engine.frozen_affine import determinant as exact_determinant
    from certify.engine.frozen_affine import interpolate

    bound = sum(max((degree(p) for p in row), default=0) for row in M)
    points = [Fraction(k) for k in range(max(bound, 0) + 1)]
    values = []
    for x in points:
        checkpoint()  # one exact n x n determinant per point, degree + 1 of them (n = 16: 49)
        values.append(exact_determinant([list(row) for row in evaluate_matrix(M, x)]))
    return poly(interpolate(points, values))


__all__ = [
    "Poly",
    "PolyMatrix",
    "add",
    "affine_matrix",
    "congruence",
    "degree",
    "determinant",
    "evaluate",
    "evaluate_matrix",
    "matrix_multiply",
    "matrix_subtract",
    "matrix_transpose",
    "multiply",
    "poly",
    "scale",
    "shift_diagonal",
    "subtract",
]
