"""Exact rational re-verification of a certificate: the only source of "valid".

Implements the check of Theorem 1 (eq. lmi) with the matrix-convexity Lemma:
P > 0 and P - A_d(rho_i)^T P A_d(rho_i) > 0 at the two endpoints rho_i of
[rho_L, rho_U], with A_d of (Ad) evaluated exactly from the derivation, P,
k1, k2, Tc and rho all ``Fraction``.  Positive definiteness of a symmetric M
is decided by the pivots of its LDL^T factorisation without pivoting
(Sylvester: all leading minors > 0 iff every pivot > 0).  The Lemma then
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
from typing import Sequence

import numpy as np

from certify.numbers import format_exact
from certify.system import ExactMatrix, SampledSystem

Matrix = Sequence[Sequence[Fraction]]


# exact linear algebra on 3x3 (any n) Fraction matrices ------------------------
def matmul(X: Matrix, Y: Matrix) -> ExactMatrix:
    n, m, p = len(X), len(Y), len(Y[0])
    return tuple(tuple(sum((X[i][k] * Y[k][j] for k in range(m)), Fraction(0)) for j in range(p)) for i in range(n))


def transpose(X: Matrix) -> ExactMatrix:
    return tuple(tuple(X[i][j] for i in range(len(X))) for j in range(len(X[0])))


def congruence(A: Matrix, P: Matrix) -> ExactMatrix:
    """A^T P A, exactly."""
    return matmul(transpose(A), matmul(P, A))


def subtract(X: Matrix, Y: Matrix) -> ExactMatrix:
    return tuple(tuple(X[i][j] - Y[i][j] for j in range(len(X[0]))) for i in range(len(X)))


def shift(M: Matrix, t: Fraction) -> ExactMatrix:
    """M - t I."""
    return tuple(tuple(M[i][j] - (t if i == j else 0) for j in range(len(M))) for i in range(len(M)))


def ldl_pivots(M: Matrix) -> tuple[Fraction, ...]:
    """Pivots d_1..d_k of M = L D L^T (no pivoting), stopping at the first pivot <= 0.

    M is symmetric positive definite iff all n pivots are returned and are > 0.
    """
    n = len(M)
    work = [list(map(Fraction, row)) for row in M]
    pivots = []
    for k in range(n):
        d = work[k][k]
        pivots.append(d)
        if d <= 0:
            break
        for i in range(k + 1, n):
            factor = work[i][k] / d
            if factor:
                for j in range(k + 1, i + 1):
                    work[i][j] -= factor * work[k][j]
                    work[j][i] = work[i][j]
    return tuple(pivots)


def is_positive_definite(M: Matrix) -> bool:
    """Exact test of M > 0 for a symmetric rational M."""
    if any(M[i][j] != M[j][i] for i in range(len(M)) for j in range(i)):
        return False
    pivots = ldl_pivots(M)
    return len(pivots) == len(M) and all(d > 0 for d in pivots)


def to_float(M: Matrix) -> np.ndarray:
    """M rounded to floats entrywise (raises OverflowError beyond the float range; see :func:`scaled_float`)."""
    return np.array([[float(x) for x in row] for row in M], dtype=float)


def safe_float(x: Fraction) -> float:
    """float(x), or +-inf when |x| is beyond the float range (for printing estimates and bounds)."""
    try:
        return float(x)
    except OverflowError:
        return math.inf if x > 0 else -math.inf


def scaled_float(M: Matrix) -> tuple[np.ndarray, int]:
    """(M 2^-e as floats, e) with max |entry| of M 2^-e in [1/2, 2]: no overflow for any rational M.

    Scaling by a power of two is exact, so eigenvalue estimates of M are
    2^e times those of the returned matrix; entries far below the largest
    underflow to 0, which only costs accuracy relative to |M|.
    """
    biggest = max(abs(Fraction(x)) for row in M for x in row)
    if biggest == 0:
        return np.zeros((len(M), len(M[0]))), 0
    e = biggest.numerator.bit_length() - biggest.denominator.bit_length()
    factor = Fraction(1, 2**e) if e >= 0 else Fraction(2 ** (-e))
    return to_float([[Fraction(x) * factor for x in row] for row in M]), e


def _ldexp(x: float, e: int) -> float:
    try:
        return math.ldexp(x, e)
    except OverflowError:
        return math.copysign(math.inf, x)


def _scaled_min_eig(M: Matrix) -> tuple[float, int]:
    Ms, e = scaled_float(M)
    return float(np.linalg.eigvalsh(Ms)[0]), e


def min_eig_estimate(M: Matrix) -> float:
    """lambda_min of the exact symmetric M as a float (an estimate, not a proof; +-inf beyond the float range)."""
    lam, e = _scaled_min_eig(M)
    return _ldexp(lam, e)


def min_eig_lower_bound(M: Matrix, digits: int = 12) -> Fraction:
    """A t with M - t I > 0 proved exactly, so lambda_min(M) > t.

    Tries t just below the float estimate first (relative backoffs 1e-9 .. 1),
    so the bound is tight when the estimate is good and rigorous always.  The
    search runs on M 2^-e (:func:`scaled_float`), so huge or tiny M neither
    overflow nor lose the bound; t = t_s 2^e is exact.
    """
    estimate, e = _scaled_min_eig(M)
    power = Fraction(2) ** e
    for backoff in (1e-9, 1e-6, 1e-3, 1e-1, 1.0):
        # step below the estimate; at least a 1e-12 fraction of |M| (= 1 after scaling) so a zero estimate still moves
        delta = max(abs(estimate), 1e-12) * backoff
        t = Fraction(f"{estimate - delta:.{digits - 1}e}") * power
        if is_positive_definite(shift(M, t)):
            return t
    # Gershgorin: lambda_min >= min_i (m_ii - sum_j |m_ij|); minus 1 so the inequality is strict.
    return min(M[i][i] - sum(abs(M[i][j]) for j in range(len(M)) if j != i) for i in range(len(M))) - 1


def endpoint_matrices(system: SampledSystem, rho: tuple[Fraction, Fraction], P: Matrix) -> tuple[ExactMatrix, ExactMatrix]:
    """P - A_d(rho_i)^T P A_d(rho_i) at rho_L and rho_U (the two LMIs of (lmi)), exactly."""
    return tuple(subtract(P, congruence(system.A_exact(r), P)) for r in rho)  # type: ignore[return-value]


@dataclass(frozen=True)
class ExactVerification:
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
    def gamma_upper(self) -> float | None:
        """sqrt(gamma_squared_upper) rounded upwards (two ulps above the float square root)."""
        if self.gamma_squared_upper is None:
            return None
        return math.nextafter(math.nextafter(math.sqrt(float(self.gamma_squared_upper)), math.inf), math.inf)

    def to_json(self) -> dict:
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


def _finite_or_none(x: float) -> float | None:
    return x if math.isfinite(x) else None


def gamma_estimate(system: SampledSystem, rho: tuple[Fraction, Fraction], P: Matrix) -> float | None:
    """Smallest gamma with A_i^T P A_i <= gamma^2 P at both endpoints (float; None if P is not > 0).

    gamma^2 = max_i lambda_max(P^{-1} A_i^T P A_i), a generalised symmetric eigenproblem.
    """
    from scipy.linalg import eigh

    # the generalised eigenvalues are invariant under a common scaling: scale both by P's power of two
    Pf, e = scaled_float(P)
    factor = Fraction(2) ** -e
    try:
        g2 = max(
            float(eigh(to_float([[x * factor for x in row] for row in congruence(system.A_exact(r), P)]), Pf,
                       eigvals_only=True)[-1])
            for r in rho
        )
    except (np.linalg.LinAlgError, ValueError, OverflowError):
        return None
    return math.sqrt(g2) if math.isfinite(g2) and g2 >= 0 else None


def gamma_squared_upper_bound(system: SampledSystem, rho: tuple[Fraction, Fraction], P: Matrix, estimate: float) -> Fraction | None:
    """A rational g2 with g2 P - A_i^T P A_i > 0 proved exactly at both endpoints, or None."""
    APA = [congruence(system.A_exact(r), P) for r in rho]
    g2_est = estimate * estimate
    for backoff in (1e-7, 1e-5, 1e-3, 1e-1, 1.0):
        # step up towards 1 by a fraction of the gap 1 - gamma^2, which is O(Tc) here
        g2 = Fraction(f"{g2_est + max(1.0 - g2_est, 1e-15) * backoff:.15e}")
        if all(is_positive_definite(subtract(tuple(tuple(g2 * x for x in row) for row in P), M)) for M in APA):
            return g2
    return None


def check_matrix(system: SampledSystem, rho: tuple[Fraction, Fraction], P: Matrix) -> ExactVerification:
    """Exact check of (lmi) for a given exact symmetric P on [rho_L, rho_U]."""
    start = time.perf_counter()
    reasons: list[str] = []
    symmetric = all(P[i][j] == P[j][i] for i in range(3) for j in range(i))
    if not symmetric:
        reasons.append("P is not symmetric")
    lam_P = min_eig_estimate(P)
    lam_P_lower = min_eig_lower_bound(P)
    P_pd = symmetric and is_positive_definite(P)
    if not P_pd:
        reasons.append("P is not positive definite (an LDL^T pivot is <= 0)")
    margins, margins_lower = [], []
    for r, M in zip(rho, endpoint_matrices(system, rho, P)):
        est = min_eig_estimate(M)
        margins.append(est)
        margins_lower.append(min_eig_lower_bound(M))
        if not is_positive_definite(M):
            reasons.append(f"P - A_d(rho)^T P A_d(rho) is not positive definite at rho = {format_exact(r)} (lambda_min ~ {est:.6g})")
    valid = not reasons
    gamma = gamma_estimate(system, rho, P) if P_pd else None
    g2_upper = gamma_squared_upper_bound(system, rho, P, gamma) if (valid and gamma is not None) else None
    return ExactVerification(
        valid=valid,
        reasons=tuple(reasons),
        lambda_min_P_lower=lam_P_lower,
        endpoint_margin_lower=(margins_lower[0], margins_lower[1]),
        lambda_min_P=lam_P,
        endpoint_margins=(margins[0], margins[1]),
        gamma=gamma,
        gamma_squared_upper=g2_upper,
        seconds=time.perf_counter() - start,
    )


def verify(cert) -> ExactVerification:
    """Exact re-verification of a :class:`certify.certificate.Certificate`. Pure Fractions, no solver."""
    return check_matrix(cert.system, cert.rho, cert.P)


__all__ = [
    "ExactVerification", "verify", "check_matrix", "endpoint_matrices", "is_positive_definite", "ldl_pivots",
    "min_eig_lower_bound", "congruence", "matmul", "transpose", "gamma_estimate",
]
