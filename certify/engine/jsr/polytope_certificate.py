"""The exact-JSR certificate file ``certify.jsr_polytope/1``: data, not a verdict.

It claims JSR{A_1, ..., A_m} = lambda exactly, lambda the unique root of the monic polynomial q in the open
interval (low, high), and holds what proves it (checked only by
:func:`certify.engine.jsr.polytope_check.check_jsr_polytope`):

* ``product``: a word w = (w_1, ..., w_k), Pi = A_{w_k} ... A_{w_1} (the first letter applied first), and
  ``eigenvalue_sign`` s: Pi v_0 = s lambda^k v_0 for the vertex v_0 (a nonzero eigenvector), so
  rho(Pi) >= lambda^k and JSR >= rho(Pi)^(1/k) >= lambda;
* ``vertices`` v_0, ..., v_{N-1} (entries in Q(lambda)), ``basis`` (n of them spanning R^n) and
  ``coefficients``: for every matrix i and vertex j the terms [k, c_ijk] with
  A_i v_j = lambda sum_k c_ijk v_k and sum_k |c_ijk| <= 1, so the polytope norm of absco(V) proves JSR <= lambda
  (:mod:`certify.engine.polytope.norm`).

Schema (JSON)::

    {"schema": "certify.jsr_polytope/1",
     "matrices": [[["-1", "-1"], ["-4", "0"]], [["3", "3"], ["-2", "1"]]],
     "value": {"polynomial": ["-36", "0", "-13", "0", "1"], "interval": ["3.9173", "3.9174"]},
     "product": [0, 1], "eigenvalue_sign": -1,
     "vertices": [[["1", "0", "0", "0"], ["a", "b", "c", "d"]], ...],
     "basis": [0, 1],
     "coefficients": [[[[0, ["1", "0", "0", "0"]]], ...], ...],
     "claim": "...", "sha256": "...", "meta": {...}}

An element of Q(lambda) is the list of its d = deg q rational coefficients, constant first (the polynomial
e(x) with value e(lambda)); q is listed constant first and must be monic.  Numbers are exact rational strings
or bare JSON numbers read exactly, strictly decoded (:func:`certify.engine.certificate.decode`: no duplicate
keys, no NaN, at most :data:`certify.numbers.MAX_DIGITS` digits each); unknown top-level keys and any
shape or size defect are malformed.  :meth:`JsrPolytopeCertificate.sha256` covers the mathematical content
(everything but ``meta`` and ``sha256``).
"""

from __future__ import annotations

import json
import os
from collections.abc import Mapping
from dataclasses import dataclass, field
from fractions import Fraction
from pathlib import Path
from typing import Any

from certify.atomic import atomic_write_text
from certify.engine.certificate import ContentHashed, _exact_field, _plain_numbers, decode, reject_unknown_fields
from certify.engine.linalg import ExactMatrix
from certify.engine.polytope.algebraic import MAX_DEGREE, RealAlgebraic
from certify.engine.polytope.field import Element, Vector
from certify.engine.polytope.norm import Coefficients
from certify.errors import CertificateFormatError
from certify.numbers import format_exact

SCHEMA = "certify.jsr_polytope/1"
MAX_DIMENSION = 16
MAX_MATRICES = 64
MAX_VERTICES = 4096
MAX_PRODUCT = 256
#: bound on the field elements a file may hold (vertices and coefficients together)
MAX_ELEMENTS = 1_000_000
CLAIM = (
    "JSR{A_1, ..., A_m} = lambda, the unique root of the polynomial in the interval: rho(product) >= lambda^k "
    "(product v_0 = sign lambda^k v_0, v_0 != 0) gives JSR >= lambda; A_i v_j = lambda sum_k c_ijk v_k with "
    "sum_k |c_ijk| <= 1 for every matrix and vertex, the vertices spanning R^n, gives a norm with |A_i x| <= "
    "lambda |x|, hence JSR <= lambda. The bound holds for every product of matrices of the convex hull of the set."
)
REQUIRED = ("schema", "matrices", "value", "product", "eigenvalue_sign", "vertices", "basis", "coefficients")
#: every top-level field a file may hold (certify.engine.certificate.reject_unknown_fields)
FIELDS = REQUIRED + ("claim", "sha256", "meta")


def _list(value: Any, where: str, low: int, high: int) -> list[Any]:
    if not isinstance(value, (list, tuple)) or not low <= len(value) <= high:
        found = f"a list of {len(value)}" if isinstance(value, (list, tuple)) else type(value).__name__
        raise CertificateFormatError(f"{where} must be a list of {low} to {high} entries, got {found}")
    return list(value)


def _integer(value: Any, where: str, low: int, high: int) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, Fraction)) or Fraction(value).denominator != 1:
        raise CertificateFormatError(f"{where} must be an integer, got {value!r}")
    if not low <= int(value) <= high:
        raise CertificateFormatError(f"{where} must be in [{low}, {high}], got {int(value)}")
    return int(value)


def _matrix(value: Any, where: str, n: int) -> ExactMatrix:
    rows = _list(value, where, n, n)
    return tuple(
        tuple(_exact_field(x, f"{where}[{r}][{c}]") for c, x in enumerate(_list(row, f"{where}[{r}]", n, n)))
        for r, row in enumerate(rows)
    )


def _element(value: Any, where: str, d: int) -> Element:
    return tuple(_exact_field(x, f"{where}[{t}]") for t, x in enumerate(_list(value, where, d, d)))


def _terms(value: Any, where: str, d: int, vertices: int) -> tuple[Any, ...]:
    out = []
    for t, term in enumerate(_list(value, where, 0, vertices)):
        pair = _list(term, f"{where}[{t}]", 2, 2)
        out.append((_integer(pair[0], f"{where}[{t}][0]", 0, vertices - 1), _element(pair[1], f"{where}[{t}][1]", d)))
    return tuple(out)


def _text(e: Element) -> list[str]:
    return [format_exact(c) for c in e]


@dataclass(frozen=True)
class JsrPolytopeCertificate(ContentHashed):
    """An exact candidate proof of JSR = lambda (module docstring); ``root`` is lambda as (q, interval)."""

    matrices: tuple[ExactMatrix, ...]
    root: RealAlgebraic
    product: tuple[int, ...]
    eigenvalue_sign: int
    vertices: tuple[Vector, ...]
    basis: tuple[int, ...]
    coefficients: Coefficients
    meta: Mapping[str, Any] = field(default_factory=dict, compare=False, hash=False)
    stored_sha256: str | None = field(default=None, compare=False, hash=False)

    def __post_init__(self) -> None:
        """Every shape and size is checked here, for files and hand-built objects alike (CertificateFormatError)."""

        def set_(name: str, value: Any) -> None:
            object.__setattr__(self, name, value)

        mats = _list(self.matrices, "matrices", 1, MAX_MATRICES)
        first = mats[0]
        n = len(first) if isinstance(first, (list, tuple)) else 0
        if not 1 <= n <= MAX_DIMENSION:
            raise CertificateFormatError(f"matrices must be n x n with 1 <= n <= {MAX_DIMENSION}")
        set_("matrices", tuple(_matrix(A, f"matrices[{i}]", n) for i, A in enumerate(mats)))
        if not isinstance(self.root, RealAlgebraic):
            raise CertificateFormatError(f"the value must be a RealAlgebraic, got {type(self.root).__name__}")
        set_("root", _value({"polynomial": list(self.root.polynomial), "interval": [self.root.low, self.root.high]}))
        set_("product", _product(self.product, len(mats)))
        sign = _integer(self.eigenvalue_sign, "eigenvalue_sign", -1, 1)
        if sign == 0:
            raise CertificateFormatError("eigenvalue_sign must be 1 or -1, got 0")
        set_("eigenvalue_sign", sign)
        d = self.root.degree
        set_("vertices", _vertices(self.vertices, n, d))
        count = len(self.vertices)
        set_(
            "basis",
            tuple(_integer(k, f"basis[{t}]", 0, count - 1) for t, k in enumerate(_list(self.basis, "basis", n, n))),
        )
        set_("coefficients", _coefficients(self.coefficients, len(mats), count, d))
        set_("meta", dict(self.meta))

    @property
    def dimension(self) -> int:
        return len(self.matrices[0])

    @property
    def degree(self) -> int:
        return self.root.degree

    def core(self) -> dict[str, Any]:
        """The mathematical content: what the hash covers and the checker reads."""
        return {
            "schema": SCHEMA,
            "matrices": [[[format_exact(x) for x in row] for row in A] for A in self.matrices],
            "value": {
                "polynomial": [format_exact(c) for c in self.root.polynomial],
                "interval": [format_exact(self.root.low), format_exact(self.root.high)],
            },
            "product": list(self.product),
            "eigenvalue_sign": self.eigenvalue_sign,
            "vertices": [[_text(e) for e in v] for v in self.vertices],
            "basis": list(self.basis),
            "coefficients": [[[[k, _text(c)] for k, c in terms] for terms in row] for row in self.coefficients],
            "claim": CLAIM,
        }

    @property
    def sha256_matches(self) -> bool | None:
        """Does the stored ``sha256`` match the content (None: none stored)?  Reported, never part of the verdict."""
        return None if self.stored_sha256 is None else self.stored_sha256 == self.sha256()

    def dump(self, path: str | os.PathLike[str], force: bool = False, flag: str = "certificate") -> None:
        """Write the certificate atomically (nothing half-written); an existing file is replaced only if certify
        wrote it or with ``force`` (:func:`certify.atomic.check_output_file`)."""
        atomic_write_text(path, json.dumps(self.to_json(), indent=1) + "\n", flag=flag, force=force)

    def __repr__(self) -> str:
        return (
            f"<JsrPolytopeCertificate {len(self.matrices)} matrices {self.dimension}x{self.dimension}, "
            f"degree {self.degree}, {len(self.vertices)} vertices, sha256 {self.sha256()[:12]}>"
        )


def _value(obj: Any) -> RealAlgebraic:
    if not isinstance(obj, dict) or set(obj) != {"polynomial", "interval"}:
        raise CertificateFormatError("value must be an object with exactly 'polynomial' and 'interval'")
    q = tuple(
        _exact_field(c, f"value.polynomial[{t}]")
        for t, c in enumerate(_list(obj["polynomial"], "value.polynomial", 2, MAX_DEGREE + 1))
    )
    if q[-1] != 1:
        raise CertificateFormatError(f"value.polynomial must be monic (last coefficient 1), got {format_exact(q[-1])}")
    low, high = (
        _exact_field(x, f"value.interval[{t}]") for t, x in enumerate(_list(obj["interval"], "value.interval", 2, 2))
    )
    return RealAlgebraic(q, low, high)


def _vertices(value: Any, n: int, d: int) -> tuple[Vector, ...]:
    rows = _list(value, "vertices", 1, MAX_VERTICES)
    if len(rows) * n * d > MAX_ELEMENTS:
        raise CertificateFormatError(f"vertices hold more than {MAX_ELEMENTS} numbers")
    return tuple(
        tuple(_element(e, f"vertices[{j}][{r}]", d) for r, e in enumerate(_list(v, f"vertices[{j}]", n, n)))
        for j, v in enumerate(rows)
    )


def _coefficients(value: Any, m: int, vertices: int, d: int) -> Coefficients:
    rows = _list(value, "coefficients", m, m)
    out = []
    for i, row in enumerate(rows):
        cells = _list(row, f"coefficients[{i}]", vertices, vertices)
        out.append(tuple(_terms(t, f"coefficients[{i}][{j}]", d, vertices) for j, t in enumerate(cells)))
    if sum(len(t) for row in out for t in row) * d > MAX_ELEMENTS:
        raise CertificateFormatError(f"coefficients hold more than {MAX_ELEMENTS} numbers")
    return tuple(out)


def _product(value: Any, m: int) -> tuple[int, ...]:
    return tuple(_integer(x, f"product[{t}]", 0, m - 1) for t, x in enumerate(_list(value, "product", 1, MAX_PRODUCT)))


def from_json(obj: Any) -> JsrPolytopeCertificate:
    """Parse a strictly decoded JSON object; any defect raises CertificateFormatError with one line."""
    if not isinstance(obj, dict):
        raise CertificateFormatError(f"a certificate must be a JSON object, got {type(obj).__name__}")
    reject_unknown_fields(obj, FIELDS, SCHEMA)
    for key in REQUIRED:
        if key not in obj:
            raise CertificateFormatError(f"missing field {key!r}")
    if obj["schema"] != SCHEMA:
        raise CertificateFormatError(f"schema must be {SCHEMA!r}, got {obj['schema']!r}")
    if "claim" in obj and obj["claim"] != CLAIM:
        raise CertificateFormatError("claim must be the fixed statement of this kind (a file may not claim more)")
    meta = obj.get("meta", {})
    if not isinstance(meta, dict):
        raise CertificateFormatError("meta must be an object")
    stored = obj.get("sha256")
    if stored is not None and not isinstance(stored, str):
        raise CertificateFormatError(f"sha256 must be a hex string, got {stored!r}")
    return JsrPolytopeCertificate(
        obj["matrices"],
        _value(obj["value"]),
        obj["product"],
        obj["eigenvalue_sign"],
        obj["vertices"],
        obj["basis"],
        obj["coefficients"],
        meta,
        stored,
    )


def from_decoded(obj: Any) -> JsrPolytopeCertificate:
    """A certificate from :func:`certify.engine.certificate.decode` output (meta numbers become plain numbers)."""
    if isinstance(obj, dict) and isinstance(obj.get("meta"), dict):
        obj = {**obj, "meta": _plain_numbers(obj["meta"])}
    return from_json(obj)


def loads(text: str, source: str = "certificate") -> JsrPolytopeCertificate:
    return from_decoded(decode(text, source))


def load(path: str | os.PathLike[str]) -> JsrPolytopeCertificate:
    """Read and parse a ``certify.jsr_polytope/1`` file; unreadable or malformed files raise CertificateFormatError."""
    try:
        text = Path(path).read_text(encoding="utf-8")
    except OSError as exc:
        raise CertificateFormatError(f"cannot read {path}: {exc.strerror or exc}") from None
    except UnicodeDecodeError:
        raise CertificateFormatError(f"{path} is not UTF-8 text") from None
    return loads(text, str(path))


__all__ = ["CLAIM", "SCHEMA", "JsrPolytopeCertificate", "from_decoded", "from_json", "load", "loads"]
