"""Every certificate kind certify knows, in one registry: a new kind is one package plus one line here.

Each entry is a :class:`certify.engine.kind.Kind` (the :class:`certify.engine.protocol.CertificateKind`
protocol) made by the kind's own package.  Everything that treats kinds alike reads this registry when it
runs: ``certify verify`` and :func:`certify.verify` (by the file's ``schema``), ``certify interval --class``
and the class ladder (:mod:`certify.engine.classes`, the kinds with ``ladder``), the audit's box certifier,
and :func:`certify.decide` / :func:`certify.max_interval` (by ``kind=`` name).

=================  ===========================  ======================================================
name               schema                       decides an interval / largest interval
=================  ===========================  ======================================================
quadratic          certify.certificate/1        yes / yes (class ladder)
sos4, sos6, sos8   certify.polynomial/1         yes / yes (class ladder)
rate               certify.rate/1               yes / yes, under a rate bound ``delta``
convex4, 6, 8      certify.convex/1             yes / yes (named only: --class convex4)
region             certify.region/1             checked only (made by ``certify region``)
convex-region      certify.convex-region/1      checked only (made by ``certify region``)
witness            (none)                       refutes or says nothing
jsr                (none)                       refutes (proved lower bound > 1) or says nothing
jsr_polytope       certify.jsr_polytope/1       checked only (made by ``certify jsr``)
=================  ===========================  ======================================================

One concept, one public name: the largest certified interval is ``max_interval`` (:meth:`Kind.max_interval`,
:func:`certify.max_interval`, :func:`certify.engine.interval.max_interval`); ``max_upper``, ``max_upper_sos`` and
``max_upper_rate`` are the kinds' implementations under their earlier names.  (``delta_max`` is another
quantity: the largest rate bound at a fixed interval.)

Every kind's top level follows one rule: a field outside its ``fields`` is malformed (exit 2, one line naming
it), since the hash covers only the mathematical content and an extra field would be read as part of the proof.
"""

from __future__ import annotations

import os
from collections.abc import Iterator, Mapping
from typing import Any

from certify.engine import certificate, quadratic
from certify.engine.convex import kind as convex
from certify.engine.jsr import kind as jsr
from certify.engine.kind import Kind
from certify.engine.protocol import Verification
from certify.engine.rate import kind as rate
from certify.engine.region import kind as region
from certify.engine.sos import kind as sos
from certify.engine.witness import kind as witness
from certify.errors import CertificateFormatError, ParameterError

#: name -> kind, in the order the class ladder tries them (cheapest first); one line per kind
REGISTRY: dict[str, Kind] = {
    kind.name: kind
    for kind in (
        quadratic.KIND,
        sos.SOS4,
        sos.SOS6,
        sos.SOS8,
        rate.KIND,
        convex.CONVEX4,
        convex.CONVEX6,
        convex.CONVEX8,
        region.KIND,
        convex.REGION_KIND,
        witness.KIND,
        jsr.ENCLOSURE,
        jsr.POLYTOPE,
    )
}


def names() -> list[str]:
    return list(REGISTRY)


def get(name: Any, argument: str = "kind") -> Kind:
    """The kind called ``name``; anything else raises ParameterError naming ``argument`` and the value."""
    if isinstance(name, str) and name in REGISTRY:
        return REGISTRY[name]
    raise ParameterError(f"{argument}: expected one of {', '.join(REGISTRY)}, got {name!r}")


def ladder(delta_given: bool = False, named: bool = False) -> list[Kind]:
    """The kinds of the class ladder, cheapest first; those needing a rate bound only when one is given, and
    those not tried by default (``default`` False) only with ``named`` (a ``--class`` list may name them)."""
    return [k for k in REGISTRY.values() if k.ladder and (delta_given or not k.needs_delta) and (named or k.default)]


class SchemaView(Mapping[str, Kind]):
    """schema -> the first kind that writes it, read from :data:`REGISTRY` at each lookup (never stale)."""

    def _table(self) -> dict[str, Kind]:
        table: dict[str, Kind] = {}
        for kind in REGISTRY.values():
            if kind.schema and kind.schema not in table:
                table[kind.schema] = kind
        return table

    def __getitem__(self, schema: str) -> Kind:
        return self._table()[schema]

    def __iter__(self) -> Iterator[str]:
        return iter(self._table())

    def __len__(self) -> int:
        return len(self._table())


#: every file schema certify reads, and its kind
SCHEMAS = SchemaView()


def read(path: str | os.PathLike[str]) -> tuple[Kind, Any]:
    """(kind, certificate object) of a file; malformed or unknown files raise CertificateFormatError (one line)."""
    text = certificate.read_certificate_text(path)
    obj = certificate.decode(text, str(path))
    if not isinstance(obj, dict):
        raise CertificateFormatError(f"{path}: a certificate must be a JSON object, got {type(obj).__name__}")
    schema = obj.get("schema")
    if not isinstance(schema, str) or schema not in SCHEMAS:
        raise CertificateFormatError(f"{path}: unknown schema {schema!r} (certify reads {', '.join(SCHEMAS)})")
    kind = SCHEMAS[schema]
    return kind, kind.from_json(obj)


def kind_of(cert: Any) -> Kind:
    """The kind of a certificate object (one of kinds by degree, sos4/6/8 or convex4/6/8: the kind of its degree)."""
    for kind in REGISTRY.values():
        if kind.cls is not None and isinstance(cert, kind.cls):
            family = kind.name.rstrip("0123456789")
            by_degree = REGISTRY.get(f"{family}{getattr(cert, 'degree', '')}") if family != kind.name else None
            return by_degree if by_degree is not None and by_degree.schema == kind.schema else kind
    raise CertificateFormatError(f"not a certificate certify knows: {type(cert).__name__}")


def is_certificate(obj: Any) -> bool:
    return any(kind.cls is not None and isinstance(obj, kind.cls) for kind in REGISTRY.values())


def show_all() -> None:
    """Give every kind's result types the one repr (:mod:`certify.display`); the API calls it once."""
    for kind in REGISTRY.values():
        kind.show_results()


def check(cert: Any) -> Verification:
    """The exact check of any certificate object (dispatch on its kind); no solver."""
    return kind_of(cert).check(cert)


__all__ = [
    "REGISTRY",
    "SCHEMAS",
    "SchemaView",
    "check",
    "get",
    "is_certificate",
    "kind_of",
    "ladder",
    "names",
    "read",
    "show_all",
]
