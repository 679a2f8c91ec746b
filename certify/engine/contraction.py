"""Contraction factor gamma, the ISS constant of (iss) and the ultimate bound through (g).

Implements the "bounded residuals" step: with A_d(rho)^T P A_d(rho) <= gamma^2 P
on [rho_L, rho_U] (endpoints suffice, by the Lemma) and the forced recursion
(forced) xi_{k+1} = A_d xi_k + B g_k,

    limsup |xi_k|_2 <= sqrt(B^T P B) / (sqrt(lambda_min P) (1 - gamma)) * g_bar     (iss)

with g_k = Tc(-k2 rho nu_k + a eps_u,k) of (g).  B and g are taken from the
derivation ``certify.derivations.forced`` (``forcing_direction``,
``forcing_magnitude``), never retyped.

* :func:`gamma_of` -- gamma of a given P (float estimate; exact upper bound in
  :class:`certify.exact.ExactVerification`).
* :func:`best_gamma` -- min over P of gamma: bisection on c with gamma^2 = 1 - c Tc
  in the Tc-scaled LMI of :mod:`certify.lmi` ((P - A^T P A)/Tc >= c P); the
  reported gamma is proved for the rounded P in exact arithmetic.
* :func:`iss_constant`, :func:`best_iss` -- the constant of (iss) for a P, and
  minimised over P: for fixed c, min B^T P B subject to P >= I and the
  contraction LMI (homogeneous in P, so lambda_min P >= 1 is a normalisation),
  then a golden-section search over c.  The reported constant uses the proved
  lambda_min lower bound and gamma upper bound of the rounded P, so it is an
  upper bound on the true constant of that P.
* :func:`ultimate_bound` -- g_bar = max |g| over rho in [rho_L, rho_U],
  |nu| <= nu_bar, |eps_u| <= eps_u_bar, 0 < a <= a_max (g is multilinear, so
  the max is at a vertex of the box), times the best ISS constant.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from fractions import Fraction
from functools import cache, lru_cache
from typing import Any

import numpy as np

from certify import derived
from certify.display import Displayed
from certify.engine import exact, lmi
from certify.engine.budget import solver_options
from certify.engine.certificate import Certificate, rationalize_symmetric
from certify.engine.exact import ExactVerification, gamma_estimate
from certify.engine.frozen import spectral_radius
from certify.engine.linalg import Matrix, min_eig_estimate
from certify.engine.lmi import SCALING, EndpointProblem, to_original
from certify.engine.system import SampledSystem
from certify.numbers import format_exact, interval, nonnegative, positive
from certify.tolerances import LMI_SOLVER_EPS, ROUND_DIGITS


def _rho(rho_interval: Any) -> tuple[Fraction, Fraction]:
    return interval(rho_interval[0], rho_interval[1], "rho")


@cache
def forcing_vector() -> tuple[Fraction, Fraction, Fraction]:
    """B of (forced), exactly, from the derivation."""
    b1, b2, b3 = (Fraction(x) for x in derived.forcing_B())
    return b1, b2, b3


# gamma --------------------------------------------------------------------------
def gamma_of(system: SampledSystem, rho_interval: Any, P: Any) -> float | None:
    """Smallest gamma with A_d(rho_i)^T P A_d(rho_i) <= gamma^2 P at both endpoints (float estimate)."""
    cert = Certificate(system=system, rho=_rho(rho_interval), P=P)
    return gamma_estimate(system, cert.rho, cert.P)


@dataclass(frozen=True)
class GammaResult:
    """The best contraction factor found, proved for ``certificate`` (gamma^2 <= gamma_squared exactly)."""

    gamma: float  # sqrt(gamma_squared) rounded up: a proved upper bound for this P
    gamma_squared: Fraction
    c: float  # gamma^2 = 1 - c Tc imposed at the last feasible bisection point
    bracket: tuple[float, float]  # (feasible c, infeasible c)
    certificate: Any
    verification: Any
    iterations: int
    seconds: float

    def to_json(self) -> dict[str, Any]:
        return {
            "gamma": self.gamma,
            "gamma_squared": format_exact(self.gamma_squared),
            "c": self.c,
            "bracket_c": list(self.bracket),
            "iterations": self.iterations,
            "seconds": self.seconds,
            "one_minus_gamma": 1 - self.gamma,
        }


def _c_cap(system: SampledSystem, rho: tuple[Fraction, Fraction]) -> float:
    """gamma >= max spectral radius of the endpoints, so c <= (1 - r^2)/Tc."""
    r = max(spectral_radius(system, float(x)) for x in rho)
    return max(0.0, (1 - r * r) / float(system.Tc))


def best_gamma(system: SampledSystem, rho_interval: Any, iterations: int = 40) -> GammaResult | None:
    """min over P of gamma on [rho_L, rho_U] by bisection on c (gamma^2 = 1 - c Tc); None if not certifiable."""
    start = time.perf_counter()
    rho = _rho(rho_interval)
    lo, hi = 0.0, _c_cap(system, rho)
    best: tuple[float, Certificate, ExactVerification, Fraction] | None = None  # (c, P, its check, its gamma^2)
    n = 0
    base = lmi.solve_endpoint_lmi(system, rho[0], rho[1])
    if base.ok and base.margin > 0:
        cert = lmi.candidate_certificate(system, base)
        check = exact.verify(cert)
        if check.valid and check.gamma_squared_upper is not None:
            best = (0.0, cert, check, check.gamma_squared_upper)
    if best is None:
        return None
    while n < iterations and hi - lo > 1e-6 * hi:
        mid = (lo + hi) / 2
        n += 1
        sol = lmi.solve_endpoint_lmi(system, rho[0], rho[1], contraction=mid)
        accepted = False
        if sol.ok and sol.margin > 0:
            cert = lmi.candidate_certificate(system, sol)
            check = exact.verify(cert)
            if check.valid and check.gamma_squared_upper is not None:
                accepted = True
                if check.gamma_squared_upper < best[3]:
                    best = (mid, cert, check, check.gamma_squared_upper)
        if accepted:
            lo = mid
        else:
            hi = mid
    c, cert, check, g2 = best
    gamma = check.gamma_upper
    if gamma is None:  # never: best keeps only checks with a gamma^2 bound
        raise AssertionError("a kept check has no gamma bound")
    return GammaResult(
        gamma=gamma,
        gamma_squared=g2,
        c=c,
        bracket=(lo, hi),
        certificate=cert,
        verification=check,
        iterations=n,
        seconds=time.perf_counter() - start,
    )


# ISS ---------------------------------------------------------------------------------
def _upper(P: Matrix) -> tuple[Fraction, Fraction, Fraction, Fraction, Fraction, Fraction]:
    """P_11, P_12, P_13, P_22, P_23, P_33: the upper triangle, row by row."""
    return P[0][0], P[0][1], P[0][2], P[1][1], P[1][2], P[2][2]


def iss_constant(system: SampledSystem, rho_interval: Any, P: Any) -> float | None:
    """sqrt(B^T P B) / (sqrt(lambda_min P) (1 - gamma)) of (iss) for this P (None if gamma >= 1 or P not > 0)."""
    cert = Certificate(system=system, rho=_rho(rho_interval), P=P)
    gamma = gamma_estimate(system, cert.rho, cert.P)
    lam = min_eig_estimate(cert.P)
    if gamma is None or not gamma < 1 or not lam > 0:
        return None
    # evaluated on the floats' exact values: in float arithmetic the (1 - gamma)^2 of (iss) cancels to 0 for
    # gamma within ~1e-8 of 1 (Tc = 1e-8), a division by zero
    K2 = derived.iss_gain_squared(*_upper(cert.P), Fraction(lam), Fraction(gamma))
    return math.sqrt(float(K2))


def proved_iss_constant(verification: ExactVerification, P: Matrix) -> float | None:
    """An upper bound on the (iss) constant of P from the exact bounds (lambda_min lower, gamma upper).

    K^2 of (iss) grows with gamma and falls with lambda_min, so evaluating it exactly
    at (lambda_min lower bound, gamma upper bound) bounds it from above.
    """
    if verification.gamma_squared_upper is None or verification.lambda_min_P_lower <= 0:
        return None
    gamma_up = verification.gamma_upper
    if gamma_up is None or not gamma_up < 1:
        return None
    K2 = derived.iss_gain_squared(*_upper(P), verification.lambda_min_P_lower, Fraction(gamma_up))
    # float() rounds to nearest: two ulps up on the square root keep it an upper bound
    return math.nextafter(math.nextafter(math.sqrt(float(K2)), math.inf), math.inf)


class IssProblem:
    """min B^T P B  s.t.  S^T P~ S >= I,  (P~ - A~_i^T P~ A~_i)/Tc >= c P~  (DPP in rho_i, rho_i^2, c)."""

    def __init__(self, system: SampledSystem):
        import cvxpy as cp  # deferred on purpose: the exact checker never loads a solver

        template = EndpointProblem()  # reuse its Tc-scaled constraint construction (its own parameters)
        self.template = template
        self.system = system
        S = np.array(SCALING, dtype=float)
        B = np.array([float(x) for x in forcing_vector()])
        SB = S @ B
        P = template.P
        constraints = [c for c in template.problem.constraints[2:]]  # the two endpoint LMIs (margin t)
        constraints += [template.t == 0, S.T @ P @ S >> np.eye(3)]
        self.problem = cp.Problem(cp.Minimize(SB @ P @ SB), constraints)
        assert self.problem.is_dpp()

    def solve(self, rho: tuple[Fraction, Fraction], c: float) -> np.ndarray | None:
        import warnings

        import cvxpy as cp  # deferred on purpose: the exact checker never loads a solver

        t = self.template
        t.set_parameters(self.system, rho[0], rho[1], c)
        limit = solver_options("an ISS solve")
        if limit is None:  # the command's budget is spent: no solve
            return None
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", UserWarning)
                self.problem.solve(
                    solver=cp.CLARABEL,
                    tol_gap_abs=LMI_SOLVER_EPS,
                    tol_gap_rel=LMI_SOLVER_EPS,
                    tol_feas=LMI_SOLVER_EPS,
                    max_iter=200,
                    warm_start=False,
                    **limit,
                )
        except cp.error.SolverError:
            return None
        if self.problem.status not in cp.settings.SOLUTION_PRESENT or t.P.value is None:
            return None
        return np.asarray((t.P.value + t.P.value.T) / 2)


@lru_cache(maxsize=16)
def _iss_problem(system: SampledSystem) -> IssProblem:
    return IssProblem(system)


@dataclass(frozen=True, repr=False)
class IssResult(Displayed):
    """The smallest (iss) constant found over P; ``constant`` is proved for ``certificate`` (an upper bound)."""

    constant: float
    constant_estimate: float
    gamma: float
    c: float
    certificate: Any
    verification: Any
    evaluations: int
    seconds: float

    @property
    def value(self) -> float:
        return self.constant

    def to_json(self) -> dict[str, Any]:
        return {
            "constant": self.constant,
            "constant_estimate": self.constant_estimate,
            "gamma": self.gamma,
            "c": self.c,
            "evaluations": self.evaluations,
            "seconds": self.seconds,
        }


def best_iss(system: SampledSystem, rho_interval: Any, evaluations: int = 30) -> IssResult | None:
    """Minimise the (iss) constant over P (golden section over c, a convex problem for each c)."""
    start = time.perf_counter()
    rho = _rho(rho_interval)
    gamma_best = best_gamma(system, rho)
    if gamma_best is None:
        return None
    c_max = gamma_best.bracket[0]
    problem = _iss_problem(system)
    cache: dict[float, tuple[float, Any]] = {}

    def evaluate(c: float) -> tuple[float, Any]:
        if c in cache:
            return cache[c]
        Ps = problem.solve(rho, c)
        if Ps is None:
            cache[c] = (math.inf, None)
            return cache[c]
        cert = Certificate(
            system=system,
            rho=rho,
            P=to_original(rationalize_symmetric(Ps, ROUND_DIGITS)),
            meta={"generator": "certify.contraction.best_iss", "c": c},
        )
        check = exact.verify(cert)
        K = proved_iss_constant(check, cert.P) if check.valid else None
        cache[c] = (math.inf if K is None else K, (cert, check))
        return cache[c]

    # golden section on log c over (c_max * 1e-4, c_max): K(c) is unimodal in practice
    a, b = math.log(c_max * 1e-4), math.log(c_max * (1 - 1e-6))
    phi = (math.sqrt(5) - 1) / 2
    x1, x2 = b - phi * (b - a), a + phi * (b - a)
    n = 0
    while n < evaluations:
        n += 1
        if evaluate(math.exp(x1))[0] <= evaluate(math.exp(x2))[0]:
            b, x2 = x2, x1
            x1 = b - phi * (b - a)
        else:
            a, x1 = x1, x2
            x2 = a + phi * (b - a)
    finite = [(K, c, data) for c, (K, data) in cache.items() if data is not None and math.isfinite(K)]
    if not finite:
        return None
    K, c, (cert, check) = min(finite, key=lambda item: item[0])
    return IssResult(
        constant=K,
        constant_estimate=iss_constant(system, rho, cert.P) or math.inf,
        gamma=check.gamma_upper,
        c=c,
        certificate=cert,
        verification=check,
        evaluations=len(cache),
        seconds=time.perf_counter() - start,
    )


# ultimate bound -----------------------------------------------------------------------
@dataclass(frozen=True, repr=False)
class BoundResult(Displayed):
    """limsup |xi|_2 <= constant * g_bar (iss), with g_bar = max |g| of (g) over the residual box."""

    bound: float
    g_bar: Fraction
    constant: float
    iss: IssResult | None

    @property
    def value(self) -> float:
        return self.bound

    def to_json(self) -> dict[str, Any]:
        return {
            "bound": self.bound,
            "g_bar": format_exact(self.g_bar),
            "g_bar_float": float(self.g_bar),
            "constant": self.constant,
        }


def g_bar(system: SampledSystem, rho_interval: Any, nu_bar: Any, eps_u_bar: Any, a_max: Any) -> Fraction:
    """max |g| of (g) over rho in [rho_L, rho_U], |nu| <= nu_bar, |eps_u| <= eps_u_bar, 0 < a <= a_max (exact).

    g is affine in each of rho, nu, a, eps_u separately, so |g| attains its max at a vertex of the box
    (a = 0 included as the closure of a > 0).
    """
    rho = _rho(rho_interval)
    nb, eb, am = nonnegative(nu_bar, "nu_bar"), nonnegative(eps_u_bar, "eps_u_bar"), positive(a_max, "a_max")
    g = derived.g_of_residuals
    return max(
        abs(Fraction(g(system.Tc, system.k2, r, n, a, e)))
        for r in rho
        for n in (-nb, nb)
        for e in (-eb, eb)
        for a in (Fraction(0), am)
    )


def ultimate_bound(
    system: SampledSystem, rho_interval: Any, nu_bar: Any, eps_u_bar: Any, a_max: Any, iss: IssResult | None = None
) -> BoundResult | None:
    """The ultimate bound of (iss) with the best ISS constant over P (None if the interval is not certifiable)."""
    gb = g_bar(system, rho_interval, nu_bar, eps_u_bar, a_max)
    iss = best_iss(system, rho_interval) if iss is None else iss
    if iss is None:
        return None
    # float(gb) and the product each round to nearest (half an ulp each): two ulps up keep it an upper bound
    bound = math.nextafter(math.nextafter(iss.constant * float(gb), math.inf), math.inf)
    return BoundResult(bound=bound, g_bar=gb, constant=iss.constant, iss=iss)


__all__ = [
    "gamma_of",
    "best_gamma",
    "GammaResult",
    "iss_constant",
    "best_iss",
    "IssResult",
    "ultimate_bound",
    "BoundResult",
    "g_bar",
    "forcing_vector",
    "proved_iss_constant",
]
