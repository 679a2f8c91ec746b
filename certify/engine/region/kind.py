"""The regional kind of the deployed loop as a :class:`certify.engine.kind.Kind` (adapter only).

An ellipsoid invariant and unsaturated on the declared domain of the paper's plant, with its step, jump and
dwell bounds (:func:`certify.engine.region.certificate.check`).  It is made by ``certify region`` and the audit
from the plant's saturation and clip, so it decides no bare interval here: it is checked only.
"""

from __future__ import annotations

from certify.engine.kind import Kind
from certify.engine.region import certificate

KIND = Kind(
    name="region",
    title="regional certificate: invariant, unsaturated ellipsoid of the deployed loop",
    schema=certificate.SCHEMA,
    cls=certificate.RegionCertificate,
    parse=certificate.from_json,
    exact_check=certificate.check,
    fields=certificate.FIELDS,
)

__all__ = ["KIND"]
