"""certify region and the deployed-loop items of the audit: the declared domain, exit codes, bad domain input."""

import json
import subprocess
import sys
from fractions import Fraction

import pytest
from cli_runner import run_in_process

from certify.auditing.checklist import Status
from certify.auditing.config import load_audit_config
from certify.auditing.run import run_audit
from certify.cli.app import main
from certify.engine import kinds

BASE = '[system]\nk1 = "10"\nk2 = "100"\nTc = "1e-4"\n[certificate]\nrho = ["0.1", "4"]\n[actuator]\nu_max = "12000"\n'


def _config(tmp_path, extra: str):
    path = tmp_path / "c.toml"
    path.write_text(BASE + extra)
    return path


def test_paper_config_declares_the_deployed_loop():
    cfg = load_audit_config()
    assert cfg.plant.a_range == (Fraction(1, 10), Fraction(9, 10)) and cfg.plant.d_range == (0, 8)
    assert cfg.student.clip == (Fraction(1, 2), 12) and cfg.u_max == 12000 and not cfg.require_deployment


def test_the_audit_proves_rho_coverage_of_the_papers_clip_by_construction(paper_audit):
    result = paper_audit  # run_audit of the paper's config, through certify.audit() (tests/conftest.py)
    rho = result.item("assumption.rho")
    # the box [0.05, 10.8] has no quadratic certificate but a degree-6 polynomial one: coverage by construction
    assert (
        rho.status is Status.PASS and "sos6" in rho.detail and rho.data["rho_box"] == (Fraction(1, 20), Fraction(54, 5))
    )
    # the ellipsoid needs a quadratic box; the unit ball of a convex norm does not: (2) and (3) for the given clip
    saturation, regimes = result.item("assumption.saturation"), result.item("assumption.regimes")
    assert saturation.status is Status.PASS and "certify.convex-region/1" in saturation.detail
    assert saturation.data["clip"] == (Fraction(1, 2), 12)
    assert regimes.status is Status.PASS and "keep xi in B" in regimes.detail
    assert result.deployment == "deployed loop: certified on the declared domain"
    assert result.verdict.value == "certified"  # Theorem 1's verdict, apart from the deployed loop's


def test_require_deployment_makes_the_assumptions_required(tmp_path):
    path = _config(
        tmp_path,
        '[plant]\na_range = ["0.1", "0.9"]\nd_range = ["0", "8"]\n[student]\nclip = ["1.111112", "10"]\n'
        "[audit]\nrequire_deployment = true\n",
    )
    result = run_audit(load_audit_config(path))
    items = {i.id: i for i in result.items}
    assert all(items[k].required for k in ("assumption.rho", "assumption.saturation", "assumption.regimes"))
    # a tight clip around [1/a_max, 1/a_min]: its box is quadratic-certified, so all three are proved for it
    assert all(
        items[k].status is Status.PASS for k in ("assumption.rho", "assumption.saturation", "assumption.regimes")
    )
    assert (
        result.deployment == "deployed loop: certified on the declared domain" and result.verdict.value == "certified"
    )


def test_region_command_json_and_certificate(tmp_path, capsys):
    path = _config(
        tmp_path, '[plant]\na_range = ["0.1", "0.9"]\nd_range = ["0", "8"]\n[student]\nclip = ["1.111112", "10"]\n'
    )
    out = tmp_path / "o"
    code = main(["region", str(path), "--fast", "--json", "--out", str(out)])
    doc = json.loads(capsys.readouterr().out)
    for key in (
        "rho_box",
        "clip",
        "recommended_clip",
        "reference_step",
        "jumps",
        "dwell",
        "conservatism",
        "verdict",
        "certificate",
    ):
        assert key in doc
    assert code == 0 and doc["verdict"] == "certified" and doc["certificate"]["schema"] == "certify.region/1"
    assert doc["regional_kind"] == "certify.region/1" and doc["convex_region"] is None  # a quadratic box: E
    kind, cert = kinds.read(out / "region.json")
    assert kind.check(cert).valid is True  # re-checked exactly, no solver
    tampered = json.loads((out / "region.json").read_text())
    tampered["claims"]["reference_step"] = str(2 * Fraction(doc["reference_step"]))  # claims more than P supports
    (tmp_path / "t.json").write_text(json.dumps(tampered))
    assert main(["verify", str(tmp_path / "t.json")]) != 0


@pytest.mark.parametrize(
    "extra, fragment",
    [
        (
            '[plant]\na_range = ["0", "0.9"]\nd_range = ["0", "8"]\n[student]\nclip = ["0.5", "12"]\n',
            "plant.a_range[0] must be > 0",
        ),
        (
            '[plant]\na_range = ["0.9", "0.1"]\nd_range = ["0", "8"]\n[student]\nclip = ["0.5", "12"]\n',
            "a_min must be <= a_max",
        ),
        (
            '[plant]\na_range = ["0.1", "0.9"]\nd_range = ["0", "8"]\n[student]\nclip = ["0", "12"]\n',
            "student.clip[0] must be > 0",
        ),
        (
            '[plant]\na_range = ["0.1", "0.9"]\nd_range = ["0", "inf"]\n[student]\nclip = ["0.5", "12"]\n',
            "d_range[1] must be",
        ),
        (
            '[plant]\na_range = ["0.1", "0.9"]\nd_range = ["0", "8"]\n[student]\nclip = ["12", "0.5"]\n',
            "alpha_L must be < alpha_U",
        ),
    ],
)
def test_bad_domain_input_is_one_line_exit_2(tmp_path, extra, fragment):
    path = _config(tmp_path, extra)
    code, _, stderr = run_in_process(["region", str(path)], tmp_path, timeout=60)
    assert code == 2 and fragment in stderr and len(stderr.strip().splitlines()) == 1, stderr


def test_u_max_must_be_positive(tmp_path):
    path = tmp_path / "c.toml"
    path.write_text(
        BASE.replace('u_max = "12000"', 'u_max = "0"') + '[plant]\na_range = ["0.1", "0.9"]\nd_range = ["0", "8"]\n'
    )
    code, _, stderr = run_in_process(["region", str(path)], tmp_path, timeout=60)
    assert code == 2 and "actuator.u_max must be > 0" in stderr and len(stderr.strip().splitlines()) == 1


def test_rate_item_on_the_papers_domain(paper_audit):
    """Without a slew limit alphahat may jump across the clip: the exact supremum of |Delta rho| is
    Tc a_rate alpha_U + a_max s - Tc a_rate s with s = 11.5 (rateslew), and the box is certified anyway (sos6)."""
    result = paper_audit  # run_audit of the paper's config, through certify.audit() (tests/conftest.py)
    rate = result.item("rate")
    s = Fraction(23, 2)
    assert rate.data["delta"] == Fraction(1, 10**4) * 100 * (12 - s) + Fraction(9, 10) * s
    assert rate.status is Status.PASS and "arbitrary switching" in rate.detail and not rate.data["slew_declared"]
    assert not rate.required


def test_rate_item_certifies_a_box_no_switching_class_can(tmp_path):
    """clip (1, 112) puts rho in [0.1, 100.8], refuted for arbitrary switching (witness from 100.46); with a slew
    limit 0.001 per sample the rate is 1.12089 and the rate class certifies the box exactly."""
    path = _config(
        tmp_path,
        '[plant]\na_range = ["0.1", "0.9"]\nd_range = ["0", "8"]\n[student]\nclip = ["1", "112"]\nslew = "0.001"\n',
    )
    cfg = load_audit_config(path)
    assert cfg.student.slew == Fraction(1, 1000) and cfg.as_dict()["student"]["slew"] == "1/1000"
    rate = run_audit(cfg).item("rate")
    assert rate.status is Status.PASS and rate.data["slew_declared"]
    assert rate.data["rho_box"] == (Fraction(1, 10), Fraction(504, 5))
    assert Fraction(112, 100) < rate.data["delta"] < Fraction(1121, 1000) and "certify.rate/1" in rate.detail


def test_negative_slew_is_bad_input(tmp_path):
    path = _config(
        tmp_path,
        '[plant]\na_range = ["0.1", "0.9"]\nd_range = ["0", "8"]\n[student]\nclip = ["0.5", "12"]\nslew = "-1"\n',
    )
    code, _, stderr = run_in_process(["audit", str(path)], tmp_path, timeout=60)
    assert code == 2 and "student.slew must be >= 0" in stderr and len(stderr.strip().splitlines()) == 1


@pytest.mark.slow  # slow: an audit and `certify region` each search a 5-s switching refutation (about 13 s)
def test_a_refuted_box_is_refuted_not_inconclusive(tmp_path):
    """clip (1, 112): the box [0.1, 100.8] holds a proved unstable switching product (from 100.46), so no
    certificate of any kind covers it: the audit warns (informative item) and certify region exits 1."""
    path = _config(
        tmp_path, '[plant]\na_range = ["0.1", "0.9"]\nd_range = ["0", "8"]\n[student]\nclip = ["1", "112"]\n'
    )
    item = run_audit(load_audit_config(path)).item("assumption.rho")
    assert item.status is Status.WARN and "refuted" in item.detail and not item.data["certified"]
    run = subprocess.run(
        [sys.executable, "-m", "certify", "region", str(path), "--fast", "--json"],
        capture_output=True,
        text=True,
        cwd=tmp_path,
    )
    assert run.returncode == 1 and json.loads(run.stdout)["verdict"] == "refuted"


def test_region_out_writes_the_convex_region_of_the_papers_clip_and_verify_checks_it(paper_region, tmp_path, capsys):
    """The paper's clip (0.5, 12): --out holds convex_region.json (certify.convex-region/1); certify verify re-checks
    it exactly (exit 0), and the same file claiming a larger reference step is refused (exit 1)."""
    out = paper_region["out"]  # certify region --fast --json --out of the paper's config (tests/conftest.py)
    assert paper_region["exit_code"] == 0
    assert json.loads((out / "deployed_loop.json").read_text()) == {
        k: v for k, v in paper_region.items() if k not in ("exit_code", "out")
    }  # the document --out writes is the one --json prints
    kind, cert = kinds.read(out / "convex_region.json")
    assert kind.schema == "certify.convex-region/1" and kind.check(cert).valid is True
    assert cert.domain.clip == (Fraction(1, 2), 12)
    assert main(["verify", str(out / "convex_region.json")]) == 0
    tampered = json.loads((out / "convex_region.json").read_text())
    tampered["claims"]["reference_step"] = str(2 * Fraction(tampered["claims"]["reference_step"]))
    (tmp_path / "t.json").write_text(json.dumps(tampered))
    assert main(["verify", str(tmp_path / "t.json")]) == 1
