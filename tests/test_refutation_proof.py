"""The pieces behind a refutation: ball products, the Schur-Cohn test, radius proofs, the pattern search."""

from __future__ import annotations

import math
import time
from fractions import Fraction

import numpy as np
import pytest
from _adversarial import exact_product
from _strategies import fractions
from flint import arb, fmpq, fmpq_mat
from hypothesis import given, settings
from hypothesis import strategies as st

from certify import derived
from certify.engine.system import SampledSystem
from certify.engine.witness.ball_product import block_product, shortest_decimal, working_precision
from certify.engine.witness.block_search import (
    GrowthScorer,
    Meter,
    PowerTable,
    SearchBudget,
    canonical,
    length_grid,
    lyndon_words,
    run_length,
    search_patterns,
)
from certify.engine.witness.radius_proof import prove_best_growth, prove_best_radius, prove_radius_at_least
from certify.engine.witness.schur_cohn import root_outside_unit_disc

PAPER = SampledSystem.paper()


def test_ball_product_contains_the_exact_product():
    blocks = [(Fraction("0.1"), 37), (Fraction("100.46"), 2), (Fraction("0.1"), 5)]
    exact = exact_product(PAPER, blocks)
    ball = block_product([(PAPER.A_exact(r), n) for r, n in blocks], 96)
    truth = fmpq_mat([[fmpq(x.numerator, x.denominator) for x in row] for row in exact])
    assert ball.contains(truth)


def test_ball_product_cost_does_not_grow_with_the_digits_of_rho():
    tiny = PAPER.A_exact(Fraction(1, 10**399))  # a 400-digit denominator: exact products would carry 10^8 digits
    ball = block_product([(tiny, 10**6)], 128)
    assert all(ball[i, j].is_finite() for i in range(3) for j in range(3))


@settings(max_examples=60, deadline=None)
@given(st.lists(st.integers(-30, 30), min_size=2, max_size=6))
def test_schur_cohn_agrees_with_numpy_roots(coefficients):
    if coefficients[-1] == 0:
        coefficients[-1] = 1
    with working_precision(128):
        verdict = root_outside_unit_disc([arb(c) for c in coefficients])
    roots = np.roots(coefficients[::-1])
    biggest = max(abs(roots)) if len(roots) else 0.0
    if verdict is True:
        assert biggest >= 1 - 1e-9
    elif verdict is False:
        assert biggest < 1 + 1e-9
    else:  # undecided only when a root sits (numerically) on the circle
        assert abs(biggest - 1) < 1e-6 or any(abs(abs(r) - 1) < 1e-6 for r in roots)


@settings(max_examples=40, deadline=None)
@given(st.tuples(*[fractions(-3, 3, max_denominator=20)] * 3))
def test_schur_cohn_agrees_with_exact_cubic_jury(c):
    c2, c1, c0 = c
    exact_schur = all(v > 0 for v in derived.cubic_jury(c2, c1, c0))
    with working_precision(128):
        verdict = root_outside_unit_disc([arb(fmpq(x.numerator, x.denominator)) for x in (c0, c1, c2, Fraction(1))])
    if verdict is not None:
        assert verdict is (not exact_schur)


def test_radius_proof_is_tight_and_refuses_false_claims():
    golden = [
        (((Fraction(1), Fraction(1)), (Fraction(0), Fraction(1))), 1),
        (((Fraction(1), Fraction(0)), (Fraction(1), Fraction(1))), 1),
    ]
    phi_squared = (3 + math.sqrt(5)) / 2
    proof = prove_best_radius(golden, floor=Fraction(1))
    assert proof is not None and 1 < float(proof.radius) <= 2  # a refutation claim: r in (1, 2], however large rho is
    growth = prove_best_growth(golden)
    assert growth is not None and math.sqrt(phi_squared) * (1 - 1e-8) < float(growth[0]) < math.sqrt(phi_squared)
    assert prove_radius_at_least(golden, Fraction(2618034, 1000000)) is None  # just above phi^2 = 2.6180339887...
    assert prove_radius_at_least(golden, Fraction(2618033, 1000000)) is not None


def test_shortest_decimal_lies_in_the_interval():
    for lo, hi in [
        (Fraction(1), Fraction(1)),
        (Fraction("0.0301"), Fraction("0.0309")),
        (Fraction(123456, 7), Fraction(123457, 7)),
    ]:
        q = shortest_decimal(lo, hi)
        assert lo <= q <= hi


def test_canonical_patterns():
    assert canonical(((0, 2), (1, 3), (0, 1))) == ((0, 3), (1, 3))  # cyclic: first and last blocks join
    assert canonical(((1, 2), (0, 5), (1, 2), (0, 5))) == ((0, 5), (1, 2))  # a repeated period
    assert run_length((0, 0, 1, 0)) == ((0, 2), (1, 1), (0, 1))


def test_lyndon_words_count():
    # binary Lyndon words of length 1..4: 2 + 1 + 2 + 3 (necklace counting)
    assert len(list(lyndon_words(2, 4))) == 8
    assert length_grid(30)[:12] == list(range(1, 13)) and length_grid(30)[-1] == 30


def test_power_table_agrees_with_repeated_squaring():
    A = PAPER.A(0.1)
    table = PowerTable(A)
    M, log_scale = table.power(5000)
    reference = np.linalg.matrix_power(A, 5000)
    assert np.allclose(M * math.exp(log_scale), reference, rtol=1e-8, atol=1e-12)


@pytest.mark.parametrize(
    "letters",
    [
        [PAPER.A(0.1), PAPER.A(100.47)],  # the paper's near-identity letters at the two ends of a refuted interval
        [np.array([[0.0, 1.0], [0.0, 0.0]]), np.array([[0.5, 0.2], [-0.3, 0.9]])],  # nilpotent: powers vanish
        [np.zeros((2, 2)), np.array([[2.0, 0.0], [1.0, -3.0]])],  # a zero letter: every product is -inf
        [np.array([[1e200, 0.0], [0.0, 1.0]]), np.array([[1e200, 1.0], [1.0, 1e-200]])],  # huge and tiny entries
    ],
)
def test_the_batched_two_block_row_scores_every_pattern_as_one_call_does(letters):
    """The grid's stacked row (one matmul and one eigvals call for a row) gives each pattern the score of
    :meth:`GrowthScorer._score` exactly, and counts one evaluation per new pattern."""
    lengths = [1, 2, 3, 7, 40, 1000, 123_456]
    batched = GrowthScorer(letters, Meter(SearchBudget()))
    single = GrowthScorer(letters, Meter(SearchBudget()))
    for m in lengths:
        batched.two_block_row((0, m), 1, lengths)
        for n in lengths:
            single(((0, m), (1, n)))
    assert batched.memo.keys() == single.memo.keys()
    assert all(math.isnan(v) and math.isnan(single.memo[p]) or v == single.memo[p] for p, v in batched.memo.items())
    assert batched.meter.evaluations == single.meter.evaluations == len(lengths) ** 2
    batched.two_block_row((0, 2), 1, lengths)  # every pattern already scored: nothing counted twice
    assert batched.meter.evaluations == len(lengths) ** 2
    with pytest.raises(ValueError, match="two letters"):  # (0, m)(0, n) is one block: not a row of this grid
        batched.two_block_row((0, 2), 0, lengths)


def test_scores_through_cached_prefixes_are_the_scores_from_scratch():
    """A climb's trials share the blocks before the moved one: the scorer reuses those products, and each score is
    bit for bit the one a fresh scorer (nothing cached) computes."""
    letters = [PAPER.A(0.1), PAPER.A(100.47)]
    patterns = [((0, a), (1, b), (0, c), (1, d)) for a in (1, 7, 300) for b in (1, 2) for c in (5, 6) for d in (1, 3)]
    shared = GrowthScorer(letters, Meter(SearchBudget()))
    scores = [shared._score(p) for p in patterns]
    assert shared.prefixes  # the prefixes were kept and reused
    assert scores == [GrowthScorer(letters, Meter(SearchBudget()))._score(p) for p in patterns]


def test_search_respects_its_budget():
    budget = SearchBudget(seconds=0.3, evaluations=10**9, max_block=10**8)
    start = time.perf_counter()
    found = search_patterns([PAPER.A(0.1), PAPER.A(100.0)], budget)
    assert time.perf_counter() - start < 10  # a hang guard (the budget is 0.3 s)
    assert found and all(len(c.pattern) >= 1 for c in found)


@pytest.mark.parametrize("rho_hi, growth_above_one", [("100.47", True), ("90", False)])
def test_search_ranks_the_known_two_block_optimum(rho_hi, growth_above_one):
    best = search_patterns([PAPER.A(0.1), PAPER.A(float(rho_hi))], SearchBudget(seconds=60, evaluations=20_000))[0]
    assert (best.log_growth > 0) is growth_above_one
