"""Falsification of the regional certificate in the batched simulator (certify.sim.falsify) and the
alphahat-sequence controller it needs (certify.sim.estimators.SequenceEstimator)."""

from __future__ import annotations

import numpy as np
import pytest

from certify.engine.region import lmi as region_lmi
from certify.engine.region.domain import Domain
from certify.engine.system import SampledSystem
from certify.errors import ParameterError
from certify.sim import falsify
from certify.sim.cases import constant_case
from certify.sim.controllers import CallablePolicy, GreedyClip, Student, alpha_sequence_student
from certify.sim.engine import PlantConfig, compiled_level, simulate
from certify.sim.estimators import ConstantEstimator, SequenceEstimator
from certify.sim.reference import reference_run
from certify.sim.schedules import held_values

PAPER = SampledSystem.paper()
TIGHT = Domain.of(("1/10", "9/10"), ("0", "8"), ("10/9", "10"), "12000")


@pytest.fixture(scope="module")
def cert():
    result = region_lmi.solve_region(PAPER, TIGHT, "balanced", dwell_budget=(8, 0))
    assert result.valid
    return result.certificate


# --------------------------------------------------------------------------- the sequence controller
@pytest.mark.parametrize(
    "alpha, message", [([], "non-empty"), ([1.0, -1.0], "> 0"), ([1.0, np.nan], "finite"), ([[1.0]], "1-D")]
)
def test_sequence_estimator_rejects_bad_sequences(alpha, message):
    with pytest.raises(ParameterError, match=message):
        SequenceEstimator(alpha)


def test_adversarial_sequences_stay_at_the_clip_ends():
    bang = SequenceEstimator.bang_bang(0.5, 12.0, 12, 3)
    assert bang.alpha.tolist() == [12.0] * 3 + [0.5] * 3 + [12.0] * 3 + [0.5] * 3
    shifted = SequenceEstimator.bang_bang(0.5, 12.0, 6, 3, phase=3, prefix=[2.0])
    assert shifted.alpha.tolist() == [2.0] + [0.5] * 3 + [12.0] * 3
    rnd = SequenceEstimator.random_switching(0.5, 12.0, 1000, seed=4, p_switch=0.5)
    assert set(rnd.alpha.tolist()) == {0.5, 12.0}
    switches = np.count_nonzero(np.diff(rnd.alpha))
    assert 400 < switches < 600  # p = 0.5 per sample
    assert alpha_sequence_student([1.0, 2.0]).label == "student-sequence"
    with pytest.raises(ParameterError, match="period"):
        SequenceEstimator.bang_bang(0.5, 12.0, 10, 0)


def test_engine_applies_the_sequence_like_the_reference_loop():
    case = constant_case("step", 0.3, 1.5, 0.05, window=(0.0, 0.05), r=0.4)
    seqs = [
        SequenceEstimator.bang_bang(0.8, 12.0, 501, 7),
        SequenceEstimator.random_switching(0.8, 12.0, 300, 3),
        SequenceEstimator(np.full(5, 2.0)),
    ]  # shorter than the run: held at its last value
    controllers = [Student(s) for s in seqs] + [Student(ConstantEstimator(2.0))]
    result = simulate([case], controllers, PlantConfig())
    for ctrl, metrics in zip(controllers, result.metrics):
        ref = reference_run(case, ctrl)
        assert metrics.max_abs_u == pytest.approx(ref["max_abs_u"], rel=1e-12)
        assert metrics.rmse_e1 == pytest.approx(ref["rmse_e1"], rel=1e-12)
    # a held constant sequence is the constant estimator
    assert result.metrics[2].rmse_e1 == result.metrics[3].rmse_e1


@pytest.mark.parametrize(
    "prefix",
    # slow: the settling prefix (about 4 s, the Python callbacks per sample); prefix 0 compares every choice fast
    [0, pytest.param(40, marks=pytest.mark.slow)],
)
def test_compiled_greedy_adversaries_equal_the_python_callbacks(cert, prefix):
    # GreedyClip runs in the engine's loop; GreedyAdversary is the per-sample Python policy it replaced: the same
    # choice at every sample gives the same trajectory, so the same metrics (an a-step case: a changes mid-run, so
    # greedy-V must read the held a_{k+1}; prefix: a settling phase at alpha = 1 before the adversary acts)
    case = falsify.a_step_case(0.3, 0.5, 4.0)
    config = falsify.plant_config(cert)
    n = int(round(case.horizon / config.Tc)) + 1
    a_held, d_held = held_values(case.a, n, config.Tc), held_values(case.d, n, config.Tc)
    compiled = [
        GreedyClip(cert.domain.clip, None, prefix, 1.0, "greedy-u"),
        GreedyClip(cert.domain.clip, cert.P_float(), prefix, 1.0, "greedy-V"),
    ]
    python = [
        CallablePolicy(falsify.GreedyAdversary(cert, a_held, d_held, v, prefix, 1.0), inputs="history")
        for v in (False, True)
    ]
    fast = simulate([case], compiled, config, record=True).records
    slow = simulate([case], python, config, record=True).records
    u_fast, u_slow = fast[:, :, 2], slow[:, :, 2]
    assert np.array_equal(u_fast, u_slow)  # identical sample by sample: the same law, the same choice
    assert not np.array_equal(u_fast[0], u_fast[1])  # the two adversaries differ, so each choice is tested
    assert np.isin(fast[:, prefix:, 5], [float(x) for x in cert.domain.clip]).all()  # it records the end it chose


@pytest.fixture(scope="module")
def convex_cert():
    """The convex regional certificate of the paper's clip (a degree-6 sos-convex norm: its V is a polynomial)."""
    from certify.engine.convex.region_solve import solve_convex_region

    domain = Domain.of(("1/10", "9/10"), ("0", "8"), ("1/2", "12"), "12000")
    result = solve_convex_region(PAPER, domain, degree=6, objective="reference_step")
    assert result.valid, result.status
    return result.certificate


def test_compiled_polynomial_greedy_v_equals_the_python_callback(convex_cert):
    """greedy-V of a convex certificate runs in the engine's loop with the polynomial V(T xi): sample by sample the
    same choice as the Python policy that evaluates the certificate's lyapunov_float (an a-step at 0.05 s, d = 4)."""
    from certify.sim.cases import Case
    from certify.sim.schedules import Constant, Step

    case = Case("a-step", Step(0.05, 0.5, 0.8), Constant(4.0), 0.3, window=(0.05, 0.3), r=0.0)
    config = falsify.plant_config(convex_cert)
    n = int(round(case.horizon / config.Tc)) + 1
    a_held, d_held = held_values(case.a, n, config.Tc), held_values(case.d, n, config.Tc)
    clip = convex_cert.domain.clip
    compiled = [
        GreedyClip(clip, None, 0, 1.0, "greedy-V", level=convex_cert.float_lyapunov),
        GreedyClip(clip, None, 0, 1.0, "greedy-u"),
    ]
    python = CallablePolicy(falsify.GreedyAdversary(convex_cert, a_held, d_held, True, 0, 1.0), inputs="history")
    fast = simulate([case], compiled, config, record=True).records
    slow = simulate([case], [python], config, record=True).records
    assert np.array_equal(fast[0, :, 2], slow[0, :, 2])  # the same u at every sample
    assert not np.array_equal(fast[0, :, 5], fast[1, :, 5])  # greedy-V chooses otherwise than greedy-u
    chosen = fast[0, :, 5]
    assert (chosen == float(clip[0])).any() and (chosen == float(clip[1])).any()  # both ends are taken
    # and the compiled V is the certificate's float V, bit for bit, at states of every size
    rng = np.random.default_rng(5)
    states = rng.normal(size=(3, 40)) * np.array([[1.0], [10.0], [10.0]]) * rng.uniform(0.01, 10, 40)
    assert np.array_equal(compiled_level(compiled[0], states), convex_cert.lyapunov_float(states))


@pytest.mark.parametrize(
    "level, message",
    [
        ((np.eye(2), [[2, 0, 0]], [1.0]), "3x3"),
        ((np.eye(3), [[2, 0, 0]], [np.inf]), "finite numbers"),
        ((np.eye(3), [[2, 0]], [1.0]), "exponents"),
        ((np.eye(3), [[9, 0, 0]], [1.0]), "exponents"),
        ((np.eye(3), [[2.0, 0, 0]], [1.0]), "exponents"),
        ((np.eye(3), np.zeros((46, 3), int), np.ones(46)), "1 to 45"),
        ("V", "level must be"),
    ],
)
def test_greedy_clip_rejects_a_bad_polynomial_level(level, message):
    with pytest.raises(ParameterError, match=message):
        GreedyClip((0.5, 12.0), level=level)
    with pytest.raises(ParameterError, match="not both"):
        GreedyClip((0.5, 12.0), np.eye(3), level=(np.eye(3), [[2, 0, 0]], [1.0]))


def test_greedy_clip_rejects_bad_parameters():
    with pytest.raises(ParameterError, match="clip"):
        GreedyClip((2.0, 1.0))
    with pytest.raises(ParameterError, match="3x3"):
        GreedyClip((1.0, 2.0), np.eye(2))
    with pytest.raises(ParameterError, match="start"):
        GreedyClip((1.0, 2.0), None, -1)


# --------------------------------------------------------------------------- the claims under attack
def test_reference_step_at_99_percent_never_saturates(cert):
    b = float(cert.claims.reference_step)
    trial = falsify._trial(
        "reference step", 0.99 * b, b, 0.1, cert, falsify.reference_step_case(0.99 * b, 0.1), greedy=True
    )
    assert trial.runs == len(falsify.open_loop_adversaries(TIGHT.clip, 10)) + 2
    assert not trial.broken and trial.max_u_ratio < 1


def test_the_saturation_detector_fires_above_the_first_sample_limit(cert):
    # u_0 = k2 k1 alpha_U r: with r 5% above u_max/(k2 k1 alpha_U) the constant-high adversary saturates
    r = 1.05 * float(TIGHT.u_max) / (100 * 10 * float(TIGHT.clip[1]))
    trial = falsify._trial("reference step", r, r, 0.1, cert, falsify.reference_step_case(r, 0.1), greedy=False)
    assert trial.saturated > 0 and trial.broken


def test_d_step_at_99_percent_never_saturates(cert):
    J = float(cert.claims.d_step)
    for sign in (1.0, -1.0):
        trial = falsify._trial(
            "d-step", sign * 0.99 * J, J, 0.9, cert, falsify.d_step_case(sign * 0.99 * J, 0.9), greedy=False
        )
        assert not trial.broken and trial.max_u_ratio > 0.9  # the jump bound is nearly tight


def test_conservatism_bisection_on_a_synthetic_trial():
    def make(size):
        saturated = int(size > 1.5)
        return falsify.Trial("x", size, 1.0, 0.1, 1, saturated, 0, size / 1.5, "synthetic")

    result = falsify.conservatism_of("x", 1.0, make)
    assert result.saturating == pytest.approx(1.5, rel=2e-3) and result.saturating > 1.5
    assert result.ratio == pytest.approx(1.5, rel=2e-3)
    assert (
        falsify.conservatism_of("x", 1.0, lambda s: falsify.Trial("x", s, 1.0, 0.1, 1, 0, 0, 0.5, ""), cap=2).saturating
        is None
    )


def test_square_wave_schedule():
    wave = falsify.SquareWave(1.0, 0.5, 0.0, 3.0)
    assert wave.sample(np.array([0.0, 0.99, 1.0, 1.49, 1.5, 2.0])).tolist() == [0.0, 0.0, 3.0, 3.0, 0.0, 3.0]


def test_every_claim_survives_falsification(cert):
    """The open-loop campaign (the greedy adversaries are exercised above): no trial at 0.99 of a bound
    saturates or diverges, and every smallest saturating size is above its bound."""
    summary = falsify.falsify(cert, greedy=False, ratios=True)
    assert not summary.broken, [t.to_json() for t in summary.broken]
    claims = {t.claim for t in summary.trials}
    assert {"reference step", "d-step", "a-step (worst rest x2)", "dwell"} <= claims
    for c in summary.conservatism:
        assert c.ratio is None or c.ratio >= 1, c.to_json()
