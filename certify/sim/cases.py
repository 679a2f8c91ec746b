"""One trajectory's regime: schedules a(t), d(t), reference, horizon, metric window, noise."""

from __future__ import annotations

from dataclasses import dataclass, field

from certify.errors import ParameterError
from certify.numbers import finite_float
from certify.sim.schedules import Constant, Signal


@dataclass(frozen=True)
class Case:
    """A simulated regime; every controller of a run sees the same one.

    ``window`` = [t0, t1) in seconds is where the metrics are taken.  ``noise_x1``
    is sigma_x1 of the symmetric Gaussian sensor noise (sigma_x2 = 10 sigma_x1),
    drawn from ``numpy.random.default_rng(seed)``.  ``params`` (a, d, L, seed, ...)
    are copied into the result rows.
    """

    name: str
    a: Signal
    d: Signal
    horizon: float
    window: tuple[float, float] | None = None
    r: float = 1.0
    noise_x1: float = 0.0
    seed: int = 0
    params: dict = field(default_factory=dict)

    def __post_init__(self):
        if not isinstance(self.a, Signal) or not isinstance(self.d, Signal):
            raise ParameterError("a and d must be schedules from certify.sim.schedules")
        horizon = finite_float(self.horizon, "horizon")
        if horizon <= 0:
            raise ParameterError(f"horizon must be > 0, got {self.horizon!r}")
        object.__setattr__(self, "horizon", horizon)
        window = self.window if self.window is not None else (min(1.0, horizon / 2), horizon)
        t0, t1 = finite_float(window[0], "window start"), finite_float(window[1], "window end")
        if not (0 <= t0 < t1 <= horizon + 1e-12):
            raise ParameterError(f"window must satisfy 0 <= start < end <= horizon = {horizon:g}, got [{t0:g}, {t1:g})")
        object.__setattr__(self, "window", (t0, t1))
        object.__setattr__(self, "r", finite_float(self.r, "r"))
        noise = finite_float(self.noise_x1, "noise sigma_x1")
        if noise < 0:
            raise ParameterError(f"noise sigma_x1 must be >= 0, got {self.noise_x1!r}")
        object.__setattr__(self, "noise_x1", noise)
        if isinstance(self.seed, bool) or not isinstance(self.seed, int) or self.seed < 0:
            raise ParameterError(f"seed must be a non-negative integer, got {self.seed!r}")
        a_min = self.a.minimum(horizon)
        if not a_min > 0:
            raise ParameterError(f"a must be > 0 throughout case {self.name!r}, but its schedule reaches {a_min:g}")

    @property
    def metric_window(self) -> tuple[float, float]:
        """``window`` once validated (the default filled in): never None."""
        if self.window is None:
            raise AssertionError("Case.__post_init__ sets the window")
        return self.window


def constant_case(name: str, a: float, d: float, horizon: float, **kw) -> Case:
    return Case(name, Constant(a), Constant(d), horizon, **kw)
