"""The reduction (ratewindow) of the rate-bounded decrease condition to finitely many univariate pieces.

The condition of (ratedecrease) is M(rho, rho') = P(rho) - A_d(rho)^T P(rho') A_d(rho) > 0 for
every rho in I = [rho_L, rho_U] and every rho' in the window
W(rho) = [max(rho_L, rho - delta), min(rho_U, rho + delta)].

* **rho' at finitely many points.**  For fixed rho, M is affine in P(rho'), and P is affine
  in rho' on each cell of the grid, so on each segment of W(rho) between consecutive points of
  E(rho) = {ends of W(rho)} u {grid points in W(rho)} the matrix M(rho, .) is affine: M > 0 at
  the two ends of a segment gives M > 0 on it (a convex combination of positive definite
  matrices, (ratewindow)).  So rho' in E(rho) suffices.
* **The ends are piecewise affine in rho.**  The upper end of W is rho + delta while
  rho <= rho_U - delta, and rho_U (the grid point g_N, within delta of rho) after; the lower end
  is rho - delta while rho >= rho_L + delta, and rho_L = g_0 before.  The clipped ends are grid
  points, so the pairs are exactly
    - "up":     rho' = rho + delta, rho in [rho_L, rho_U - delta]   (only if delta < rho_U - rho_L)
    - "down":   rho' = rho - delta, rho in [rho_L + delta, rho_U]   (only if delta < rho_U - rho_L)
    - "vertex": rho' = g_j,         rho in [g_j - delta, g_j + delta] n I, for every grid point g_j
  and for delta = 0 the single family "frozen": rho' = rho on I.
* **Pieces.**  Each family is split where P(rho) or P(rho') changes cell (at g_j, g_j -+ delta),
  so on a piece both are affine in rho and M(rho) is a polynomial matrix (entries of degree <= 3).

For delta >= rho_U - rho_L every rho' in I is admissible: arbitrary switching.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from fractions import Fraction
from itertools import pairwise
from typing import Any

from certify.numbers import format_exact

UP, DOWN, VERTEX, FROZEN = "up", "down", "vertex", "frozen"


@dataclass(frozen=True)
class DecreasePiece:
    """rho in [lo, hi] with rho' = slope rho + offset (slope 1: a window end, slope 0: a grid point)."""

    lo: Fraction
    hi: Fraction
    slope: int
    offset: Fraction
    family: str

    def successor(self, rho: Fraction) -> Fraction:
        """rho' for this rho."""
        return self.slope * rho + self.offset

    def describe(self) -> str:
        """rho' as text: "rho + 3/2", "rho - 3/2", "rho" or the grid point."""
        if self.slope == 0:
            return format_exact(self.offset)
        if self.offset == 0:
            return "rho"
        return f"rho {'+' if self.offset > 0 else '-'} {format_exact(abs(self.offset))}"

    def to_json(self) -> dict[str, Any]:
        return {
            "rho": [format_exact(self.lo), format_exact(self.hi)],
            "slope": self.slope,
            "offset": format_exact(self.offset),
            "family": self.family,
        }


def _split(lo: Fraction, hi: Fraction, breaks: Sequence[Fraction]) -> list[tuple[Fraction, Fraction]]:
    """[lo, hi] cut at the breakpoints strictly inside (a point interval stays one piece)."""
    points = sorted({lo, hi, *(b for b in breaks if lo < b < hi)})
    if len(points) == 1:
        return [(lo, hi)]
    return list(pairwise(points))


def decrease_pieces(
    rho: tuple[Fraction, Fraction], delta: Fraction, grid: Sequence[Fraction]
) -> tuple[DecreasePiece, ...]:
    """The pieces of (ratewindow) for I = rho, the rate bound delta >= 0 and the grid of P."""
    lo, hi = rho
    delta = Fraction(delta)
    if delta < 0:
        raise ValueError("the rate bound delta must be >= 0")
    if grid[0] != lo or grid[-1] != hi:
        raise ValueError("the grid must start at rho_L and end at rho_U")
    pieces: list[DecreasePiece] = []
    if delta == 0:
        return tuple(DecreasePiece(a, b, 1, Fraction(0), FROZEN) for a, b in _split(lo, hi, grid))
    if delta < hi - lo:
        up_breaks = [*grid, *(g - delta for g in grid)]
        pieces += [DecreasePiece(a, b, 1, delta, UP) for a, b in _split(lo, hi - delta, up_breaks)]
        down_breaks = [*grid, *(g + delta for g in grid)]
        pieces += [DecreasePiece(a, b, 1, -delta, DOWN) for a, b in _split(lo + delta, hi, down_breaks)]
    for g in grid:
        window = (max(lo, g - delta), min(hi, g + delta))
        pieces += [DecreasePiece(a, b, 0, g, VERTEX) for a, b in _split(*window, grid)]
    return tuple(pieces)


__all__ = ["DOWN", "FROZEN", "UP", "VERTEX", "DecreasePiece", "decrease_pieces"]
