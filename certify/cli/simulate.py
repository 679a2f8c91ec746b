"""``certify simulate SCENARIO``: run a Section-7 scenario and print its metrics table."""
from __future__ import annotations

import json
import math
import sys
from dataclasses import replace
from pathlib import Path

from certify.atomic import atomic_dir
from certify.engine.system import PAPER_GAINS
from certify.errors import ModelError, ParameterError
from certify.learn import model
from certify.numbers import PARAMETER_MAX, finite_float, parameter
from certify.observer import stability_map as observer_map
from certify.sim import figures as fig
from certify.sim.controllers import Observer
from certify.sim.engine import PlantConfig, check_cases
from certify.sim.estimators import MLPEstimator
from certify.sim.runner import parse_controllers, run_scenario
from certify.sim.scenarios import SCENARIOS, Scenario, get_scenario, transition_case

NAME = "simulate"
HELP = "closed-loop simulation of a Section-7 scenario (expert, observer, student)"
DESCRIPTION = (
    "Runs every case of SCENARIO with each controller on its own plant copy (batched, numba-compiled) and "
    "prints the metrics in the paper's column layout; writes figures of a, d, x1, x2, u per controller to --out. "
    "Without --student the student uses the privileged oracle alpha = 1/a and its rows say student-oracle. "
    "Failure rule: diverged or window RMSE(e1) > 0.1 (certify.sim.metrics)."
)


def add_arguments(parser) -> None:
    parser.add_argument("scenario", help=f"one of: {', '.join(SCENARIO_NAMES)}")
    parser.add_argument("--controllers", default=None, help="comma list of expert,observer,student (default: the scenario's)")
    parser.add_argument("--student", metavar="DIR", help="trained estimator folder (certify.learn.model.load_student)")
    parser.add_argument("--json", action="store_true", help="print the rows as JSON instead of a table")
    parser.add_argument("--out", metavar="DIR", help="folder for figures and metrics.json (default build/simulate/SCENARIO)")
    parser.add_argument("--no-figures", action="store_true", help="skip figures (only metrics.json is written)")
    parser.add_argument("--Tc", default=PAPER_GAINS["Tc"], help=f"sample period Tc [s] (default {PAPER_GAINS['Tc']})")
    parser.add_argument("--horizon", default=None, help="override every case's horizon (s)")
    parser.add_argument("--noise", default=None, help="override sigma_x1 of every case (sigma_x2 = 10 sigma_x1)")
    parser.add_argument("--L", default=None, help="observer gain(s), comma list (default: the scenario's)")
    parser.add_argument("--a", default="0.5:0.1", help="step scenario: plant gain a [-], before:after (default 0.5:0.1)")
    parser.add_argument("--d", default="5:8", help="step scenario: d before:after (default 5:8)")
    parser.add_argument("--t-switch", default="1", help="step scenario: transition time in s (default 1)")


#: The scenarios of certify.sim.scenarios and the command line's own one-transition "step".
SCENARIO_NAMES = (*SCENARIOS, "step")


def _gain(text, name: str) -> float:
    """A plant or observer gain (a, L) or Tc: inside certify's one supported parameter domain."""
    return float(parameter(text, name))


def _bounded(text, name: str, sign: str = "", limit: bool = True) -> float:
    """A finite number, > 0 or >= 0 as ``sign`` says, of at most 1e9 in magnitude with ``limit`` (d, sigma_x1:
    beyond it the float plant overflows; a horizon or switch time is bounded by check_cases' sample budget)."""
    x = finite_float(text, name)
    if (sign == ">" and x <= 0) or (sign == ">=" and x < 0):
        raise ParameterError(f"{name} must be {sign} 0, got {text}")
    if limit and abs(x) > PARAMETER_MAX:
        raise ParameterError(f"{name} = {text} is outside the supported range [-1e9, 1e9]")
    return x


def _pair(text: str, name: str, parse):
    parts = str(text).split(":")
    if len(parts) not in (1, 2):
        raise ParameterError(f"{name} must be VALUE or BEFORE:AFTER, got {text!r}")
    vals = [parse(p, name) for p in parts]
    return (vals[0], vals[-1])


def _scenario(args):
    if args.scenario == "step":
        a0, a1 = _pair(args.a, "--a", _gain)
        d0, d1 = _pair(args.d, "--d", _bounded)
        ts = _bounded(args.t_switch, "--t-switch", ">=", limit=False)
        scenario = Scenario("step", "one rate-limited transition", (transition_case(f"a={a0:g}->{a1:g},d={d0:g}->{d1:g}", (a0, d0), (a1, d1), t_switch=ts, horizon=ts + 1.0),))
    elif args.scenario not in SCENARIOS:
        raise ParameterError(f"unknown scenario {args.scenario!r}; valid: {', '.join(SCENARIO_NAMES)}")
    else:
        scenario = get_scenario(args.scenario)
    cases = scenario.cases
    if args.horizon is not None:
        horizon = _bounded(args.horizon, "--horizon", ">", limit=False)
        cases = tuple(replace(c, horizon=horizon, window=(min(c.window[0], horizon / 2), min(c.window[1], horizon))) for c in cases)
    if args.noise is not None:
        sigma = _bounded(args.noise, "--noise", ">=")
        cases = tuple(replace(c, noise_x1=sigma, seed=c.seed or 7) for c in cases)
    gains = scenario.observer_gains
    if args.L is not None:
        gains = tuple(Observer(_gain(x, "--L")).L for x in str(args.L).split(","))
    return replace(scenario, cases=cases, observer_gains=gains)


def _student(directory):
    if directory is None:
        return None
    if not Path(directory).is_dir():
        raise ParameterError(f"--student {directory} is not a folder")
    estimator = model.load_student(directory)

    if not isinstance(estimator, MLPEstimator):
        raise ModelError(f"--student {directory} did not load an MLPEstimator (got {type(estimator).__name__})")
    return estimator


def _fmt(x) -> str:
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return "-"
    if x == 0:
        return "0"
    return f"{x:.3g}" if abs(x) < 1e-3 or abs(x) >= 1e4 else f"{x:#.3g}" if abs(x) < 1 else f"{x:.2f}"


def table(rows: list[dict]) -> str:
    """The paper's column layout: Case, Ctrl., RMSE(e1), max|e1|, RMS(x2), RMS(u), max|u|."""
    head = ["Case", "Ctrl.", "L", "RMSE(e1)", "max|e1|", "RMS(x2)", "RMS(u)", "max|u|", "status"]
    body = []
    for r in rows:
        status = "div." if r["diverged"] else ("fail*" if r["failed"] else "ok")
        body.append([r["case"], r["controller"], f"{r['L']:g}" if "L" in r else "", *(_fmt(r[k]) for k in ("rmse_e1", "max_abs_e1", "rms_x2", "rms_u", "max_abs_u")), status])
    widths = [max(len(str(x)) for x in col) for col in zip(head, *body)]
    line = lambda cells: "  ".join(str(c).ljust(w) if i < 3 else str(c).rjust(w) for i, (c, w) in enumerate(zip(cells, widths)))  # noqa: E731
    return "\n".join([line(head), line(["-" * w for w in widths])] + [line(b) for b in body])


def pivot(rows: list[dict], row_keys: tuple, title: str) -> str:
    """RMSE by case (rows) and observer gain (columns); * failure, div. divergence (tab:observer_regimes)."""
    obs = [r for r in rows if "L" in r]
    if not obs:
        return ""
    gains = sorted({r["L"] for r in obs})
    keys = list(dict.fromkeys(tuple(r.get(k) for k in row_keys) for r in obs))
    head = [*row_keys, *(f"L={g:g}" for g in gains)]
    body = []
    for key in keys:
        cells = [f"{v:g}" if isinstance(v, float) else str(v) for v in key]
        for g in gains:
            match = [r for r in obs if r["L"] == g and tuple(r.get(k) for k in row_keys) == key]
            r = match[0] if match else None
            cells.append("" if r is None else "div." if r["diverged"] else _fmt(r["rmse_e1"]) + ("*" if r["failed"] else ""))
        body.append(cells)
    widths = [max(len(str(x)) for x in col) for col in zip(head, *body)]
    out = [title, "  ".join(h.rjust(w) for h, w in zip(head, widths))]
    out += ["  ".join(c.rjust(w) for c, w in zip(b, widths)) for b in body]
    return "\n".join(out)


def run(args) -> int:
    scenario = _scenario(args)
    names = parse_controllers(args.controllers) if args.controllers is not None else scenario.default_controllers
    estimator = _student(args.student) if "student" in names else None
    config = PlantConfig(Tc=_gain(args.Tc, "--Tc"))
    check_cases(scenario.cases, config.Tc)  # before the output folder (and its parents) is created
    out = Path(args.out) if args.out else Path("build") / "simulate" / scenario.name
    figures = not args.no_figures
    small = len(scenario.cases) <= 12
    longest = max(c.horizon for c in scenario.cases)
    record_every = max(1, int(round(longest / config.Tc / 4000)))  # about 4000 plotted points per trace
    with atomic_dir(out) as tmp:
        result = run_scenario(scenario, names, estimator=estimator, config=config, record=figures and small,
                              record_every=record_every, progress=sys.stderr.isatty() or longest >= 10)
        rows = list(result.rows)
        (tmp / "metrics.json").write_text(json.dumps(rows, indent=1) + "\n")
        if figures:
            if small:
                fig.signal_figures(result.result, tmp)
            if scenario.name == "observer-scan":
                unit = [r for r in rows if r.get("d") == 1.0]
                fig.scan_figure(unit, tmp, "a", "L", "observer scan, d: 0 -> 1", "observer_scan")
                observer_map.figure(tmp / "observer_map.png", tested=sorted({(r["a"], r["L"]) for r in rows}))
            elif scenario.name == "gain-scan":
                fig.scan_figure(rows, tmp, "L", "controller", "observer gain scan, four tuning seeds", "gain_scan")
            elif scenario.name == "grid":
                fig.grid_figure(rows, tmp)
    if args.json:
        print(json.dumps(rows, indent=1))
    else:
        print(f"# {scenario.name}: {scenario.description}  (Tc = {config.Tc:g} s)")
        if scenario.name in ("observer-scan", "gain-scan"):
            keys = ("a", "d") if scenario.name == "observer-scan" else ("seed",)
            print(pivot(rows, keys, "window RMSE(e1) by observer gain  (* task failure, div. divergence)"))
            print()
        print(table(rows))
        print(f"# written to {out}")
    return 0
