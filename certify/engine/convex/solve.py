"""SOS search for sos-convex polynomial norms of a finite matrix set (cvxpy + Clarabel): candidates only.

For matrices A_1..A_m (in the coordinates y of :mod:`certify.engine.convex.candidate`), degree 2d and
scale h > 0, :func:`solve_norm` looks for a form V(y) = z_d(y)^T Q z_d(y) and Gram matrices with

    (decay V(y) - V(A_i y)) / h = z^T S_i z,   S_i >= t I         (decrease at every vertex)
    y'^T (nabla^2 V)(y) y'      = w^T G w,     G >= t I           (sos-convexity, w = (y^alpha y'_i))
    Q >= t I,  trace Q = 1,

maximising t.  It is the problem of :class:`certify.engine.sos.solve.SosProblem` (same Bombieri-Weyl
scaled monomials, same solver unit S^_i = h S_i, the same fallbacks of its SOLVER_ATTEMPTS) with the
Hessian Gram G added; the Hessian's coefficient map is computed exactly and rounded once.

:func:`solve_region_norm` is the regional problem of the deployed loop: the decay is fixed
(decay = 1 - c h), the unit ball {V <= 1} must keep every given linear form |l_k^T y| <= 1
(l_k^(2d) <= V: z^T W_k z = V - (l_k^T y)^(2d), W_k >= 0), and a linear objective of V (its value
at a direction, or the largest of several weighted values) is minimised.  :func:`region_norm_attempts` yields
the candidate of each Clarabel setting in turn, so a caller can stop at the first one its exact check accepts.

Only :func:`certify.engine.convex.check.check_convex_certificate` turns a candidate into a verdict.
"""

from __future__ import annotations

import dataclasses
import math
import time
import warnings
from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from fractions import Fraction
from functools import lru_cache
from typing import Any

import numpy as np

from certify.engine.budget import BUDGET_SPENT, solver_options
from certify.engine.convex.hessian import hessian_basis
from certify.engine.linalg import ExactMatrix
from certify.engine.sos.polynomial import Exponent, gram_groups, monomial_basis, substitution_matrix
from certify.engine.sos.solve import SOLVER_ATTEMPTS, _multinomial, exact_matrices, monomial_weights
from certify.tolerances import LMI_SOLVER_EPS


@dataclass(frozen=True)
class NormCandidate:
    """A solver's candidate (a hint).  Q, S_i, G, W_k are float Gram matrices in the plain monomials:
    V = z^T Q z, z^T S_i z = (decay V - V(A_i y)) / scale, w^T G w = the Hessian form, z^T W_k z = V - l_k^(2d).
    ``margin`` is the margin the returned matrices exhibit (-inf if the solver returned nothing)."""

    degree: int
    basis: tuple[Exponent, ...]
    hessian_basis: tuple[Exponent, ...]
    Q: np.ndarray | None
    S: tuple[np.ndarray, ...] | None
    G: np.ndarray | None
    margin: float
    status: str
    seconds: float
    decay: Fraction
    scale: Fraction
    W: tuple[np.ndarray, ...] = ()
    objective: float | None = None
    trace: float = 1.0  # trace Q / N in the solver's scaled monomials (the regional margins are relative to it)

    @property
    def ok(self) -> bool:
        return self.Q is not None and self.margin > 0


def decay_operator(A: ExactMatrix, degree: int, decay: Fraction) -> np.ndarray:
    """decay I - M(A) on the degree-``degree`` coefficients (exact, then float) in the scaled basis."""
    M = substitution_matrix(A, degree)
    K = len(M)
    exact = [[(decay if i == j else 0) - M[i][j] for j in range(K)] for i in range(K)]
    mu = monomial_weights(len(A), degree)
    return np.asarray(np.array([[float(x) for x in row] for row in exact]) * mu[None, :] / mu[:, None])


def _hessian_weights(variables: int, half_degree: int) -> np.ndarray:
    """sqrt(multinomial(d - 1; alpha)) for x^alpha y_i of :func:`hessian_basis` (Bombieri-Weyl in x)."""
    return np.array([math.sqrt(_multinomial(e[:variables])) for e in hessian_basis(variables, half_degree)])


def _bihomogeneous_weight(exponent: Exponent, variables: int) -> float:
    return math.sqrt(_multinomial(exponent[:variables]) * _multinomial(exponent[variables:]))


class _Blocks:
    """The scaled coefficient maps shared by both problems: z'^T X z' -> coefficients, and the Hessian's."""

    def __init__(self, variables: int, half_degree: int):
        n, d = variables, half_degree
        self.basis = monomial_basis(n, d)
        big = monomial_basis(n, 2 * d)
        self.N, self.K = len(self.basis), len(big)
        index = {m: k for k, m in enumerate(big)}
        self.c, self.mu = monomial_weights(n, d), monomial_weights(n, 2 * d)
        self.C = np.zeros((self.K, self.N * self.N))
        for m, entries in gram_groups(self.basis).items():
            for i, j in entries:
                self.C[index[m], i * self.N + j] = self.c[i] * self.c[j] / self.mu[index[m]]
        self.hbasis = hessian_basis(n, d)
        groups = gram_groups(self.hbasis)
        monomials = list(groups)
        row = {m: k for k, m in enumerate(monomials)}
        self.M = len(self.hbasis)
        self.cH = _hessian_weights(n, d)
        muH = np.array([_bihomogeneous_weight(m, n) for m in monomials])
        self.CH = np.zeros((len(monomials), self.M * self.M))
        for m, entries in groups.items():
            for i, j in entries:
                self.CH[row[m], i * self.M + j] = self.cH[i] * self.cH[j] / muH[row[m]]
        # Hessian coefficients (scaled by muH) from the scaled coefficients w of V (v = mu w)
        self.Hmap = np.zeros((len(monomials), self.K))
        for col, m in enumerate(big):
            for i in range(n):
                for j in range(n):
                    factor = m[i] * (m[j] - (i == j))
                    if factor:
                        key = tuple(e - (k == i) - (k == j) for k, e in enumerate(m)) + tuple(
                            (k == i) + (k == j) for k in range(n)
                        )
                        self.Hmap[row[key], col] += factor * self.mu[col] / muH[row[key]]

    def plain(self, G: np.ndarray) -> np.ndarray:
        return np.asarray(self.c[:, None] * G * self.c[None, :])

    def plain_hessian(self, G: np.ndarray) -> np.ndarray:
        return np.asarray(self.cH[:, None] * G * self.cH[None, :])


@lru_cache(maxsize=16)
def blocks(variables: int, half_degree: int) -> _Blocks:
    return _Blocks(variables, half_degree)


def _solved(*variables: Any) -> list[np.ndarray] | None:
    """The values of solved cvxpy variables; None if one is missing or not finite."""
    values = [v.value for v in variables]
    if any(v is None or not np.all(np.isfinite(v)) for v in values):
        return None
    return values


def _solve(problem: Any, options: dict[str, Any]) -> str:
    import cvxpy as cp  # deferred on purpose: the exact checker never loads a solver

    limit = solver_options("a convex-norm solve")
    if limit is None:  # the command's budget is spent: no solve
        return BUDGET_SPENT
    try:
        with warnings.catch_warnings():  # "solution may be inaccurate": the status says so, the exact check decides
            warnings.simplefilter("ignore", UserWarning)
            problem.solve(
                solver=cp.CLARABEL,
                tol_gap_abs=LMI_SOLVER_EPS,
                tol_gap_rel=LMI_SOLVER_EPS,
                tol_feas=LMI_SOLVER_EPS,
                max_iter=200,
                **options,
                **limit,
            )
        return str(problem.status)
    except cp.error.SolverError as exc:
        return f"solver_error: {exc}"


def _min_eig(G: np.ndarray) -> float:
    return float(np.linalg.eigvalsh((G + G.T) / 2)[0])


class NormProblem:
    """The parametrised (DPP) max-margin problem of one (n, d, m); re-solve with :meth:`solve`."""

    def __init__(self, variables: int, half_degree: int, count: int):
        import cvxpy as cp  # deferred on purpose: the exact checker never loads a solver

        b = self.b = blocks(variables, half_degree)
        self.Q = cp.Variable((b.N, b.N), symmetric=True)
        self.S = [cp.Variable((b.N, b.N), symmetric=True) for _ in range(count)]
        self.G = cp.Variable((b.M, b.M), symmetric=True)
        self.t = cp.Variable()
        self.D = [cp.Parameter((b.K, b.K)) for _ in range(count)]
        w = b.C @ cp.vec(self.Q, order="C")
        constraints = [
            cp.trace(self.Q) == 1,
            self.Q >> self.t * np.eye(b.N),
            b.CH @ cp.vec(self.G, order="C") == b.Hmap @ w,
            self.G >> self.t * np.eye(b.M),
        ]
        for S, D in zip(self.S, self.D):
            constraints += [b.C @ cp.vec(S, order="C") == D @ w, S >> self.t * np.eye(b.N)]
        self.problem = cp.Problem(cp.Maximize(self.t), constraints)

    def solve(self, operators: Sequence[np.ndarray]) -> tuple[str, float, Any]:
        """(status, exhibited margin, (Q, S, G) in plain monomials) of the best of SOLVER_ATTEMPTS."""
        for parameter, D in zip(self.D, operators):
            parameter.value = D
        best: tuple[str, float, Any] = ("not solved", -math.inf, None)
        for options in SOLVER_ATTEMPTS:
            status = _solve(self.problem, options)
            values = _solved(self.Q, self.G, self.t, *self.S)
            if values is None:
                continue
            Q, G, t, *S = values
            exhibited = min([float(t)] + [_min_eig(X) for X in [Q, G, *S]])
            if exhibited > best[1]:
                plain = (
                    self.b.plain((Q + Q.T) / 2),
                    tuple(self.b.plain((X + X.T) / 2) for X in S),
                    self.b.plain_hessian((G + G.T) / 2),
                )
                best = (status, exhibited, plain)
            if status == "optimal" and exhibited > 0 and exhibited >= 0.5 * float(t):
                break
        return best


@lru_cache(maxsize=16)
def norm_problem(variables: int, half_degree: int, count: int) -> NormProblem:
    return NormProblem(variables, half_degree, count)


def solve_norm(
    matrices: Sequence[Sequence[Sequence[Any]]], degree: int, *, decay: Any = 1, scale: Any = 1
) -> NormCandidate:
    """Maximise the margin t of the module docstring's max-margin problem (a candidate only).

    The solver works in the unit S^_i = scale S_i (t^ = scale t) like :func:`certify.engine.sos.solve.solve_sos`;
    the returned margin and S_i are in the file's unit (divided by scale).
    """
    start = time.perf_counter()
    exact = exact_matrices(matrices)
    if degree < 2 or degree % 2:
        raise ValueError(f"degree must be even and >= 2, got {degree}")
    g, s = Fraction(decay), Fraction(scale)
    problem = norm_problem(len(exact[0]), degree // 2, len(exact))
    status, margin, grams = problem.solve([decay_operator(A, degree, g) for A in exact])
    seconds = time.perf_counter() - start
    b = problem.b
    if grams is None:
        return NormCandidate(degree, b.basis, b.hbasis, None, None, None, -math.inf, status, seconds, g, s)
    Q, S, G = grams
    unit = float(s)
    return NormCandidate(
        degree, b.basis, b.hbasis, Q, tuple(x / unit for x in S), G, margin / unit, status, seconds, g, s
    )


def power_coefficients(direction: Sequence[float], degree: int) -> np.ndarray:
    """The scaled coefficients w of (l^T y)^degree (Bombieri-Weyl: w_m = multinomial(m) l^m / mu_m)."""
    n = len(direction)
    basis = monomial_basis(n, degree)
    mu = monomial_weights(n, degree)
    return np.asarray(
        np.array([_multinomial(m) * np.prod([direction[k] ** m[k] for k in range(n)]) for m in basis]) / mu
    )


def evaluation_row(point: Sequence[float] | np.ndarray, degree: int) -> np.ndarray:
    """r with V(point) = r . w for the scaled coefficients w of V (v_m = mu_m w_m)."""
    n = len(point)
    basis = monomial_basis(n, degree)
    mu = monomial_weights(n, degree)
    return np.asarray(np.array([np.prod([point[k] ** m[k] for k in range(n)]) for m in basis]) * mu)


def region_norm_attempts(
    matrices: Sequence[ExactMatrix],
    degree: int,
    *,
    decay: Fraction,
    scale: Fraction,
    bounded: Sequence[Sequence[float]],
    targets: Sequence[tuple[Sequence[float] | np.ndarray, float]],
    margin: float = 1e-7,
) -> Iterator[NormCandidate]:
    """The candidate of each of SOLVER_ATTEMPTS in turn (those with a finite solution) for the regional problem:
    min tau with V(p_j) <= tau weight_j for every (p_j, weight_j) of ``targets``, subject to the decrease at
    ``decay``, sos-convexity, and (l_k^T y)^(2d) <= V for every l_k of ``bounded`` (an SOS certificate each);
    every Gram >= ``margin`` (trace Q / N) I (in the solver's scaled monomials: relative to the size of V) so that
    rounding keeps them definite.  Lazy: a caller that stops at the first candidate its exact check accepts runs
    one solve, whatever the status says (``optimal_inaccurate`` candidates often pass)."""
    import cvxpy as cp  # deferred on purpose: the exact checker never loads a solver

    start = time.perf_counter()
    b = blocks(len(matrices[0]), degree // 2)
    Q = cp.Variable((b.N, b.N), symmetric=True)
    S = [cp.Variable((b.N, b.N), symmetric=True) for _ in matrices]
    W = [cp.Variable((b.N, b.N), symmetric=True) for _ in bounded]
    G = cp.Variable((b.M, b.M), symmetric=True)
    tau = cp.Variable()
    w = b.C @ cp.vec(Q, order="C")
    eye_N, eye_M = np.eye(b.N), np.eye(b.M)
    # margins relative to the size of V (trace Q / N): the corners fix V's scale, which differs from box to box
    floor = margin * cp.trace(Q) / b.N
    cons = [Q >> floor * eye_N, b.CH @ cp.vec(G, order="C") == b.Hmap @ w, G >> floor * eye_M]
    for Si, A in zip(S, matrices):
        D = decay_operator(A, degree, decay) / float(scale)
        cons += [b.C @ cp.vec(Si, order="C") == D @ w, Si >> floor * eye_N]
    for Wk, form in zip(W, bounded):
        cons += [b.C @ cp.vec(Wk, order="C") == w - power_coefficients(form, degree), Wk >> floor * eye_N]
    for point, weight in targets:
        cons.append(evaluation_row(point, degree) @ w <= tau * weight)
    problem = cp.Problem(cp.Minimize(tau), cons)

    def sym(X: Any) -> np.ndarray:  # a solved cvxpy variable's symmetric part
        return np.asarray((X.value + X.value.T) / 2)

    for options in SOLVER_ATTEMPTS:
        status = _solve(problem, options)
        values = [X.value for X in [Q, G, *S, *W]]
        if status not in cp.settings.SOLUTION_PRESENT or any(v is None or not np.all(np.isfinite(v)) for v in values):
            continue
        Qv, Gv, *rest = (sym(X) for X in [Q, G, *S, *W])
        yield NormCandidate(
            degree,
            b.basis,
            b.hbasis,
            b.plain(Qv),
            tuple(b.plain(X) for X in rest[: len(S)]),
            b.plain_hessian(Gv),
            min(_min_eig(X) for X in [Qv, Gv, *rest]),
            status,
            time.perf_counter() - start,
            decay,
            scale,
            W=tuple(b.plain(X) for X in rest[len(S) :]),
            objective=float(np.asarray(tau.value)),  # SOLUTION_PRESENT above: tau has a value
            trace=float(np.trace(Qv)) / b.N,
        )


def solve_region_norm(
    matrices: Sequence[ExactMatrix],
    degree: int,
    *,
    decay: Fraction,
    scale: Fraction,
    bounded: Sequence[Sequence[float]],
    targets: Sequence[tuple[Sequence[float] | np.ndarray, float]],
    margin: float = 1e-7,
) -> NormCandidate:
    """The regional problem of :func:`region_norm_attempts`: the first attempt whose matrices exhibit the imposed
    margin at a clean convergence, else the one exhibiting the largest margin (a Q-less candidate if none)."""
    start = time.perf_counter()
    best: NormCandidate | None = None
    for candidate in region_norm_attempts(
        matrices, degree, decay=decay, scale=scale, bounded=bounded, targets=targets, margin=margin
    ):
        if best is None or candidate.margin > best.margin:
            best = candidate
        if candidate.status == "optimal" and candidate.margin >= 0.5 * margin * candidate.trace:
            break
    if best is None:
        b = blocks(len(matrices[0]), degree // 2)
        seconds = time.perf_counter() - start
        return NormCandidate(
            degree, b.basis, b.hbasis, None, None, None, -math.inf, "not solved", seconds, decay, scale
        )
    return dataclasses.replace(best, seconds=time.perf_counter() - start)


__all__ = [
    "NormCandidate",
    "NormProblem",
    "norm_problem",
    "solve_norm",
    "solve_region_norm",
    "region_norm_attempts",
    "decay_operator",
    "power_coefficients",
    "evaluation_row",
    "blocks",
]
