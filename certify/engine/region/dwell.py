"""Regime changes: the dwell-time theorem (dwell) on the regional ellipsoid, decided exactly.

With the regional P (level set E = {S <= 1}, S = ||xi||_P) and a proved contraction
A_d(rho_i)^T P A_d(rho_i) < g2 P at the ends of the rho box (gamma = sqrt(g2)),
(jumpdir) gives for any sequence a_k, d_k while xi stays in E (so u is unsaturated):

    S_k <= gamma S_{k-1} + ||v_k||_P,
    ||v_k||_P <= (|Delta d_k| + |Delta a_k| |x_{2,k-1}|) ||h||_P + |Delta a_k| Tc u_max ||e_2||_P,

with |x_2| <= X_E = (max_E |w| + max|d|)/a_min on E.  (dwell): if every window of N
consecutive samples carries sum (|Delta d| + X_E |Delta a|) <= J and sum |Delta a| <= A, then
from rest S_k <= beta/(1 - gamma^N) with beta = J ||h||_P + A Tc u_max ||e_2||_P, and E is never
left when gamma^N <= 1 - beta, i.e. N >= N*.  The claims certify states give the budget as the mass J
alone, which admits A = J / X_E (:func:`certify.engine.region.certificate.dwell_masses`).  Every inequality is checked in rationals with
rigorous upper bounds of the square roots (:mod:`certify.engine.rational`); floats only pick
the candidate N.

Also: the post-switch error envelope |e_k| <= e_E (S_K + beta) gamma^(k-K) (e_E = max_E |e|),
the ultimate bound with the (g) residuals of (forced)/(iss), and :func:`comparison_bound`, the
same recursion run over a given schedule a_k, d_k (used to classify scenarios).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from fractions import Fraction
from functools import lru_cache
from typing import Any

import numpy as np
import numpy.typing as npt

from certify import derived
from certify.display import Displayed
from certify.engine import contraction
from certify.engine.linalg import Matrix, min_eig_lower_bound
from certify.engine.rational import (
    pow_upper,
    pow_upper_at_most,
    round_down,
    round_up,
    round_up_quotient,
    sqrt_lower,
    sqrt_upper,
)
from certify.engine.region.domain import Domain
from certify.engine.region.ellipsoid import (
    action_direction,
    inverse_form,
    jump_direction,
    quadratic_form,
    step_direction,
)
from certify.engine.system import SampledSystem
from certify.errors import ParameterError
from certify.numbers import format_exact, format_optional, nonnegative

#: significant digits of the rational upper bounds used by the dwell inequalities
BOUND_DIGITS = 20


@dataclass(frozen=True)
class JumpNorms:
    """Rational upper bounds of the P-norms and E-bounds the jump inequality uses (all proved by squaring)."""

    jump: Fraction  # >= ||h||_P
    action: Fraction  # >= ||e_2||_P
    w_on_E: Fraction  # >= max_E |w_k|
    x2_on_E: Fraction  # >= (max_E |w| + max|d|)/a_min >= |x_2| while xi is in E
    e_on_E: Fraction  # >= max_E |e_k|

    def to_json(self) -> dict[str, Any]:
        return {k: format_exact(getattr(self, k)) for k in ("jump", "action", "w_on_E", "x2_on_E", "e_on_E")}


def jump_norms(system: SampledSystem, domain: Domain, P: Matrix) -> JumpNorms:
    """The bounds of the module docstring for this P (None-safe: raises if P is not > 0)."""
    w2 = inverse_form(P, action_direction())  # e_2^T P^{-1} e_2 = (max_E |w|)^2
    e2 = inverse_form(P, step_direction())
    if w2 is None or e2 is None:
        raise ParameterError("P must be positive definite")
    w_on_E = sqrt_upper(w2, BOUND_DIGITS)
    return JumpNorms(
        jump=sqrt_upper(quadratic_form(P, jump_direction(system)), BOUND_DIGITS),
        action=sqrt_upper(quadratic_form(P, action_direction()), BOUND_DIGITS),
        w_on_E=w_on_E,
        x2_on_E=round_up((w_on_E + domain.d_abs_max) / domain.a_range[0], BOUND_DIGITS),
        e_on_E=sqrt_upper(e2, BOUND_DIGITS),
    )


def jump_mass_bound(
    system: SampledSystem, domain: Domain, norms: JumpNorms, jump_mass: Any, gain_mass: Any = 0
) -> Fraction:
    """beta >= sum ||v_k||_P over a window with sum(|Dd| + X_E |Da|) <= jump_mass and sum |Da| <= gain_mass."""
    J = nonnegative(jump_mass, "jump_mass")
    A = nonnegative(gain_mass, "gain_mass")
    return round_up(J * norms.jump + A * system.Tc * domain.u_max * norms.action, BOUND_DIGITS)


def dwell_holds(gamma_squared: Fraction, samples: int, beta: Fraction) -> bool:
    """beta/(1 - gamma^N) <= 1, exactly: beta < 1 and g2^N <= (1 - beta)^2 (g2^N bounded from above)."""
    if not beta < 1 or samples < 1:
        return False
    return pow_upper_at_most(Fraction(gamma_squared), samples, (1 - beta) ** 2)


def samples_estimate(factor: Fraction, degree: int, beta: Fraction, limit: int) -> int:
    """ceil(degree log(1 - beta) / log(factor)) in floats, at most ``limit``: where an exact dwell search starts
    (the least N with factor^N <= (1 - beta)^degree; factor = gamma^2 of an ellipsoid with degree 2, or a convex
    norm's decay with its degree).

    The logs are taken of the integers of the fractions, so a tiny 1 - beta does not underflow; where 1 - factor is
    below the float range the estimate is the limit (factor^n then stays near 1, cheap to bound exactly).
    """
    room = 1 - beta
    log_room = math.log(room.numerator) - math.log(room.denominator)
    gap = float(1 - factor)
    log_factor = math.log1p(-gap) if gap < 0.5 else math.log(factor.numerator) - math.log(factor.denominator)
    if log_factor == 0:
        return limit
    estimate = log_room / (log_factor / degree)
    return math.ceil(estimate) if math.isfinite(estimate) and estimate < limit else limit


def _float_seed(g2: Fraction, beta: Fraction, limit: int) -> int:
    """:func:`samples_estimate` of the ellipsoid (degree 2): where :func:`dwell_samples`' exact search starts."""
    return samples_estimate(g2, 2, beta, limit)


def dwell_samples(gamma_squared: Fraction, beta: Fraction, limit: int = 10**9) -> int | None:
    """The smallest N with :func:`dwell_holds` (None if beta >= 1, gamma_squared >= 1 or N > limit).

    A float estimate of N* = log(1 - beta)/log(gamma) seeds the search; the answer is decided exactly:
    galloping brackets it between a failing lo and a holding hi, and bisection closes the bracket, so
    the number of exact checks is logarithmic in the float's error (near gamma = 1 it is off by ~1e-5
    relative, tens of thousands of samples).
    """
    g2 = Fraction(gamma_squared)
    if not beta < 1 or not 0 < g2 < 1:
        return None
    hi = max(1, min(limit, _float_seed(g2, Fraction(beta), limit)))
    lo, step = 0, 1  # dwell_holds(g2, 0, beta) is False by definition
    while not dwell_holds(g2, hi, beta):
        if hi >= limit:
            return None
        lo, hi, step = hi, min(limit, hi + step), 2 * step
    step = 1
    while hi - step > lo and dwell_holds(g2, hi - step, beta):
        hi, step = hi - step, 2 * step
    lo = max(lo, hi - step)
    while hi - lo > 1:  # invariant: not dwell_holds(lo), dwell_holds(hi)
        mid = (lo + hi) // 2
        lo, hi = (lo, mid) if dwell_holds(g2, mid, beta) else (mid, hi)
    return hi


def gamma_upper(gamma_squared: Fraction) -> Fraction:
    """A rational >= sqrt(g2) >= gamma."""
    return sqrt_upper(Fraction(gamma_squared), BOUND_DIGITS)


@dataclass(frozen=True)
class Residuals:
    """Bounds of (g): |nu| <= nu_bar (derivative error), |eps_u| <= eps_u_bar (additive action error)."""

    nu_bar: Fraction
    eps_u_bar: Fraction

    @classmethod
    def of(cls, nu_bar: Any, eps_u_bar: Any) -> Residuals:
        return cls(nonnegative(nu_bar, "nu_bar"), nonnegative(eps_u_bar, "eps_u_bar"))


@dataclass(frozen=True, repr=False)
class DwellResult(Displayed):
    """The dwell-time theorem for one jump budget (J, A) per window; exact rationals unless named *_float."""

    jump_mass: Fraction
    gain_mass: Fraction
    beta: Fraction  # >= jump mass per window in the P-norm
    gamma_squared: Fraction
    samples: int | None  # N*: windows of N* samples keep xi in E from rest
    Tc: Fraction
    error_on_E: Fraction  # e_E
    residual_level: Fraction | None  # >= ||B||_P g_bar / (1 - gamma) (None without residuals / if not < 1)
    saturation_free_with_residuals: bool | None
    lambda_min_lower: Fraction | None = None  # a proved lower bound of lambda_min(P)

    @property
    def ultimate_error(self) -> Fraction | None:
        """limsup |e_k| <= e_E L once the regime changes stop ((iss) on the regional P), rounded up."""
        return None if self.residual_level is None else round_up(self.error_on_E * self.residual_level, 6)

    @property
    def ultimate_state_norm(self) -> Fraction | None:
        """limsup ||xi_k||_2 <= L / sqrt(lambda_min(P)) once the regime changes stop, rounded up."""
        if self.residual_level is None or not self.lambda_min_lower or self.lambda_min_lower <= 0:
            return None
        return round_up(self.residual_level / sqrt_lower(self.lambda_min_lower, BOUND_DIGITS), 6)

    @property
    def dwell_seconds(self) -> Fraction | None:
        return None if self.samples is None else self.samples * self.Tc

    @property
    def peak_error_after_jump(self) -> Fraction:
        """|e| <= e_E beta right after one jump from rest (the post-switch envelope's peak), rounded up."""
        return round_up(self.error_on_E * self.beta, 6)

    @property
    def level_bound(self) -> Fraction | None:
        """sup S <= beta/(1 - gamma^N*) (+ the residual level): an upper bound, as a rational."""
        if self.samples is None:
            return None
        base = self.beta / (1 - _sqrt_pow_upper(self.gamma_squared, self.samples))
        return round_up(base + (self.residual_level or 0), BOUND_DIGITS)

    def envelope(self, k: int, start_level: Fraction = Fraction(0)) -> float:
        """|e_{K+k}| <= e_E (S_K + beta) gamma^k, k samples after a jump at K (float, rounded up)."""
        gamma = float(gamma_upper(self.gamma_squared))
        return math.nextafter(float(self.error_on_E * (start_level + self.beta)) * gamma**k * (1 + 1e-12), math.inf)

    def decay_samples(self, fraction: float = 0.01) -> int:
        """Samples after which the envelope is ``fraction`` of its peak: log(fraction)/log(gamma), rounded up."""
        return math.ceil(math.log(fraction) / math.log(float(gamma_upper(self.gamma_squared))))

    def to_json(self) -> dict[str, Any]:
        f = format_optional
        return {
            "jump_mass": f(self.jump_mass),
            "gain_mass": f(self.gain_mass),
            "beta": f(self.beta),
            "beta_float": float(self.beta),
            "gamma_squared": f(self.gamma_squared),
            "samples": self.samples,
            "dwell_seconds": f(self.dwell_seconds),
            "dwell_seconds_float": None if self.dwell_seconds is None else float(self.dwell_seconds),
            "peak_error_after_jump": f(self.peak_error_after_jump),
            "peak_error_after_jump_float": float(self.peak_error_after_jump),
            "decay_samples_1pct": self.decay_samples(),
            "residual_level": f(self.residual_level),
            "level_bound_float": None if self.level_bound is None else float(self.level_bound),
            "saturation_free_with_residuals": self.saturation_free_with_residuals,
            "ultimate_error": f(self.ultimate_error),
            "ultimate_state_norm": f(self.ultimate_state_norm),
        }


def _sqrt_pow_upper(gamma_squared: Fraction, samples: int) -> Fraction:
    """A rational >= gamma^N = g2^(N/2)."""
    if samples % 2 == 0:
        return pow_upper(gamma_squared, samples // 2)
    return round_up(pow_upper(gamma_squared, samples // 2) * gamma_upper(gamma_squared), BOUND_DIGITS)


def residual_level(
    system: SampledSystem, domain: Domain, P: Matrix, gamma_squared: Fraction, residuals: Residuals
) -> Fraction | None:
    """An upper bound of ||B||_P g_bar / (1 - gamma) of (iss) on the rho box (None if gamma_upper >= 1)."""
    g = contraction.g_bar(system, domain.rho_box, residuals.nu_bar, residuals.eps_u_bar, domain.a_range[1])
    B = tuple(Fraction(x) for x in derived.forcing_B())
    gap = 1 - gamma_upper(gamma_squared)
    if gap <= 0:
        return None
    return round_up(sqrt_upper(quadratic_form(P, B), BOUND_DIGITS) * g / gap, BOUND_DIGITS)


def dwell_theorem(
    system: SampledSystem,
    domain: Domain,
    P: Matrix,
    gamma_squared: Any,
    jump_mass: Any,
    gain_mass: Any = 0,
    residuals: Residuals | None = None,
) -> DwellResult:
    """N*, tau* = N* Tc, the envelope and (with residuals) the ultimate level for this budget.

    Without residuals N* is the smallest N with beta/(1 - gamma^N) <= 1.  With residuals of (g) the
    level L = ||B||_P g_bar/(1 - gamma) adds to the sup, and the residuals also act on u directly
    (|u| <= S u_max + k2 alpha_U nu_bar + eps_u_bar on E), so N* is the smallest N with
    beta/(1 - gamma^N) + L <= room, room = 1 - (k2 alpha_U nu_bar + eps_u_bar)/u_max.
    """
    g2 = Fraction(gamma_squared)
    norms = jump_norms(system, domain, P)
    beta = jump_mass_bound(system, domain, norms, jump_mass, gain_mass)
    if residuals is None:
        return DwellResult(
            Fraction(jump_mass),
            Fraction(gain_mass),
            beta,
            g2,
            dwell_samples(g2, beta),
            system.Tc,
            norms.e_on_E,
            None,
            None,
        )
    level = residual_level(system, domain, P, g2, residuals)
    room = 1 - (system.k2 * domain.clip[1] * residuals.nu_bar + residuals.eps_u_bar) / domain.u_max
    samples = None
    if level is not None and room - level > 0:
        samples = dwell_samples(g2, beta / (room - level))
    return DwellResult(
        Fraction(jump_mass),
        Fraction(gain_mass),
        beta,
        g2,
        samples,
        system.Tc,
        norms.e_on_E,
        level,
        samples is not None,
        min_eig_lower_bound(P),
    )


# comparison recursion over a schedule ------------------------------------------------------------
@dataclass(frozen=True)
class ComparisonBound:
    """S_k <= gamma S_{k-1} + b_k run over a schedule: sup S (an upper bound) and where it peaked."""

    sup_level: Fraction
    peak_sample: int
    jump_samples: int
    left_domain: bool

    @property
    def inside(self) -> bool:
        return not self.left_domain and self.sup_level <= 1


#: significant digits to which a simulated schedule value is read back as the decimal it stands for
SCHEDULE_DIGITS = 12


@lru_cache(maxsize=4096)  # a pure function of the float; the scenarios hold few distinct values, read ~30000 times
def schedule_value(x: float) -> Fraction:
    """A float schedule value as the decimal it stands for, to SCHEDULE_DIGITS digits: the rate limiter's
    0.5 - 0.4 = 0.09999999999999998 is the regime a = 0.1, not a gain below the domain."""
    return Fraction(f"{float(x):.{SCHEDULE_DIGITS}g}")


def _step_upper(
    previous: Fraction,
    gamma: Fraction,
    a: tuple[Fraction, Fraction],
    d: tuple[Fraction, Fraction],
    norms: JumpNorms,
    action: Fraction,
    digits: int,
) -> Fraction:
    """One step of :func:`comparison_bound`, rounded up: S_{k-1} gamma + |Delta d| ||h||_P + |Delta a| (X ||h||_P +
    action) with X = (max_E |w| min(S_{k-1}, 1) + |d_{k-1}|) / a_{k-1} (``a``, ``d``: (value at k, at k-1)).

    |w_{k-1}| <= max_E |w| * S_{k-1}; past S = 1 nothing is proved, so the bound is only needed up to 1.  The sum is
    formed as one integer fraction, reduced and rounded once: the value of the Fraction expression, without a gcd
    per operation (the recursion runs once per changing sample, tens of thousands per scenario run).
    """
    (ak, akm), (dk, dkm) = a, d
    if akm == 0:
        raise ZeroDivisionError("comparison_bound: a held value a_(k-1) = 0")
    m = previous if previous <= 1 else Fraction(1)
    w, jump = norms.w_on_E, norms.jump
    # X = x_n / x_d = (w m + |d_(k-1)|) / a_(k-1)
    x_n = (w.numerator * m.numerator * dkm.denominator + abs(dkm.numerator) * w.denominator * m.denominator) * (
        akm.denominator
    )
    x_d = w.denominator * m.denominator * dkm.denominator * akm.numerator
    # C = X ||h||_P + action
    c_n = x_n * jump.numerator * action.denominator + action.numerator * x_d * jump.denominator
    c_d = x_d * jump.denominator * action.denominator
    # |Delta a|, |Delta d| (Fraction denominators are positive)
    da_n = abs(ak.numerator * akm.denominator - akm.numerator * ak.denominator)
    da_d = ak.denominator * akm.denominator
    dd_n = abs(dk.numerator * dkm.denominator - dkm.numerator * dk.denominator)
    dd_d = dk.denominator * dkm.denominator
    terms = (
        (previous.numerator * gamma.numerator, previous.denominator * gamma.denominator),
        (dd_n * jump.numerator, dd_d * jump.denominator),
        (da_n * c_n, da_d * c_d),
    )
    (n1, d1), (n2, d2), (n3, d3) = terms
    return round_up_quotient(n1 * d2 * d3 + n2 * d1 * d3 + n3 * d1 * d2, d1 * d2 * d3, digits)


def comparison_bound(
    system: SampledSystem,
    domain: Domain,
    P: Matrix,
    gamma_squared: Any,
    a: Sequence[float] | npt.NDArray[np.float64],
    d: Sequence[float] | npt.NDArray[np.float64],
    start_level: Any = 0,
    start: int = 1,
    digits: int = BOUND_DIGITS,
) -> ComparisonBound:
    """The (dwell) recursion over held values a_k, d_k from sample ``start`` with S_start <= start_level.

    b_k = |Delta d_k| ||h||_P + |Delta a_k| (X_k ||h||_P + Tc u_max ||e_2||_P) with X_k = (max_E |w| S_{k-1} + |d_{k-1}|)/a_{k-1}
    >= |x_{2,k-1}| (|w| <= max_E |w| * ||xi||_P: E scales with the level);
    every step is rounded upwards, so the result bounds the true S as long as it stays <= 1.  The float
    schedule values are read as the decimals they stand for (:func:`schedule_value`).
    """
    g2 = Fraction(gamma_squared)
    norms = jump_norms(system, domain, P)
    a_arr, d_arr = np.asarray(a, dtype=float), np.asarray(d, dtype=float)
    changes = np.flatnonzero((a_arr[1:] != a_arr[:-1]) | (d_arr[1:] != d_arr[:-1])) + 1
    changes = changes[changes > start]
    lo_a, hi_a = domain.a_range
    lo_d, hi_d = domain.d_range
    outside = not all(lo_a <= schedule_value(x) <= hi_a for x in (a_arr[start:].min(), a_arr[start:].max())) or not all(
        lo_d <= schedule_value(x) <= hi_d for x in (d_arr[start:].min(), d_arr[start:].max())
    )
    action = system.Tc * domain.u_max * norms.action
    gamma = gamma_upper(g2)
    level = peak = Fraction(start_level)
    at, last = start, start
    # a schedule holds few distinct values and gaps: each is read (and each gamma^gap bounded) once, the same numbers
    values: dict[float, Fraction] = {}
    decays: dict[int, Fraction] = {}

    def read(x: float) -> Fraction:
        return values[x] if x in values else values.setdefault(x, schedule_value(x))

    def decay(n: int) -> Fraction:
        return decays[n] if n in decays else decays.setdefault(n, _sqrt_pow_upper(g2, n))

    # the held values at each change and one sample before, as Python floats in one pass (not one numpy scalar each)
    columns = (a_arr[changes], a_arr[changes - 1], d_arr[changes], d_arr[changes - 1])
    for k, a_k, a_km, d_k, d_km in zip(changes.tolist(), *(c.tolist() for c in columns)):
        ak, akm, dk, dkm = read(a_k), read(a_km), read(d_k), read(d_km)
        previous = level if k - 1 == last else round_up(level * decay(k - 1 - last), digits)  # >= S_{k-1}
        level = _step_upper(previous, gamma, (ak, akm), (dk, dkm), norms, action, digits)
        last = k
        if level > peak:
            peak, at = level, k
    return ComparisonBound(peak, at, len(changes), outside)


def admissible_drift_rates(
    system: SampledSystem, domain: Domain, P: Matrix, gamma_squared: Any
) -> tuple[Fraction, Fraction]:
    """Sustained ramps that never leave E from rest: |d'| <= (1 - gamma)/(Tc ||h||_P) per second, and
    |a'| <= (1 - gamma)/(Tc (X_E ||h||_P + Tc u_max ||e_2||_P)) per second (window N = 1 of (dwell)); lower bounds."""
    norms = jump_norms(system, domain, P)
    gap = 1 - gamma_upper(Fraction(gamma_squared))
    if gap <= 0:
        return Fraction(0), Fraction(0)
    d_rate = gap / (system.Tc * norms.jump)
    a_rate = gap / (system.Tc * (norms.x2_on_E * norms.jump + system.Tc * domain.u_max * norms.action))
    return round_down(d_rate, 6), round_down(a_rate, 6)


__all__ = [
    "JumpNorms",
    "jump_norms",
    "jump_mass_bound",
    "dwell_holds",
    "dwell_samples",
    "gamma_upper",
    "Residuals",
    "DwellResult",
    "dwell_theorem",
    "residual_level",
    "ComparisonBound",
    "comparison_bound",
    "admissible_drift_rates",
    "schedule_value",
]
