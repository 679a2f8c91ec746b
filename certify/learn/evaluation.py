"""Student evaluation of Section 7: the 25-case grid, the hard transition
(0.5, 5) -> (0.1, 8), the eight unseen 60-s trials and the noise boundary, each
against the privileged expert and the tuned observer (L = 19000).

The scenarios are the simulator's (``certify.sim.scenarios``), run with
``certify.sim.runner.run_scenario`` and the trained estimator; failures use the
simulator's shared task-failure rule.  Paper figures for comparison:
grid means 0.00751 / 0.00889 / 0.02888 (expert / student / observer), hard
0.01745 / 0.01821 / 0.15741, 60-s means 0.00720 / 0.00802 / 0.02587 with
control RMS 80.30 / 76.54 / 45.00, noise: no student failure for
sigma_x1 <= 1e-4, failure of the difficult case at 1e-3.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import numpy as np

from certify.console import log
from certify.sim.controllers import Controller, Expert, Observer, Student
from certify.sim.engine import PlantConfig, simulate
from certify.sim.runner import run_scenario
from certify.sim.scenarios import get_scenario, random_cases, transition_case

from .model import load_student

SCENARIOS = ("grid", "hard", "trials60", "noise")
PAPER = {
    "grid": {"expert": 0.00751, "student": 0.00889, "observer": 0.02888},
    "hard": {"expert": 0.01745, "student": 0.01821, "observer": 0.15741},
    "trials60": {"expert": 0.00720, "student": 0.00802, "observer": 0.02587},
}


def evaluate(model_dir, scenarios=SCENARIOS, show: bool = True) -> dict:
    """Rows per scenario (the simulator's row dicts) and a summary per scenario."""
    estimator = load_student(model_dir)
    out = {}
    for name in scenarios:
        if show:
            log(f"evaluate: scenario {name}")
        run = run_scenario(get_scenario(name), ("expert", "observer", "student"), estimator=estimator, progress=show)
        rows = [dict(r) for r in run.rows]
        summary: dict[str, Any] = {}
        for ctrl in ("expert", "observer", "student"):
            mine = [r for r in rows if r["controller"] == ctrl]
            ok = [r["rmse_e1"] for r in mine if not r["failed"]]
            summary[ctrl] = {
                "mean_rmse_e1": float(np.mean([r["rmse_e1"] for r in mine])) if mine else float("nan"),
                "mean_rmse_e1_non_failed": float(np.mean(ok)) if ok else float("nan"),
                "mean_rms_u": float(np.mean([r["rms_u"] for r in mine])) if mine else float("nan"),
                "failures": int(sum(r["failed"] for r in mine)),
                "n": len(mine),
            }
        if name == "grid":
            s = {(r["a"], r["d"]): r for r in rows if r["controller"] == "student"}
            o = {(r["a"], r["d"]): r for r in rows if r["controller"] == "observer"}
            summary["student_beats_observer"] = int(sum(s[k]["rmse_e1"] < o[k]["rmse_e1"] or o[k]["failed"] for k in s))
        out[name] = {"rows": rows, "summary": summary, "paper": PAPER.get(name)}
    return out


def format_evaluation(result: dict) -> str:
    lines = []
    for name, block in result.items():
        lines.append(f"scenario {name}: mean RMSE(e1) (failures)   [paper]")
        for ctrl in ("expert", "student", "observer"):
            s = block["summary"][ctrl]
            paper = f"[{block['paper'][ctrl]:.5f}]" if block.get("paper") else ""
            lines.append(
                f"  {ctrl:<9} {s['mean_rmse_e1']:.5f} ({s['failures']}/{s['n']})  rms u {s['mean_rms_u']:.2f}  {paper}"
            )
        if "student_beats_observer" in block["summary"]:
            lines.append(f"  student better than observer in {block['summary']['student_beats_observer']} of 25 cases")
        if name == "noise":
            for r in block["rows"]:
                if r["controller"] == "student":
                    lines.append(
                        f"  student {r['case']:<24} RMSE {r['rmse_e1']:.5f} failed={r['failed']} saturated={r.get('saturated_fraction', 0):.3f}"
                    )
    return "\n".join(lines)


def grid_figure(result: dict, path: str | os.PathLike) -> Path:
    """RMSE(e1) over the 25 post-transition (a, d) per controller; crosses mark failures."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    rows = result["grid"]["rows"]
    A = sorted({r["a"] for r in rows})
    D = sorted({r["d"] for r in rows})
    fig, axes = plt.subplots(1, 3, figsize=(12, 3.6), constrained_layout=True)
    finite = [r["rmse_e1"] for r in rows if np.isfinite(r["rmse_e1"]) and r["rmse_e1"] > 0]
    vmin, vmax = np.log10(min(finite)), np.log10(max(finite))  # one colour scale for all three panels
    for ax, ctrl in zip(axes, ("expert", "student", "observer")):
        M = np.full((len(A), len(D)), np.nan)
        for r in rows:
            if r["controller"] == ctrl:
                M[A.index(r["a"]), D.index(r["d"])] = r["rmse_e1"] if np.isfinite(r["rmse_e1"]) else np.nan
                if r["failed"]:
                    ax.plot(D.index(r["d"]), A.index(r["a"]), "kx", ms=12)
        im = ax.imshow(np.log10(M), origin="lower", cmap="viridis", vmin=vmin, vmax=vmax)
        ax.set_xticks(range(len(D)), [f"{d:g}" for d in D])
        ax.set_yticks(range(len(A)), [f"{a:g}" for a in A])
        ax.set_xlabel("d after transition")
        ax.set_ylabel("a after transition")
        ax.set_title(f"{ctrl}: log10 RMSE(e1)")
        fig.colorbar(im, ax=ax)
    path = Path(path)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


#: Seed offset of the closed-loop validation trajectories (independent of the
#: training data, the coverage data and every evaluation scenario).
VALIDATION_SEED_OFFSET = 500_009


def closed_loop_validation(model, n_trajectories: int = 8, seed: int | None = None) -> dict:
    """Student vs expert on fresh validation trajectories drawn from the model's own domain.

    This is the "closed-loop validation" of Section 5.4, used to compare training
    configurations without touching the Section 7 evaluation scenarios.
    """
    from .dataset import domain_cases
    from .domain import Domain
    from .model import load_model, to_estimator

    model = load_model(model) if isinstance(model, (str, os.PathLike)) else model
    domain = Domain.from_dict(model.domain)
    train_seed = int(((model.config or {}).get("data") or {}).get("seed", 0))
    cases = domain_cases(domain, n_trajectories, train_seed + VALIDATION_SEED_OFFSET if seed is None else seed)
    res = simulate(
        cases,
        [Expert(), Student(to_estimator(model))],
        PlantConfig(Tc=domain.Tc, k1=domain.k1, k2=domain.k2, u_max=domain.u_max),
    )
    expert = [res.metrics[2 * c].rmse_e1 for c in range(len(cases))]
    student = [res.metrics[2 * c + 1].rmse_e1 for c in range(len(cases))]
    return {
        "expert_mean_rmse": float(np.mean(expert)),
        "student_mean_rmse": float(np.mean(student)),
        "ratio": float(np.mean(student) / np.mean(expert)),
        "student_failures": int(sum(res.metrics[2 * c + 1].failed for c in range(len(cases)))),
        "n": len(cases),
    }


#: Seed of the Omega validation suite (not a Section 7 scenario: those use seeds
#: 1..8, 101..104, the fixed grid points and the ablation's 201..204).
SUITE_SEED = 9001


def omega_validation_cases(seed: int = SUITE_SEED):
    """The closed-loop validation suite used to choose the training design.

    Drawn from the declared domain (a in [0.1, 0.9], d in [0, 8], the simulator's
    rate limiters), never from the Section 7 scenarios:

    * ``trans``: 24 transitions (a0, d0) -> (a1, d1) at t = 1 s, all four uniform
      on Omega, window [1, 2) s;
    * ``drop``: 8 transitions from a0 in [0.3, 0.9] down to a1 in [0.1, 0.15]
      with d1 in [5, 8] (the kind of switch a post-switch estimation lag hurts most);
    * ``long``: 4 random 20-s trials (a every 10 s, d every 1 s), seeds seed+99..
    """
    rng = np.random.default_rng(seed)
    cases = []
    for i in range(24):
        a0, a1 = rng.uniform(0.1, 0.9, 2)
        d0, d1 = rng.uniform(0, 8, 2)
        cases.append(("trans", transition_case(f"v{i}", (a0, d0), (a1, d1))))
    for i in range(8):
        a0, a1, d0, d1 = rng.uniform(0.3, 0.9), rng.uniform(0.1, 0.15), rng.uniform(0, 8), rng.uniform(5, 8)
        cases.append(("drop", transition_case(f"l{i}", (a0, d0), (a1, d1))))
    cases += [("long", c) for c in random_cases(4, seed=seed + 99, horizon=20.0)]
    return cases


def omega_validation(model, seed: int = SUITE_SEED) -> dict:
    """Student vs expert mean RMSE(e1) per group of :func:`omega_validation_cases`."""
    from .model import load_model, to_estimator

    model = load_model(model) if isinstance(model, (str, os.PathLike)) else model
    cases = omega_validation_cases(seed)
    res = simulate([c for _, c in cases], [Expert(), Student(to_estimator(model))], PlantConfig())
    out = {}
    for group in ("trans", "drop", "long"):
        idx = [i for i, (g, _) in enumerate(cases) if g == group]
        expert = [res.metrics[2 * i].rmse_e1 for i in idx]
        student = [res.metrics[2 * i + 1].rmse_e1 for i in idx]
        out[group] = {
            "expert": float(np.mean(expert)),
            "student": float(np.mean(student)),
            "ratio": float(np.mean(student) / np.mean(expert)),
            "student_failures": int(sum(res.metrics[2 * i + 1].failed for i in idx)),
            "n": len(idx),
        }
    return out


def hard_figure(model_dir, path: str | os.PathLike) -> Path:
    """The hard transition (0.5, 5) -> (0.1, 8): e1, u and the student's alpha_hat vs 1/a."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    scenario = get_scenario("hard")
    controllers: list[Controller] = [Expert(), Observer(), Student(load_student(model_dir))]
    res = simulate(scenario.cases, controllers, record=True, record_every=5)
    t, records = res.recorded()
    ks = np.arange(len(t)) * 5
    fig, axes = plt.subplots(3, 1, figsize=(8, 7), sharex=True, constrained_layout=True)
    for j, ctrl in enumerate(controllers):
        axes[0].plot(t, 1.0 - records[j, :, 0], label=ctrl.label)
        axes[1].plot(t, records[j, :, 2], label=ctrl.label)
    axes[2].plot(t, 1.0 / res.a[0, ks], "k--", label="1/a (privileged)")
    axes[2].plot(t, records[2, :, 5], label="student alpha_hat")
    axes[0].set_ylabel("e1 = r - x1")
    axes[1].set_ylabel("u")
    axes[2].set_ylabel("inverse gain")
    axes[2].set_xlabel("t [s]")
    for ax in axes:
        ax.legend(loc="best", fontsize=8)
        ax.axvline(1.0, color="grey", lw=0.5)
    axes[0].set_title("hard transition (a, d): (0.5, 5) -> (0.1, 8) at t = 1 s")
    path = Path(path)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
