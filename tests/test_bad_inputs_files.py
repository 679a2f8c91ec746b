"""The bad-input table, continued (issue 22): special files, foreign folders, forged sweep folders, non-ASCII digits.

The same contract as ``tests/test_bad_inputs.py`` (whose helpers it reuses): exit 2, one stderr line naming
the problem, one JSON error document under ``--json``, no traceback, and nothing left behind or touched.
Cases run in-process through ``certify.cli.app.main``, except the few that hand certify a FIFO or /dev/zero:
those run in a subprocess with a timeout, because a read that blocks on a FIFO, or reads /dev/zero until memory
runs out, would take the test process down with it.
"""

from __future__ import annotations

import hashlib
import json
import os
import stat
from collections.abc import Callable
from pathlib import Path

import pytest
from cli_runner import run_in_process, run_subprocess
from test_bad_inputs import (  # the shared helpers of the first table
    GOOD_GRID,
    PAPER_CERT,
    SYSTEM,
    Bad,
    assert_refused_cleanly,
    both,
    cert,
    good_model,  # noqa: F401 - the session fixture, used by the cases that name {model}
    matrices,
    model,
    user_file,
    write,
)

RHO = '[certificate]\nrho = ["0.1", "4"]\n'
FILE_CASES: list = []


#: the subprocess rows that stay in the fast tier: one FIFO and one /dev/zero (the stat-before-open refusal of
#: certify/input_files.py); the others are the same refusal through each other command
FAST_PROCESS = ("verify-fifo", "verify-dev-zero")


def case(id: str, *argv: str, needles=(), setup=None, code: int = 2, process: bool = False) -> None:
    """A row of this table; ``process``: run it in a subprocess (it hands certify a FIFO)."""
    needles = (needles,) if isinstance(needles, str) else tuple(needles)
    # slow: a process start per row (about 1 s each); FAST_PROCESS keeps the refusal itself in the fast tier
    marks = [pytest.mark.slow] if process and id not in FAST_PROCESS else []
    FILE_CASES.append(pytest.param(Bad(tuple(argv), needles, setup, code), process, id=id, marks=marks))


# --------------------------------------------------------------------------- files the cases start from
def fifo(name: str) -> Callable[[Path], None]:
    def setup(cwd: Path) -> None:
        (cwd / name).parent.mkdir(parents=True, exist_ok=True)
        os.mkfifo(cwd / name)

    return setup


def link(name: str, to: str) -> Callable[[Path], None]:
    def setup(cwd: Path) -> None:
        (cwd / name).parent.mkdir(parents=True, exist_ok=True)
        (cwd / name).symlink_to(to)

    return setup


def sparse(name: str, size: int, start: str = "{}") -> Callable[[Path], None]:
    """A file of ``size`` bytes that uses no disk (past the read cap of certify.input_files)."""

    def setup(cwd: Path) -> None:
        (cwd / name).write_text(start)
        os.truncate(cwd / name, size)

    return setup


def folder_of(command: str, name: str = "S", files: dict | None = None) -> Callable[[Path], None]:
    """An output folder made by ``command``: its marker lists ``files`` (name -> content)."""

    def setup(cwd: Path) -> None:
        from certify.output_marker import write_marker

        files_ = files or {"out.txt": "certify's output\n"}
        (cwd / name).mkdir()
        for rel, content in files_.items():
            (cwd / name / rel).write_text(content)
        write_marker(cwd / name, command)

    return setup


def edit(rel: str, content: str) -> Callable[[Path], None]:
    def setup(cwd: Path) -> None:
        (cwd / rel).write_text(content)

    return setup


def sweep_folder(csv: bytes | None = None, grid_json: bytes | None = None, name: str = "S") -> Callable[[Path], None]:
    """A sweep folder of GOOD_GRID as certify sweep makes it (one certified row), then ``csv`` / ``sweep.json``."""

    def setup(cwd: Path) -> None:
        from certify.output_marker import write_marker
        from certify.sweep.config import load_sweep_config
        from certify.sweep.point import COLUMN_MEANING
        from certify.sweep.store import COMMAND, CSV_NAME, GRID_NAME, OWN_NAMES, csv_text

        (cwd / "grid.toml").write_text(GOOD_GRID)
        config = load_sweep_config(cwd / "grid.toml")
        out = cwd / name
        out.mkdir()
        write_marker(out, COMMAND, dict.fromkeys(OWN_NAMES))
        identity = {"title": config.title, "grid": config.identity(), "columns": COLUMN_MEANING}
        (out / GRID_NAME).write_bytes(grid_json if grid_json is not None else json.dumps(identity).encode())
        (out / CSV_NAME).write_bytes(csv if csv is not None else csv_text([]).encode())

    return setup


def sweep_file_to(rel: str, make: Callable[[Path], None]) -> Callable[[Path], None]:
    def setup(cwd: Path) -> None:
        (cwd / "S" / rel).unlink()
        make(cwd / "S" / rel)

    return setup


FULLWIDTH_10, ARABIC_10, DEVANAGARI_4 = "\uff11\uff10", "\u0661\u0660", "\u096a"

# --------------------------------------------------------------------------- special files as input
# (in a subprocess: before the fix, /dev/zero was read until memory ran out)
for command in ("verify", "jsr", "audit", "sweep"):
    case(f"{command}-dev-zero", command, "/dev/zero", needles=("/dev/zero", "character device"), process=True)
for command in ("verify", "region"):
    case(
        f"{command}-link-to-dev-zero",
        command,
        "z",
        setup=link("z", "/dev/zero"),
        needles=("z", "character device"),
        process=True,
    )
case("verify-dev-zero-json", "verify", "/dev/zero", "--json", needles=("/dev/zero", "character device"), process=True)
case("verify-fifo", "verify", "c.json", setup=fifo("c.json"), needles=("c.json", "FIFO"), process=True)
case("jsr-fifo", "jsr", "m.json", setup=fifo("m.json"), needles=("m.json", "FIFO"), process=True)
case("audit-fifo", "audit", "a.toml", setup=fifo("a.toml"), needles=("a.toml", "FIFO"), process=True)
case("sweep-fifo", "sweep", "g.toml", setup=fifo("g.toml"), needles=("g.toml", "FIFO"), process=True)
case(
    "coverage-model-json-fifo",
    "coverage",
    "m",
    setup=model(lambda f: ((f / "model.json").unlink(), os.mkfifo(f / "model.json"))),
    needles=("model.json", "FIFO"),
    process=True,
)
case(
    "coverage-weights-dev-zero",
    "coverage",
    "m",
    setup=model(lambda f: ((f / "weights.npz").unlink(), (f / "weights.npz").symlink_to("/dev/zero"))),
    needles=("weights.npz", "character device"),
)
case("coverage-dataset-dev-zero", "coverage", "{model}", "--dataset", "/dev/zero", needles=("/dev/zero", "device"))
case(
    "verify-65-MiB-certificate",
    "verify",
    "c.json",
    setup=sparse("c.json", 65 * 2**20),
    needles=("c.json", "68157440 bytes", "64 MiB"),
)
case("audit-65-MiB-config", "audit", "a.toml", setup=sparse("a.toml", 65 * 2**20, ""), needles=("a.toml", "64 MiB"))
case("jsr-65-MiB-matrices", "jsr", "m.json", setup=sparse("m.json", 65 * 2**20), needles=("m.json", "64 MiB"))
case(
    "audit-config-names-a-fifo-student",
    "audit",
    "a.toml",
    setup=both(write("a.toml", SYSTEM + RHO + '[student]\nmodel = "m"\n'), fifo("m")),
    needles=("m",),
    process=True,
)

# --------------------------------------------------------------------------- --out FILE: only a file certify wrote
NOTES = "the user's notes\n"
for id_, setup, needles in [
    ("users-file", user_file("notes.txt"), ("notes.txt", "not a file certify wrote")),
    ("json-of-another-tool", write("notes.txt", '{"schema": "other/1"}'), ("notes.txt", "not a file certify wrote")),
    ("link-to-users-file", both(user_file("mine.txt"), link("notes.txt", "mine.txt")), ("notes.txt", "symbolic link")),
    ("fifo", fifo("notes.txt"), ("notes.txt", "FIFO")),
]:
    case(f"interval--out-{id_}", "interval", "--out", "notes.txt", "--budget", "1", setup=setup, needles=needles)
    case(
        f"interval--out-{id_}-force-still-refused" if id_ == "fifo" else f"interval--out-{id_}-json",
        "interval",
        "--out",
        "notes.txt",
        "--budget",
        "1",
        *(["--force"] if id_ == "fifo" else ["--json"]),
        setup=setup,
        needles=needles,
    )
case("interval--out-dev-null", "interval", "--out", "/dev/null", "--force", needles=("/dev/null", "character device"))
case(
    "interval--out-dotdot-after-a-missing-folder",
    "interval",
    "--out",
    "../cwd/sub/../c.json",
    needles=("--out", "sub does not exist", "'..'"),
)
case(
    "train--save-dataset-users-file",
    "train",
    "--fast",
    "--save-dataset",
    "d.npz",
    setup=user_file("d.npz"),
    needles=("--save-dataset", "d.npz", "not a file certify wrote"),
)
case(
    "train--save-dataset-suffix-appended",  # certify writes d.npz for 'd': the check names the same file
    "train",
    "--fast",
    "--save-dataset",
    "d",
    setup=user_file("d.npz"),
    needles=("--save-dataset", "d.npz", "not a file certify wrote"),
)

# --------------------------------------------------------------------------- foreign folders
for command, argv in [
    ("audit", ("audit", "--out", "S")),
    ("region", ("region", "--out", "S")),
    ("train", ("train", "--fast", "--out", "S")),
    ("simulate", ("simulate", "step", "--out", "S")),
    ("evaluate", ("evaluate", "{model}", "--out", "S")),
    ("paper-check", ("paper-check", "--student", "{model}", "--out", "S")),
]:
    case(
        f"{command}--out-a-sweep-folder",
        *argv,
        setup=folder_of("certify sweep"),
        needles=("--out", "certify sweep", f"certify {command}", "--force"),
    )
case(
    "sweep--out-an-audit-folder",
    "sweep",
    "grid.toml",
    "--out",
    "S",
    setup=both(write("grid.toml", GOOD_GRID), folder_of("certify audit")),
    needles=("--out", "certify audit", "certify sweep"),
)
case(
    "audit--out-an-older-certify-folder",
    "audit",
    "--out",
    "S",
    setup=both(
        write("S/report.md", "old report\n"), write("S/.certify-output", '{"created_by": "certify", "what": "output"}')
    ),
    needles=("--out", "older certify", "--force"),
)
case(
    "audit--out-an-edited-report",
    "audit",
    "--out",
    "S",
    setup=both(folder_of("certify audit", files={"report.md": "certify's\n"}), edit("S/report.md", "my edits\n")),
    needles=("--out", "report.md was changed"),
)
case(
    "audit--out-a-link-to-an-audit-folder",
    "audit",
    "--out",
    "L",
    setup=both(folder_of("certify audit"), link("L", "S")),
    needles=("--out", "symbolic link"),
)
case(
    "sweep-resume-csv-replaced-by-a-link",  # a marker naming sweep.csv cannot make a user's link certify's
    "sweep",
    "grid.toml",
    "--out",
    "S",
    setup=both(sweep_folder(), sweep_file_to("sweep.csv", lambda p: p.symlink_to("../grid.toml"))),
    needles=("--out", "sweep.csv", "changed after `certify sweep` wrote it"),
)

# --------------------------------------------------------------------------- forged or corrupt sweep folders
for id_, csv, grid_json, needles in [
    ("binary-csv", bytes(range(256)) * 4, None, ("sweep.csv", "not UTF-8")),
    ("nul-in-csv", b"k1,k2,Tc\x00\n", None, ("sweep.csv", "not a certify sweep CSV")),
    ("csv-of-another-tool", b"a,b\n1,2\n", None, ("sweep.csv", "not a certify sweep CSV")),
    ("truncated-json", None, b'{"title": "x", "grid": {', ("sweep.json", "not a sweep description")),
    ("deep-json", None, b"[" * 50000 + b"]" * 50000, ("sweep.json", "not a sweep description")),
    ("json-without-grid", None, b'{"title": "x"}', ("sweep.json", "no grid")),
    ("binary-json", None, bytes(range(256)), ("sweep.json", "not UTF-8")),
]:
    case(
        f"sweep-resume-{id_}",
        "sweep",
        "grid.toml",
        "--out",
        "S",
        "--no-figures",
        setup=sweep_folder(csv, grid_json),
        needles=needles,
    )
case(
    "sweep-resume-csv-is-dev-zero",
    "sweep",
    "grid.toml",
    "--out",
    "S",
    setup=both(sweep_folder(), sweep_file_to("sweep.csv", lambda p: p.symlink_to("/dev/zero"))),
    needles=("sweep.csv",),
    process=True,
)
case(
    "sweep-resume-csv-is-a-fifo",
    "sweep",
    "grid.toml",
    "--out",
    "S",
    setup=both(sweep_folder(), sweep_file_to("sweep.csv", os.mkfifo)),
    needles=("sweep.csv",),
    process=True,
)

# --------------------------------------------------------------------------- non-ASCII digits and underscores
for flag, value in [("--k1", FULLWIDTH_10), ("--k2", ARABIC_10), ("--Tc", "1e-4_0"), ("--k1", "1_0")]:
    case(f"interval{flag}-{value}", "interval", f"{flag}={value}", needles=(flag, value, "ASCII digits"))
case("interval--rho-fullwidth", "interval", "--rho", "\uff10.1", "4", needles=("--rho", "ASCII digits"))
case("interval--delta-arabic-indic", "interval", "--delta", "\u0660.1", needles=("--delta", "ASCII digits"))
case("interval--budget-fullwidth", "interval", "--budget", "\uff15", needles=("--budget", "\uff15"))
case("interval--budget-underscore", "interval", "--budget", "1_0", needles=("--budget", "1_0"))
case("audit--k1-arabic-indic", "audit", "--k1", ARABIC_10, needles=("--k1", "ASCII digits"))
case("audit--rho-devanagari", "audit", "--rho", "0.1", DEVANAGARI_4, needles=("--rho HI", "ASCII digits"))
case("audit--budget-arabic-indic-json", "audit", "--budget", "\u0665", "--json", needles="--budget")
case("region--clip-fullwidth", "region", "--clip", "\uff10.5", "12", needles=("--clip", "ASCII digits"))
case("region--a-underscore", "region", "--a", "0.1", "0_9", needles=("--a", "ASCII digits"))
case("jsr--degree-fullwidth", "jsr", "m.json", "--degree", "\uff14", setup=matrices({"matrices": [[["1/2"]]]}))
case("jsr--seconds-arabic-indic", "jsr", "m.json", "--seconds", "\u0663", setup=matrices({"matrices": [[["1"]]]}))
case(
    "sweep--max-points-arabic-indic",
    "sweep",
    "grid.toml",
    "--max-points",
    ARABIC_10,
    setup=write("grid.toml", GOOD_GRID),
)
case("train--epochs-fullwidth", "train", "--epochs", "\uff15", needles=("--epochs", "\uff15"))
case("train--seed-underscore", "train", "--seed", "1_0", needles=("--seed", "1_0"))
case("coverage--trajectories-fullwidth", "coverage", "{model}", "--trajectories", "\uff14", needles="--trajectories")
case(
    "coverage--min-coverage-arabic-indic", "coverage", "{model}", "--min-coverage", "\u0660.9", needles="--min-coverage"
)
case("coverage--seed-devanagari", "coverage", "{model}", "--seed", DEVANAGARI_4, needles="--seed")
for flag, value in [
    ("--horizon", "\uff15"),
    ("--noise", "1e-4_0"),
    ("--L", "19\u0660\u0660\u0660"),
    ("--Tc", ARABIC_10),
]:
    case(f"simulate-step{flag}-{value}", "simulate", "step", flag, value, needles=(flag, "ASCII digits"))
case("simulate-step--d-fullwidth", "simulate", "step", "--d", "\uff15:8", needles=("--d", "ASCII digits"))
for key, toml in [
    ("system.k1", SYSTEM.replace('"10"', f'"{FULLWIDTH_10}"') + RHO),
    ("system.Tc", SYSTEM.replace('"1e-4"', '"1e-\u0664"') + RHO),
    ("certificate.rho", SYSTEM + '[certificate]\nrho = ["0.1", "4_0"]\n'),
]:
    case(f"audit-config-{key}-not-ascii", "audit", "a.toml", setup=write("a.toml", toml), needles=(key, "ASCII digits"))
case(
    "sweep-grid-Tc-fullwidth",
    "sweep",
    "grid.toml",
    setup=write("grid.toml", GOOD_GRID.replace('"1e-4"', '"1e-\uff14"')),
    needles=("grid.Tc[0]", "ASCII digits"),
)
for where, doc in [
    ("system.k1", json.loads(cert(system={**PAPER_CERT["system"], "k1": FULLWIDTH_10}))),
    ("system.k2", json.loads(cert(system={**PAPER_CERT["system"], "k2": ARABIC_10 + "0"}))),
    ("rho[1]", json.loads(cert(rho=[PAPER_CERT["rho"][0], "\u096a"]))),
    ("P[0][0]", json.loads(cert(P=[["1_0", *PAPER_CERT["P"][0][1:]], *PAPER_CERT["P"][1:]]))),
]:
    case(f"verify-{where}-not-ascii", "verify", "c.json", setup=write("c.json", json.dumps(doc)), needles=(where,))
case(
    "jsr-entry-fullwidth",
    "jsr",
    "m.json",
    setup=matrices({"matrices": [[["\uff11/2"]]]}),
    needles=("matrices[0][0][0]", "ASCII digits"),
)


# --------------------------------------------------------------------------- running a case
def snapshot(root: Path) -> dict[str, str]:
    """Every entry below ``root`` (links and special files by kind, never opened), files by content hash."""
    out = {}
    for path in sorted(root.rglob("*")):
        rel = path.relative_to(root).as_posix()
        mode = os.lstat(path).st_mode
        if stat.S_ISLNK(mode):
            out[rel] = "link -> " + os.readlink(path)
        elif stat.S_ISDIR(mode):
            out[rel] = "dir"
        elif not stat.S_ISREG(mode):
            out[rel] = f"special {stat.S_IFMT(mode):o}"
        else:
            digest = hashlib.sha256()
            with open(path, "rb") as fh:
                for block in iter(lambda: fh.read(1 << 20), b""):
                    digest.update(block)
            out[rel] = f"{os.path.getsize(path)} {digest.hexdigest()}"
    return out


@pytest.mark.parametrize("bad, process", FILE_CASES)
def test_bad_file_input_is_refused_cleanly(bad: Bad, process: bool, good_model: Path, tmp_path: Path):  # noqa: F811
    cwd = tmp_path / "cwd"  # its parent is this test's own folder, so "--out .." never reaches a shared one
    cwd.mkdir()
    if bad.setup is not None:
        bad.setup(cwd)
    argv = [a.replace("{model}", str(good_model)) for a in bad.argv]
    before = snapshot(tmp_path)
    run = run_subprocess if process else run_in_process
    assert_refused_cleanly(bad, argv, run(argv, cwd, 20.0))  # 20 s: a refusal takes well under one
    assert snapshot(tmp_path) == before, f"the working folder changed (something left behind or touched): {argv}"


def test_the_table_covers_the_classes_of_issue_22():
    ids = [p.id for p in FILE_CASES]
    assert len(ids) == len(set(ids)), "case ids must be unique"
    for needle in ("dev-zero", "fifo", "65-MiB", "--out-a-sweep-folder", "sweep-resume-", "fullwidth", "arabic"):
        assert sum(needle in i for i in ids) >= 2, needle
    assert sum(p.values[1] for p in FILE_CASES) <= 15  # subprocesses (FIFOs, /dev/zero) kept few
    assert all(p.values[1] for p in FILE_CASES if p.id in FAST_PROCESS) and len(FAST_PROCESS) == 2
