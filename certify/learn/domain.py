"""The declared operating domain Omega of the student (Section 2.2, 5.1).

The paper asks for "expert rollouts over a declared regime set Omega"; its
reporting checklist asks for "regime ranges and switching/rate limits".  A
:class:`Domain` is that declaration, in one frozen, validated object that the
data generator, the coverage measurement and the model sidecar all share.

Defaults and why:

* ``a`` in [0.1, 0.9]: the student comparison of Section 7 is restricted to the
  training-covered gain domain (the paper's original-timing dataset reached
  a in [0.1, 0.864]; the grid reaches 0.9).  No neural extrapolation to a > 1
  is claimed.
* ``d`` in [0, 8]: the 25-case grid and the hard transition reach d = 8.
* ``a`` redrawn every ``a_period`` = 1 s and ``d`` every ``d_period`` = 0.5 s
  (the 60-s trials use 10 s / 1 s): five switches of a per 6-s trajectory, each
  at the same instant as a switch of d, as in the grid and the hard transition.
  The post-switch transient is where the estimator must learn the most, and
  with a every 3 s (the first design) a training set held only ~160 of them.
* ``a_distribution`` = "log-uniform": each redraw uniform in log a on a_range,
  i.e. uniform in log 1/a, the student's output; P(a < 0.3) = 0.5 instead of
  0.25.  Chosen on the Omega validation suite (docs/learning.md): with uniform
  draws, drops to a ~ 0.1 were rare and the estimator lagged most there.
* ``a_rate``, ``d_rate``: rate limits of the switching (per second); the paper
  does not print its original limiters, so the defaults are the simulator's
  (``certify.sim.schedules.A_RATE``, ``D_RATE``, the ones its grid and 60-s
  trials use); inf would mean steps.
"""

from __future__ import annotations

import hashlib
import json
from dataclasses import asdict, dataclass, field
from typing import Any

from certify.errors import ConfigError
from certify.numbers import PARAMETER_MAX, PARAMETER_MIN, finite_float
from certify.sim.schedules import A_RATE, D_RATE

#: The sparse causal delays of (features), in samples.
DELAYS: tuple[int, ...] = (0, 1, 5, 10, 50, 100, 200, 500, 1000)
A_DISTRIBUTIONS = ("uniform", "log-uniform")
#: The longest trajectory a domain may declare, in samples (200 s at the paper's Tc = 1e-4 s; training uses
#: 6 s, the longest trial 60 s).  Trajectories are simulated and featurised whole (27 float64 columns per
#: sample), so a declaration beyond it (an edited sidecar with duration = 1e9 s) is refused instead of
#: exhausting memory or running for days.
MAX_STEPS = 2_000_000
_LOW, _HIGH = float(PARAMETER_MIN), float(PARAMETER_MAX)  #: the supported domain of every parameter


def _number(value, name: str, low: float = -_HIGH, high: float = _HIGH) -> float:
    """A real number (int or float, not bool or text) in [low, high]; ConfigError naming ``name`` otherwise."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ConfigError(f"domain {name} must be a number, got {type(value).__name__} {value!r}")
    x = finite_float(value, f"domain {name}")
    if not low <= x <= high:
        raise ConfigError(f"domain {name} = {value!r} is outside the supported range [{low:g}, {high:g}]")
    return x


@dataclass(frozen=True)
class Domain:
    """Omega: ranges of a and d, switching periods, trajectory length, plant gains."""

    a_range: tuple[float, float] = (0.1, 0.9)
    d_range: tuple[float, float] = (0.0, 8.0)
    a_period: float = 1.0  #: seconds between redraws of a
    d_period: float = 0.5  #: seconds between redraws of d
    duration: float = 6.0  #: seconds per training trajectory
    k1: float = 10.0
    k2: float = 100.0
    Tc: float = 1e-4
    u_max: float = 12000.0
    reference: float = 1.0  #: r = x1ref, constant as in Section 7
    a_rate: float = A_RATE  #: rate limit on a (per s), the simulator's limiter
    d_rate: float = D_RATE  #: rate limit on d (per s)
    delays: tuple[int, ...] = field(default=DELAYS)
    #: how each redraw of a is drawn on a_range: "uniform", or "log-uniform"
    #: (uniform in log a, i.e. in log of the inverse gain 1/a the student estimates)
    a_distribution: str = "log-uniform"

    def __post_init__(self) -> None:
        if self.a_distribution not in A_DISTRIBUTIONS:
            raise ConfigError(
                f"domain a_distribution must be one of {', '.join(A_DISTRIBUTIONS)}, got {self.a_distribution!r}"
            )
        for name in ("a_period", "d_period", "duration", "k1", "k2", "Tc", "u_max"):
            value = _number(getattr(self, name), name)
            if value <= 0:
                raise ConfigError(f"domain {name} must be > 0, got {value!r}")
            if not _LOW <= value <= _HIGH:
                raise ConfigError(f"domain {name} = {value!r} is outside the supported range [{_LOW:g}, {_HIGH:g}]")
        for name in ("a_rate", "d_rate"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not value > 0:
                raise ConfigError(f"domain {name} must be > 0 (inf for steps), got {value!r}")
        for name in ("a_range", "d_range"):
            pair = getattr(self, name)
            if not isinstance(pair, tuple) or len(pair) != 2:
                raise ConfigError(f"domain {name} must be a pair [low, high], got {pair!r}")
            lo, hi = (_number(v, f"{name}[{i}]") for i, v in enumerate(pair))
            if hi < lo:
                raise ConfigError(f"domain {name} must satisfy low <= high, got [{lo}, {hi}]")
        if self.a_range[0] < _LOW:
            raise ConfigError(f"domain a_range must be > 0 (a is an input gain), got {self.a_range[0]!r}")
        _number(self.reference, "reference")
        if (
            not isinstance(self.delays, tuple)
            or not self.delays
            or any(isinstance(k, bool) or not isinstance(k, int) for k in self.delays)
            or sorted(set(self.delays)) != list(self.delays)
            or self.delays[0] < 0
        ):
            raise ConfigError(f"domain delays must be distinct, increasing integers >= 0, got {self.delays!r}")
        if self.steps > MAX_STEPS:
            raise ConfigError(
                f"domain duration {self.duration} s at Tc = {self.Tc} s holds {self.steps} samples per "
                f"trajectory; at most {MAX_STEPS} are supported"
            )
        for name in ("a_period", "d_period"):
            if getattr(self, name) < self.Tc:
                raise ConfigError(
                    f"domain {name} = {getattr(self, name)!r} s is shorter than one sample (Tc = {self.Tc} s)"
                )
        if self.history_samples >= self.steps:
            raise ConfigError(
                f"domain duration {self.duration} s holds {self.steps} samples, fewer than the "
                f"{self.history_samples + 1} a full history needs"
            )

    @property
    def steps(self) -> int:
        """Samples per trajectory."""
        return int(round(self.duration / self.Tc))

    @property
    def history_samples(self) -> int:
        """The longest delay: a history is valid from sample ``history_samples + 1`` on
        (the backward difference at the oldest tap needs one sample more)."""
        return max(self.delays)

    @property
    def n_features(self) -> int:
        return 3 * len(self.delays)

    def as_dict(self) -> dict:
        d = asdict(self)
        d["a_range"], d["d_range"], d["delays"] = list(self.a_range), list(self.d_range), list(self.delays)
        for name in ("a_rate", "d_rate"):  # JSON has no infinity
            d[name] = None if d[name] == float("inf") else d[name]
        return d

    @classmethod
    def from_dict(cls, data: Any) -> Domain:
        if not isinstance(data, dict):
            raise ConfigError(f"domain must be an object of named fields, got {type(data).__name__} {data!r:.40}")
        try:
            kwargs = dict(data)
            for key in ("a_rate", "d_rate"):
                if key in kwargs and kwargs[key] is None:
                    kwargs[key] = float("inf")
            for key in ("a_range", "d_range", "delays"):
                if key in kwargs:
                    kwargs[key] = tuple(kwargs[key])
            # declarations written before the field existed drew a uniformly
            kwargs.setdefault("a_distribution", "uniform")
            return cls(**kwargs)
        except TypeError as exc:
            raise ConfigError(f"domain: {exc}") from None

    def digest(self) -> str:
        """A short stable hash of the declaration (goes into the model sidecar)."""
        return hashlib.sha256(json.dumps(self.as_dict(), sort_keys=True).encode()).hexdigest()[:16]
