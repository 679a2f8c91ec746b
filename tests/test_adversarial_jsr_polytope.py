"""Adversarial data for the exact-JSR checker (``certify.jsr_polytope/1``): certificates built by hand to be wrong in
exactly one place, most of them claiming a value that is false, each of which the checker must refuse.

Every matrix and coefficient is chosen so the one defect is the only one; the comments give the arithmetic.
"""

from __future__ import annotations

import json
from fractions import Fraction

import pytest

from certify.cli.app import main
from certify.engine import kinds
from certify.engine.jsr.exact import exact_jsr
from certify.engine.jsr.matrix_set import matrix_set
from certify.engine.jsr.polytope_certificate import CLAIM, JsrPolytopeCertificate, from_json, loads
from certify.engine.jsr.polytope_check import check_jsr_polytope
from certify.engine.polytope.algebraic import RealAlgebraic
from certify.errors import CertificateFormatError

F = Fraction
LAMBDA_ONE = RealAlgebraic((F(-1), F(1)), F(0), F(2))  # q = x - 1: lambda = 1, every element a 1-tuple


def _e(x) -> tuple:
    return (F(x),)


def _vec(*xs) -> tuple:
    return tuple(_e(x) for x in xs)


def _mats(*rows):
    return tuple(tuple(tuple(F(x) for x in r) for r in A) for A in rows)


def _cert(matrices, vertices, coefficients, product=(0,), sign=1, basis=(0, 1), root=LAMBDA_ONE):
    coeffs = tuple(tuple(tuple((k, _e(c)) for k, c in terms) for terms in row) for row in coefficients)
    return JsrPolytopeCertificate(_mats(*matrices), root, tuple(product), sign, tuple(vertices), tuple(basis), coeffs)


def _ando_shih(scale_a1=1):
    """{[[1,0],[1,0]], s [[0,1],[0,-1]]}, V = {(1,1), (1,-1)}: A0 v0 = A0 v1 = v0, A1 v0 = s v1, A1 v1 = -s v1."""
    s = F(scale_a1)
    return _cert(
        ([[1, 0], [1, 0]], [[0, s], [0, -s]]),
        (_vec(1, 1), _vec(1, -1)),
        (([(0, 1)], [(0, 1)]), ([(1, s)], [(1, -s)])),
    )


def test_the_hand_made_ando_shih_certificate_is_valid():
    check = check_jsr_polytope(_ando_shih())
    assert check.valid and check.lower <= 1 <= check.upper and check.pairs == 4 and check.tight == 4


def test_a_coefficient_a_hair_above_one_cannot_prove_a_false_value():
    """s = 1 + 10^-40: rho(A1) = s > 1 = the claimed JSR.  The only defect: |c| = s at (matrix 1, vertex 0) and
    (matrix 1, vertex 1), 10^-40 above 1 (no float epsilon could tell)."""
    check = check_jsr_polytope(_ando_shih(1 + F(1, 10**40)))
    assert not check.valid
    assert check.reasons == (
        "matrix 1, vertex 0: sum_k |c_ijk| > 1",
        "matrix 1, vertex 1: sum_k |c_ijk| > 1",
    )


def test_negative_coefficients_cannot_hide_a_growth_above_the_claim():
    """{I, (4/5) [[1, -1], [-1, -1]]}: the second matrix is (4/5) sqrt 2 = 1.13 times an orthogonal one, so
    JSR >= 1.13 > 1 = the claim.  With V = {e1, e2}: A1 e1 = (4/5)(e1 - e2), A1 e2 = -(4/5)(e1 + e2): signed sums
    0 and -8/5 are <= 1, the sums of |c| are 8/5 > 1."""
    t = F(4, 5)
    cert = _cert(
        ([[1, 0], [0, 1]], [[t, -t], [-t, -t]]),
        (_vec(1, 0), _vec(0, 1)),
        (([(0, 1)], [(1, 1)]), ([(0, t), (1, -t)], [(0, -t), (1, -t)])),
    )
    check = check_jsr_polytope(cert)
    assert check.reasons == ("matrix 1, vertex 0: sum_k |c_ijk| > 1", "matrix 1, vertex 1: sum_k |c_ijk| > 1")


def test_a_wrong_identity_at_the_last_matrix_and_last_vertex_is_caught():
    """{[[1,0],[1,0]], [[0,1],[0,-1]], [[0,1],[0,2]]}: the third matrix has rho 2 > 1; its terms claim A2 v1 = -v1
    (true value (-1, -2)), sums of |c| all <= 1: only the identity is wrong, at the last (matrix, vertex)."""
    cert = _cert(
        ([[1, 0], [1, 0]], [[0, 1], [0, -1]], [[0, 1], [0, 2]]),
        (_vec(1, 1), _vec(1, -1)),
        (([(0, 1)], [(0, 1)]), ([(1, 1)], [(1, -1)]), ([(0, 1), (1, 0)], [(1, -1)])),
    )
    reasons = check_jsr_polytope(cert).reasons
    assert "matrix 2, vertex 0: A_i v_j != c * sum_k c_ijk v_k" in reasons  # A2 v0 = (1, 2), not v0
    assert "matrix 2, vertex 1: A_i v_j != c * sum_k c_ijk v_k" in reasons


def test_a_product_whose_eigenvalue_is_below_the_claim_is_refused():
    """{[[1,0],[1,0]] / 2, [[0,1],[0,-1]]} claimed with the product A0: A0 v0 = v0 / 2, not v0 (rho(A0) = 1/2).
    The upper bound holds (JSR = 1 by A1), so only the lower-bound step can catch the wrong product."""
    h = F(1, 2)
    cert = _cert(
        ([[h, 0], [h, 0]], [[0, 1], [0, -1]]),
        (_vec(1, 1), _vec(1, -1)),
        (([(0, h)], [(0, h)]), ([(1, 1)], [(1, -1)])),
    )
    assert check_jsr_polytope(cert).reasons == (
        "product v_0 != sign * lambda^k v_0 (vertex 0 is not an eigenvector of the product for lambda^k)",
    )
    fixed = JsrPolytopeCertificate(
        cert.matrices,
        cert.root,
        (1,),
        -1,
        (_vec(1, -1), _vec(1, 1)),
        (0, 1),
        (
            (((1, _e(h)),), ((1, _e(h)),)),
            (((0, _e(-1)),), ((0, _e(1)),)),
        ),
    )  # A1 (1, -1) = -(1, -1): the product A1 with sign -1, vertices swapped
    assert check_jsr_polytope(fixed).valid


def test_a_zero_eigenvector_proves_no_lower_bound():
    """v0 = 0 satisfies Pi v0 = lambda^k v0 for every lambda: it must be refused, or any lambda >= JSR would pass.
    Here lambda = 2 > JSR = 1 with the Ando-Shih polytope scaled: every sum of |c| is 1/2."""
    two = RealAlgebraic((F(-2), F(1)), F(1), F(3))
    cert = JsrPolytopeCertificate(
        _mats([[1, 0], [1, 0]], [[0, 1], [0, -1]]),
        two,
        (0,),
        1,
        (_vec(0, 0), _vec(1, 1), _vec(1, -1)),
        (1, 2),
        (
            ((), ((1, _e(F(1, 2))),), ((1, _e(F(1, 2))),)),
            ((), ((2, _e(F(1, 2))),), ((2, _e(F(-1, 2))),)),
        ),
    )
    assert check_jsr_polytope(cert).reasons == ("vertex 0 (the eigenvector) is not proved nonzero",)


def test_an_interval_without_a_sign_change_is_refused():
    """q = (x - 1)(x - 3) on (1/2, 7/2): positive at both ends (two roots inside): no single lambda."""
    two_roots = RealAlgebraic((F(3), F(-4), F(1)), F(1, 2), F(7, 2))
    with pytest.raises(CertificateFormatError, match="vertices"):  # degree 2: elements need 2 coefficients
        _replace_root(_ando_shih(), two_roots)
    padded = _pad(_ando_shih(), two_roots)
    assert check_jsr_polytope(padded).reasons == (
        "the polynomial has the same sign at both ends of the isolating interval",
    )


def _pad(cert, root):
    """The same rational certificate over the field of ``root`` (every element padded with zero coefficients)."""
    pad = lambda e: e + (F(0),) * (root.degree - len(e))
    return JsrPolytopeCertificate(
        cert.matrices,
        root,
        cert.product,
        cert.eigenvalue_sign,
        tuple(tuple(pad(e) for e in v) for v in cert.vertices),
        cert.basis,
        tuple(tuple(tuple((k, pad(c)) for k, c in terms) for terms in row) for row in cert.coefficients),
    )


def _replace_root(cert, root):
    return JsrPolytopeCertificate(
        cert.matrices, root, cert.product, cert.eigenvalue_sign, cert.vertices, cert.basis, cert.coefficients
    )


def test_three_roots_in_the_interval_with_a_sign_change_are_refused():
    """q = (x - 1/2)(x - 1)(x - 2) on (1/4, 3): sign change, three roots: which one is lambda?  (With the Sturm
    count skipped, the bisection would settle on one of them and the Ando-Shih data would pass for lambda = 1.)"""
    q = (F(-1), F(7, 2), F(-7, 2), F(1))  # (x - 1/2)(x - 1)(x - 2) = x^3 - 7/2 x^2 + 7/2 x - 1
    check = check_jsr_polytope(_pad(_ando_shih(), RealAlgebraic(q, F(1, 4), F(3))))
    assert check.reasons == ("the polynomial has 3 distinct roots in the isolating interval, not exactly one",)


@pytest.fixture(scope="module")
def ajpr():
    """[AJPR14] Ex. 5.4 (JSR toolbox demo3): lambda of degree 4, signs of irrational coefficients matter."""
    proof = exact_jsr(matrix_set([[[-1, -1], [-4, 0]], [[3, 3], [-2, 1]]]), seconds=30)
    assert proof.proved
    return proof.certificate


def test_the_irrational_certificate_is_valid_and_its_enclosure_is_tight(ajpr):
    check = check_jsr_polytope(ajpr)
    assert check.valid and check.upper - check.lower < F(1, 10**29)
    # sqrt((13 + sqrt 313)/2) = 3.917384715148241126781064973072... (sympy, 40 digits): inside, either side
    assert check.lower < F("3.9173847151482411267810649731") and check.upper > F("3.9173847151482411267810649730")


def test_an_irrational_coefficient_pushed_past_the_boundary_is_caught(ajpr):
    """Scale the first vertex's coefficients in A0's image by (1 + 10^-30): the identity breaks (exact)."""
    row = list(ajpr.coefficients[0])
    k, c = row[0][0]
    row[0] = ((k, tuple(x * (1 + F(1, 10**30)) for x in c)),) + row[0][1:]
    tampered = JsrPolytopeCertificate(
        ajpr.matrices,
        ajpr.root,
        ajpr.product,
        ajpr.eigenvalue_sign,
        ajpr.vertices,
        ajpr.basis,
        (tuple(row),) + ajpr.coefficients[1:],
    )
    assert check_jsr_polytope(tampered).reasons[0].startswith("matrix 0, vertex 0")


def test_vertices_that_do_not_span_cannot_hide_a_growing_direction():
    """{diag(1, 2)} has JSR 2; V = {e1, 2 e1} is invariant with every sum of |c| = 1 but spans only the first
    axis, so it is no norm: the claim JSR = 1 must fail on the span alone."""
    cert = _cert(([[1, 0], [0, 2]],), (_vec(1, 0), _vec(2, 0)), (([(0, 1)], [(1, 1)]),))
    assert check_jsr_polytope(cert).reasons == (
        "the basis vertices do not span R^n (the polytope would not define a norm)",
    )


def test_the_hash_covers_every_vertex_entry_and_every_coefficient():
    cert = _ando_shih()
    base = cert.sha256()
    for j, v in enumerate(cert.vertices):
        for r in range(len(v)):
            vertices = list(cert.vertices)
            vertices[j] = tuple(_e(x[0] + 1) if t == r else x for t, x in enumerate(v))
            changed = JsrPolytopeCertificate(
                cert.matrices, cert.root, cert.product, 1, tuple(vertices), cert.basis, cert.coefficients
            )
            assert changed.sha256() != base, (j, r)
    for i, row in enumerate(cert.coefficients):
        for j, terms in enumerate(row):
            rows = [list(r) for r in cert.coefficients]
            rows[i][j] = tuple((k, _e(c[0] / 2)) for k, c in terms)
            changed = JsrPolytopeCertificate(
                cert.matrices, cert.root, cert.product, 1, cert.vertices, cert.basis, tuple(tuple(r) for r in rows)
            )
            assert changed.sha256() != base, (i, j)


# ---------------------------------------------------------------------------------------------- tampering
def _first_term(doc):
    return next(t for row in doc["coefficients"] for terms in row for t in terms)


def _bump(text: str) -> str:
    return str(F(text) + F(1, 1000))


TAMPERS = {
    "matrices": lambda d: d["matrices"][1][0].__setitem__(0, _bump(d["matrices"][1][0][0])),
    "value.polynomial": lambda d: d["value"]["polynomial"].__setitem__(0, _bump(d["value"]["polynomial"][0])),
    "value.interval": lambda d: d["value"].__setitem__("interval", ["4", "5"]),  # no root of q there
    "product": lambda d: d.__setitem__("product", [1, 1]),  # rho(A2 A2)^(1/2) = rho(A2) < JSR
    "eigenvalue_sign": lambda d: d.__setitem__("eigenvalue_sign", -d["eigenvalue_sign"]),
    "vertices": lambda d: d["vertices"][-1][1].__setitem__(0, _bump(d["vertices"][-1][1][0])),
    "basis": lambda d: d.__setitem__("basis", [d["basis"][0]] * 2),
    "coefficients (a value)": lambda d: _first_term(d)[1].__setitem__(0, _bump(_first_term(d)[1][0])),
    "coefficients (a vertex index)": lambda d: _first_term(d).__setitem__(
        0, (_first_term(d)[0] + 1) % len(d["vertices"])
    ),
}


def _rehashed(doc: dict) -> dict:
    doc = dict(doc)
    doc.pop("sha256", None)
    return {**doc, "sha256": from_json(json.loads(json.dumps(doc))).sha256()}


@pytest.mark.parametrize("field", list(TAMPERS))
def test_every_mathematical_field_tampered_is_invalid(ajpr, field):
    doc = json.loads(json.dumps(ajpr.to_json()))
    TAMPERS[field](doc)
    stale = loads(json.dumps(doc))
    assert stale.sha256_matches is False  # the stored hash no longer matches
    forged = loads(json.dumps(_rehashed(doc)))  # re-hashed: only the mathematics can catch it
    assert forged.sha256_matches is True
    check = check_jsr_polytope(forged)
    assert check.valid is False and check.reasons and check.lower is None


@pytest.mark.parametrize(
    "mutate, message",
    [
        (lambda d: d.__setitem__("schema", "certify.polynomial/1"), "schema"),
        (lambda d: d.__setitem__("claim", "JSR < 1"), "claim"),
        (lambda d: d.__setitem__("note", 1), "unknown field"),
        (lambda d: d.pop("basis"), "missing field 'basis'"),
        (lambda d: d["value"]["polynomial"].__setitem__(-1, "2"), "monic"),
        (lambda d: d.__setitem__("eigenvalue_sign", 0), "eigenvalue_sign"),
        (lambda d: d.__setitem__("product", [0, 2]), "product[1]"),
        (lambda d: d["vertices"][0].pop(), "vertices[0]"),
        (lambda d: d["vertices"][0][0].pop(), "vertices[0][0]"),
        (lambda d: d["coefficients"].pop(), "coefficients"),
        (lambda d: _first_term(d).__setitem__(0, 99), "coefficients[0][0][0][0]"),
        (lambda d: d["matrices"][0][0].__setitem__(0, "1e999999"), "matrices[0][0][0]"),
        (lambda d: d.__setitem__("meta", []), "meta"),
    ],
)
def test_malformed_files_are_refused_with_one_line(ajpr, mutate, message):
    doc = json.loads(json.dumps(ajpr.to_json()))
    mutate(doc)
    with pytest.raises(CertificateFormatError) as caught:
        loads(json.dumps(doc))
    assert message in str(caught.value) and "\n" not in str(caught.value)


def test_hash_meta_and_round_trip(ajpr, tmp_path):
    path = tmp_path / "jsr.json"
    ajpr.dump(path)
    again = loads(path.read_text())
    assert again.sha256() == ajpr.sha256() and again.sha256_matches is True and check_jsr_polytope(again).valid
    doc = ajpr.to_json()
    doc["meta"] = {"search": "anything"}  # informative: not hashed, not read
    assert loads(json.dumps(doc)).sha256_matches is True
    doc["sha256"] = "0" * 64  # reported, never the verdict
    reloaded = loads(json.dumps(doc))
    assert reloaded.sha256_matches is False and check_jsr_polytope(reloaded).valid


# ---------------------------------------------------------------------------------------------- certify verify / jsr
def test_certify_verify_dispatches_on_the_schema(ajpr, tmp_path, capsys):
    path = tmp_path / "jsr.json"
    ajpr.dump(path)
    kind, cert = kinds.read(path)
    assert kind.schema == "certify.jsr_polytope/1" and kinds.check(cert).valid
    assert main(["verify", str(path), "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["valid"] is True and out["polynomial"] == "x^4 - 13*x^2 - 36" and out["minimal_polynomial"] is True
    doc = json.loads(json.dumps(ajpr.to_json()))
    TAMPERS["eigenvalue_sign"](doc)
    path.write_text(json.dumps(_rehashed(doc)))
    assert main(["verify", str(path)]) == 1 and "INVALID" in capsys.readouterr().out
    doc["claim"] = "more"
    path.write_text(json.dumps(doc))
    assert main(["verify", str(path)]) == 2


# ---------------------------------------------------------------------------------------------- the file format
def test_the_canonical_json_is_the_documented_content_and_the_hash_is_its_sha256():
    """The Ando-Shih certificate written out by hand in the schema of docs/jsr.md (sorted keys, no whitespace)."""
    import hashlib

    by_hand = {
        "basis": [0, 1],
        "claim": CLAIM,
        "coefficients": [[[[0, ["1"]]], [[0, ["1"]]]], [[[1, ["1"]]], [[1, ["-1"]]]]],
        "eigenvalue_sign": 1,
        "matrices": [[["1", "0"], ["1", "0"]], [["0", "1"], ["0", "-1"]]],
        "product": [0],
        "schema": "certify.jsr_polytope/1",
        "value": {"interval": ["0", "2"], "polynomial": ["-1", "1"]},
        "vertices": [[["1"], ["1"]], [["1"], ["-1"]]],
    }
    cert = _ando_shih()
    text = json.dumps(by_hand, sort_keys=True, separators=(",", ":"))
    assert cert.canonical_json() == text
    assert cert.sha256() == hashlib.sha256(text.encode("utf-8")).hexdigest()
    doc = cert.to_json()
    assert doc == {**by_hand, "sha256": cert.sha256()}  # no meta when there is none
    again = from_json(json.loads(json.dumps(doc)))
    assert again == cert and again.sha256_matches is True and again.stored_sha256 == cert.sha256()
    with_meta = JsrPolytopeCertificate(*(getattr(cert, f) for f in _FIELDS), meta={"note": 1})
    assert with_meta.to_json()["meta"] == {"note": 1} and with_meta.sha256() == cert.sha256()
    assert "2 matrices 2x2, degree 1, 2 vertices" in repr(cert)


_FIELDS = ("matrices", "root", "product", "eigenvalue_sign", "vertices", "basis", "coefficients")


def _doc():
    return json.loads(json.dumps(_ando_shih().to_json()))


def _set(path, value):
    def mutate(doc):
        target = doc
        for key in path[:-1]:
            target = target[key]
        target[path[-1]] = value

    return mutate


@pytest.mark.parametrize(
    "mutate, message",
    [
        (_set(["schema"], "certify.polynomial/1"), "schema must be 'certify.jsr_polytope/1'"),
        (_set(["claim"], "JSR < 1"), "claim must be the fixed statement"),
        (_set(["note"], 1), "unknown field 'note'"),
        (lambda d: d.pop("value"), "missing field 'value'"),
        (lambda d: d.pop("coefficients"), "missing field 'coefficients'"),
        (_set(["meta"], []), "meta must be an object"),
        (_set(["sha256"], 5), "sha256 must be a hex string"),
        (_set(["matrices"], []), "matrices must be a list of 1 to 64 entries, got a list of 0"),
        (_set(["matrices"], [[["1"]]] * 65), "matrices must be a list of 1 to 64 entries, got a list of 65"),
        (_set(["matrices"], "x"), "matrices must be a list of 1 to 64 entries, got str"),
        (_set(["matrices"], [[]]), "matrices must be n x n with 1 <= n <= 16"),
        (_set(["matrices"], [[["1"] * 17] * 17]), "matrices must be n x n with 1 <= n <= 16"),
        (_set(["matrices", 1], [["0", "1"]]), "matrices[1] must be a list of 2 to 2 entries, got a list of 1"),
        (_set(["matrices", 1, 1], ["0"]), "matrices[1][1] must be a list of 2 to 2 entries"),
        (_set(["matrices", 0, 1, 0], True), "matrices[0][1][0]"),
        (_set(["matrices", 0, 1, 0], "1e999999"), "matrices[0][1][0]"),
        (_set(["value"], {"polynomial": ["-1", "1"]}), "value must be an object with exactly"),
        (_set(["value", "polynomial"], ["1"]), "value.polynomial must be a list of 2 to 65 entries"),
        (_set(["value", "polynomial"], ["-1", "2"]), "value.polynomial must be monic (last coefficient 1), got 2"),
        (_set(["value", "polynomial", 0], "x"), "value.polynomial[0]"),
        (_set(["value", "interval"], ["0", "1", "2"]), "value.interval must be a list of 2 to 2 entries"),
        (_set(["value", "interval", 1], None), "value.interval[1]"),
        (_set(["product"], []), "product must be a list of 1 to 256 entries"),
        (_set(["product"], [0] * 257), "product must be a list of 1 to 256 entries"),
        (_set(["product"], [2]), "product[0] must be in [0, 1], got 2"),
        (_set(["product"], [-1]), "product[0] must be in [0, 1], got -1"),
        (_set(["product"], ["1/2"]), "product[0] must be an integer"),
        (_set(["product"], [True]), "product[0] must be an integer"),
        (_set(["eigenvalue_sign"], 0), "eigenvalue_sign must be 1 or -1, got 0"),
        (_set(["eigenvalue_sign"], 2), "eigenvalue_sign must be in [-1, 1], got 2"),
        (_set(["eigenvalue_sign"], "-1"), "eigenvalue_sign must be an integer"),
        (_set(["vertices"], []), "vertices must be a list of 1 to 4096 entries"),
        (_set(["vertices", 1], [["1"]]), "vertices[1] must be a list of 2 to 2 entries"),
        (_set(["vertices", 1, 0], ["1", "0"]), "vertices[1][0] must be a list of 1 to 1 entries"),
        (_set(["vertices", 1, 0, 0], "x"), "vertices[1][0][0]"),
        (_set(["basis"], [0]), "basis must be a list of 2 to 2 entries"),
        (_set(["basis"], [0, 2]), "basis[1] must be in [0, 1], got 2"),
        (_set(["coefficients"], [[]]), "coefficients must be a list of 2 to 2 entries"),
        (_set(["coefficients", 1], [[]]), "coefficients[1] must be a list of 2 to 2 entries"),
        (_set(["coefficients", 1, 0], [[1]]), "coefficients[1][0][0] must be a list of 2 to 2 entries"),
        (_set(["coefficients", 1, 0], [[2, ["1"]]]), "coefficients[1][0][0][0] must be in [0, 1], got 2"),
        (_set(["coefficients", 1, 0], [[0, ["1", "0"]]]), "coefficients[1][0][0][1] must be a list of 1 to 1"),
        (_set(["coefficients", 1, 0], [[0, ["1"]]] * 3), "coefficients[1][0] must be a list of 0 to 2 entries"),
        (_set(["coefficients", 1, 0, 0, 1, 0], []), "coefficients[1][0][0][1][0]"),
    ],
)
def test_malformed_files_name_the_field_in_one_line(mutate, message):
    doc = _doc()
    mutate(doc)
    with pytest.raises(CertificateFormatError) as caught:
        loads(json.dumps(doc))
    assert message in str(caught.value) and "\n" not in str(caught.value)


def test_a_file_that_is_no_object_and_a_hand_built_value_of_the_wrong_type_are_malformed(tmp_path):
    with pytest.raises(CertificateFormatError, match="a certificate must be a JSON object, got list"):
        loads("[]")
    cert = _ando_shih()
    with pytest.raises(CertificateFormatError, match="the value must be a RealAlgebraic, got tuple"):
        JsrPolytopeCertificate(cert.matrices, (F(-1), F(1)), (0,), 1, cert.vertices, cert.basis, cert.coefficients)
    from certify.engine.jsr.polytope_certificate import load

    with pytest.raises(CertificateFormatError, match="cannot read"):
        load(tmp_path / "absent.json")
    (tmp_path / "bad.json").write_bytes(b"\xff\xfe")
    with pytest.raises(CertificateFormatError, match="not UTF-8"):
        load(tmp_path / "bad.json")
    cert.dump(tmp_path / "ok.json")
    assert load(tmp_path / "ok.json") == cert


def test_the_verification_reports_its_proved_numbers(ajpr):
    check = check_jsr_polytope(ajpr)
    doc = check.to_json()
    assert doc["valid"] is True and doc["reasons"] == [] and doc["polynomial"] == "x^4 - 13*x^2 - 36"
    assert doc["degree"] == 4 and doc["minimal_polynomial"] is True and doc["product"] == [0, 1]
    assert F(doc["lower"]) == check.lower and F(doc["upper"]) == check.upper
    assert [F(x) for x in doc["isolating_interval"]] == [ajpr.root.low, ajpr.root.high]
    assert doc["enclosure_decimal"] == "[3.9173847151482411267, 3.9173847151482411268]"  # 20 digits, down and up
    assert doc["vertices"] == len(ajpr.vertices) and doc["pairs"] == 2 * len(ajpr.vertices)
    assert doc["tight"] == check.tight and doc["sha256_matches"] is None
    assert doc["jsr"] == "the root of the polynomial in the isolating interval" and doc["seconds"] == check.seconds
    assert (
        repr(check)
        == "<JsrPolytopeVerification VALID: JSR = root of x^4 - 13*x^2 - 36 in [3.91738471514, 3.91738471515]>"
    )
    bad = check_jsr_polytope(_replace_root(ajpr, RealAlgebraic(ajpr.root.polynomial, F(4), F(5))))
    bad_doc = bad.to_json()
    assert bad_doc["valid"] is False and bad_doc["lower"] is None and bad_doc["enclosure_decimal"] is None
    assert bad_doc["jsr"] is None and bad_doc["minimal_polynomial"] is None
    assert repr(bad).startswith("<JsrPolytopeVerification INVALID: the polynomial has the same sign")


def _identity_certificate(n: int) -> JsrPolytopeCertificate:
    """{I_n}: JSR 1, V = {e_1, ..., e_n}, I e_j = e_j (the largest dimension a file may hold is 16)."""
    unit = lambda j: tuple(_e(int(i == j)) for i in range(n))
    identity = tuple(tuple(int(i == j) for j in range(n)) for i in range(n))
    vertices = tuple(unit(j) for j in range(n))
    coefficients = (tuple(((j, _e(1)),) for j in range(n)),)
    return JsrPolytopeCertificate(_mats(identity), LAMBDA_ONE, (0,), 1, vertices, tuple(range(n)), coefficients)


def test_the_smallest_and_largest_dimensions_are_accepted_and_checked():
    for n in (1, 16):
        check = check_jsr_polytope(_identity_certificate(n))
        assert check.valid and check.pairs == n and check.lower == 1 == check.upper
    with pytest.raises(CertificateFormatError, match="matrices must be n x n with 1 <= n <= 16"):
        loads(json.dumps({**_doc(), "matrices": [5]}))


def test_the_size_caps_count_every_number_of_the_field(monkeypatch):
    """Over a degree-2 field, the Ando-Shih data with one extra (zero) term holds 2 x 2 x 2 = 8 vertex numbers
    and 5 x 2 = 10 coefficient numbers.  Caps stop a file from making the checker huge; each counts exactly."""
    import certify.engine.jsr.polytope_certificate as module

    root = RealAlgebraic((F(-2), F(1), F(1)), F(1, 2), F(3, 2))  # (x - 1)(x + 2): one root, 1, in (1/2, 3/2)
    base = _ando_shih()
    extra = ((((0, _e(1)), (1, _e(0))),) + base.coefficients[0][1:],) + base.coefficients[1:]
    cert = _pad(JsrPolytopeCertificate(*(getattr(base, f) for f in _FIELDS[:-1]), extra), root)
    build = lambda: _pad(JsrPolytopeCertificate(*(getattr(base, f) for f in _FIELDS[:-1]), extra), root)
    monkeypatch.setattr(module, "MAX_ELEMENTS", 10)
    assert build() == cert  # 8 and 10 numbers: both at most 10
    monkeypatch.setattr(module, "MAX_ELEMENTS", 9)
    with pytest.raises(CertificateFormatError, match="coefficients hold more than 9 numbers"):
        build()
    monkeypatch.setattr(module, "MAX_ELEMENTS", 8)
    with pytest.raises(CertificateFormatError, match="coefficients hold more than 8 numbers"):
        build()  # the vertices (8) still pass
    monkeypatch.setattr(module, "MAX_ELEMENTS", 7)
    with pytest.raises(CertificateFormatError, match="vertices hold more than 7 numbers"):
        build()


def test_errors_name_the_file(tmp_path):
    path = tmp_path / "broken.json"
    path.write_text('{"schema": ')
    with pytest.raises(CertificateFormatError, match="broken.json"):
        from certify.engine.jsr.polytope_certificate import load

        load(path)
    with pytest.raises(CertificateFormatError, match="^certificate"):
        loads('{"schema": ')


def test_the_verification_of_a_bad_value_counts_nothing_and_times_itself(ajpr, tmp_path):
    far = check_jsr_polytope(_replace_root(ajpr, RealAlgebraic(ajpr.root.polynomial, F(4), F(5))))
    assert far.pairs == 0 and far.tight == 0 and 0 <= far.seconds < 60
    path = tmp_path / "ajpr.json"
    ajpr.dump(path)
    from certify.engine.jsr.polytope_certificate import load

    loaded = check_jsr_polytope(load(path))
    assert loaded.valid and loaded.sha256_matches is True and 0 <= loaded.seconds < 60
    two = check_jsr_polytope(_ando_shih(1 + F(1, 10**40)))
    assert repr(two) == (
        "<JsrPolytopeVerification INVALID: matrix 1, vertex 0: sum_k |c_ijk| > 1; matrix 1, vertex 1: sum_k |c_ijk| > 1>"
    )


def test_the_first_refinement_of_a_fresh_number_has_the_full_width():
    root = RealAlgebraic((F(-2), F(0), F(1)), F(1), F(2))  # nothing cached yet: 10 bisections from (1, 2)
    lo, hi = root.interval(10)
    assert hi - lo == F(1, 2**10) and lo * lo < 2 < hi * hi


def _wide_value(degree: int = 64, digits: int = 399) -> RealAlgebraic:
    """A monic q of the reader's largest degree with 400-digit coefficients, q(0) < 0 < q(10^399): a Sturm chain of
    minutes before the budget was read in it (every such file passes the reader)."""
    import random

    rng = random.Random(1)
    q = [F(rng.randrange(10**digits, 10 ** (digits + 1)) * rng.choice((-1, 1))) for _ in range(degree)] + [F(1)]
    q[0] = -abs(q[0])
    return RealAlgebraic(tuple(q), F(0), F(10**399))


def test_the_value_checks_stop_when_the_budget_is_spent():
    """The Sturm count and the bisection of the value read the command's budget at every step."""
    from certify.engine.budget import Budget, BudgetSpent
    from certify.engine.rate.roots import negated_remainder, primitive, sturm_sequence

    wide = _wide_value(16, 100)  # small enough to run to the end in a second should a checkpoint be missing
    for step in (wide.problems, lambda: wide.interval(64)):
        with Budget(0).bounding(), pytest.raises(BudgetSpent):
            step()
    q = primitive(wide.polynomial)
    with Budget(0).bounding(), pytest.raises(BudgetSpent):
        negated_remainder(q, q[1:])  # one pseudo-division alone is a checkpoint, not only the chain
    small = primitive((F(-2), F(0), F(1)))  # without an active budget the same functions run to the end
    assert sturm_sequence(small) == [(-2, 0, 1), (0, 1), (1,)]
    assert RealAlgebraic((F(-2), F(0), F(1)), F(1), F(2)).problems() == []


def test_certify_verify_of_a_degree_64_value_stops_within_its_budget(tmp_path, capsys):
    """The crafted file (one 1 x 1 matrix, one vertex, q of degree 64 with 400-digit coefficients) took 128-130 s
    and then said INVALID; within a budget it decides nothing: exit 3, one line, nothing on stdout."""
    import time

    wide = _wide_value()
    one = (F(1),) + (F(0),) * 63
    cert = JsrPolytopeCertificate((((F(1),),),), wide, (0,), 1, ((one,),), (0,), ((((0, one),),),))
    path = tmp_path / "wide.json"
    cert.dump(path)
    began = time.perf_counter()
    assert main(["verify", str(path), "--budget", "0.5"]) == 3
    assert time.perf_counter() - began < 30  # the budget, plus one step between two checkpoints (not minutes)
    out, err = capsys.readouterr()
    assert out == "" and len(err.strip().splitlines()) == 1 and "budget of 0.5 s spent" in err
