"""A finite set of square rational matrices: the input of the joint spectral radius engine.

A switched linear system x_{k+1} = A_{sigma_k} x_k with A_{sigma_k} in the set.  An affine family
{A0 + rho A1 : rho in [lo, hi]} enters through its two vertices A0 + lo A1 and A0 + hi A1: the
joint spectral radius of a set equals that of its convex hull, and the family is the segment
between the vertices (for the sampled loop of (Ad), A_d(rho) = A0 + rho A1 is such a family).
Everything is exact (``Fraction``); :meth:`MatrixSet.floats` is for solvers and searches only.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any

import numpy as np

from certify.engine.family import as_family
from certify.engine.linalg import ExactMatrix, Matrix, to_float
from certify.errors import ParameterError
from certify.numbers import format_exact, parse_exact

#: bounds that keep the exact checks and the lifted SDPs small
MAX_DIMENSION = 16
MAX_MATRICES = 64


def _exact(M: Matrix) -> ExactMatrix:
    """Entries through certify's one number parser: a float by its shortest repr (0.3 is 3/10, not the binary
    fraction Fraction(0.3)), text in ASCII decimal or rational syntax only."""
    return tuple(tuple(parse_exact(x, f"entry [{i}][{j}]") for j, x in enumerate(row)) for i, row in enumerate(M))


@dataclass(frozen=True)
class MatrixSet:
    """Exact square matrices of one dimension; ``origin`` describes where they came from (informative)."""

    matrices: tuple[ExactMatrix, ...]
    origin: Mapping[str, Any] = field(default_factory=dict, compare=False, hash=False)

    def __post_init__(self) -> None:
        mats = tuple(_exact(M) for M in self.matrices)
        if not mats:
            raise ParameterError("a matrix set needs at least one matrix")
        if len(mats) > MAX_MATRICES:
            raise ParameterError(f"at most {MAX_MATRICES} matrices are supported, got {len(mats)}")
        n = len(mats[0])
        if not 1 <= n <= MAX_DIMENSION:
            raise ParameterError(f"the dimension must be between 1 and {MAX_DIMENSION}, got {n}")
        for i, M in enumerate(mats):
            if len(M) != n or any(len(row) != n for row in M):
                raise ParameterError(f"matrix {i} is not {n}x{n} like matrix 0")
        object.__setattr__(self, "matrices", mats)
        object.__setattr__(self, "origin", dict(self.origin) or {"kind": "matrices"})

    @classmethod
    def affine(cls, A0: Matrix, A1: Matrix, lo: Any, hi: Any) -> MatrixSet:
        """The vertices A0 + lo A1, A0 + hi A1 of {A0 + rho A1 : rho in [lo, hi]} (lo <= hi)."""
        lo, hi = parse_exact(lo, "rho lower end"), parse_exact(hi, "rho upper end")
        if hi < lo:
            raise ParameterError(f"rho must satisfy lower <= upper, got [{format_exact(lo)}, {format_exact(hi)}]")
        A0, A1 = _exact(A0), _exact(A1)
        if len(A0) != len(A1) or any(len(r0) != len(r1) for r0, r1 in zip(A0, A1)):
            raise ParameterError("A0 and A1 must have the same shape")
        vertices = [tuple(tuple(a + r * b for a, b in zip(r0, r1)) for r0, r1 in zip(A0, A1)) for r in (lo, hi)]
        unique = vertices[:1] if lo == hi else vertices
        return cls(tuple(unique), {"kind": "affine", "rho": [format_exact(lo), format_exact(hi)]})

    @classmethod
    def of_system(cls, system: Any, lo: Any, hi: Any) -> MatrixSet:
        """The vertex set {A(lo), A(hi)} of any system of :mod:`certify.engine.family` on [lo, hi]: the paper's
        A_d(rho) of (Ad) or an affine family A0 + rho A1 (``system.A0``, ``system.A1``, exact)."""
        family = as_family(system)
        return cls.affine(family.A0, family.A1, lo, hi)

    @property
    def dimension(self) -> int:
        return len(self.matrices[0])

    def __len__(self) -> int:
        return len(self.matrices)

    def scaled_floats(self) -> tuple[list[np.ndarray], int]:
        """(matrices 2^-e as floats, e) with the largest |entry| in [1/2, 2]: no overflow for any rational set.

        JSR(set) = 2^e JSR(returned set) (scaling by a power of two is exact); for searches and solvers only.
        """
        biggest = max(abs(x) for M in self.matrices for row in M for x in row)
        if biggest == 0:
            return [np.zeros((self.dimension, self.dimension)) for _ in self.matrices], 0
        e = biggest.numerator.bit_length() - biggest.denominator.bit_length()
        factor = Fraction(1, 2**e) if e >= 0 else Fraction(2 ** (-e))
        return [to_float([[x * factor for x in row] for row in M]) for M in self.matrices], e

    def to_json(self) -> dict[str, Any]:
        return {
            "dimension": self.dimension,
            "count": len(self),
            "matrices": [[[format_exact(x) for x in row] for row in M] for M in self.matrices],
            "origin": dict(self.origin),
        }


def matrix_set(matrices: Sequence[Matrix]) -> MatrixSet:
    """Convenience: MatrixSet from nested lists of exact numbers (ints, Fractions, decimal strings)."""
    return MatrixSet(tuple(_exact(M) for M in matrices))


__all__ = ["MAX_DIMENSION", "MAX_MATRICES", "MatrixSet", "matrix_set"]
