"""The input file of ``certify jsr``: a finite matrix set or an affine family, parsed strictly into exact rationals.

Two forms (JSON object; an optional ``meta`` object is informative and ignored)::

    {"matrices": [M1, M2, ...]}
    {"A0": M, "A1": M, "rho": [lo, hi]}        # the family {A0 + rho A1 : rho in [lo, hi]}

The second is a system file (:mod:`certify.engine.system_file`, JSON or ``.toml``, with its optional
``states``, ``name`` and ``scale``) whose ``rho`` is required here: the same file ``certify interval --system``
reads.

Each M is a non-empty square list of rows; every entry is a decimal or rational string ("0.5",
"1/3", "1e-4") or a JSON number, read exactly from its text by the strict decoder of certificate
files (:func:`certify.engine.certificate.decode`: no duplicate keys, no NaN/Infinity, the size caps
of :data:`certify.numbers.MAX_DIGITS`).  Any defect raises :class:`JsrInputError` with one line
naming the field and the value (the CLI exits 2).
"""

from __future__ import annotations

import os
from typing import Any

from certify.engine.certificate import decode
from certify.engine.exact_fields import exact_field
from certify.engine.jsr.matrix_set import MAX_DIMENSION, MAX_MATRICES, MatrixSet
from certify.engine.linalg import ExactMatrix
from certify.engine.system_file import KEYS as SYSTEM_KEYS
from certify.engine.system_file import SystemFile, SystemFileError, load_system, parse_system
from certify.errors import CertificateFormatError, CertifyError
from certify.input_files import read_text


class JsrInputError(CertifyError):
    """A ``certify jsr`` input file is malformed (the message names the field and the value)."""


def _shape(value: Any) -> str:
    return f"a list of {len(value)}" if isinstance(value, list) else type(value).__name__


def parse_matrix(value: Any, where: str) -> ExactMatrix:
    """A non-empty square matrix of exact entries, named ``where`` in errors."""
    if not isinstance(value, list) or not value:
        raise JsrInputError(f"{where} must be a non-empty list of rows, got {_shape(value)}")
    n = len(value)
    if n > MAX_DIMENSION:
        raise JsrInputError(f"{where} has {n} rows; at most {MAX_DIMENSION} are supported")
    rows = []
    for i, row in enumerate(value):
        if not isinstance(row, list) or len(row) != n:
            raise JsrInputError(f"{where} must be square ({n}x{n}): row {i} is {_shape(row)}")
        rows.append(tuple(exact_field(x, f"{where}[{i}][{j}]", JsrInputError) for j, x in enumerate(row)))
    return tuple(rows)


def _matrices(obj: dict[str, Any]) -> MatrixSet:
    mats = obj["matrices"]
    if not isinstance(mats, list) or not mats:
        raise JsrInputError(f"matrices must be a non-empty list of matrices, got {_shape(mats)}")
    if len(mats) > MAX_MATRICES:
        raise JsrInputError(f"matrices has {len(mats)} entries; at most {MAX_MATRICES} are supported")
    parsed = [parse_matrix(M, f"matrices[{k}]") for k, M in enumerate(mats)]
    for k, M in enumerate(parsed):
        if len(M) != len(parsed[0]):
            raise JsrInputError(
                f"matrices[{k}] is {len(M)}x{len(M)} but matrices[0] is {len(parsed[0])}x{len(parsed[0])}"
            )
    return MatrixSet(tuple(parsed))


def _affine(obj: dict[str, Any], source: str) -> MatrixSet:
    try:
        return _vertices(parse_system(obj, source))
    except SystemFileError as exc:
        raise JsrInputError(str(exc)) from None


def _vertices(system_file: SystemFile) -> MatrixSet:
    """The vertex set {A(lo), A(hi)} of a system file, which must give rho here."""
    if system_file.rho is None:
        raise JsrInputError("missing field 'rho' (an affine family needs A0, A1 and rho)")
    system = system_file.system
    return MatrixSet.affine(system.A0, system.A1, *system_file.rho)


def parse_matrix_set(obj: Any, source: str = "input") -> MatrixSet:
    """The matrix set of a decoded input object (either form)."""
    if not isinstance(obj, dict):
        raise JsrInputError(f"the input must be a JSON object, got {type(obj).__name__}")
    known = {"matrices", "meta", *SYSTEM_KEYS}
    for key in obj:
        if key not in known:
            raise JsrInputError(f"unknown field {key!r} (expected 'matrices', or 'A0', 'A1' and 'rho')")
    family_keys = [k for k in SYSTEM_KEYS if k != "meta" and k in obj]
    if "matrices" in obj and family_keys:
        raise JsrInputError(f"give either 'matrices' or a system (A0, A1, rho), not both: {family_keys[0]!r} is given")
    if "matrices" in obj:
        return _matrices(obj)
    if any(k in obj for k in ("A0", "A1", "rho")):
        return _affine(obj, source)
    raise JsrInputError("missing field 'matrices' (or 'A0', 'A1' and 'rho' for an affine family)")


def loads_matrix_set(text: str, source: str = "input") -> MatrixSet:
    try:
        obj = decode(text, source)
    except CertificateFormatError as exc:
        raise JsrInputError(str(exc)) from None
    return parse_matrix_set(obj, source)


def load_matrix_set(path: str | os.PathLike[str]) -> MatrixSet:
    """Read and parse an input file (``.toml``: a system file); unreadable or malformed files raise JsrInputError."""
    if str(path).lower().endswith(".toml"):
        try:
            return _vertices(load_system(path))
        except SystemFileError as exc:
            raise JsrInputError(str(exc)) from None
    return loads_matrix_set(read_text(path, "matrix file", JsrInputError), str(path))


__all__ = ["JsrInputError", "load_matrix_set", "loads_matrix_set", "parse_matrix", "parse_matrix_set"]
