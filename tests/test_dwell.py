"""The dwell-time theorem (certify.engine.region.dwell), its rigorous rational bounds (certify.engine.rational)
and the classification of scenarios against it (certify.sim.scenario_coverage)."""

from __future__ import annotations

import math
from fractions import Fraction as F

import numpy as np
import pytest
from _strategies import fractions
from hypothesis import example, given, settings
from hypothesis import strategies as st

from certify.engine import rational
from certify.engine.region import dwell, ellipsoid
from certify.engine.region import lmi as region_lmi
from certify.engine.region.domain import Domain
from certify.engine.system import SampledSystem
from certify.errors import ParameterError
from certify.sim import scenario_coverage
from certify.sim.cases import Case
from certify.sim.schedules import Constant, RateLimited, Step

PAPER = SampledSystem.paper()
TIGHT = Domain.of(("1/10", "9/10"), ("0", "8"), ("10/9", "10"), "12000")


@pytest.fixture(scope="module")
def cert():
    result = region_lmi.solve_region(PAPER, TIGHT, "balanced", dwell_budget=(8, 0))
    assert result.valid
    return result.certificate


# --------------------------------------------------------------------------- rational bounds
POSITIVE = fractions(F(1, 10**30), F(10**30), max_denominator=10**40)


@settings(max_examples=300, deadline=None)
@given(POSITIVE, st.integers(1, 30))
def test_square_root_bounds_enclose_the_root(x, digits):
    lo, hi = rational.sqrt_lower(x, digits), rational.sqrt_upper(x, digits)
    assert lo * lo <= x <= hi * hi and 0 <= lo <= hi
    assert hi - lo <= hi * F(10) ** (1 - digits) * 2  # `digits` significant digits


@settings(max_examples=200, deadline=None)
@given(fractions(0, 2, max_denominator=10**6), st.integers(0, 40), st.integers(5, 30))
def test_power_bounds_enclose_the_power(x, n, digits):
    assert rational.pow_lower(x, n, digits) <= x**n <= rational.pow_upper(x, n, digits)


@settings(max_examples=200, deadline=None)
@given(fractions(-(10**6), 10**6, max_denominator=10**9), st.integers(1, 12))
def test_rounding_directions(x, digits):
    assert rational.round_down(x, digits) <= x <= rational.round_up(x, digits)


@settings(max_examples=300, deadline=None)
@given(
    st.integers(-(10**40), 10**40),
    st.integers(-(10**30), 10**30).filter(bool),
    st.integers(1, 10**6),
    st.integers(1, 20),
)
def test_rounding_an_unreduced_quotient_is_rounding_its_fraction(n, d, common, digits):
    """round_up_quotient reads n/d unreduced (a common factor up to 10^6 is multiplied in) and rounds as round_up."""
    expected = rational.round_up(F(n, d), digits)
    assert rational.round_up_quotient(n * common, d * common, digits) == expected
    assert rational.round_up_quotient(n, d, digits) == expected
    assert rational.round_up_quotient(-n, -d, digits) == expected  # a negative denominator, as Fraction allows


def test_round_up_quotient_hand_cases():
    assert rational.round_up_quotient(2, 6, 3) == F(334, 1000)  # 1/3, unreduced
    assert rational.round_up_quotient(-2, 6, 3) == F(-333, 1000)  # rounding up a negative value moves towards 0
    assert rational.round_up_quotient(0, -5) == 0
    assert rational.round_up_quotient(10**20, 10, 3) == F(10**19)  # exactly representable: no step up
    assert rational.round_up_quotient(10**19 + 1, 1, 3) == F(101, 100) * 10**19
    with pytest.raises(ZeroDivisionError):
        rational.round_up_quotient(1, 0)


def test_rational_bounds_hand_cases():
    assert rational.sqrt_lower(F(2), 4) == F(1414, 1000) and rational.sqrt_upper(F(2), 4) == F(1415, 1000)
    assert rational.sqrt_upper(F(9, 4)) == F(3, 2)  # exact roots are returned exactly
    assert rational.round_up(F(1, 3), 3) == F(334, 1000) and rational.round_down(F(-1, 3), 3) == F(-334, 1000)
    assert rational.pow_upper(F(1, 2), 10) == F(1, 1024)
    with pytest.raises(ParameterError, match="exponent"):
        rational.pow_upper(F(1, 2), -1)
    with pytest.raises(ParameterError, match="sqrt argument"):
        rational.sqrt_lower(F(-1))


#: bases on both sides of 1, near 1 (slow decays, as a dwell's), and far from it
BASES = st.one_of(
    fractions(F(1, 10**6), F(1), max_denominator=10**8),
    fractions(F(1), F(3), max_denominator=10**8),
    st.integers(1, 10**6).map(lambda k: 1 - F(k, 10**9)),
    st.integers(1, 10**6).map(lambda k: 1 + F(k, 10**9)),
)


@settings(max_examples=300, deadline=None)
@given(BASES, st.integers(0, 3000), st.integers(0, 3000), st.sampled_from([-1, 0, 1]), st.integers(8, 30))
@example(F(1, 3), 1, 1, 0, 30)  # bound = pow_upper(1/3, 1) = R(1/3) > 1/3: the base itself is not a power bound
def test_pow_upper_at_most_is_the_comparison_with_pow_upper(x, n, m, nudge, digits):
    """The same answer as ``pow_upper(x, n) <= bound``, for bounds at an intermediate power pow_upper(x, m) (where
    the early exits fire) and one step of the last digit on either side of it, and at pow_upper(x, n) itself."""
    for target in (rational.pow_upper(x, m, digits), rational.pow_upper(x, n, digits), x):
        bound = target + nudge * target / 10**digits
        assert rational.pow_upper_at_most(x, n, bound, digits) == (rational.pow_upper(x, n, digits) <= bound)


@settings(max_examples=200, deadline=None)
@given(BASES, st.integers(0, 5000), st.integers(8, 30))
def test_pow_upper_is_monotone_in_the_exponent(x, n, digits):
    """The lemma pow_upper_at_most's early exits rest on: non-increasing in n for x < 1, non-decreasing for x > 1,
    with rounding (pow_upper is not x^n)."""
    now, after = rational.pow_upper(x, n, digits), rational.pow_upper(x, n + 1, digits)
    assert (after <= now) if x <= 1 else (after >= now)
    assert (now <= 1) if x <= 1 else (now >= 1)


@pytest.mark.parametrize("n", [10**12, 2**39, 2**39 - 1, 10**9 + 7])
def test_pow_upper_at_most_stays_short_for_exponents_read_from_a_file(short_numbers, n):
    """A claimed dwell of up to 1e12 samples: pow_upper(99/100, 1e9) alone has a 14.5-million-bit denominator (17 s);
    the comparison is decided within the first powers past the bound, on both sides of 1 (a power of two has one
    set bit: only the squared bases can decide it; 2^39 - 1 has all set)."""
    assert rational.pow_upper_at_most(F(99, 100), n, F(1, 4))
    assert not rational.pow_upper_at_most(F(99, 100), min(n, 10**4), F(0))  # bound 0: decided only at the end
    assert not rational.pow_upper_at_most(F(101, 100), n, F(4))
    assert rational.pow_upper_at_most(F(1), n, F(1)) and not rational.pow_upper_at_most(F(1), n, F(99, 100))
    assert rational.pow_upper_at_most(F(0), n, F(0))


def test_pow_upper_at_most_hand_cases():
    assert rational.pow_upper_at_most(F(1, 2), 10, F(1, 1024)) and not rational.pow_upper_at_most(
        F(1, 2), 10, F(1, 1025)
    )
    assert rational.pow_upper_at_most(F(2), 10, F(1024)) and not rational.pow_upper_at_most(F(2), 10, F(1023))
    assert rational.pow_upper_at_most(F(1, 2), 0, F(1)) and not rational.pow_upper_at_most(F(3), 0, F(99, 100))
    assert not rational.pow_upper_at_most(F(1, 3), 1, F(1, 3))  # R(1/3) > 1/3 at 30 digits
    with pytest.raises(ParameterError, match="exponent"):
        rational.pow_upper_at_most(F(1, 2), -1, F(1))
    with pytest.raises(ParameterError, match="exponent"):
        rational.pow_upper_at_most(F(1, 2), True, F(1))
    with pytest.raises(ParameterError, match=r"^base must be >= 0, got -1/2$"):
        rational.pow_upper_at_most(F(-1, 2), 2, F(1))


def test_pow_upper_at_most_rounds_as_pow_upper_by_default():
    """The default is pow_upper's 30 digits (the digit count moves ties of a dwell's N): (1/3)^2 rounded up to 30
    digits is above its 31-digit rounding, so that bound is not met."""
    thirty, thirty_one = rational.pow_upper(F(1, 3), 2), rational.pow_upper(F(1, 3), 2, 31)
    assert thirty_one < thirty
    assert rational.pow_upper_at_most(F(1, 3), 2, thirty) and not rational.pow_upper_at_most(F(1, 3), 2, thirty_one)


# --------------------------------------------------------------------------- N*
def test_dwell_samples_hand_cases():
    # gamma = 1/2 (g2 = 1/4): beta/(1 - 2^-N) <= 1
    assert dwell.dwell_samples(F(1, 4), F(1, 2)) == 1  # 1/2 / (1/2) = 1
    assert dwell.dwell_samples(F(1, 4), F(3, 4)) == 2  # 3/4 / (3/4) = 1
    assert dwell.dwell_samples(F(1, 4), F(7, 8)) == 3
    assert dwell.dwell_samples(F(1, 4), F(1)) is None and dwell.dwell_samples(F(1), F(1, 2)) is None
    assert not dwell.dwell_holds(F(1, 4), 2, F(7, 8)) and dwell.dwell_holds(F(1, 4), 3, F(7, 8))


@settings(max_examples=100, deadline=None)
@given(
    fractions(F(1, 2), F(999999, 10**6), max_denominator=10**7),
    fractions(F(1, 100), F(99, 100), max_denominator=10**4),
)
def test_dwell_samples_is_the_least_N(g2, beta):
    n = dwell.dwell_samples(g2, beta)
    assert dwell.dwell_holds(g2, n, beta) and (n == 1 or not dwell.dwell_holds(g2, n - 1, beta))
    exact_real = math.log(1 - float(beta)) / (0.5 * math.log(float(g2)))  # N* of (dwell)
    assert abs(n - math.ceil(exact_real)) <= 1


def test_dwell_theorem_on_the_tight_certificate(cert):
    theorem = dwell.dwell_theorem(PAPER, TIGHT, cert.P, cert.gamma_squared, 8)
    assert theorem.samples == cert.claims.dwell.samples and theorem.dwell_seconds == theorem.samples * PAPER.Tc
    # beta = J ||h||_P (up to the 20-digit bounds), and the real N* = log(1 - beta)/log(gamma)
    h_norm = math.sqrt(float(ellipsoid.quadratic_form(cert.P, ellipsoid.jump_direction(PAPER))))
    assert abs(float(theorem.beta) - 8 * h_norm) < 1e-12
    gamma = math.sqrt(float(cert.gamma_squared))
    assert abs(theorem.samples - math.log(1 - 8 * h_norm) / math.log(gamma)) <= 2
    assert theorem.level_bound <= 1
    assert abs(theorem.envelope(0) - float(theorem.peak_error_after_jump)) <= 1e-5 * theorem.envelope(
        0
    )  # 6-digit rounding
    assert theorem.envelope(theorem.decay_samples(0.01)) <= 0.0100001 * theorem.envelope(0)
    # a jump larger than the admissible one has no dwell time
    assert dwell.dwell_theorem(PAPER, TIGHT, cert.P, cert.gamma_squared, cert.claims.regime_jump * 2).samples is None


def test_residuals_shrink_the_budget(cert):
    none = dwell.dwell_theorem(PAPER, TIGHT, cert.P, cert.gamma_squared, 4)
    zero = dwell.dwell_theorem(PAPER, TIGHT, cert.P, cert.gamma_squared, 4, residuals=dwell.Residuals.of(0, 0))
    small = dwell.dwell_theorem(PAPER, TIGHT, cert.P, cert.gamma_squared, 4, residuals=dwell.Residuals.of("1e-3", "1"))
    huge = dwell.dwell_theorem(PAPER, TIGHT, cert.P, cert.gamma_squared, 4, residuals=dwell.Residuals.of("10", "0"))
    assert zero.samples == none.samples and zero.residual_level == 0 and zero.saturation_free_with_residuals
    assert small.samples > none.samples and small.residual_level > 0
    assert small.ultimate_error > 0 and small.ultimate_state_norm > 0 and none.ultimate_error is None
    assert huge.samples is None and huge.saturation_free_with_residuals is False
    with pytest.raises(ParameterError, match="nu_bar"):
        dwell.Residuals.of("-1", "0")


def test_drift_rates_are_the_N_equals_one_budget(cert):
    d_rate, a_rate = dwell.admissible_drift_rates(PAPER, TIGHT, cert.P, cert.gamma_squared)
    assert 0 < a_rate < d_rate
    # one sample of a ramp at the admissible rate carries mass d_rate Tc: the window-1 bound beta/(1 - gamma) <= 1
    beta = dwell.jump_mass_bound(PAPER, TIGHT, dwell.jump_norms(PAPER, TIGHT, cert.P), d_rate * PAPER.Tc)
    assert beta <= 1 - dwell.gamma_upper(cert.gamma_squared)


# --------------------------------------------------------------------------- the recursion over a schedule
def test_comparison_bound_hand_cases(cert):
    n = 2000
    flat = dwell.comparison_bound(
        PAPER, TIGHT, cert.P, cert.gamma_squared, np.full(n, 0.5), np.full(n, 2.0), start_level=F(1, 2)
    )
    assert flat.sup_level == F(1, 2) and flat.jump_samples == 0 and flat.inside
    d = np.full(n, 0.0)
    d[1000:] = 4.0
    one = dwell.comparison_bound(PAPER, TIGHT, cert.P, cert.gamma_squared, np.full(n, 0.5), d)
    norms = dwell.jump_norms(PAPER, TIGHT, cert.P)
    assert one.peak_sample == 1000 and one.jump_samples == 1
    assert 4 * norms.jump <= one.sup_level <= 4 * norms.jump * (1 + F(1, 10**15))
    outside = dwell.comparison_bound(PAPER, TIGHT, cert.P, cert.gamma_squared, np.full(n, 0.95), d)
    assert outside.left_domain and not outside.inside
    # a float 0.5 - 0.4 is the regime a = 0.1, not a gain below the domain
    assert dwell.schedule_value(0.5 - 0.4) == F(1, 10)


# what the recursion meets: schedule values read back as 12-digit decimals, levels and gamma as 16-digit decimals
SCHEDULE = st.integers(-9 * 10**12, 9 * 10**12).map(lambda n: F(n, 10**12))
LEVEL = st.integers(0, 3 * 10**16).map(lambda n: F(n, 10**16))  # below and past 1 (only min(S, 1) enters X)
GAMMA = st.integers(5 * 10**15, 10**16).map(lambda n: F(n, 10**16))  # up to 1


@settings(max_examples=300, deadline=None)
@given(LEVEL, GAMMA, SCHEDULE.filter(lambda x: x != 0), SCHEDULE, SCHEDULE, SCHEDULE, st.sampled_from([1, 6, 16]))
@example(F(1), F(1), F(1, 10), F(1, 10), F(0), F(0), 16)  # S = 1, nothing changes: S gamma alone
@example(F(1) + F(1, 10**16), F(9, 10), F(-1, 2), F(1, 2), F(-8), F(8), 6)  # S just past 1, a_(k-1) < 0
def test_one_comparison_step_is_the_fraction_expression_rounded_up(S, gamma, akm, ak, dk, dkm, digits):
    """The integer form of a comparison step is the value of its Fraction expression, rounded up once."""
    norms = dwell.JumpNorms(F(3, 7) + F(1, 10**15), F(2, 3), F(5, 11), F(1, 3), F(7, 9))
    action = F(12345, 10**9)
    x2 = (norms.w_on_E * min(S, F(1)) + abs(dkm)) / akm
    expected = rational.round_up(
        S * gamma + abs(dk - dkm) * norms.jump + abs(ak - akm) * (x2 * norms.jump + action), digits
    )
    assert dwell._step_upper(S, gamma, (ak, akm), (dk, dkm), norms, action, digits) == expected


def test_scenario_start_level_by_hand(cert):
    case = Case("unit step", Constant(0.1), Constant(0.0), 0.01, window=(0.0, 0.01), r=1.0)
    level, saturates = scenario_coverage.start_level(cert, case, 0.1, 0.0)
    # xi_1 = [1, a Tc k2 k1 alpha, 0] for alpha at the clip ends (u_0 = k2 k1 alpha r)
    alpha = TIGHT.clip[1]
    xi = (F(1), F(1, 10) * PAPER.Tc * PAPER.k2 * PAPER.k1 * alpha, F(0))
    assert level * level >= ellipsoid.quadratic_form(cert.P, xi) and not saturates


def test_scenario_classification_of_small_cases(cert):
    step = Case("G", Constant(0.1), Constant(0.0), 1.0, window=(0.0, 1.0), r=0.5)
    ramp = Case(
        "switch", RateLimited(0.1, 0.5, 0.6, 100.0), RateLimited(0.1, 5.0, 6.0, 1000.0), 0.3, window=(0.1, 0.3), r=0.0
    )
    high = Case("HG", Constant(2.0), Step(0.1, 0.0, 2.0), 0.3, window=(0.1, 0.3), r=0.5)
    big = Case("big", Constant(0.5), Step(0.1, 0.0, 60.0), 0.3, window=(0.1, 0.3), r=0.0)
    got = {c.name: scenario_coverage.case_coverage(cert, "test", c) for c in (step, ramp, high, big)}
    assert got["G"].verdict == scenario_coverage.INSIDE
    assert got["switch"].verdict in (scenario_coverage.INSIDE, scenario_coverage.CHANGES_INSIDE)
    assert got["switch"].events[0].samples == 10  # a: 0.1 at 100/s and d: 1 at 1000/s both take 1 ms = 10 samples
    assert got["HG"].verdict == scenario_coverage.OUTSIDE
    assert got["big"].verdict == scenario_coverage.OUTSIDE  # d = 60 leaves [0, 8]
