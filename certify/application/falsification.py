"""The falsification runs: the simulator against what the certificates prove, on the deployed loop an audit
config declares (:func:`deployment`).  Use-cases: they combine :mod:`certify.sim` with the engine's
certificates and the audit config, so they sit above both (engine < sim/learn < application).

* :func:`run_region`: the falsification of the regional certificate (:mod:`certify.sim.falsify`)
  on the certificate :func:`certify.application.deployed_loop.deployed_loop` proves (``certify simulate region``);
* :func:`run_clip`: the student with and without its output clip (alphaout) on the cases of the
  ``clip`` scenario, with the fractions of samples where rho = a alpha_hat left the certified
  interval, the clip's box and the clip range [a alpha_L, a alpha_U], and what the clip provably
  guarantees (:func:`clip_statements`; ``certify simulate clip``, ``certify evaluate --clip-compare``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from fractions import Fraction

import numpy as np

from certify.application.audit_config import load_audit_config
from certify.application.deployed_loop import deployed_loop
from certify.engine import classes
from certify.engine.classes import class_of
from certify.engine.rational import round_down, round_up
from certify.engine.region.certificate import RegionCertificate
from certify.engine.region.clip import BoxVerdict, certify_box
from certify.engine.system import SampledSystem
from certify.errors import ParameterError
from certify.numbers import format_exact, parse_exact
from certify.sim import falsify as falsify_mod
from certify.sim.cases import Case
from certify.sim.controllers import Student
from certify.sim.engine import REC_ALPHA, PlantConfig, simulate
from certify.sim.estimators import OracleEstimator, clipped_oracle
from certify.sim.scenarios import Scenario
from certify.sim.schedules import held_values
from certify.verdict import Verdict


# --------------------------------------------------------------------------- the declared deployed loop
@dataclass(frozen=True)
class Deployment:
    """The deployed loop an audit config declares: [system], [plant] a_range, d_range and rate limits,
    [student] clip, [actuator] u_max, the certified rho interval of [certificate] and the (g) residuals."""

    source: str
    system: SampledSystem
    a_range: tuple
    d_range: tuple
    rate_limits: tuple  # (d_rate, a_rate) [1/s]
    clip: tuple  # (alpha_L, alpha_U)
    u_max: Fraction
    rho: tuple  # the configured certified interval (the paper: [0.1, 4])
    residuals: tuple | None = None

    def plant_config(self) -> PlantConfig:
        s = self.system
        return PlantConfig(Tc=float(s.Tc), k1=float(s.k1), k2=float(s.k2), u_max=float(self.u_max))


def _exact_pair(pair) -> list | None:
    """Two exact numbers as rational strings (None stays None)."""
    return None if pair is None else [format_exact(Fraction(x)) for x in pair]


def deployment(config_path=None) -> Deployment:
    """The declared loop of ``config_path`` (default: the embedded audits/paper.toml); ParameterError if undeclared."""
    config = load_audit_config(config_path)
    plant, clip = config.plant, config.student.clip
    if plant is None or clip is None or config.u_max is None:
        raise ParameterError(
            f"{config.source} declares no deployed loop: give [plant] a_range and d_range, "
            "[student] clip and [actuator] u_max"
        )
    r = config.residuals
    return Deployment(
        config.source,
        config.system,
        plant.a_range,
        plant.d_range,
        (plant.d_rate, plant.a_rate),
        clip,
        config.u_max,
        config.rho,
        None if r is None else (r.nu_bar, r.eps_u_bar),
    )


# --------------------------------------------------------------------------- region: the falsification
@dataclass(frozen=True, eq=False)
class RegionRun:
    """The falsification of :mod:`certify.sim.falsify` on the regional certificate of the declared loop."""

    deployment: Deployment
    analysed_clip: tuple | None
    analysed_reason: str
    certificate: RegionCertificate | None
    factor: float
    falsification: falsify_mod.FalsificationSummary | None

    @property
    def broken(self) -> tuple:
        return () if self.falsification is None else self.falsification.broken

    def dwell_note(self) -> str:
        """Why the dwell claim was or was not simulated (falsify.claim_trials: only when 4 N* <= MAX_DWELL_SAMPLES)."""
        dwell = None if self.certificate is None else self.certificate.claims.dwell
        if dwell is None:
            return "no dwell claim"
        if 4 * dwell.samples <= falsify_mod.MAX_DWELL_SAMPLES:
            return f"dwell simulated: jumps of {float(dwell.jump_mass):g} every N* = {dwell.samples} samples"
        return f"dwell not simulated: 4 N* = {4 * dwell.samples} samples > {falsify_mod.MAX_DWELL_SAMPLES}"

    def to_json(self) -> dict:
        f, cert, fals = _exact_pair, self.certificate, self.falsification
        return {
            "scenario": "region",
            "config": self.deployment.source,
            "clip": f(self.deployment.clip),
            "analysed_clip": f(self.analysed_clip),
            "analysed_reason": self.analysed_reason,
            "factor": self.factor,
            "claims": None if cert is None else cert.to_json()["claims"],
            "certificate_sha256": None if cert is None else cert.sha256(),
            "trials": []
            if fals is None
            else [t.to_json() | {"size_over_bound": abs(t.size) / t.bound} for t in fals.trials],
            "conservatism": [] if fals is None else [c.to_json() for c in fals.conservatism],
            "broken": len(self.broken),
            "dwell": self.dwell_note(),
        }


def run_region(dep: Deployment, factor: float = falsify_mod.FACTOR, greedy: bool = True) -> RegionRun:
    """The regional certificate of :func:`certify.application.deployed_loop.deployed_loop` (the same solve as ``certify region``;
    the analysed clip is the declared one if its box has a quadratic certificate, else the recommended clip), then
    every claim at ``factor`` times its bound against the adversaries of :func:`certify.sim.falsify.falsify`
    (``greedy``: also the two state-feedback ones) and the conservatism ratios."""
    result = deployed_loop(
        dep.system,
        dep.a_range,
        dep.d_range,
        dep.u_max,
        dep.clip,
        dep.rate_limits,
        dep.residuals,
        scenarios=False,
        falsify=False,
        tradeoff_points=0,
        own_optima=False,
        protected_links=0,
        convex_region=False,  # this scenario falsifies the ellipsoid; the convex region's trials: certify region
    )
    cert = result.certificate
    summary = None if cert is None else falsify_mod.falsify(cert, factor, greedy)
    return RegionRun(dep, result.analysed_clip, result.analysed_reason, cert, float(factor), summary)


# --------------------------------------------------------------------------- clip: clipped against unclipped
#: about this many points of each rho trace are kept for the figure
TRACE_POINTS = 1000


@dataclass(frozen=True, eq=False)
class ClipRun:
    """The student with and without its output clip on the cases of a scenario (rows: one per case and variant).

    ``clip`` is the (alpha_L, alpha_U) the clipped runs used, exact; ``box`` the certificate verdict of the rho
    box [a_min alpha_L, a_max alpha_U] of the declared a-range; ``proved`` maps each case to the verdict on its
    own clip range [a_lo alpha_L, a_hi alpha_U]; ``traces`` maps each case to (t, {variant: rho_k}), thinned.
    """

    scenario: Scenario
    deployment: Deployment
    student: str
    clip: tuple
    box: BoxVerdict
    proved: dict
    rows: tuple
    traces: dict

    def to_json(self) -> dict:
        f = _exact_pair
        guaranteed, not_guaranteed = clip_statements(self)
        return {
            "scenario": self.scenario.name,
            "config": self.deployment.source,
            "student": self.student,
            "clip": f(self.clip),
            "certified_interval": f(self.deployment.rho),
            "a_range": f(self.deployment.a_range),
            "rho_box": self.box.to_json(),
            "rows": list(self.rows),
            "guaranteed": guaranteed,
            "not_guaranteed": not_guaranteed,
        }


def _clip_of(dep: Deployment, estimator) -> tuple:
    """The exact clip of the clipped runs: the declared one for the oracle (and for a network whose log bounds are
    the declared clip's logs), else the network's own exp(bounds), rounded outwards to 6 digits."""
    if estimator is None:
        return tuple(dep.clip)
    lo, hi = estimator.alpha_bounds
    if math.isclose(lo, float(dep.clip[0]), rel_tol=1e-12) and math.isclose(hi, float(dep.clip[1]), rel_tol=1e-12):
        return tuple(dep.clip)
    return round_down(Fraction(lo), 6), round_up(Fraction(hi), 6)


def _variants(case: Case, estimator, clip: tuple, Tc: float) -> list:
    """(variant, Student) pairs: the oracle through the clip (as an alpha sequence) and the plain oracle, or the
    network with its clip and :meth:`~certify.sim.estimators.MLPEstimator.unclipped`."""
    if estimator is None:
        a_held = held_values(case.a, round(case.horizon / Tc) + 1, Tc)
        return [
            ("clipped", Student(clipped_oracle(a_held, float(clip[0]), float(clip[1])))),
            ("unclipped", Student(OracleEstimator())),
        ]
    return [("clipped", Student(estimator)), ("unclipped", Student(estimator.unclipped()))]


def rho_statistics(rho: np.ndarray, a: np.ndarray, clip: tuple, certified: tuple, box: tuple) -> dict:
    """Over the samples with a finite rho_k = a_k alpha_k: its range and the fractions outside the certified interval,
    the box and the clip range [a_k alpha_L, a_k alpha_U] (float comparisons, the simulator's own numbers)."""
    keep = np.isfinite(rho)
    r, a = rho[keep], a[keep]
    n = int(r.size)

    def outside(lo, hi) -> float:
        return float(np.count_nonzero((r < lo) | (r > hi))) / n if n else math.nan

    lo, hi = float(clip[0]), float(clip[1])
    return {
        "samples": n,
        "rho_min": float(r.min()) if n else None,
        "rho_max": float(r.max()) if n else None,
        "outside_certified": outside(float(certified[0]), float(certified[1])),
        "outside_box": outside(float(box[0]), float(box[1])),
        "outside_clip_range": outside(a * lo, a * hi),
    }


def _case_rows(case: Case, estimator, clip: tuple, dep: Deployment, config: PlantConfig, box: tuple):
    """Simulate one case with both variants (every sample recorded); (rows, (t, {variant: rho thinned}))."""
    variants = _variants(case, estimator, clip, config.Tc)
    result = simulate([case], [s for _, s in variants], config, record=True)
    a_held = result.a[0, : round(case.horizon / config.Tc) + 1]
    every = max(1, len(a_held) // TRACE_POINTS)
    rows, traces = [], {}
    for b, (variant, _student) in enumerate(variants):
        rho = a_held * result.recorded()[1][b, : len(a_held), REC_ALPHA]
        a_lo, a_hi = float(a_held.min()), float(a_held.max())
        row = {
            "case": case.name,
            "controller": "student-oracle" if estimator is None else "student",
            "variant": variant,
            **case.params,
            "window": list(case.metric_window),
            "clip_range": [a_lo * float(clip[0]), a_hi * float(clip[1])],
            "in_a_range": bool(float(dep.a_range[0]) <= a_lo and a_hi <= float(dep.a_range[1])),
        }
        row.update(result.metrics[b].as_dict())
        row.update(rho_statistics(rho, a_held, clip, dep.rho, box))
        rows.append(row)
        traces[variant] = rho[::every]
    return rows, (result.t[::every] if result.t is not None else None, traces)


def _prove_ranges(dep: Deployment, cases, clip: tuple, Tc: float) -> dict:
    """Case name -> the verdict (quadratic, then SOS) on its clip range [a_lo alpha_L, a_hi alpha_U], exactly."""
    decide = classes.certifier()
    cache, out = {}, {}
    for case in cases:
        a = held_values(case.a, round(case.horizon / Tc) + 1, Tc)
        lo, hi = parse_exact(float(a.min()), "a") * clip[0], parse_exact(float(a.max()), "a") * clip[1]
        if (lo, hi) not in cache:
            cache[lo, hi] = decide(dep.system, lo, hi)
        out[case.name] = ((lo, hi), cache[lo, hi])
    return out


def run_clip(scenario: Scenario, dep: Deployment, estimator=None, config: PlantConfig | None = None) -> ClipRun:
    """Clipped against unclipped on every case of ``scenario`` (each case its own run, every sample recorded).

    ``estimator`` None: the oracle alpha = 1/a (clipped: the declared clip); else an :class:`MLPEstimator` (clipped:
    its own log-alpha bounds).  Also proves, exactly, what the clip guarantees: the box of the declared a-range
    (quadratic, sos4, sos6, then a refutation search as in ``certify region``) and each case's clip range (the
    same classes, no refutation search: it would cost 5 s per uncertified range), by
    :func:`certify.engine.classes.certifier`.
    """
    config = config or dep.plant_config()
    clip = _clip_of(dep, estimator)
    box = certify_box(dep.system, dep.a_range, clip, classes.certifier(refute=True))  # as certify region
    rows, traces = [], {}
    for case in scenario.cases:
        case_rows, traces[case.name] = _case_rows(case, estimator, clip, dep, config, box.box)
        rows += case_rows
    proved = _prove_ranges(dep, scenario.cases, clip, config.Tc)
    for row in rows:
        _, verdict = proved[row["case"]]
        row["clip_range_verdict"] = str(verdict.verdict)
        row["clip_range_class"] = class_of(verdict) if verdict.verdict is Verdict.CERTIFIED else None
    student = (
        "student-oracle (alpha = 1/a)"
        if estimator is None
        else f"student (network {getattr(estimator, 'name', 'mlp')!r})"
    )
    return ClipRun(scenario, dep, student, clip, box, proved, tuple(rows), traces)


def _g(x) -> str:
    return f"{float(x):.4g}"


def _a_interval_inside(rho: tuple, clip: tuple) -> str:
    """The a for which [a alpha_L, a alpha_U] lies in the interval ``rho``: [rho_L/alpha_L, rho_U/alpha_U], or none."""
    lo, hi = rho[0] / clip[0], rho[1] / clip[1]
    return f"a in [{_g(lo)}, {_g(hi)}]" if lo <= hi else "no a (the clip's ratio exceeds the interval's)"


def _range_sentence(names: list, a: float, proved) -> tuple[bool, str]:
    (lo, hi), verdict = proved
    names = [n for n in names if n != f"a={a:g}"]
    where = f"a = {a:g} ({', '.join(names) + '; ' if names else ''}outside the declared a-range): the clip range [{_g(lo)}, {_g(hi)}]"
    if verdict.verdict is Verdict.CERTIFIED:
        return (
            True,
            f"{where} is certified ({class_of(verdict)}): stable for any network (unsaturated, a and d constant).",
        )
    return False, (
        f"{where} has no certificate ({verdict.verdict}): the clip bounds rho there but guarantees no stability "
        "for an arbitrary network."
    )


def _outside_sentences(run: ClipRun, clipped: list) -> tuple[list, list]:
    """One sentence per distinct clip range of the cases outside the declared a-range: certified or not."""
    groups: dict = {}
    for r in clipped:
        if not r["in_a_range"]:
            groups.setdefault(run.proved[r["case"]][0], []).append(r)
    good: list[str] = []
    bad: list[str] = []
    for rows in groups.values():
        ok, sentence = _range_sentence([r["case"] for r in rows], rows[0]["a"], run.proved[rows[0]["case"]])
        (good if ok else bad).append(sentence)
    return good, bad


def clip_statements(run: ClipRun) -> tuple[list[str], list[str]]:
    """Plain sentences: what the clip guarantees (for any network) and what it does not, with the measured numbers."""
    dep, clip, box = run.deployment, run.clip, run.box
    clipped = [r for r in run.rows if r["variant"] == "clipped"]
    kept = sum(r["outside_clip_range"] == 0 for r in clipped)
    guaranteed = [
        (
            f"For any network the clip keeps alpha_hat in [{_g(clip[0])}, {_g(clip[1])}], so rho = a alpha_hat in "
            f"[a {_g(clip[0])}, a {_g(clip[1])}] at every sample (measured: {kept} of {len(clipped)} clipped runs never left it)."
        )
    ]
    how = f"certified ({class_of(box.result)})" if box.certified else f"not certified ({box.result.verdict})"
    guaranteed.append(
        f"For every a in the declared [{_g(dep.a_range[0])}, {_g(dep.a_range[1])}], constant or varying, rho stays "
        f"in the box [{_g(box.box[0])}, {_g(box.box[1])}], {how}"
        + (": the unsaturated rho recursion is stable for every rho sequence in it." if box.certified else ".")
    )
    not_guaranteed = [
        (
            f"The certified interval [{_g(dep.rho[0])}, {_g(dep.rho[1])}] itself contains the clip range only for "
            f"{_a_interval_inside(dep.rho, clip)}."
        )
    ]
    good, bad = _outside_sentences(run, clipped)
    guaranteed += good
    not_guaranteed += bad
    pairs = [(c, u) for c in clipped for u in run.rows if u["variant"] == "unclipped" and u["case"] == c["case"]]
    worst = max(pairs, key=lambda p: _change(p[0]["rmse_e1"], p[1]["rmse_e1"]), default=None)
    if worst is not None and _change(worst[0]["rmse_e1"], worst[1]["rmse_e1"]) > 0:
        c, u = worst
        not_guaranteed.append(
            f"Performance: the clip bounds rho, not the error; largest change {c['case']}: RMSE(e1) "
            f"{_num(u['rmse_e1'])} unclipped -> {_num(c['rmse_e1'])} clipped."
        )
    elif worst is not None:
        not_guaranteed.append("Performance: the clip bounds rho, not the error (here it never changed an RMSE).")
    not_guaranteed.append(
        "No saturation: the clip does not prevent it; the no-saturation region is proved only for a clip "
        "whose box has a quadratic certificate (certify simulate region)."
    )
    return guaranteed, not_guaranteed


def _change(x, y) -> float:
    """|x - y| of two RMSEs; inf when exactly one of them is missing (a blow-up), 0 when both are."""
    finite = [v is not None and math.isfinite(v) for v in (x, y)]
    return abs(x - y) if all(finite) else (math.inf if any(finite) else 0.0)


def _num(x) -> str:
    return "-" if x is None or not math.isfinite(x) else f"{x:.4g}"
