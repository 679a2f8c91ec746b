"""Exact rational re-verification of a certificate: the only source of "valid".

Implements the check of Theorem 1 (eq. lmi) with the matrix-convexity Lemma:
P > 0 and P - A_d(rho_i)^T P A_d(rho_i) > 0 at the two endpoints rho_i of
[rho_L, rho_U], with A_d of (Ad) evaluated exactly from the derivation, P,
k1, k2, Tc and rho all ``Fraction``.  The same check holds for any affine family
A(rho) = A0 + rho A1 of n states (:class:`certify.engine.affine.AffineSystem`): A(rho) is affine in rho
there too, so the Lemma applies unchanged, with A(rho_i) exact from the family's rational A0, A1.  Positive definiteness is decided by an
exact LDL^T, computed fraction-free over the integers (:mod:`certify.engine.linalg`).  The Lemma then
extends the endpoint inequalities to every rho in the interval, which gives
uniform exponential stability for every rho sequence in it.

Rigorous lower bounds: if M - t I > 0 exactly, then lambda_min(M) > t.  Each
reported ``*_lower`` value is such a t, proved by an exact LDL^T.  Float
values (``lambda_min_P``, ``endpoint_margins``, ``gamma``) are estimates from
the exact matrices rounded once to floats; they never decide the verdict.

No solver is imported here.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from fractions import Fraction
from typing import TYPE_CHECKING, Any

import numpy as np

from certify.display import Displayed
from certify.engine.family import System, matrix_name
from certify.engine.linalg import (
    ExactMatrix,
    Matrix,
    congruence,
    is_positive_definite,
    min_eig_estimate,
    min_eig_lower_bound,
    scaled_float,
    stein,
    subtract,
    to_float,
)
from certify.numbers import format_exact, format_lower_bound, format_upper_bound

if TYPE_CHECKING:  # the certificate module's loaders use this checker
    from certify.engine.certificate import Certificate


def endpoint_matrices(system: System, rho: tuple[Fraction, Fraction], P: Matrix) -> tuple[ExactMatrix, ExactMatrix]:
    """P - A_d(rho_i)^T P A_d(rho_i) at rho_L and rho_U (the two LMIs of (lmi)), exactly."""
    lo, hi = (stein(system.A_exact(r), P) for r in rho)
    return lo, hi


@dataclass(frozen=True, repr=False)
class ExactVerification(Displayed):
    """The outcome of the exact check of (lmi) at both endpoints.

    ``valid`` is True only if P is symmetric, P > 0 and both endpoint matrices
    are > 0, all decided in exact arithmetic.  ``*_lower`` are rigorous lower
    bounds (Fractions); ``lambda_min_P``, ``endpoint_margins``, ``gamma`` are
    float estimates.  ``gamma_squared_upper`` is a rational g2 with
    A_i^T P A_i < g2 P proved exactly at both endpoints (None if not valid), so
    the contraction factor gamma of (iss) is at most ``gamma_upper``.
    """

    valid: bool
    reasons: tuple[str, ...]
    lambda_min_P_lower: Fraction
    endpoint_margin_lower: tuple[Fraction, Fraction]
    lambda_min_P: float
    endpoint_margins: tuple[float, float]
    gamma: float | None
    gamma_squared_upper: Fraction | None
    seconds: float

    @property
    def gamma_upper_exact(self) -> Fraction | None:
        """A rational g >= sqrt(gamma_squared_upper), proved (g^2 >= gamma_squared_upper exactly): gamma <= g."""
        if self.gamma_squared_upper is None:
            return None
        g = math.sqrt(float(self.gamma_squared_upper))
        while Fraction(g) ** 2 < self.gamma_squared_upper:  # float sqrt rounds to nearest: step up until proved
            g = math.nextafter(g, math.inf)
        return Fraction(g)

    @property
    def gamma_upper(self) -> float | None:
        """:attr:`gamma_upper_exact` as a float (exactly that value: it is a float)."""
        g = self.gamma_upper_exact
        return None if g is None else float(g)

    def to_json(self) -> dict[str, Any]:
        return {
            "valid": self.valid,
            "reasons": list(self.reasons),
            # estimates beyond the float range (huge P) are null: JSON has no infinity
            "lambda_min_P": _finite_or_none(self.lambda_min_P),
            "endpoint_margins": [_finite_or_none(m) for m in self.endpoint_margins],
            "gamma": self.gamma,
            "lambda_min_P_lower": format_exact(self.lambda_min_P_lower),
            "endpoint_margin_lower": [format_exact(t) for t in self.endpoint_margin_lower],
            "gamma_upper": self.gamma_upper,
            "gamma_squared_upper": None if self.gamma_squared_upper is None else format_exact(self.gamma_squared_upper),
            "seconds": self.seconds,
        }

    def _summary(self) -> str:
        if not self.valid:
            return f"INVALID: {'; '.join(self.reasons)}"
        ends = ", ".join(format_lower_bound(m, 6) for m in self.endpoint_margin_lower)
        gamma = (
            f"; gamma <= {format_upper_bound(self.gamma_upper_exact, 10)}" if self.gamma_upper_exact is not None else ""
        )
        return f"VALID: lambda_min(P) >= {format_lower_bound(self.lambda_min_P_lower, 6)}, endpoint margins >= {ends}{gamma}"


def _finite_or_none(x: float) -> float | None:
    return x if math.isfinite(x) else None


def gamma_estimate(system: System, rho: tuple[Fraction, Fraction], P: Matrix) -> float | None:
    """Smallest gamma with A_i^T P A_i <= gamma^2 P at both endpoints (float; None if P is not > 0).

    gamma^2 = max_i lambda_max(P^{-1} A_i^T P A_i), a generalised symmetric eigenproblem, solved
    as lambda_max(C^{-1} A_i^T P A_i C^{-T}) with P = C C^T (Cholesky).
    """
    # the generalised eigenvalues are invariant under a common scaling: scale both by P's power of two
    Pf, e = scaled_float(P)
    factor = Fraction(2) ** -e
    try:
        C = np.linalg.cholesky(Pf)
        g2 = -math.inf
        for r in rho:
            APA = to_float([[x * factor for x in row] for row in congruence(system.A_exact(r), P)])
            half = np.linalg.solve(C, APA)  # C^{-1} APA
            g2 = max(g2, float(np.linalg.eigvalsh(np.linalg.solve(C, half.T).T)[-1]))
    except (np.linalg.LinAlgError, ValueError, OverflowError):
        return None
    return math.sqrt(g2) if math.isfinite(g2) and g2 >= 0 else None


def gamma_squared_upper_bound(
    system: System, rho: tuple[Fraction, Fraction], P: Matrix, estimate: float
) -> Fraction | None:
    """A rational g2 with g2 P - A_i^T P A_i > 0 proved exactly at both endpoints, or None."""
    APA = [congruence(system.A_exact(r), P) for r in rho]
    g2_est = estimate * estimate
    for backoff in (1e-7, 1e-5, 1e-3, 1e-1, 1.0):
        # step up towards 1 by a fraction of the gap 1 - gamma^2, which is O(Tc) here
        g2 = Fraction(f"{g2_est + max(1.0 - g2_est, 1e-15) * backoff:.15e}")
        if all(is_positive_definite(subtract(tuple(tuple(g2 * x for x in row) for row in P), M)) for M in APA):
            return g2
    return None


@dataclass(frozen=True)
class ExactDecision:
    """Whether (lmi) holds for an exact P on [rho_L, rho_U], decided by LDL^T pivots, without any bound."""

    valid: bool
    reasons: tuple[str, ...]
    P_positive: bool
    endpoint: tuple[ExactMatrix, ExactMatrix]  # P - A_d(rho_i)^T P A_d(rho_i), exactly


def decide(system: System, rho: tuple[Fraction, Fraction], P: Matrix) -> ExactDecision:
    """The decision of (lmi): P symmetric, P > 0 and both endpoint matrices > 0, exactly.

    What :func:`check_matrix` reports as ``valid``; a search calls it alone on its probes (a quarter of
    the cost of the full check) and verifies the end it reports in full.
    """
    reasons: list[str] = []
    symmetric = len(P) == system.n and all(P[i][j] == P[j][i] for i in range(len(P)) for j in range(i))
    if not symmetric:
        reasons.append("P is not symmetric")
    P_pd = symmetric and is_positive_definite(P)
    if not P_pd:
        reasons.append("P is not positive definite (an LDL^T pivot is <= 0)")
    endpoint = endpoint_matrices(system, rho, P)
    for r, M in zip(rho, endpoint):
        if not is_positive_definite(M):
            est = min_eig_estimate(M)
            A = matrix_name(system)
            reasons.append(
                f"P - {A}(rho)^T P {A}(rho) is not positive definite at rho = {format_exact(r)} (lambda_min ~ {est:.6g})"
            )
    return ExactDecision(not reasons, tuple(reasons), P_pd, endpoint)


def check_matrix(system: System, rho: tuple[Fraction, Fraction], P: Matrix) -> ExactVerification:
    """Exact check of (lmi) for a given exact symmetric P on [rho_L, rho_U]: :func:`decide` and the bounds."""
    start = time.perf_counter()
    decision = decide(system, rho, P)
    gamma = gamma_estimate(system, rho, P) if decision.P_positive else None
    g2_upper = gamma_squared_upper_bound(system, rho, P, gamma) if (decision.valid and gamma is not None) else None
    return ExactVerification(
        valid=decision.valid,
        reasons=decision.reasons,
        lambda_min_P_lower=min_eig_lower_bound(P),
        endpoint_margin_lower=(min_eig_lower_bound(decision.endpoint[0]), min_eig_lower_bound(decision.endpoint[1])),
        lambda_min_P=min_eig_estimate(P),
        endpoint_margins=(min_eig_estimate(decision.endpoint[0]), min_eig_estimate(decision.endpoint[1])),
        gamma=gamma,
        gamma_squared_upper=g2_upper,
        seconds=time.perf_counter() - start,
    )


def verify(cert: Certificate) -> ExactVerification:
    """Exact re-verification of a :class:`certify.certificate.Certificate`. Pure Fractions, no solver."""
    return check_matrix(cert.system, cert.rho, cert.P)


__all__ = [
    "ExactVerification",
    "ExactDecision",
    "decide",
    "verify",
    "check_matrix",
    "endpoint_matrices",
    "gamma_estimate",
    "gamma_squared_upper_bound",
]
