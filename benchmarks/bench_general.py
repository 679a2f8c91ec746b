"""A general 6-state quadratic decision against a plain cvxpy + Clarabel solve of the same LMI, in the same run,
and the paper path's decision and search (issue 19: at most 3x the plain solve; the paper path no slower).

    .venv/bin/python benchmarks/bench_general.py [--repeat N] [--paper-only]

The 6-state family is the block-diagonal one of the tests (the paper's loop, a rotation, a scalar; no solver
hints: S = J = I, h = 1).  "decide" is :func:`certify.engine.decide.certify_interval` on [0.1, 60] without the
refutation search: the solve, the rounding and the exact rational check of the certificate.  The plain solve builds
P = P^T (6x6), trace P = 1, P >= 0, P - A(rho_i)^T P A(rho_i) >= t I at both ends, max t, from scratch, and solves
it once with Clarabel.  Not a test: numbers depend on the machine and its load.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from dataclasses import replace
from pathlib import Path

from baseline import timed

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))  # the test families, one definition


def plain_family_lmi_solve(system, lo: float, hi: float) -> float:
    """Seconds for the plain LMI of the module docstring (built from scratch, solved once)."""
    import cvxpy as cp
    import numpy as np

    start = time.perf_counter()
    n = system.n
    P = cp.Variable((n, n), symmetric=True)
    t = cp.Variable()
    cons = [cp.trace(P) == 1, P >> 0]
    for r in (lo, hi):
        A = system.A(r)
        M = P - A.T @ P @ A
        cons.append((M + M.T) / 2 >> t * np.eye(n))
    cp.Problem(cp.Maximize(t), cons).solve(solver=cp.CLARABEL)
    return time.perf_counter() - start


def paper_rows(repeat: int) -> list[tuple[str, float]]:
    from certify.engine.decide import certify_interval
    from certify.engine.interval import max_upper
    from certify.engine.system import SampledSystem

    paper = SampledSystem.paper()
    max_upper(paper, "0.1")  # warm-up: imports, the Jury conditions, the solver's compiled form
    return [
        (
            "paper: decide [0.1, 4] (solve + exact check)",
            timed(lambda: certify_interval(paper, "0.1", "4", refute=False), repeat),
        ),
        ("paper: max-interval search (rho_L = 0.1)", timed(lambda: max_upper(paper, "0.1"), max(1, repeat // 2))),
    ]


def general_rows(repeat: int) -> list[tuple[str, float]]:
    from general_systems import SIX

    from certify.engine.decide import certify_interval

    plain_family_lmi_solve(SIX, 0.1, 60.0)  # warm-up (imports)
    plain = statistics.median(plain_family_lmi_solve(SIX, 0.1, 60.0) for _ in range(repeat))
    result = certify_interval(SIX, "0.1", "60", refute=False)
    assert result.verdict.value == "certified", result.reason  # the benchmark times a real certificate
    fresh = iter(range(10**6))

    def first_decision() -> None:  # a new family each time: its maps are not cached yet
        system = replace(SIX, name=f"fresh {next(fresh)}")
        certify_interval(system, "0.1", "60", refute=False)

    return [
        ("plain cvxpy+Clarabel solve of the 6-state LMI (baseline)", plain),
        ("6 states: first decide on a new family (its maps built)", timed(first_decision, repeat)),
        (
            "6 states: decide [0.1, 60] (solve + exact check)",
            timed(lambda: certify_interval(SIX, "0.1", "60", refute=False), repeat),
        ),
    ]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=7)
    parser.add_argument("--paper-only", action="store_true", help="only the paper path's rows (to compare commits)")
    args = parser.parse_args()
    rows = [] if args.paper_only else general_rows(args.repeat)
    rows += paper_rows(args.repeat)
    baseline = rows[0][1] if not args.paper_only else None
    width = max(len(name) for name, _ in rows)
    print(f"{'what':<{width}}  {'seconds':>10}  {'x baseline':>10}")
    for name, seconds in rows:
        ratio = f"{seconds / baseline:>10.2f}" if baseline else f"{'-':>10}"
        print(f"{name:<{width}}  {seconds:>10.4f}  {ratio}")


if __name__ == "__main__":
    main()
