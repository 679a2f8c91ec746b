"""Running an audit: every checklist item of issue 4, computed from one config.

:func:`run_audit` calls the library (derivations, the certificate engine, the
necessary conditions, the observer map, the learned-coverage measurement) and
turns each result into a :class:`certify.checklist.CheckItem`.  The verdict is
:func:`certify.checklist.decide`, which can say "certified" only when
``certify.exact.verify`` (looked up at call time, never cached) returned
``valid`` for a certificate of exactly the configured system and interval.

A part of the library that is not available yet, or that raises, gives an
``inconclusive``/``skip`` item naming the reason; it never gives a pass.
Bad input (:class:`CertifyError`) propagates so the CLI exits 2.
"""
from __future__ import annotations

import importlib
import math
import time
import traceback
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any, Callable

import numpy as np

from certify.checklist import CheckItem, Status, Verdict, decide, exactly_verified
from certify.config import REPORTING_ITEMS, AuditConfig, decimal_text
from certify.console import log
from certify.errors import CertifyError

#: The derivations Theorem 1 rests on, in the paper's order: the sampled timing,
#: the student law in (e, w) coordinates, A_d of (Ad) and the convexity lemma.
#: The audit re-derives these (about half a second of sympy); the rest of the
#: registry is checked by ``certify derive`` and the test suite.
THEOREM_CHAIN = ("x1d", "x2d", "dxid", "dreplace", "x2rfact", "factor", "qdelta", "wrho", "erec", "au", "wrec", "Ad", "convexity")

# Figure file names, shared with certify.report.figures.
FIG_FROZEN = "frozen_spectral_radius.png"
FIG_MARGIN = "endpoint_margin.png"
FIG_FRONTIER = "frontier.png"
FIG_ELLIPSOID = "lyapunov_ellipsoid.png"
FIG_OBSERVER = "observer_map.png"


@dataclass(frozen=True)
class AuditResult:
    """Everything a report needs: the config, the items, the verdict and the raw engine results."""

    config: AuditConfig
    items: tuple[CheckItem, ...]
    verdict: Verdict
    certificate: Any = None
    verification: Any = None
    seconds: float = 0.0
    raw: dict[str, Any] = field(default_factory=dict, compare=False)

    @property
    def exit_code(self) -> int:
        return int(self.verdict.exit_code)

    def item(self, item_id: str) -> CheckItem:
        for i in self.items:
            if i.id == item_id:
                return i
        raise KeyError(item_id)


def _engine(name: str):
    """Import ``certify.<name>`` or return None when that part of the engine has not landed."""
    full = f"certify.{name}"
    try:
        return importlib.import_module(full)
    except ModuleNotFoundError as exc:
        if exc.name == full:  # the module itself is missing; a missing dependency inside it is a bug
            return None
        raise


def _fmt(x: Any, digits: int = 6) -> str:
    if isinstance(x, Fraction):
        return f"{float(x):.{digits}g}"
    if x is None:
        return "n/a"
    try:
        return f"{float(x):.{digits}g}"
    except (TypeError, ValueError):
        return str(x)


class _Checks:
    """Collects items; a check that raises a non-input error becomes an inconclusive item."""

    def __init__(self) -> None:
        self.items: list[CheckItem] = []
        self.raw: dict[str, Any] = {}

    def run(self, item_id: str, title: str, required: bool, figure: str | None, body: Callable[[], tuple]) -> None:
        start = time.perf_counter()
        try:
            status, detail, *rest = body()
            data = rest[0] if rest else {}
        except CertifyError:
            raise
        except Exception as exc:  # noqa: BLE001 - one broken check must not hide the others; it can only lower the verdict
            log(f"audit: check {item_id} raised {type(exc).__name__}: {exc}")
            log(traceback.format_exc().rstrip())
            status, detail, data = Status.INCONCLUSIVE, f"internal error in this check: {type(exc).__name__}: {exc}", {}
        data = dict(data)
        data["seconds"] = time.perf_counter() - start
        self.items.append(CheckItem(item_id, title, status, detail, figure=figure, required=required, data=data))


def run_audit(config: AuditConfig, *, search_max: bool = True, extended: bool = False) -> AuditResult:
    """Run every checklist item on ``config``; see the module docstring.

    ``extended`` (used for ``--out``) also searches the smallest rho_U at which a
    switching witness exists for this rho_L (a few seconds), for the report's ranges.
    """
    t0 = time.perf_counter()
    system, (lo, hi) = config.system, config.rho
    checks = _Checks()
    raw = checks.raw

    # 1. timing convention and derivation consistency -------------------------
    def derivations():
        from certify.derivations import get

        results, missing = [], []
        for label in THEOREM_CHAIN:
            try:
                results.append((label, get(label).holds()))
            except KeyError:
                missing.append(label)
        bad = [label for label, ok in results if not ok]
        if bad:
            return Status.FAIL, f"derived form differs from the paper's for: {', '.join(bad)}"
        if missing:
            return Status.INCONCLUSIVE, f"derivations missing: {', '.join(missing)}"
        return Status.PASS, (f"{len(results)} derivations behind Theorem 1 hold in sympy: {', '.join(THEOREM_CHAIN)} "
                             "(every other identity: `certify derive`)")

    checks.run("derivations", "timing convention (x1d, x2d, dxid) and derivation consistency of A_d (Ad)", True, None, derivations)

    # 2-4. endpoint LMI, exact re-verification, margins ------------------------
    lmi_mod, exact_mod = _engine("lmi"), _engine("exact")
    result = None
    t_certify = time.perf_counter()
    if lmi_mod is not None:
        try:
            result = lmi_mod.certify_interval(system, lo, hi)
        except CertifyError:
            raise
        except Exception as exc:  # noqa: BLE001 - reported as inconclusive items below
            log(f"audit: certify_interval raised {type(exc).__name__}: {exc}")
            raw["certify_error"] = f"{type(exc).__name__}: {exc}"
    raw["certify_result"] = result
    raw["certify_seconds"] = time.perf_counter() - t_certify
    lmi_sol = getattr(result, "lmi", None)
    certificate = getattr(result, "certificate", None)

    def lmi():
        if lmi_mod is None:
            return Status.INCONCLUSIVE, "certify.lmi is not available"
        if lmi_sol is None:
            why = getattr(result, "reason", "") or raw.get("certify_error", "") or "solver returned nothing"
            return Status.INCONCLUSIVE, f"no LMI solved ({why})"
        margin = float(getattr(lmi_sol, "margin", float("nan")))
        status = str(getattr(lmi_sol, "status", "?"))
        detail = (
            f"solver {getattr(lmi_sol, 'solver', '?')} status {status}, maximised margin {margin:.6g} "
            f"(normalised P, Tc-scaled) in {float(getattr(lmi_sol, 'seconds', 0.0)):.3g} s; a hint only, the exact check decides"
        )
        ok = np.isfinite(margin) and margin > 0
        return (Status.PASS if ok else Status.FAIL), detail, {"margin": margin, "status": status}

    checks.run("lmi", f"endpoint LMIs (lmi) feasible at rho = {decimal_text(lo)} and {decimal_text(hi)} (cvxpy + Clarabel)", False, FIG_MARGIN, lmi)

    verification = None
    if exact_mod is not None and certificate is not None:
        # Looked up on the module at call time: the exact verifier is the only source of "valid".
        verification = exact_mod.verify(certificate)
    raw["verification"] = verification

    def exact():
        if exact_mod is None:
            return Status.INCONCLUSIVE, "certify.exact is not available"
        if certificate is None:
            verdict = getattr(result, "verdict", None)
            reason = getattr(result, "reason", "") or raw.get("certify_error", "")
            return Status.INCONCLUSIVE, f"no exactly valid candidate certificate (engine: {verdict or 'none'}{': ' + reason if reason else ''})"
        ok, why = exactly_verified(verification, certificate, system, config.rho)
        if ok:
            return Status.PASS, f"P rationalised and checked in exact rational arithmetic at both endpoints; certificate sha256 {certificate.sha256()[:16]}..."
        return Status.INCONCLUSIVE, why

    checks.run("exact", "exact rational re-verification of P > 0 and P - A_d^T P A_d > 0 at both endpoints", True, None, exact)

    def margins():
        if verification is None:
            return Status.INCONCLUSIVE, "no exact verification result"
        lam = getattr(verification, "lambda_min_P_lower", None)
        ends = tuple(getattr(verification, "endpoint_margin_lower", ()) or ())
        if lam is None or len(ends) != 2:
            return Status.INCONCLUSIVE, "exact verification did not report rigorous lower bounds"
        ok = getattr(verification, "valid", None) is True and lam > 0 and all(m > 0 for m in ends)
        detail = (
            f"rigorous lower bounds: lambda_min(P) >= {_fmt(lam)}, lambda_min(P - A^T P A) >= "
            f"{_fmt(ends[0])} at rho = {decimal_text(lo)} and >= {_fmt(ends[1])} at rho = {decimal_text(hi)}"
        )
        return (Status.PASS if ok else Status.INCONCLUSIVE), detail, {"lambda_min_P": lam, "endpoint_margins": ends}

    checks.run("margins", "lambda_min(P) and endpoint margins (rigorous lower bounds)", True, FIG_ELLIPSOID, margins)

    def supplied():
        if config.supplied_P is None:
            return Status.SKIP, "no supplied P ([certificate] P)"
        from certify.certificate import load

        cert = load(config.supplied_P)  # CertificateFormatError -> exit 2
        raw["supplied_certificate"] = cert
        if cert.system.as_dict() != system.as_dict():
            return Status.FAIL, f"the supplied certificate is for {cert.system!r}, not the configured system"
        pa = _engine("paper_audit")
        # the appendix audit: symmetry, lambda_min(P), endpoint minima, gamma; validity from certify.exact only
        audit = pa.audit_matrix(system, config.rho, cert.P) if pa is not None and hasattr(pa, "audit_matrix") else None
        ver = exact_mod.verify(Certificate_for(cert, config.rho)) if exact_mod is not None else None
        if ver is None:
            return Status.INCONCLUSIVE, "certify.exact is not available"
        ok = getattr(ver, "valid", None) is True
        detail = f"{config.supplied_P}: " + ("exactly valid on the configured interval" if ok else "NOT valid: " + "; ".join(ver.reasons))
        if audit is not None:
            ends = audit.endpoint_min_eigs
            detail += (f"; symmetric {audit.symmetric}, lambda_min(P) = {audit.lambda_min_P:.5g}, endpoint minima of P - A^T P A "
                       f"{ends[0]:.5g} and {ends[1]:.5g}, gamma = {_fmt(audit.gamma, 8)} (appendix 'Numerical certificate audit')")
        return (Status.PASS if ok else Status.FAIL), detail, {"valid": ok}

    checks.run("supplied-P", "audit of a supplied P file (appendix, 'Numerical certificate audit')", False, None, supplied)

    contraction = _engine("contraction")

    def gamma():
        if certificate is None or verification is None:
            return Status.SKIP, "no certificate"
        if contraction is not None and hasattr(contraction, "gamma_of"):
            g = contraction.gamma_of(system, config.rho, certificate.P)
            value = None if g is None else float(getattr(g, "gamma", g))
            source = "certify.contraction.gamma_of"
        else:
            value = getattr(verification, "gamma", None)
            source = "certify.exact (float estimate)"
        upper = getattr(verification, "gamma_upper", None)
        if value is None:
            return Status.INCONCLUSIVE, "gamma not available for this P"
        detail = f"gamma = {float(value):.10g} ({source}: smallest gamma with A^T P A <= gamma^2 P at both endpoints, this P)"
        if upper is not None:
            detail += f"; gamma <= {upper:.10g} proved exactly (A^T P A < g2 P in rationals)"
        ok = 0 < float(value) < 1 and (upper is None or upper < 1)
        return (Status.PASS if ok else Status.FAIL), detail, {"gamma": float(value), "gamma_upper": upper}

    checks.run("gamma", "contraction factor gamma < 1 of the certified P", False, None, gamma)

    def iss():
        if certificate is None or verification is None:
            return Status.SKIP, "no certificate"
        data: dict[str, Any] = {}
        proved = None
        if contraction is not None and hasattr(contraction, "proved_iss_constant"):
            proved = contraction.proved_iss_constant(verification, certificate.P)
        if contraction is not None and hasattr(contraction, "iss_constant"):
            c = contraction.iss_constant(system, config.rho, certificate.P)
            if c is None:
                return Status.FAIL, "no ISS constant: gamma >= 1 or P not > 0 for this P"
            value = float(getattr(c, "constant", getattr(c, "value", c)))
            detail = f"ultimate-bound constant sqrt(B^T P B)/(sqrt(lambda_min P)(1 - gamma)) = {value:.6g} (iss), this P"
            if proved is not None:
                detail += f"; <= {float(proved):.6g} from the exactly proved lambda_min(P) and gamma bounds"
                data["iss_constant_upper"] = float(proved)
        else:
            upper = getattr(verification, "gamma_upper", None)
            lam = getattr(verification, "lambda_min_P_lower", None)
            if upper is None or lam is None or lam <= 0 or upper >= 1:
                return Status.INCONCLUSIVE, "no proved gamma < 1 and lambda_min(P) > 0 for this P"
            # (iss) with B = [0, 1, 0]^T: sqrt(B^T P B) = sqrt(P_22); bounded above with the proved bounds
            value = float(np.sqrt(float(certificate.P[1][1])) / (np.sqrt(float(lam)) * (1.0 - upper)))
            detail = (f"ultimate-bound constant of (iss) <= {value:.6g} from the proved lambda_min(P) lower bound "
                      f"and gamma upper bound (B = [0, 1, 0]^T), this P")
        data["iss_constant"] = value
        if config.residuals is not None and contraction is not None and hasattr(contraction, "ultimate_bound"):
            r = config.residuals
            ub = contraction.ultimate_bound(system, config.rho, r.nu_bar, r.eps_u_bar, r.a_max)
            where = f"nu_bar={decimal_text(r.nu_bar)}, eps_u_bar={decimal_text(r.eps_u_bar)}, a_max={decimal_text(r.a_max)}"
            if ub is None:
                detail += f"; no ultimate bound for {where} (no optimised ISS constant)"
            else:
                ub_value = float(getattr(ub, "bound", getattr(ub, "value", ub)))
                g_bar = getattr(ub, "g_bar", None)
                detail += (f"; limsup |xi|_2 <= {ub_value:.6g} for {where}"
                           + (f" (g_bar = {_fmt(g_bar)} from (g), best ISS constant {_fmt(getattr(ub, 'constant', None))})" if g_bar is not None else ""))
                data["ultimate_bound"] = ub_value
        ok = bool(np.isfinite(value) and value > 0)
        return (Status.PASS if ok else Status.FAIL), detail, data

    checks.run("iss", "ISS / ultimate-bound constant of (iss) is finite", False, None, iss)

    # 7-8. necessary conditions --------------------------------------------------
    necessary = _engine("necessary")

    def frozen():
        if necessary is None:
            return Status.INCONCLUSIVE, "certify.necessary is not available"
        fi = necessary.frozen_interval(system)
        raw["frozen_interval"] = fi
        pieces = [tuple(p) for p in getattr(fi, "pieces_float", ())]
        data = {"frozen": (0.0, getattr(fi, "upper_float", None)), "pieces": pieces}
        text = "A_d(rho) Schur stable for frozen rho in " + (" U ".join(f"({a:.6g}, {b:.6g})" for a, b in pieces) or "no rho > 0") + " (Jury conditions, closed form)"
        # the endpoints are decided exactly; the float pieces only tell whether an unstable gap lies between them
        ends_ok = [necessary.frozen_schur_exact(system, r) for r in (lo, hi)]
        if not all(ends_ok):
            bad = [decimal_text(r) for r, ok in zip((lo, hi), ends_ok) if not ok]
            return Status.FAIL, f"{text}; A_d is not Schur stable at rho = {', '.join(bad)} (exact Jury test), so no certificate can exist", data
        one_piece = any(a < float(lo) and float(hi) < b for a, b in pieces)
        from certify.tolerances import AUDIT_FROZEN_NEAR

        near = any(abs(e - float(r)) <= AUDIT_FROZEN_NEAR * max(1.0, abs(float(r))) for p in pieces for e in p for r in (lo, hi) if math.isfinite(e))
        if one_piece:
            return Status.PASS, f"{text}; contains [{decimal_text(lo)}, {decimal_text(hi)}]", data
        if near:
            return Status.INCONCLUSIVE, f"{text}; an interval end is within float precision of a piece end", data
        return Status.FAIL, f"{text}; a constant rho inside [{decimal_text(lo)}, {decimal_text(hi)}] is unstable, so no certificate can exist", data

    checks.run("frozen", "frozen-rho necessary condition: A_d(rho) Schur stable on the whole interval", True, FIG_FROZEN, frozen)

    def switching():
        if necessary is None:
            return Status.INCONCLUSIVE, "certify.necessary is not available"
        witness = necessary.refute_switching(system, lo, hi)
        raw["switching_witness"] = witness
        if witness is None:
            return Status.PASS, "no endpoint switching sequence with spectral radius > 1 found (search bounded; absence is not a proof)"
        blocks = getattr(witness, "blocks", ())
        seq = " ".join(f"A({decimal_text(Fraction(r))})^{n}" for r, n in reversed(blocks)) or str(witness)
        radius = getattr(witness, "spectral_radius", None)
        proved = getattr(witness, "radius", None)
        detail = (f"switching witness: the product {seq} has spectral radius {_fmt(radius, 10)}"
                  + (f" >= {_fmt(proved, 10)} > 1 (proved exactly)" if proved is not None else " > 1")
                  + ", so no certificate of any kind exists for this interval")
        wj = witness.to_json() if hasattr(witness, "to_json") else {"witness": str(witness)}
        return Status.FAIL, detail, {"witness": wj}

    checks.run("switching", "arbitrary-switching refutation search between the endpoints", True, FIG_FROZEN, switching)

    interval_mod = _engine("interval")

    def max_interval():
        if not search_max:
            return Status.SKIP, "maximal-interval search disabled"
        if interval_mod is None:
            return Status.SKIP, "certify.interval is not available"
        search = interval_mod.max_upper(system, lo)
        raw["max_upper"] = search
        rho_u = getattr(search, "rho_hi", None)
        bracket = getattr(search, "bracket", None)
        if rho_u is None:
            return Status.INCONCLUSIVE, f"no certifiable rho_U found for rho_L = {decimal_text(lo)}"
        rho_u = Fraction(rho_u)
        detail = f"rho_U* = {_fmt(rho_u, 8)} exactly verified for rho_L = {decimal_text(lo)} (bracket {_fmt_bracket(bracket)})"
        status = Status.PASS if rho_u >= hi else Status.FAIL
        if status is Status.FAIL:
            detail += f"; below the configured rho_U = {decimal_text(hi)}"
        else:
            detail += f"; {float(rho_u / hi):.3g} x the configured rho_U"
        data: dict[str, Any] = {"rho_U_max": rho_u}
        if hasattr(interval_mod, "min_lower"):
            low = interval_mod.min_lower(system, hi)
            raw["min_lower"] = low
            if getattr(low, "rho_lo", None) is not None:
                data["rho_L_min"] = Fraction(low.rho_lo)
                detail += f"; in the other direction, rho_L* = {_fmt(low.rho_lo, 8)} for rho_U = {decimal_text(hi)}"
        return status, detail, data

    checks.run("max-interval", f"maximal certifiable rho_U for rho_L = {decimal_text(lo)}", False, FIG_FRONTIER, max_interval)

    if extended and necessary is not None and hasattr(necessary, "refutation_threshold"):
        start = raw.get("max_upper")
        start_hi = getattr(start, "rho_hi", None) or hi
        try:
            raw["refutation_threshold"] = necessary.refutation_threshold(system, lo, start_hi)
        except CertifyError:
            raise
        except Exception as exc:  # noqa: BLE001 - only the report's ranges use it
            log(f"audit: refutation threshold search raised {type(exc).__name__}: {exc}")

    # 10. observer map ------------------------------------------------------------
    def observer():
        if config.observer is None:
            return Status.SKIP, "no [observer] table in the config"
        omap = _engine("observer_map")
        if omap is None:
            return Status.SKIP, "certify.observer_map is not available"
        a_vals, L_vals = config.observer.a, config.observer.L
        if hasattr(omap, "jury"):
            # exact Jury test of the sampled DOB loop at exact (a, L, k1, k2, Tc): (strictly stable, marginal)
            verdicts = [[omap.jury(a, L, system.k1, system.k2, system.Tc) for L in L_vals] for a in a_vals]
            state = [["stable" if v[0] else "marginal" if v[1] else "unstable" for v in row] for row in verdicts]
            how = "exact Jury test"
        else:
            state = [["stable" if float(omap.spectral_radius(float(a), float(L), float(system.k1), float(system.k2), float(system.Tc))) < 1
                      else "unstable" for L in L_vals] for a in a_vals]
            how = "float spectral radius"
        raw["observer_state"] = (a_vals, L_vals, state)
        parts = []
        for j, L in enumerate(L_vals):
            text = []
            for kind in ("unstable", "marginal"):
                hit = [a for i, a in enumerate(a_vals) if state[i][j] == kind]
                if hit:
                    text.append(f"{kind} for a in {{{', '.join(decimal_text(a) for a in hit)}}}")
            parts.append(f"L={decimal_text(L)}: " + ("stable for every a" if not text else ", ".join(text)))
        any_bad = any(v != "stable" for row in state for v in row)
        detail = "; ".join(parts) + f" (sampled nominal DOB of (dobcontrol)-(dob), constant a, d; {how}; marginal: a root on the unit circle)"
        return (Status.FAIL if any_bad else Status.PASS), detail, {"state": state}

    checks.run("observer", "observer (DOB) stability for the configured L over the a grid", False, FIG_OBSERVER, observer)

    # 11. empirical rho coverage ----------------------------------------------------
    def coverage():
        if config.student.model is None:
            return Status.SKIP, "no trained student given ([student] model)"
        cov_mod = _engine("learn.coverage")
        if cov_mod is None:
            return Status.SKIP, "certify.learn.coverage is not available"
        res = cov_mod.measure_coverage(config.student.model, dataset=config.student.dataset, rho=(lo, hi), show=False)
        frac = float(res.coverage)
        raw["coverage"] = res
        leaving = len(getattr(res, "leaving", ()) or ())
        detail = (f"{100 * frac:.4f}% of {getattr(res, 'n_valid', '?')} valid histories ({getattr(res, 'source', '?')}) have rho in "
                  f"[{decimal_text(lo)}, {decimal_text(hi)}]; {leaving} trajectories leave it (evidence, not proof; "
                  "meaningful only on data independent of the training set)")
        from certify.tolerances import AUDIT_MIN_COVERAGE

        return (Status.PASS if frac >= AUDIT_MIN_COVERAGE else Status.FAIL), detail, {"coverage": frac}

    checks.run("coverage", "empirical rho coverage of the trained student on its dataset", False, None, coverage)

    # 12. the paper's reporting checklist -------------------------------------------
    answers = config.reporting_answers
    coverage_item = checks.items[-1]
    for key, what in REPORTING_ITEMS:
        if key == "certificate_interval":
            checks.items.append(CheckItem(f"report.{key}", f"reporting: {what}", Status.PASS,
                                          f"rho in [{decimal_text(lo)}, {decimal_text(hi)}] from [certificate] rho", required=False))
            continue
        if key == "empirical_fraction" and "coverage" in coverage_item.data:  # measured: the answer, whatever its value
            checks.items.append(CheckItem(f"report.{key}", f"reporting: {what}", Status.PASS, f"measured: {coverage_item.detail}", required=False))
            continue
        if key in answers:
            checks.items.append(CheckItem(f"report.{key}", f"reporting: {what}", Status.PASS, answers[key], required=False))
        else:
            checks.items.append(CheckItem(f"report.{key}", f"reporting: {what}", Status.FAIL, f"MISSING: add reporting.{key} to the config", required=False))

    verified = exactly_verified(verification, certificate, system, config.rho)
    verdict = decide(checks.items, verified)
    return AuditResult(
        config=config,
        items=tuple(checks.items),
        verdict=verdict,
        certificate=certificate if verified[0] else certificate,
        verification=verification,
        seconds=time.perf_counter() - t0,
        raw=raw,
    )


def Certificate_for(cert: Any, rho: tuple[Fraction, Fraction]) -> Any:
    """The supplied P on the configured interval (the file's own interval may differ)."""
    from certify.certificate import Certificate

    return Certificate(system=cert.system, rho=rho, P=cert.P, meta=getattr(cert, "meta", {}))


def _fmt_bracket(bracket: Any) -> str:
    if not bracket:
        return "n/a"
    try:
        a, b = bracket
        return f"[{_fmt(a, 8)}, {_fmt(b, 8)}]"
    except (TypeError, ValueError):
        return str(bracket)


__all__ = ["AuditResult", "run_audit", "FIG_FROZEN", "FIG_MARGIN", "FIG_FRONTIER", "FIG_ELLIPSOID", "FIG_OBSERVER"]
