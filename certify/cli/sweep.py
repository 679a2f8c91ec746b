"""``certify sweep GRID.toml [--out DIR] [--workers N | --scheduler ADDRESS]``.

For each grid point (k1, k2, Tc, rho_L): the maximal exactly verified rho_U,
the frozen-rho limit and the gap; writes DIR/sweep.csv and heatmaps.  Resumes
from an existing DIR/sweep.csv.  Exit 0 when every point was evaluated (whatever
its status), 3 when some point failed, 2 on bad input.
"""
from __future__ import annotations

from certify.console import log
from certify.errors import ExitCode
from certify.sweep.config import load_sweep_config
from certify.sweep.run import run_sweep

NAME = "sweep"
HELP = "maximal certifiable rho_U, frozen limit and gap over a grid of k1, k2, Tc, rho_L"
DESCRIPTION = (
    "Sweep GRID.toml (format: audits/README.md; example: audits/sweep-example.toml). "
    "Writes DIR/sweep.csv (one row per point, appended as points finish, so an interrupted "
    "sweep resumes) and heatmaps. Local processes by default; --scheduler runs the same "
    "code on an existing Dask distributed cluster."
)


def _positive_int(text: str) -> int:
    import argparse

    try:
        n = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a positive integer, got {text!r}") from None
    if n < 1:
        raise argparse.ArgumentTypeError(f"must be a positive integer, got {text!r}")
    return n


def add_arguments(parser) -> None:
    parser.add_argument("grid", help="sweep TOML (see audits/sweep-example.toml)")
    parser.add_argument("--out", default="build/sweep", metavar="DIR", help="output folder (default: build/sweep)")
    group = parser.add_mutually_exclusive_group()
    group.add_argument("--workers", type=_positive_int, metavar="N", help="local worker processes (default: number of CPUs)")
    group.add_argument("--scheduler", metavar="ADDRESS", help="address of a running Dask distributed scheduler, e.g. tcp://host:8786")
    parser.add_argument("--no-figures", action="store_true", help="write the CSV only")


def run(args) -> int:
    import os


    config = load_sweep_config(args.grid)
    workers = args.workers or max(1, os.cpu_count() or 1)
    where = f"Dask scheduler {args.scheduler}" if args.scheduler else f"{workers} local worker(s)"
    log(f"certify sweep: {len(config)} points from {config.source} on {where}")
    result = run_sweep(config, args.out, workers=workers, scheduler=args.scheduler, figures=not args.no_figures)
    counts = result.counts()
    print(f"{len(result.rows)} points ({result.computed} computed, {result.resumed} resumed) in {result.seconds:.1f} s: "
          + ", ".join(f"{k} {v}" for k, v in counts.items()))
    print(f"csv: {result.csv_path}")
    for p in result.figures:
        print(f"figure: {p}")
    for r in result.rows:
        if r["status"] == "failed":
            log(f"certify sweep: failed at k1={r['k1']} k2={r['k2']} Tc={r['Tc']} rho_L={r['rho_L']}: {r['reason']}")
    return int(ExitCode.INCONCLUSIVE if counts["failed"] else ExitCode.CERTIFIED)
