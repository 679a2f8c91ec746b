"""Compute certify's own value for every claim of ``paper_checks.claims``.

Each group function runs one experiment with the library (certificate engine,
simulator, learning pipeline) and returns measurements keyed as the claims'
``measure`` fields expect, e.g. ``obs_rmse[0.1,1,19000]``.  Keys of numbers
are formatted with ``:g`` (0.1, 1, 19000).  Groups also measure the
*evidence* that confirms an explanation (``Claim.evidence``), e.g. the control
RMS under the paper's apparent normalisation, so an explanation is checked on
the same run that needs it.

``--fast`` shortens the random-trial horizons (8 s instead of 60 s), uses the
fast student (``TrainingConfig.fast``), the fast ablation (2 trials of 4 s) and
fewer coverage trajectories; every measurement so affected is recorded in
``Context.reduced`` with the reason, so its verdict says so instead of
pretending to be the faithful run.  The observer scan, the canonical cases, the
grid, the hard transition and the noise cases are deterministic and run in
full in both modes.
"""

from __future__ import annotations

import dataclasses
import math
import tempfile
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from certify.console import log
from certify.engine.decide import certify_interval
from certify.engine.supplied import audit_matrix, paper_audit, paper_certificate
from certify.engine.system import SampledSystem
from certify.learn.ablation import run_ablation
from certify.learn.coverage import FRESH_TRAJECTORIES, measure_coverage
from certify.learn.dataset import generate
from certify.learn.model import load_student
from certify.learn.student import MAIN_VARIANT, TrainingConfig, train_variant
from certify.observer.stability_map import check_paper_claim
from certify.sim import figures as simfig
from certify.sim.engine import REC_ALPHA
from certify.sim.runner import run_scenario
from certify.sim.scenarios import get_scenario, random_cases

from .claims import CLAIMS, HORIZON_FAST, LEARNED_FAST
from .verdicts import NotReproducible, agrees

FAST_HORIZON = 8.0  # s: random-trial horizon of --fast (the faithful run uses 60 s)
FAST_COVERAGE_TRAJECTORIES = (
    8  # fresh coverage rollouts in --fast (the faithful run: certify.learn.coverage default, 40)
)
TUNED_L = 19000.0
#: The paper's gain-scan shape, mean(L=1000)/mean(L=19000) = 0.04548/0.04153.
PAPER_GAINSCAN_RATIO = 0.04548 / 0.04153
#: Relative agreement of our gain-scan ratio with the paper's for the shape to count as reproduced:
#: the two means differ by 9.5%, so 2% of the ratio separates "same shape" from a flat or steeper curve.
GAINSCAN_SHAPE_TOL = 0.02
#: The paper's relative improvement from L=15000 to 19000, 5.9e-5 / 0.04153.
PAPER_GAINSCAN_REL_IMPROVEMENT = 5.9e-5 / 0.04153
#: Relative agreement for that improvement: a difference of two means 0.1% apart on other random draws
#: is only robust to about 10% of itself.
GAINSCAN_IMPROVEMENT_TOL = 0.10


def _k(*parts: Any) -> str:
    return ",".join(f"{p:g}" if isinstance(p, (int, float)) and not isinstance(p, bool) else str(p) for p in parts)


def _standard_error(values) -> float:
    """Standard error of the mean across trials, std(ddof=1)/sqrt(n); nan for fewer than two or non-finite values."""
    v = np.asarray([np.nan if x is None else x for x in values], dtype=float)
    if v.size < 2 or not np.all(np.isfinite(v)):
        return float("nan")
    return float(np.std(v, ddof=1) / np.sqrt(v.size))


def _paper(claim_id: str):
    return next(c.paper for c in CLAIMS if c.id == claim_id)


# ---------------------------------------------------------------- certificate
def certificate_group(ctx: Context) -> dict:
    """Section 6: certify [0.1, 4] from scratch, and audit the printed (Pnum)."""
    from fractions import Fraction

    result = certify_interval(SampledSystem.paper(), "0.1", "4")
    audit = paper_audit()
    ours = {
        "lambda_min_P": audit.lambda_min_P,
        "endpoint_min_eig_rho_L": audit.endpoint_min_eigs[0],
        "endpoint_min_eig_rho_U": audit.endpoint_min_eigs[1],
        "gamma": audit.gamma,
    }
    paper = {
        "lambda_min_P": _paper("cert.lambda_min_P"),
        "endpoint_min_eig_rho_L": _paper("cert.margin_lo"),
        "endpoint_min_eig_rho_U": _paper("cert.margin_hi"),
        "gamma": _paper("cert.gamma"),
    }
    out: dict[str, Any] = {
        "cert_interval_certified": result.verdict == "certified",
        "pnum_lambda_min": ours["lambda_min_P"],
        "pnum_margin_lo": ours["endpoint_min_eig_rho_L"],
        "pnum_margin_hi": ours["endpoint_min_eig_rho_U"],
        "pnum_gamma": ours["gamma"],
        "pnum_exact_valid": audit.valid,
    }
    for name, value in ours.items():
        out[f"pnum_rounding_bound[{name}]"] = float((audit.rounding_sensitivity or {}).get(name, float("nan")))
        out[f"pnum_rounding_gap[{name}]"] = abs(value - paper[name])
    # Evidence: a P that prints as (Pnum) (every entry within the +-50 rounding) and reproduces the printed numbers.
    cert = paper_certificate()
    example = (cert.meta or {}).get("P_consistent_example")
    if example and isinstance(cert.system, SampledSystem):  # the paper's certificate: its (k1, k2, Tc) form
        P = [[Fraction(x) for x in row] for row in example["P"]]
        if all(abs(P[i][j] - cert.P[i][j]) < 50 for i in range(3) for j in range(3)):
            ex = audit_matrix(cert.system, cert.rho, P)
            values = {
                "lambda_min_P": ex.lambda_min_P,
                "endpoint_min_eig_rho_L": ex.endpoint_min_eigs[0],
                "endpoint_min_eig_rho_U": ex.endpoint_min_eigs[1],
                "gamma": ex.gamma,
            }
            for name, value in values.items():
                if ex.valid:
                    out[f"pnum_example[{name}]"] = value
    return out


# ---------------------------------------------------------------- observer
def observer_group(ctx: Context) -> dict:
    """Section 7.2 and Table tab:observer_regimes: the full scan (60 cases x 6 gains) in both modes."""
    scenario = ctx.scenario("observer-scan")
    run = run_scenario(scenario, ("observer",), progress=ctx.progress)
    ctx.figure("observer-scan", run)
    horizon = {c.name: c.horizon for c in scenario.cases}
    out: dict[str, Any] = {}
    for r in run.rows:
        key = _k(r["a"], r["d"], r["L"])
        out[f"obs_rmse[{key}]"] = "div." if r["diverged"] else r["rmse_e1"]
        out[f"obs_rms_u[{key}]"] = r["rms_u"]
        out[f"obs_max_u[{key}]"] = r["max_abs_u"]
        out[f"obs_failed[{key}]"] = r["failed"]
        if r["rms_u"] is not None:
            t0, t1 = r["window"]
            # sqrt(sum_window u^2 / N_run) = RMS_window * sqrt(N_window / N_run): the window's energy spread over the whole run
            out[f"obs_rms_u_runnorm[{key}]"] = r["rms_u"] * math.sqrt((t1 - t0) / horizon[r["case"]])
    at = sorted((r["a"], r["rmse_e1"]) for r in run.rows if r["d"] == 1 and r["L"] == TUNED_L)
    out["obs_monotone_in_a"] = all(y1 > y2 for (_, y1), (_, y2) in zip(at, at[1:]))
    L20 = [r for r in run.rows if r["L"] == 20000]
    out["obs_L20000_boundary"] = bool(L20) and all(r["diverged"] == (r["a"] < 1) for r in L20)
    out["obs_map_agrees"] = check_paper_claim().holds
    return out


# ---------------------------------------------------------------- student-based scenarios
def canonical_group(ctx: Context) -> dict:
    """Table tab:canonical_complete_metrics; records the run for the figures and the student's rho."""
    run = run_scenario(
        ctx.scenario("canonical"),
        ("expert", "observer", "student"),
        estimator=ctx.estimator(),
        record=True,
        record_every=10,
        progress=ctx.progress,
    )
    ctx.figure("canonical", run)
    ctx.observer_canonical_figure()
    rows = [dict(r) for r in run.rows]
    out: dict[str, Any] = {}
    for r in rows:
        for metric in ("rmse_e1", "max_abs_e1", "rms_x2", "rms_u", "max_abs_u"):
            out[f"canonical[{r['case']},{r['controller']},{metric}]"] = r[metric]
    by = {(r["case"], r["controller"]): r for r in rows}
    for case in ("LG", "MG", "HG"):
        out[f"canonical_reduction[{case}]"] = 1 - by[case, "student"]["rmse_e1"] / by[case, "observer"]["rmse_e1"]
        # the paper's own table: 1 - RMSE(S) / RMSE(O)
        out[f"paper_table_reduction[{case}]"] = 1 - _paper(f"tab_canonical.{case}.S.rmse_e1") / _paper(
            f"tab_canonical.{case}.O.rmse_e1"
        )
    res = run.result
    t, records = res.t, res.records
    if t is None or records is None:
        raise AssertionError("run_scenario(record=True) returned no records")
    every = int(round((t[1] - t[0]) / res.config.Tc)) if len(t) > 1 else 1
    student = [j for j, c in enumerate(res.controllers) if c.label == "student"][0]
    for c, case in enumerate(res.cases):
        rec = records[res.item(c, student)]
        n = len(t)
        a = res.a[c, ::every][:n]
        window = (t >= case.window[0]) & (t < case.window[1])
        # rho_k = a_k alpha_hat_k, the certificate's uncertain gain, averaged over the metric window
        out[f"canonical_rho[{case.name}]"] = float(np.mean(a[window] * rec[window, REC_ALPHA]))
    ctx.mark_learned(k for k in out if ",student," in k or k.startswith(("canonical_reduction", "canonical_rho")))
    return out


def grid_group(ctx: Context) -> dict:
    rows = ctx.scenario_rows("grid")
    out: dict[str, Any] = {}
    for ctrl in ("expert", "student", "observer"):
        out[f"grid_mean[{ctrl}]"] = float(np.mean([r["rmse_e1"] for r in rows if r["controller"] == ctrl]))
    s = {(r["a"], r["d"]): r for r in rows if r["controller"] == "student"}
    o = {(r["a"], r["d"]): r for r in rows if r["controller"] == "observer"}
    out["grid_student_wins"] = int(sum(s[k]["rmse_e1"] < o[k]["rmse_e1"] for k in s))
    out["grid_student_no_failure"] = not any(r["failed"] for r in s.values())
    out["grid_student_failures"] = (
        " ".join(f"({a:g},{d:g})" for (a, d), r in sorted(s.items()) if r["failed"]) or "none"
    )
    out["grid_observer_failures"] = " ".join(f"({a:g},{d:g})" for (a, d), r in sorted(o.items()) if r["failed"])
    run = ctx.run("hard", ("expert", "observer", "student"), record=True, record_every=10)
    ctx.figure("hard", run)
    for r in run.rows:
        out[f"hard[{r['controller']}]"] = r["rmse_e1"]
    out["paper_dataset_a_range"] = NotReproducible(
        "the original-timing dataset is not released; certify's training domain draws a ~ U[0.1, 0.9] by design "
        "(certify.learn.domain), so its range says nothing about the paper's"
    )
    ctx.mark_learned(
        ["grid_mean[student]", "grid_student_wins", "grid_student_no_failure", "grid_student_failures", "hard[student]"]
    )
    return out


def gain_scan_group(ctx: Context) -> dict:
    rows = ctx.scenario_rows("gain-scan", controllers=("observer",))
    out: dict[str, Any] = {}
    gains = sorted({r["L"] for r in rows})
    means = {}
    for L in gains:
        mine = [r for r in rows if r["L"] == L]
        means[L] = float("inf") if any(r["diverged"] for r in mine) else float(np.mean([r["rmse_e1"] for r in mine]))
        out[f"gainscan_mean[{L:g}]"] = means[L]
        out[f"gainscan_se[{L:g}]"] = (
            _standard_error([r["rmse_e1"] for r in mine]) if math.isfinite(means[L]) else float("nan")
        )
    ok = [L for L in gains if not any(r["failed"] for r in rows if r["L"] == L)]
    out["gainscan_best_nonfailing"] = min(ok, key=lambda L: means[L]) if ok else float("nan")
    out["gainscan_improvement"] = means[15000.0] - means[19000.0]
    out["gainscan_diverge_from_20000"] = all(r["diverged"] for r in rows if r["L"] >= 20000) and not any(
        r["diverged"] for r in rows if r["L"] < 20000
    )
    # evidence for the explanations: the shape of the curve, independent of the random draws' overall level
    out["gainscan_ratio"] = means[1000.0] / means[19000.0]
    out["gainscan_shape_matches"] = abs(out["gainscan_ratio"] / PAPER_GAINSCAN_RATIO - 1) <= GAINSCAN_SHAPE_TOL
    out["gainscan_relative_improvement"] = out["gainscan_improvement"] / means[19000.0]
    out["gainscan_relative_improvement_matches"] = (
        abs(out["gainscan_relative_improvement"] / PAPER_GAINSCAN_REL_IMPROVEMENT - 1) <= GAINSCAN_IMPROVEMENT_TOL
    )
    ctx.mark_horizon(out)
    return out


def trials60_group(ctx: Context) -> dict:
    rows = ctx.scenario_rows("trials60")
    out: dict[str, Any] = {}
    for ctrl in ("expert", "student", "observer"):
        mine = [r for r in rows if r["controller"] == ctrl]
        out[f"trials60_mean[{ctrl}]"] = float(np.mean([r["rmse_e1"] for r in mine]))
        out[f"trials60_rms_u[{ctrl}]"] = float(np.mean([r["rms_u"] for r in mine]))
        out[f"trials60_mean_se[{ctrl}]"] = _standard_error([r["rmse_e1"] for r in mine])
        out[f"trials60_rms_u_se[{ctrl}]"] = _standard_error([r["rms_u"] for r in mine])
    out["trials60_reduction"] = 1 - out["trials60_mean[student]"] / out["trials60_mean[observer]"]
    out["trials60_no_divergence"] = not any(r["diverged"] for r in rows)
    out["trials60_student_over_expert"] = out["trials60_mean[student]"] / out["trials60_mean[expert]"]
    out["paper_trials60_reduction"] = 1 - _paper("trials60.mean_student") / _paper("trials60.mean_observer")
    ctx.mark_horizon(k for k in out if not k.startswith("paper_"))
    ctx.mark_learned(
        [
            "trials60_mean[student]",
            "trials60_rms_u[student]",
            "trials60_reduction",
            "trials60_student_over_expert",
            "trials60_no_divergence",
        ]
    )
    return out


def noise_group(ctx: Context) -> dict:
    rows = [r for r in ctx.scenario_rows("noise", controllers=("student",)) if r["controller"] == "student"]
    ctx.noise_figure(rows)
    low = [r for r in rows if r["sigma_x1"] <= 1e-4]
    high = [r for r in rows if r["sigma_x1"] == 1e-3 and r["case"].startswith("hard")]
    out = {
        "noise_no_failure_le_1e-4": not any(r["failed"] for r in low),
        "noise_fails_1e-3": bool(high) and all(r["failed"] for r in high),
        "noise_student_failures": ", ".join(r["case"] for r in rows if r["failed"]) or "none",
    }
    ctx.mark_learned(out)
    return out


# ---------------------------------------------------------------- learning
def ablation_group(ctx: Context) -> dict:
    rows, extra = run_ablation(ctx.training_config(), fast=ctx.fast, show=ctx.progress, dataset=ctx.dataset())
    names = {
        "static-direct": "static_direct",
        "history-direct": "history_direct",
        "uniform": "uniform",
        "action-derived": "action_derived",
        "task-weighted": "task_weighted",
    }
    out: dict[str, Any] = {}
    for row in rows:
        out[f"ablation_nrmse[{names.get(row.variant, row.variant)}]"] = row.action_nrmse
        out[f"ablation_rmse[{names.get(row.variant, row.variant)}]"] = row.mean_rmse
    out["ablation_expert_rmse"] = extra["expert_mean_rmse"]
    out["ablation_nrmse_text"] = ", ".join(f"{r.variant} {r.action_nrmse:.4f}" for r in rows)
    out["ablation_failures_text"] = ", ".join(f"{r.variant} {r.failures}/{r.n_trials}" for r in rows)
    direct = [r for r in rows if "direct" in r.variant]
    structured = [r for r in rows if "direct" not in r.variant]
    nrmse = {r.variant: r.action_nrmse for r in rows}
    out["ablation_history_improves_direct"] = nrmse["history-direct"] < nrmse["static-direct"]
    out["ablation_direct_above_structured"] = min(r.action_nrmse for r in direct) > max(
        r.action_nrmse for r in structured
    )
    out["ablation_direct_all_fail"] = bool(direct) and all(r.failures == r.n_trials for r in direct)
    out["ablation_structured_no_fail"] = bool(structured) and all(r.failures == 0 for r in structured)
    best_offline = min(structured, key=lambda r: r.action_nrmse).variant
    finite = [r for r in structured if math.isfinite(r.mean_rmse)]
    best_closed = min(finite, key=lambda r: r.mean_rmse).variant if finite else "none"
    out["ablation_best_offline"], out["ablation_best_closed_loop"] = best_offline, best_closed
    out["ablation_lowest_offline_not_best"] = best_offline != best_closed
    ctx.mark_learned(out, extra="ablation closed loop on 2 trials of 4 s instead of 4 of 20 s", trains_own=True)
    return out


def coverage_group(ctx: Context) -> dict:
    n = FAST_COVERAGE_TRAJECTORIES if ctx.fast else FRESH_TRAJECTORIES
    result = measure_coverage(ctx.student_dir(), rho=("0.1", "4"), show=ctx.progress, n_trajectories=n)
    out = {"coverage": float(result.coverage)}
    ctx.mark_learned(
        out, extra=f"coverage on {FAST_COVERAGE_TRAJECTORIES} fresh trajectories instead of {FRESH_TRAJECTORIES}"
    )
    return out


GROUPS: tuple[tuple[str, Callable[[Context], dict]], ...] = (
    ("certificate", certificate_group),
    ("observer", observer_group),
    ("canonical", canonical_group),
    ("grid", grid_group),
    ("gain-scan", gain_scan_group),
    ("trials60", trials60_group),
    ("noise", noise_group),
    ("ablation", ablation_group),
    ("coverage", coverage_group),
)


def derived_evidence(measured: dict) -> dict:
    """Evidence that needs other claims' verdicts: the expert and the observer reproduce the deterministic experiments."""

    def reproduced(prefixes) -> bool:
        chosen = [c for c in CLAIMS if c.id.startswith(prefixes)]
        return bool(chosen) and all(c.measure in measured and agrees(c, measured[c.measure], measured) for c in chosen)

    return {
        "observer_reproduced": reproduced(("tab_observer.", "grid.mean_observer", "hard.observer")),
        "expert_reproduced": reproduced(("grid.mean_expert", "hard.expert"))
        and all(
            agrees(c, measured.get(c.measure), measured)
            for c in CLAIMS
            if c.id.startswith("tab_canonical.") and ".P." in c.id
        ),
    }


@dataclasses.dataclass
class Context:
    """Shared state of one paper-check run: the student, the dataset, figure folder, reduced measurements."""

    fast: bool
    student: str | None
    figures: Path | None
    progress: bool = True
    reduced: dict = dataclasses.field(default_factory=dict)  # measure key -> [reasons it is not the faithful run]
    _scratch: Any = None
    _dataset: Any = None
    _student_dir: Path | None = None
    _estimator: Any = None

    def _mark(self, keys, reason: str) -> None:
        for k in keys:
            reasons = self.reduced.setdefault(k, [])
            if reason not in reasons:
                reasons.append(reason)

    def mark_horizon(self, keys) -> None:
        if self.fast:
            self._mark(list(keys), HORIZON_FAST)

    def mark_learned(self, keys, extra: str = "", trains_own: bool = False) -> None:
        """Measurements of the student: reduced in --fast unless a trained --student was given
        (``trains_own``: the group trains its own fast models whatever --student says, e.g. the ablation)."""
        keys = list(keys)
        if self.fast and (self.student is None or trains_own):
            self._mark(keys, LEARNED_FAST)
        if self.fast and extra:
            self._mark(keys, extra)

    def reduced_notes(self) -> dict:
        """measure key -> one specific note for the verdict."""
        return (
            {k: "fast run: " + "; ".join(v) + "; run --full for the faithful value" for k, v in self.reduced.items()}
            if self.fast
            else {}
        )

    def training_config(self):
        return TrainingConfig.fast() if self.fast else TrainingConfig.full()

    def dataset(self):
        if self._dataset is None:
            self._dataset = generate(self.training_config().data, show=self.progress)
        return self._dataset

    def student_dir(self) -> Path:
        if self.student is not None:
            return Path(self.student)
        if self._student_dir is None:
            log(f"paper-check: training the {'fast' if self.fast else 'full'} student ({MAIN_VARIANT})")
            model = train_variant(self.dataset(), MAIN_VARIANT, self.training_config(), show=self.progress)
            self._scratch = tempfile.TemporaryDirectory(prefix="certify-student-")
            self._student_dir = Path(self._scratch.name) / "student"
            model.save(self._student_dir)
        return self._student_dir

    def estimator(self):
        if self._estimator is None:
            self._estimator = load_student(self.student_dir())
        return self._estimator

    def scenario(self, name: str):
        scenario = get_scenario(name)
        if self.fast and name in ("trials60", "gain-scan"):
            seeds = [c.seed for c in scenario.cases]
            prefix = "trial" if name == "trials60" else "tune"
            cases = tuple(random_cases(len(seeds), seed=seeds[0], horizon=FAST_HORIZON, prefix=prefix))
            scenario = dataclasses.replace(scenario, cases=cases)
        return scenario

    def run(self, name: str, controllers, **kw):
        estimator = self.estimator() if "student" in controllers else None
        return run_scenario(self.scenario(name), controllers, estimator=estimator, progress=self.progress, **kw)

    def scenario_rows(self, name: str, controllers=("expert", "observer", "student")) -> list[dict]:
        run = self.run(name, controllers)
        self.figure(name, run)
        return [dict(r) for r in run.rows]

    def figure(self, name: str, run) -> None:
        if self.figures is None:
            return

        folder = self.figures
        try:
            if name in ("canonical", "hard"):
                simfig.signal_figures(run.result, folder)
            elif name == "grid":
                simfig.grid_figure(list(run.rows), folder)
            elif name == "observer-scan":
                simfig.scan_figure(
                    [r for r in run.rows if r["d"] == 1],
                    folder,
                    "a",
                    "L",
                    "observer RMSE(e1) vs a, d: 0 -> 1",
                    "observer_scan",
                )
            elif name == "gain-scan":
                simfig.scan_figure(
                    list(run.rows), folder, "L", "seed", "observer gain scan: RMSE(e1) vs L", "gain_scan"
                )
            elif name == "trials60":
                from .figures import trials_figure

                trials_figure(list(run.rows), folder)
        except Exception as exc:
            log(f"paper-check: figure for {name} failed: {type(exc).__name__}: {exc}")

    def observer_canonical_figure(self) -> None:
        """Fig. fig:observer_canonical: expert vs the observer at L = 100 and 19000 on the canonical cases."""
        if self.figures is None:
            return
        try:
            scenario = dataclasses.replace(self.scenario("canonical"), observer_gains=(100.0, TUNED_L))
            run = run_scenario(scenario, ("expert", "observer"), record=True, record_every=10, progress=False)
            with tempfile.TemporaryDirectory() as tmp:
                for path in simfig.signal_figures(run.result, Path(tmp)):
                    path.rename(self.figures / f"observer_canonical_{path.name.removeprefix('signals_')}")
        except Exception as exc:
            log(f"paper-check: figure observer_canonical failed: {type(exc).__name__}: {exc}")

    def noise_figure(self, rows: list[dict]) -> None:
        if self.figures is None:
            return
        try:
            from .figures import noise_figure

            noise_figure(rows, self.figures)
        except Exception as exc:
            log(f"paper-check: figure noise failed: {type(exc).__name__}: {exc}")


def measure_all(
    mode: str = "full", student: str | None = None, figures: Path | None = None, progress: bool = True
) -> tuple[dict, dict]:
    """Run every group; returns (measured, reduced) with reduced: measure key -> reason (empty for --full)."""
    ctx = Context(fast=(mode == "fast"), student=student, figures=figures, progress=progress)
    measured: dict[str, Any] = {}
    try:
        for name, group in GROUPS:
            log(f"paper-check: measuring {name}")
            measured.update(group(ctx))
    finally:
        if ctx._scratch is not None:
            ctx._scratch.cleanup()
    measured.update(derived_evidence(measured))
    return measured, ctx.reduced_notes()
