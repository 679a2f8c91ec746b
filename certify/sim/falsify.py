"""Falsification of the regional certificate in the batched simulator: try to break every proved statement.

The certificate (:mod:`certify.engine.region.certificate`) claims that, for *every* alphahat sequence inside
the clip and every a of the domain, a reference step |Delta r| <= b at rest, a regime change
|Delta w| <= J at rest (a d-step |Delta d| <= J, an a-step |Delta a| <= J a_min / max|d| at the
worst rest state) and regime changes within the dwell budget never saturate the actuator.  Here
each claim is run at ``factor`` (0.99) times its bound against adversaries:

* open-loop sequences (:class:`certify.sim.estimators.SequenceEstimator`): alphahat constant at
  either clip end, bang-bang between the ends with periods 1..1000 samples (both phases), random
  switching at the sample rate (p = 0.5, 0.1, 0.01);
* state-feedback adversaries (:class:`certify.sim.controllers.GreedyClip`, compiled into the engine's loop):
  at every sample the end of the clip that maximises |u_k| (``greedy-u``) or the next Lyapunov value
  V(xi_{k+1}) (``greedy-V``, privileged: it knows a, d and P, or for a convex certificate its polynomial V);
  :class:`GreedyAdversary` is the same choice as a per-sample Python policy, the reference the tests compare with.

None may saturate or diverge; if one does, the proof has a bug.  :func:`conservatism` bisects in
simulation for the smallest size that saturates under these adversaries and reports it over the
proved bound (a ratio >= 1; "not found" if nothing saturates below the search cap).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from certify import derived
from certify.display import Displayed
from certify.engine.region.certificate import RegionCertificate
from certify.engine.region.domain import Domain
from certify.sim.cases import Case
from certify.sim.controllers import GreedyClip, Student
from certify.sim.engine import PlantConfig, simulate
from certify.sim.estimators import SequenceEstimator
from certify.sim.schedules import Constant, Signal, Step

FACTOR = 0.99
BANG_BANG_PERIODS = (1, 2, 3, 5, 10, 30, 100, 300, 1000)
SWITCH_PROBABILITIES = (0.5, 0.1, 0.01)
#: seconds simulated after the step or jump (the worst |u| of every adversary came within the first 10 ms)
AFTER = 0.3
#: seconds the loop settles (alphahat = 1/a, rho = 1) before an a-step at the worst rest state
SETTLE = 1.5
#: the dwell claim is simulated only when its 4 windows of N* samples fit in this many samples
MAX_DWELL_SAMPLES = 400_000


def plant_config(cert: RegionCertificate) -> PlantConfig:
    s, dom = cert.system, cert.domain
    return PlantConfig(Tc=float(s.Tc), k1=float(s.k1), k2=float(s.k2), u_max=float(dom.u_max))


class SquareWave(Signal):
    """``low`` on [0, t0), then alternating ``high``/``low`` every ``period`` seconds (instantaneous jumps)."""

    def __init__(self, t0: float, period: float, low: float, high: float):
        self.t0, self.period, self.low, self.high = float(t0), float(period), float(low), float(high)

    def sample(self, times):
        times = np.asarray(times, dtype=float)
        phase = np.floor((times - self.t0) / self.period + 1e-9)
        return np.where((times >= self.t0) & (phase % 2 == 0), self.high, self.low)

    def minimum(self, horizon):
        return min(self.low, self.high)

    def describe(self):
        return f"square({self.low:g},{self.high:g})/{self.period:g}s@{self.t0:g}s"


def open_loop_adversaries(clip, n: int, prefix=None) -> list[SequenceEstimator]:
    """Constant ends, bang-bang (both phases) and random switching at the sample rate, after ``prefix``."""
    lo, hi = float(clip[0]), float(clip[1])
    pre = None if prefix is None else np.asarray(prefix, dtype=float)
    out = [
        SequenceEstimator(_prefixed(pre, np.full(n, lo)), name="constant-low"),
        SequenceEstimator(_prefixed(pre, np.full(n, hi)), name="constant-high"),
    ]
    for period in BANG_BANG_PERIODS:
        for phase in (0, period):
            out.append(SequenceEstimator.bang_bang(lo, hi, n, period, phase, prefix=pre))
    for p in SWITCH_PROBABILITIES:
        out += [SequenceEstimator.random_switching(lo, hi, n, seed, p, prefix=pre) for seed in (0, 1)]
    return out


def _prefixed(prefix, values):
    return values if prefix is None else np.concatenate([prefix, values])


class GreedyAdversary:
    """alphahat_k in {alpha_L, alpha_U} maximising |u_k| or V(xi_{k+1}) (xi^T P xi, or a convex certificate's V).

    Called once per sample by the engine's step-synchronous path with the 27 history features of one case: the
    Python reference of the compiled :class:`certify.sim.controllers.GreedyClip` (tests/test_falsify.py).
    Before sample ``start`` it applies ``settle_alpha`` (the settling phase of an a-step trial).
    """

    def __init__(
        self,
        cert: RegionCertificate,
        a_held: np.ndarray,
        d_held: np.ndarray,
        use_lyapunov: bool,
        start: int = 0,
        settle_alpha: float = 1.0,
    ):
        self.clip = tuple(float(x) for x in cert.domain.clip)
        self.k1, self.k2, self.Tc = float(cert.system.k1), float(cert.system.k2), float(cert.system.Tc)
        # a convex regional certificate gives its own V (float); an ellipsoid's V is xi^T P xi
        self.level = getattr(cert, "lyapunov_float", None) if use_lyapunov else None
        self.P = cert.P_float() if use_lyapunov and self.level is None else None
        self.use_lyapunov = use_lyapunov
        self.a, self.d = a_held, d_held
        self.start, self.settle_alpha, self.k = start, settle_alpha, 0

    def __call__(self, raw: np.ndarray) -> np.ndarray:
        e, x2, dx1, x2_prev = raw[:, 0], raw[:, 1], raw[:, 2], raw[:, 4]
        law = derived.student_u
        k, self.k = self.k, self.k + 1
        if k < self.start:
            return law(e, dx1, x2, x2_prev, self.settle_alpha, self.k1, self.k2)
        u = [law(e, dx1, x2, x2_prev, alpha, self.k1, self.k2) for alpha in self.clip]
        score = [self._next_level(e, x2, ui, k) if self.use_lyapunov else np.abs(ui) for ui in u]
        return np.where(score[1] >= score[0], u[1], u[0])

    def _next_level(self, e, x2, u, k):
        j = min(k + 1, len(self.a) - 1)
        a, d = self.a[j], self.d[j]
        xi = np.stack([e - self.Tc * (a * x2 + d), a * (x2 + self.Tc * u) + d, a * x2 + d])
        if self.level is not None:
            return self.level(xi)
        return np.einsum("ib,ij,jb->b", xi, self.P, xi)


@dataclass(frozen=True)
class Trial:
    """One claim tested at one size against every adversary."""

    claim: str
    size: float
    bound: float
    a: float
    runs: int
    saturated: int
    diverged: int
    max_u_ratio: float
    worst: str

    @property
    def broken(self) -> bool:
        return self.saturated > 0 or self.diverged > 0

    def to_json(self) -> dict:
        return {
            k: getattr(self, k)
            for k in ("claim", "size", "bound", "a", "runs", "saturated", "diverged", "max_u_ratio", "worst")
        } | {"broken": self.broken}


def _run(cert: RegionCertificate, case: Case, prefix_samples: int, settle_alpha: float, greedy: bool):
    """Simulate ``case`` under every adversary; [(name, WindowMetrics)]."""
    config = plant_config(cert)
    n = int(round(case.horizon / config.Tc)) + 1
    prefix = np.full(prefix_samples, settle_alpha) if prefix_samples else None
    sequences = open_loop_adversaries(cert.domain.clip, max(1, n - prefix_samples), prefix)
    controllers: list = [Student(s) for s in sequences]
    names = [s.name for s in sequences]
    if greedy:
        # compiled into the loop (one run with the open-loop adversaries); a convex certificate's V is a polynomial
        controllers.append(GreedyClip(cert.domain.clip, None, prefix_samples, settle_alpha, "greedy-u"))
        convex_level = getattr(cert, "float_lyapunov", None)
        P = None if convex_level is not None else cert.P_float()
        controllers.append(
            GreedyClip(cert.domain.clip, P, prefix_samples, settle_alpha, "greedy-V", level=convex_level)
        )
        names += ["greedy-u", "greedy-V"]
    return list(zip(names, simulate([case], controllers, config).metrics))


def _trial(
    claim: str,
    size: float,
    bound: float,
    a: float,
    cert: RegionCertificate,
    case: Case,
    prefix_samples: int = 0,
    settle_alpha: float = 1.0,
    greedy: bool = True,
) -> Trial:
    runs = _run(cert, case, prefix_samples, settle_alpha, greedy)
    u_max = float(cert.domain.u_max)
    ratios = [(m.max_abs_u / u_max if math.isfinite(m.max_abs_u) else math.inf, name) for name, m in runs]
    worst_ratio, worst = max(ratios)
    return Trial(
        claim,
        float(size),
        float(bound),
        float(a),
        len(runs),
        int(sum(m.saturated_fraction > 0 for _, m in runs)),
        int(sum(bool(m.diverged) for _, m in runs)),
        float(worst_ratio),
        worst,
    )


# the claims ----------------------------------------------------------------------------------------
def reference_step_case(size: float, a: float) -> Case:
    """At rest (x = 0, d = 0) the reference jumps to ``size`` at t = 0: xi_0 = [size, 0, 0] (reststep)."""
    return Case(f"step {size:g} a={a:g}", Constant(a), Constant(0.0), AFTER, window=(0.0, AFTER), r=size)


def d_step_case(size: float, a: float, t_step: float = 0.01) -> Case:
    """At rest (x = 0, d = 0, r = 0) d jumps by ``size`` at t_step: v = Delta d h (jumpdir)."""
    return Case(
        f"d-step {size:g} a={a:g}",
        Constant(a),
        Step(t_step, 0.0, size),
        t_step + AFTER,
        window=(t_step, t_step + AFTER),
        r=0.0,
    )


def a_step_case(size: float, a0: float, d: float) -> Case:
    """Settle at the rest state x2 = -d/a0, then a jumps by ``size``: v = Delta a x2 h (jumpdir)."""
    return Case(
        f"a-step {size:g} a={a0:g} d={d:g}",
        Step(SETTLE, a0, a0 + size),
        Constant(d),
        SETTLE + AFTER,
        window=(SETTLE, SETTLE + AFTER),
        r=0.0,
    )


def dwell_case(jump: float, samples: int, jumps: int, a: float, Tc: float) -> Case:
    """From rest, d alternates 0 -> jump -> 0 ... every ``samples`` samples (one jump of mass J per window)."""
    period = samples * Tc
    horizon = (jumps + 0.5) * period
    return Case(
        f"dwell J={jump:g} N={samples} a={a:g}",
        Constant(a),
        SquareWave(0.5 * period, period, 0.0, jump),
        horizon,
        window=(0.5 * period, horizon),
        r=0.0,
    )


def gains_to_test(domain: Domain) -> tuple[float, ...]:
    lo, hi = float(domain.a_range[0]), float(domain.a_range[1])
    return tuple(sorted({lo, math.sqrt(lo * hi), hi}))


def claim_trials(
    cert: RegionCertificate, factor: float = FACTOR, greedy: bool = True, max_dwell_samples: int = MAX_DWELL_SAMPLES
) -> list[Trial]:
    """Every claim of the certificate at ``factor`` times its bound, at every tested a."""
    claims, dom = cert.claims, cert.domain
    b, J = float(claims.reference_step), float(claims.d_step)
    trials = []
    for a in gains_to_test(dom):
        trials.append(
            _trial("reference step", factor * b, b, a, cert, reference_step_case(factor * b, a), greedy=greedy)
        )
        for sign in (1.0, -1.0):
            trials.append(
                _trial("d-step", sign * factor * J, J, a, cert, d_step_case(sign * factor * J, a), greedy=greedy)
            )
    if claims.a_step is not None:
        a0, d = float(dom.a_range[0]), float(max(dom.d_range, key=abs))
        size = factor * float(claims.a_step)
        settle = int(round(SETTLE / float(cert.system.Tc)))
        trials.append(
            _trial(
                "a-step (worst rest x2)",
                size,
                float(claims.a_step),
                a0,
                cert,
                a_step_case(size, a0, d),
                prefix_samples=settle,
                settle_alpha=1.0 / a0,
                greedy=greedy,
            )
        )
    dwell = claims.dwell
    # d alternating with a held is admissible under every budget (J, A): Delta a = 0, mass J per window
    if dwell is not None and 4 * dwell.samples <= max_dwell_samples:
        Tc = float(cert.system.Tc)
        for a in gains_to_test(dom):
            case = dwell_case(factor * float(dwell.jump_mass), dwell.samples, 4, a, Tc)
            trials.append(
                _trial("dwell", factor * float(dwell.jump_mass), float(dwell.jump_mass), a, cert, case, greedy=False)
            )
    return trials


@dataclass(frozen=True)
class Conservatism:
    """The smallest simulated size that saturates (None: none up to ``cap`` times the bound) over the bound."""

    claim: str
    bound: float
    saturating: float | None
    cap: float
    adversary: str

    @property
    def ratio(self) -> float | None:
        return None if self.saturating is None else self.saturating / self.bound

    def to_json(self) -> dict:
        return {
            "claim": self.claim,
            "bound": self.bound,
            "smallest_saturating": self.saturating,
            "ratio": self.ratio,
            "search_cap": self.cap,
            "adversary": self.adversary,
        }


def _saturates(trial: Trial) -> bool:
    return trial.saturated > 0


def conservatism_of(
    claim: str, bound: float, make_trial: Callable[[float], Trial], cap: float = 4.0, rel_width: float = 1e-3
) -> Conservatism:
    """Bisection in simulation on the size: (bound, cap bound] -> the smallest size where an adversary saturates."""
    hi = cap * bound
    top = make_trial(hi)
    if not _saturates(top):
        return Conservatism(claim, bound, None, cap, "")
    lo, adversary = bound, top.worst
    while hi - lo > rel_width * hi:
        mid = 0.5 * (lo + hi)
        trial = make_trial(mid)
        if _saturates(trial):
            hi, adversary = mid, trial.worst
        else:
            lo = mid
    return Conservatism(claim, bound, hi, cap, adversary)


def conservatism(cert: RegionCertificate, greedy: bool = False) -> list[Conservatism]:
    """Smallest saturating reference step, d-step and a-step (worst a of the tested ones) over their bounds."""
    claims, dom = cert.claims, cert.domain
    out = []
    a_values = gains_to_test(dom)

    def worst_over_a(make_case):
        def make(size):
            trials = [_trial("", size, 0.0, a, cert, make_case(size, a), greedy=greedy) for a in a_values]
            return max(trials, key=lambda t: (t.saturated, t.max_u_ratio))

        return make

    out.append(conservatism_of("reference step", float(claims.reference_step), worst_over_a(reference_step_case)))
    out.append(conservatism_of("d-step", float(claims.d_step), worst_over_a(d_step_case)))
    if claims.a_step is not None:
        a0, d = float(dom.a_range[0]), float(max(dom.d_range, key=abs))
        settle = int(round(SETTLE / float(cert.system.Tc)))
        out.append(
            conservatism_of(
                "a-step (worst rest x2)",
                float(claims.a_step),
                lambda size: _trial("", size, 0.0, a0, cert, a_step_case(size, a0, d), settle, 1.0 / a0, greedy=greedy),
                cap=min(4.0, 0.99 * (float(dom.a_range[1]) - a0) / float(claims.a_step))
                if float(dom.a_range[1]) > a0
                else 4.0,
            )
        )
    return out


@dataclass(frozen=True, repr=False)
class FalsificationSummary(Displayed):
    trials: tuple
    conservatism: tuple

    @property
    def broken(self) -> tuple:
        return tuple(t for t in self.trials if t.broken)

    def to_json(self) -> dict:
        return {
            "trials": [t.to_json() for t in self.trials],
            "broken": len(self.broken),
            "conservatism": [c.to_json() for c in self.conservatism],
            "max_u_ratio": max((t.max_u_ratio for t in self.trials), default=None),
        }


def falsify(
    cert: RegionCertificate, factor: float = FACTOR, greedy: bool = True, ratios: bool = True
) -> FalsificationSummary:
    """Run :func:`claim_trials` and (optionally) :func:`conservatism` for one regional certificate."""
    trials = tuple(claim_trials(cert, factor, greedy))
    return FalsificationSummary(trials, tuple(conservatism(cert)) if ratios else ())


__all__ = [
    "FACTOR",
    "MAX_DWELL_SAMPLES",
    "SquareWave",
    "open_loop_adversaries",
    "GreedyAdversary",
    "Trial",
    "claim_trials",
    "reference_step_case",
    "d_step_case",
    "a_step_case",
    "dwell_case",
    "Conservatism",
    "conservatism_of",
    "conservatism",
    "FalsificationSummary",
    "falsify",
    "plant_config",
    "gains_to_test",
]
