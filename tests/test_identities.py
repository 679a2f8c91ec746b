"""Property tests of every identity of the paper on simulated sampled-plant data.

Each derived expression is compiled once through ``certify.codegen.to_function``
(the only path from the derivations to numbers) and evaluated

* on ``Fraction``s, where it must equal the value computed from the defining
  equations *exactly*, and
* on floats, where it must agree with that exact value within a first-order
  forward-error bound (see ``FLOAT_ERROR_FACTOR``).

The "oracle" side of every check is the paper's definition written out in the
test (the sampled plant of the benchmark, the privileged expert, w = a x2 + d,
...), never the derived result being tested.  The inequalities (labelbound),
(iss) and (rhobound) are tested on data that satisfies their assumptions.
"""

from __future__ import annotations

import math
from fractions import Fraction as F

import numpy as np
import pytest
import scipy.linalg as sl
import sympy as sp
from _lazy import Lazy
from _strategies import fractions as fractions_strategy
from certify.derivations import convexity, get, identification, iss, labels, observer
from certify.derivations.factorization import dx2_k, expert_action, q_k, structured_action
from certify.derivations.forced import eps_u, forcing_direction, forcing_magnitude, nu
from certify.derivations.symbols import (
    Tc,
    a,
    a_k,
    alpha,
    alpha_hat,
    d,
    d_k,
    dx1_k,
    e_k,
    k1,
    k2,
    rho,
    u_k,
    u_km1,
    w_k,
    w_km1,
    x1_km1,
    x2_k,
    x2_km1,
)
from hypothesis import HealthCheck, Phase, assume, example, find, given, settings
from hypothesis import strategies as st

from certify.codegen import to_function
from certify.engine.system import SampledSystem

# Forward error of evaluating a sum of at most ~20 products of at most ~8 rounded
# factors, each input itself rounded to double, is below (number of operations) * eps
# times the sum of the absolute values of the terms; 1000 covers that count with room.
FLOAT_ERROR_FACTOR = 1000 * np.finfo(float).eps

FAST = settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
SLOW = settings(
    max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much]
)


# --------------------------------------------------------------------------- compiled derived expressions
class Compiled:
    """A derived expression compiled for exact and float use, with its float error scale."""

    def __init__(self, expr, args, name):
        self.args = tuple(args)
        self.f = to_function(expr, self.args, name)
        num, den = sp.fraction(sp.together(expr))
        self.num_terms = to_function(tuple(sp.Add.make_args(sp.expand(num))), self.args, name + "_num")
        self.den_terms = to_function(tuple(sp.Add.make_args(sp.expand(den))), self.args, name + "_den")

    def exact(self, *values):
        out = self.f(*values)
        assert all(isinstance(v, (F, int)) for v in values), "exact evaluation needs Fractions"
        return F(out)

    def check(self, expected, *values):
        """Exact equality on Fractions, and the float value within the forward-error bound."""
        assert self.exact(*values) == expected
        floats = [float(v) for v in values]
        approx = self.f(*floats)
        den = sum(self.den_terms(*values))
        # first-order bound: (sum |num terms| + |value| * sum |den terms|) / |den|
        scale = (
            sum(abs(t) for t in self.num_terms(*values)) + abs(expected) * sum(abs(t) for t in self.den_terms(*values))
        ) / abs(den)
        assert abs(approx - float(expected)) <= FLOAT_ERROR_FACTOR * float(scale) + 1e-300, (approx, expected, scale)


def result(label):
    return get(label).result


X1D = Lazy(lambda: Compiled(result("x1d"), (x1_km1, Tc, a_k, x2_km1, d_k), "x1d"))
X2D = Lazy(lambda: Compiled(result("x2d"), (x2_km1, Tc, u_km1), "x2d"))
DXID = Lazy(lambda: Compiled(result("dxid"), (a_k, x2_km1, d_k), "dxid"))
DREPLACE = Lazy(lambda: Compiled(result("dreplace"), (dx1_k, a_k, x2_km1), "dreplace"))
X2RFACT = Lazy(lambda: Compiled(result("x2rfact"), (alpha, k1, e_k, dx1_k, x2_km1), "x2rfact"))
FACTOR = Lazy(lambda: Compiled(result("factor"), (alpha, k1, k2, e_k, dx1_k, x2_k, x2_km1), "factor"))
QDELTA = Lazy(lambda: Compiled(result("qdelta"), (alpha, k2, q_k, dx2_k), "qdelta"))
# (x2r), (up)
EXPERT = Lazy(lambda: Compiled(expert_action(e_k, x2_k, d_k, a_k), (k1, k2, e_k, x2_k, d_k, a_k), "expert"))
STUDENT = Lazy(
    lambda: Compiled(
        structured_action(e_k, dx1_k, x2_k, x2_km1, alpha_hat), (k1, k2, e_k, dx1_k, x2_k, x2_km1, alpha_hat), "student"
    )
)
ACTIONERR = Lazy(lambda: Compiled(result("actionerr"), (k2, q_k, alpha_hat, alpha), "actionerr"))
WINDOWREG = Lazy(lambda: Compiled(result("windowreg"), (a, identification.x2_jm1, d), "windowreg"))
TWOSAMPLE_ARGS = (identification.dx1_i, identification.dx1_j, identification.x2_im1, identification.x2_jm1)
TWOSAMPLE = Lazy(lambda: Compiled(result("twosample"), TWOSAMPLE_ARGS, "twosample"))
TWOSAMPLE_D = Lazy(lambda: Compiled(identification.two_sample_solution()[1], TWOSAMPLE_ARGS, "twosample_d"))
ALPHAU = Lazy(lambda: Compiled(result("alphau"), (labels.u_p, k2, dx2_k, q_k), "alphau"))
LABELNOISE = Lazy(lambda: Compiled(result("labelnoise"), (labels.u_noise, labels.nu, alpha, k2, q_k), "labelnoise"))
_abs_u = sp.Symbol("abs_u", nonnegative=True)
LABELBOUND = Lazy(
    lambda: Compiled(
        result("labelbound").subs(sp.Abs(labels.u_noise), _abs_u),
        (_abs_u, k2, labels.alpha_U, labels.nu_bar, labels.q_min),
        "labelbound",
    )
)
WRHO = Lazy(lambda: Compiled(result("wrho"), (w_km1,), "wrho"))
EREC = Lazy(lambda: Compiled(result("erec"), (e_k, Tc, w_k), "erec"))
AU = Lazy(lambda: Compiled(result("au"), (k1, k2, rho, e_k, w_k, w_km1), "au"))
WREC = Lazy(lambda: Compiled(result("wrec"), (w_k, Tc, a, u_k), "wrec"))
G = Lazy(lambda: Compiled(forcing_magnitude(), (Tc, k2, rho, nu, a, eps_u), "g"))
JUMP = Lazy(lambda: Compiled(result("jump"), (x2_k, observer.delta_a, observer.delta_d), "jump"))
LUMPED = Lazy(lambda: Compiled(result("lumpedd"), (a, observer.x2, d), "lumpedd"))
DOBERROR = Lazy(
    lambda: Compiled(result("doberror"), (a, observer.u, observer.d_dot, observer.L, observer.d_tilde), "doberror")
)
RHOBOUND = Lazy(lambda: Compiled(result("rhobound"), (iss.a_U, iss.eps_alpha), "rhobound"))
B_DIRECTION = Lazy(lambda: tuple(int(b) for b in forcing_direction()))


# --------------------------------------------------------------------------- strategies
def fractions(lo, hi, den=1000):
    return fractions_strategy(min_value=F(lo), max_value=F(hi), max_denominator=den)


gains = st.sampled_from([F(1, 100), F(1), F(10), F(100), F(1000)]) | fractions(F(1, 100), 1000)
# sample periods down to 1e-6 s, with the paper's 1e-4 and the decades around it as explicit cases
periods = st.sampled_from([F(1, 10**6), F(1, 10**5), F(1, 10**4), F(1, 10**3), F(1, 100)]) | fractions(
    F(1, 10**6), F(1, 10), 10**6
)
# a > 0: tiny, near 0.1 from both sides, 1, 12, and a broad range
input_gains = st.sampled_from(
    [F(1, 10**6), F(1, 10), F(1, 10) - F(1, 10**6), F(1, 10) + F(1, 10**6), F(1), F(12)]
) | fractions(F(1, 10**6), 100, 10**6)
disturbances = st.sampled_from([F(0)]) | fractions(-(10**4), 10**4)
states = st.sampled_from([F(0)]) | fractions(-1000, 1000)
actions = st.sampled_from([F(0), F(12000), F(-12000)]) | fractions(-12000, 12000, 100)
estimates = st.sampled_from([F(1, 2), F(1), F(12), F(10)]) | fractions(F(1, 2), 12)
histories = st.lists(st.tuples(input_gains, disturbances, actions), min_size=2, max_size=6)


def simulate(x1_0, x2_0, steps, T):
    """The benchmark's sampled plant (paper, appendix): x1 integrates a_k x2 + d_k with the
    *previous* x2 over the step, x2 integrates the held input.  Exact on Fractions."""
    x1, x2 = [x1_0], [x2_0]
    for a_step, d_step, u_prev in steps:
        x1.append(x1[-1] + T * (a_step * x2[-1] + d_step))
        x2.append(x2[-1] + T * u_prev)
    return x1, x2


# --------------------------------------------------------------------------- (x1d), (x2d), (dxid)
@FAST
@given(states, states, histories, periods)
def test_sampled_timing_and_backward_difference(x1_0, x2_0, steps, T):
    x1, x2 = simulate(x1_0, x2_0, steps, T)
    for k in range(1, len(x1)):
        a_step, d_step, u_prev = steps[k - 1]
        X1D.check(x1[k], x1[k - 1], T, a_step, x2[k - 1], d_step)
        X2D.check(x2[k], x2[k - 1], T, u_prev)
        DXID.check((x1[k] - x1[k - 1]) / T, a_step, x2[k - 1], d_step)


@FAST
@given(states, states, input_gains, disturbances, actions.filter(lambda u: u != 0), periods)
def test_exact_zero_order_hold_is_not_the_benchmark_timing(x1_0, x2_0, a_step, d_step, u_prev, T):
    """(x1d) is the benchmark's evaluation order, an assumption: integrating the held input
    exactly (x2 ramps over the step) adds a_k Tc^2 u_{k-1}/2, so (dxid) would be off by a_k Tc u/2."""
    x1_exact_zoh = x1_0 + T * (a_step * x2_0 + d_step) + a_step * T * T * u_prev / 2
    gap = x1_exact_zoh - X1D.exact(x1_0, T, a_step, x2_0, d_step)
    assert gap == a_step * T * T * u_prev / 2 != 0


# --------------------------------------------------------------------------- (dreplace) ... (qdelta), (actionerr)
@FAST
@given(states, states, histories, periods, gains, gains, fractions(-10, 10), estimates)
def test_disturbance_elimination_and_exact_factorization(x1_0, x2_0, steps, T, g1, g2, r, a_hat):
    x1, x2 = simulate(x1_0, x2_0, steps, T)
    for k in range(1, len(x1)):
        a_step, d_step, _ = steps[k - 1]  # (a_k, d_k) held on the interval ending at k
        dx1 = (x1[k] - x1[k - 1]) / T
        e = r - x1[k]
        DREPLACE.check(d_step, dx1, a_step, x2[k - 1])
        X2RFACT.check((g1 * e - d_step) / a_step, 1 / a_step, g1, e, dx1, x2[k - 1])  # (x2r)
        u_expert = EXPERT.exact(g1, g2, e, x2[k], d_step, a_step)
        FACTOR.check(u_expert, 1 / a_step, g1, g2, e, dx1, x2[k], x2[k - 1])
        q, dx2 = g1 * e - dx1, x2[k - 1] - x2[k]
        QDELTA.check(u_expert, 1 / a_step, g2, q, dx2)
        # (actionerr): the student with estimate a_hat minus the privileged expert
        u_student = STUDENT.exact(g1, g2, e, dx1, x2[k], x2[k - 1], a_hat)
        ACTIONERR.check(u_student - u_expert, g2, q, a_hat, 1 / a_step)


def test_factorization_fails_with_x2k_in_place_of_x2km1():
    """The paper's negative property: with x_{2,k} in place of x_{2,k-1} in the timing, the
    factorization is not an identity.  Search simulated data for a counterexample."""
    wrong = Compiled(result("factor").subs(x2_km1, x2_k), (alpha, k1, k2, e_k, dx1_k, x2_k, x2_km1), "wrong_factor")

    def mismatch(case):
        x1_0, x2_0, steps, T, g1, g2, r = case
        x1, x2 = simulate(x1_0, x2_0, steps, T)
        a_step, d_step, _ = steps[0]
        e, dx1 = r - x1[1], (x1[1] - x1[0]) / T
        return wrong.exact(1 / a_step, g1, g2, e, dx1, x2[1], x2[0]) != EXPERT.exact(g1, g2, e, x2[1], d_step, a_step)

    case = find(
        st.tuples(states, states, histories, periods, gains, gains, fractions(-10, 10)),
        mismatch,
        settings=settings(database=None, phases=[Phase.generate]),
    )  # any counterexample; no shrinking
    x1_0, x2_0, steps, T, g1, g2, r = case
    x1, x2 = simulate(x1_0, x2_0, steps, T)
    a_step, d_step, u_prev = steps[0]
    e, dx1 = r - x1[1], (x1[1] - x1[0]) / T
    u_expert = EXPERT.exact(g1, g2, e, x2[1], d_step, a_step)
    # the error is exactly k2 (x_{2,k} - x_{2,k-1}) = k2 Tc u_{k-1}: the one-sample timing shift
    assert u_expert - wrong.exact(1 / a_step, g1, g2, e, dx1, x2[1], x2[0]) == -g2 * T * u_prev != 0
    # ... while the correct factorization is exact on the same counterexample
    assert FACTOR.exact(1 / a_step, g1, g2, e, dx1, x2[1], x2[0]) == u_expert
    # and symbolically: the substituted form differs from (factor) by k2 (x_{2,k-1} - x_{2,k})
    assert sp.simplify(result("factor") - result("factor").subs(x2_km1, x2_k) - k2 * (x2_km1 - x2_k)) == 0


# --------------------------------------------------------------------------- (windowreg), (twosample)
@FAST
@given(states, states, input_gains, disturbances, st.lists(actions, min_size=2, max_size=6), periods)
def test_window_regression_and_two_sample_gain(x1_0, x2_0, a_c, d_c, inputs, T):
    x1, x2 = simulate(x1_0, x2_0, [(a_c, d_c, u) for u in inputs], T)
    dx1 = {j: (x1[j] - x1[j - 1]) / T for j in range(1, len(x1))}
    for j in dx1:
        WINDOWREG.check(dx1[j], a_c, x2[j - 1], d_c)
    pairs = [(i, j) for i in dx1 for j in dx1 if i < j and x2[i - 1] != x2[j - 1]]
    for i, j in pairs:
        TWOSAMPLE.check(a_c, dx1[i], dx1[j], x2[i - 1], x2[j - 1])
        TWOSAMPLE_D.check(d_c, dx1[i], dx1[j], x2[i - 1], x2[j - 1])


def test_two_sample_gain_needs_excitation():
    """x_{2,i-1} = x_{2,j-1}: the 2x2 system is singular (its determinant step is x_{2,i-1} - x_{2,j-1})."""
    det = get("twosample").steps[2].expr
    assert det.subs(identification.x2_im1, identification.x2_jm1) == 0
    with pytest.raises(ZeroDivisionError):
        TWOSAMPLE.exact(F(3), F(3), F(2), F(2))


# --------------------------------------------------------------------------- (alphau), (labelnoise), (labelbound)
@FAST
@given(states, states, histories, periods, gains, gains, fractions(-10, 10), fractions(-100, 100), fractions(-10, 10))
def test_action_label_and_its_noise(x1_0, x2_0, steps, T, g1, g2, r, u_noise, nu_k):
    x1, x2 = simulate(x1_0, x2_0, steps, T)
    for k in range(1, len(x1)):
        a_step, d_step, _ = steps[k - 1]
        dx1, e = (x1[k] - x1[k - 1]) / T, r - x1[k]
        q, dx2 = g1 * e - dx1, x2[k - 1] - x2[k]
        u_expert = EXPERT.exact(g1, g2, e, x2[k], d_step, a_step)
        if q != 0:
            ALPHAU.check(1 / a_step, u_expert, g2, dx2, q)  # the label recovers alpha = 1/a exactly
        q_measured = g1 * e - (dx1 + nu_k)  # q from the noisy derivative
        if q_measured != 0:
            noisy_label = ALPHAU.exact(u_expert + u_noise, g2, dx2, q_measured)
            LABELNOISE.check(noisy_label - 1 / a_step, u_noise, nu_k, 1 / a_step, g2, q)


@st.composite
def label_bound_cases(draw):
    q_min = draw(fractions(F(1, 10**6), 1000, 10**6))
    q = draw(fractions(q_min, 10 * q_min + 1, 10**6)) * draw(st.sampled_from([1, -1]))
    nu_bar = q_min * draw(fractions(0, F(999999, 10**6), 10**6))  # nu_bar < q_min, reaching it closely
    nu_k = nu_bar * draw(fractions(-1, 1))
    alpha_U = draw(st.sampled_from([F(12)]) | fractions(F(1, 10), 100))
    alpha_k = alpha_U * draw(st.sampled_from([F(1)]) | fractions(F(1, 1000), 1))
    return q_min, q, nu_bar, nu_k, alpha_U, alpha_k, draw(gains), draw(fractions(-1000, 1000))


@FAST
@given(label_bound_cases())
def test_label_bound_holds_under_its_assumptions(case):
    q_min, q, nu_bar, nu_k, alpha_U, alpha_k, g2, u_noise = case
    error = LABELNOISE.exact(u_noise, nu_k, alpha_k, g2, q)
    bound = LABELBOUND.exact(abs(u_noise), g2, alpha_U, nu_bar, q_min)
    assert abs(error) <= bound


def test_label_bound_is_attained():
    """The bound is sharp: |q| = q_min, nu = nu_bar with the sign of q, alpha = alpha_U and
    u_noise of the sign of q make every inequality step an equality."""
    q_min, nu_bar, alpha_U, g2, u_noise = F(1), F(1, 2), F(12), F(100), F(30)
    error = LABELNOISE.exact(
        u_noise, nu_bar, alpha_U, g2, q_min
    )  # q - nu = q_min - nu_bar, same signs in the numerator
    assert error == LABELBOUND.exact(abs(u_noise), g2, alpha_U, nu_bar, q_min)


# --------------------------------------------------------------------------- closed loop: (wrho) ... (Ad), (forced), (g)
@st.composite
def closed_loop_cases(draw):
    T = draw(periods)
    return dict(
        T=T,
        g1=draw(gains),
        g2=draw(gains),
        a=draw(input_gains),
        d=draw(disturbances),
        r=draw(fractions(-10, 10)),
        x1_0=draw(states),
        x2_0=draw(states),
        x2_prev=draw(states),
        a_hats=draw(st.lists(estimates, min_size=3, max_size=5)),
        nus=draw(st.lists(st.sampled_from([F(0)]) | fractions(-10, 10), min_size=5, max_size=5)),
        eps=draw(st.lists(st.sampled_from([F(0)]) | fractions(-100, 100), min_size=5, max_size=5)),
    )


def run_closed_loop(c, forced):
    """The sampled plant with the structured student (studentlaw, unsaturated), a and d
    constant; with ``forced`` the student sees delta x1 + nu_k and its action gets + eps_k."""
    T, a_c, d_c = c["T"], c["a"], c["d"]
    # x1 at step 0 is consistent with the x2 held before it: x1_0 = x1_{-1} + T (a x2_{-1} + d)
    x1, x2 = [c["x1_0"] - T * (a_c * c["x2_prev"] + d_c), c["x1_0"]], [c["x2_prev"], c["x2_0"]]
    us = []
    for k, a_hat in enumerate(c["a_hats"], start=1):
        dx1 = (x1[k] - x1[k - 1]) / T + (c["nus"][k - 1] if forced else 0)
        u = STUDENT.exact(c["g1"], c["g2"], c["r"] - x1[k], dx1, x2[k], x2[k - 1], a_hat) + (
            c["eps"][k - 1] if forced else 0
        )
        us.append(u)
        x1.append(x1[k] + T * (a_c * x2[k] + d_c))
        x2.append(x2[k] + T * u)
    w = [a_c * v + d_c for v in x2]  # (wrho)
    e = [c["r"] - v for v in x1]
    return x1, x2, w, e, us


@FAST
@given(closed_loop_cases())
@example(
    c={  # found on a fresh clone: 1 - rho = 1e-5 cancels in the float evaluation of A_d
        "T": F(1, 1000),
        "g1": F(1, 100),
        "g2": F(1000),
        "a": F(99999, 1000000),
        "d": F(0),
        "r": F(0),
        "x1_0": F(0),
        "x2_0": F(1),
        "x2_prev": F(0),
        "a_hats": [F(1, 2), F(10), F(1, 2)],
        "nus": [F(0)] * 5,
        "eps": [F(0)] * 5,
    }
)
def test_augmented_recursion_on_the_simulated_closed_loop(c):
    T, a_c = c["T"], c["a"]
    x1, x2, w, e, us = run_closed_loop(c, forced=False)
    system = SampledSystem(c["g1"], c["g2"], T)
    for k, a_hat in enumerate(c["a_hats"], start=1):
        rho_k = a_c * a_hat  # (wrho)
        WRHO.check((x1[k] - x1[k - 1]) / T, w[k - 1])
        EREC.check(e[k + 1], e[k], T, w[k])
        AU.check(a_c * us[k - 1], c["g1"], c["g2"], rho_k, e[k], w[k], w[k - 1])
        WREC.check(w[k + 1], w[k], T, a_c, us[k - 1])
        xi, xi_next = (e[k], w[k], w[k - 1]), (e[k + 1], w[k + 1], w[k])
        A = system.A_exact(rho_k)
        assert tuple(sum(A[i][j] * xi[j] for j in range(3)) for i in range(3)) == xi_next  # (augrec), (Ad)
        A_float = system.A(float(rho_k))
        # The float entries of A_d are themselves evaluated in floats: 1 - Tc k2 and Tc k2 (1 - rho)
        # cancel (rho = 0.99999 gives 1 - rho = 1e-5 with relative error eps/1e-5), so the error
        # model uses the absolute sum of the terms of each entry, not |A|: a few eps of
        # |terms| @ |xi| bounds evaluation, input rounding and the matrix-vector product together.
        Tf, k1f, k2f, rf = float(T), float(c["g1"]), float(c["g2"]), float(rho_k)
        terms = np.array([[1, Tf, 0], [Tf * k1f * k2f * rf, 1 + Tf * k2f, Tf * k2f * (1 + rf)], [0, 1, 0]])
        scale = terms @ np.abs(np.array(xi, dtype=float))
        assert np.all(
            np.abs(A_float @ np.array(xi, dtype=float) - np.array(xi_next, dtype=float))
            <= 8 * np.finfo(float).eps * scale + 1e-300
        )


@FAST
@given(closed_loop_cases())
def test_forced_recursion_with_derivative_and_action_errors(c):
    T, a_c = c["T"], c["a"]
    x1, x2, w, e, us = run_closed_loop(c, forced=True)
    system = SampledSystem(c["g1"], c["g2"], T)
    for k, a_hat in enumerate(c["a_hats"], start=1):
        rho_k = a_c * a_hat
        xi, xi_next = (e[k], w[k], w[k - 1]), (e[k + 1], w[k + 1], w[k])
        A = system.A_exact(rho_k)
        g_k = G.exact(T, c["g2"], rho_k, c["nus"][k - 1], a_c, c["eps"][k - 1])
        predicted = tuple(sum(A[i][j] * xi[j] for j in range(3)) + B_DIRECTION[i] * g_k for i in range(3))
        assert predicted == xi_next  # (forced), (g)
        # g_k is the whole forcing: the w component of xi_{k+1} - A xi_k
        G.check(
            xi_next[1] - sum(A[1][j] * xi[j] for j in range(3)),
            T,
            c["g2"],
            rho_k,
            c["nus"][k - 1],
            a_c,
            c["eps"][k - 1],
        )


# --------------------------------------------------------------------------- (jump), (lumpedd), (doberror)
@FAST
@given(states, input_gains, input_gains, disturbances, disturbances)
def test_jump_of_w_at_a_regime_change(x2_now, a_before, a_after, d_before, d_after):
    w_before, w_after = a_before * x2_now + d_before, a_after * x2_now + d_after  # (wrho), x2 continuous
    JUMP.check(w_after - w_before, x2_now, a_after - a_before, d_after - d_before)


@FAST
@given(input_gains, states, disturbances)
def test_lumped_disturbance(a_c, x2_now, d_c):
    # the true plant's x1' = a x2 + d written in the nominal form x1' = x2 + bar d
    LUMPED.check(a_c * x2_now + d_c - x2_now, a_c, x2_now, d_c)


@FAST
@given(input_gains, states, states, states, disturbances, fractions(-100, 100), actions, fractions(F(1, 100), 10**4))
def test_dob_error_rate_from_the_defining_equations(a_c, x1_now, x2_now, p_now, d_now, d_rate, u_now, gain_L):
    """Residual check of (doberror) at a state: compute d/dt tilde d from (plant), (dob), (lumpedd)."""
    d_hat = gain_L * (x1_now - p_now)  # (dob)
    d_tilde = (a_c - 1) * x2_now + d_now - d_hat  # (lumpedd), tilde d = bar d - hat d
    x1_rate, p_rate = a_c * x2_now + d_now, x2_now + d_hat  # (plant), (dob)
    d_hat_rate = gain_L * (x1_rate - p_rate)
    d_bar_rate = (a_c - 1) * u_now + d_rate  # x2' = u, a constant
    DOBERROR.check(d_bar_rate - d_hat_rate, a_c, u_now, d_rate, gain_L, d_tilde)
    assert d_hat_rate == gain_L * d_tilde  # first line of (doberror)


@settings(max_examples=10, deadline=None)
@given(st.floats(0.1, 10), st.floats(-5, 5), st.floats(-2, 2), st.floats(1, 50), st.floats(-3, 3))
def test_dob_error_on_a_simulated_continuous_loop(a_c, u_c, d_rate, gain_L, d0):
    """Integrate plant + observer (scipy) with constant u, d = d0 + d_rate t; tilde d must follow the
    linear ODE of (doberror), whose solution is c/L + (tilde d_0 - c/L) e^{-L t}, c = (a-1) u + d'."""
    from scipy.integrate import solve_ivp

    def rhs(t, s):
        x1v, x2v, pv = s
        d_hat = gain_L * (x1v - pv)
        return [a_c * x2v + d0 + d_rate * t, u_c, x2v + d_hat]

    s0 = [0.3, -0.2, 0.1]
    t_end = 3.0 / gain_L
    sol = solve_ivp(rhs, (0, t_end), s0, rtol=1e-11, atol=1e-12, dense_output=True)
    forcing = float(DOBERROR.f(a_c, u_c, d_rate, gain_L, 0.0))  # (a-1) u + d' from the derived rate at tilde d = 0
    for t in np.linspace(0, t_end, 7):
        x1v, x2v, pv = sol.sol(t)
        tilde = float(LUMPED.f(a_c, x2v, d0 + d_rate * t)) - gain_L * (x1v - pv)
        tilde0 = float(LUMPED.f(a_c, s0[1], d0)) - gain_L * (s0[0] - s0[2])
        expected = forcing / gain_L + (tilde0 - forcing / gain_L) * math.exp(-gain_L * t)
        # the integrator's rtol 1e-11 on states of size <= ~50 gives |error| well below 1e-7
        assert abs(tilde - expected) <= 1e-7 * (1 + abs(expected))


# --------------------------------------------------------------------------- matrix convexity (Lemma)
GAP_ARGS = Lazy(
    lambda: (
        tuple(sorted(set(convexity.symmetric_P()), key=str))
        + (convexity.rho1, convexity.rho2, convexity.lam, k1, k2, Tc)
    )
)
GAP = Lazy(lambda: to_function(tuple(convexity.matrix_convexity().result), tuple(GAP_ARGS), "convexity_gap"))


def matmul(A, B):
    return tuple(tuple(sum(A[i][m] * B[m][j] for m in range(3)) for j in range(3)) for i in range(3))


def transpose(A):
    return tuple(tuple(A[j][i] for j in range(3)) for i in range(3))


@FAST
@given(
    st.lists(fractions(-10, 10), min_size=9, max_size=9),
    gains,
    gains,
    periods,
    fractions(F(1, 1000), 20),
    fractions(F(1, 1000), 20),
    fractions(0, 1),
)
def test_matrix_convexity_expansion_on_exact_matrices(entries, g1, g2, T, r1, r2, lam):
    L = (tuple(entries[0:3]), tuple(entries[3:6]), tuple(entries[6:9]))
    P = matmul(L, transpose(L))  # P = L L^T >= 0, any symmetric PSD
    system = SampledSystem(g1, g2, T)
    A1, A2 = system.A_exact(r1), system.A_exact(r2)
    A_lam = tuple(tuple(lam * A1[i][j] + (1 - lam) * A2[i][j] for j in range(3)) for i in range(3))
    assert A_lam == system.A_exact(lam * r1 + (1 - lam) * r2)  # A_d is affine in rho
    quad = lambda A: matmul(transpose(A), matmul(P, A))
    gap = tuple(
        tuple(lam * quad(A1)[i][j] + (1 - lam) * quad(A2)[i][j] - quad(A_lam)[i][j] for j in range(3)) for i in range(3)
    )
    values = {f"p_{{{i + 1}{j + 1}}}": P[i][j] for i in range(3) for j in range(i, 3)}
    derived = GAP(*([values[str(s)] for s in GAP_ARGS[:6]] + [r1, r2, lam, g1, g2, T]))
    assert tuple(F(x) for x in derived) == tuple(x for row in gap for x in row)
    # lambda(1-lambda)(A1-A2)^T P (A1-A2) >= 0: the gap is PSD, checked by its quadratic form on basis/mixed vectors
    for v in ((1, 0, 0), (0, 0, 1), (1, 0, -1), (1, 1, 1), (g1, 0, -1)):
        assert sum(v[i] * gap[i][j] * v[j] for i in range(3) for j in range(3)) >= 0


# --------------------------------------------------------------------------- (iss) on simulated forced recursions
ISS_SQ = Lazy(
    lambda: to_function(
        iss.iss_gain_squared(), (sp.Symbol("p_{22}", real=True), iss.lambda_min, iss.gamma), "iss_gain_squared"
    )
)
_Bn = sp.Symbol("Bn", positive=True)
TRANSIENT = Lazy(
    lambda: to_function(
        iss._bound_sequence()[1].subs(sp.sqrt(sp.Symbol("p_{22}", real=True)), _Bn),
        (iss.gamma, iss.n_steps, iss.xi0_P, _Bn, iss.g_bar),
        "transient",
    )
)


def positive_definite_exact(M) -> bool:
    """Sylvester's criterion on exact rationals: all leading principal minors > 0."""
    m1 = M[0][0]
    m2 = M[0][0] * M[1][1] - M[0][1] * M[1][0]
    m3 = (
        M[0][0] * (M[1][1] * M[2][2] - M[1][2] * M[2][1])
        - M[0][1] * (M[1][0] * M[2][2] - M[1][2] * M[2][0])
        + M[0][2] * (M[1][0] * M[2][1] - M[1][1] * M[2][0])
    )
    return m1 > 0 and m2 > 0 and m3 > 0


@st.composite
def iss_cases(draw):
    T = draw(st.sampled_from([F(1, 10**6), F(1, 10**4), F(1, 100)]) | fractions(F(1, 10**6), F(1, 10), 10**6))
    c = draw(st.sampled_from([F(1, 100), F(1, 10)]) | fractions(F(1, 10**4), F(1, 10), 10**4))  # Tc k2
    ratio = draw(fractions(F(1, 100), F(1, 4)))  # k1 / k2
    rho_c = draw(st.sampled_from([F(1)]) | fractions(F(1, 5), 3))
    delta = draw(st.sampled_from([F(0), F(1, 100)]) | fractions(0, F(1, 20)))
    return T, c / T, ratio * c / T, rho_c, delta, draw(st.integers(0, 2**32 - 1))


@SLOW
@given(iss_cases())
def test_iss_bound_on_forced_recursions(case):
    T, g2, g1, rho_c, delta, seed = case
    system = SampledSystem(g1, g2, T)
    A_c = system.A(float(rho_c))
    # P from a frozen-A discrete Lyapunov equation, Tc-scaled: A^T P A - P = -Tc I
    P_float = sl.solve_discrete_lyapunov(A_c.T, float(T) * np.eye(3), method="bilinear")
    P_float = (P_float + P_float.T) / 2
    P = tuple(tuple(F(x) for x in row) for row in P_float)  # exact rational P (binary values of the floats)
    assume(positive_definite_exact(P))
    # shrink the rho interval until the contraction holds at both endpoints (delta = 0 always does)
    for _ in range(12):
        ends = (rho_c * (1 - delta), rho_c * (1 + delta))
        gamma_sq_float = max(
            max(sl.eigh(system.A(float(r)).T @ P_float @ system.A(float(r)), P_float, eigvals_only=True)) for r in ends
        )
        if gamma_sq_float < 1:
            break
        delta /= 2
    assume(gamma_sq_float < 1)
    gamma_sq = F(gamma_sq_float) + (1 - F(gamma_sq_float)) / 10**6  # a rational just above the float estimate
    # the assumption of (iss), verified exactly: gamma^2 P - A^T P A > 0 at both endpoints
    # (then on the whole interval by matrix convexity)
    for r in ends:
        A = system.A_exact(r)
        M = tuple(
            tuple(gamma_sq * P[i][j] - matmul(transpose(A), matmul(P, A))[i][j] for j in range(3)) for i in range(3)
        )
        assume(positive_definite_exact(M))
    lam_float = np.linalg.eigvalsh(P_float)[0]
    lam = F(lam_float) * (1 - F(1, 10**6))  # a certified lower bound on lambda_min(P):
    assume(positive_definite_exact(tuple(tuple(P[i][j] - (lam if i == j else 0) for j in range(3)) for i in range(3))))
    gamma = math.sqrt(float(gamma_sq))
    gain = math.sqrt(float(ISS_SQ(P[1][1], lam, F(gamma))))  # (iss) constant per unit g_bar
    B_norm = math.sqrt(float(P[1][1]))

    rng = np.random.default_rng(seed)
    g_bar = float(rng.uniform(0.1, 10))
    steps = 1500
    # start on the eigenvector of lambda_min(P): there the transient bound is attained at n = 0
    xi0 = np.linalg.eigh(P_float)[1][:, 0] * (0.0 if seed % 3 == 0 else rng.uniform(0, 10))
    xi = xi0.copy()
    # ||xi0||_P exactly: P is ill-conditioned for small Tc, so the float quadratic form is not accurate enough
    xi0_exact = [F(float(v)) for v in xi0]
    xi0_P = math.sqrt(float(sum(xi0_exact[i] * P[i][j] * xi0_exact[j] for i in range(3) for j in range(3))))
    # the derived transient bound, evaluated through the comparison recursion b_{n+1} = gamma b_n + ||B||_P g_bar
    # (its closed form cancels catastrophically in floats for gamma near 1; it is checked against the
    # recursion exactly in test_iss_transient_closed_form_solves_the_comparison_recursion)
    b = xi0_P
    for n in range(steps + 1):
        norm = float(np.linalg.norm(xi))
        # float recursion over <= 1500 steps of a contraction: relative error << 1e-9; 1e-9 slack covers it
        assert norm <= b / math.sqrt(float(lam)) * (1 + 1e-9) + 1e-12
        if n == steps:
            break
        rho_k = float(ends[rng.integers(2)])  # bang-bang switching between the endpoints
        A = system.A(rho_k)
        # adversarial forcing: push along the P-gradient of the next state
        g_k = g_bar * (1.0 if (A @ xi) @ P_float @ np.array(B_DIRECTION, float) >= 0 else -1.0)
        xi = A @ xi + np.array(B_DIRECTION, float) * g_k
        b = gamma * b + B_norm * g_bar
    # the ultimate bound (iss) is the fixed point of the comparison recursion
    assert abs(B_norm * g_bar / (1 - gamma) / math.sqrt(float(lam)) - gain * g_bar) <= 1e-9 * gain * g_bar
    if xi0_P == 0:
        assert norm <= gain * g_bar * (1 + 1e-9)


@FAST
@given(fractions(F(1, 1000), F(999, 1000)), fractions(0, 100), fractions(0, 100), st.integers(0, 40))
def test_iss_transient_closed_form_solves_the_comparison_recursion(gamma, b0, forcing, n):
    b = b0
    for _ in range(n):
        b = gamma * b + forcing  # ||xi_{k+1}||_P <= gamma ||xi_k||_P + ||B||_P g_bar, with equality
    assert TRANSIENT(gamma, n, b0, forcing, F(1)) == b


def test_iss_gain_exact_and_float_agree():
    P = ((F(4), F(1), F(0)), (F(1), F(9), F(2)), (F(0), F(2), F(5)))
    lam, gamma = F(1), F(9, 10)
    # (iss) per unit g_bar: sqrt(p22) / (sqrt(lambda_min) (1 - gamma)) = 3 / (1 * 1/10) = 30
    assert iss.iss_gain(P, lam, gamma) == 30
    assert iss.iss_gain_squared(P, lam, gamma) == 900
    assert ISS_SQ(P[1][1], lam, gamma) == 900


# --------------------------------------------------------------------------- (rhobound)
@FAST
@given(fractions(F(1, 10**6), 100, 10**6), fractions(F(1, 10**6), 100, 10**6), fractions(0, 1), fractions(-1, 1))
def test_rho_bound_on_random_estimates(a_lo, width, pos, err_frac):
    a_hi = a_lo + width
    a_c = a_lo + pos * width
    eps_alpha = F(1, 10) * (1 + abs(err_frac))
    a_hat = 1 / a_c + err_frac * eps_alpha  # |alphahat - alpha| <= eps_alpha
    rho_k = a_c * a_hat  # (wrho)
    bound = RHOBOUND.exact(a_hi, eps_alpha)
    assert abs(rho_k - 1) <= bound
    lo, hi = iss.guaranteed_rho_interval(a_hi, eps_alpha)
    assert lo <= rho_k <= hi and (lo, hi) == (1 - bound, 1 + bound)


def test_rho_bound_is_attained_at_the_upper_gain():
    a_hi, eps_alpha = F(12), F(1, 50)
    rho_k = a_hi * (1 / a_hi + eps_alpha)
    assert rho_k - 1 == RHOBOUND.exact(a_hi, eps_alpha)
