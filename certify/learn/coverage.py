"""Empirical rho coverage of the certified interval (Section 6.7, appendix checklist).

The certificate assumes rho_k = a_k alpha_hat_k in [rho_L, rho_U] (certinterval)
at every sample; nothing proves the learned estimator keeps it there.  This
module measures how often it does: on an independent dataset (by default a
fresh set of privileged-expert trajectories over the model's own domain,
drawn with a seed the training never used), the fraction of *valid histories*
(samples k > max delay, whose whole history lies in the trajectory) with

    rho_k = a_k * alpha_hat(z_k)  in  [rho_L, rho_U],

plus every trajectory that leaves the interval or reaches the actuator limit
(the reporting checklist asks for every failure, not a fraction alone).

With ``closed_loop=True`` the fresh trajectories are driven by the student
itself (the deployed loop), so rho is measured along its own trajectories.
The paper's 99.9312% figure is for the offline, expert-data reading.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any

import numpy as np

from certify.console import progress
from certify.errors import ModelError
from certify.numbers import format_exact, interval
from certify.sim.controllers import Student

from .dataset import domain_cases, load, simulate
from .domain import Domain
from .model import TrainedModel, load_model, to_estimator

DEFAULT_RHO = ("0.1", "4")  #: (certinterval)
#: Offset added to the training seed for fresh coverage data: seeds of the
#: training trajectories are seed + i, i < n_trajectories, so this never meets them.
FRESH_SEED_OFFSET = 1_000_003
FRESH_TRAJECTORIES = 40


@dataclass(frozen=True)
class CoverageResult:
    coverage: float  #: fraction of valid histories with rho in the interval
    n_valid: int
    n_inside: int
    rho_interval: tuple[str, str]  #: exact text of the interval ends
    rho_min: float
    rho_max: float
    leaving: tuple[dict, ...]  #: every trajectory with some rho outside the interval
    saturating: tuple[dict, ...]  #: every trajectory whose action reaches u_max
    source: str
    n_trajectories: int
    notes: tuple[str, ...] = field(default=())

    def as_dict(self) -> dict:
        return {
            "coverage": self.coverage,
            "n_valid": self.n_valid,
            "n_inside": self.n_inside,
            "rho_interval": list(self.rho_interval),
            "rho_min": self.rho_min,
            "rho_max": self.rho_max,
            "leaving": list(self.leaving),
            "saturating": list(self.saturating),
            "source": self.source,
            "n_trajectories": self.n_trajectories,
            "notes": list(self.notes),
        }


class _Tally:
    def __init__(self, lo: float, hi: float, u_max: float):
        self.lo, self.hi, self.u_max = lo, hi, u_max
        self.n_valid = self.n_inside = 0
        self.rho_min, self.rho_max = np.inf, -np.inf
        self.leaving: list[Any] = []
        self.saturating: list[Any] = []

    def add(self, traj_id, name, t, rho, u, u_structured) -> None:
        inside = (rho >= self.lo) & (rho <= self.hi)
        self.n_valid += rho.size
        self.n_inside += int(inside.sum())
        self.rho_min = min(self.rho_min, float(rho.min()))
        self.rho_max = max(self.rho_max, float(rho.max()))
        if not inside.all():
            out = ~inside
            self.leaving.append(
                {
                    "trajectory": int(traj_id),
                    "case": name,
                    "n_outside": int(out.sum()),
                    "first_t": float(t[out][0]),
                    "rho_min": float(rho.min()),
                    "rho_max": float(rho.max()),
                }
            )
        hits = np.abs(u) >= self.u_max * (1 - 1e-12)
        s_hits = np.abs(u_structured) >= self.u_max * (1 - 1e-12)
        if hits.any() or s_hits.any():
            first = t[hits | s_hits][0]
            self.saturating.append(
                {
                    "trajectory": int(traj_id),
                    "case": name,
                    "n_recorded_action": int(hits.sum()),
                    "n_student_action": int(s_hits.sum()),
                    "first_t": float(first),
                }
            )


def _structured(alpha, q, dx2, domain: Domain):
    # (studentlaw) before saturation: u = k2 (alpha_hat q + Delta x2)
    return domain.k2 * (alpha * q + dx2)


def measure_coverage(
    model_dir,
    dataset=None,
    rho=DEFAULT_RHO,
    *,
    n_trajectories: int = FRESH_TRAJECTORIES,
    seed: int | None = None,
    closed_loop: bool = False,
    show: bool = True,
) -> CoverageResult:
    """Coverage of ``rho`` by rho = a * alpha_hat for the model in ``model_dir``.

    ``dataset``: a dataset file (every stored sample of every split counts; it
    should be independent of the training data) or ``None`` for fresh data.
    """
    model = model_dir if isinstance(model_dir, TrainedModel) else load_model(model_dir)
    lo_x, hi_x = interval(rho[0], rho[1], "rho")
    text = (format_exact(Fraction(lo_x)), format_exact(Fraction(hi_x)))
    if model.kind != "log-alpha":
        raise ModelError("coverage needs a structured student (an inverse-gain estimator), not a direct-action policy")
    domain = Domain.from_dict(model.domain) if model.domain else Domain()
    tally = _Tally(float(lo_x), float(hi_x), domain.u_max)
    if dataset is not None:
        source, n_traj, notes = _tally_dataset(model, dataset, tally)
    else:
        source, n_traj, notes = _tally_fresh(model, domain, tally, n_trajectories, seed, closed_loop, show)
    return CoverageResult(
        coverage=tally.n_inside / tally.n_valid if tally.n_valid else float("nan"),
        n_valid=tally.n_valid,
        n_inside=tally.n_inside,
        rho_interval=text,
        rho_min=float(tally.rho_min),
        rho_max=float(tally.rho_max),
        leaving=tuple(tally.leaving),
        saturating=tuple(tally.saturating),
        source=source,
        n_trajectories=n_traj,
        notes=tuple(notes),
    )


def _tally_dataset(model: TrainedModel, dataset, tally: _Tally) -> tuple[str, int, list[str]]:
    """Count every stored sample of a dataset file; (source, trajectories, notes)."""
    data = load(dataset) if isinstance(dataset, (str, os.PathLike)) else dataset
    domain = data.domain
    cols = data.columns
    alpha = model.alpha(cols["features"])
    rho_k = cols["a"] * alpha
    t = cols["k"] * domain.Tc
    u_s = _structured(alpha, cols["q"], cols["dx2"], domain)
    for traj in np.unique(cols["traj"]):
        m = cols["traj"] == traj
        tally.add(traj, f"trajectory {int(traj)}", t[m], rho_k[m], cols["u"][m], u_s[m])
    source = str(dataset) if isinstance(dataset, (str, os.PathLike)) else "dataset"
    notes = ["stored samples of the dataset file (every stride-th valid history)"]
    model_data = (model.config or {}).get("data") or {}
    same_seed = data.meta.get("config", {}).get("seed") == model_data.get("seed")
    if model_data and same_seed and data.meta.get("domain") == model.domain:
        notes.append(
            "WARNING: this dataset has the model's own training seed and domain, so it is the training data, not independent"
        )
    return source, int(len(np.unique(cols["traj"]))), notes


def _tally_fresh(model, domain, tally: _Tally, n_trajectories: int, seed, closed_loop: bool, show: bool):
    """Count every valid history of fresh rollouts (expert, or the student in closed loop)."""
    train_seed = int(((model.config or {}).get("data") or {}).get("seed", 0))
    seed = train_seed + FRESH_SEED_OFFSET if seed is None else int(seed)
    cases = domain_cases(domain, n_trajectories, seed)
    controller = Student(to_estimator(model)) if closed_loop else None
    chunk = 4
    starts = range(0, n_trajectories, chunk)
    for start in progress(starts, total=len(starts), desc="coverage rollouts", enabled=show):
        roll = simulate(cases[start : start + chunk], domain, controller)
        feats = roll.features()
        ks = np.arange(domain.history_samples + 1, feats.shape[1])
        i0, i1 = domain.delays.index(0), domain.delays.index(1)
        for j in range(feats.shape[0]):
            z = feats[j, ks]
            alpha = model.alpha(z)
            # q_k = k1 e_k - dx1_k;  Delta x2_k = x2_{k-1} - x2_k
            q = domain.k1 * z[:, 3 * i0] - z[:, 3 * i0 + 2]
            dx2 = z[:, 3 * i1 + 1] - z[:, 3 * i0 + 1]
            u_s = _structured(alpha, q, dx2, domain)
            tally.add(start + j, cases[start + j].name, ks * domain.Tc, roll.a[j, ks] * alpha, roll.u[j, ks], u_s)
    source = f"fresh {'student closed-loop' if closed_loop else 'privileged-expert'} rollouts, seed {seed}"
    return source, n_trajectories, ["every valid history of every trajectory"]


def format_coverage(result: CoverageResult) -> str:
    lo, hi = result.rho_interval
    lines = [
        f"rho = a * alpha_hat in [{lo}, {hi}] on {result.n_valid} valid histories of {result.n_trajectories} trajectories ({result.source})",
        f"coverage {100 * result.coverage:.4f}%  ({result.n_inside} inside, {result.n_valid - result.n_inside} outside); observed rho in [{result.rho_min:.4g}, {result.rho_max:.4g}]",
        f"trajectories leaving the interval: {len(result.leaving)}",
    ]
    lines[1:1] = [f"note: {n}" for n in result.notes if n.startswith("WARNING")]
    for item in result.leaving:
        lines.append(
            f"  {item['case']}: {item['n_outside']} samples outside from t = {item['first_t']:.4f} s, rho in [{item['rho_min']:.4g}, {item['rho_max']:.4g}]"
        )
    lines.append(f"trajectories reaching the actuator limit: {len(result.saturating)}")
    for item in result.saturating:
        lines.append(
            f"  {item['case']}: recorded action {item['n_recorded_action']} samples, student action {item['n_student_action']} samples, from t = {item['first_t']:.4f} s"
        )
    return "\n".join(lines)
