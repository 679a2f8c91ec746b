"""The Tc-scaled rate-bounded LMIs of (ratedecrease), solved with cvxpy + Clarabel: candidates only.

For a grid g_0 = rho_L < ... < g_N = rho_U, the solver looks for vertex values Q_j (in the
coordinates eta = S xi = [e_k, w_k, w_k - w_{k-1}] of :mod:`certify.engine.lmi`) of a piecewise-affine
P~(rho) = sum_j w_j(rho) Q_j (w_j the interpolation weights) with

    [P~(rho) - A~(rho)^T P~(rho'(rho)) A~(rho)] / Tc - t I >= 0   on every piece of (ratewindow),
    Q_j >= 0,  (1/(N+1)) sum_j trace Q_j = 1,  maximise t.

Modelling decisions
-------------------
* **Tc scaling.**  With A~ = J + Tc G(rho), X = P~(rho'):
  (P~(rho) - A~^T X A~)/Tc = (P~(rho) - J P~(rho) J)/Tc + J (P~(rho) - X) J / Tc
                              - (G^T X J + J X G) - Tc G^T X G,
  and (P~(rho) - X)/Tc is formed from the exact weight differences (w_j(rho) - w_j(rho'))/Tc, so
  nothing of size 1/Tc cancels in floats; the margin t is O(1) from Tc = 1e-3 to 1e-6.
* **A whole piece, not samples.**  On a piece [a, b] (rho = a + (b - a) s, s in [0, 1]) the
  Tc-scaled matrix is a cubic C0 + C1 s + C2 s^2 + C3 s^3 whose coefficients are linear in the
  Q_j.  It is >= t I on [0, 1] iff (matrix Markov-Lukacs) C(s) - t I = s Z^T F Z + (1 - s) Z^T G Z
  with Z = [I; s I] and F, G >= 0 (6 x 6): matching coefficients gives
  C0 - t I = G00,  C1 = F00 - G00 + G01 + G10,  C2 = F01 + F10 - G01 - G10 + G11,  C3 = F11 - G11.
  So the solver imposes the condition on the continuum (a sampled version let it put dips between
  samples that the exact check then refused); the only conservatism left is the class of P.
* **No modelling layer.**  A parametrised cvxpy problem was measured at 8 s (4 cells) to 40 s (8 cells)
  to compile, because each sample's weights touch every vertex.  The problem is one sparse equality
  E x = e over the stacked vector x of all Q_j, t and the PSD slacks (F, G per piece); cvxpy's
  canonicalisation of it (:func:`cvxpy_statement`) took 0.05 s of a 0.1-s solve for 2 cells, so
  :func:`conic_data` writes Clarabel's form directly, as cvxpy's canonical form has it (each symmetric
  block by its triangle).
* **Normalisation.**  t > 0: a strictly feasible candidate with room for rounding; t <= 0: this
  normalised class has none (up to solver accuracy).

Only :func:`certify.engine.rate.check.check_rate_certificate` turns a candidate into a verdict.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

import numpy as np

from certify.engine.budget import BUDGET_SPENT, solver_options
from certify.engine.certificate import rationalize_symmetric
from certify.engine.clarabel_form import STATUS_NAMES, clarabel_settings, triangle
from certify.engine.family import System, is_family, rho_interval
from certify.engine.lmi import scaled_generator, to_original
from certify.engine.rate.certificate import RateCertificate
from certify.engine.rate.parametrisation import AFFINE, PIECEWISE_AFFINE, uniform_grid, vertex_weights
from certify.engine.rate.pieces import DecreasePiece, decrease_pieces
from certify.numbers import nonnegative
from certify.tolerances import LMI_SOLVER_EPS, ROUND_DIGITS

#: cells of the default piecewise-affine grid (measured on the paper's system, rho_L = 0.1: 2 and 4 cells give
#: the same delta_max at rho_U = 100 and 100.8, 4 cells 0.4% more at rho_U = 90 for 2.7x the time; 1 cell
#: (affine) gives about 3x less near the frozen limit)
DEFAULT_CELLS = 2


@dataclass(frozen=True)
class RateSolution:
    """A solver's candidate: vertex values in eta (float), the maximised margin t, and the status."""

    vertices_scaled: tuple[np.ndarray, ...] | None
    grid: tuple[Fraction, ...]
    kind: str
    rho: tuple[Fraction, Fraction]
    delta: Fraction
    margin: float
    status: str
    pieces: int
    seconds: float
    solution_present: bool = False

    @property
    def ok(self) -> bool:
        """The solver returned a finite candidate, whatever its status (only the exact check can certify it)."""
        return self.vertices_scaled is not None


def vertex_maps(system: Any) -> tuple[np.ndarray, ...]:
    """Five n^2 x n^2 maps (column-major vec) whose weighted sum is the Tc-scaled decrease (see the module doc).

    Any system of :mod:`certify.engine.family`: its solver coordinates (S, J) and scale h (Tc for the paper).

    L0: (Q - J Q J)/Tc,  L1: J Q J,  L2: -(G0^T Q J + J Q G0) - Tc G0^T Q G0,
    L3: -(G1^T Q J + J Q G1) - Tc (G0^T Q G1 + G1^T Q G0),  L4: -Tc G1^T Q G1   (G = G0 + rho G1).
    """
    Tc = float(system.scale)
    G_one, G_two = scaled_generator(system, 1), scaled_generator(system, 2)
    G1 = np.array([[float(b - a) for a, b in zip(r1, r2)] for r1, r2 in zip(G_one, G_two)])
    G0 = np.array(G_one, dtype=float) - G1
    J = np.array(system.solver_coordinates[2], dtype=float)
    n, n2 = system.n, system.n**2
    maps: tuple[Callable[[np.ndarray], np.ndarray], ...] = (
        lambda Q: (Q - J @ Q @ J) / Tc,
        lambda Q: J @ Q @ J,
        lambda Q: -(G0.T @ Q @ J + J @ Q @ G0) - Tc * (G0.T @ Q @ G0),
        lambda Q: -(G1.T @ Q @ J + J @ Q @ G1) - Tc * (G0.T @ Q @ G1 + G1.T @ Q @ G0),
        lambda Q: -Tc * (G1.T @ Q @ G1),
    )
    basis = [np.eye(n2)[j].reshape(n, n, order="F") for j in range(n2)]
    return tuple(np.column_stack([f(E).reshape(n2, order="F") for E in basis]) for f in maps)


def piece_maps(
    system: System, grid: Sequence[Fraction], piece: DecreasePiece, maps: Sequence[np.ndarray]
) -> list[dict[int, np.ndarray]]:
    """For s^0..s^3 (rho = a + (b - a) s): {vertex j: n^2 x n^2 map K} with vec(C_m) = sum_j K_mj vec(Q_j).

    The weights are exact on the piece: w_j(rho) = alpha_j + beta_j s, w_j(rho') = gamma_j + eps_j s,
    and (w_j(rho) - w_j(rho'))/Tc is formed exactly before it is rounded.
    """
    a, length, Tc = piece.lo, piece.hi - piece.lo, system.scale
    w_a, w_b = vertex_weights(grid, piece.lo), vertex_weights(grid, piece.hi)
    n_a, n_b = vertex_weights(grid, piece.successor(piece.lo)), vertex_weights(grid, piece.successor(piece.hi))
    L0, L1, L2, L3, L4 = maps
    out: list[dict[int, np.ndarray]] = [{}, {}, {}, {}]
    for j in range(len(grid)):
        alpha, beta, gamma, eps = w_a[j], w_b[j] - w_a[j], n_a[j], n_b[j] - n_a[j]
        if not (alpha or beta or gamma or eps):
            continue
        at_a = L2 + float(a) * L3 + float(a * a) * L4  # the rho-dependent maps at rho = a
        slope = float(length) * L3 + float(2 * a * length) * L4  # their derivative in s
        out[0][j] = float(alpha) * L0 + float((alpha - gamma) / Tc) * L1 + float(gamma) * at_a
        out[1][j] = float(beta) * L0 + float((beta - eps) / Tc) * L1 + float(eps) * at_a + float(gamma) * slope
        out[2][j] = float(eps) * slope + float(gamma * length * length) * L4
        out[3][j] = float(eps * length * length) * L4
    return out


def _upper(n: int) -> list[tuple[int, int]]:
    """The n(n+1)/2 equations of a symmetric n x n identity."""
    return [(i, j) for i in range(n) for j in range(i, n)]


class _Equations:
    """The linear equations E x = e of the problem, as triplets over one stacked variable vector x.

    x = [vec Q_0, ..., vec Q_N, t, then per piece vec F, vec G (2n x 2n) or, for a point piece, vec H (n x n)]
    (column-major vecs).  One sparse equality constraint keeps cvxpy's canonicalisation short.
    """

    def __init__(self, vertices: int, n: int = 3):
        self.n = n
        self.rows: list[int] = []
        self.cols: list[int] = []
        self.vals: list[float] = []
        self.rhs: list[float] = []
        self.t = n * n * vertices
        self.size = self.t + 1
        self.blocks: list[tuple[int, int]] = []  # (offset, order) of every PSD slack block

    def block(self, order: int) -> int:
        offset = self.size
        self.blocks.append((offset, order))
        self.size += order * order
        return offset

    def add(self, terms: dict[int, float], rhs: float = 0.0) -> None:
        row = len(self.rhs)
        for col, val in terms.items():
            if val:
                self.rows.append(row)
                self.cols.append(col)
                self.vals.append(val)
        self.rhs.append(rhs)


def _coefficient_terms(maps_of_power: dict[int, np.ndarray], i: int, j: int, n: int) -> dict[int, float]:
    """Entry (i, j) of the symmetrised coefficient matrix sum_v K_v vec(Q_v), as {column: value}."""
    terms: dict[int, float] = {}
    n2 = n * n
    for v, K in maps_of_power.items():
        row = (K[i + n * j] + K[j + n * i]) / 2
        for c in range(n2):
            terms[n2 * v + c] = terms.get(n2 * v + c, 0.0) + float(row[c])
    return terms


def _minus(terms: dict[int, float], *entries: tuple[int, float]) -> dict[int, float]:
    out = dict(terms)
    for col, val in entries:
        out[col] = out.get(col, 0.0) - val
    return out


def _piece_equations(eq: _Equations, coefficients: list[dict[int, np.ndarray]], point: bool) -> None:
    """C(s) - t I = s Z^T F Z + (1 - s) Z^T G Z (Markov-Lukacs), or C0 - t I = H for a point piece."""
    n = eq.n
    if point:
        H = eq.block(n)
        for i, j in _upper(n):
            eq.add(_minus(_coefficient_terms(coefficients[0], i, j, n), (eq.t, float(i == j)), (H + i + n * j, 1.0)))
        return
    F, G = eq.block(2 * n), eq.block(2 * n)

    def f(r: int, c: int) -> int:  # column of F[r, c]
        return F + r + 2 * n * c

    def g(r: int, c: int) -> int:  # column of G[r, c]
        return G + r + 2 * n * c

    for i, j in _upper(n):
        c0, c1, c2, c3 = (_coefficient_terms(coefficients[m], i, j, n) for m in range(4))
        eq.add(_minus(c0, (eq.t, float(i == j)), (g(i, j), 1.0)))
        eq.add(_minus(c1, (f(i, j), 1.0), (g(i, j), -1.0), (g(i, n + j), 1.0), (g(j, n + i), 1.0)))
        eq.add(
            _minus(
                c2,
                (f(i, n + j), 1.0),
                (f(j, n + i), 1.0),
                (g(i, n + j), -1.0),
                (g(j, n + i), -1.0),
                (g(n + i, n + j), 1.0),
            )
        )
        eq.add(_minus(c3, (f(n + i, n + j), 1.0), (g(n + i, n + j), -1.0)))


def _equations(system: System, grid: Sequence[Fraction], pieces: Sequence[DecreasePiece]) -> _Equations:
    """E x = e of the problem (the module docstring) over the stacked x of the Q_j, t and the PSD slacks."""
    maps = vertex_maps(system)
    n = system.n
    eq = _Equations(len(grid), n)
    eq.add(
        {n * n * v + (n + 1) * d: 1.0 for v in range(len(grid)) for d in range(n)}, float(len(grid))
    )  # sum_j trace Q_j = N + 1
    for piece in pieces:
        _piece_equations(eq, piece_maps(system, grid, piece, maps), piece.hi == piece.lo)
    return eq


def cvxpy_statement(
    system: System, grid: Sequence[Fraction], pieces: Sequence[DecreasePiece]
) -> tuple[Any, list[Any], Any]:
    """(problem, Q_j variables, t) of the same problem in cvxpy: the statement :func:`conic_data` writes in
    Clarabel's form directly (tests/test_rate_search.py solves both)."""
    import cvxpy as cp  # deferred on purpose: the exact checker never loads a solver
    from scipy import sparse

    eq = _equations(system, grid, pieces)
    n = system.n
    Q = [cp.Variable((n, n), PSD=True, name=f"Q{v}") for v in range(len(grid))]
    t = cp.Variable(name="margin")
    slacks = [cp.Variable((order, order), PSD=True) for _, order in eq.blocks]
    x = cp.hstack(
        [cp.vec(q, order="F") for q in Q] + [cp.reshape(t, (1,), order="F")] + [cp.vec(S, order="F") for S in slacks]
    )
    E = sparse.csr_matrix((eq.vals, (eq.rows, eq.cols)), shape=(len(eq.rhs), eq.size))
    return cp.Problem(cp.Maximize(t), [E @ x == np.array(eq.rhs)]), Q, t


@dataclass(frozen=True)
class ConicData:
    """The problem in Clarabel's form  min q^T z  s.t.  A z + s = b,  s in (zero cone, PSD triangle cones).

    z = [t, then the upper triangle (row by row) of each Q_j and of each slack block]: every symmetric block
    carries its n(n+1)/2 entries once, as cvxpy's canonical form of :func:`cvxpy_statement` does, so the
    equality rows are E's columns of (i, j) and (j, i) added and each block's PSD rows are -svec of its entries.
    """

    A: Any  # scipy csc_matrix
    b: np.ndarray
    q: np.ndarray
    equalities: int
    cone_orders: tuple[int, ...]
    vertex_entries: tuple[tuple[tuple[int, ...], ...], ...]  # z index of Q_j[i, k], per vertex


def conic_data(system: System, grid: Sequence[Fraction], pieces: Sequence[DecreasePiece]) -> ConicData:
    """The Clarabel data of the problem (no modelling layer: cvxpy's canonicalisation was half of each solve)."""
    from scipy import sparse

    eq = _equations(system, grid, pieces)
    n = system.n
    blocks = [(n * n * v, n) for v in range(len(grid))] + list(eq.blocks)
    column_of = np.zeros(eq.size, dtype=np.int64)  # x (full vecs) -> z (triangles); t is z[0]
    psd_rows: list[int] = []
    psd_cols: list[int] = []
    psd_vals: list[float] = []
    z = 1
    vertex_entries = []
    for offset, order in blocks:
        index = {}
        for i in range(order):
            for k in range(i, order):
                index[(i, k)] = z
                z += 1
        for i in range(order):
            for k in range(order):
                column_of[offset + i + order * k] = index[(min(i, k), max(i, k))]
        for i, k in triangle(order):  # Clarabel's order: upper triangle, column major, off-diagonals x sqrt 2
            psd_rows.append(len(eq.rhs) + len(psd_rows))
            psd_cols.append(index[(i, k)])
            psd_vals.append(-1.0 if i == k else -math.sqrt(2.0))
        if offset < eq.t:
            vertex_entries.append(tuple(tuple(index[(min(i, k), max(i, k))] for k in range(n)) for i in range(n)))
    column_of[eq.t] = 0
    E = sparse.csr_matrix((eq.vals, (eq.rows, eq.cols)), shape=(len(eq.rhs), eq.size))
    gather = sparse.csr_matrix((np.ones(eq.size), (np.arange(eq.size), column_of)), shape=(eq.size, z))
    psd = sparse.csr_matrix((psd_vals, (psd_rows, psd_cols)), shape=(len(psd_rows) + len(eq.rhs), z))[len(eq.rhs) :]
    A = sparse.vstack([E @ gather, psd], format="csc")
    b = np.concatenate([np.array(eq.rhs), np.zeros(len(psd_rows))])
    q = np.zeros(z)
    q[0] = -1.0  # maximise t
    return ConicData(A, b, q, len(eq.rhs), tuple(order for _, order in blocks), tuple(vertex_entries))


#: the Clarabel statuses cvxpy reports as a solver error (no candidate through cvxpy, none here)
_SOLVER_ERRORS = ("InsufficientProgress", "NumericalError", "CallbackTerminated", "Unsolved")
#: statuses whose iterate is returned as a candidate (cvxpy's SOLUTION_PRESENT)
_SOLUTION_PRESENT = ("optimal", "optimal_inaccurate", "user_limit")


def _solve_conic(data: ConicData, limit: dict[str, Any]) -> tuple[str, np.ndarray | None]:
    """(status, z or None) of one Clarabel solve with the settings the cvxpy statement would be solved with."""
    import clarabel  # deferred on purpose: the exact checker never loads a solver
    from scipy import sparse

    settings = clarabel_settings(LMI_SOLVER_EPS, 200, limit)
    size = len(data.q)
    cones = [clarabel.ZeroConeT(data.equalities)] + [clarabel.PSDTriangleConeT(m) for m in data.cone_orders]
    solution = clarabel.DefaultSolver(sparse.csc_matrix((size, size)), data.q, data.A, data.b, cones, settings).solve()
    raw = str(solution.status).split(".")[-1]
    present = solution.x is not None and solution.z is not None
    if raw == "InsufficientProgress" and present:  # cvxpy's accept_unknown: the kept iterate
        status = "optimal_inaccurate"
    elif raw in _SOLVER_ERRORS or raw not in STATUS_NAMES:
        return f"solver_error: Clarabel stopped with {raw}", None
    else:
        status = STATUS_NAMES[raw]  # cvxpy's names
    return status, (np.asarray(solution.x, dtype=float) if status in _SOLUTION_PRESENT else None)


def solve_rate_lmi(system: Any, rho_lo: Any, rho_hi: Any, delta: Any, cells: int = DEFAULT_CELLS) -> RateSolution:
    """Maximise the Tc-scaled margin of (ratedecrease) for P piecewise affine on ``cells`` uniform cells (1: affine)."""
    rho = rho_interval(system, rho_lo, rho_hi)
    rate = nonnegative(delta, "delta")
    grid = uniform_grid(*rho, cells)
    kind = AFFINE if cells == 1 else PIECEWISE_AFFINE
    pieces = decrease_pieces(rho, rate, grid)
    start = time.perf_counter()
    data = conic_data(system, grid, pieces)
    limit = solver_options("a rate-class solve")
    if limit is None:  # the command's budget is spent: no solve, no candidate
        status, z = BUDGET_SPENT, None
    else:
        status, z = _solve_conic(data, limit)
    seconds = time.perf_counter() - start
    present = status in _SOLUTION_PRESENT
    # whatever the status, finite values are a candidate: the exact check decides
    if z is None or not np.all(np.isfinite(z)):
        return RateSolution(None, grid, kind, rho, rate, float("-inf"), status, len(pieces), seconds, present)
    vertices = tuple(np.array([[z[c] for c in row] for row in entries]) for entries in data.vertex_entries)
    return RateSolution(vertices, grid, kind, rho, rate, float(z[0]), status, len(pieces), seconds, present)


def candidate_certificate(
    system: System, solution: RateSolution, meta: dict[str, Any] | None = None
) -> RateCertificate:
    """Round the solver's vertex values to decimals, map to xi exactly (P = S^T P~ S): an unverified certificate."""
    lo, hi = solution.rho
    if solution.vertices_scaled is None:
        raise ValueError("no candidate to round: the solve returned no vertex values (check .ok first)")
    if solution.kind == AFFINE:
        V0, V1 = solution.vertices_scaled
        slope = (V1 - V0) / float(hi - lo)  # P~(rho) = P0~ + rho P1~
        scaled: tuple[np.ndarray, ...] = (V0 - float(lo) * slope, slope)
    else:
        scaled = solution.vertices_scaled
    matrices = tuple(to_original(rationalize_symmetric(M, ROUND_DIGITS), system) for M in scaled)
    info = {
        "generator": "certify.engine.rate.solve",
        "solver": "CLARABEL",
        "status": solution.status,
        "normalised_margin": solution.margin,
        "pieces": solution.pieces,
        "seconds": solution.seconds,
        "solved_in": "the family's solver coordinates, scaled by h"
        if is_family(system)
        else "eta = [e_k, w_k, w_k - w_{k-1}], Tc-scaled",
        **(meta or {}),
    }
    grid = None if solution.kind == AFFINE else solution.grid
    return RateCertificate(system, solution.rho, solution.delta, solution.kind, matrices, grid, meta=info)


__all__ = [
    "DEFAULT_CELLS",
    "ConicData",
    "RateSolution",
    "candidate_certificate",
    "conic_data",
    "cvxpy_statement",
    "piece_maps",
    "solve_rate_lmi",
    "vertex_maps",
]
