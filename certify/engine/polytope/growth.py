"""Search side: the invariant-polytope iteration, growing V until A_i V / c lies in absco(V) for every A_i.

Guglielmi & Protasov, "Exact computation of joint spectral characteristics of linear operators", Found.
Comput. Math. 13 (2013), and "Invariant polytopes of sets of matrices with application to regularity of
wavelets and subdivisions", SIAM J. Matrix Anal. Appl. 37 (2016): start from given vertices (for the exact
JSR, the leading eigenvector of a candidate spectrum-maximising product and its cyclic images), and for each
vertex v, generation by generation, each image w = A_i v / c is either shown to lie in absco(V) (exact
coefficients, :mod:`certify.engine.polytope.membership`) or becomes a new vertex.  When no new vertex
appears, V is invariant and the coefficients are the certificate that
:func:`certify.engine.polytope.norm.check_invariance` checks.  Every image is exact (field arithmetic), so a
vertex added as an image carries the coefficient 1 on itself, exactly.

The iteration need not end (the candidate product is not spectrum-maximising, its leading eigenvalue is not
simple and dominant, or the set has no extremal polytope norm): it stops at ``max_vertices`` or at a
deadline and returns the reason.  Used with c = lambda for the exact JSR (:mod:`certify.engine.jsr.exact`) and
reusable with any rational c < 1 for a polytopic Lyapunov norm.
"""

from __future__ import annotations

import math
import time
from collections import deque
from collections.abc import Sequence
from dataclasses import dataclass
from fractions import Fraction

import numpy as np

from certify.engine.linalg import Matrix
from certify.engine.polytope.field import Element, NumberField, Vector
from certify.engine.polytope.membership import exact_terms, float_vector
from certify.engine.polytope.norm import Coefficients, PolytopeNorm, Terms, spans

#: the complement vectors of the reducible case are 2^-this times the largest vertex entry
COMPLEMENT_OCTAVES = 4


@dataclass(frozen=True)
class GrowthLimits:
    """When the iteration gives up: vertex count and wall-clock deadline (``time.perf_counter`` seconds)."""

    max_vertices: int = 400
    deadline: float = math.inf


@dataclass(frozen=True)
class Growth:
    """The outcome: ``norm`` and ``coefficients`` when V closed (``reason`` empty), else None and why not."""

    norm: PolytopeNorm | None
    coefficients: Coefficients | None
    vertices: int
    reason: str = ""

    @property
    def closed(self) -> bool:
        return self.norm is not None


class _Polytope:
    """The growing vertex list with exact lookup of +-v and the float copy for the LP."""

    def __init__(self, field: NumberField):
        self.field = field
        self.vertices: list[Vector] = []
        self.index: dict[Vector, int] = {}
        self.floats: list[np.ndarray] = []

    def add(self, v: Vector) -> int:
        self.index[v] = len(self.vertices)
        self.vertices.append(v)
        self.floats.append(float_vector(self.field, v))
        return len(self.vertices) - 1

    def known(self, w: Vector) -> Terms | None:
        """Terms of w when it is 0 or +-(a vertex), exactly."""
        f = self.field
        if all(f.is_zero(x) for x in w):
            return ()
        if w in self.index:
            return ((self.index[w], f.one),)
        minus = tuple(f.neg(x) for x in w)
        if minus in self.index:
            return ((self.index[minus], f.rational(-1)),)
        return None

    def terms(self, w: Vector) -> Terms | None:
        known = self.known(w)
        if known is not None:
            return known
        V = np.column_stack(self.floats)
        return exact_terms(self.field, self.vertices, V, w, float_vector(self.field, w))


def _basis(polytope: _Polytope, n: int) -> tuple[int, ...] | None:
    """n vertex indices whose matrix is exactly invertible (greedy on the float rank, then checked exactly)."""
    V = np.column_stack(polytope.floats)
    chosen: list[int] = []
    for k in np.argsort(-np.linalg.norm(V, axis=0)):
        trial = V[:, chosen + [int(k)]]
        if np.linalg.matrix_rank(trial, tol=1e-9 * max(1.0, float(np.max(np.abs(trial))))) == len(chosen) + 1:
            chosen.append(int(k))
            if len(chosen) == n:
                break
    if len(chosen) < n or not spans(polytope.field, [polytope.vertices[k] for k in chosen]):
        return None
    return tuple(sorted(chosen))


def _close(
    polytope: _Polytope,
    matrices: Sequence[Matrix],
    inverse: Element,
    queue: deque[int],
    found: dict[tuple[int, int], Terms],
    limits: GrowthLimits,
) -> str:
    """Process the queue until every image of every vertex has terms; the reason it stopped early, or ''."""
    field = polytope.field
    while queue:
        j = queue.popleft()
        for i, A in enumerate(matrices):
            if len(polytope.vertices) > limits.max_vertices:
                return f"more than {limits.max_vertices} vertices"
            if time.perf_counter() > limits.deadline:
                return "the time budget ran out"
            w = field.times(inverse, field.image(A, polytope.vertices[j]))
            terms = polytope.terms(w)
            if terms is None:
                k = polytope.add(w)
                queue.append(k)
                terms = ((k, field.one),)
            found[i, j] = terms
    return ""


def _complement(polytope: _Polytope, n: int) -> list[Vector]:
    """Small rational multiples eps e_r of unit vectors completing V to a spanning set (the reducible case)."""
    V = np.column_stack(polytope.floats)
    scale = float(np.max(np.abs(V)))
    eps = Fraction(2) ** (math.floor(math.log2(scale)) - COMPLEMENT_OCTAVES) if scale > 0 else Fraction(1)
    out, columns = [], V
    for r in range(n):
        e = np.zeros(n)
        e[r] = 1.0
        trial = np.column_stack([columns, e])
        if np.linalg.matrix_rank(trial, tol=1e-9 * max(1.0, scale)) > np.linalg.matrix_rank(
            columns, tol=1e-9 * max(1.0, scale)
        ):
            columns = trial
            out.append(tuple(polytope.field.rational(eps if t == r else 0) for t in range(n)))
    return out


def grow_invariant_polytope(
    matrices: Sequence[Matrix],
    field: NumberField,
    factor: Element,
    start: Sequence[Vector],
    limits: GrowthLimits = GrowthLimits(),
) -> Growth:
    """Grow absco(V) from ``start`` until A_i v / factor is in it for every vertex v and matrix A_i.

    If V closes inside a proper invariant subspace, small multiples of unit vectors completing it are added
    once and the iteration continues (it then ends when the quotient grows strictly slower than the factor).
    """
    inverse = field.inverse(factor)
    if inverse is None:
        return Growth(None, None, 0, "the factor has no inverse in the field")
    polytope = _Polytope(field)
    for v in start:
        if polytope.known(v) is None:
            polytope.add(v)
    if not polytope.vertices:
        return Growth(None, None, 0, "no nonzero start vertex")
    found: dict[tuple[int, int], Terms] = {}
    n = len(start[0])
    reason = _close(polytope, matrices, inverse, deque(range(len(polytope.vertices))), found, limits)
    basis = None if reason else _basis(polytope, n)
    if not reason and basis is None:
        added = [polytope.add(v) for v in _complement(polytope, n)]
        reason = _close(polytope, matrices, inverse, deque(added), found, limits)
        basis = None if reason else _basis(polytope, n)
    if reason or basis is None:
        return Growth(None, None, len(polytope.vertices), reason or "the invariant polytope does not span R^n")
    count = len(polytope.vertices)
    coefficients = tuple(tuple(found[i, j] for j in range(count)) for i in range(len(matrices)))
    return Growth(PolytopeNorm(field, tuple(polytope.vertices), basis), coefficients, count)


__all__ = ["COMPLEMENT_OCTAVES", "Growth", "GrowthLimits", "grow_invariant_polytope"]
