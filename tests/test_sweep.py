"""certify.sweep: per-point results are exactly verified, failures are recorded, resume works,
and a Dask LocalCluster runs the same code path as the local executor."""

import csv
import json
from fractions import Fraction

import pytest

from certify.cli.app import main
from certify.errors import ConfigError, ExitCode
from certify.sweep.config import sweep_config_from_dict
from certify.sweep.store import read_rows

GRID = {
    "system": {"k1": "10"},
    "certificate": {"rho_L": "0.1"},
    "grid": {"k2": ["100", "1000"], "Tc": ["1e-3", "5e-4"]},
}


def config(grid=GRID):
    return sweep_config_from_dict(grid, "test-grid")


@pytest.fixture(scope="module")
def inline_sweep(tmp_path_factory):
    from certify.sweep.run import run_sweep

    out = tmp_path_factory.mktemp("sweep")
    return run_sweep(config(), out, workers=1, show_progress=False)


def test_rows_in_grid_order_with_exactly_verified_rho_U(inline_sweep):
    from certify.atomic import MARKER
    from certify.engine.decide import certify_interval
    from certify.engine.system import SampledSystem

    rows = inline_sweep.rows
    assert [(r["k2"], r["Tc"]) for r in rows] == [
        ("100", "1/1000"),
        ("100", "1/2000"),
        ("1000", "1/1000"),
        ("1000", "1/2000"),
    ]
    for r in rows:
        assert r["status"] == "certified", r
        assert Fraction(r["rho_U_float"]) <= Fraction(r["rho_U"])  # the float is rounded down: still certified
        rho_U, limit = Fraction(r["rho_U"]), float(r["frozen_limit"])
        assert Fraction(r["rho_L"]) < rho_U and float(rho_U) < limit  # certified below the necessary limit
        assert float(r["gap"]) == pytest.approx(limit - float(rho_U))  # rounding of two floats only
        # the reported end really has an exactly verified certificate
        system = SampledSystem(r["k1"], r["k2"], r["Tc"])
        assert certify_interval(system, r["rho_L"], rho_U).verdict == "certified"
    with open(inline_sweep.csv_path, newline="") as fh:
        assert [dict(row) for row in csv.DictReader(fh)] == list(rows)
    assert {p.name for p in inline_sweep.figures} == {"heatmap_rho_U.png", "heatmap_ratio.png"}
    folder = inline_sweep.csv_path.parent
    assert (folder / MARKER).is_file() and "status" in json.loads((folder / "sweep.json").read_text())["columns"]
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
    assert [r["status"] for r in res.rows] == ["certified", "failed"]
    assert "solver exploded" in res.rows[1]["reason"]


def test_resume_from_an_interrupted_csv(tmp_path, inline_sweep):
    import shutil

    from certify.sweep.run import run_sweep

    folder = tmp_path / "s"
    shutil.copytree(inline_sweep.csv_path.parent, folder)
    lines = inline_sweep.csv_path.read_text().splitlines(keepends=True)
    (folder / "sweep.csv").write_text("".join(lines[:3]) + lines[3][:20])  # header, 2 rows, a torn third row
    tmp_path = folder
    res = run_sweep(config(), tmp_path, workers=1, figures=False, show_progress=False)
    assert (res.resumed, res.computed) == (2, 2)
    assert [r["rho_U"] for r in res.rows] == [r["rho_U"] for r in inline_sweep.rows]
    again = run_sweep(config(), tmp_path, workers=1, figures=False, show_progress=False)
    assert (again.resumed, again.computed) == (4, 0)


def test_a_folder_certify_did_not_create_is_refused(tmp_path):
    from certify.errors import ParameterError
    from certify.sweep.run import run_sweep

    (tmp_path / "sweep.csv").write_text("a,b\n1,2\n")
    with pytest.raises(ParameterError, match="certify did not create"):
        run_sweep(config(), tmp_path, workers=1, figures=False, show_progress=False)
    assert (tmp_path / "sweep.csv").read_text() == "a,b\n1,2\n"


def test_another_grid_in_the_same_folder_is_refused_unless_restart(tmp_path, inline_sweep):
    import shutil

    from certify.errors import ParameterError
    from certify.sweep.run import run_sweep

    folder = tmp_path / "s"
    shutil.copytree(inline_sweep.csv_path.parent, folder)
    other = config({**GRID, "grid": {"k2": ["100"], "Tc": ["1e-3"]}})
    with pytest.raises(ParameterError, match="another grid"):
        run_sweep(other, folder, workers=1, figures=False, show_progress=False)
    assert len(inline_sweep.rows) == 4 and len(read_rows(folder / "sweep.csv")) == 4  # nothing dropped
    res = run_sweep(other, folder, workers=1, figures=False, show_progress=False, restart=True)
    assert len(res.rows) == 1 and len(read_rows(folder / "sweep.csv")) == 1


def test_rows_are_on_disk_as_points_complete_and_an_interrupt_keeps_them(tmp_path, monkeypatch):
    import certify.sweep.point as point
    from certify.sweep.run import run_sweep

    real, seen = point.evaluate_point, []

    def interrupted_at_the_third(p):
        if len(seen) == 2:
            # the first two rows must already be durable on disk when the third point runs
            assert len(read_rows(tmp_path / "s" / "sweep.csv")) == 2
            raise KeyboardInterrupt
        seen.append(p)
        return real(p)

    monkeypatch.setattr("certify.sweep.run.evaluate_point", interrupted_at_the_third)
    with pytest.raises(KeyboardInterrupt):
        run_sweep(config(), tmp_path / "s", workers=1, figures=False, show_progress=False)
    assert len(read_rows(tmp_path / "s" / "sweep.csv")) == 2
    monkeypatch.setattr("certify.sweep.run.evaluate_point", real)
    res = run_sweep(config(), tmp_path / "s", workers=1, figures=False, show_progress=False)
    assert (res.resumed, res.computed) == (2, 2)


def test_huge_grids_are_refused_before_any_value_is_generated(tmp_path):
    import time

    from certify.sweep.config import MAX_POINTS

    start = time.perf_counter()
    with pytest.raises(ConfigError, match="more than 10000 points"):
        config({**GRID, "grid": {"k2": {"start": "10", "stop": "1000", "num": 10**12}}})
    with pytest.raises(ConfigError, match="--max-points"):
        config(
            {
                **GRID,
                "grid": {
                    "k2": {"start": "10", "stop": "1000", "num": 1000},
                    "Tc": {"start": "1e-6", "stop": "1e-3", "num": 1000},
                },
            }
        )
    assert time.perf_counter() - start < 1.0 and MAX_POINTS == 10_000
    three = {**GRID, "grid": {"k2": ["10", "100", "1000"], "Tc": ["1e-3"]}}
    with pytest.raises(ConfigError, match="more than 2 points"):
        sweep_config_from_dict(three, "g", max_points=2)
    assert len(sweep_config_from_dict(three, "g", max_points=3)) == 3
    with pytest.raises(ConfigError, match=r"grid.k2.stop = 1e\+300 is outside the supported range"):
        config({**GRID, "grid": {"k2": {"start": "10", "stop": "1e300", "num": 3}}})
    with pytest.raises(ConfigError, match="grid.k2.stop has more than 400 digits"):
        config({**GRID, "grid": {"k2": {"start": "10", "stop": "1e400", "num": 3}}})


def test_sigint_stops_a_two_worker_sweep_within_a_second_and_keeps_rows(tmp_path):
    import os
    import signal
    import subprocess
    import sys
    import time

    grid = tmp_path / "g.toml"
    grid.write_text(
        '[system]\nk1 = "10"\n[certificate]\nrho_L = "0.1"\n[grid]\n'
        'k2 = { start = "10", stop = "1000", num = 20 }\nTc = { start = "1e-6", stop = "1e-3", num = 20 }\n'
    )
    out = tmp_path / "o"
    # a background job of a non-interactive shell inherits SIGINT ignored, and Python then keeps ignoring it:
    # give the command the default disposition, as a terminal would
    proc = subprocess.Popen(
        [sys.executable, "-m", "certify", "sweep", str(grid), "--out", str(out), "--workers", "2", "--no-figures"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
    )
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and not ((out / "sweep.csv").exists() and len(read_rows(out / "sweep.csv")) >= 3):
        time.sleep(0.1)
    kept_before = len(read_rows(out / "sweep.csv"))
    sent = time.monotonic()
    os.kill(proc.pid, signal.SIGINT)
    _, err = proc.communicate(timeout=30)
    stopped = time.monotonic() - sent
    assert proc.returncode == 130 and stopped < 1.5, (proc.returncode, stopped, err)  # 1 s, plus process teardown
    assert "interrupted" in err and "Traceback" not in err
    assert len(read_rows(out / "sweep.csv")) >= kept_before >= 3


def test_dask_local_cluster_runs_the_same_code_path(tmp_path, inline_sweep):
    distributed = pytest.importorskip("distributed")
    from certify.sweep.run import run_sweep

    with distributed.LocalCluster(
        n_workers=1, threads_per_worker=1, processes=False, dashboard_address=None
    ) as cluster:
        res = run_sweep(config(), tmp_path, scheduler=cluster.scheduler_address, figures=False, show_progress=False)
    strip = lambda rows: [{k: v for k, v in r.items() if k != "seconds"} for r in rows]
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


# --------------------------------------------------------------------------- resume trusts nothing it reads
def _copy(inline_sweep, folder):
    import shutil

    shutil.copytree(inline_sweep.csv_path.parent, folder)
    return folder


def _forge(row: dict, **change) -> dict:
    """A forged row whose float columns are made consistent with the forged rho_U (the hardest forgery)."""
    out = {**row, **change}
    if "rho_U" in change and change["rho_U"]:
        rho_U, limit = float(Fraction(change["rho_U"])), float(row["frozen_limit"])
        out.update(rho_U_float=repr(rho_U), gap=repr(limit - rho_U), ratio=repr(rho_U / limit))
    return out


FORGERIES = {
    # the issue's case: rho_U above the frozen limit (nothing can be certified there)
    "above-frozen-limit": lambda r: _forge(r, rho_U="100000"),
    # below the frozen limit but far beyond what the quadratic class certifies (the true end times 1.5)
    "beyond-the-class": lambda r: _forge(r, rho_U=format_fraction(Fraction(r["rho_U"]) * 3 / 2)),
    "rho_U-below-rho_L": lambda r: _forge(r, rho_U="1/20"),
    "stable-point-called-refuted": lambda r: {
        **r,
        "status": "refuted",
        "rho_U": "",
        "rho_U_float": "",
        "gap": "",
        "ratio": "",
        "reason": "A_d(rho_L) is not Schur stable (exact Jury test)",
    },
    "inconclusive-with-numbers": lambda r: {**r, "status": "inconclusive"},
    "float-column-off": lambda r: {**r, "rho_U_float": repr(float(r["rho_U_float"]) * 2)},
    "frozen-limit-off": lambda r: {**r, "frozen_limit": "1e9"},
    "non-ascii-digits": lambda r: {**r, "k1": "\uff11\uff10"},
    "underscore-digits": lambda r: {**r, "k1": "1_0"},
}


def format_fraction(x: Fraction) -> str:
    return f"{x.numerator}/{x.denominator}"


@pytest.mark.parametrize("forgery", list(FORGERIES))
def test_a_forged_row_is_never_kept_on_resume(tmp_path, inline_sweep, forgery, capsys):
    from certify.sweep.run import run_sweep
    from certify.sweep.store import csv_text

    folder = _copy(inline_sweep, tmp_path / "s")
    rows = [dict(r) for r in inline_sweep.rows]
    rows[0] = FORGERIES[forgery](rows[0])
    (folder / "sweep.csv").write_text(csv_text(rows))
    res = run_sweep(config(), folder, workers=1, figures=False, show_progress=False)
    assert (res.resumed, res.computed) == (3, 1)  # the forged row was computed again, the others re-checked
    strip = lambda r: {k: v for k, v in r.items() if k not in ("seconds",)}
    assert [strip(r) for r in res.rows] == [strip(r) for r in inline_sweep.rows]
    assert [strip(r) for r in read_rows(folder / "sweep.csv")] == [strip(r) for r in inline_sweep.rows]
    err = capsys.readouterr().err
    assert "did not re-check" in err or "name no point of this grid" in err  # a row with unparsable axes


def test_every_kept_row_is_proved_again_on_resume(tmp_path, inline_sweep, monkeypatch):
    # resume proves each certified row's interval afresh (solver + exact check), never trusting the file
    import certify.engine.decide as decide
    from certify.sweep.run import run_sweep

    folder = _copy(inline_sweep, tmp_path / "s")
    seen = []
    real = decide.certify_interval
    monkeypatch.setattr(decide, "certify_interval", lambda s, lo, hi, **k: seen.append(hi) or real(s, lo, hi, **k))
    res = run_sweep(config(), folder, workers=1, figures=False, show_progress=False)
    assert (res.resumed, res.computed) == (4, 0)
    assert sorted(seen) == sorted(Fraction(r["rho_U"]) for r in inline_sweep.rows)


@pytest.mark.parametrize(
    "name, content, needle",
    [
        ("sweep.csv", bytes(range(256)) * 8, "not UTF-8"),
        ("sweep.csv", b"k1,k2\x00,Tc\n", "not a certify sweep CSV"),
        ("sweep.json", b'{"title": "x", "grid": [[[[', "not a sweep description"),
        ("sweep.json", b"[" * 100000 + b"]" * 100000, "not a sweep description"),
        ("sweep.json", bytes(range(256)), "not UTF-8"),
    ],
    ids=["binary-csv", "nul-in-csv", "truncated-json", "deep-json", "binary-json"],
)
def test_a_corrupt_sweep_folder_is_bad_input_on_resume(tmp_path, inline_sweep, capsys, name, content, needle):
    folder = _copy(inline_sweep, tmp_path / "s")
    (folder / name).write_bytes(content)
    grid = tmp_path / "g.toml"
    grid.write_text(GRID_TOML)
    assert main(["sweep", str(grid), "--out", str(folder), "--no-figures"]) == ExitCode.BAD_INPUT  # was 101
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and needle in err[0] and name in err[0], err
    assert (folder / name).read_bytes() == content  # nothing replaced


BIG_GRID_TOML = (
    '[system]\nk1 = "10"\n[certificate]\nrho_L = "0.1"\n[grid]\n'
    'k2 = { start = "10", stop = "1000", num = 20 }\nTc = { start = "1e-6", stop = "1e-3", num = 20 }\n'
)
GRID_TOML = '[system]\nk1 = "10"\n[certificate]\nrho_L = "0.1"\n[grid]\nk2 = ["100", "1000"]\nTc = ["1e-3", "5e-4"]\n'


def test_a_users_file_in_a_sweep_folder_survives_resume_and_restart(tmp_path, inline_sweep):
    from certify.sweep.run import run_sweep

    folder = _copy(inline_sweep, tmp_path / "s")
    (folder / "notes.txt").write_text("mine")
    (folder / "sub").mkdir()
    (folder / "sub" / "deep.txt").write_text("mine too")
    run_sweep(config(), folder, workers=1, figures=False, show_progress=False)
    other = config({**GRID, "grid": {"k2": ["100"], "Tc": ["1e-3"]}})
    res = run_sweep(other, folder, workers=1, figures=False, show_progress=False, restart=True)
    assert len(res.rows) == 1
    assert (folder / "notes.txt").read_text() == "mine" and (folder / "sub" / "deep.txt").read_text() == "mine too"
    # the restart removed the old heatmaps (certify's), not the user's files
    assert not (folder / "heatmap_rho_U.png").exists()


def test_a_sweep_and_an_audit_never_take_each_others_folders(tmp_path, inline_sweep, capsys):
    from certify.atomic import atomic_dir

    sweep_folder = _copy(inline_sweep, tmp_path / "s")
    assert main(["audit", "--out", str(sweep_folder)]) == ExitCode.BAD_INPUT
    err = capsys.readouterr().err
    assert "certify sweep" in err and "certify audit" in err and len(err.strip().splitlines()) == 1
    assert (sweep_folder / "sweep.csv").read_text() == inline_sweep.csv_path.read_text()
    audit_folder = tmp_path / "a"
    with atomic_dir(audit_folder, command="certify audit") as tmp:
        (tmp / "report.md").write_text("report")
    grid = tmp_path / "g.toml"
    grid.write_text(GRID_TOML)
    assert main(["sweep", str(grid), "--out", str(audit_folder), "--no-figures"]) == ExitCode.BAD_INPUT
    err = capsys.readouterr().err
    assert "certify audit" in err and "--force" in err and (audit_folder / "report.md").read_text() == "report"


def _children(pid: int) -> list[str]:
    from pathlib import Path

    path = Path(f"/proc/{pid}/task/{pid}/children")
    return path.read_text().split() if path.exists() else []


@pytest.mark.slow  # slow: ten 2-worker sweep processes interrupted at start (about 5 s); test_cli's Ctrl-C test is fast
def test_ctrl_c_while_the_workers_start_exits_130_without_a_traceback(tmp_path):
    # a Ctrl-C reaches the whole process group: workers still importing certify (about a second, before they
    # ignore SIGINT) printed KeyboardInterrupt tracebacks; they now start with SIGINT ignored.  The Ctrl-C is
    # sent once both workers exist (and multiprocessing's resource tracker: 3 children), while they import
    import os
    import signal
    import subprocess
    import sys
    import time

    grid = tmp_path / "g.toml"
    grid.write_text(BIG_GRID_TOML)
    for attempt, delay in enumerate((0.05, 0.1, 0.15, 0.2, 0.25)):  # on main 8 of 10 such runs printed one
        out = tmp_path / f"o{attempt}"
        proc = subprocess.Popen(
            [sys.executable, "-m", "certify", "sweep", str(grid), "--out", str(out), "--workers", "2", "--no-figures"],
            stderr=subprocess.PIPE,
            stdout=subprocess.DEVNULL,
            text=True,
            start_new_session=True,  # its own process group, which the Ctrl-C goes to, as from a terminal
            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
        )
        deadline = time.monotonic() + 60
        while len(_children(proc.pid)) < 3 and time.monotonic() < deadline and proc.poll() is None:
            time.sleep(0.01)
        time.sleep(delay)
        os.killpg(proc.pid, signal.SIGINT)
        err = proc.communicate(timeout=60)[1]
        assert proc.returncode == 130 and "Traceback" not in err, (attempt, proc.returncode, err[-2000:])
        assert "interrupted" in err.strip().splitlines()[-1]


@pytest.mark.parametrize("failure", [OSError("refused"), ValueError("bad address"), AssertionError()])
def test_a_scheduler_that_cannot_be_reached_is_bad_input_not_an_internal_error(monkeypatch, failure):
    """Whatever distributed's Client raises on connecting (its loop runner asserts when its event-loop thread did not
    start in time, seen on a loaded machine), --scheduler is refused with one line naming the address."""
    import distributed

    from certify.errors import ParameterError
    from certify.sweep import executors

    def refuse(*args, **kwargs):
        raise failure

    monkeypatch.setattr(distributed, "Client", refuse)
    with pytest.raises(ParameterError, match=r"^--scheduler 'tcp://127\.0\.0\.1:1': cannot connect"):
        executors.connect("tcp://127.0.0.1:1")
