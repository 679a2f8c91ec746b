"""The polynomial certificate file: an exact SOS Lyapunov function for a joint spectral radius bound.

A :class:`PolynomialCertificate` is *data*, not a verdict (only
:func:`certify.engine.sos.check.check_polynomial_certificate` decides).  It holds

* the vertex matrices: either the paper's system (k1, k2, Tc) and an interval
  [rho_L, rho_U] -- the vertices are A_d(rho_L), A_d(rho_U) of (Ad) --, or an affine
  ``family`` {A0, A1} (A(rho) = A0 + rho A1, any n up to :data:`MAX_DIMENSION`) and an
  interval -- the vertices are A(rho_L), A(rho_U) --, or a list of rational n x n ``matrices``;
* the coordinates y = R S x (``coordinates.scaling`` S: the integer matrix of
  (lmi)'s Tc-scaled coordinates, or I; ``coordinates.balancing`` R: dyadic);
* the form degree 2d, the monomial basis z (every exponent tuple of degree d),
  V(y) = z(y)^T Q z(y), and one Gram matrix S_i per vertex with
  z^T S_i z = (gamma^(2d) V(y) - V(A~_i y)) / scale,  A~_i = (R S) A_i (R S)^{-1};
* ``gamma`` (JSR bound claimed, 1 for stability) and ``scale`` (Tc for the system:
  the Tc-scaled decrease, so S_i and its margins are O(1) for every Tc);
* ``coverage``: what the certificate covers and why (derived from the mode, fixed
  text; a file claiming another coverage is malformed).

Coverage: V is a polynomial, not a convex function, so nothing here is extended
to the interior of [rho_L, rho_U] by convexity of V.  The interior is covered by
the vertex-JSR argument: A_d is affine in rho (Ad), so A_d(rho) for rho in the
interval is a convex combination of the two vertex matrices, and the joint
spectral radius of the convex hull of a finite set equals that of the set.

Schema ``certify.polynomial/1`` (JSON)::

    {"schema": "certify.polynomial/1",
     "system": {"k1": "10", "k2": "100", "Tc": "1/10000"}, "rho": ["1/10", "90"],   # or "matrices": [...]
                                                  # or "family": {"A0": [...], "A1": [...]}, "rho": [...]
     "coordinates": {"scaling": [[1,0,0],[0,1,0],[0,1,-1]], "balancing": [[...]]},
     "degree": 6, "basis": [[3,0,0], [2,1,0], ...],
     "gamma": "1", "scale": "1/10000",
     "Q": [[...]], "S": [[[...]], [[...]]],
     "coverage": "...", "meta": {...}}

Numbers follow ``certify.certificate/1``: exact rational strings (or bare JSON
numbers read exactly), strict decoding (:func:`certify.engine.certificate.decode`:
no duplicate keys, no NaN), at most :data:`certify.numbers.MAX_DIGITS` digits;
a top-level key outside :data:`FIELDS` is malformed (:func:`certify.engine.certificate.reject_unknown_fields`,
the rule of every kind).  :meth:`PolynomialCertificate.sha256`
covers the mathematical content (everything but ``meta``).
"""

from __future__ import annotations

import json
import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any

from certify.atomic import atomic_write_text
from certify.engine.affine import AffineSystem
from certify.engine.certificate import (
    ContentHashed,
    _exact_field,
    _plain_numbers,
    decode,
    family_json,
    read_certificate_text,
    read_family,
    reject_unknown_fields,
)
from certify.engine.family import rho_interval
from certify.engine.linalg import ExactMatrix, matmul
from certify.engine.sos.coordinates import inverse as exact_inverse
from certify.engine.sos.coordinates import transform
from certify.engine.sos.polynomial import Exponent
from certify.engine.system import SampledSystem
from certify.errors import CertificateFormatError, CertifyError
from certify.numbers import format_exact

SCHEMA = "certify.polynomial/1"
#: size caps: a file may not make the checker build huge exact objects
MAX_DIMENSION = 12
MAX_DEGREE = 16
MAX_GRAM_SIZE = 400
MAX_MATRICES = 32
FIELDS = {
    "schema",
    "system",
    "family",
    "rho",
    "matrices",
    "coordinates",
    "degree",
    "basis",
    "gamma",
    "scale",
    "Q",
    "S",
    "coverage",
    "sha256",
    "meta",
}

SYSTEM_COVERAGE = (
    "every sequence rho_k in [rho_L, rho_U]: A_d(rho) is affine in rho (eq. Ad), so every A_d(rho_k) is a convex "
    "combination of the vertex matrices A_d(rho_L) and A_d(rho_U); the joint spectral radius of the convex hull of "
    "a finite set equals that of the set, and V proves JSR{A_d(rho_L), A_d(rho_U)} < gamma <= 1, so every such "
    "sequence is uniformly exponentially stable. V is a polynomial, not a convex function: the interior of the "
    "interval is covered by this vertex-JSR argument, not by convexity of V (V itself is only proved to decrease "
    "at the two vertices)."
)
FAMILY_COVERAGE = (
    "every sequence rho_k in [rho_L, rho_U]: A(rho) = A0 + rho A1 is affine in rho, so every A(rho_k) is a convex "
    "combination of the vertex matrices A(rho_L) and A(rho_U); the joint spectral radius of the convex hull of "
    "a finite set equals that of the set, and V proves JSR{A(rho_L), A(rho_U)} < gamma <= 1, so every such "
    "sequence is uniformly exponentially stable. V is a polynomial, not a convex function: the interior of the "
    "interval is covered by this vertex-JSR argument, not by convexity of V (V itself is only proved to decrease "
    "at the two vertices)."
)

MATRICES_COVERAGE = (
    "every product of the listed matrices and of matrices in their convex hull: V proves JSR{A_1, ..., A_m} < gamma, "
    "and the joint spectral radius of the convex hull of a finite set equals that of the set. V is a polynomial, not "
    "a convex function: the convex hull is covered by this vertex-JSR argument, not by convexity of V."
)


def _integer(value: Any, where: str, low: int, high: int) -> int:
    """A JSON integer (the strict decoder hands integers over as Fractions) in [low, high]."""
    if isinstance(value, bool) or not isinstance(value, (int, Fraction)) or Fraction(value).denominator != 1:
        raise CertificateFormatError(f"{where} must be an integer, got {value!r}")
    if not low <= int(value) <= high:
        raise CertificateFormatError(f"{where} must be in [{low}, {high}], got {int(value)}")
    return int(value)


def _matrix(value: Any, where: str, rows: int, cols: int | None = None, symmetric: bool = False) -> ExactMatrix:
    cols = rows if cols is None else cols
    if not isinstance(value, (list, tuple)) or len(value) != rows:
        found = len(value) if isinstance(value, (list, tuple)) else type(value).__name__
        raise CertificateFormatError(f"{where} must have {rows} rows, found {found}")
    out = []
    for i, row in enumerate(value):
        if not isinstance(row, (list, tuple)) or len(row) != cols:
            found = len(row) if isinstance(row, (list, tuple)) else type(row).__name__
            raise CertificateFormatError(f"{where} row {i} must have {cols} entries, found {found}")
        out.append(tuple(_exact_field(x, f"{where}[{i}][{j}]") for j, x in enumerate(row)))
    if symmetric:
        for i in range(rows):
            for j in range(i):
                if out[i][j] != out[j][i]:
                    raise CertificateFormatError(f"{where} must be symmetric: {where}[{i}][{j}] != {where}[{j}][{i}]")
    return tuple(out)


def _basis(value: Any, n: int) -> tuple[Exponent, ...]:
    if not isinstance(value, (list, tuple)) or not 1 <= len(value) <= MAX_GRAM_SIZE:
        raise CertificateFormatError(f"basis must be a list of 1 to {MAX_GRAM_SIZE} exponent tuples")
    out = []
    for k, e in enumerate(value):
        if not isinstance(e, (list, tuple)) or len(e) != n:
            raise CertificateFormatError(f"basis[{k}] must be an exponent tuple of length {n}")
        out.append(tuple(_integer(x, f"basis[{k}][{i}]", 0, MAX_DEGREE) for i, x in enumerate(e)))
    return tuple(out)


def _positive(value: Any, where: str) -> Fraction:
    x = _exact_field(value, where)
    if x <= 0:
        raise CertificateFormatError(f"{where} must be > 0, got {format_exact(x)}")
    return x


def _text(M: Sequence[Sequence[Fraction]]) -> list[list[str]]:
    return [[format_exact(Fraction(x)) for x in row] for row in M]


@dataclass(frozen=True)
class PolynomialCertificate(ContentHashed):
    """An exact candidate SOS certificate of JSR{A_i} < gamma (see the module docstring for the fields)."""

    degree: int
    basis: tuple[Exponent, ...]
    Q: ExactMatrix
    S: tuple[ExactMatrix, ...]
    scaling: ExactMatrix
    balancing: ExactMatrix
    system: SampledSystem | AffineSystem | None = None
    rho: tuple[Fraction, Fraction] | None = None
    matrices: tuple[ExactMatrix, ...] | None = None
    gamma: Fraction = Fraction(1)
    scale: Fraction = Fraction(1)
    meta: Mapping[str, Any] = field(default_factory=dict, compare=False, hash=False)
    stored_sha256: str | None = field(default=None, compare=False, hash=False)  # the "sha256" of a loaded file

    def __post_init__(self) -> None:
        n = self._validate_vertices()

        def setattr_(name: str, value: Any) -> None:
            object.__setattr__(self, name, value)

        setattr_("degree", _integer(self.degree, "degree", 2, MAX_DEGREE))
        if self.degree % 2:
            raise CertificateFormatError(f"degree must be even (V = z^T Q z has degree 2d), got {self.degree}")
        setattr_("scaling", _matrix(self.scaling, "coordinates.scaling", n))
        setattr_("balancing", _matrix(self.balancing, "coordinates.balancing", n))
        setattr_("basis", _basis(self.basis, n))
        size = len(self.basis)
        setattr_("Q", _matrix(self.Q, "Q", size, symmetric=True))
        if not isinstance(self.S, (list, tuple)) or len(self.S) != self.vertex_count:
            raise CertificateFormatError(f"S must list one Gram matrix per vertex matrix ({self.vertex_count})")
        setattr_("S", tuple(_matrix(G, f"S[{i}]", size, symmetric=True) for i, G in enumerate(self.S)))
        setattr_("gamma", _positive(self.gamma, "gamma"))
        setattr_("scale", _positive(self.scale, "scale"))
        setattr_("meta", dict(self.meta))

    def _validate_vertices(self) -> int:
        """Exactly one of (system, rho) and matrices; returns the state dimension n."""
        if (self.system is None) == (self.matrices is None):
            raise CertificateFormatError("a polynomial certificate holds either 'system' with 'rho' or 'matrices'")
        if self.system is not None:
            if not isinstance(self.system, (SampledSystem, AffineSystem)):
                raise CertificateFormatError(
                    f"system must be a SampledSystem or an AffineSystem, got {type(self.system).__name__}"
                )
            if self.system.n > MAX_DIMENSION:
                raise CertificateFormatError(f"family has {self.system.n} states; at most {MAX_DIMENSION} here")
            if not isinstance(self.rho, (tuple, list)) or len(self.rho) != 2:
                raise CertificateFormatError(f"rho must be a pair [rho_L, rho_U], got {self.rho!r}")
            try:
                object.__setattr__(self, "rho", rho_interval(self.system, self.rho[0], self.rho[1], "rho"))
            except CertifyError as exc:
                raise CertificateFormatError(str(exc)) from None
            return self.system.n
        if self.rho is not None:
            raise CertificateFormatError("rho belongs to a system certificate, not to one over 'matrices'")
        if not isinstance(self.matrices, (list, tuple)) or not 1 <= len(self.matrices) <= MAX_MATRICES:
            raise CertificateFormatError(f"matrices must be a list of 1 to {MAX_MATRICES} square matrices")
        first = self.matrices[0]
        n = len(first) if isinstance(first, (list, tuple)) else 0
        if not 1 <= n <= MAX_DIMENSION:
            raise CertificateFormatError(f"matrices must be n x n with 1 <= n <= {MAX_DIMENSION}")
        object.__setattr__(
            self, "matrices", tuple(_matrix(A, f"matrices[{i}]", n) for i, A in enumerate(self.matrices))
        )
        return n

    # derived ---------------------------------------------------------------
    @property
    def dimension(self) -> int:
        return len(self.scaling)

    @property
    def vertex_count(self) -> int:
        return 2 if self.system is not None else len(self._stored())

    @property
    def coverage(self) -> str:
        if isinstance(self.system, AffineSystem):
            return FAMILY_COVERAGE
        return SYSTEM_COVERAGE if self.system is not None else MATRICES_COVERAGE

    def vertex_matrices(self) -> tuple[ExactMatrix, ...]:
        """The exact vertex matrices in x: A_d(rho_L), A_d(rho_U) of (Ad), or the stored matrices."""
        if self.system is not None:
            return tuple(self.system.A_exact(r) for r in self._interval())
        return self._stored()

    def _stored(self) -> tuple[ExactMatrix, ...]:
        """``matrices`` of a certificate without a system (``__post_init__`` requires one of the two)."""
        if self.matrices is None:
            raise AssertionError("a polynomial certificate holds matrices or a system")
        return self.matrices

    def _interval(self) -> tuple[Fraction, Fraction]:
        """``rho`` of a system certificate (``__post_init__`` requires it with a system)."""
        if self.rho is None:
            raise AssertionError("a system certificate holds its interval")
        return self.rho

    def coordinates(self) -> tuple[ExactMatrix, ExactMatrix | None]:
        """(T, T^{-1}) with T = R S (T^{-1} None if T is singular)."""
        T = matmul(self.balancing, self.scaling)
        return T, exact_inverse(T)

    def transformed_matrices(self) -> tuple[ExactMatrix, ...] | None:
        """A~_i = T A_i T^{-1}, exactly (None if T is singular)."""
        T, T_inverse = self.coordinates()
        if T_inverse is None:
            return None
        return tuple(transform(T, T_inverse, A) for A in self.vertex_matrices())

    # JSON ----------------------------------------------------------------
    def core(self) -> dict[str, Any]:
        """The mathematical content: what the hash covers and the checker reads (plus the fixed coverage)."""
        out: dict[str, Any] = {"schema": SCHEMA}
        if isinstance(self.system, AffineSystem):
            out["family"] = family_json(self.system)
            out["rho"] = [format_exact(r) for r in self._interval()]
        elif self.system is not None:
            out["system"] = self.system.as_dict()
            out["rho"] = [format_exact(r) for r in self._interval()]
        else:
            out["matrices"] = [_text(A) for A in self._stored()]
        out.update(
            {
                "coordinates": {"scaling": _text(self.scaling), "balancing": _text(self.balancing)},
                "degree": self.degree,
                "basis": [list(e) for e in self.basis],
                "gamma": format_exact(self.gamma),
                "scale": format_exact(self.scale),
                "Q": _text(self.Q),
                "S": [_text(G) for G in self.S],
                "coverage": self.coverage,
            }
        )
        return out

    @classmethod
    def from_json(cls, obj: Any) -> PolynomialCertificate:
        """Parse a decoded JSON object; any defect raises CertificateFormatError with one line."""
        if not isinstance(obj, dict):
            raise CertificateFormatError(f"a polynomial certificate must be a JSON object, got {type(obj).__name__}")
        reject_unknown_fields(obj, FIELDS, SCHEMA)
        for key in ("schema", "coordinates", "degree", "basis", "scale", "Q", "S"):
            if key not in obj:
                raise CertificateFormatError(f"missing field {key!r}")
        if obj["schema"] != SCHEMA:
            raise CertificateFormatError(f"schema must be {SCHEMA!r}, got {obj['schema']!r}")
        coordinates = obj["coordinates"]
        if not isinstance(coordinates, dict) or set(coordinates) != {"scaling", "balancing"}:
            raise CertificateFormatError("coordinates must be an object with exactly 'scaling' and 'balancing'")
        meta = obj.get("meta", {})
        if not isinstance(meta, dict):
            raise CertificateFormatError("meta must be an object")
        if "system" in obj and "family" in obj:
            raise CertificateFormatError("a polynomial certificate holds either 'system' or 'family', not both")
        system = _system(obj["system"]) if "system" in obj else read_family(obj["family"]) if "family" in obj else None
        cert = cls(
            degree=obj["degree"],
            basis=obj["basis"],
            Q=obj["Q"],
            S=obj["S"],
            scaling=coordinates["scaling"],
            balancing=coordinates["balancing"],
            system=system,
            rho=_rho(obj.get("rho")) if system is not None else obj.get("rho"),
            matrices=obj.get("matrices"),
            gamma=obj.get("gamma", Fraction(1)),
            scale=obj["scale"],
            meta=meta,
        )
        if "coverage" in obj and obj["coverage"] != cert.coverage:
            raise CertificateFormatError("coverage must be the fixed statement of its mode (a file may not claim more)")
        stored = obj.get("sha256")
        if stored is not None and not isinstance(stored, str):
            raise CertificateFormatError(f"sha256 must be a hex string, got {stored!r}")
        object.__setattr__(cert, "stored_sha256", stored)
        return cert

    def dump(self, path: str | os.PathLike[str], force: bool = False, flag: str = "certificate") -> None:
        """Write the certificate atomically (nothing half-written); an existing file is replaced only if certify
        wrote it (its schema is certify's) or with ``force`` (:func:`certify.atomic.check_output_file`)."""
        atomic_write_text(path, json.dumps(self.to_json(), indent=1) + "\n", flag=flag, force=force)


def _system(value: Any) -> SampledSystem:
    if not isinstance(value, dict) or set(value) != {"k1", "k2", "Tc"}:
        raise CertificateFormatError("system must be an object with exactly k1, k2, Tc")
    exact = {key: _exact_field(value[key], f"system.{key}") for key in ("k1", "k2", "Tc")}
    try:
        return SampledSystem(exact["k1"], exact["k2"], exact["Tc"])
    except CertifyError as exc:
        raise CertificateFormatError(f"system: {exc}") from None


def _rho(value: Any) -> tuple[Fraction, Fraction]:
    if not isinstance(value, list) or len(value) != 2:
        raise CertificateFormatError(f"rho must be a list [rho_L, rho_U], got {value!r}")
    return _exact_field(value[0], "rho[0]"), _exact_field(value[1], "rho[1]")


def loads(text: str, source: str = "polynomial certificate") -> PolynomialCertificate:
    """Parse certificate text with the strict decoder of ``certify.certificate/1``."""
    return from_decoded(decode(text, source))


def from_decoded(obj: Any) -> PolynomialCertificate:
    """A certificate from a strictly decoded JSON object; meta numbers become plain numbers."""
    if isinstance(obj, dict) and isinstance(obj.get("meta"), dict):
        obj["meta"] = _plain_numbers(obj["meta"])
    return PolynomialCertificate.from_json(obj)


def load(path: str | os.PathLike[str]) -> PolynomialCertificate:
    """Read and parse a polynomial certificate file; unreadable or malformed files raise CertificateFormatError."""
    text = read_certificate_text(path)
    return loads(text, str(path))


def dump(cert: PolynomialCertificate, path: str | os.PathLike[str], force: bool = False) -> None:
    cert.dump(path, force=force)


__all__ = [
    "SCHEMA",
    "SYSTEM_COVERAGE",
    "FAMILY_COVERAGE",
    "MATRICES_COVERAGE",
    "MAX_DIMENSION",
    "MAX_DEGREE",
    "MAX_GRAM_SIZE",
    "MAX_MATRICES",
    "PolynomialCertificate",
    "load",
    "loads",
    "dump",
]
