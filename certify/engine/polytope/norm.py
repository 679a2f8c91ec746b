"""The norm of a balanced polytope, and the exact check that a set of matrices maps it into c times itself.

V = {v_1, ..., v_N} (vectors over a number field Q(lambda), :mod:`certify.engine.polytope.field`) defines the
balanced polytope absco(V) = {sum_k c_k v_k : sum_k |c_k| <= 1} and its gauge
|x|_V = min {sum_k |c_k| : x = sum_k c_k v_k}, a norm on R^n when V spans R^n.

:func:`check_invariance` proves, with exact arithmetic in the field (signs by
:meth:`~certify.engine.polytope.field.NumberField.sign`, never by a float):

1. c > 0, and the ``basis`` vertices form an invertible n x n matrix (exact elimination, every pivot's
   inverse checked), so V spans R^n and |.|_V is a norm;
2. for every matrix A_i and every vertex v_j: A_i v_j - c * sum_k c_ijk v_k is the zero vector, and
   sum_k |c_ijk| <= 1.

Then |A_i v_j|_V <= c for every vertex, so by the triangle inequality |A_i x|_V <= c |x|_V for every x:
the induced norm of every A_i is <= c, every product of length t has norm <= c^t, and JSR{A_i} <= c (the
extremal-norm argument of Guglielmi & Protasov, "Exact computation of joint spectral characteristics of
linear operators", Found. Comput. Math. 13 (2013)).  The induced norm is convex in A, so the bound holds for
every matrix of the convex hull of the set as well (an interval family A0 + rho A1 through its two vertices).
With c < 1 this is a Lyapunov norm whose level sets {|x|_V <= r} are invariant.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from certify.engine.linalg import Matrix
from certify.engine.polytope.field import Element, NumberField, Vector

#: (vertex index k, coefficient c_ijk) of one image A_i v_j; the coefficients of all (i, j): [i][j] -> terms
Terms = tuple[tuple[int, Element], ...]
Coefficients = tuple[tuple[Terms, ...], ...]
#: failure reasons listed one by one before the rest are counted
MAX_REASONS = 6


@dataclass(frozen=True)
class PolytopeNorm:
    """absco(``vertices``) over ``field``; ``basis``: indices of n vertices claimed to span R^n."""

    field: NumberField
    vertices: tuple[Vector, ...]
    basis: tuple[int, ...]

    @property
    def dimension(self) -> int:
        return len(self.vertices[0]) if self.vertices else 0


@dataclass(frozen=True)
class InvarianceCheck:
    """Outcome of :func:`check_invariance`: ``valid`` only if every step of the module docstring is proved."""

    valid: bool
    reasons: tuple[str, ...]
    pairs: int  # (matrix, vertex) pairs proved
    tight: int  # of which sum |c_ijk| = 1 exactly (the image lies on the boundary)

    def to_json(self) -> dict[str, Any]:
        return {"valid": self.valid, "reasons": list(self.reasons), "pairs": self.pairs, "tight": self.tight}


def spans(field: NumberField, vectors: Sequence[Vector]) -> bool:
    """The n vectors (each of length n) form an invertible matrix: Gaussian elimination, every pivot inverted exactly."""
    n = len(vectors)
    if any(len(v) != n for v in vectors):
        return False
    rows = [list(row) for row in zip(*vectors)]  # the matrix whose columns are the vectors
    for col in range(n):
        pivot = next(((r, inv) for r in range(col, n) if (inv := field.inverse(rows[r][col])) is not None), None)
        if pivot is None:
            return False
        r, inv = pivot
        rows[col], rows[r] = rows[r], rows[col]
        for below in range(col + 1, n):
            factor = field.mul(rows[below][col], inv)
            if not field.is_zero(factor):
                rows[below] = [field.sub(x, field.mul(factor, y)) for x, y in zip(rows[below], rows[col])]
    return True


def _basis_problems(norm: PolytopeNorm) -> list[str]:
    n, count = norm.dimension, len(norm.vertices)
    basis = norm.basis
    if len(basis) != n or len(set(basis)) != n or any(not 0 <= k < count for k in basis):
        return [f"basis must name {n} distinct vertices among {count}, got {list(basis)}"]
    if not spans(norm.field, [norm.vertices[k] for k in basis]):
        return ["the basis vertices do not span R^n (the polytope would not define a norm)"]
    return []


def _pair_problem(
    field: NumberField, A: Matrix, factor: Element, norm: PolytopeNorm, j: int, terms: Terms
) -> str | bool:
    """Why A v_j is not in factor * absco(V) by these terms (a str), or whether sum |c| = 1 exactly (a bool)."""
    if any(not 0 <= k < len(norm.vertices) for k, _ in terms):
        return "a coefficient names a vertex that does not exist"
    image = field.image(A, norm.vertices[j])
    claimed = field.times(factor, field.combination(terms, norm.vertices, norm.dimension))
    if not all(field.is_zero(field.sub(x, y)) for x, y in zip(image, claimed)):
        return "A_i v_j != c * sum_k c_ijk v_k"
    total = field.zero
    for _, c in terms:
        s = field.sign(c)
        if s is None:
            return "the sign of a coefficient is undecided"
        total = field.add(total, c if s >= 0 else field.neg(c))
    slack = field.sign(field.sub(field.one, total))
    if slack is None:
        return "the sign of 1 - sum_k |c_ijk| is undecided"
    if slack < 0:
        return "sum_k |c_ijk| > 1"
    return slack == 0


def check_invariance(
    matrices: Sequence[Matrix], factor: Element, norm: PolytopeNorm, coefficients: Coefficients
) -> InvarianceCheck:
    """Prove |A_i x|_V <= factor * |x|_V for every A_i (module docstring); every failing step is named."""
    field = norm.field
    reasons: list[str] = []
    if field.sign(factor) != 1:
        reasons.append("the factor c must be proved > 0")
    if not norm.vertices:
        return InvarianceCheck(False, ("the polytope has no vertex",), 0, 0)
    reasons += _basis_problems(norm)
    if len(coefficients) != len(matrices) or any(len(row) != len(norm.vertices) for row in coefficients):
        reasons.append(f"coefficients must list {len(norm.vertices)} vertices for each of {len(matrices)} matrices")
        return InvarianceCheck(False, tuple(reasons), 0, 0)
    pairs = tight = failures = 0
    for i, A in enumerate(matrices):
        for j, terms in enumerate(coefficients[i]):
            outcome = _pair_problem(field, A, factor, norm, j, terms)
            if isinstance(outcome, str):
                failures += 1
                if failures <= MAX_REASONS:
                    reasons.append(f"matrix {i}, vertex {j}: {outcome}")
                continue
            pairs += 1
            tight += outcome
    if failures > MAX_REASONS:
        reasons.append(f"... and {failures - MAX_REASONS} more (matrix, vertex) pairs fail")
    return InvarianceCheck(not reasons, tuple(reasons), pairs, tight)


__all__ = ["MAX_REASONS", "Coefficients", "InvarianceCheck", "PolytopeNorm", "Terms", "check_invariance", "spans"]
