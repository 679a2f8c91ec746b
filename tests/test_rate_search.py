"""Rate-bounded verdicts and delta_max: the sanity relations with the frozen test, the switching refutation
and the quadratic certificate (monotonicity), the bisection on delta, the curve and its figure."""

from __future__ import annotations

from fractions import Fraction as F

import pytest

from certify.engine.budget import BUDGET_SPENT, Budget
from certify.engine.decide import certify_interval
from certify.engine.frozen import frozen_schur_exact
from certify.engine.rate.certificate import RateCertificate
from certify.engine.rate.check import check_parametrisation, check_rate_certificate
from certify.engine.rate.decide import RateResult, certify_rate
from certify.engine.rate.figure import delta_max_figure
from certify.engine.rate.search import RateCurve, delta_max, delta_max_curve, frozen_limit
from certify.engine.system import SampledSystem
from certify.engine.witness.block_search import SearchBudget
from certify.engine.witness.refutation import refute_structured
from certify.verdict import Verdict

PAPER = SampledSystem.paper()
COARSE = SampledSystem("10", "100", "1e-3")  # frozen limit 10.9: short searches


def quadratic_as_rate(cert, delta) -> RateCertificate:
    """A common quadratic P is the affine P(rho) = P + rho 0 (P1 = 0)."""
    zero = tuple(tuple(F(0) for _ in row) for row in cert.P)
    return RateCertificate(cert.system, cert.rho, delta, "affine", (cert.P, zero))


# ---------------------------------------------------------------------------------------------- delta = 0: the frozen test
def test_delta_zero_certifies_up_to_the_frozen_limit_and_never_beyond():
    assert frozen_limit(PAPER) == F(1009, 10)
    assert certify_rate(PAPER, "0.1", "100.8", "0", cells=1).verdict is Verdict.CERTIFIED
    beyond = certify_rate(PAPER, "0.1", "101", "0", cells=1)
    assert beyond.verdict is Verdict.REFUTED and beyond.refutation["kind"] == "frozen"
    assert certify_rate(PAPER, "0.1", "101", "0", cells=1, refute=False).verdict is not Verdict.CERTIFIED
    assert certify_rate(COARSE, "0.1", "10.89", "0", cells=1).verdict is Verdict.CERTIFIED
    assert certify_rate(COARSE, "0.1", "10.91", "0.001").verdict is Verdict.REFUTED


@pytest.fixture(scope="module")
def near_the_frozen_limit():
    """[0.1, 100.8] at |Delta rho| <= 1.9 (two cells): beyond the quadratic end and the switching frontier."""
    result = certify_rate(PAPER, "0.1", "100.8", "1.9")
    assert result.verdict is Verdict.CERTIFIED
    return result.certificate


def test_every_valid_rate_certificate_has_frozen_stable_grid_points(near_the_frozen_limit):
    assert all(frozen_schur_exact(PAPER, g) for g in near_the_frozen_limit.parametrisation.grid)


# ---------------------------------------------------------------------------------------------- delta >= width: arbitrary switching
def test_a_rate_certificate_never_beats_the_switching_refutation():
    """delta >= rho_U - rho_L admits every switching sequence: on [0.1, 100.8] an endpoint product is proved
    unstable, so the verdict is refuted (with the witness) and, without refutation, never certified."""
    refuted = certify_rate(PAPER, "0.1", "100.8", "1000")
    assert refuted.verdict is Verdict.REFUTED and refuted.refutation.radius > 1
    assert refuted.verification is None or not refuted.verification.valid
    assert certify_rate(PAPER, "0.1", "100.8", "100.7", refute=False).verdict is Verdict.INCONCLUSIVE


def test_switching_certified_beyond_the_quadratic_end_has_no_witness():
    """[0.1, 80]: no common quadratic P (the quadratic end is 66.48), but an affine P(rho) certifies every
    switching sequence -- and, consistently, no endpoint product is unstable."""
    assert certify_interval(PAPER, "0.1", "80").verdict is not Verdict.CERTIFIED
    result = certify_rate(PAPER, "0.1", "80", "79.9", cells=1)
    assert result.verdict is Verdict.CERTIFIED
    assert refute_structured(PAPER, "0.1", "80", SearchBudget(seconds=1.0)) is None


# ---------------------------------------------------------------------------------------------- monotonicity
@pytest.mark.parametrize("system, hi", [(PAPER, "4"), (PAPER, "66"), (COARSE, "6")])
def test_a_common_quadratic_certificate_is_a_rate_certificate_for_every_delta(system, hi):
    quadratic = certify_interval(system, "0.1", hi)
    assert quadratic.verdict is Verdict.CERTIFIED
    width = quadratic.certificate.rho[1] - quadratic.certificate.rho[0]
    for delta in (F(0), F(1, 10**6), width / 3, width, 10 * width):
        assert check_rate_certificate(quadratic_as_rate(quadratic.certificate, delta)).valid


def test_delta_max_is_unbounded_up_to_the_quadratic_end():
    search = delta_max(PAPER, "0.1", "66.48")
    assert search.unbounded and search.certified and search.probes == 1


def test_a_certificate_restricts_to_sub_intervals_and_smaller_rates(near_the_frozen_limit):
    """delta_max(rho_U) cannot grow with rho_U, nor a certificate fail at a smaller delta."""
    cert = near_the_frozen_limit
    param = cert.parametrisation
    for lo, hi in ((F(1, 10), F(100)), (F(1, 10), F(50)), (F(30), F(1008, 10))):
        for delta in (cert.delta, cert.delta / 2, F(0)):
            assert check_parametrisation(PAPER, (lo, hi), delta, param.restricted(lo, hi)).valid


# ---------------------------------------------------------------------------------------------- the search
@pytest.fixture(scope="module")
def coarse_search():
    return delta_max(COARSE, "0.1", "10.8", cells=1, rel_width=5e-2)


def test_delta_max_bisection_is_exactly_verified(coarse_search):
    s = coarse_search
    assert s.certified and not s.unbounded and s.delta > 0
    certified, failed = s.bracket
    assert certified == s.delta < failed <= (1 + F(1, 20)) * certified + F(1, 10**6)
    assert s.certificate.delta == s.delta and check_rate_certificate(s.certificate).valid
    assert s.rate_per_second == s.delta / COARSE.Tc
    doc = s.to_json()
    assert doc["delta_float"] == float(s.delta) and doc["certificate_sha256"] == s.certificate.sha256()


def test_a_spent_budget_stops_the_search_and_says_so():
    search = delta_max(COARSE, "0.1", "10.8", cells=1, budget=Budget(0.0))
    assert search.stopped.startswith("budget of 0 s spent")
    assert search.delta is None or search.certified


def test_nothing_is_certified_beyond_the_frozen_limit():
    search = delta_max(COARSE, "0.1", "11")
    assert search.delta is None and search.certificate is None and not search.certified


def test_the_curve_and_its_figure(coarse_search, tmp_path):
    curve = RateCurve(COARSE, F(1, 10), (delta_max(COARSE, "0.1", "6", cells=1), coarse_search), frozen_limit(COARSE))
    data = curve.figure_data()
    assert data["rho_U"] == [6.0, 10.8] and data["unbounded"] == [True, False]
    assert data["delta_max"][1] == float(coarse_search.delta) and data["frozen_limit"] == pytest.approx(10.9)
    assert curve.to_json()["searches"][1]["delta"] is not None
    path = tmp_path / "delta_max.png"
    delta_max_figure(curve, path)
    assert path.stat().st_size > 1000 and path.read_bytes()[:4] == b"\x89PNG"


def test_the_curve_runs_one_search_per_rho_U():
    curve = delta_max_curve(COARSE, "0.1", ["5", "6"], cells=1)
    assert [s.unbounded for s in curve.searches] == [True, True] and curve.rho_lo == F(1, 10)


def test_a_certified_result_needs_a_valid_verification():
    with pytest.raises(ValueError, match="exactly valid"):
        RateResult(Verdict.CERTIFIED, (F(1, 10), F(1)), F(0), None, None, None)


def test_a_finite_candidate_is_checked_exactly_whatever_the_solver_status(clarabel_binding_stops_early):
    """Clarabel stopping with InsufficientProgress: the finite vertex values it returned still go to the exact
    checker, which alone certifies (issue 23; the kept iterate is named "optimal_inaccurate", as cvxpy names it)."""
    result = certify_rate(COARSE, "0.1", "10.89", "0", cells=1)
    assert result.verdict is Verdict.CERTIFIED and result.solution.status == "optimal_inaccurate"
    assert result.certificate.meta["status"] == "optimal_inaccurate"
    assert check_rate_certificate(result.certificate).valid


# --------------------------------------------------------------------------- the conic form of the rate LMI
RATE_PROBLEMS = [
    (SampledSystem.paper(), "0.1", "50", "1/2", 2),
    (SampledSystem.paper(), "0.05", "10.8", "1/100", 4),
    (SampledSystem.paper(), "0.1", "20", "0", 1),
    (SampledSystem("10", "150", "1e-3"), "0.2", "30", "1", 2),
    (SampledSystem.paper().affine(), "0.1", "50", "1/2", 2),
]


@pytest.mark.parametrize("system, lo, hi, delta, cells", RATE_PROBLEMS)
def test_the_conic_form_is_the_cvxpy_statement_of_the_problem(system, lo, hi, delta, cells):
    """conic_data writes Clarabel's form of the rate LMI directly: the same problem as its cvxpy statement (the
    same optimum and vertex values; with the cvxpy of this project's tests, the same matrices bit for bit)."""
    import cvxpy as cp
    import numpy as np

    from certify.engine.family import rho_interval
    from certify.engine.rate.parametrisation import uniform_grid
    from certify.engine.rate.pieces import decrease_pieces
    from certify.engine.rate.solve import conic_data, cvxpy_statement, solve_rate_lmi
    from certify.tolerances import LMI_SOLVER_EPS

    rho = rho_interval(system, lo, hi)
    grid = uniform_grid(*rho, cells)
    pieces = decrease_pieces(rho, F(delta), grid)
    data = conic_data(system, grid, pieces)
    problem, Q, t = cvxpy_statement(system, grid, pieces)
    theirs, _, _ = problem.get_problem_data(cp.CLARABEL)
    assert data.A.shape == theirs["A"].shape and list(data.cone_orders) == theirs["dims"].psd
    assert data.equalities == theirs["dims"].zero and np.array_equal(data.b, theirs["b"])
    problem.solve(solver=cp.CLARABEL, tol_gap_abs=LMI_SOLVER_EPS, tol_gap_rel=LMI_SOLVER_EPS, tol_feas=LMI_SOLVER_EPS)
    solution = solve_rate_lmi(system, lo, hi, delta, cells)
    assert solution.status == problem.status == "optimal"
    assert solution.margin == pytest.approx(float(t.value), rel=1e-6, abs=1e-9)
    for mine, Qv in zip(solution.vertices_scaled, Q):
        assert np.allclose(mine, Qv.value, rtol=1e-5, atol=1e-8 * np.abs(Qv.value).max())


def test_a_rate_solve_that_clarabel_cannot_finish_gives_no_candidate(monkeypatch):
    """A status cvxpy would report as a solver error (here NumericalError) is one here: a named status, no
    candidate; a spent budget starts no solve."""
    import clarabel

    from certify.engine.rate.solve import solve_rate_lmi

    real = clarabel.DefaultSolver

    class NumericalError:
        def __init__(self, *args, **kwargs):
            self._solution = real(*args, **kwargs).solve()
            self.status = "NumericalError"

        def solve(self):
            return self

        def __getattr__(self, name):
            return getattr(self._solution, name)

    monkeypatch.setattr(clarabel, "DefaultSolver", NumericalError)
    failed = solve_rate_lmi(COARSE, "0.1", "10", "0", cells=1)
    assert failed.status == "solver_error: Clarabel stopped with NumericalError" and not failed.ok
    monkeypatch.undo()
    with Budget(0).bounding():
        skipped = solve_rate_lmi(COARSE, "0.1", "10", "0", cells=1)
    assert skipped.status == BUDGET_SPENT and not skipped.ok
