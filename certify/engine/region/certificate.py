"""The regional certificate: no saturation and regime changes on E = {xi : xi^T P xi <= 1}, checked exactly.

Theorem 1 assumes the actuator never saturates.  A regional certificate makes that a
consequence.  With the rho box [a_min alpha_L, a_max alpha_U] of the clip (coverage by
construction, :mod:`certify.engine.region.clip`) it requires

(a) P > 0 and P - A_d(rho_i)^T P A_d(rho_i) > 0 at the box ends (with the Lemma: every rho of
    the box), so E is invariant; and a contraction g2 P - A_i^T P A_i > 0 with g2 < 1;
(b) |u| <= u_max on E for every a in [a_min, a_max] and alphahat in the clip: by (cornerbound)
    u = k2 v(s, alphahat)^T xi, affine in (s = 1/a, alphahat), and by (ellipsoidmax)
    max_E |v^T xi| = sqrt(v^T P^{-1} v), so it suffices that the Schur complement
    (u_max/k2)^2 - v^T P^{-1} v is >= 0 at the four corners.

Then every trajectory of the deployed loop (any network, rho inside the box by the clip, a, d
constant) that starts in E stays in E and never saturates.  The claims, each re-derived from P
by :func:`check` with exact LDL^T and integer square-root bounds (no solver):

* reference step |Delta r| <= b at rest: xi = [Delta r, 0, 0] (reststep), valid iff b^2 P_11 <= 1;
* regime change |Delta w| <= J at rest along h = [-Tc, 1, 1] (jumpdir), valid iff J^2 h^T P h <= 1;
  a d-step |Delta d| <= J (Delta w = Delta d), an a-step |Delta a| <= J / max|x2_rest| at the worst
  rest state x2 = -d/a, valid iff (Delta a max|d|/a_min)^2 h^T P h <= 1;
* the E-bounds |x2| <= X_E and |e| <= e_E, the action bound max_E |u| <= u_bar <= u_max, and the
  dwell claim (N, J_w, A_w) of (dwell): every window of N samples with sum(|Delta d| + X_E |Delta a|) <= J_w
  and sum |Delta a| <= A_w keeps xi in E, valid iff beta/(1 - gamma^N) <= 1 with
  beta = J_w ||h||_P + A_w Tc u_max ||e_2||_P (:func:`certify.engine.region.dwell.dwell_holds`; the second term
  is the Tc Delta a u_(k-1) e_2 part of (jumpdir)).  certify writes A_w = J_w / X_E, so the mass alone is the
  budget and :meth:`DwellClaim.statement`, the printed sentence, says only that.

Every claim must also *equal* the canonical value derived from P and the domain
(:func:`canonical_claims`, rounded to CLAIM_DIGITS digits on its safe side), so a claim moved in
either direction, or a domain edit that moves a claim, is invalid.

File schema ``certify.region/1`` (JSON; every number an exact rational string)::

    {"schema": "certify.region/1",
     "system": {"k1": "10", "k2": "100", "Tc": "1/10000"},
     "domain": {"a_range": [..], "d_range": [..], "clip": [..], "u_max": ".."},
     "rho_box": [..], "P": [[..], [..], [..]], "level": "1",
     "directions": {"reference_step": [..], "regime_jump": [..], "action_jump": [..]},
     "gamma_squared": "..",
     "claims": {"reference_step": "..", "regime_jump": "..", "d_step": "..", "a_step": ".." | null,
                "x2_bound": "..", "error_bound": "..", "action_bound": "..",
                "dwell": {"samples": N, "jump_mass": "..", "gain_mass": ".."} | null},
     "sha256": "<hex of the canonical JSON of everything above>",
     "meta": {...informative only...}}

``sha256`` covers everything but itself and ``meta``; :func:`check` requires the stored value to
match (and, given ``expected_sha256``, the trusted one).  Loading is strict (duplicate keys, NaN, oversized
numbers and unknown fields are errors); any tampered field makes :func:`check` invalid.
"""

from __future__ import annotations

import json
import os
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from fractions import Fraction
from typing import TYPE_CHECKING, Any

from certify.atomic import atomic_write_text
from certify.display import Displayed
from certify.engine.certificate import (
    ContentHashed,
    _validate_matrix,
    decode,
    read_certificate_text,
    reject_unknown_fields,
)
from certify.engine.exact_fields import exact_field
from certify.engine.linalg import ExactMatrix, is_positive_definite
from certify.engine.rational import round_down, round_up, sqrt_lower, sqrt_upper
from certify.engine.region import dwell, ellipsoid
from certify.engine.region.domain import Domain
from certify.engine.system import SampledSystem
from certify.errors import CertificateFormatError, CertifyError
from certify.numbers import format_exact, format_lower_bound, format_upper_bound

if TYPE_CHECKING:  # numpy only for P_float: the exact check never loads it
    import numpy as np

SCHEMA = "certify.region/1"
LEVEL = Fraction(1)
FIELDS = {
    "schema",
    "system",
    "domain",
    "rho_box",
    "P",
    "level",
    "directions",
    "gamma_squared",
    "claims",
    "sha256",
    "meta",
}
_CLAIM_KEYS = {"reference_step", "regime_jump", "d_step", "a_step", "x2_bound", "error_bound", "action_bound", "dwell"}
#: significant digits of the claimed bounds (each rounded to its safe side); the checker recomputes them
CLAIM_DIGITS = 6


@dataclass(frozen=True, repr=False)
class DwellClaim(Displayed):
    """Windows of ``samples`` samples with sum(|Dd| + X_E |Da|) <= jump_mass and sum |Da| <= gain_mass keep xi in E.

    X_E is the certificate's ``x2_bound``.  The gain mass budgets the Tc Delta a u_(k-1) e_2 term of (jumpdir);
    with gain_mass >= jump_mass / X_E the second condition follows from the first, so the claim covers every
    regime change whose mass sum(|Dd| + X_E |Da|) is at most jump_mass (:meth:`covers_a_changes`).
    """

    samples: int
    jump_mass: Fraction
    gain_mass: Fraction

    def core(self) -> dict[str, Any]:
        return {
            "samples": self.samples,
            "jump_mass": format_exact(self.jump_mass),
            "gain_mass": format_exact(self.gain_mass),
        }

    def covers_a_changes(self, x2_bound: Fraction) -> bool:
        """Does sum(|Dd| + X_E |Da|) <= jump_mass alone imply sum |Da| <= gain_mass (X_E = ``x2_bound`` > 0)?"""
        return x2_bound > 0 and self.gain_mass * x2_bound >= self.jump_mass

    def statement(self, x2_bound: Fraction, Tc: Fraction) -> str:
        """The sentence this claim proves, and no more (:func:`dwell_statement`)."""
        return dwell_statement(self.samples, self.jump_mass, self.gain_mass, x2_bound, Tc)


def dwell_statement(
    samples: int, jump_mass: Fraction, gain_mass: Fraction, x2_bound: Fraction, Tc: Fraction, region: str = "E"
) -> str:
    """The sentence a dwell claim (N, J, A) proves on ``region`` (E, or the unit ball B of a convex norm), and no
    more: the mass sentence only when A X >= J (the a-changes the mass admits are budgeted), "changes of d" when
    A = 0, both conditions otherwise; sizes rounded down, the dwell time N Tc up."""
    J, X = format_lower_bound(jump_mass, 6), f"X_{region}"
    window = (
        f"per window of N* = {samples} samples ({format_upper_bound(samples * Tc, 6)} s) from rest keep xi in {region}"
    )
    if x2_bound > 0 and gain_mass * x2_bound >= jump_mass:
        return (
            f"Regime changes of mass sum |Delta d| + {X} |Delta a| <= {J} ({X} = {format_upper_bound(x2_bound, 6)}, "
            f"so sum |Delta a| <= {format_lower_bound(jump_mass / x2_bound, 6)}) {window}: no saturation."
        )
    if gain_mass == 0:
        return f"Changes of d of sum |Delta d| <= {J}, a held constant, {window}: no saturation."
    return (
        f"Regime changes with sum |Delta d| + {X} |Delta a| <= {J} ({X} = {format_upper_bound(x2_bound, 6)}) and "
        f"sum |Delta a| <= {format_lower_bound(gain_mass, 6)} {window}: no saturation."
    )


@dataclass(frozen=True, repr=False)
class RegionClaims(Displayed):
    """The claimed bounds, as exact rationals (``a_step`` None: d = 0 on the domain, so an a-step at rest is no jump)."""

    reference_step: Fraction
    regime_jump: Fraction
    d_step: Fraction
    a_step: Fraction | None
    x2_bound: Fraction
    error_bound: Fraction
    action_bound: Fraction
    dwell: DwellClaim | None = None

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


@dataclass(frozen=True, repr=False)
class RegionCertificate(ContentHashed, Displayed):
    """Data, not a verdict: :func:`check` decides.  ``directions`` are stored so a tampered file is caught."""

    system: SampledSystem
    domain: Domain
    P: ExactMatrix
    gamma_squared: Fraction
    claims: RegionClaims
    directions: Mapping[str, tuple[Any, ...]] = field(default_factory=dict)
    meta: Mapping[str, Any] = field(default_factory=dict, compare=False, hash=False)
    rho_box: tuple[Any, ...] | None = None
    level: Fraction = LEVEL
    stored_sha256: str | None = None  # the "sha256" field of a loaded file (None: built in memory)

    def __post_init__(self) -> None:
        object.__setattr__(self, "P", _validate_matrix(self.P))
        if not self.directions:
            object.__setattr__(self, "directions", expected_directions(self.system))
        if self.rho_box is None:
            object.__setattr__(self, "rho_box", self.domain.rho_box)
        object.__setattr__(self, "meta", dict(self.meta))

    def core(self) -> dict[str, Any]:
        f = format_exact
        return {
            "schema": SCHEMA,
            "system": self.system.as_dict(),
            "domain": {k: v for k, v in self.domain.as_dict().items() if k != "rho_box"},
            "rho_box": [f(x) for x in self.box],
            "P": [[f(x) for x in row] for row in self.P],
            "level": f(self.level),
            "directions": {k: [f(x) for x in v] for k, v in self.directions.items()},
            "gamma_squared": f(self.gamma_squared),
            "claims": self.claims.core(),
        }

    def dump(self, path: str | os.PathLike[str], force: bool = False, flag: str = "region certificate") -> None:
        """Write the certificate atomically (nothing half-written); an existing file is replaced only if certify
        wrote it (its schema is certify's) or with ``force`` (:func:`certify.atomic.check_output_file`)."""
        atomic_write_text(path, json.dumps(self.to_json(), indent=2) + "\n", flag=flag, force=force)

    @property
    def box(self) -> tuple[Any, ...]:
        """``rho_box`` (``__post_init__`` fills in the domain's when none is given)."""
        if self.rho_box is None:
            raise AssertionError("RegionCertificate.__post_init__ sets rho_box")
        return self.rho_box

    def P_float(self) -> np.ndarray:
        import numpy as np

        return np.array([[float(x) for x in row] for row in self.P])


def expected_directions(system: SampledSystem) -> dict[str, Any]:
    """The directions of (reststep) and (jumpdir) for this system, from the derivations."""
    return {
        "reference_step": ellipsoid.step_direction(),
        "regime_jump": ellipsoid.jump_direction(system),
        "action_jump": ellipsoid.action_direction(),
    }


# the exact checker ---------------------------------------------------------------------------------
@dataclass(frozen=True, repr=False)
class RegionCheck(Displayed):
    """``valid`` only if every condition and every claim holds exactly; ``items`` says which."""

    valid: bool
    items: Mapping[str, bool]
    reasons: tuple[str, ...]
    corner_margins: tuple[Fraction | None, ...]

    def to_json(self) -> dict[str, Any]:
        return {
            "valid": self.valid,
            "items": dict(self.items),
            "reasons": list(self.reasons),
            "corner_margins": [None if m is None else format_exact(m) for m in self.corner_margins],
        }


def check(cert: RegionCertificate, expected_sha256: str | None = None) -> RegionCheck:
    """Exact re-derivation of (a), (b) and every claim from P (pure Fractions, no solver).

    Each claim must hold *and* equal the value :func:`canonical_claims` derives from P and the domain
    (so a claim changed either way, or a domain change that moves a claim, is invalid); a loaded file's
    ``sha256`` must match its content, and ``expected_sha256`` (e.g. from an audit record) binds it further.
    """
    system, domain, P, claims = cert.system, cert.domain, cert.P, cert.claims
    items: dict[str, bool] = {}
    if cert.stored_sha256 is not None:
        items["sha256 field matches the content"] = cert.stored_sha256 == cert.sha256()
    if expected_sha256 is not None:
        items["sha256 is the expected one"] = cert.sha256() == expected_sha256
    items["level is 1"] = cert.level == LEVEL
    items["rho box is [a_min alpha_L, a_max alpha_U]"] = tuple(cert.box) == domain.rho_box
    items["directions are those of (reststep), (jumpdir)"] = dict(cert.directions) == expected_directions(system)
    items["P symmetric and > 0"] = ellipsoid.symmetric(P) and is_positive_definite(P)
    if not items["P symmetric and > 0"]:
        return _verdict(items, ())
    items["P - A^T P A > 0 at rho_L"], items["P - A^T P A > 0 at rho_U"] = ellipsoid.lyapunov_holds(
        system, domain.rho_box, P
    )
    g2 = cert.gamma_squared
    items["contraction g2 < 1, g2 P - A^T P A > 0 at both ends"] = 0 < g2 < 1 and ellipsoid.contraction_holds(
        system, domain.rho_box, P, g2
    )
    margins = ellipsoid.corner_margins(system, domain, P)
    items["|u| <= u_max on E at the four (s, alphahat) corners"] = all(m is not None and m >= 0 for m in margins)
    items.update(_claim_items(system, domain, P, g2, claims))
    return _verdict(items, margins)


def dwell_masses(dwell_budget: tuple[Any, ...], x2_bound: Fraction) -> tuple[Fraction, Fraction]:
    """(J, A) of a dwell budget (J, A); A = None means every a-change the mass J admits: A = J / X_E, X_E = x2_bound.

    The printed budget is a mass sum(|Dd| + X_E |Da|) <= J, which allows sum |Da| up to J / X_E; (jumpdir)'s
    Tc Delta a u_(k-1) e_2 term is then budgeted with that A (a d-only budget is (J, 0)).
    """
    J = Fraction(dwell_budget[0])
    return J, (J / x2_bound if dwell_budget[1] is None else Fraction(dwell_budget[1]))


def canonical_claims(
    system: SampledSystem,
    domain: Domain,
    P: ExactMatrix,
    gamma_squared: Fraction,
    dwell_budget: tuple[Any, ...] | None = None,
) -> RegionClaims:
    """The claims this exact P supports, each rounded to CLAIM_DIGITS digits on its safe side (P must be > 0).

    ``dwell_budget`` = (J, A) of :func:`dwell_masses` (A None: the a-changes the mass J admits).
    """
    hPh = ellipsoid.quadratic_form(P, ellipsoid.jump_direction(system))
    jump = sqrt_lower(1 / hPh, CLAIM_DIGITS)
    norms = dwell.jump_norms(system, domain, P)
    x2_rest = domain.x2_rest_max
    x2_bound = round_up(norms.x2_on_E, CLAIM_DIGITS)
    claim = None
    if dwell_budget is not None:
        J, A = dwell_masses(dwell_budget, x2_bound)
        n = dwell.dwell_samples(gamma_squared, dwell.jump_mass_bound(system, domain, norms, J, A))
        claim = None if n is None else DwellClaim(n, J, A)
    corners = [ellipsoid.inverse_form(P, v) for _, _, v in ellipsoid.corner_vectors(system, domain)]
    corner_forms = [c for c in corners if c is not None]
    if len(corner_forms) < len(corners):  # never: the claims are derived for a P > 0 only
        raise ArithmeticError("P is not positive definite")
    return RegionClaims(
        reference_step=sqrt_lower(1 / ellipsoid.quadratic_form(P, ellipsoid.step_direction()), CLAIM_DIGITS),
        regime_jump=jump,
        d_step=jump,
        a_step=None if x2_rest == 0 else round_down(jump / x2_rest, CLAIM_DIGITS),
        x2_bound=x2_bound,
        error_bound=round_up(norms.e_on_E, CLAIM_DIGITS),
        action_bound=round_up(system.k2 * sqrt_upper(max(corner_forms), dwell.BOUND_DIGITS), CLAIM_DIGITS),
        dwell=claim,
    )


def _claim_items(
    system: SampledSystem, domain: Domain, P: ExactMatrix, g2: Fraction, claims: RegionClaims
) -> dict[str, Any]:
    """Each claim's defining inequality, then its equality with the canonical claim."""
    step, jump = ellipsoid.step_direction(), ellipsoid.jump_direction(system)
    hPh = ellipsoid.quadratic_form(P, jump)
    x2_rest = domain.x2_rest_max
    w2 = ellipsoid.inverse_form(P, ellipsoid.action_direction())
    e2 = ellipsoid.inverse_form(P, step)
    room = domain.a_range[0] * claims.x2_bound - domain.d_abs_max
    t2 = [ellipsoid.inverse_form(P, v) for _, _, v in ellipsoid.corner_vectors(system, domain)]
    items = {
        "reference step: b^2 P_11 <= 1": claims.reference_step >= 0
        and claims.reference_step**2 * ellipsoid.quadratic_form(P, step) <= 1,
        "regime jump: J^2 h^T P h <= 1": claims.regime_jump >= 0 and claims.regime_jump**2 * hPh <= 1,
        "d-step: Dd^2 h^T P h <= 1": claims.d_step >= 0 and claims.d_step**2 * hPh <= 1,
        "a-step at the worst rest x2": (x2_rest == 0)
        if claims.a_step is None
        else (claims.a_step >= 0 and (claims.a_step * x2_rest) ** 2 * hPh <= 1),
        # a None form (P not > 0) fails its item
        "x2 bound on E: (a_min X - max|d|)^2 >= e_2^T P^-1 e_2": w2 is not None and room >= 0 and room**2 >= w2,
        "error bound on E: e_E^2 >= e_1^T P^-1 e_1": e2 is not None
        and claims.error_bound >= 0
        and claims.error_bound**2 >= e2,
        "action bound: u_bar <= u_max, u_bar^2 >= k2^2 v^T P^-1 v at the corners": 0
        <= claims.action_bound
        <= domain.u_max
        and all(q is not None and claims.action_bound**2 >= system.k2**2 * q for q in t2),
    }
    if claims.dwell is not None:
        # the budget sum(|Dd| + X |Da|) is stated with the claimed X = x2_bound, so that bound must hold
        beta = dwell.jump_mass_bound(
            system, domain, dwell.jump_norms(system, domain, P), claims.dwell.jump_mass, claims.dwell.gain_mass
        )
        items["dwell: beta/(1 - gamma^N) <= 1"] = items[
            "x2 bound on E: (a_min X - max|d|)^2 >= e_2^T P^-1 e_2"
        ] and dwell.dwell_holds(g2, claims.dwell.samples, beta)
    budget = None if claims.dwell is None else (claims.dwell.jump_mass, claims.dwell.gain_mass)
    canonical = canonical_claims(system, domain, P, g2, budget)
    items["claims are the canonical ones of this P and domain"] = canonical == claims
    return items


def _verdict(items: dict[str, Any], margins: Iterable[Fraction | None]) -> RegionCheck:
    reasons = tuple(f"fails: {name}" for name, ok in items.items() if not ok)
    return RegionCheck(not reasons, items, reasons, tuple(margins))


# files -------------------------------------------------------------------------------------------------
def load(path: str | os.PathLike[str]) -> RegionCertificate:
    text = read_certificate_text(path)
    return loads(text, str(path))


def loads(text: str, source: str = "region certificate") -> RegionCertificate:
    """Strict parse (:func:`certify.engine.certificate.decode`); every defect is one CertificateFormatError line."""
    return from_json(decode(text, source))


def _require(obj: Any, key: str, where: str) -> Any:
    if not isinstance(obj, dict):
        raise CertificateFormatError(f"{where} must be an object")
    if key not in obj:
        raise CertificateFormatError(f"missing field {where + '.' if where != 'certificate' else ''}{key!r}")
    return obj[key]


def _exact_field(value: Any, where: str) -> Fraction:
    """One exact number of the file (strict: the size caps of certify.numbers; CertificateFormatError)."""
    return exact_field(value, where, CertificateFormatError)


def _exact_keys(obj: Any, keys: set[Any], where: str) -> None:
    if not isinstance(obj, dict) or set(obj) != keys:
        found = sorted(obj) if isinstance(obj, dict) else type(obj).__name__
        raise CertificateFormatError(f"{where} must hold exactly {', '.join(sorted(keys))}; found {found}")


def _exact_list(value: Any, n: int, where: str) -> tuple[Any, ...]:
    if not isinstance(value, list) or len(value) != n:
        raise CertificateFormatError(f"{where} must be a list of {n} exact numbers, got {value!r}")
    return tuple(_exact_field(x, f"{where}[{i}]") for i, x in enumerate(value))


def from_json(obj: Any) -> RegionCertificate:
    if not isinstance(obj, dict):
        raise CertificateFormatError(f"a region certificate must be a JSON object, got {type(obj).__name__}")
    reject_unknown_fields(obj, FIELDS, SCHEMA)
    if _require(obj, "schema", "certificate") != SCHEMA:
        raise CertificateFormatError(f"schema must be {SCHEMA!r}, got {obj['schema']!r}")
    system_obj = _require(obj, "system", "certificate")
    _exact_keys(system_obj, {"k1", "k2", "Tc"}, "system")
    _exact_keys(_require(obj, "domain", "certificate"), {"a_range", "d_range", "clip", "u_max"}, "domain")
    gains = {k: _exact_field(_require(system_obj, k, "system"), f"system.{k}") for k in ("k1", "k2", "Tc")}
    dom = _require(obj, "domain", "certificate")
    try:
        system = SampledSystem(gains["k1"], gains["k2"], gains["Tc"])
        a_range, d_range, clip = (
            _exact_list(_require(dom, k, "domain"), 2, f"domain.{k}") for k in ("a_range", "d_range", "clip")
        )
        domain = Domain.of(a_range, d_range, clip, _exact_field(_require(dom, "u_max", "domain"), "domain.u_max"))
    except CertificateFormatError:
        raise
    except CertifyError as exc:
        raise CertificateFormatError(f"domain: {exc}") from None
    directions = _require(obj, "directions", "certificate")
    if not isinstance(directions, dict) or set(directions) != {"reference_step", "regime_jump", "action_jump"}:
        raise CertificateFormatError("directions must hold exactly reference_step, regime_jump, action_jump")
    meta = obj.get("meta", {})
    if not isinstance(meta, dict):
        raise CertificateFormatError("meta must be an object")
    return RegionCertificate(
        system=system,
        domain=domain,
        P=_require(obj, "P", "certificate"),
        gamma_squared=_exact_field(_require(obj, "gamma_squared", "certificate"), "gamma_squared"),
        claims=_claims_from_json(_require(obj, "claims", "certificate")),
        directions={k: _exact_list(v, 3, f"directions.{k}") for k, v in directions.items()},
        meta=meta,
        rho_box=_exact_list(_require(obj, "rho_box", "certificate"), 2, "rho_box"),
        level=_exact_field(_require(obj, "level", "certificate"), "level"),
        stored_sha256=_sha_field(obj),
    )


def _sha_field(obj: dict[str, Any]) -> str:
    value = _require(obj, "sha256", "certificate")
    if not isinstance(value, str) or len(value) != 64 or any(c not in "0123456789abcdef" for c in value):
        raise CertificateFormatError(f"sha256 must be 64 lower-case hex digits, got {value!r}")
    return value


def _claims_from_json(obj: Any) -> RegionClaims:
    if not isinstance(obj, dict):
        raise CertificateFormatError("claims must be an object")
    unknown = set(obj) - _CLAIM_KEYS
    if unknown:
        raise CertificateFormatError(f"unknown claim {sorted(unknown)[0]!r}")
    value = {k: _require(obj, k, "claims") for k in _CLAIM_KEYS}
    exact = {
        k: _exact_field(value[k], f"claims.{k}")
        for k in ("reference_step", "regime_jump", "d_step", "x2_bound", "error_bound", "action_bound")
    }
    a_step = None if value["a_step"] is None else _exact_field(value["a_step"], "claims.a_step")
    return RegionClaims(**exact, a_step=a_step, dwell=_dwell_from_json(value["dwell"]))


def _dwell_from_json(obj: Any) -> DwellClaim | None:
    if obj is None:
        return None
    if not isinstance(obj, dict) or set(obj) != {"samples", "jump_mass", "gain_mass"}:
        raise CertificateFormatError("claims.dwell must hold exactly samples, jump_mass, gain_mass")
    samples = obj["samples"]
    if isinstance(samples, Fraction) and samples.denominator == 1:
        samples = int(samples)
    if isinstance(samples, bool) or not isinstance(samples, int) or not 1 <= samples <= 10**12:
        raise CertificateFormatError(f"claims.dwell.samples must be an integer in [1, 1e12], got {samples!r}")
    return DwellClaim(
        samples,
        _exact_field(obj["jump_mass"], "claims.dwell.jump_mass"),
        _exact_field(obj["gain_mass"], "claims.dwell.gain_mass"),
    )


__all__ = [
    "SCHEMA",
    "LEVEL",
    "CLAIM_DIGITS",
    "DwellClaim",
    "RegionClaims",
    "RegionCertificate",
    "RegionCheck",
    "check",
    "canonical_claims",
    "dwell_masses",
    "dwell_statement",
    "expected_directions",
    "load",
    "loads",
    "from_json",
]
