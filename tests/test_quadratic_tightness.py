"""The exact check decides, not the solver status (issue 23): the quadratic decision is as tight as a plain solve.

Yardstick with a known answer: a plain cvxpy + Clarabel solve of (lmi), built from scratch in the original
coordinates xi with Clarabel's default settings (the baseline of ``benchmarks/baseline.py``), its P rounded and
handed to :func:`certify.engine.exact.verify`.  Whatever that certifies, ``certify_interval`` must certify too:
exactly verified P's of a plain solve were thrown away when Clarabel stopped with a status certify did not map
(InsufficientProgress), although the P passed the exact check with margins 0.15-0.6.
"""

from __future__ import annotations

import json
import math
import random
import warnings
from fractions import Fraction

import numpy as np
import pytest

import certify
from certify.cli.app import main
from certify.engine import exact
from certify.engine.certificate import Certificate, loads, rationalize_symmetric
from certify.engine.decide import certify_interval
from certify.engine.frozen import frozen_upper_float
from certify.engine.system import SampledSystem
from certify.verdict import Verdict

#: the two intervals of the issue's table: a plain solve certifies them (normalised margins 0.33 and 0.15 in xi),
#: certify --class quadratic called them inconclusive ("solver_error": Clarabel's InsufficientProgress)
ISSUE_CASES = [
    ("647/500", "2573/50", "1/10000", "2389/25000", "14781/1000"),
    ("769/2000", "797/50", "231/250000", "4329/100000", "79633/100000"),
]
#: the two the 6,000-interval fuzz (seed 23 of :func:`random_case`) found the same way: Clarabel stopped with
#: NumericalError and InsufficientProgress on P's that pass the exact check (margins 0.44 and 0.38 in eta)
FUZZ_CASES = [
    ("553/250", "1763/1000", "301/1000000", "2489/500", "11216/25"),
    ("127/625", "791/25", "17/12500000", "3831/10", "10332"),
]


def plain_certifies(system: SampledSystem, lo: Fraction, hi: Fraction) -> bool:
    """The yardstick: (lmi) in xi, max t with (P - A^T P A)/Tc >= t I, trace P = 1, plain cvxpy + Clarabel."""
    import cvxpy as cp

    P, t, Tc = cp.Variable((3, 3), symmetric=True), cp.Variable(), float(system.Tc)
    constraints = [cp.trace(P) == 1, P >> 0]
    for r in (lo, hi):
        F = system.F(float(r))  # A = I + Tc F: (P - A^T P A)/Tc = -(F^T P + P F + Tc F^T P F)
        M = -(F.T @ P + P @ F + Tc * F.T @ P @ F)
        constraints.append((M + M.T) / 2 >> t * np.eye(3))
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            cp.Problem(cp.Maximize(t), constraints).solve(solver=cp.CLARABEL)
    except cp.error.SolverError:
        return False
    if P.value is None or not np.all(np.isfinite(P.value)):
        return False
    rounded = rationalize_symmetric((P.value + P.value.T) / 2, 14)
    return exact.verify(Certificate(system, (lo, hi), rounded)).valid


def _decimal(x: float, digits: int) -> Fraction:
    return Fraction(format(x, f".{digits}g"))


def random_case(rng: random.Random) -> tuple[SampledSystem, Fraction, Fraction, float]:
    """A random system and interval that reaches the hard cases: Tc from 1e-6 to 1e-2, k1 and k2 over 3.5
    decades, rho_U near the frozen limit (a quarter of the draws), both ends near it (a tenth), and rho_L down to
    1e-5 of it.  Returns (system, rho_L, rho_U, frozen limit as a float)."""
    while True:
        Tc = _decimal(10 ** rng.uniform(-6, -2), 3)
        k1 = _decimal(10 ** rng.uniform(-1, 2.5), 4)
        k2 = _decimal(10 ** rng.uniform(0, 3.5), 4)
        system = SampledSystem(k1, k2, Tc)
        limit = frozen_upper_float(system)
        if limit is None or not math.isfinite(limit) or limit < 1e-3:
            continue  # no frozen-stable range to draw from
        u = rng.random()
        if u < 0.1:
            lo = limit * (1 - 10 ** rng.uniform(-6, -1))
            hi = lo + (limit - lo) * rng.random()
        else:
            lo = limit * 10 ** rng.uniform(-5, -0.05)
            hi = limit * (1 - 10 ** rng.uniform(-7, -1)) if u < 0.35 else lo * (limit / lo) ** rng.random()
        lo, hi = _decimal(lo, 4), _decimal(hi, 5)
        if 0 < lo < hi:
            return system, lo, hi, limit


def _sample(seed: int, count: int):
    rng = random.Random(seed)
    return [random_case(rng) for _ in range(count)]


def _tightness(cases) -> dict:
    """Decide every case; run the yardstick where certify does not certify.  Counts, and the cases it misses."""
    counts = {"certified": 0, "refuted": 0, "inconclusive": 0, "yardstick_certifies_inconclusive": 0}
    missed = []
    for system, lo, hi, _ in cases:
        result = certify_interval(system, lo, hi)
        counts[result.verdict.value] += 1
        if result.verdict is not Verdict.CERTIFIED and plain_certifies(system, lo, hi):
            counts["yardstick_certifies_inconclusive"] += 1
            missed.append((str(system.k1), str(system.k2), str(system.Tc), str(lo), str(hi), result.reason))
    return {"counts": counts, "missed": missed}


def _assert_reaches_the_hard_cases(cases) -> None:
    """The sample is not only easy cases: small Tc, gains over decades, an end near the frozen limit."""
    assert min(float(s.Tc) for s, *_ in cases) < 1e-5
    assert max(float(s.k1) for s, *_ in cases) / min(float(s.k1) for s, *_ in cases) > 100
    assert max(float(s.k2) for s, *_ in cases) / min(float(s.k2) for s, *_ in cases) > 100
    near = [1 - float(hi) / limit for _, _, hi, limit in cases]
    assert sum(1 for d in near if abs(d) < 1e-3) >= len(cases) // 10


@pytest.mark.slow  # slow: a plain cvxpy solve from scratch per sampled interval (about 2 s): tightness, not soundness; the certificates are checked fast elsewhere
def test_a_fixed_sample_certifies_whatever_a_plain_solve_certifies():
    cases = _sample(seed=2023, count=100)
    _assert_reaches_the_hard_cases(cases)
    found = _tightness(cases)
    assert found["missed"] == []
    # neither side of the implication is empty: the sample has certified and uncertified intervals
    assert found["counts"]["certified"] >= 20 and found["counts"]["inconclusive"] >= 20, found["counts"]


@pytest.mark.slow  # slow: 5,000 intervals decided, plus a plain cvxpy solve from scratch where not certified: 230-270 s on 2 shared cores (about 140 s of CPU)
def test_five_thousand_random_intervals_certify_whatever_a_plain_solve_certifies():
    cases = _sample(seed=23, count=5000)
    _assert_reaches_the_hard_cases(cases)
    found = _tightness(cases)
    assert found["missed"] == [], found
    assert found["counts"]["certified"] >= 1000 and found["counts"]["inconclusive"] >= 1000, found["counts"]


@pytest.mark.parametrize("k1, k2, Tc, lo, hi", ISSUE_CASES + FUZZ_CASES)
def test_the_issue_cases_are_certified_by_the_python_api(k1, k2, Tc, lo, hi):
    system = SampledSystem(k1, k2, Tc)
    assert plain_certifies(system, Fraction(lo), Fraction(hi))  # the known answer
    result = certify.certify_interval(lo, hi, k1=k1, k2=k2, Tc=Tc)
    assert result.verdict is Verdict.CERTIFIED, result.reason
    assert exact.check_matrix(system, (Fraction(lo), Fraction(hi)), result.certificate.P).valid  # re-checked here
    # the solver's status and the attempt are recorded in the result and in the certificate's meta
    assert result.status and result.certificate.meta["status"] == result.status == result.lmi.status
    assert result.certificate.meta["attempt"] == result.attempt == result.attempts[-1][0]


@pytest.mark.parametrize("k1, k2, Tc, lo, hi", ISSUE_CASES)
def test_the_issue_cases_are_certified_by_certify_interval_class_quadratic(k1, k2, Tc, lo, hi, capsys):
    argv = ["interval", "--k1", k1, "--k2", k2, "--Tc", Tc, "--class", "quadratic", "--rho", lo, hi, "--json"]
    code = main(argv)
    out = json.loads(capsys.readouterr().out)
    assert code == 0 and out["verdict"] == "certified", out["reason"]
    row = out["classes"][0]
    assert row["class"] == "quadratic" and row["solver_status"] == out["certificate"]["meta"]["status"]
    assert row["attempt"] == out["certificate"]["meta"]["attempt"]
    cert = loads(json.dumps(out["certificate"]))  # the strict decoder of certificate files
    assert exact.verify(cert).valid and cert.system == SampledSystem(k1, k2, Tc)
