"""The convex-norm kinds as :class:`certify.engine.kind.Kind` values (adapter only).

``convex``: an sos-convex polynomial norm contracting at the vertices, so every level set is invariant for
every rho of the interval (:func:`certify.engine.convex.search.decide`, :func:`certify.engine.convex.search.max_interval`,
:func:`certify.engine.convex.check.check_convex_certificate`).  ``convex-region``: the unit ball of such a norm
invariant and unsaturated on the deployed loop's declared domain (checked only: it is made by ``certify region``).
"""

from __future__ import annotations

from collections.abc import Mapping
from fractions import Fraction
from typing import Any

from certify.engine.convex import certificate, check, region_certificate, region_check
from certify.engine.kind import Kind


def solve(system: Any, lo: Fraction, hi: Fraction, options: Mapping[str, Any]) -> Any:
    from certify.engine.convex import search  # deferred: off the verify path

    return search.decide(system, lo, hi, options.get("budget"), degree=options.get("degree", search.DEFAULT_DEGREE))


def reach(system: Any, lo: Fraction, budget: Any, options: Mapping[str, Any]) -> Any:
    from certify.engine.convex import search  # deferred: off the verify path

    return search.max_interval(system, lo, budget, degree=options.get("degree", search.DEFAULT_DEGREE))


KIND = Kind(
    name="convex",
    title="convex norm certificate (sos-convex polynomial): level sets invariant for every rho",
    schema=certificate.SCHEMA,
    cls=certificate.ConvexCertificate,
    parse=certificate.from_decoded,
    exact_check=check.check_convex_certificate,
    fields=certificate.FIELDS,
    solve=solve,
    reach=reach,
)

REGION_KIND = Kind(
    name="convex-region",
    title="regional certificate: invariant, unsaturated unit ball of a convex norm of the deployed loop",
    schema=region_certificate.SCHEMA,
    cls=region_certificate.ConvexRegionCertificate,
    parse=region_certificate.from_json,
    exact_check=region_check.check,
    fields=region_certificate.FIELDS,
)

__all__ = ["KIND", "REGION_KIND", "reach", "solve"]
