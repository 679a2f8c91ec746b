"""Tc-scaled endpoint LMIs: the scaled identity, residuals of the solved LMI, every Tc from 1e-6 to 1e-2."""

import dataclasses
from fractions import Fraction

import numpy as np
import pytest

from certify.engine import lmi
from certify.engine.decide import certify_interval
from certify.engine.exact import check_matrix, verify
from certify.engine.frozen import frozen_interval
from certify.engine.linalg import matmul
from certify.engine.lmi import SCALING, SHIFT_LIMIT, endpoint_problem, scaled_generator, solve_endpoint_lmi, to_original
from certify.engine.system import SampledSystem

F = Fraction
PERIODS = ["1e-2", "1e-3", "1e-4", "1e-5", "1e-6"]


def _exact(rows):
    return tuple(tuple(F(x) for x in row) for row in rows)


@pytest.mark.parametrize("Tc", PERIODS)
def test_scaled_dynamics_are_J_plus_Tc_G_with_G_independent_of_Tc(Tc):
    s = SampledSystem("10", "100", Tc)
    S = _exact(SCALING)
    assert matmul(S, S) == _exact(np.eye(3).astype(int))  # S is its own inverse
    for rho in ("0.1", "4", "37/3"):
        G = scaled_generator(s, rho)
        A_tilde = matmul(matmul(S, s.A_exact(rho)), S)
        J = _exact(SHIFT_LIMIT)
        assert A_tilde == tuple(tuple(J[i][j] + s.Tc * G[i][j] for j in range(3)) for i in range(3))
        # the conditioning claim: G does not depend on Tc (compare with Tc = 1e-4)
        assert scaled_generator(SampledSystem("10", "100", "1e-4"), rho) == G


def test_to_original_is_the_congruence_with_S():
    Ps = _exact([[3, 1, 0], [1, 2, F(1, 7)], [0, F(1, 7), 1]])
    S = _exact(SCALING)
    P = to_original(Ps)
    xi = (F(2), F(-3), F(5))
    eta = tuple(sum(S[i][j] * xi[j] for j in range(3)) for i in range(3))
    q = lambda M, v: sum(v[i] * M[i][j] * v[j] for i in range(3) for j in range(3))
    assert q(P, xi) == q(Ps, eta)


@pytest.mark.parametrize("Tc", PERIODS)
def test_solution_satisfies_the_defining_inequality_and_normalisation(Tc):
    s = SampledSystem("10", "100", Tc)
    hi = "0.5" if Tc == "1e-2" else "4"  # at Tc = 1e-2 [0.1, 4] is frozen-unstable (limit 1.9)
    sol = solve_endpoint_lmi(s, "0.1", hi)
    assert sol.ok and sol.margin > 0
    S = np.array(SCALING, dtype=float)
    assert abs(np.trace(sol.P_scaled) - 1) < 1e-7  # trace normalisation, to solver feasibility accuracy
    for rho in (0.1, float(F(hi))):
        A_tilde = S @ s.A(rho) @ S
        M = (sol.P_scaled - A_tilde.T @ sol.P_scaled @ A_tilde) / float(s.Tc)
        # the margin t is attained up to solver accuracy (1e-9 tolerances, O(1) data after scaling)
        assert np.linalg.eigvalsh((M + M.T) / 2)[0] >= sol.margin - 1e-6
    np.testing.assert_allclose(sol.P, S.T @ sol.P_scaled @ S)


@pytest.mark.parametrize("Tc", PERIODS)
def test_paper_gains_certified_at_every_Tc(Tc):
    s = SampledSystem("10", "100", Tc)
    hi = "0.5" if Tc == "1e-2" else "4"
    result = certify_interval(s, "0.1", hi)
    assert result.verdict == "certified", result.reason
    again = verify(result.certificate)
    assert again.valid and again.endpoint_margin_lower == result.verification.endpoint_margin_lower
    # exact check is on the original A_d and the original P: recompute from scratch
    assert check_matrix(s, (F(1, 10), F(hi)), result.certificate.P).valid
    assert result.certificate.system.Tc == F(Tc)


def test_frozen_unstable_endpoint_is_refuted_never_certified():
    s = SampledSystem("10", "100", "1e-2")
    result = certify_interval(s, "0.1", "4")
    assert result.verdict == "refuted" and result.certificate is None and "rho = 4" in result.reason


def test_margin_decreases_as_the_interval_widens_and_turns_negative_past_the_frozen_limit():
    s = SampledSystem.paper()
    problem = endpoint_problem()
    assert endpoint_problem() is problem  # one compiled DPP problem for every system, re-solved
    margins = [solve_endpoint_lmi(s, "0.1", hi).margin for hi in ("4", "20", "60")]
    # nested intervals: a certificate of the wider one certifies the narrower (solver accuracy 1e-6)
    assert margins[0] >= margins[1] - 1e-6 >= margins[2] - 2e-6
    beyond = float(frozen_interval(s).upper_float) + 1
    assert solve_endpoint_lmi(s, "0.1", beyond).margin <= 0


def test_contraction_parameter_tightens_the_margin():
    s = SampledSystem.paper()
    plain = solve_endpoint_lmi(s, "0.1", "4")
    contracted = solve_endpoint_lmi(s, "0.1", "4", contraction=2.0)
    assert contracted.margin < plain.margin


@pytest.mark.parametrize(
    "system, lo, hi, contraction",
    [
        (("10", "100", "1e-4"), "0.1", "66", 0.0),  # interior, near the quadratic edge 66.48
        (("10", "100", "1e-4"), "0.1", "70", 0.0),  # past it: negative margin
        (("10", "100", "1e-6"), "0.1", "6665", 0.0),  # small Tc, near its edge
        (("10", "77", "1e-3"), "0.05", "5", 0.0),
        (("10", "100", "1e-4"), "0.1", "4", 2.0),  # with a contraction
        (("10", "100", "1e-7"), "0.1", "1e4", 0.0),
    ],
)
def test_the_direct_clarabel_solve_is_the_problem_cvxpy_states(system, lo, hi, contraction):
    """solve_endpoint_lmi poses (lmi) for Clarabel itself; EndpointProblem states it in cvxpy: same optimum."""
    s = SampledSystem(*system)
    direct = solve_endpoint_lmi(s, lo, hi, contraction)
    stated = endpoint_problem().solve(s, lo, hi, contraction)
    assert direct.ok and stated.ok and direct.rho == stated.rho
    assert abs(direct.margin - stated.margin) <= 1e-6 * max(1.0, abs(stated.margin))
    assert np.abs(direct.P_scaled - stated.P_scaled).max() <= 1e-5  # both normalised: trace P~ = 1
    assert abs(np.trace(direct.P_scaled) - 1) <= 1e-8


def test_the_direct_form_maps_svec_as_clarabel_reads_it():
    from certify.engine import clarabel_form

    M = np.array([[1.0, 2.0, 3.0], [2.0, 4.0, 5.0], [3.0, 5.0, 6.0]])
    assert np.allclose(clarabel_form.svec(M), [1, 2 * np.sqrt(2), 4, 3 * np.sqrt(2), 5 * np.sqrt(2), 6])
    # the inner product of two svecs is the trace inner product: the cone is the PSD cone itself
    N = np.diag([1.0, -1.0, 2.0]) + 0.5
    assert np.isclose(clarabel_form.svec(M) @ clarabel_form.svec(N), np.trace(M @ N))
    # a non-finite map gives no usable candidate (Clarabel's numerical error), never a crash
    K = np.full((9, 9), np.nan)
    _, _, status = clarabel_form.solve(K, K, 0.0, 1e-9)
    assert status not in clarabel_form.SOLUTION_PRESENT


def test_the_direct_forms_sparse_matrices_are_scipys_arrays_and_solve_identically():
    """clarabel_form.csc stores what scipy.sparse.csc_matrix stores, and Clarabel returns the same x for both."""
    import clarabel
    from scipy import sparse

    from certify.engine import clarabel_form

    rng = np.random.default_rng(7)
    for shape in [(19, 7), (1, 1), (4, 3), (3, 5)]:
        M = rng.normal(size=shape) * (rng.random(shape) < 0.5)
        M[0, -1] = -0.0  # a signed zero is no entry, as in scipy
        for dense in (M, np.zeros(shape)):
            ours, theirs = clarabel_form.csc(dense), sparse.csc_matrix(dense)
            assert ours.shape == theirs.shape and ours.nnz == theirs.nnz
            for name in ("data", "indices", "indptr"):
                assert np.array_equal(getattr(ours, name), getattr(theirs, name)), name
            assert np.array_equal(ours.to_scipy().toarray(), dense)

    s = SampledSystem.paper()
    K_lo, K_hi = lmi.endpoint_values(s, F(1, 10), F(5))
    P, q, A, b = clarabel_form.conic_data(K_lo, K_hi, 0.0)
    cones = [clarabel.ZeroConeT(1)] + [clarabel.PSDTriangleConeT(3) for _ in range(3)]
    settings = clarabel.DefaultSettings()
    settings.verbose = False
    x_ours = clarabel.DefaultSolver(P, q, A, b, cones, settings).solve().x
    x_scipy = clarabel.DefaultSolver(P.to_scipy(), q, A.to_scipy(), b, cones, settings).solve().x
    assert np.array_equal(np.asarray(x_ours), np.asarray(x_scipy))  # bit for bit: the same data reaches the solver


def test_a_clarabel_that_wants_scipys_matrix_gets_it(monkeypatch):
    """The fallback: a binding that reads an attribute Csc lacks is given scipy's matrix, and solves the same."""
    import clarabel

    from certify.engine import clarabel_form

    s = SampledSystem.paper()
    K_lo, K_hi = lmi.endpoint_values(s, F(1, 10), F(5))
    expected = clarabel_form.solve(K_lo, K_hi, 0.0, 1e-9)
    real = clarabel.DefaultSolver
    given = []

    def strict(P, q, A, b, cones, settings):
        given.append(type(A).__name__)
        A.tocsc()  # only scipy's matrix has it
        return real(P, q, A, b, cones, settings)

    monkeypatch.setattr(clarabel, "DefaultSolver", strict)
    P_scaled, t, status = clarabel_form.solve(K_lo, K_hi, 0.0, 1e-9)
    assert given == ["Csc", "csc_matrix"]
    assert np.array_equal(P_scaled, expected[0]) and t == expected[1] and status == expected[2]


# --- the status is a record, the exact check decides (issue 23) --------------------------------------------
def test_every_status_of_the_installed_clarabel_is_named():
    """A status a newer Clarabel adds fails here, instead of turning into an unexplained name at run time."""
    import clarabel

    from certify.engine import clarabel_form

    members = [
        n for n in dir(clarabel.SolverStatus) if isinstance(getattr(clarabel.SolverStatus, n), clarabel.SolverStatus)
    ]
    assert {"Solved", "InsufficientProgress", "NumericalError", "MaxIterations", "MaxTime"} <= set(members)
    assert sorted(clarabel_form.STATUS_NAMES) == sorted(members)
    for name in members:
        assert clarabel_form.status_name(getattr(clarabel.SolverStatus, name)) == clarabel_form.STATUS_NAMES[name]
    # cvxpy folds InsufficientProgress, NumericalError and Unsolved into "solver_error"; here each keeps its name
    folded = ("InsufficientProgress", "NumericalError", "Unsolved", "CallbackTerminated")
    assert len({clarabel_form.STATUS_NAMES[n] for n in folded}) == len(folded)
    assert "solver_error" not in clarabel_form.STATUS_NAMES.values()
    assert clarabel_form.status_name("SolverStatus.SomethingNew") == "clarabel_SomethingNew"


def _with_status(status: str, present: bool = False):
    """The real direct solve, its status replaced (what Clarabel said decides nothing)."""
    from certify.engine import clarabel_form

    real = clarabel_form.solve

    def solve(*args, **kwargs):
        P, t, _ = real(*args, **kwargs)
        return P, t, status

    return solve


@pytest.mark.parametrize("status", ["insufficient_progress", "numerical_error", "user_limit", "unsolved"])
def test_a_finite_candidate_goes_to_the_exact_check_whatever_the_status(monkeypatch, status):
    from certify.engine import clarabel_form, lmi

    monkeypatch.setattr(clarabel_form, "solve", _with_status(status))
    s = SampledSystem.paper()
    sol = solve_endpoint_lmi(s, "0.1", "4")
    assert sol.ok and not sol.solution_present and sol.status == status
    result = certify_interval(s, "0.1", "4")
    assert result.verdict == "certified" and result.attempt == "direct" and result.status == status
    assert result.attempts == (("direct", status),)  # the fast path: one solve, no retry
    meta = result.certificate.meta
    assert meta["status"] == status and meta["attempt"] == "direct" and meta["interface"] == lmi.INTERFACES["direct"]
    assert check_matrix(s, (F(1, 10), F(4)), result.certificate.P).valid


def test_no_finite_candidate_from_the_direct_form_retries_rescaled_then_through_cvxpy(monkeypatch):
    from certify.engine import clarabel_form, lmi

    real = clarabel_form.solve
    calls = []

    def direct_nan(K_lo, K_hi, *args, **kwargs):  # the direct form (unit-size blocks: the rescaled retry) fails
        calls.append(float(np.abs(K_hi).max()))
        if calls[-1] > 1.0 + 1e-12:
            return None, None, "numerical_error"
        return real(K_lo, K_hi, *args, **kwargs)

    monkeypatch.setattr(clarabel_form, "solve", direct_nan)
    s = SampledSystem.paper()
    result = certify_interval(s, "0.1", "4")
    # the rescaled direct form (blocks of largest entry 1) certifies
    assert result.verdict == "certified" and result.attempt == "rescaled"
    assert [a for a, _ in result.attempts] == ["direct", "rescaled"] and result.attempts[0][1] == "numerical_error"
    assert result.certificate.meta["attempt"] == "rescaled" and check_matrix(s, result.rho, result.certificate.P).valid
    assert result.certificate.meta["interface"] == lmi.INTERFACES["rescaled"]
    # the rescaled form gives nothing either: the same problem through cvxpy certifies
    monkeypatch.setattr(clarabel_form, "solve", lambda *a, **k: (None, None, "numerical_error"))
    result = certify_interval(s, "0.1", "4")
    assert result.verdict == "certified" and result.attempt == "cvxpy"
    assert [a for a, _ in result.attempts] == ["direct", "rescaled", "cvxpy"]
    assert result.certificate.meta["attempt"] == "cvxpy" and check_matrix(s, result.rho, result.certificate.P).valid
    assert result.certificate.meta["interface"] == lmi.INTERFACES["cvxpy"]


def test_a_candidate_that_fails_the_exact_check_is_retried_and_the_first_that_passes_is_taken(monkeypatch):
    from certify.engine import lmi

    s = SampledSystem.paper()
    real = lmi.solve_attempt
    junk = np.diag([1.0, 1.0, -1.0])  # finite, indefinite: fails the exact check

    def attempt(name, *args):
        solution = real(name, *args)
        return dataclasses.replace(solution, P=junk, P_scaled=junk) if name == "direct" else solution

    monkeypatch.setattr(lmi, "solve_attempt", attempt)
    result = certify_interval(s, "0.1", "4")
    assert result.verdict == "certified" and result.attempt == "rescaled" and len(result.attempts) == 2
    # every attempt fails: inconclusive, reported with the first checked candidate (the direct one)
    monkeypatch.setattr(
        lmi, "solve_attempt", lambda name, *args: dataclasses.replace(real(name, *args), P=junk, P_scaled=junk)
    )
    failed = certify_interval(s, "0.1", "4")
    assert failed.verdict == "inconclusive" and failed.attempt == "direct" and len(failed.attempts) == 3
    assert failed.reason.startswith("exact check failed") and failed.verification.valid is False


def test_the_retry_loop_stops_at_the_first_accepted_and_at_a_refused_clean_convergence_when_asked():
    from certify.engine import lmi

    s = SampledSystem.paper()
    seen = []
    check = lambda solution: (seen.append(solution.attempt) or solution.attempt == "cvxpy", solution.attempt)
    tried = lmi.solve_until(s, "0.1", "4", check)
    assert tried.accepted and tried.outcome == "cvxpy" and seen == ["direct", "rescaled", "cvxpy"]
    assert [a for a, _ in tried.history] == list(lmi.ATTEMPTS)
    seen.clear()
    tried = lmi.solve_until(s, "0.1", "4", check, retry_converged=False)  # direct converged ("optimal"): stop
    assert not tried.accepted and seen == ["direct"] and tried.solution.attempt == "direct"
    assert tried.history == (("direct", "optimal"),)


@pytest.mark.parametrize("contraction", [0.0, 2.0])
def test_the_rescaled_solve_poses_the_same_feasible_set_and_reports_the_unweighted_margin(contraction):
    from certify.engine import lmi

    s = SampledSystem.paper()
    plain = solve_endpoint_lmi(s, "0.1", "4", contraction)
    rescaled = lmi.solve_rescaled(s, "0.1", "4", contraction)
    assert rescaled.attempt == "rescaled" and rescaled.contraction == contraction
    # the margin is recomputed for the problem as posed: at most the max-min optimum (solver accuracy 1e-6)
    assert 0 < rescaled.margin <= plain.margin + 1e-6
    S = np.array(SCALING, dtype=float)
    for rho in (0.1, 4.0):
        A_tilde = S @ s.A(rho) @ S
        M = (rescaled.P_scaled - A_tilde.T @ rescaled.P_scaled @ A_tilde) / float(
            s.Tc
        ) - contraction * rescaled.P_scaled
        # the recomputed margin is the block's lambda_min (float evaluation of a 3x3 block: 1e-6 of O(1) entries)
        assert np.linalg.eigvalsh((M + M.T) / 2)[0] >= rescaled.margin - 1e-6
    assert verify(lmi.candidate_certificate(s, rescaled)).valid
    # beyond the frozen limit the rescaled problem has no feasible P either: the margin stays negative
    assert lmi.solve_rescaled(s, "0.1", float(frozen_interval(s).upper_float) + 1).margin <= 0
