"""The rate-bounded class on any affine family (issue 19): decide, the family certificate, its exact check.

Independent re-check: sympy, sharing no code with certify's checker, evaluates the certificate's P(rho) (linear
interpolation of its grid values) and A(rho) = A0 + rho A1 from the file alone and tests the decrease
P(rho) - A(rho)^T P(rho') A(rho) > 0 exactly (sympy's positive-definiteness test) at many admissible pairs
|rho' - rho| <= delta, the window ends and the grid points among them: a necessary condition the proof must imply.
"""

from __future__ import annotations

import json
from dataclasses import replace
from fractions import Fraction as F

import pytest
import sympy as sp
from general_systems import FOUR, family, rotation, scalar

from certify.engine.affine import AffineSystem
from certify.engine.rate.certificate import FAMILY_COORDINATES, loads
from certify.engine.rate.check import check_rate_certificate
from certify.engine.rate.decide import MAX_STATES, certify_rate
from certify.engine.rate.polynomial import determinant, poly
from certify.errors import CertificateFormatError, ParameterError
from certify.verdict import Verdict


def _sp(x) -> sp.Rational:
    return sp.Rational(str(x))


def sympy_recheck(obj: dict, samples: int = 9) -> bool:
    """The decrease condition at sampled admissible pairs, from the certificate's JSON alone (module docstring)."""
    A0, A1 = (sp.Matrix([[_sp(x) for x in row] for row in obj["family"][k]]) for k in ("A0", "A1"))
    lo, hi, delta = _sp(obj["rho"][0]), _sp(obj["rho"][1]), _sp(obj["delta"])
    Ps = [sp.Matrix([[_sp(x) for x in row] for row in M]) for M in obj["P"]]
    if obj["parametrisation"]["kind"] == "affine":
        grid = [lo, hi]
        Ps = [Ps[0] + lo * Ps[1], Ps[0] + hi * Ps[1]]  # P(rho) = P0 + rho P1 at the two ends
    else:
        grid = [_sp(g) for g in obj["parametrisation"]["grid"]]

    def P(r):
        for a, b, Pa, Pb in zip(grid, grid[1:], Ps, Ps[1:]):
            if a <= r <= b:
                return Pa + (r - a) / (b - a) * (Pb - Pa)
        raise AssertionError(f"{r} outside the grid")

    if not all(M.is_positive_definite for M in Ps):
        return False
    points = sorted({lo + (hi - lo) * sp.Rational(i, samples - 1) for i in range(samples)} | set(grid))
    for r in points:
        A = A0 + r * A1
        window = [x for x in (r - delta, r, r + delta, *grid) if lo <= x <= hi and abs(x - r) <= delta]
        for r_next in window:
            if not (P(r) - A.T * P(r_next) * A).is_positive_definite:
                return False
    return True


@pytest.fixture(scope="module")
def four_rate():
    # [0, 0.9] at delta = 0.01: refuted for arbitrary switching (the golden pair), certified at this rate
    result = certify_rate(FOUR, "0", "0.9", "0.01")
    assert result.verdict is Verdict.CERTIFIED
    return result.certificate


def test_a_family_rate_certificate_is_rechecked_by_sympy(four_rate):
    obj = json.loads(json.dumps(four_rate.to_json()))
    assert "family" in obj and "system" not in obj and obj["coordinates"] == FAMILY_COORDINATES
    assert sympy_recheck(obj)


def test_a_family_rate_certificate_round_trips(four_rate):
    again = loads(json.dumps(four_rate.to_json()))
    assert again.system.A0 == FOUR.A0 and again.sha256() == four_rate.sha256() and again.sha256_matches
    assert check_rate_certificate(again).valid


@pytest.mark.parametrize("tamper", ["delta", "family entry", "P entry"])
def test_a_tampered_family_rate_certificate_is_invalid(four_rate, tamper):
    if tamper == "delta":  # 0.9 per sample admits the golden pair's divergent switching
        cert = replace(four_rate, delta=F(9, 10))
    elif tamper == "family entry":  # the rotation block's slope 1/4 -> 1: A(0.9) has the radius 1.4
        A1 = [list(r) for r in FOUR.A1]
        A1[0][0], A1[0][1], A1[1][0], A1[1][1] = F(3, 5), F(-4, 5), F(4, 5), F(3, 5)
        cert = replace(four_rate, system=AffineSystem(FOUR.A0, A1))
    else:  # the first vertex value of P loses its positive definiteness
        P0 = [list(r) for r in four_rate.matrices[0]]
        P0[0][0] = -P0[0][0]
        cert = replace(four_rate, matrices=(tuple(map(tuple, P0)), *four_rate.matrices[1:]))
    assert check_rate_certificate(cert).valid is False
    assert not sympy_recheck(json.loads(json.dumps(cert.to_json())))  # the independent check agrees


def test_the_forms_are_not_mixed(four_rate):
    obj = four_rate.to_json()
    with pytest.raises(CertificateFormatError, match="either 'system'"):
        loads(json.dumps({**obj, "system": {"k1": "10", "k2": "100", "Tc": "1e-4"}}))
    with pytest.raises(CertificateFormatError, match="the family's state"):
        loads(json.dumps({**obj, "coordinates": "xi = [e_k, w_k, w_{k-1}]"}))
    with pytest.raises(CertificateFormatError, match=r"P\[0\] must be a 4x4"):
        loads(json.dumps({**obj, "P": [[["1"]]] * len(obj["P"])}))


def test_negative_rho_and_a_frozen_refutation_by_name():
    easy = family(rotation(F(1, 2), F(1, 4)), scalar(F(1, 2), F(1, 8)))  # Schur for rho in (-6, 2)
    result = certify_rate(easy, "-5", "1.5", "0.1")
    assert result.verdict is Verdict.CERTIFIED and result.rho == (F(-5), F(3, 2))
    assert sympy_recheck(json.loads(json.dumps(result.certificate.to_json())), samples=5)
    refuted = certify_rate(easy, "-5", "2.5", "0.1")
    assert refuted.verdict is Verdict.REFUTED and "A(rho)" in refuted.reason and "Schur-Cohn" in refuted.reason


def test_the_rate_class_refuses_a_family_past_its_cap():
    big = AffineSystem([[F(1, 2) if i == j else 0 for j in range(9)] for i in range(9)], [[0] * 9] * 9)
    with pytest.raises(ParameterError, match=f"at most {MAX_STATES} states, got 9"):
        certify_rate(big, "0", "1", "0.1")


@pytest.mark.parametrize("n", [4, 5])
def test_the_determinant_of_a_polynomial_matrix_is_sympys(n):
    # entries of degree <= 3 with small integer coefficients (a fixed pattern), cubic on the diagonal only, so det
    # has the full degree 3n the interpolation must reach: against sympy's symbolic determinant
    x = sp.Symbol("x")
    coeffs = [[[(3 * i + 5 * j + 7 * k) % 5 - 2 for k in range(3)] + [int(i == j)] for j in range(n)] for i in range(n)]
    M = tuple(tuple(poly(c) for c in row) for row in coeffs)
    S = sp.Matrix(n, n, lambda i, j: sum(c * x**k for k, c in enumerate(coeffs[i][j])))
    expected = sp.Poly(S.det(), x).all_coeffs()[::-1]
    assert len(expected) == 3 * n + 1
    assert determinant(M) == poly([F(int(c)) for c in expected])
