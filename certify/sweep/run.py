"""Parameter sweeps: per grid point (k1, k2, Tc, rho_L) the maximal exactly
verified rho_U, the frozen-rho limit and the gap between them.

One code path for every executor: points are submitted to a
``concurrent.futures``-style executor and collected with ``as_completed`` —
a local :class:`~concurrent.futures.ProcessPoolExecutor` (``--workers N``), the
calling process (``workers=1``), or a Dask distributed cluster through
``Client(address).get_executor()`` (``--scheduler ADDRESS``).  The worker
function :func:`evaluate_point` takes and returns plain dicts of strings and
floats, so nothing heavier than that crosses a process or network boundary.

A point that fails is recorded with status ``failed`` and its reason, and the
sweep goes on.  Rows are appended to ``sweep.csv`` as they finish (flushed per
row), so an interrupted sweep resumes from the CSV: points already in it are
not recomputed; a torn last line is ignored.  At the end the CSV is rewritten in
grid order (atomically) and the heatmaps are drawn.
"""
from __future__ import annotations

import concurrent.futures as cf
import csv
import io
import math
import os
import time
from dataclasses import dataclass
from fractions import Fraction
from pathlib import Path
from typing import Any, Callable, Iterable

from certify.atomic import atomic_write_text, check_output_dir
from certify.console import log, progress
from certify.engine import frozen, interval
from certify.engine.system import SampledSystem
from certify.errors import ConfigError, ParameterError
from certify.numbers import decimal_text, format_exact
from certify.sweep.config import SWEEP_AXES, SweepConfig

CSV_NAME = "sweep.csv"
COLUMNS = (
    "k1", "k2", "Tc", "rho_L",            # the grid point, exact text
    "status",                              # ok | refuted | none | failed
    "rho_U",                               # maximal exactly verified rho_U (exact text), empty if none
    "rho_U_float", "frozen_limit",         # floats, for reading and plotting
    "gap", "ratio",                        # frozen_limit - rho_U, rho_U / frozen_limit
    "iterations", "seconds", "reason",
)
STATUSES = ("ok", "refuted", "none", "failed")


def point_key(point: dict[str, Any]) -> tuple[str, ...]:
    """The exact identity of a grid point (for resuming)."""
    return tuple(format_exact(Fraction(point[n])) for n in SWEEP_AXES)


def evaluate_point(point: dict[str, str]) -> dict[str, str]:
    """Evaluate one grid point; never raises (a failure becomes a row with its reason).

    ``point`` maps k1, k2, Tc, rho_L to exact strings.  Status: ``ok`` (a
    certified rho_U), ``refuted`` (A_d(rho_L) is frozen-unstable: no interval
    starting there can be certified), ``none`` (nothing certified above rho_L),
    ``failed`` (an error; ``reason`` says which).
    """
    start = time.perf_counter()
    row = {n: format_exact(Fraction(point[n])) for n in SWEEP_AXES}
    row.update({"status": "failed", "rho_U": "", "rho_U_float": "", "frozen_limit": "", "gap": "", "ratio": "", "iterations": "", "reason": ""})
    try:
        system = SampledSystem(point["k1"], point["k2"], point["Tc"])
        rho_L = Fraction(point["rho_L"])
        limit = frozen.frozen_interval(system).upper_float
        row["frozen_limit"] = "" if limit is None else repr(float(limit))
        if not frozen.frozen_schur_exact(system, rho_L):
            row.update(status="refuted", reason="A_d(rho_L) is not Schur stable (exact Jury test)")
        else:
            search = interval.max_upper(system, rho_L)
            row["iterations"] = str(search.iterations)
            ok = search.rho_hi is not None and search.certificate is not None and getattr(search.verification, "valid", None) is True
            if ok:
                rho_U = Fraction(search.rho_hi)
                row.update(status="ok", rho_U=format_exact(rho_U), rho_U_float=repr(float(rho_U)))
                if limit is not None and math.isfinite(limit):
                    row["gap"] = repr(float(limit) - float(rho_U))
                    row["ratio"] = repr(float(rho_U) / float(limit))
            else:
                row.update(status="none", reason="no exactly verified interval above rho_L")
    except Exception as exc:  # noqa: BLE001 - a failing point is recorded with its reason; the sweep goes on
        row.update(status="failed", reason=f"{type(exc).__name__}: {exc}".replace("\n", " ")[:300])
    row["seconds"] = f"{time.perf_counter() - start:.4f}"
    return row


# --------------------------------------------------------------------------- CSV
def read_rows(path: Path) -> list[dict[str, str]]:
    """Rows of an existing sweep CSV; a torn (incomplete) last line is dropped."""
    text = path.read_text(encoding="utf-8")
    if not text.strip():
        return []
    lines = text.splitlines(keepends=True)
    if not text.endswith("\n"):
        lines = lines[:-1]  # interrupted mid-write
    reader = csv.DictReader(io.StringIO("".join(lines)))
    if tuple(reader.fieldnames or ()) != COLUMNS:
        raise ConfigError(f"{path}: not a certify sweep CSV (columns {reader.fieldnames}, expected {list(COLUMNS)}); use another --out")
    rows = []
    for row in reader:
        if row.get("status") in STATUSES and all(row.get(n) for n in SWEEP_AXES):
            rows.append({c: row.get(c) or "" for c in COLUMNS})
    return rows


def _csv_text(rows: Iterable[dict[str, str]], header: bool = True) -> str:
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=COLUMNS, lineterminator="\n")
    if header:
        w.writeheader()
    for r in rows:
        w.writerow(r)
    return buf.getvalue()


# --------------------------------------------------------------------------- executors
@dataclass
class _Inline:
    """The calling process as an executor (workers = 1): same submit/as_completed protocol."""

    def submit(self, fn: Callable, *args: Any) -> cf.Future:
        fut: cf.Future = cf.Future()
        try:
            fut.set_result(fn(*args))
        except BaseException as exc:  # noqa: BLE001
            fut.set_exception(exc)
        return fut

    def shutdown(self, wait: bool = True, cancel_futures: bool = False) -> None:
        pass


def make_executor(workers: int = 1, scheduler: str | None = None):
    """(executor, closer): local processes, inline, or a Dask cluster at ``scheduler``."""
    if scheduler is not None:
        try:
            from distributed import Client
        except ImportError:  # pragma: no cover - dask[distributed] is a dependency
            raise ParameterError("--scheduler needs dask[distributed] installed") from None
        try:
            client = Client(scheduler, timeout="10s") if isinstance(scheduler, str) else Client(scheduler)
        except (OSError, TimeoutError) as exc:
            raise ParameterError(f"--scheduler {scheduler}: cannot connect ({exc})") from None
        executor = client.get_executor()

        def close() -> None:
            client.close()

        return executor, close
    if not isinstance(workers, int) or workers < 1:
        raise ParameterError(f"--workers must be a positive integer, got {workers!r}")
    if workers == 1:
        return _Inline(), lambda: None
    import multiprocessing

    executor = cf.ProcessPoolExecutor(max_workers=workers, mp_context=multiprocessing.get_context("spawn"))
    return executor, lambda: executor.shutdown(wait=True, cancel_futures=True)


# --------------------------------------------------------------------------- the sweep
@dataclass(frozen=True)
class SweepResult:
    rows: tuple[dict[str, str], ...]
    csv_path: Path
    figures: tuple[Path, ...]
    computed: int
    resumed: int
    seconds: float

    def counts(self) -> dict[str, int]:
        out = {s: 0 for s in STATUSES}
        for r in self.rows:
            out[r["status"]] += 1
        return out


def run_sweep(
    config: SweepConfig,
    out: str | os.PathLike,
    *,
    workers: int = 1,
    scheduler: Any = None,
    figures: bool = True,
    show_progress: bool = True,
) -> SweepResult:
    """Evaluate every grid point of ``config`` (resuming from ``out/sweep.csv``) and write CSV + heatmaps."""
    t0 = time.perf_counter()
    out = Path(out)
    check_output_dir(out, "--out")
    csv_path = out / CSV_NAME
    done: dict[tuple[str, ...], dict[str, str]] = {}
    if csv_path.exists():
        for row in read_rows(csv_path):
            done[point_key(row)] = row
    points = config.points()
    keys = [point_key(p) for p in points]
    todo = [p for p, k in zip(points, keys) if k not in done]
    resumed = len(points) - len(todo)
    if resumed:
        log(f"sweep: resuming, {resumed} of {len(points)} points already in {csv_path}")
    # connect (or start workers) before anything is written: a bad --scheduler leaves no folder behind
    executor, close = make_executor(workers, scheduler) if todo else (None, lambda: None)
    computed = 0
    try:
        try:
            out.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise ParameterError(f"--out {out} cannot be created: {exc.strerror}") from None
        if not os.access(out, os.W_OK):
            raise ParameterError(f"--out {out} is not writable")
        # rewrite without a possibly torn last line, then append rows as they finish
        atomic_write_text(csv_path, _csv_text(done.values()))
        if todo:
            with open(csv_path, "a", encoding="utf-8", newline="") as fh:
                futures = [executor.submit(evaluate_point, {n: format_exact(p[n]) for n in SWEEP_AXES}) for p in todo]
                for fut in progress(cf.as_completed(futures), total=len(futures), desc="sweep", enabled=show_progress):
                    row = fut.result()
                    done[point_key(row)] = row
                    fh.write(_csv_text([row], header=False))
                    fh.flush()
                    computed += 1
    finally:
        close()
    rows = tuple(done[k] for k in keys)
    atomic_write_text(csv_path, _csv_text(rows))
    figs: tuple[Path, ...] = ()
    if figures:
        figs = tuple(draw_heatmaps(config, rows, out))
    return SweepResult(rows=rows, csv_path=csv_path, figures=figs, computed=computed, resumed=resumed, seconds=time.perf_counter() - t0)


# --------------------------------------------------------------------------- heatmaps
_UNITS = {"k1": "k1 [1/s]", "k2": "k2 [1/s]", "Tc": "Tc [s]", "rho_L": "rho_L [-]"}


def _heat_axes(config: SweepConfig) -> tuple[str, str]:
    varying = list(config.varying)
    for name in SWEEP_AXES:
        if len(varying) >= 2:
            break
        if name not in varying:
            varying.append(name)
    return varying[0], varying[1]


def draw_heatmaps(config: SweepConfig, rows: Iterable[dict[str, str]], out: Path) -> list[Path]:
    """rho_U*(x, y) and rho_U*/frozen limit over the first two varying axes (other axes at their first value)."""
    import matplotlib

    matplotlib.use("Agg", force=True)
    import matplotlib.pyplot as plt
    import numpy as np

    x_name, y_name = _heat_axes(config)
    values = config.values
    xs, ys = values[x_name], values[y_name]
    fixed = {n: values[n][0] for n in SWEEP_AXES if n not in (x_name, y_name)}
    index = {point_key(r): r for r in rows}
    grid_u = np.full((len(ys), len(xs)), np.nan)
    grid_r = np.full((len(ys), len(xs)), np.nan)
    status = np.empty((len(ys), len(xs)), dtype=object)
    for i, yv in enumerate(ys):
        for j, xv in enumerate(xs):
            p = dict(fixed, **{x_name: xv, y_name: yv})
            r = index.get(point_key(p))
            status[i, j] = r["status"] if r else "missing"
            if r and r["status"] == "ok":
                grid_u[i, j] = float(r["rho_U_float"])
                if r["ratio"]:
                    grid_r[i, j] = float(r["ratio"])
    fixed_text = ", ".join(f"{n}={decimal_text(v)}" for n, v in fixed.items())
    paths = []
    for grid, fname, label, log_scale in (
        (grid_u, "heatmap_rho_U.png", "maximal exactly verified rho_U [-]", True),
        (grid_r, "heatmap_ratio.png", "rho_U* / frozen limit [-] (1: no conservatism gap)", False),
    ):
        fig, ax = plt.subplots(figsize=(7.5, 5.5))
        shown = np.log10(grid) if log_scale else grid
        im = ax.imshow(shown, origin="lower", aspect="auto", cmap="viridis")
        cbar = fig.colorbar(im, ax=ax)
        cbar.set_label(("log10 " if log_scale else "") + label)
        for i in range(len(ys)):
            for j in range(len(xs)):
                st = status[i, j]
                if st == "ok":
                    if len(xs) * len(ys) <= 144:
                        ax.text(j, i, f"{grid[i, j]:.3g}", ha="center", va="center", fontsize=6, color="w")
                else:
                    ax.text(j, i, {"refuted": "R", "none": "-", "failed": "X", "missing": "?"}[st], ha="center", va="center", fontsize=8, color="tab:red")
        ax.set_xticks(range(len(xs)), [f"{float(v):.3g}" for v in xs], rotation=45, fontsize=7)
        ax.set_yticks(range(len(ys)), [f"{float(v):.3g}" for v in ys], fontsize=7)
        ax.set_xlabel(_UNITS[x_name])
        ax.set_ylabel(_UNITS[y_name])
        ax.set_title(f"{label.split(' [')[0]}\n{config.source}: {fixed_text}; R refuted at rho_L, - none, X failed", fontsize=9)
        fig.tight_layout()
        path = out / fname
        tmp = out / f".{fname}.tmp"
        fig.savefig(tmp, dpi=110, format="png")
        plt.close(fig)
        os.replace(tmp, path)
        paths.append(path)
    return paths


__all__ = ["run_sweep", "evaluate_point", "make_executor", "read_rows", "draw_heatmaps", "SweepResult", "COLUMNS", "CSV_NAME"]
