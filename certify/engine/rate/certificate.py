"""The rate-bounded certificate file ``certify.rate/1``: data, not a verdict.

A :class:`RateCertificate` holds the system (the paper's k1, k2, Tc, or ``family`` {A0, A1} of an affine family
A(rho) = A0 + rho A1, its P then n x n in the family's state and ``coordinates`` :data:`FAMILY_COORDINATES`), the
interval [rho_L, rho_U], the
declared rate bound delta (|rho_{k+1} - rho_k| <= delta per sample) and P(rho), all exact.
Whether it proves stability is decided only by :func:`certify.engine.rate.check.check_rate_certificate`.

Schema (JSON; every number an exact rational string, bare JSON numbers read exactly)::

    {"schema": "certify.rate/1",
     "system": {"k1": "10", "k2": "100", "Tc": "1/10000"},
     "rho": ["1/10", "100"],
     "delta": "3/2",
     "parametrisation": {"kind": "affine"}                                  P = [P0, P1]: P(rho) = P0 + rho P1
                      | {"kind": "piecewise-affine", "grid": [g_0, ..., g_N]}  P = [P_0, ..., P_N]: P(g_j) = P_j
     "P": [[["a", "b", "c"], ["b", "d", "e"], ["c", "e", "f"]], ...],
     "coordinates": "xi = [e_k, w_k, w_{k-1}]",
     "sha256": "<hex of the canonical JSON of the fields above>",
     "meta": {...informative only...}}

The grid is strictly increasing from rho_L to rho_U (at most :data:`MAX_CELLS` cells).  Strict
loading goes through :func:`certify.engine.certificate.decode` (duplicate keys, NaN/Infinity and
oversized numbers are malformed), and so is a top-level field outside :data:`FIELDS`
(:func:`certify.engine.certificate.reject_unknown_fields`, the rule of every kind).  ``sha256`` covers the mathematical content (not ``meta``); the
stored value is kept in ``stored_sha256`` and compared as for ``certify.certificate/1``
(:attr:`RateCertificate.sha256_matches`, reported, never part of the mathematical verdict).
"""

from __future__ import annotations

import json
import os
from collections.abc import Mapping
from dataclasses import dataclass, field
from fractions import Fraction
from itertools import pairwise
from typing import Any

from certify.atomic import atomic_write_text
from certify.engine.affine import AffineSystem
from certify.engine.certificate import (
    ContentHashed,
    _exact_field,
    _plain_numbers,
    _validate_matrix,
    decode,
    family_json,
    read_certificate_text,
    read_family,
    reject_unknown_fields,
)
from certify.engine.family import rho_interval
from certify.engine.linalg import ExactMatrix
from certify.engine.rate.parametrisation import AFFINE, KINDS, PIECEWISE_AFFINE, Parametrisation, from_affine
from certify.engine.system import SampledSystem
from certify.errors import CertificateFormatError, CertifyError
from certify.numbers import decimal_text, format_exact

SCHEMA = "certify.rate/1"
COORDINATES = "xi = [e_k, w_k, w_{k-1}]"
FAMILY_COORDINATES = "xi, the state of the family A(rho) = A0 + rho A1"
SHA256_COVERS = (
    "canonical JSON (sorted keys, no whitespace) of {schema, system, rho, delta, parametrisation, P, coordinates}"
)
#: the exact check costs about (cells + 1)^2 univariate pieces at large delta: bound the work a file can ask for
MAX_CELLS = 64
REQUIRED_FIELDS = ("schema", "system", "rho", "delta", "parametrisation", "P", "coordinates")
FIELDS = REQUIRED_FIELDS + ("family", "meta", "sha256", "sha256_covers", "audit", "provenance")


def _fail(exc: CertifyError) -> CertificateFormatError:
    return CertificateFormatError(str(exc))


@dataclass(frozen=True)
class RateCertificate(ContentHashed):
    """An exact candidate certificate of stability under |rho_{k+1} - rho_k| <= ``delta`` on ``rho``.

    ``matrices`` are (P0, P1) for ``kind = "affine"`` and the vertex values P_j at ``grid`` for
    ``kind = "piecewise-affine"`` (``grid`` is None for the affine kind).
    """

    system: SampledSystem | AffineSystem
    rho: tuple[Fraction, Fraction]
    delta: Fraction
    kind: str
    matrices: tuple[ExactMatrix, ...]
    grid: tuple[Fraction, ...] | None = None
    meta: Mapping[str, Any] = field(default_factory=dict, compare=False, hash=False)
    stored_sha256: str | None = field(default=None, compare=False, hash=False)

    def __post_init__(self) -> None:
        if not isinstance(self.system, (SampledSystem, AffineSystem)):
            raise CertificateFormatError(
                f"system must be a SampledSystem or an AffineSystem, got {type(self.system).__name__}"
            )
        if not isinstance(self.rho, (tuple, list)) or len(self.rho) != 2:
            raise CertificateFormatError(f"rho must be a pair [rho_L, rho_U], got {self.rho!r}")
        try:
            object.__setattr__(self, "rho", rho_interval(self.system, self.rho[0], self.rho[1], "rho"))
        except CertifyError as exc:
            raise _fail(exc) from None
        delta = _exact_field(self.delta, "delta")
        if delta < 0:
            raise CertificateFormatError(f"delta must be >= 0, got {format_exact(delta)}")
        object.__setattr__(self, "delta", delta)
        if self.kind not in KINDS:
            raise CertificateFormatError(f"parametrisation.kind must be one of {', '.join(KINDS)}, got {self.kind!r}")
        object.__setattr__(self, "grid", self._validated_grid())
        if not isinstance(self.matrices, (list, tuple)):
            raise CertificateFormatError(f"P must be a list of {self.system.n}x{self.system.n} matrices")
        expected = 2 if self.kind == AFFINE else len(self._grid())
        if len(self.matrices) != expected:
            raise CertificateFormatError(
                f"P must hold {expected} matrices for kind {self.kind!r}, got {len(self.matrices)}"
            )
        n = self.system.n
        object.__setattr__(
            self, "matrices", tuple(_validate_matrix(M, f"P[{i}]", n) for i, M in enumerate(self.matrices))
        )
        object.__setattr__(self, "meta", dict(self.meta))

    def _validated_grid(self) -> tuple[Fraction, ...] | None:
        if self.kind == AFFINE:
            if self.grid is not None:
                raise CertificateFormatError("an affine parametrisation has no grid")
            return None
        if not isinstance(self.grid, (list, tuple)) or not 2 <= len(self.grid) <= MAX_CELLS + 1:
            raise CertificateFormatError(f"parametrisation.grid must be a list of 2 to {MAX_CELLS + 1} points")
        grid = tuple(_exact_field(g, f"parametrisation.grid[{i}]") for i, g in enumerate(self.grid))
        if grid[0] != self.rho[0] or grid[-1] != self.rho[1]:
            raise CertificateFormatError("parametrisation.grid must start at rho_L and end at rho_U")
        if any(b <= a for a, b in pairwise(grid)):
            raise CertificateFormatError("parametrisation.grid must be strictly increasing")
        return grid

    @property
    def parametrisation(self) -> Parametrisation:
        """P(rho) as grid + vertex values (the affine kind exactly converted)."""
        if self.kind == AFFINE:
            return from_affine(self.matrices[0], self.matrices[1], self.rho)
        return Parametrisation(self._grid(), self.matrices, PIECEWISE_AFFINE)

    def _grid(self) -> tuple[Fraction, ...]:
        """``grid`` of a piecewise-affine certificate (``__post_init__`` requires it for that kind)."""
        if self.grid is None:
            raise AssertionError("a piecewise-affine certificate has a grid")
        return self.grid

    # JSON ----------------------------------------------------------------
    def core(self) -> dict[str, Any]:
        """The mathematical content: what the hash covers and the checker reads."""
        f = format_exact
        shape = (
            {"kind": self.kind} if self.kind == AFFINE else {"kind": self.kind, "grid": [f(g) for g in self._grid()]}
        )
        family = isinstance(self.system, AffineSystem)
        return {
            "schema": SCHEMA,
            **(
                {"family": family_json(self.system)}
                if isinstance(self.system, AffineSystem)
                else {"system": self.system.as_dict()}
            ),
            "rho": [f(self.rho[0]), f(self.rho[1])],
            "delta": f(self.delta),
            "parametrisation": shape,
            "P": [[[f(x) for x in row] for row in M] for M in self.matrices],
            "coordinates": FAMILY_COORDINATES if family else COORDINATES,
        }

    def file_fields(self) -> dict[str, Any]:
        return {"sha256_covers": SHA256_COVERS}

    @property
    def sha256_matches(self) -> bool | None:
        """Does the stored ``sha256`` match the content (None: none stored)?  Reported, not part of the verdict."""
        return None if self.stored_sha256 is None else self.stored_sha256 == self.sha256()

    def dump(self, path: str | os.PathLike[str], force: bool = False, flag: str = "rate certificate") -> None:
        """Write the certificate atomically (nothing half-written); an existing file is replaced only if certify
        wrote it (its schema is certify's) or with ``force`` (:func:`certify.atomic.check_output_file`)."""
        atomic_write_text(path, json.dumps(self.to_json(), indent=2) + "\n", flag=flag, force=force)

    def __repr__(self) -> str:
        lo, hi = self.rho
        return (
            f"<RateCertificate {self.system!r} rho in [{decimal_text(lo)}, {decimal_text(hi)}], "
            f"|Delta rho| <= {decimal_text(self.delta)}, {self.kind}, sha256 {self.sha256()[:12]}>"
        )


def _system(obj: Any) -> SampledSystem:
    if not isinstance(obj, dict):
        raise CertificateFormatError("system must be an object with k1, k2, Tc")
    values = {}
    for key in ("k1", "k2", "Tc"):
        if key not in obj:
            raise CertificateFormatError(f"missing field 'system.{key}'")
        values[key] = _exact_field(obj[key], f"system.{key}")
    try:
        return SampledSystem(values["k1"], values["k2"], values["Tc"])
    except CertifyError as exc:
        raise CertificateFormatError(f"system: {exc}") from None


def _shape(obj: Any) -> tuple[str, Any]:
    """(kind, grid or None) of the ``parametrisation`` object, strictly."""
    if not isinstance(obj, dict) or "kind" not in obj:
        raise CertificateFormatError("parametrisation must be an object with a 'kind'")
    extra = sorted(set(obj) - {"kind", "grid"})
    if extra:
        raise CertificateFormatError(f"unknown field(s) in parametrisation: {', '.join(extra)}")
    if obj["kind"] == PIECEWISE_AFFINE and "grid" not in obj:
        raise CertificateFormatError("missing field 'parametrisation.grid'")
    return obj["kind"], obj.get("grid")


def from_json(obj: Any) -> RateCertificate:
    """Parse a strictly decoded JSON object; any defect raises CertificateFormatError with one line."""
    if not isinstance(obj, dict):
        raise CertificateFormatError(f"a certificate must be a JSON object, got {type(obj).__name__}")
    reject_unknown_fields(obj, FIELDS, SCHEMA)
    family = "family" in obj
    if family and "system" in obj:
        raise CertificateFormatError("a rate certificate holds either 'system' (the paper's loop) or 'family'")
    for key in REQUIRED_FIELDS:
        if key not in obj and not (family and key == "system"):
            raise CertificateFormatError(f"missing field {key!r}")
    if obj["schema"] != SCHEMA:
        raise CertificateFormatError(f"schema must be {SCHEMA!r}, got {obj['schema']!r}")
    coordinates, whose = (FAMILY_COORDINATES, "the family's") if family else (COORDINATES, "the paper's")
    if obj["coordinates"] != coordinates:
        raise CertificateFormatError(
            f"coordinates must be {coordinates!r} (P is for {whose} state), got {obj['coordinates']!r}"
        )
    rho = obj["rho"]
    if not isinstance(rho, list) or len(rho) != 2:
        raise CertificateFormatError(f"rho must be a list [rho_L, rho_U], got {rho!r}")
    rho_exact = (_exact_field(rho[0], "rho[0]"), _exact_field(rho[1], "rho[1]"))
    kind, grid = _shape(obj["parametrisation"])
    meta = obj.get("meta", {})
    if not isinstance(meta, dict):
        raise CertificateFormatError("meta must be an object")
    stored = obj.get("sha256")
    if stored is not None and not isinstance(stored, str):
        raise CertificateFormatError(f"sha256 must be a hex string, got {stored!r}")
    return RateCertificate(
        system=read_family(obj["family"]) if family else _system(obj["system"]),
        rho=rho_exact,
        delta=obj["delta"],
        kind=kind,
        matrices=obj["P"],
        grid=grid,
        meta=meta,
        stored_sha256=stored,
    )


def from_decoded(obj: Any) -> RateCertificate:
    """A certificate from :func:`certify.engine.certificate.decode` output (meta numbers become plain numbers)."""
    if isinstance(obj, dict) and isinstance(obj.get("meta"), dict):
        obj = {**obj, "meta": _plain_numbers(obj["meta"])}
    return from_json(obj)


def loads(text: str, source: str = "certificate") -> RateCertificate:
    return from_decoded(decode(text, source))


def load(path: str | os.PathLike[str]) -> RateCertificate:
    """Read and parse a ``certify.rate/1`` file; unreadable or malformed files raise CertificateFormatError."""
    text = read_certificate_text(path)
    return loads(text, str(path))


__all__ = [
    "COORDINATES",
    "FAMILY_COORDINATES",
    "FIELDS",
    "MAX_CELLS",
    "SCHEMA",
    "RateCertificate",
    "from_decoded",
    "from_json",
    "load",
    "loads",
]
