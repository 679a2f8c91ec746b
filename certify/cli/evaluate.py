"""``certify evaluate``: the trained student against expert and tuned observer on
the grid, the hard transition, the eight 60-s trials and the noise sweep; with
``--clip-compare`` instead the student with and without its output clip on the
canonical cases and out of domain (:func:`certify.application.falsification.run_clip`, the table of
``certify simulate clip``)."""

from __future__ import annotations

import json
from pathlib import Path

from certify.application.falsification import deployment, run_clip
from certify.atomic import atomic_dir, check_output_dir
from certify.cli.arguments import add_force
from certify.cli.simulate import clip_exit_code, clip_figure, clip_report
from certify.errors import ExitCode, ParameterError
from certify.learn.evaluation import SCENARIOS, evaluate, format_evaluation, grid_figure, hard_figure, omega_validation
from certify.learn.model import load_student
from certify.sim.estimators import MLPEstimator
from certify.sim.scenarios import get_scenario

NAME = "evaluate"
COMMAND = "certify evaluate"  #: named in the marker of its output folder
HELP = "evaluate a trained student on the Section 7 scenarios (grid, hard, trials60, noise)"


def add_arguments(parser) -> None:
    parser.add_argument("model", metavar="DIR", help="model folder written by certify train")
    parser.add_argument(
        "--scenarios", default="grid,hard,trials60,noise", help="comma-separated subset (default all four)"
    )
    parser.add_argument("--out", help="folder for evaluation.json, grid.png and hard.png")
    add_force(parser)
    parser.add_argument("--json", action="store_true", help="print the summaries as JSON")
    parser.add_argument(
        "--validation",
        action="store_true",
        help="instead of the Section 7 test scenarios, run the Omega validation suite "
        "(random transitions, drops to low a, 20-s trials; the suite training designs are chosen on)",
    )
    parser.add_argument(
        "--clip-compare",
        action="store_true",
        help="instead of the Section 7 test scenarios, run the student with and without its output clip "
        "on the canonical cases and at a = 0.05, 1.5 (outside the declared a-range of the embedded "
        "audits/paper.toml): RMSE, saturation, and how often rho = a alpha_hat left the certified "
        "interval, the clip's box and the clip range; --out gets clip_compare.json and clip_rho.png",
    )


def run(args) -> int:
    names = [s.strip() for s in args.scenarios.split(",") if s.strip()]
    bad = [s for s in names if s not in SCENARIOS]
    if bad or not names:
        raise ParameterError(f"--scenarios must name some of {', '.join(SCENARIOS)}, got {args.scenarios!r}")
    if args.validation and args.clip_compare:
        raise ParameterError("--validation and --clip-compare exclude each other: give one")
    estimator = load_student(args.model)  # refuse a bad model before simulating
    if args.clip_compare and not isinstance(estimator, MLPEstimator):
        raise ParameterError(
            f"--clip-compare needs a structured (log-alpha) student; {args.model} holds a direct-action policy"
        )
    if args.out:
        check_output_dir(
            Path(args.out), "--out", COMMAND, args.force
        )  # and a bad --out before minutes of simulation, not after
    if args.clip_compare:
        return _clip_compare(args, estimator)
    if args.validation:
        scores = omega_validation(args.model)
        if args.json:
            print(json.dumps(scores, indent=2))
        else:
            for group, s in scores.items():
                print(
                    f"validation {group:<5} ({s['n']} cases): expert {s['expert']:.5f}  student {s['student']:.5f}  "
                    f"ratio {s['ratio']:.3f}  student failures {s['student_failures']}"
                )
        return int(ExitCode.CERTIFIED)
    result = evaluate(args.model, names)
    if args.out:
        with atomic_dir(args.out, command=COMMAND, force=args.force) as tmp:
            (tmp / "evaluation.json").write_text(json.dumps(result, indent=2, default=float) + "\n")
            if "grid" in result:
                grid_figure(result, tmp / "grid.png")
            if "hard" in result:
                hard_figure(args.model, tmp / "hard.png")
    if args.json:
        print(json.dumps({k: v["summary"] for k, v in result.items()}, indent=2))
    else:
        print(format_evaluation(result))
    return int(ExitCode.CERTIFIED)


def _clip_compare(args, estimator) -> int:
    """The clip comparison of ``certify simulate clip --student DIR`` on the embedded paper config; exit 1 only if a
    clipped run left its clip range [a alpha_L, a alpha_U]."""
    result = run_clip(get_scenario("clip"), deployment(None), estimator)
    doc = result.to_json()
    if args.out:
        with atomic_dir(args.out, command=COMMAND, force=args.force) as tmp:
            (tmp / "clip_compare.json").write_text(json.dumps(doc, indent=2) + "\n")
            clip_figure(result, tmp / "clip_rho.png")
    print(json.dumps(doc, indent=2) if args.json else clip_report(result))
    return clip_exit_code(result)
