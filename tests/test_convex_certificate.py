"""The convex-norm certificate ``certify.convex/1`` on the paper's clip box: round trip, tampering
(every field), malformed files, an independent sympy re-check, and the invariance at interior rho that a
polynomial (non-convex) certificate does not give."""

import copy
import json
from fractions import Fraction

import pytest
import sympy as sp
from _strategies import fractions
from hypothesis import given, settings
from hypothesis import strategies as st

from certify.engine.convex.certificate import FAMILY_COVERAGE, SCHEMA, ConvexCertificate, load, loads
from certify.engine.convex.check import check_convex_certificate
from certify.engine.convex.hessian import hessian_basis
from certify.engine.convex.search import decide, max_interval
from certify.engine.sos.polynomial import gram_form, monomial_basis
from certify.engine.system import SampledSystem
from certify.errors import CertificateFormatError
from certify.verdict import Verdict

F = Fraction
PAPER = SampledSystem("10", "100", "1e-4")
#: the rho box of the paper's clip (0.5, 12) on a in [0.1, 0.9]
BOX = (F(1, 20), F(54, 5))


# the paper's clip box ------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def box_result():
    result = decide(PAPER, *BOX)
    assert result.verdict is Verdict.CERTIFIED, result.reason
    return result


def test_the_clip_box_is_certified_by_a_convex_norm(box_result):
    cert = box_result.certificate
    assert cert.rho == BOX and cert.degree == 6
    assert cert.family == (PAPER.affine().A0, PAPER.affine().A1)
    assert cert.coverage == FAMILY_COVERAGE
    assert box_result.verification.decay_upper < 1
    assert "margin" in box_result.claimed  # the solver's word, kept apart from the verdict


def test_round_trip_hash_and_meta(tmp_path, box_result):
    cert = box_result.certificate
    path = tmp_path / "convex.json"
    cert.dump(path)
    again = load(path)
    assert again == cert and again.sha256() == cert.sha256() == again.stored_sha256
    assert check_convex_certificate(again).valid
    obj = json.loads(path.read_text())
    assert obj["schema"] == SCHEMA and obj["meta"]["generator"] == "certify.convex"
    obj["meta"]["solver"] = "anything"  # meta is not covered by the hash and never read by the checker
    assert check_convex_certificate(loads(json.dumps(obj))).valid


def _bump(text):
    return str(Fraction(text) + Fraction(1, 10**9))


def _pair(key, i, j, k=None):
    def tamper(obj):
        M = obj[key] if k is None else obj[key][k]
        M[i][j] = _bump(M[i][j])
        if i != j:
            M[j][i] = M[i][j]

    return tamper


def _entry(key, sub, i, j):
    def tamper(obj):
        obj[key][sub][i][j] = _bump(obj[key][sub][i][j])

    return tamper


TAMPERS = {
    "schema": lambda o: o.__setitem__("schema", "certify.polynomial/1"),
    "family.A0": _entry("family", "A0", 1, 0),
    "family.A1": _entry("family", "A1", 1, 2),
    "rho[0]": lambda o: o["rho"].__setitem__(0, "1/25"),
    "rho[1]": lambda o: o["rho"].__setitem__(1, "11"),
    "coordinates": lambda o: o["coordinates"][0].__setitem__(1, _bump(o["coordinates"][0][1])),
    "degree": lambda o: o.__setitem__("degree", 4),
    "decay": lambda o: o.__setitem__("decay", "99999/100000"),
    "scale": lambda o: o.__setitem__("scale", "1/1000"),
    "Q": _pair("Q", 0, 2),
    "Q diagonal": _pair("Q", 4, 4),
    "H": _pair("H", 1, 5),
    "H diagonal": _pair("H", 17, 17),
    "S[0]": _pair("S", 0, 3, 0),
    "S[1]": _pair("S", 2, 9, 1),
    "coverage": lambda o: o.__setitem__("coverage", "every sequence whatsoever"),
    "sha256": lambda o: o.__setitem__("sha256", "0" * 64),
    "remove S[1]": lambda o: o["S"].pop(),
    "remove H": lambda o: o.pop("H"),
    "remove rho": lambda o: o.pop("rho"),
}


@pytest.mark.parametrize("rehash", [False, True], ids=["stale-sha", "rehashed"])
@pytest.mark.parametrize("name", sorted(TAMPERS))
def test_tampering_any_field_makes_the_certificate_invalid_or_malformed(box_result, name, rehash):
    """Every field changed: malformed, or invalid by the mathematics even when the sha256 is recomputed."""
    obj = copy.deepcopy(box_result.certificate.to_json())
    TAMPERS[name](obj)
    if rehash and name != "sha256":
        try:
            obj["sha256"] = ConvexCertificate.from_json({**copy.deepcopy(obj), "sha256": "0" * 64}).sha256()
        except CertificateFormatError:
            return  # malformed
    try:
        cert = loads(json.dumps(obj))
    except CertificateFormatError:
        return
    check = check_convex_certificate(cert)
    assert not check.valid, f"{name}: tampered certificate still valid"
    if rehash and name != "sha256":
        assert "the stored sha256 does not match the content" not in check.reasons


MALFORMED = {
    "duplicate key": lambda t: t.replace('"degree": 6', '"degree": 6, "degree": 6', 1),
    "NaN": lambda t: t.replace('"decay": "1"', '"decay": NaN', 1),
    "unknown key": lambda t: t.replace('"degree": 6', '"degree": 6, "gamma": "1"', 1),
    "bool degree": lambda t: t.replace('"degree": 6', '"degree": true', 1),
    "odd degree": lambda t: t.replace('"degree": 6', '"degree": 5', 1),
    "huge number": lambda t: t.replace('"decay": "1"', '"decay": "1e999"', 1),
    "zero decay": lambda t: t.replace('"decay": "1"', '"decay": "0"', 1),
    "negative scale": lambda t: t.replace('"scale": "1/10000"', '"scale": "-1/10000"', 1),
    "matrices beside family": lambda t: t.replace('"degree": 6', '"degree": 6, "matrices": [[["1"]]]', 1),
}


@pytest.mark.parametrize("name", sorted(MALFORMED))
def test_malformed_files_are_rejected(box_result, name):
    text = json.dumps(box_result.certificate.to_json())
    bad = MALFORMED[name](text)
    assert bad != text
    with pytest.raises(CertificateFormatError):
        loads(bad)


def test_decay_above_one_is_no_stability_proof(box_result):
    obj = box_result.certificate.to_json()
    obj["decay"] = "2"
    obj["sha256"] = ConvexCertificate.from_json({**obj, "sha256": "0" * 64}).sha256()
    check = check_convex_certificate(loads(json.dumps(obj)))
    assert not check.valid and any("decay = 2 > 1" in r for r in check.reasons)


# independent re-check -----------------------------------------------------------------------------
def _q(x) -> sp.Rational:
    x = Fraction(x)
    return sp.Rational(x.numerator, x.denominator)


def _paper_A(rho):
    """A_d(rho) of (Ad) for k1 = 10, k2 = 100, Tc = 1e-4, typed from the paper (not taken from certify)."""
    k1, k2, Tc = sp.Integer(10), sp.Integer(100), sp.Rational(1, 10000)
    return sp.Matrix([[1, -Tc, 0], [Tc * k1 * k2 * rho, 1 - Tc * k2, Tc * k2 * (1 - rho)], [0, 1, 0]])


def _positive_definite(M) -> bool:
    """Sylvester's criterion with sympy determinants (independent of certify's LDL^T)."""
    S = sp.Matrix([[_q(x) for x in row] for row in M])
    return all(S[:k, :k].det(method="bareiss") > 0 for k in range(1, S.rows + 1))


def _sympy_recheck(cert: ConvexCertificate) -> None:
    """V, its Hessian (sympy.diff) and the decrease at both vertices expanded by sympy; every Gram PD by minors."""
    y = sp.symbols("y0:3")
    u = sp.symbols("u0:3")
    T = sp.Matrix([[_q(x) for x in row] for row in cert.coordinates])
    mono = lambda e, vs: sp.Mul(*[v**k for v, k in zip(vs, e)])
    z = sp.Matrix([mono(e, y) for e in monomial_basis(3, cert.degree // 2)])
    w = sp.Matrix([mono(e[:3], y) * mono(e[3:], u) for e in hessian_basis(3, cert.degree // 2)])
    gram = lambda M, b: sp.expand((b.T * sp.Matrix([[_q(x) for x in row] for row in M]) * b)[0, 0])
    V = gram(cert.Q, z)
    hess = sp.expand(sum(u[i] * u[j] * sp.diff(V, y[i], y[j]) for i in range(3) for j in range(3)))
    assert sp.expand(hess - gram(cert.H, w)) == 0
    for rho, S in zip(cert.rho, cert.S):
        A = T * _paper_A(_q(rho)) * T.inv()
        image = A * sp.Matrix(y)
        V_image = V.subs(dict(zip(y, image)), simultaneous=True)
        assert sp.expand((_q(cert.decay) * V - V_image) / _q(cert.scale) - gram(S, z)) == 0
        assert _positive_definite(S)
    assert _positive_definite(cert.Q) and _positive_definite(cert.H)


def test_independent_sympy_recheck(box_result):
    _sympy_recheck(box_result.certificate)


def test_independent_recheck_is_not_vacuous(box_result):
    obj = copy.deepcopy(box_result.certificate.to_json())
    _pair("H", 3, 3)(obj)
    with pytest.raises(AssertionError):
        _sympy_recheck(ConvexCertificate.from_json(obj))


# invariance at interior rho (what a polynomial certificate does not give) ---------------------------
_rho = fractions(min_value=BOX[0], max_value=BOX[1], max_denominator=10**6)
_entry_value = fractions(min_value=-1, max_value=1, max_denominator=1000)


@settings(max_examples=25, deadline=None)
@given(rho=st.one_of(st.just(BOX[0]), st.just(BOX[1]), _rho), x=st.tuples(_entry_value, _entry_value, _entry_value))
def test_level_sets_are_invariant_at_every_rho_of_the_box(box_result, rho, x):
    """V(T A(rho) x) <= decay V(T x), exactly, at the ends and at interior rho: the norm carries the vertex
    decrease to the whole box."""
    cert = box_result.certificate
    if not any(x):
        return
    V = gram_form(cert.Q, cert.basis)
    T = cert.coordinates
    y = tuple(sum(T[i][j] * x[j] for j in range(3)) for i in range(3))
    Ax = tuple(sum(PAPER.A_exact(rho)[i][j] * x[j] for j in range(3)) for i in range(3))
    Ay = tuple(sum(T[i][j] * Ax[j] for j in range(3)) for i in range(3))
    value = lambda p: sum(c * Fraction(1) * _monomial(p, m) for m, c in V.items())
    assert value(Ay) < cert.decay * value(y)


def _monomial(p, m):
    out = Fraction(1)
    for v, e in zip(p, m):
        out *= v**e
    return out


def test_max_interval_from_the_clip_floor_covers_the_box():
    """From rho_L = 0.05 the degree-4 convex class stops near 3.52 (the polynomial class's 3.53); degree 6 covers the
    box (measured reach 37.59, docs/convex.md)."""
    reach = max_interval(PAPER, BOX[0], degree=4, hi_max=F(6), rel_width=1e-2)
    assert reach.certified and reach.verification.valid
    assert F(3) < reach.hi < F(4)
    assert reach.bracket[0] == reach.hi < reach.bracket[1]
