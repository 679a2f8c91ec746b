"""The convex-norm kinds as :class:`certify.engine.kind.Kind` values (adapter only).

``convex4``, ``convex6``, ``convex8`` (named classes, not in the default ladder): an sos-convex polynomial norm
contracting at the vertices, so every level set is invariant for
every rho of the interval (:func:`certify.engine.convex.search.decide`, :func:`certify.engine.convex.search.max_interval`,
:func:`certify.engine.convex.check.check_convex_certificate`).  ``convex-region``: the unit ball of such a norm
invariant and unsaturated on the deployed loop's declared domain (checked only: it is made by ``certify region``).
"""

from __future__ import annotations

from collections.abc import Mapping
from fractions import Fraction
from typing import Any

from certify.engine.convex import certificate, check, region_certificate, region_check
from certify.engine.kind import Kind, Reach, Solve

#: the degrees of the named classes convex4, convex6, convex8
DEGREES = (4, 6, 8)
#: the title ``certify verify`` prints for any ``certify.convex/1`` file (every degree shares the schema)
FILE_TITLE = "convex norm certificate (sos-convex polynomial): level sets invariant for every rho"


def _decide(degree: int) -> Solve:
    def solve(system: Any, lo: Fraction, hi: Fraction, options: Mapping[str, Any]) -> Any:
        from certify.engine.convex import search  # deferred: off the verify path

        return search.decide(system, lo, hi, options.get("budget"), degree=degree)

    return solve


def _reach(degree: int) -> Reach:
    def reach(system: Any, lo: Fraction, budget: Any, options: Mapping[str, Any]) -> Any:
        """The convex search as the IntervalSearch every other class returns (``certify interval`` reads it)."""
        from certify.engine.convex import search  # deferred: off the verify path
        from certify.engine.interval import IntervalSearch

        found = search.max_interval(system, lo, budget=budget, degree=degree)
        return IntervalSearch(
            "upper",
            found.lo,
            found.hi,
            found.certificate,
            found.verification,
            found.bracket,
            found.probes,
            None,
            found.seconds,
            found.stopped,
        )

    return reach


def convex_kind(degree: int) -> Kind:
    """The named class ``convex<degree>``: every level set of the norm invariant for every rho (not in the
    default ladder: ``convex2d`` never reaches further than ``sos2d``; what it adds is invariance)."""
    return Kind(
        name=f"convex{degree}",
        title=f"sos-convex polynomial norm of degree {degree}: every level set invariant for every rho",
        schema=certificate.SCHEMA,
        cls=certificate.ConvexCertificate,
        parse=certificate.from_decoded,
        exact_check=check.check_convex_certificate,
        fields=certificate.FIELDS,
        solve=_decide(degree),
        reach=_reach(degree),
        ladder=True,
        default=False,
        file_title=FILE_TITLE,
    )


CONVEX4, CONVEX6, CONVEX8 = (convex_kind(d) for d in DEGREES)

REGION_KIND = Kind(
    name="convex-region",
    title="regional certificate: invariant, unsaturated unit ball of a convex norm of the deployed loop",
    schema=region_certificate.SCHEMA,
    cls=region_certificate.ConvexRegionCertificate,
    parse=region_certificate.from_json,
    exact_check=region_check.check,
    fields=region_certificate.FIELDS,
)

__all__ = ["CONVEX4", "CONVEX6", "CONVEX8", "DEGREES", "FILE_TITLE", "REGION_KIND", "convex_kind"]
