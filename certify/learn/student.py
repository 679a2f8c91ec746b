"""From a dataset to a trained model, for each of the five variants of Table
tab:ablation (the structured, task-weighted variant is the paper's main student).

Implements the routing of Section 5: (features) -> percentile scaling ->
(alphau)/(weight) labels -> (alphaout)/(loss) network, or, for the direct
baselines, the same network regressing the expert action.

Offline metrics on the test split (never used for selection):

* ``action_nrmse``: RMSE(u_hat - u_p) / std(u_p), with u_hat the deployed,
  saturated action (studentlaw) for structured models; the paper does not print
  its normaliser, std(u_p) is stated here;
* ``log_alpha_rmse``: RMSE(log alpha_hat - log(1/a)) against the audit
  metadata a (structured models only; the main variant never trains on a).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from certify.console import log
from certify.errors import DataError, ParameterError
from certify.sim.controllers import Student
from certify.sim.engine import PlantConfig, simulate

from .dataset import Dataset, DatasetConfig
from .domain import Domain
from .labels import Q_MIN, make_labels
from .model import TrainedModel
from .network import LOG_ALPHA_BOUNDS
from .scaling import Scaler
from .train import FitConfig, fit

#: name -> (kind, inputs, label kind)
VARIANTS = {
    "static-direct": ("action", "static", None),
    "history-direct": ("action", "history", None),
    "uniform": ("log-alpha", "history", "uniform"),
    "action-derived": ("log-alpha", "history", "action-derived"),
    "task-weighted": ("log-alpha", "history", "task-weighted"),
}
TITLES = {
    "static-direct": "Static direct action",
    "history-direct": "History direct action",
    "uniform": "Structured, uniform alpha",
    "action-derived": "Structured, action-derived",
    "task-weighted": "Structured, task-weighted alpha",
}
MAIN_VARIANT = "task-weighted"
#: closed-loop selection reads rho every this many samples (memory: candidates x
#: trajectories x samples); post-switch excursions last tens of ms = hundreds of samples.
RHO_RECORD_EVERY = 5


@dataclass(frozen=True)
class TrainingConfig:
    """Everything a training run depends on (its hash goes into the sidecar)."""

    data: DatasetConfig = field(default_factory=DatasetConfig)
    fit: FitConfig = field(default_factory=lambda: FitConfig(snapshot_every=5, final_lr_fraction=0.01))
    q_min: float = Q_MIN
    #: closed-loop checkpoint selection (Section 5.4: "closed-loop validation remains
    #: mandatory"): the structured student's candidate checkpoints (best validation
    #: loss plus every ``fit.snapshot_every``-th epoch) are each run in closed loop on
    #: this many of the validation split's own trajectories; the lowest mean RMSE(e1)
    #: wins.  0 selects by the validation loss alone.
    closed_loop_trajectories: int = 24
    #: the certified interval (certinterval): a candidate whose closed-loop
    #: rho = a alpha_hat leaves it too often on the validation trajectories is not selectable.
    #: Without this, RMSE alone rewards an over-estimating (rho > 1, more aggressive)
    #: estimator that beats the expert's RMSE but leaves the certificate (measured:
    #: closed-loop rho up to 7.19, coverage 99.41%).
    rho_interval: tuple[float, float] = (0.1, 4.0)
    #: fraction of the validation runs' valid histories that must have rho inside.
    #: Not 1: right after a switch of a, rho = a_new * alpha_hat(old history) ~ a_new / a_old
    #: (0.11 to 9 over Omega) until the history reveals the new gain; that post-switch
    #: lag is the dwell-time part of Section 6.6, not the within-regime certificate.
    #: 0.999 sits at the paper's own reported coverage (99.9312%).
    min_rho_coverage: float = 0.999
    #: expert relabelling of the student's own trajectories (DAgger): after the first
    #: fit, the selected student drives ``aggregation_trajectories`` fresh Omega
    #: trajectories, the privileged expert's action at each visited state gives the
    #: (alphau) label, the samples join the training split and the network is fitted
    #: again from its seed; repeated ``aggregation_rounds`` times.  Structured variants only.
    #: One round of 80 (half the expert set) was chosen on the Omega validation suite
    #: (docs/learning.md); it is the single largest improvement measured there.
    aggregation_rounds: int = 1
    aggregation_trajectories: int = 80

    def __post_init__(self) -> None:
        for name in ("aggregation_rounds", "aggregation_trajectories"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, int) or v < 0:
                raise ParameterError(f"{name} must be a non-negative integer, got {v!r}")
        if not self.q_min > 0:
            raise ParameterError(f"q_min must be > 0, got {self.q_min!r}")
        if not 0 <= self.min_rho_coverage <= 1:
            raise ParameterError(f"min_rho_coverage must be in [0, 1], got {self.min_rho_coverage!r}")
        if self.closed_loop_trajectories < 0:
            raise ParameterError(f"closed_loop_trajectories must be >= 0, got {self.closed_loop_trajectories!r}")

    def as_dict(self) -> dict:
        return {
            "data": self.data.as_dict(),
            "fit": self.fit.as_dict(),
            "q_min": self.q_min,
            "closed_loop_trajectories": self.closed_loop_trajectories,
            "rho_interval": list(self.rho_interval),
            "min_rho_coverage": self.min_rho_coverage,
            "aggregation_rounds": self.aggregation_rounds,
            "aggregation_trajectories": self.aggregation_trajectories,
        }

    @classmethod
    def full(cls) -> TrainingConfig:
        return cls()

    @classmethod
    def fast(cls) -> TrainingConfig:
        """Small data, few epochs: a smoke run under a minute (used by the tests)."""
        domain = Domain(duration=2.0, a_period=1.0, d_period=0.5)
        return cls(
            data=DatasetConfig(n_trajectories=10, stride=20, chunk=10, domain=domain),
            fit=FitConfig(epochs=4, batch_size=512, snapshot_every=2),
            closed_loop_trajectories=2,
            aggregation_rounds=1,
            aggregation_trajectories=4,
        )


def _inputs(split: dict, inputs: str) -> np.ndarray:
    return split["obs"] if inputs == "static" else split["features"]


def structured_action(alpha_hat, q, dx2, k2: float, u_max: float) -> np.ndarray:
    """(studentlaw): u = sat_{u_max}(k2 (alpha_hat q + Delta x2))."""
    return np.clip(k2 * (alpha_hat * q + dx2), -u_max, u_max)


def _targets(split: dict, variant: str, domain: Domain, q_min: float, u_stats=None):
    kind, _, label_kind = VARIANTS[variant]
    if label_kind is None:  # the direct (action) variants
        keep = ~split["saturated"]
        center, scale = u_stats
        # direct policies regress the (unsaturated) expert action, scaled: (u_p - c)/s
        return (split["u"] - center) / scale, keep.astype(float), keep
    labels = make_labels(
        label_kind,
        u_p=split["u"],
        q=split["q"],
        dx2=split["dx2"],
        a=split["a"],
        k2=domain.k2,
        q_min=q_min,
        saturated=split["saturated"],
    )
    return np.log(np.where(labels.valid, labels.alpha, 1.0)), labels.weight, labels.valid


def train_variant(
    dataset: Dataset, variant: str = MAIN_VARIANT, config: TrainingConfig = TrainingConfig(), show: bool = True
) -> TrainedModel:
    """Fit one variant on the train split, select on validation, measure on test."""
    if variant not in VARIANTS:
        raise ParameterError(f"variant must be one of {', '.join(VARIANTS)}, got {variant!r}")
    kind, inputs, _ = VARIANTS[variant]
    domain = dataset.domain
    train, val, test = (dataset.split(s) for s in ("train", "validation", "test"))
    u_stats = None
    if kind == "action":
        u_train = train["u"][~train["saturated"]]
        if len(u_train) == 0:
            raise DataError("the train split has no unsaturated expert action")
        u_stats = (float(np.mean(u_train)), float(max(np.std(u_train), 1e-12)))
    scaler = Scaler.fit(_inputs(train, inputs))
    arrays, result, selection, n_train = _fit_select(train, val, variant, scaler, dataset, config, u_stats, show)
    rounds = []
    if kind == "log-alpha":
        for round_ in range(config.aggregation_rounds if config.aggregation_trajectories else 0):
            extra = _student_samples(arrays, scaler, dataset, config, round_, show)
            train = {k: np.concatenate([train[k], extra[k]]) for k in train}
            arrays, result, selection, n_train = _fit_select(
                train, val, variant, scaler, dataset, config, u_stats, show
            )
            rounds.append({"round": round_ + 1, "added_samples": int(len(extra["q"])), "selection": selection})
    if rounds:
        selection = {**selection, "aggregation": rounds}

    model = TrainedModel(
        arrays=arrays,
        scaler=scaler,
        kind=kind,
        inputs=inputs,
        delays=tuple(domain.delays) if inputs == "history" else (),
        log_alpha_bounds=LOG_ALPHA_BOUNDS,
        u_center=u_stats[0] if u_stats else 0.0,
        u_scale=u_stats[1] if u_stats else 1.0,
        config={"variant": variant, **config.as_dict()},
        domain=domain.as_dict(),
    )
    metrics = offline_metrics(model, test, domain)
    metrics.update(
        selection=selection,
        best_epoch=result.best_epoch,
        best_validation_loss=result.best_validation_loss,
        epochs=[dict(h) for h in result.history],
        n_train=n_train[0],
        n_validation=n_train[1],
        n_test=int(len(test["q"])),
        n_trajectories={s: int(np.sum(dataset.traj_split == i)) for i, s in enumerate(("train", "validation", "test"))},
    )
    return TrainedModel(**{**model.__dict__, "metrics": metrics})


def _fit_select(train, val, variant, scaler, dataset, config, u_stats, show):
    """Labels, one fit, checkpoint selection: (arrays, fit result, selection, (n_train, n_validation))."""
    from .network import to_arrays

    kind, inputs, _ = VARIANTS[variant]
    domain = dataset.domain
    fitted = {}
    for name, split in (("train", train), ("validation", val)):
        y, w, keep = _targets(split, variant, domain, config.q_min, u_stats)
        if not keep.any():
            raise DataError(f"the {name} split has no sample passing the label screen (q_min = {config.q_min:g})")
        fitted[name] = (scaler.transform(_inputs(split, inputs))[keep], y[keep], w[keep])
    result = fit(*fitted["train"], *fitted["validation"], config=config.fit, desc=f"train {variant}", show=show)
    selection = {"by": "validation loss", "epoch": result.best_epoch}
    arrays = to_arrays(result.net)
    if kind == "log-alpha" and config.closed_loop_trajectories and result.snapshots:
        arrays, selection = _closed_loop_select(result, arrays, scaler, dataset, config, show)
    return arrays, result, selection, (int(len(fitted["train"][1])), int(len(fitted["validation"][1])))


#: seed offset of the aggregation rollouts (disjoint from training, coverage and validation seeds)
AGGREGATION_SEED_OFFSET = 3_000_017


def _student_samples(arrays, scaler, dataset: Dataset, config: TrainingConfig, round_: int, show: bool) -> dict:
    """The current student's closed-loop trajectories over Omega, relabelled by the expert."""
    from .dataset import domain_cases, expert_relabelled_samples, simulate
    from .model import to_estimator

    domain = dataset.domain
    data_cfg = dataset.meta["config"]
    seed = int(data_cfg["seed"]) + AGGREGATION_SEED_OFFSET + round_
    cases = domain_cases(domain, config.aggregation_trajectories, seed)
    student = Student(to_estimator(TrainedModel(arrays=arrays, scaler=scaler, delays=tuple(domain.delays))))
    chunk = int(data_cfg.get("chunk", 8))
    parts = [
        expert_relabelled_samples(simulate(cases[i : i + chunk], domain, student), domain, int(data_cfg["stride"]))
        for i in range(0, len(cases), chunk)
    ]
    extra = {k: np.concatenate([p[k] for p in parts]) for k in parts[0]}
    extra["traj"] = np.zeros_like(extra["traj"])  # not dataset trajectories: train-only, no split lookup
    if show:
        log(
            f"aggregation round {round_ + 1}: {len(cases)} student trajectories, {len(extra['q'])} expert-relabelled samples"
        )
    return extra


def _closed_loop_select(result, best_arrays, scaler, dataset: Dataset, config: TrainingConfig, show: bool):
    """Pick, among the best-validation-loss weights and the snapshots, the one with the
    lowest mean closed-loop RMSE(e1) on validation-split trajectories."""
    from .dataset import domain_cases
    from .model import to_estimator
    from .network import to_arrays

    domain = dataset.domain
    data_cfg = dataset.meta["config"]
    cases = domain_cases(domain, int(data_cfg["n_trajectories"]), int(data_cfg["seed"]))
    val_ids = np.flatnonzero(dataset.traj_split == 1)[: config.closed_loop_trajectories]
    val_cases = [cases[i] for i in val_ids]
    candidates = [("best-loss", result.best_epoch, best_arrays)]
    for epoch, state in result.snapshots:
        result.net.load_state_dict(state)
        candidates.append(("snapshot", epoch, to_arrays(result.net)))
    controllers = []
    for _, _, arrays in candidates:
        m = TrainedModel(arrays=arrays, scaler=scaler, delays=tuple(domain.delays))
        controllers.append(Student(to_estimator(m)))
    res = simulate(
        val_cases,
        controllers,
        PlantConfig(Tc=domain.Tc, k1=domain.k1, k2=domain.k2, u_max=domain.u_max),
        record=True,
        record_every=RHO_RECORD_EVERY,
    )
    J = len(controllers)
    lo, hi = config.rho_interval
    first = domain.history_samples + 1
    scores, coverages = [], []
    for j in range(J):
        items = [c * J + j for c in range(len(val_cases))]
        rm = [res.metrics[b].rmse_e1 for b in items]
        # closed-loop rho_k = a_k alpha_hat_k over the valid histories of the student's own run
        records = res.recorded()[1]
        ks = np.arange(records.shape[1]) * RHO_RECORD_EVERY
        keep = ks >= first
        rho = np.concatenate([res.a[c, ks[keep]] * records[b, keep, 5] for c, b in enumerate(items)])
        inside = float(np.mean((rho >= lo) & (rho <= hi))) if np.all(np.isfinite(rho)) else 0.0
        coverages.append(inside)
        ok = all(np.isfinite(rm)) and not any(res.metrics[b].failed for b in items)
        # a failed run, or one leaving the certified interval, is never selected
        scores.append(float(np.mean(rm)) if ok and inside >= config.min_rho_coverage else float("inf"))
    if not np.isfinite(min(scores)):
        # no candidate keeps rho inside: take the one that leaves it least (reported as such)
        j = int(np.argmax(coverages))
        rule = "highest closed-loop rho coverage (no candidate reached min_rho_coverage)"
    else:
        j = int(np.argmin(scores))
        rule = f"closed-loop validation RMSE with rho coverage >= {config.min_rho_coverage:g}"
    label, epoch, arrays = candidates[j]
    if show:
        log(
            f"closed-loop selection on {len(val_cases)} validation trajectories: epoch {epoch} ({label}), "
            f"mean RMSE {scores[j]:.5f}, closed-loop rho coverage {coverages[j]:.6f}"
        )
    return arrays, {
        "by": rule,
        "epoch": epoch,
        "candidate": label,
        "validation_rmse": scores[j],
        "validation_rho_coverage": coverages[j],
        "scores": {f"{c[0]}@{c[1]}": s for c, s in zip(candidates, scores)},
        "rho_coverage": {f"{c[0]}@{c[1]}": v for c, v in zip(candidates, coverages)},
    }


def predicted_action(model: TrainedModel, split: dict, domain: Domain) -> np.ndarray:
    if model.kind == "action":
        return np.clip(model.action(_inputs(split, model.inputs)), -domain.u_max, domain.u_max)
    return structured_action(model.alpha(split["features"]), split["q"], split["dx2"], domain.k2, domain.u_max)


def offline_metrics(model: TrainedModel, split: dict, domain: Domain) -> dict:
    u = split["u"]
    u_hat = predicted_action(model, split, domain)
    # NRMSE = RMSE(u_hat - u_p) / std(u_p)
    nrmse = float(np.sqrt(np.mean((u_hat - u) ** 2)) / max(np.std(u), 1e-300))
    out: dict[str, float | list[float]] = {"action_nrmse": nrmse}
    if model.kind == "log-alpha":
        alpha_hat = model.alpha(split["features"])
        out["log_alpha_rmse"] = float(np.sqrt(np.mean((np.log(alpha_hat) + np.log(split["a"])) ** 2)))
        rho = split["a"] * alpha_hat
        out["rho_range"] = [float(rho.min()), float(rho.max())]
    return out
