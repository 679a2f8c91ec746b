"""``certify simulate SCENARIO``: run a Section-7 scenario and print its metrics table.

Two scenarios run on the deployed loop an audit config declares (``certify simulate region|clip
[CONFIG.toml]``, default the embedded audits/paper.toml): ``region`` falsifies the regional
certificate in simulation (:func:`certify.application.falsification.run_region`; exit 1 on a counterexample) and
``clip`` compares the student with and without its output clip (:func:`certify.application.falsification.run_clip`).
"""

from __future__ import annotations

import json
import math
import sys
from dataclasses import replace
from pathlib import Path

from certify.application.falsification import clip_statements, deployment, run_clip, run_region
from certify.atomic import atomic_dir, check_output_dir
from certify.cli.arguments import add_force
from certify.console import log
from certify.engine.system import PAPER_GAINS
from certify.errors import ExitCode, ModelError, ParameterError
from certify.learn import model
from certify.numbers import PARAMETER_MAX, finite_float, parameter
from certify.observer import stability_map as observer_map
from certify.sim import figures as fig
from certify.sim.controllers import Observer
from certify.sim.engine import PlantConfig, check_cases
from certify.sim.estimators import MLPEstimator
from certify.sim.falsify import FACTOR
from certify.sim.runner import parse_controllers, run_scenario
from certify.sim.scenarios import SCENARIOS, Scenario, get_scenario, transition_case

NAME = "simulate"
COMMAND = "certify simulate"  #: named in the marker of its output folders
#: the largest --factor of the region scenario (a trial's size over its proved bound)
MAX_FACTOR = 1000.0
HELP = "closed-loop simulation of a Section-7 scenario (expert, observer, student)"
DESCRIPTION = (
    "Runs every case of SCENARIO with each controller on its own plant copy (batched, numba-compiled) and "
    "prints the metrics in the paper's column layout; writes figures of a, d, x1, x2, u per controller to --out. "
    "Without --student the student uses the privileged oracle alpha = 1/a and its rows say student-oracle. "
    "Failure rule: diverged or window RMSE(e1) > 0.1 (certify.sim.metrics). "
    "region [CONFIG.toml]: every claim of the regional certificate of the declared loop at 0.99 of its proved bound "
    "against adversarial alphahat sequences inside the clip, and the conservatism ratios; exit 0 if nothing saturated "
    "or diverged, 1 if something did (a counterexample is a bug in a proof), 3 if there is no regional certificate. "
    "clip [CONFIG.toml]: the student with and without its output clip on the canonical cases and at a = 0.05, 1.5: "
    "RMSE, saturation and the fractions of samples where rho = a alpha_hat left the certified interval, the clip's box "
    "and the clip range [a alpha_L, a alpha_U]; what the clip guarantees and what it does not."
)


def add_arguments(parser) -> None:
    parser.add_argument("scenario", help=f"one of: {', '.join(SCENARIO_NAMES)}")
    parser.add_argument(
        "config",
        nargs="?",
        metavar="CONFIG.toml",
        help="region and clip: audit TOML with [plant], [student] clip, [actuator] u_max "
        "(default: the embedded audits/paper.toml)",
    )
    parser.add_argument(
        "--controllers", default=None, help="comma list of expert,observer,student (default: the scenario's)"
    )
    parser.add_argument("--student", metavar="DIR", help="trained estimator folder (certify.learn.model.load_student)")
    parser.add_argument(
        "--json",
        action="store_true",
        help="print the rows (region, clip: the whole document) as JSON instead of a table",
    )
    parser.add_argument(
        "--out", metavar="DIR", help="folder for figures and metrics.json (default build/simulate/SCENARIO)"
    )
    add_force(parser)
    parser.add_argument("--no-figures", action="store_true", help="skip figures (only metrics.json is written)")
    parser.add_argument(
        "--Tc",
        default=None,
        help=f"sample period Tc [s] (default {PAPER_GAINS['Tc']}; not for region and clip: they run the config's system)",
    )
    parser.add_argument("--horizon", default=None, help="override every case's horizon (s)")
    parser.add_argument("--noise", default=None, help="override sigma_x1 of every case (sigma_x2 = 10 sigma_x1)")
    parser.add_argument("--L", default=None, help="observer gain(s), comma list (default: the scenario's)")
    parser.add_argument(
        "--a", default="0.5:0.1", help="step scenario: plant gain a [-], before:after (default 0.5:0.1)"
    )
    parser.add_argument("--d", default="5:8", help="step scenario: d before:after (default 5:8)")
    parser.add_argument("--t-switch", default="1", help="step scenario: transition time in s (default 1)")
    parser.add_argument(
        "--factor",
        default=None,
        help=f"region: size of every trial over its proved bound [-] "
        f"(default {FACTOR}; e.g. 3 shows the falsifier finding saturation)",
    )
    parser.add_argument(
        "--open-loop",
        action="store_true",
        help="region: only the open-loop alphahat sequences (skip the two greedy state-feedback adversaries)",
    )


#: The scenarios of certify.sim.scenarios, the command line's own one-transition "step" and the falsification "region".
SCENARIO_NAMES = (*SCENARIOS, "step", "region")
#: the scenarios that run on an audit config's declared loop (its system, clip, u_max), and the flags they refuse
DEPLOYED = {"region": ("controllers", "student", "Tc", "horizon", "noise", "L"), "clip": ("controllers", "Tc", "L")}
#: flags only some scenarios take
ONLY = {"config": ("region", "clip"), "factor": ("region",), "open_loop": ("region",)}
FLAG_NAMES = {"config": "CONFIG.toml", "open_loop": "--open-loop"}


def _check_flags(args) -> None:
    """An unknown scenario, or a flag the scenario does not take: ParameterError (exit 2) before any work."""
    if args.scenario not in SCENARIO_NAMES:
        raise ParameterError(f"unknown scenario {args.scenario!r}; valid: {', '.join(SCENARIO_NAMES)}")
    given = [
        k
        for k in ("config", "factor", "open_loop", "controllers", "student", "Tc", "horizon", "noise", "L")
        if getattr(args, k) not in (None, False)
    ]
    for key in given:
        name = FLAG_NAMES.get(key, "--" + key)
        if key in ONLY and args.scenario not in ONLY[key]:
            raise ParameterError(
                f"{name} applies only to the {' and '.join(ONLY[key])} scenario{'s' if len(ONLY[key]) > 1 else ''}"
            )
        if key in DEPLOYED.get(args.scenario, ()):
            raise ParameterError(
                f"{name} does not apply to the {args.scenario} scenario (it runs the config's system"
                + (", clip and u_max)" if args.scenario == "region" else " with the student, clipped and unclipped)")
            )


def _factor(text) -> float:
    if text is None:
        return FACTOR
    x = _bounded(text, "--factor", ">", limit=False)
    if x > MAX_FACTOR:
        raise ParameterError(f"--factor must be <= {MAX_FACTOR:g}, got {text}")
    return x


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
        scenario = Scenario(
            "step",
            "one rate-limited transition",
            (transition_case(f"a={a0:g}->{a1:g},d={d0:g}->{d1:g}", (a0, d0), (a1, d1), t_switch=ts, horizon=ts + 1.0),),
        )
    else:
        scenario = get_scenario(args.scenario)
    cases = scenario.cases
    if args.horizon is not None:
        horizon = _bounded(args.horizon, "--horizon", ">", limit=False)
        cases = tuple(
            replace(c, horizon=horizon, window=(min(c.window[0], horizon / 2), min(c.window[1], horizon)))
            for c in cases
        )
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
        body.append(
            [
                r["case"],
                r["controller"],
                f"{r['L']:g}" if "L" in r else "",
                *(_fmt(r[k]) for k in ("rmse_e1", "max_abs_e1", "rms_x2", "rms_u", "max_abs_u")),
                status,
            ]
        )
    widths = [max(len(str(x)) for x in col) for col in zip(head, *body)]
    line = lambda cells: "  ".join(
        str(c).ljust(w) if i < 3 else str(c).rjust(w) for i, (c, w) in enumerate(zip(cells, widths))
    )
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
            cells.append(
                "" if r is None else "div." if r["diverged"] else _fmt(r["rmse_e1"]) + ("*" if r["failed"] else "")
            )
        body.append(cells)
    widths = [max(len(str(x)) for x in col) for col in zip(head, *body)]
    out = [title, "  ".join(h.rjust(w) for h, w in zip(head, widths))]
    out += ["  ".join(c.rjust(w) for c, w in zip(b, widths)) for b in body]
    return "\n".join(out)


def run(args) -> int:
    _check_flags(args)
    if args.scenario == "region":
        return _run_region(args)
    if args.scenario == "clip":
        return _run_clip(args)
    scenario = _scenario(args)
    names = parse_controllers(args.controllers) if args.controllers is not None else scenario.default_controllers
    estimator = _student(args.student) if "student" in names else None
    config = PlantConfig(Tc=_gain(PAPER_GAINS["Tc"] if args.Tc is None else args.Tc, "--Tc"))
    check_cases(scenario.cases, config.Tc)  # before the output folder (and its parents) is created
    out = Path(args.out) if args.out else Path("build") / "simulate" / scenario.name
    figures = not args.no_figures
    small = len(scenario.cases) <= 12
    longest = max(c.horizon for c in scenario.cases)
    record_every = max(1, int(round(longest / config.Tc / 4000)))  # about 4000 plotted points per trace
    with atomic_dir(out, command=COMMAND, force=args.force) as tmp:
        result = run_scenario(
            scenario,
            names,
            estimator=estimator,
            config=config,
            record=figures and small,
            record_every=record_every,
            progress=sys.stderr.isatty() or longest >= 10,
        )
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


# --------------------------------------------------------------------------- region: falsification
def _run_region(args) -> int:
    factor = _factor(args.factor)
    dep = deployment(args.config)  # a bad config is refused before the output folder exists
    out = Path(args.out) if args.out else Path("build") / "simulate" / "region"
    check_output_dir(out, "--out", COMMAND, args.force)
    log(
        f"certify simulate region: {dep.source}, clip ({float(dep.clip[0]):g}, {float(dep.clip[1]):g}), "
        f"claims at {factor:g} x their bounds"
    )
    with atomic_dir(out, command=COMMAND, force=args.force) as tmp:
        result = run_region(dep, factor, greedy=not args.open_loop)
        doc = result.to_json()
        (tmp / "metrics.json").write_text(json.dumps(doc, indent=1) + "\n")
        if not args.no_figures and result.falsification is not None:
            falsification_figure(result, tmp / "falsification.png")
    if args.json:
        print(json.dumps(doc, indent=1))
    else:
        print(region_report(result))
        print(f"# written to {out}")
    if result.certificate is None:
        return int(ExitCode.INCONCLUSIVE)
    return int(ExitCode.REFUTED if result.broken else ExitCode.CERTIFIED)


def region_report(result) -> str:
    """The header, one row per falsification trial, the conservatism ratios and the outcome."""
    dep = result.deployment

    def f(pair) -> str:
        return f"({float(pair[0]):.4g}, {float(pair[1]):.4g})"

    analysed = f(result.analysed_clip) if result.analysed_clip else "-"
    lines = [
        f"# region: falsification of the regional certificate on {dep.source} (evidence in simulation, never a proof)",
        f"# declared clip {f(dep.clip)}; analysed clip {analysed}: {result.analysed_reason}",
    ]
    fals = result.falsification
    if fals is None:
        return "\n".join(lines + ["result: no regional certificate, nothing to falsify (exit 3)"])
    runs = max((t.runs for t in fals.trials), default=0)
    lines.append(
        f"# every claim at {result.factor:g} x its proved bound against {runs} alphahat sequences inside the clip "
        "(constant ends, bang-bang, random switching" + (", greedy-u, greedy-V)" if runs > 26 else ")")
    )
    head = ["trial", "a", "tried", "proved", "tried/proved", "max|u|/u_max", "saturated", "diverged", "worst"]
    body = [
        [
            t.claim,
            f"{t.a:.4g}",
            f"{t.size:.6g}",
            f"{t.bound:.6g}",
            f"{abs(t.size) / t.bound:.3g}",
            f"{t.max_u_ratio:.4f}",
            f"{t.saturated}/{t.runs}",
            f"{t.diverged}/{t.runs}",
            t.worst,
        ]
        for t in fals.trials
    ]
    lines.append(_columns(head, body, left=(0, 8)))
    lines.append(f"# {result.dwell_note()}")
    ratios = ", ".join(
        f"{c.claim} {c.ratio:.3g}" if c.ratio is not None else f"{c.claim} none up to {c.cap:g}x"
        for c in fals.conservatism
    )
    lines.append(f"conservatism (smallest saturating size / proved bound): {ratios}")
    broken = len(result.broken)
    lines.append(
        f"result: {broken} of {len(fals.trials)} trials saturated or diverged: "
        + ("COUNTEREXAMPLE: a bug in a proof (exit 1)" if broken else "no counterexample (exit 0)")
    )
    return "\n".join(lines)


def _columns(head: list, body: list, left=(0,)) -> str:
    widths = [max(len(str(x)) for x in col) for col in zip(head, *body)]

    def line(cells) -> str:
        return "  ".join(
            str(c).ljust(w) if i in left else str(c).rjust(w) for i, (c, w) in enumerate(zip(cells, widths))
        ).rstrip()

    return "\n".join([line(head), line(["-" * w for w in widths])] + [line(b) for b in body])


# --------------------------------------------------------------------------- clip: clipped against unclipped
def _run_clip(args) -> int:
    dep = deployment(args.config)
    scenario = _scenario(args)
    estimator = _student(args.student)
    config = dep.plant_config()
    check_cases(scenario.cases, config.Tc)
    out = Path(args.out) if args.out else Path("build") / "simulate" / "clip"
    with atomic_dir(out, command=COMMAND, force=args.force) as tmp:
        result = run_clip(scenario, dep, estimator, config)
        doc = result.to_json()
        (tmp / "metrics.json").write_text(json.dumps(doc, indent=1) + "\n")
        if not args.no_figures:
            clip_figure(result, tmp / "clip_rho.png")
    if args.json:
        print(json.dumps(doc, indent=1))
    else:
        print(clip_report(result))
        print(f"# written to {out}")
    return clip_exit_code(result)


def clip_exit_code(result) -> int:
    """1 if a clipped run left its clip range [a alpha_L, a alpha_U] (the one thing the clip guarantees), else 0."""
    left = [r for r in result.rows if r["variant"] == "clipped" and r["outside_clip_range"] != 0]
    return int(ExitCode.REFUTED if left else ExitCode.CERTIFIED)


def _pct(x) -> str:
    if x is None or not math.isfinite(x):
        return "-"
    return "0" if x == 0 else "100%" if x == 1 else f"{100 * x:.3g}%"


def clip_report(result) -> str:
    """Header, one row per case and variant, and the sentences of :func:`certify.application.falsification.clip_statements`."""
    dep, box, clip = result.deployment, result.box, result.clip

    def g(x) -> str:
        return f"{float(x):.4g}"

    where = (
        f"certified interval [{g(dep.rho[0])}, {g(dep.rho[1])}]; box [{g(box.box[0])}, {g(box.box[1])}] "
        f"of a in [{g(dep.a_range[0])}, {g(dep.a_range[1])}]"
    )
    lines = [
        f"# clip: the {result.student} with and without its output clip ({g(clip[0])}, {g(clip[1])}) on {dep.source}",
        f"# rho = a alpha_hat on every sample; {where}; RMSE and saturation on the case window",
    ]
    head = [
        "case",
        "a",
        "d",
        "clip range",
        "proved",
        "variant",
        "RMSE(e1)",
        "max|u|",
        "sat.",
        "rho min..max",
        "out cert.",
        "out box",
        "out clip range",
        "status",
    ]
    body = []
    for r in result.rows:
        status = "div." if r["diverged"] else ("fail*" if r["failed"] else "ok")
        lo, hi = r["clip_range"]
        rho = "-" if r["rho_min"] is None else f"{r['rho_min']:.4g}..{r['rho_max']:.4g}"
        body.append(
            [
                r["case"],
                f"{r['a']:g}",
                f"{r['d']:g}",
                f"[{lo:.4g}, {hi:.4g}]",
                r["clip_range_class"] or r["clip_range_verdict"],
                r["variant"],
                _fmt(r["rmse_e1"]),
                _fmt(r["max_abs_u"]),
                _pct(r["saturated_fraction"]),
                rho,
                _pct(r["outside_certified"]),
                _pct(r["outside_box"]),
                _pct(r["outside_clip_range"]),
                status,
            ]
        )
    lines.append(_columns(head, body, left=(0, 3, 4, 5)))
    guaranteed, not_guaranteed = clip_statements(result)
    lines += [f"guaranteed      {s}" for s in guaranteed] + [f"not guaranteed  {s}" for s in not_guaranteed]
    return "\n".join(lines)


# --------------------------------------------------------------------------- figures of the two
def _plt():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def falsification_figure(result, path: Path) -> Path:
    """max|u|/u_max of every trial (worst adversary), the saturation line at 1."""
    plt = _plt()
    trials = result.falsification.trials
    fig, ax = plt.subplots(figsize=(8, 0.35 * len(trials) + 1.5))
    labels = [f"{t.claim} {t.size:+.4g} a={t.a:.3g} ({abs(t.size) / t.bound:.3g}x)" for t in trials]
    ax.barh(range(len(trials)), [t.max_u_ratio for t in trials], color=["C3" if t.broken else "C0" for t in trials])
    ax.axvline(1.0, color="k", ls="--", lw=0.8)
    ax.set_yticks(range(len(trials)), labels, fontsize=7)
    ax.invert_yaxis()
    ax.set_xlabel("max |u| / u_max over the adversaries (red: saturated or diverged)")
    ax.set_title(f"falsification at {result.factor:g} x the proved bounds", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def clip_figure(result, path: Path) -> Path:
    """rho_k clipped and unclipped per case, the certified interval shaded, the clip range dashed."""
    plt = _plt()
    cases = list(result.traces)
    cols = 2
    rows = (len(cases) + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(9, 2.0 * rows), sharex=True, squeeze=False)
    by_case = {r["case"]: r for r in result.rows if r["variant"] == "clipped"}
    for ax, name in zip(axes.flat, cases):
        t, traces = result.traces[name]
        ax.axhspan(float(result.deployment.rho[0]), float(result.deployment.rho[1]), color="0.9", zorder=-1)
        for lim in by_case[name]["clip_range"]:
            ax.axhline(lim, color="C3", ls="--", lw=0.8)
        for variant, style in (("clipped", "-"), ("unclipped", ":")):
            ax.plot(t, traces[variant], style, lw=1.1, label=variant)
        a = f"a={by_case[name]['a']:g}"
        ax.set_title(name if name == a else f"{name}: {a}", fontsize=8)
        ax.tick_params(labelsize=7)
    for ax in axes.flat[len(cases) :]:
        ax.set_visible(False)
    axes.flat[0].legend(fontsize=7)
    fig.text(
        0.01,
        0.5,
        "rho = a alpha_hat (shaded: certified interval, dashed: clip range)",
        rotation=90,
        va="center",
        fontsize=8,
    )
    fig.text(0.5, 0.01, "t [s]", ha="center", fontsize=8)
    fig.subplots_adjust(left=0.08, right=0.98, bottom=0.06, top=0.95, hspace=0.45, wspace=0.15)
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path
