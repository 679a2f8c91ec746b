"""certify simulate: bad input (one line, exit 2), --json rows, oracle labelling."""

import json

import pytest

from certify.cli.app import main
from certify.errors import ParameterError
from certify.sim.cases import Case
from certify.sim.engine import PlantConfig
from certify.sim.schedules import Constant, PiecewiseRandom, RateLimited, Step

BAD = [
    (["simulate", "nope"], "valid: canonical"),
    (["simulate", "canonical", "--controllers", "expert,pid"], "valid: expert, observer, student"),
    (["simulate", "canonical", "--Tc", "0"], "--Tc must be > 0"),
    (["simulate", "canonical", "--Tc=-1e-4"], "--Tc must be > 0"),
    (["simulate", "canonical", "--horizon", "0"], "--horizon must be > 0"),
    (["simulate", "canonical", "--noise=-1e-3"], "--noise must be >= 0"),
    (["simulate", "step", "--a", "0.5:0"], "--a must be > 0"),
    (["simulate", "step", "--a=-1:0.5"], "--a must be > 0"),
    (["simulate", "canonical", "--L", "0"], "L must be > 0"),
    (["simulate", "canonical", "--student", "/no/such/dir"], "--student"),
    # 6 x 1e16 held samples would be a MemoryError (exit 101), an empty metric window a fake "fail*" row
    (["simulate", "canonical", "--horizon", "1e12"], "held samples"),
    (["simulate", "canonical", "--horizon", "1e-9"], "holds no sample"),
    (["simulate", "canonical", "--Tc", "10"], "holds no sample"),
]


@pytest.mark.parametrize("argv,needle", BAD)
def test_bad_input_is_one_line_exit_2(argv, needle, capsys, tmp_path):
    code = main(argv + ["--out", str(tmp_path / "o"), "--no-figures"])
    err = capsys.readouterr().err.strip()
    assert code == 2 and needle in err and "\n" not in err and "Traceback" not in err
    assert not (tmp_path / "o").exists()  # nothing half-written


@pytest.mark.parametrize(
    "make",
    [
        lambda: Case("x", Constant(1.0), Constant(0.0), horizon=0.0),
        lambda: Case("x", Constant(1.0), Constant(0.0), horizon=1.0, noise_x1=-1e-4),
        lambda: Case("x", Constant(0.0), Constant(0.0), horizon=1.0),
        lambda: Case("x", RateLimited(0.5, 0.5, -0.1, 100.0), Constant(0.0), horizon=1.0),
        lambda: Case("x", Step(0.5, 1.0, 0.0), Constant(0.0), horizon=1.0),
        lambda: Case("x", PiecewiseRandom(1.0, -0.5, 0.5, seed=1), Constant(0.0), horizon=5.0),
        lambda: Case("x", Constant(1.0), Constant(0.0), horizon=1.0, window=(0.5, 2.0)),
        lambda: PlantConfig(Tc=0.0),
        lambda: PlantConfig(Tc=float("nan")),
        lambda: PlantConfig(u_max=-1.0),
    ],
)
def test_library_rejects_bad_parameters(make):
    with pytest.raises(ParameterError):
        make()


@pytest.mark.slow  # slow: a `certify simulate` scenario run (about 3.5 s, most of it the numba compile); its bad-input table is fast above
def test_json_rows_have_the_listed_keys_and_the_oracle_student_says_so(capsys, tmp_path):
    code = main(["simulate", "canonical", "--json", "--out", str(tmp_path / "o"), "--no-figures"])
    rows = json.loads(capsys.readouterr().out)
    assert code == 0 and len(rows) == 18
    for r in rows:
        assert {
            "case",
            "controller",
            "rmse_e1",
            "max_abs_e1",
            "rms_x2",
            "rms_u",
            "max_abs_u",
            "failed",
            "diverged",
            "a",
            "d",
        } <= set(r)
    assert {r["controller"] for r in rows} == {"expert", "observer", "student-oracle"}
    assert {r["case"] for r in rows} == {"N", "D", "G", "LG", "MG", "HG"}
    assert all(r["L"] == 19000 for r in rows if r["controller"] == "observer")
    assert json.loads((tmp_path / "o" / "metrics.json").read_text()) == rows


def test_student_dir_goes_through_the_learn_loader(monkeypatch, capsys, tmp_path):
    """--student DIR calls certify.learn.model.load_student(DIR) and the rows say "student"."""
    import numpy as np

    import certify.learn.model as model
    from certify.sim.estimators import MLPEstimator
    from certify.sim.features import N_FEATURES

    rng = np.random.default_rng(0)
    est = MLPEstimator(
        W1=rng.normal(0, 0.1, (N_FEATURES, 8)),
        b1=np.zeros(8),
        W2=rng.normal(0, 0.1, (8, 4)),
        b2=np.zeros(4),
        W3=rng.normal(0, 0.1, (4, 1)),
        b3=np.zeros(1),
        center=np.zeros(N_FEATURES),
        halfwidth=np.ones(N_FEATURES),
    )
    seen = []
    monkeypatch.setattr(model, "load_student", lambda d: seen.append(d) or est)
    (tmp_path / "m").mkdir()
    code = main(
        [
            "simulate",
            "hard",
            "--controllers",
            "student",
            "--student",
            str(tmp_path / "m"),
            "--json",
            "--out",
            str(tmp_path / "o"),
            "--no-figures",
        ]
    )
    rows = json.loads(capsys.readouterr().out)
    assert code == 0 and seen == [str(tmp_path / "m")] and [r["controller"] for r in rows] == ["student"]
