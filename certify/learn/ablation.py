"""Table tab:ablation: offline action fit versus closed-loop result.

Five variants are trained on one dataset (same trajectories, same splits, same
seeds): static direct action, history direct action, structured with the
privileged uniform label 1/a, structured action-derived (alphau), and
structured task-weighted (weight).  Each is scored twice:

* offline: action NRMSE on the test split (``certify.learn.student``);
* closed loop: the same unseen random trials (seeds never used for training
  or for the 60-s evaluation), every variant on its own plant copy with the
  privileged expert as reference; failures counted by the simulator's shared
  task-failure rule (``certify.sim.metrics.is_failure``).

The paper's point (H2, H3) is the shape: direct policies fail in closed loop
although their offline fit is not far from the structured ones.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from certify.console import log
from certify.sim.controllers import Expert, Student
from certify.sim.engine import PlantConfig, simulate
from certify.sim.scenarios import random_cases

from .dataset import generate
from .model import to_estimator
from .student import TITLES, VARIANTS, TrainingConfig, train_variant

#: Seeds of the closed-loop ablation trials: disjoint from the 60-s trial seeds
#: (1..8), the observer tuning seeds (101..104) and the training data seeds.
ABLATION_SEEDS = (201, 202, 203, 204)


@dataclass(frozen=True)
class AblationRow:
    variant: str
    title: str
    action_nrmse: float
    failures: int
    n_trials: int
    mean_rmse: float  #: mean window RMSE(e1) over the trials that did not fail (nan if all failed)
    trial_rmse: tuple[float, ...]

    def as_dict(self) -> dict:
        # JSON has no NaN: a diverged trial's RMSE is null
        finite = lambda x: x if np.isfinite(x) else None
        return dict(self.__dict__, mean_rmse=finite(self.mean_rmse), trial_rmse=[finite(x) for x in self.trial_rmse])

    @property
    def result(self) -> str:
        if self.failures:
            return f"{self.failures}/{self.n_trials} failures" + (
                f", RMSE {self.mean_rmse:.5f} otherwise" if self.failures < self.n_trials else ""
            )
        return f"RMSE {self.mean_rmse:.5f}"


def trial_cases(fast: bool):
    if fast:
        return random_cases(2, seed=ABLATION_SEEDS[0], horizon=4.0, a_period=2.0, prefix="ablate")
    return random_cases(len(ABLATION_SEEDS), seed=ABLATION_SEEDS[0], horizon=20.0, prefix="ablate")


def controller_for(model):
    est = to_estimator(model)
    return Student(est) if model.kind == "log-alpha" else est


def run_ablation(
    config: TrainingConfig, fast: bool = False, show: bool = True, dataset=None
) -> tuple[list[AblationRow], dict]:
    """Table tab:ablation under the paper's offline protocol: every variant is fitted on the same
    privileged-expert data with no expert-relabelling (DAgger) round, so the table compares the
    supervision choices alone (the main student adds one relabelling round; see docs/learning.md)."""
    from dataclasses import replace

    config = replace(config, aggregation_rounds=0)
    data = dataset if dataset is not None else generate(config.data, show=show)
    domain = data.domain
    models = {}
    for variant in VARIANTS:
        models[variant] = train_variant(data, variant, config, show=show)
    cases = trial_cases(fast)
    controllers = [Expert()] + [controller_for(models[v]) for v in VARIANTS]
    if show:
        log(f"closed loop: {len(cases)} trials x {len(controllers)} controllers")
    res = simulate(
        cases, controllers, PlantConfig(Tc=domain.Tc, k1=domain.k1, k2=domain.k2, u_max=domain.u_max), progress=show
    )
    rows = []
    J = len(controllers)
    expert_rmse = [res.metrics[c * J].rmse_e1 for c in range(len(cases))]
    for j, variant in enumerate(VARIANTS, start=1):
        metrics = [res.metrics[c * J + j] for c in range(len(cases))]
        failed = [m.failed for m in metrics]
        ok = [m.rmse_e1 for m in metrics if not m.failed]
        rows.append(
            AblationRow(
                variant=variant,
                title=TITLES[variant],
                action_nrmse=float((models[variant].metrics or {})["action_nrmse"]),
                failures=int(sum(failed)),
                n_trials=len(cases),
                mean_rmse=float(np.mean(ok)) if ok else float("nan"),
                trial_rmse=tuple(float(m.rmse_e1) for m in metrics),
            )
        )
    extra = {
        "expert_mean_rmse": float(np.mean(expert_rmse)),
        "trials": [c.name for c in cases],
        "window": list(cases[0].window),
        "n_samples": data.n_samples,
    }
    return rows, extra


def format_ablation(rows: list[AblationRow], extra: dict) -> str:
    lines = [
        "Table tab:ablation (structural and supervision ablation)",
        f"{'Method':<34} {'Action NRMSE':>12}  Closed-loop result",
    ]
    for r in rows:
        lines.append(f"{r.title:<34} {r.action_nrmse:>12.4f}  {r.result}")
    lines.append(f"{'(privileged expert, reference)':<34} {'':>12}  RMSE {extra['expert_mean_rmse']:.5f}")
    lines.append(
        f"trials: {', '.join(extra['trials'])}, window [{extra['window'][0]:g}, {extra['window'][1]:g}) s; "
        "failure = the simulator's shared task-failure rule"
    )
    return "\n".join(lines)
