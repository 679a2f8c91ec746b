"""The deployed loop's convex region (certify.deployed_convex): valid only by the exact check, the verdict of
``certify region`` and the audit items only with a dwell claim, and every printed number read from the certificate."""

from __future__ import annotations

import copy
import dataclasses
import json
from fractions import Fraction as F
from types import SimpleNamespace

import pytest

from certify import deployed_convex
from certify.auditing import items
from certify.auditing.checklist import Status
from certify.cli.region import _verdict
from certify.deployed_loop import DeployedLoopResult
from certify.engine.convex import region_check
from certify.engine.convex.region_certificate import from_json, loads
from certify.engine.region.domain import Domain
from certify.engine.system import SampledSystem
from certify.numbers import format_lower_bound, format_upper_bound
from certify.verdict import Verdict

PAPER = SampledSystem.paper()
DOMAIN = Domain.of(("0.1", "0.9"), ("0", "8"), ("0.5", "12"), "12000")  # the paper's clip: no quadratic box


@pytest.fixture(scope="module")
def region() -> deployed_convex.ConvexRegion:
    solved = deployed_convex.solve(PAPER, DOMAIN)
    assert solved.valid, solved.result.status
    return solved


def _tampered(region, edit) -> deployed_convex.ConvexRegion:
    """The solve's result with its certificate edited (and rehashed) and the exact check of the edited one."""
    obj = copy.deepcopy(region.certificate.to_json())
    edit(obj)
    obj["sha256"] = from_json({**obj, "sha256": "0" * 64}).sha256()
    cert = loads(json.dumps(obj))
    return deployed_convex.ConvexRegion(
        dataclasses.replace(region.result, certificate=cert, check=region_check.check(cert))
    )


def test_the_paper_clip_gets_a_convex_region_with_a_dwell_claim(region):
    cert = region.certificate
    assert cert.domain.clip == (F(1, 2), F(12)) and cert.norm.rho == (F(1, 20), F(54, 5))
    assert cert.norm.degree == deployed_convex.DEGREE and region.dwell_proved
    assert region.to_json()["certificate"]["sha256"] == cert.sha256() and region.to_json()["valid"] is True


def test_a_convex_region_is_valid_only_by_its_exact_check(region):
    """A certificate claiming twice the reference step it proves: the solve's own word does not make it valid."""
    doubled = _tampered(
        region, lambda o: o["claims"].__setitem__("reference_step", str(2 * F(o["claims"]["reference_step"])))
    )
    assert doubled.result.certificate is not None and not doubled.valid and doubled.certificate is None
    proved, not_proved = deployed_convex.statements(doubled)
    assert proved == [] and len(not_proved) == 1


def test_every_printed_number_is_the_certificates_claim_on_its_safe_side(region):
    proved, not_proved = deployed_convex.statements(region)
    cl = region.certificate.claims
    text = "\n".join(proved)
    assert not_proved == [] and len(proved) == 4
    for size in (cl.reference_step, cl.regime_jump, cl.d_step, cl.a_step):
        assert f"<= {format_lower_bound(size, 6)}" in text
    for bound in (cl.x2_bound, cl.error_bound, cl.action_bound):
        assert f"<= {format_upper_bound(bound, 6)}" in text
    assert f"N* = {cl.dwell.samples} samples" in proved[-1] and "keep xi in B" in proved[-1]


def _deployed(convex, dwell=True):
    """What _verdict and the audit items read of a DeployedLoopResult (duck-typed)."""
    if not dwell:
        cert = convex.certificate
        convex = _tampered(convex, lambda o: o["claims"].__setitem__("dwell", None))
        assert convex.valid and cert.claims.dwell is not None and convex.certificate.claims.dwell is None
    return SimpleNamespace(
        analysed_clip=(F(8594, 10000), F(1293, 100)),
        domain=DOMAIN,
        box=SimpleNamespace(result=SimpleNamespace(verdict=Verdict.CERTIFIED), certified=True),
        convex=convex,
        # the property of DeployedLoopResult itself, which the items and --out read
        convex_certificate=DeployedLoopResult.convex_certificate.fget(SimpleNamespace(convex=convex)),
        certificate=None,
        analysed_reason="the recommended clip",
        dwell=None,
    )


def test_certify_region_certifies_the_given_clip_only_with_the_dwell_claim(region):
    assert _verdict(_deployed(region))[0] is Verdict.CERTIFIED
    assert _verdict(_deployed(region, dwell=False))[0] is Verdict.INCONCLUSIVE


def test_the_audit_items_pass_on_the_convex_region_and_the_dwell_item_needs_its_claim(region):
    ctx = SimpleNamespace(deployed=_deployed(region))
    saturation = items.assumption_saturation(ctx)
    assert saturation.status is Status.PASS and "certify.convex-region/1" in saturation.detail
    assert items.assumption_regimes(ctx).status is Status.PASS
    undwelled = SimpleNamespace(deployed=_deployed(region, dwell=False))
    assert items.assumption_regimes(undwelled).status is Status.INCONCLUSIVE


def test_an_invalid_convex_region_passes_no_audit_item_and_certifies_nothing(region):
    """The solve returned a certificate, but its exact check fails: the items fall back to the ellipsoid (none
    here), and certify region's verdict is not certified."""
    doubled = _tampered(
        region, lambda o: o["claims"].__setitem__("regime_jump", str(2 * F(o["claims"]["regime_jump"])))
    )
    assert doubled.result.certificate is not None and not doubled.valid
    ctx = SimpleNamespace(deployed=_deployed(doubled))
    assert items.assumption_saturation(ctx).status is Status.INCONCLUSIVE
    assert items.assumption_regimes(ctx).status is Status.INCONCLUSIVE
    assert _verdict(_deployed(doubled))[0] is Verdict.INCONCLUSIVE


def test_the_audit_sentences_of_the_convex_region_are_its_claims_word_for_word(region):
    """The saturation and dwell items print the certificate's claims, worded here independently: sizes rounded
    down and bounds up to 6 digits, N* and the masses read from the claim, the set named B."""
    ctx = SimpleNamespace(deployed=_deployed(region))
    cert = region.certificate
    cl, dwell = cert.claims, cert.claims.dwell
    low = lambda x: format_lower_bound(x, 6)
    saturation = items.assumption_saturation(ctx)
    assert saturation.detail == (
        "from any state in B = {N(xi) <= 1} (a degree-6 sos-convex norm, invariant for every rho of the box) the "
        f"actuator never saturates (|u| <= 12000); at rest: reference steps <= {low(cl.reference_step)}, regime "
        f"jumps |Delta w| <= {low(cl.regime_jump)} along [-Tc, 1, 1], d-steps <= {low(cl.d_step)}, a-steps <= "
        f"{low(cl.a_step)} (convex regional certificate certify.convex-region/1, exact)"
    )
    assert saturation.data == {
        "clip": DOMAIN.clip,
        "reference_step": cl.reference_step,
        "regime_jump": cl.regime_jump,
        "d_step": cl.d_step,
        "a_step": cl.a_step,
    }
    regimes = items.assumption_regimes(ctx)
    assert dwell.gain_mass == 0 and dwell.jump_mass == 8  # a held constant: the budget is d-changes only
    seconds = format_upper_bound(dwell.samples * PAPER.Tc, 6)
    assert regimes.detail == (
        f"changes of d of sum |Delta d| <= 8, a held constant, per window of N* = {dwell.samples} samples "
        f"({seconds} s) from rest keep xi in B: no saturation (dwell on a convex norm's unit ball, exact)"
    )
    assert regimes.data == {"dwell_samples": dwell.samples, "jump_mass": F(8), "gain_mass": F(0)}


def test_without_a_dwell_claim_the_regimes_item_says_why_and_claims_nothing(region):
    finding = items.assumption_regimes(SimpleNamespace(deployed=_deployed(region, dwell=False)))
    assert finding.status is Status.INCONCLUSIVE and finding.data == {}
    assert finding.detail == "no dwell-time theorem: no dwell time keeps the state in B"


def _loop(box="certified", convex=None, certificate=True, analysed_clip=(F(1, 2), F(12)), dwell=1):
    """A duck-typed DeployedLoopResult for ``_verdict``: the box's verdict, the convex region, the ellipsoid
    certificate, the clip it was found for (DOMAIN's clip (1/2, 12) by default) and its dwell samples."""
    return SimpleNamespace(
        analysed_clip=analysed_clip,
        domain=DOMAIN,
        box=SimpleNamespace(result=SimpleNamespace(verdict=Verdict(box)), certified=box == "certified"),
        convex=convex,
        certificate=object() if certificate else None,
        analysed_reason="the recommended clip",
        dwell=None if dwell is None else SimpleNamespace(samples=None if dwell == "none" else dwell),
    )


NO_REGION = "no regional certificate for the given clip ({})"
ELLIPSOID = "rho coverage, no saturation from E and the dwell time are proved for the given clip"
BALL = "rho coverage, no saturation from B (the unit ball of a convex norm) and the dwell time are proved for the given clip"


def test_the_region_verdict_of_every_branch(region):
    """Each line of ``certify region``'s verdict with its reason: a refuted box wins over every certificate, the
    convex region only with its dwell claim, the ellipsoid only on a certified box, for the given clip, with a dwell."""
    invalid = _tampered(
        region, lambda o: o["claims"].__setitem__("regime_jump", str(2 * F(o["claims"]["regime_jump"])))
    )
    inconclusive, certified = Verdict.INCONCLUSIVE, Verdict.CERTIFIED
    cases = [
        (
            _loop(box="refuted", convex=region),
            (Verdict.REFUTED, "the rho box of the clip is refuted: some rho sequence in it diverges"),
        ),
        (_loop(convex=region, certificate=False, dwell=None), (certified, BALL)),
        (_loop(box="inconclusive"), (inconclusive, "the rho box of the clip is not certified")),
        (_loop(box="inconclusive", convex=invalid), (inconclusive, "the rho box of the clip is not certified")),
        (_loop(certificate=False), (inconclusive, NO_REGION.format("the recommended clip"))),
        (_loop(certificate=False, convex=invalid), (inconclusive, NO_REGION.format(deployed_convex.summary(invalid)))),
        (_loop(analysed_clip=(F(8594, 10000), F(12))), (inconclusive, NO_REGION.format("the recommended clip"))),
        (_loop(analysed_clip=None), (inconclusive, NO_REGION.format("the recommended clip"))),
        (_loop(dwell=None), (inconclusive, "no dwell time for the declared regime changes")),
        (_loop(dwell="none"), (inconclusive, "no dwell time for the declared regime changes")),
        (_loop(), (certified, ELLIPSOID)),
        (_loop(convex=invalid), (certified, ELLIPSOID)),
    ]
    for i, (loop, expected) in enumerate(cases):
        assert _verdict(loop) == expected, i


def test_a_convex_region_without_an_a_step_claim_prints_no_a_steps(region):
    """With d = 0 at rest (x2_rest_max = 0) the canonical claims have no a-step (None): the saturation sentence ends
    with the d-steps and its data holds a_step None (the certificate is what the items read, duck-typed here)."""
    cert = region.certificate
    claims = dataclasses.replace(cert.claims, a_step=None)
    deployed = SimpleNamespace(convex_certificate=SimpleNamespace(claims=claims, norm=cert.norm), domain=DOMAIN)
    finding = items.assumption_saturation(SimpleNamespace(deployed=deployed))
    low = format_lower_bound(claims.d_step, 6)
    assert finding.detail.endswith(f"d-steps <= {low} (convex regional certificate certify.convex-region/1, exact)")
    assert "a-steps" not in finding.detail and finding.data["a_step"] is None
