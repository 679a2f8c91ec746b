"""Upper bound on a joint spectral radius by a common quadratic norm (the ellipsoidal norm bound).

If P = P^T > 0 and g^2 P - A_i^T P A_i > 0 for every matrix A_i of a set (rational g > 0, all
decided exactly by LDL^T pivots, :mod:`certify.engine.linalg`), then |A_i x|_P < g |x|_P for
every x, so every product of length k has norm < g^k and JSR <= g (Blondel, Nesterov & Theys,
"On the accuracy of the ellipsoid norm approximation of the joint spectral radius", Linear
Algebra Appl. 394 (2005)).  Higher degrees: :mod:`certify.engine.jsr.polynomial_bound`.

The candidate comes from cvxpy + Clarabel with a bisection on g (maximise the margin t of
g^2 P - A^T P A >= t I, P >= t I, trace P = 1: strictly feasible iff t > 0), rounded to
decimals, in exact coordinates x' = C^T x of a first solve (a preconditioning that changes the
numerics, not the claim).  Solver statuses and float margins only choose what to check; the
exact check decides.
"""

from __future__ import annotations

import math
import time
import warnings
from collections.abc import Sequence
from fractions import Fraction
from typing import Any

import numpy as np
from flint import arb, fmpq

from certify.engine.budget import active_remaining, solver_options
from certify.engine.certificate import rationalize_symmetric
from certify.engine.exact_fields import exact_field
from certify.engine.jsr.bounds import UpperBound
from certify.engine.jsr.matrix_set import MatrixSet
from certify.engine.jsr.similarity import (
    cholesky_coordinates,
    is_lower_triangular_invertible,
    lower_triangular_inverse,
    transform,
)
from certify.engine.linalg import ExactMatrix, Matrix, congruence, is_positive_definite, subtract, to_float
from certify.engine.witness.ball_product import shortest_decimal, upper_end, working_precision
from certify.errors import CertifyError
from certify.numbers import format_exact
from certify.tolerances import LMI_SOLVER_EPS, ROUND_DIGITS

#: relative width at which the bisection on g stops (the exact step then tightens g for the rounded P)
BISECTION_REL = 1e-7
#: margin t (with trace P = 1) below which a solver's "feasible" is taken for solver noise
MIN_MARGIN = 1e-7
#: dimension beyond which the SDP is not attempted
MAX_DIMENSION = 60


def quadratic_norm_holds(matrices: Sequence[Matrix], P: Matrix, gamma: Fraction) -> bool:
    """Exactly: P > 0 and gamma^2 P - A_i^T P A_i > 0 for every A_i."""
    if not gamma > 0 or not is_positive_definite(P):
        return False
    g2P = tuple(tuple(gamma * gamma * x for x in row) for row in P)
    return all(is_positive_definite(subtract(g2P, congruence(A, P))) for A in matrices)


def root_upper(value: Fraction, d: int) -> Fraction:
    """A short rational u with u^d >= value (exact check), just above value^(1/d)."""
    if d == 1:
        return value
    with working_precision(128):
        top = upper_end(arb(fmpq(value.numerator, value.denominator)).root(d))
    for slack in (Fraction(1, 10**12), Fraction(1, 10**9), Fraction(1, 10**6)):
        u = shortest_decimal(top * (1 + slack), top * (1 + 2 * slack))
        if u**d >= value:
            return u
    return top * 2  # unreachable in practice: top already satisfies top^d >= value up to 2^-128


class _MarginProblem:
    """max t s.t. trace P = 1, P >= t I, g2 P - A_i^T P A_i >= t I (DPP in g2)."""

    def __init__(self, As: Sequence[np.ndarray]):
        import cvxpy as cp  # deferred on purpose: the exact checker never loads a solver

        N = As[0].shape[0]
        self.P = cp.Variable((N, N), symmetric=True)
        self.t = cp.Variable()
        self.g2 = cp.Parameter(nonneg=True)
        identity = np.eye(N)
        constraints = [cp.trace(self.P) == 1, self.P - self.t * identity >> 0]
        for A in As:
            M = self.g2 * self.P - A.T @ self.P @ A
            constraints.append((M + M.T) / 2 - self.t * identity >> 0)
        self.problem = cp.Problem(cp.Maximize(self.t), constraints)

    def solve(self, g: float) -> np.ndarray | None:
        """A strictly feasible P for g (solver's t > MIN_MARGIN), or None."""
        import cvxpy as cp  # deferred on purpose: the exact checker never loads a solver

        self.g2.value = g * g
        limit = solver_options("a quadratic JSR solve")
        if limit is None:  # the command's budget is spent: no solve
            return None
        try:
            with warnings.catch_warnings():  # "solution may be inaccurate": the exact check decides anyway
                warnings.simplefilter("ignore", UserWarning)
                self.problem.solve(
                    solver=cp.CLARABEL,
                    tol_gap_abs=LMI_SOLVER_EPS,
                    tol_gap_rel=LMI_SOLVER_EPS,
                    tol_feas=LMI_SOLVER_EPS,
                    max_iter=200,
                    **limit,
                )
        except cp.error.SolverError:
            return None
        P, t = self.P.value, self.t.value
        if self.problem.status not in cp.settings.SOLUTION_PRESENT or P is None or t is None or not t > MIN_MARGIN:
            return None
        symmetric: np.ndarray = (P + P.T) / 2
        return symmetric


def _bisect_candidates(
    problem: _MarginProblem, high: float, low: float, deadline: float = math.inf
) -> list[tuple[float, np.ndarray]]:
    """Feasible (g, (P, ys)) of a geometric bisection on g in (low, high], smallest g first (stops at ``deadline``)."""
    low = min(max(low, high * 1e-12), high / 1.01)
    feasible: list[tuple[float, np.ndarray]] = []
    solution = problem.solve(high)
    if solution is None:
        return feasible
    feasible.append((high, solution))
    for _ in range(60):
        if high / low - 1 <= BISECTION_REL or time.perf_counter() > deadline:
            break
        mid = math.sqrt(low * high)
        solution = problem.solve(mid)
        if solution is None:
            low = mid
        else:
            high = mid
            feasible.append((mid, solution))
    return sorted(feasible, key=lambda item: item[0])


def _gamma_of(As: Sequence[np.ndarray], P: np.ndarray) -> float | None:
    """max_i sqrt(lambda_max(A_i^T P A_i, P)) in floats: with P = C C^T, lambda_max(C^-1 M C^-T)."""
    try:
        C = np.linalg.cholesky(P)
        g2 = -math.inf
        for A in As:
            half = np.linalg.solve(C, A.T @ P @ A)
            g2 = max(g2, float(np.linalg.eigvalsh(np.linalg.solve(C, half.T).T)[-1]))
    except (np.linalg.LinAlgError, ValueError):
        return None
    return math.sqrt(max(g2, 0.0)) if math.isfinite(g2) else None


def _exact_gamma(
    A_exact: Sequence[ExactMatrix], A_float: Sequence[np.ndarray], P_float: np.ndarray, c: Fraction, g_solver: float
) -> tuple[Fraction, ExactMatrix] | None:
    """(smallest tried rational g, rational P) with the certificate proved exactly.

    The float problem is the exact one scaled: A_float = c A_exact, so g = g_float / c.  The g of the
    rounded certificate is tried first; the solver's ``g_solver`` when that is 0 (zero matrices).
    """
    P = rationalize_symmetric(P_float / float(np.max(np.abs(P_float))), ROUND_DIGITS)
    if not is_positive_definite(P):
        return None
    estimate = _gamma_of(A_float, to_float(P))
    if estimate is None:
        return None
    if not estimate > 0:
        estimate = g_solver
    g = Fraction(estimate) / c
    for delta in (
        Fraction(1, 10**12),
        Fraction(1, 10**10),
        Fraction(1, 10**8),
        Fraction(1, 10**6),
        Fraction(1, 10**4),
        Fraction(1, 10**2),
    ):
        gamma = shortest_decimal(g * (1 + delta), g * (1 + 2 * delta))
        if quadratic_norm_holds(A_exact, P, gamma):
            return gamma, P
    return None


def _high(B_float: Sequence[np.ndarray]) -> float:
    """A g at which P = I is strictly feasible: just above the largest spectral norm (1 for zero matrices)."""
    biggest = max(float(np.linalg.norm(B, 2)) for B in B_float)
    return 1.01 * biggest if biggest > 0 else 1.0


def _low(hint: float | None, e: int) -> float:
    """The scaled lower end of the bisection from a JSR lower estimate (0: none)."""
    if hint is None or not 0 < hint < math.inf:
        return 0.0
    return math.exp(math.log(hint) - e * math.log(2))


def _preconditioner(matrices: MatrixSet, hint: float | None, deadline: float) -> ExactMatrix | None:
    """Exact coordinates C from the float common quadratic norm of the set (its best bisection point)."""
    floats, e = matrices.scaled_floats()
    candidates = _bisect_candidates(_MarginProblem(floats), _high(floats), _low(hint, e), deadline)
    return cholesky_coordinates(candidates[0][1]) if candidates else None


def _in_coordinates(matrices: MatrixSet, C: ExactMatrix) -> MatrixSet:
    inverse = lower_triangular_inverse(C)
    return MatrixSet(tuple(transform(A, C, inverse) for A in matrices.matrices), matrices.origin)


def _exact_matrix(rows: Any, where: str) -> ExactMatrix:
    """Certificate text back to exact numbers, size-capped (a "1e999999999" entry must not hang the check)."""
    return tuple(tuple(exact_field(x, where, CertifyError) for x in row) for row in rows)


def _matrix_text(M: Matrix) -> list[list[str]]:
    return [[format_exact(x) for x in row] for row in M]


class QuadraticNormBound:
    """Upper-bound strategy: the common quadratic norm (degree 2), preconditioned by exact coordinates."""

    name = "quadratic"
    degree = 2

    def __init__(self, seconds: float = 60.0):
        self.seconds = float(seconds)  # bisections stop when it is spent (each is 60 solves at most anyway)

    def __repr__(self) -> str:
        return f"QuadraticNormBound(seconds={self.seconds})"

    def bound(self, matrices: MatrixSet, hint: float | None = None) -> UpperBound | None:
        """Precondition, bisect on g with the solver, check the rounded certificate exactly; None if nothing is proved.

        The coordinates x' = C^T x come from a first solve; if the certificate fails there, the
        original coordinates are tried too.
        """
        start = time.perf_counter()
        seconds = min(self.seconds, active_remaining())  # and never past the command's budget
        deadline = start + seconds
        C = _preconditioner(matrices, hint, start + seconds / 3)
        found = None
        if C is not None:
            found = self._certify(_in_coordinates(matrices, C), hint, deadline)
        if found is None:
            C, found = None, self._certify(matrices, hint, deadline)
        if found is None:
            return None
        gamma, P = found
        return UpperBound(gamma, self.name, self.degree, self._certificate(P, gamma, C), time.perf_counter() - start)

    def _certify(self, matrices: MatrixSet, hint: float | None, deadline: float) -> tuple[Fraction, ExactMatrix] | None:
        if matrices.dimension > MAX_DIMENSION:
            return None
        floats, e = matrices.scaled_floats()
        factor = Fraction(1, 2**e) if e >= 0 else Fraction(2 ** (-e))
        problem = _MarginProblem(floats)
        for g_solver, P_float in _bisect_candidates(problem, _high(floats), _low(hint, e), deadline)[:4]:
            result = _exact_gamma(matrices.matrices, floats, P_float, factor, g_solver)
            if result is not None:
                return result
        return None

    @staticmethod
    def _certificate(P: ExactMatrix, gamma: Fraction, C: ExactMatrix | None) -> dict[str, Any]:
        cert = {
            "P": _matrix_text(P),
            "gamma": format_exact(gamma),
            "claim": "P > 0 and gamma^2 P - B_i^T P B_i > 0 (exact LDL^T) for B_i = C^T A_i C^{-T} "
            "(C = coordinates, identity if absent); JSR <= gamma",
        }
        if C is not None:
            cert["coordinates"] = _matrix_text(C)
        return cert

    def check(self, matrices: MatrixSet, upper: UpperBound) -> bool:
        """Exact re-check from the certificate data alone (P, gamma, coordinates) and the bound's value."""
        cert = upper.certificate
        try:
            P = _exact_matrix(cert["P"], "P")
            gamma = exact_field(cert["gamma"], "gamma", CertifyError)
            C = _exact_matrix(cert["coordinates"], "coordinates") if "coordinates" in cert else None
        except (KeyError, TypeError, ValueError, ZeroDivisionError):  # CertifyError is a ValueError
            return False
        if upper.value < gamma:
            return False
        if C is not None:
            if len(C) != matrices.dimension or not is_lower_triangular_invertible(C):
                return False
            matrices = _in_coordinates(matrices, C)
        N = matrices.dimension
        if len(P) != N or any(len(row) != N for row in P):
            return False
        return quadratic_norm_holds(matrices.matrices, P, gamma)


__all__ = ["MAX_DIMENSION", "QuadraticNormBound", "quadratic_norm_holds", "root_upper"]
