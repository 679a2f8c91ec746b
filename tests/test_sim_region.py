"""certify simulate region: the falsification of the regional certificate (certify.sim.falsify) as a scenario,
on the certificate certify.deployed_loop proves for the embedded audits/paper.toml."""

from __future__ import annotations

import json
from fractions import Fraction
from types import SimpleNamespace

import pytest

from certify.application import falsification as runner
from certify.cli.app import main
from certify.cli.simulate import region_report
from certify.sim import falsify

CLAIMS = {"reference step", "d-step", "a-step (worst rest x2)"}


@pytest.fixture(scope="module")
def region():
    """The paper's declared loop, open-loop adversaries only (the greedy ones are step-synchronous: slow)."""
    return runner.run_region(runner.deployment(), greedy=False)


@pytest.fixture
def solved_once(region, monkeypatch):
    """The CLI run below solves the same regional certificate as the fixture: hand it the fixture's (the three fields
    run_region reads), so the test pays for the simulation only."""
    loop = SimpleNamespace(
        certificate=region.certificate, analysed_clip=region.analysed_clip, analysed_reason=region.analysed_reason
    )
    monkeypatch.setattr(runner, "deployed_loop", lambda *args, **kw: loop)


def test_the_paper_clip_is_analysed_through_the_recommended_clip(region):
    # the box [0.05, 10.8] of the clip (0.5, 12) has no quadratic certificate: deployed_loop analyses the recommended clip
    assert region.deployment.clip == (Fraction(1, 2), Fraction(12))
    assert region.analysed_clip == (Fraction(4297, 5000), Fraction(1293, 100))
    assert region.certificate.claims.reference_step == Fraction(346097, 500000)
    assert "dwell not simulated" in region.dwell_note()  # N* = 8,728,130 samples


def test_nothing_saturates_or_diverges_at_099_of_the_bounds(region):
    trials = region.falsification.trials
    assert len(trials) == 10 and region.broken == ()
    assert {t.claim for t in trials} == CLAIMS
    assert sorted({t.a for t in trials}) == pytest.approx([0.1, 0.3, 0.9])  # a_min, sqrt(a_min a_max), a_max
    for t in trials:
        assert t.runs == 26 and t.saturated == 0 and t.diverged == 0
        assert abs(t.size) == pytest.approx(0.99 * t.bound)
        assert 0.7 < t.max_u_ratio < 1.0  # close to the limit, never at it


def test_conservatism_ratios_are_above_1_and_their_sizes_do_saturate(region):
    ratios = {c.claim: c.ratio for c in region.falsification.conservatism}
    assert set(ratios) == CLAIMS
    assert all(1.0 < r < 1.5 for r in ratios.values()), ratios
    assert ratios["reference step"] == pytest.approx(1.341, abs=0.01)  # measured; docs/deployed_loop.md says 1.34
    # the bisection's answer is real: at the smallest saturating reference step some adversary saturates
    ref = next(c for c in region.falsification.conservatism if c.claim == "reference step")
    trials = falsify.claim_trials(region.certificate, factor=ref.ratio, greedy=False)
    assert any(t.saturated for t in trials if t.claim == "reference step")


def test_the_report_has_one_row_per_trial_and_the_ratios(region):
    text = region_report(region)
    rows = [line for line in text.splitlines() if line.startswith(("reference step", "d-step", "a-step"))]
    assert len(rows) == 10 and all("0/26" in r for r in rows)
    assert "conservatism (smallest saturating size / proved bound): reference step 1.34" in text
    assert "no counterexample (exit 0)" in text


def test_three_times_the_proved_bounds_saturate_and_exit_1(tmp_path, capsys, solved_once):
    """The falsifier can see violations: at 3x every claim saturates (a test that cannot fail would be a defect)."""
    out = tmp_path / "o"
    code = main(["simulate", "region", "--factor", "3", "--open-loop", "--json", "--out", str(out)])
    doc = json.loads(capsys.readouterr().out)
    assert code == 1
    assert doc["factor"] == 3 and doc["broken"] == len(doc["trials"]) == 10
    for t in doc["trials"]:
        assert t["broken"] and t["saturated"] > 0 and t["max_u_ratio"] == 1.0
        assert t["size_over_bound"] == pytest.approx(3.0)
    assert json.loads((out / "metrics.json").read_text()) == doc
    assert (out / "falsification.png").stat().st_size > 1000


BAD = [
    (
        ["simulate", "nosuch"],
        "valid: canonical, observer-scan, grid, hard, gain-scan, trials60, noise, clip, step, region",
    ),
    (["simulate", "region", "--factor", "0"], "--factor must be > 0"),
    (["simulate", "region", "--factor", "nan"], "--factor must be finite"),
    (["simulate", "region", "--factor", "1e6"], "--factor must be <= 1000"),
    (["simulate", "region", "--controllers", "expert"], "--controllers does not apply to the region scenario"),
    (["simulate", "region", "--Tc", "1e-3"], "--Tc does not apply to the region scenario"),
    (["simulate", "region", "--student", "m"], "--student does not apply to the region scenario"),
    (["simulate", "region", "no-such.toml"], "no-such.toml"),
    (["simulate", "canonical", "--factor", "2"], "--factor applies only to the region scenario"),
    (["simulate", "hard", "--open-loop"], "--open-loop applies only to the region scenario"),
    (["simulate", "canonical", "paper.toml"], "CONFIG.toml applies only to the region and clip scenarios"),
]


@pytest.mark.parametrize("argv,needle", BAD)
def test_bad_input_is_one_line_exit_2(argv, needle, capsys, tmp_path):
    code = main(argv + ["--out", str(tmp_path / "o")])
    err = capsys.readouterr().err.strip()
    assert code == 2 and needle in err and "\n" not in err and "Traceback" not in err
    assert not (tmp_path / "o").exists()


def test_a_config_without_a_deployed_loop_is_bad_input(tmp_path, capsys):
    config = tmp_path / "bare.toml"
    config.write_text('[system]\nk1 = "10"\nk2 = "100"\nTc = "1e-4"\n[certificate]\nrho = ["0.1", "4"]\n')
    code = main(["simulate", "region", str(config), "--out", str(tmp_path / "o")])
    err = capsys.readouterr().err.strip()
    assert code == 2 and "declares no deployed loop" in err and "\n" not in err
    assert not (tmp_path / "o").exists()
