"""Timings of the audit path, each next to one plain cvxpy + Clarabel endpoint-LMI solve
measured in the same run (the baseline: build the problem from scratch and solve it once).

    .venv/bin/python benchmarks/bench_audit.py [--workers N] [--skip-sweep]

Prints seconds and the ratio to the baseline for: one audit of the paper
config (cold: first in the process, and warm), one maximal-interval search
(rho_L = 0.1, paper gains), and a sweep of the 100 configurations of
audits/sweep-example.toml, then each goal of GOALS (issue 20) with its measured value and
PASS or MISS.  Not a test: numbers depend on the machine and load.
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from importlib import resources

from baseline import baseline_seconds

#: the speed goals of issue 20 that this script measures: (row, limit, unit) with unit "x" (ratio to the baseline)
#: or "s" (seconds)
GOALS = (
    ("paper audit, warm (median of 3)", 10.0, "x"),
    ("max-interval search, paper gains, rho_L = 0.1", 2.0, "x"),
    ("sweep of 1000 configurations, 2 workers (CSV only)", 20.0, "s"),
)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--skip-sweep", action="store_true")
    args = parser.parse_args()

    t_import = time.perf_counter()
    import cvxpy  # noqa: F401 - imported before any timing so no row pays for it

    from certify.auditing.config import load_audit_config
    from certify.auditing.run import run_audit
    from certify.engine.system import SampledSystem
    from certify.sweep.config import load_sweep_config

    t_import = time.perf_counter() - t_import
    paper = SampledSystem.paper()
    baseline = baseline_seconds(paper)

    config = load_audit_config()
    t0 = time.perf_counter()
    first = run_audit(config)
    audit_cold = time.perf_counter() - t0
    from certify.engine.sos.search import interval_balancing

    warm = []
    for _ in range(3):
        interval_balancing.cache_clear()  # warm = imports and compiled problems reused, no result of the last audit
        t0 = time.perf_counter()
        run_audit(config)
        warm.append(time.perf_counter() - t0)
    audit_warm = statistics.median(warm)
    # the checklist without the deployed-loop items (no [plant] domain): what the audit ran before them
    import dataclasses

    bare = dataclasses.replace(config, plant=None)
    run_audit(bare)
    bare_warm = []
    for _ in range(3):
        t0 = time.perf_counter()
        run_audit(bare)
        bare_warm.append(time.perf_counter() - t0)
    audit_bare = statistics.median(bare_warm)

    from certify.engine import interval

    fresh = SampledSystem("10", "100", "1e-4")  # equal to the paper's: the engine may reuse its problem
    search = interval.max_upper(fresh, "0.1")
    # the median of 7, each next to a baseline solve: one 30-ms search alone moved by 2x with the machine's load
    search_time, paired = _paired_median(lambda: interval.max_upper(fresh, "0.1"), paper, 7)
    other = SampledSystem("10", "150", "1e-4")  # a system not seen before in this process (its first search)
    t0 = time.perf_counter()
    search_other = interval.max_upper(other, "0.1")
    search_other_time = time.perf_counter() - t0

    rows = [
        ("plain cvxpy + Clarabel endpoint LMI (baseline)", baseline, ""),
        ("paper audit, first in process (after import)", audit_cold, f"verdict {first.verdict.value}"),
        ("paper audit, warm (median of 3)", audit_warm, ""),
        ("the same audit without [plant] (no deployed-loop items), warm", audit_bare, ""),
        ("the baseline again, timed alternately with the next row", paired, "the next row's ratio is to this", paired),
        (
            "max-interval search, paper gains, rho_L = 0.1",
            search_time,
            f"rho_U* = {float(search.rho_hi):.6g}, {search.iterations} iterations (median of 7)",
            paired,
        ),
        (
            "max-interval search, unseen system k2 = 150",
            search_other_time,
            f"rho_U* = {float(search_other.rho_hi):.6g}, {search_other.iterations} iterations",
        ),
    ]
    if not args.skip_sweep:
        from certify.sweep.run import run_sweep

        grid = load_sweep_config(str(resources.files("certify.audits") / "sweep-example.toml"))
        with tempfile.TemporaryDirectory() as tmp:
            t0 = time.perf_counter()
            res = run_sweep(grid, tmp, workers=args.workers, figures=True, show_progress=False)
            sweep_time = time.perf_counter() - t0
        counts = ", ".join(f"{k} {v}" for k, v in res.counts().items())
        rows.append(
            (f"sweep of {len(res.rows)} configurations, {args.workers} workers (+ heatmaps)", sweep_time, counts)
        )
        rows.append(_large_sweep(args.workers))
    print(f"import of certify.auditing + cvxpy: {t_import:.2f} s (not counted below)")
    print(f"{'what':58s} {'seconds':>9s} {'x baseline':>11s}  notes")
    for what, secs, note, *base in rows:
        print(f"{what:58s} {secs:9.3f} {secs / (base[0] if base else baseline):11.1f}  {note}")
    print_goals(rows, baseline)


def _paired_median(fn, system, repeat: int) -> tuple[float, float]:
    """(median seconds of ``fn``, median seconds of the baseline solve), the two timed alternately ``repeat`` times,
    so that a change of the machine's speed during the run moves both."""
    from baseline import plain_endpoint_lmi_solve

    runs, plain = [], []
    for _ in range(repeat):
        plain.append(plain_endpoint_lmi_solve(system, 0.1, 4.0))
        t0 = time.perf_counter()
        fn()
        runs.append(time.perf_counter() - t0)
    return statistics.median(runs), statistics.median(plain)


def print_goals(rows, baseline: float) -> None:
    """Each goal of GOALS against the row measured in this run, PASS or MISS (a goal whose row was skipped: not run).

    A row may carry its own baseline (a fourth entry: one timed alternately with it); the others use ``baseline``.
    """
    measured = {what: (secs, base[0] if base else baseline) for what, secs, _, *base in rows}
    print("\ngoals (issue 20), against the baseline of this run:")
    for what, limit, unit in GOALS:
        if what not in measured:
            print(f"  {what}: not run (goal <= {limit:g}{unit})")
            continue
        secs, base = measured[what]
        value = secs / base if unit == "x" else secs
        verdict = "PASS" if value <= limit else "MISS"
        print(f"  {what}: {value:.1f}{unit} (goal <= {limit:g}{unit}): {verdict}")
    print("  make mutation: <= 15 min with the same mutants and score: timed by `make mutation` itself, not here")


LARGE_GRID = """title = "1000 points of the sweep-example kind: k2 x Tc at k1 = 10, rho_L = 0.1"
[system]
k1 = "10"
[certificate]
rho_L = "0.1"
[grid]
k2 = { start = "10", stop = "1000", num = 40, spacing = "log" }
Tc = { start = "1e-6", stop = "1e-3", num = 25, spacing = "log" }
"""


def _large_sweep(workers: int) -> tuple[str, float, str]:
    """The 1000-point sweep of issue 'sweeps' (target <= 60 s on 2 cores), without heatmaps."""
    from pathlib import Path

    from certify.sweep.config import load_sweep_config
    from certify.sweep.run import run_sweep

    with tempfile.TemporaryDirectory() as tmp:
        grid_file = Path(tmp) / "grid.toml"
        grid_file.write_text(LARGE_GRID)
        grid = load_sweep_config(str(grid_file))
        t0 = time.perf_counter()
        res = run_sweep(grid, Path(tmp) / "out", workers=workers, figures=False, show_progress=False)
        seconds = time.perf_counter() - t0
    per_point = sum(float(r["seconds"]) for r in res.rows) / len(res.rows)
    counts = ", ".join(f"{k} {v}" for k, v in res.counts().items())
    return (
        f"sweep of {len(res.rows)} configurations, {workers} workers (CSV only)",
        seconds,
        f"{counts}; {per_point:.3f} s per point per worker",
    )


if __name__ == "__main__":
    main()
