"""The exact checker of ``certify.convex-region/1``: no saturation, steps, jumps and dwell on B = {V <= 1}.

With the norm N = V^(1/2d) of a valid ``certify.convex/1`` certificate of A_d(rho) (Ad) on the rho box
(decay < 1: N(A_d(rho) xi) < gamma N(xi), gamma = decay^(1/2d), for every rho of the box), the
unit ball B is invariant for every rho sequence the clip allows.  Then (each re-derived here, in
``Fraction`` arithmetic with integer n-th roots, :mod:`certify.engine.convex.roots`):

* (cornerbound) u = k2 v(s, alphahat)^T xi is affine in (s, alphahat), so max_B |u| is attained at a
  corner; at each of the four corners M_c V - (v^T xi)^(2d) is SOS (an exact identity, W_c > 0), so
  |u| <= k2 M_c^(1/2d) <= u_max on B when k2^(2d) M_c <= u_max^(2d): no saturation on B;
* (reststep) a reference step b at rest gives xi = b e_1: in B iff b^(2d) V(e_1) <= 1;
* (jumpdir) a regime change at rest enters along h = [-Tc, 1, 1]: |Delta w| <= J iff J^(2d) V(h) <= 1
  (the norm of the jump direction); a d-step |Delta d| <= J; an a-step at the worst rest state
  x2 = -d/a iff (Delta a max|d|/a_min)^(2d) V(h) <= 1;
* |w| <= M_w^(1/2d) and |e| <= M_e^(1/2d) on B (SOS bounds), so |x2| <= X_B = (max_B |w| + max|d|)/a_min;
* (dwell) with the triangle inequality of N, S_k = N(xi_k) <= gamma S_(k-1) + N(v_k) and
  N(v_k) <= (|Delta d| + |Delta a| X_B) N(h) + |Delta a| Tc u_max N(e_2): windows of N samples carrying
  sum(|Delta d| + X_B |Delta a|) <= J and sum |Delta a| <= A keep xi in B from rest when
  beta = J N(h) + A Tc u_max N(e_2) < 1 and gamma^N <= 1 - beta, i.e. decay^N <= (1 - beta)^(2d).

Every claim must also *equal* its canonical value (:func:`canonical_claims`, CLAIM_DIGITS digits on its
safe side).  No solver is imported here.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

from certify.display import Displayed
from certify.engine.convex.bounds import LinearBound, bound_reasons, image, in_coordinates, value
from certify.engine.convex.certificate import ConvexCertificate
from certify.engine.convex.check import check_convex_certificate
from certify.engine.convex.region_certificate import ConvexRegionCertificate, NormClaims, NormDwell
from certify.engine.convex.roots import root_lower, root_upper
from certify.engine.linalg import ExactMatrix
from certify.engine.rational import pow_upper_at_most, round_down, round_up
from certify.engine.region import ellipsoid
from certify.engine.region.certificate import dwell_statement
from certify.engine.region.domain import Domain
from certify.engine.region.dwell import samples_estimate
from certify.engine.sos.polynomial import gram_form
from certify.engine.system import SampledSystem

#: significant digits of the claimed bounds (each rounded to its safe side); the checker recomputes them
CLAIM_DIGITS = 6
#: significant digits of the rational root bounds inside the dwell inequality
BOUND_DIGITS = 20


def expected_directions(system: SampledSystem) -> dict[str, Any]:
    """The directions of (reststep) and (jumpdir), from the derivations."""
    return {
        "reference_step": ellipsoid.step_direction(),
        "regime_jump": ellipsoid.jump_direction(system),
        "action_jump": ellipsoid.action_direction(),
    }


@dataclass(frozen=True)
class NormValues:
    """Exact quantities of the ball B = {V <= 1} that the claims use (N = V^(1/2d), degree 2d)."""

    degree: int
    step: Fraction  # V(e_1)
    jump: Fraction  # V(h)
    jump_norm: Fraction  # >= N(h)
    action_norm: Fraction  # >= N(e_2)
    x2_on_B: Fraction  # >= (max_B |w| + max|d|) / a_min


def norm_values(system: SampledSystem, domain: Domain, norm: ConvexCertificate, w: LinearBound) -> NormValues:
    """The values of :class:`NormValues` for this norm (V evaluated at T x, y = T x)."""
    V = gram_form(norm.Q, norm.basis)
    T, n = norm.coordinates, norm.degree

    def at(x: Sequence[Fraction]) -> Fraction:
        return value(V, image(T, x))

    step, jump, action = (
        at(ellipsoid.step_direction()),
        at(ellipsoid.jump_direction(system)),
        at(ellipsoid.action_direction()),
    )
    w_on_B = root_upper(w.M, n, BOUND_DIGITS)  # >= max_B |w|
    return NormValues(
        n,
        step,
        jump,
        root_upper(jump, n, BOUND_DIGITS),
        root_upper(action, n, BOUND_DIGITS),
        round_up((w_on_B + domain.d_abs_max) / domain.a_range[0], BOUND_DIGITS),
    )


def jump_mass_bound(
    system: SampledSystem, domain: Domain, values: NormValues, jump_mass: Fraction, gain_mass: Fraction
) -> Fraction:
    """beta >= J N(h) + A Tc u_max N(e_2): the norm a window's regime changes add at most."""
    return round_up(
        Fraction(jump_mass) * values.jump_norm + Fraction(gain_mass) * system.Tc * domain.u_max * values.action_norm,
        BOUND_DIGITS,
    )


def dwell_holds(decay: Fraction, degree: int, samples: int, beta: Fraction) -> bool:
    """gamma^N <= 1 - beta with gamma = decay^(1/degree), exactly: beta < 1 and decay^N <= (1 - beta)^degree."""
    if not beta < 1 or samples < 1:
        return False
    return pow_upper_at_most(Fraction(decay), samples, (1 - beta) ** degree)


def _float_seed(decay: Fraction, degree: int, beta: Fraction, limit: int) -> int:
    """Where :func:`dwell_samples`' exact search starts (a float estimate of the answer, never the answer itself)."""
    return samples_estimate(Fraction(decay), degree, Fraction(beta), limit)


def dwell_samples(decay: Fraction, degree: int, beta: Fraction, limit: int = 10**9) -> int | None:
    """The smallest N with :func:`dwell_holds` (None if beta >= 1, decay >= 1 or N > limit): a float seed, then
    galloping and bisection decided exactly (pow_upper(decay, N) does not increase with N)."""
    if not beta < 1 or not 0 < decay < 1:
        return None
    hi = max(1, min(limit, _float_seed(decay, degree, beta, limit)))
    lo, step = 0, 1
    while not dwell_holds(decay, degree, hi, beta):
        if hi >= limit:
            return None
        lo, hi, step = hi, min(limit, hi + step), 2 * step
    step = 1
    while hi - step > lo and dwell_holds(decay, degree, hi - step, beta):
        hi, step = hi - step, 2 * step
    lo = max(lo, hi - step)
    while hi - lo > 1:
        mid = (lo + hi) // 2
        lo, hi = (lo, mid) if dwell_holds(decay, degree, mid, beta) else (mid, hi)
    return hi


def _valid_inverse(norm: ConvexCertificate) -> ExactMatrix:
    """T^-1 of a norm certificate already checked valid (its check refuses a singular T)."""
    T_inverse = norm.inverse_coordinates()
    if T_inverse is None:
        raise AssertionError("a valid norm certificate has an invertible T")
    return T_inverse


def _corner_lines(system: SampledSystem, domain: Domain, norm: ConvexCertificate) -> list[tuple[Fraction, ...]]:
    T_inverse = _valid_inverse(norm)
    return [in_coordinates(T_inverse, v) for _, _, v in ellipsoid.corner_vectors(system, domain)]


def canonical_claims(
    system: SampledSystem,
    domain: Domain,
    norm: ConvexCertificate,
    corners: Sequence[LinearBound],
    error: LinearBound,
    w: LinearBound,
    dwell_budget: tuple[Any, ...] | None = None,
) -> NormClaims:
    """The claims this norm and these bounds support, each rounded to CLAIM_DIGITS digits on its safe side."""
    vals = norm_values(system, domain, norm, w)
    n = vals.degree
    jump = root_lower(1 / vals.jump, n, CLAIM_DIGITS)
    x2_rest = domain.x2_rest_max
    dwell = None
    if dwell_budget is not None:
        J, A = (Fraction(x) for x in dwell_budget)
        samples = dwell_samples(norm.decay, n, jump_mass_bound(system, domain, vals, J, A))
        dwell = None if samples is None else NormDwell(samples, J, A)
    return NormClaims(
        reference_step=root_lower(1 / vals.step, n, CLAIM_DIGITS),
        regime_jump=jump,
        d_step=jump,
        a_step=None if x2_rest == 0 else round_down(jump / x2_rest, CLAIM_DIGITS),
        x2_bound=round_up(vals.x2_on_B, CLAIM_DIGITS),
        error_bound=round_up(root_upper(error.M, n, BOUND_DIGITS), CLAIM_DIGITS),
        action_bound=round_up(system.k2 * root_upper(max(b.M for b in corners), n, BOUND_DIGITS), CLAIM_DIGITS),
        dwell=dwell,
    )


@dataclass(frozen=True, repr=False)
class ConvexRegionCheck(Displayed):
    """``valid`` only if every condition and claim holds exactly; ``items`` says which."""

    valid: bool
    items: Mapping[str, bool]
    reasons: tuple[str, ...]

    def to_json(self) -> dict[str, Any]:
        return {"valid": self.valid, "items": dict(self.items), "reasons": list(self.reasons)}


def _norm_items(cert: ConvexRegionCertificate, expected_sha256: str | None) -> tuple[dict[str, Any], list[str]]:
    system, domain, norm = cert.system, cert.domain, cert.norm
    family = system.affine()
    items = {
        "sha256 field matches the content": cert.stored_sha256 is None or cert.stored_sha256 == cert.sha256(),
        "sha256 is the expected one": expected_sha256 is None or cert.sha256() == expected_sha256,
        "the norm's family is A_d of (k1, k2, Tc)": norm.family == (family.A0, family.A1),
        "the norm's interval is the rho box [a_min alpha_L, a_max alpha_U]": norm.rho == domain.rho_box,
        "directions are those of (reststep), (jumpdir)": dict(cert.directions) == expected_directions(system),
    }
    verification = check_convex_certificate(norm)
    items["the norm certificate is exactly valid"] = verification.valid
    items["the norm contracts on the box: decay < 1"] = norm.decay < 1
    return items, list(verification.reasons)


def _bound_items(cert: ConvexRegionCertificate) -> tuple[dict[str, Any], list[str]]:
    system, domain, norm = cert.system, cert.domain, cert.norm
    V = gram_form(norm.Q, norm.basis)
    n, reasons = norm.degree, []
    for k, (bound, line) in enumerate(zip(cert.corners, _corner_lines(system, domain, norm))):
        reasons += bound_reasons(V, norm.basis, bound, line, n, f"corner {k}")
    corner_ok = not reasons and all(system.k2**n * b.M <= domain.u_max**n for b in cert.corners)
    T_inverse = _valid_inverse(norm)
    axis = [
        bound_reasons(V, norm.basis, b, in_coordinates(T_inverse, d), n, name)
        for b, d, name in (
            (cert.error, ellipsoid.step_direction(), "error bound"),
            (cert.w, ellipsoid.action_direction(), "w bound"),
        )
    ]
    reasons += axis[0] + axis[1]
    items = {
        "|u| <= u_max on B at the four (s, alphahat) corners: k2^(2d) M_c <= u_max^(2d), exact SOS bounds": corner_ok,
        "|e| and |w| on B: exact SOS bounds": not axis[0] and not axis[1],
    }
    return items, reasons


def _claim_items(cert: ConvexRegionCertificate) -> dict[str, Any]:
    system, domain, norm, claims = cert.system, cert.domain, cert.norm, cert.claims
    vals = norm_values(system, domain, norm, cert.w)
    n, x2_rest = vals.degree, domain.x2_rest_max
    room = domain.a_range[0] * claims.x2_bound - domain.d_abs_max
    items = {
        "reference step: b^(2d) V(e_1) <= 1": claims.reference_step >= 0 and claims.reference_step**n * vals.step <= 1,
        "regime jump: J^(2d) V(h) <= 1": claims.regime_jump >= 0 and claims.regime_jump**n * vals.jump <= 1,
        "d-step: Dd^(2d) V(h) <= 1": claims.d_step >= 0 and claims.d_step**n * vals.jump <= 1,
        "a-step at the worst rest x2": (x2_rest == 0)
        if claims.a_step is None
        else (claims.a_step >= 0 and (claims.a_step * x2_rest) ** n * vals.jump <= 1),
        "x2 bound on B: (a_min X - max|d|)^(2d) >= M_w": room >= 0 and room**n >= cert.w.M,
        "error bound on B: e_B^(2d) >= M_e": claims.error_bound >= 0 and claims.error_bound**n >= cert.error.M,
        "action bound: u_bar <= u_max, u_bar^(2d) >= k2^(2d) M_c at the corners": 0
        <= claims.action_bound
        <= domain.u_max
        and all(claims.action_bound**n >= system.k2**n * b.M for b in cert.corners),
    }
    if claims.dwell is not None:
        beta = jump_mass_bound(system, domain, vals, claims.dwell.jump_mass, claims.dwell.gain_mass)
        items["dwell: decay^N <= (1 - beta)^(2d)"] = items[
            "x2 bound on B: (a_min X - max|d|)^(2d) >= M_w"
        ] and dwell_holds(norm.decay, n, claims.dwell.samples, beta)
    budget = None if claims.dwell is None else (claims.dwell.jump_mass, claims.dwell.gain_mass)
    canonical = canonical_claims(system, domain, norm, cert.corners, cert.error, cert.w, budget)
    items["claims are the canonical ones of this norm and domain"] = canonical == claims
    return items


def check(cert: ConvexRegionCertificate, expected_sha256: str | None = None) -> ConvexRegionCheck:
    """Exact re-derivation of every condition and claim of the module docstring (pure Fractions, no solver).

    A loaded file's ``sha256`` must match its content, and ``expected_sha256`` (e.g. from an audit record)
    binds it further: an edit that leaves a true but weaker statement (a larger u_max) is caught only so.
    """
    items, reasons = _norm_items(cert, expected_sha256)
    if items["the norm certificate is exactly valid"]:
        bound_items, bound_reasons_ = _bound_items(cert)
        items.update(bound_items)
        reasons += bound_reasons_
        if all(items.values()):
            items.update(_claim_items(cert))
    reasons = [f"fails: {name}" for name, ok in items.items() if not ok] + reasons
    return ConvexRegionCheck(all(items.values()), items, tuple(reasons))


def describe(claims: NormClaims, Tc: Fraction) -> list[str]:
    """One line per claim, as decimals (for reports; the exact values are in the file)."""

    def f(x: Fraction) -> str:
        return f"{float(x):.6g}"

    lines = [
        f"reference steps |Delta r| <= {f(claims.reference_step)} at rest",
        f"regime changes |Delta w| <= {f(claims.regime_jump)} along h = [-Tc, 1, 1] (d-steps |Delta d| <= {f(claims.d_step)})",
        f"|x2| <= {f(claims.x2_bound)}, |e| <= {f(claims.error_bound)}, |u| <= {f(claims.action_bound)} on B",
    ]
    if claims.a_step is not None:
        lines.append(f"a-steps |Delta a| <= {f(claims.a_step)} at the worst rest x2")
    if claims.dwell is not None:  # what the claim proves, no more (a d-only budget says so)
        d = claims.dwell
        lines.append(dwell_statement(d.samples, d.jump_mass, d.gain_mass, claims.x2_bound, Tc, "B"))
    return lines


__all__ = [
    "CLAIM_DIGITS",
    "BOUND_DIGITS",
    "NormValues",
    "ConvexRegionCheck",
    "expected_directions",
    "norm_values",
    "jump_mass_bound",
    "dwell_holds",
    "dwell_samples",
    "canonical_claims",
    "check",
    "describe",
]
