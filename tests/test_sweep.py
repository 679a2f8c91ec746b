"""certify.sweep: per-point results are exactly verified, failures are recorded, resume works,
and a Dask LocalCluster runs the same code path as the local executor."""
import csv
from fractions import Fraction

import pytest

from certify.cli.app import main
from certify.errors import ConfigError, ExitCode
from certify.sweep.config import sweep_config_from_dict

GRID = {"system": {"k1": "10"}, "certificate": {"rho_L": "0.1"},
        "grid": {"k2": ["100", "1000"], "Tc": ["1e-3", "5e-4"]}}


def config(grid=GRID):
    return sweep_config_from_dict(grid, "test-grid")


@pytest.fixture(scope="module")
def inline_sweep(tmp_path_factory):
    from certify.sweep.run import run_sweep

    out = tmp_path_factory.mktemp("sweep")
    return run_sweep(config(), out, workers=1, show_progress=False)


def test_rows_in_grid_order_with_exactly_verified_rho_U(inline_sweep):
    from certify.engine.decide import certify_interval
    from certify.engine.system import SampledSystem

    rows = inline_sweep.rows
    assert [(r["k2"], r["Tc"]) for r in rows] == [("100", "1/1000"), ("100", "1/2000"), ("1000", "1/1000"), ("1000", "1/2000")]
    for r in rows:
        assert r["status"] == "ok", r
        rho_U, limit = Fraction(r["rho_U"]), float(r["frozen_limit"])
        assert Fraction(r["rho_L"]) < rho_U and float(rho_U) < limit  # certified below the necessary limit
        assert float(r["gap"]) == pytest.approx(limit - float(rho_U))  # rounding of two floats only
        # the reported end really has an exactly verified certificate
        system = SampledSystem(r["k1"], r["k2"], r["Tc"])
        assert certify_interval(system, r["rho_L"], rho_U).verdict == "certified"
    with open(inline_sweep.csv_path, newline="") as fh:
        assert [dict(row) for row in csv.DictReader(fh)] == list(rows)
    assert {p.name for p in inline_sweep.figures} == {"heatmap_rho_U.png", "heatmap_ratio.png"}
    for p in inline_sweep.figures:
        assert p.read_bytes()[:4] == b"\x89PNG"


def test_frozen_unstable_and_failing_points_are_recorded():
    from certify.sweep.run import evaluate_point

    refuted = evaluate_point({"k1": "10", "k2": "100", "Tc": "1e-4", "rho_L": "200"})  # frozen limit is 100.9
    assert refuted["status"] == "refuted" and refuted["rho_U"] == ""
    failed = evaluate_point({"k1": "10", "k2": "100", "Tc": "1e-4", "rho_L": "0"})
    assert failed["status"] == "failed" and "rho" in failed["reason"]


def test_a_failing_point_does_not_stop_the_sweep(tmp_path, monkeypatch):
    import certify.engine.interval as interval
    from certify.sweep.run import run_sweep

    real = interval.max_upper

    def flaky(system, rho_lo, *a, **k):
        if system.k2 == 1000:
            raise RuntimeError("solver exploded")
        return real(system, rho_lo, *a, **k)

    monkeypatch.setattr(interval, "max_upper", flaky)
    grid = {**GRID, "grid": {"k2": ["100", "1000"], "Tc": ["1e-3"]}}
    res = run_sweep(config(grid), tmp_path, workers=1, figures=False, show_progress=False)
    assert [r["status"] for r in res.rows] == ["ok", "failed"]
    assert "solver exploded" in res.rows[1]["reason"]


def test_resume_from_an_interrupted_csv(tmp_path, inline_sweep):
    from certify.sweep.run import run_sweep

    lines = inline_sweep.csv_path.read_text().splitlines(keepends=True)
    (tmp_path / "sweep.csv").write_text("".join(lines[:3]) + lines[3][:20])  # header, 2 rows, a torn third row
    res = run_sweep(config(), tmp_path, workers=1, figures=False, show_progress=False)
    assert (res.resumed, res.computed) == (2, 2)
    assert [r["rho_U"] for r in res.rows] == [r["rho_U"] for r in inline_sweep.rows]
    again = run_sweep(config(), tmp_path, workers=1, figures=False, show_progress=False)
    assert (again.resumed, again.computed) == (4, 0)


def test_foreign_csv_is_refused(tmp_path):
    from certify.sweep.run import run_sweep

    (tmp_path / "sweep.csv").write_text("a,b\n1,2\n")
    with pytest.raises(ConfigError, match="not a certify sweep CSV"):
        run_sweep(config(), tmp_path, workers=1, figures=False, show_progress=False)


def test_dask_local_cluster_runs_the_same_code_path(tmp_path, inline_sweep):
    distributed = pytest.importorskip("distributed")
    from certify.sweep.run import run_sweep

    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=False, dashboard_address=None) as cluster:
        res = run_sweep(config(), tmp_path, scheduler=cluster.scheduler_address, figures=False, show_progress=False)
    strip = lambda rows: [{k: v for k, v in r.items() if k != "seconds"} for r in rows]  # noqa: E731 - timing differs
    assert strip(res.rows) == strip(inline_sweep.rows)


def test_sweep_cli_bad_input(tmp_path, capsys):
    bad = tmp_path / "g.toml"
    bad.write_text('[system]\nk1 = "10"\nk2 = "100"\n[certificate]\nrho_L = "0.1"\n[grid]\nTc = ["0"]\n')
    assert main(["sweep", str(bad), "--out", str(tmp_path / "o")]) == ExitCode.BAD_INPUT
    err = capsys.readouterr().err
    assert "grid.Tc[0] must be > 0" in err and len(err.strip().splitlines()) == 1
    assert not (tmp_path / "o").exists()
    with pytest.raises(SystemExit) as info:
        main(["sweep", str(bad), "--workers", "0"])
    assert info.value.code == 2
