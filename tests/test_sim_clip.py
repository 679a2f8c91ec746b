"""Clipped against unclipped: the student with and without its output clip (alphaout), certify simulate clip,
certify evaluate --clip-compare, and the engine's handling of an unclipped network."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from certify.application import falsification as runner
from certify.cli.app import main
from certify.errors import ModelError, ParameterError
from certify.sim.cases import constant_case
from certify.sim.controllers import Student
from certify.sim.engine import REC_ALPHA, PlantConfig, simulate
from certify.sim.estimators import ALPHA_L, ALPHA_U, MLPEstimator, OracleEstimator, clipped_oracle
from certify.sim.features import N_FEATURES
from certify.sim.scenarios import get_scenario

CASES = ("N", "D", "G", "LG", "MG", "HG", "a=0.05", "a=1.5")


def constant_network(log_alpha: float, **bounds) -> MLPEstimator:
    """A network whose output is log_alpha whatever the input (zero weights, bias only)."""
    z = np.zeros
    return MLPEstimator(
        W1=z((N_FEATURES, 2)),
        b1=z(2),
        W2=z((2, 2)),
        b2=z(2),
        W3=z((2, 1)),
        b3=np.array([log_alpha]),
        center=z(N_FEATURES),
        halfwidth=np.ones(N_FEATURES),
        **bounds,
    )


@pytest.fixture(scope="module")
def oracle():
    """The oracle student (alpha = 1/a) clipped and unclipped on the clip scenario of the embedded paper config."""
    run = runner.run_clip(get_scenario("clip"), runner.deployment())
    rows = {(r["case"], r["variant"]): r for r in run.rows}
    return run, rows


@pytest.fixture
def proved_once(oracle, monkeypatch):
    """The CLI runs below prove the same clip (0.5, 12) on the same cases as the oracle run: reuse its exact verdicts
    (the box and every clip range) instead of solving them again (the SOS searches dominate the run time)."""
    run, _ = oracle
    monkeypatch.setattr(runner, "certify_box", lambda *args, **kw: run.box)
    monkeypatch.setattr(runner, "_prove_ranges", lambda *args, **kw: run.proved)


# --------------------------------------------------------------------------- the estimators
@pytest.mark.slow  # slow: the first simulation of its worker compiles the numba loop (about 3 s); the clip's numpy formula is tested fast below
def test_unclipped_network_drops_only_the_output_clip():
    net = constant_network(math.log(20.0))  # 20 > alpha_U = 12
    free = net.unclipped()
    assert net.clipped and not free.clipped and free.alpha_bounds == (0.0, math.inf)
    features = np.zeros((3, N_FEATURES))
    assert net.alpha(features) == pytest.approx([ALPHA_U] * 3, rel=1e-14)
    assert free.alpha(features) == pytest.approx([20.0] * 3, rel=1e-14)
    # the compiled loop honours the infinite bounds: the same alpha as the numpy formula, every sample
    case = constant_case("c", 0.05, 0.0, 0.01, window=(0.0, 0.01))
    result = simulate([case], [Student(net), Student(free)], PlantConfig(), record=True)
    assert result.records[0, :, REC_ALPHA] == pytest.approx(np.full(101, ALPHA_U), rel=1e-15)
    assert result.records[1, :, REC_ALPHA] == pytest.approx(np.full(101, 20.0), rel=1e-15)


@pytest.mark.parametrize(
    "bounds",
    [
        {"log_alpha_lo": math.inf},
        {"log_alpha_hi": -math.inf},
        {"log_alpha_lo": math.nan},
        {"log_alpha_lo": 1.0, "log_alpha_hi": 0.0},
    ],
)
def test_only_the_matching_infinity_switches_a_side_off(bounds):
    with pytest.raises((ModelError, ParameterError)):
        constant_network(0.0, **bounds)


def test_clipped_oracle_is_the_oracle_where_the_clip_does_not_act():
    a = np.array([0.05, 0.1, 1.0, 2.0, 3.0])
    assert clipped_oracle(a, ALPHA_L, ALPHA_U).alpha.tolist() == [12.0, 10.0, 1.0, 0.5, 0.5]
    case = constant_case("c", 0.7, 1.0, 0.05, window=(0.0, 0.05), r=0.5)
    seq = clipped_oracle(np.full(501, 0.7), ALPHA_L, ALPHA_U)
    m = simulate([case], [Student(seq), Student(OracleEstimator())], PlantConfig()).metrics
    assert m[0] == m[1]  # bit-identical: the same IEEE division
    with pytest.raises(ParameterError):
        clipped_oracle(a, 12.0, 0.5)


# --------------------------------------------------------------------------- the scenario, oracle student
def test_the_scenario_is_the_canonical_cases_and_two_out_of_domain_gains(oracle):
    run, rows = oracle
    assert tuple(c.name for c in run.scenario.cases) == CASES
    assert len(rows) == 16 and {v for _, v in rows} == {"clipped", "unclipped"}
    assert rows["a=0.05", "clipped"]["d"] == rows["a=1.5", "clipped"]["d"] == 2.0


def test_out_of_domain_low_a_the_clip_acts(oracle):
    """a = 0.05: 1/a = 20 > alpha_U = 12, so the clipped oracle's rho = a alpha_U = 0.6 on every sample, on the edge
    of its clip range [0.025, 0.6]; unclipped rho = 1 on every sample: outside the clip range on all of them, inside
    the certified [0.1, 4] and the box [0.05, 10.8] on all of them.  The clip costs tracking here."""
    _, rows = oracle
    clipped, free = rows["a=0.05", "clipped"], rows["a=0.05", "unclipped"]
    assert clipped["samples"] == free["samples"] == 40001
    assert clipped["rho_min"] == clipped["rho_max"] == 0.05 * 12.0 == clipped["clip_range"][1]
    assert (
        clipped["outside_clip_range"] == 0.0 and clipped["outside_certified"] == 0.0 and clipped["outside_box"] == 0.0
    )
    assert free["rho_min"] == free["rho_max"] == 1.0
    assert free["outside_clip_range"] == 1.0 and free["outside_certified"] == 0.0 and free["outside_box"] == 0.0
    assert clipped["rmse_e1"] > 1.5 * free["rmse_e1"]  # 0.00533 against 0.00319
    assert not clipped["diverged"] and clipped["saturated_fraction"] == 0.0
    # what the clip guarantees there is not proved: [0.025, 0.6] has no certificate
    assert clipped["clip_range_verdict"] != "certified" and clipped["clip_range_class"] is None


def test_everywhere_else_the_oracle_is_inside_the_clip_and_the_runs_are_identical(oracle):
    _, rows = oracle
    for case in CASES[:-2] + ("a=1.5",):
        clipped, free = rows[case, "clipped"], rows[case, "unclipped"]
        assert clipped == {**free, "variant": "clipped"}, case  # 1/a in [0.5, 12] (HG: on the edge 1/2)
        assert clipped["rho_min"] == pytest.approx(1.0, abs=1e-15) and clipped["outside_clip_range"] == 0.0
    # a = 1.5 is outside the declared [0.1, 0.9] but its clip range [0.75, 18] is certified
    assert not rows["a=1.5", "clipped"]["in_a_range"] and rows["a=1.5", "clipped"]["clip_range_class"] == "quadratic"
    assert rows["G", "clipped"]["in_a_range"] and rows["G", "clipped"]["clip_range_verdict"] == "certified"


def test_the_statements_say_what_is_and_is_not_guaranteed(oracle):
    run, _ = oracle
    guaranteed, not_guaranteed = runner.clip_statements(run)
    text = "\n".join(guaranteed)
    assert "measured: 8 of 8 clipped runs never left it" in text
    assert "box [0.05, 10.8], certified (sos6)" in text
    assert any(
        s.startswith("a = 1.5 (outside the declared a-range): the clip range [0.75, 18] is certified")
        for s in guaranteed
    )
    assert any(
        s.startswith("a = 0.05 (outside the declared a-range): the clip range [0.025, 0.6] has no certificate")
        for s in not_guaranteed
    )
    assert any("[0.1, 4] itself contains the clip range only for a in [0.2, 0.3333]" in s for s in not_guaranteed)
    assert any(s.startswith("Performance") and "a=0.05" in s for s in not_guaranteed)


# --------------------------------------------------------------------------- the CLI
def test_cli_clip_with_a_student_writes_the_document_and_exits_0(tmp_path, capsys, monkeypatch, proved_once):
    """--student DIR: the network with its own clip and unclipped; a network stuck above alpha_U shows the clip acting
    on every case (rho = a alpha_U against a * 20)."""
    from certify.learn import model

    net = constant_network(math.log(20.0))
    monkeypatch.setattr(model, "load_student", lambda d: net)
    (tmp_path / "m").mkdir()
    out = tmp_path / "o"
    code = main(["simulate", "clip", "--student", str(tmp_path / "m"), "--json", "--out", str(out)])
    doc = json.loads(capsys.readouterr().out)
    assert code == 0 and doc["clip"] == ["1/2", "12"] and json.loads((out / "metrics.json").read_text()) == doc
    assert doc["rho_box"]["certified"] and doc["rho_box"]["rho_box"] == ["1/20", "54/5"]
    assert (out / "clip_rho.png").stat().st_size > 1000
    rows = {(r["case"], r["variant"]): r for r in doc["rows"]}
    for case in CASES:
        c, u = rows[case, "clipped"], rows[case, "unclipped"]
        assert c["controller"] == u["controller"] == "student"
        assert c["outside_clip_range"] == 0.0 and u["outside_clip_range"] == 1.0
        assert c["rho_max"] == pytest.approx(c["a"] * ALPHA_U, rel=1e-13) and u["rho_max"] == pytest.approx(
            c["a"] * 20, rel=1e-13
        )


def test_evaluate_clip_compare_runs_the_same_comparison(tmp_path, capsys, monkeypatch, proved_once):
    from certify.cli import evaluate

    monkeypatch.setattr(evaluate, "load_student", lambda d: constant_network(math.log(0.25)))  # below alpha_L
    code = main(["evaluate", str(tmp_path), "--clip-compare", "--out", str(tmp_path / "o")])
    text = capsys.readouterr().out
    assert code == 0 and "# clip: the student (network 'mlp') with and without its output clip (0.5, 12)" in text
    assert len([line for line in text.splitlines() if line.split()[:1] and line.split()[0] in CASES]) == 16
    doc = json.loads((tmp_path / "o" / "clip_compare.json").read_text())
    low = {(r["case"], r["variant"]): r for r in doc["rows"]}["HG", "unclipped"]
    assert low["rho_max"] == pytest.approx(0.5) and low["outside_clip_range"] == 1.0  # 2 * 0.25 < 2 * 0.5


BAD = [
    (["simulate", "clip", "--controllers", "student"], "--controllers does not apply to the clip scenario"),
    (["simulate", "clip", "--L", "100"], "--L does not apply to the clip scenario"),
    (["simulate", "clip", "--Tc", "1e-3"], "--Tc does not apply to the clip scenario"),
    (["simulate", "clip", "--factor", "2"], "--factor applies only to the region scenario"),
    (["simulate", "clip", "--horizon", "1e-9"], "holds no sample"),
    (["simulate", "clip", "--student", "/no/such/dir"], "--student"),
    (["simulate", "clip", "missing.toml"], "missing.toml"),
]


@pytest.mark.parametrize("argv,needle", BAD)
def test_bad_input_is_one_line_exit_2(argv, needle, capsys, tmp_path):
    code = main(argv + ["--out", str(tmp_path / "o"), "--no-figures"])
    err = capsys.readouterr().err.strip()
    assert code == 2 and needle in err and "\n" not in err and "Traceback" not in err
    assert not (tmp_path / "o").exists()


def test_evaluate_refuses_both_modes_at_once(tmp_path, capsys):
    code = main(["evaluate", str(tmp_path), "--clip-compare", "--validation"])
    err = capsys.readouterr().err.strip()
    assert code == 2 and "--validation and --clip-compare" in err and "\n" not in err
