"""The LMIs of the regional certificate, solved with cvxpy + Clarabel; the exact check decides.

Conditions (see :mod:`certify.engine.region.certificate`), in the Tc-scaled coordinates eta = S xi of
:mod:`certify.engine.lmi` (A~ = J + Tc G(rho), margins O(1) instead of O(Tc)):

* (P~ - A~_i^T P~ A~_i)/Tc >= c P~ at the two ends of the rho box: A^T P A <= (1 - c Tc) P, so
  gamma^2 = 1 - c Tc (c > 0 also makes the Lyapunov inequality strict);
* [[(u_max/k2)^2, v~^T], [v~, P~]] >= 0 at the four (s, alphahat) corners, v~ = S^T v (cornerbound),
  the Schur form of (ellipsoidmax).

Objectives (each a linear function of P~, so a single SDP):

* ``"reference_step"`` -- min P_11 (largest step at rest, xi = [Delta r, 0, 0]);
* ``"regime_jump"`` -- min h^T P h (largest |Delta w| at rest along h of (jumpdir); also the d- and a-steps);
* ``"balanced"`` (the regional certificate's default) -- the largest common fraction f of both own
  optima: min tau with P_11 <= tau / b*^2, h^T P h <= tau / J*^2 (f = 1/sqrt(tau));
* ``"initial_set"`` -- max volume of E: max log det Q~ in the dual form Q = P^{-1}
  ((Q~ - A~ Q~ A~^T)/Tc >= c Q~, v~^T Q~ v~ <= (u_max/k2)^2), equivalent by congruence.

The P-form SDP is compiled once per objective form (:class:`PrimalProblem`, cvxpy DPP: the ends' decrease maps,
corners and directions are parameters): a fresh problem per solve spent about 40 ms of a 45-ms solve compiling.

The solver's P is only a candidate, and every finite one is a candidate whatever the solver's status:
it is rounded to ROUND_DIGITS decimals in eta, mapped to xi exactly (P = S^T P~ S), scaled up by
(1 + delta) until the corner Schur complements are exactly >= 0 (they are active at the optimum), and
accepted only if :func:`certify.engine.region.certificate.check` passes.
"""

from __future__ import annotations

import math
import time
import warnings
from collections.abc import Sequence
from dataclasses import dataclass
from fractions import Fraction
from functools import lru_cache
from typing import Any, TypeGuard

import numpy as np

from certify.display import Displayed
from certify.engine import exact, lmi
from certify.engine.budget import BUDGET_SPENT, solver_options
from certify.engine.certificate import rationalize_symmetric
from certify.engine.linalg import ExactMatrix
from certify.engine.lmi import SCALING, SHIFT_LIMIT, scaled_generator, to_original
from certify.engine.region import certificate as region
from certify.engine.region import ellipsoid
from certify.engine.region.domain import Domain
from certify.engine.system import SampledSystem
from certify.tolerances import LMI_SOLVER_EPS, ROUND_DIGITS

OBJECTIVES = ("reference_step", "regime_jump", "balanced", "initial_set")
#: c of the own optima, as a fraction of the largest contraction: strictly inside the c -> 0 limit
SMALL_CONTRACTION = 1e-3
#: c of the regional certificate by default: half the best decay rate keeps most of the region
DEFAULT_CONTRACTION = 0.5
_SCALE_BACKOFF = (0.0, 1e-12, 1e-10, 1e-8, 1e-6, 1e-4, 1e-2)


def _floats(
    system: SampledSystem, domain: Domain
) -> tuple[np.ndarray, np.ndarray, list[np.ndarray], list[np.ndarray], float]:
    S = np.array(SCALING, dtype=float)
    G = [np.array(scaled_generator(system, r), dtype=float) for r in domain.rho_box]
    corners = [S.T @ np.array([float(x) for x in v]) for _, _, v in ellipsoid.corner_vectors(system, domain)]
    return S, np.array(SHIFT_LIMIT, dtype=float), G, corners, float(ellipsoid.action_bound_squared(system, domain))


def _solve(problem: Any) -> str:
    import cvxpy as cp  # deferred on purpose: the exact checker never loads a solver

    limit = solver_options("a regional-certificate solve")
    if limit is None:  # the command's budget is spent: no solve
        return BUDGET_SPENT
    try:
        with warnings.catch_warnings():  # "solution may be inaccurate": the exact check decides
            warnings.simplefilter("ignore", UserWarning)
            problem.solve(
                solver=cp.CLARABEL,
                tol_gap_abs=LMI_SOLVER_EPS,
                tol_gap_rel=LMI_SOLVER_EPS,
                tol_feas=LMI_SOLVER_EPS,
                max_iter=300,
                warm_start=False,  # a reused Clarabel solver made results depend on the solve history
                **limit,
                accept_unknown=True,  # keep the iterate of an InsufficientProgress stop (cvxpy: optimal_inaccurate)
            )
        return str(problem.status)
    except cp.error.SolverError as exc:
        return f"solver_error: {exc}"


class PrimalProblem:
    """The P-form SDP of :func:`_primal`, parametrised (DPP) and compiled once per objective form: ``"direction"``
    (min d^T P~ d) or ``"balanced"`` (min tau with both directions' values under tau / target^2).

    Parameters: the two ends' decrease maps (:func:`certify.engine.lmi.endpoint_values`: vec((P~ - A~^T P~ A~)/Tc)
    = K vec P~, the map the endpoint LMI uses), the contraction c, the four corner vectors
    v~ and (u_max/k2)^2 of the Schur blocks, and the objective's d d^T (and 1/target^2).
    """

    def __init__(self, form: str, corners: int = 4):
        import cvxpy as cp  # deferred on purpose: the exact checker never loads a solver

        self.P = P = cp.Variable((3, 3), symmetric=True)
        self.K = [cp.Parameter((9, 9)) for _ in range(2)]
        self.c = cp.Parameter(nonneg=True)
        self.corners = [cp.Parameter(3) for _ in range(corners)]
        self.t2 = cp.Parameter(nonneg=True)
        self.outer = [cp.Parameter((3, 3)) for _ in range(1 if form == "direction" else 2)]
        cons = [P >> 0]
        for K in self.K:
            M = cp.reshape(K @ cp.vec(P, order="F"), (3, 3), order="F") - self.c * P
            cons.append((M + M.T) / 2 >> 0)
        for v in self.corners:
            block = cp.bmat(
                [
                    [cp.reshape(self.t2, (1, 1), order="F"), cp.reshape(v, (1, 3), order="F")],
                    [cp.reshape(v, (3, 1), order="F"), P],
                ]
            )
            cons.append((block + block.T) / 2 >> 0)
        values = [cp.sum(cp.multiply(W, P)) for W in self.outer]  # d^T P~ d = <d d^T, P~>
        self.inverse_targets: list[Any] = []
        if form == "direction":
            goal = values[0]
        else:
            self.tau = cp.Variable()
            self.inverse_targets = [cp.Parameter(nonneg=True) for _ in range(2)]
            cons += [value <= self.tau * w for value, w in zip(values, self.inverse_targets)]
            goal = self.tau
        self.problem = cp.Problem(cp.Minimize(goal), cons)

    def solve(
        self,
        maps: Sequence[np.ndarray],
        c: float,
        corners: Sequence[np.ndarray],
        t2: float,
        directions: Sequence[np.ndarray],
        targets: tuple[float, float] | None,
    ) -> tuple[np.ndarray | None, str]:
        for parameter, value in [*zip(self.K, maps), *zip(self.corners, corners)]:
            parameter.value = value
        self.c.value, self.t2.value = c, t2
        for W, d in zip(self.outer, directions):
            W.value = np.outer(d, d)
        for w, target in zip(self.inverse_targets, targets or ()):
            w.value = 1 / target**2
        self.P.value = None  # a reused problem keeps the last values: a failed or skipped solve must not return them
        status = _solve(self.problem)
        if not _finite(self.P.value):  # whatever the status, a finite P is a candidate: the exact check decides
            return None, status
        return (self.P.value + self.P.value.T) / 2, status


@lru_cache(maxsize=4)
def primal_problem(form: str, corners: int = 4) -> PrimalProblem:
    """The compiled problem of one objective form in this process."""
    return PrimalProblem(form, corners)


def _primal(
    system: SampledSystem, domain: Domain, c: float, objective: str, targets: tuple[float, float] | None
) -> tuple[np.ndarray | None, str]:
    """P-form SDP (the reference step, the regime jump, or the balanced objective); returns (P~ as floats or
    None, status)."""
    S, _, _, corners, t2 = _floats(system, domain)
    maps = lmi.endpoint_values(system, *domain.rho_box)
    step = S @ np.array([float(x) for x in ellipsoid.step_direction()])
    jump = S @ np.array([float(x) for x in ellipsoid.jump_direction(system)])
    if objective == "balanced":
        if targets is None:
            raise ValueError("the balanced objective needs both own optima (targets)")
        problem, directions = primal_problem("balanced", len(corners)), [step, jump]
    else:
        problem = primal_problem("direction", len(corners))
        directions = [step if objective == "reference_step" else jump]
    return problem.solve(maps, c, corners, t2, directions, targets)


def _finite(value: np.ndarray | None) -> TypeGuard[np.ndarray]:
    """A solver value that can be rounded and checked (after a solver error or an infeasible stop the values are
    None: the dual problem is fresh, the primal one is cleared before each solve)."""
    return value is not None and bool(np.all(np.isfinite(value)))


def _dual_volume(system: SampledSystem, domain: Domain, c: float) -> tuple[np.ndarray | None, str]:
    """Q-form max log det: returns (P~ in eta as floats or None, status)."""
    import cvxpy as cp  # deferred on purpose: the exact checker never loads a solver

    _, J, G, corners, t2 = _floats(system, domain)
    Tc = float(system.Tc)
    Q = cp.Variable((3, 3), symmetric=True)
    cons = []
    for Gi in G:
        M = (Q - J @ Q @ J) / Tc - (Gi @ Q @ J + J @ Q @ Gi.T) - Tc * (Gi @ Q @ Gi.T) - c * Q
        cons.append((M + M.T) / 2 >> 0)
    cons += [vt @ Q @ vt <= t2 for vt in corners]
    problem = cp.Problem(cp.Maximize(cp.log_det(Q)), cons)
    status = _solve(problem)
    if not _finite(Q.value):  # whatever the status, a finite Q is a candidate: the exact check decides
        return None, status
    Qs = (Q.value + Q.value.T) / 2
    try:
        return np.linalg.inv(Qs), status
    except np.linalg.LinAlgError:
        return None, status


def max_contraction(system: SampledSystem, domain: Domain, iterations: int = 30) -> float | None:
    """The largest c with (P - A^T P A)/Tc >= c P feasible on the rho box (solver bisection; a hint, not a proof)."""
    lo, hi = domain.rho_box
    base = lmi.solve_endpoint_lmi(system, lo, hi)
    if not base.ok or not base.margin > 0:
        return None
    good, bad = 0.0, 2.0 / float(system.Tc)  # gamma^2 = 1 - c Tc >= 0
    for _ in range(iterations):
        mid = (good + bad) / 2
        trial = lmi.solve_endpoint_lmi(system, lo, hi, contraction=mid)
        if trial.ok and trial.margin > 0:
            good = mid
        else:
            bad = mid
        if bad - good <= 1e-4 * bad:
            break
    return good if good > 0 else None


@dataclass(frozen=True, repr=False)
class RegionResult(Displayed):
    """A solved and exactly checked regional certificate (``certificate`` None if none passed)."""

    objective: str
    contraction: float
    certificate: region.RegionCertificate | None
    check: region.RegionCheck | None
    status: str
    seconds: float

    @property
    def valid(self) -> bool:
        return self.check is not None and self.check.valid

    def to_json(self) -> dict[str, Any]:
        return {
            "objective": self.objective,
            "contraction_c": self.contraction,
            "status": self.status,
            "valid": self.valid,
            "seconds": self.seconds,
            "claims": None if self.certificate is None else self.certificate.claims.core(),
            "sha256": None if self.certificate is None else self.certificate.sha256(),
            "check": None if self.check is None else self.check.to_json(),
        }


def claims_of(
    system: SampledSystem,
    domain: Domain,
    P: ExactMatrix,
    gamma_squared: Fraction,
    dwell_budget: tuple[Any, ...] | None,
) -> region.RegionClaims:
    """The best claims this exact P supports (:func:`certify.engine.region.certificate.canonical_claims`)."""
    return region.canonical_claims(system, domain, P, gamma_squared, dwell_budget)


def _exactify(
    system: SampledSystem,
    domain: Domain,
    P_scaled: np.ndarray,
    meta: dict[str, Any],
    dwell_budget: tuple[Any, ...] | None,
) -> tuple[region.RegionCertificate, region.RegionCheck] | None:
    """Round, scale until the corners hold exactly, prove a contraction, and check; (certificate, check) or None."""
    P0 = to_original(rationalize_symmetric(P_scaled, ROUND_DIGITS))
    box = domain.rho_box
    for delta in _SCALE_BACKOFF:
        factor = 1 + Fraction(delta)
        P = tuple(tuple(factor * x for x in row) for row in P0)
        margins = ellipsoid.corner_margins(system, domain, P)
        if not all(m is not None and m >= 0 for m in margins):
            continue
        estimate = exact.gamma_estimate(system, box, P)
        g2 = None if estimate is None else exact.gamma_squared_upper_bound(system, box, P, estimate)
        if g2 is None or not g2 < 1:
            return None
        cert = region.RegionCertificate(
            system, domain, P, g2, claims_of(system, domain, P, g2, dwell_budget), meta={**meta, "scale_delta": delta}
        )
        check = region.check(cert)
        return (cert, check) if check.valid else None
    return None


def solve_region(
    system: SampledSystem,
    domain: Domain,
    objective: str = "balanced",
    contraction: float | None = None,
    dwell_budget: tuple[Any, ...] | None = None,
    c_max: float | None = None,
) -> RegionResult:
    """Solve one objective at contraction c (default: DEFAULT_CONTRACTION of the largest), round, check exactly."""
    if objective not in OBJECTIVES:
        raise ValueError(f"objective must be one of {', '.join(OBJECTIVES)}, got {objective!r}")
    start = time.perf_counter()
    if contraction is None:
        c_max = max_contraction(system, domain) if c_max is None else c_max
        if c_max is None:
            return RegionResult(objective, 0.0, None, None, "rho box not certifiable", time.perf_counter() - start)
        contraction = DEFAULT_CONTRACTION * c_max
    c = float(contraction)
    targets: tuple[float, float] | None = None
    if objective == "balanced":
        own_step, own_jump = (_own_bound(system, domain, c, kind) for kind in ("reference_step", "regime_jump"))
        if own_step is None or own_jump is None:
            return RegionResult(objective, c, None, None, "an own optimum failed", time.perf_counter() - start)
        targets = (own_step, own_jump)
    if objective == "initial_set":
        P_scaled, status = _dual_volume(system, domain, c)
    else:
        P_scaled, status = _primal(system, domain, c, objective, targets)
    if P_scaled is None:
        return RegionResult(objective, c, None, None, status, time.perf_counter() - start)
    meta = {
        "generator": "certify.engine.region.lmi",
        "objective": objective,
        "contraction_c": c,
        "status": status,
        "targets": None if targets is None else list(targets),
    }
    found = _exactify(system, domain, P_scaled, meta, dwell_budget)
    seconds = time.perf_counter() - start
    if found is None:
        return RegionResult(objective, c, None, None, f"{status}; the rounded P failed the exact check", seconds)
    return RegionResult(objective, c, found[0], found[1], status, seconds)


def _own_bound(system: SampledSystem, domain: Domain, c: float, kind: str) -> float | None:
    """The solver's optimum b* (reference step) or J* (regime jump) at contraction c (a float target)."""
    P_scaled, _ = _primal(system, domain, c, kind, None)
    if P_scaled is None:
        return None
    S = np.array(SCALING, dtype=float)
    direction = ellipsoid.step_direction() if kind == "reference_step" else ellipsoid.jump_direction(system)
    x = S @ np.array([float(v) for v in direction])
    value = float(x @ P_scaled @ x)
    return 1 / math.sqrt(value) if value > 0 else None


def with_dwell_budget(cert: region.RegionCertificate, dwell_budget: tuple[Any, ...] | None) -> RegionResult:
    """The same P with its claims re-derived for another dwell budget (J, A), re-checked exactly."""
    start = time.perf_counter()
    claims = claims_of(cert.system, cert.domain, cert.P, cert.gamma_squared, dwell_budget)
    new = region.RegionCertificate(cert.system, cert.domain, cert.P, cert.gamma_squared, claims, meta=cert.meta)
    check = region.check(new)
    meta = cert.meta
    return RegionResult(
        str(meta.get("objective", "")),
        float(meta.get("contraction_c", 0.0)),
        new if check.valid else None,
        check,
        str(meta.get("status", "")),
        time.perf_counter() - start,
    )


def best_dwell(
    system: SampledSystem,
    domain: Domain,
    dwell_budget: tuple[Any, ...],
    c_max: float,
    fractions: tuple[Any, ...] = (0.3, 0.5, 0.7, 0.8, 0.9, 0.95, 0.98),
) -> RegionResult | None:
    """The dwell's own optimum: over c = f c_max, the jump-optimal P with the smallest exact N*."""
    best: RegionResult | None = None
    best_samples = 0
    for f in fractions:
        result = solve_region(system, domain, "regime_jump", contraction=f * c_max, dwell_budget=dwell_budget)
        dwell = None if result.certificate is None else result.certificate.claims.dwell
        if dwell is not None and (best is None or dwell.samples < best_samples):
            best, best_samples = result, dwell.samples
    return best


__all__ = [
    "OBJECTIVES",
    "RegionResult",
    "solve_region",
    "max_contraction",
    "claims_of",
    "best_dwell",
    "with_dwell_budget",
    "DEFAULT_CONTRACTION",
    "SMALL_CONTRACTION",
]
