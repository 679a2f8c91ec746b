"""Exact check of a polynomial (SOS) certificate: the only source of "valid" for :mod:`certify.engine.sos.solve`.

:func:`check_polynomial_certificate` re-derives everything from the file's
numbers, in ``Fraction`` arithmetic, and trusts none of its Gram matrices:

1. the basis is the full monomial basis of degree d = degree/2 in n variables
   (each exponent tuple once, any order), and gamma <= 1 for a system certificate;
2. T = R S (``coordinates``) is invertible; the vertex matrices are A_d(rho_L),
   A_d(rho_U) of (Ad) evaluated exactly from (k1, k2, Tc, rho), or the stored
   ``matrices``, and A~_i = T A_i T^{-1} exactly;
3. Q > 0 (exact LDL^T), so V(y) = z^T Q z >= lambda_min(Q) |z|^2 > 0 for y != 0
   (z contains every y_k^d);
4. for every vertex, the decrease form (gamma^(2d) V(y) - V(A~_i y)) / scale is
   expanded exactly and compared with z^T S_i z coefficient by coefficient, and
   S_i > 0 exactly.

Then V(A~_i y) <= c V(y) with c = gamma^(2d) - scale * min_i lambda_min(S_i) /
lambda_max(Q) < gamma^(2d) for every vertex, so f = V^(1/2d) (positive, homogeneous
of degree 1, equivalent to any norm) shrinks by c^(1/2d) along every vertex
product: JSR{A_i} <= c^(1/2d) < gamma.  The reported ``decay_upper`` is such a c,
with proved bounds (lambda_min from an exact LDL^T of S_i - t I, lambda_max(Q) by
Gershgorin).  Coverage of the whole interval (or convex hull) follows from
JSR(conv M) = JSR(M) (see :mod:`certify.engine.sos.certificate`), not from
convexity of V.

No solver is imported here.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

from certify.engine.linalg import ExactMatrix, is_positive_definite, min_eig_estimate, min_eig_lower_bound
from certify.engine.sos.certificate import PolynomialCertificate
from certify.engine.sos.gram import decrease_form, gram_mismatch
from certify.engine.sos.polynomial import gram_form, monomial_basis
from certify.numbers import format_exact, format_optional


@dataclass(frozen=True)
class PolynomialVerification:
    """The outcome of the exact check.  ``valid`` only if every step of the module docstring passed exactly.

    ``*_lower``/``*_upper`` and ``decay_upper`` are proved rationals (None when not valid);
    ``margins`` (lambda_min of each S_i) and ``lambda_min_Q`` are float estimates.
    """

    valid: bool
    reasons: tuple[str, ...]
    degree: int
    gamma: Fraction
    scale: Fraction
    lambda_min_Q_lower: Fraction | None
    lambda_max_Q_upper: Fraction | None
    margin_lower: tuple[Fraction, ...] | None
    decay_upper: Fraction | None
    lambda_min_Q: float | None
    margins: tuple[float, ...]
    seconds: float

    @property
    def rate_lower(self) -> Fraction | None:
        """kappa with V(A~_i y) <= (gamma^(2d) - scale kappa) V(y): the scale-normalised decay (Tc-normalised)."""
        if self.decay_upper is None:
            return None
        return (self.gamma**self.degree - self.decay_upper) / self.scale

    @property
    def jsr_upper(self) -> float | None:
        """decay_upper^(1/degree) rounded upwards: a proved upper bound on the joint spectral radius."""
        if self.decay_upper is None:
            return None
        root = float(self.decay_upper) ** (1.0 / self.degree)
        return math.nextafter(math.nextafter(root, math.inf), math.inf)

    def to_json(self) -> dict[str, Any]:
        f = format_optional
        return {
            "valid": self.valid,
            "reasons": list(self.reasons),
            "degree": self.degree,
            "gamma": format_exact(self.gamma),
            "lambda_min_Q_lower": f(self.lambda_min_Q_lower),
            "lambda_max_Q_upper": f(self.lambda_max_Q_upper),
            "margin_lower": None if self.margin_lower is None else [format_exact(t) for t in self.margin_lower],
            "decay_upper": f(self.decay_upper),
            "rate_lower": f(self.rate_lower),
            "jsr_upper": self.jsr_upper,
            "lambda_min_Q": self.lambda_min_Q,
            "margins": list(self.margins),
            "seconds": self.seconds,
        }


def _structure_reasons(cert: PolynomialCertificate) -> list[str]:
    """Steps 1 and 2 of the module docstring (basis, gamma, coordinates)."""
    reasons = []
    half = cert.degree // 2
    full = monomial_basis(cert.dimension, half)
    if len(cert.basis) != len(full) or set(cert.basis) != set(full):
        reasons.append(
            f"the basis is not the full monomial basis of degree {half} in {cert.dimension} variables "
            f"({len(full)} monomials, each once)"
        )
    if cert.system is not None and cert.gamma > 1:
        reasons.append(f"gamma = {format_exact(cert.gamma)} > 1 does not prove stability of the system")
    if cert.coordinates()[1] is None:
        reasons.append("the coordinate matrix R S is singular")
    return reasons


def _gershgorin_upper(M: ExactMatrix) -> Fraction:
    """max_i sum_j |m_ij| >= lambda_max(M), exactly."""
    return max(sum((abs(x) for x in row), Fraction(0)) for row in M)


def _vertex_reasons(cert: PolynomialCertificate) -> tuple[list[str], list[float]]:
    """Step 4: the exact decrease identity and S_i > 0 for every vertex."""
    reasons: list[str] = []
    margins: list[float] = []
    V = gram_form(cert.Q, cert.basis)
    gamma_power = cert.gamma**cert.degree
    transformed = cert.transformed_matrices()
    if transformed is None:  # T singular: step 1 says so
        return ["the coordinate matrix R S is singular"], []
    for i, (A, S) in enumerate(zip(transformed, cert.S)):
        target = decrease_form(V, A, gamma_power, cert.scale)
        wrong = gram_mismatch(S, cert.basis, target)
        if wrong:
            reasons.append(
                f"z^T S[{i}] z differs from (gamma^{cert.degree} V(y) - V(A~_{i} y))/scale at {len(wrong)} "
                f"monomial(s), e.g. {wrong[0]}"
            )
        margins.append(min_eig_estimate(S))
        if not is_positive_definite(S):
            reasons.append(f"S[{i}] is not positive definite (lambda_min ~ {margins[-1]:.6g})")
    return reasons, margins


def _decay_bound(cert: PolynomialCertificate, margin_lower: Fraction, q_up: Fraction) -> Fraction:
    """c with V(A~_i y) <= c V(y): V(A~ y) = gamma^(2d) V - scale z^T S z <= (gamma^(2d) - scale s / q_up) V
    for a proved s < lambda_min(S_i), s > 0 (|z|^2 >= V / q_up); never below 0.  Without a positive s only
    c = gamma^(2d) is claimed (S_i > 0 still makes the decrease strict)."""
    gamma_power = cert.gamma**cert.degree
    if margin_lower <= 0:
        return gamma_power
    return max(Fraction(0), gamma_power - cert.scale * margin_lower / q_up)


def check_polynomial_certificate(cert: PolynomialCertificate) -> PolynomialVerification:
    """Exact re-verification of a :class:`PolynomialCertificate`. Pure Fractions, no solver."""
    start = time.perf_counter()
    reasons = _structure_reasons(cert)
    lam_Q = min_eig_estimate(cert.Q)
    if not is_positive_definite(cert.Q):
        reasons.append(f"Q is not positive definite (lambda_min ~ {lam_Q:.6g})")
    margins: list[float] = []
    if not reasons:  # the decrease identity needs a full basis and an invertible T
        vertex_reasons, margins = _vertex_reasons(cert)
        reasons += vertex_reasons
    q_low = q_up = decay = margin_lower = None
    if not reasons:
        q_low, q_up = min_eig_lower_bound(cert.Q), _gershgorin_upper(cert.Q)
        margin_lower = tuple(min_eig_lower_bound(S) for S in cert.S)
        decay = _decay_bound(cert, min(margin_lower), q_up)
    return PolynomialVerification(
        valid=not reasons,
        reasons=tuple(reasons),
        degree=cert.degree,
        gamma=cert.gamma,
        scale=cert.scale,
        lambda_min_Q_lower=q_low,
        lambda_max_Q_upper=q_up,
        margin_lower=margin_lower,
        decay_upper=decay,
        lambda_min_Q=lam_Q,
        margins=tuple(margins),
        seconds=time.perf_counter() - start,
    )


__all__ = ["PolynomialVerification", "check_polynomial_certificate"]
