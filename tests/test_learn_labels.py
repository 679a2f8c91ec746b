"""Labels: (alphau) recovers 1/a exactly on exact data; the q_min screen; (weight)."""

from fractions import Fraction

import numpy as np
import pytest
from _strategies import fractions
from hypothesis import given, settings
from hypothesis import strategies as st

from certify.errors import DataError, ParameterError
from certify.learn.labels import Q_MIN, action_derived_alpha, alpha_u_function, make_labels, task_weights


def exact_expert_run(a, d, k1=Fraction(10), k2=Fraction(100), Tc=Fraction(1, 10000), steps=40):
    """The plant (x1d), (x2d) under the expert (x2r), (up), in exact rationals."""
    x1, x2, u, r = [Fraction(0)], [Fraction(0)], [], Fraction(1)
    for k in range(steps):
        if k > 0:
            x1.append(x1[-1] + Tc * (a * x2[-1] + d))
            x2.append(x2[-1] + Tc * u[-1])
        e = r - x1[-1]
        u.append(k2 * ((k1 * e - d) / a - x2[-1]))
    rows = []
    for k in range(1, steps):
        dx1 = (x1[k] - x1[k - 1]) / Tc
        q = k1 * (r - x1[k]) - dx1
        dx2 = x2[k - 1] - x2[k]
        rows.append((u[k], q, dx2))
    return rows


@pytest.mark.parametrize(
    "a,d",
    [
        (Fraction(1, 10), Fraction(0)),
        (Fraction(864, 1000), Fraction(8)),
        (Fraction(1, 2), Fraction(5)),
        (Fraction(9, 10), Fraction(-3, 7)),
    ],
)
def test_label_is_exactly_inverse_gain_on_exact_expert_data(a, d):
    f = alpha_u_function()
    rows = exact_expert_run(a, d)
    assert rows and all(q != 0 for _, q, _ in rows)  # the start-up transient keeps q away from 0
    for u, q, dx2 in rows:
        assert f(u, Fraction(100), q, dx2) == 1 / a


@settings(max_examples=60, deadline=None)
@given(
    a=fractions(min_value=Fraction(1, 10), max_value=Fraction(9, 10), max_denominator=1000),
    d=fractions(min_value=-8, max_value=8, max_denominator=100),
    e=fractions(min_value=-2, max_value=2, max_denominator=10**6),
    x2prev=fractions(min_value=-100, max_value=100, max_denominator=10**6),
    x2=fractions(min_value=-100, max_value=100, max_denominator=10**6),
)
def test_label_identity_on_arbitrary_exact_states(a, d, e, x2prev, x2):
    # any state: dx1 from (dxid), the expert's action from (up); then (alphau) = 1/a whenever q != 0
    k1, k2 = Fraction(10), Fraction(100)
    dx1 = a * x2prev + d
    q = k1 * e - dx1
    u = k2 * ((k1 * e - d) / a - x2)
    if q == 0:
        return
    assert alpha_u_function()(u, k2, q, x2prev - x2) == 1 / a


def test_float_labels_match_where_q_is_well_conditioned():
    a = Fraction(3, 10)
    rows = exact_expert_run(a, Fraction(2), steps=200)
    u, q, dx2 = (np.array([float(r[i]) for r in rows]) for i in range(3))
    alpha, valid = action_derived_alpha(u, q, dx2, 100.0)
    assert valid.all()
    # float64 inputs rounded once: relative error ~1e-16 / |q| * |u/k2|, far below 1e-9
    assert np.max(np.abs(alpha * 0.3 - 1)) < 1e-9


def test_q_min_screen_and_saturation_remove_samples():
    q = np.array([0.0, Q_MIN / 2, -Q_MIN, 1.0, 2.0])
    u = np.full(5, 100.0)
    alpha, valid = action_derived_alpha(u, q, np.zeros(5), 100.0, saturated=np.array([0, 0, 0, 0, 1], bool))
    # |q| = q_min exactly passes, its quotient is negative (1/-q_min) so it is screened as non-positive
    assert valid.tolist() == [False, False, False, True, False]
    assert np.isnan(alpha[[0, 1, 2, 4]]).all() and alpha[3] == 1.0


def test_weights_follow_weight_formula_and_have_mean_one():
    q = np.array([0.0, 0.5, 1.0, 3.0, -0.25])
    valid = np.array([False, True, True, True, True])
    w = task_weights(q, valid, c0=0.1, q_cap=1.0)
    raw = 0.1 + np.minimum(np.abs(q[valid]), 1.0) ** 2
    assert w[0] == 0
    assert np.mean(w[valid]) == pytest.approx(1.0, rel=1e-12)  # normalisation, up to float rounding
    np.testing.assert_allclose(w[valid] / w[valid][0], raw / raw[0], rtol=1e-12)


def test_uniform_label_is_privileged_inverse_gain():
    a = np.array([0.1, 0.5, 0.9])
    lab = make_labels("uniform", u_p=np.zeros(3), q=np.zeros(3), dx2=np.zeros(3), a=a, k2=100.0)
    np.testing.assert_array_equal(lab.alpha, 1 / a)
    assert lab.weight.tolist() == [1.0, 1.0, 1.0]


def test_bad_label_inputs():
    with pytest.raises(ParameterError, match="label kind"):
        make_labels("nope", u_p=[1.0], q=[1.0], dx2=[0.0], a=[1.0], k2=100.0)
    with pytest.raises(DataError, match="q_min"):
        make_labels("task-weighted", u_p=[1.0], q=[0.0], dx2=[0.0], a=[1.0], k2=100.0)
    with pytest.raises(ParameterError, match="q_min"):
        action_derived_alpha([1.0], [1.0], [0.0], 100.0, q_min=0.0)


@settings(max_examples=60, deadline=None)
@given(
    a=fractions(min_value=Fraction(1, 10), max_value=Fraction(1, 9), max_denominator=10**4)
    | fractions(min_value=Fraction(1, 10), max_value=Fraction(9, 10), max_denominator=1000),
    d=fractions(min_value=0, max_value=8, max_denominator=100),
    Tc=st.sampled_from([Fraction(1, 10**6), Fraction(1, 10**5), Fraction(1, 10**4), Fraction(1, 100)]),
    x1prev=fractions(min_value=-2, max_value=2, max_denominator=10**6),
    x2prev=fractions(min_value=-100, max_value=100, max_denominator=10**6),
    u_prev=fractions(min_value=-12000, max_value=12000, max_denominator=10**3),
)
def test_label_identity_through_the_sampled_timing(a, d, Tc, x1prev, x2prev, u_prev):
    # one step of (x1d), (x2d) with Tc down to 1e-6, then the measured backward difference (dxid)
    k1, k2, r = Fraction(10), Fraction(100), Fraction(1)
    x1 = x1prev + Tc * (a * x2prev + d)
    x2 = x2prev + Tc * u_prev
    dx1 = (x1 - x1prev) / Tc
    q = k1 * (r - x1) - dx1
    u = k2 * ((k1 * (r - x1) - d) / a - x2)
    if q == 0:
        return
    assert alpha_u_function()(u, k2, q, x2prev - x2) == 1 / a
