"""Adversarial data for the frozen-rho Jury test and its closed form (certify.engine.frozen).

certify prints the frozen-rho interval in closed form (Jury) and refutes an interval whose endpoint
is frozen-unstable "by the exact Jury test".  Within one ulp of the frozen limit
rho* = 1 + (1 - Tc k1)/(Tc k2) the float spectral radius is on the wrong side of 1 in both
directions, so only the exact test can be trusted there:

* paper gains, rho = the float just above 100.9: exactly unstable, float radius 0.9999999999999999;
* Tc = 1e-7, rho = the float nearest 100000.9 (just below rho*): exactly Schur, float radius
  1.0000000000000007.

Each premise is asserted, then the exact answer is checked against an independent yardstick:
the sign of rho - rho* (the limit is a simple root where the last Jury condition changes sign), or
the characteristic polynomial evaluated by a determinant written out here.
"""

import math
from fractions import Fraction

import mpmath
import pytest

from certify.engine.decide import certify_interval
from certify.engine.frozen import (
    _positive_roots,
    charpoly_coefficients,
    cubic_is_schur_exact,
    frozen_interval,
    frozen_schur_exact,
    has_root_outside,
    spectral_radius,
)
from certify.engine.system import SampledSystem
from certify.verdict import Verdict

F = Fraction


def limit(s: SampledSystem) -> Fraction:
    """The frozen limit of the paper's loop, 1 + (1 - Tc k1)/(Tc k2), exactly."""
    return 1 + (1 - s.Tc * s.k1) / (s.Tc * s.k2)


def det3(M):
    return (
        M[0][0] * (M[1][1] * M[2][2] - M[1][2] * M[2][1])
        - M[0][1] * (M[1][0] * M[2][2] - M[1][2] * M[2][0])
        + M[0][2] * (M[1][0] * M[2][1] - M[1][1] * M[2][0])
    )


def charpoly_at(M, z):
    """det(z I - M), exactly, by the determinant (not by the coefficient formulas under test)."""
    return det3(tuple(tuple((z if i == j else 0) - M[i][j] for j in range(3)) for i in range(3)))


def true_radius(M) -> mpmath.mpf:
    with mpmath.workdps(60):
        return max(
            abs(e)
            for e in mpmath.eig(mpmath.matrix([[mpmath.mpf(x.numerator) / x.denominator for x in row] for row in M]))[0]
        )


CASES = [
    # (system, the float next to the limit, is it exactly below the limit?, does float64 say radius < 1?)
    (SampledSystem("10", "100", "1e-4"), math.nextafter(100.9, math.inf), False, True),
    (SampledSystem("10", "100", "1e-7"), 100000.9, True, False),
]


@pytest.mark.parametrize("s, rho, below, float_says_stable", CASES, ids=["paper-ulp-above", "Tc1e-7-ulp-below"])
def test_one_ulp_from_the_frozen_limit_the_exact_test_is_right_and_floats_are_not(s, rho, below, float_says_stable):
    r = F(rho)
    assert (r < limit(s)) is below
    assert (spectral_radius(s, rho) < 1) is float_says_stable and float_says_stable is not below  # premise: float lies
    assert frozen_schur_exact(s, r) is below
    with mpmath.workdps(60):
        assert (true_radius(s.A_exact(r)) < 1) is below  # the yardstick agrees with the exact test
    # the endpoint decision of certify_interval: an exactly unstable endpoint is refuted before any solver runs
    if not below:
        result = certify_interval(s, "0.1", r)
        assert result.verdict is Verdict.REFUTED and result.lmi is None
        assert result.refutation == {"kind": "frozen", "rho": f"{r.numerator}/{r.denominator}"}
        assert "not Schur stable at the endpoint" in result.reason


@pytest.mark.parametrize("s", [c[0] for c in CASES], ids=["paper", "Tc1e-7"])
def test_closed_form_limit_and_the_boundary_itself(s):
    star = limit(s)
    fi = frozen_interval(s)
    assert fi.pieces == (("0", f"{star.numerator}/{star.denominator}"),)
    assert fi.upper == f"{star.numerator}/{star.denominator}" and fi.upper_float == float(star)
    # the last Jury condition vanishes there (its factor Tc k1 + Tc k2 rho - Tc k2 - 1): a complex pair
    # crosses the unit circle, which the 60-digit eigenvalues confirm
    assert fi.boundary_conditions == ("1 - c0^2 - |c0 c2 - c1| > 0",)
    with mpmath.workdps(60):
        assert abs(true_radius(s.A_exact(star)) - 1) < mpmath.mpf(10) ** -40
    assert not frozen_schur_exact(s, star)  # on the unit circle is not Schur
    eps = star / 10**12
    assert frozen_schur_exact(s, star - eps) and not frozen_schur_exact(s, star + eps)
    assert frozen_schur_exact(s, F(1, 10**9))  # the piece starts at 0: tiny rho is Schur


def test_empty_and_other_boundary_conditions():
    # Tc k2 = 5: A_d has an eigenvalue near -(Tc k2) outside the disc for every rho > 0
    fi = frozen_interval(SampledSystem("0.1", "10", "0.5"))
    assert fi.pieces == () and fi.upper is None and fi.upper_float is None
    assert not frozen_schur_exact(SampledSystem("0.1", "10", "0.5"), "1")
    # k1 = k2 = 0.1, Tc = 1e-3: the stable piece ends where the last Jury condition vanishes, at rho = 10000
    s = SampledSystem("0.1", "0.1", "1e-3")
    fi = frozen_interval(s)
    assert fi.pieces == (("0", "10000"),) and fi.boundary_conditions == ("1 - c0^2 - |c0 c2 - c1| > 0",)
    assert (
        frozen_schur_exact(s, "9999.999")
        and not frozen_schur_exact(s, "10000")
        and not frozen_schur_exact(s, "10000.001")
    )


@pytest.mark.parametrize("rho", ["1/1000", "37/10", "100", "1009/10", "101", "5000"])
def test_jury_conditions_agree_with_an_independent_root_radius(rho):
    s = SampledSystem.paper()
    A = s.A_exact(rho)
    with mpmath.workdps(60):
        radius = true_radius(A)
        assert abs(radius - 1) > mpmath.mpf(10) ** -40 or rho == "1009/10"  # away from the circle, except at rho*
    assert frozen_schur_exact(s, rho) == (radius < 1 and rho != "1009/10")


def test_charpoly_coefficients_against_the_determinant():
    for M in (
        SampledSystem.paper().A_exact("37/10"),
        SampledSystem("3", "7", "1/9").A_exact("5/2"),
        ((F(1), F(2), F(3)), (F(-4), F(5), F(6)), (F(7), F(8), F(-9))),
    ):
        c2, c1, c0 = charpoly_coefficients(M)
        for z in (F(0), F(1), F(-2), F(3, 7)):
            assert charpoly_at(M, z) == z**3 + c2 * z**2 + c1 * z + c0


def test_jury_on_hand_cubics_including_every_boundary():
    def coeffs(*roots):  # monic cubic with the given (real) roots
        a, b, c = roots
        return (-(a + b + c), a * b + b * c + a * c, -a * b * c)

    assert cubic_is_schur_exact(coeffs(F(1, 2), F(-1, 2), F(9, 10)))
    assert not cubic_is_schur_exact(coeffs(F(1), F(0), F(0)))  # root at +1
    assert not cubic_is_schur_exact(coeffs(F(-1), F(1, 2), F(0)))  # root at -1
    assert not cubic_is_schur_exact(coeffs(F(11, 10), F(0), F(0)))
    # a complex pair exactly on the circle: z^2 + 1 times (z - 1/2)
    assert not cubic_is_schur_exact((-F(1, 2), F(1), -F(1, 2)))
    # ... and just inside it: z^2 + (99/100)^2 times (z - 1/2)
    q = F(99, 100) ** 2
    assert cubic_is_schur_exact((-F(1, 2), q, -q / 2))


def test_has_root_outside_counts_a_root_exactly_on_the_radius():
    # "M has an eigenvalue of modulus >= r": a root of modulus exactly r counts (strict Jury fails for p(r z))
    two = ((F(2), 0, 0), (0, F(1, 3), 0), (0, 0, F(-1, 5)))
    assert has_root_outside(two, F(2))
    assert has_root_outside(two, F(2) - F(1, 10**30)) and not has_root_outside(two, F(2) + F(1, 10**30))
    rotation = ((F(0), F(-3, 5), 0), (F(3, 5), F(0), 0), (0, 0, F(1, 10)))  # eigenvalues +-3i/5 and 1/10
    assert has_root_outside(rotation, F(3, 5)) and not has_root_outside(rotation, F(3, 5) + F(1, 10**30))
    negative = ((F(-7, 4), 0, 0), (0, F(0), 0), (0, 0, F(0)))  # a real root at -7/4
    assert has_root_outside(negative, F(7, 4)) and not has_root_outside(negative, F(7, 4) * (1 + F(1, 10**20)))


def jury_yardstick(c2, c1, c0) -> bool:
    """Jury's test for z^3 + c2 z^2 + c1 z + c0, written out from the textbook (not from certify.derived):
    p(1) > 0, -p(-1) > 0, |c0| < 1 and |c0 c2 - c1| < 1 - c0^2."""
    return 1 + c2 + c1 + c0 > 0 and 1 - c2 + c1 - c0 > 0 and abs(c0) < 1 and abs(c0 * c2 - c1) < 1 - c0 * c0


def charpoly_by_hand(M):
    """(c2, c1, c0) from det(z I - M) at z = 0, 1, -1 (a cubic is fixed by three of its values)."""
    p0, p1, pm = charpoly_at(M, F(0)), charpoly_at(M, F(1)), charpoly_at(M, F(-1))
    c0 = p0
    c2 = (p1 + pm) / 2 - c0  # p(1) + p(-1) = 2 c2 + 2 c0
    c1 = (p1 - pm) / 2 - 1  # p(1) - p(-1) = 2 + 2 c1
    return c2, c1, c0


# every Jury condition binds somewhere: Tc k2 from 1e-3 to 5, rho across and onto each condition's roots
SYSTEMS = [
    SampledSystem(*g)
    for g in (
        ("10", "100", "1e-4"),
        ("0.1", "0.1", "1e-3"),
        ("10", "100", "0.019"),
        ("1", "190", "1/100"),
        ("3", "7", "1/9"),
        ("0.1", "10", "0.5"),
        ("50", "2", "0.3"),
        ("1000", "1", "0.01"),
        ("0.01", "300", "1/150"),
    )
]
RHOS = [
    F(1, 10**6),
    F(1, 1000),
    F(1, 10),
    F(1, 2),
    F(1),
    F(3, 2),
    F(2),
    F(5),
    F(10),
    F(37),
    F(100),
    F(1009, 10),
    F(101),
    F(1000),
    F(10**5),
]


@pytest.mark.parametrize("s", SYSTEMS, ids=[repr(s) for s in SYSTEMS])
def test_frozen_jury_agrees_with_a_textbook_jury_test_everywhere(s):
    for rho in (
        RHOS
        + [F(x) for x in (frozen_interval(s).pieces_float[0] if frozen_interval(s).pieces else ()) if 0 < x < 1e9]
        + [limit(s)] * (limit(s) > 0)
    ):
        c = charpoly_by_hand(s.A_exact(rho))
        assert c == charpoly_coefficients(s.A_exact(rho))
        assert frozen_schur_exact(s, rho) == jury_yardstick(*c) == cubic_is_schur_exact(c), (s, rho)


@pytest.mark.parametrize(
    "roots",
    [
        (F(1, 2), F(-1, 3), F(9, 10)),
        (F(-99, 100), F(0), F(1, 7)),
        (F(1), F(1, 2), F(0)),
        (F(-1), F(1, 2), F(1, 3)),
        (F(101, 100), F(0), F(0)),
        (F(-3, 2), F(1, 10), F(1, 10)),
        (F(1, 2), F(1, 2), F(1, 2)),
        (F(0), F(0), F(0)),
        (F(7, 8), F(-7, 8), F(7, 8)),
    ],
)
def test_cubic_jury_agrees_with_the_textbook_on_real_roots(roots):
    a, b, c = roots
    coeffs = (-(a + b + c), a * b + b * c + a * c, -a * b * c)
    inside = all(abs(r) < 1 for r in roots)
    assert cubic_is_schur_exact(coeffs) is inside is jury_yardstick(*coeffs)


@pytest.mark.parametrize(
    "modulus, real_root",
    [
        (F(1, 2), F(9, 10)),
        (F(99, 100), F(-1, 2)),
        (F(1), F(0)),
        (F(101, 100), F(0)),
        (F(1, 3), F(-101, 100)),
        (F(3, 4), F(3, 4)),
    ],
)
def test_cubic_jury_agrees_with_the_textbook_on_complex_pairs(modulus, real_root):
    # (z^2 + q)(z - r): a pair +-i sqrt(q) of modulus sqrt(q) = modulus, and the real root r
    q, r = modulus**2, real_root
    coeffs = (-r, q, -q * r)
    inside = modulus < 1 and abs(r) < 1
    assert cubic_is_schur_exact(coeffs) is inside is jury_yardstick(*coeffs)


def test_frozen_interval_json_is_the_closed_form():
    fi = frozen_interval(SampledSystem.paper())
    assert fi.to_json() == {
        "pieces": [["0", "1009/10"]],
        "pieces_float": [[0.0, 100.9]],
        "upper": "1009/10",
        "upper_float": 100.9,
        "boundary_conditions": ["1 - c0^2 - |c0 c2 - c1| > 0"],
    }


def test_an_unbounded_piece_is_null_in_json():
    from certify.engine.frozen import FrozenInterval

    fi = FrozenInterval(SampledSystem.paper(), (("0", "oo"),), ((0.0, math.inf),), ("none",))
    assert fi.to_json()["pieces_float"] == [[0.0, None]] and fi.upper == "oo" and fi.upper_float == math.inf


#: points of the parameter domain where a single Jury condition decides (found by a random search over
#: the domain, seed 7, against mutated conditions): each flips the verdict of a one-term change
DECIDING = [
    ("113/1000", "103/125", "753/412", "8009/10000"),
    ("193/200", "17/50", "863/68", "1221/5000"),
    ("248", "85/2", "849/4250", "223/1000"),
    ("342", "838", "683/83800", "7923/10000"),
    ("429/50", "3/200", "641/15", "107/40000"),
    ("463/100", "41/10", "491/410", "1641/2000"),
    ("600", "11/50", "89/22", "229/20000"),
    ("619/1000", "11/200", "27", "8443/10000"),
    ("752", "11/50", "234/11", "4943/5000"),
]


@pytest.mark.parametrize("k1, k2, Tc, rho", DECIDING)
def test_frozen_jury_agrees_with_the_textbook_where_one_condition_decides(k1, k2, Tc, rho):
    s = SampledSystem(k1, k2, Tc)
    c = charpoly_by_hand(s.A_exact(rho))
    assert frozen_schur_exact(s, rho) == jury_yardstick(*c) == cubic_is_schur_exact(c)


def test_cubic_with_constant_term_above_one_is_not_schur():
    # roots 2 e^(+-2 pi i / 3) and -1/2: p(1) > 0, -p(-1) > 0, 1 + c0 > 0 and the last condition holds;
    # only |c0| = 2 < 1 fails, so a Jury test that lost "1 - c0 > 0" would call it Schur
    coeffs = (F(5, 2), F(5), F(2))
    assert not cubic_is_schur_exact(coeffs) and not jury_yardstick(*coeffs)
    assert cubic_is_schur_exact((F(5, 8), F(5, 16), F(1, 4)))  # the same roots scaled by 1/4 (modulus 1/2, 1/8)


# roots of the Jury conditions closer together than a float resolves: k1 = k2 = Tc = 1e-9 has roots at 10^18
# and 10^18 + 1 (one float), and at 250000000000000001 +- 3 sqrt(...)/2.  Sorting them by float, and taking a
# float midpoint between them, made frozen_interval fail with a sympy TypeError (certify interval exit 101)
THIN = [("1e-9", "1e-9", "1e-9"), ("4.32e-9", "53.1", "4.67e-9"), ("1.86e-8", "7.62e-9", "5.91e-9")]


def _between(lo: str, hi: str, t: str) -> Fraction:
    """lo + t (hi - lo) for the sympy texts ``lo``, ``hi`` (algebraic numbers), as an 80-digit rational."""
    import sympy as sp

    a, b = sp.sympify(lo), sp.sympify(hi)
    return Fraction(str(sp.N(a + (b - a) * sp.sympify(t), 80)))


@pytest.mark.parametrize("gains", THIN, ids=["1e-9-cubed", "k1-k2-Tc-mixed", "all-tiny"])
def test_roots_closer_than_a_float_are_ordered_and_sampled_exactly(gains):
    s = SampledSystem(*gains)
    fi = frozen_interval(s)  # raised TypeError before
    assert fi.pieces, "each of these systems is Schur for small rho"
    starts = {lo for lo, _ in fi.pieces}
    for lo, hi in fi.pieces:
        assert hi != "oo"  # Tc^2 k1 k2 rho grows: every piece of these systems ends
        for t in ("1/10**6", "1/2", "1 - 1/10**6"):  # inside each piece, near both ends: Schur
            assert frozen_schur_exact(s, _between(lo, hi, t)), (lo, hi, t)
        # just past the end (10^-20 of the piece's length, far below a float's resolution): not Schur
        assert hi in starts or not frozen_schur_exact(s, _between(lo, hi, "1 + 1/10**20")), (lo, hi)


def test_roots_of_two_conditions_10_to_the_minus_30_apart_are_separated_exactly():
    """sympy isolates sqrt(2) and sqrt(2 + 10^-30) both in (1, 2): the refinement loop of ``_positive_roots`` must
    run until the two intervals are disjoint and in the roots' order (the order decides which condition bounds
    the frozen interval), not stop at the first sort."""
    import sympy as sp

    rho = sp.Symbol("rho", positive=True)
    close = [rho**2 - 2, rho**2 - 2 - sp.Rational(1, 10**30), sp.Integer(5)]
    roots = _positive_roots(close, rho)
    assert [r.conditions for r in roots] == [{0}, {1}]
    assert roots[0].lo < roots[0].hi < roots[1].lo < roots[1].hi
    assert roots[0].lo ** 2 < 2 < roots[0].hi ** 2 and roots[1].lo ** 2 < 2 + Fraction(1, 10**30) < roots[1].hi ** 2
