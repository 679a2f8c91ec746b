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
    """det M(rho) of a 1x1, 2x2 or 3x3 polynomial matrix (cofactor expansion, exact)."""
    n = len(M)
    if n == 1:
        return M[0][0]
    if n == 2:
        return subtract(multiply(M[0][0], M[1][1]), multiply(M[0][1], M[1][0]))
    if n != 3:
        raise ValueError(f"determinant of a {n}x{n} polynomial matrix is not implemented (3x3 at most)")
    total: Poly = ()
    for j, sign in ((0, 1), (1, -1), (2, 1)):
        minor = tuple(tuple(M[i][k] for k in range(3) if k != j) for i in (1, 2))
        total = add(total, scale(multiply(M[0][j], determinant(minor)), sign))
    return total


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
