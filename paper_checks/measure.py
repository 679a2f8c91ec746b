"""Compute certify's own value for every claim of ``paper_checks.claims``.

Each group function runs one experiment with the library (certificate engine,
simulator, learning pipeline) and returns measurements keyed as the claims'
``measure`` fields expect, e.g. ``obs_rmse[0.1,1,19000]``.  Keys of numbers
are formatted with ``:g`` (0.1, 1, 19000).

``--fast`` shortens the random-trial horizons (8 s instead of 60 s) and uses the
fast student; measurements affected are listed in ``REDUCED`` so that their
verdict says so instead of pretending to be the faithful run.
"""
from __future__ import annotations

import dataclasses
import tempfile
from pathlib import Path
from typing import Any, Callable

import numpy as np

from certify.console import log

from .verdicts import NotReproducible

FAST_HORIZON = 8.0  # s: random-trial horizon of --fast (the faithful run uses 60 s)
TUNED_L = 19000.0


def _k(*parts: Any) -> str:
    return ",".join(f"{p:g}" if isinstance(p, (int, float)) and not isinstance(p, bool) else str(p) for p in parts)


# ---------------------------------------------------------------- certificate
def certificate_group(ctx: "Context") -> dict:
    from certify.lmi import certify_interval
    from certify.paper_audit import paper_audit
    from certify.system import SampledSystem

    result = certify_interval(SampledSystem.paper(), "0.1", "4")
    audit = paper_audit()
    return {
        "cert_interval_certified": result.verdict == "certified",
        "pnum_lambda_min": audit.lambda_min_P,
        "pnum_margin_lo": audit.endpoint_min_eigs[0],
        "pnum_margin_hi": audit.endpoint_min_eigs[1],
        "pnum_gamma": audit.gamma,
        "pnum_exact_valid": audit.valid,
    }


# ---------------------------------------------------------------- observer
def observer_group(ctx: "Context") -> dict:
    from certify.observer_map import check_paper_claim
    from certify.sim.runner import run_scenario
    from certify.sim.scenarios import get_scenario

    run = run_scenario(get_scenario("observer-scan"), ("observer",), progress=ctx.progress)
    ctx.figure("observer-scan", run)
    out: dict[str, Any] = {}
    for r in run.rows:
        key = _k(r["a"], r["d"], r["L"])
        out[f"obs_rmse[{key}]"] = "div." if r["diverged"] else r["rmse_e1"]
        out[f"obs_rms_u[{key}]"] = r["rms_u"]
        out[f"obs_max_u[{key}]"] = r["max_abs_u"]
        out[f"obs_failed[{key}]"] = r["failed"]
    at = sorted((r["a"], r["rmse_e1"]) for r in run.rows if r["d"] == 1 and r["L"] == TUNED_L)
    out["obs_monotone_in_a"] = all(y1 > y2 for (_, y1), (_, y2) in zip(at, at[1:]))
    L20 = [r for r in run.rows if r["L"] == 20000]
    out["obs_L20000_boundary"] = all(r["diverged"] == (r["a"] < 1) for r in L20 if r["d"] > 0)
    out["obs_map_agrees"] = check_paper_claim().holds
    return out


# ---------------------------------------------------------------- student-based scenarios
def canonical_group(ctx: "Context") -> dict:
    rows = ctx.scenario_rows("canonical")
    out: dict[str, Any] = {}
    for r in rows:
        for metric in ("rmse_e1", "max_abs_e1", "rms_x2", "rms_u", "max_abs_u"):
            out[f"canonical[{r['case']},{r['controller']},{metric}]"] = r[metric]
    by = {(r["case"], r["controller"]): r for r in rows}
    for case in ("LG", "MG", "HG"):
        out[f"canonical_reduction[{case}]"] = 1 - by[case, "student"]["rmse_e1"] / by[case, "observer"]["rmse_e1"]
    return out


def grid_group(ctx: "Context") -> dict:
    rows = ctx.scenario_rows("grid")
    out: dict[str, Any] = {}
    for ctrl in ("expert", "student", "observer"):
        out[f"grid_mean[{ctrl}]"] = float(np.mean([r["rmse_e1"] for r in rows if r["controller"] == ctrl]))
    s = {(r["a"], r["d"]): r for r in rows if r["controller"] == "student"}
    o = {(r["a"], r["d"]): r for r in rows if r["controller"] == "observer"}
    out["grid_student_wins"] = int(sum(s[k]["rmse_e1"] < o[k]["rmse_e1"] for k in s))
    out["grid_student_no_failure"] = not any(r["failed"] for r in s.values())
    out["grid_observer_failures"] = " ".join(f"({a:g},{d:g})" for (a, d), r in sorted(o.items()) if r["failed"])
    hard = ctx.scenario_rows("hard")
    for r in hard:
        out[f"hard[{r['controller']}]"] = r["rmse_e1"]
    return out


def gain_scan_group(ctx: "Context") -> dict:
    rows = ctx.scenario_rows("gain-scan", controllers=("observer",))
    out: dict[str, Any] = {}
    gains = sorted({r["L"] for r in rows})
    for L in gains:
        mine = [r for r in rows if r["L"] == L]
        out[f"gainscan_mean[{L:g}]"] = float("inf") if any(r["diverged"] for r in mine) else float(np.mean([r["rmse_e1"] for r in mine]))
    out["gainscan_improvement"] = out["gainscan_mean[15000]"] - out["gainscan_mean[19000]"]
    out["gainscan_diverge_from_20000"] = all(r["diverged"] for r in rows if r["L"] >= 20000) and not any(r["diverged"] for r in rows if r["L"] < 20000)
    ctx.reduced |= {"gainscan_mean[1000]", "gainscan_mean[19000]", "gainscan_improvement"}
    return out


def trials60_group(ctx: "Context") -> dict:
    rows = ctx.scenario_rows("trials60")
    out: dict[str, Any] = {}
    for ctrl in ("expert", "student", "observer"):
        mine = [r for r in rows if r["controller"] == ctrl]
        out[f"trials60_mean[{ctrl}]"] = float(np.mean([r["rmse_e1"] for r in mine]))
        out[f"trials60_rms_u[{ctrl}]"] = float(np.mean([r["rms_u"] for r in mine]))
    out["trials60_reduction"] = 1 - out["trials60_mean[student]"] / out["trials60_mean[observer]"]
    out["trials60_no_divergence"] = not any(r["diverged"] for r in rows)
    out["trials60_student_over_expert"] = out["trials60_mean[student]"] / out["trials60_mean[expert]"]
    ctx.reduced |= {k for k in out if k != "trials60_no_divergence"}
    return out


def noise_group(ctx: "Context") -> dict:
    rows = [r for r in ctx.scenario_rows("noise") if r["controller"] == "student"]
    low = [r for r in rows if r["sigma_x1"] <= 1e-4]
    high = [r for r in rows if r["sigma_x1"] == 1e-3 and r["case"].startswith("hard")]
    return {
        "noise_no_failure_le_1e-4": not any(r["failed"] for r in low),
        "noise_fails_1e-3": bool(high) and all(r["failed"] for r in high),
    }


# ---------------------------------------------------------------- learning
def ablation_group(ctx: "Context") -> dict:
    from certify.learn.ablation import run_ablation

    rows, _extra = run_ablation(ctx.training_config(), fast=ctx.fast, show=ctx.progress, dataset=ctx.dataset())
    names = {"static-direct": "static_direct", "history-direct": "history_direct", "uniform": "uniform",
             "action-derived": "action_derived", "task-weighted": "task_weighted"}
    out: dict[str, Any] = {}
    for row in rows:
        out[f"ablation_nrmse[{names.get(row.variant, row.variant)}]"] = row.action_nrmse
    direct = [r for r in rows if "direct" in r.variant]
    structured = [r for r in rows if "direct" not in r.variant]
    out["ablation_direct_all_fail"] = bool(direct) and all(r.failures == r.n_trials for r in direct)
    out["ablation_structured_no_fail"] = bool(structured) and all(r.failures == 0 for r in structured)
    return out


def coverage_group(ctx: "Context") -> dict:
    from certify.learn.coverage import measure_coverage

    kw = {"n_trajectories": 8} if ctx.fast else {}
    result = measure_coverage(ctx.student_dir(), rho=("0.1", "4"), show=ctx.progress, **kw)
    return {"coverage": float(result.coverage)}


GROUPS: tuple[tuple[str, Callable[["Context"], dict]], ...] = (
    ("certificate", certificate_group), ("observer", observer_group), ("canonical", canonical_group),
    ("grid", grid_group), ("gain-scan", gain_scan_group), ("trials60", trials60_group), ("noise", noise_group),
    ("ablation", ablation_group), ("coverage", coverage_group),
)


@dataclasses.dataclass
class Context:
    """Shared state of one paper-check run: the student, the dataset, figure folder."""

    fast: bool
    student: str | None
    figures: Path | None
    progress: bool = True
    reduced: set = dataclasses.field(default_factory=set)
    _scratch: Any = None
    _dataset: Any = None
    _student_dir: Path | None = None
    _estimator: Any = None

    def training_config(self):
        from certify.learn.student import TrainingConfig

        return TrainingConfig.fast() if self.fast else TrainingConfig.full()

    def dataset(self):
        if self._dataset is None:
            from certify.learn.dataset import generate

            self._dataset = generate(self.training_config().data, show=self.progress)
        return self._dataset

    def student_dir(self) -> Path:
        if self.student is not None:
            return Path(self.student)
        if self._student_dir is None:
            from certify.learn.student import MAIN_VARIANT, train_variant

            log(f"paper-check: training the {'fast' if self.fast else 'full'} student ({MAIN_VARIANT})")
            model = train_variant(self.dataset(), MAIN_VARIANT, self.training_config(), show=self.progress)
            self._scratch = tempfile.TemporaryDirectory(prefix="certify-student-")
            self._student_dir = Path(self._scratch.name) / "student"
            model.save(self._student_dir)
        return self._student_dir

    def estimator(self):
        if self._estimator is None:
            from certify.learn.model import load_student

            self._estimator = load_student(self.student_dir())
        return self._estimator

    def scenario(self, name: str):
        from certify.sim.scenarios import get_scenario, random_cases

        scenario = get_scenario(name)
        if self.fast and name in ("trials60", "gain-scan"):
            seeds = [c.seed for c in scenario.cases]
            prefix = "trial" if name == "trials60" else "tune"
            cases = tuple(random_cases(len(seeds), seed=seeds[0], horizon=FAST_HORIZON, prefix=prefix))
            scenario = dataclasses.replace(scenario, cases=cases)
        return scenario

    def scenario_rows(self, name: str, controllers=("expert", "observer", "student")) -> list[dict]:
        from certify.sim.runner import run_scenario

        estimator = self.estimator() if "student" in controllers else None
        run = run_scenario(self.scenario(name), controllers, estimator=estimator, progress=self.progress)
        self.figure(name, run)
        return [dict(r) for r in run.rows]

    def figure(self, name: str, run) -> None:
        if self.figures is None:
            return
        from certify.sim import figures as simfig

        folder = self.figures
        try:
            if name in ("canonical", "hard"):
                rec = _recorded(self, name) if name else None
                if rec is not None:
                    simfig.signal_figures(rec.result, folder)
            elif name == "grid":
                simfig.grid_figure(list(run.rows), folder)
            elif name == "observer-scan":
                simfig.scan_figure([r for r in run.rows if r["d"] == 1], folder, "a", "L", "observer RMSE(e1) vs a, d: 0 -> 1", "observer_scan")
            elif name == "gain-scan":
                simfig.scan_figure(list(run.rows), folder, "L", "seed", "observer gain scan: RMSE(e1) vs L", "gain_scan")
        except Exception as exc:  # noqa: BLE001 - a figure must not hide the claims; say what failed
            log(f"paper-check: figure for {name} failed: {type(exc).__name__}: {exc}")


def _recorded(ctx: Context, name: str):
    from certify.sim.runner import run_scenario

    return run_scenario(ctx.scenario(name), ("expert", "observer", "student"), estimator=ctx.estimator(), record=True,
                        record_every=10, progress=False)


def measure_all(mode: str = "full", student: str | None = None, figures: Path | None = None, progress: bool = True) -> tuple[dict, set]:
    """Run every group; a group that fails records NotReproducible for nothing, and the error is logged."""
    ctx = Context(fast=(mode == "fast"), student=student, figures=figures, progress=progress)
    measured: dict[str, Any] = {}
    for name, group in GROUPS:
        log(f"paper-check: measuring {name}")
        measured.update(group(ctx))
    if ctx._scratch is not None:
        ctx._scratch.cleanup()
    return measured, (ctx.reduced if ctx.fast else set())
