"""certify.checklist: the verdict can be "certified" only through an exact verification."""
from fractions import Fraction
from types import SimpleNamespace

import pytest
from hypothesis import given, settings, strategies as st

from certify.checklist import CheckItem, Status, VerdictName, decide, exactly_verified, format_table
from certify.errors import ExitCode
from certify.system import SampledSystem

SYSTEM = SampledSystem.paper()
RHO = (Fraction(1, 10), Fraction(4))
OK = (True, "exact rational verification passed")


def item(i, status, required=True):
    return CheckItem(f"c{i}", f"check {i}", status, "why", required=required)


def cert(system=SYSTEM, rho=RHO):
    return SimpleNamespace(system=system, rho=rho)


def test_exit_code_mapping():
    assert decide([item(0, "pass")], OK).exit_code == ExitCode.CERTIFIED
    assert decide([item(0, "fail")], OK).exit_code == ExitCode.REFUTED
    assert decide([item(0, "inconclusive")], OK).exit_code == ExitCode.INCONCLUSIVE
    assert decide([item(0, "skip")], OK).exit_code == ExitCode.INCONCLUSIVE


def test_all_required_pass_without_exact_verification_is_not_certified():
    items = [item(i, "pass") for i in range(5)]
    v = decide(items, (False, "exact verification failed: patched"))
    assert v.name is VerdictName.INCONCLUSIVE and "patched" in v.reason


def test_non_required_items_do_not_change_the_verdict():
    items = [item(0, "pass"), item(1, "fail", required=False), item(2, "skip", required=False)]
    assert decide(items, OK).name is VerdictName.CERTIFIED


def test_no_required_items_is_never_certified():
    assert decide([item(0, "pass", required=False)], OK).name is VerdictName.INCONCLUSIVE


@settings(max_examples=300, deadline=None)
@given(st.lists(st.tuples(st.sampled_from(list(Status)), st.booleans()), max_size=12), st.booleans())
def test_verdict_properties(spec, verified):
    items = [item(i, s, r) for i, (s, r) in enumerate(spec)]
    v = decide(items, (verified, "x"))
    required = [i for i in items if i.required]
    if v.name is VerdictName.CERTIFIED:
        assert verified and required and all(i.status is Status.PASS for i in required)
    if any(i.status is Status.FAIL for i in required):
        assert v.name is VerdictName.REFUTED
    elif not verified or not required or any(i.status is not Status.PASS for i in required):
        assert v.name is VerdictName.INCONCLUSIVE


def test_exactly_verified_demands_the_boolean_true_and_the_same_system_and_interval():
    good = SimpleNamespace(valid=True, reasons=())
    assert exactly_verified(good, cert(), SYSTEM, RHO)[0] is True
    # a certificate for a wider interval covers the configured one
    assert exactly_verified(good, cert(rho=(Fraction(1, 20), Fraction(5))), SYSTEM, RHO)[0] is True
    for valid in (1, "True", 1.0, None, False):
        assert exactly_verified(SimpleNamespace(valid=valid, reasons=("r",)), cert(), SYSTEM, RHO)[0] is False
    assert exactly_verified(None, cert(), SYSTEM, RHO)[0] is False
    assert exactly_verified(good, None, SYSTEM, RHO)[0] is False
    assert exactly_verified(good, cert(system=SampledSystem("10", "100", "1e-5")), SYSTEM, RHO)[0] is False
    assert exactly_verified(good, cert(rho=(Fraction(1, 10), Fraction(39, 10))), SYSTEM, RHO)[0] is False


def test_item_validation_and_table():
    with pytest.raises(ValueError):
        CheckItem("bad id!", "t", "pass", "d")
    with pytest.raises(ValueError):
        CheckItem("ok", "t", "passed", "d")
    with pytest.raises(ValueError):
        CheckItem("ok", "t", "pass", "")
    table = format_table([item(0, "pass"), item(1, "skip", False)])
    lines = table.splitlines()
    assert lines[0].split()[:2] == ["id", "what"] and "c1" in table and "skip" in table
    assert CheckItem("a", "t", "fail", "d", figure="f.png").as_json() == {
        "id": "a", "title": "t", "status": "fail", "required": False, "detail": "d", "figure": "f.png"}
