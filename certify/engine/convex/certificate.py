"""The convex-norm certificate file ``certify.convex/1``: an sos-convex polynomial norm that contracts.

A :class:`ConvexCertificate` is *data*, not a verdict (only
:func:`certify.engine.convex.check.check_convex_certificate` decides).  It holds

* the vertex matrices: an affine family A(rho) = A0 + rho A1 (:class:`certify.engine.affine.AffineSystem`)
  and an interval [rho_L, rho_U] -- the vertices are A(rho_L), A(rho_U) -- or a list of rational
  ``matrices`` (their convex hull is covered);
* the coordinates y = T x (``coordinates``, invertible, rational);
* the form degree 2d and V(y) = z(y)^T Q z(y) on the full monomial basis z of degree d
  (:func:`certify.engine.sos.polynomial.monomial_basis`, fixed order);
* the Hessian Gram H on the monomials w = (y^alpha y'_i) of
  :func:`certify.engine.convex.hessian.hessian_basis` (fixed order):
  w^T H w = y'^T (nabla^2 V)(y) y' -- V is sos-convex;
* one Gram matrix S_i per vertex with z^T S_i z = (decay V(y) - V(A~_i y)) / scale,
  A~_i = T A_i T^{-1};
* ``decay`` (in (0, 1] for a family) and ``scale`` (the family's time scale: Tc for the paper loop);
* ``coverage``: the fixed statement of what it proves (a file claiming another is malformed).

What it proves (:data:`FAMILY_COVERAGE`): V is convex and positive definite, so N = V^(1/2d) is a
norm; N(A~_i y) < decay^(1/2d) N(y) at the vertices, and by convexity of N
N(A(rho) y) <= theta N(A_L y) + (1 - theta) N(A_U y) for A(rho) = theta A_L + (1 - theta) A_U.  So
every level set {V <= c} is invariant under every A(rho), rho in the interval, which a
polynomial (non-convex) certificate does not give.

Schema ``certify.convex/1`` (JSON)::

    {"schema": "certify.convex/1",
     "family": {"A0": [[...]], "A1": [[...]]}, "rho": ["1/20", "54/5"],      # or "matrices": [...]
     "coordinates": [[...]], "degree": 6, "decay": "1", "scale": "1/10000",
     "Q": [[...]], "H": [[...]], "S": [[[...]], [[...]]],
     "coverage": "...", "sha256": "...", "meta": {...}}

Numbers follow ``certify.certificate/1`` (exact strings, strict decoding through
:func:`certify.engine.certificate.decode`, size caps); unknown top-level keys are malformed.
:meth:`ConvexCertificate.sha256` covers the mathematical content (everything but ``sha256`` and ``meta``).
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
from certify.display import Displayed
from certify.engine.certificate import ContentHashed, _exact_field, _plain_numbers, decode, reject_unknown_fields
from certify.engine.convex.hessian import hessian_basis
from certify.engine.linalg import ExactMatrix
from certify.engine.sos.certificate import _integer, _matrix, _positive, _text
from certify.engine.sos.coordinates import inverse, transform
from certify.engine.sos.polynomial import Exponent, monomial_basis
from certify.errors import CertificateFormatError
from certify.numbers import format_exact

SCHEMA = "certify.convex/1"
MAX_DIMENSION = 8
MAX_DEGREE = 12
MAX_MATRICES = 16
FIELDS = {
    "schema",
    "family",
    "rho",
    "matrices",
    "coordinates",
    "degree",
    "decay",
    "scale",
    "Q",
    "H",
    "S",
    "coverage",
    "sha256",
    "meta",
}

FAMILY_COVERAGE = (
    "every sequence rho_k in [rho_L, rho_U] of the family A(rho) = A0 + rho A1: V is positive definite and "
    "sos-convex, so N = V^(1/degree) is a norm; N(A(rho_L) x) and N(A(rho_U) x) are < decay^(1/degree) N(x), "
    "and A(rho) is a convex combination of the two vertex matrices, so by the triangle inequality "
    "N(A(rho) x) < decay^(1/degree) N(x) for every rho in the interval: every level set {V <= c} is invariant "
    "under every A(rho), and every such sequence is uniformly exponentially stable when decay <= 1."
)
MATRICES_COVERAGE = (
    "every product of matrices in the convex hull of the listed matrices: V is positive definite and sos-convex, "
    "so N = V^(1/degree) is a norm, N(A_i x) < decay^(1/degree) N(x) at every listed A_i and, by the triangle "
    "inequality, at every matrix of their convex hull: JSR < decay^(1/degree) and every level set of V is invariant."
)


def _square(value: Any, where: str, limit: int) -> ExactMatrix:
    first = value[0] if isinstance(value, (list, tuple)) and value else None
    n = len(first) if isinstance(first, (list, tuple)) else 0
    if not 1 <= n <= limit:
        raise CertificateFormatError(f"{where} must be n x n with 1 <= n <= {limit}")
    return _matrix(value, where, n)


@dataclass(frozen=True, repr=False)
class ConvexCertificate(ContentHashed, Displayed):
    """An exact candidate sos-convex norm certificate (see the module docstring for the fields)."""

    degree: int
    coordinates: ExactMatrix
    Q: ExactMatrix
    H: ExactMatrix
    S: tuple[ExactMatrix, ...]
    family: tuple[ExactMatrix, ExactMatrix] | None = None
    rho: tuple[Fraction, Fraction] | None = None
    matrices: tuple[ExactMatrix, ...] | None = None
    decay: Fraction = Fraction(1)
    scale: Fraction = Fraction(1)
    meta: Mapping[str, Any] = field(default_factory=dict, compare=False, hash=False)
    stored_sha256: str | None = field(default=None, compare=False, hash=False)

    def __post_init__(self) -> None:
        n = self._validate_vertices()

        def put(name: str, value: Any) -> None:
            object.__setattr__(self, name, value)

        put("degree", _integer(self.degree, "degree", 2, MAX_DEGREE))
        if self.degree % 2:
            raise CertificateFormatError(f"degree must be even (V = z^T Q z has degree 2d), got {self.degree}")
        put("coordinates", _matrix(self.coordinates, "coordinates", n))
        put("Q", _matrix(self.Q, "Q", len(self.basis), symmetric=True))
        put("H", _matrix(self.H, "H", len(self.hessian_basis), symmetric=True))
        if not isinstance(self.S, (list, tuple)) or len(self.S) != self.vertex_count:
            raise CertificateFormatError(f"S must list one Gram matrix per vertex matrix ({self.vertex_count})")
        put("S", tuple(_matrix(G, f"S[{i}]", len(self.basis), symmetric=True) for i, G in enumerate(self.S)))
        put("decay", _positive(self.decay, "decay"))
        put("scale", _positive(self.scale, "scale"))
        put("meta", dict(self.meta))

    def _validate_vertices(self) -> int:
        """Exactly one of (family, rho) and matrices; returns the state dimension n."""
        if (self.family is None) == (self.matrices is None):
            raise CertificateFormatError("a convex certificate holds either 'family' with 'rho' or 'matrices'")
        if self.family is not None:
            if not isinstance(self.family, (list, tuple)) or len(self.family) != 2:
                raise CertificateFormatError("family must be the pair (A0, A1)")
            A0 = _square(self.family[0], "family.A0", MAX_DIMENSION)
            object.__setattr__(self, "family", (A0, _matrix(self.family[1], "family.A1", len(A0))))
            if not isinstance(self.rho, (tuple, list)) or len(self.rho) != 2:
                raise CertificateFormatError(f"rho must be a pair [rho_L, rho_U], got {self.rho!r}")
            lo, hi = (_exact_field(r, f"rho[{i}]") for i, r in enumerate(self.rho))
            if not lo <= hi:
                raise CertificateFormatError(f"rho must be [rho_L, rho_U] with rho_L <= rho_U, got {self.rho!r}")
            object.__setattr__(self, "rho", (lo, hi))
            return len(A0)
        if self.rho is not None:
            raise CertificateFormatError("rho belongs to a family certificate, not to one over 'matrices'")
        if not isinstance(self.matrices, (list, tuple)) or not 1 <= len(self.matrices) <= MAX_MATRICES:
            raise CertificateFormatError(f"matrices must be a list of 1 to {MAX_MATRICES} square matrices")
        first = _square(self.matrices[0], "matrices[0]", MAX_DIMENSION)
        rest = tuple(_matrix(A, f"matrices[{i}]", len(first)) for i, A in enumerate(self.matrices))
        object.__setattr__(self, "matrices", rest)
        return len(first)

    # derived ---------------------------------------------------------------
    @property
    def dimension(self) -> int:
        return len(self.coordinates)

    @property
    def basis(self) -> tuple[Exponent, ...]:
        return monomial_basis(self._n(), self.degree // 2)

    @property
    def hessian_basis(self) -> tuple[Exponent, ...]:
        return hessian_basis(self._n(), self.degree // 2)

    def _n(self) -> int:
        return len(self.family[0]) if self.family is not None else len(self._stored()[0])

    def _stored(self) -> tuple[ExactMatrix, ...]:
        """``matrices`` of a certificate without a family (``__post_init__`` requires one of the two)."""
        if self.matrices is None:
            raise AssertionError("a convex certificate holds matrices or a family")
        return self.matrices

    def _interval(self) -> tuple[Fraction, Fraction]:
        """``rho`` of a family certificate (``__post_init__`` requires it with a family)."""
        if self.rho is None:
            raise AssertionError("a family certificate holds its interval")
        return self.rho

    @property
    def vertex_count(self) -> int:
        return 2 if self.family is not None else len(self._stored())

    @property
    def coverage(self) -> str:
        return FAMILY_COVERAGE if self.family is not None else MATRICES_COVERAGE

    def vertex_matrices(self) -> tuple[ExactMatrix, ...]:
        """A(rho_L), A(rho_U) of the family, or the stored matrices (exact, in x)."""
        if self.family is None:
            return self._stored()
        A0, A1 = self.family
        return tuple(
            tuple(tuple(a + r * b for a, b in zip(r0, r1)) for r0, r1 in zip(A0, A1)) for r in self._interval()
        )

    def inverse_coordinates(self) -> ExactMatrix | None:
        return inverse(self.coordinates)

    def transformed_matrices(self) -> tuple[ExactMatrix, ...] | None:
        """A~_i = T A_i T^{-1}, exactly (None if T is singular)."""
        T_inverse = self.inverse_coordinates()
        if T_inverse is None:
            return None
        return tuple(transform(self.coordinates, T_inverse, A) for A in self.vertex_matrices())

    # JSON ----------------------------------------------------------------
    def core(self) -> dict[str, Any]:
        """The mathematical content: what the hash covers and the checker reads (plus the fixed coverage)."""
        out: dict[str, Any] = {"schema": SCHEMA}
        if self.family is not None:
            out["family"] = {"A0": _text(self.family[0]), "A1": _text(self.family[1])}
            out["rho"] = [format_exact(r) for r in self._interval()]
        else:
            out["matrices"] = [_text(A) for A in self._stored()]
        out.update(
            {
                "coordinates": _text(self.coordinates),
                "degree": self.degree,
                "decay": format_exact(self.decay),
                "scale": format_exact(self.scale),
                "Q": _text(self.Q),
                "H": _text(self.H),
                "S": [_text(G) for G in self.S],
                "coverage": self.coverage,
            }
        )
        return out

    @classmethod
    def from_json(cls, obj: Any) -> ConvexCertificate:
        """Parse a strictly decoded JSON object; any defect raises CertificateFormatError with one line."""
        if not isinstance(obj, dict):
            raise CertificateFormatError(f"a convex certificate must be a JSON object, got {type(obj).__name__}")
        reject_unknown_fields(obj, FIELDS, SCHEMA)  # the rule of every kind
        for key in ("schema", "coordinates", "degree", "decay", "scale", "Q", "H", "S", "coverage", "sha256"):
            if key not in obj:
                raise CertificateFormatError(f"missing field {key!r}")
        if obj["schema"] != SCHEMA:
            raise CertificateFormatError(f"schema must be {SCHEMA!r}, got {obj['schema']!r}")
        family = obj.get("family")
        if family is not None and (not isinstance(family, dict) or set(family) != {"A0", "A1"}):
            raise CertificateFormatError("family must be an object with exactly 'A0' and 'A1'")
        if family is not None and "rho" not in obj:
            raise CertificateFormatError("missing field 'rho' (a family certificate needs its interval)")
        meta = obj.get("meta", {})
        if not isinstance(meta, dict):
            raise CertificateFormatError("meta must be an object")
        cert = cls(
            degree=obj["degree"],
            coordinates=obj["coordinates"],
            Q=obj["Q"],
            H=obj["H"],
            S=obj["S"],
            family=None if family is None else (family["A0"], family["A1"]),
            rho=_rho(obj["rho"]) if "rho" in obj else None,
            matrices=obj.get("matrices"),
            decay=_exact_field(obj["decay"], "decay"),
            scale=_exact_field(obj["scale"], "scale"),
            meta=meta,
        )
        if obj["coverage"] != cert.coverage:
            raise CertificateFormatError("coverage must be the fixed statement of its mode (a file may not claim more)")
        stored = obj["sha256"]
        if not isinstance(stored, str) or len(stored) != 64 or any(c not in "0123456789abcdef" for c in stored):
            raise CertificateFormatError(f"sha256 must be 64 lower-case hex digits, got {stored!r}")
        object.__setattr__(cert, "stored_sha256", stored)
        return cert

    def dump(self, path: str | os.PathLike[str], force: bool = False, flag: str = "certificate") -> None:
        """Write the certificate atomically (nothing half-written); an existing file is replaced only if certify
        wrote it or with ``force`` (:func:`certify.atomic.check_output_file`)."""
        atomic_write_text(path, json.dumps(self.to_json(), indent=1) + "\n", flag=flag, force=force)


def _rho(value: Any) -> tuple[Fraction, Fraction]:
    if not isinstance(value, list) or len(value) != 2:
        raise CertificateFormatError(f"rho must be a list [rho_L, rho_U], got {value!r}")
    return _exact_field(value[0], "rho[0]"), _exact_field(value[1], "rho[1]")


def from_decoded(obj: Any) -> ConvexCertificate:
    """A certificate from a strictly decoded JSON object; meta numbers become plain numbers."""
    if isinstance(obj, dict) and isinstance(obj.get("meta"), dict):
        obj["meta"] = _plain_numbers(obj["meta"])
    return ConvexCertificate.from_json(obj)


def loads(text: str, source: str = "convex certificate") -> ConvexCertificate:
    """Parse certificate text with the strict decoder of ``certify.certificate/1``."""
    return from_decoded(decode(text, source))


def load(path: str | os.PathLike[str]) -> ConvexCertificate:
    """Read and parse a convex certificate file; unreadable or malformed files raise CertificateFormatError."""
    try:
        text = Path(path).read_text(encoding="utf-8")
    except OSError as exc:
        raise CertificateFormatError(f"cannot read {path}: {exc.strerror or exc}") from None
    except UnicodeDecodeError:
        raise CertificateFormatError(f"{path} is not UTF-8 text") from None
    return loads(text, str(path))


__all__ = [
    "SCHEMA",
    "FAMILY_COVERAGE",
    "MATRICES_COVERAGE",
    "MAX_DIMENSION",
    "MAX_DEGREE",
    "MAX_MATRICES",
    "ConvexCertificate",
    "from_decoded",
    "load",
    "loads",
]
