"""The scenario library of Section 7, as data: each scenario is a tuple of
:class:`~certify.sim.cases.Case` plus the observer gains it compares.

=============  ==========================================================================
canonical      N, D, G, LG, MG, HG over 4 s, d: 0 -> 2 at t = 2 s, window [2, 4)
observer-scan  a in {0.1,...,2} x d: 0 -> {0,1,5} at t = 1 s, window [1, 2), L in {100,...,20000}
grid           25 transitions at t = 1 s from (0.5, 5) to a in {0.1,0.2,0.4,0.6,0.9}, d in {0,...,8}, window [1, 2)
hard           the grid's hardest transition (0.5, 5) -> (0.1, 8)
gain-scan      observer gains 1e3 .. 1e5 on four tuning seeds (60-s random trials)
trials60       eight unseen 60-s trials: d redrawn every 1 s, a every 10 s, window [1, 60)
noise          the hard and a mild transition at sigma_x1 in {0, 1e-5, 1e-4, 1e-3}, sigma_x2 = 10 sigma_x1
clip           the canonical cases plus a = 0.05 and a = 1.5 (outside a in [0.1, 0.9]; d as in the
               canonical cases), for the student with and without its output clip (certify.application.falsification.run_clip)
=============  ==========================================================================

``certify simulate region`` is not a case library: it runs the falsification of
:mod:`certify.sim.falsify` (:func:`certify.application.falsification.run_region`).

Every regime change goes through the rate limiters of
:mod:`certify.sim.schedules` (d 1000/s, a 100/s).  Random ranges, which the paper
does not print: a ~ U[0.1, 0.9] (the student's training-covered gain domain,
Section 7 "Deterministic parameter-disturbance grid"), d ~ U[0, 8] (the grid's
disturbance range).  Seeds: trials 1..8, tuning seeds 101..104 (disjoint).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

from certify.errors import ParameterError
from certify.sim.cases import Case
from certify.sim.controllers import TUNED_L
from certify.sim.schedules import A_RATE, D_RATE, Constant, PiecewiseRandom, RateLimited

CANONICAL = (("N", 1.0, 0.0), ("D", 1.0, 2.0), ("G", 0.1, 0.0), ("LG", 0.1, 2.0), ("MG", 0.5, 2.0), ("HG", 2.0, 2.0))
SCAN_A = (0.1, 0.2, 0.4, 0.5, 0.6, 0.8, 1.0, 1.2, 1.5, 2.0)
SCAN_D = (0.0, 1.0, 5.0)
SCAN_L = (100.0, 1000.0, 5000.0, 15000.0, 19000.0, 20000.0)
GRID_A = (0.1, 0.2, 0.4, 0.6, 0.9)
GRID_D = (0.0, 2.0, 4.0, 6.0, 8.0)
GRID_START = (0.5, 5.0)
HARD_END = (0.1, 8.0)
GAIN_SCAN_L = (1000.0, 2000.0, 5000.0, 10000.0, 15000.0, 19000.0, 20000.0, 30000.0, 50000.0, 100000.0)
TUNING_SEEDS = (101, 102, 103, 104)
TRIAL_SEEDS = tuple(range(1, 9))
NOISE_SIGMAS = (0.0, 1e-5, 1e-4, 1e-3)
#: out-of-domain plant gains of the clip scenario: 1/0.05 = 20 > alpha_U = 12 (the clip acts), 1/1.5 inside the clip
OUT_OF_DOMAIN_A = (0.05, 1.5)
RANDOM_A = (0.1, 0.9)
RANDOM_D = (0.0, 8.0)


@dataclass(frozen=True)
class Scenario:
    name: str
    description: str
    cases: tuple
    observer_gains: tuple = (TUNED_L,)
    default_controllers: tuple = ("expert", "observer", "student")
    paper_table: str = ""
    case_keys: tuple = field(default=("a", "d"))


def transition_case(name: str, start, end, t_switch: float = 1.0, horizon: float = 2.0, window=None, **kw) -> Case:
    """(a, d) = start until t_switch, then end through the rate limiters."""
    a0, d0 = start
    a1, d1 = end
    return Case(
        name,
        RateLimited(t_switch, a0, a1, A_RATE),
        RateLimited(t_switch, d0, d1, D_RATE),
        horizon,
        window=window or (t_switch, t_switch + 1.0),
        params={"a": a1, "d": d1, "a_start": a0, "d_start": d0},
        **kw,
    )


def random_cases(
    n: int,
    *,
    seed: int,
    horizon: float = 60.0,
    a_range=RANDOM_A,
    d_range=RANDOM_D,
    a_period: float = 10.0,
    d_period: float = 1.0,
    window=None,
    noise_x1: float = 0.0,
    prefix: str = "trial",
) -> list:
    """n piecewise-constant random regimes (rate-limited), seeds seed, seed+1, ...

    Trajectory i uses PiecewiseRandom(a_period, *a_range, seed=2 (seed+i)) for a and
    PiecewiseRandom(d_period, *d_range, seed=2 (seed+i) + 1) for d.
    """
    if isinstance(n, bool) or not isinstance(n, int) or n < 1:
        raise ParameterError(f"n must be a positive integer, got {n!r}")
    out = []
    for i in range(n):
        s = seed + i
        out.append(
            Case(
                f"{prefix}{s}",
                PiecewiseRandom(a_period, a_range[0], a_range[1], 2 * s, rate=A_RATE),
                PiecewiseRandom(d_period, d_range[0], d_range[1], 2 * s + 1, rate=D_RATE),
                horizon,
                window=window or (min(1.0, horizon / 2), horizon),
                seed=s,
                noise_x1=noise_x1,
                params={"seed": s},
            )
        )
    return out


def canonical_case(name: str, a: float, d: float) -> Case:
    """a constant, d: 0 -> d at t = 2 s through the limiter, 4 s, window [2, 4) (tab:canonical_complete_metrics)."""
    return Case(name, Constant(a), RateLimited(2.0, 0.0, d, D_RATE), 4.0, window=(2.0, 4.0), params={"a": a, "d": d})


def canonical() -> Scenario:
    cases = tuple(canonical_case(name, a, d) for name, a, d in CANONICAL)
    return Scenario(
        "canonical",
        "six canonical regimes, d: 0 -> 2 at t = 2 s, metrics on [2, 4) s",
        cases,
        paper_table="tab:canonical_complete_metrics",
    )


def observer_scan() -> Scenario:
    cases = tuple(
        Case(
            f"a={a:g},d=0->{d:g}",
            Constant(a),
            RateLimited(1.0, 0.0, d, D_RATE),
            2.0,
            window=(1.0, 2.0),
            params={"a": a, "d": d},
        )
        for a in SCAN_A
        for d in SCAN_D
    )
    return Scenario(
        "observer-scan",
        "observer regime scan, d step at t = 1 s, one-second post-step window",
        cases,
        observer_gains=SCAN_L,
        default_controllers=("observer",),
        paper_table="tab:observer_regimes",
    )


def grid() -> Scenario:
    cases = tuple(transition_case(f"a={a:g},d={d:g}", GRID_START, (a, d)) for a in GRID_A for d in GRID_D)
    return Scenario("grid", "25 transitions from (0.5, 5) at t = 1 s, one-second post-transition window", cases)


def hard() -> Scenario:
    return Scenario(
        "hard", "hard transition (0.5, 5) -> (0.1, 8) at t = 1 s", (transition_case("hard", GRID_START, HARD_END),)
    )


def gain_scan() -> Scenario:
    cases = tuple(random_cases(len(TUNING_SEEDS), seed=TUNING_SEEDS[0], prefix="tune"))
    return Scenario(
        "gain-scan",
        "observer gain scan 1e3..1e5 on four tuning seeds (60 s)",
        cases,
        observer_gains=GAIN_SCAN_L,
        default_controllers=("observer",),
        case_keys=("seed",),
    )


def trials60() -> Scenario:
    cases = tuple(random_cases(len(TRIAL_SEEDS), seed=TRIAL_SEEDS[0]))
    return Scenario(
        "trials60", "eight unseen 60-s trials (d every 1 s, a every 10 s), window [1, 60)", cases, case_keys=("seed",)
    )


def noise() -> Scenario:
    cases = []
    for sigma in NOISE_SIGMAS:
        for label, end in (("hard", HARD_END), ("mild", (0.6, 2.0))):
            case = transition_case(f"{label},sigma={sigma:g}", GRID_START, end, noise_x1=sigma, seed=7)
            case.params["sigma_x1"] = sigma
            cases.append(case)
    return Scenario(
        "noise", "sensor-noise sweep, sigma_x2 = 10 sigma_x1", tuple(cases), case_keys=("a", "d", "sigma_x1")
    )


def clip() -> Scenario:
    """The canonical cases and two constant out-of-domain gains with d: 0 -> 2 at t = 2 s (the canonical d)."""
    outside = tuple(canonical_case(f"a={a:g}", a, 2.0) for a in OUT_OF_DOMAIN_A)
    return Scenario(
        "clip",
        "the student with and without its output clip: canonical cases and a = 0.05, 1.5 "
        "(outside the declared a-range), d: 0 -> 2 at t = 2 s, metrics on [2, 4) s",
        canonical().cases + outside,
        default_controllers=("student",),
    )


SCENARIOS: dict[str, Callable[[], Scenario]] = {
    "canonical": canonical,
    "observer-scan": observer_scan,
    "grid": grid,
    "hard": hard,
    "gain-scan": gain_scan,
    "trials60": trials60,
    "noise": noise,
    "clip": clip,
}


def get_scenario(name: str) -> Scenario:
    try:
        return SCENARIOS[name]()
    except KeyError:
        raise ParameterError(f"unknown scenario {name!r}; valid: {', '.join(SCENARIOS)}") from None
