"""Upper-bound strategy: a homogeneous polynomial Lyapunov function of degree 4, 6, ... (SOS).

The certificate is a ``certify.polynomial/1`` file over the matrix set
(:mod:`certify.engine.sos.certificate`): V(y) = z^T Q z with gamma^(2d) V(y) - V(A_i y) =
scale z^T S_i z, every Gram matrix positive definite exactly, so V(A_i y) <= c V(y) with a
proved c (``decay_upper``) and JSR <= c^(1/degree) (Parrilo & Jadbabaie, "Approximation of
the joint spectral radius using sum of squares", Linear Algebra Appl. 428 (2008)).  The
reported value is a rational u with u^degree >= c, checked exactly.
"""

from __future__ import annotations

import time

from certify.engine.jsr.bounds import UpperBound
from certify.engine.jsr.ellipsoidal import root_upper
from certify.engine.jsr.matrix_set import MatrixSet
from certify.engine.sos.certificate import PolynomialCertificate
from certify.engine.sos.check import check_polynomial_certificate
from certify.engine.sos.jsr_bound import jsr_upper_bound_sos
from certify.errors import CertifyError


class PolynomialBound:
    """The SOS bound of degree ``degree`` (even, >= 4) of :func:`certify.engine.sos.jsr_bound.jsr_upper_bound_sos`."""

    name = "polynomial-sos"

    def __init__(self, degree: int = 4, rel_width: float = 1e-6):
        if degree < 4 or degree % 2:
            raise ValueError(f"degree must be an even integer >= 4, got {degree}")
        self.degree = int(degree)
        self.rel_width = float(rel_width)  # of the bisection on gamma (the solver's accuracy limits it anyway)

    def __repr__(self) -> str:
        return f"PolynomialBound(degree={self.degree})"

    def bound(self, matrices: MatrixSet, hint: float | None = None) -> UpperBound | None:
        start = time.perf_counter()
        result = jsr_upper_bound_sos(matrices.matrices, degree=self.degree, rel_width=self.rel_width)
        v, cert = result.verification, result.certificate
        if not result.proved or v is None or cert is None or v.decay_upper is None:
            return None
        value = root_upper(v.decay_upper, self.degree)
        return UpperBound(value, self.name, self.degree, cert.to_json(), time.perf_counter() - start)

    def check(self, matrices: MatrixSet, upper: UpperBound) -> bool:
        """Exact re-check from the certificate data alone: the same matrices, a valid certificate, value^degree >= c."""
        try:
            cert = PolynomialCertificate.from_json(dict(upper.certificate))
        except CertifyError:
            return False
        if cert.matrices != matrices.matrices or cert.degree != upper.degree:
            return False
        verification = check_polynomial_certificate(cert)
        return (
            verification.valid is True
            and verification.decay_upper is not None
            and upper.value > 0
            and upper.value**upper.degree >= verification.decay_upper
        )


__all__ = ["PolynomialBound"]
