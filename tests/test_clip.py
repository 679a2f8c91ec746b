"""Coverage of rho by construction (certify.engine.region.clip, certify.engine.region.domain): the box, its verdict,
the recommended clip, the protected a-range, with the certification routine as a parameter."""

from __future__ import annotations

from fractions import Fraction as F

import pytest
from _strategies import fractions
from hypothesis import given, settings

from certify.engine import exact
from certify.engine.region import clip
from certify.engine.region.domain import Domain, clip_range, disturbance_range, gain_range, rho_box
from certify.engine.system import SampledSystem
from certify.errors import ParameterError
from certify.verdict import Verdict

PAPER = SampledSystem.paper()
A_RANGE = ("0.1", "0.9")


# --------------------------------------------------------------------------- the box, exactly
def test_paper_box_by_hand():
    # [a_min alpha_L, a_max alpha_U] = [0.1 * 0.5, 0.9 * 12] = [1/20, 54/5]
    assert rho_box(A_RANGE, ("0.5", "12")) == (F(1, 20), F(54, 5))


@settings(max_examples=200, deadline=None)
@given(
    fractions(F(1, 100), F(5)),
    fractions(F(0), F(1)),
    fractions(F(1, 10), F(20)),
    fractions(F(0), F(1)),
    fractions(F(0), F(1)),
    fractions(F(0), F(1)),
)
def test_every_clipped_rho_is_in_the_box(a_lo, a_span, al, al_span, ta, talpha):
    """For any a in the range and any estimate the clip lets through, rho = a alphahat is in the box."""
    a_hi, au = a_lo + a_span, al + al_span + F(1, 1000)
    a = a_lo + ta * (a_hi - a_lo)
    alpha = al + talpha * (au - al)
    lo, hi = rho_box((a_lo, a_hi), (al, au))
    assert lo <= a * alpha <= hi


BAD_DOMAINS = [
    (dict(a_range=("0", "1")), "a_min must be > 0, got 0"),
    (dict(a_range=("-1", "1")), "a_min must be > 0, got -1"),
    (dict(a_range=("2", "1")), "a_min must be <= a_max, got [2, 1]"),
    (dict(clip=("0", "12")), "alpha_L must be > 0, got 0"),
    (dict(clip=("12", "12")), "alpha_L must be < alpha_U, got (12, 12)"),
    (dict(u_max="0"), "u_max must be > 0, got 0"),
    (dict(u_max="-5"), "u_max must be > 0, got -5"),
    (dict(d_range=(float("nan"), 8.0)), "must be finite, got nan"),
    (dict(d_range=("0", float("inf"))), "must be finite, got inf"),
    (dict(d_range=("0", "inf")), "'inf'"),
    (dict(d_range=("8", "0")), "d_min must be <= d_max, got [8, 0]"),
    (dict(a_range="0.1"), "must be a pair"),
]


@pytest.mark.parametrize("change, message", BAD_DOMAINS)
def test_bad_domain_is_one_line_naming_the_value(change, message):
    values = dict(a_range=A_RANGE, d_range=("0", "8"), clip=("0.5", "12"), u_max="12000") | change
    with pytest.raises(ParameterError) as info:
        Domain.of(**values)
    assert message in str(info.value) and "\n" not in str(info.value)


def test_validators_accept_exact_text():
    assert gain_range(("1/10", "0.9")) == (F(1, 10), F(9, 10))
    assert gain_range(("0.5", "0.5")) == (F(1, 2), F(1, 2))  # a known gain
    assert clip_range(("0.5", "12")) == (F(1, 2), F(12))
    assert disturbance_range(("-2", "8")) == (F(-2), F(8))


# --------------------------------------------------------------------------- the quadratic engine
def test_paper_clip_box_is_not_certified_but_a_narrow_one_is():
    wide = clip.certify_box(PAPER, A_RANGE, ("0.5", "12"))
    assert not wide.certified and wide.box == (F(1, 20), F(54, 5))
    narrow = clip.certify_box(PAPER, A_RANGE, ("1.2", "4.4"))  # box [0.12, 3.96] inside the paper's [0.1, 4]
    assert narrow.certified
    # independent exact re-check of the certificate the verdict rests on
    assert exact.check_matrix(PAPER, narrow.box, narrow.result.certificate.P).valid


def test_recommended_clip_contains_the_correct_estimates_and_is_certified():
    rec = clip.recommend_clip(PAPER, A_RANGE)
    lo, hi = rec.clip
    assert lo <= F(10, 9) and hi >= 10, "the correct estimates 1/a must never be clipped"
    assert rec.box.certified and rec.box.box == (F(1, 10) * lo, F(9, 10) * hi)
    assert exact.check_matrix(PAPER, rec.box.box, rec.box.result.certificate.P).valid
    assert rec.margin > 1 and (lo, hi) == clip.balanced_clip((F(1, 10), F(9, 10)), rec.margin)
    # a slightly wider balanced clip is not certified (the recommendation is at the frontier)
    assert not clip.certify_box(
        PAPER, A_RANGE, clip.balanced_clip((F(1, 10), F(9, 10)), rec.margin * F(11, 10))
    ).certified


def test_uniform_a_range_of_the_paper_clip():
    lo, hi = clip.uniform_a_range(PAPER, ("0.5", "12"), "0.9")
    assert hi == F(9, 10) and F(1, 10) < lo < F(9, 10)
    assert clip.certify_box(PAPER, (lo, hi), ("0.5", "12")).certified


# --------------------------------------------------------------------------- the certifier as a parameter
class IntervalOracle:
    """A stand-in certification routine: "certified" exactly when [lo, hi] lies in [0.1, 10]."""

    def __init__(self):
        self.calls = 0

    def __call__(self, system, lo, hi):
        self.calls += 1
        ok = F(1, 10) <= F(lo) and F(hi) <= 10

        class Result:
            verdict = Verdict.CERTIFIED if ok else Verdict.INCONCLUSIVE
            certificate = None
            reason = "" if ok else "outside [0.1, 10]"

        return Result()


def test_recommendation_follows_the_given_certifier():
    oracle = IntervalOracle()
    rec = clip.recommend_clip(PAPER, A_RANGE, certifier=oracle)
    # box(M) = [1/(9M), 9M] lies in [0.1, 10] iff M <= 10/9; the bisection stops within 1e-3
    assert oracle.calls > 0 and rec.margin <= F(10, 9) and rec.margin > F(10, 9) * F(998, 1000)
    assert rec.box.box[0] >= F(1, 10) and rec.box.box[1] <= 10


def test_protected_range_with_an_oracle_is_proved_link_by_link():
    prot = clip.protected_a_range(PAPER, ("0.5", "12"), certifier=IntervalOracle(), max_links=30)
    # [0.5 a, 12 a] in [0.1, 10] iff a in [0.2, 5/6]
    assert F(1, 5) <= prot.a_lo < F(1, 5) * F(1001, 1000)
    assert F(5, 6) * F(999, 1000) < prot.a_hi <= F(5, 6)
    for (_, hi, _), (lo2, _, _) in zip(prot.links, prot.links[1:]):
        assert hi == lo2, "the links must be contiguous"
    for lo, hi, _ in prot.links:  # independent check: each link's box is inside the oracle's interval
        assert F(1, 10) <= lo * F(1, 2) and hi * 12 <= 10


def test_only_a_certified_verdict_counts():
    def never(system, lo, hi):
        class Result:
            verdict = Verdict.REFUTED

        return Result()

    assert clip.recommend_clip(PAPER, A_RANGE, certifier=never).clip is None
    assert clip.protected_a_range(PAPER, ("0.5", "12"), certifier=never).empty
    assert not clip.certify_box(PAPER, A_RANGE, ("1", "2"), certifier=never).certified
    assert clip.is_certified(type("R", (), {"verdict": "certified"})()) and not clip.is_certified(object())


def test_clip_frontier_points_are_certified_clips():
    points = clip.clip_frontier(PAPER, A_RANGE, ["0.8", "1"])
    assert [p.alpha_L for p in points] == [F(4, 5), F(1)]
    for p in points:
        lo, hi = p.evidence.rho
        assert lo == F(1, 10) * p.alpha_L and F(9, 10) * p.alpha_U_max <= hi
        assert exact.check_matrix(PAPER, (lo, hi), p.evidence.result.certificate.P).valid
    assert points[0].alpha_U_max < points[1].alpha_U_max  # a larger alpha_L allows a larger alpha_U


def test_ratio_criterion_puts_alpha_L_near_its_cap():
    rec = clip.recommend_clip(PAPER, A_RANGE, criterion="ratio")
    assert rec.clip[0] <= F(10, 9) and rec.clip[1] >= 10 and rec.box.certified
    assert rec.margin == rec.clip[1] / rec.clip[0]
    with pytest.raises(ValueError, match="criterion"):
        clip.recommend_clip(PAPER, A_RANGE, criterion="widest")
