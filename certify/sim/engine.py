"""The batched closed-loop engine: every (case, controller) pair of a run is one
batch item; a numba-compiled loop advances all of them.

Per sample k and item b (case c), with the timing of docs/simulation.md:

1. measure: x1m = x1 + n1[c, k], x2m = x2 + n2[c, k]; e = r - x1m;
   dx1 = (x1m - x1m_{k-1})/Tc (0 at k = 0); push (e, x2m, dx1) into the item's
   own history ring (histories never cross items or trajectories);
2. act: expert (up) with held a_k, d_k; observer (dobsampled), (dob),
   (dobcontrol); student (studentlaw) with alpha from the oracle, a constant,
   the MLP (alphaout) of the 27 features or a given sequence alpha_k; direct
   MLP; the greedy clip adversary (alpha at the clip end maximising |u_k| or
   xi_{k+1}^T P xi_{k+1}); or a Python callable (u supplied from outside,
   step-synchronous path); saturate at u_max;
3. accumulate window metrics on the true state; flag divergence;
4. advance the plant (x1d), (x2d) with the held a_{k+1}, d_{k+1}.

The plant and control laws are the generated functions of
:mod:`certify.sim.plant` and :mod:`certify.sim.laws`.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from functools import cache

import numpy as np

from certify.console import progress as bar
from certify.errors import ParameterError
from certify.numbers import finite_float
from certify.sim.cases import Case
from certify.sim.controllers import (
    MAX_LEVEL_TERMS,
    CallablePolicy,
    Controller,
    Expert,
    GreedyClip,
    MLPPolicy,
    Observer,
    Student,
)
from certify.sim.estimators import ConstantEstimator, MLPEstimator, OracleEstimator, SequenceEstimator
from certify.sim.features import DELAYS, HISTORY, N_FEATURES
from certify.sim.laws import law_functions
from certify.sim.metrics import DIVERGENCE_E1, DIVERGENCE_SATURATION, WindowMetrics
from certify.sim.plant import plant_functions
from certify.sim.schedules import held_values
from certify.tolerances import SIM_WINDOW_EDGE

# controller kinds in the compiled loop
K_EXPERT, K_OBSERVER, K_STUDENT, K_MLP, K_CALLABLE, K_GREEDY = 0, 1, 2, 3, 4, 5
#: columns of the greedy adversary's parameters per item: alpha_L, alpha_U, start, settle alpha, its score (0 |u|,
#: 1 the quadratic V = xi^T P xi, 2 a polynomial V(T xi)), P (9), T (9), the polynomial's term count, then per term
#: its three exponents and its coefficient
G_LO, G_HI, G_START, G_SETTLE, G_USE_V, G_P = range(6)
G_T = G_P + 9
G_TERMS = G_T + 9
G_TERM0 = G_TERMS + 1
N_GREEDY = G_TERM0 + 4 * MAX_LEVEL_TERMS
# estimator kinds of a student
E_ORACLE, E_CONSTANT, E_MLP, E_SEQUENCE = 0, 1, 2, 3
# recorded channels
REC_X1, REC_X2, REC_U, REC_X1M, REC_X2M, REC_ALPHA = range(6)
N_REC = 6
#: cases x samples of the held a, d schedules (two float64 arrays, plus two for noise): 5e7 is 0.8..1.6 GB,
#: 10x the largest paper scenario (trials60: 8 x 600001); beyond it numpy fails with a MemoryError (exit 101).
MAX_HELD_SAMPLES = 50_000_000
DELAY_ARRAY = np.array(DELAYS, dtype=np.int64)


@cache
def _kernel():
    """Compile the step loop once per process (the generated laws are inlined)."""
    import numba

    x1_next, x2_next = plant_functions()
    laws = law_functions()
    expert_u, student_u = laws["expert"], laws["student"]
    obs_p, obs_dhat, obs_u = laws["observer_p"], laws["observer_dhat"], laws["observer_u"]
    H = HISTORY
    NF = N_FEATURES

    @numba.njit(cache=False, fastmath=False)
    def mlp_eval(m, raw, W1, b1, W2, b2, W3, b3, center, half, clipc, h1buf, h2buf):
        n_in = raw.shape[0]
        c = clipc[m]
        for j in range(W1.shape[2]):
            h1buf[j] = b1[m, j]
        for i in range(n_in):
            # z = clip((raw - center) / halfwidth, -c, c)
            z = (raw[i] - center[m, i]) / half[m, i]
            if z > c:
                z = c
            elif z < -c:
                z = -c
            if z != 0.0:
                for j in range(W1.shape[2]):
                    h1buf[j] += z * W1[m, i, j]
        for j in range(W2.shape[2]):
            h2buf[j] = b2[m, j]
        for i in range(W1.shape[2]):
            h = h1buf[i]
            if h > 0.0:  # ReLU
                for j in range(W2.shape[2]):
                    h2buf[j] += h * W2[m, i, j]
        y = b3[m]
        for i in range(W2.shape[2]):
            h = h2buf[i]
            if h > 0.0:
                y += h * W3[m, i]
        return y

    @numba.njit(cache=False, fastmath=False)
    def power(y, exponent):
        p = 1.0
        for _ in range(exponent):
            p *= y
        return p

    @numba.njit(cache=False, fastmath=False)
    def polynomial_level(g, b, xi0, xi1, xi2):
        # V(T xi) term by term, in the order of ConvexRegionCertificate.lyapunov_float (the same floats)
        y0 = g[b, G_T] * xi0 + g[b, G_T + 1] * xi1 + g[b, G_T + 2] * xi2
        y1 = g[b, G_T + 3] * xi0 + g[b, G_T + 4] * xi1 + g[b, G_T + 5] * xi2
        y2 = g[b, G_T + 6] * xi0 + g[b, G_T + 7] * xi1 + g[b, G_T + 8] * xi2
        v = 0.0
        for m in range(int(g[b, G_TERMS])):
            t = G_TERM0 + 4 * m
            mono = power(y0, int(g[b, t])) * power(y1, int(g[b, t + 1])) * power(y2, int(g[b, t + 2]))
            v = v + g[b, t + 3] * mono
        return v

    @numba.njit(cache=False, fastmath=False)
    def next_level(g, b, e, x2m, u, a, d, Tc):
        # xi_{k+1} = [e - Tc (a x2 + d), a (x2 + Tc u) + d, a x2 + d] and xi^T P xi (P row-major in g[b, G_P:])
        # or a polynomial V(T xi)
        xi0 = e - Tc * (a * x2m + d)
        xi1 = a * (x2m + Tc * u) + d
        xi2 = a * x2m + d
        if g[b, G_USE_V] > 1.5:
            return polynomial_level(g, b, xi0, xi1, xi2)
        v = 0.0
        for i in range(3):
            xi_i = xi0 if i == 0 else (xi1 if i == 1 else xi2)
            for j in range(3):
                xi_j = xi0 if j == 0 else (xi1 if j == 1 else xi2)
                v += xi_i * g[b, G_P + 3 * i + j] * xi_j
        return v

    @numba.njit(cache=False, fastmath=False)
    def run(
        k_lo,
        k_hi,
        Tc,
        k1,
        k2,
        u_max,
        div_bound,
        A,
        D,
        R,
        N1,
        N2,
        nsteps,
        win_lo,
        win_hi,
        case_of,
        kind,
        gainL,
        est_kind,
        est_const,
        mlp_of,
        W1,
        b1,
        W2,
        b2,
        W3,
        b3,
        center,
        half,
        clipc,
        out_lo,
        out_hi,
        out_kind,
        u_center,
        u_scale,
        in_kind,
        u_override,
        seq_bank,
        seq_len,
        seq_of,
        greedy,
        x1s,
        x2s,
        x1m_prev,
        x2m_prev,
        ps,
        dhats,
        hist,
        acc,
        diverged,
        div_step,
        sat_count,
        rec,
        rec_every,
        feat_rec,
        delays,
    ):
        B = case_of.shape[0]
        raw = np.empty(NF)
        h1buf = np.empty(W1.shape[2])
        h2buf = np.empty(W2.shape[2])
        for b in range(B):
            if diverged[b]:
                continue
            c = case_of[b]
            n = nsteps[c]
            x1 = x1s[b]
            x2 = x2s[b]
            p = ps[b]
            dhat = dhats[b]
            r = R[c]
            kb = kind[b]
            for k in range(k_lo, min(k_hi, n)):
                # 1. measurement and history
                kn = k if N1.shape[1] > 1 else 0  # noise-free runs pass one zero column
                x1m = x1 + N1[c, kn]
                x2m = x2 + N2[c, kn]
                e = r - x1m
                if k > 0:
                    # delta x_{1,k} = (x_{1,k} - x_{1,k-1}) / Tc   (dxid)
                    dx1 = (x1m - x1m_prev[b]) / Tc
                    x2prev = x2m_prev[b]
                else:
                    dx1 = 0.0
                    x2prev = x2m
                slot = k % H
                hist[b, slot, 0] = e
                hist[b, slot, 1] = x2m
                hist[b, slot, 2] = dx1
                need_features = (
                    (kb == K_STUDENT and est_kind[b] == E_MLP)
                    or (kb == K_MLP and in_kind[mlp_of[b]] == 0)
                    or feat_rec.shape[1] > 0
                )
                if need_features:
                    for i in range(delays.shape[0]):
                        kk = k - delays[i]
                        if kk < 0:
                            kk = 0  # pad with this trajectory's first sample
                        s = kk % H
                        raw[3 * i] = hist[b, s, 0]
                        raw[3 * i + 1] = hist[b, s, 1]
                        raw[3 * i + 2] = hist[b, s, 2]
                    if feat_rec.shape[1] > k:
                        for i in range(NF):
                            feat_rec[b, k, i] = raw[i]
                # 2. control
                alpha = math.nan
                if kb == K_EXPERT:
                    u = expert_u(e, x2m, D[c, k], A[c, k], k1, k2)
                elif kb == K_OBSERVER:
                    if k > 0:  # noqa: SIM108 - the comment below names the recursion each branch is
                        # p_k = p_{k-1} + Tc (x_{2,k-1} + dhat_{k-1})   (dobsampled)
                        p = obs_p(p, x2m_prev[b], dhat, Tc)
                    else:
                        p = x1m  # p_0 = x1_0: dhat_0 = 0
                    dhat = obs_dhat(x1m, p, gainL[b])
                    u = obs_u(e, dhat, x2m, k1, k2)
                elif kb == K_STUDENT:
                    ek = est_kind[b]
                    if ek == E_ORACLE:
                        alpha = 1.0 / A[c, k]
                    elif ek == E_CONSTANT:
                        alpha = est_const[b]
                    elif ek == E_SEQUENCE:
                        q = seq_of[b]
                        alpha = seq_bank[q, k if k < seq_len[q] else seq_len[q] - 1]
                    else:
                        m = mlp_of[b]
                        y = mlp_eval(m, raw, W1, b1, W2, b2, W3, b3, center, half, clipc, h1buf, h2buf)
                        # (alphaout): alpha = exp(clip(y, log alpha_L, log alpha_U))
                        if y < out_lo[m]:
                            y = out_lo[m]
                        elif y > out_hi[m]:
                            y = out_hi[m]
                        alpha = math.exp(y)
                    u = student_u(e, dx1, x2m, x2prev, alpha, k1, k2)
                elif kb == K_MLP:
                    m = mlp_of[b]
                    if in_kind[m] == 1:
                        raw[0] = x1m
                        raw[1] = x2m
                        raw[2] = r
                        for i in range(3, NF):
                            raw[i] = 0.0
                    y = mlp_eval(m, raw, W1, b1, W2, b2, W3, b3, center, half, clipc, h1buf, h2buf)
                    u = u_center[m] + u_scale[m] * y
                elif kb == K_GREEDY:
                    if k < greedy[b, G_START]:
                        alpha = greedy[b, G_SETTLE]
                        u = student_u(e, dx1, x2m, x2prev, alpha, k1, k2)
                    else:
                        u_lo = student_u(e, dx1, x2m, x2prev, greedy[b, G_LO], k1, k2)
                        u_hi = student_u(e, dx1, x2m, x2prev, greedy[b, G_HI], k1, k2)
                        if greedy[b, G_USE_V] > 0.0:
                            j = k + 1 if k + 1 < n else n - 1
                            s_lo = next_level(greedy, b, e, x2m, u_lo, A[c, j], D[c, j], Tc)
                            s_hi = next_level(greedy, b, e, x2m, u_hi, A[c, j], D[c, j], Tc)
                        else:
                            s_lo = abs(u_lo)
                            s_hi = abs(u_hi)
                        if s_hi >= s_lo:
                            u = u_hi
                            alpha = greedy[b, G_HI]
                        else:
                            u = u_lo
                            alpha = greedy[b, G_LO]
                else:
                    u = u_override[b]
                saturated = False
                if u > u_max:
                    u = u_max
                    saturated = True
                elif u < -u_max:
                    u = -u_max
                    saturated = True
                # 3. metrics on the true state, divergence
                e_true = r - x1
                if not (math.isfinite(x1) and math.isfinite(x2) and math.isfinite(u)) or abs(e_true) > div_bound:
                    diverged[b] = True
                    div_step[b] = k
                    break
                if k >= win_lo[c] and k < win_hi[c]:
                    acc[b, 0] += e_true * e_true
                    ae = abs(e_true)
                    if ae > acc[b, 1]:
                        acc[b, 1] = ae
                    acc[b, 2] += x2 * x2
                    acc[b, 3] += u * u
                    au = abs(u)
                    if au > acc[b, 4]:
                        acc[b, 4] = au
                    acc[b, 5] += 1.0
                    if saturated:
                        sat_count[b] += 1
                if rec.shape[1] > 0 and k % rec_every == 0:
                    j = k // rec_every
                    rec[b, j, 0] = x1
                    rec[b, j, 1] = x2
                    rec[b, j, 2] = u
                    rec[b, j, 3] = x1m
                    rec[b, j, 4] = x2m
                    rec[b, j, 5] = alpha
                # 4. plant (x1d), (x2d) with the values held on [k Tc, (k+1) Tc)
                x1m_prev[b] = x1m
                x2m_prev[b] = x2m
                if k + 1 < n:
                    x1_new = x1_next(x1, x2, A[c, k + 1], D[c, k + 1], Tc)
                    x2 = x2_next(x2, u, Tc)
                    x1 = x1_new
            x1s[b] = x1
            x2s[b] = x2
            ps[b] = p
            dhats[b] = dhat

    return run, polynomial_level


@dataclass(frozen=True)
class PlantConfig:
    """Gains, sample period and actuator limit of a run (paper defaults)."""

    Tc: float = 1e-4
    k1: float = 10.0
    k2: float = 100.0
    u_max: float = 12000.0

    def __post_init__(self):
        for name in ("Tc", "k1", "k2", "u_max"):
            value = finite_float(getattr(self, name), name)
            if value <= 0:
                raise ParameterError(f"{name} must be > 0, got {getattr(self, name)!r}")
            object.__setattr__(self, name, value)


@dataclass(frozen=True, eq=False)
class BatchResult:
    """Outcome of one engine run; item b = case_of[b], controller_of[b]."""

    cases: tuple
    controllers: tuple
    case_of: np.ndarray
    controller_of: np.ndarray
    metrics: tuple  # WindowMetrics per item
    diverged_at: np.ndarray  # sample index of divergence, -1 if none
    t: np.ndarray | None  # recorded times (n_rec,)
    records: np.ndarray | None  # (B, n_rec, 6): x1, x2, u, x1_meas, x2_meas, alpha
    features: np.ndarray | None  # (B, n_feat, 27) in-loop features, when requested
    a: np.ndarray  # held a_k per case (C, N)
    d: np.ndarray
    config: PlantConfig

    def item(self, case_index: int, controller_index: int) -> int:
        return case_index * len(self.controllers) + controller_index

    def recorded(self) -> tuple[np.ndarray, np.ndarray]:
        """(t, records) of a run made with ``record=True``."""
        if self.t is None or self.records is None:
            raise AssertionError("simulate(record=False) keeps no records")
        return self.t, self.records


def _pack_mlps(controllers: Sequence[Controller]):
    """Stack every MLP of the run into zero-padded arrays (padding units are exactly inert:
    a zero-weight hidden unit has zero pre-activation plus zero bias, ReLU(0) = 0)."""
    nets: list[tuple[MLPEstimator | MLPPolicy, int, int]] = []
    for ctrl in controllers:
        if isinstance(ctrl, Student) and isinstance(ctrl.estimator, MLPEstimator):
            nets.append((ctrl.estimator, 0, 0))
        elif isinstance(ctrl, MLPPolicy):
            nets.append((ctrl, 1, 1 if ctrl.inputs == "static" else 0))
    M = max(1, len(nets))
    H1 = max([n.W1.shape[1] for n, _, _ in nets] or [1])
    H2 = max([n.W2.shape[1] for n, _, _ in nets] or [1])
    W1 = np.zeros((M, N_FEATURES, H1))
    b1 = np.zeros((M, H1))
    W2 = np.zeros((M, H1, H2))
    b2 = np.zeros((M, H2))
    W3 = np.zeros((M, H2))
    b3 = np.zeros(M)
    center = np.zeros((M, N_FEATURES))
    half = np.ones((M, N_FEATURES))
    clipc = np.ones(M)
    out_lo = np.full(M, -np.inf)
    out_hi = np.full(M, np.inf)
    out_kind = np.zeros(M, np.int64)
    u_center = np.zeros(M)
    u_scale = np.ones(M)
    in_kind = np.zeros(M, np.int64)
    for m, (net, okind, ikind) in enumerate(nets):
        n_in, h1 = net.W1.shape
        h2 = net.W2.shape[1]
        W1[m, :n_in, :h1] = net.W1
        b1[m, :h1] = net.b1
        W2[m, :h1, :h2] = net.W2
        b2[m, :h2] = net.b2
        W3[m, :h2] = net.W3[:, 0]
        b3[m] = net.b3[0]
        center[m, :n_in] = net.center
        half[m, :n_in] = net.halfwidth
        clipc[m] = net.clip
        out_kind[m] = okind
        in_kind[m] = ikind
        if isinstance(net, MLPEstimator):  # okind 0
            out_lo[m], out_hi[m] = net.log_alpha_lo, net.log_alpha_hi
        else:
            u_center[m], u_scale[m] = net.u_center, net.u_scale
    return (W1, b1, W2, b2, W3, b3, center, half, clipc, out_lo, out_hi, out_kind, u_center, u_scale, in_kind), nets


def _pack_sequences(controllers: Sequence[Controller], controller_of: np.ndarray):
    """The alpha sequences of every SequenceEstimator student, zero-padded into one (n, L) array."""
    sequences = {
        j: ctrl.estimator.alpha
        for j, ctrl in enumerate(controllers)
        if isinstance(ctrl, Student) and isinstance(ctrl.estimator, SequenceEstimator)
    }
    order = {j: q for q, j in enumerate(sequences)}
    bank = np.zeros((max(1, len(sequences)), max([len(s) for s in sequences.values()] or [1])))
    lengths = np.ones(bank.shape[0], np.int64)
    for j, q in order.items():
        bank[q, : len(sequences[j])] = sequences[j]
        lengths[q] = len(sequences[j])
    seq_of = np.array([order.get(int(j), 0) for j in controller_of], dtype=np.int64)
    return bank, lengths, seq_of


def _callable_inputs(ctrl: CallablePolicy, items, x1, x2, x1m_prev, hist, N1, N2, R, case_of, k, Tc):
    """Raw inputs of a callable policy at step k for its items (mirrors steps 1 of the loop)."""
    c = case_of[items]
    kn = k if N1.shape[1] > 1 else 0
    x1m = x1[items] + N1[c, kn]
    x2m = x2[items] + N2[c, kn]
    if ctrl.inputs == "static":
        return np.stack([x1m, x2m, R[c]], axis=1)
    e = R[c] - x1m
    dx1 = (x1m - x1m_prev[items]) / Tc if k > 0 else np.zeros_like(x1m)
    out = np.empty((len(items), N_FEATURES))
    for i, j in enumerate(DELAYS):
        if j == 0 or k == 0:  # the current sample is not in the ring yet
            cols = (e, x2m, dx1)
        else:
            s = max(k - j, 0) % HISTORY
            cols = (hist[items, s, 0], hist[items, s, 1], hist[items, s, 2])
        for ch in range(3):
            out[:, 3 * i + ch] = cols[ch]
    return out


def check_cases(cases: Sequence[Case], Tc: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(samples per case, first and end sample of each metric window), checked before anything is allocated:
    ParameterError when the cases would hold more than MAX_HELD_SAMPLES or a metric window holds no sample.
    Cheap, so callers run it before they create any output."""
    if not cases:
        raise ParameterError("no cases to simulate")
    counts = [int(round(case.horizon / Tc)) + 1 for case in cases]
    N = max(counts)
    if len(counts) * N > MAX_HELD_SAMPLES:
        raise ParameterError(
            f"{len(counts)} cases x {N} samples (horizon {max(c.horizon for c in cases):g} s at Tc = {Tc:g} s) exceed "
            f"{MAX_HELD_SAMPLES:.0e} held samples; shorten the horizon or raise Tc"
        )
    nsteps = np.array(counts, dtype=np.int64)
    # window [t0, t1): samples with t0 <= k Tc < t1 (SIM_WINDOW_EDGE guards t/Tc rounding)
    win_lo = np.array([math.ceil(case.metric_window[0] / Tc - SIM_WINDOW_EDGE) for case in cases], dtype=np.int64)
    win_hi = np.array([math.ceil(case.metric_window[1] / Tc - SIM_WINDOW_EDGE) for case in cases], dtype=np.int64)
    for c, case in enumerate(cases):
        if not win_lo[c] < min(win_hi[c], nsteps[c]):
            # no sample would enter the metrics: every row would read as an (unfounded) task failure
            raise ParameterError(
                f"case {case.name}: the metric window [{case.metric_window[0]:g}, {case.metric_window[1]:g}) s holds no sample "
                f"at Tc = {Tc:g} s (horizon {case.horizon:g} s)"
            )
    return nsteps, win_lo, win_hi


def _regimes(cases: tuple[Case, ...], nsteps: np.ndarray, Tc: float):
    """(A, D, N1, N2, R): held a and d per case and sample (padded with the last value), sensor noise, references."""
    C, N = len(cases), int(nsteps.max())
    noisy = any(case.noise_x1 > 0 for case in cases)
    A = np.empty((C, N))
    D = np.empty((C, N))
    N1 = np.zeros((C, N if noisy else 1))
    N2 = np.zeros((C, N if noisy else 1))
    for c, case in enumerate(cases):
        A[c, : nsteps[c]] = held_values(case.a, int(nsteps[c]), Tc)
        D[c, : nsteps[c]] = held_values(case.d, int(nsteps[c]), Tc)
        A[c, nsteps[c] :] = A[c, nsteps[c] - 1]
        D[c, nsteps[c] :] = D[c, nsteps[c] - 1]
        if case.noise_x1 > 0:
            rng = np.random.default_rng(case.seed)
            # symmetric sensor noise, sigma_x2 = 10 sigma_x1 (Section 7)
            N1[c] = case.noise_x1 * rng.standard_normal(N)
            N2[c] = 10.0 * case.noise_x1 * rng.standard_normal(N)
    if not np.all(A > 0):
        raise ParameterError("a must be > 0 at every sample")
    return A, D, N1, N2, np.array([case.r for case in cases])


def _controller_codes(controllers: tuple[Controller, ...], controller_of: np.ndarray):
    """(kind, gainL, est_kind, est_const, mlp_of) per run: what the kernel dispatches on."""
    net_index: dict[int, int] = {}
    for j, ctrl in enumerate(controllers):
        if (isinstance(ctrl, Student) and isinstance(ctrl.estimator, MLPEstimator)) or isinstance(ctrl, MLPPolicy):
            net_index[j] = len(net_index)
    B = len(controller_of)
    kind = np.empty(B, np.int64)
    gainL = np.zeros(B)
    est_kind = np.zeros(B, np.int64)
    est_const = np.ones(B)
    mlp_of = np.zeros(B, np.int64)
    for b in range(B):
        ctrl = controllers[controller_of[b]]
        if isinstance(ctrl, Expert):
            kind[b] = K_EXPERT
        elif isinstance(ctrl, Observer):
            kind[b] = K_OBSERVER
            gainL[b] = ctrl.L
        elif isinstance(ctrl, Student):
            kind[b] = K_STUDENT
            if isinstance(ctrl.estimator, OracleEstimator):
                est_kind[b] = E_ORACLE
            elif isinstance(ctrl.estimator, ConstantEstimator):
                est_kind[b] = E_CONSTANT
                est_const[b] = ctrl.estimator.alpha
            elif isinstance(ctrl.estimator, SequenceEstimator):
                est_kind[b] = E_SEQUENCE
            else:
                est_kind[b] = E_MLP
                mlp_of[b] = net_index[controller_of[b]]
        elif isinstance(ctrl, MLPPolicy):
            kind[b] = K_MLP
            mlp_of[b] = net_index[controller_of[b]]
        elif isinstance(ctrl, CallablePolicy):
            kind[b] = K_CALLABLE
        elif isinstance(ctrl, GreedyClip):
            kind[b] = K_GREEDY
        else:
            raise ParameterError(f"unknown controller {ctrl!r}")
    return kind, gainL, est_kind, est_const, mlp_of


def _pack_greedy(controllers: Sequence[Controller], controller_of: np.ndarray) -> np.ndarray:
    """The parameters of every :class:`GreedyClip` item as rows of N_GREEDY floats (zeros for other items)."""
    out = np.zeros((len(controller_of), N_GREEDY))
    for b, j in enumerate(controller_of):
        ctrl = controllers[j]
        if isinstance(ctrl, GreedyClip):
            out[b, G_LO], out[b, G_HI] = ctrl.clip
            out[b, G_START], out[b, G_SETTLE] = ctrl.start, ctrl.settle_alpha
            if ctrl.P is not None:
                out[b, G_USE_V] = 1.0
                out[b, G_P : G_P + 9] = ctrl.P.reshape(9)
            elif ctrl.level is not None:
                T, exponents, coefficients = ctrl.level
                out[b, G_USE_V] = 2.0
                out[b, G_T : G_T + 9] = T.reshape(9)
                out[b, G_TERMS] = len(coefficients)
                terms = np.column_stack([exponents, coefficients]).reshape(-1)
                out[b, G_TERM0 : G_TERM0 + len(terms)] = terms
    return out


def compiled_level(ctrl: GreedyClip, xi: np.ndarray) -> np.ndarray:
    """The V(T xi) that the compiled loop's greedy-V of ``ctrl`` (a polynomial ``level``) computes, at the states
    xi of shape (3, batch): what the tests compare with the certificate's own float V."""
    if ctrl.level is None:
        raise ParameterError("compiled_level needs a GreedyClip with a polynomial level")
    _, polynomial_level = _kernel()
    row = _pack_greedy([ctrl], np.zeros(1, dtype=np.int64))
    states = np.asarray(xi, dtype=float)
    return np.array([polynomial_level(row, 0, *states[:, k]) for k in range(states.shape[1])])


def _window_metrics(acc: np.ndarray, diverged: np.ndarray, sat_count: np.ndarray) -> tuple[WindowMetrics, ...]:
    metrics = []
    for b in range(len(acc)):
        count = acc[b, 5]
        sat = float(sat_count[b]) / count if count else 0.0
        if diverged[b] or count == 0:
            nan = float("nan")
            metrics.append(WindowMetrics(nan, nan, nan, nan, nan, bool(diverged[b]), sat))
        else:
            # an unstable loop bounded only by the actuator limit counts as diverged (metrics module)
            metrics.append(
                WindowMetrics(
                    rmse_e1=math.sqrt(acc[b, 0] / count),
                    max_abs_e1=acc[b, 1],
                    rms_x2=math.sqrt(acc[b, 2] / count),
                    rms_u=math.sqrt(acc[b, 3] / count),
                    max_abs_u=acc[b, 4],
                    diverged=bool(sat >= DIVERGENCE_SATURATION),
                    saturated_fraction=sat,
                )
            )
    return tuple(metrics)


def _chunks(N: int, Tc: float, chunk_seconds: float, step_synchronous: bool) -> list[tuple[int, int]]:
    """Kernel calls as (first, end) sample ranges: one step each when a Python policy must run every step."""
    if step_synchronous:
        return [(k, k + 1) for k in range(N)]
    chunk = max(1, int(round(chunk_seconds / Tc)))
    return [(k, min(k + chunk, N)) for k in range(0, N, chunk)]


def _check_arguments(cases: tuple, controllers: tuple, record_every: object) -> None:
    if not cases:
        raise ParameterError("no cases to simulate")
    if not controllers:
        raise ParameterError("no controllers to simulate")
    if isinstance(record_every, bool) or not isinstance(record_every, int) or record_every < 1:
        raise ParameterError(f"record_every must be a positive integer, got {record_every!r}")


def _initial_state(B: int) -> tuple[np.ndarray, ...]:
    """The loop state of B plant copies, as the kernel takes it: x1, x2, x1m_prev, x2m_prev, p, dhat, the
    feature history ring, the metric accumulators, the divergence flags and steps, the saturation counts."""
    zeros = [np.zeros(B) for _ in range(6)]
    return (*zeros, np.zeros((B, HISTORY, 3)), np.zeros((B, 6)), np.zeros(B, np.bool_),
            np.full(B, -1, np.int64), np.zeros(B, np.int64))  # fmt: skip


def simulate(
    cases: Sequence[Case],
    controllers: Sequence[Controller],
    config: PlantConfig = PlantConfig(),
    *,
    record: bool = False,
    record_every: int = 1,
    record_features: int = 0,
    progress: bool = False,
    chunk_seconds: float = 1.0,
) -> BatchResult:
    """Run every controller on every case (each on its own plant copy), batched.

    ``record`` keeps x1, x2, u, measurements and alpha every ``record_every``
    samples; ``record_features`` keeps the in-loop features of the first that
    many samples (for tests).
    """
    cases, controllers = tuple(cases), tuple(controllers)
    _check_arguments(cases, controllers, record_every)
    Tc = config.Tc
    C, J = len(cases), len(controllers)
    nsteps, win_lo, win_hi = check_cases(cases, Tc)
    N = int(nsteps.max())
    A, D, N1, N2, R = _regimes(cases, nsteps, Tc)
    B = C * J
    case_of = np.repeat(np.arange(C), J)
    controller_of = np.tile(np.arange(J), C)
    bank, nets = _pack_mlps(controllers)
    kind, gainL, est_kind, est_const, mlp_of = _controller_codes(controllers, controller_of)
    state = _initial_state(B)
    x1, x2, x1m_prev, _, _, _, hist, acc, diverged, div_step, sat_count = state
    u_override = np.zeros(B)
    n_rec = (N - 1) // record_every + 1 if record else 0
    rec = np.full((B, n_rec, N_REC), np.nan)
    feat_rec = np.full((B, min(record_features, N), N_FEATURES), np.nan)
    seq_bank, seq_len, seq_of = _pack_sequences(controllers, controller_of)
    greedy = _pack_greedy(controllers, controller_of)
    run, _ = _kernel()
    callable_items = [
        (ctrl, np.flatnonzero(controller_of == j))
        for j, ctrl in enumerate(controllers)
        if isinstance(ctrl, CallablePolicy)
    ]
    bounds = _chunks(N, Tc, chunk_seconds, bool(callable_items))
    iterator = bar(bounds, total=len(bounds), desc=f"simulate {B} runs") if progress else bounds
    for k_lo, k_hi in iterator:
        for ctrl, items in callable_items:
            live = items[~diverged[items]]
            if live.size:
                raw = _callable_inputs(ctrl, live, x1, x2, x1m_prev, hist, N1, N2, R, case_of, k_lo, Tc)
                u_override[live] = np.asarray(ctrl.fn(raw), dtype=float).reshape(-1)
        # the kernel's argument list, one line per group of its signature
        # fmt: off
        run(k_lo, k_hi, Tc, config.k1, config.k2, config.u_max, DIVERGENCE_E1,
            A, D, R, N1, N2, nsteps, win_lo, win_hi, case_of,
            kind, gainL, est_kind, est_const, mlp_of, *bank, u_override, seq_bank, seq_len, seq_of, greedy,
            *state, rec, record_every, feat_rec, DELAY_ARRAY)
        # fmt: on
    t = np.arange(n_rec) * record_every * Tc if record else None
    return BatchResult(
        cases=cases,
        controllers=controllers,
        case_of=case_of,
        controller_of=controller_of,
        metrics=_window_metrics(acc, diverged, sat_count),
        diverged_at=div_step,
        t=t,
        records=rec if record else None,
        features=feat_rec if record_features else None,
        a=A,
        d=D,
        config=config,
    )
