"""``certify train``: privileged-expert data -> action-derived labels -> the 64-32
inverse-gain estimator, saved as a model folder (weights + checked JSON sidecar).
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

from certify.atomic import check_output_dir, check_output_file
from certify.cli.arguments import add_force, integer
from certify.console import log
from certify.errors import ExitCode, ParameterError
from certify.learn import dataset as ds
from certify.learn.model import COMMAND as MODEL_COMMAND
from certify.learn.realizability import diagnose, format_reports
from certify.learn.student import VARIANTS, TrainingConfig, train_variant

#: The most epochs one run trains (the full configuration uses 60; each takes seconds).
MAX_EPOCHS = 10_000

NAME = "train"
HELP = "train the structured student's inverse-gain estimator (Sections 5-6)"
DESCRIPTION = (
    "Generate privileged-expert trajectories over the declared domain, split them by whole "
    "trajectories, diagnose state-action conflicts (conflictset), build the action-derived labels "
    "(alphau) with task weights (weight), train the 27-64-32-1 network (alphaout)/(loss) with "
    "validation checkpoint selection, and write DIR/weights.npz + DIR/model.json atomically."
)


def add_arguments(parser) -> None:
    parser.add_argument("--fast", action="store_true", help="small data and few epochs (a smoke run, under a minute)")
    parser.add_argument("--out", default="build/student", help="model folder to write (default: build/student)")
    parser.add_argument(
        "--variant",
        default="task-weighted",
        help="training variant: task-weighted (default), action-derived, uniform, history-direct, static-direct",
    )
    parser.add_argument("--epochs", type=integer, help=f"override the number of epochs (1 to {MAX_EPOCHS})")
    parser.add_argument("--seed", type=integer, help="override the data and network seed (0 to 2**63 - 1)")
    parser.add_argument("--save-dataset", metavar="FILE", help="also write the generated dataset (.npz)")
    add_force(parser)
    parser.add_argument("--json", action="store_true", help="print the sidecar metrics as JSON")


def check_epochs(epochs: int, flag: str = "--epochs") -> int:
    """A number of epochs in [1, MAX_EPOCHS] (ParameterError naming ``flag``)."""
    if not 0 < epochs <= MAX_EPOCHS:
        raise ParameterError(f"{flag} must be an integer in [1, {MAX_EPOCHS}], got {epochs}")
    return epochs


def run(args) -> int:
    from dataclasses import replace

    if args.variant not in VARIANTS:
        raise ParameterError(f"--variant must be one of {', '.join(VARIANTS)}, got {args.variant!r}")
    config = TrainingConfig.fast() if args.fast else TrainingConfig.full()
    if args.epochs is not None:
        config = replace(config, fit=replace(config.fit, epochs=check_epochs(args.epochs)))
    if args.seed is not None:
        ds.check_seed(args.seed, "--seed")
        config = replace(config, data=replace(config.data, seed=args.seed), fit=replace(config.fit, seed=args.seed))
    # check both output locations before spending minutes on training (the dataset's first: the default --out
    # creates build/, which a refused --save-dataset would leave behind)
    if args.save_dataset:
        check_output_file(ds.output_path(args.save_dataset), "--save-dataset", args.force, ds.is_certify_dataset)
    check_output_dir(Path(args.out), "--out", MODEL_COMMAND, args.force)
    data = ds.generate(config.data)
    if args.save_dataset:
        path = data.save(args.save_dataset, flag="--save-dataset", force=args.force)
        log(f"dataset written to {path}")
    reports = diagnose(data, max_samples=4000 if args.fast else 20000)
    log(format_reports(reports))
    model = train_variant(data, args.variant, config)
    metrics = dict(model.metrics or {})
    metrics["realizability"] = [r.as_dict() for r in reports]
    model = type(model)(**{**model.__dict__, "metrics": metrics})
    model.save(args.out, force=args.force)
    summary = {k: v for k, v in metrics.items() if k != "epochs"}
    if args.json:
        print(json.dumps(summary, indent=2))
    else:
        print(f"model written to {args.out} (variant {args.variant})")
        print(f"  trajectories train/validation/test: {metrics['n_trajectories']}")
        print(
            f"  labelled samples train/validation: {metrics['n_train']}/{metrics['n_validation']}, test samples {metrics['n_test']}"
        )
        print(
            f"  lowest validation loss at epoch {metrics['best_epoch']} of {len(metrics['epochs'])}: {metrics['best_validation_loss']:.4g}"
        )
        sel = metrics["selection"]
        extra = f", closed-loop validation RMSE {sel['validation_rmse']:.5f}" if "validation_rmse" in sel else ""
        print(f"  selected checkpoint: epoch {sel['epoch']} by {sel['by']}{extra}")
        print(f"  test action NRMSE {metrics['action_nrmse']:.4f}")
        if "log_alpha_rmse" in metrics:
            print(
                f"  test log-alpha RMSE vs 1/a {metrics['log_alpha_rmse']:.4f}; rho = a alpha_hat in [{metrics['rho_range'][0]:.4g}, {metrics['rho_range'][1]:.4g}]"
            )
    sys.stdout.flush()
    return int(ExitCode.CERTIFIED)
