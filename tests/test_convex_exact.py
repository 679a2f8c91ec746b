"""The exact checker of ``certify.convex/1`` on hand-made certificates (no solver): every vertex, the Hessian
identity, H > 0 exactly (not by float), Q > 0, decay <= 1 for a family, both ends of the family's interval."""

import dataclasses
import json
import math
import re
from fractions import Fraction
from types import MappingProxyType

import pytest
import sympy as sp
from _strategies import fractions
from hypothesis import given, settings
from hypothesis import strategies as st

from certify.engine.convex.certificate import MAX_DIMENSION, MAX_MATRICES, ConvexCertificate, load, loads
from certify.engine.convex.check import check_convex_certificate
from certify.engine.convex.hessian import hessian_basis, hessian_form
from certify.engine.convex.roots import integer_root, root_lower, root_upper
from certify.engine.sos.coordinates import identity
from certify.engine.sos.polynomial import gram_form, monomial_basis
from certify.errors import CertificateFormatError, ParameterError

F = Fraction


def _m(rows):
    return tuple(tuple(F(x) for x in row) for row in rows)


def hand_certificate(V_Q=None, H=None, S=None, matrices=None) -> ConvexCertificate:
    """V = x^4 + x^2 y^2 + y^4 (Q = I on z = (x^2, xy, y^2)) for A_1 = diag(1/2, 1/3), A_2 = diag(1/3, 1/2).

    Hessian form: u^2 (12 x^2 + 2 y^2) + 8 u v x y + v^2 (2 x^2 + 12 y^2); on w = (x u, x v, y u, y v) the
    Gram [[12,0,0,3],[0,2,1,0],[0,1,2,0],[3,0,0,12]] reproduces it (3 + 3 + 1 + 1 = 8) and is > 0.
    Decrease of A_1: 15/16 x^4 + 35/36 x^2 y^2 + 80/81 y^4; of A_2 the same with x, y swapped."""
    diag = lambda *d: _m([[d[i] if i == j else 0 for j in range(3)] for i in range(3)])
    return ConvexCertificate(
        degree=4,
        coordinates=identity(2),
        Q=V_Q or diag(1, 1, 1),
        H=H or _m([[12, 0, 0, 3], [0, 2, 1, 0], [0, 1, 2, 0], [3, 0, 0, 12]]),
        S=S or (diag(F(15, 16), F(35, 36), F(80, 81)), diag(F(80, 81), F(35, 36), F(15, 16))),
        matrices=matrices or (_m([[F(1, 2), 0], [0, F(1, 3)]]), _m([[F(1, 3), 0], [0, F(1, 2)]])),
    )


def test_hand_certificate_is_valid():
    check = check_convex_certificate(hand_certificate())
    assert check.valid, check.reasons
    assert check.decay_upper < 1
    assert check.jsr_upper >= 0.5  # the JSR of the pair is 1/2, so a proved upper bound below it would be wrong


def test_the_second_vertex_is_checked():
    """A_2 = diag(2, 1) expands: its decrease form has a negative Gram, whatever the first vertex says."""
    expanding = _m([[2, 0], [0, 1]])
    diag = lambda *d: _m([[d[i] if i == j else 0 for j in range(3)] for i in range(3)])
    cert = hand_certificate(
        S=(diag(F(15, 16), F(35, 36), F(80, 81)), diag(-15, -3, 0)),
        matrices=(_m([[F(1, 2), 0], [0, F(1, 3)]]), expanding),
    )
    check = check_convex_certificate(cert)
    assert not check.valid
    assert any("S[1]" in r for r in check.reasons)


def _nonconvex() -> ConvexCertificate:
    """V = x^4 - x^2 y^2 + y^4: positive definite, decreasing along diag(1/2, 1/3), but not convex (V_xx = -2 y^2
    at x = 0), so no H can be > 0; the H given reproduces its Hessian form exactly."""
    Q = _m([[1, 0, F(-3, 4)], [0, F(1, 2), 0], [F(-3, 4), 0, 1]])
    S = _m([[F(15, 16), 0, F(-1, 2)], [0, F(1, 36), 0], [F(-1, 2), 0, F(80, 81)]])
    H = _m([[12, 0, 0, -2], [0, -2, -2, 0], [0, -2, -2, 0], [-2, 0, 0, 12]])
    return ConvexCertificate(
        degree=4, coordinates=identity(2), Q=Q, H=H, S=(S,), matrices=(_m([[F(1, 2), 0], [0, F(1, 3)]]),)
    )


def test_a_nonconvex_form_is_rejected_by_the_hessian_gram():
    cert = _nonconvex()
    V = gram_form(cert.Q, cert.basis)
    assert gram_form(cert.H, cert.hessian_basis) == hessian_form(V, 2)  # the identity holds: only H > 0 fails
    check = check_convex_certificate(cert)
    assert not check.valid
    assert len(check.reasons) == 1 and check.reasons[0].startswith("H is not positive definite")


def test_a_singular_hessian_gram_is_rejected_although_floats_call_it_psd():
    """V = x^4 + y^4 is convex but its Hessian form 12 x^2 u^2 + 12 y^2 v^2 has no positive definite Gram
    (x^2 v^2 has coefficient 0, and only (x v, x v) makes it): H = diag(12, 0, 0, 12) is PSD, not PD."""
    Q = _m([[1, 0, F(-1, 4)], [0, F(1, 2), 0], [F(-1, 4), 0, 1]])  # 1/2 + 2 (-1/4) = 0: V = x^4 + y^4
    S = tuple(tuple(tuple(F(15, 16) * x for x in row) for row in Q) for _ in range(1))
    cert = ConvexCertificate(
        degree=4,
        coordinates=identity(2),
        Q=Q,
        H=_m([[12, 0, 0, 0], [0, 0, 0, 0], [0, 0, 0, 0], [0, 0, 0, 12]]),
        S=S,
        matrices=(_m([[F(1, 2), 0], [0, F(1, 2)]]),),
    )
    check = check_convex_certificate(cert)
    assert not check.valid
    assert [r for r in check.reasons if r.startswith("H is not positive definite")]
    assert all(not r.startswith("z^T") and not r.startswith("w^T") for r in check.reasons)  # identities hold


def test_hessian_form_of_a_square_of_a_quadratic():
    """(x^2 + y^2)^2: Hessian (4 r^2 I + 8 x x^T), form 4 (x^2 + y^2)(u^2 + v^2) + 8 (x u + y v)^2."""
    V = {(4, 0): F(1), (2, 2): F(2), (0, 4): F(1)}
    x, y, u, v = sp.symbols("x y u v")
    expected = sp.Poly(sp.expand(4 * (x**2 + y**2) * (u**2 + v**2) + 8 * (x * u + y * v) ** 2), x, y, u, v)
    got = hessian_form(V, 2)
    assert {tuple(m): F(int(c)) for m, c in expected.terms()} == got
    assert len(hessian_basis(2, 2)) == 4 and len(hessian_basis(3, 3)) == 18


def test_a_positive_definite_H_that_is_not_the_hessian_is_rejected():
    """The non-convex V above with the Gram of the convex hand V's Hessian: H > 0 but the identity fails."""
    cert = _nonconvex()
    convex_H = hand_certificate().H
    tampered = ConvexCertificate(
        degree=4, coordinates=cert.coordinates, Q=cert.Q, H=convex_H, S=cert.S, matrices=cert.matrices
    )
    check = check_convex_certificate(tampered)
    assert not check.valid
    assert [r for r in check.reasons if r.startswith("w^T H w differs from the Hessian form")]


def _diag3(*d):
    return _m([[d[i] if i == j else 0 for j in range(3)] for i in range(3)])


def _decrease_gram(decay, a, b):
    """Gram of decay V - V(diag(a, b) y) for V = x^4 + x^2 y^2 + y^4 (diagonal: the three monomials are separate)."""
    return _diag3(decay - a**4, decay - a**2 * b**2, decay - b**4)


#: A(rho) = A0 + rho A1 with A(0) = diag(1/2, 1/3) and A(1) = diag(1/3, 1/2)
FAMILY = (_m([[F(1, 2), 0], [0, F(1, 3)]]), _m([[F(-1, 6), 0], [0, F(1, 6)]]))


def family_certificate(rho=(0, 1), decay=1, S=None) -> ConvexCertificate:
    rho, decay = (F(rho[0]), F(rho[1])), F(decay)
    ends = [(F(1, 2) - r / 6, F(1, 3) + r / 6) for r in rho]
    return ConvexCertificate(
        degree=4,
        coordinates=identity(2),
        Q=_diag3(1, 1, 1),
        H=hand_certificate().H,
        S=S or tuple(_decrease_gram(decay, a, b) for a, b in ends),
        family=FAMILY,
        rho=rho,
        decay=decay,
    )


def test_a_family_certificate_is_valid_and_covers_the_interval():
    cert = family_certificate()
    assert cert.vertex_matrices() == (FAMILY[0], _m([[F(1, 3), 0], [0, F(1, 2)]]))
    assert check_convex_certificate(cert).valid


def test_decay_above_one_does_not_prove_a_family_stable():
    """Every identity and Gram is right for decay 2, but a norm that may grow by 2^(1/4) per step proves nothing."""
    cert = family_certificate(decay=2)
    check = check_convex_certificate(cert)
    assert not check.valid
    assert check.reasons == ("decay = 2 > 1 does not prove stability of the family",)


def test_both_ends_of_the_family_interval_are_checked():
    """rho in [0, 7]: A(7) = diag(-2/3, 3/2) expands; S[1] is the Gram of the lower end again, so only a checker
    that looked at rho_L twice would accept it."""
    lower = _decrease_gram(F(1), F(1, 2), F(1, 3))
    cert = family_certificate(rho=(0, 7), S=(lower, lower))
    check = check_convex_certificate(cert)
    assert not check.valid
    assert any(r.startswith("z^T S[1] z differs") for r in check.reasons)


# n-th roots (the norm N = V^(1/2d) in rationals) --------------------------------------------------
@given(value=st.integers(min_value=0, max_value=10**80), n=st.integers(min_value=1, max_value=12))
def test_integer_root_is_the_floor_root(value, n):
    r = integer_root(value, n)
    assert r**n <= value < (r + 1) ** n


@pytest.mark.parametrize("n", [1, 2, 3, 6, 8])
def test_integer_root_at_perfect_powers_and_their_neighbours(n):
    for base in (0, 1, 2, 3, 10, 999, 2**70 + 1):
        assert integer_root(base**n, n) == base
        if base:
            assert integer_root(base**n - 1, n) == base - 1
        assert integer_root(base**n + 1, n) == base + (n == 1 or base == 0)


@given(
    x=fractions(min_value=F(1, 10**12), max_value=F(10**30), max_denominator=10**12),
    n=st.sampled_from([2, 4, 6, 8]),
    digits=st.integers(min_value=1, max_value=20),
)
def test_root_bounds_are_on_their_side_and_one_step_apart(x, n, digits):
    lo, hi = root_lower(x, n, digits), root_upper(x, n, digits)
    assert lo**n <= x <= hi**n
    assert lo <= hi and (hi - lo) * 10 ** (digits - 1) <= hi  # adjacent on a grid of `digits` significant digits


def test_roots_of_exact_powers_are_exact():
    assert root_lower(F(64), 6) == root_upper(F(64), 6) == 2
    assert root_lower(F(0), 6) == root_upper(F(0), 6) == 0
    assert root_lower(F(5, 4), 1) == root_upper(F(5, 4), 1) == F(5, 4)  # the first root index is 1


def test_roots_step_exactly_one_unit_of_their_last_digit():
    """(1/729)^(1/6) = 1/3 is no finite decimal: the two roots are the 20-digit decimals around it; sqrt 2 to 5 digits
    is 1.4142 / 1.4143 (places > 0: a step of 10^-4, not a float's 1e-4), and sqrt(2e50) to 5 digits is 14142e21 /
    14143e21 (places < 0: a step of 10^21)."""
    third = F(10**20 // 3, 10**20)
    assert root_lower(F(1, 729), 6) == third and root_upper(F(1, 729), 6) == third + F(1, 10**20)
    assert root_lower(F(2), 2, 5) == F(14142, 10**4) and root_upper(F(2), 2, 5) == F(14143, 10**4)
    assert root_lower(F(2 * 10**50), 2, 5) == 14142 * 10**21 and root_upper(F(2 * 10**50), 2, 5) == 14143 * 10**21
    assert root_upper(F(2), 2, 1) == 2 and root_lower(F(2), 2, 1) == 1  # places = 0: a step of 1


@pytest.mark.parametrize("index", [0, -2, True, 2.0, "2"])
def test_a_root_index_that_is_no_integer_of_at_least_one_is_refused(index):
    for root in (root_lower, root_upper):
        with pytest.raises(
            ParameterError, match=rf"^root index must be an integer >= 1, got {re.escape(repr(index))}$"
        ):
            root(F(2), index)
    with pytest.raises(ParameterError, match=r"^root argument must be >= 0, got -1/2$"):
        root_lower(F(-1, 2), 2)


@pytest.mark.parametrize("order", [1, -1], ids=["tight-vertex-first", "tight-vertex-last"])
def test_the_decay_bound_takes_the_smallest_margin_whichever_vertex_has_it(order):
    """A_1 = diag(1/2, 1/3) contracts V = x^4 + x^2 y^2 + y^4 by exactly 1/16 at y = (1, 0), A_2 = diag(1/4, 1/4) by
    1/256 everywhere: the proved c must be >= 1/16 in either vertex order (a c from A_2's margin alone, 1 - 255/256,
    would claim V(A_1 y) <= V(y)/256, false at y = (1, 0))."""
    diag = lambda *d: _m([[d[i] if i == j else 0 for j in range(3)] for i in range(3)])
    pairs = [
        (_m([[F(1, 2), 0], [0, F(1, 3)]]), diag(F(15, 16), F(35, 36), F(80, 81))),
        (_m([[F(1, 4), 0], [0, F(1, 4)]]), diag(F(255, 256), F(255, 256), F(255, 256))),
    ][::order]
    cert = hand_certificate(S=tuple(S for _, S in pairs), matrices=tuple(A for A, _ in pairs))
    check = check_convex_certificate(cert)
    assert check.valid, check.reasons
    V = lambda x, y: x**4 + x**2 * y**2 + y**4
    assert V(F(1, 2), 0) == V(1, 0) / 16  # the yardstick: A_1 at (1, 0)
    assert check.decay_upper >= F(1, 16)


def _scaled(M, factor):
    return tuple(tuple(factor * x for x in row) for row in M)


@pytest.mark.parametrize(("q_factor", "scale"), [(2, 1), (1, 2), (3, 5)], ids=["Q=2I", "scale=2", "Q=3I,scale=5"])
def test_the_decay_bound_divides_by_the_gershgorin_bound_of_Q_and_multiplies_by_scale(q_factor, scale):
    """V = q (x^4 + x^2 y^2 + y^4) with A = diag(1/2, 1/3): V(A y) <= V(y)/16, with equality at y = (1, 0), whatever
    q and scale.  S = q (V - V(A y)) / scale: the proved c = 1 - scale min lambda(S) / lambda_max(Q) must be >= 1/16
    (sound) and within 1e-6 of it (the formula: min lambda(S) = q 15/(16 scale), lambda_max(Q) = q; a bound that
    multiplied by lambda_max(Q), divided by scale or over-estimated lambda_max(Q) misses one of the two)."""
    q, scale = F(q_factor), F(scale)
    hand = hand_certificate()
    cert = ConvexCertificate(
        degree=4,
        coordinates=identity(2),
        Q=_scaled(hand.Q, q),
        H=_scaled(hand.H, q),
        S=(_scaled(hand.S[0], q / scale),),
        matrices=(hand.matrices[0],),
        scale=scale,
    )
    check = check_convex_certificate(cert)
    assert check.valid, check.reasons
    assert F(1, 16) <= check.decay_upper <= F(1, 16) + F(1, 10**6)
    assert check.jsr_upper >= 0.5  # (1/16)^(1/4): the spectral radius of diag(1/2, 1/3)


def test_the_check_report_names_every_field_with_its_exact_value():
    """``to_json`` is what ``certify check`` and the reports print: every key, the exact decay and its proved bound."""
    check = check_convex_certificate(hand_certificate())
    out = check.to_json()
    assert set(out) == {"valid", "reasons", "degree", "decay", "decay_upper", "jsr_upper", "margins", "seconds"}
    assert out["valid"] is True and out["reasons"] == [] and out["degree"] == 4 and out["decay"] == "1"
    assert F(out["decay_upper"]) == check.decay_upper and out["jsr_upper"] == check.jsr_upper
    assert out["margins"] == list(check.margins) and len(out["margins"]) == 2 and out["seconds"] == check.seconds
    bad = check_convex_certificate(hand_certificate(matrices=(_m([[2, 0], [0, 1]]), _m([[F(1, 3), 0], [0, F(1, 2)]]))))
    assert bad.to_json()["valid"] is False and bad.to_json()["decay_upper"] is None and bad.to_json()["reasons"]


def _family_text(**replace) -> str:
    obj = family_certificate().to_json()
    obj.update(replace)
    return json.dumps(obj)


def test_a_family_file_round_trips_and_its_rho_must_be_two_exact_ends():
    assert loads(_family_text()) == family_certificate()
    for rho in (["0", "1", "2"], ["0"], "01", {"0": "1"}):
        with pytest.raises(CertificateFormatError, match=r"rho must be a list \[rho_L, rho_U\]"):
            loads(_family_text(rho=rho))


@pytest.mark.parametrize("end", [0, 1])
def test_a_bad_rho_end_is_named_in_the_error(end):
    rho = ["0", "1"]
    rho[end] = "one"
    with pytest.raises(CertificateFormatError, match=rf"^rho\[{end}\] must be"):
        loads(_family_text(rho=rho))


def test_a_file_error_names_the_file(tmp_path):
    path = tmp_path / "norm.json"
    path.write_text(_family_text()[:-1], encoding="utf-8")  # truncated: not JSON
    with pytest.raises(CertificateFormatError, match=f"^{re.escape(str(path))} is not valid JSON"):
        load(path)
    with pytest.raises(CertificateFormatError, match="^convex certificate is not valid JSON"):
        loads("{")
    path.write_bytes(b"\xff\xfe{")
    with pytest.raises(CertificateFormatError, match="norm.json is not UTF-8 text"):
        load(path)


def test_a_matrices_file_round_trips_with_its_meta_and_its_hash_covers_every_matrix():
    """The vertex-matrices mode (no family, no rho) through JSON: the same certificate, its meta kept, still valid;
    the stored hash covers each vertex matrix (a changed entry of the second one is a different content)."""
    cert = dataclasses.replace(hand_certificate(), meta={"generator": "hand", "note": "x^4 + x^2 y^2 + y^4"})
    obj = cert.to_json()
    assert "rho" not in obj and "family" not in obj and len(obj["matrices"]) == 2
    back = loads(json.dumps(obj))
    assert back == cert and back.matrices == cert.matrices and back.family is None and back.rho is None
    assert back.meta == cert.meta and back.stored_sha256 == cert.sha256()
    assert check_convex_certificate(back).valid
    other = hand_certificate(matrices=(cert.matrices[0], _m([[F(1, 3), 0], [0, F(1, 4)]])))
    assert other.sha256() != cert.sha256()
    obj["matrices"][1][1][1] = "1/4"
    assert (
        check_convex_certificate(loads(json.dumps(obj))).reasons[-1] == "the stored sha256 does not match the content"
    )


@pytest.mark.parametrize(
    "stored", ["0" * 63, "X" * 64, "A" * 64, 5, ["a"] * 64, None], ids=["63", "X", "upper", "int", "list", "null"]
)
def test_a_stored_hash_must_be_64_lower_case_hex_digits(stored):
    obj = hand_certificate().to_json()
    obj["sha256"] = stored
    with pytest.raises(CertificateFormatError, match="sha256 must be 64 lower-case hex digits"):
        loads(json.dumps(obj))


@pytest.mark.parametrize("field", ["decay", "scale"])
def test_a_bad_decay_or_scale_is_named_in_the_error(field):
    obj = hand_certificate().to_json()
    obj[field] = "half"
    with pytest.raises(CertificateFormatError, match=rf"^{field} must be"):
        loads(json.dumps(obj))


def test_a_family_file_without_its_interval_is_refused_by_name():
    obj = family_certificate().to_json()
    del obj["rho"]
    with pytest.raises(
        CertificateFormatError, match="missing field 'rho' \\(a family certificate needs its interval\\)"
    ):
        loads(json.dumps(obj))


@pytest.mark.parametrize("n", [1, 8], ids=["n=1", "n=MAX_DIMENSION"])
def test_the_smallest_and_largest_state_dimensions_are_accepted(n):
    """V = |y|^2 (degree 2) for A = I/2 in dimension 1 and in the largest one a file may hold (8): Q = I, the
    Hessian form 2 |u|^2 has H = 2 I, and V - V(A y) = 3/4 |y|^2 has S = 3/4 I."""
    assert MAX_DIMENSION == 8
    cert = ConvexCertificate(
        degree=2,
        coordinates=identity(n),
        Q=identity(n),
        H=_scaled(identity(n), 2),
        S=(_scaled(identity(n), F(3, 4)),),
        matrices=(_scaled(identity(n), F(1, 2)),),
    )
    assert check_convex_certificate(cert).valid
    assert loads(json.dumps(cert.to_json())) == cert


@pytest.mark.parametrize(
    "vertex",
    [[], [[]], ["1"], [5], [["1"] * 9 for _ in range(9)]],
    ids=["empty", "empty-row", "text-row", "number-row", "9x9"],
)
def test_a_vertex_matrix_that_is_not_n_x_n_with_n_from_1_to_8_is_refused(vertex):
    obj = hand_certificate().to_json()
    obj["matrices"][0] = vertex
    with pytest.raises(CertificateFormatError, match=r"^matrices\[0\] must be n x n with 1 <= n <= 8"):
        loads(json.dumps(obj))


def test_each_failed_step_says_which_in_its_own_words():
    """Q not > 0, T singular, a first vertex's S not > 0 (its own lambda_min printed), and a stored hash that does not
    match: each reason names its step (the verdict alone would not tell a reviewer what to fix)."""
    Q = _diag3(1, 1, -1)
    check = check_convex_certificate(hand_certificate(V_Q=Q))
    assert not check.valid and check.reasons[0] == "Q is not positive definite (lambda_min ~ -1)"
    singular = dataclasses.replace(hand_certificate(), coordinates=_m([[1, 0], [0, 0]]))
    assert check_convex_certificate(singular).reasons == ("the coordinate matrix T is singular",)
    first_bad = hand_certificate(S=(_diag3(-15, 3, 1), hand_certificate().S[1]))
    reasons = check_convex_certificate(first_bad).reasons
    assert "S[0] is not positive definite (lambda_min ~ -15)" in reasons
    obj = hand_certificate().to_json()
    obj["sha256"] = "0" * 64
    assert check_convex_certificate(loads(json.dumps(obj))).reasons == ("the stored sha256 does not match the content",)
    assert 0 <= check.seconds < 60


def _as_text(M):
    return [[str(x) for x in row] for row in M]


def test_text_numbers_become_the_same_exact_certificate():
    """Every number given as text (as a file gives them) is stored as the exact Fraction: the same certificate,
    the same hash, the same check (a validated copy stored under another name would leave the text behind)."""
    hand = hand_certificate()
    text = ConvexCertificate(
        degree=4,
        coordinates=_as_text(hand.coordinates),
        Q=_as_text(hand.Q),
        H=_as_text(hand.H),
        S=[_as_text(S) for S in hand.S],
        matrices=[_as_text(A) for A in hand.matrices],
        decay="1",
        scale="1",
    )
    assert text == hand and text.sha256() == hand.sha256()
    for value in (text.decay, text.scale, text.Q[0][0], text.H[0][3], text.S[1][2][2], text.coordinates[0][0]):
        assert type(value) is Fraction
    assert all(type(x) is Fraction for A in text.matrices for row in A for x in row)
    assert check_convex_certificate(text).valid


@pytest.mark.parametrize("field", ["Q", "H", "S"])
def test_a_gram_matrix_that_is_not_symmetric_is_refused(field):
    """z^T Q z reads only Q's symmetric part, but the exact definiteness test reads the matrix as given: a file's
    Gram matrices must be symmetric (Q[0][1] = 1 with Q[1][0] = 0 is refused, not symmetrised)."""
    obj = hand_certificate().to_json()
    target = obj[field][0] if field == "S" else obj[field]
    target[0][1] = "1"
    name = "S[0]" if field == "S" else field
    with pytest.raises(CertificateFormatError, match=rf"^{re.escape(name)} must be symmetric"):
        loads(json.dumps(obj))


@pytest.mark.parametrize(
    ("field", "value", "message"),
    [
        ("degree", 40, "degree must be in"),
        ("coordinates", [["1", "0"]], "coordinates must have 2 rows"),
        ("Q", [["1"]], "Q must have 3 rows"),
        ("H", [["1"]], "H must have 4 rows"),
        ("decay", "0", "decay must be > 0"),
        ("scale", "-1", "scale must be > 0"),
    ],
)
def test_each_bad_field_is_named_in_its_error(field, value, message):
    obj = hand_certificate().to_json()
    obj[field] = value
    with pytest.raises(CertificateFormatError, match=rf"^{re.escape(message)}"):
        loads(json.dumps(obj))


@settings(max_examples=40)
@given(
    variables=st.integers(min_value=1, max_value=3),
    half_degree=st.integers(min_value=1, max_value=3),
    data=st.data(),
)
def test_hessian_form_equals_sympys_second_derivatives_of_any_form(variables, half_degree, data):
    """sum_ij y_i y_j d_i d_j V by sympy's polynomial derivatives for an arbitrary form (no symmetry between the
    variables, so an exponent taken from the wrong variable or a diagonal term counted twice shows), and the basis:
    n C(n+d-2, d-1) monomials x^alpha y_i with |alpha| = d - 1."""
    basis = monomial_basis(variables, 2 * half_degree)
    coefficients = data.draw(st.lists(fractions(max_denominator=7), min_size=len(basis), max_size=len(basis)))
    V = {m: c for m, c in zip(basis, coefficients, strict=True) if c}
    xs, ys = sp.symbols(f"x:{variables}"), sp.symbols(f"y:{variables}")
    gens = (*xs, *ys)
    V_poly = sp.Poly.from_dict(
        {m + (0,) * variables: sp.Rational(c.numerator, c.denominator) for m, c in V.items()}
        or {(0,) * (2 * variables): 0},
        *gens,
        domain="QQ",
    )
    expected = sp.Poly(0, *gens, domain="QQ")
    for i in range(variables):
        for j in range(variables):
            expected += V_poly.diff(xs[i]).diff(xs[j]) * sp.Poly(ys[i] * ys[j], *gens, domain="QQ")
    assert {m: F(int(c.p), int(c.q)) for m, c in expected.terms() if c} == hessian_form(V, variables)
    hb = hessian_basis(variables, half_degree)
    assert len(hb) == len(set(hb)) == variables * math.comb(variables + half_degree - 2, half_degree - 1)
    assert all(sum(w[variables:]) == 1 and sum(w[:variables]) == half_degree - 1 for w in hb)


@pytest.mark.parametrize(("variables", "half_degree"), [(0, 2), (2, 0)])
def test_a_hessian_basis_needs_a_variable_and_a_positive_degree(variables, half_degree):
    with pytest.raises(ValueError, match="a Hessian basis needs variables >= 1 and half_degree >= 1"):
        hessian_basis(variables, half_degree)


def test_a_form_of_the_wrong_length_is_refused():
    with pytest.raises(ValueError, match="the form has an exponent of length 3, expected 2"):
        hessian_form({(2, 0, 0): F(1)}, 2)


def test_the_constructor_stores_exact_copies_of_rho_and_meta():
    """rho given as text is stored as Fractions, meta given as any mapping as a dict (validated copies, not the
    caller's objects), and a one-point interval rho_L = rho_U is a family certificate like any other."""
    cert = dataclasses.replace(family_certificate(), rho=("0", "1"), meta=MappingProxyType({"by": "hand"}))
    assert cert.rho == (F(0), F(1)) and all(type(r) is Fraction for r in cert.rho)
    assert type(cert.meta) is dict and cert.meta == {"by": "hand"}
    assert check_convex_certificate(cert).valid
    point = family_certificate(rho=(F(1, 2), F(1, 2)))
    assert point.rho == (F(1, 2), F(1, 2)) and check_convex_certificate(point).valid
    with pytest.raises(CertificateFormatError, match=r"rho must be \[rho_L, rho_U\] with rho_L <= rho_U"):
        dataclasses.replace(family_certificate(), rho=(F(1), F(0)))


@pytest.mark.parametrize(
    ("edit", "message"),
    [
        (dict(rho=("0", "1", "2")), r"rho must be a pair \[rho_L, rho_U\], got"),
        (dict(rho=("zero", "1")), r"rho\[0\] must be"),
        (dict(rho=("0", "one")), r"rho\[1\] must be"),
        (dict(family=(FAMILY[0], FAMILY[1], FAMILY[1])), r"family must be the pair \(A0, A1\)"),
        (dict(family=(_m([[1, 0]]), FAMILY[1])), r"family\.A0 must have 2 rows, found 1"),
        (dict(family=(FAMILY[0], _m([[1, 0]]))), r"family\.A1 must have 2 rows"),
    ],
    ids=["rho-3", "rho0", "rho1", "family-3", "A0", "A1"],
)
def test_a_bad_family_or_interval_is_refused_by_name(edit, message):
    with pytest.raises(CertificateFormatError, match=rf"^{message}"):
        dataclasses.replace(family_certificate(), **edit)


def test_between_one_and_sixteen_vertex_matrices():
    """V = x^2 for 16 matrices (1/2), the most a file may list, is accepted; none is refused."""
    assert MAX_MATRICES == 16
    one = _m([[1]])
    many = ConvexCertificate(
        degree=2, coordinates=one, Q=one, H=_m([[2]]), S=(_m([[F(3, 4)]]),) * 16, matrices=(_m([[F(1, 2)]]),) * 16
    )
    assert check_convex_certificate(many).valid
    for matrices in ((), (_m([[F(1, 2)]]),) * 17):
        with pytest.raises(CertificateFormatError, match=r"^matrices must be a list of 1 to 16 square matrices"):
            dataclasses.replace(many, matrices=matrices, S=(_m([[F(3, 4)]]),) * len(matrices))


def test_a_later_vertex_matrix_of_the_wrong_size_is_named():
    obj = hand_certificate().to_json()
    obj["matrices"][1] = [["1", "0"]]
    with pytest.raises(CertificateFormatError, match=r"^matrices\[1\] must have 2 rows, found 1"):
        loads(json.dumps(obj))


@pytest.mark.parametrize(("value", "n"), [(-1, 2), (5, 0), (-4, 0), (True, 2), (4.0, 2), (F(4), 2)])
def test_integer_root_refuses_what_is_not_a_nonnegative_integer_and_a_positive_degree(value, n):
    with pytest.raises(ParameterError, match="^integer_root needs an integer value >= 0 and n >= 1"):
        integer_root(value, n)
