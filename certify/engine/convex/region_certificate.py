"""The regional certificate on a convex invariant set: the file ``certify.convex-region/1`` (data only).

It is the counterpart of ``certify.region/1`` (:mod:`certify.engine.region.certificate`) with the
ellipsoid E replaced by the unit ball B = {V <= 1} of an sos-convex norm N = V^(1/2d)
(:mod:`certify.engine.convex.certificate`) on the clip's rho box.  It holds

* the system (k1, k2, Tc) and the declared domain (a_range, d_range, clip, u_max);
* ``norm``: a ``certify.convex/1`` certificate of the paper family A_d(rho) = A0 + rho A1 on the rho
  box [a_min alpha_L, a_max alpha_U] with decay < 1 (a proved contraction N(A_d(rho) x) < gamma N(x),
  gamma = decay^(1/2d), for every rho of the box);
* ``bounds``: for the four (s, alphahat) corners of (cornerbound) and for e_1 (|e|) and e_2 (|w|) an
  exact SOS bound M V - (l^T y)^(2d) = z^T W z (:mod:`certify.engine.convex.bounds`);
* the directions of (reststep) and (jumpdir), and the claims (reference step, regime jump, d- and
  a-steps, |x2| and |e| on B, the action bound, the dwell claim).

:func:`certify.engine.convex.region_check.check` decides; this module only reads and writes.  Schema::

    {"schema": "certify.convex-region/1",
     "system": {...}, "domain": {"a_range", "d_range", "clip", "u_max"},
     "norm": {<a certify.convex/1 file without meta>},
     "bounds": {"corners": [{"M": .., "W": [[..]]}, x4], "error": {"M", "W"}, "w": {"M", "W"}},
     "directions": {"reference_step", "regime_jump", "action_jump"},
     "claims": {"reference_step", "regime_jump", "d_step", "a_step", "x2_bound", "error_bound",
                "action_bound", "dwell": {"samples", "jump_mass", "gain_mass"} | null},
     "sha256": "...", "meta": {...}}

Loading is strict (:func:`certify.engine.certificate.decode`, unknown fields rejected); ``sha256`` covers
everything but itself and ``meta``.
"""

from __future__ import annotations

import json
import os
from collections.abc import Mapping
from dataclasses import dataclass, field
from fractions import Fraction
from functools import cached_property
from pathlib import Path
from typing import Any

from certify.atomic import atomic_write_text
from certify.display import Displayed
from certify.engine.certificate import ContentHashed, _plain_numbers, decode, reject_unknown_fields
from certify.engine.convex.bounds import LinearBound
from certify.engine.convex.certificate import ConvexCertificate
from certify.engine.exact_fields import exact_field
from certify.engine.region.domain import Domain
from certify.engine.sos.certificate import _matrix, _text
from certify.engine.sos.polynomial import gram_form
from certify.engine.system import SampledSystem
from certify.errors import CertificateFormatError, CertifyError
from certify.numbers import format_exact

SCHEMA = "certify.convex-region/1"
FIELDS = {"schema", "system", "domain", "norm", "bounds", "directions", "claims", "sha256", "meta"}
_CLAIMS = {"reference_step", "regime_jump", "d_step", "a_step", "x2_bound", "error_bound", "action_bound", "dwell"}
CORNERS = 4


@dataclass(frozen=True, repr=False)
class NormDwell(Displayed):
    """Windows of ``samples`` samples with sum(|Dd| + X_B |Da|) <= jump_mass and sum |Da| <= gain_mass keep xi in B."""

    samples: int
    jump_mass: Fraction
    gain_mass: Fraction

    def core(self) -> dict[str, Any]:
        return {
            "samples": self.samples,
            "jump_mass": format_exact(self.jump_mass),
            "gain_mass": format_exact(self.gain_mass),
        }


@dataclass(frozen=True, repr=False)
class NormClaims(Displayed):
    """The claimed bounds (exact); ``a_step`` None when d = 0 on the domain."""

    reference_step: Fraction
    regime_jump: Fraction
    d_step: Fraction
    a_step: Fraction | None
    x2_bound: Fraction
    error_bound: Fraction
    action_bound: Fraction
    dwell: NormDwell | None = None

    def core(self) -> dict[str, Any]:
        f = format_exact
        return {
            "reference_step": f(self.reference_step),
            "regime_jump": f(self.regime_jump),
            "d_step": f(self.d_step),
            "a_step": None if self.a_step is None else f(self.a_step),
            "x2_bound": f(self.x2_bound),
            "error_bound": f(self.error_bound),
            "action_bound": f(self.action_bound),
            "dwell": None if self.dwell is None else self.dwell.core(),
        }


def _bound_json(bound: LinearBound) -> dict[str, Any]:
    return {"M": format_exact(bound.M), "W": _text(bound.W)}


@dataclass(frozen=True, repr=False)
class ConvexRegionCertificate(ContentHashed, Displayed):
    """Data, not a verdict: :func:`certify.engine.convex.region_check.check` decides."""

    system: SampledSystem
    domain: Domain
    norm: ConvexCertificate
    corners: tuple[LinearBound, ...]
    error: LinearBound
    w: LinearBound
    claims: NormClaims
    directions: Mapping[str, tuple[Any, ...]]
    meta: Mapping[str, Any] = field(default_factory=dict, compare=False, hash=False)
    stored_sha256: str | None = field(default=None, compare=False, hash=False)

    def core(self) -> dict[str, Any]:
        f = format_exact
        norm = self.norm.core()
        norm["sha256"] = self.norm.sha256()
        return {
            "schema": SCHEMA,
            "system": self.system.as_dict(),
            "domain": {k: v for k, v in self.domain.as_dict().items() if k != "rho_box"},
            "norm": norm,
            "bounds": {
                "corners": [_bound_json(b) for b in self.corners],
                "error": _bound_json(self.error),
                "w": _bound_json(self.w),
            },
            "directions": {k: [f(x) for x in v] for k, v in self.directions.items()},
            "claims": self.claims.core(),
        }

    def dump(self, path: str | os.PathLike[str], force: bool = False, flag: str = "convex region certificate") -> None:
        atomic_write_text(path, json.dumps(self.to_json(), indent=1) + "\n", flag=flag, force=force)

    def lyapunov_float(self, xi: Any) -> Any:
        """V(T xi) in floats for states xi of shape (3, batch): the simulator's adversaries only, never a proof.

        Evaluated in the order of the simulator's compiled greedy-V (:mod:`certify.sim.engine`), so both give the
        same floats: y_r = T_r0 xi_0 + T_r1 xi_1 + T_r2 xi_2, powers by repeated products, V summed term by term.
        """
        import numpy as np

        T, exponents, coefficients = self.float_lyapunov
        xi = np.asarray(xi, dtype=float)
        y = [T[r, 0] * xi[0] + T[r, 1] * xi[1] + T[r, 2] * xi[2] for r in range(3)]
        powers = []
        for yk in y:
            column = [np.ones_like(yk)]
            for _ in range(self.norm.degree):
                column.append(column[-1] * yk)
            powers.append(column)
        value = np.zeros_like(y[0])
        for (e0, e1, e2), c in zip(exponents, coefficients):
            value = value + c * (powers[0][e0] * powers[1][e1] * powers[2][e2])
        return value

    @cached_property
    def float_lyapunov(self) -> tuple[Any, Any, Any]:
        """(T, the exponents (terms x 3) and the float coefficients of V's monomials), once per certificate: a greedy
        adversary evaluates V at every sample, and expanding the exact Gram form each time was 90% of a
        falsification."""
        import numpy as np

        T = np.array([[float(x) for x in row] for row in self.norm.coordinates])
        V = gram_form(self.norm.Q, self.norm.basis)
        return T, np.array(list(V), dtype=np.int64).reshape(-1, 3), np.array([float(c) for c in V.values()])


# reading -----------------------------------------------------------------------------------------------
def _field(value: Any, where: str) -> Fraction:
    return exact_field(value, where, CertificateFormatError)


def _keys(obj: Any, keys: set[Any], where: str) -> dict[str, Any]:
    if not isinstance(obj, dict) or set(obj) != keys:
        found = sorted(obj) if isinstance(obj, dict) else type(obj).__name__
        raise CertificateFormatError(f"{where} must hold exactly {', '.join(sorted(keys))}; found {found}")
    return obj


def _pair(value: Any, where: str) -> tuple[Any, ...]:
    if not isinstance(value, list) or len(value) != 2:
        raise CertificateFormatError(f"{where} must be a list of 2 exact numbers, got {value!r}")
    return tuple(_field(x, f"{where}[{i}]") for i, x in enumerate(value))


def _bound(obj: Any, where: str, size: int) -> LinearBound:
    obj = _keys(obj, {"M", "W"}, where)
    return LinearBound(_field(obj["M"], f"{where}.M"), _matrix(obj["W"], f"{where}.W", size, symmetric=True))


def _claims(obj: Any) -> NormClaims:
    obj = _keys(obj, _CLAIMS, "claims")
    names = ("reference_step", "regime_jump", "d_step", "x2_bound", "error_bound", "action_bound")
    exact = {k: _field(obj[k], f"claims.{k}") for k in names}
    a_step = None if obj["a_step"] is None else _field(obj["a_step"], "claims.a_step")
    dwell = obj["dwell"]
    if dwell is not None:
        dwell = _keys(dwell, {"samples", "jump_mass", "gain_mass"}, "claims.dwell")
        samples = dwell["samples"]
        if isinstance(samples, bool) or not isinstance(samples, (int, Fraction)) or Fraction(samples).denominator != 1:
            raise CertificateFormatError(f"claims.dwell.samples must be an integer, got {samples!r}")
        if not 1 <= int(samples) <= 10**12:
            raise CertificateFormatError(f"claims.dwell.samples must be in [1, 1e12], got {int(samples)}")
        dwell = NormDwell(
            int(samples),
            _field(dwell["jump_mass"], "claims.dwell.jump_mass"),
            _field(dwell["gain_mass"], "claims.dwell.gain_mass"),
        )
    return NormClaims(**exact, a_step=a_step, dwell=dwell)


def _system_and_domain(obj: dict[str, Any]) -> tuple[SampledSystem, Domain]:
    gains = _keys(obj["system"], {"k1", "k2", "Tc"}, "system")
    dom = _keys(obj["domain"], {"a_range", "d_range", "clip", "u_max"}, "domain")
    try:
        system = SampledSystem(*(_field(gains[k], f"system.{k}") for k in ("k1", "k2", "Tc")))
        a_range, d_range, clip = (_pair(dom[k], f"domain.{k}") for k in ("a_range", "d_range", "clip"))
        domain = Domain.of(a_range, d_range, clip, _field(dom["u_max"], "domain.u_max"))
    except CertificateFormatError:
        raise
    except CertifyError as exc:
        raise CertificateFormatError(f"system or domain: {exc}") from None
    return system, domain


def from_json(obj: Any) -> ConvexRegionCertificate:
    """Parse a strictly decoded object; every defect is one CertificateFormatError line."""
    if not isinstance(obj, dict):
        raise CertificateFormatError(f"a convex region certificate must be a JSON object, got {type(obj).__name__}")
    reject_unknown_fields(obj, FIELDS, SCHEMA)  # the rule of every kind
    missing = sorted(FIELDS - {"meta"} - set(obj))
    if missing:
        raise CertificateFormatError(f"missing field {missing[0]!r}")
    if obj["schema"] != SCHEMA:
        raise CertificateFormatError(f"schema must be {SCHEMA!r}, got {obj['schema']!r}")
    system, domain = _system_and_domain(obj)
    norm = ConvexCertificate.from_json(obj["norm"])
    size = len(norm.basis)
    bounds = _keys(obj["bounds"], {"corners", "error", "w"}, "bounds")
    if not isinstance(bounds["corners"], list) or len(bounds["corners"]) != CORNERS:
        raise CertificateFormatError(f"bounds.corners must list {CORNERS} bounds, one per (s, alphahat) corner")
    directions = _keys(obj["directions"], {"reference_step", "regime_jump", "action_jump"}, "directions")
    meta = obj.get("meta", {})
    if not isinstance(meta, dict):
        raise CertificateFormatError("meta must be an object")
    stored = obj["sha256"]
    if not isinstance(stored, str) or len(stored) != 64 or any(c not in "0123456789abcdef" for c in stored):
        raise CertificateFormatError(f"sha256 must be 64 lower-case hex digits, got {stored!r}")
    return ConvexRegionCertificate(
        system=system,
        domain=domain,
        norm=norm,
        corners=tuple(_bound(b, f"bounds.corners[{i}]", size) for i, b in enumerate(bounds["corners"])),
        error=_bound(bounds["error"], "bounds.error", size),
        w=_bound(bounds["w"], "bounds.w", size),
        claims=_claims(obj["claims"]),
        directions={
            k: tuple(_field(x, f"directions.{k}[{i}]") for i, x in enumerate(_list3(v, k)))
            for k, v in directions.items()
        },
        meta=_plain_numbers(meta),
        stored_sha256=stored,
    )


def _list3(value: Any, name: str) -> list[Any]:
    if not isinstance(value, list) or len(value) != 3:
        raise CertificateFormatError(f"directions.{name} must be a list of 3 exact numbers")
    return value


def loads(text: str, source: str = "convex region certificate") -> ConvexRegionCertificate:
    return from_json(decode(text, source))


def load(path: str | os.PathLike[str]) -> ConvexRegionCertificate:
    try:
        text = Path(path).read_text(encoding="utf-8")
    except OSError as exc:
        raise CertificateFormatError(f"cannot read {path}: {exc.strerror or exc}") from None
    except UnicodeDecodeError:
        raise CertificateFormatError(f"{path} is not UTF-8 text") from None
    return loads(text, str(path))


__all__ = ["SCHEMA", "CORNERS", "NormDwell", "NormClaims", "ConvexRegionCertificate", "from_json", "load", "loads"]
