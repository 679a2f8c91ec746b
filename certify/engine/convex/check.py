"""Exact check of a convex-norm certificate: the only source of "valid" for ``certify.convex/1``.

:func:`check_convex_certificate` re-derives everything from the file's numbers in ``Fraction``
arithmetic and trusts none of its Gram matrices:

1. decay <= 1 for a family certificate; T (``coordinates``) is invertible; the vertex matrices are
   A(rho_L) = A0 + rho_L A1 and A(rho_U) of the family (or the stored matrices), A~_i = T A_i T^{-1};
2. Q > 0 (exact LDL^T), so V(y) = z^T Q z >= lambda_min(Q) |z|^2 > 0 for y != 0;
3. the Hessian form y'^T (nabla^2 V)(y) y' of V is expanded exactly
   (:func:`certify.engine.convex.hessian.hessian_form`) and compared with w^T H w coefficient by
   coefficient, and H > 0 exactly: nabla^2 V(y) >= 0 for every y, V is convex.  (A positive
   *semi*definite H would prove convexity too; positive definiteness is the sufficient condition
   decided here, and the solver leaves a margin for it);
4. for *every* vertex, the decrease form (decay V(y) - V(A~_i y)) / scale is expanded exactly and
   compared with z^T S_i z coefficient by coefficient, and S_i > 0 exactly.

Then N = V^(1/2d) is a norm (convex, positive, homogeneous of degree one) with
N(A~_i y) < decay^(1/2d) N(y) at every vertex, hence (triangle inequality) at every matrix of
their convex hull.  ``decay_upper`` is a proved c <= decay with V(A~_i y) <= c V(y):
decay - scale * min_i lambda_min(S_i) / lambda_max(Q) (a proved lower bound of each lambda_min, a
Gershgorin bound of lambda_max(Q)).

No solver is imported here.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

from certify.display import Displayed
from certify.engine.convex.certificate import ConvexCertificate
from certify.engine.convex.hessian import hessian_form
from certify.engine.linalg import Matrix, is_positive_definite, min_eig_estimate, min_eig_lower_bound
from certify.engine.sos.gram import decrease_form, gram_mismatch
from certify.engine.sos.polynomial import Form, gram_form
from certify.numbers import format_exact


@dataclass(frozen=True, repr=False)
class ConvexVerification(Displayed):
    """The outcome of the exact check; ``valid`` only if every step of the module docstring passed exactly.

    ``decay_upper`` is a proved rational (None when not valid); ``margins`` are float estimates.
    """

    valid: bool
    reasons: tuple[str, ...]
    degree: int
    decay: Fraction
    decay_upper: Fraction | None
    margins: tuple[float, ...]
    seconds: float

    @property
    def jsr_upper(self) -> float | None:
        """decay_upper^(1/degree), rounded upwards: a proved bound on the joint spectral radius."""
        if self.decay_upper is None:
            return None
        root = float(self.decay_upper) ** (1.0 / self.degree)
        return math.nextafter(math.nextafter(root, math.inf), math.inf)

    def to_json(self) -> dict[str, Any]:
        return {
            "valid": self.valid,
            "reasons": list(self.reasons),
            "degree": self.degree,
            "decay": format_exact(self.decay),
            "decay_upper": None if self.decay_upper is None else format_exact(self.decay_upper),
            "jsr_upper": self.jsr_upper,
            "margins": list(self.margins),
            "seconds": self.seconds,
        }


def _structure_reasons(cert: ConvexCertificate) -> list[str]:
    reasons = []
    if cert.family is not None and cert.decay > 1:
        reasons.append(f"decay = {format_exact(cert.decay)} > 1 does not prove stability of the family")
    if cert.inverse_coordinates() is None:
        reasons.append("the coordinate matrix T is singular")
    return reasons


def _convexity_reasons(cert: ConvexCertificate, V: Form) -> list[str]:
    """Step 3: the Hessian identity and H > 0."""
    reasons = []
    wrong = gram_mismatch(cert.H, cert.hessian_basis, hessian_form(V, cert.dimension))
    if wrong:
        reasons.append(f"w^T H w differs from the Hessian form of V at {len(wrong)} monomial(s), e.g. {wrong[0]}")
    if not is_positive_definite(cert.H):
        reasons.append(f"H is not positive definite (lambda_min ~ {min_eig_estimate(cert.H):.6g})")
    return reasons


def _vertex_reasons(cert: ConvexCertificate, V: Form) -> tuple[list[str], list[float]]:
    """Step 4: the exact decrease identity and S_i > 0 at every vertex."""
    reasons: list[str] = []
    margins: list[float] = []
    transformed = cert.transformed_matrices()
    if transformed is None:  # T singular: step 1 says so
        return ["the coordinate matrix T is singular"], margins
    for i, (A, S) in enumerate(zip(transformed, cert.S)):
        wrong = gram_mismatch(S, cert.basis, decrease_form(V, A, cert.decay, cert.scale))
        if wrong:
            reasons.append(
                f"z^T S[{i}] z differs from (decay V(y) - V(A~_{i} y))/scale at {len(wrong)} monomial(s), e.g. {wrong[0]}"
            )
        margins.append(min_eig_estimate(S))
        if not is_positive_definite(S):
            reasons.append(f"S[{i}] is not positive definite (lambda_min ~ {margins[-1]:.6g})")
    return reasons, margins


def _gershgorin_upper(M: Matrix) -> Fraction:
    return max(sum((abs(x) for x in row), Fraction(0)) for row in M)


def _decay_bound(cert: ConvexCertificate) -> Fraction:
    """c with V(A~_i y) <= c V(y) (module docstring); the stored decay when no positive margin is proved."""
    margin = min(min_eig_lower_bound(S) for S in cert.S)
    if margin <= 0:
        return cert.decay
    return max(Fraction(0), cert.decay - cert.scale * margin / _gershgorin_upper(cert.Q))


def check_convex_certificate(cert: ConvexCertificate) -> ConvexVerification:
    """Exact re-verification of a :class:`ConvexCertificate`. Pure Fractions, no solver."""
    start = time.perf_counter()
    reasons = _structure_reasons(cert)
    if not is_positive_definite(cert.Q):
        reasons.append(f"Q is not positive definite (lambda_min ~ {min_eig_estimate(cert.Q):.6g})")
    margins: list[float] = []
    if not reasons:  # the identities need an invertible T
        V = gram_form(cert.Q, cert.basis)
        reasons += _convexity_reasons(cert, V)
        vertex_reasons, margins = _vertex_reasons(cert, V)
        reasons += vertex_reasons
    if cert.stored_sha256 is not None and cert.stored_sha256 != cert.sha256():
        reasons.append("the stored sha256 does not match the content")
    return ConvexVerification(
        valid=not reasons,
        reasons=tuple(reasons),
        degree=cert.degree,
        decay=cert.decay,
        decay_upper=None if reasons else _decay_bound(cert),
        margins=tuple(margins),
        seconds=time.perf_counter() - start,
    )


__all__ = ["ConvexVerification", "check_convex_certificate"]
