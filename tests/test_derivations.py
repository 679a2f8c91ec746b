"""The symbolic derivations: every registered one matches the paper's printed form,
the checker can fail, A_d(rho) is (Ad), and the Lemma's convexity expansion."""

from __future__ import annotations

from fractions import Fraction as F

import pytest
import sympy as sp
from certify.derivations import Derivation, Step, all_derivations, all_labels, convexity, get, iss
from certify.derivations.recursion import augmented_matrix, generator_matrix
from certify.derivations.symbols import Tc, k1, k2, rho

LABELS = all_labels()  # derived in the tests, not at collection (all of them take seconds, in every worker)

# Every identity the foundation issue lists, by the paper's \label (the Lemma has none: "convexity").
ISSUE_LABELS = [
    "x1d",
    "x2d",
    "dxid",
    "dreplace",
    "x2rfact",
    "factor",
    "qdelta",
    "actionerr",
    "windowreg",
    "twosample",
    "alphau",
    "labelnoise",
    "labelbound",
    "wrho",
    "au",
    "erec",
    "wrec",
    "Ad",
    "convexity",
    "forced",
    "jump",
    "lumpedd",
    "doberror",
    "iss",
    "rhobound",
]


def test_every_identity_of_the_issue_is_registered():
    assert LABELS == [d.label for d in all_derivations()]
    assert set(ISSUE_LABELS) <= set(LABELS)


def test_labels_follow_the_paper_order_within_the_chain():
    pos = {label: i for i, label in enumerate(LABELS)}
    for before, after in [
        ("x1d", "dxid"),
        ("dxid", "dreplace"),
        ("factor", "qdelta"),
        ("qdelta", "alphau"),
        ("au", "Ad"),
        ("Ad", "forced"),
        ("forced", "iss"),
    ]:
        assert pos[before] < pos[after]


@pytest.mark.parametrize("label", LABELS)
def test_derivation_matches_the_paper(label):
    d = get(label)
    assert d.holds(), f"({label}): simplify(derived - paper) = {d.difference()}"
    assert d.steps, "a derivation without steps types its answer in"
    assert d.assumptions


@pytest.mark.parametrize("label", LABELS)
def test_no_step_collapsed_to_a_boolean(label):
    # sp.Eq(symbol, matrix) evaluates to False silently; `certify derive` would print "False"
    bad = [s.text for s in get(label).steps if s.collapsed()]
    assert not bad, f"({label}) steps {bad} evaluated to True/False; use sp.Eq(..., evaluate=False)"


@pytest.mark.parametrize("label", ISSUE_LABELS)
def test_derived_result_is_not_the_printed_object(label):
    """The result is computed, not the paper's expression passed through: perturbing the printed
    form must make the check fail (so holds() is not vacuous for this derivation)."""
    d = get(label)
    off = sp.Symbol("perturbation", positive=True)
    paper = d.paper + off * sp.ones(*d.paper.shape) if isinstance(d.paper, sp.MatrixBase) else d.paper + off
    broken = Derivation(d.label, d.title, d.assumptions, d.steps, d.lhs, d.result, paper, d.notes, d.relation)
    assert not broken.holds()


def test_bounds_are_marked_as_inequalities():
    assert {d.label for d in all_derivations() if d.relation == "<="} >= {"labelbound", "iss", "rhobound"}
    with pytest.raises(ValueError, match="relation"):
        Derivation("x", "t", (), (Step("s", sp.Integer(0)),), sp.Integer(0), sp.Integer(0), sp.Integer(0), relation=">")


# --------------------------------------------------------------------------- (Ad)
def test_derived_A_d_equals_the_printed_Ad():
    A = augmented_matrix().result
    printed = sp.Matrix([[1, -Tc, 0], [Tc * k1 * k2 * rho, 1 - Tc * k2, Tc * k2 * (1 - rho)], [0, 1, 0]])
    assert sp.simplify(A - printed) == sp.zeros(3, 3)


def test_A_d_at_the_paper_point_by_hand():
    # k1 = 10, k2 = 100, Tc = 1e-4, rho = 4:  Tc k1 k2 rho = 2/5, 1 - Tc k2 = 99/100, Tc k2 (1 - rho) = -3/100
    A = augmented_matrix().result.subs({k1: 10, k2: 100, Tc: sp.Rational(1, 10**4), rho: 4})
    assert (
        sp.Matrix(
            [[1, sp.Rational(-1, 10**4), 0], [sp.Rational(2, 5), sp.Rational(99, 100), sp.Rational(-3, 100)], [0, 1, 0]]
        )
        == A
    )


def test_A_d_is_identity_plus_Tc_times_generator():
    assert sp.simplify(sp.eye(3) + Tc * generator_matrix() - augmented_matrix().result) == sp.zeros(3, 3)
    # the shift row of F carries 1/Tc: F is not Tc-independent
    assert generator_matrix()[2, :] == sp.Matrix([[0, 1 / Tc, -1 / Tc]])


def test_A_d_recursion_has_no_affine_part():
    """Step 2 of (Ad): d and r cancel, the recursion is homogeneous."""
    offset = augmented_matrix().steps[1].expr
    assert offset == sp.zeros(3, 1)


# --------------------------------------------------------------------------- the Lemma
def test_matrix_convexity_expansion_for_symbolic_P():
    d = convexity.matrix_convexity()
    P = convexity.symmetric_P()
    assert P == P.T and len(P.free_symbols) == 6
    A = augmented_matrix().result
    A1, A2 = A.subs(rho, convexity.rho1), A.subs(rho, convexity.rho2)
    lam = convexity.lam
    A_lam = lam * A1 + (1 - lam) * A2
    lhs = lam * A1.T * P * A1 + (1 - lam) * A2.T * P * A2 - A_lam.T * P * A_lam
    assert (lhs - d.result).applyfunc(sp.expand) == sp.zeros(3, 3)
    assert (d.result - lam * (1 - lam) * (A1 - A2).T * P * (A1 - A2)).applyfunc(sp.expand) == sp.zeros(3, 3)


def test_convexity_gap_is_rank_one_in_p22():
    gap = convexity.matrix_convexity().result
    v = sp.Matrix([k1, 0, -1])
    lam, r1, r2 = convexity.lam, convexity.rho1, convexity.rho2
    expected = lam * (1 - lam) * (r1 - r2) ** 2 * Tc**2 * k2**2 * sp.Symbol("p_{22}", real=True) * v * v.T
    assert (gap - expected).applyfunc(sp.expand) == sp.zeros(3, 3)


def test_convexity_gap_substitutes_a_numeric_P():
    P = sp.Matrix([[2, 1, 0], [1, 3, 1], [0, 1, 4]])
    gap = convexity.convexity_gap(P).subs(
        {
            k1: 10,
            k2: 100,
            Tc: sp.Rational(1, 10**4),
            convexity.rho1: sp.Rational(1, 10),
            convexity.rho2: 4,
            convexity.lam: sp.Rational(1, 2),
        }
    )
    # lambda(1-lambda) (rho1-rho2)^2 Tc^2 k2^2 p22 v v^T with v = [10, 0, -1]: 1/4 * (39/10)^2 * 1e-4 * 3 = 0.001140...
    scale = sp.Rational(1, 4) * sp.Rational(39, 10) ** 2 * sp.Rational(1, 10**4) * 3
    assert gap == scale * sp.Matrix([[100, 0, -10], [0, 0, 0], [-10, 0, 1]])


# --------------------------------------------------------------------------- (iss), (rhobound) API for the certificate
def test_iss_gain_symbolic_form():
    lam_min, gamma = iss.lambda_min, iss.gamma
    p22 = sp.Symbol("p_{22}", real=True)
    assert sp.simplify(iss.iss_gain() - sp.sqrt(p22) / (sp.sqrt(lam_min) * (1 - gamma))) == 0
    assert sp.simplify(iss.iss_gain_squared() - p22 / (lam_min * (1 - gamma) ** 2)) == 0


def test_iss_gain_with_the_paper_contraction_factor():
    # B^T P B = p22 = 14.7660e6, lambda_min = 3.5215e5, gamma = 0.99983295 (Section 6 numbers)
    P = sp.Matrix([[197.4643, -10.0837, 0.3732], [-10.0837, 14.7660, -13.5732], [0.3732, -13.5732, 13.5716]]) * 10**6
    value = float(iss.iss_gain(P, F("3.5215e5"), F("0.99983295")))
    assert value == pytest.approx(
        (14.7660e6 / 3.5215e5) ** 0.5 / (1 - 0.99983295), rel=1e-12
    )  # float vs exact rounding only


def test_guaranteed_rho_interval_exact():
    assert iss.guaranteed_rho_interval(F(12), F(1, 40)) == (F(7, 10), F(13, 10))
