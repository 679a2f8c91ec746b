"""Endpoint LMIs of Theorem 1 (eq. lmi), solved with cvxpy + Clarabel in a Tc-scaled form.

Implements (lmi): find P > 0 with A_d(rho_i)^T P A_d(rho_i) - P <= -Q at rho_L and rho_U.

Modelling decisions
-------------------
* **Coordinates.**  The state of (augrec) is xi = [e_k, w_k, w_{k-1}].  The
  solver works in eta = S xi = [e_k, w_k, w_k - w_{k-1}] (S integer, exact).
  There A~ = S A_d S^{-1} = J + Tc G(rho) with J = diag(1, 1, 0) and G affine in
  rho with entries of size k1 k2, bounded as Tc -> 0 (in xi, F = (A_d - I)/Tc
  has the shift row [0, 1/Tc, -1/Tc], which is what breaks an I + Tc F scaling).
* **Tc scaling.**  With A~ = J + Tc G the identity
  (P - A~^T P A~)/Tc = (P - J P J)/Tc - (G^T P J + J P G) - Tc G^T P G
  is imposed directly, so the margin is O(1) instead of O(Tc) of |P|; the
  unscaled LMI has margins ~1e-6 of the entries of P and fails as Tc shrinks.
* **Normalisation.**  trace P~ = 1 and the margin t of
  (P~ - A~_i^T P~ A~_i)/Tc >= t I is maximised, so t > 0 means a strictly
  feasible certificate with room for rounding, and t <= 0 means this
  normalised class has no certificate (up to solver accuracy).  The problem is
  always feasible and bounded (P~ = I/3 with very negative t), so a solver
  "infeasible" is itself a sign of numerical trouble.
* **Contraction.**  The same problem with a parameter c imposes
  (P~ - A~^T P~ A~)/Tc >= c P~ + t I, i.e. A^T P A <= (1 - c Tc) P, which is
  the gamma^2 = 1 - c Tc contraction used by (iss).
* **DPP.**  The left side is linear in P~: vec(M_i) = K(rho_i) vec(P~) with the 9 x 9
  map K(rho) = K0 + rho K1 + rho^2 K2 of the system (G(rho) = G0 + rho G1).  The two
  maps and c are cvxpy Parameters, so one compiled problem serves every system and
  every interval: searches and sweep workers compile once and only re-solve.
* **Solving.**  :func:`solve_endpoint_lmi` hands the same problem to Clarabel directly
  (:mod:`certify.engine.clarabel_form`): it is small enough that cvxpy's per-solve work cost
  twice the solve.  :class:`EndpointProblem` stays its readable statement, and the template of
  the contraction problems (:mod:`certify.engine.contraction`); a test compares the two.
* **The status is a hint.**  Every finite candidate is a candidate, whatever Clarabel's status
  (it stopped with InsufficientProgress on intervals whose P passes the exact check with margin
  0.15-0.6).  :func:`solve_until` retries when the direct form gives nothing usable: the direct
  form with each endpoint block rescaled to entries of order one (near rho_U^2 Tc k1 k2 ~ 4e7 at
  Tc = 1e-6, the blocks differ by that factor), then the same problem through cvxpy (its own
  canonicalisation and equilibration, at four times a direct solve's cost: so it runs last); the
  first candidate the caller's check accepts is taken, and the attempt that produced it is named
  (:data:`ATTEMPTS`).

* **Any system.**  The same problem is posed for any affine family A(rho) = A0 + rho A1 of
  :class:`certify.engine.affine.AffineSystem` (n from 1 to 16): its solver hints replace Tc and S, J
  (``scale`` h: the margins are (P~ - A~^T P~ A~)/h; ``coordinates`` (S, S^-1, J): A~ = S A S^-1 = J + h G).
  Without hints h = 1, S = J = I, and the identity above is just P - A^T P A.  The paper's
  :class:`certify.engine.system.SampledSystem` offers the same interface (scale Tc, the S and J above), so
  both go through the one code path and the paper's maps are what they were.

Strict definiteness cannot be imposed numerically; the solver's P is only a
candidate.  :func:`candidate_certificate` rounds it to rationals and maps it back
to xi (P = S^T P~ S, exact); :func:`certify.engine.decide.certify_interval` hands
it to :func:`certify.engine.exact.verify`, the only source of a "certified" verdict.
"""

from __future__ import annotations

import dataclasses
import time
import warnings
from collections.abc import Callable
from dataclasses import dataclass
from fractions import Fraction
from functools import lru_cache
from typing import Any

import numpy as np

from certify.display import Displayed
from certify.engine import clarabel_form
from certify.engine.budget import BUDGET_SPENT, solver_options
from certify.engine.certificate import Certificate, rationalize_symmetric
from certify.engine.family import rho_interval
from certify.engine.linalg import ExactMatrix, congruence, matmul, subtract
from certify.engine.system import SampledSystem
from certify.numbers import format_exact
from certify.tolerances import LMI_SOLVER_EPS, ROUND_DIGITS

#: eta = S xi = [e_k, w_k, w_k - w_{k-1}]; integer, so P = S^T P~ S stays exact.
SCALING = ((1, 0, 0), (0, 1, 0), (0, 1, -1))
SCALING_INV = ((1, 0, 0), (0, 1, 0), (0, 1, -1))  # S is an involution: S S = I
#: the Tc -> 0 limit of A~ in eta: e and w hold, the difference state is reset
SHIFT_LIMIT = ((1, 0, 0), (0, 1, 0), (0, 0, 0))


def _exact_matrix(rows: Any) -> ExactMatrix:
    return tuple(tuple(Fraction(x) for x in row) for row in rows)


def scaled_generator(system: Any, rho: Any) -> ExactMatrix:
    """G(rho) = (S A(rho) S^{-1} - J)/h, exactly (the scaled dynamics in the solver's coordinates eta = S x).

    For the paper's loop S, J are :data:`SCALING`, :data:`SHIFT_LIMIT` and h = Tc; for an affine family its
    ``solver_coordinates`` and ``scale`` (identity and 1 when it gives none).
    """
    S, S_inverse, J = system.solver_coordinates
    A_tilde = matmul(matmul(S, system.A_exact(rho)), S_inverse)
    # G = (A~ - J)/h
    return tuple(tuple(x / system.scale for x in row) for row in subtract(A_tilde, J))


def to_original(P_scaled: ExactMatrix, system: Any = None) -> ExactMatrix:
    """P = S^T P~ S: the Lyapunov matrix of the state from the one of eta = S x (exact; S of the paper by default)."""
    S = _exact_matrix(SCALING) if system is None else system.solver_coordinates[0]
    return congruence(S, P_scaled)


def to_original_float(P_scaled: np.ndarray, S: np.ndarray | None = None) -> np.ndarray:
    S = np.array(SCALING, dtype=float) if S is None else S
    return np.asarray(S.T @ P_scaled @ S)


@lru_cache(maxsize=64)
def coordinates_float(system: Any) -> np.ndarray:
    """S of the solver's coordinates, in floats (for mapping a float P~ back)."""
    return np.array(system.solver_coordinates[0], dtype=float)


@dataclass(frozen=True, repr=False)
class LmiSolution(Displayed):
    """A solver's candidate: P (in xi, float), its eta form, the maximised margin t, status and attempt."""

    P: np.ndarray | None
    P_scaled: np.ndarray | None
    margin: float
    status: str
    solver: str
    seconds: float
    rho: tuple[Fraction, Fraction]
    contraction: float = 0.0  # c of gamma^2 = 1 - c Tc imposed (0: plain (lmi))
    solution_present: bool = False  # status in cvxpy.settings.SOLUTION_PRESENT (recorded, decides nothing)
    attempt: str = "direct"  # which of ATTEMPTS produced it

    @property
    def ok(self) -> bool:
        """The solver returned a finite candidate, whatever its status (only the exact check can certify it)."""
        return self.P is not None


def endpoint_maps(system: Any) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(K0, K1, K2): vec((P~ - A~^T P~ A~)/h) = (K0 + rho K1 + rho^2 K2) vec(P~), column-major vec (n^2 x n^2).

    With A~ = J + h (G0 + rho G1) (G affine in rho, from (Ad) for the paper; h = Tc there):
    base = (P - J P J)/h - (G0^T P J + J P G0) - h G0^T P G0,
    linear = -(G1^T P J + J P G1) - h (G0^T P G1 + G1^T P G0),  quadratic = -h G1^T P G1.
    (J is symmetric for the paper; for a family J^T P J and J^T P G are used, which is the same when it is.)
    The maps are linear in P~, so one compiled problem serves every system of a size (only the maps change).
    """
    h = float(system.scale)
    n = system.n
    # G is affine in rho: G1 = G(2) - G(1), G0 = G(1) - G1 (the paper's A_d is only evaluated at rho > 0)
    G_one, G_two = scaled_generator(system, 1), scaled_generator(system, 2)
    G1 = np.array([[float(b - a) for a, b in zip(r1, r2)] for r1, r2 in zip(G_one, G_two)])
    G0 = np.array(G_one, dtype=float) - G1
    J = np.array(system.solver_coordinates[2], dtype=float)
    Jt = J.T
    maps: tuple[Callable[[np.ndarray], np.ndarray], ...] = (
        lambda P: (P - Jt @ P @ J) / h - (G0.T @ P @ J + Jt @ P @ G0) - h * (G0.T @ P @ G0),
        lambda P: -(G1.T @ P @ J + Jt @ P @ G1) - h * (G0.T @ P @ G1 + G1.T @ P @ G0),
        lambda P: -h * (G1.T @ P @ G1),
    )
    basis = [np.eye(n * n)[j].reshape(n, n, order="F") for j in range(n * n)]
    K0, K1, K2 = (np.column_stack([f(E).reshape(n * n, order="F") for E in basis]) for f in maps)
    return K0, K1, K2


class EndpointProblem:
    """The parametrised (DPP) cvxpy problem of (lmi), compiled once for every system; re-solve with :meth:`solve`.

    Parameters: the two endpoint maps K_i (n^2 x n^2, see :func:`endpoint_maps`) and the contraction c; one
    problem per state dimension n (3 for the paper's loop).
    """

    def __init__(self, n: int = 3):
        import cvxpy as cp  # deferred on purpose: certify verify and the exact checker never load a solver

        self.n = n
        self.P = cp.Variable((n, n), symmetric=True, name="P_scaled")
        self.t = cp.Variable(name="margin")
        self.K = [cp.Parameter((n * n, n * n), name=f"K{i}") for i in range(2)]
        self.c = cp.Parameter(nonneg=True, name="contraction")
        P = self.P
        constraints = [cp.trace(P) == 1, P >> 0]
        for K in self.K:
            M = cp.reshape(K @ cp.vec(P, order="F"), (n, n), order="F") - self.c * P
            constraints.append((M + M.T) / 2 >> self.t * np.eye(n))
        self.problem = cp.Problem(cp.Maximize(self.t), constraints)
        assert self.problem.is_dpp()

    def set_parameters(self, system: Any, lo: Fraction, hi: Fraction, contraction: float) -> None:
        """Load the endpoint maps of ``system`` at rho = lo, hi and the contraction c."""
        for K, value in zip(self.K, endpoint_values(system, lo, hi)):
            K.value = value
        self.c.value = float(contraction)

    def solve(self, system: Any, rho_lo: Any, rho_hi: Any, contraction: float = 0.0) -> LmiSolution:
        import cvxpy as cp  # deferred on purpose: certify verify and the exact checker never load a solver

        lo, hi = rho_interval(system, rho_lo, rho_hi)
        S = coordinates_float(system)
        self.set_parameters(system, lo, hi, contraction)
        start = time.perf_counter()
        limit = solver_options("an endpoint-LMI solve")
        if limit is None:  # the command's budget is spent: no solve, no candidate
            return _solution(None, None, BUDGET_SPENT, False, 0.0, (lo, hi), contraction, S=S)
        try:
            with warnings.catch_warnings():  # "solution may be inaccurate": the status says so, the exact check decides
                warnings.simplefilter("ignore", UserWarning)
                self.problem.solve(
                    solver=cp.CLARABEL,
                    tol_gap_abs=LMI_SOLVER_EPS,
                    tol_gap_rel=LMI_SOLVER_EPS,
                    tol_feas=LMI_SOLVER_EPS,
                    max_iter=200,
                    warm_start=False,  # a reused Clarabel solver made results depend on the solve history
                    **limit,
                    accept_unknown=True,  # keep the iterate of an InsufficientProgress stop (cvxpy: optimal_inaccurate)
                )
            status, values = str(self.problem.status), (self.P.value, self.t.value)
        except cp.error.SolverError as exc:  # the variables still hold the previous solve's values: no candidate
            status, values = f"solver_error: {exc}", (None, None)
        seconds = time.perf_counter() - start
        present = status in cp.settings.SOLUTION_PRESENT
        return _solution(*values, status, present, seconds, (lo, hi), contraction, "cvxpy", S)


def _solution(
    Ps: np.ndarray | None,
    t: Any,
    status: str,
    present: bool,
    seconds: float,
    rho: tuple[Fraction, Fraction],
    contraction: float,
    attempt: str = "direct",
    S: np.ndarray | None = None,
) -> LmiSolution:
    c = float(contraction)
    if Ps is None or t is None or not np.all(np.isfinite(Ps)) or not np.isfinite(t):
        return LmiSolution(None, None, float("-inf"), status, "CLARABEL", seconds, rho, c, present, attempt)
    Ps = (Ps + Ps.T) / 2
    return LmiSolution(to_original_float(Ps, S), Ps, float(t), status, "CLARABEL", seconds, rho, c, present, attempt)


@lru_cache(maxsize=64)  # a sweep worker or a search asks for the maps of one system at every probe
def cached_maps(system: Any) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    return endpoint_maps(system)


def endpoint_values(system: Any, lo: Fraction, hi: Fraction) -> tuple[np.ndarray, np.ndarray]:
    """K(rho_L), K(rho_U): the endpoint maps of :func:`endpoint_maps` at the two ends."""
    K0, K1, K2 = cached_maps(system)
    K_lo, K_hi = (K0 + rf * K1 + (rf * rf) * K2 for rf in (float(lo), float(hi)))
    return K_lo, K_hi


@lru_cache(maxsize=4)
def endpoint_problem(n: int = 3) -> EndpointProblem:
    """The compiled DPP problem of size n of this process: the cvxpy statement of the problem the direct solve poses."""
    return EndpointProblem(n)


def solve_endpoint_lmi(system: Any, rho_lo: Any, rho_hi: Any, contraction: float = 0.0) -> LmiSolution:
    """Maximise the normalised margin of (lmi) on [rho_lo, rho_hi] (optionally with gamma^2 = 1 - c Tc).

    Posed directly in Clarabel's conic form (:mod:`certify.engine.clarabel_form`): the same problem as
    :class:`EndpointProblem`, at a third of its per-solve cost (tests/test_lmi.py compares the two).
    """
    lo, hi = rho_interval(system, rho_lo, rho_hi)
    return _direct(lo, hi, endpoint_values(system, lo, hi), contraction, "direct", coordinates_float(system))


def _direct(
    lo: Fraction,
    hi: Fraction,
    maps: tuple[np.ndarray, np.ndarray],
    contraction: float,
    attempt: str,
    S: np.ndarray,
) -> LmiSolution:
    start = time.perf_counter()
    K_lo, K_hi = maps
    try:
        Ps, t, status = clarabel_form.solve(K_lo, K_hi, float(contraction), LMI_SOLVER_EPS)
    except (ValueError, RuntimeError, OverflowError) as exc:  # Clarabel refuses non-finite data: no candidate
        Ps, t, status = None, None, f"solver_error: {exc}"
    present = status in clarabel_form.SOLUTION_PRESENT
    return _solution(Ps, t, status, present, time.perf_counter() - start, (lo, hi), contraction, attempt, S)


def solve_rescaled(system: Any, rho_lo: Any, rho_hi: Any, contraction: float = 0.0) -> LmiSolution:
    """The direct solve with each endpoint block divided by its largest entry (a retry of :func:`solve_until`).

    The contraction goes into the maps (sym(mat((K_i - c I) vec P~)) = sym(mat(K_i vec P~)) - c P~), then the
    block of rho_i is scaled by w_i > 0: the set of P~ with both blocks > 0 is the same, but Clarabel gets data of
    order one.  It maximises min_i w_i t_i instead of min_i t_i, so the margin is recomputed for the problem as
    posed: min over both ends of lambda_min of the unweighted block (floats, a hint like every margin).
    """
    lo, hi = rho_interval(system, rho_lo, rho_hi)
    n = system.n
    maps = [K - float(contraction) * np.eye(n * n) for K in endpoint_values(system, lo, hi)]
    weights = [1.0 / max(float(np.abs(K).max()), 1.0) for K in maps]
    w_lo, w_hi = (w * K for w, K in zip(weights, maps))
    weighted = _direct(lo, hi, (w_lo, w_hi), 0.0, "rescaled", coordinates_float(system))
    if weighted.P_scaled is None:
        return dataclasses.replace(weighted, contraction=float(contraction))
    margin = min(_block_margin(K, weighted.P_scaled) for K in maps)
    return dataclasses.replace(weighted, margin=margin, contraction=float(contraction))


def _block_margin(K: np.ndarray, P_scaled: np.ndarray) -> float:
    """lambda_min of sym(mat(K vec P~)) (column-major vec, floats)."""
    n = len(P_scaled)
    M = (K @ P_scaled.reshape(n * n, order="F")).reshape(n, n, order="F")
    return float(np.linalg.eigvalsh((M + M.T) / 2)[0])


def _solve_stated(system: Any, rho_lo: Any, rho_hi: Any, contraction: float = 0.0) -> LmiSolution:
    """The same problem through cvxpy (:class:`EndpointProblem`): a retry of :func:`solve_until`."""
    return endpoint_problem(system.n).solve(system, rho_lo, rho_hi, contraction)


#: The attempts of :func:`solve_until`, in order: the direct conic form (the fast path), the direct form with
#: rescaled endpoint blocks (:func:`solve_rescaled`), the same problem through cvxpy.  Cheapest first: past the
#: solver's edge the exact probes of a search fail all three, and a cvxpy solve costs four direct ones (moving it
#: last made a sweep point 12% faster with the same 82 results).
ATTEMPTS = ("direct", "rescaled", "cvxpy")


def solve_attempt(name: str, system: Any, lo: Any, hi: Any, contraction: float = 0.0) -> LmiSolution:
    """One named attempt of :data:`ATTEMPTS` (looked up at call time, so each is one module attribute)."""
    solvers = {"direct": solve_endpoint_lmi, "cvxpy": _solve_stated, "rescaled": solve_rescaled}
    return solvers[name](system, lo, hi, contraction)


@dataclass(frozen=True)
class Tried:
    """What :func:`solve_until` found: the solution it reports, what ``check`` returned for it, whether that was
    accepted, and (attempt, status) of every solve it ran."""

    solution: LmiSolution
    outcome: Any  # what ``check`` returned for ``solution`` (None: no finite candidate to check)
    accepted: bool
    history: tuple[tuple[str, str], ...]


def solve_until(
    system: Any,
    rho_lo: Any,
    rho_hi: Any,
    check: Callable[[LmiSolution], tuple[bool, Any]],
    contraction: float = 0.0,
    attempts: tuple[str, ...] = ATTEMPTS,
    retry_converged: bool = True,
) -> Tried:
    """Solve (lmi) by each of ``attempts`` in turn until ``check`` accepts a finite candidate (the retry loop).

    ``check(solution)`` returns (accepted, outcome); it is called on every finite candidate, whatever the solver's
    status.  The later attempts run only when the earlier ones gave nothing accepted, so the fast path is one
    direct solve; at most ``len(attempts)`` solves.  ``retry_converged=False`` (the searches' exact probes) stops
    after a refused candidate of a clean convergence ("optimal"): the retries pose the same problem and reach the
    same optimum (past the paper's quadratic edge every such retry failed too, at twice the probe's cost).
    Nothing accepted: the first attempt with a finite candidate is reported (else the first).
    """
    lo, hi = rho_interval(system, rho_lo, rho_hi)
    reported: Tried | None = None
    history: list[tuple[str, str]] = []
    for name in attempts:
        solution = solve_attempt(name, system, lo, hi, contraction)
        history.append((name, solution.status))
        accepted, outcome = check(solution) if solution.ok else (False, None)
        if accepted:
            return Tried(solution, outcome, True, tuple(history))
        if reported is None or (reported.outcome is None and outcome is not None):
            reported = Tried(solution, outcome, False, ())
        if not retry_converged and solution.ok and solution.status == "optimal":
            break
    if reported is None:  # attempts is empty
        raise ValueError("solve_until needs at least one attempt")
    return dataclasses.replace(reported, history=tuple(history))


#: the certificate's meta "interface" of each attempt (how the candidate was solved)
INTERFACES = {
    "direct": "certify.engine.clarabel_form (the problem of EndpointProblem, posed directly)",
    "cvxpy": "cvxpy (certify.engine.lmi.EndpointProblem)",
    "rescaled": "certify.engine.clarabel_form with each endpoint block divided by its largest entry",
}


def candidate_certificate(system: Any, solution: LmiSolution) -> Certificate:
    """Round the solver's P~ to decimals, map to the state exactly, and wrap it as a Certificate."""
    import clarabel  # deferred on purpose (see EndpointProblem): the version goes into the certificate's meta

    P_exact = to_original(rationalize_symmetric(solution.P_scaled, ROUND_DIGITS), system)
    meta = {
        "generator": "certify.lmi",
        "solver": solution.solver,
        "status": solution.status,
        "normalised_margin": solution.margin,
        "contraction_c": solution.contraction,
        "coordinates": _coordinates_note(system),
        "tolerances": {"LMI_SOLVER_EPS": LMI_SOLVER_EPS, "ROUND_DIGITS": ROUND_DIGITS},
        "versions": {"clarabel": getattr(clarabel, "__version__", "?"), "numpy": np.__version__},
        "interface": INTERFACES.get(solution.attempt, solution.attempt),
        "seconds": solution.seconds,
        "attempt": solution.attempt,
    }
    if getattr(system, "states", None):
        meta["states"] = list(system.states)  # the family's state names, for people (the file's P is in this order)
    return Certificate(system=system, rho=solution.rho, P=P_exact, meta=meta)


def _coordinates_note(system: Any) -> str:
    if isinstance(system, SampledSystem):
        return "P is for xi = [e_k, w_k, w_{k-1}]; solved in eta = [e_k, w_k, w_k - w_{k-1}]"
    names = f" = [{', '.join(system.states)}]" if system.states else ""
    solved = "x" if system.coordinates is None else "eta = S x (the system's solver coordinates)"
    return f"P is for the state x{names}; solved in {solved}, margins scaled by 1/{format_exact(system.scale)}"


__all__ = [
    "LmiSolution",
    "EndpointProblem",
    "endpoint_problem",
    "solve_endpoint_lmi",
    "solve_rescaled",
    "solve_attempt",
    "solve_until",
    "ATTEMPTS",
    "Tried",
    "candidate_certificate",
    "cached_maps",
    "endpoint_values",
    "scaled_generator",
    "to_original",
    "to_original_float",
    "SCALING",
    "SHIFT_LIMIT",
    "coordinates_float",
    "endpoint_maps",
]
