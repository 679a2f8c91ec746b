"""Adversarial data for the exact check of (lmi): certificates on which every float says the wrong thing.

``check_matrix`` prints "valid" only if P > 0 and P - A_d(rho_i)^T P A_d(rho_i) > 0 at both ends are
proved in rationals; its float numbers (lambda_min estimates, gamma) are estimates.  These tests
build certificates whose endpoint matrix is *prescribed exactly* (the Stein equation
P - A^T P A = M solved in Fractions, tests/_adversarial.py) to be a matrix on which float64 lies:

* float says valid, the truth is invalid (endpoint matrix exactly indefinite, float estimate > 0);
* float says invalid, the truth is valid (endpoint matrix exactly PD, float estimate < 0);
* gamma whose float estimate is too small (Tc = 1e-8, Tc = 1e-7 certificates written out below),
  so "gamma <= estimate" would be false and the first backoff above it is not yet a proof.

A mutant that lets any float decide is caught by one of them.
"""

import math
from fractions import Fraction

import mpmath
import pytest
from _adversarial import ETA, Q_DOWN, Q_UP, congruence, rotated, shift, stein_solve, sub, sylvester_pd

from certify.engine.certificate import Certificate
from certify.engine.contraction import g_bar, proved_iss_constant, ultimate_bound
from certify.engine.exact import ExactVerification, check_matrix, gamma_estimate, gamma_squared_upper_bound, verify
from certify.engine.linalg import min_eig_estimate
from certify.engine.system import SampledSystem
from certify.numbers import format_lower_bound, format_upper_bound

F = Fraction
PAPER = SampledSystem.paper()
#: a hair-thin interval [1, 1 + 1e-30]: both endpoint matrices equal the prescribed one to ~1e-26,
#: far below the 2^-70 ~ 8.5e-22 shift, so the prescribed sign holds at both ends
THIN = (F(1), F(1) + F(1, 10**30))


def _prescribed(M):
    """The P whose endpoint matrix at rho_U = THIN[1] is exactly M (and P > 0: M is PSD of rank >= 2)."""
    return stein_solve(PAPER.A_exact(THIN[1]), M)


def test_float_says_valid_but_the_certificate_is_invalid():
    M = shift(rotated(Q_UP, (0, 2, 5)), ETA)  # exactly indefinite; float64 estimate +6.7e-16
    P = _prescribed(M)
    assert sub(P, congruence(PAPER.A_exact(THIN[1]), P)) == M  # the construction, checked exactly
    result = check_matrix(PAPER, THIN, P)
    # premise: every float the verifier computes says "valid"
    assert result.lambda_min_P > 0 and all(m > 0 for m in result.endpoint_margins)
    assert result.valid is False
    assert len(result.reasons) == 2 and all("not positive definite at rho" in r for r in result.reasons)
    assert result.gamma_squared_upper is None and result.gamma_upper_exact is None
    assert sylvester_pd(P)  # P itself is fine: only the endpoint LMIs fail
    # the rigorous lower bounds are below the (negative) truth, not the positive estimates
    assert all(low < -ETA + F(1, 10**24) for low in result.endpoint_margin_lower)
    assert repr(result).startswith("<ExactVerification INVALID: ")


def test_float_says_invalid_but_the_certificate_is_valid():
    M = shift(rotated(Q_DOWN, (0, 2, 5)), -ETA)  # exactly positive definite; float64 estimate -9e-16
    P = _prescribed(M)
    result = check_matrix(PAPER, THIN, P)
    assert all(m < 0 for m in result.endpoint_margins)  # premise: float says the LMI fails at both ends
    assert result.valid is True and result.reasons == ()
    for r, low in zip(THIN, result.endpoint_margin_lower):
        Mi = sub(P, congruence(PAPER.A_exact(r), P))
        assert sylvester_pd(Mi) and sylvester_pd(shift(Mi, low))  # each bound proved, independently
    # valid certificates get a proved gamma; here gamma is within ~1e-21 of 1 and the bound is still proved
    g2 = result.gamma_squared_upper
    assert g2 is not None
    for r in THIN:
        assert sylvester_pd(sub(tuple(tuple(g2 * x for x in row) for row in P), congruence(PAPER.A_exact(r), P)))


def test_a_non_positive_definite_P_is_named_even_when_float_calls_it_positive():
    # P itself is the adversarial matrix: exactly singular PSD, float estimate +6.7e-16
    P = rotated(Q_UP, (0, 2, 5))
    assert min_eig_estimate(P) > 0  # premise
    result = check_matrix(PAPER, (F(1, 10), F(4)), P)
    assert not result.valid and result.reasons[0] == "P is not positive definite (an LDL^T pivot is <= 0)"
    assert result.gamma is None  # no gamma for a P that is not > 0
    assert result.lambda_min_P_lower < 0


def test_a_non_symmetric_P_is_rejected_with_its_reason():
    P = ((F(2), F(1), 0), (F(0), F(2), 0), (0, 0, F(2)))
    result = check_matrix(PAPER, (F(1, 10), F(4)), P)
    assert not result.valid and result.reasons[:2] == (
        "P is not symmetric",
        "P is not positive definite (an LDL^T pivot is <= 0)",
    )


# --- gamma: the float estimate is too small -----------------------------------------------------------
#: The exactly verified certificates certify.engine.decide.certify_interval issued for k1 = 10, k2 = 100,
#: rho in [0.1, 4], written out so the tests do not depend on the solver.  At these Tc the contraction
#: factor is within ~1e-8 of 1 and the float generalised eigenvalue solve of gamma^2 errs *low*.
P_TC = {
    "1e-8": [
        [
            "2485621174803/2500000000000",
            "-20911717793905173359/500000000000000000000",
            "-34104145326641/500000000000000000000",
        ],
        [
            "-20911717793905173359/500000000000000000000",
            "28757598662040742817/5000000000000000000000",
            "-31794493779401/5000000000000000000000",
        ],
        [
            "-34104145326641/500000000000000000000",
            "-31794493779401/5000000000000000000000",
            "11532095863197/1000000000000000000000",
        ],
    ],
    "1e-7": [
        [
            "4971241823191/5000000000000",
            "-1045579020967269503/25000000000000000000",
            "-17051937605497/25000000000000000000",
        ],
        [
            "-1045579020967269503/25000000000000000000",
            "718941487403243781/125000000000000000000",
            "-63532454995609/1000000000000000000000",
        ],
        [
            "-17051937605497/25000000000000000000",
            "-63532454995609/1000000000000000000000",
            "11526374134097/100000000000000000000",
        ],
    ],
}


def _certificate(Tc):
    return Certificate(SampledSystem("10", "100", Tc), (F(1, 10), F(4)), P_TC[Tc])


def _true_gamma_squared(cert) -> mpmath.mpf:
    """max_i lambda_max(P^{-1} A_i^T P A_i) at 60 digits (mpmath Cholesky; no float64)."""
    with mpmath.workdps(60):
        m = lambda X: mpmath.matrix([[mpmath.mpf(x.numerator) / x.denominator for x in row] for row in X])
        Li = mpmath.inverse(mpmath.cholesky(m(cert.P)))
        return max(
            max(mpmath.eigsy(Li * m(congruence(cert.system.A_exact(r), cert.P)) * Li.T, eigvals_only=True))
            for r in cert.rho
        )


def _proves_gamma_squared(cert, g2) -> bool:
    return all(
        sylvester_pd(
            sub(tuple(tuple(g2 * x for x in row) for row in cert.P), congruence(cert.system.A_exact(r), cert.P))
        )
        for r in cert.rho
    )


@pytest.mark.parametrize("Tc, estimate_too_small", [("1e-8", True), ("1e-7", False)])
def test_proved_gamma_is_above_the_truth_where_the_estimate_is_not(Tc, estimate_too_small):
    cert = _certificate(Tc)
    result = verify(cert)
    assert result.valid
    true_g2 = _true_gamma_squared(cert)
    est = gamma_estimate(cert.system, cert.rho, cert.P)
    assert est == result.gamma
    if estimate_too_small:  # Tc = 1e-8: "gamma <= the float estimate" would be a false statement
        with mpmath.workdps(60):
            assert mpmath.mpf(est) < mpmath.sqrt(true_g2), "premise: the float gamma is too small"
        assert not _proves_gamma_squared(cert, F(est) ** 2)
    g2 = result.gamma_squared_upper
    assert _proves_gamma_squared(cert, g2)  # proved independently of linalg
    with mpmath.workdps(60):
        assert mpmath.mpf(g2.numerator) / g2.denominator > true_g2
        assert 1 - mpmath.mpf(g2.numerator) / g2.denominator > (1 - true_g2) * (1 - mpmath.mpf(10) ** -4)  # tight
    g = result.gamma_upper_exact
    assert g * g >= g2 and g < 1 and result.gamma_upper == float(g)
    # the printed statement: "gamma <= 0.99999999..." rounded *up*
    shown = repr(result).split("gamma <= ")[1].rstrip(">")
    assert F(shown) >= g and shown == format_upper_bound(g, 10)


def test_first_backoff_above_a_too_small_estimate_is_not_yet_a_proof():
    # Tc = 1e-8: the estimate errs by ~1.2e-7 of the gap 1 - gamma^2, more than the first backoff
    # (1e-7 of the gap), so gamma_squared_upper_bound must go on to its second candidate
    cert = _certificate("1e-8")
    est = gamma_estimate(cert.system, cert.rho, cert.P)
    g2e = est * est
    first = F(f"{g2e + max(1.0 - g2e, 1e-15) * 1e-7:.15e}")
    assert not _proves_gamma_squared(cert, first), "premise: the first candidate is below the true gamma^2"
    g2 = gamma_squared_upper_bound(cert.system, cert.rho, cert.P, est)
    assert g2 == F(f"{g2e + max(1.0 - g2e, 1e-15) * 1e-5:.15e}") and _proves_gamma_squared(cert, g2)
    # an estimate far too small walks all the way to the last backoff, g2 = 1: still proved (it is the LMI)
    assert gamma_squared_upper_bound(cert.system, cert.rho, cert.P, 0.5) == 1
    # and a P for which even g2 = 1 is not proved gives None, never an unproved number
    bad = Certificate(cert.system, (F(1, 10), F(200)), cert.P)  # rho_U = 200: past the frozen limit
    assert gamma_squared_upper_bound(bad.system, bad.rho, bad.P, 0.5) is None


def _ver(g2, lam_lower=None, lam=1.0):
    """A verification with the given proved gamma^2 and lambda_min lower bound (default 1)."""
    return ExactVerification(
        True, (), F(1) if lam_lower is None else lam_lower, (F(1), F(1)), lam, (1.0, 1.0), 0.5, g2, 0.0
    )


def test_gamma_upper_exact_steps_above_a_square_root_that_rounds_down():
    # float sqrt rounds to nearest: for this g2 (a 16-digit decimal, as gamma_squared_upper_bound makes
    # them) Fraction(sqrt(float(g2)))^2 < g2, so the float square root is NOT an upper bound on sqrt(g2)
    g2 = F(2486237910208069, 2500000000000000)
    naive = F(math.sqrt(float(g2)))
    assert naive * naive < g2  # premise
    g = _ver(g2).gamma_upper_exact
    assert g * g >= g2
    below = F(math.nextafter(float(g), 0))
    assert below * below < g2  # and it is the smallest float that is proved: one ulp less is not
    assert _ver(None).gamma_upper_exact is None and _ver(None).gamma_upper is None


def test_iss_constant_from_estimates_is_too_small_and_the_proved_one_above_the_truth():
    # (iss): K = sqrt(B^T P B) / (sqrt(lambda_min P) (1 - gamma)), B = e_2.  At Tc = 1e-8, 1 - gamma ~ 1.3e-9,
    # so the float gamma's error (too small, see above) is a relative error ~1e-7 in 1 - gamma: the
    # constant evaluated at the float estimates is too small; the proved one (exact lambda_min lower bound,
    # exact gamma upper bound, K^2 evaluated in rationals, rounded up) is above the truth.
    cert = _certificate("1e-8")
    ver = verify(cert)
    proved = proved_iss_constant(ver, cert.P)
    with mpmath.workdps(60):
        from _adversarial import true_min_eig

        lam = true_min_eig(cert.P)
        gam = mpmath.sqrt(_true_gamma_squared(cert))
        p22 = mpmath.mpf(cert.P[1][1].numerator) / cert.P[1][1].denominator
        true_K = mpmath.sqrt(p22 / lam) / (1 - gam)
        from_estimates = mpmath.sqrt(mpmath.mpf(float(cert.P[1][1])) / mpmath.mpf(ver.lambda_min_P)) / (
            1 - mpmath.mpf(ver.gamma)
        )
        assert from_estimates < true_K, "premise: the float path's (iss) constant is too small"
        assert proved > true_K
        assert proved < true_K * (1 + mpmath.mpf(10) ** -3)  # and tight
    assert proved_iss_constant(_ver(F(1)), cert.P) is None  # gamma bound 1: no constant
    assert proved_iss_constant(_ver(F(1, 4), lam_lower=F(0)), cert.P) is None  # lambda_min bound 0: no constant
    assert proved_iss_constant(_ver(F(1, 4), lam_lower=F(-1)), cert.P) is None
    assert proved_iss_constant(_ver(None), cert.P) is None
    # hand case: P = I, lambda_min >= 1, gamma^2 <= 1/4 (gamma <= 1/2): K = sqrt(1/1)/(1 - 1/2) = 2, rounded up
    eye = ((F(1), 0, 0), (0, F(1), 0), (0, 0, F(1)))
    K = proved_iss_constant(_ver(F(1, 4)), eye)
    assert 2 < K <= math.nextafter(math.nextafter(2.0, 3), 3)


def test_g_bar_is_the_vertex_maximum_and_the_ultimate_bound_rounds_up():
    s = PAPER
    # g = Tc (-k2 rho nu + a eps_u): |g| is largest at rho = rho_U, |nu| = nu_bar, a = a_max, signs aligned
    gb = g_bar(s, ("0.1", "4"), "0.3", "0.7", "5")
    assert gb == F(1, 10**4) * (100 * 4 * F(3, 10) + 5 * F(7, 10))
    assert g_bar(s, ("0.1", "4"), "0", "0.7", "5") == F(1, 10**4) * 5 * F(7, 10)  # the a eps_u vertex alone
    assert g_bar(s, ("0.1", "4"), "0.3", "0", "5") == F(1, 10**4) * 100 * 4 * F(3, 10)  # the nu vertex alone

    class Iss:
        constant = 12134.000000000002  # a float with a long exact expansion: the product must round up

    bound = ultimate_bound(s, ("0.1", "4"), "0.3", "0.7", "5", iss=Iss())
    assert bound.g_bar == gb and bound.constant == Iss.constant
    assert F(bound.bound) >= F(Iss.constant) * gb
    assert F(bound.bound) <= F(Iss.constant) * gb * (1 + F(1, 10**15))


def test_printed_lower_bounds_of_a_valid_certificate_are_rounded_down():
    cert = _certificate("1e-7")
    result = verify(cert)
    text = repr(result)
    lam = F(text.split("lambda_min(P) >= ")[1].split(",")[0])
    assert lam <= result.lambda_min_P_lower and lam == F(format_lower_bound(result.lambda_min_P_lower, 6))
    ends = text.split("endpoint margins >= ")[1].split(";")[0].split(", ")
    assert [F(e) for e in ends] == [F(format_lower_bound(m, 6)) for m in result.endpoint_margin_lower]
    assert all(F(e) <= m for e, m in zip(ends, result.endpoint_margin_lower))
    doc = result.to_json()
    assert F(doc["lambda_min_P_lower"]) == result.lambda_min_P_lower  # exact in JSON
    assert F(doc["gamma_squared_upper"]) == result.gamma_squared_upper and doc["gamma_upper"] == result.gamma_upper
    assert doc["valid"] is True and doc["reasons"] == []


def test_best_gamma_reports_the_proved_bound_not_the_estimate():
    # best_gamma optimises P (a solver search) and reports gamma for the P it proved: the number printed
    # as "best gamma" must be the exact verification's upper bound, whose square is >= the proved gamma^2;
    # the float estimate of the same P is below it (gamma_squared_upper_bound steps up from it)
    from certify.engine.contraction import best_gamma

    best = best_gamma(PAPER, ("0.1", "4"))
    assert best.gamma == best.verification.gamma_upper and best.gamma_squared == best.verification.gamma_squared_upper
    assert F(best.gamma) ** 2 >= best.gamma_squared and _proves_gamma_squared(best.certificate, best.gamma_squared)
    assert best.verification.gamma < best.gamma < 1


def test_g_and_B_of_the_shipped_derivation_are_the_papers():
    # (g) g_k = Tc (-k2 rho nu_k + a eps_u,k) and (forced) B = e_2, evaluated at values where every term
    # matters (the lru_cached forcing_vector() could hide a changed forcing_B from a test that calls it)
    from certify import derived

    Tc, k2, rho, nu, a, eps = F(1, 10**4), F(100), F(37, 10), F(3, 7), F(5, 2), F(-2, 9)
    assert derived.g_of_residuals(Tc, k2, rho, nu, a, eps) == -Tc * k2 * rho * nu + Tc * a * eps
    assert derived.g_of_residuals(Tc, k2, rho, nu, a, F(0)) == -Tc * k2 * rho * nu
    assert tuple(derived.forcing_B()) == (0, 1, 0)
    # K^2 of (iss) with B = e_2: p22 / (lambda_min (1 - gamma)^2), in exact arithmetic
    assert derived.iss_gain_squared(F(9), F(1), F(2), F(5), F(3), F(7), F(2), F(1, 3)) == F(5) / (2 * F(2, 3) ** 2)


def test_g_bar_with_a_max_below_one_and_its_errors_name_the_parameter():
    s = PAPER
    # a_max = 1/2 < 1: the vertex a = a_max, not a = 1, is the corner of the box
    assert g_bar(s, ("0.1", "4"), "0.3", "0.7", "0.5") == F(1, 10**4) * (100 * 4 * F(3, 10) + F(1, 2) * F(7, 10))
    from certify.errors import ParameterError

    for args, name in (
        (("-1", "1", "1"), "nu_bar must be >= 0"),
        (("1", "-1", "1"), "eps_u_bar must be >= 0"),
        (("1", "1", "0"), "a_max must be > 0"),
    ):
        with pytest.raises(ParameterError, match="^" + name):
            g_bar(s, ("0.1", "4"), *args)
    with pytest.raises(ParameterError, match="^rho interval must satisfy lower < upper"):
        g_bar(s, ("4", "0.1"), "1", "1", "1")


def test_ultimate_bound_without_a_given_iss_optimises_it_and_keeps_it():
    s = PAPER
    bound = ultimate_bound(s, ("0.1", "4"), "1", "10", "10")
    assert bound is not None and bound.iss is not None and bound.constant == bound.iss.constant
    assert bound.g_bar == F(1, 20) and F(bound.bound) >= F(bound.constant) * F(1, 20)
    assert bound.iss.verification.valid and bound.constant == proved_iss_constant(
        bound.iss.verification, bound.iss.certificate.P
    )

    class Iss:
        constant = 3.0

    given = Iss()
    assert ultimate_bound(s, ("0.1", "4"), "1", "10", "10", iss=given).iss is given
    assert ultimate_bound(s, ("0.1", "100.8"), "1", "10", "10") is None  # not certifiable: no bound


def test_printed_verification_text_pinned():
    cert = _certificate("1e-7")
    result = verify(cert)
    lam = format_lower_bound(result.lambda_min_P_lower, 6)
    ends = ", ".join(format_lower_bound(m, 6) for m in result.endpoint_margin_lower)
    gam = format_upper_bound(result.gamma_upper_exact, 10)
    assert (
        repr(result) == f"<ExactVerification VALID: lambda_min(P) >= {lam}, endpoint margins >= {ends}; gamma <= {gam}>"
    )
    # valid but without a proved gamma (possible when no backoff proves one): no gamma clause at all
    no_gamma = ExactVerification(
        True, (), result.lambda_min_P_lower, result.endpoint_margin_lower, 1.0, (1.0, 1.0), None, None, 0.0
    )
    assert repr(no_gamma) == f"<ExactVerification VALID: lambda_min(P) >= {lam}, endpoint margins >= {ends}>"
    bad = ExactVerification(False, ("first", "second"), F(0), (F(0), F(0)), 0.0, (0.0, 0.0), None, None, 0.0)
    assert repr(bad) == "<ExactVerification INVALID: first; second>"
    assert bad._repr_markdown_() == "**ExactVerification** INVALID: first; second"
