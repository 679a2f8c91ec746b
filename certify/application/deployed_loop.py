"""The deployed loop, proved: one call from the paper's configuration to what is proved and what is not.

Theorem 1 proves the unsaturated loop with rho in [rho_L, rho_U] and a, d constant.  The deployed
loop adds three facts that :func:`deployed_loop` settles, each by exact rational arithmetic:

1. **rho coverage by construction** (:mod:`certify.engine.region.clip`): the clip of (alphaout) puts rho in
   the box [a_min alpha_L, a_max alpha_U] for any network; is the box certified?  If not, the
   recommended widest certified clip, and the a-range the given clip protects.
2. **no saturation** (:mod:`certify.engine.region.certificate`, :mod:`certify.engine.region.lmi`): a regional
   certificate E = {xi^T P xi <= 1}, invariant on the box and with |u| <= u_max on it; the admissible
   reference step, regime jump, d-step and a-step, each with its own optimum over P.
3. **regime changes** (:mod:`certify.engine.region.dwell`): the dwell time N* for jumps of a given size,
   the post-switch envelope, sustained drift rates, the ultimate bound with (g) residuals; which
   scenarios of Section 7 lie inside the theorem (:mod:`certify.sim.scenario_coverage`).

When the given clip's box has no quadratic certificate (the paper's clip (0.5, 12)), (2) and (3) for the given
clip come from the unit ball of a convex norm (:mod:`certify.deployed_convex`, ``certify.convex-region/1``); the
ellipsoid analysis then runs on the recommended clip, beside it.

Falsification in simulation (:mod:`certify.sim.falsify`) is evidence, never a proof: it tries to
break every claim at 0.99 of its bound and reports the conservatism ratio.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any

from certify import deployed_convex
from certify.display import Displayed
from certify.engine.classes import class_of
from certify.engine.rational import round_down
from certify.engine.region import certificate as region_file
from certify.engine.region import clip as clip_mod
from certify.engine.region import dwell
from certify.engine.region import lmi as region_lmi
from certify.engine.region.domain import Domain
from certify.engine.region.tradeoff import TradeoffPoint, default_margins, tradeoff
from certify.engine.system import SampledSystem
from certify.numbers import format_exact, format_lower_bound, format_upper_bound, short_text
from certify.sim import falsify as falsify_mod
from certify.sim import scenario_coverage
from certify.sim.schedules import A_RATE, D_RATE
from certify.verdict import Verdict

#: fractions of the admissible regime jump at which the dwell curve N*(J) is reported
DWELL_CURVE = (Fraction(1, 4), Fraction(1, 2), Fraction(3, 4), Fraction(9, 10))


def _f(x) -> Any:
    return None if x is None else format_exact(Fraction(x))


@dataclass(frozen=True, repr=False)
class DeployedLoopResult(Displayed):
    """Everything a report or CLI needs; exact values are Fractions, ``to_json`` writes them as rational strings."""

    system: SampledSystem
    domain: Domain
    rate_limits: tuple[float, float]
    box: clip_mod.BoxVerdict
    recommended: clip_mod.ClipRecommendation
    certified_clips: tuple  # points of the frontier alpha_U*(alpha_L) (only when the given box is not certified)
    protected: clip_mod.ProtectedRange | None
    uniform_a_range: tuple | None
    analysed_clip: tuple | None
    analysed_reason: str
    region: region_lmi.RegionResult | None
    own_optima: dict = field(default_factory=dict)
    dwell: dwell.DwellResult | None = None
    dwell_curve: tuple = ()
    drift_rates: tuple | None = None
    scenarios: tuple = ()
    falsification: falsify_mod.FalsificationSummary | None = None
    tradeoff: tuple = ()
    convex: deployed_convex.ConvexRegion | None = None  # the given clip's convex region (no quadratic box)
    convex_falsification: deployed_convex.ConvexEvidence | None = None
    proved: tuple = ()
    not_proved: tuple = ()
    evidence: tuple = ()

    @property
    def certificate(self):
        return None if self.region is None else self.region.certificate

    @property
    def convex_certificate(self):
        """The given clip's ``certify.convex-region/1`` certificate, exactly valid, or None."""
        return None if self.convex is None else self.convex.certificate

    def _summary(self) -> str:
        box = "certified" if self.box.certified else "not certified"
        cert = self.certificate
        region = (
            "no regional certificate"
            if cert is None
            else (
                f"step {float(cert.claims.reference_step):.4g}, jump {float(cert.claims.regime_jump):.4g}, "
                f"N* {None if self.dwell is None else self.dwell.samples}"
            )
        )
        clip = None if self.analysed_clip is None else tuple(float(x) for x in self.analysed_clip)
        return f"box {box}, analysed clip {clip}: {region}"

    def _repr_markdown_(self) -> str:
        lines = [f"**Deployed loop** ({self._summary()})", "", "Proved:"] + [f"- {s}" for s in self.proved]
        lines += ["", "Not proved:"] + [f"- {s}" for s in self.not_proved]
        return "\n".join(lines + ["", "Evidence only:"] + [f"- {s}" for s in self.evidence])

    def to_json(self) -> dict:
        cert = self.certificate
        return {
            "system": self.system.as_dict(),
            "domain": self.domain.as_dict(),
            "rate_limits": {"d_per_second": self.rate_limits[0], "a_per_second": self.rate_limits[1]},
            "rho_box": self.box.to_json(),
            "recommended_clip": self.recommended.to_json(),
            "certified_clips": [p.to_json() for p in self.certified_clips],
            "protected_a_range": None if self.protected is None else self.protected.to_json(),
            "uniform_a_range": None if self.uniform_a_range is None else [_f(x) for x in self.uniform_a_range],
            "analysed_clip": None if self.analysed_clip is None else [_f(x) for x in self.analysed_clip],
            "analysed_reason": self.analysed_reason,
            "region": None if self.region is None else self.region.to_json(),
            "region_certificate": None if cert is None else cert.to_json(),
            "convex_region": None if self.convex is None else self.convex.to_json(),
            "convex_falsification": None if self.convex_falsification is None else self.convex_falsification.to_json(),
            "own_optima": {k: v.to_json() for k, v in self.own_optima.items()},
            "dwell": None if self.dwell is None else self.dwell.to_json(),
            "dwell_curve": [d.to_json() for d in self.dwell_curve],
            "drift_rates": None
            if self.drift_rates is None
            else {"d_per_second": _f(self.drift_rates[0]), "a_per_second": _f(self.drift_rates[1])},
            "scenarios": [s.to_json() for s in self.scenarios],
            "scenario_summary": scenario_coverage.summary(self.scenarios),
            "falsification": None if self.falsification is None else self.falsification.to_json(),
            "tradeoff": [p.to_json() for p in self.tradeoff],
            "proved": list(self.proved),
            "not_proved": list(self.not_proved),
            "evidence": list(self.evidence),
        }


def _alpha_L_grid(domain: Domain) -> list[Fraction]:
    """alpha_L from the given clip's alpha_L up to 1/a_max (the largest that keeps the correct estimates), 5 points."""
    lo, hi = domain.clip[0], 1 / domain.a_range[1]
    lo, hi = min(lo, hi), max(lo, hi)
    return sorted({round_down(lo + (hi - lo) * Fraction(i, 4), 4) for i in range(5)})


def _analysed_clip(box, recommended, region_clip):
    if region_clip is not None:
        return clip_mod.clip_range(region_clip), "the clip requested for the regional analysis"
    if box.certified:
        return box.clip, "the given clip: its rho box has a quadratic certificate"
    if recommended.clip is not None:
        return recommended.clip, (
            "the recommended clip: the ellipsoid needs a quadratically certified "
            "box, and the given clip's rho box has no quadratic certificate"
        )
    return None, "no certified clip contains [1/a_max, 1/a_min]: no regional analysis"


def _own_optima(system: SampledSystem, dom: Domain, c_max: float, budget: tuple) -> dict:
    small = region_lmi.SMALL_CONTRACTION * c_max
    out = {
        kind: region_lmi.solve_region(system, dom, kind, contraction=small)
        for kind in ("reference_step", "regime_jump", "initial_set")
    }
    best = region_lmi.best_dwell(system, dom, budget, c_max)
    if best is not None:
        out["dwell"] = best
    return out


def _dwell_budget(dom: Domain, dwell_jump: Any, region_result) -> tuple:
    """The regime-change mass J the dwell time is stated for: ``dwell_jump``, else a full-range d-jump, else half the
    admissible jump; as the budget (J, None) of :func:`certify.engine.region.certificate.dwell_masses`, so the proof
    budgets every a-change that mass admits (sum |Delta a| <= J / X_E), not d-changes only."""
    if dwell_jump is not None:
        return Fraction(dwell_jump), None
    width = dom.d_range[1] - dom.d_range[0]
    jump = region_result.certificate.claims.regime_jump if region_result.valid else None
    if width > 0 and (jump is None or width < jump):
        return width, None
    return (jump / 2 if jump is not None else width), None


def deployed_loop(
    system: SampledSystem,
    a_range: Any,
    d_range: Any,
    u_max: Any,
    clip: Any,
    rate_limits: tuple = (D_RATE, A_RATE),
    residuals: Any = None,
    *,
    certifier: clip_mod.Certifier = clip_mod.QUADRATIC,
    box_certifier: clip_mod.Certifier | None = None,
    region_clip: Any = None,
    dwell_jump: Any = None,
    convex_region: bool = True,
    scenarios: bool = True,
    falsify: bool = True,
    greedy: bool = True,
    tradeoff_points: int = 6,
    own_optima: bool = True,
    protected_links: int = 10,
) -> DeployedLoopResult:
    """Settle coverage, saturation and regime changes for the deployed loop (see the module docstring).

    ``certifier`` decides the intervals of the clip analysis and must be quadratic for the regional
    certificate (its E is an ellipsoid); ``box_certifier`` (default: ``certifier``) decides assumption (1)
    alone and may be stronger (e.g. :func:`certify.engine.classes.certifier`: quadratic, then SOS).
    ``residuals``: None or (nu_bar, eps_u_bar) of (g).  ``region_clip`` overrides the clip the regional
    analysis uses (default: the given clip if its box is certified, else the recommended clip).
    ``convex_region``: when the given clip's box has no quadratic certificate (and is not refuted), solve the
    convex regional certificate on the given clip too (:mod:`certify.deployed_convex`, about 1 s).  ``greedy``
    adds the greedy-u and greedy-V adversaries to both falsifications (compiled into the simulator's loop: about
    0.5 s on the paper's clip).  The remaining switches skip parts (scenario classification, falsification, the
    trade-off curve, the own optima) or bound the work of the protected-range chain (links each way; 0 skips it).
    """
    domain = Domain.of(a_range, d_range, clip, u_max)
    res = (
        None
        if residuals is None
        else (residuals if isinstance(residuals, dwell.Residuals) else dwell.Residuals.of(*residuals))
    )
    quadratic_box, base = _coverage(system, domain, rate_limits, certifier, box_certifier, protected_links)
    analysed, reason = _analysed_clip(quadratic_box, base["recommended"], region_clip)
    wanted = convex_region and not quadratic_box.certified and base["box"].result.verdict is not Verdict.REFUTED
    convex = deployed_convex.solve(system, domain) if wanted else None
    evidence = deployed_convex.falsify(convex, greedy=greedy) if falsify and convex else None
    base.update(analysed_clip=analysed, analysed_reason=reason, convex=convex, convex_falsification=evidence)
    if analysed is None:
        return _finish(DeployedLoopResult(region=None, **base))
    dom = domain.with_clip(analysed)
    c_max = region_lmi.max_contraction(system, dom)
    if c_max is None:
        return _finish(
            DeployedLoopResult(region=None, **{**base, "analysed_reason": reason + "; its box has no certificate"})
        )
    main = region_lmi.solve_region(system, dom, "balanced", c_max=c_max)
    budget = _dwell_budget(dom, dwell_jump, main)
    if main.valid and main.certificate is not None:
        main = region_lmi.with_dwell_budget(main.certificate, budget)
    extra = _regime_analysis(system, dom, main, budget, res, rate_limits) if main.valid else {}
    if main.valid and main.certificate is not None and scenarios:
        extra["scenarios"] = tuple(scenario_coverage.scenario_coverage(main.certificate))
    if main.valid and main.certificate is not None and falsify:
        extra["falsification"] = falsify_mod.falsify(main.certificate, greedy=greedy)
    recommended = base["recommended"]
    points: tuple[TradeoffPoint, ...] = ()
    if tradeoff_points and recommended.margin is not None and recommended.criterion == "balanced":
        points = tuple(tradeoff(system, domain, default_margins(recommended.margin, tradeoff_points)))
    optima = _own_optima(system, dom, c_max, budget) if own_optima else {}
    return _finish(DeployedLoopResult(region=main, own_optima=optima, tradeoff=points, **extra, **base))


def _coverage(system, domain: Domain, rate_limits, certifier, box_certifier, protected_links: int) -> tuple:
    """Assumption (1), the rho coverage of the clip: (the quadratic box verdict, the result's coverage fields):
    the clip's box, the recommended clip, certified clips when the box is not, the protected and uniform a ranges."""
    quadratic_box = clip_mod.certify_box(system, domain.a_range, domain.clip, certifier)
    box = (
        quadratic_box
        if box_certifier is None or quadratic_box.certified
        else clip_mod.certify_box(system, domain.a_range, domain.clip, box_certifier)
    )
    recommended = clip_mod.recommend_clip(system, domain.a_range, certifier)
    frontier = (
        () if box.certified else tuple(clip_mod.clip_frontier(system, domain.a_range, _alpha_L_grid(domain), certifier))
    )
    protected = (
        clip_mod.protected_a_range(system, domain.clip, certifier, max_links=protected_links)
        if protected_links
        else None
    )
    uniform = clip_mod.uniform_a_range(system, domain.clip, domain.a_range[1], certifier)
    base = dict(
        system=system,
        domain=domain,
        rate_limits=tuple(float(r) for r in rate_limits),
        box=box,
        recommended=recommended,
        certified_clips=frontier,
        protected=protected,
        uniform_a_range=uniform,
    )
    return quadratic_box, base


def _regime_analysis(system, dom, main, budget, residuals, rate_limits) -> dict:
    cert = main.certificate
    x2_bound = cert.claims.x2_bound
    theorem = dwell.dwell_theorem(
        system, dom, cert.P, cert.gamma_squared, *region_file.dwell_masses(budget, x2_bound), residuals
    )
    curve = tuple(
        dwell.dwell_theorem(
            system,
            dom,
            cert.P,
            cert.gamma_squared,
            *region_file.dwell_masses((f * cert.claims.regime_jump, None), x2_bound),
        )
        for f in DWELL_CURVE
    )
    return {
        "dwell": theorem,
        "dwell_curve": curve,
        "drift_rates": dwell.admissible_drift_rates(system, dom, cert.P, cert.gamma_squared),
    }


def _finish(result: DeployedLoopResult) -> DeployedLoopResult:
    proved, not_proved, evidence = statements(result)
    object.__setattr__(result, "proved", tuple(proved))
    object.__setattr__(result, "not_proved", tuple(not_proved))
    object.__setattr__(result, "evidence", tuple(evidence))
    return result


def statements(r: DeployedLoopResult) -> tuple[list[str], list[str], list[str]]:
    """Plain sentences: what exact arithmetic proved, what it did not, and what is evidence only (simulation).

    Every number in a proved sentence is exact (the inputs: clip, a range) or rounded to its safe side, so the
    sentence never says more than the certificate behind it (``tests/test_printed_claims.py`` re-derives each).
    """
    f = short_text  # exact text of an input (a clip end, an a range end, a margin)
    dom, box = r.domain, r.box
    proved = [
        f"rho = a alphahat lies in [{f(box.box[0])}, {f(box.box[1])}] for "
        f"every network and input (clip ({f(dom.clip[0])}, {f(dom.clip[1])}), a in [{f(dom.a_range[0])}, "
        f"{f(dom.a_range[1])}])."
    ]
    not_proved: list[str] = []
    evidence: list[str] = []
    if box.certified:
        which = class_of(box.result)
        how = (
            "Theorem 1 holds on that box"
            if which == "quadratic"
            else (
                f"every rho sequence in that box is uniformly exponentially stable ({which}: a degree-{which[3:]} polynomial "
                "Lyapunov function, the vertex JSR argument)"
            )
        )
        proved.append(f"{how}: assumption (1) is satisfied by construction.")
    else:
        not_proved.append(
            f"Theorem 1 on the box of the given clip ({box.result.verdict}): assumption (1) is not covered by construction."
        )
    if r.protected is not None and r.protected.a_lo is not None and r.protected.a_hi is not None:
        proved.append(
            f"The given clip keeps [a alpha_L, a alpha_U] in a certified interval for every constant a in "
            f"[{format_upper_bound(r.protected.a_lo, 6)}, {format_lower_bound(r.protected.a_hi, 6)}] "
            f"({len(r.protected.links)} certified links)."
        )
    if r.recommended.clip is not None and r.recommended.margin is not None:
        c = r.recommended.clip
        proved.append(
            f"The recommended clip ({f(c[0])}, {f(c[1])}) contains [1/a_max, 1/a_min] and its box is certified "
            f"(balanced margin M = {f(r.recommended.margin)}, the widest the search certified)."
        )
    if r.convex is not None:
        _convex_statements(r, r.convex, proved, not_proved, evidence)
    cert = r.certificate
    if cert is None:
        not_proved.append("No saturation and regime changes: no regional certificate (" + r.analysed_reason + ").")
        return proved, not_proved, evidence
    _region_statements(r, cert, proved, not_proved, f)
    if r.falsification is not None:
        broken = r.falsification.broken
        evidence.append(
            f"Falsification: {len(r.falsification.trials)} trials at 0.99 of the bounds against open-loop and "
            f"greedy alphahat adversaries, {len(broken)} saturated or diverged"
            + (" -- A PROOF BUG: investigate." if broken else ".")
        )
    return proved, not_proved, evidence


def _convex_statements(
    r: DeployedLoopResult, convex: deployed_convex.ConvexRegion, proved: list, not_proved: list, evidence: list
) -> None:
    """The given clip's convex region: its sentences (:func:`certify.deployed_convex.statements`) and evidence."""
    more, less = deployed_convex.statements(convex)
    proved += more
    not_proved += less
    if r.convex_falsification is not None:
        evidence.append(r.convex_falsification.sentence())


def _region_statements(r: DeployedLoopResult, cert, proved: list, not_proved: list, f) -> None:
    cl, dom = cert.claims, cert.domain
    proved.append(
        f"With clip ({f(dom.clip[0])}, {f(dom.clip[1])}): every trajectory starting in E = {{xi^T P xi <= 1}} stays in E "
        f"and never saturates, for any alphahat sequence in the clip and a, d constant (regional certificate, exact)."
    )
    low = lambda x: format_lower_bound(x, 6)  # admissible sizes: rounded down (the claims have 6 digits)
    proved.append(
        f"At rest: reference steps |Delta r| <= {low(cl.reference_step)}, regime changes |Delta w| <= "
        f"{low(cl.regime_jump)} along h = [-Tc, 1, 1], d-steps |Delta d| <= {low(cl.d_step)}"
        + ("" if cl.a_step is None else f", a-steps |Delta a| <= {low(cl.a_step)} at the worst rest x2")
        + " never saturate."
    )
    if cl.dwell is not None:
        proved.append(cl.dwell.statement(cl.x2_bound, cert.system.Tc))
    elif r.dwell is not None:
        not_proved.append(f"Regime changes of mass {f(r.dwell.jump_mass)}: no dwell time keeps xi in E.")
    if r.dwell is not None and r.dwell.residual_level is not None:
        if r.dwell.samples is not None:
            proved.append(
                f"With the (g) residuals of the config, the same budget keeps xi in E for windows of N* = "
                f"{r.dwell.samples} samples ({format_upper_bound(r.dwell.samples * cert.system.Tc, 6)} s) "
                "(dwell with the (iss) level, exact)."
            )
        else:
            not_proved.append("With the (g) residuals of the config, no dwell time keeps xi in E.")
    inside = [s for s in r.scenarios if s.verdict == scenario_coverage.INSIDE]
    if r.scenarios:
        proved.append(
            f"{len(inside)} of {len(r.scenarios)} scenario cases lie inside the theorem (with the analysed clip)."
        )
        not_proved.append(
            f"{len(r.scenarios) - len(inside)} scenario cases are covered only empirically or lie outside the domain."
        )
    not_proved.append(
        "Regime changes faster or larger than the dwell budget, a or d outside their ranges, sensor noise "
        "(unless residuals are given), and saturation outside E."
    )


__all__ = ["DeployedLoopResult", "deployed_loop", "statements", "DWELL_CURVE"]
