"""The quadratic kind of (lmi) on any affine family (issue 19): decide, maximal intervals, the family certificate.

Answers are derived independently of the code under test: the paper path for the paper's loop given as a family,
and block-diagonal families whose blocks are known (tests/general_systems.py).
"""

from __future__ import annotations

import json
from fractions import Fraction as F

import numpy as np
import pytest
import sympy as sp
from general_systems import FOUR, FOUR_FROZEN, SIX, blockdiag, family, rotation, scalar

from certify.engine import interval
from certify.engine.affine import AffineSystem
from certify.engine.certificate import Certificate, loads
from certify.engine.decide import certify_interval
from certify.engine.exact import verify
from certify.engine.system import SampledSystem
from certify.errors import CertificateFormatError, ParameterError
from certify.verdict import Verdict

PAPER_SETTINGS = [("10", "100", "1e-4", "0.1"), ("10", "100", "1e-3", "0.1"), ("10", "77", "1e-4", "0.1")]


@pytest.mark.parametrize(("k1", "k2", "Tc", "rho_lo"), PAPER_SETTINGS)
def test_the_paper_loop_as_a_family_with_its_hints_gives_the_paper_path_exactly(k1, k2, Tc, rho_lo):
    # the family carries the paper's solver hints (scale Tc, the coordinates eta): the same maps, the same search
    paper = SampledSystem(k1, k2, Tc)
    direct, general = interval.max_upper(paper, rho_lo), interval.max_upper(paper.affine(), rho_lo)
    assert general.rho_hi == direct.rho_hi and general.bracket == direct.bracket
    assert general.certificate.P == direct.certificate.P
    assert general.iterations == direct.iterations


def test_the_plain_A0_A1_of_the_paper_gives_the_same_certified_rho_U():
    # no hints at all (S = J = I, h = 1): a different conditioning, the same certified end at the paper's setting
    paper = SampledSystem.paper()
    fam = paper.affine()
    plain = AffineSystem(fam.A0, fam.A1)
    assert interval.max_upper(plain, "0.1").rho_hi == interval.max_upper(paper, "0.1").rho_hi


def test_a_rotation_block_is_certified_up_to_its_frozen_limit_from_below():
    # (1/2 + rho/4) R and the scalar -1/2 + rho/8: both Schur iff rho < 2 (rotation) and < 12 (scalar), P = I works on
    # every [lo, hi] with hi < 2, so the reach is the frozen limit 2 (approached from below, never reached)
    system = family(rotation(F(1, 2), F(1, 4)), scalar(F(-1, 2), F(1, 8)))
    search = interval.max_upper(system, "0")
    assert search.certified and search.rho_hi < 2
    assert search.rho_hi > 2 * (1 - 2e-3)  # the bisection stops at a relative width of 1e-4, plus the solver's edge
    assert abs(search.limit - 2) < 1e-9  # the frozen cap: the rotation block's |r| = 1 at rho = 2


def test_the_block_diagonal_reach_is_the_smallest_block_reach():
    # the paper block's reach from 0.1 (66.48) is below the other blocks' frozen limits (110, 270): SIX's reach is it
    paper = interval.max_upper(SampledSystem.paper(), "0.1")
    six = interval.max_upper(SIX, "0.1")
    assert six.certified
    # both brackets hold the paper block's edge: they overlap (each end verified, each failed probe failed)
    assert six.bracket[0] < paper.bracket[1] and paper.bracket[0] < six.bracket[1]
    assert abs(six.rho_hi - paper.rho_hi) <= 2e-4 * paper.rho_hi  # two bisection widths


def test_the_frozen_cap_of_a_family_is_its_stable_range():
    search = interval.max_upper(FOUR, "0")
    assert abs(search.limit - FOUR_FROZEN[1]) < 1e-9
    assert interval.max_upper(FOUR, "1.8").rho_hi is None  # 1.8 is past the frozen end: nothing to search


def test_decide_refutes_a_frozen_unstable_end_by_schur_cohn():
    result = certify_interval(FOUR, "0", "2")
    assert result.verdict is Verdict.REFUTED and result.refutation == {"kind": "frozen", "rho": "2"}
    assert "A(rho) is not Schur stable at the endpoint rho = 2 (exact Schur-Cohn test)" in result.reason


def test_a_negative_rho_interval_of_a_family():
    # the golden pair's frozen set reaches below 0 (-0.7716): [-0.5, -0.4] is a legitimate family interval
    result = certify_interval(FOUR, "-1/2", "-2/5")
    assert result.verdict is Verdict.CERTIFIED and result.certificate.rho == (F(-1, 2), F(-2, 5))
    search = interval.min_lower(FOUR, "0")
    assert search.certified and FOUR_FROZEN[0] < search.rho_lo < 0


def test_the_paper_keeps_rho_positive_and_a_family_caps_at_1e9():
    with pytest.raises(ParameterError, match="must be > 0"):
        certify_interval(SampledSystem.paper(), "-1", "4")
    with pytest.raises(ParameterError, match=r"outside the supported range \[-1e9, 1e9\]"):
        certify_interval(FOUR, "-2e9", "0")


def _sympy_recheck(system: AffineSystem, rho, P) -> bool:
    """An independent exact re-check with sympy: P > 0 and P - A^T P A > 0 at both ends (all leading minors > 0)."""
    P_ = sp.Matrix([[sp.Rational(x.numerator, x.denominator) for x in row] for row in P])
    ok = all(P_[:k, :k].det() > 0 for k in range(1, P_.rows + 1))
    for r in rho:
        A = sp.Matrix(system.A0) + sp.Rational(r.numerator, r.denominator) * sp.Matrix(system.A1)
        M = P_ - A.T * P_ * A
        ok = ok and all(M[:k, :k].det() > 0 for k in range(1, M.rows + 1))
    return ok


@pytest.mark.parametrize("system", [FOUR, SIX], ids=["4-state", "6-state"])
def test_a_family_certificate_round_trips_and_is_rechecked_independently(system):
    lo, hi = (F(0), F(1, 2)) if system is FOUR else (F(1, 10), F(4))
    result = certify_interval(system, lo, hi)
    assert result.verdict is Verdict.CERTIFIED
    cert = result.certificate
    text = json.dumps(cert.to_json())
    again = loads(text)
    # the file holds the family's mathematics (A0, A1), not its labels or solver hints
    assert again.core() == cert.core() and again.sha256() == cert.sha256()
    assert (again.system.A0, again.system.A1) == (system.A0, system.A1)
    assert "family" in cert.to_json() and "system" not in cert.to_json()
    assert cert.to_json()["sha256_covers"].endswith("{schema, family, rho, P}")
    assert verify(again).valid
    assert _sympy_recheck(system, cert.rho, cert.P)


def test_the_paper_certificate_keeps_its_form_byte_for_byte():
    cert = certify_interval(SampledSystem.paper(), "0.1", "4").certificate
    core = cert.to_json()
    assert list(core)[:4] == ["schema", "system", "rho", "P"] and "family" not in core
    assert core["sha256_covers"] == "canonical JSON (sorted keys, no whitespace) of {schema, system, rho, P}"


def _family_file(cert: Certificate) -> dict:
    return json.loads(json.dumps(cert.to_json()))


def test_tampering_with_a_family_certificate():
    cert = certify_interval(FOUR, "0", "1/2").certificate
    base = _family_file(cert)
    # every entry of the family, the interval and P: changed -> invalid (or malformed), never valid
    n = FOUR.n
    edits = [("family", "A0", i, j) for i in range(n) for j in range(n)] + [
        ("family", "A1", i, j) for i in range(n) for j in range(n)
    ]
    for _, key, i, j in edits:
        obj = json.loads(json.dumps(base))
        old = F(obj["family"][key][i][j])
        obj["family"][key][i][j] = str(old + F(1, 3))
        assert not verify(loads(json.dumps(obj))).valid or _sympy_recheck(
            loads(json.dumps(obj)).system, cert.rho, cert.P
        ), f"{key}[{i}][{j}]"
    obj = json.loads(json.dumps(base))
    obj["rho"][1] = "1.9"  # past what P proves (a wider interval)
    assert not verify(loads(json.dumps(obj))).valid
    obj = json.loads(json.dumps(base))
    obj["P"][0][0] = str(-F(obj["P"][0][0]))
    assert not verify(loads(json.dumps(obj))).valid


@pytest.mark.parametrize(
    ("edit", "needle"),
    [
        (lambda o: o.update(system={"k1": "10", "k2": "100", "Tc": "1e-4"}), "either 'system'"),
        (lambda o: o["family"].pop("A1"), "exactly A0 and A1"),
        (lambda o: o["family"]["A0"].pop(), "must be square"),
        (lambda o: o["family"].update(A1=[["0"]]), "A1 is 1x1 but A0 is 4x4"),
        (lambda o: o.update(P=[["1"]]), "P must be a 4x4 matrix"),
        (lambda o: o["family"]["A0"][0].__setitem__(0, "nan"), "family.A0[0][0]"),
        (lambda o: o["family"].update(B=[]), "exactly A0 and A1"),
        (lambda o: o.update(rho=["1", "0"]), "lower < upper"),
    ],
)
def test_malformed_family_certificates_give_one_line(edit, needle):
    obj = _family_file(certify_interval(FOUR, "0", "1/2").certificate)
    edit(obj)
    with pytest.raises(CertificateFormatError) as info:
        loads(json.dumps(obj))
    assert needle in str(info.value) and "\n" not in str(info.value)


def test_a_one_state_and_a_sixteen_state_family():
    one = AffineSystem([[F(1, 2)]], [[F(1, 4)]])
    assert certify_interval(one, "-5", "1").verdict is Verdict.CERTIFIED  # |1/2 + rho/4| < 1 on [-5, 1]
    # 16 states: eight rotation blocks of radii 1/2 + rho k/40: Schur iff rho < 20/k; [0, 1] certified (P = I works)
    blocks = [rotation(F(1, 2), F(k, 40)) for k in range(1, 9)]
    big = AffineSystem(blockdiag(*(b[0] for b in blocks)), blockdiag(*(b[1] for b in blocks)))
    result = certify_interval(big, "0", "1")
    assert big.n == 16 and result.verdict is Verdict.CERTIFIED
    assert np.allclose(result.certificate.P_float(), result.certificate.P_float().T)
