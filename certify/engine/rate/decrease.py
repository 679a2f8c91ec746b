"""M(rho) = P(rho) - A_d(rho)^T P(rho'(rho)) A_d(rho) on one piece, as an exact polynomial matrix.

On a piece of :mod:`certify.engine.rate.pieces` P(rho) = C0 + rho C1 (its cell), P(rho') =
D0 + rho' D1 (the cell of rho') with rho' = slope rho + offset, and A_d(rho) = A0 + rho A1 of
(Ad) (affine in rho: A1 = A_d(2) - A_d(1), A0 = A_d(1) - A1, exact).  So

    M(rho) = C0 + rho C1 - (A0 + rho A1)^T (D0 + offset D1 + rho slope D1) (A0 + rho A1),

entries of degree <= 3 in rho, in the paper's coordinates xi.  (The sign of M is the one of
the Tc-scaled condition of (ratedecrease): M/Tc in eta = S xi is the congruence S^-T M S^-1 / Tc.)
"""

from __future__ import annotations

from fractions import Fraction
from typing import Any

from certify.engine.linalg import ExactMatrix, subtract
from certify.engine.linalg import congruence as exact_congruence
from certify.engine.rate.parametrisation import Parametrisation
from certify.engine.rate.pieces import DecreasePiece
from certify.engine.rate.polynomial import PolyMatrix, affine_matrix, congruence, matrix_subtract


def affine_dynamics(system: Any) -> tuple[ExactMatrix, ExactMatrix]:
    """(A0, A1) with A_d(rho) = A0 + rho A1 exactly ((Ad) is affine in rho; evaluated at rho = 1, 2 > 0)."""
    A_one, A_two = system.A_exact(1), system.A_exact(2)
    A1 = subtract(A_two, A_one)
    return subtract(A_one, A1), A1


def decrease_matrix(
    system: Any,
    param: Parametrisation,
    piece: DecreasePiece,
    dynamics: tuple[ExactMatrix, ExactMatrix] | None = None,
) -> PolyMatrix:
    """M(rho) of (ratedecrease) on ``piece`` (exact; ``dynamics`` = :func:`affine_dynamics`, to reuse it)."""
    A0, A1 = affine_dynamics(system) if dynamics is None else dynamics
    middle = (piece.lo + piece.hi) / 2
    C0, C1 = param.on_cell(param.cell_of(middle))
    D0, D1 = param.on_cell(param.cell_of(piece.successor(middle)))
    # P(rho') = D0 + (slope rho + offset) D1 = (D0 + offset D1) + rho (slope D1)
    n = len(D0)
    X0 = tuple(tuple(D0[i][j] + piece.offset * D1[i][j] for j in range(n)) for i in range(n))
    X1 = tuple(tuple(piece.slope * D1[i][j] for j in range(n)) for i in range(n))
    return matrix_subtract(affine_matrix(C0, C1), congruence(affine_matrix(A0, A1), affine_matrix(X0, X1)))


def decrease_at(system: Any, param: Parametrisation, rho: Fraction, rho_next: Fraction) -> ExactMatrix:
    """M(rho, rho') = P(rho) - A_d(rho)^T P(rho') A_d(rho) at one exact pair (for tests and samples)."""
    return subtract(param.at(rho), exact_congruence(system.A_exact(rho), param.at(rho_next)))


__all__ = ["affine_dynamics", "decrease_at", "decrease_matrix"]
