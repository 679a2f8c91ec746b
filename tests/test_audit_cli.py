"""``certify audit``: exit codes, stdout discipline, bad input, and soundness of the verdict.

The soundness tests patch the engine (exact verifier failing, a solver
returning garbage, an engine that *claims* "certified") and check that the
audit never says certified then.
"""

import json
import re
from fractions import Fraction
from types import SimpleNamespace

import numpy as np
import pytest

from certify.cli.app import main
from certify.errors import ExitCode


def run(argv, capsys):
    code = main(["audit", *argv])
    out = capsys.readouterr()
    return code, out.out, out.err


# --------------------------------------------------------------------------- bad input: no engine needed
BAD = [
    (["--Tc", "0"], "--Tc must be > 0"),
    (["--Tc=-1e-4"], "--Tc must be > 0"),  # a negative value needs the = form for argparse
    (["--k1", "nan"], "--k1"),
    (["--k2", "inf"], "--k2"),
    (["--rho", "4", "0.1"], "--rho must satisfy LO < HI"),
    (["--rho", "0", "4"], "--rho LO must be > 0"),
    (["--rho", "1", "1"], "--rho must satisfy LO < HI"),
]


@pytest.mark.parametrize("argv, words", BAD)
def test_bad_flags_exit_2_with_one_line_and_write_nothing(argv, words, capsys, tmp_path):
    out = tmp_path / "report"
    code, stdout, stderr = run([*argv, "--out", str(out)], capsys)
    assert code == ExitCode.BAD_INPUT
    assert words in stderr and len(stderr.strip().splitlines()) == 1 and stdout == ""
    assert not out.exists()


@pytest.mark.parametrize(
    "text, words",
    [
        ("[system\n", "malformed TOML"),
        (
            '[system]\nk1 = "10"\nk2 = "100"\nTc = "1e-4"\nfoo = 1\n[certificate]\nrho = ["0.1", "4"]\n',
            "system.foo: unknown key",
        ),
        ('[system]\nk1 = "10"\nk2 = "100"\nTc = 0\n[certificate]\nrho = ["0.1", "4"]\n', "system.Tc must be > 0"),
        ('[system]\nk1 = "10"\nk2 = "x"\nTc = "1e-4"\n[certificate]\nrho = ["0.1", "4"]\n', "system.k2"),
        ('[system]\nk1 = "10"\nk2 = "100"\nTc = "1e-4"\n[certificate]\nrho = ["4", "0.1"]\n', "rho_L < rho_U"),
        ('[system]\nk1 = "10"\nk2 = "100"\nTc = nan\n[certificate]\nrho = ["0.1", "4"]\n', "system.Tc must be finite"),
    ],
)
def test_bad_config_files_exit_2(text, words, capsys, tmp_path):
    cfg = tmp_path / "a.toml"
    cfg.write_text(text)
    out = tmp_path / "report"
    code, stdout, stderr = run([str(cfg), "--out", str(out)], capsys)
    assert code == ExitCode.BAD_INPUT and words in stderr and len(stderr.strip().splitlines()) == 1
    assert not out.exists() and stdout == ""


def test_unwritable_out_exits_2(capsys, tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("x")
    for target in (blocker, blocker / "sub"):
        code, stdout, stderr = run(["--out", str(target)], capsys)
        assert code == ExitCode.BAD_INPUT and "--out" in stderr and len(stderr.strip().splitlines()) == 1
    assert blocker.read_text() == "x"


# --------------------------------------------------------------------------- with the engine
@pytest.fixture(scope="module")
def paper_json():
    import contextlib
    import io

    buf, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(buf), contextlib.redirect_stderr(err):
        code = main(["audit", "--json"])
    return code, buf.getvalue(), err.getvalue()


def test_paper_audit_json_is_one_document_and_certified(paper_json):
    code, stdout, _ = paper_json
    doc = json.loads(stdout)  # exactly one JSON document, nothing else on stdout
    assert code == ExitCode.CERTIFIED and doc["verdict"] == "certified"
    assert {"id", "status", "detail"} <= set(doc["checks"][0])
    ids = {c["id"] for c in doc["checks"]}
    assert {
        "derivations",
        "lmi",
        "exact",
        "margins",
        "gamma",
        "iss",
        "frozen",
        "switching",
        "max-interval",
        "observer",
        "coverage",
        "report.certificate_interval",
        "report.empirical_fraction",
    } <= ids
    status = {c["id"]: c["status"] for c in doc["checks"]}
    assert status["coverage"] == "skip"  # no trained student in the paper config
    # the observer's typed Jury grid is asserted in tests/test_api.py; here: an informative item, not required
    assert not {c["id"]: c for c in doc["checks"]}["observer"]["required"]
    from certify.engine.certificate import Certificate
    from certify.engine.exact import verify

    cert = Certificate.from_json(doc["certificate"])  # the schema `certify verify` reads
    assert cert.sha256() == doc["certificate"]["sha256"]
    assert verify(cert).valid is True
    assert cert.rho == (Fraction(1, 10), Fraction(4))
    assert doc["certificate"]["provenance"]["libraries"]["cvxpy"]


def test_paper_audit_table_on_stdout_logs_on_stderr(capsys):
    code, stdout, stderr = run([], capsys)
    assert code == ExitCode.CERTIFIED
    assert stdout.splitlines()[0].split()[0] == "id" and "verdict: certified" in stdout
    assert "certify audit:" in stderr and "certify audit:" not in stdout


# --------------------------------------------------------------------------- soundness under a patched engine
@pytest.fixture(scope="module")
def interval_only(tmp_path_factory) -> str:
    """The paper's audit config without its [plant] table: the checklist of the interval certificate only.

    The soundness tests below patch the interval engine (its exact verifier, its solver, its decision) and assert
    the audit's verdict and exact item; without [plant] the audit does not also solve the deployed loop's
    regional SDPs (1.4 s each run), whose own soundness tests are tests/test_region_*.py and
    tests/test_convex_region.py."""
    from importlib import resources

    embedded = resources.files("certify.audits")
    text = embedded.joinpath("paper.toml").read_text()
    without = re.sub(r"(?ms)^\[plant\]\n.*?(?=^\[)", "", text)
    assert "[plant]" in text and "[plant]" not in without and "[student]" in without
    folder = tmp_path_factory.mktemp("interval_only")
    (folder / "paper_P.json").write_text(embedded.joinpath("paper_P.json").read_text())  # the config's P file
    (folder / "paper.toml").write_text(without)
    return str(folder / "paper.toml")


def test_the_interval_only_config_is_the_paper_audit_without_the_deployed_loop(interval_only, capsys):
    code, stdout, _ = run([interval_only, "--json"], capsys)
    doc = json.loads(stdout)
    status = {c["id"]: c["status"] for c in doc["checks"]}
    assert code == ExitCode.CERTIFIED and doc["verdict"] == "certified"
    assert status["exact"] == status["supplied-P"] == status["frozen"] == status["switching"] == "pass"
    # the deployed loop's items are skipped (not declared), every other item runs as in the paper audit
    assert {status[i] for i in ("assumption.rho", "assumption.saturation", "assumption.regimes", "rate")} == {"skip"}


def test_failing_exact_verifier_means_not_certified(monkeypatch, capsys, interval_only):
    import certify.engine.exact

    real = certify.engine.exact.verify

    def failing(cert):
        r = real(cert)
        return SimpleNamespace(**{**r.__dict__, "valid": False, "reasons": ("patched to fail",)})

    monkeypatch.setattr(certify.engine.exact, "verify", failing)
    code, stdout, _ = run([interval_only, "--json"], capsys)
    doc = json.loads(stdout)
    assert doc["verdict"] != "certified" and code != ExitCode.CERTIFIED


def test_garbage_solver_cannot_certify(monkeypatch, capsys, interval_only):
    import certify.engine.lmi as lmi

    def garbage(system, lo, hi, contraction=0.0):
        rng = np.random.default_rng(0)
        X = rng.normal(size=(3, 3))
        P = X @ X.T + np.diag([1e-3, 5.0, -7.0])  # indefinite junk, reported as optimal with a big margin
        return lmi.LmiSolution(
            P, P, 1.0, "optimal", "CLARABEL", 0.0, (Fraction(lo), Fraction(hi)), solution_present=True
        )

    monkeypatch.setattr(lmi, "solve_endpoint_lmi", garbage)
    monkeypatch.setattr(lmi, "solve_attempt", lambda name, *args: garbage(*args))  # every retry is garbage too
    code, stdout, _ = run([interval_only, "--json"], capsys)
    doc = json.loads(stdout)
    assert doc["verdict"] != "certified" and code != ExitCode.CERTIFIED
    assert {c["id"]: c["status"] for c in doc["checks"]}["exact"] != "pass"


def test_an_engine_that_claims_certified_with_a_wrong_P_is_not_believed(monkeypatch, capsys, interval_only):
    import certify.engine.decide as decide
    from certify.engine.certificate import Certificate

    def liar(system, lo, hi, refute=True):
        one = Fraction(1)
        P = ((one, 0, 0), (0, one, 0), (0, 0, one))  # identity: fails the endpoint LMI for the paper system
        cert = Certificate(system=system, rho=(Fraction(lo), Fraction(hi)), P=P)
        fake_ok = SimpleNamespace(valid=True, reasons=())
        return SimpleNamespace(verdict="certified", certificate=cert, verification=fake_ok, lmi=None, reason="")

    monkeypatch.setattr(decide, "certify_interval", liar)
    code, stdout, _ = run([interval_only, "--json"], capsys)
    doc = json.loads(stdout)
    assert doc["verdict"] != "certified" and code != ExitCode.CERTIFIED


def test_interval_beyond_the_frozen_limit_is_refuted(capsys, interval_only):
    code, stdout, _ = run([interval_only, "--rho", "0.1", "200", "--json"], capsys)
    doc = json.loads(stdout)
    status = {c["id"]: c["status"] for c in doc["checks"]}
    assert code == ExitCode.REFUTED and doc["verdict"] == "refuted" and status["frozen"] == "fail"


def test_exit_code_is_the_verdicts(capsys, interval_only):
    # [0.1, 100] is frozen stable (limit ~100.9) but far beyond a common quadratic P
    code, stdout, _ = run([interval_only, "--rho", "0.1", "100", "--json"], capsys)
    doc = json.loads(stdout)
    assert doc["verdict"] != "certified"
    assert code == {"refuted": ExitCode.REFUTED, "inconclusive": ExitCode.INCONCLUSIVE}[doc["verdict"]]


def test_missing_student_model_is_bad_input_before_any_work(capsys, tmp_path):
    cfg = tmp_path / "a.toml"
    cfg.write_text(
        '[system]\nk1 = "10"\nk2 = "100"\nTc = "1e-4"\n[certificate]\nrho = ["0.1", "4"]\n[student]\nmodel = "nope"\n'
    )
    code, stdout, stderr = run([str(cfg), "--out", str(tmp_path / "r")], capsys)
    assert code == ExitCode.BAD_INPUT and "student.model" in stderr and len(stderr.strip().splitlines()) == 1
    assert not (tmp_path / "r").exists()


@pytest.mark.parametrize("fraction, status", [(0.999312, "pass"), (0.5, "warn")])
def test_coverage_item_uses_the_measured_fraction(fraction, status, monkeypatch, capsys, tmp_path):
    import certify.learn.coverage as coverage

    calls = []

    def fake(model_dir, dataset=None, rho=None, **kw):
        calls.append((model_dir, dataset, rho))
        return SimpleNamespace(coverage=fraction, n_valid=1000, leaving=({"trajectory": 3},), source="fake")

    monkeypatch.setattr(coverage, "measure_coverage", fake)
    monkeypatch.setattr("certify.auditing.context.load_model", lambda folder: None)  # the folder is a stand-in
    (tmp_path / "model").mkdir()
    cfg = tmp_path / "a.toml"
    cfg.write_text(
        '[system]\nk1 = "10"\nk2 = "100"\nTc = "1e-4"\n[certificate]\nrho = ["0.1", "4"]\n[student]\nmodel = "model"\n'
    )
    code, stdout, _ = run([str(cfg), "--json"], capsys)
    doc = json.loads(stdout)
    checks = {c["id"]: c for c in doc["checks"]}
    assert calls == [(str(tmp_path / "model"), None, (Fraction(1, 10), Fraction(4)))]
    assert checks["coverage"]["status"] == status and f"{100 * fraction:.4f}%" in checks["coverage"]["detail"]
    # coverage is evidence, not a required item: the verdict still comes from the exact certificate
    assert doc["verdict"] == "certified" and code == ExitCode.CERTIFIED
    measured = checks["report.empirical_fraction"]
    assert measured["status"] == "pass" and measured["detail"].startswith("measured:")  # answered even when low


def test_supplied_P_is_checked_exactly(capsys, tmp_path):
    from importlib import resources

    paper_P = json.loads((resources.files("certify.audits") / "paper_P.json").read_text())
    tampered = json.loads(json.dumps(paper_P))
    tampered["P"][1][1] = "14.0e6"  # w-w entry lowered: P - A^T P A is no longer > 0 at an endpoint
    (tmp_path / "bad_P.json").write_text(json.dumps(tampered))
    (tmp_path / "good_P.json").write_text(json.dumps(paper_P))
    (tmp_path / "broken_P.json").write_text('{"schema": "certify.certificate/1"}')
    base = '[system]\nk1 = "10"\nk2 = "100"\nTc = "1e-4"\n[certificate]\nrho = ["0.1", "4"]\n'
    statuses = {}
    for name in ("good_P.json", "bad_P.json"):
        cfg = tmp_path / f"{name}.toml"
        cfg.write_text(base + f'P = "{name}"\n')
        code, stdout, _ = run([str(cfg), "--json"], capsys)
        doc = json.loads(stdout)
        statuses[name] = {c["id"]: c for c in doc["checks"]}["supplied-P"]
        assert doc["verdict"] == "certified"  # the verdict rests on the audit's own exactly verified P
    assert statuses["good_P.json"]["status"] == "pass"
    assert statuses["bad_P.json"]["status"] == "warn"  # informative: a problem found, not a failed proof
    cfg = tmp_path / "broken.toml"
    cfg.write_text(base + 'P = "broken_P.json"\n')
    code, stdout, stderr = run([str(cfg)], capsys)
    assert code == ExitCode.BAD_INPUT and "missing field" in stderr and len(stderr.strip().splitlines()) == 1


@pytest.mark.slow  # slow: a whole audit of gains 1e-9 (about 8 s); the root ordering is unit-tested in test_adversarial_frozen
def test_gains_whose_jury_roots_are_closer_than_a_float_give_a_verdict_not_a_traceback(capsys):
    # k1 = k2 = Tc = 1e-9: the Jury conditions have roots at 10^18 and 10^18 + 1; sorted by float, the frozen
    # interval raised a sympy TypeError: `certify interval` exited 101 and the audit printed the traceback
    gains = ["--k1", "1e-9", "--k2", "1e-9", "--Tc", "1e-9", "--rho", "0.1", "4"]
    for command in ("interval", "audit"):
        code = main([command, *gains, "--budget", "5"])
        err = capsys.readouterr().err
        assert code in (ExitCode.CERTIFIED, ExitCode.REFUTED, ExitCode.INCONCLUSIVE), (command, code, err[-1500:])
        assert "Traceback" not in err and "internal error" not in err, (command, err[-1500:])
