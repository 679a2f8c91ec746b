"""Property tests of the derivations behind the regional certificate, in exact Fractions:
(actionxi), (cornerbound), (ellipsoidmax), (reststep), (jumpdir), (dwell).

Every check re-types the printed form (from the paper or the brief) instead of calling the
derivation, and runs the exact plant (x1d), (x2d) with the generated student law (studentlaw):
a derivation that drifted from the loop it describes fails here.  Strategies reach a near
a_min = 0.1, rho near the ends of the clip (0.5, 12) and small sample periods.
"""

from __future__ import annotations

from fractions import Fraction as F

from _strategies import fractions
from hypothesis import given, settings
from hypothesis import strategies as st

from certify import derived
from certify.engine.region import ellipsoid


def fr(lo, hi):
    """Fractions with bounded denominators: exact, and fast enough for hundreds of examples."""
    return fractions(lo, hi, max_denominator=10**6)


GAINS = st.one_of(fr(F(1, 10), F(1, 10) + F(1, 1000)), fr(F(1, 10), F(9, 10)), fr(F(1, 100), F(5)))
ESTIMATES = st.one_of(fr(F(1, 2), F(1, 2) + F(1, 10**4)), fr(12 - F(1, 10**4), 12), fr(F(1, 2), 12))
PERIODS = st.sampled_from([F(1, 10**4), F(1, 10**6), F(1, 3 * 10**5), F(1, 100)])
GAIN_K = fr(F(1, 10), 1000)
REAL = fr(-100, 100)


def A_d(k1, k2, Tc, rho):
    """(Ad) as printed in the paper."""
    return ((1, -Tc, 0), (Tc * k1 * k2 * rho, 1 - Tc * k2, Tc * k2 * (1 - rho)), (0, 1, 0))


def mul(A, x):
    return tuple(sum(A[i][j] * x[j] for j in range(3)) for i in range(3))


def dot(x, y):
    return sum(a * b for a, b in zip(x, y))


# --------------------------------------------------------------------------- (actionxi), (cornerbound)
@settings(max_examples=100, deadline=None)
@given(GAINS, ESTIMATES, GAIN_K, GAIN_K, REAL, REAL, REAL, REAL)
def test_action_is_linear_in_xi_and_affine_in_inverse_gain(a, alpha, k1, k2, e, x2, x2_prev, d):
    xi = (e, a * x2 + d, a * x2_prev + d)  # (wrho) with delta x_{1,k} = a x_{2,k-1} + d = w_{k-1}
    u = derived.student_u(e, a * x2_prev + d, x2, x2_prev, alpha, k1, k2)  # (studentlaw), unsaturated
    rho = a * alpha
    assert a * u == k2 * dot((rho * k1, -1, 1 - rho), xi)  # (actionxi): a u = k2 c(rho)^T xi
    s = 1 / a
    assert u == k2 * dot((alpha * k1, -s, s - alpha), xi)  # (cornerbound), typed from the brief
    assert derived.action_per_gain(alpha, s, k1) == (alpha * k1, -s, s - alpha)


@settings(max_examples=100, deadline=None)
@given(
    fr(F(1, 10), F(9, 10)),
    fr(F(1, 10), F(9, 10)),
    fr(0, 1),
    fr(0, 1),
    fr(F(1, 2), 12),
    fr(F(1, 2), 12),
    GAIN_K,
    REAL,
    REAL,
    REAL,
)
def test_action_over_the_box_is_largest_at_a_corner(a1, a2, ts, ta, al1, al2, k1, e, w, w_prev):
    """|v(s, alpha)^T xi| is convex in (s, alpha): its value inside the box never exceeds the corners'."""
    s_lo, s_hi = sorted((1 / a1, 1 / a2))
    al_lo, al_hi = sorted((al1, al2))
    s, alpha = s_lo + ts * (s_hi - s_lo), al_lo + ta * (al_hi - al_lo)
    xi = (e, w, w_prev)
    inside = abs(dot(derived.action_per_gain(alpha, s, k1), xi))
    corners = max(
        abs(dot(derived.action_per_gain(c_al, c_s, k1), xi)) for c_s in (s_lo, s_hi) for c_al in (al_lo, al_hi)
    )
    assert inside <= corners


# --------------------------------------------------------------------------- (ellipsoidmax)
def _solve(P, v):
    """P y = v by Gaussian elimination in Fractions (independent of the LDL^T of the engine)."""
    M = [list(P[i]) + [v[i]] for i in range(3)]
    for c in range(3):
        p = next(r for r in range(c, 3) if M[r][c] != 0)
        M[c], M[p] = M[p], M[c]
        for r in range(3):
            if r != c and M[r][c] != 0:
                f = M[r][c] / M[c][c]
                M[r] = [x - f * y for x, y in zip(M[r], M[c])]
    return tuple(M[i][3] / M[i][i] for i in range(3))


FACTOR = st.tuples(fr(F(1, 100), 10), fr(F(1, 100), 10), fr(F(1, 100), 10), fr(-10, 10), fr(-10, 10), fr(-10, 10))


def _P(l11, l22, l33, l21, l31, l32):
    L = ((l11, 0, 0), (l21, l22, 0), (l31, l32, l33))
    return tuple(tuple(sum(L[i][k] * L[j][k] for k in range(3)) for j in range(3)) for i in range(3))


@settings(max_examples=80, deadline=None)
@given(FACTOR, st.tuples(REAL, REAL, REAL), st.tuples(REAL, REAL, REAL), fr(0, 1000))
def test_linear_form_on_the_ellipsoid_and_the_corner_pivot(factor, v, xi, t):
    P = _P(*factor)
    y = _solve(P, v)
    quad_inv = dot(v, y)  # v^T P^{-1} v
    assert ellipsoid.inverse_form(P, v) == quad_inv
    assert ellipsoid.schur_complement(P, v, t * t) == t * t - quad_inv  # the corner LMI's last pivot
    # Cauchy-Schwarz in the P-norm: (v^T xi)^2 <= (xi^T P xi) (v^T P^{-1} v), attained at xi = P^{-1} v
    assert dot(v, xi) ** 2 <= ellipsoid.quadratic_form(P, xi) * quad_inv
    assert dot(v, y) ** 2 == ellipsoid.quadratic_form(P, y) * quad_inv


# --------------------------------------------------------------------------- (reststep), (jumpdir)
def _run(Tc, k1, k2, r, x1_0, x2_0, u_0, a, d, alpha):
    """The exact sampled plant (x1d), (x2d) under (studentlaw) from sample 1 on; returns per-sample records."""
    x1, x2 = [x1_0, x1_0 + Tc * (a[1] * x2_0 + d[1])], [x2_0, x2_0 + Tc * u_0]
    u = [u_0]
    for k in range(1, len(a)):
        dx1 = (x1[k] - x1[k - 1]) / Tc  # (dxid)
        u.append(derived.student_u(r - x1[k], dx1, x2[k], x2[k - 1], alpha[k], k1, k2))
        if k + 1 < len(a):
            x1.append(derived.x1_next(x1[k], x2[k], a[k + 1], d[k + 1], Tc))
            x2.append(derived.x2_next(x2[k], u[k], Tc))
    return x1, x2, u


@settings(max_examples=50, deadline=None)
@given(
    PERIODS, GAIN_K, GAIN_K, REAL, REAL, REAL, REAL, st.lists(st.tuples(GAINS, REAL, ESTIMATES), min_size=4, max_size=7)
)
def test_regime_jump_enters_along_h_exactly(Tc, k1, k2, r, x1_0, x2_0, u_0, regimes):
    """xi_k = A_d(rho_{k-1}) xi_{k-1} + v_k with v_k = Delta w_{k-1} [-Tc, 1, 1] + Tc Delta a u_{k-1} e_2, for any a_k, d_k."""
    a, d, alpha = ([x[i] for x in regimes] for i in range(3))
    x1, x2, u = _run(Tc, k1, k2, r, x1_0, x2_0, u_0, a, d, alpha)

    def xi(k):  # coordinates of the regime of sample k; third entry = measured delta x_{1,k}
        return (r - x1[k], a[k] * x2[k] + d[k], (x1[k] - x1[k - 1]) / Tc)

    for k in range(2, len(a)):
        da, dd = a[k] - a[k - 1], d[k] - d[k - 1]
        jump_w = x2[k - 1] * da + dd  # (jump) at x_{2,k-1}
        v_paper = tuple(jump_w * h + Tc * da * u[k - 1] * e2 for h, e2 in zip((-Tc, 1, 1), (0, 1, 0)))
        predicted = mul(A_d(k1, k2, Tc, a[k - 1] * alpha[k - 1]), xi(k - 1))
        assert xi(k) == tuple(p + q for p, q in zip(predicted, v_paper))
        assert derived.regime_jump_vector(Tc, da, dd, x2[k - 1], x2[k]) == v_paper
        assert xi(k)[2] == a[k] * x2[k - 1] + d[k]  # the third entry is the new regime's w_{k-1}


@settings(max_examples=50, deadline=None)
@given(PERIODS, GAIN_K, GAIN_K, GAINS, REAL, REAL, fr(-5, 5), st.lists(ESTIMATES, min_size=4, max_size=6))
def test_reference_step_at_rest_is_the_first_axis(Tc, k1, k2, a, d, r, step, alpha):
    """At rest (x1 = r, x2 = -d/a, u = 0) a step r -> r + Delta r gives xi = [Delta r, 0, 0], then (augrec)."""
    x2_rest = -d / a
    n = len(alpha)
    x1, x2, u = _run(Tc, k1, k2, r + step, r, x2_rest, F(0), [a] * n, [d] * n, [F(0)] + alpha[1:])
    xi = [(r + step - x1[k], a * x2[k] + d, (x1[k] - x1[k - 1]) / Tc) for k in range(1, n)]
    assert xi[0] == (step, 0, 0) and derived.reference_step_direction() == (1, 0, 0)
    for k in range(1, n - 1):
        assert xi[k] == mul(A_d(k1, k2, Tc, a * alpha[k]), xi[k - 1])


# --------------------------------------------------------------------------- (dwell)
@settings(max_examples=60, deadline=None)
@given(fr(F(1, 100), F(99, 100)), st.integers(1, 10), fr(F(1, 100), 1), st.integers(1, 5), st.data())
def test_comparison_sequence_stays_below_beta_over_one_minus_gamma_to_the_N(gamma, N, beta, blocks, data):
    """S_k = gamma S_{k-1} + b_k from S_0 = 0 with mass <= beta in every window of N samples stays <= beta/(1 - gamma^N)."""
    # each aligned block of N samples carries <= beta/2, so any N consecutive samples carry <= beta
    b = []
    for _ in range(blocks):
        weights = data.draw(st.lists(fr(0, 1), min_size=N, max_size=N))
        scale = data.draw(fr(0, 1)) * beta / 2 / max(sum(weights), 1)
        b += [w * scale for w in weights]
    assert all(sum(b[i : i + N]) <= beta for i in range(len(b)))
    bound = beta / (1 - gamma**N)
    S = F(0)
    for bk in b:
        S = gamma * S + bk
        assert bound >= S
