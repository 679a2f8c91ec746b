"""The exact checker of ``certify.jsr_polytope/1``: the only source of "valid" for an exact joint spectral radius.

From the file's data alone (no solver; ``Fraction`` arithmetic in Q(lambda), signs by ball arithmetic that
must exclude 0, :mod:`certify.engine.polytope.field`) it proves JSR{A_i} = lambda:

1. **lambda**: (q, (low, high)) isolates one positive root of odd multiplicity (Sturm's theorem, integers);
2. **lower bound**: v_0 != 0 and Pi v_0 = s lambda^k v_0 exactly, for Pi the product of the word; so s lambda^k
   is an eigenvalue of Pi, rho(Pi) >= lambda^k, and JSR >= rho(Pi)^(1/k) >= lambda (the JSR bounds the
   spectral radius of every product: rho(Pi)^(1/k) <= |Pi|^(1/k) for every norm);
3. **upper bound**: the polytope norm of absco(V) satisfies |A_i x| <= lambda |x| for every i
   (:func:`certify.engine.polytope.norm.check_invariance`: every A_i v_j = lambda sum_k c_ijk v_k with
   sum_k |c_ijk| <= 1, V spanning R^n), so JSR <= lambda.

Hence JSR = lambda; the enclosure [lower, upper] printed is an interval of lambda refined by exact bisection.
Whether q is irreducible (then q is lambda's minimal polynomial) is reported from FLINT's factorisation and
decides nothing.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

from certify.engine.jsr.polytope_certificate import JsrPolytopeCertificate
from certify.engine.polytope.algebraic import is_irreducible, polynomial_text
from certify.engine.polytope.field import NumberField
from certify.engine.polytope.norm import PolytopeNorm, check_invariance
from certify.numbers import decimal_text, format_exact, format_lower_bound, format_optional, format_upper_bound

#: decimal digits of the printed enclosure of lambda
ENCLOSURE_DIGITS = 30


@dataclass(frozen=True)
class JsrPolytopeVerification:
    """``valid`` only if steps 1-3 of the module docstring are proved; then lower <= JSR = lambda <= upper."""

    valid: bool
    reasons: tuple[str, ...]
    polynomial: str
    degree: int
    interval: tuple[Fraction, Fraction]
    lower: Fraction | None
    upper: Fraction | None
    product: tuple[int, ...]
    vertices: int
    pairs: int
    tight: int
    irreducible: bool | None
    sha256_matches: bool | None
    seconds: float

    def to_json(self) -> dict[str, Any]:
        f = format_optional
        return {
            "valid": self.valid,
            "reasons": list(self.reasons),
            "jsr": "the root of the polynomial in the isolating interval" if self.valid else None,
            "polynomial": self.polynomial,
            "degree": self.degree,
            "minimal_polynomial": self.irreducible,
            "isolating_interval": [format_exact(self.interval[0]), format_exact(self.interval[1])],
            "lower": f(self.lower),
            "upper": f(self.upper),
            "enclosure_decimal": None
            if self.lower is None or self.upper is None
            else _decimal_pair(self.lower, self.upper),
            "product": list(self.product),
            "vertices": self.vertices,
            "pairs": self.pairs,
            "tight": self.tight,
            "sha256_matches": self.sha256_matches,
            "seconds": self.seconds,
        }

    def __repr__(self) -> str:
        if not self.valid or self.lower is None or self.upper is None:  # valid: both are set
            return f"<JsrPolytopeVerification INVALID: {'; '.join(self.reasons)}>"
        return (
            f"<JsrPolytopeVerification VALID: JSR = root of {self.polynomial} in "
            f"[{format_lower_bound(self.lower, 12)}, {format_upper_bound(self.upper, 12)}]>"
        )


def _decimal_pair(lower: Fraction, upper: Fraction) -> str:
    """[lower rounded down, upper rounded up] to 20 significant digits, as plain decimals."""
    down = decimal_text(Fraction(format_lower_bound(lower, 20)))
    up = decimal_text(Fraction(format_upper_bound(upper, 20)))
    return f"[{down}, {up}]"


def lower_bound_problems(cert: JsrPolytopeCertificate, field: NumberField) -> list[str]:
    """Why Pi v_0 = s lambda^k v_0 with v_0 != 0 is not proved (empty when it is)."""
    v0 = cert.vertices[0]
    if not any(field.sign(x) for x in v0):
        return ["vertex 0 (the eigenvector) is not proved nonzero"]
    image = v0
    for i in cert.product:
        image = field.image(cert.matrices[i], image)
    eigenvalue = field.scale(field.power(field.generator, len(cert.product)), Fraction(cert.eigenvalue_sign))
    expected = field.times(eigenvalue, v0)
    if not all(field.is_zero(field.sub(x, y)) for x, y in zip(image, expected)):
        return ["product v_0 != sign * lambda^k v_0 (vertex 0 is not an eigenvector of the product for lambda^k)"]
    return []


def check_jsr_polytope(cert: JsrPolytopeCertificate) -> JsrPolytopeVerification:
    """Steps 1-3 of the module docstring, every failing step named."""
    start = time.perf_counter()
    root = cert.root
    reasons = root.problems()
    pairs = tight = 0
    lower = upper = None
    if not reasons:
        field = NumberField(root)
        reasons += lower_bound_problems(cert, field)
        norm = PolytopeNorm(field, cert.vertices, cert.basis)
        invariance = check_invariance(cert.matrices, field.generator, norm, cert.coefficients)
        reasons += list(invariance.reasons)
        pairs, tight = invariance.pairs, invariance.tight
        if not reasons:
            lower, upper = root.enclosure(ENCLOSURE_DIGITS)
    return JsrPolytopeVerification(
        valid=not reasons,
        reasons=tuple(reasons),
        polynomial=polynomial_text(root.polynomial),
        degree=root.degree,
        interval=(root.low, root.high),
        lower=lower,
        upper=upper,
        product=cert.product,
        vertices=len(cert.vertices),
        pairs=pairs,
        tight=tight,
        irreducible=is_irreducible(root.polynomial) if not reasons else None,
        sha256_matches=cert.sha256_matches,
        seconds=time.perf_counter() - start,
    )


__all__ = ["ENCLOSURE_DIGITS", "JsrPolytopeVerification", "check_jsr_polytope", "lower_bound_problems"]
