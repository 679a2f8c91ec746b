"""The regional certificate on a convex invariant set, found by SDP and made exact (the exact check decides).

:func:`solve_convex_region` for the paper's loop on a declared domain (:class:`certify.engine.region.domain.Domain`):

1. coordinates y = T x of the rho box (:func:`certify.engine.convex.candidate.norm_coordinates`) and the
   max-margin sos-convex candidate; its margin t gives the contraction c = ``contraction`` * t
   (decay = 1 - c Tc, a short decimal: N(A y) <= decay^(1/2d) N(y));
2. the regional SDP (:func:`certify.engine.convex.solve.solve_region_norm`): the four corner forms
   (k2/u_max) v_c^T x bounded by 1 on {V <= 1}, and the objective ``reference_step`` (min V(e_1)),
   ``regime_jump`` (min V(h)) or ``balanced`` (the same fraction of both own optima, as
   :mod:`certify.engine.region.lmi` does for the ellipsoid);
3. V rounded and scaled up by (1 + delta) until every Gram matrix (corners, vertices, Hessian)
   projects onto its exact identity with a positive definite result; then the |e| and |w| bounds
   (a small SDP min M each, rounded up, projected) and the canonical claims;
4. :func:`certify.engine.convex.region_check.check` -- the only source of "valid".
"""

from __future__ import annotations

import dataclasses
import time
import warnings
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

import numpy as np

from certify.display import Displayed
from certify.engine.budget import solver_options
from certify.engine.certificate import rationalize_symmetric
from certify.engine.convex import region_check
from certify.engine.convex.bounds import LinearBound, bound_form, image, in_coordinates
from certify.engine.convex.candidate import norm_coordinates, solved_S
from certify.engine.convex.certificate import ConvexCertificate
from certify.engine.convex.hessian import hessian_form
from certify.engine.convex.region_certificate import ConvexRegionCertificate
from certify.engine.convex.roots import root_lower
from certify.engine.convex.solve import (
    NormCandidate,
    blocks,
    power_coefficients,
    region_norm_attempts,
    solve_norm,
    solve_region_norm,
)
from certify.engine.linalg import ExactMatrix, is_positive_definite
from certify.engine.region import ellipsoid
from certify.engine.region.domain import Domain
from certify.engine.sos.coordinates import inverse, transform
from certify.engine.sos.gram import decrease_form, project_gram
from certify.engine.sos.polynomial import Exponent, Form, gram_form, monomial_basis
from certify.engine.system import SampledSystem
from certify.tolerances import ROUND_DIGITS

OBJECTIVES = ("reference_step", "regime_jump", "balanced")
#: c as a fraction of the max-margin candidate's margin (a lower bound of the largest contraction)
DEFAULT_CONTRACTION = 0.5
_SCALE_BACKOFF = (0.0, 1e-12, 1e-10, 1e-8, 1e-6, 1e-4, 1e-2)
_BOUND_BACKOFF = (1e-9, 1e-7, 1e-5, 1e-3, 1e-1)


@dataclass(frozen=True, repr=False)
class ConvexRegionResult(Displayed):
    """One regional solve: the certificate and its exact check (None when nothing passed), and what happened."""

    objective: str
    degree: int
    contraction: float
    certificate: ConvexRegionCertificate | None
    check: region_check.ConvexRegionCheck | None
    status: str
    seconds: float

    @property
    def valid(self) -> bool:
        return self.check is not None and self.check.valid


@dataclass(frozen=True)
class _Setup:
    system: SampledSystem
    domain: Domain
    degree: int
    T: tuple[Any, ...]
    transformed: tuple[Any, ...]
    corner_lines: tuple[Any, ...]  # exact l_c = T^-T v_c
    step: np.ndarray  # T e_1 (float)
    jump: np.ndarray  # T h (float)


def _setup(system: SampledSystem, domain: Domain, degree: int) -> _Setup:
    family = system.affine()
    lo, hi = domain.rho_box
    T = norm_coordinates(family, lo, hi)
    T_inverse = _inverse_of(T)
    transformed = tuple(transform(T, T_inverse, family.A_exact(r)) for r in (lo, hi))
    lines = tuple(in_coordinates(T_inverse, v) for _, _, v in ellipsoid.corner_vectors(system, domain))

    def floats(x: Sequence[Fraction]) -> np.ndarray:
        return np.array([float(v) for v in image(T, x)])

    return _Setup(
        system,
        domain,
        degree,
        T,
        transformed,
        lines,
        floats(ellipsoid.step_direction()),
        floats(ellipsoid.jump_direction(system)),
    )


def _inverse_of(T: ExactMatrix) -> ExactMatrix:
    T_inverse = inverse(T)
    if T_inverse is None:  # never: norm_coordinates returns an invertible T
        raise ArithmeticError("the norm coordinates are singular")
    return T_inverse


Targets = list[tuple[np.ndarray, float]]


def _region_problem(setup: _Setup, decay: Fraction, targets: Targets) -> dict[str, Any]:
    """The arguments of the regional SDP (:func:`certify.engine.convex.solve.region_norm_attempts`) of this setup."""
    scale = float(setup.system.k2 / setup.domain.u_max)
    return dict(
        matrices=setup.transformed,
        degree=setup.degree,
        decay=decay,
        scale=setup.system.Tc,
        bounded=[[float(x) * scale for x in line] for line in setup.corner_lines],
        targets=targets,
    )


def _own_value(setup: _Setup, decay: Fraction, point: np.ndarray) -> float | None:
    candidate = solve_region_norm(**_region_problem(setup, decay, [(point, 1.0)]))
    return candidate.objective if candidate.Q is not None and candidate.objective and candidate.objective > 0 else None


def _linear_bound(setup: _Setup, V: Form, Q: ExactMatrix, direction: Sequence[Fraction]) -> LinearBound | None:
    """min M with M V - (l^T y)^(2d) SOS for the exact V, rounded up and projected; None if nothing is definite."""
    import cvxpy as cp  # deferred on purpose: the exact checker never loads a solver

    degree = setup.degree
    b = blocks(len(direction), degree // 2)
    line = [float(x) for x in direction]
    v = np.array([float(V.get(m, 0)) for m in monomial_basis(len(direction), degree)]) / b.mu  # scaled coefficients
    W, M = cp.Variable((b.N, b.N), symmetric=True), cp.Variable()
    problem = cp.Problem(
        cp.Minimize(M), [b.C @ cp.vec(W, order="C") == M * v - power_coefficients(line, degree), W >> 0]
    )
    limit = solver_options("a convex-region bound solve")
    if limit is None:  # the command's budget is spent: no solve, no bound
        return None
    with warnings.catch_warnings():  # "solution may be inaccurate": the projection and the exact check decide
        warnings.simplefilter("ignore", UserWarning)
        problem.solve(solver=cp.CLARABEL, **limit)
    if M.value is None or W.value is None:
        return None
    W_plain = b.plain((W.value + W.value.T) / 2)
    Q_float = np.array([[float(x) for x in row] for row in Q])
    for eps in _BOUND_BACKOFF:
        M_exact = Fraction(f"{float(M.value) * (1 + eps):.{ROUND_DIGITS - 1}e}")
        guess = W_plain + float(M_exact - Fraction(float(M.value))) * Q_float
        Wx = project_gram(
            rationalize_symmetric(guess, ROUND_DIGITS), b.basis, bound_form(V, M_exact, direction, degree)
        )
        if is_positive_definite(Wx):
            return LinearBound(M_exact, Wx)
    return None


def _exactify(
    setup: _Setup, candidate: NormCandidate, decay: Fraction, dwell_budget: DwellBudget, meta: dict[str, Any]
) -> tuple[ConvexRegionCertificate | None, region_check.ConvexRegionCheck] | None:
    """Round and scale V until every Gram is exactly definite, then the |e|, |w| bounds and the claims."""
    system, domain, n = setup.system, setup.domain, setup.degree
    Q0 = rationalize_symmetric(candidate.Q, ROUND_DIGITS)
    M_corner = (domain.u_max / system.k2) ** n
    for delta in _SCALE_BACKOFF:
        factor = 1 + Fraction(delta)
        Q = tuple(tuple(factor * x for x in row) for row in Q0)
        V = gram_form(Q, candidate.basis)
        Q_float = np.array([[float(x) for x in row] for row in Q])
        corners = []
        for W, line in zip(candidate.W, setup.corner_lines):
            guess = float(M_corner) * (W + float(Fraction(delta)) * Q_float)
            Wx = project_gram(
                rationalize_symmetric(guess, ROUND_DIGITS), candidate.basis, bound_form(V, M_corner, line, n)
            )
            corners.append(LinearBound(M_corner, Wx))
        if not all(is_positive_definite(c.W) for c in corners):
            continue
        norm = _norm_certificate(setup, candidate, Q, V, decay, float(factor))
        T_inverse = _inverse_of(setup.T)
        error = _linear_bound(setup, V, Q, in_coordinates(T_inverse, ellipsoid.step_direction()))
        w = _linear_bound(setup, V, Q, in_coordinates(T_inverse, ellipsoid.action_direction()))
        if error is None or w is None:
            return None
        claims = region_check.canonical_claims(system, domain, norm, corners, error, w, dwell_budget(norm, w))
        cert = ConvexRegionCertificate(
            system,
            domain,
            norm,
            tuple(corners),
            error,
            w,
            claims,
            region_check.expected_directions(system),
            meta={**meta, "scale_delta": delta},
        )
        check = region_check.check(cert)
        return (cert, check) if check.valid else (None, check)
    return None


def _norm_certificate(
    setup: _Setup, candidate: NormCandidate, Q: ExactMatrix, V: Form, decay: Fraction, factor: float
) -> ConvexCertificate:
    def project(G: Any, basis: Sequence[Exponent], target: Form) -> ExactMatrix:
        return project_gram(rationalize_symmetric(factor * G, ROUND_DIGITS), basis, target)

    H = project(candidate.G, candidate.hessian_basis, hessian_form(V, len(setup.T)))
    S = tuple(
        project(G, candidate.basis, decrease_form(V, A, decay, setup.system.Tc))
        for G, A in zip(solved_S(candidate), setup.transformed)
    )
    family = setup.system.affine()
    return ConvexCertificate(
        degree=setup.degree,
        coordinates=setup.T,
        Q=Q,
        H=H,
        S=S,
        family=(family.A0, family.A1),
        rho=setup.domain.rho_box,
        decay=decay,
        scale=setup.system.Tc,
        meta={"generator": "certify.convex.region"},
    )


def solve_convex_region(
    system: SampledSystem,
    domain: Domain,
    degree: int = 6,
    objective: str = "balanced",
    contraction: float = DEFAULT_CONTRACTION,
    dwell_jump: Any = None,
) -> ConvexRegionResult:
    """Solve, round and check one regional certificate on {V <= 1} (module docstring)."""
    if objective not in OBJECTIVES:
        raise ValueError(f"objective must be one of {', '.join(OBJECTIVES)}, got {objective!r}")
    start = time.perf_counter()
    setup = _setup(system, domain, degree)
    margin = solve_norm(setup.transformed, degree, scale=system.Tc).margin
    if not margin > 0:
        return ConvexRegionResult(
            objective,
            degree,
            0.0,
            None,
            None,
            f"no sos-convex norm on the box (margin {margin:.3g})",
            time.perf_counter() - start,
        )
    c = float(f"{contraction * margin:.3g}")
    decay = 1 - Fraction(f"{c:.3g}") * system.Tc
    targets = _targets(setup, decay, objective)
    if targets is None:
        return ConvexRegionResult(
            objective, degree, c, None, None, "an own optimum failed", time.perf_counter() - start
        )
    return _first_exact(setup, decay, targets, _budget(system, domain, dwell_jump), objective, c, start)


def _first_exact(
    setup: _Setup, decay: Fraction, targets: Targets, budget: DwellBudget, objective: str, c: float, start: float
) -> ConvexRegionResult:
    """Round and check each solver attempt's candidate in turn; the first that passes the exact check is the result.

    The status does not decide: on the paper's clip every attempt ends ``optimal_inaccurate`` and the first one's
    candidate passes, so one solve replaces five.  Nothing passed: the first failure is reported."""
    degree = setup.degree
    failure: ConvexRegionResult | None = None
    status = "not solved"
    for candidate in region_norm_attempts(**_region_problem(setup, decay, targets)):
        status = candidate.status
        meta = {"generator": "certify.convex.region", "objective": objective, "contraction_c": c, "status": status}
        found = _exactify(setup, candidate, decay, budget, meta)
        if found is not None and found[0] is not None:
            return ConvexRegionResult(objective, degree, c, found[0], found[1], status, time.perf_counter() - start)
        if failure is None:
            reasons = "" if found is None else "; ".join(found[1].reasons[:3])
            failure = ConvexRegionResult(
                objective,
                degree,
                c,
                None,
                None if found is None else found[1],
                f"{status}; the rounded norm failed the exact check {reasons}",
                0.0,
            )
    if failure is None:
        return ConvexRegionResult(objective, degree, c, None, None, status, time.perf_counter() - start)
    return dataclasses.replace(failure, seconds=time.perf_counter() - start)


def best_convex_region(
    system: SampledSystem, domain: Domain, degrees: tuple[int, ...] = (2, 6), objective: str = "balanced"
) -> ConvexRegionResult:
    """The valid result with the largest reference step x regime jump over ``degrees`` (else the last result).

    Degree 2 is the ellipsoid inside this kind: on a box with a quadratic certificate it is what the solver
    handles best (measured: on the clip (1/0.9, 10) degree 2 gives step 1.05, degree 6 only 0.17, although every
    (x^T P x)^3 is a degree-6 candidate); degree 6 is what certifies the paper's clip box.
    """
    results = [solve_convex_region(system, domain, degree=d, objective=objective) for d in degrees]
    valid = [r for r in results if r.valid]
    if not valid:
        return results[-1]
    return max(valid, key=_step_times_jump)


def _step_times_jump(result: ConvexRegionResult) -> Fraction:
    cert = result.certificate
    return Fraction(0) if cert is None else cert.claims.reference_step * cert.claims.regime_jump  # valid: cert


def _targets(setup: _Setup, decay: Fraction, objective: str) -> Targets | None:
    if objective == "reference_step":
        return [(setup.step, 1.0)]
    if objective == "regime_jump":
        return [(setup.jump, 1.0)]
    own_step, own_jump = (_own_value(setup, decay, p) for p in (setup.step, setup.jump))
    if own_step is None or own_jump is None:
        return None
    return [(setup.step, own_step), (setup.jump, own_jump)]


DwellBudget = Callable[[ConvexCertificate, LinearBound], tuple[Any, ...]]


def _budget(system: SampledSystem, domain: Domain, dwell_jump: Any) -> DwellBudget:
    """The dwell budget (J, 0): ``dwell_jump``, else a full-range d-jump when the claimed jump admits it, else half
    the claimed jump (as :mod:`certify.deployed_loop` states it for the ellipsoid)."""

    def budget(norm: ConvexCertificate, w: LinearBound) -> tuple[Any, ...]:
        if dwell_jump is not None:
            return Fraction(dwell_jump), Fraction(0)
        vals = region_check.norm_values(system, domain, norm, w)
        jump = root_lower(1 / vals.jump, norm.degree, region_check.CLAIM_DIGITS)
        width = domain.d_range[1] - domain.d_range[0]
        if width > 0 and width < jump:
            return width, Fraction(0)
        return jump / 2, Fraction(0)

    return budget


__all__ = ["OBJECTIVES", "DEFAULT_CONTRACTION", "ConvexRegionResult", "solve_convex_region", "best_convex_region"]
