"""Structured switching refutation of (Ad): long block products, proved in ball arithmetic, re-checked.

Independent re-checks: the exact rational Jury test of the existing engine
(certify.engine.frozen.has_root_outside) for short witnesses, and mpmath eigenvalues at 60 digits
of the product built from the exact rationals for long ones.
"""

from __future__ import annotations

import json
import time
from dataclasses import replace
from fractions import Fraction

import mpmath
import pytest
from _adversarial import exact_product
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from certify.engine.decide import certify_interval
from certify.engine.frozen import has_root_outside
from certify.engine.switching import SwitchingWitness
from certify.engine.system import SampledSystem
from certify.engine.witness.block_search import SearchBudget
from certify.engine.witness.refutation import refutation_frontier, refute_structured
from certify.engine.witness.structured import (
    StructuredWitness,
    WitnessFormatError,
    confirm_witness,
    confirm_witness_json,
    witness_problems,
)
from certify.verdict import Verdict

PAPER = SampledSystem.paper()
# budgets decide by evaluation counts (deterministic); the seconds are only a hang guard on a loaded machine
FAST = SearchBudget(seconds=60, evaluations=40_000, restarts=2)


def mp_spectral_radius(system: SampledSystem, blocks, dps: int = 60) -> mpmath.mpf:
    """max |eig| of A_d(rho_last)^n_last ... A_d(rho_first)^n_first with mpmath (independent of flint)."""
    with mpmath.workdps(dps):
        product = mpmath.eye(3)
        for rho, n in blocks:
            A = mpmath.matrix([[mpmath.mpf(x.numerator) / x.denominator for x in row] for row in system.A_exact(rho)])
            product = (A**n) * product
        return max(abs(v) for v in mpmath.eig(product, left=False, right=False))


@pytest.fixture(scope="module")
def long_witness() -> StructuredWitness:
    # rho_L = 0.05: today's two-block grid refutes only from 57.848; the climb finds A_U^3 A_L^~2256 below it
    witness = refute_structured(PAPER, "0.05", "57.83", FAST)
    assert witness is not None
    return witness


def test_long_witness_is_below_todays_threshold_and_long(long_witness):
    assert isinstance(long_witness, SwitchingWitness)  # the existing JSON shape, extended
    assert long_witness.length > 1000
    assert long_witness.radius > 1
    assert confirm_witness(long_witness)


def test_long_witness_independent_mpmath_check(long_witness):
    assert (
        mp_spectral_radius(PAPER, long_witness.blocks)
        > mpmath.mpf(long_witness.radius.numerator) / long_witness.radius.denominator
    )


def test_short_witness_agrees_with_exact_jury():
    witness = refute_structured(PAPER, "0.1", "100.47", FAST)
    assert witness is not None and witness.length < 10
    # exact rational characteristic polynomial of the product, Jury's test on p(r z) (the existing exact engine)
    assert has_root_outside(exact_product(PAPER, witness.blocks), witness.radius)


def test_witness_json_round_trip_and_recheck_from_data_alone(long_witness):
    text = json.dumps(long_witness.to_json())
    obj = json.loads(text)
    for key in ("rho", "blocks", "length", "spectral_radius", "growth_per_step", "proved_radius_at_least"):
        assert key in obj  # SwitchingWitness keys, unchanged
    assert obj["schema"] == "certify.switching-witness/2" and obj["proof"]["precision_bits"] >= 32
    assert confirm_witness_json(obj)


@pytest.mark.parametrize("tamper", ["short U block", "short L block", "rho_U moved inside", "radius inflated"])
def test_tampered_witness_fails(long_witness, tamper):
    (lo_rho, n_lo), (hi_rho, n_hi) = sorted(long_witness.blocks)
    if tamper == "short U block":
        blocks = ((lo_rho, n_lo), (hi_rho, 1))
        w = replace(long_witness, blocks=blocks, length=n_lo + 1)
    elif tamper == "short L block":
        blocks = ((lo_rho, n_lo // 8), (hi_rho, n_hi))
        w = replace(long_witness, blocks=blocks, length=n_lo // 8 + n_hi)
    elif tamper == "rho_U moved inside":
        blocks = ((lo_rho, n_lo), (Fraction(50), n_hi))
        w = replace(long_witness, blocks=blocks)
    else:
        w = replace(long_witness, radius=Fraction(long_witness.spectral_radius) * Fraction(101, 100))
    assert not confirm_witness(w)
    # the proof agrees with the independent computation: the tampered product does not reach the claimed radius
    assert mp_spectral_radius(PAPER, w.blocks) < mpmath.mpf(w.radius.numerator) / w.radius.denominator


def test_block_outside_the_interval_is_refused(long_witness):
    w = replace(long_witness, rho=(long_witness.rho[0], Fraction(57)))
    assert witness_problems(w) and not confirm_witness(w)


def test_malformed_witness_json_names_the_field(long_witness):
    obj = long_witness.to_json()
    obj["blocks"][0][1] = "many"
    with pytest.raises(WitnessFormatError, match=r"blocks\[0\]\[1\]"):
        confirm_witness_json(obj)


def test_small_Tc_needs_products_of_a_hundred_thousand_steps():
    system = SampledSystem("10", "77", "1e-6")  # frozen limit 12 988; the two-block frontier is near 11 089
    witness = refute_structured(system, "0.1", "11100", FAST)
    assert witness is not None and witness.length > 50_000
    assert confirm_witness(witness)
    assert (
        mp_spectral_radius(system, witness.blocks, dps=50)
        > mpmath.mpf(witness.radius.numerator) / witness.radius.denominator
    )


@pytest.mark.parametrize("rho_lo", ["1e-9", "1.00000000000000000000000000001e-9"])
def test_tiny_rho_is_cheap_and_proved(rho_lo):
    # (the budget decides by evaluations; 30 s is a hang guard)
    # rho_L at the bottom of the supported range (certify.numbers.PARAMETER_MIN), short and with 39 digits:
    # exact products carry thousands of such digits, the ball proof does not see them
    start = time.perf_counter()
    witness = refute_structured(PAPER, rho_lo, "4", SearchBudget(seconds=60, evaluations=30_000, restarts=0))
    elapsed = time.perf_counter() - start
    print(f"rho_L = {rho_lo}: {elapsed:.2f} s, witness length {None if witness is None else witness.length}")
    assert elapsed < 30  # a hang guard only (the budget is 1 s)
    assert witness is not None and witness.rho[0] == Fraction(rho_lo)
    assert confirm_witness_json(json.loads(json.dumps(witness.to_json())))


def test_frozen_unstable_upper_end_is_a_one_matrix_witness():
    witness = refute_structured(PAPER, "0.1", "102", FAST)  # past the frozen limit 100.9
    assert witness is not None and confirm_witness(witness)


def test_no_witness_inside_the_certified_range():
    assert refute_structured(PAPER, "0.1", "4", FAST) is None


@pytest.mark.slow  # slow: a frontier search of witness proofs (about 4 s); each witness proof and the frontier's own test are fast
def test_frontier_brackets_the_two_block_boundary():
    result = refutation_frontier(
        PAPER,
        "0.05",
        start="57",
        stop="58",
        rel_width=1e-3,
        budget=SearchBudget(seconds=60, evaluations=20_000, restarts=0),
    )
    assert result is not None
    good, bad = result.bracket
    assert Fraction(57) <= good < bad == result.rho_hi <= Fraction(58)
    assert Fraction("57.7") < result.rho_hi < Fraction("57.848")  # below today's short-grid threshold
    assert confirm_witness(result.witness) and result.witness.rho == (Fraction("0.05"), result.rho_hi)


@settings(max_examples=4, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(lo=st.integers(100, 1000), width=st.integers(1, 5000))
def test_no_witness_is_proved_where_the_quadratic_engine_certifies(lo, width):
    rho_lo, rho_hi = Fraction(lo, 1000), Fraction(lo, 1000) + Fraction(width, 100)
    result = certify_interval(PAPER, rho_lo, rho_hi)
    if result.verdict is Verdict.CERTIFIED:
        assert (
            refute_structured(PAPER, rho_lo, rho_hi, SearchBudget(seconds=60, evaluations=15_000, restarts=1)) is None
        )
