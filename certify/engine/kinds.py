"""Every certificate kind certify writes, and its exact checker, keyed by the file's ``schema``.

``certify verify`` (and :func:`certify.verify`) reads a file, looks at its schema and
runs that kind's checker: pure ``Fraction`` arithmetic, no solver imported.

| schema | what it proves | checker |
| --- | --- | --- |
| ``certify.certificate/1`` | common quadratic P of Theorem 1 (lmi) on [rho_L, rho_U] | :func:`certify.engine.exact.verify` |
| ``certify.polynomial/1`` | homogeneous polynomial V with JSR of the endpoint set < gamma (SOS) | :func:`certify.engine.sos.check.check_polynomial_certificate` |
| ``certify.region/1`` | ellipsoid E invariant and unsaturated on the declared domain, with its step, jump and dwell bounds | :func:`certify.engine.region.certificate.check` |
| ``certify.convex/1`` | sos-convex polynomial norm contracting at the vertices: every level set invariant for every rho of the interval | :func:`certify.engine.convex.check.check_convex_certificate` |
| ``certify.convex-region/1`` | the unit ball of a convex norm invariant and unsaturated on the declared domain, with its step, jump and dwell bounds | :func:`certify.engine.convex.region_check.check` |
| ``certify.rate/1`` | parameter-dependent P(rho) (affine or piecewise affine) under abs(rho_{k+1} - rho_k) <= delta | :func:`certify.engine.rate.check.check_rate_certificate` |
| ``certify.jsr_polytope/1`` | JSR{A_i} = lambda exactly (an algebraic number): eigenvector of a product + invariant polytope | :func:`certify.engine.jsr.polytope_check.check_jsr_polytope` |

Adding a kind is one entry of :data:`KINDS`.  Every kind follows one rule for its top level: a field
outside its ``fields`` is malformed (exit 2, one line naming it), since the hash covers only the
mathematical content and an extra field would be read as part of the proof.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Collection
from dataclasses import dataclass
from typing import Any

from certify.engine import certificate, exact
from certify.engine.convex import certificate as convex_certificate
from certify.engine.convex import check as convex_check
from certify.engine.convex import region_certificate as convex_region
from certify.engine.convex import region_check as convex_region_check
from certify.engine.jsr import polytope_certificate as jsr_polytope
from certify.engine.jsr import polytope_check as jsr_polytope_check
from certify.engine.rate import certificate as rate_certificate
from certify.engine.rate import check as rate_check
from certify.engine.region import certificate as region
from certify.engine.sos import certificate as sos_certificate
from certify.engine.sos import check as sos_check
from certify.errors import CertificateFormatError


@dataclass(frozen=True)
class Kind:
    """One certificate kind: its schema, what it is, its class, how to parse it and how to check it exactly."""

    schema: str
    title: str
    cls: type
    from_json: Callable[[Any], Any]  # the strictly decoded JSON object -> a certificate of ``cls``
    check: Callable[[Any], Any]  # certificate -> its exact verification (``.valid is True`` or not)
    #: the top-level fields a file of this kind may hold; ``from_json`` refuses any other
    #: (:func:`certify.engine.certificate.reject_unknown_fields`, one rule for every kind)
    fields: Collection[str] = ()


KINDS: dict[str, Kind] = {
    kind.schema: kind
    for kind in (
        Kind(
            certificate.SCHEMA,
            "common quadratic Lyapunov certificate (Theorem 1)",
            certificate.Certificate,
            certificate.from_decoded,
            exact.verify,
            certificate.FIELDS,
        ),
        Kind(
            sos_certificate.SCHEMA,
            "polynomial (SOS) Lyapunov certificate, arbitrary switching",
            sos_certificate.PolynomialCertificate,
            sos_certificate.from_decoded,
            sos_check.check_polynomial_certificate,
            sos_certificate.FIELDS,
        ),
        Kind(
            region.SCHEMA,
            "regional certificate: invariant, unsaturated ellipsoid of the deployed loop",
            region.RegionCertificate,
            region.from_json,
            region.check,
            region.FIELDS,
        ),
        Kind(
            convex_certificate.SCHEMA,
            "convex norm certificate (sos-convex polynomial): level sets invariant for every rho",
            convex_certificate.ConvexCertificate,
            convex_certificate.from_decoded,
            convex_check.check_convex_certificate,
            convex_certificate.FIELDS,
        ),
        Kind(
            convex_region.SCHEMA,
            "regional certificate: invariant, unsaturated unit ball of a convex norm of the deployed loop",
            convex_region.ConvexRegionCertificate,
            convex_region.from_json,
            convex_region_check.check,
            convex_region.FIELDS,
        ),
        Kind(
            rate_certificate.SCHEMA,
            "rate-bounded certificate: P(rho) under |rho_{k+1} - rho_k| <= delta",
            rate_certificate.RateCertificate,
            rate_certificate.from_decoded,
            rate_check.check_rate_certificate,
            rate_certificate.FIELDS,
        ),
        Kind(
            jsr_polytope.SCHEMA,
            "exact joint spectral radius: invariant polytope of a spectrum-maximising product",
            jsr_polytope.JsrPolytopeCertificate,
            jsr_polytope.from_decoded,
            jsr_polytope_check.check_jsr_polytope,
            jsr_polytope.FIELDS,
        ),
    )
}


def read(path: str | os.PathLike[str]) -> tuple[Kind, Any]:
    """(kind, certificate object) of a file; malformed or unknown files raise CertificateFormatError (one line)."""
    text = certificate.read_certificate_text(path)
    obj = certificate.decode(text, str(path))
    if not isinstance(obj, dict):
        raise CertificateFormatError(f"{path}: a certificate must be a JSON object, got {type(obj).__name__}")
    schema = obj.get("schema")
    if schema not in KINDS:
        known = ", ".join(KINDS)
        raise CertificateFormatError(f"{path}: unknown schema {schema!r} (certify reads {known})")
    kind = KINDS[schema]
    return kind, kind.from_json(obj)


def kind_of(cert: Any) -> Kind:
    for kind in KINDS.values():
        if isinstance(cert, kind.cls):
            return kind
    raise CertificateFormatError(f"not a certificate certify knows: {type(cert).__name__}")


def check(cert: Any) -> Any:
    """The exact check of any certificate object (dispatch on its kind)."""
    return kind_of(cert).check(cert)


__all__ = ["Kind", "KINDS", "read", "check", "kind_of"]
