"""Adversarial data for switching witnesses: "refuted: an endpoint switching product with spectral radius > 1
(proved in ball arithmetic)".

certify has one refutation path for switching (certify.engine.witness): a float search ranks candidate products,
and only the ball-arithmetic proof (the exact rational A_d(rho_i) as balls, the product by repeated squaring,
Schur-Cohn on charpoly(r z) with every comparison certain) turns one into a printed refutation.  The yardstick
here is written in the tests (tests/_adversarial.py: A_d typed from the paper, exact Fraction products, mpmath at
60 digits), so a mutant of the proof cannot also corrupt what it is measured with.  The constructions:

* float radius > 1 while the exact radius is < 1: A_d at Tc = 1e-7 one ulp below its frozen limit, and a stable
  product whose radius a float routine might report wrongly (a claimed radius is a claim, not a fact);
* the reverse, exact radius > 1 while float <= 1: the paper's A_d one ulp above 100.9;
* a genuine witness, with the product order checked by hand (A_hi^m A_lo^n is not A_lo^n A_hi^m);
* the frontiers (smallest refuted rho_U, largest refuted rho_L) report the end their witness proves, and a spent
  command budget stops them before they claim anything.
"""

import math
from dataclasses import replace
from fractions import Fraction

import mpmath
import numpy as np
import pytest
from _adversarial import exact_product, mm, power, radius60

from certify.engine.budget import Budget
from certify.engine.frozen import has_root_outside, spectral_radius
from certify.engine.switching import RefutationThreshold, SwitchingWitness
from certify.engine.system import SampledSystem
from certify.engine.witness.ball_product import block_product, lower_end, upper_end
from certify.engine.witness.block_search import SearchBudget
from certify.engine.witness.radius_proof import prove_radius_at_least
from certify.engine.witness.refutation import WHERE, refutation_frontier, refutation_frontier_lower, refute_structured
from certify.engine.witness.structured import StructuredWitness, confirm_witness
from certify.numbers import format_exact

F = Fraction
PAPER = SampledSystem.paper()
TC7 = SampledSystem("10", "100", "1e-7")
COARSE = SampledSystem("10", "100", "1e-2")  # short blocks: fast frontiers
QUICK = SearchBudget(seconds=2.0)


def _claim(system, rho, blocks, radius) -> StructuredWitness:
    """A witness object that claims ``radius`` for the product of ``blocks`` (as a forged file would)."""
    return StructuredWitness(
        rho=rho,
        blocks=tuple(blocks),
        length=sum(n for _, n in blocks),
        spectral_radius=math.nan,
        growth_per_step=math.nan,
        radius=F(radius),
        system=system,
        precision_bits=128,
    )


def test_float_radius_above_one_exact_below_is_not_a_witness():
    rho = F(100000.9)  # the float nearest 100000.9: exactly below the frozen limit 1000009/10
    assert spectral_radius(TC7, float(rho)) > 1, "premise: float64 says A_d is unstable"
    assert radius60(TC7.A_exact(rho)) < 1
    for claim in ("1.0000000000000001", "1.01", "2"):
        assert prove_radius_at_least([(TC7.A_exact(rho), 1)], F(claim)) is None
        assert not confirm_witness(_claim(TC7, (F(1, 10), rho), [(rho, 1)], claim))
    assert not has_root_outside(TC7.A_exact(rho), F(1))  # the exact Jury test agrees


def test_a_claimed_radius_is_a_claim_the_ball_proof_must_prove():
    # A(4)^2 A(1/10)^3 of the paper: exact radius < 1 (the interval [0.1, 4] is certified); a claimed 1.01 (a wrong
    # eigen-solve, a forged file) proves nothing, and neither does a claim of r <= 1
    blocks = [(F(1, 10), 3), (F(4), 2)]
    assert radius60(exact_product(PAPER, blocks)) < 1
    exact = [(PAPER.A_exact(r), n) for r, n in blocks]
    for claim in ("1.01", "1.0001", "2"):
        assert prove_radius_at_least(exact, F(claim)) is None
        assert not confirm_witness(_claim(PAPER, (F(1, 10), F(4)), blocks, claim))
    for claim in ("1", "0.99"):
        assert not confirm_witness(_claim(PAPER, (F(1, 10), F(4)), blocks, claim))  # r must be > 1
    assert refute_structured(PAPER, "0.1", "4", QUICK) is None


def test_exact_radius_above_one_with_float_radius_below_one_is_proved_by_the_balls():
    rho = F(math.nextafter(100.9, math.inf))  # exactly above the frozen limit 1009/10
    assert spectral_radius(PAPER, float(rho)) < 1, "premise: float64 says A_d is stable"
    A = PAPER.A_exact(rho)
    assert has_root_outside(A, F(1))  # the exact test sees the root outside the open disc
    top = radius60(A)
    r = F(1) + (F(mpmath.nstr(top - 1, 30)) / 2)  # a rational strictly between 1 and the true radius
    assert 1 < r < F(mpmath.nstr(top, 40))
    assert prove_radius_at_least([(A, 1)], r) is not None  # the balls resolve a gap of 1e-16 (precision doubles)
    assert prove_radius_at_least([(A, 1)], 2 * r - 1 + F(1, 10**12)) is None  # and refuse a radius above the truth


def test_a_genuine_witness_is_proved_and_rechecked_independently():
    rho = (F(1, 10), F(1008, 10))  # frozen-stable at both ends; switching between them diverges
    w = refute_structured(PAPER, *rho, QUICK)
    assert isinstance(w, SwitchingWitness) and w.rho == rho and w.radius > 1
    assert all(r in rho for r, _ in w.blocks) and w.length == sum(n for _, n in w.blocks)
    product = exact_product(PAPER, w.blocks)
    if w.length <= 5000:  # the exact yardstick, written in the tests
        assert has_root_outside(product, w.radius)
    assert radius60(product) >= mpmath.mpf(w.radius.numerator) / w.radius.denominator
    assert confirm_witness(w)
    doc = w.to_json()
    assert F(doc["proved_radius_at_least"]) == w.radius and doc["rho"] == ["1/10", "504/5"]
    assert doc["blocks"] == [[format_exact(r), n] for r, n in w.blocks] and doc["length"] == w.length


def test_ball_product_order_and_powers_by_hand():
    a, b = PAPER.A_exact("1/10"), PAPER.A_exact("4")
    # blocks are applied first block first: [(a, 2), (b, 3)] is A(4)^3 A(0.1)^2
    expected = mm(power(b, 3), power(a, 2))
    other = mm(power(a, 2), power(b, 3))
    assert expected != other  # the order matters for these matrices
    ball = block_product([(a, 2), (b, 3)], 128)
    for i in range(3):
        for j in range(3):
            assert lower_end(ball[i, j]) <= expected[i][j] <= upper_end(ball[i, j])
    assert any(not lower_end(ball[i, j]) <= other[i][j] <= upper_end(ball[i, j]) for i in range(3) for j in range(3))
    seven = block_product([(a, 7)], 128)
    assert all(
        lower_end(seven[i, j]) <= power(a, 7)[i][j] <= upper_end(seven[i, j]) for i in range(3) for j in range(3)
    )


def test_a_witness_whose_blocks_were_swapped_is_not_rechecked_as_valid():
    """A(100.8)^2 A(0.1) diverges; its blocks read in the other order are the same cycle (same spectrum), but a
    block outside the interval, a longer product or a radius above the truth must fail the re-check."""
    w = refute_structured(PAPER, "0.1", "100.8", QUICK)
    assert w is not None and confirm_witness(w)
    assert not confirm_witness(replace(w, blocks=((F(2000), 1),) + w.blocks[1:]))  # outside the interval
    assert not confirm_witness(replace(w, blocks=w.blocks[:-1] + ((F(2000), w.blocks[-1][1]),)))  # the last, too
    assert not confirm_witness(replace(w, length=w.length + 1))  # the length must be the blocks' sum
    assert not confirm_witness(replace(w, radius=2 * w.radius))  # above the true radius


def test_refutation_frontier_reports_the_end_its_witness_proves():
    t = refutation_frontier(PAPER, "0.1", "100", stop="100.8", rel_width=1e-2, budget=QUICK)
    assert isinstance(t, RefutationThreshold) and t.witness.rho == (F(1, 10), t.rho_hi) and t.bracket[1] == t.rho_hi
    assert F(100) <= t.bracket[0] < t.rho_hi <= F(1008, 10)
    assert radius60(exact_product(PAPER, t.witness.blocks)) > 1 and confirm_witness(t.witness)
    doc = t.to_json()
    assert doc["rho_U"] == format_exact(t.rho_hi) and doc["bracket"] == [format_exact(b) for b in t.bracket]
    assert doc["rho_L"] == "1/10" and doc["witness"] == t.witness.to_json()
    assert refutation_frontier(PAPER, "0.1", "100.8", stop="100.5", budget=QUICK) is None  # stop below start
    assert refutation_frontier(PAPER, "0.1", "3", stop="4", budget=QUICK) is None  # no witness at stop


def test_refutation_frontier_lower_reports_the_end_its_witness_proves():
    # Tc = 1e-2 (short blocks, fast): for rho_U = 1.5 the largest rho_L with a proved witness on [rho_L, 1.5],
    # searched in [0.1, 1.0); the reported rho_L is the witness's own lower end
    t = refutation_frontier_lower(COARSE, "1.5", "1.0", "0.1", rel_width=0.1, budget=QUICK)
    assert t is not None and t.rho_hi == F(3, 2) and t.witness.rho == (t.rho_lo, F(3, 2))
    assert t.bracket[1] == t.rho_lo and F(1, 10) <= t.rho_lo < t.bracket[0] <= 1
    assert t.bracket[0] / t.rho_lo <= F(11, 10) * (1 + F(1, 10**6))  # geometric bracket of the requested width
    assert t.witness.radius > 1 and radius60(exact_product(COARSE, t.witness.blocks)) > 1 and t.iterations >= 1
    assert refutation_frontier_lower(COARSE, "1.5", "0.1", "1.0", budget=QUICK) is None  # stop above start
    assert refutation_frontier_lower(COARSE, "1.5", "1.6", "0.1", budget=QUICK) is None  # start above rho_hi
    assert refutation_frontier_lower(COARSE, "1.5", "1.0", "1.0", budget=QUICK) is None  # start == stop
    assert refutation_frontier_lower(COARSE, "0.5", "0.45", "0.4", budget=QUICK) is None  # [0.4, 0.5]: no witness
    wide = refutation_frontier_lower(COARSE, "1.5", "1.0", "0.1", rel_width=100, budget=QUICK)
    assert wide.witness.rho == (F(1, 10), F(3, 2)) and wide.rho_lo == F(1, 10)  # no bisection step: the stop's


@pytest.mark.parametrize(
    "search",
    [
        # slow: the two frontier searches run to their witness once unlimited (5-7 s each); the same budget
        # check of the witness search is in the fast tier through "one interval"
        pytest.param(
            lambda: refutation_frontier(PAPER, "0.1", "100", stop="100.8", budget=QUICK), marks=pytest.mark.slow
        ),
        pytest.param(
            lambda: refutation_frontier_lower(COARSE, "1.5", "1.0", "0.1", budget=QUICK), marks=pytest.mark.slow
        ),
        lambda: refute_structured(PAPER, "0.1", "100.8", QUICK),
    ],
    ids=["upper", "lower", "one interval"],
)
def test_a_spent_command_budget_stops_the_witness_search_before_it_claims_anything(search):
    # at these stops a witness exists (see the tests above), so only the spent budget can make the search give up;
    # a search that ignored the command's budget would report the stop's witness
    budget = Budget(0)
    with budget.bounding():
        assert search() is None
    assert budget.spent_in == WHERE
    with Budget.unlimited().bounding():
        assert search() is not None


def test_the_witness_json_keys_are_pinned():
    w = refute_structured(PAPER, "0.1", "100.8", QUICK)
    keys = {"rho", "blocks", "length", "spectral_radius", "growth_per_step", "proved_radius_at_least"}
    assert keys <= set(w.to_json()) and set(SwitchingWitness.to_json(w)) == keys
    numeric = np.eye(3)
    for r, n in w.blocks:
        numeric = np.linalg.matrix_power(PAPER.A(float(r)), n) @ numeric
    assert max(abs(np.linalg.eigvals(numeric))) > 1  # floats agree here (far from 1)
