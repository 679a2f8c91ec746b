"""The figure of delta_max(rho_U) for one rho_L (matplotlib, Agg): renders a :class:`RateCurve`, never searches.

delta_max per sample on a log axis against rho_U; rho_U where arbitrary switching is certified
(delta unbounded) are marked on the line delta = rho_U - rho_L; the frozen limit 1 + (1 - Tc k1)/(Tc k2) is a vertical line.
"""

from __future__ import annotations

import os
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:  # matplotlib only when a figure is drawn
    from matplotlib.figure import Figure


def delta_max_figure(curve: Any, path: str | os.PathLike[str] | None = None) -> Figure:
    """A matplotlib Figure of ``curve.figure_data()``; saved to ``path`` (PNG) when given."""
    import matplotlib  # deferred on purpose: only figures need matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    data = curve.figure_data()
    fig, ax = plt.subplots(figsize=(6.4, 4.0))
    widths = [u - data["rho_L"] for u in data["rho_U"]]
    bounded = [
        (u, d)
        for u, d, flag in zip(data["rho_U"], data["delta_max"], data["unbounded"])
        if d is not None and not flag and d > 0
    ]
    unbounded = [(u, w) for u, w, flag in zip(data["rho_U"], widths, data["unbounded"]) if flag]
    ax.plot(data["rho_U"], widths, ":", color="grey", label="rho_U - rho_L (every switching sequence)")
    if bounded:
        ax.plot(*zip(*bounded), "o-", label="delta_max (exactly certified)")
    if unbounded:
        ax.plot(*zip(*unbounded), "^", label="arbitrary switching certified")
    ax.axvline(data["frozen_limit"], color="grey", linestyle="--", label="frozen limit")
    ax.set_yscale("log")
    ax.set_xlabel("rho_U")
    ax.set_ylabel("delta_max = max |rho_{k+1} - rho_k| per sample")
    ax.set_title(f"rate-bounded certificates, rho_L = {data['rho_L']:g}, Tc = {data['Tc']:g} s")
    ax.legend(loc="lower left")
    fig.tight_layout()
    if path is not None:
        fig.savefig(path, dpi=120)
    return fig


__all__ = ["delta_max_figure"]
