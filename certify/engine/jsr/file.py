"""The input file of ``certify jsr``: a finite matrix set or an affine family, parsed strictly into exact rationals.

Two forms (JSON object; an optional ``meta`` object is informative and ignored)::

    {"matrices": [M1, M2, ...]}
    {"A0": M, "A1": M, "rho": [lo, hi]}        # the family {A0 + rho A1 : rho in [lo, hi]}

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


def _affine(obj: dict[str, Any]) -> MatrixSet:
    for key in ("A0", "A1", "rho"):
        if key not in obj:
            raise JsrInputError(f"missing field {key!r} (an affine family needs A0, A1 and rho)")
    A0, A1 = parse_matrix(obj["A0"], "A0"), parse_matrix(obj["A1"], "A1")
    if len(A0) != len(A1):
        raise JsrInputError(f"A1 is {len(A1)}x{len(A1)} but A0 is {len(A0)}x{len(A0)}")
    rho = obj["rho"]
    if not isinstance(rho, list) or len(rho) != 2:
        raise JsrInputError(f"rho must be a list [lo, hi], got {_shape(rho)}")
    lo, hi = exact_field(rho[0], "rho[0]", JsrInputError), exact_field(rho[1], "rho[1]", JsrInputError)
    if hi < lo:
        raise JsrInputError(f"rho must satisfy lo <= hi, got [{rho[0]}, {rho[1]}]")
    return MatrixSet.affine(A0, A1, lo, hi)


def parse_matrix_set(obj: Any) -> MatrixSet:
    """The matrix set of a decoded input object (either form)."""
    if not isinstance(obj, dict):
        raise JsrInputError(f"the input must be a JSON object, got {type(obj).__name__}")
    known = {"matrices", "A0", "A1", "rho", "meta"}
    for key in obj:
        if key not in known:
            raise JsrInputError(f"unknown field {key!r} (expected 'matrices', or 'A0', 'A1' and 'rho')")
    if "matrices" in obj and any(k in obj for k in ("A0", "A1", "rho")):
        raise JsrInputError("give either 'matrices' or 'A0', 'A1' and 'rho', not both")
    if "matrices" in obj:
        return _matrices(obj)
    if any(k in obj for k in ("A0", "A1", "rho")):
        return _affine(obj)
    raise JsrInputError("missing field 'matrices' (or 'A0', 'A1' and 'rho' for an affine family)")


def loads_matrix_set(text: str, source: str = "input") -> MatrixSet:
    try:
        obj = decode(text, source)
    except CertificateFormatError as exc:
        raise JsrInputError(str(exc)) from None
    return parse_matrix_set(obj)


def load_matrix_set(path: str | os.PathLike[str]) -> MatrixSet:
    """Read and parse an input file; unreadable or malformed files raise JsrInputError."""
    return loads_matrix_set(read_text(path, "matrix file", JsrInputError), str(path))


__all__ = ["JsrInputError", "load_matrix_set", "loads_matrix_set", "parse_matrix", "parse_matrix_set"]
