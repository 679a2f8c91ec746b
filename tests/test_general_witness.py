"""Structured switching witnesses on any affine family (issue 19): the letters are the vertex matrices A(lo), A(hi).

Independent answers: the golden pair of tests/general_systems.py, whose two Schur vertices have a product of
spectral radius alpha^2 phi^2 > 1 (Jungers 2009), and mpmath eigenvalues at 60 digits of the product built from the
exact rationals (independent of the ball arithmetic that proves the witness).
"""

from __future__ import annotations

import json
import math
from dataclasses import replace
from fractions import Fraction as F

import mpmath
import pytest
from general_systems import ALPHA, FOUR, PHI, SIX, family, golden, rotation

from certify.engine.decide import certify_interval
from certify.engine.frozen import frozen_schur_exact
from certify.engine.witness.block_search import SearchBudget
from certify.engine.witness.refutation import refutation_frontier, refute_structured
from certify.engine.witness.structured import (
    StructuredWitness,
    WitnessFormatError,
    confirm_witness,
    confirm_witness_json,
)
from certify.verdict import Verdict

# budgets decide by evaluation counts (deterministic); the seconds are only a hang guard on a loaded machine
FAST = SearchBudget(seconds=60, evaluations=40_000, restarts=2)


def mp_radius(system, blocks, dps: int = 60) -> mpmath.mpf:
    """max |eig| of the product A(r_last)^n_last ... A(r_first)^n_first, from the exact entries, with mpmath."""
    with mpmath.workdps(dps):
        product = mpmath.eye(system.n)
        for rho, n in blocks:
            A = mpmath.matrix([[mpmath.mpf(x.numerator) / x.denominator for x in row] for row in system.A_exact(rho)])
            product = (A**n) * product
        return max(abs(v) for v in mpmath.eig(product, left=False, right=False))


@pytest.fixture(scope="module")
def four_witness() -> StructuredWitness:
    witness = refute_structured(FOUR, 0, 1, FAST)
    assert witness is not None
    return witness


def test_the_golden_pair_is_refuted_though_both_vertices_are_schur(four_witness):
    assert frozen_schur_exact(FOUR, 0) and frozen_schur_exact(FOUR, 1)  # no single matrix refutes it
    assert four_witness.radius > 1 and confirm_witness(four_witness)
    # the independent computation reaches the proved radius; the known product A(1) A(0) has alpha^2 phi^2 > 1
    assert (
        mp_radius(FOUR, four_witness.blocks)
        >= mpmath.mpf(four_witness.radius.numerator) / four_witness.radius.denominator
    )
    known = mp_radius(FOUR, ((F(0), 1), (F(1), 1)))
    assert abs(known - (float(ALPHA) * PHI) ** 2) < 1e-12  # float phi: 1e-12 is far above its rounding
    # the growth per step never exceeds the JSR of the vertex set, alpha phi (the golden block's; the rotation's is 3/4)
    assert four_witness.growth_per_step <= float(ALPHA) * PHI * (1 + 1e-9)  # 1e-9: the float estimate's rounding


def test_a_family_witness_names_its_family_and_round_trips(four_witness):
    obj = json.loads(json.dumps(four_witness.to_json()))
    assert "family" in obj and "system" not in obj
    assert obj["family"] == {"A0": FOUR.to_json()["A0"], "A1": FOUR.to_json()["A1"]}
    again = StructuredWitness.from_json(obj)
    assert again.system.A0 == FOUR.A0 and again.system.A1 == FOUR.A1 and confirm_witness(again)
    assert confirm_witness_json(obj)


@pytest.mark.parametrize("tamper", ["family entry", "block inside", "radius inflated"])
def test_a_tampered_family_witness_fails(four_witness, tamper):
    if tamper == "family entry":  # scale the golden block's A0 down: its vertices' products no longer diverge
        A0 = [list(row) for row in FOUR.A0]
        for i in (2, 3):
            for j in (2, 3):
                A0[i][j] = A0[i][j] / 2
        w = replace(four_witness, system=type(FOUR)(A0, FOUR.A1))
    elif tamper == "block inside":
        w = replace(four_witness, blocks=tuple((F(1, 2), n) for _, n in four_witness.blocks))
    else:
        w = replace(four_witness, radius=F(four_witness.spectral_radius) * F(101, 100))
    assert not confirm_witness(w)
    assert mp_radius(w.system, w.blocks) < mpmath.mpf(w.radius.numerator) / w.radius.denominator


def test_both_forms_in_one_witness_are_refused(four_witness):
    obj = four_witness.to_json()
    obj["system"] = {"k1": "10", "k2": "100", "Tc": "1e-4"}
    with pytest.raises(WitnessFormatError, match="either 'system'"):
        StructuredWitness.from_json(obj)


def test_a_malformed_family_names_the_entry(four_witness):
    obj = four_witness.to_json()
    obj["family"]["A1"][0][0] = "nan"
    with pytest.raises(WitnessFormatError, match=r"A1\[0\]\[0\]"):
        StructuredWitness.from_json(obj)


@pytest.mark.slow  # slow: a witness search on a shifted family (about 4 s); the proof step is the golden pair's, fast above
def test_a_witness_on_negative_rho():
    # the golden pair placed on [-3, -2]: the same matrices at the two ends, so the same divergent product
    shifted = family(rotation(F(1, 2), F(0)), golden(ALPHA, width=F(1), start=F(-3)))
    witness = refute_structured(shifted, -3, -2, FAST)
    assert witness is not None and witness.rho == (F(-3), F(-2)) and confirm_witness(witness)


@pytest.mark.slow  # slow: a bisection of witness searches (about 11 s); each probe's proof is the fast golden pair's
def test_the_frontier_lies_above_the_certified_reach():
    # from rho_L = 0: no witness where the quadratic kind certifies, and the proved witness holds at its rho_U
    frontier = refutation_frontier(FOUR, 0, budget=FAST)
    assert frontier is not None and confirm_witness(frontier.witness)
    assert frontier.witness.rho[1] == frontier.rho_hi
    below = F(frontier.bracket[0])
    assert certify_interval(FOUR, 0, frontier.rho_hi, refute=False).verdict is not Verdict.CERTIFIED
    assert 0 < below < frontier.rho_hi <= 1  # [0, 1] itself diverges
    assert math.isfinite(float(frontier.rho_hi))


def test_the_six_state_family_inherits_the_paper_blocks_witness():
    # the paper block refutes [0.1, 100.5] (README: witnesses from 100.46); the other blocks are Schur there
    witness = refute_structured(SIX, "0.1", "100.5", FAST)
    assert witness is not None and confirm_witness(witness)
    assert "family" in witness.to_json()
