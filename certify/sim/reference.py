"""A plain per-step Python loop of the same closed loop, one trajectory at a time.

It is the baseline of ``benchmarks/bench_sim.py`` and an independent cross-check
of the compiled engine in the tests.  It calls the same generated plain-Python
functions (``plant.plant_source``, ``laws.law_source``), so no law is retyped;
it supports the expert, the observer and the oracle/constant/sequence student
without noise (what the benchmark and the cross-checks need).
"""

from __future__ import annotations

import math

from certify.sim.cases import Case
from certify.sim.controllers import Expert, Observer, Student
from certify.sim.engine import PlantConfig
from certify.sim.estimators import ConstantEstimator, OracleEstimator, SequenceEstimator
from certify.sim.laws import law_source
from certify.sim.plant import plant_source
from certify.sim.schedules import held_values
from certify.tolerances import SIM_WINDOW_EDGE


def _reference_alpha(estimator, a_k: float, k: int) -> float:
    if isinstance(estimator, OracleEstimator):
        return 1.0 / a_k
    if isinstance(estimator, SequenceEstimator):
        return float(estimator.alpha[min(k, len(estimator.alpha) - 1)])
    return estimator.alpha


def reference_run(case: Case, controller, config: PlantConfig = PlantConfig()) -> dict:
    """Window metrics of one (case, controller) by a scalar Python loop."""
    x1_next, x2_next = plant_source()
    laws = law_source()
    Tc, k1, k2, u_max = config.Tc, config.k1, config.k2, config.u_max
    n = int(round(case.horizon / Tc)) + 1
    A = held_values(case.a, n, Tc).tolist()
    D = held_values(case.d, n, Tc).tolist()
    lo = math.ceil(case.metric_window[0] / Tc - SIM_WINDOW_EDGE)
    hi = math.ceil(case.metric_window[1] / Tc - SIM_WINDOW_EDGE)
    x1 = x2 = 0.0
    x1_prev = x2_prev = 0.0
    p = dhat = 0.0
    r = case.r
    s_e2 = s_x2 = s_u2 = 0.0
    m_e = m_u = 0.0
    count = 0
    for k in range(n):
        e = r - x1
        dx1 = (x1 - x1_prev) / Tc if k > 0 else 0.0
        x2p = x2_prev if k > 0 else x2
        if isinstance(controller, Expert):
            u = laws["expert"](e, x2, D[k], A[k], k1, k2)
        elif isinstance(controller, Observer):
            p = laws["observer_p"](p, x2_prev, dhat, Tc) if k > 0 else x1
            dhat = laws["observer_dhat"](x1, p, controller.L)
            u = laws["observer_u"](e, dhat, x2, k1, k2)
        elif isinstance(controller, Student) and isinstance(
            controller.estimator, (OracleEstimator, ConstantEstimator, SequenceEstimator)
        ):
            alpha = _reference_alpha(controller.estimator, A[k], k)
            u = laws["student"](e, dx1, x2, x2p, alpha, k1, k2)
        else:
            raise ValueError(f"reference loop does not support {controller!r}")
        u = max(-u_max, min(u_max, u))
        if lo <= k < hi:
            s_e2 += e * e
            s_x2 += x2 * x2
            s_u2 += u * u
            m_e = max(m_e, abs(e))
            m_u = max(m_u, abs(u))
            count += 1
        x1_prev, x2_prev = x1, x2
        if k + 1 < n:
            x1, x2 = x1_next(x1, x2, A[k + 1], D[k + 1], Tc), x2_next(x2, u, Tc)
    return {
        "rmse_e1": math.sqrt(s_e2 / count),
        "max_abs_e1": m_e,
        "rms_x2": math.sqrt(s_x2 / count),
        "rms_u": math.sqrt(s_u2 / count),
        "max_abs_u": m_u,
    }


def reference_steps_per_second(case: Case, controller, seconds: float, config: PlantConfig = PlantConfig()) -> float:
    """Plant-steps per second of the plain loop on the first ``seconds`` of ``case``."""
    import time
    from dataclasses import replace

    short = replace(case, horizon=seconds, window=(0.0, seconds))
    start = time.perf_counter()
    reference_run(short, controller, config)
    elapsed = time.perf_counter() - start
    return (int(round(seconds / config.Tc)) + 1) / elapsed


__all__ = ["reference_run", "reference_steps_per_second"]
