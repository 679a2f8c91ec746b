"""Verdicts and searches with polynomial certificates: the paper's box, the quadratic class is never lost,
no "certified" where a switching witness is proved, and only an exact check gives "certified"."""

from fractions import Fraction
from functools import cache

import pytest
from hypothesis import HealthCheck, event, example, given, settings
from hypothesis import strategies as st

import certify.engine.sos.search as sos_search
from certify.engine.decide import certify_interval
from certify.engine.interval import max_upper
from certify.engine.sos.candidate import SosAttempt, lifted_certificate
from certify.engine.sos.check import check_polynomial_certificate
from certify.engine.sos.search import SosResult, certify_switching_sos, max_upper_sos
from certify.engine.system import SampledSystem
from certify.engine.witness.refutation import refute_structured
from certify.verdict import Verdict

F = Fraction
PAPER = SampledSystem.paper()
#: (k1, k2, Tc) spanning the measured configurations: Tc from 1e-3 down to 1e-6 and the k2 = 77 gains
SYSTEMS = [("10", "100", "1e-4"), ("10", "100", "1e-3"), ("10", "100", "1e-6"), ("10", "77", "1e-4")]


@cache
def quadratic_end(gains, rho_lo) -> Fraction:
    """rho_U* of the quadratic engine for (gains, rho_lo), exactly verified (cached: one bisection each)."""
    return max_upper(SampledSystem(*gains), rho_lo).rho_hi


def test_the_papers_clip_box_is_certified_at_degree_6():
    result = certify_switching_sos(PAPER, "0.05", "10.8", 6)
    assert result.verdict is Verdict.CERTIFIED and result.source == "sos"
    assert certify_interval(PAPER, "0.05", "10.8").verdict is not Verdict.CERTIFIED  # the quadratic class cannot
    assert check_polynomial_certificate(result.certificate).valid
    assert "vertex-JSR argument" in result.certificate.coverage and result.to_json()["verdict"] == "certified"


def test_endpoint_and_switching_refutations():
    frozen = certify_switching_sos(PAPER, "0.1", "101", 6)
    assert frozen.verdict is Verdict.REFUTED and frozen.refutation["kind"] == "frozen"
    switching = certify_switching_sos(PAPER, "0.1", "100.6", 6)
    assert switching.verdict is Verdict.REFUTED and switching.refutation["kind"] == "switching"


def test_certified_needs_an_exactly_valid_verification():
    with pytest.raises(ValueError):
        SosResult(Verdict.CERTIFIED, (F(1, 10), F(1)), 4, None, None, None)
    invalid = check_polynomial_certificate(lifted_certificate(certify_interval(PAPER, "0.1", "4").certificate, 4))
    object.__setattr__(invalid, "valid", False)
    with pytest.raises(ValueError):
        SosResult(Verdict.CERTIFIED, (F(1, 10), F(4)), 4, None, invalid, None)


def test_solver_trouble_falls_back_to_the_exact_quadratic_lift(monkeypatch):
    def no_candidate(system, lo, hi, degree):
        return SosAttempt(None, _failed_candidate(degree), ((F(1),),), "solver failed (simulated)")

    monkeypatch.setattr(sos_search, "system_attempt", no_candidate)
    result = certify_switching_sos(PAPER, "0.1", "60", 6)
    assert result.verdict is Verdict.CERTIFIED and result.source == "quadratic lift"
    beyond = certify_switching_sos(PAPER, "0.1", "90", 6, refute=False)
    assert beyond.verdict is Verdict.INCONCLUSIVE


def _failed_candidate(degree):
    from certify.engine.sos.solve import SosCandidate

    return SosCandidate(degree, (), None, None, float("-inf"), "solver_error: simulated", 0.0, F(1), F(1))


@settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    gains=st.sampled_from(SYSTEMS),
    rho_lo=st.sampled_from(["0.05", "0.1"]),
    fraction=st.floats(0.0, 1.0),
    degree=st.sampled_from([4, 6]),
)
@example(gains=SYSTEMS[0], rho_lo="0.1", fraction=1.0, degree=4)
@example(gains=SYSTEMS[2], rho_lo="0.1", fraction=1.0, degree=4)
def test_an_interval_the_quadratic_engine_certifies_is_never_lost(gains, rho_lo, fraction, degree):
    """Monotonicity: P certifies [rho_L, rho_U] => V = (x^T P x)^d does at degree 2d (up to the quadratic end)."""
    system = SampledSystem(*gains)
    end = quadratic_end(gains, rho_lo)
    lo = F(rho_lo)
    hi = lo + (end - lo) * F(fraction).limit_denominator(1000)
    if not hi > lo:
        hi = end
    quadratic = certify_interval(system, lo, hi)
    event(f"quadratic engine: {quadratic.verdict}")
    if quadratic.verdict is not Verdict.CERTIFIED:
        return
    assert check_polynomial_certificate(lifted_certificate(quadratic.certificate, degree)).valid
    assert certify_switching_sos(system, lo, hi, degree, refute=False).verdict is Verdict.CERTIFIED


#: (gains, rho_L) of the witness property (Tc = 1e-6 only with rho_L = 0.1, as before the exact-Fraction
#: refutation path was removed: there its confirmation of 20000-long blocks took ~1 min)
WITNESS_CASES = [(g, r) for g in SYSTEMS for r in ("0.05", "0.1") if not (g[2] == "1e-6" and r == "0.05")]


@pytest.mark.slow  # slow: 14 drawn intervals, each an SOS attempt of every degree and an exact witness search (about 10 s)
@settings(max_examples=14, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(case=st.sampled_from(WITNESS_CASES), position=st.floats(0.6, 1.0))
@example(case=(SYSTEMS[0], "0.1"), position=0.9962)  # [0.1, 100.52]: just past the witness at 100.46
@example(case=(SYSTEMS[0], "0.1"), position=0.9912)  # [0.1, 100.01]: degree 6 stops at 99.74, no witness known
@example(case=(SYSTEMS[3], "0.1"), position=0.8545)  # k2 = 77 just past its witness at 111.6
@example(case=(SYSTEMS[2], "0.1"), position=0.9996)  # Tc = 1e-6 at the frozen end
def test_no_certificate_where_a_switching_witness_is_proved(case, position):
    """Intervals near the refutation threshold (position: fraction of the frozen limit); degree 6, no refutation
    shortcut in the certifier, so a "certified" next to a proved witness would be caught here."""
    from certify.engine.frozen import frozen_interval

    gains, rho_lo = case
    system = SampledSystem(*gains)
    upper = frozen_interval(system).upper_float
    hi = F(f"{upper * position:.6g}")
    lo = F(rho_lo)
    witness = refute_structured(system, lo, hi)
    result = certify_switching_sos(system, lo, hi, 6, refute=False, lift=True)
    event(f"witness found: {witness is not None}, verdict: {result.verdict}")
    if witness is not None:
        assert result.verdict is not Verdict.CERTIFIED
    if result.verdict is Verdict.CERTIFIED:
        assert witness is None and check_polynomial_certificate(result.certificate).valid


def test_max_upper_sos_degree4_beats_the_quadratic_class_and_stays_below_the_witness():
    search = max_upper_sos(PAPER, "0.1", 4)
    assert search.certified and check_polynomial_certificate(search.certificate).valid
    assert search.certificate.rho == (F(1, 10), search.rho_hi)
    assert quadratic_end(SYSTEMS[0], "0.1") < search.rho_hi < F("100.46")


def test_tc_scaled_margins_are_order_one_from_1e_3_to_1e_6():
    margins = [
        sos_search.system_attempt(SampledSystem("10", "100", Tc), F(1, 10), F(4), 4).candidate.margin
        for Tc in ("1e-3", "1e-4", "1e-5", "1e-6")
    ]
    assert all(0.5 < m < 50 for m in margins), margins


def test_refute_true_uses_the_ball_arithmetic_path_and_finishes_in_seconds():
    """The case of issue 22: the removed exact-Fraction path had not finished after 100 s here, while the
    ball-arithmetic path the CLI uses refutes it in about 5 s; certify_switching_sos now takes that path."""
    import time

    from certify.engine import switching

    system = SampledSystem("0.5379", "1.17", "8.48e-6")
    start = time.perf_counter()
    result = certify_switching_sos(system, "0.001002", "99384.8", 4)
    seconds = time.perf_counter() - start
    assert result.verdict is Verdict.REFUTED and result.refutation["kind"] == "switching"
    assert result.refutation["schema"] == "certify.switching-witness/2"  # a structured, ball-proved witness
    # the search's 5 s plus its proofs (at most twice the search budget) and the SOS attempt: loaded 2-core machine
    assert seconds < 40, seconds
    assert not [name for name in vars(switching) if name.startswith(("refute", "confirm", "exact_product"))]


def test_a_finite_candidate_is_checked_exactly_whatever_the_solver_status(clarabel_stops_early):
    """Clarabel stopping with InsufficientProgress on every solve: the finite Gram matrices it returned still go to
    the exact checker, which alone certifies (issue 23; cvxpy names the kept iterate "optimal_inaccurate")."""
    result = certify_switching_sos(PAPER, "0.1", "70", 4, refute=False, lift=False)  # past the quadratic 66.48
    assert result.verdict is Verdict.CERTIFIED and result.source == "sos", result.reason
    assert result.certificate.meta["status"] == "optimal_inaccurate" == result.candidate.status
    assert result.certificate.meta["attempt"] == result.candidate.attempt >= 1
    assert check_polynomial_certificate(result.certificate).valid


def _balancing_solving_every_end(system, lo, hi, tries=12):
    """The balancing as defined, without the (lmi) screen: a degree-2 SOS solve at each end h_0 = hi,
    h_(k+1) = lo + 0.8 (h_k - lo) (6 digits), the first positive margin's Q, else the last candidate's."""
    from certify.engine.bisection import round_digits
    from certify.engine.sos.candidate import paper_scaling
    from certify.engine.sos.coordinates import dyadic_balancing, transform
    from certify.engine.sos.solve import solve_sos

    S, h, last = paper_scaling(), hi, None
    for _ in range(tries):
        candidate = solve_sos([transform(S, S, system.A_exact(r)) for r in (lo, h)], 2, scale=system.Tc)
        if candidate.ok:
            return dyadic_balancing(candidate.Q)
        last = candidate if candidate.Q is not None else last
        h = round_digits(float(lo + (h - lo) * F(4, 5)), 6)
        if not h > lo:
            break
    return dyadic_balancing(last.Q)


@pytest.mark.parametrize(
    "lo,hi,solves",
    [("0.05", "10.8", 1), ("0.1", "80", 2), ("0.1", "10.8", 1)],  # none, the second and the first end certifiable
)
def test_the_balancing_screen_skips_only_ends_no_quadratic_certifies(monkeypatch, lo, hi, solves):
    """The (lmi) screen changes no balancing: the same R as solving every end, with only ``solves`` SOS solves
    (the audit's clip box [0.05, 10.8]: 12 ends, none with a positive margin, one solve for the last candidate)."""
    lo, hi = F(lo), F(hi)
    expected = _balancing_solving_every_end(PAPER, lo, hi)
    calls = []
    real = sos_search.solve_sos
    monkeypatch.setattr(sos_search, "solve_sos", lambda *a, **k: calls.append(a) or real(*a, **k))
    assert sos_search.interval_balancing.__wrapped__(PAPER, lo, hi) == expected
    assert len(calls) == solves
