"""The checklist items of ``certify audit``: one small function per item, and the registry.

Each function takes the :class:`~certify.auditing.context.AuditContext` and returns a
:class:`Finding` (status, detail, data); :data:`ITEMS` says for each one its id,
title, whether the verdict depends on it and which figure shows it.  Adding an item
is one function plus one line in :data:`ITEMS`.  Bounds shown to a person are
rounded in their safe direction (a lower bound down, an upper bound up).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

from certify.application.audit_config import REPORTING_ITEMS
from certify.auditing.checklist import Status, exactly_verified
from certify.auditing.context import THEOREM_CHAIN, AuditContext
from certify.engine.classes import class_of
from certify.engine.rate.deployed import CONSTANT_GAIN_CAVEAT
from certify.engine.region.certificate import dwell_statement
from certify.engine.system import SampledSystem
from certify.numbers import decimal_text, format_lower_bound, format_upper_bound, format_value, short_text
from certify.sim import scenario_coverage
from certify.tolerances import AUDIT_FROZEN_NEAR, AUDIT_MIN_COVERAGE
from certify.verdict import Verdict

# Figure file names, shared with certify.report.figures.
FIG_FROZEN = "frozen_spectral_radius.png"
FIG_MARGIN = "endpoint_margin.png"
FIG_FRONTIER = "frontier.png"
FIG_ELLIPSOID = "lyapunov_ellipsoid.png"
FIG_OBSERVER = "observer_map.png"
FIG_TRADEOFF = "deployed_tradeoff.png"
FIG_RATE = "rate_delta_max.png"


@dataclass(frozen=True)
class Finding:
    """What one item found: its status, why, and the data its figure or the report uses."""

    status: Status
    detail: str
    data: dict[str, Any] = field(default_factory=dict)


def _interval_text(ctx: AuditContext) -> str:
    lo, hi = ctx.rho
    return f"[{decimal_text(lo)}, {decimal_text(hi)}]"


# --- Theorem 1 ------------------------------------------------------------------------
def derivations(ctx: AuditContext) -> Finding:
    bad = [label for label, ok in ctx.derivation_checks if not ok]
    if bad:
        return Finding(Status.FAIL, f"derived form differs from the paper's for: {', '.join(bad)}")
    return Finding(
        Status.PASS,
        f"{len(THEOREM_CHAIN)} derivations behind Theorem 1 hold in sympy: {', '.join(THEOREM_CHAIN)} "
        "(every other identity: `certify derive`)",
    )


def lmi(ctx: AuditContext) -> Finding:
    sol = ctx.certify_result.lmi
    if sol is None:
        return Finding(Status.INCONCLUSIVE, f"no LMI solved ({ctx.certify_result.reason or 'solver returned nothing'})")
    detail = (
        f"solver {sol.solver} status {sol.status}, maximised margin {sol.margin:.6g} (normalised P, Tc-scaled) "
        f"in {sol.seconds:.3g} s; a hint only, the exact check decides"
    )
    ok = math.isfinite(sol.margin) and sol.margin > 0
    return Finding(Status.PASS if ok else Status.FAIL, detail, {"margin": sol.margin, "status": sol.status})


def exact_check(ctx: AuditContext) -> Finding:
    cert = ctx.certificate
    if cert is None:
        result = ctx.certify_result
        reason = f": {result.reason}" if result.reason else ""
        return Finding(
            Status.INCONCLUSIVE, f"no exactly valid candidate certificate (engine: {result.verdict.value}{reason})"
        )
    ok, why = exactly_verified(ctx.verification, cert, ctx.system, ctx.rho)
    if ok:
        return Finding(
            Status.PASS,
            "P rationalised and checked in exact rational arithmetic at both endpoints; "
            f"certificate sha256 {cert.sha256()[:16]}...",
        )
    return Finding(Status.INCONCLUSIVE, why)


def margins(ctx: AuditContext) -> Finding:
    ver = ctx.verification
    if ver is None:
        return Finding(Status.INCONCLUSIVE, "no exact verification result")
    lam, ends = ver.lambda_min_P_lower, ver.endpoint_margin_lower
    ok = ver.valid is True and lam > 0 and all(m > 0 for m in ends)
    lo, hi = ctx.rho
    detail = (
        f"rigorous lower bounds: lambda_min(P) >= {format_lower_bound(lam, 6)}, lambda_min(P - A^T P A) >= "
        f"{format_lower_bound(ends[0], 6)} at rho = {decimal_text(lo)} and >= {format_lower_bound(ends[1], 6)} "
        f"at rho = {decimal_text(hi)}"
    )
    return Finding(Status.PASS if ok else Status.INCONCLUSIVE, detail, {"lambda_min_P": lam, "endpoint_margins": ends})


def supplied_p(ctx: AuditContext) -> Finding:
    cert = ctx.supplied_certificate
    if cert is None:
        return Finding(Status.SKIP, "no supplied P ([certificate] P)")
    name = ctx.config.supplied_P_label
    if not isinstance(cert.system, SampledSystem) or cert.system.as_dict() != ctx.system.as_dict():
        return Finding(
            Status.FAIL, f"{name}: the supplied certificate is for {cert.system!r}, not the configured system"
        )
    audit = ctx.supplied_audit
    if audit is None:  # never: a supplied certificate is audited
        return Finding(Status.SKIP, "no supplied P ([certificate] P)")
    # validity from the exact check of this P on the configured interval (the file's own interval may differ)
    ver = audit.verification
    ok = ver.valid is True
    detail = f"{name}: " + (
        "exactly valid on the configured interval" if ok else "NOT valid: " + "; ".join(ver.reasons)
    )
    ends = audit.endpoint_min_eigs
    detail += (
        f"; symmetric {audit.symmetric}, lambda_min(P) = {audit.lambda_min_P:.5g}, endpoint minima of P - A^T P A "
        f"{ends[0]:.5g} and {ends[1]:.5g}, gamma = {format_value(audit.gamma, 8)} (appendix 'Numerical certificate audit')"
    )
    return Finding(Status.PASS if ok else Status.FAIL, detail, {"valid": ok})


# --- contraction and residuals ----------------------------------------------------------
def gamma(ctx: AuditContext) -> Finding:
    if ctx.certificate is None or ctx.verification is None:
        return Finding(Status.SKIP, "no certificate")
    value, ver = ctx.gamma_estimate, ctx.verification
    if value is None:
        return Finding(Status.INCONCLUSIVE, "gamma not available for this P")
    detail = (
        f"gamma = {value:.10g} (certify.engine.contraction.gamma_of: smallest gamma with A^T P A <= gamma^2 P "
        "at both endpoints, this P)"
    )
    upper = ver.gamma_upper
    if upper is not None and ver.gamma_upper_exact is not None:  # both or neither
        detail += (
            f"; gamma <= {format_upper_bound(ver.gamma_upper_exact, 10)} proved exactly (A^T P A < g2 P in rationals)"
        )
    ok = 0 < value < 1 and (upper is None or upper < 1)
    return Finding(Status.PASS if ok else Status.FAIL, detail, {"gamma": value, "gamma_upper": upper})


def iss(ctx: AuditContext) -> Finding:
    if ctx.certificate is None or ctx.verification is None:
        return Finding(Status.SKIP, "no certificate")
    value = ctx.iss_estimate
    if value is None:
        return Finding(Status.FAIL, "no ISS constant: gamma >= 1 or P not > 0 for this P")
    data: dict[str, Any] = {"iss_constant": value}
    detail = f"ultimate-bound constant sqrt(B^T P B)/(sqrt(lambda_min P)(1 - gamma)) = {value:.6g} (iss), this P"
    proved = ctx.iss_proved
    if proved is not None:
        detail += f"; <= {format_upper_bound(proved, 6)} from the exactly proved lambda_min(P) and gamma bounds"
        data["iss_constant_upper"] = float(proved)
    r = ctx.config.residuals
    if r is not None:
        ub = ctx.ultimate_bound
        where = f"nu_bar={decimal_text(r.nu_bar)}, eps_u_bar={decimal_text(r.eps_u_bar)}, a_max={decimal_text(r.a_max)}"
        if ub is None:
            detail += f"; no ultimate bound for {where} (no optimised ISS constant)"
        else:
            detail += (
                f"; limsup |xi|_2 <= {format_upper_bound(ub.bound, 6)} for {where} (g_bar = {format_value(ub.g_bar)} "
                f"from (g), best ISS constant {format_value(ub.constant)})"
            )
            data["ultimate_bound"] = ub.bound
    ok = math.isfinite(value) and value > 0
    return Finding(Status.PASS if ok else Status.FAIL, detail, data)


# --- necessary conditions --------------------------------------------------------------
def frozen(ctx: AuditContext) -> Finding:
    fi = ctx.frozen
    pieces = [tuple(p) for p in fi.pieces_float]
    data = {"frozen": (0.0, fi.upper_float), "pieces": pieces}
    text = (
        "A_d(rho) Schur stable for frozen rho in "
        + (" U ".join(f"({a:.6g}, {b:.6g})" for a, b in pieces) or "no rho > 0")
        + " (Jury conditions, closed form)"
    )
    # the endpoints are decided exactly; the float pieces only tell whether an unstable gap lies between them
    lo, hi = ctx.rho
    if not all(ctx.frozen_ends):
        bad = [decimal_text(r) for r, ok in zip(ctx.rho, ctx.frozen_ends) if not ok]
        return Finding(
            Status.FAIL,
            f"{text}; A_d is not Schur stable at rho = {', '.join(bad)} (exact Jury test), so no certificate can exist",
            data,
        )
    if any(a < float(lo) and float(hi) < b for a, b in pieces):
        return Finding(Status.PASS, f"{text}; contains {_interval_text(ctx)}", data)
    near = any(
        abs(e - float(r)) <= AUDIT_FROZEN_NEAR * max(1.0, abs(float(r)))
        for p in pieces
        for e in p
        for r in ctx.rho
        if math.isfinite(e)
    )
    if near:
        return Finding(Status.INCONCLUSIVE, f"{text}; an interval end is within float precision of a piece end", data)
    return Finding(
        Status.FAIL,
        f"{text}; a constant rho inside {_interval_text(ctx)} is unstable, so no certificate can exist",
        data,
    )


def switching(ctx: AuditContext) -> Finding:
    if exactly_verified(ctx.verification, ctx.certificate, ctx.system, ctx.rho)[0]:
        # an exact certificate excludes every witness: no search is needed (nor would one find anything)
        return Finding(Status.PASS, "no switching witness can exist: the interval is exactly certified")
    witness = ctx.witness
    if witness is None and ctx.budget.spent_in:
        return Finding(Status.INCONCLUSIVE, f"switching-witness search stopped: {ctx.budget.reason()}")
    if witness is None:
        return Finding(
            Status.PASS,
            "no endpoint switching sequence with spectral radius > 1 found (search bounded; absence is not a proof)",
        )
    seq = " ".join(f"A({decimal_text(r)})^{n}" for r, n in reversed(witness.blocks))
    detail = (
        f"switching witness: the product {seq} has spectral radius {witness.spectral_radius:.10g} >= "
        f"{format_lower_bound(witness.radius, 10)} > 1 (proved in ball arithmetic), so no certificate of any kind "
        "exists for this interval"
    )
    return Finding(Status.FAIL, detail, {"witness": witness.to_json()})


def max_interval(ctx: AuditContext) -> Finding:
    if not ctx.search_max:
        return Finding(Status.SKIP, "maximal-interval search disabled")
    lo, hi = ctx.rho
    search = ctx.max_upper
    if search.rho_hi is None:
        why = f" ({search.stopped})" if search.stopped else ""
        return Finding(Status.INCONCLUSIVE, f"no certifiable rho_U found for rho_L = {decimal_text(lo)}{why}")
    rho_u = search.rho_hi
    bracket = (
        f"[{format_value(search.bracket[0], 8)}, {format_value(search.bracket[1], 8)}]" if search.bracket else "n/a"
    )
    detail = f"rho_U* = {format_value(rho_u, 8)} exactly verified for rho_L = {decimal_text(lo)} (bracket {bracket})"
    status = Status.PASS if rho_u >= hi else Status.FAIL
    detail += (
        f"; below the configured rho_U = {decimal_text(hi)}"
        if status is Status.FAIL
        else f"; {float(rho_u / hi):.3g} x the configured rho_U"
    )
    data: dict[str, Any] = {"rho_U_max": rho_u}
    low = ctx.min_lower
    if low.rho_lo is not None:
        data["rho_L_min"] = low.rho_lo
        detail += f"; in the other direction, rho_L* = {format_value(low.rho_lo, 8)} for rho_U = {decimal_text(hi)}"
    return Finding(status, detail, data)


# --- observer and student -----------------------------------------------------------------
def observer(ctx: AuditContext) -> Finding:
    grid = ctx.observer_grid
    if grid is None:
        return Finding(Status.SKIP, "no [observer] table in the config")
    parts = []
    for j, L in enumerate(grid.L):
        text = []
        for kind in ("unstable", "marginal"):
            hit = [a for i, a in enumerate(grid.a) if grid.state[i][j] == kind]
            if hit:
                text.append(f"{kind} for a in {{{', '.join(decimal_text(a) for a in hit)}}}")
        parts.append(f"L={decimal_text(L)}: " + ("stable for every a" if not text else ", ".join(text)))
    any_bad = any(v != "stable" for row in grid.state for v in row)
    detail = (
        "; ".join(parts) + " (sampled nominal DOB of (dobcontrol)-(dob), constant a, d; exact Jury test; "
        "marginal: a root on the unit circle)"
    )
    return Finding(Status.FAIL if any_bad else Status.PASS, detail, {"state": [list(r) for r in grid.state]})


def coverage(ctx: AuditContext) -> Finding:
    if ctx.config.student.model is None:
        return Finding(Status.SKIP, "no trained student given ([student] model)")
    res = ctx.coverage
    frac = float(res.coverage)
    detail = (
        f"{100 * frac:.4f}% of {res.n_valid} valid histories ({res.source}) have rho in {_interval_text(ctx)}; "
        f"{len(res.leaving)} trajectories leave it (evidence, not proof; meaningful only on data independent of "
        "the training set)"
    )
    return Finding(Status.PASS if frac >= AUDIT_MIN_COVERAGE else Status.FAIL, detail, {"coverage": frac})


# --- the deployed loop (Theorem 1's three assumptions) ---------------------------------
_NOT_DECLARED = "the config declares no deployed loop ([plant] a_range, d_range; [student] clip; [actuator] u_max)"


def _clip_text(clip) -> str:
    return f"({short_text(clip[0])}, {short_text(clip[1])})"


def assumption_rho(ctx: AuditContext) -> Finding:
    d = ctx.deployed
    if d is None:
        return Finding(Status.SKIP, _NOT_DECLARED)
    box, rec = d.box, d.recommended
    what = (
        f"the clip {_clip_text(d.domain.clip)} puts rho = a alphahat in [{short_text(box.box[0])}, "
        f"{short_text(box.box[1])}] for any network and input (a in [{short_text(d.domain.a_range[0])}, "
        f"{short_text(d.domain.a_range[1])}])"
    )
    data = {
        "rho_box": box.box,
        "certified": box.certified,
        "recommended_clip": rec.clip,
        "protected_a_range": None if d.protected is None or d.protected.empty else (d.protected.a_lo, d.protected.a_hi),
    }
    if box.certified:
        return Finding(
            Status.PASS,
            f"{what}; that box is certified ({class_of(box.result)}, exact): assumption (1) holds "
            "by construction, not by sampling",
            data,
        )
    verdict = box.result.verdict
    detail = f"{what}; that box is {verdict.value}" + (
        f"; recommended certified clip {_clip_text(rec.clip)}" if rec.clip is not None else ""
    )
    return Finding(Status.FAIL if verdict is Verdict.REFUTED else Status.INCONCLUSIVE, detail, data)


def _analysed_is_given(d) -> bool:
    return d.analysed_clip is not None and tuple(d.analysed_clip) == tuple(d.domain.clip)


def _convex_saturation(d) -> Finding:
    """(2) for the given clip from the unit ball B of a convex norm (certify.convex-region/1)."""
    cert = d.convex_certificate
    cl, low = cert.claims, lambda x: format_lower_bound(x, 6)
    claims = (
        f"from any state in B = {{N(xi) <= 1}} (a degree-{cert.norm.degree} sos-convex norm, invariant for every rho "
        f"of the box) the actuator never saturates (|u| <= {format_value(d.domain.u_max)}); at rest: reference steps "
        f"<= {low(cl.reference_step)}, regime jumps |Delta w| <= {low(cl.regime_jump)} along [-Tc, 1, 1], d-steps <= "
        f"{low(cl.d_step)}"
        + ("" if cl.a_step is None else f", a-steps <= {low(cl.a_step)}")
        + " (convex regional certificate certify.convex-region/1, exact)"
    )
    data = {
        "clip": d.domain.clip,
        "reference_step": cl.reference_step,
        "regime_jump": cl.regime_jump,
        "d_step": cl.d_step,
        "a_step": cl.a_step,
    }
    return Finding(Status.PASS, claims, data)


def assumption_saturation(ctx: AuditContext) -> Finding:
    d = ctx.deployed
    if d is None:
        return Finding(Status.SKIP, _NOT_DECLARED)
    if d.convex_certificate is not None:
        return _convex_saturation(d)
    cert = d.certificate
    if cert is None:
        return Finding(Status.INCONCLUSIVE, f"no regional certificate: {d.analysed_reason}")
    cl = cert.claims
    claims = (
        f"from any state in E = {{xi^T P xi <= 1}} the actuator never saturates (|u| <= "
        f"{format_value(d.domain.u_max)}); at rest: reference steps <= {format_lower_bound(cl.reference_step, 6)}, "
        f"regime jumps |Delta w| <= {format_lower_bound(cl.regime_jump, 6)} along [-Tc, 1, 1], d-steps <= "
        f"{format_lower_bound(cl.d_step, 6)} (regional certificate certify.region/1, exact)"
    )
    data = {
        "clip": d.analysed_clip,
        "reference_step": cl.reference_step,
        "regime_jump": cl.regime_jump,
        "d_step": cl.d_step,
    }
    if _analysed_is_given(d):
        return Finding(Status.PASS, claims, data)
    return Finding(
        Status.INCONCLUSIVE,
        f"proved for the clip {_clip_text(d.analysed_clip)} only ({d.analysed_reason}): " + claims,
        data,
    )


def _convex_regimes(d) -> Finding:
    """(3) for the given clip from the dwell claim of the convex regional certificate (its sentence, nothing wider)."""
    cert = d.convex_certificate
    claim = cert.claims.dwell
    if claim is None:
        return Finding(Status.INCONCLUSIVE, "no dwell-time theorem: no dwell time keeps the state in B")
    statement = dwell_statement(
        claim.samples, claim.jump_mass, claim.gain_mass, cert.claims.x2_bound, cert.system.Tc, "B"
    )
    text = f"{statement[0].lower()}{statement[1:].rstrip('.')} (dwell on a convex norm's unit ball, exact)"
    data = {"dwell_samples": claim.samples, "jump_mass": claim.jump_mass, "gain_mass": claim.gain_mass}
    return Finding(Status.PASS, text, data)


def assumption_regimes(ctx: AuditContext) -> Finding:
    d = ctx.deployed
    if d is None:
        return Finding(Status.SKIP, _NOT_DECLARED)
    if d.convex_certificate is not None:
        return _convex_regimes(d)
    claim = None if d.certificate is None else d.certificate.claims.dwell
    if d.dwell is None or d.dwell.samples is None or claim is None:
        why = d.analysed_reason if d.certificate is None else "no dwell time keeps the state in E for the jump budget"
        return Finding(Status.INCONCLUSIVE, f"no dwell-time theorem: {why}")
    w, cert = d.dwell, d.certificate
    inside = sum(1 for s in d.scenarios if s.verdict == scenario_coverage.INSIDE)
    scenarios = (
        f"{inside} of {len(d.scenarios)} scenario cases of Section 7 lie inside the theorem, the others only "
        "empirically"
        if d.scenarios
        else "scenario classification: certify region or a written report"
    )
    # the sentence is the certificate's claim (certify.region/1, re-checked by certify verify), nothing wider
    statement = claim.statement(cert.claims.x2_bound, cert.system.Tc)
    residuals = f"; with the (g) residuals N* = {w.samples} samples" if w.residual_level is not None else ""
    text = f"{statement[0].lower()}{statement[1:].rstrip('.')} (dwell, exact){residuals}; {scenarios}"
    data = {
        "dwell_samples": w.samples,
        "jump_mass": w.jump_mass,
        "gain_mass": w.gain_mass,
        "scenarios_inside": inside,
        "scenarios": len(d.scenarios),
    }
    if _analysed_is_given(d):
        return Finding(Status.PASS, text, data)
    return Finding(Status.INCONCLUSIVE, f"proved for the clip {_clip_text(d.analysed_clip)} only: " + text, data)


def rate(ctx: AuditContext) -> Finding:
    """The rho rate of the deployed loop (rateslew) and the rate-bounded class on the rho box."""
    d = ctx.deployed
    if d is None:
        return Finding(Status.SKIP, _NOT_DECLARED)
    r = ctx.domain_rate
    if r is None:  # declared deployed loop, so never: the rate item reads its rho box
        return Finding(Status.SKIP, _NOT_DECLARED)
    b = r.bound
    slew = (
        f"alphahat slew <= {format_value(b.slew)} per sample ([student] slew)"
        if r.slew_declared
        else "no alphahat slew limit (alphahat may jump across the clip: add [student] slew)"
    )
    what = (
        f"the domain bounds |rho_(k+1) - rho_k| <= {format_upper_bound(b.delta, 6)} per sample (|da/dt| <= "
        f"{format_value(b.a_step / b.Tc)} 1/s, {slew}; rateslew, exact)"
    )
    data = {
        "delta": b.delta,
        "simple_bound": b.simple_bound,
        "slew_declared": r.slew_declared,
        "rho_box": r.box,
        "verdict": r.result.verdict.value,
    }
    if d.box.certified:
        return Finding(
            Status.PASS,
            f"{what}; the rho box is certified for arbitrary switching ({class_of(d.box.result)}), so at every rate, "
            f"{CONSTANT_GAIN_CAVEAT}",
            data,
        )
    verdict = r.result.verdict
    if verdict is Verdict.CERTIFIED:
        return Finding(
            Status.PASS,
            f"{what}; the rho box [{short_text(r.box[0])}, {short_text(r.box[1])}] is "
            f"certified at that rate (parameter-dependent P(rho), certify.rate/1, exact) {CONSTANT_GAIN_CAVEAT}",
            data,
        )
    return Finding(
        Status.FAIL if verdict is Verdict.REFUTED else Status.INCONCLUSIVE,
        f"{what}; the rate class is {verdict.value} on the rho box: {r.result.reason}",
        data,
    )


def _deployment_required(ctx: AuditContext) -> bool:
    return ctx.config.require_deployment


@dataclass(frozen=True)
class Item:
    """One registry line: id, title (may name {lo} and {hi}), required for the verdict (or a function of the
    context that says so), figure, check."""

    id: str
    title: str
    required: bool | Callable[[AuditContext], bool]
    figure: str | None
    check: Callable[[AuditContext], Finding]

    def is_required(self, ctx: AuditContext) -> bool:
        return self.required(ctx) if callable(self.required) else self.required


#: The checklist, in report order.  The reporting items of the paper's appendix follow (:func:`reporting`).
ITEMS: tuple[Item, ...] = (
    Item(
        "derivations",
        "timing convention (x1d, x2d, dxid) and derivation consistency of A_d (Ad)",
        True,
        None,
        derivations,
    ),
    Item("lmi", "endpoint LMIs (lmi) feasible at rho = {lo} and {hi} (cvxpy + Clarabel)", False, FIG_MARGIN, lmi),
    Item(
        "exact",
        "exact rational re-verification of P > 0 and P - A_d^T P A_d > 0 at both endpoints",
        True,
        None,
        exact_check,
    ),
    Item("margins", "lambda_min(P) and endpoint margins (rigorous lower bounds)", True, FIG_ELLIPSOID, margins),
    Item("supplied-P", "audit of a supplied P file (appendix, 'Numerical certificate audit')", False, None, supplied_p),
    Item("gamma", "contraction factor gamma < 1 of the certified P", False, None, gamma),
    Item("iss", "ISS / ultimate-bound constant of (iss) is finite", False, None, iss),
    Item(
        "frozen",
        "frozen-rho necessary condition: A_d(rho) Schur stable on the whole interval",
        True,
        FIG_FROZEN,
        frozen,
    ),
    Item("switching", "arbitrary-switching refutation search between the endpoints", True, FIG_FROZEN, switching),
    Item("max-interval", "maximal certifiable rho_U for rho_L = {lo}", False, FIG_FRONTIER, max_interval),
    Item("observer", "observer (DOB) stability for the configured L over the a grid", False, FIG_OBSERVER, observer),
    Item("coverage", "empirical rho coverage of the trained student on its dataset", False, None, coverage),
    Item(
        "assumption.rho",
        "deployed loop (1): rho in the certified interval by construction (output clip)",
        _deployment_required,
        FIG_FRONTIER,
        assumption_rho,
    ),
    Item(
        "assumption.saturation",
        "deployed loop (2): no saturation from the regional certificate's invariant set (ellipsoid, or a convex norm's ball)",
        _deployment_required,
        FIG_TRADEOFF,
        assumption_saturation,
    ),
    Item(
        "assumption.regimes",
        "deployed loop (3): regime changes, the dwell-time theorem",
        _deployment_required,
        FIG_TRADEOFF,
        assumption_regimes,
    ),
    Item(
        "rate",
        "deployed loop: the rho rate the domain implies, and the rate-bounded class (P(rho)) on the rho box",
        False,
        FIG_RATE,
        rate,
    ),
)


def reporting(ctx: AuditContext, key: str, coverage_finding: Finding | None) -> Finding:
    """One item of the paper's "Recommended reporting checklist": answered by the config, measured, or MISSING."""
    if key == "certificate_interval":
        return Finding(Status.PASS, f"rho in {_interval_text(ctx)} from [certificate] rho")
    if key == "empirical_fraction" and coverage_finding is not None and "coverage" in coverage_finding.data:
        return Finding(Status.PASS, f"measured: {coverage_finding.detail}")  # measured: the answer, whatever its value
    answers = ctx.config.reporting_answers
    if key in answers:
        return Finding(Status.PASS, answers[key])
    return Finding(Status.FAIL, f"MISSING: add reporting.{key} to the config")


__all__ = [
    "Finding",
    "Item",
    "ITEMS",
    "REPORTING_ITEMS",
    "reporting",
    "FIG_FROZEN",
    "FIG_MARGIN",
    "FIG_FRONTIER",
    "FIG_ELLIPSOID",
    "FIG_OBSERVER",
    "FIG_TRADEOFF",
    "FIG_RATE",
]
