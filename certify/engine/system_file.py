"""A system file: an affine parameter-varying system A(rho) = A0 + rho A1, in JSON or TOML.

::

    {"A0": [["1", "1e-3"], ["-2e-3", "0.999"]],     # rows of exact numbers: "1/3", "1e-4", 2, 0.5
     "A1": [["0", "0"], ["-1e-3", "0"]],
     "rho": ["0.1", "4"],                             # optional: the interval to decide or to start from
     "states": ["position", "velocity"],              # optional: one name per state
     "name": "mass-spring", "scale": "1e-3",          # optional: a label; the time scale h (docs)
     "meta": {...}}                                   # optional, informative, ignored

or the same keys in TOML (``A0 = [["1", "1e-3"], ...]``; a bare TOML float is read by its decimal
text, as everywhere).  This extends the affine form that ``certify jsr`` reads (``A0``, ``A1``,
``rho``).  Entries are read exactly: strings as typed, JSON numbers from their text by the strict
decoder (:func:`certify.engine.certificate.decode`), TOML floats from their text.  Any defect raises
:class:`SystemFileError` with one line naming the key and the value: not square, mismatched sizes,
more than :data:`certify.engine.affine.MAX_STATES` states, empty, NaN, unknown keys.
"""

from __future__ import annotations

import os
import tomllib
from dataclasses import dataclass
from fractions import Fraction
from pathlib import Path
from typing import Any

from certify.engine.affine import AffineSystem, SystemDefinitionError
from certify.engine.certificate import decode
from certify.engine.linalg import ExactMatrix
from certify.errors import CertificateFormatError, CertifyError, ParameterError
from certify.input_files import read_text
from certify.numbers import MAX_DIGITS, check_size, format_exact, parse_exact
from certify.tomlfile import TomlDecimal

KEYS = ("A0", "A1", "rho", "states", "name", "scale", "meta")
#: a system file is small (16 x 16 entries of at most 2 x MAX_DIGITS characters, twice); refuse more
MAX_BYTES = 4 * 16 * 16 * (2 * MAX_DIGITS + 16) + 65536


class SystemFileError(CertifyError):
    """A malformed system file (the message names the key and the value)."""


@dataclass(frozen=True)
class SystemFile:
    """What a system file holds: the system and, when given, its interval rho = [lo, hi] (lo <= hi)."""

    system: AffineSystem
    rho: tuple[Fraction, Fraction] | None = None


def _number(value: Any, where: str) -> Fraction:
    if isinstance(value, bool) or not isinstance(value, (str, int, float, Fraction)):
        raise SystemFileError(f"{where} must be an exact number such as '1/3' or '1e-4', got {value!r}")
    if isinstance(value, str):
        check_size(value, where, SystemFileError)
    try:
        return parse_exact(value, where)
    except ParameterError as exc:
        raise SystemFileError(str(exc)) from None


def _matrix(value: Any, key: str) -> ExactMatrix:
    if not isinstance(value, list) or not value:
        raise SystemFileError(f"{key} must be a non-empty list of rows, got {value!r:.60}")
    rows = []
    for i, row in enumerate(value):
        if not isinstance(row, list):
            raise SystemFileError(f"{key}[{i}] must be a list of numbers, got {row!r:.60}")
        rows.append(tuple(_number(x, f"{key}[{i}][{j}]") for j, x in enumerate(row)))
    return tuple(rows)


def _interval(value: Any) -> tuple[Fraction, Fraction]:
    if not isinstance(value, list) or len(value) != 2:
        raise SystemFileError(f"rho must be a list [lo, hi], got {value!r:.60}")
    lo, hi = _number(value[0], "rho[0]"), _number(value[1], "rho[1]")
    if hi < lo:
        raise SystemFileError(f"rho must satisfy lo <= hi, got [{format_exact(lo)}, {format_exact(hi)}]")
    return lo, hi


def parse_system(obj: Any, source: str = "system file") -> SystemFile:
    """The system of a decoded JSON object or TOML document (every error names ``source``, the key and the value)."""
    try:
        return _parse(obj, source)
    except SystemFileError as exc:
        text = str(exc)
        raise SystemFileError(text if text.startswith(f"{source}: ") else f"{source}: {text}") from None


def _parse(obj: Any, source: str) -> SystemFile:
    if not isinstance(obj, dict):
        raise SystemFileError(f"{source}: the system must be an object with A0 and A1, got {type(obj).__name__}")
    for key in obj:
        if key not in KEYS:
            raise SystemFileError(f"{source}: unknown key {key!r} (a system file has {', '.join(KEYS)})")
    for key in ("A0", "A1"):
        if key not in obj:
            raise SystemFileError(f"{source}: missing key {key!r} (a system file needs A0 and A1)")
    name = obj.get("name", "")
    if not isinstance(name, str) or isinstance(name, TomlDecimal) or len(name) > 200:
        raise SystemFileError(f"{source}: name must be a string of at most 200 characters, got {name!r:.60}")
    try:
        system = AffineSystem(
            _matrix(obj["A0"], "A0"),
            _matrix(obj["A1"], "A1"),
            states=obj.get("states"),
            name=name,
            scale=_number(obj["scale"], "scale") if "scale" in obj else Fraction(1),
        )
    except SystemDefinitionError as exc:
        raise SystemFileError(f"{source}: {exc}") from None
    return SystemFile(system, _interval(obj["rho"]) if "rho" in obj else None)


def loads_system(text: str, source: str = "system file", toml: bool = False) -> SystemFile:
    """Parse the text of a system file (JSON, or TOML when ``toml``)."""
    try:
        obj = tomllib.loads(text, parse_float=TomlDecimal) if toml else decode(text, source)
    except tomllib.TOMLDecodeError as exc:
        raise SystemFileError(f"{source}: malformed TOML: {exc}") from None
    except CertificateFormatError as exc:
        raise SystemFileError(str(exc)) from None
    except RecursionError:
        raise SystemFileError(f"{source}: nested too deeply") from None
    return parse_system(obj, source)


def load_system(path: str | os.PathLike[str]) -> SystemFile:
    """Read a system file; ``.toml`` files are TOML, anything else JSON.  Errors name the file."""
    p = Path(path)
    text = read_text(path, "system file", SystemFileError, MAX_BYTES)  # a regular file within the cap
    return loads_system(text, str(path), toml=p.suffix.lower() == ".toml")


__all__ = ["KEYS", "SystemFile", "SystemFileError", "load_system", "loads_system", "parse_system"]
