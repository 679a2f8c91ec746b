"""The parameter-dependent Lyapunov matrix P(rho): affine, or piecewise affine on a grid.

A :class:`Parametrisation` holds a grid rho_L = g_0 < g_1 < ... < g_N = rho_U and the vertex
values P_j = P(g_j) (exact symmetric 3x3, the paper's state xi = [e_k, w_k, w_{k-1}]); between
grid points P is the linear interpolation, so P is continuous and affine on each cell
[g_j, g_{j+1}].  An affine P(rho) = P0 + rho P1 is the one-cell case (grid (rho_L, rho_U)).

Because P is affine on a cell, lambda_min(P(rho)) >= min_j lambda_min(P_j) and
lambda_max(P(rho)) <= max_j lambda_max(P_j) (lambda_min is concave, lambda_max convex), so
P > 0 on the interval iff every P_j > 0.  Everything here is exact.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from fractions import Fraction
from itertools import pairwise
from typing import Any

from certify.engine.linalg import ExactMatrix, Matrix
from certify.errors import ParameterError
from certify.numbers import format_exact, parse_exact

AFFINE = "affine"
PIECEWISE_AFFINE = "piecewise-affine"
KINDS = (AFFINE, PIECEWISE_AFFINE)


def _combine(X: Matrix, Y: Matrix, a: Fraction, b: Fraction) -> ExactMatrix:
    """a X + b Y, exactly."""
    return tuple(tuple(a * X[i][j] + b * Y[i][j] for j in range(len(X[0]))) for i in range(len(X)))


@dataclass(frozen=True)
class Parametrisation:
    """P(rho) by its grid and vertex values; ``kind`` says how the certificate file writes it."""

    grid: tuple[Fraction, ...]
    vertices: tuple[ExactMatrix, ...]
    kind: str = PIECEWISE_AFFINE

    def __post_init__(self) -> None:
        if len(self.grid) < 2 or len(self.vertices) != len(self.grid):
            raise ValueError(
                f"a grid of >= 2 points with one vertex matrix each, got {len(self.grid)} and {len(self.vertices)}"
            )
        if any(b <= a for a, b in pairwise(self.grid)):
            raise ValueError("the grid must be strictly increasing")
        if self.kind == AFFINE and len(self.grid) != 2:
            raise ValueError("an affine P(rho) has one cell")

    @property
    def cells(self) -> int:
        return len(self.grid) - 1

    @property
    def interval(self) -> tuple[Fraction, Fraction]:
        return self.grid[0], self.grid[-1]

    def cell_of(self, x: Fraction) -> int:
        """The cell [g_i, g_{i+1}] holding x (the left one at an interior grid point)."""
        if not self.grid[0] <= x <= self.grid[-1]:
            raise ValueError(f"rho = {x} is outside the grid [{self.grid[0]}, {self.grid[-1]}]")
        for i in range(self.cells):
            if x <= self.grid[i + 1]:
                return i
        return self.cells - 1  # unreachable: x <= grid[-1]

    def on_cell(self, i: int) -> tuple[ExactMatrix, ExactMatrix]:
        """(C0, C1) with P(rho) = C0 + rho C1 on cell i."""
        lo, hi = self.grid[i], self.grid[i + 1]
        width = hi - lo
        C1 = _combine(self.vertices[i + 1], self.vertices[i], 1 / width, -1 / width)
        C0 = _combine(self.vertices[i], C1, Fraction(1), -lo)
        return C0, C1

    def at(self, x: Any) -> ExactMatrix:
        """P(x), exactly."""
        x = Fraction(x)
        i = self.cell_of(x)
        lo, hi = self.grid[i], self.grid[i + 1]
        weight = (x - lo) / (hi - lo)
        return _combine(self.vertices[i], self.vertices[i + 1], 1 - weight, weight)

    def restricted(self, lo: Any, hi: Any) -> Parametrisation:
        """The same P(rho) on a sub-interval [lo, hi]: the grid points inside plus the two ends (exact).

        A certificate of [rho_L, rho_U] restricts to one of any sub-interval at the same delta
        (the admissible pairs are a subset), which is why delta_max(rho_U) cannot grow with rho_U.
        """
        lo, hi = Fraction(lo), Fraction(hi)
        if not self.grid[0] <= lo < hi <= self.grid[-1]:
            raise ValueError("a restriction must be a sub-interval of the grid")
        grid = (lo, *(g for g in self.grid if lo < g < hi), hi)
        kind = AFFINE if self.kind == AFFINE else PIECEWISE_AFFINE
        return Parametrisation(grid, tuple(self.at(g) for g in grid), kind)

    def affine_form(self) -> tuple[ExactMatrix, ExactMatrix]:
        """(P0, P1) of an affine P(rho) = P0 + rho P1 (one cell only)."""
        if self.cells != 1:
            raise ValueError("only a one-cell parametrisation is affine")
        return self.on_cell(0)


def from_affine(P0: Matrix, P1: Matrix, rho: tuple[Fraction, Fraction]) -> Parametrisation:
    """The one-cell parametrisation of P(rho) = P0 + rho P1 on [rho_L, rho_U] (vertex values exact)."""
    lo, hi = rho
    one = Fraction(1)
    return Parametrisation((lo, hi), (_combine(P0, P1, one, lo), _combine(P0, P1, one, hi)), AFFINE)


def uniform_grid(rho_lo: Any, rho_hi: Any, cells: int) -> tuple[Fraction, ...]:
    """rho_L + i (rho_U - rho_L)/cells, i = 0..cells, exactly (the domain of rho is the caller's: a family's rho
    may be <= 0, see :func:`certify.engine.family.rho_interval`)."""
    lo, hi = parse_exact(rho_lo, "rho lower end"), parse_exact(rho_hi, "rho upper end")
    if not lo < hi:
        raise ParameterError(f"rho interval must satisfy lower < upper, got [{format_exact(lo)}, {format_exact(hi)}]")
    if not isinstance(cells, int) or isinstance(cells, bool) or cells < 1:
        raise ValueError(f"cells must be a positive integer, got {cells!r}")
    return tuple(lo + (hi - lo) * Fraction(i, cells) for i in range(cells + 1))


def vertex_weights(grid: Sequence[Fraction], x: Fraction) -> tuple[Fraction, ...]:
    """The interpolation weights w_j(x) with P(x) = sum_j w_j(x) P_j (two neighbours nonzero), exactly."""
    x = Fraction(x)
    for i in range(len(grid) - 1):
        if grid[i] <= x <= grid[i + 1]:
            weight = (x - grid[i]) / (grid[i + 1] - grid[i])
            return tuple(1 - weight if j == i else weight if j == i + 1 else Fraction(0) for j in range(len(grid)))
    raise ValueError(f"rho = {x} is outside the grid")


__all__ = ["AFFINE", "KINDS", "PIECEWISE_AFFINE", "Parametrisation", "from_affine", "uniform_grid", "vertex_weights"]
