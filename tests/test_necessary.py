"""Frozen-rho Jury interval (closed form vs eigenvalues) and proved switching witnesses."""

import math
from fractions import Fraction

import mpmath
import numpy as np
import sympy as sp
from _adversarial import exact_product, radius60
from _strategies import fractions
from certify.derivations import get
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from certify.engine.frozen import frozen_interval, frozen_schur_exact, has_root_outside, spectral_radius
from certify.engine.system import SampledSystem
from certify.engine.witness.block_search import SearchBudget
from certify.engine.witness.radius_proof import prove_radius_at_least
from certify.engine.witness.refutation import refute_structured

F = Fraction

gains = fractions(min_value=F(1, 10), max_value=500, max_denominator=100)
periods = st.sampled_from([F(1, 10**6), F(1, 10**5), F(1, 10**4), F(1, 10**3), F(1, 100)]) | fractions(
    min_value=F(1, 10**6), max_value=F(1, 100), max_denominator=10**6
)
rhos = fractions(min_value=F(1, 1000), max_value=20000, max_denominator=1000)


def test_derivations_hold():
    assert get("charpoly").holds()
    assert get("jury").holds()


def test_charpoly_matches_numeric_eigenvalues():
    s = SampledSystem("10", "100", "1e-4")
    z = sp.Symbol("z")
    from certify.derivations.symbols import Tc, k1, k2, rho

    p = get("charpoly").result.subs({k1: 10, k2: 100, Tc: sp.Rational(1, 10000), rho: sp.Rational(37, 10)})
    numeric = np.sort_complex(np.linalg.eigvals(s.A(3.7)))
    symbolic = np.sort_complex(np.array([complex(r) for r in sp.Poly(p, z).nroots(n=30)]))
    np.testing.assert_allclose(numeric, symbolic, atol=1e-12)  # float eig of a 3x3 with O(1) entries


def test_paper_frozen_limit_closed_form():
    s = SampledSystem.paper()
    fi = frozen_interval(s)
    # 1 + (1 - Tc k1)/(Tc k2) = 1 + 0.999/0.01 = 100.9, from the factor Tc k1 + Tc k2 rho - Tc k2 - 1 of the last Jury condition
    assert fi.pieces == (("0", "1009/10"),)
    assert frozen_schur_exact(s, "100.89999") and not frozen_schur_exact(s, "1009/10")
    assert spectral_radius(s, 100.9 - 1e-6) < 1 < spectral_radius(s, 100.9 + 1e-6)


@settings(max_examples=60, deadline=None)
@given(gains, gains, periods, rhos)
def test_exact_jury_agrees_with_eigenvalues(k1, k2, Tc, rho):
    s = SampledSystem(k1, k2, Tc)
    radius = spectral_radius(s, float(rho))
    assume(abs(radius - 1) > 1e-9)  # float eigenvalues cannot decide within ~1e-12 of the circle
    assert frozen_schur_exact(s, rho) == (radius < 1)


@settings(max_examples=15, deadline=None)
@given(gains, gains, periods)
def test_frozen_pieces_agree_with_pointwise_test(k1, k2, Tc):
    s = SampledSystem(k1, k2, Tc)
    fi = frozen_interval(s)
    for lo, hi in fi.pieces_float:
        for x in (lo + (min(hi, lo + 1e3) - lo) * f for f in (0.01, 0.5, 0.99)):
            assert frozen_schur_exact(s, repr(x))
    # just past the end of the first piece the frozen matrix is unstable
    if fi.upper_float is not None and math.isfinite(fi.upper_float) and len(fi.pieces) == 1:
        assert not frozen_schur_exact(s, repr(fi.upper_float * (1 + 1e-6)))


def test_has_root_outside_hand_cases():
    two = ((F(2), 0, 0), (0, F(0), 0), (0, 0, F(0)))
    half = ((F(1, 2), 0, 0), (0, F(1, 2), 0), (0, 0, F(1, 2)))
    rotation = ((F(0), F(-11, 10), 0), (F(11, 10), F(0), 0), (0, 0, F(0)))  # |eig| = 1.1, complex pair
    assert has_root_outside(two, F(3, 2)) and not has_root_outside(two, F(5, 2))
    assert not has_root_outside(half, F(1))
    assert has_root_outside(rotation, F(109, 100)) and not has_root_outside(rotation, F(111, 100))


def test_switching_witness_beyond_the_certified_range_is_proved():
    s = SampledSystem.paper()
    w = refute_structured(s, "0.1", "100.8")
    assert w is not None and w.radius > 1
    if w.length <= 5000:  # the exact yardstick of the tests (A_d typed from the paper)
        assert has_root_outside(exact_product(s, w.blocks), w.radius)
    numeric = np.eye(3)
    for r, n in w.blocks:
        numeric = np.linalg.matrix_power(s.A(float(r)), n) @ numeric
    assert max(abs(np.linalg.eigvals(numeric))) > 1
    # both endpoints are frozen-stable: the instability comes from switching alone
    assert frozen_schur_exact(s, "0.1") and frozen_schur_exact(s, "100.8")


def test_no_witness_is_invented_inside_the_certified_interval():
    s = SampledSystem.paper()
    assert refute_structured(s, "0.1", "4", SearchBudget(seconds=2.0)) is None
    # a product whose true radius is below 1 is never proved above 1, whatever a float says
    blocks = [(s.A_exact(F(1, 10)), 3), (s.A_exact(F(4)), 2)]
    assert prove_radius_at_least(blocks, F(1)) is None and prove_radius_at_least(blocks, F("1.0001")) is None


def test_long_block_witness_for_a_small_lower_end():
    # the slow e-mode of A(0.01) needs blocks of thousands of samples: A(4)^m A(0.01)^n with n ~ 4000
    s = SampledSystem.paper()
    w = refute_structured(s, "0.01", "4")
    assert w is not None and w.length > 1000 and w.radius > 1
    assert radius60(exact_product(s, w.blocks)) >= mpmath.mpf(w.radius.numerator) / w.radius.denominator


@settings(max_examples=15, deadline=None)
@given(gains, gains, periods, st.sampled_from([-1e-3, -1e-6, 1e-6, 1e-3]) | st.floats(-0.01, 0.01))
def test_exact_jury_agrees_with_eigenvalues_near_the_frozen_limit(k1, k2, Tc, offset):
    # uniform rho almost never lands near the Schur boundary, where a wrong sign in a Jury condition would show
    s = SampledSystem(k1, k2, Tc)
    upper = frozen_interval(s).upper_float
    assume(upper is not None and math.isfinite(upper))
    rho = F(repr(upper * (1 + offset)))
    radius = spectral_radius(s, float(rho))
    assume(abs(radius - 1) > 1e-9)  # float eigenvalues cannot decide within ~1e-12 of the circle
    assert frozen_schur_exact(s, rho) == (radius < 1)
