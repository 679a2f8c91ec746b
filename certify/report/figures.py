"""The PNG figures of an audit report (matplotlib, Agg backend: no display needed).

Each function draws one figure from an :class:`certify.audit.AuditResult` into a
file and returns its caption, or raises :class:`FigureUnavailable` naming what
is missing (the report then says why the figure is absent).  Every figure is
labelled with units and carries the config line it came from.  Floats here are
for drawing only; no verdict is read from a figure.
"""
from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from certify.config import decimal_text


class FigureUnavailable(Exception):
    """A figure cannot be drawn (an engine part is missing, or there is no certificate)."""


def _plt():
    import matplotlib

    matplotlib.use("Agg", force=True)
    import matplotlib.pyplot as plt

    return plt


def _stamp(fig, result) -> None:
    fig.text(0.01, 0.005, result.config.describe(), fontsize=6.5, color="#555", ha="left", va="bottom")


def _save(fig, path: Path) -> None:
    fig.savefig(path, dpi=110)
    _plt().close(fig)


def _frozen_hi(result) -> float | None:
    """The end of the frozen-stable piece starting at rho = 0 (None: unknown or unbounded)."""
    frozen = result.item("frozen").data.get("frozen") if any(i.id == "frozen" for i in result.items) else None
    hi = None if frozen is None else frozen[1]
    return hi if hi is not None and np.isfinite(hi) else None


def _frozen_pieces(result) -> list[tuple[float, float]] | None:
    if not any(i.id == "frozen" for i in result.items):
        return None
    return result.item("frozen").data.get("pieces")


def _frozen_radius(system, rhos: np.ndarray) -> np.ndarray:
    """max |eig A_d(rho)| over a rho grid, from the derived A_d (float, for drawing)."""
    return np.array([np.abs(np.linalg.eigvals(system.A(r))).max() for r in rhos])


def frozen_spectral_radius(result, path: Path) -> str:
    """(spectral radius of A_d(rho) - 1)/Tc vs rho, certified / unknown / refuted ranges shaded."""
    plt = _plt()
    cfg = result.config
    lo, hi = float(cfg.rho[0]), float(cfg.rho[1])
    f_hi = _frozen_hi(result)
    rho_max = result.item("max-interval").data.get("rho_U_max")
    top = max(hi * 3, (f_hi or 0) * 1.6, float(rho_max or 0) * 1.3)
    rhos = np.geomspace(lo / 10, top, 600)
    Tc = float(cfg.system.Tc)
    # sr = 1 + Tc * s: plot s, the per-second growth rate of the frozen recursion
    s = (_frozen_radius(cfg.system, rhos) - 1.0) / Tc
    fig, ax = plt.subplots(figsize=(7.5, 4.2))
    ax.plot(rhos, s, color="k", lw=1.4, label="frozen A_d(rho)")
    ax.axhline(0, color="#888", lw=0.8)
    ax.set_xscale("log")
    ax.set_yscale("symlog", linthresh=10)
    ymin, ymax = ax.get_ylim()
    cert_hi = float(rho_max) if rho_max is not None else (hi if result.verdict.name.value == "certified" else None)
    if cert_hi is not None:
        ax.axvspan(lo, cert_hi, color="tab:green", alpha=0.18, label="certified (exact, common P)")
    pieces = _frozen_pieces(result)
    if pieces is not None:
        # refuted: the complement of the frozen-stable pieces (a constant rho there diverges)
        edges = [0.0] + [e for p in pieces for e in p] + [np.inf]
        first = True
        for a, b in zip(edges[0::2], edges[1::2]):
            if b > a:
                ax.axvspan(max(a, rhos[0]), min(b, top), color="tab:red", alpha=0.18, label="refuted (frozen unstable)" if first else None)
                first = False
        if f_hi is not None:
            ax.axvspan(cert_hi if cert_hi is not None else lo, f_hi, color="0.6", alpha=0.18, label="unknown")
    for x in (lo, hi):
        ax.axvline(x, color="tab:blue", ls="--", lw=1)
    ax.plot([], [], color="tab:blue", ls="--", label=f"configured [{decimal_text(cfg.rho[0])}, {decimal_text(cfg.rho[1])}]")
    ax.set_xlabel("frozen rho = a * alpha_hat [-]")
    ax.set_ylabel("(spectral radius - 1) / Tc [1/s]")
    ax.set_title("Frozen-rho spectral radius of A_d(rho)")
    ax.legend(fontsize=7.5, loc="upper left")
    fig.tight_layout(rect=(0, 0.03, 1, 1))
    _stamp(fig, result)
    _save(fig, path)
    return "Frozen-rho spectral radius of A_d(rho), as (radius - 1)/Tc in 1/s (negative: Schur stable); shaded: certified, unknown and refuted ranges of rho."


def endpoint_margin(result, path: Path, n_solves: int = 16) -> str:
    """Left: lambda_min(P - A_d(rho)^T P A_d(rho)) / (Tc tr P) along rho for the certificate's P.
    Right: the maximised normalised endpoint-LMI margin on [rho_L, rho_U] as rho_U varies."""
    cert = result.certificate
    if cert is None:
        raise FigureUnavailable("no certificate for the configured interval")
    plt = _plt()
    cfg = result.config
    lo, hi = float(cfg.rho[0]), float(cfg.rho[1])
    P = np.array([[float(x) for x in row] for row in cert.P])
    Tc = float(cfg.system.Tc)
    scale = Tc * np.trace(P)
    rhos = np.geomspace(lo / 3, hi * 3, 300)
    # margin(rho) = lambda_min(P - A^T P A) / (Tc tr P): concave in rho by the convexity lemma
    margins = np.array([np.linalg.eigvalsh(P - cfg.system.A(r).T @ P @ cfg.system.A(r)).min() for r in rhos]) / scale
    fig, (ax, ax2) = plt.subplots(1, 2, figsize=(10.5, 4.2))
    ax.plot(rhos, margins, color="k", lw=1.4, label="certificate P")
    ax.axhline(0, color="#888", lw=0.8)
    ax.axvspan(lo, hi, color="tab:green", alpha=0.15, label="certified interval")
    ends = getattr(result.verification, "endpoint_margin_lower", None)
    if ends:
        ax.plot([lo, hi], [float(e) / scale for e in ends], "o", color="tab:green", label="exact lower bounds at the endpoints")
    top_margin = float(np.nanmax(margins))
    if top_margin > 0:  # zoom on the positive part: outside the interval the margin falls steeply
        ax.set_ylim(-2.0 * top_margin, 1.6 * top_margin)
    ax.set_xscale("log")
    ax.set_xlabel("rho [-]")
    ax.set_ylabel("lambda_min(P - A_d^T P A_d) / (Tc tr P) [1/s]")
    ax.set_title("Margin of the certified P along rho", fontsize=10)
    ax.legend(fontsize=7)
    from certify.audit import _engine

    lmi_mod = _engine("lmi")
    rho_max = result.item("max-interval").data.get("rho_U_max") if any(i.id == "max-interval" for i in result.items) else None
    if lmi_mod is not None:
        top = max(hi, float(rho_max or hi)) * 1.5
        upper = np.geomspace(lo * 1.05, top, n_solves)
        solved = [lmi_mod.solve_endpoint_lmi(cfg.system, cfg.rho[0], f"{u:.6g}") for u in upper]
        ax2.plot(upper, [s.margin if s.ok else np.nan for s in solved], "o-", color="k", ms=3, label="maximised margin (cvxpy + Clarabel)")
        ax2.axhline(0, color="#888", lw=0.8)
        ax2.axvline(hi, color="tab:blue", ls="--", lw=1, label=f"configured rho_U = {decimal_text(cfg.rho[1])}")
        if rho_max is not None:
            ax2.axvline(float(rho_max), color="tab:green", ls="--", lw=1, label=f"exactly verified rho_U* = {float(rho_max):.4g}")
        ax2.set_xscale("log")
        ax2.set_xlabel(f"rho_U [-] (rho_L = {decimal_text(cfg.rho[0])})")
        ax2.set_ylabel("max t: (P - A^T P A)/Tc >= t I, tr P = 1 [1/s]")
        ax2.set_title("Endpoint-LMI margin vs rho_U (a solver hint)", fontsize=10)
        ax2.legend(fontsize=7)
    else:
        ax2.set_axis_off()
        ax2.text(0.5, 0.5, "certify.lmi not available", ha="center", transform=ax2.transAxes)
    fig.tight_layout(rect=(0, 0.03, 1, 1))
    _stamp(fig, result)
    _save(fig, path)
    return ("Left: margin lambda_min(P - A_d(rho)^T P A_d(rho)), normalised by Tc trace P (1/s), of the certificate's P along rho; "
            "the two endpoint checks cover the interval by the matrix-convexity lemma. Right: the solver's maximised "
            "normalised endpoint-LMI margin for [rho_L, rho_U] as rho_U grows (a hint; only the exact check certifies).")


def frontier(result, path: Path, n_points: int = 8) -> str:
    """rho_U*(rho_L): the frontier of certifiable intervals, with the configured interval marked."""
    from certify.audit import _engine

    interval_mod = _engine("interval")
    if interval_mod is None or not hasattr(interval_mod, "frontier"):
        raise FigureUnavailable("certify.interval.frontier is not available")
    plt = _plt()
    cfg = result.config
    lo, hi = float(cfg.rho[0]), float(cfg.rho[1])
    lows = np.geomspace(lo / 10, min(1.0, hi) * 0.95, n_points) if lo < 1 else np.geomspace(lo / 10, lo, n_points)
    from fractions import Fraction

    pts = interval_mod.frontier(cfg.system, [Fraction(f"{x:.4g}") for x in lows])
    xs, ys = [], []
    for p in pts:
        rl, ru = getattr(p, "rho_lo", None), getattr(p, "rho_hi", None)
        if rl is not None and ru is not None:
            xs.append(float(rl))
            ys.append(float(ru))
    if not xs:
        raise FigureUnavailable("the frontier search returned no certified interval")
    fig, ax = plt.subplots(figsize=(6.5, 4.4))
    ax.plot(xs, ys, "o-", color="tab:green", label="rho_U*(rho_L), exactly verified")
    ax.fill_between(xs, xs, ys, color="tab:green", alpha=0.12)
    ax.plot([lo, lo, ], [lo, hi], color="tab:blue", lw=3, label=f"configured [{decimal_text(cfg.rho[0])}, {decimal_text(cfg.rho[1])}]")
    ax.plot([lo], [hi], "s", color="tab:blue")
    f_hi = _frozen_hi(result)
    if f_hi is not None:
        ax.axhline(f_hi, color="tab:red", ls="--", lw=1, label=f"frozen limit {f_hi:.4g}")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("rho_L [-]")
    ax.set_ylabel("largest certifiable rho_U [-]")
    ax.set_title("Frontier of certifiable intervals [rho_L, rho_U*]")
    ax.legend(fontsize=7.5)
    fig.tight_layout(rect=(0, 0.03, 1, 1))
    _stamp(fig, result)
    _save(fig, path)
    return "Frontier rho_U*(rho_L) of intervals with an exactly verified common quadratic certificate; the configured interval is the blue segment."


def lyapunov_ellipsoid(result, path: Path) -> str:
    """Projections of the sublevel set {xi : xi^T P xi <= 1} onto coordinate planes."""
    cert = result.certificate
    if cert is None:
        raise FigureUnavailable("no certificate for the configured interval")
    plt = _plt()
    P = np.array([[float(x) for x in row] for row in cert.P])
    Q = np.linalg.inv(P)
    names = ("e [units of x1]", "w [units of x1/s]", "w_prev [units of x1/s]")
    fig, axes = plt.subplots(1, 2, figsize=(8.5, 4.0))
    theta = np.linspace(0, 2 * np.pi, 400)
    for ax, (i, j) in zip(axes, ((0, 1), (1, 2))):
        # projection of {x^T P x <= 1} onto (x_i, x_j) is {y^T (Q_ij)^{-1} y <= 1}, Q = P^{-1}
        sub = Q[np.ix_([i, j], [i, j])]
        vals, vecs = np.linalg.eigh(sub)
        circle = np.stack([np.cos(theta), np.sin(theta)])
        pts = vecs @ (np.sqrt(np.maximum(vals, 0))[:, None] * circle)
        ax.plot(pts[0], pts[1], color="tab:purple")
        ax.fill(pts[0], pts[1], color="tab:purple", alpha=0.15)
        ax.set_xlabel(names[i])
        ax.set_ylabel(names[j])
        ax.ticklabel_format(style="sci", scilimits=(-2, 3))
        ax.grid(alpha=0.3)
    fig.suptitle("Projections of the Lyapunov sublevel set xi^T P xi <= 1, xi = [e, w, w_prev]")
    fig.tight_layout(rect=(0, 0.03, 1, 0.95))
    _stamp(fig, result)
    _save(fig, path)
    return "Projections of the ellipsoid xi^T P xi <= 1 of the certificate's P onto the (e, w) and (w, w_prev) planes (w = a x2 + d)."


def observer_map(result, path: Path, n_L: int = 40) -> str:
    """Spectral radius of the sampled nominal DOB loop over (a, L), with the configured L marked."""
    from certify.audit import _engine

    cfg = result.config
    if cfg.observer is None:
        raise FigureUnavailable("no [observer] table in the config")
    omap = _engine("observer_map")
    if omap is None:
        raise FigureUnavailable("certify.observer_map is not available")
    plt = _plt()
    s = cfg.system
    a_vals = np.array(sorted(float(a) for a in cfg.observer.a))
    L_cfg = [float(L) for L in cfg.observer.L]
    k1, k2, Tc = float(s.k1), float(s.k2), float(s.Tc)
    stars = []
    if hasattr(omap, "boundary"):
        for a in sorted(cfg.observer.a):
            try:
                lo_b, hi_b = omap.boundary(a, "1", "1e7", s.k1, s.k2, s.Tc, "1")
                stars.append(float(lo_b + hi_b) / 2)
            except ValueError:
                stars.append(np.nan)
    finite = [x for x in stars if np.isfinite(x)]
    # zoom on the boundary when there is one: it is nearly flat in a, so a log axis hides it
    y_lo, y_hi = (0.9 * min(finite), 1.08 * max(finite)) if finite else (min(L_cfg) / 3, max(L_cfg) * 3)
    L_vals = np.linspace(y_lo, y_hi, n_L) if finite else np.geomspace(y_lo, y_hi, n_L)
    radius = np.array([[float(omap.spectral_radius(a, L, k1, k2, Tc)) for a in a_vals] for L in L_vals])
    fig, ax = plt.subplots(figsize=(7.5, 4.6))
    unstable = (radius >= 1).astype(float)
    edges = np.concatenate([[L_vals[0] - (L_vals[1] - L_vals[0]) / 2], (L_vals[1:] + L_vals[:-1]) / 2, [L_vals[-1] + (L_vals[-1] - L_vals[-2]) / 2]]) if finite else _edges(L_vals)
    ax.pcolormesh(np.arange(len(a_vals) + 1) - 0.5, edges, unstable, cmap="RdYlGn_r", vmin=0, vmax=1, shading="flat", alpha=0.45)
    if finite:
        ax.plot(range(len(a_vals)), stars, "k.-", lw=1.2, label="boundary L*(a) (exact Jury bisection)")
    outside = []
    for L in L_cfg:
        if y_lo <= L <= y_hi:
            ax.axhline(L, color="tab:blue", ls="--", lw=1)
            ax.text(-0.45, L, f"L = {L:g}", fontsize=7, va="bottom", ha="left", color="tab:blue")
        else:
            outside.append(f"{L:g}")
    if outside:
        ax.plot([], [], " ", label=f"configured L outside this window: {', '.join(outside)}")
    ax.set_xticks(range(len(a_vals)), [f"{a:g}" for a in a_vals])
    if not finite:
        ax.set_yscale("log")
    ax.set_xlabel("plant gain a [-]")
    ax.set_ylabel("observer gain L [1/s]")
    ax.set_title("Sampled nominal DOB loop (dobcontrol)-(dob): red unstable, green stable")
    ax.legend(fontsize=7.5, loc="lower right")
    fig.tight_layout(rect=(0, 0.03, 1, 1))
    _stamp(fig, result)
    _save(fig, path)
    return "Stability of the sampled nominal disturbance-observer loop over plant gain a and observer gain L (constant a, d), with the boundary L*(a); dashed: the configured L values."


def _edges(values: np.ndarray) -> np.ndarray:
    """Cell edges of a log-spaced grid, for pcolormesh."""
    logs = np.log(values)
    mids = (logs[1:] + logs[:-1]) / 2
    first, last = 2 * logs[0] - mids[0], 2 * logs[-1] - mids[-1]
    return np.exp(np.concatenate([[first], mids, [last]]))


def draw_all(result, folder: Path) -> dict[str, tuple[str | None, str, str]]:
    """Draw every figure into ``folder``; returns name -> (file name or None, caption, reason if missing)."""
    from certify.audit import FIG_ELLIPSOID, FIG_FRONTIER, FIG_FROZEN, FIG_MARGIN, FIG_OBSERVER
    from certify.console import log

    plan: list[tuple[str, Any, str]] = [
        (FIG_FROZEN, frozen_spectral_radius, "Frozen-rho spectral radius of A_d(rho)"),
        (FIG_MARGIN, endpoint_margin, "Endpoint LMI margin along rho"),
        (FIG_FRONTIER, frontier, "Frontier of certifiable intervals rho_U*(rho_L)"),
        (FIG_ELLIPSOID, lyapunov_ellipsoid, "Projection of the Lyapunov ellipsoid"),
        (FIG_OBSERVER, observer_map, "Observer (a, L) stability map"),
    ]
    out: dict[str, tuple[str | None, str, str]] = {}
    for name, draw, title in plan:
        try:
            caption = draw(result, folder / name)
            out[name] = (name, caption, "")
        except FigureUnavailable as exc:
            out[name] = (None, title, str(exc))
        except Exception as exc:  # noqa: BLE001 - a broken figure must not lose the report; say why
            log(f"audit: figure {name} failed: {type(exc).__name__}: {exc}")
            out[name] = (None, title, f"drawing failed: {type(exc).__name__}: {exc}")
    return out


__all__ = ["draw_all", "FigureUnavailable", "frozen_spectral_radius", "endpoint_margin", "frontier", "lyapunov_ellipsoid", "observer_map"]
