"""The numbers behind the report's figures, computed by the audit (the report only draws them).

Everything here is float evidence for pictures, plus two engine searches the report
quotes as ranges (the frontier rho_U*(rho_L), each end exactly verified, and the
smallest rho_U with a proved switching witness).  Nothing here changes the verdict.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

import numpy as np

from certify.auditing.context import AuditContext
from certify.console import log
from certify.display import Displayed
from certify.engine import interval, lmi
from certify.engine.rate import search as rate_search
from certify.engine.rate.search import RateCurve
from certify.engine.switching import RefutationThreshold
from certify.engine.witness.refutation import refutation_frontier
from certify.errors import CertifyError
from certify.observer import stability_map

FRONTIER_POINTS = 8  # rho_L values of the frontier figure: each is one maximal-interval search
MARGIN_SOLVES = 16  # rho_U values of the solver-margin sweep
OBSERVER_L_POINTS = 40
RATE_CURVE_POINTS = 6  # rho_U values of the delta_max curve: each is one bisection on delta (about 1-3 s)


@dataclass(frozen=True, repr=False)
class Curve(Displayed):
    """y(x) as two float tuples of equal length."""

    x: tuple[float, ...]
    y: tuple[float, ...]


@dataclass(frozen=True, repr=False)
class ObserverMap(Displayed):
    """Spectral radius of the sampled DOB loop over (a, L), and the boundary L*(a) by exact Jury bisection."""

    a: tuple[float, ...]
    L: tuple[float, ...]
    radius: tuple[tuple[float, ...], ...]  # radius[i][j] at L[i], a[j]
    boundary: tuple[float, ...]  # L*(a) per a (nan: not bracketed)
    configured_L: tuple[float, ...]
    zoomed: bool  # True: L is a linear window around the boundary, else a log range around the configured L


@dataclass(frozen=True, repr=False)
class FigureData(Displayed):
    """Each field is None when it does not apply or its computation failed (``missing`` says why)."""

    frozen_growth: Curve | None  # (rho, (spectral radius of A_d(rho) - 1)/Tc)
    margin_along_rho: Curve | None  # (rho, lambda_min(P - A^T P A)/(Tc tr P)) of the certificate's P
    margin_sweep: Curve | None  # (rho_U, the solver's maximised normalised margin on [rho_L, rho_U])
    frontier: tuple[tuple[float, float], ...] | None  # exactly verified (rho_L, rho_U*) pairs
    refutation: RefutationThreshold | None  # smallest rho_U with a proved switching witness (for rho_L)
    observer: ObserverMap | None
    rate_curve: RateCurve | None  # delta_max(rho_U) for the claimed rho_L: the rate-bounded class (certify.engine.rate)
    missing: dict[str, str]


def _frozen_growth(ctx: AuditContext, rho_max: Fraction | None) -> Curve:
    lo, hi = float(ctx.rho[0]), float(ctx.rho[1])
    f_hi = ctx.frozen.upper_float
    top = max(hi * 3, (f_hi if f_hi and math.isfinite(f_hi) else 0) * 1.6, float(rho_max or 0) * 1.3)
    rhos = np.geomspace(lo / 10, top, 600)
    # sr = 1 + Tc * s: s is the per-second growth rate of the frozen recursion
    radius = np.array([np.abs(np.linalg.eigvals(ctx.system.A(r))).max() for r in rhos])
    return Curve(tuple(rhos), tuple((radius - 1.0) / float(ctx.system.Tc)))


def _margin_along_rho(ctx: AuditContext) -> Curve | None:
    cert = ctx.certificate
    if cert is None:
        return None
    P = np.array([[float(x) for x in row] for row in cert.P])
    lo, hi = float(ctx.rho[0]), float(ctx.rho[1])
    rhos = np.geomspace(lo / 3, hi * 3, 300)
    # margin(rho) = lambda_min(P - A^T P A) / (Tc tr P): concave in rho by the convexity lemma
    scale = float(ctx.system.Tc) * np.trace(P)
    values = [np.linalg.eigvalsh(P - ctx.system.A(r).T @ P @ ctx.system.A(r)).min() / scale for r in rhos]
    return Curve(tuple(rhos), tuple(values))


def _margin_sweep(ctx: AuditContext, rho_max: Fraction | None) -> Curve:
    lo, hi = float(ctx.rho[0]), float(ctx.rho[1])
    top = max(hi, float(rho_max or hi)) * 1.5
    uppers = np.geomspace(lo * 1.05, top, MARGIN_SOLVES)
    solved = [lmi.solve_endpoint_lmi(ctx.system, ctx.rho[0], f"{u:.6g}") for u in uppers]
    return Curve(tuple(uppers), tuple(s.margin if s.ok else math.nan for s in solved))


def _frontier(ctx: AuditContext) -> tuple[tuple[float, float], ...]:
    lo, hi = float(ctx.rho[0]), float(ctx.rho[1])
    lows = (
        np.geomspace(lo / 10, min(1.0, hi) * 0.95, FRONTIER_POINTS)
        if lo < 1
        else np.geomspace(lo / 10, lo, FRONTIER_POINTS)
    )
    searches = interval.frontier(ctx.system, [Fraction(f"{x:.4g}") for x in lows])
    return tuple((float(s.rho_lo), float(s.rho_hi)) for s in searches if s.rho_lo is not None and s.rho_hi is not None)


def _observer_map(ctx: AuditContext) -> ObserverMap | None:
    obs = ctx.config.observer
    if obs is None:
        return None
    s = ctx.system
    a_sorted = sorted(obs.a)
    stars = []
    for a in a_sorted:
        try:
            lo_b, hi_b = stability_map.boundary(a, "1", "1e7", s.k1, s.k2, s.Tc, "1")
            stars.append(float(lo_b + hi_b) / 2)
        except ValueError:  # not bracketed in [1, 1e7]: no boundary to draw for this a
            stars.append(math.nan)
    finite = [x for x in stars if math.isfinite(x)]
    L_cfg = tuple(float(L) for L in obs.L)
    # zoom on the boundary when there is one: it is nearly flat in a, so a log axis hides it
    if finite:
        L_vals = np.linspace(0.9 * min(finite), 1.08 * max(finite), OBSERVER_L_POINTS)
    else:
        L_vals = np.geomspace(min(L_cfg) / 3, max(L_cfg) * 3, OBSERVER_L_POINTS)
    k1, k2, Tc = float(s.k1), float(s.k2), float(s.Tc)
    radius = tuple(
        tuple(float(stability_map.spectral_radius(float(a), L, k1, k2, Tc)) for a in a_sorted) for L in L_vals
    )
    return ObserverMap(tuple(float(a) for a in a_sorted), tuple(L_vals), radius, tuple(stars), L_cfg, bool(finite))


def compute_figure_data(ctx: AuditContext) -> FigureData:
    """Every figure's numbers for the audit of ``ctx`` (seconds: eight interval searches, a refutation search and
    six delta_max bisections).

    A part that fails is left out with its reason: a broken figure must not lose the report.
    """
    search = ctx.computed("max_upper")
    rho_max = search.rho_hi if search is not None else None
    parts = {
        "frozen_growth": lambda: _frozen_growth(ctx, rho_max),
        "margin_along_rho": lambda: _margin_along_rho(ctx),
        "margin_sweep": lambda: _margin_sweep(ctx, rho_max),
        "frontier": lambda: _frontier(ctx),
        "refutation": lambda: refutation_frontier(ctx.system, ctx.rho[0], start=rho_max or ctx.rho[1]),
        "observer": lambda: _observer_map(ctx),
        "rate_curve": lambda: rate_search.delta_max_curve(
            ctx.system, ctx.rho[0], rate_search.default_rho_hi_values(ctx.system, RATE_CURVE_POINTS), budget=ctx.budget
        ),
    }
    values: dict[str, Any] = {}
    missing: dict[str, str] = {}
    for name, compute in parts.items():
        try:
            values[name] = compute()
        except CertifyError:
            raise
        except Exception as exc:
            log(f"audit: figure data {name} failed: {type(exc).__name__}: {exc}")
            values[name], missing[name] = None, f"{type(exc).__name__}: {exc}"
    return FigureData(**values, missing=missing)


__all__ = ["FigureData", "Curve", "ObserverMap", "compute_figure_data"]
