"""Exact joint spectral radii of published families by invariant polytopes, and the certify.jsr_polytope/1 file.

Published values (each with its source; a value is "exact" where the family has a spectrum-maximising product):

* golden pair {[[1,1],[0,1]], [[1,0],[1,1]]}: JSR = (1 + sqrt 5)/2, s.m.p. A0 A1 (R. Jungers, "The Joint
  Spectral Radius: Theory and Applications", LNCIS 385, Springer 2009).
* [AJPR14] Ex. 5.4 {[[-1,-1],[-4,0]], [[3,3],[-2,1]]}: "The joint spectral radius of this set has been proven
  to be = 3.917384715148..." (JSR Toolbox of Jungers et al., MATLAB File Exchange 33202, demo3_JSR.m); the
  s.m.p. A1 A2 gives sqrt((13 + sqrt 313)/2) = 3.917384715148241.
* [JCG14] Ex. 6.3 (Jungers, Cicone & Guglielmi, "Lifted polytope methods for computing the joint spectral
  radius", SIAM J. Matrix Anal. Appl. 35 (2014)): JSR = 1.618033988749895 (SwitchOnSafety.jl test/JCG14e63.jl).
* [PJ08] Ex. 5.4 (Parrilo & Jadbabaie, "Approximation of the joint spectral radius using sum of squares",
  Linear Algebra Appl. 428 (2008)): JSR conjectured 8.9149 = sqrt(rho(A1 A3)) (SwitchOnSafety.jl
  test/PJ08e54.jl); the polytope proves the conjecture.
* [PJ08] Ex. 2.8, after Ando & Shih ("Simultaneous contractibility", SIAM J. Matrix Anal. Appl. 19 (1998)):
  {[[1,0],[1,0]], [[0,1],[0,-1]]}, JSR = 1 (quadratic bound sqrt 2).
* [AP12] Ex. 2.1 (Ahmadi & Parrilo, "Joint spectral radius of rank one matrices and the maximum cycle mean
  problem", CDC 2012): {[[0,1],[0,0]], [[0,0],[1,0]]}, JSR = 1.
* Gripenberg ("Computing the joint spectral radius", Linear Algebra Appl. 234 (1996), Section 4, as quoted by
  SageMath's joint_spectral_radius tests): {[[3,0],[1,3]]/5, [[3,-3],[0,-1]]/5}, JSR in [0.6596789, 0.6596924];
  proved here = rho(A1 A0^12)^(1/13) = 0.65967890895528...
* Dumas ("Joint spectral radius, dilation equations, and asymptotic behavior of radix-rational sequences",
  Linear Algebra Appl. 438 (2013), Examples 3 and 6, as quoted by SageMath's joint_spectral_radius tests):
  JSR = 1 for both (Example 6 is reducible: its polytope closes only with the complement vectors).
* Blondel, Theys & Vladimirov's family {A0, alpha A1} ("An elementary counterexample to the finiteness
  conjecture", SIAM J. Matrix Anal. Appl. 24 (2003)) at alpha = 4/5: the invariant polytope of
  SwitchOnSafety.jl closes on the period A1 A0 (test/finiteness_conjecture_counterexample.jl), so
  JSR = sqrt(4/5 rho(A0 A1)) = 2 phi / sqrt 5 = 1.4472135954999579.
* Kozyakin's pair (V. Kozyakin, spectrum_maximizing_products, 2024: "BAA and BBA are spectrum maximizing
  products"; smp_jsrtoolbox.m proves A B A with the JSR Toolbox for kappa = 1.1^3, theta = 2 pi/3):
  A = [[0, -1/kappa], [kappa, -1]], B = [[0, -kappa], [1/kappa, -1]], JSR = kappa^(2/3) = 1.21.  Two s.m.p.s
  of one growth: the polytope closes only with both cycles, balanced.

Enclosures within 1e-6 (complex leading eigenvalue: no real invariant polytope):

* [JCG14] Ex. 6.1: JSR = 1.7779 = rho(A2) (SwitchOnSafety.jl test/JCG14e61.jl).
* Dumas 2013, Example 5 {I, [[3,-3],[3,3]]}: JSR = 3 sqrt 2 (SageMath's joint_spectral_radius tests).
"""

from __future__ import annotations

import json
from dataclasses import replace
from fractions import Fraction

import pytest
import sympy as sp
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from certify.cli.app import main
from certify.engine.jsr.ellipsoidal import QuadraticNormBound
from certify.engine.jsr.enclosure import DEFAULT_SEARCH, lower_bound
from certify.engine.jsr.exact import exact_jsr
from certify.engine.jsr.ladder import jsr_ladder
from certify.engine.jsr.matrix_set import matrix_set

F = Fraction
PHI = (1 + sp.sqrt(5)) / 2
KAPPA = F(1331, 1000)  # 1.1^3

# name: (matrices, published value as printed, its rounding (half a unit of the last printed digit unless said), closed form)
EXACT = {
    "golden pair (Jungers 2009)": ([[[1, 1], [0, 1]], [[1, 0], [1, 1]]], 1.618033988749895, 5e-16, PHI),
    "AJPR14 Ex. 5.4 (JSR toolbox demo3)": (
        [[[-1, -1], [-4, 0]], [[3, 3], [-2, 1]]],
        3.917384715148241,
        5e-16,
        sp.sqrt((13 + sp.sqrt(313)) / 2),
    ),
    "JCG14 Ex. 6.3": (
        [[[0, 1, 1], [1, 0, 0], [0, -1, 0]], [[0, 1, 0], [-1, 0, 1], [-1, 0, 0]]],
        1.618033988749895,
        5e-16,
        PHI,
    ),
    "PJ08 Ex. 5.4": (
        [
            [[0, 1, 7, 4], [1, 6, -2, -3], [-1, -1, -2, -6], [3, 0, 9, 1]],
            [[-3, 3, 0, -2], [-2, 1, 4, 9], [4, -3, 1, 1], [1, -5, -1, -2]],
            [[1, 4, 5, 10], [0, 5, 1, -4], [0, -1, 4, 6], [-1, 5, 0, 1]],
        ],
        8.9149,
        1e-4,  # printed truncated, not rounded (8.91496...): one unit of the last digit
        None,  # sqrt(rho(A3 A1)): computed with sympy in the test
    ),
    "PJ08 Ex. 2.8 (Ando-Shih)": ([[[1, 0], [1, 0]], [[0, 1], [0, -1]]], 1.0, 0.0, sp.Integer(1)),
    "AP12 Ex. 2.1 (rank one)": ([[[0, 1], [0, 0]], [[0, 0], [1, 0]]], 1.0, 0.0, sp.Integer(1)),
    "Gripenberg 1996 Sec. 4": (
        [[[F(3, 5), 0], [F(1, 5), F(3, 5)]], [[F(3, 5), F(-3, 5)], [0, F(-1, 5)]]],
        (0.6596789 + 0.6596924) / 2,
        (0.6596924 - 0.6596789) / 2,  # the published bracket [0.6596789, 0.6596924]
        None,  # rho(A1 A0^12)^(1/13): computed with sympy in the test
    ),
    "Dumas 2013 Ex. 3": (
        [
            [[1, 1, 1], [0, 0, 0], [0, 0, 0]],
            [[1, 0, 0], [0, 1, -1], [0, 0, 0]],
            [[0, 0, 0], [1, 1, 0], [0, 0, 1]],
            [[0, 0, 0], [0, 0, 0], [1, -1, 1]],
        ],
        1.0,
        0.0,
        sp.Integer(1),
    ),
    "Dumas 2013 Ex. 6 (reducible)": (
        [
            [[F(1, 2), 0, 0, 0], [F(-1, 2), 1, 0, 0], [0, 0, F(1, 2), 0], [0, 0, F(1, 2), 1]],
            [[0, 0, 0, 0], [0, 0, 0, 0], [F(1, 2), 0, F(1, 2), 0], [F(1, 2), 1, F(-1, 2), 1]],
        ],
        1.0,
        0.0,
        sp.Integer(1),
    ),
    "BTV03 family, alpha = 4/5": (
        [[[1, 1], [0, 1]], [[F(4, 5), 0], [F(4, 5), F(4, 5)]]],
        1.4472135954999579,
        5e-17,
        sp.sqrt(sp.Rational(4, 5)) * PHI,
    ),
    "Kozyakin 2024 (two s.m.p.s)": (
        [[[0, -1 / KAPPA], [KAPPA, -1]], [[0, -KAPPA], [1 / KAPPA, -1]]],
        1.21,
        0.0,
        sp.Rational(121, 100),
    ),
}
COMPLEX = {
    "JCG14 Ex. 6.1": (
        [
            [[0, -1, 1, 1], [1, 0, 0, 0], [0, -1, 0, 0], [1, -1, -1, 0]],
            [[0, -1, 1, 0], [-1, -1, 1, 1], [-1, 0, 0, 0], [-1, -1, 0, -1]],
        ],
        1.7779,
        5e-5,
    ),
    "Dumas 2013 Ex. 5": ([[[1, 0], [0, 1]], [[3, -3], [3, 3]]], float(3 * sp.sqrt(2)), 1e-15),
}


def _rational(x) -> sp.Rational:
    x = F(x)
    return sp.Rational(x.numerator, x.denominator)


def _closed_form(name: str):
    """The value the published s.m.p. gives, computed with sympy from the matrices (independent of the code)."""
    mats = [sp.Matrix([[_rational(x) for x in row] for row in M]) for M in EXACT[name][0]]
    if name == "PJ08 Ex. 5.4":
        return sp.sqrt(max(sp.Poly((mats[2] * mats[0]).charpoly().as_expr()).real_roots()))
    if name == "Gripenberg 1996 Sec. 4":
        product = mats[1] * mats[0] ** 12
        return sp.root(max((abs(v) for v in product.eigenvals()), key=lambda v: float(v)), 13)
    return EXACT[name][3]


@pytest.fixture(scope="module")
def proofs():
    return {name: exact_jsr(matrix_set(mats), seconds=60) for name, (mats, *_) in EXACT.items()}


@pytest.mark.parametrize("name", list(EXACT))
def test_published_value_is_proved_exact(proofs, name):
    proof = proofs[name]
    assert proof.proved, proof.reason
    v = proof.verification
    published, rounding = EXACT[name][1], EXACT[name][2]
    print(f"{name}: JSR = root of {v.polynomial} in {v.interval}, [{float(v.lower):.16g}, {float(v.upper):.16g}]")
    assert float(v.lower) - rounding <= published <= float(v.upper) + rounding + 1e-16 * published  # float rounding
    exact = _closed_form(name)
    assert _rational(v.lower) <= exact <= _rational(v.upper)  # sympy compares the algebraic number exactly
    x = sp.Symbol("x")
    q = [_rational(c) for c in reversed(proof.certificate.root.polynomial)]
    assert sp.Poly(sp.minimal_polynomial(exact, x), x, domain="QQ").monic().all_coeffs() == q  # the minimal one
    assert v.irreducible is True


@pytest.mark.slow
@pytest.mark.parametrize("name", list(COMPLEX))
def test_complex_leading_eigenvalue_is_enclosed_within_one_in_a_million(name):
    mats, published, rounding = COMPLEX[name]
    result = jsr_ladder(matrix_set(mats), seconds=60)
    assert not result.exact.proved and "complex" in result.exact.reason
    assert result.gap is not None and result.gap <= F(1, 10**6) and result.stopped.startswith("relative gap")
    assert float(result.lower) - rounding <= published <= float(result.upper) + rounding


# ---------------------------------------------------------------------------------------------- independent re-check
def _sympy_recheck(doc: dict) -> None:
    """Re-prove JSR = lambda from the file's JSON with sympy alone: remainders modulo q for every identity, and
    signs by refining lambda's interval until the element has no root in it (Sturm counts of sympy)."""
    x = sp.Symbol("x")
    poly = lambda coeffs: sp.Poly([_rational(c) for c in reversed(coeffs)] or [0], x)
    q = poly(doc["value"]["polynomial"])
    lo, hi = (_rational(t) for t in doc["value"]["interval"])
    assert q.LC() == 1 and 0 <= lo < hi and q.eval(lo) * q.eval(hi) < 0 and q.count_roots(lo, hi) == 1

    def sign(p: sp.Poly) -> int:
        p = p.rem(q)
        if p.is_zero:
            return 0
        a, b = lo, hi
        while p.count_roots(a, b) > 0:  # lambda in (a, b): halve towards the sign change of q
            m = (a + b) / 2
            a, b = (a, m) if q.eval(a) * q.eval(m) < 0 else (m, b)
        return int(sp.sign(p.eval(a)))

    mats = [[[_rational(t) for t in row] for row in A] for A in doc["matrices"]]
    vertices = [[poly(e) for e in v] for v in doc["vertices"]]
    n = len(mats[0])
    apply = lambda A, v: [sum((A[r][c] * v[c] for c in range(n)), poly([])) for r in range(n)]
    image = vertices[0]
    for i in doc["product"]:
        image = apply(mats[i], image)
    eigenvalue = sp.Poly(int(doc["eigenvalue_sign"]) * x ** len(doc["product"]), x)
    assert all((image[r] - eigenvalue * vertices[0][r]).rem(q).is_zero for r in range(n))
    assert any(sign(e) != 0 for e in vertices[0])
    basis = sp.Matrix([[vertices[k][r].as_expr() for k in doc["basis"]] for r in range(n)])
    assert sign(sp.Poly(basis.det(), x)) != 0
    for i, A in enumerate(mats):
        for j, terms in enumerate(doc["coefficients"][i]):
            combination = [sum((poly(c) * vertices[k][r] for k, c in terms), poly([])) for r in range(n)]
            lhs = apply(A, vertices[j])
            assert all((lhs[r] - sp.Poly(x, x) * combination[r]).rem(q).is_zero for r in range(n)), (i, j)
            total = sum((sign(poly(c)) * poly(c) for _, c in terms), poly([]))
            assert sign(poly([1]) - total) >= 0, (i, j)


@pytest.mark.parametrize(
    "name",
    [
        "AJPR14 Ex. 5.4 (JSR toolbox demo3)",
        "BTV03 family, alpha = 4/5",
        "Kozyakin 2024 (two s.m.p.s)",
        "Dumas 2013 Ex. 6 (reducible)",
    ],
)
def test_certificate_rechecked_independently_with_sympy(proofs, name):
    _sympy_recheck(proofs[name].certificate.to_json())


def test_the_independent_recheck_catches_a_tampered_certificate(proofs):
    doc = proofs["AJPR14 Ex. 5.4 (JSR toolbox demo3)"].certificate.to_json()
    doc["vertices"][1][0][0] = str(F(doc["vertices"][1][0][0]) + F(1, 10**9))
    with pytest.raises(AssertionError):
        _sympy_recheck(doc)


# ---------------------------------------------------------------------------------------------- certify jsr
OLD_KEYS = {
    "schema",
    "input",
    "lower",
    "upper",
    "lower_float",
    "upper_float",
    "witness",
    "certificate",
    "upper_bounds",
    "seconds",
}


def test_certify_jsr_prints_the_algebraic_number_and_writes_the_certificate(tmp_path, capsys):
    source = tmp_path / "ajpr.json"
    source.write_text(json.dumps({"matrices": EXACT["AJPR14 Ex. 5.4 (JSR toolbox demo3)"][0]}))
    cert = tmp_path / "cert.json"
    assert main(["jsr", str(source), "--out", str(cert)]) == 0
    text = capsys.readouterr().out
    assert "JSR           = 3.917384715148241... exactly" in text and "x^4 - 13*x^2 - 36" in text
    assert "stopped       exact" in text
    assert main(["jsr", str(source), "--json", "--seconds", "20"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert set(out) >= OLD_KEYS and out["exact"]["proved"] is True and out["stopped"].startswith("exact")
    assert F(out["best_lower"]) <= F("3.917384715148241127") and F(out["best_upper"]) >= F("3.917384715148241126")
    assert F(out["best_upper"]) - F(out["best_lower"]) < F(1, 10**29)  # the exact value's interval
    assert F(out["lower"]) == F(out["witness"]["value"]) and F(out["upper"]) == F(out["certificate"]["value"])
    assert main(["verify", str(cert)]) == 0
    capsys.readouterr()


def test_the_ladder_says_when_the_budget_stops_it(tmp_path, capsys):
    source = tmp_path / "jcg61.json"
    source.write_text(json.dumps({"matrices": COMPLEX["JCG14 Ex. 6.1"][0]}))
    # 2 s: the quadratic rung runs (always), the degree-4 rung is predicted at about 3 s and does not fit
    assert main(["jsr", str(source), "--json", "--seconds", "2"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["stopped"].startswith("budget of 2 s spent") and "degree 4 would take" in out["stopped"]
    assert "--seconds" in out["stopped"] and out["gap_float"] > 1e-6
    assert [r["degree"] for r in out["ladder"]] == [2, 4] and out["ladder"][1]["skipped"]


# ---------------------------------------------------------------------------------------------- properties
small = st.integers(-3, 3)


@settings(max_examples=8, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.lists(st.lists(small, min_size=4, max_size=4), min_size=2, max_size=2))
def test_an_exact_value_lies_in_every_independently_proved_enclosure(entries):
    """Whenever the polytope proves JSR = lambda, lambda lies between the ball-arithmetic product bound and the
    exactly checked quadratic norm bound, which share no code with it."""
    mats = matrix_set([[[e[0], e[1]], [e[2], e[3]]] for e in entries])
    proof = exact_jsr(mats, seconds=10)
    if not proof.proved:
        return
    low = lower_bound(mats, replace(DEFAULT_SEARCH, seconds=60, evaluations=5_000, restarts=1)).value
    upper = QuadraticNormBound().bound(mats, None)
    assert low <= proof.verification.upper
    assert upper is None or proof.verification.lower <= upper.value


def test_out_without_an_exact_value_writes_nothing_when_only_the_quadratic_rung_ran(tmp_path, capsys):
    """Dumas's Example 5: complex leading eigenvalue, the quadratic rung already meets the gap: no file kind holds
    a quadratic certificate of a general set, so nothing is written and stderr says why (still exit 0)."""
    source = tmp_path / "dumas5.json"
    source.write_text(json.dumps({"matrices": COMPLEX["Dumas 2013 Ex. 5"][0]}))
    target = tmp_path / "cert.json"
    assert main(["jsr", str(source), "--out", str(target), "--json"]) == 0
    captured = capsys.readouterr()
    assert not target.exists() and "nothing written" in captured.err
    assert json.loads(captured.out)["certificate_file"] is None


def test_block_products_longer_than_an_exact_field_allows_are_left_to_the_enclosure():
    """The witness search of near-identity sets returns products of thousands of steps (the paper's family:
    about 16,000); the candidates keep only words of at most MAX_WORD letters (and never build the rotations of
    a longer one)."""
    from certify.engine.jsr.smp import MAX_WORD, candidates

    golden = matrix_set(EXACT["golden pair (Jungers 2009)"][0])
    ranked = candidates(golden, extra=[((0, 8000), (1, 8000)), ((0, 3), (1, 2))])
    assert all(c.length <= MAX_WORD for c in ranked)
    assert (0, 0, 0, 1, 1) in {c.word for c in ranked}  # a short block pattern is a candidate (least rotation)


def test_the_exact_leading_eigenvector_stops_at_its_deadline():
    # the exact elimination over Q(lambda) had no clock: 16 x 16 over a degree-16 field ran 100 s under --seconds 5
    import time

    from certify.engine.jsr.leading import leading, same_value

    golden = [[[Fraction(1), Fraction(1)], [Fraction(1), Fraction(0)]]]  # lambda = (1 + sqrt 5) / 2, degree 2
    estimate = 1.6180339887  # the float growth the candidate search hands over
    found, why = leading(golden, (0,), estimate, deadline=time.perf_counter() + 60)
    assert found is not None and why == "" and len(found.eigenvectors) == 1
    spent, why = leading(golden, (0,), estimate, deadline=time.perf_counter() - 1)
    assert spent is None and "time budget ran out" in why
    # the tied products' eigenvectors too: past the deadline none is computed (the polytope's check decides)
    assert len(same_value(golden, (0,), found.field)) == 1
    assert same_value(golden, (0,), found.field, deadline=time.perf_counter() - 1) == []
