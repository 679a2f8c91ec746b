"""The trade-off of the regional certificate against the clip: a narrower rho box gives a larger region.

Along the balanced family of :func:`certify.engine.region.clip.balanced_clip`, clip(M) = (1/(a_max M), M/a_min)
(M = 1: the tight clip [1/a_max, 1/a_min]; M grows to the widest certified clip), each point reports
the own optima of the admissible reference step and regime jump (near c = 0), the largest contraction
c_max of the box (gamma^2 = 1 - c Tc), and the dwell N* of the balanced certificate at half of it.  Every
reported bound is exactly checked (:func:`certify.engine.region.certificate.check`); points whose box has no
certificate are left out.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from fractions import Fraction
from pathlib import Path
from typing import Any

from certify.engine.region import lmi as region_lmi
from certify.engine.region.clip import balanced_clip
from certify.engine.region.domain import Domain
from certify.engine.system import SampledSystem
from certify.numbers import format_exact


@dataclass(frozen=True)
class TradeoffPoint:
    margin: Fraction
    clip: tuple[Fraction, Fraction]
    rho_box: tuple[Fraction, Fraction]
    c_max: float
    reference_step: Fraction  # own optimum (exactly checked)
    regime_jump: Fraction  # own optimum (exactly checked)
    dwell_samples: int | None  # of the balanced certificate at DEFAULT_CONTRACTION c_max

    def to_json(self) -> dict[str, Any]:
        f = format_exact
        return {
            "margin": f(self.margin),
            "clip": [f(x) for x in self.clip],
            "rho_box": [f(x) for x in self.rho_box],
            "clip_ratio": float(self.clip[1] / self.clip[0]),
            "c_max": self.c_max,
            "reference_step": f(self.reference_step),
            "reference_step_float": float(self.reference_step),
            "regime_jump": f(self.regime_jump),
            "regime_jump_float": float(self.regime_jump),
            "dwell_samples": self.dwell_samples,
        }


def default_margins(widest: Any, points: int = 6) -> list[Fraction]:
    """Geometric grid of M from 1 to the widest certified margin (4 significant digits, widest last)."""
    top = float(widest)
    if points < 2 or top <= 1:
        return [Fraction(1)]
    grid = [Fraction(f"{top ** (i / (points - 1)):.4g}") for i in range(points - 1)]
    return sorted(set(grid)) + [Fraction(widest)]


def tradeoff(
    system: SampledSystem, domain: Domain, margins: Sequence[Any], dwell_budget: tuple[Any, ...] | None = None
) -> list[TradeoffPoint]:
    """One point per margin M (see the module docstring); ``dwell_budget`` (J, A) defaults to a mass of the d-range
    width with every a-change it admits (A = None, :func:`certify.engine.region.certificate.dwell_masses`)."""
    budget = dwell_budget if dwell_budget is not None else (domain.d_range[1] - domain.d_range[0], None)
    out = []
    for margin in margins:
        M = Fraction(margin)
        dom = domain.with_clip(balanced_clip(domain.a_range, M))
        c_max = region_lmi.max_contraction(system, dom)
        if c_max is None:
            continue
        small = region_lmi.SMALL_CONTRACTION * c_max
        step = region_lmi.solve_region(system, dom, "reference_step", contraction=small)
        jump = region_lmi.solve_region(system, dom, "regime_jump", contraction=small)
        main = region_lmi.solve_region(system, dom, "balanced", dwell_budget=budget, c_max=c_max)
        step_cert, jump_cert = step.certificate, jump.certificate
        if not (step.valid and jump.valid) or step_cert is None or jump_cert is None:
            continue
        dwell = main.certificate.claims.dwell if main.valid and main.certificate is not None else None
        out.append(
            TradeoffPoint(
                M,
                dom.clip,
                dom.rho_box,
                c_max,
                step_cert.claims.reference_step,
                jump_cert.claims.regime_jump,
                None if dwell is None else dwell.samples,
            )
        )
    return out


def tradeoff_figure(points: Sequence[TradeoffPoint], path: str | Path, Tc: float | None = None) -> Path:
    """Admissible step, jump and dwell against the clip ratio alpha_U/alpha_L (PNG, written atomically)."""
    import matplotlib  # deferred on purpose: plotting is optional and slow to import

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    path = Path(path)
    ratio = [float(p.clip[1] / p.clip[0]) for p in points]
    fig, axes = plt.subplots(1, 3, figsize=(12, 3.6))
    axes[0].plot(ratio, [float(p.reference_step) for p in points], "o-")
    axes[0].set_ylabel("admissible reference step |Delta r|")
    axes[1].plot(ratio, [float(p.regime_jump) for p in points], "o-", color="C1")
    axes[1].set_ylabel("admissible regime jump |Delta w|")
    dwell = [(r, p.dwell_samples * (Tc or 1.0)) for r, p in zip(ratio, points) if p.dwell_samples is not None]
    if dwell:
        axes[2].semilogy(*zip(*dwell), "o-", color="C2")
    axes[2].set_ylabel("dwell N* " + ("[s]" if Tc else "[samples]"))
    for ax in axes:
        ax.set_xlabel("clip ratio alpha_U / alpha_L")
        ax.grid(True, alpha=0.3)
    fig.suptitle("Regional certificate versus the clip (narrower box: larger region, faster contraction)")
    fig.tight_layout()
    tmp = path.with_name(f".{path.name}.tmp.png")
    fig.savefig(tmp, dpi=120)
    plt.close(fig)
    tmp.replace(path)
    return path


__all__ = ["TradeoffPoint", "default_margins", "tradeoff", "tradeoff_figure"]
