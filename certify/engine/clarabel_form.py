"""The endpoint LMI of Theorem 1 (eq. lmi) in Clarabel's own conic form, without a modelling layer.

The Tc-scaled problem of :mod:`certify.engine.lmi` is tiny (for the paper's 3-state loop 7 variables, three
3x3 PSD cones and one equality), so cvxpy's per-solve work (applying the parameters to its compiled form,
unpacking the result) costs about three times the interior-point solve itself.  Here it is written down once
per state dimension n (1 to 16: the layout below is built once per n and cached):

    maximise t  over  p = svec(P~) (n(n+1)/2 entries), t
    subject to  trace P~ = 1,   P~ >= 0,   sym(mat(K_i vec P~)) - c P~ - t I >= 0   (i = rho_L, rho_U)

in Clarabel's convention  A x + s = b,  s in cones, with each PSD cone in the upper triangle, column
major, off-diagonal entries scaled by sqrt(2).  The columns of A that multiply P~'s entries are the
images of the symmetric basis matrices, so only the two endpoint blocks change between solves.

The result is a candidate, like cvxpy's: the exact check decides (:func:`certify.engine.exact.verify`).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from functools import lru_cache
from typing import Any

import numpy as np

from certify.engine.budget import BUDGET_SPENT, solver_options


def triangle(n: int) -> tuple[tuple[int, int], ...]:
    """The entries (i, j), i <= j, of an n x n symmetric matrix in Clarabel's order: upper triangle, column major."""
    return tuple((i, j) for j in range(n) for i in range(j + 1))


#: upper triangle, column major, of the paper's 3x3: (0,0), (0,1), (1,1), (0,2), (1,2), (2,2)
TRIANGLE = triangle(3)
#: Every status of Clarabel's ``SolverStatus`` by name: cvxpy's name where cvxpy has one of its own (so a solution
#: reads the same whichever layer solved it), else the status itself in cvxpy's style (cvxpy folds these into
#: "solver_error").  None of them decides anything: every finite candidate goes to the exact check.
#: tests/test_lmi.py enumerates the installed enum, so a status a newer Clarabel adds fails a test.
STATUS_NAMES = {
    "Solved": "optimal",
    "AlmostSolved": "optimal_inaccurate",
    "PrimalInfeasible": "infeasible",
    "AlmostPrimalInfeasible": "infeasible_inaccurate",
    "DualInfeasible": "unbounded",
    "AlmostDualInfeasible": "unbounded_inaccurate",
    "MaxIterations": "user_limit",
    "MaxTime": "user_limit",
    "InsufficientProgress": "insufficient_progress",
    "NumericalError": "numerical_error",
    "CallbackTerminated": "callback_terminated",
    "Unsolved": "unsolved",
}
SOLUTION_PRESENT = ("optimal", "optimal_inaccurate")


@dataclass(frozen=True)
class Csc:
    """A matrix in compressed sparse columns, as the attributes Clarabel's Python binding reads from a scipy
    ``csc_matrix`` (it copies ``data``, ``indices``, ``indptr``, ``nnz`` and ``shape``, and asks whether the
    format is canonical: sorted row indices, no duplicates).

    Built here because scipy's constructor (index-dtype checks, a COO detour from dense) cost a fifth of
    each solve of this tiny problem; :func:`csc` gives the same arrays as ``sparse.csc_matrix(M)``
    (tests/test_lmi.py compares them, and the solutions).
    """

    data: np.ndarray
    indices: np.ndarray
    indptr: np.ndarray
    shape: tuple[int, int]
    has_canonical_format: bool = True

    @property
    def nnz(self) -> int:
        return len(self.data)

    def to_scipy(self) -> Any:
        """The same matrix as scipy's ``csc_matrix`` (the fallback for a Clarabel that wants more than these)."""
        from scipy import sparse  # deferred: scipy.sparse is a fifth of a second of every command's start-up

        return sparse.csc_matrix((self.data, self.indices, self.indptr), shape=self.shape)


def csc(M: np.ndarray) -> Csc:
    """The nonzero entries of the dense M, column by column, row indices ascending (what scipy stores)."""
    columns = M.T  # column-major traversal of M
    nonzero = columns != 0
    indptr = np.zeros(M.shape[1] + 1, dtype=np.int32)
    np.cumsum(nonzero.sum(axis=1), out=indptr[1:])
    return Csc(columns[nonzero], np.nonzero(nonzero)[1].astype(np.int32), indptr, (M.shape[0], M.shape[1]))


@dataclass(frozen=True)
class Layout:
    """What the conic data of one state dimension n share: the triangle, the svec scaling, the symmetric basis
    E_k of P~'s entries, the rows that do not depend on the system (trace P~ = 1 and P~ >= 0), and b, q."""

    n: int
    triangle: tuple[tuple[int, int], ...]
    scale: np.ndarray
    basis: tuple[np.ndarray, ...]
    fixed_rows: np.ndarray
    b: np.ndarray
    q: np.ndarray
    zero_objective: Csc  # P = 0 of the (m + 1) x (m + 1) quadratic term

    @property
    def size(self) -> int:
        """n(n+1)/2: the entries of P~ (the variables are these and t)."""
        return len(self.triangle)


@lru_cache(maxsize=17)  # one per state dimension 1..16 (and a spare)
def layout(n: int) -> Layout:
    """The cached :class:`Layout` of dimension n."""
    entries = triangle(n)
    scale = np.array([1.0 if i == j else math.sqrt(2.0) for i, j in entries])
    basis = []
    for i, j in entries:
        E = np.zeros((n, n))
        E[i, j] = E[j, i] = 1.0
        basis.append(E)
    m = len(entries)
    trace = [1.0 if i == j else 0.0 for i, j in entries] + [0.0]
    fixed = np.vstack([trace, np.column_stack([-_svec(E, entries, scale) for E in basis] + [np.zeros(m)])])
    b = np.concatenate([[1.0], np.zeros(3 * m)])
    q = np.concatenate([np.zeros(m), [-1.0]])
    return Layout(n, entries, scale, tuple(basis), fixed, b, q, csc(np.zeros((m + 1, m + 1))))


def _svec(M: np.ndarray, entries: Sequence[tuple[int, int]], scale: np.ndarray) -> np.ndarray:
    return np.asarray(np.array([M[i, j] for i, j in entries]) * scale)


#: the symmetric 3x3 basis matrices E_k of the entries of TRIANGLE (P = sum p_k E_k)
BASIS = list(layout(3).basis)


def svec(M: np.ndarray) -> np.ndarray:
    """Clarabel's svec of a symmetric n x n matrix (upper triangle, column major, off-diagonals x sqrt 2)."""
    lay = layout(len(M))
    return _svec(M, lay.triangle, lay.scale)


@lru_cache(maxsize=17)
def _block_indices(n: int) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(vec E_k as columns, the column-major positions of (i, j) and (j, i) of each triangle entry, svec(I))."""
    lay = layout(n)
    columns = np.column_stack([E.reshape(n * n, order="F") for E in lay.basis])
    upper = np.array([i + j * n for i, j in lay.triangle])
    lower = np.array([j + i * n for i, j in lay.triangle])
    return columns, upper, lower, _svec(np.eye(n), lay.triangle, lay.scale)


def endpoint_block(K: np.ndarray, contraction: float) -> np.ndarray:
    """The n(n+1)/2 x (n(n+1)/2 + 1) block of A for sym(mat(K vec P)) - c P - t I >= 0 (s = -A x); K is n^2 x n^2.

    Column k is -svec(sym(mat(K vec E_k)) - c E_k), all columns at once: K vec E_k adds at most two entries of K
    (E_k has one or two ones), so the product is exact in any summation order and the block is the same as column
    by column.
    """
    n = math.isqrt(len(K))
    lay = layout(n)
    vec_E, upper, lower, identity = _block_indices(n)
    images = K @ vec_E  # column k: vec(mat(K vec E_k)), column-major
    sym = (images[upper] + images[lower]) / 2 - contraction * vec_E[upper]
    return np.column_stack([-(sym * lay.scale[:, None]), identity])


def conic_data(K_lo: np.ndarray, K_hi: np.ndarray, contraction: float) -> tuple[Csc, np.ndarray, Csc, np.ndarray]:
    """(P, q, A, b) of the problem above for the endpoint maps K_lo, K_hi (P = 0: a linear objective)."""
    lay = layout(math.isqrt(len(K_lo)))
    A = np.vstack([lay.fixed_rows, endpoint_block(K_lo, contraction), endpoint_block(K_hi, contraction)])
    return lay.zero_objective, lay.q, csc(A), lay.b


def status_name(status: Any) -> str:
    """The name of a Clarabel status (:data:`STATUS_NAMES`); one this table lacks keeps Clarabel's own name."""
    raw = str(status).split(".")[-1]
    return STATUS_NAMES.get(raw, f"clarabel_{raw}")


def clarabel_settings(eps: float, max_iter: int, overrides: dict[str, Any]) -> Any:
    """Clarabel's settings as cvxpy would pass them: quiet, gap and feasibility tolerances ``eps``, ``max_iter``, then
    ``overrides`` (the solver attempt's, the budget's time limit)."""
    import clarabel  # deferred on purpose: certify verify and the exact checker never load a solver

    options = clarabel.DefaultSettings()
    options.verbose = False
    options.tol_gap_abs = options.tol_gap_rel = options.tol_feas = eps
    options.max_iter = max_iter
    for name, value in overrides.items():
        setattr(options, name, value)
    return options


def solve(
    K_lo: np.ndarray, K_hi: np.ndarray, contraction: float, eps: float, max_iter: int = 200, **settings: Any
) -> tuple[np.ndarray | None, float | None, str]:
    """(P~ or None, t or None, status name) from one Clarabel solve; ``settings`` override Clarabel's defaults.

    P~ is None only when Clarabel's x is not finite: whatever the status, a finite x is a candidate.  The solve is
    bounded by the command's active budget (``time_limit``; not started once it is spent).
    """
    import clarabel  # deferred on purpose: certify verify and the exact checker never load a solver

    limit = solver_options("an endpoint-LMI solve")
    if limit is None:
        return None, None, BUDGET_SPENT
    n = math.isqrt(len(K_lo))
    P, q, A, b = conic_data(K_lo, K_hi, contraction)
    cones = [clarabel.ZeroConeT(1)] + [clarabel.PSDTriangleConeT(n) for _ in range(3)]
    options = clarabel_settings(eps, max_iter, {**settings, **limit})
    try:
        solver = clarabel.DefaultSolver(P, q, A, b, cones, options)
    except AttributeError:  # a Clarabel whose binding reads more of scipy's matrix than Csc has
        solver = clarabel.DefaultSolver(P.to_scipy(), q, A.to_scipy(), b, cones, options)
    solution = solver.solve()
    status = status_name(solution.status)
    x = np.asarray(solution.x, dtype=float)
    lay = layout(n)
    if x.shape != (lay.size + 1,) or not np.all(np.isfinite(x)):
        return None, None, status
    P_scaled = np.asarray(sum(p * E for p, E in zip(x[: lay.size], lay.basis)))
    return P_scaled, float(x[lay.size]), status


__all__ = [
    "Layout",
    "layout",
    "triangle",
    "TRIANGLE",
    "STATUS_NAMES",
    "SOLUTION_PRESENT",
    "status_name",
    "svec",
    "endpoint_block",
    "Csc",
    "csc",
    "conic_data",
    "clarabel_settings",
    "solve",
]
