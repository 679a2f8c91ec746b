"""The polynomial (SOS) kind on any affine family (issue 19): decide, maximal interval, the family certificate.

Independent answers: block-diagonal families of known blocks (tests/general_systems.py), and a sympy re-check of a
family certificate that shares no code with certify's checker (the vertices built from A0 + rho A1 by sympy, V and
each decrease form expanded by sympy, Q and every S_i positive definite by sympy's exact test).
"""

from __future__ import annotations

import json
from dataclasses import replace
from fractions import Fraction as F

import pytest
import sympy as sp
from general_systems import FOUR, family, rotation, scalar

from certify.engine import interval
from certify.engine.sos.certificate import FAMILY_COVERAGE, SYSTEM_COVERAGE, loads
from certify.engine.sos.check import check_polynomial_certificate
from certify.engine.sos.search import certify_switching_sos, max_upper_sos
from certify.engine.system import SampledSystem
from certify.engine.witness.refutation import refutation_frontier
from certify.errors import CertificateFormatError
from certify.verdict import Verdict

#: rotation (1/2 + rho/4) R, Schur for rho in (-6, 2), and the scalar 1/2 + rho/8, Schur for rho in (-12, 4):
#: every interval inside (-6, 2) has the common P = I, so every degree certifies it (the lift of P = I at least)
EASY = family(rotation(F(1, 2), F(1, 4)), scalar(F(1, 2), F(1, 8)))


def sympy_recheck(cert) -> bool:
    """Re-check a family certificate from its JSON alone with sympy (no certify code)."""
    obj = json.loads(json.dumps(cert.to_json()))
    A0, A1 = (sp.Matrix([[sp.Rational(x) for x in row] for row in obj["family"][k]]) for k in ("A0", "A1"))
    T = sp.Matrix([[sp.Rational(x) for x in r] for r in obj["coordinates"]["balancing"]]) * sp.Matrix(
        [[sp.Rational(x) for x in r] for r in obj["coordinates"]["scaling"]]
    )
    n = A0.shape[0]
    y = sp.symbols(f"y0:{n}")
    z = sp.Matrix([sp.prod([v**e for v, e in zip(y, exps)]) for exps in obj["basis"]])
    Q = sp.Matrix([[sp.Rational(x) for x in r] for r in obj["Q"]])
    V = sp.expand((z.T * Q * z)[0])
    gamma, scale, d = sp.Rational(obj["gamma"]), sp.Rational(obj["scale"]), obj["degree"] // 2
    if not Q.is_positive_definite:
        return False
    for rho, G in zip(obj["rho"], obj["S"]):
        A = T * (A0 + sp.Rational(rho) * A1) * T.inv()
        image = dict(zip(y, list(A * sp.Matrix(y))))
        decrease = sp.expand((gamma ** (2 * d) * V - V.subs(image, simultaneous=True)) / scale)
        S = sp.Matrix([[sp.Rational(x) for x in r] for r in G])
        if sp.expand((z.T * S * z)[0] - decrease) != 0 or not S.is_positive_definite:
            return False
    return True


@pytest.fixture(scope="module")
def easy_certificate():
    result = certify_switching_sos(EASY, "-5", "1.9", 4)
    assert result.verdict is Verdict.CERTIFIED
    return result.certificate


def test_a_block_diagonal_family_is_certified_and_rechecked_by_sympy(easy_certificate):
    assert easy_certificate.system.n == 3 and easy_certificate.rho == (F(-5), F(19, 10))
    assert easy_certificate.coverage == FAMILY_COVERAGE != SYSTEM_COVERAGE
    assert sympy_recheck(easy_certificate)


def test_a_family_sos_certificate_round_trips(easy_certificate):
    obj = json.loads(json.dumps(easy_certificate.to_json()))
    assert "family" in obj and "system" not in obj
    again = loads(json.dumps(obj))
    assert again.system.A0 == EASY.A0 and again.sha256() == easy_certificate.sha256() == obj["sha256"]
    assert check_polynomial_certificate(again).valid


@pytest.mark.parametrize("tamper", ["family entry", "rho past the frozen end", "Q entry"])
def test_a_tampered_family_sos_certificate_is_invalid(easy_certificate, tamper):
    if tamper == "family entry":  # the scalar block's slope 1/8 -> 1/2: A(1.9) has the eigenvalue 1.45
        A1 = [list(r) for r in EASY.A1]
        A1[2][2] = F(1, 2)
        cert = replace(easy_certificate, system=type(EASY)(EASY.A0, A1))
    elif tamper == "rho past the frozen end":  # A(2.5): rotation radius 1.125
        cert = replace(easy_certificate, rho=(F(-5), F(5, 2)))
    else:
        Q = [list(r) for r in easy_certificate.Q]
        Q[0][0] += 1
        cert = replace(easy_certificate, Q=Q)
    assert check_polynomial_certificate(cert).valid is False
    assert not sympy_recheck(cert)  # the independent check agrees


def test_a_certificate_with_both_system_and_family_is_refused(easy_certificate):
    obj = easy_certificate.to_json()
    obj["system"] = {"k1": "10", "k2": "100", "Tc": "1e-4"}
    with pytest.raises(CertificateFormatError, match="either 'system' or 'family'"):
        loads(json.dumps(obj))


def test_a_family_past_the_polynomial_cap_is_refused(easy_certificate):
    obj = easy_certificate.to_json()
    big = [["0"] * 13 for _ in range(13)]
    obj["family"] = {"A0": big, "A1": big}
    with pytest.raises(CertificateFormatError, match="13 states; at most 12"):
        loads(json.dumps(obj))


@pytest.mark.slow  # slow: three searches (about 11 s); the certificate and witness proof steps are tested fast above
def test_sos_on_the_golden_pair_lies_between_the_quadratic_reach_and_the_witness():
    # from rho_L = 0 on FOUR: sos4 never loses what the quadratic kind certifies (the lift), and never passes the
    # proved witness of the same family (tests/test_general_witness.py) -- both derived by other code
    quadratic = interval.max_upper(FOUR, 0)
    sos4 = max_upper_sos(FOUR, 0, 4)
    assert quadratic.certified and sos4.certified
    assert sos4.rho_hi >= quadratic.rho_hi
    assert check_polynomial_certificate(sos4.certificate).valid
    frontier = refutation_frontier(FOUR, 0, start=sos4.rho_hi)
    assert frontier is not None and sos4.rho_hi < frontier.rho_hi


def test_decide_refutes_a_frozen_unstable_end_of_a_family_by_name():
    result = certify_switching_sos(EASY, "0", "3", 4)
    assert result.verdict is Verdict.REFUTED and "A(rho)" in result.reason and "Schur-Cohn" in result.reason


def test_the_paper_sos_certificate_keeps_its_form():
    result = certify_switching_sos(SampledSystem.paper(), "0.1", "60", 4, refute=False)
    obj = result.certificate.to_json()
    assert "system" in obj and "family" not in obj and obj["coverage"] == SYSTEM_COVERAGE
