"""Audit of a supplied Lyapunov matrix (appendix "Numerical certificate audit"), e.g. the paper's (Pnum).

Implements the four audit steps of the appendix for a given P: P = P^T and
lambda_min(P) > 0; A_d of (Ad) at both endpoints; lambda_min(P - A_d^T P A_d)
> 0 at both endpoints; the Lemma for the rest of the interval (so the exact
check of :mod:`certify.exact` is the verdict).  It adds the contraction
factor gamma (smallest gamma with A_d^T P A_d <= gamma^2 P at the endpoints,
Section "bounded residuals") and, because the paper prints P with four
decimals times 1e6, how far that rounding can move each reported number.

Rounding of (Pnum): every printed entry is the true entry rounded to
0.0001e6 = 100, so each true entry lies within +-50 of the printed one.  To
first order a symmetric perturbation E with |E_ij| <= h moves a simple
eigenvalue lambda(M(P)) with unit eigenvector v by v^T M(E) v, at most
h * sum_ij |dM_ij / dP|-weights; ``rounding_sensitivity`` reports these
first-order bounds (h = 50) for lambda_min(P), both endpoint minima and gamma.
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction
from importlib import resources
from typing import Any

import numpy as np

from certify.display import Displayed
from certify.engine.certificate import Certificate, loads
from certify.engine.exact import ExactVerification, check_matrix
from certify.engine.family import System
from certify.engine.linalg import congruence, to_float
from certify.numbers import interval

#: the half-width of the printing rounding of (Pnum): 0.5e-4 * 1e6
PAPER_ROUNDING = Fraction(50)


@dataclass(frozen=True, repr=False)
class MatrixAudit(Displayed):
    """The appendix audit of one P on [rho_L, rho_U] (floats are estimates; ``verification`` decides)."""

    symmetric: bool
    lambda_min_P: float
    endpoint_min_eigs: tuple[float, float]
    gamma: float | None
    verification: ExactVerification
    rounding_sensitivity: dict[str, float] | None
    rho: tuple[Fraction, Fraction]

    @property
    def valid(self) -> bool:
        return self.verification.valid

    def to_json(self) -> dict[str, Any]:
        return {
            "valid": self.valid,
            "symmetric": self.symmetric,
            "lambda_min_P": self.lambda_min_P,
            "endpoint_min_eigs": list(self.endpoint_min_eigs),
            "gamma": self.gamma,
            "rounding_sensitivity": self.rounding_sensitivity,
            "verification": self.verification.to_json(),
        }


def _min_eigvec(M: np.ndarray) -> tuple[float, np.ndarray]:
    w, V = np.linalg.eigh(M)
    return float(w[0]), V[:, 0]


def rounding_sensitivity(
    system: System, rho: tuple[Fraction, Fraction], P: Any, half_width: Fraction
) -> dict[str, float]:
    """First-order bounds on how much entrywise rounding |E_ij| <= half_width moves each audited number.

    lambda_min(P):   |dl| <= h sum_ij |v_i v_j|
    lambda_min(P - A^T P A): |dl| <= h sum_ij |v_i v_j - (A v)_i (A v)_j|
    gamma^2 = max lambda(A^T P A, P) with P-normalised v: |d g2| <= h sum_ij |(A v)_i (A v)_j - g2 v_i v_j|
    """
    from scipy.linalg import eigh

    h = float(half_width)
    Pf = to_float(P)
    _, v = _min_eigvec(Pf)
    out = {"lambda_min_P": h * float(np.abs(np.outer(v, v)).sum())}
    g2_best, dg2 = -np.inf, 0.0
    for name, r in zip(("rho_L", "rho_U"), rho):
        A = system.A(float(r))
        M = to_float(
            tuple(
                tuple(P[i][j] - x for j, x in enumerate(row)) for i, row in enumerate(congruence(system.A_exact(r), P))
            )
        )
        _, u = _min_eigvec(M)
        Au = A @ u
        out[f"endpoint_min_eig_{name}"] = h * float(np.abs(np.outer(u, u) - np.outer(Au, Au)).sum())
        w, V = eigh(A.T @ Pf @ A, Pf)
        g2, x = float(w[-1]), V[:, -1]  # eigh normalises x^T P x = 1
        if g2 > g2_best:
            Ax = A @ x
            g2_best, dg2 = g2, h * float(np.abs(np.outer(Ax, Ax) - g2 * np.outer(x, x)).sum())
    out["gamma"] = dg2 / (2 * np.sqrt(g2_best))  # d gamma = d(gamma^2) / (2 gamma)
    return out


def audit_matrix(system: System, rho_interval: Any, P: Any, rounding: Fraction | None = None) -> MatrixAudit:
    """Run the appendix audit on an exact (or exactly parseable) P; ``rounding`` is the printing half-width."""
    rho = interval(rho_interval[0], rho_interval[1], "rho")
    cert = Certificate(system=system, rho=rho, P=P)  # validates shape, symmetry, exactness
    check = check_matrix(system, rho, cert.P)
    sens = (
        rounding_sensitivity(system, rho, cert.P, rounding) if rounding is not None and check.lambda_min_P > 0 else None
    )
    return MatrixAudit(
        symmetric=True,
        lambda_min_P=check.lambda_min_P,
        endpoint_min_eigs=check.endpoint_margins,
        gamma=check.gamma,
        verification=check,
        rounding_sensitivity=sens,
        rho=rho,
    )


def paper_certificate() -> Certificate:
    """The paper's (Pnum) on (certinterval), from the shipped ``audits/paper_P.json``."""
    text = resources.files("certify.audits").joinpath("paper_P.json").read_text(encoding="utf-8")
    return loads(text, "audits/paper_P.json")  # the same strict reader as certify verify


def paper_claims() -> dict[str, str]:
    """The four numbers the paper prints for (Pnum), as printed."""
    return dict(paper_certificate().meta["paper_claims"])


def paper_audit() -> MatrixAudit:
    """Audit of (Pnum) with the +-50 printing-rounding sensitivity."""
    cert = paper_certificate()
    return audit_matrix(cert.system, cert.rho, cert.P, rounding=PAPER_ROUNDING)


def matches_printed(value: float, printed: str) -> bool:
    """Does ``value`` round to ``printed`` at its printed precision?  ("3.5215e5", "200.82", "0.99983295")."""
    from decimal import Decimal

    d = Decimal(printed)
    exponent = d.as_tuple().exponent
    if not isinstance(exponent, int):  # "n", "N", "F": a NaN or an infinity prints no precision
        return False
    quantum = Decimal(1).scaleb(exponent)
    return Decimal(repr(float(value))).quantize(quantum) == d.quantize(quantum)


__all__ = [
    "MatrixAudit",
    "audit_matrix",
    "paper_audit",
    "paper_certificate",
    "paper_claims",
    "rounding_sensitivity",
    "matches_printed",
    "PAPER_ROUNDING",
]
