"""Search side: relative scales of several leading-eigenvector cycles, so that one invariant polytope can hold them all.

With two or more spectrum-maximising products of the same growth (Kozyakin's pair: A A B and A B B), the
iteration started from all their leading eigenvectors v_1, v_2, ... ends only if each cycle j is scaled by a
factor alpha_j that lies strictly beyond what the other cycles' orbits reach along it (Guglielmi & Protasov,
"Invariant polytopes of sets of matrices with application to regularity of wavelets and subdivisions", SIAM
J. Matrix Anal. Appl. 37 (2016), the balancing of the leading eigenvectors).  Here, in floats:

* the orbit of cycle i alone (images B v of B = A / lambda, kept when outside the current polytope by more than a
  tolerance) approximates the polytope P_i cycle i generates;
* r_ij = 1 / |v_j|_{P_i} is how far along v_j that orbit reaches (0 if it never does);
* scales with alpha_j > alpha_i r_ij for every pair exist iff every cycle of the graph has
  prod r_ij < 1; they are found as potentials in log space (Bellman-Ford) with the largest uniform margin.

The result only proposes start vertices: whether the polytope closes is decided by the exact iteration and
its checker.
"""

from __future__ import annotations

import math
import time
from collections.abc import Sequence
from fractions import Fraction

import numpy as np

from certify.engine.polytope.membership import lp_coefficients

#: an orbit image counts as a new vertex when its gauge exceeds 1 + this
ORBIT_TOLERANCE = 1e-7


def float_orbit(
    normalised: Sequence[np.ndarray], start: np.ndarray, max_vertices: int = 120, deadline: float = math.inf
) -> np.ndarray:
    """Columns: the start vertices and every image B_i v (v a vertex) outside the current polytope, until none is."""
    vertices = [start[:, k] for k in range(start.shape[1])]
    queue = list(range(len(vertices)))
    while queue and len(vertices) < max_vertices and time.perf_counter() < deadline:
        v = vertices[queue.pop(0)]
        for B in normalised:
            w = B @ v
            found = lp_coefficients(np.column_stack(vertices), w)
            if found is None or found[0] > 1 + ORBIT_TOLERANCE:
                vertices.append(w)
                queue.append(len(vertices) - 1)
    return np.column_stack(vertices)


def reach(polytope: np.ndarray, v: np.ndarray) -> float:
    """1 / |v|_P: the largest t with t v in absco(P) (0 when v is outside the span of P)."""
    found = lp_coefficients(polytope, v)
    return 0.0 if found is None or not found[0] > 0 else 1.0 / found[0]


def _feasible(weights: list[list[float]], margin: float) -> list[float] | None:
    """Potentials p with p_j - p_i >= weights[i][j] + margin for every i != j (longest paths), or None (a positive cycle)."""
    r = len(weights)
    p = [0.0] * r
    for _ in range(r + 1):
        changed = False
        for i in range(r):
            for j in range(r):
                if i != j and weights[i][j] > -math.inf and p[i] + weights[i][j] + margin > p[j] + 1e-15:
                    p[j] = p[i] + weights[i][j] + margin
                    changed = True
        if not changed:
            return p
    return None


def balance(
    normalised: Sequence[np.ndarray], cycles: Sequence[np.ndarray], deadline: float = math.inf
) -> list[Fraction] | None:
    """Rational scales alpha_j (alpha_0 = 1) of the cycles (each an n x k_j array of its vertices), or None."""
    orbits = [float_orbit(normalised, c, deadline=deadline) for c in cycles]
    r = len(cycles)
    weights = [
        [-math.inf if i == j or (t := reach(orbits[i], cycles[j][:, 0])) == 0 else math.log(t) for j in range(r)]
        for i in range(r)
    ]
    if _feasible(weights, 0.0) is None:
        return None
    low, high = 0.0, 8.0
    for _ in range(40):  # the largest uniform margin (bisection): the scales then sit in the middle of what works
        mid = (low + high) / 2
        low, high = (mid, high) if _feasible(weights, mid) is not None else (low, mid)
    potentials = _feasible(weights, low) or _feasible(weights, 0.0)
    if potentials is None:  # never: margin 0 was feasible above
        return None
    shift = potentials[0]
    return [Fraction(math.exp(p - shift)).limit_denominator(1000) for p in potentials]


__all__ = ["ORBIT_TOLERANCE", "balance", "float_orbit", "reach"]
