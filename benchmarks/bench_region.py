"""Timings of ``certify region`` on the paper config (the deployed loop in full), next to the plain baseline.

    .venv/bin/python benchmarks/bench_region.py

Runs :func:`certify.application.deployed_loop.deployed_loop` as ``certify region`` does (scenario coverage, falsification,
trade-off curve, own optima), once to warm up (imports, numba, compiled problems) and once timed, and prints the
time of each part (measured by wrapping the functions it calls) with its ratio to one plain cvxpy + Clarabel
endpoint-LMI solve of the same run.  Not a test: numbers depend on the machine and load.
"""

from __future__ import annotations

import collections
import functools
import time

from baseline import baseline_seconds

#: (module, function, label) of the parts timed; a part called inside another is counted in both
PARTS = (
    ("certify.engine.region.clip", "certify_box", "rho box and clip search (certify_box calls)"),
    ("certify.engine.region.lmi", "solve_region", "regional SDP solves + exact checks"),
    ("certify.sim.scenario_coverage", "scenario_coverage", "scenario coverage (dwell comparison bound)"),
    ("certify.sim.falsify", "falsify", "falsification in simulation"),
    ("certify.engine.region.tradeoff", "tradeoff", "trade-off curve"),
)


def _wrap(totals: dict, module, name: str, label: str) -> None:
    original = getattr(module, name)

    @functools.wraps(original)
    def timed(*args, **kwargs):
        start = time.perf_counter()
        try:
            return original(*args, **kwargs)
        finally:
            totals[label] += time.perf_counter() - start

    setattr(module, name, timed)


def main() -> None:
    import importlib

    import certify.application.deployed_loop as loop  # the module itself: its names are wrapped
    from certify.auditing.config import load_audit_config
    from certify.engine import classes
    from certify.engine.system import SampledSystem

    baseline = baseline_seconds(SampledSystem.paper())
    config = load_audit_config()
    a, d, u, clip, rates = config.deployment

    def run():
        return loop.deployed_loop(
            config.system, a, d, u, clip, rates, box_certifier=classes.certifier(refute=True)
        )  # the defaults of certify region: every part on

    run()  # warm-up: imports, numba compilation, compiled problems
    totals: dict = collections.defaultdict(float)
    for module_name, name, label in PARTS:  # the names deployed_loop looks up
        module = importlib.import_module(module_name)
        holder = loop if name in ("tradeoff",) else getattr(loop, _alias(module_name), module)
        _wrap(totals, holder, name, label)
    start = time.perf_counter()
    result = run()
    total = time.perf_counter() - start
    print(f"{'what':50s} {'seconds':>9s} {'x baseline':>11s}")
    print(f"{'plain cvxpy + Clarabel endpoint LMI (baseline)':50s} {baseline:9.3f} {1:11.1f}")
    print(f"{'certify region, paper config, warm (all parts)':50s} {total:9.3f} {total / baseline:11.1f}")
    for _, _, label in PARTS:
        print(f"  {label:48s} {totals[label]:9.3f} {totals[label] / baseline:11.1f}")
    broken = 0 if result.falsification is None else len(result.falsification.broken)
    print(f"(dwell N* = {result.dwell.samples}, falsification: {broken} broken)")


def _alias(module_name: str) -> str:
    """The name under which certify.application.deployed_loop imports the module (clip_mod, region_lmi, ...)."""
    return {
        "certify.engine.region.clip": "clip_mod",
        "certify.engine.region.lmi": "region_lmi",
        "certify.sim.scenario_coverage": "scenario_coverage",
        "certify.sim.falsify": "falsify_mod",
    }[module_name]


if __name__ == "__main__":
    main()
