"""Maximal intervals (bisection with exact certificates) and soundness of the engine on random systems."""

from fractions import Fraction

from _strategies import fractions
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st

from certify.engine.decide import certify_interval
from certify.engine.exact import verify
from certify.engine.frozen import frozen_interval, frozen_schur_exact
from certify.engine.interval import frontier, max_upper, min_lower
from certify.engine.system import SampledSystem
from certify.engine.witness.block_search import SearchBudget
from certify.engine.witness.refutation import refute_structured

F = Fraction


def test_paper_rho_U_goes_far_beyond_4_and_stays_below_the_frozen_limit():
    s = SampledSystem.paper()
    search = max_upper(s, "0.1")
    limit = frozen_interval(s).upper_float
    assert search.certified and verify(search.certificate).valid
    assert search.certificate.rho == (F(1, 10), search.rho_hi)
    assert 10 * 4 < search.rho_hi < limit  # "far beyond 4"
    good, bad = search.bracket
    assert good == search.rho_hi < bad and (bad - good) / bad <= F(1, 10**4)
    # the failed end of the bracket is really not certified by the same method
    assert certify_interval(s, "0.1", bad).verdict != "certified"


def test_min_lower_for_the_paper_rho_U():
    s = SampledSystem.paper()
    search = min_lower(s, "4", rel_width=1e-3)
    assert search.certified and search.rho_lo < F(1, 10)
    assert verify(search.certificate).valid and search.certificate.rho == (search.rho_lo, F(4))
    good, bad = search.bracket
    assert bad < good == search.rho_lo


def test_frontier_trades_the_ends():
    s = SampledSystem.paper()
    curve = frontier(s, ["0.05", "0.1", "0.5"], rel_width=1e-3)
    ends = [c.rho_hi for c in curve]
    assert all(c.certified for c in curve)
    # a larger rho_L leaves room for a larger rho_U (within the 1e-3 bracket resolution)
    assert ends[0] <= ends[1] * F(1001, 1000) and ends[1] <= ends[2] * F(1001, 1000)


def test_frozen_unstable_lower_end_gives_nothing():
    s = SampledSystem("10", "100", "1e-2")
    search = max_upper(s, "2")  # frozen limit 1.9
    assert not search.certified and search.rho_hi is None and search.certificate is None


gains = fractions(min_value=F(1, 2), max_value=200, max_denominator=20)
periods = st.sampled_from([F(1, 10**6), F(1, 10**4), F(1, 10**3), F(1, 100)]) | fractions(
    min_value=F(1, 10**6), max_value=F(1, 100), max_denominator=10**6
)
fractions_of_limit = st.sampled_from([F(1, 100), F(1, 2), F(99, 100), F(1), F(101, 100), F(3, 2)]) | fractions(
    min_value=F(1, 1000), max_value=F(2), max_denominator=1000
)


@settings(max_examples=50, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(gains, gains, periods, fractions_of_limit, fractions_of_limit)
def test_soundness_on_random_systems(k1, k2, Tc, f_lo, f_hi):
    s = SampledSystem(k1, k2, Tc)
    limit = frozen_interval(s).upper_float
    scale = F(repr(limit)) if limit is not None and limit < 1e9 else F(100)
    lo, hi = sorted((f_lo * scale, f_hi * scale))
    if lo == hi:
        hi = lo * F(11, 10)
    result = certify_interval(s, lo, hi)
    event(result.verdict)  # the strategy must reach all three verdicts (see --hypothesis-show-statistics)
    frozen_ok = frozen_schur_exact(s, lo) and frozen_schur_exact(s, hi)
    if not frozen_ok:
        # whenever an endpoint is frozen-unstable, no certificate is ever issued
        assert result.verdict == "refuted" and result.certificate is None
        # ... and not only because the Jury pre-check short-cuts it: without it the exact check alone must
        # reject whatever P the solver returns (a certificate would contradict spectral radius >= 1)
        unchecked = certify_interval(s, lo, hi, refute=False)
        assert unchecked.verdict == "inconclusive" and unchecked.certificate is None
    if result.verdict == "certified":
        assert frozen_ok
        # every issued certificate re-verifies exactly from its own JSON
        from certify.engine.certificate import Certificate

        assert verify(Certificate.from_json(result.certificate.to_json())).valid
        # and no switching witness can exist for a certified interval
        assert refute_structured(s, lo, hi, SearchBudget(seconds=0.3)) is None


def test_bisection_does_not_depend_on_the_solve_history():
    # a reused (warm-started) Clarabel solver once moved rho_U* by ~1% depending on earlier solves
    s = SampledSystem.paper()
    first = max_upper(s, "1", rel_width=1e-3).rho_hi
    max_upper(s, "10", rel_width=1e-3)
    assert max_upper(s, "1", rel_width=1e-3).rho_hi == first


def test_search_steered_by_the_solver_still_returns_only_exactly_verified_ends(monkeypatch):
    """If the end the solver's margins reach fails the exact check (here: forced to fail above
    rho_U = 50), the search falls back to exact checks at every probe and never reports that end."""
    import dataclasses

    import certify.engine.exact as exact
    from certify.engine.interval import max_upper
    from certify.engine.system import SampledSystem

    real_verify, real_decide = exact.verify, exact.decide

    def strict_decide(system, rho, P):  # the one exact decision, used by the probes and by verify
        decision = real_decide(system, rho, P)
        return dataclasses.replace(decision, valid=False) if rho[1] > 50 else decision

    monkeypatch.setattr(exact, "decide", strict_decide)
    result = max_upper(SampledSystem.paper(), "0.1")
    assert result.rho_hi is not None and result.rho_hi <= 50
    assert result.certificate.rho == (result.rho_lo, result.rho_hi)
    assert real_verify(result.certificate).valid
    assert result.bracket[1] > 50 * 0.999  # the bracket closes on the forced edge, not far below it


def test_the_search_does_not_stop_at_the_solvers_edge():
    """At Tc = 1e-6 the margin-steered bisection stops near 6658 where the solver's margin is of its own
    accuracy, but [0.1, 6660] is certified directly: the exact continuation must reach past it."""
    from certify.engine.decide import certify_interval

    s = SampledSystem("10", "100", "1e-6")
    direct = certify_interval(s, "0.1", "6660")
    search = max_upper(s, "0.1")
    assert direct.verdict == "certified" and search.certified and search.rho_hi >= 6660
    assert certify_interval(s, "0.1", search.rho_hi).verdict == "certified"
