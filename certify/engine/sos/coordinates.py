"""Coordinates of a polynomial certificate: y = R S x, exact, with a dyadic balancing R.

A polynomial certificate is written for the matrices A~_i = T A_i T^{-1} in
coordinates y = T x, T = R S.  Any invertible rational T is sound: if
V(y) decreases along A~_i then V(T x) decreases along A_i.  T only matters
for numerics, and it matters a lot:

* **S** is the integer matrix of the Tc-scaled coordinates of (lmi)
  (eta = S xi = [e_k, w_k, w_k - w_{k-1}] for the state xi of (augrec),
  :data:`certify.engine.lmi.SCALING`) for the paper's system, the identity for
  general matrices.
* **R** is the Cholesky factor of a quadratic candidate P (P = R^T R, so
  V = |y|^2 is that quadratic), rounded to a *dyadic* upper-triangular matrix
  (power-of-two diagonal, off-diagonal entries multiples of 2^-:data:`BALANCING_BITS`
  of their row's diagonal).  Its inverse is dyadic too, so A~_i keeps short exact
  entries, and the degree-2d substitution (A~ y)^m stays far below the size cap
  of the certificate file.  Without R (in eta, or eta with a diagonal scaling)
  the paper's degree-8 problem on [0.1, 66] came back with a negative margin
  although the square of a degree-4 certificate is a degree-8 one; with R its
  margin is 4.3 (Tc-scaled, measured).

No solver is imported here (the quadratic candidate is computed by the caller).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from fractions import Fraction
from typing import Any

import numpy as np

from certify.engine.linalg import ExactMatrix, Matrix, matmul

#: fixed-point bits of the off-diagonal entries of R (relative to the diagonal): balancing, not accuracy
BALANCING_BITS = 10


def identity(n: int) -> ExactMatrix:
    return tuple(tuple(Fraction(int(i == j)) for j in range(n)) for i in range(n))


def exact_matrix(rows: Sequence[Sequence[Any]]) -> ExactMatrix:
    return tuple(tuple(Fraction(x) for x in row) for row in rows)


def inverse(M: Matrix) -> ExactMatrix | None:
    """M^{-1} by exact Gauss-Jordan elimination, or None if M is singular."""
    n = len(M)
    work = [[Fraction(x) for x in row] + [Fraction(int(i == j)) for j in range(n)] for i, row in enumerate(M)]
    for col in range(n):
        pivot = next((r for r in range(col, n) if work[r][col] != 0), None)
        if pivot is None:
            return None
        work[col], work[pivot] = work[pivot], work[col]
        lead = work[col][col]
        work[col] = [x / lead for x in work[col]]
        for r in range(n):
            if r != col and work[r][col] != 0:
                factor = work[r][col]
                work[r] = [x - factor * y for x, y in zip(work[r], work[col])]
    return tuple(tuple(row[n:]) for row in work)


def transform(T: Matrix, T_inverse: Matrix, A: Matrix) -> ExactMatrix:
    """T A T^{-1}: the matrix A in the coordinates y = T x, exactly."""
    return matmul(matmul(T, A), T_inverse)


def dyadic_balancing(P: np.ndarray, bits: int = BALANCING_BITS) -> ExactMatrix:
    """A dyadic upper-triangular R with R^T R ~ P (P symmetric, float; only a numerical hint).

    Eigenvalues of P below 1e-9 of the largest are lifted to that floor first (a near-singular
    quadratic candidate still balances the state).  The diagonal of R is rounded to powers of two and
    each off-diagonal entry to a multiple of 2^-bits of its row's diagonal (fixed point, so negligible
    entries become 0), so R is invertible by construction and R^{-1} is dyadic.
    """
    P = (np.asarray(P, dtype=float) + np.asarray(P, dtype=float).T) / 2
    w, U = np.linalg.eigh(P)
    w = np.maximum(w, 1e-9 * max(float(w.max()), 1e-300))
    L = np.linalg.cholesky((U * w) @ U.T)  # P = L L^T, R = L^T
    R = L.T / L[0, 0]  # the first coordinate keeps its scale
    n = len(R)
    out = [[Fraction(0)] * n for _ in range(n)]
    for i in range(n):
        diagonal = Fraction(2) ** round(math.log2(R[i, i]))
        out[i][i] = diagonal
        for j in range(i + 1, n):
            out[i][j] = Fraction(round(R[i, j] / float(diagonal) * 2**bits), 2**bits) * diagonal
    return tuple(tuple(row) for row in out)


__all__ = ["BALANCING_BITS", "identity", "exact_matrix", "inverse", "transform", "dyadic_balancing"]
