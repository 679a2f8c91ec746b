"""JSR enclosures of published examples with known joint spectral radius, and the exactness of both bounds.

Published values (each with its source):

* golden pair {[[1,1],[0,1]], [[1,0],[1,1]]}: JSR = (1 + sqrt 5)/2, attained by A0 A1 (R. Jungers, "The
  Joint Spectral Radius: Theory and Applications", LNCIS 385, Springer 2009; the same pair is the
  alpha = 1 member of the finiteness-conjecture family in blegat/SwitchOnSafety.jl,
  test/finiteness_conjecture_counterexample.jl).
* [AJPR14] Ex. 5.4, {[[-1,-1],[-4,0]], [[3,3],[-2,1]]}: JSR = 3.917384715148 (proven), attained by A1 A2
  (JSR Toolbox of Jungers et al., MATLAB File Exchange 33202, demo3_JSR.m: "The joint spectral radius of
  this set has been proven to be = 3.917384715148..."; SwitchOnSafety.jl test/AJPR14e54.jl: SOS bounds
  3.980502849 (degree 2) and 3.924086919 (degree 4)).
* [JCG14] Ex. 6.3 (Jungers, Cicone, Guglielmi, SIAM J. Matrix Anal. Appl. 35 (2014)): JSR = 1.618033988749895,
  smp A1 A2, quadratic bound 1.6181 (SwitchOnSafety.jl test/JCG14e63.jl).
* [JCG14] Ex. 6.1: JSR = 1.7779 = rho(A2), quadratic bound 1.7857, SOS-4 1.7779 (test/JCG14e61.jl).
* [PJ08] Ex. 5.4 (Parrilo & Jadbabaie, Linear Algebra Appl. 428 (2008)): JSR conjectured 8.9149 =
  sqrt(rho(A1 A3)); SOS bounds 9.760675006197351 (degree 2), 8.91982041593713 (degree 4)
  (SwitchOnSafety.jl test/PJ08e54.jl).
* [PJ08] Ex. 2.8 (after Ando & Shih, SIAM J. Matrix Anal. Appl. 19 (1998)): {[[1,0],[1,0]], [[0,1],[0,-1]]},
  JSR = 1 (smp growth rate 1); quadratic bound sqrt 2, SOS-4 bound 1 (test/PJ08e28.jl).
* [AP12] Ex. 2.1 (Ahmadi & Parrilo, CDC 2012, rank-one matrices): {[[0,1],[0,0]], [[0,0],[1,0]]}, JSR = 1,
  smp A1 A2, quadratic bound 1 (test/AP12e21.jl).
"""

from __future__ import annotations

import math
from dataclasses import replace
from fractions import Fraction

import pytest
import sympy as sp
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from certify.engine.jsr.bounds import UpperBound, UpperBoundStrategy
from certify.engine.jsr.ellipsoidal import QuadraticNormBound
from certify.engine.jsr.enclosure import DEFAULT_SEARCH, check_lower_bound, jsr_enclosure, lower_bound
from certify.engine.jsr.matrix_set import MatrixSet, matrix_set
from certify.engine.jsr.polynomial_bound import PolynomialBound
from certify.engine.linalg import subtract
from certify.engine.sos.certificate import PolynomialCertificate
from certify.engine.system import SampledSystem
from certify.engine.witness.block_search import SearchBudget

GOLDEN = (1 + math.sqrt(5)) / 2

# name: (matrices, published JSR, degree needed for 1%)
PUBLISHED = {
    "golden pair (Jungers 2009)": ([[[1, 1], [0, 1]], [[1, 0], [1, 1]]], GOLDEN, 2),
    "AJPR14 Ex. 5.4 (JSR toolbox demo3)": ([[[-1, -1], [-4, 0]], [[3, 3], [-2, 1]]], 3.917384715148, 4),
    "JCG14 Ex. 6.3": ([[[0, 1, 1], [1, 0, 0], [0, -1, 0]], [[0, 1, 0], [-1, 0, 1], [-1, 0, 0]]], 1.618033988749895, 2),
    "JCG14 Ex. 6.1": (
        [
            [[0, -1, 1, 1], [1, 0, 0, 0], [0, -1, 0, 0], [1, -1, -1, 0]],
            [[0, -1, 1, 0], [-1, -1, 1, 1], [-1, 0, 0, 0], [-1, -1, 0, -1]],
        ],
        1.7779,
        2,
    ),
    "PJ08 Ex. 5.4": (
        [
            [[0, 1, 7, 4], [1, 6, -2, -3], [-1, -1, -2, -6], [3, 0, 9, 1]],
            [[-3, 3, 0, -2], [-2, 1, 4, 9], [4, -3, 1, 1], [1, -5, -1, -2]],
            [[1, 4, 5, 10], [0, 5, 1, -4], [0, -1, 4, 6], [-1, 5, 0, 1]],
        ],
        8.9149,
        4,
    ),
    "PJ08 Ex. 2.8 (Ando-Shih)": ([[[1, 0], [1, 0]], [[0, 1], [0, -1]]], 1.0, 4),
    "AP12 Ex. 2.1 (rank one)": ([[[0, 1], [0, 0]], [[0, 0], [1, 0]]], 1.0, 2),
}
#: the published value is rounded to 4-13 digits: contain it up to that rounding
ROUNDING = {"JCG14 Ex. 6.1": 5e-5, "PJ08 Ex. 5.4": 5e-5}


#: the default search, bounded by its evaluation count only: seconds are a hang guard, so a loaded machine
#: cannot change which products are found (the CLI's --seconds bounds wall time instead)
DETERMINISTIC = replace(DEFAULT_SEARCH, seconds=300.0)


#: the one family whose degree-4 enclosure takes about 20 s (three 4x4 matrices); its exact value is proved fast
#: by tests/test_jsr_exact.py, so its enclosure runs in the slow tier
SLOW_FAMILY = "PJ08 Ex. 5.4"
FAMILIES = [
    pytest.param(name, marks=[pytest.mark.slow] if name == SLOW_FAMILY else []) for name in PUBLISHED
]  # slow: the degree-4 enclosure of PJ08 Ex. 5.4 (about 20 s)


@pytest.fixture(scope="module")
def enclosures():
    """The enclosure of every family, computed on first use (a fast-tier run never computes the slow one)."""

    class Enclosures(dict):
        def __missing__(self, name):
            mats, _, degree = PUBLISHED[name]
            self[name] = jsr_enclosure(matrix_set(mats), degree=degree, budget=DETERMINISTIC)
            return self[name]

    return Enclosures()


@pytest.mark.parametrize("name", FAMILIES)
def test_enclosure_contains_the_published_value_within_one_percent(enclosures, name):
    enclosure, published = enclosures[name], PUBLISHED[name][1]
    lower, upper = float(enclosure.lower.value), float(enclosure.upper.value)
    slack = ROUNDING.get(name, 1e-12) * published
    print(f"{name}: published {published:.10g}, enclosure [{lower:.10g}, {upper:.10g}]")
    assert lower <= published + slack and published - slack <= upper
    assert (upper - lower) / published <= 0.01


@pytest.mark.parametrize("name", FAMILIES)
def test_both_bounds_recheck_from_their_data(enclosures, name):
    enclosure = enclosures[name]
    assert check_lower_bound(enclosure.matrices, enclosure.lower)
    assert _strategy(enclosure.upper).check(enclosure.matrices, enclosure.upper)


def _strategy(upper):
    """The strategy that proved ``upper``, by its name and degree."""
    return QuadraticNormBound() if upper.strategy == "quadratic" else PolynomialBound(upper.degree)


@pytest.mark.parametrize(
    "mats, degree, published",
    [
        (PUBLISHED["AJPR14 Ex. 5.4 (JSR toolbox demo3)"][0], 2, 3.980502849),
        (PUBLISHED["AJPR14 Ex. 5.4 (JSR toolbox demo3)"][0], 4, 3.924086919),
        (PUBLISHED["PJ08 Ex. 5.4"][0], 2, 9.760675006197351),
        pytest.param(
            PUBLISHED["PJ08 Ex. 5.4"][0], 4, 8.91982041593713, marks=pytest.mark.slow
        ),  # slow: one degree-4 SOS solve of three 4x4 matrices with its exact check (about 12 s)
        (PUBLISHED["PJ08 Ex. 2.8 (Ando-Shih)"][0], 2, math.sqrt(2)),
    ],
)
def test_certificate_bounds_match_the_published_sos_bounds(mats, degree, published):
    strategy = QuadraticNormBound() if degree == 2 else PolynomialBound(degree)
    upper = strategy.bound(matrix_set(mats))
    assert upper is not None and abs(float(upper.value) / published - 1) < 1e-4


def test_golden_lower_bound_independently_with_sympy(enclosures):
    lower = enclosures["golden pair (Jungers 2009)"].lower
    A0, A1 = sp.Matrix([[1, 1], [0, 1]]), sp.Matrix([[1, 0], [1, 1]])
    factors = {0: A0, 1: A1}
    product = sp.eye(2)
    for i, n in lower.pattern:
        product = factors[i] ** n * product
    rho = max(abs(v) for v in product.eigenvals())  # exact algebraic numbers
    claim = sp.Rational(lower.value.numerator, lower.value.denominator) ** lower.length
    assert sp.simplify(rho - claim) > 0


def test_tampered_certificates_and_witnesses_fail(enclosures):
    enclosure = enclosures["AJPR14 Ex. 5.4 (JSR toolbox demo3)"]
    mats, upper, lower = enclosure.matrices, enclosure.upper, enclosure.lower
    strategy = _strategy(upper)
    assert upper.strategy == "polynomial-sos" and upper.degree == 4
    too_small = replace(upper, value=lower.value)  # value^degree below the proved decay
    assert not strategy.check(mats, too_small)
    cert = dict(upper.certificate, gamma="3.9")  # a gamma below the JSR cannot hold with any Q
    assert not strategy.check(mats, replace(upper, value=Fraction("3.9"), certificate=cert))
    broken_Q = [row[:] for row in upper.certificate["Q"]]
    broken_Q[0][0] = "-1"
    assert not strategy.check(mats, replace(upper, certificate=dict(upper.certificate, Q=broken_Q)))
    other = matrix_set(PUBLISHED["golden pair (Jungers 2009)"][0])  # a certificate of another set proves nothing here
    assert not strategy.check(other, upper)
    assert not check_lower_bound(mats, replace(lower, value=lower.value * Fraction(101, 100)))
    # the same claim for A_0 alone: rho(A_0) = (1 + sqrt 17)/2 = 2.56 < 3.917
    assert not check_lower_bound(mats, replace(lower, pattern=((0, 1),)))


def test_affine_family_of_the_paper_is_certified_beyond_the_quadratic_frontier():
    system = SampledSystem.paper()
    A1 = subtract(system.A_exact(2), system.A_exact(1))  # A_d(rho) = A0 + rho A1 is affine in rho (Ad)
    A0 = subtract(system.A_exact(1), A1)
    family = MatrixSet.affine(A0, A1, "0.1", "70")
    assert family.matrices == (system.A_exact("0.1"), system.A_exact("70"))
    # the common quadratic certificate (eq. lmi) stops at rho_U = 66.48 for rho_L = 0.1; SOS-4 goes further
    upper = PolynomialBound(4).bound(family, hint=0.9999)
    assert upper is not None and upper.value < 1 and PolynomialBound(4).check(family, upper)
    assert lower_bound(family).value < 1


@settings(max_examples=6, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.lists(st.lists(st.integers(-3, 3), min_size=4, max_size=4), min_size=1, max_size=3))
def test_lower_never_exceeds_upper_on_random_sets(entries):
    mats = matrix_set([[[e[0], e[1]], [e[2], e[3]]] for e in entries])
    enclosure = jsr_enclosure(mats, budget=SearchBudget(seconds=60, evaluations=5_000, restarts=1))
    # (jsr_enclosure raises if a proved lower bound exceeded a proved upper bound)
    assert enclosure.upper is None or enclosure.lower.value <= enclosure.upper.value
    assert check_lower_bound(mats, enclosure.lower)


def test_sos_certificate_independently_with_sympy(enclosures):
    """gamma^(2d) V(y) - V(A_i' y) = scale z^T S_i z with V = z^T Q z, Q and S_i positive definite: sympy alone."""
    enclosure = enclosures["AJPR14 Ex. 5.4 (JSR toolbox demo3)"]
    cert = PolynomialCertificate.from_json(dict(enclosure.upper.certificate))
    y = sp.symbols("y1 y2")
    z = sp.Matrix([sp.Mul(*(v**k for v, k in zip(y, powers))) for powers in cert.basis])
    rational = lambda M: sp.Matrix([[sp.Rational(x.numerator, x.denominator) for x in row] for row in M])
    Q, T = rational(cert.Q), rational(cert.balancing) * rational(cert.scaling)  # y = R S x
    V = lambda v: sp.expand((z.T * Q * z)[0].subs(dict(zip(y, v)), simultaneous=True))
    g, scale = sp.Rational(str(cert.gamma)), sp.Rational(str(cert.scale))
    for A_rows, S in zip(PUBLISHED["AJPR14 Ex. 5.4 (JSR toolbox demo3)"][0], cert.S):
        A = T * sp.Matrix(A_rows) * T.inv()
        Ay = A * sp.Matrix(y)
        decrease = sp.expand(g**cert.degree * V(y) - V(tuple(Ay)))
        assert sp.expand(decrease - scale * (z.T * rational(S) * z)[0]) == 0
        assert rational(S).is_positive_definite
    assert Q.is_positive_definite


class InfinityNormBound:
    """A plug-in strategy for the test: JSR <= max_i |A_i|_inf (induced norm), exact by construction."""

    name = "infinity-norm"
    degree = 1

    def bound(self, matrices, hint=None):
        value = max(max(sum(abs(x) for x in row) for row in A) for A in matrices.matrices)
        return UpperBound(value, self.name, self.degree, {"value": str(value)})

    def check(self, matrices, upper):
        return upper.value >= max(max(sum(abs(x) for x in row) for row in A) for A in matrices.matrices)


def test_upper_bound_strategies_plug_in():
    mats = matrix_set(PUBLISHED["AJPR14 Ex. 5.4 (JSR toolbox demo3)"][0])
    assert isinstance(InfinityNormBound(), UpperBoundStrategy) and isinstance(QuadraticNormBound(), UpperBoundStrategy)
    enclosure = jsr_enclosure(
        mats,
        strategies=[InfinityNormBound(), QuadraticNormBound()],
        budget=SearchBudget(seconds=60, evaluations=5_000, restarts=0),
    )
    assert {u.strategy for u in enclosure.proved_uppers} == {"infinity-norm", "quadratic"}
    assert enclosure.upper.strategy == "quadratic" and enclosure.upper.value < 6  # |A_2|_inf = 6


def test_the_lyndon_test_is_the_rotation_definition_and_counts_by_witts_formula():
    """smp's candidates are the Lyndon words (each cyclic class once): every word over 1-3 letters up to length 8
    is Lyndon exactly when it is strictly smaller than all its proper rotations, and there are
    (1/n) sum_{d | n} mu(d) k^(n/d) of each length n (Witt's formula)."""
    import itertools

    from certify.engine.jsr.smp import _is_lyndon

    def mobius(n):
        return int(sp.mobius(n))

    for letters in (1, 2, 3):
        for length in range(1, 9):
            words = list(itertools.product(range(letters), repeat=length))
            lyndon = [w for w in words if _is_lyndon(w)]
            assert lyndon == [w for w in words if all(w < w[i:] + w[:i] for i in range(1, length))]
            witt = sum(mobius(d) * letters ** (length // d) for d in range(1, length + 1) if length % d == 0)
            assert len(lyndon) * length == witt, (letters, length)
