"""Adversarial data for the verdict: what may say "certified" / exit 0, and what a certificate file is.

The verdict is the last proof step: ``checklist.decide`` and ``exactly_verified`` (the audit),
``decide.certify_interval`` and ``CertifyResult`` (the engine), ``Verdict.exit_code`` (the CLI
contract), the strict decoder and the canonical hash (what "this certificate" means), and the
supplied-P audit.  The inputs here are the ones a float-trusting or truthiness-trusting
implementation gets wrong: a ``valid`` that is truthy but not ``True``, a certificate whose interval
covers only one end, a solver that returns garbage, a JSON number with more digits than a float,
a P changed in its 30th digit, a supplied P on which every float estimate says "valid".
"""

import hashlib
import json
from fractions import Fraction
from types import SimpleNamespace

import pytest
from _adversarial import ETA, Q_DOWN, Q_UP, rotated, shift, stein_solve

from certify.auditing.checklist import CheckResult, Decision, Status, decide, exactly_verified
from certify.engine import decide as decide_module
from certify.engine.certificate import SCHEMA, Certificate, decode, loads
from certify.engine.decide import CertifyResult, certify_interval
from certify.engine.exact import check_matrix
from certify.engine.supplied import audit_matrix, matches_printed, paper_certificate
from certify.engine.system import SampledSystem
from certify.errors import CertificateFormatError, ExitCode
from certify.verdict import Verdict

F = Fraction
PAPER = SampledSystem.paper()
RHO = (F(1, 10), F(4))
VERIFIED = (True, "exact rational verification passed")


def _items(*statuses, required=True):
    return [CheckResult(f"c{i}", f"check {i}", s, "why", required=required) for i, s in enumerate(statuses)]


# --- exit codes ------------------------------------------------------------------------------------
def test_exit_codes_are_the_documented_numbers_for_every_verdict():
    assert {v: int(v.exit_code) for v in Verdict} == {Verdict.CERTIFIED: 0, Verdict.REFUTED: 1, Verdict.INCONCLUSIVE: 3}
    assert Verdict.CERTIFIED.exit_code is ExitCode.CERTIFIED and Verdict.REFUTED.exit_code is ExitCode.REFUTED
    assert Verdict.INCONCLUSIVE.exit_code is ExitCode.INCONCLUSIVE
    assert str(Verdict.CERTIFIED) == "certified" and Verdict("refuted") is Verdict.REFUTED
    for verdict in Verdict:
        assert Decision(verdict, "r").exit_code is verdict.exit_code and str(Decision(verdict, "r")) == verdict.value


# --- checklist.decide: only the boolean True from an exact check certifies ---------------------------
@pytest.mark.parametrize("truthy", [1, 1.0, "True", "yes", [True], Fraction(1)])
def test_decide_does_not_accept_a_truthy_non_boolean_verification(truthy):
    v = decide(_items("pass", "pass"), (truthy, "claims to be verified"))
    assert (
        v.verdict is Verdict.INCONCLUSIVE
        and v.exit_code == ExitCode.INCONCLUSIVE
        and v.reason == "claims to be verified"
    )


def test_decide_reasons_name_the_items_and_the_order_of_precedence():
    v = decide(_items("pass", "fail", "inconclusive", "fail"), VERIFIED)
    assert v.verdict is Verdict.REFUTED and v.reason == "required check(s) failed: c1, c3"
    v = decide(_items("pass", "inconclusive", "skip"), VERIFIED)
    assert v.verdict is Verdict.INCONCLUSIVE
    assert v.reason == "required check(s) not passed: c1 (inconclusive), c2 (skip)"
    v = decide(_items("pass", required=False), VERIFIED)
    assert v.verdict is Verdict.INCONCLUSIVE and v.reason == "no required checks"
    v = decide(_items("pass", "pass", "pass"), VERIFIED)
    assert (
        v.verdict is Verdict.CERTIFIED and v.reason == "all 3 required checks pass; exact rational verification passed"
    )
    # a failed required item refutes even without any verification
    assert decide(_items("fail"), (False, "none")).verdict is Verdict.REFUTED
    # a warning is never required and never changes the verdict
    items = _items("pass") + [CheckResult("w", "t", "warn", "found something", required=False)]
    assert decide(items, VERIFIED).verdict is Verdict.CERTIFIED
    with pytest.raises(ValueError):
        CheckResult("w", "t", Status.WARN, "d", required=True)


def test_exactly_verified_needs_both_ends_covered_and_names_why():
    good = SimpleNamespace(valid=True, reasons=())
    cert = SimpleNamespace(system=PAPER, rho=RHO)
    assert exactly_verified(good, cert, PAPER, RHO) == (True, "exact rational verification passed")
    # a certificate for [0.2, 4] does not cover [0.1, 4]: its lower end is inside the configured interval
    for rho in ((F(1, 5), F(4)), (F(1, 10), F(39, 10)), (F(1, 5), F(39, 10))):
        ok, why = exactly_verified(good, SimpleNamespace(system=PAPER, rho=rho), PAPER, RHO)
        assert ok is False and why == "the verified certificate does not cover the configured interval"
    ok, why = exactly_verified(good, SimpleNamespace(system=SampledSystem("10", "100", "1e-5"), rho=RHO), PAPER, RHO)
    assert ok is False and why == "the verified certificate is for a different system"
    ok, why = exactly_verified(SimpleNamespace(valid=False, reasons=("P is not symmetric", "x")), cert, PAPER, RHO)
    assert ok is False and why == "exact verification failed: P is not symmetric; x"
    ok, why = exactly_verified(SimpleNamespace(valid=1, reasons=()), cert, PAPER, RHO)
    assert ok is False and why == "exact verification failed: exact check did not return valid"
    assert exactly_verified(None, cert, PAPER, RHO) == (False, "no exactly verified certificate")
    assert exactly_verified(good, None, PAPER, RHO) == (False, "no exactly verified certificate")


# --- the engine's decision ------------------------------------------------------------------------------
def test_certify_interval_certifies_only_through_the_exact_check(monkeypatch):
    result = certify_interval(PAPER, "0.1", "4")
    assert result.verdict is Verdict.CERTIFIED and result.verification.valid is True
    assert check_matrix(PAPER, result.rho, result.certificate.P).valid  # re-checked here, not trusted
    assert result.rho == RHO and result.certificate.rho == RHO and result.reason == ""
    assert repr(result).startswith("<CertifyResult certified on [0.1, 4]: lambda_min(P) >= ")
    # the fast path: the direct solve's candidate passed, no retry ran; its status and attempt are recorded
    assert result.attempts == (("direct", "optimal"),) and result.attempt == "direct" and result.status == "optimal"
    assert result.certificate.meta["status"] == "optimal" and result.certificate.meta["attempt"] == "direct"
    # a solver whose P is garbage: the exact check fails, the verdict is inconclusive, no certificate
    eye = ((F(1), F(0), F(0)), (F(0), F(1), F(0)), (F(0), F(0), F(1)))
    monkeypatch.setattr(decide_module.lmi, "candidate_certificate", lambda system, sol: Certificate(system, RHO, eye))
    result = certify_interval(PAPER, "0.1", "4")
    assert result.verdict is Verdict.INCONCLUSIVE and result.certificate is None
    assert result.verification is not None and result.verification.valid is False
    assert result.reason.startswith("exact check failed (normalised margin ")
    assert "not positive definite at rho = 1/10" in result.reason
    # every attempt was tried and refused; the first (direct) candidate is the one reported
    assert [a for a, _ in result.attempts] == ["direct", "rescaled", "cvxpy"] and result.attempt == "direct"
    assert result.lmi.attempt == "direct" and result.status == result.lmi.status == result.attempts[0][1]


def test_certify_interval_refutes_either_frozen_unstable_end_and_reports_solver_trouble(monkeypatch):
    for lo, hi, bad in (("0.1", "101", "101"), ("101", "102", "101")):
        result = certify_interval(PAPER, lo, hi)
        assert result.verdict is Verdict.REFUTED and result.refutation == {"kind": "frozen", "rho": bad}
        assert result.certificate is None and result.verification is None
    # refute=False skips the frozen test; the LMI then has no solution past the frozen limit: inconclusive
    result = certify_interval(PAPER, "0.1", "101", refute=False)
    assert result.verdict is Verdict.INCONCLUSIVE and result.certificate is None

    class NoCandidate:
        ok, status, margin = False, "infeasible", float("nan")

    # every attempt of the retry loop returns nothing finite: inconclusive, and every attempt was tried
    monkeypatch.setattr(decide_module.lmi, "solve_attempt", lambda *a, **k: NoCandidate())
    result = certify_interval(PAPER, "0.1", "4")
    assert result.verdict is Verdict.INCONCLUSIVE and result.reason == "solver returned no candidate (infeasible)"
    assert result.attempts == (("direct", "infeasible"), ("rescaled", "infeasible"), ("cvxpy", "infeasible"))
    assert result.status == "infeasible" and result.attempt == ""  # a solution without an attempt name: ""


def test_a_certified_result_cannot_be_built_without_a_valid_verification():
    invalid = check_matrix(PAPER, RHO, ((F(1), 0, 0), (0, F(1), 0), (0, 0, F(1))))
    for verification in (None, invalid):
        with pytest.raises(ValueError, match="exactly valid verification"):
            CertifyResult(Verdict.CERTIFIED, RHO, None, verification, None)
    with pytest.raises(ValueError):
        CertifyResult("certified", RHO, None, None, None)  # the string form is the same verdict
    r = CertifyResult("inconclusive", RHO, None, invalid, None, reason="why")
    assert r.verdict is Verdict.INCONCLUSIVE and repr(r) == "<CertifyResult inconclusive on [0.1, 4]: why>"


# --- the certificate file: what is hashed, what is read -----------------------------------------------
SMALL = {
    "schema": SCHEMA,
    "system": {"k1": "10", "k2": "100", "Tc": "1e-4"},
    "rho": ["0.1", "4"],
    "P": [["3", "1/7", "0"], ["1/7", "2", "0"], ["0", "0", "1"]],
}


def test_canonical_json_and_hash_are_pinned_and_cover_every_entry_of_P():
    cert = Certificate.from_json(SMALL)
    expected = (
        '{"P":[["3","1/7","0"],["1/7","2","0"],["0","0","1"]],"rho":["1/10","4"],'
        '"schema":"certify.certificate/1","system":{"Tc":"1/10000","k1":"10","k2":"100"}}'
    )
    assert cert.canonical_json() == expected
    assert cert.sha256() == hashlib.sha256(expected.encode("utf-8")).hexdigest()
    # any change of any P entry, however small, changes the hash (symmetric pairs changed together)
    for i, j in ((0, 0), (0, 1), (1, 1), (0, 2), (1, 2), (2, 2)):
        P = [list(row) for row in cert.P]
        P[i][j] += F(1, 10**30)
        P[j][i] = P[i][j]
        assert Certificate(cert.system, cert.rho, P).sha256() != cert.sha256()
    assert Certificate(SampledSystem("10", "100", "1e-5"), cert.rho, cert.P).sha256() != cert.sha256()
    assert Certificate(cert.system, (F(1, 10), F(4) + F(1, 10**30)), cert.P).sha256() != cert.sha256()


def test_bare_json_numbers_beyond_float_precision_are_read_exactly():
    # 0.1000000000000000000001 is the float 0.1 after a float round trip; read exactly it is not 1/10
    text = json.dumps(SMALL).replace('"1/7"', "0.1000000000000000000001")
    cert = loads(text)
    assert cert.P[0][1] == F("0.1000000000000000000001") != F(1, 10)
    assert loads(text.replace("0.1000000000000000000001", "0.1")).sha256() != cert.sha256()
    assert decode('{"a": 1e-4}') == {"a": F(1, 10000)}


@pytest.mark.parametrize(
    "text, fragment",
    [
        ('{"schema": "certify.certificate/1", "schema": "x"}', "duplicate key"),
        ('{"a": NaN}', "NaN"),
        ('{"a": Infinity}', "Infinity"),
        ('{"a": -Infinity}', "-Infinity"),
        ('{"a": ', "not valid JSON"),
    ],
)
def test_strict_decoding_refuses_what_a_lenient_reader_would_guess(text, fragment):
    with pytest.raises(CertificateFormatError, match=fragment):
        decode(text)


def test_kinds_dispatch_on_the_schema_and_check_exactly(tmp_path):
    from certify.engine import kinds  # imported here: it imports every kind's module

    paper = paper_certificate()
    path = tmp_path / "c.json"
    paper.dump(path)
    kind, cert = kinds.read(path)
    assert kind.schema == SCHEMA and cert == paper and kinds.kind_of(cert) is kind
    assert kinds.check(cert).valid is True
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps({**SMALL, "schema": "certify.certificate/9"}))
    with pytest.raises(CertificateFormatError, match="unknown schema"):
        kinds.read(bad)
    # an edited file: the stored hash no longer matches; the verdict is the exact check of the content
    doc = json.loads(path.read_text())
    doc["P"][2][2] = str(F(doc["P"][2][2]) + 10**5)  # breaks an endpoint LMI
    path.write_text(json.dumps(doc))
    kind, edited = kinds.read(path)
    assert edited.sha256_matches is False and kinds.check(edited).valid is False


# --- the supplied-P audit ----------------------------------------------------------------------------------
THIN = (F(1), F(1) + F(1, 10**30))


def test_supplied_P_audit_takes_its_verdict_from_the_exact_check_not_the_float_numbers():
    # the Stein construction of test_adversarial_verify: floats say valid / invalid, the exact check says otherwise
    for Q, shifted, exact_valid in ((Q_UP, ETA, False), (Q_DOWN, -ETA, True)):
        P = stein_solve(PAPER.A_exact(THIN[1]), shift(rotated(Q, (0, 2, 5)), shifted))
        audit = audit_matrix(PAPER, THIN, P)
        float_valid = audit.lambda_min_P > 0 and all(m > 0 for m in audit.endpoint_min_eigs)
        assert float_valid is not exact_valid  # premise: the printed float numbers say the opposite
        assert audit.valid is exact_valid and audit.verification.valid is exact_valid
        assert audit.rho == THIN and audit.to_json()["valid"] is exact_valid
        assert audit.rounding_sensitivity is None  # none asked for


def test_matches_printed_rounds_half_even_at_the_printed_precision():
    assert matches_printed(200.8249, "200.82") and not matches_printed(200.8251, "200.82")
    assert matches_printed(200.825, "200.82")  # exactly half: half-even keeps the even digit
    assert matches_printed(352149.99, "3.5215e5") and not matches_printed(352150.0 + 100, "3.5215e5")
    assert matches_printed(0.99983295, "0.99983295") and not matches_printed(0.99983296, "0.99983295")


def test_every_engine_result_carries_its_interval_and_solver_record(monkeypatch):
    refuted = certify_interval(PAPER, "0.1", "101")
    assert refuted.rho == (F(1, 10), F(101)) and refuted.lmi is None
    assert refuted.attempts == () and refuted.attempt == "" and refuted.status == ""  # nothing was solved
    certified = certify_interval(PAPER, "0.1", "4")
    assert certified.lmi is not None and certified.lmi.ok and certified.lmi.rho == (F(1, 10), F(4))
    eye = ((F(1), F(0), F(0)), (F(0), F(1), F(0)), (F(0), F(0), F(1)))
    monkeypatch.setattr(decide_module.lmi, "candidate_certificate", lambda system, sol: Certificate(system, RHO, eye))
    failed = certify_interval(PAPER, "0.1", "4")
    assert failed.rho == RHO and failed.lmi is not None
    assert failed.reason == (
        f"exact check failed (normalised margin {failed.lmi.margin:.3g}): " + "; ".join(failed.verification.reasons)
    )
    with pytest.raises(Exception, match="^rho interval must satisfy lower < upper"):
        certify_interval(PAPER, "4", "0.1")

    class NoCandidate:
        ok, status, margin = False, "infeasible", float("nan")

    sol = NoCandidate()
    monkeypatch.setattr(decide_module.lmi, "solve_attempt", lambda *a, **k: sol)
    none = certify_interval(PAPER, "0.1", "4")
    assert none.rho == RHO and none.lmi is sol


def test_result_texts_pinned():
    certified = certify_interval(PAPER, "0.1", "4")
    from certify.numbers import format_lower_bound

    lam = format_lower_bound(certified.verification.lambda_min_P_lower, 6)
    assert repr(certified) == f"<CertifyResult certified on [0.1, 4]: lambda_min(P) >= {lam}>"
    assert certified._repr_markdown_() == f"**CertifyResult** certified on [0.1, 4]: lambda_min(P) >= {lam}"
    assert repr(CertifyResult("refuted", RHO, None, None, None)) == "<CertifyResult refuted on [0.1, 4]>"


def test_check_ids_accept_every_documented_separator():
    for ident in ("a-b", "a.b", "a_b", "report.model-card_1"):
        assert CheckResult(ident, "t", "pass", "d").id == ident
    for bad in ("a b", "a/b", "", "a:b"):
        with pytest.raises(ValueError):
            CheckResult(bad, "t", "pass", "d")


def test_certificate_files_name_themselves_in_errors(tmp_path):
    from certify.engine.certificate import load

    bad = tmp_path / "bad.json"
    bad.write_text("{", encoding="utf-8")
    with pytest.raises(CertificateFormatError, match="^" + str(bad).replace("\\", "\\\\") + " is not valid JSON"):
        load(bad)
    with pytest.raises(CertificateFormatError, match="^" + str(bad).replace("\\", "\\\\") + " is not valid JSON"):
        Certificate.load(bad)
    with pytest.raises(CertificateFormatError, match="^certificate is not valid JSON"):
        loads("{")
    with pytest.raises(CertificateFormatError, match="^x.json is not valid JSON"):
        loads("{", "x.json")
    good = tmp_path / "good.json"
    paper_certificate().dump(good)
    assert Certificate.load(good) == paper_certificate() == load(good)


def test_supplied_audit_errors_and_its_sensitivity_switch():
    eye = ((F(1, 2), 0, 0), (0, F(1, 2), 0), (0, 0, F(1, 2)))  # lambda_min 1/2: sensitivity is reported (0 < 1/2)
    audit = audit_matrix(PAPER, RHO, eye, rounding=F(1))
    assert audit.rounding_sensitivity is not None and not audit.valid
    singular = ((F(0), 0, 0), (0, F(1), 0), (0, 0, F(1)))  # lambda_min exactly 0: no sensitivity
    assert audit_matrix(PAPER, RHO, singular, rounding=F(1)).rounding_sensitivity is None
    with pytest.raises(Exception, match="^rho interval must satisfy lower < upper"):
        audit_matrix(PAPER, ("4", "0.1"), eye)


def test_json_documents_of_proofs_pinned():
    ver = check_matrix(PAPER, RHO, paper_certificate().P)
    doc = ver.to_json()
    assert set(doc) == {
        "valid",
        "reasons",
        "lambda_min_P",
        "endpoint_margins",
        "gamma",
        "lambda_min_P_lower",
        "endpoint_margin_lower",
        "gamma_upper",
        "gamma_squared_upper",
        "seconds",
    }
    assert [F(x) for x in doc["endpoint_margin_lower"]] == list(ver.endpoint_margin_lower)
    assert doc["seconds"] == ver.seconds and 0 <= ver.seconds < 60
    cert = Certificate.from_json(SMALL)
    out = cert.to_json()
    assert out["sha256"] == cert.sha256() and out["sha256_covers"].startswith("canonical JSON")
    assert set(out) == {"schema", "system", "rho", "P", "sha256", "sha256_covers"}
    # estimates beyond the float range are null in JSON (JSON has no infinity)
    huge = check_matrix(PAPER, RHO, tuple(tuple(x * F(10) ** 320 for x in row) for row in paper_certificate().P))
    assert huge.to_json()["lambda_min_P"] is None and huge.valid


def test_reading_refuses_unknown_fields_and_keeps_the_stored_hash():
    with pytest.raises(CertificateFormatError, match="unknown field 'extra' in a certify.certificate/1 file"):
        loads(json.dumps({**SMALL, "sha256": "abc", "extra": 1, "provenance": {}}))
    cert = loads(json.dumps({**SMALL, "sha256": "abc", "provenance": {}}))
    assert cert.stored_sha256 == "abc" and cert.sha256_matches is False
    assert loads(json.dumps({**SMALL, "sha256": Certificate.from_json(SMALL).sha256()})).sha256_matches is True
    assert loads(json.dumps(SMALL)).sha256_matches is None
    for bad, fragment in (
        ({**SMALL, "rho": ["0.1", "4", "5"]}, "rho must be a list"),
        ({**SMALL, "sha256": 5}, "sha256"),
        (
            {**SMALL, "P": [["1", "2", "3"], ["2", "1", "0"], ["3", "0", "1"], ["0", "0", "0"]]},
            "3x3 matrix, found 4 rows",
        ),
        ({**SMALL, "P": "I"}, "found str rows"),
        ({**SMALL, "P": [["1", "0", "0"], "row", ["0", "0", "1"]]}, "row 1 has str"),
        ({**SMALL, "P": [["1", "0", "0"], ["0", "1", "0"], ["0", "0"]]}, "row 2 has 2 entries"),
        ({**SMALL, "P": [["1", "0", "1"], ["0", "1", "0"], ["0", "0", "1"]]}, r"P\[0\]\[2\] = 1 but P\[2\]\[0\] = 0"),
        ({**SMALL, "P": [["1", "0", "0"], ["0", "1", "2"], ["0", "0", "1"]]}, r"P\[1\]\[2\] = 2 but P\[2\]\[1\] = 0"),
        ({**SMALL, "rho": [True, "4"]}, r"rho\[0\] must be an exact rational"),
        ({**SMALL, "rho": ["0.1", None]}, r"rho\[1\] must be an exact rational"),
    ):
        with pytest.raises(CertificateFormatError, match=fragment):
            Certificate.from_json(bad)
    with pytest.raises(CertificateFormatError, match="^rho must be a pair"):
        Certificate(PAPER, (F(1),), ((F(1), 0, 0), (0, F(1), 0), (0, 0, F(1))))
    with pytest.raises(CertificateFormatError, match="^rho interval must satisfy lower < upper"):
        Certificate(PAPER, (F(4), F(1)), ((F(1), 0, 0), (0, F(1), 0), (0, 0, F(1))))
    c = Certificate(PAPER, [F(1, 10), F(4)], ((F(1), 0, 0), (0, F(1), 0), (0, 0, F(1))), meta={"a": 1})
    assert c.rho == RHO and type(c.rho) is tuple and c.meta == {"a": 1}
    with pytest.raises(CertificateFormatError, match="must be finite"):
        Certificate.from_json({**SMALL, "P": [[float("inf"), "0", "0"], ["0", "1", "0"], ["0", "0", "1"]]})
