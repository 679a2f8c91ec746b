"""The regional certificate (certify.engine.region.certificate, region_lmi): solved, checked exactly, re-checked
independently here with sympy, round-tripped through its file, and invalid after any tampering."""

from __future__ import annotations

import copy
import json
from fractions import Fraction as F

import pytest
import sympy as sp

from certify.engine.region import certificate as region
from certify.engine.region import ellipsoid
from certify.engine.region import lmi as region_lmi
from certify.engine.region.domain import Domain
from certify.engine.system import SampledSystem
from certify.errors import CertificateFormatError

PAPER = SampledSystem.paper()
#: the tight clip [1/a_max, 1/a_min]: its box [1/9, 9] is certified with room, so the region is large
TIGHT = Domain.of(("1/10", "9/10"), ("0", "8"), ("10/9", "10"), "12000")


@pytest.fixture(scope="module")
def solved():
    result = region_lmi.solve_region(PAPER, TIGHT, "balanced", dwell_budget=(8, 0))
    assert result.valid, result.status
    return result


# --------------------------------------------------------------------------- an independent exact re-check
def _sympy(M):
    return sp.Matrix([[sp.Rational(x.numerator, x.denominator) for x in row] for row in M])


def _independent_check(cert: region.RegionCertificate) -> None:
    """(a), (b) and the claims, from the formulas of the paper and the brief, in sympy rationals."""
    k1, k2, Tc = (sp.Rational(x.numerator, x.denominator) for x in (cert.system.k1, cert.system.k2, cert.system.Tc))
    P = _sympy(cert.P)
    dom = cert.domain
    a_min, a_max = (sp.Rational(x.numerator, x.denominator) for x in dom.a_range)
    al, au = (sp.Rational(x.numerator, x.denominator) for x in dom.clip)

    def A(rho):  # (Ad), typed from the paper
        return sp.Matrix([[1, -Tc, 0], [Tc * k1 * k2 * rho, 1 - Tc * k2, Tc * k2 * (1 - rho)], [0, 1, 0]])

    assert P.is_positive_definite
    g2 = sp.Rational(cert.gamma_squared.numerator, cert.gamma_squared.denominator)
    assert g2 < 1
    for rho in (a_min * al, a_max * au):
        assert (P - A(rho).T * P * A(rho)).is_positive_definite
        assert (g2 * P - A(rho).T * P * A(rho)).is_positive_definite
    P_inv = P.inv()
    t2 = (sp.Rational(dom.u_max.numerator, dom.u_max.denominator) / k2) ** 2
    for s in (1 / a_max, 1 / a_min):
        for alpha in (al, au):
            v = sp.Matrix([alpha * k1, -s, s - alpha])  # c(a alpha)/a of the brief
            assert (v.T * P_inv * v)[0, 0] <= t2
    cl = cert.claims
    q = lambda x: sp.Rational(x.numerator, x.denominator)
    h = sp.Matrix([-Tc, 1, 1])
    assert q(cl.reference_step) ** 2 * P[0, 0] <= 1
    assert q(cl.regime_jump) ** 2 * (h.T * P * h)[0, 0] <= 1
    assert (q(cl.a_step) * 8 / a_min) ** 2 * (h.T * P * h)[0, 0] <= 1
    w_max2 = P_inv[1, 1]  # max_E w^2
    assert (a_min * q(cl.x2_bound) - 8) ** 2 >= w_max2 and q(cl.error_bound) ** 2 >= P_inv[0, 0]


def test_solved_certificate_passes_an_independent_check(solved):
    _independent_check(solved.certificate)
    assert solved.check.valid and all(solved.check.items.values())


def test_claims_are_tight_to_their_rounding(solved):
    cert = solved.certificate
    P = cert.P
    b = cert.claims.reference_step
    assert b**2 * P[0][0] <= 1 < (b + F(1, 10**5)) ** 2 * P[0][0] * F(1)  # 6 significant digits, rounded down
    assert cert.claims.d_step == cert.claims.regime_jump


def test_own_optima_beat_the_balanced_certificate(solved):
    c = solved.contraction
    step = region_lmi.solve_region(PAPER, TIGHT, "reference_step", contraction=c)
    jump = region_lmi.solve_region(PAPER, TIGHT, "regime_jump", contraction=c)
    assert step.valid and jump.valid
    cl = solved.certificate.claims
    assert step.certificate.claims.reference_step >= cl.reference_step * F(999, 1000)
    assert jump.certificate.claims.regime_jump >= cl.regime_jump * F(999, 1000)
    # the balanced P reaches the same fraction of both own optima (its objective)
    f_step = cl.reference_step / step.certificate.claims.reference_step
    f_jump = cl.regime_jump / jump.certificate.claims.regime_jump
    assert abs(f_step - f_jump) < F(1, 100)


def test_volume_optimum_is_valid():
    result = region_lmi.solve_region(PAPER, TIGHT, "initial_set", contraction=0.01)
    assert result.valid
    _independent_check(result.certificate)


def test_uncertifiable_box_gives_no_certificate():
    wide = Domain.of(("1/10", "9/10"), ("0", "8"), ("0.5", "12"), "12000")
    result = region_lmi.solve_region(PAPER, wide)
    assert result.certificate is None and not result.valid


def _direct_primal_value(objective: str, c: float) -> float:
    """The optimum of the P-form SDP written out directly in cvxpy (the matrix products, no precomputed map): the
    reference for the compiled, parametrised problem."""
    import cvxpy as cp
    import numpy as np

    S, J, G, corners, t2 = region_lmi._floats(PAPER, TIGHT)
    Tc = float(PAPER.Tc)
    P = cp.Variable((3, 3), symmetric=True)
    cons = [P >> 0]
    for Gi in G:
        M = (P - J @ P @ J) / Tc - (Gi.T @ P @ J + J @ P @ Gi) - Tc * (Gi.T @ P @ Gi) - c * P
        cons.append((M + M.T) / 2 >> 0)
    for vt in corners:
        block = cp.bmat([[np.array([[t2]]), vt.reshape(1, 3)], [vt.reshape(3, 1), P]])
        cons.append((block + block.T) / 2 >> 0)
    direction = ellipsoid.step_direction() if objective == "reference_step" else ellipsoid.jump_direction(PAPER)
    d = S @ np.array([float(x) for x in direction])
    problem = cp.Problem(cp.Minimize(d @ P @ d), cons)
    problem.solve(solver=cp.CLARABEL)
    return float(problem.value)


@pytest.mark.parametrize("objective", ["reference_step", "regime_jump"])
def test_the_compiled_primal_problem_has_the_optimum_of_the_direct_statement(objective):
    import numpy as np

    c = 1.0
    P, status = region_lmi._primal(PAPER, TIGHT, c, objective, None)  # optimal or optimal_inaccurate: both converge
    assert P is not None, status
    S = np.array(region_lmi.SCALING, dtype=float)
    direction = ellipsoid.step_direction() if objective == "reference_step" else ellipsoid.jump_direction(PAPER)
    d = S @ np.array([float(x) for x in direction])
    direct = _direct_primal_value(objective, c)
    assert abs(float(d @ P @ d) - direct) <= 1e-6 * abs(direct), (float(d @ P @ d), direct)


def test_the_compiled_primal_problem_never_returns_an_earlier_solve():
    """One compiled problem serves every solve: a solve the budget skips, or one that finds nothing, returns no P,
    not the last solve's."""
    from certify.engine.budget import BUDGET_SPENT, Budget

    assert region_lmi.primal_problem("direction") is region_lmi.primal_problem("direction")
    P, _ = region_lmi._primal(PAPER, TIGHT, 1.0, "reference_step", None)
    assert P is not None
    with Budget(0).bounding():
        P, status = region_lmi._primal(PAPER, TIGHT, 1.0, "reference_step", None)
    assert P is None and status == BUDGET_SPENT
    wide = Domain.of(("1/10", "9/10"), ("0", "8"), ("0.5", "12"), "12000")  # no P: its box is not certifiable
    region_lmi._primal(PAPER, TIGHT, 1.0, "reference_step", None)
    P, status = region_lmi._primal(PAPER, wide, 1.0, "reference_step", None)
    assert P is None, status


def test_first_sample_bounds_the_reference_step(solved):
    # at rest a step Delta r gives u_0 = k2 k1 alphahat Delta r; with alphahat = alpha_U it must stay <= u_max
    b = solved.certificate.claims.reference_step
    assert PAPER.k2 * PAPER.k1 * TIGHT.clip[1] * b <= TIGHT.u_max


# --------------------------------------------------------------------------- hand cases of the checker
def _hand(P, **claims) -> region.RegionCertificate:
    base = dict(
        reference_step=F(1),
        regime_jump=F(0),
        d_step=F(0),
        a_step=F(0),
        x2_bound=F(10**6),
        error_bound=F(10**6),
        action_bound=F(0),
    )
    return region.RegionCertificate(PAPER, TIGHT, P, F(1, 2), region.RegionClaims(**(base | claims)))


def test_checker_hand_case_with_identity():
    eye = ((F(1), F(0), F(0)), (F(0), F(1), F(0)), (F(0), F(0), F(1)))
    check = region.check(_hand(eye))
    assert not check.valid  # I is no Lyapunov matrix of A_d
    assert check.items["reference step: b^2 P_11 <= 1"]  # b = 1, P_11 = 1
    assert not region.check(_hand(eye, reference_step=F(1) + F(1, 10**12))).items["reference step: b^2 P_11 <= 1"]
    # h^T I h = 2 + Tc^2: J = 1/sqrt(2) passes, J = 0.7072 does not
    assert region.check(_hand(eye, regime_jump=F(7071, 10**4))).items["regime jump: J^2 h^T P h <= 1"]
    assert not region.check(_hand(eye, regime_jump=F(7072, 10**4))).items["regime jump: J^2 h^T P h <= 1"]


def test_corner_margin_is_the_schur_complement():
    P = ((F(3), F(1), F(0)), (F(1), F(2), F(1, 2)), (F(0), F(1, 2), F(1)))
    v = (F(1), F(-2), F(3))
    inv = _sympy(P).inv()
    expected = 5 - (sp.Matrix([1, -2, 3]).T * inv * sp.Matrix([1, -2, 3]))[0, 0]
    margin = ellipsoid.schur_complement(P, v, F(5))
    assert sp.Rational(margin.numerator, margin.denominator) == expected


# --------------------------------------------------------------------------- the file
def test_round_trip_and_hash(solved, tmp_path):
    cert = solved.certificate
    path = tmp_path / "region.json"
    cert.dump(path)
    back = region.load(path)
    assert back.sha256() == cert.sha256() and back.core() == cert.core()
    assert region.check(back).valid
    text = json.loads(path.read_text())
    assert text["schema"] == "certify.region/1" and text["level"] == "1"
    assert text["directions"]["regime_jump"] == ["-1/10000", "1", "1"]
    assert all(isinstance(x, str) for row in text["P"] for x in row)
    # meta is not hashed
    text["meta"] = {"note": "anything"}
    assert region.from_json(json.loads(json.dumps(text))).sha256() == cert.sha256()


TAMPER = [
    ("P", lambda o: o["P"][0].__setitem__(0, str(F(o["P"][0][0]) * F(1, 2)))),
    ("P symmetric", lambda o: o["P"][0].__setitem__(1, str(F(o["P"][0][1]) + 1))),
    ("a_range", lambda o: o["domain"].__setitem__("a_range", ["1/20", "9/10"])),
    ("clip", lambda o: o["domain"].__setitem__("clip", ["1/2", "12"])),
    ("u_max", lambda o: o["domain"].__setitem__("u_max", "100000")),
    ("d_range", lambda o: o["domain"].__setitem__("d_range", ["0", "1"])),
    ("Tc", lambda o: o["system"].__setitem__("Tc", "1/1000")),
    ("rho_box", lambda o: o.__setitem__("rho_box", ["1/10", "9"])),
    ("level", lambda o: o.__setitem__("level", "2")),
    ("direction", lambda o: o["directions"].__setitem__("regime_jump", ["0", "1", "1"])),
    ("gamma_squared", lambda o: o.__setitem__("gamma_squared", "1/2")),
    ("reference_step", lambda o: o["claims"].__setitem__("reference_step", str(F(o["claims"]["reference_step"]) * 2))),
    ("regime_jump", lambda o: o["claims"].__setitem__("regime_jump", str(F(o["claims"]["regime_jump"]) * 2))),
    ("d_step", lambda o: o["claims"].__setitem__("d_step", str(F(o["claims"]["d_step"]) * 2))),
    ("a_step", lambda o: o["claims"].__setitem__("a_step", str(F(o["claims"]["a_step"]) * 2))),
    ("x2_bound", lambda o: o["claims"].__setitem__("x2_bound", "1")),
    ("error_bound", lambda o: o["claims"].__setitem__("error_bound", "1/100")),
    ("dwell samples", lambda o: o["claims"]["dwell"].__setitem__("samples", o["claims"]["dwell"]["samples"] // 2)),
    ("dwell jump", lambda o: o["claims"]["dwell"].__setitem__("jump_mass", "11")),
    ("dwell samples 1e12", lambda o: o["claims"]["dwell"].__setitem__("samples", 10**12)),  # true, not canonical
]


@pytest.mark.parametrize("name, tamper", TAMPER, ids=[t[0] for t in TAMPER])
def test_tampering_with_any_field_invalidates(solved, short_numbers, name, tamper):
    original = solved.certificate.to_json()
    obj = copy.deepcopy(original)
    tamper(obj)
    try:
        cert = region.from_json(json.loads(json.dumps(obj)))
    except CertificateFormatError:
        return  # rejected at load: also invalid
    assert cert.sha256() != solved.certificate.sha256()
    assert not region.check(cert).valid, f"tampered {name} still checks"


BAD_FILES = [
    ('{"schema": "certify.region/1", "schema": "x"}', "duplicate key"),
    ('{"schema": "certify.certificate/1"}', "schema must be"),
    ("[]", "must be a JSON object"),
    ('{"schema": "certify.region/1", "extra": 1}', "unknown field 'extra'"),
    ("not json", "not valid JSON"),
]


@pytest.mark.parametrize("text, message", BAD_FILES)
def test_strict_loading(text, message):
    with pytest.raises(CertificateFormatError, match=message):
        region.loads(text)


def test_strict_loading_of_numbers_and_fields(solved):
    good = solved.certificate.to_json()
    for change, message in [
        (lambda o: o["P"][0].__setitem__(0, "NaN"), "finite decimal"),
        (lambda o: o["P"][0].__setitem__(0, "1e999999"), "exponent"),
        (lambda o: o["claims"].__setitem__("bogus", "1"), "unknown claim"),
        (lambda o: o["claims"].pop("x2_bound"), "missing field"),
        (lambda o: o["domain"].__setitem__("a_range", ["0", "1"]), "a_min must be > 0"),
        (lambda o: o["claims"]["dwell"].__setitem__("samples", 0), "samples"),
        (lambda o: o["system"].__setitem__("k3", "1"), "system must hold exactly"),
    ]:
        obj = copy.deepcopy(good)
        change(obj)
        with pytest.raises(CertificateFormatError, match=message):
            region.loads(json.dumps(obj))
    with pytest.raises(CertificateFormatError, match="NaN"):
        region.loads(json.dumps(good).replace('"level": "1"', '"level": NaN'))


#: tampers that leave a true (weaker) statement: only the hash can reveal them
WEAKENING = {"u_max"}


@pytest.mark.parametrize("name, tamper", TAMPER, ids=[t[0] for t in TAMPER])
def test_tampering_with_a_recomputed_hash(solved, short_numbers, name, tamper):
    """A determined tamperer recomputes the sha256 field: the mathematics still catches every
    strengthening edit, and a trusted hash (expected_sha256, e.g. from the audit record) catches the rest."""
    original = solved.certificate
    obj = copy.deepcopy(original.to_json())
    tamper(obj)
    obj.pop("sha256")
    try:
        fresh = region.from_json(obj | {"sha256": "0" * 64})
    except CertificateFormatError:
        return
    obj["sha256"] = fresh.sha256()
    cert = region.from_json(obj)
    assert region.check(cert).valid == (name in WEAKENING)
    assert not region.check(cert, expected_sha256=original.sha256()).valid
    assert region.check(original, expected_sha256=original.sha256()).valid


def test_the_checker_loads_no_solver(solved, tmp_path):
    """Loading and checking a region certificate imports neither cvxpy nor clarabel (run in a fresh interpreter)."""
    import subprocess
    import sys

    path = tmp_path / "region.json"
    solved.certificate.dump(path)
    code = (
        "import sys; from certify.engine.region import certificate as region; "
        f"ok = region.check(region.load({str(path)!r})).valid; "
        "print(ok, 'cvxpy' in sys.modules, 'clarabel' in sys.modules)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout.split()
    assert out == ["True", "False", "False"]


def test_a_finite_candidate_is_checked_exactly_whatever_the_solver_status(clarabel_stops_early):
    """Clarabel stopping with InsufficientProgress: the finite P it returned still goes to the exact checker, which
    alone makes the certificate valid (issue 23; cvxpy names the kept iterate "optimal_inaccurate")."""
    for objective in ("balanced", "initial_set"):
        result = region_lmi.solve_region(PAPER, TIGHT, objective, dwell_budget=(8, 0))
        assert result.valid and result.status == "optimal_inaccurate", result.status
        assert result.certificate.meta["status"] == "optimal_inaccurate" and region.check(result.certificate).valid
        _independent_check(result.certificate)
