"""SOS search for polynomial Lyapunov functions of a finite matrix set (cvxpy + Clarabel): candidates only.

For matrices A_1..A_m (in the coordinates of :mod:`certify.engine.sos.coordinates`),
degree 2d, gamma > 0 and scale > 0, :func:`solve_sos` looks for a form
V(y) = z_d(y)^T Q z_d(y) and Gram matrices S_i with

    (gamma^(2d) V(y) - V(A_i y)) / scale = z_d(y)^T S_i z_d(y),   S_i >= t I,   Q >= scale t I,   trace Q = 1,

maximising the margin t.  For the paper's system the matrices are the two
vertex matrices A_d(rho_L), A_d(rho_U) of (Ad), gamma = 1 and scale = Tc: the
decrease is divided by Tc, so t is O(1) from Tc = 1e-3 down to 1e-6 (like the
Tc-scaled (lmi) of :mod:`certify.engine.lmi`).  t > 0 is a strictly feasible
candidate with room for rounding; t <= 0 means this normalised class has none
(up to solver accuracy).  Only :func:`certify.engine.sos.check.check_polynomial_certificate`
turns a candidate into a verdict.

Modelling decisions
-------------------
* **Coefficients are exact.**  V -> (gamma^(2d) V - V(A y)) / scale is a linear map on
  the K coefficients of degree-2d forms; its K x K matrix is computed in
  ``Fraction`` arithmetic (:func:`certify.engine.sos.polynomial.substitution_matrix`)
  and rounded once, so the O(Tc) cancellation of V(y) - V(A y) never happens in floats.
* **Scaled monomials.**  The solver works with z'_a = sqrt(multinomial(d; a)) y^a
  and coefficients w_m = v_m / sqrt(multinomial(2d; m)) (the Bombieri-Weyl
  scaling, in which |y|^(2d) has Gram matrix I and p -> p(A y) has norm at most
  |A|^(2d)); Q and S_i are returned in the plain monomial basis of the certificate.
* **One magnitude for every PSD block.**  The solver variables are S^_i = scale S_i
  and t^ = scale t (a change of variables ``variable_scale``; the problem and the
  reported Tc-scaled t are the same).  Interior-point methods share one barrier
  parameter across cones; with the S_i themselves (~1/Tc beside trace Q = 1)
  Clarabel stopped with NumericalError on the paper's degree-8 problem (with the
  default settings only), and with the fallbacks of :data:`SOLVER_ATTEMPTS` it
  reports "optimal_inaccurate" and loses margin at Tc = 1e-6 (degree 8 on
  [0.1, 6600]: t = 0.88 against 3.98; measured by ``benchmarks/bench_sos.py``).
* **Positivity tie.**  Q >= scale t I (in the solver's unit: Q >= t^ I) keeps V
  strictly positive with the same margin that the decrease has, so rounding Q
  cannot break Q > 0 before it breaks the decrease.
* **Exhibited margin.**  The reported margin is the one the returned matrices
  have (min of t and the float lambda_min of S_i, Q): near the frontier Clarabel
  reported "optimal" with t > 0 and lambda_min(S_i) < 0; then the next of
  :data:`SOLVER_ATTEMPTS` is tried.
* **Structure.**  S_i lives on the degree-d basis (N x N); the coefficient map
  z^T S z -> y^(2d) coefficients sums disjoint entry groups
  (:func:`certify.engine.sos.polynomial.gram_groups`), K equalities per vertex.
* **DPP.**  One problem per (n, d, m) with the K x K decrease matrices as
  parameters, re-solved for every interval and gamma.
"""

from __future__ import annotations

import math
import time
import warnings
from collections.abc import Sequence
from dataclasses import dataclass
from fractions import Fraction
from functools import lru_cache
from typing import Any

import numpy as np

from certify.engine.budget import BUDGET_SPENT, solver_options
from certify.engine.linalg import ExactMatrix
from certify.engine.sos.polynomial import Exponent, gram_groups, monomial_basis, substitution_matrix
from certify.numbers import parse_exact
from certify.tolerances import LMI_SOLVER_EPS

#: Clarabel settings tried in turn until one gives a consistent positive margin (the exact check decides anyway)
SOLVER_ATTEMPTS: tuple[dict[str, Any], ...] = (
    {},
    {"direct_solve_method": "qdldl"},
    {"max_step_fraction": 0.9},
    {"equilibrate_enable": False},
    {"static_regularization_constant": 1e-7},
)


@dataclass(frozen=True)
class SosCandidate:
    """A solver's candidate (a hint: only the exact check can certify it).

    ``Q`` and ``S`` are float Gram matrices on ``basis`` (plain monomials): V = z^T Q z and
    z^T S_i z = (gamma^(2d) V - V(A_i y)) / scale.  ``margin`` is the margin the returned matrices exhibit
    (min of the solver's t and the float lambda_min of S_i, and of Q / scale, in the scaled monomials z'),
    ``solver_margin`` the solver's t; both -inf if the solver returned nothing.
    """

    degree: int
    basis: tuple[Exponent, ...]
    Q: np.ndarray | None
    S: tuple[np.ndarray, ...] | None
    margin: float
    status: str
    seconds: float
    gamma: Fraction
    scale: Fraction
    solver_margin: float = -math.inf
    attempt: int = 0  # which of SOLVER_ATTEMPTS produced it (1-based)

    @property
    def ok(self) -> bool:
        """The solver returned matrices with a positive exhibited margin (still only a hint)."""
        return self.Q is not None and self.margin > 0


def _multinomial(exponent: Exponent) -> int:
    out = math.factorial(sum(exponent))
    for e in exponent:
        out //= math.factorial(e)
    return out


def monomial_weights(variables: int, degree: int) -> np.ndarray:
    """sqrt(multinomial(degree; a)) for every a of :func:`monomial_basis` (the Bombieri-Weyl scaling)."""
    return np.array([math.sqrt(_multinomial(a)) for a in monomial_basis(variables, degree)])


def exact_matrices(matrices: Sequence[Sequence[Sequence[Any]]]) -> tuple[ExactMatrix, ...]:
    """Square matrices of one size with exact entries (floats are read through their repr)."""
    out = tuple(
        tuple(tuple(parse_exact(x, f"matrices[{k}][{i}][{j}]") for j, x in enumerate(row)) for i, row in enumerate(A))
        for k, A in enumerate(matrices)
    )
    n = len(out[0]) if out else 0
    if n == 0 or any(len(A) != n or any(len(row) != n for row in A) for A in out):
        raise ValueError("solve_sos needs a non-empty list of square matrices of one size")
    return out


def decrease_operator(A: ExactMatrix, degree: int, gamma: Fraction) -> np.ndarray:
    """gamma^degree I - M(A) on the degree-``degree`` coefficients, exact then float, in the scaled basis."""
    M = substitution_matrix(A, degree)
    g = gamma**degree
    K = len(M)
    exact = [[(g if i == j else 0) - M[i][j] for j in range(K)] for i in range(K)]
    mu = monomial_weights(len(A), degree)
    return np.asarray(np.array([[float(x) for x in row] for row in exact]) * mu[None, :] / mu[:, None])


class SosProblem:
    """The parametrised (DPP) cvxpy problem of one (n, d, m); re-solve with :meth:`solve`."""

    def __init__(self, variables: int, half_degree: int, count: int):
        import cvxpy as cp  # deferred on purpose: the exact checker never loads a solver

        self.variables, self.half_degree, self.count = variables, half_degree, count
        self.basis = monomial_basis(variables, half_degree)
        big = monomial_basis(variables, 2 * half_degree)
        N, K = len(self.basis), len(big)
        index = {m: k for k, m in enumerate(big)}
        c, mu = monomial_weights(variables, half_degree), monomial_weights(variables, 2 * half_degree)
        C = np.zeros((K, N * N))  # coefficient map of z'^T G z' on the scaled coefficients w
        for m, entries in gram_groups(self.basis).items():
            for i, j in entries:
                C[index[m], i * N + j] = c[i] * c[j] / mu[index[m]]
        self.Q = cp.Variable((N, N), symmetric=True, name="Q_scaled")
        self.S = [cp.Variable((N, N), symmetric=True, name=f"S{i}_scaled") for i in range(count)]
        self.t = cp.Variable(name="margin_scaled")
        self.D = [cp.Parameter((K, K), name=f"decrease{i}") for i in range(count)]
        self.tie = cp.Parameter(nonneg=True, name="positivity_tie")  # scale / kappa: Q >= scale t I in any unit
        w = C @ cp.vec(self.Q, order="C")
        constraints = [cp.trace(self.Q) == 1, self.Q >> (self.tie * self.t) * np.eye(N)]
        for S, D in zip(self.S, self.D):
            constraints += [C @ cp.vec(S, order="C") == D @ w, S >> self.t * np.eye(N)]
        self.problem = cp.Problem(cp.Maximize(self.t), constraints)
        assert self.problem.is_dpp()
        self.weights = c

    def solve(self, operators: Sequence[np.ndarray], tie: float = 1.0) -> _Solution:
        """The best of :data:`SOLVER_ATTEMPTS` by exhibited margin, stopping at the first consistent positive one.

        Clarabel's status is not enough: near the frontier it reported "optimal" with t > 0 while the returned
        S_i had lambda_min < 0, and other settings (qdldl, a shorter step, no equilibration, more regularisation)
        converged where the default stopped (measured on the paper's degree-6/8 problems at Tc = 1e-4, 1e-6).
        Nor does it discard anything: every finite candidate competes, whatever its status (one of an
        InsufficientProgress stop too: cvxpy keeps its iterate with ``accept_unknown``).
        """
        for parameter, D in zip(self.D, operators):
            parameter.value = D
        self.tie.value = tie
        best: _Solution | None = None
        for number, options in enumerate(SOLVER_ATTEMPTS, 1):
            solution = self._solve_once(options, number)
            if best is None or solution.exhibited > best.exhibited:
                best = solution
            if solution.status == "optimal" and solution.exhibited > 0 and solution.exhibited >= 0.5 * solution.t_hat:
                break
        if best is None:  # SOLVER_ATTEMPTS is not empty
            raise AssertionError("no solver attempt ran")
        return best

    def _solve_once(self, options: dict[str, Any], number: int) -> _Solution:
        import cvxpy as cp  # deferred on purpose: the exact checker never loads a solver

        limit = solver_options("an SOS solve")
        if limit is None:  # the command's budget is spent: no solve, no candidate
            return _Solution(BUDGET_SPENT, -math.inf, -math.inf, None, None, number)
        try:
            with warnings.catch_warnings():  # "solution may be inaccurate": the status says so, the exact check decides
                warnings.simplefilter("ignore", UserWarning)
                self.problem.solve(
                    solver=cp.CLARABEL,
                    tol_gap_abs=LMI_SOLVER_EPS,
                    tol_gap_rel=LMI_SOLVER_EPS,
                    tol_feas=LMI_SOLVER_EPS,
                    max_iter=200,
                    warm_start=False,
                    accept_unknown=True,  # keep the iterate of an InsufficientProgress stop (cvxpy: optimal_inaccurate)
                    **options,
                    **limit,
                )
            status = str(self.problem.status)
        except cp.error.SolverError as exc:  # the variables still hold the previous solve's values: no candidate
            return _Solution(f"solver_error: {exc}", -math.inf, -math.inf, None, None, number)
        t = self.t.value
        values = [self.Q.value] + [S.value for S in self.S]
        # whatever the status, finite matrices are a candidate (the exact check decides); cvxpy itself clears the
        # values after an infeasible or unbounded stop
        matrices = [G for G in values if G is not None and np.all(np.isfinite(G))]
        if t is None or not np.isfinite(t) or len(matrices) < len(values):
            return _Solution(status, -math.inf, -math.inf, None, None, number)
        symmetric = [(G + G.T) / 2 for G in matrices]
        # the margin the returned matrices really have (S^_i >= t^ I and Q >= tie t^ I are imposed, scaled monomials)
        eigenvalues = [float(np.linalg.eigvalsh(G)[0]) for G in symmetric]
        tie = float(np.asarray(self.tie.value))  # a parameter: set above
        exhibited = min([float(t)] + eigenvalues[1:] + ([eigenvalues[0] / tie] if tie > 0 else []))

        def plain(G: np.ndarray) -> np.ndarray:
            return np.asarray(self.weights[:, None] * G * self.weights[None, :])

        return _Solution(status, float(t), exhibited, plain(symmetric[0]), [plain(G) for G in symmetric[1:]], number)


@dataclass(frozen=True)
class _Solution:
    """One solver run: status, the solver's t^, the margin its matrices exhibit, Q and S^_i (plain basis)."""

    status: str
    t_hat: float
    exhibited: float
    Q: np.ndarray | None
    S: list[Any] | None
    attempt: int


@lru_cache(maxsize=16)
def sos_problem(variables: int, half_degree: int, count: int) -> SosProblem:
    return SosProblem(variables, half_degree, count)


def solve_sos(
    matrices: Sequence[Sequence[Sequence[Any]]],
    degree: int,
    *,
    gamma: Any = 1,
    scale: Any = 1,
    variable_scale: Any | None = None,
) -> SosCandidate:
    """Maximise the margin t of the SOS decrease conditions of the module docstring (a candidate only).

    ``matrices``: rational (or float) n x n matrices; ``degree`` = 2d of V (even, >= 2); ``gamma``, ``scale``
    as in the module docstring.  ``variable_scale`` kappa (default ``scale``) is the solver's unit S^_i = kappa S_i
    (and t^ = kappa t, Q >= t^ I); it only changes the solver's numerics (``benchmarks/bench_sos.py`` measures
    kappa = 1, the decrease and t divided by Tc inside the solver too, against the default).
    """
    start = time.perf_counter()
    exact = exact_matrices(matrices)
    if degree < 2 or degree % 2:
        raise ValueError(f"degree must be even and >= 2, got {degree}")
    g, s = parse_exact(gamma, "gamma"), parse_exact(scale, "scale")
    kappa = s if variable_scale is None else parse_exact(variable_scale, "variable_scale")
    if g <= 0 or s <= 0 or kappa <= 0:
        raise ValueError("gamma, scale and variable_scale must be > 0")
    problem = sos_problem(len(exact[0]), degree // 2, len(exact))
    # z'^T S^_i z' = (kappa / scale) (gamma^(2d) V - V(A_i y)): exact then float; kappa = scale: the plain decrease
    operators = [decrease_operator(A, degree, g) * float(kappa / s) for A in exact]
    solution = problem.solve(operators, tie=float(s / kappa))
    unit = float(kappa)
    S_scaled = None if solution.S is None else tuple(G / unit for G in solution.S)
    return SosCandidate(
        degree,
        problem.basis,
        solution.Q,
        S_scaled,
        solution.exhibited / unit,
        solution.status,
        time.perf_counter() - start,
        g,
        s,
        solution.t_hat / unit,
        solution.attempt,
    )


__all__ = [
    "SOLVER_ATTEMPTS",
    "SosCandidate",
    "SosProblem",
    "sos_problem",
    "solve_sos",
    "decrease_operator",
    "monomial_weights",
    "exact_matrices",
]
