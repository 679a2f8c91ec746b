"""Figures of a scenario run (the paper's Section 7 figures are blank in the source).

* signals: per case, a, d, x1, x2, u over time, one line per controller;
* scan maps: window RMSE against a (observer-scan, one line per L, diverged
  runs marked with crosses) or against L (gain-scan), and the grid heat maps.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from certify.sim.engine import REC_U, REC_X1, REC_X2


def _plt():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def signal_figures(result, folder: Path, max_cases: int = 12) -> list[Path]:
    """One PNG per case with a, d, x1, x2, u of every controller."""
    plt = _plt()
    paths: list[Path] = []
    if result.records is None:
        return paths
    t = result.t
    every = int(round((t[1] - t[0]) / result.config.Tc)) if len(t) > 1 else 1
    for c, case in enumerate(result.cases[:max_cases]):
        fig, axes = plt.subplots(5, 1, figsize=(8, 10), sharex=True)
        n = len(t)
        axes[0].plot(t, result.a[c, ::every][:n], color="k")
        axes[0].set_ylabel("a")
        axes[1].plot(t, result.d[c, ::every][:n], color="k")
        axes[1].set_ylabel("d")
        for j, ctrl in enumerate(result.controllers):
            b = result.item(c, j)
            rec = result.records[b]
            label = ctrl.label + (f" L={ctrl.L:g}" if hasattr(ctrl, "L") else "")
            axes[2].plot(t, rec[:, REC_X1], label=label, lw=0.9)
            axes[3].plot(t, rec[:, REC_X2], lw=0.9)
            axes[4].plot(t, rec[:, REC_U], lw=0.9)
        axes[2].axhline(case.r, color="0.6", ls=":", lw=0.8)
        for ax, name in zip(axes[2:], ("x1", "x2", "u")):
            ax.set_ylabel(name)
        for ax in axes:
            ax.axvspan(*case.window, color="0.92", zorder=-1)
        axes[2].legend(fontsize=7, loc="best")
        axes[-1].set_xlabel("t [s]")
        fig.suptitle(f"{case.name}  (shaded: metric window)")
        fig.tight_layout()
        path = folder / f"signals_{_slug(case.name)}.png"
        fig.savefig(path, dpi=110)
        plt.close(fig)
        paths.append(path)
    return paths


def scan_figure(rows: list[dict], folder: Path, x_key: str, group_key: str, title: str, name: str) -> Path:
    """Window RMSE against ``x_key``, one line per ``group_key``; crosses mark failures."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(7, 4.5))
    groups = sorted({r.get(group_key) for r in rows}, key=lambda g: (g is None, g))
    finite = [r["rmse_e1"] for r in rows if r["rmse_e1"] is not None and not r["diverged"]]
    top = 2.0 * max(finite) if finite else 1.0  # failure crosses sit above every curve
    for g in groups:
        sel = [r for r in rows if r.get(group_key) == g]
        xs = sorted({r[x_key] for r in sel})
        ys = []
        for x in xs:
            at = [r for r in sel if r[x_key] == x]
            vals = [r["rmse_e1"] for r in at if not r["diverged"] and r["rmse_e1"] is not None]
            ys.append(np.mean(vals) if len(vals) == len(at) else np.nan)  # failed cases omitted from curves
        (line,) = ax.plot(
            xs, ys, marker="o", ms=3, label=f"{group_key}={g:g}" if isinstance(g, float) else f"{group_key}={g}"
        )
        bad = [x for x in xs if any(r["failed"] for r in sel if r[x_key] == x)]
        if bad:
            ax.plot(bad, [top] * len(bad), "x", color=line.get_color())
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel(x_key)
    ax.set_ylabel("window RMSE(e1) (mean over cases)")
    ax.set_title(title + " (x: failure/divergence)")
    ax.legend(fontsize=7)
    fig.tight_layout()
    path = folder / f"{name}.png"
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def grid_figure(rows: list[dict], folder: Path) -> Path:
    """Heat maps of window RMSE over the (a, d) grid, one panel per controller."""
    plt = _plt()
    ctrls = list(dict.fromkeys(r["controller"] for r in rows))
    a_vals = sorted({r["a"] for r in rows})
    d_vals = sorted({r["d"] for r in rows})
    fig, axes = plt.subplots(1, len(ctrls), figsize=(4 * len(ctrls), 3.6), squeeze=False)
    for ax, c in zip(axes[0], ctrls):
        grid = np.full((len(a_vals), len(d_vals)), np.nan)
        for r in rows:
            if r["controller"] == c and r["rmse_e1"] is not None:
                grid[a_vals.index(r["a"]), d_vals.index(r["d"])] = r["rmse_e1"]
        im = ax.imshow(np.log10(grid), origin="lower", aspect="auto", cmap="viridis")
        for r in rows:
            if r["controller"] == c and r["failed"]:
                ax.plot(d_vals.index(r["d"]), a_vals.index(r["a"]), "rx", ms=10)
        ax.set_xticks(range(len(d_vals)), [f"{d:g}" for d in d_vals])
        ax.set_yticks(range(len(a_vals)), [f"{a:g}" for a in a_vals])
        ax.set_xlabel("d after")
        ax.set_ylabel("a after")
        ax.set_title(c)
        fig.colorbar(im, ax=ax, label="log10 RMSE(e1)")
    fig.tight_layout()
    path = folder / "grid.png"
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def _slug(text: str) -> str:
    return "".join(ch if ch.isalnum() or ch in "-_." else "_" for ch in text)
