"""The certificate file: an exact quadratic Lyapunov matrix P for (lmi) on [rho_L, rho_U].

A :class:`Certificate` is *data*, not a verdict: it holds the system (k1, k2,
Tc), the interval and a symmetric 3x3 rational P, all exact.  Whether it proves
Theorem 1 is decided only by :func:`certify.exact.verify`.

Schema ``certify.certificate/1`` (JSON)::

    {"schema": "certify.certificate/1",
     "system": {"k1": "10", "k2": "100", "Tc": "1/10000"},
     "rho": ["1/10", "4"],
     "P": [["a", "b", "c"], ["b", "d", "e"], ["c", "e", "f"]],
     "meta": {...free-form: solver, status, float margins, versions...}}

or, for any affine family A(rho) = A0 + rho A1 of n states (:class:`certify.engine.affine.AffineSystem`,
1 <= n <= 16), the family in place of the system and an n x n P (rho may then be any real, |rho| <= 1e9)::

    {"schema": "certify.certificate/1",
     "family": {"A0": [[...n rows...]], "A1": [[...]]},
     "rho": ["-1/2", "3"],
     "P": [[...n x n...]], "meta": {...}}

Exactly one of ``system`` and ``family``; the checker is the same (P > 0 and P - A(rho_i)^T P A(rho_i) > 0 at
both ends, exact LDL^T), and so is the hash (over schema, system or family, rho and P).

Every number of ``system``, ``rho`` and ``P`` is an exact rational written as a
string that ``fractions.Fraction`` parses ("1e-4", "1/10000", "0.1"); bare JSON
numbers are accepted too and read exactly from their decimal text (``0.1`` is
1/10, ``0.1000000000000000000001`` is not rounded to the float 0.1).  Files with
duplicate keys, ``NaN``/``Infinity`` or numbers beyond :data:`MAX_DIGITS` digits
(numerator, denominator or decimal exponent) are malformed.  ``meta`` is informative only and never read by the
verifier.  :meth:`Certificate.canonical_json` and :meth:`Certificate.sha256`
cover the mathematical content (schema, system, rho, P) and not ``meta``, so
re-solving with another solver version that yields the same P gives the same hash.
"""

from __future__ import annotations

import hashlib
import json
import math
import os
from collections.abc import Collection, Mapping
from dataclasses import dataclass, field
from fractions import Fraction
from typing import TYPE_CHECKING, Any

from certify.atomic import atomic_write_text
from certify.display import Displayed
from certify.engine.affine import MAX_STATES, AffineSystem
from certify.engine.family import rho_interval
from certify.engine.linalg import ExactMatrix
from certify.engine.system import SampledSystem
from certify.errors import CertificateFormatError, CertifyError
from certify.input_files import read_text
from certify.numbers import MAX_DIGITS, check_parsed_size, decimal_text, format_exact, parse_exact
from certify.numbers import check_size as _check_text_size
from certify.tolerances import ROUND_DIGITS

if TYPE_CHECKING:  # numpy only for P_float
    import numpy as np

SCHEMA = "certify.certificate/1"
DIMENSION = 3
SHA256_COVERS = "canonical JSON (sorted keys, no whitespace) of {schema, system, rho, P}"
#: what the hash of a family's certificate covers (the paper's text above stays as it was, byte for byte)
SHA256_COVERS_FAMILY = "canonical JSON (sorted keys, no whitespace) of {schema, family, rho, P}"
#: Top-level fields a certificate file may hold: the content, its hash, and what reports add (audit, provenance).
FIELDS = ("schema", "system", "family", "rho", "P", "meta", "sha256", "sha256_covers", "audit", "provenance")
# Bound on the size of every exact number (digits of numerator and denominator, |decimal exponent|).
# Without it "1e999999999" makes Fraction build a 10^9-digit integer (a hang), and numbers past ~4300
# digits cannot even be printed back (Python's int-to-str limit).  400 digits is far beyond any solver
# output (14 significant digits) and keeps every exact product of the check printable.


def check_size(value: Any, where: str) -> None:
    """Reject oversized numbers before they are parsed (see certify.numbers.MAX_DIGITS)."""
    if isinstance(value, str):
        _check_text_size(value, where, CertificateFormatError)


def reject_unknown_fields(obj: Any, fields: Collection[str], schema: str) -> None:
    """The one rule for the top level of every certificate kind: a field the schema does not define is an error.

    The hash covers only the mathematical content, so a field outside it (``"coverage_note": "every rho in
    [0.1, 1000]"``) would ride along with "sha256 matches" and be read by people as part of the proof.  Every
    kind's ``from_json`` calls this first (``tests/test_certificate_fields.py`` checks every kind of
    :data:`certify.engine.kinds.KINDS`).
    """
    if isinstance(obj, dict):
        unknown = sorted(str(k) for k in obj if k not in fields)
        if unknown:
            raise CertificateFormatError(f"unknown field {unknown[0]!r} in a {schema} file")


def _check_parsed_size(x: Fraction, where: str) -> Fraction:
    return check_parsed_size(x, where, CertificateFormatError)


def _exact_field(value: Any, where: str) -> Fraction:
    """Parse one exact number of the file; bad values become CertificateFormatError."""
    if isinstance(value, float) and not math.isfinite(value):
        raise CertificateFormatError(f"{where} must be finite, got {value!r}")
    if isinstance(value, Fraction):
        return _check_parsed_size(value, where)
    if not isinstance(value, (str, int, float)) or isinstance(value, bool):
        raise CertificateFormatError(f"{where} must be an exact rational string such as '1/10000', got {value!r}")
    check_size(value, where)
    try:
        return _check_parsed_size(parse_exact(value, where), where)
    except CertifyError as exc:
        raise CertificateFormatError(str(exc)) from None


def _validate_matrix(P: Any, where: str = "P", dimension: int = DIMENSION) -> ExactMatrix:
    if not isinstance(P, (list, tuple)) or len(P) != dimension:
        found = len(P) if isinstance(P, (list, tuple)) else type(P).__name__
        raise CertificateFormatError(f"{where} must be a {dimension}x{dimension} matrix, found {found} rows")
    rows = []
    for i, row in enumerate(P):
        if not isinstance(row, (list, tuple)) or len(row) != dimension:
            found = len(row) if isinstance(row, (list, tuple)) else type(row).__name__
            raise CertificateFormatError(f"{where} must be {dimension}x{dimension}: row {i} has {found} entries")
        rows.append(tuple(_exact_field(x, f"{where}[{i}][{j}]") for j, x in enumerate(row)))
    for i in range(dimension):
        for j in range(i + 1, dimension):
            if rows[i][j] != rows[j][i]:
                raise CertificateFormatError(
                    f"{where} must be symmetric: {where}[{i}][{j}] = {format_exact(rows[i][j])} but "
                    f"{where}[{j}][{i}] = {format_exact(rows[j][i])}"
                )
    return tuple(rows)


class ContentHashed:
    """What every certificate kind shares: the canonical JSON of its :meth:`core` (the mathematical content), the
    sha256 over it, and the file content (:meth:`to_json`: core, ``sha256``, the kind's :meth:`file_fields`, then
    ``meta``, which is informative and never hashed).  A kind defines ``core()`` and a ``meta`` mapping."""

    meta: Mapping[str, Any]

    def core(self) -> dict[str, Any]:  # pragma: no cover - every kind defines its own
        raise NotImplementedError

    def file_fields(self) -> dict[str, Any]:
        """Fields of the file beside the hash that the hash does not cover (e.g. what it covers)."""
        return {}

    def to_json(self) -> dict[str, Any]:
        """The file content: :meth:`core`, its ``sha256`` (compared by ``certify verify``), then ``meta``."""
        out = self.core()
        out["sha256"] = self.sha256()
        out.update(self.file_fields())
        if self.meta:
            out["meta"] = _jsonable(self.meta)
        return out

    def canonical_json(self) -> str:
        """Sorted keys, no whitespace, over :meth:`core` only."""
        return json.dumps(self.core(), sort_keys=True, separators=(",", ":"))

    def sha256(self) -> str:
        return hashlib.sha256(self.canonical_json().encode("utf-8")).hexdigest()


@dataclass(frozen=True, repr=False)
class Certificate(ContentHashed, Displayed):
    """An exact candidate certificate of Theorem 1 (eq. lmi) on ``rho = (rho_L, rho_U)``."""

    system: SampledSystem | AffineSystem
    rho: tuple[Fraction, Fraction]
    P: ExactMatrix
    meta: Mapping[str, Any] = field(default_factory=dict, compare=False, hash=False)
    #: as read from a file: the ``sha256`` it stored (None: none)
    stored_sha256: str | None = field(default=None, compare=False, hash=False)

    def __post_init__(self) -> None:
        if not isinstance(self.system, (SampledSystem, AffineSystem)):
            raise CertificateFormatError(
                f"system must be a SampledSystem or an AffineSystem, got {type(self.system).__name__}"
            )
        if not isinstance(self.rho, (tuple, list)) or len(self.rho) != 2:
            raise CertificateFormatError(f"rho must be a pair [rho_L, rho_U], got {self.rho!r}")
        try:
            lo, hi = rho_interval(self.system, self.rho[0], self.rho[1], "rho")
        except CertifyError as exc:
            raise CertificateFormatError(str(exc)) from None
        object.__setattr__(self, "rho", (lo, hi))
        object.__setattr__(self, "P", _validate_matrix(self.P, dimension=self.system.n))
        object.__setattr__(self, "meta", dict(self.meta))

    @property
    def is_family(self) -> bool:
        """Is this the certificate of a general affine family (the ``family`` form)?"""
        return isinstance(self.system, AffineSystem)

    # JSON ----------------------------------------------------------------
    def core(self) -> dict[str, Any]:
        """The mathematical content: what the hash covers and the verifier reads."""
        if isinstance(self.system, AffineSystem):  # is_family
            where: tuple[str, Any] = ("family", family_json(self.system))
        else:
            where = ("system", self.system.as_dict())
        return {
            "schema": SCHEMA,
            where[0]: where[1],
            "rho": [format_exact(self.rho[0]), format_exact(self.rho[1])],
            "P": [[format_exact(x) for x in row] for row in self.P],
        }

    def file_fields(self) -> dict[str, Any]:
        return {"sha256_covers": SHA256_COVERS_FAMILY if self.is_family else SHA256_COVERS}

    @property
    def sha256_matches(self) -> bool | None:
        """Does the stored ``sha256`` match the content (None: the file stored none)?  Never part of the verdict."""
        return None if self.stored_sha256 is None else self.stored_sha256 == self.sha256()

    def _summary(self) -> str:
        lo, hi = self.rho
        system = f"family n={self.system.n}" if self.is_family else repr(self.system)
        return f"{system} rho in [{decimal_text(lo)}, {decimal_text(hi)}], sha256 {self.sha256()[:12]}"

    @classmethod
    def from_json(cls, obj: Any) -> Certificate:
        """Parse a decoded JSON object; any defect raises CertificateFormatError with one line."""
        if not isinstance(obj, dict):
            raise CertificateFormatError(f"a certificate must be a JSON object, got {type(obj).__name__}")
        reject_unknown_fields(obj, FIELDS, SCHEMA)
        if "family" in obj and "system" in obj:
            raise CertificateFormatError("a certificate holds either 'system' (the paper's loop) or 'family', not both")
        for key in ("schema", "family" if "family" in obj else "system", "rho", "P"):
            if key not in obj:
                raise CertificateFormatError(f"missing field {key!r}")
        if obj["schema"] != SCHEMA:
            raise CertificateFormatError(f"schema must be {SCHEMA!r}, got {obj['schema']!r}")
        system = read_family(obj["family"]) if "family" in obj else _sampled_system(obj["system"])
        rho = obj["rho"]
        if not isinstance(rho, list) or len(rho) != 2:
            raise CertificateFormatError(f"rho must be a list [rho_L, rho_U], got {rho!r}")
        rho_exact = (_exact_field(rho[0], "rho[0]"), _exact_field(rho[1], "rho[1]"))
        meta = obj.get("meta", {})
        if not isinstance(meta, dict):
            raise CertificateFormatError("meta must be an object")
        stored = obj.get("sha256")
        if stored is not None and not isinstance(stored, str):
            raise CertificateFormatError(f"sha256 must be a hex string, got {stored!r}")
        return cls(system=system, rho=rho_exact, P=obj["P"], meta=meta, stored_sha256=stored)

    # files -----------------------------------------------------------------
    def dump(self, path: str | os.PathLike[str], force: bool = False, flag: str = "certificate") -> None:
        """Write the certificate atomically (nothing half-written); an existing file is replaced only if certify
        wrote it (its schema is certify's) or with ``force`` (:func:`certify.atomic.check_output_file`)."""
        atomic_write_text(path, json.dumps(self.to_json(), indent=2, sort_keys=False) + "\n", flag=flag, force=force)

    @classmethod
    def load(cls, path: str | os.PathLike[str]) -> Certificate:
        return load(path)

    def P_float(self) -> np.ndarray:
        import numpy as np

        return np.array([[float(x) for x in row] for row in self.P], dtype=float)


def _sampled_system(system_obj: Any) -> SampledSystem:
    """The paper's loop of a ``system`` field {k1, k2, Tc} (exact)."""
    if not isinstance(system_obj, dict):
        raise CertificateFormatError("system must be an object with k1, k2, Tc")
    values = {}
    for key in ("k1", "k2", "Tc"):
        if key not in system_obj:
            raise CertificateFormatError(f"missing field 'system.{key}'")
        values[key] = _exact_field(system_obj[key], f"system.{key}")
    try:
        return SampledSystem(values["k1"], values["k2"], values["Tc"])
    except CertifyError as exc:
        raise CertificateFormatError(f"system: {exc}") from None


def family_json(system: AffineSystem) -> dict[str, Any]:
    """The ``family`` field of every certificate kind of an affine family: {"A0": rows, "A1": rows}, exact text."""
    return {key: [[format_exact(x) for x in row] for row in M] for key, M in (("A0", system.A0), ("A1", system.A1))}


def read_family(value: Any, where: str = "family") -> AffineSystem:
    """The affine family of a ``family`` field {"A0", "A1"} (exact, square, equal sizes, 1 to 16 states)."""
    if not isinstance(value, dict) or set(value) != {"A0", "A1"}:
        raise CertificateFormatError(f"{where} must be an object with exactly A0 and A1")
    matrices = []
    for key in ("A0", "A1"):
        rows = value[key]
        if not isinstance(rows, list) or not rows or len(rows) > MAX_STATES:
            raise CertificateFormatError(f"{where}.{key} must be a list of 1 to {MAX_STATES} rows")
        n = len(rows)
        for i, row in enumerate(rows):
            if not isinstance(row, list) or len(row) != n:
                raise CertificateFormatError(f"{where}.{key} must be square ({n}x{n}): row {i} is not a list of {n}")
        matrices.append(
            [[_exact_field(x, f"{where}.{key}[{i}][{j}]") for j, x in enumerate(r)] for i, r in enumerate(rows)]
        )
    try:
        A0, A1 = (tuple(tuple(row) for row in M) for M in matrices)
        return AffineSystem(A0, A1)
    except CertifyError as exc:
        raise CertificateFormatError(f"{where}: {exc}") from None


def load(path: str | os.PathLike[str]) -> Certificate:
    """Read and parse a certificate file; unreadable or malformed files raise CertificateFormatError."""
    text = read_certificate_text(path)
    return loads(text, str(path))


def read_certificate_text(path: str | os.PathLike[str]) -> str:
    """The text of a certificate file of any kind: a regular UTF-8 file within the input cap
    (:mod:`certify.input_files`), or CertificateFormatError naming the file."""
    return read_text(path, "certificate", CertificateFormatError)


def loads(text: str, source: str = "certificate") -> Certificate:
    """Parse certificate text (strict :func:`decode`); ``source`` names it in error messages."""
    return from_decoded(decode(text, source))


def from_decoded(obj: Any) -> Certificate:
    """A certificate from a strictly decoded JSON object (:func:`decode`); meta numbers become plain numbers."""
    if isinstance(obj, dict) and isinstance(obj.get("meta"), dict):
        obj["meta"] = _plain_numbers(obj["meta"])
    return Certificate.from_json(obj)


def _unique_keys(pairs: list[tuple[str, Any]]) -> dict[str, Any]:
    obj: dict[str, Any] = {}
    for key, value in pairs:
        if key in obj:
            raise CertificateFormatError(f"duplicate key {key!r} (which one counts would be ambiguous)")
        obj[key] = value
    return obj


def _json_number(text: str) -> Fraction:
    """A bare JSON number, read exactly from its decimal text (no float round trip)."""
    check_size(text, f"JSON number {text[:40]}")  # bounds the integer Fraction builds; digits are checked per field
    return Fraction(text)


def _no_constant(name: str) -> Any:
    raise CertificateFormatError(f"{name} is not a number a certificate may contain (every number must be finite)")


def decode(text: str, source: str = "certificate") -> Any:
    """Strict JSON decoding of a certificate file: exact numbers, no duplicate keys, no NaN/Infinity."""
    try:
        return json.loads(
            text,
            object_pairs_hook=_unique_keys,
            parse_float=_json_number,
            parse_int=_json_number,
            parse_constant=_no_constant,
        )
    except json.JSONDecodeError as exc:
        raise CertificateFormatError(
            f"{source} is not valid JSON: {exc.msg} (line {exc.lineno}, column {exc.colno})"
        ) from None
    except RecursionError:
        raise CertificateFormatError(f"{source} is nested too deeply") from None


def dump(cert: Certificate, path: str | os.PathLike[str], force: bool = False) -> None:
    cert.dump(path, force=force)


def rationalize(value: float, digits: int | None = None) -> Fraction:
    """A float as the exact decimal rational with ``digits`` significant digits (ROUND_DIGITS by default)."""
    d = ROUND_DIGITS if digits is None else digits
    if not math.isfinite(value):
        raise CertificateFormatError(f"cannot rationalise non-finite value {value!r}")
    return Fraction(f"{value:.{d - 1}e}")


def rationalize_symmetric(P: Any, digits: int | None = None) -> ExactMatrix:
    """Round the upper triangle of a float matrix to decimals and mirror it (exactly symmetric)."""
    n = len(P)
    upper = {(i, j): rationalize(float(P[i][j] + P[j][i]) / 2, digits) for i in range(n) for j in range(i, n)}
    return tuple(tuple(upper[(min(i, j), max(i, j))] for j in range(n)) for i in range(n))


def _plain_numbers(value: Any) -> Any:
    """meta as plain JSON values again: the strict decoder reads every bare number as a Fraction, but meta is
    informative only, so its numbers go back to int / float (a load + dump round trip keeps them numbers)."""
    if isinstance(value, Fraction):
        return int(value) if value.denominator == 1 else float(value)
    if isinstance(value, dict):
        return {k: _plain_numbers(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_plain_numbers(v) for v in value]
    return value


def _jsonable(value: Any) -> Any:
    """meta values as JSON: Fractions become exact strings, numpy scalars plain numbers."""
    if isinstance(value, Fraction):
        return format_exact(value)
    if isinstance(value, dict):
        return {str(k): _jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_jsonable(v) for v in value]
    if isinstance(value, (str, int, bool)) or value is None:
        return value
    try:
        x = float(value)
    except (TypeError, ValueError):
        return str(value)
    return x if math.isfinite(x) else str(x)


__all__ = [
    "SCHEMA",
    "FIELDS",
    "MAX_DIGITS",
    "reject_unknown_fields",
    "family_json",
    "read_family",
    "Certificate",
    "check_size",
    "load",
    "loads",
    "read_certificate_text",
    "decode",
    "dump",
    "rationalize",
    "rationalize_symmetric",
]
