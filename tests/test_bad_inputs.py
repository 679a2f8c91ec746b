"""The adversarial bad-input campaign, as a table: every command refuses bad input the same way.

Each case runs the ``certify`` command line in-process (``tests/cli_runner.py``: the CLI entry point with
its streams captured; a handful of cases, ``REAL_PROCESS``, also as a real ``python -m certify`` process),
in its own empty working folder, and asserts the CLI contract (README "Commands", ``certify/cli/app.py``):

* the documented exit code (2: bad input), never 1 (refuted) or 101 (internal error), and no hang
  (a per-case timeout; nothing bad should take more than a few seconds);
* stderr is one line, ``certify CMD: error: ...``, naming the problem (the flag, key or file) and, where
  useful, the value; no ``Traceback``;
* with ``--json``: stdout is exactly one JSON document ``{"error": ..., "exit_code": 2}`` (the same message
  as stderr); without it, stdout is empty;
* nothing is left behind: the working folder holds exactly what it held before (a user's file in a refused
  ``--out`` folder is untouched, no half-written output, no stray parent folder such as ``build/``).

Cases whose failure is a defect in code this suite does not own are marked ``xfail(strict=True)`` with
the reason; fixing the defect turns them into XPASS, i.e. a failure that says "remove the mark".
"""

from __future__ import annotations

import hashlib
import json
import os
import shutil
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest
from cli_runner import run_in_process, run_subprocess
from random_student import write_random_student

REPO = Path(__file__).resolve().parents[1]
PAPER_P = REPO / "audits" / "paper_P.json"
TIMEOUT = 15.0  #: seconds; a bad input should be refused in about one
#: os.access(W_OK) is true for root on /proc, so certify.atomic's writability check passes there
ROOT = hasattr(os, "geteuid") and os.geteuid() == 0


# --------------------------------------------------------------------------- the case table
@dataclass(frozen=True)
class Bad:
    """One bad input: argv (``{model}`` stands for a good trained-model folder),
    what the working folder holds first (``setup(cwd)``), the strings the stderr line must contain."""

    argv: tuple[str, ...]
    needles: tuple[str, ...] = ()
    setup: Callable[[Path], None] | None = None
    code: int = 2
    timeout: float = TIMEOUT
    one_line: bool = True
    forbid: tuple[str, ...] = ()  #: strings stderr must not hold (a known garbled message)


CASES: list = []


def case(
    id: str,
    *argv: str,
    needles=(),
    setup=None,
    defect: str | None = None,
    when: bool = True,
    timeout: float = TIMEOUT,
    one_line: bool = True,
    code: int = 2,
    forbid=(),
) -> None:
    """Add a case; ``defect`` marks it xfail(strict) with that reason (only ``when`` the defect applies)."""
    needles = (needles,) if isinstance(needles, str) else tuple(needles)
    marks = [pytest.mark.xfail(when, strict=True, reason=f"DEFECT: {defect}")] if defect else []
    CASES.append(
        pytest.param(Bad(tuple(argv), needles, setup, code, timeout, one_line, tuple(forbid)), id=id, marks=marks)
    )


# --------------------------------------------------------------------------- files the cases start from
def write(name: str, content: str | bytes) -> Callable[[Path], None]:
    def setup(cwd: Path) -> None:
        path = cwd / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_bytes(content if isinstance(content, bytes) else content.encode("utf-8"))

    return setup


def both(*setups) -> Callable[[Path], None]:
    def setup(cwd: Path) -> None:
        for s in setups:
            s(cwd)

    return setup


def user_folder(name: str = "mine") -> Callable[[Path], None]:
    """A user's non-empty folder (certify must refuse to replace it and leave keep.txt untouched)."""
    return write(f"{name}/keep.txt", "the user's notes\n")


def user_file(name: str = "notes.txt") -> Callable[[Path], None]:
    return write(name, "the user's file\n")


GARBAGE = bytes(range(256)) * 4 + b"\x00\xff" * 100
LONG = "1" * 1500
PAPER_CERT = json.loads(PAPER_P.read_text())


def cert(**change) -> str:
    """The paper's certificate file with fields replaced (None deletes a field)."""
    doc = {**PAPER_CERT, **change}
    return json.dumps({k: v for k, v in doc.items() if v is not None})


def cert_entry(value: str) -> str:
    """The paper's certificate with P[0][0] replaced by ``value``, raw JSON text (NaN, 1e400, a 5000-digit int)."""
    P = [list(row) for row in PAPER_CERT["P"]]
    P[0][0] = "@ENTRY@"
    return json.dumps({**PAPER_CERT, "P": P}).replace('"@ENTRY@"', value, 1)


POLY = {
    "schema": "certify.polynomial/1",
    "matrices": [[["1/2", "0"], ["0", "1/3"]]],
    "coordinates": {"scaling": [["1", "0"], ["0", "1"]], "balancing": [["1", "0"], ["0", "1"]]},
    "degree": 4,
    "basis": [[2, 0], [1, 1], [0, 2]],
    "gamma": "1",
    "scale": "1",
    "Q": [["1", "0", "0"], ["0", "1", "0"], ["0", "0", "1"]],
    "S": [[["15/16", "0", "0"], ["0", "35/36", "0"], ["0", "0", "80/81"]]],
}


def poly(**change) -> str:
    from certify.engine.sos.certificate import MATRICES_COVERAGE

    return json.dumps({**POLY, "coverage": MATRICES_COVERAGE, **change})


SYSTEM = '[system]\nk1 = "10"\nk2 = "100"\nTc = "1e-4"\n'
RHO = '[certificate]\nrho = ["0.1", "4"]\n'
SWEEP_BASE = '[system]\nk1 = "10"\n[certificate]\nrho_L = "0.1"\n'
GOOD_GRID = SWEEP_BASE + '[grid]\nk2 = ["100"]\nTc = ["1e-4"]\n'


def grid(text: str) -> Callable[[Path], None]:
    return write("grid.toml", SWEEP_BASE + "[grid]\n" + text)


def audit_toml(text: str) -> Callable[[Path], None]:
    return write("a.toml", text)


def matrices(value) -> Callable[[Path], None]:
    return write("m.json", value if isinstance(value, (str, bytes)) else json.dumps(value))


# model folders: a copy of the good model, then one defect
def _sidecar(folder: Path) -> dict:
    return json.loads((folder / "model.json").read_text())


def _rehash(side: dict) -> dict:
    """Recompute every digest, so only the edited content itself is wrong (a consistent forgery)."""
    from certify.learn.model import config_digest, model_digest

    if side.get("config") is not None:
        side["config_hash"] = config_digest(side["config"])
    side["model_sha256"] = model_digest(side)
    return side


def model(tamper: Callable[[Path], None] | None = None, name: str = "m") -> Callable[[Path], None]:
    def setup(cwd: Path) -> None:
        shutil.copytree(GOOD_MODEL[0], cwd / name)
        if tamper is not None:
            tamper(cwd / name)

    return setup


def edit_sidecar(fn, rehash: bool = True):
    def tamper(folder: Path) -> None:
        side = _sidecar(folder)
        fn(side)
        (folder / "model.json").write_text(json.dumps(_rehash(side) if rehash else side))

    return tamper


def edit_weights(fn):
    """Change the arrays and rewrite weights.npz with consistent digests (shapes, weights_sha256, model_sha256)."""

    def tamper(folder: Path) -> None:
        from certify.learn.model import ARRAY_NAMES, weights_digest

        arrays = dict(np.load(folder / "weights.npz"))
        fn(arrays)
        np.savez(folder / "weights.npz", **arrays)
        side = _sidecar(folder)
        side["shapes"] = {n: list(arrays[n].shape) for n in ARRAY_NAMES}
        side["weights_sha256"] = weights_digest(arrays)
        (folder / "model.json").write_text(json.dumps(_rehash(side)))

    return tamper


def truncate(name: str, keep: int):
    def tamper(folder: Path) -> None:
        data = (folder / name).read_bytes()
        (folder / name).write_bytes(data[:keep])

    return tamper


def flip_byte(name: str, at: float = 0.5):
    def tamper(folder: Path) -> None:
        data = bytearray((folder / name).read_bytes())
        data[int(len(data) * at)] ^= 0xFF
        (folder / name).write_bytes(bytes(data))

    return tamper


def replace_file(name: str, content: bytes | None):
    def tamper(folder: Path) -> None:
        (folder / name).unlink()
        if content is not None:
            (folder / name).write_bytes(content)

    return tamper


def file_to_dir(name: str):
    def tamper(folder: Path) -> None:
        (folder / name).unlink()
        (folder / name).mkdir()

    return tamper


def set_domain(**change):
    return edit_sidecar(lambda s: s["domain"].update(change))


# datasets: a small valid dataset file, then one defect
def _dataset_parts(n: int = 30):
    from certify.learn.domain import Domain

    rng = np.random.default_rng(0)
    cols = {
        "features": rng.normal(size=(n, 27)),
        "obs": rng.normal(size=(n, 3)),
        "u": rng.normal(size=n),
        "q": rng.normal(size=n),
        "dx2": rng.normal(size=n),
        "a": rng.uniform(0.1, 0.9, n),
        "d": rng.uniform(0, 8, n),
        "traj": np.repeat(np.arange(3), n // 3).astype(np.int64),
        "k": np.arange(n, dtype=np.int64) + 1001,
        "saturated": np.zeros(n, bool),
    }
    meta = {"format": "certify.dataset/1", "n_features": 27, "domain": Domain().as_dict()}
    return cols, np.array([0, 1, 2], dtype=np.int64), meta


def dataset(fn=None, name: str = "d.npz") -> Callable[[Path], None]:
    """A dataset file; ``fn(cols, meta)`` may change columns and metadata in place, or return a new traj_split."""

    def setup(cwd: Path) -> None:
        cols, split, meta = _dataset_parts()
        result = fn(cols, meta) if fn is not None else None
        np.savez(cwd / name, traj_split=split if result is None else result, meta=np.array(json.dumps(meta)), **cols)

    return setup


def drop(key: str, what: str = "cols"):
    def fn(cols, meta):
        (cols if what == "cols" else meta).pop(key)

    return fn


def no_samples(cols, meta):
    for key in list(cols):
        cols[key] = cols[key][:0]


def corrupt_after(tamper):
    def setup(cwd: Path) -> None:
        dataset()(cwd)
        tamper(cwd)

    return setup


def npz_object_array(cwd: Path) -> None:
    cols, split, meta = _dataset_parts()
    cols["features"] = np.array([{"x": 1}] * 30, dtype=object)
    np.savez(cwd / "d.npz", traj_split=split, meta=np.array(json.dumps(meta)), **cols)


def npz_plain_array(cwd: Path) -> None:
    with open(cwd / "d.npz", "wb") as fh:
        np.save(fh, np.zeros((30, 27)))


def pickled(cwd: Path) -> None:
    import pickle

    (cwd / "d.npz").write_bytes(pickle.dumps({"features": [1, 2, 3]}))


# --------------------------------------------------------------------------- the table: certify itself
case("no-command", needles="usage: certify", one_line=False)  # the usage text on purpose: not a defect
case("unknown-command", "bogus", needles=("invalid choice", "'bogus'"))
case("unknown-command-json", "bogus", "--json", needles="invalid choice")
case("json-alone", "--json", needles="--json")
case("unknown-top-flag", "--frobnicate", needles="--frobnicate")

# --------------------------------------------------------------------------- interval
case("interval--k1-missing-value", "interval", "--k1", needles=("--k1", "expected one argument"))
case("interval--Tc-missing-value-json", "interval", "--json", "--Tc", needles=("--Tc", "expected one argument"))
for id_, value, needle in [
    ("nan", "nan", "'nan'"),
    ("inf", "inf", "'inf'"),
    ("minus-inf", "-inf", "'-inf'"),
    ("1e400", "1e400", "400"),
    ("1e-400", "1e-400", "400"),
    ("1500-digits", LONG, "1500 characters"),
    ("negative", "-10", "> 0"),
    ("zero", "0", "> 0"),
    ("empty", "", "got ''"),
    ("blank", "   ", "got ''"),
    ("word", "ten", "'ten'"),
    ("unicode-minus", "1e\u22124", "1e\u22124"),
    ("hex", "0x10", "'0x10'"),
    ("div-by-zero", "1/0", "'1/0'"),
    ("above-1e9", "1e10", "[1e-9, 1e9]"),
    ("41-digits", "1." + "0" * 39 + "1", "40 digits"),
]:
    case(f"interval--k1-{id_}", "interval", f"--k1={value}", needles=("--k1", needle))
case("interval--k2-1e-300-json", "interval", "--k2", "1e-300", "--json", needles=("--k2", "[1e-9, 1e9]"))
case("interval--k1-nan-json", "interval", "--k1", "nan", "--json", needles=("--k1", "'nan'"))
case("interval--rho-reversed", "interval", "--rho", "4", "0.1", needles=("--rho", "[4, 0.1]"))
case("interval--rho-equal", "interval", "--rho", "0.1", "0.1", needles="--rho")
case("interval--rho-one-value", "interval", "--rho", "0.1", needles=("--rho", "expected 2 arguments"))
case("interval--rho-reversed-json", "interval", "--rho", "4", "0.1", "--json", needles="--rho")
case("interval--rho-lo-zero", "interval", "--rho-lo", "0", needles=("--rho-lo", "> 0"))
case("interval--rho-hi-nan", "interval", "--rho-hi", "nan", needles=("--rho-hi", "'nan'"))
case("interval--rho-hi-below-lo", "interval", "--rho-lo", "0.1", "--rho-hi", "0.05", needles=("--rho-hi", "0.05"))
case("interval--rho-and-alias", "interval", "--rho", "0.1", "4", "--rho-lo", "0.1", needles=("--rho", "not both"))
case("interval--lower-without-upper", "interval", "--lower", needles="--lower")
# --system FILE (issue 19): a user's affine family; every defect is one line naming the file, the key and the value
ONE = {"A0": [["1/2"]], "A1": [["1/8"]]}
for id_, content, needles in [
    ("empty", "", ("s.json", "not valid JSON")),
    ("a-list", [1], ("s.json", "A0 and A1", "list")),
    ("non-square", {"A0": [["1", "0"], ["0"]], "A1": [["0", "0"], ["0", "0"]]}, ("A0", "square", "row 1")),
    ("mismatched-sizes", {"A0": [["1"]], "A1": [["0", "0"], ["0", "0"]]}, ("A1 is 2x2", "A0 is 1x1")),
    ("17-states", {"A0": [["0"] * 17] * 17, "A1": [["0"] * 17] * 17}, ("A0", "17 rows", "16")),
    ("empty-A0", {"A0": [], "A1": []}, ("A0", "non-empty", "[]")),
    ("nan-string", {"A0": [["nan"]], "A1": [["0"]]}, ("A0[0][0]", "'nan'")),
    ("NaN-literal", '{"A0": [[NaN]], "A1": [["0"]]}', ("NaN",)),
    ("entry-a-bool", {"A0": [[True]], "A1": [["0"]]}, ("A0[0][0]", "True")),
    ("missing-A1", {"A0": [["1/2"]]}, ("'A1'",)),
    ("unknown-key", {**ONE, "rhoo": 1}, ("'rhoo'",)),
    ("rho-reversed", {**ONE, "rho": ["1", "0"]}, ("rho", "lo <= hi", "[1, 0]")),
    ("states-count", {**ONE, "states": ["a", "b"]}, ("states", "1 states", "2 names")),
    ("scale-zero", {**ONE, "scale": "0"}, ("scale", "> 0")),
]:
    case(
        f"interval--system-{id_}",
        "interval",
        "--system",
        "s.json",
        setup=write("s.json", content if isinstance(content, str) else json.dumps(content)),
        needles=needles,
    )
case(
    "interval--system-toml-nan",
    "interval",
    "--system",
    "s.toml",
    setup=write("s.toml", 'A0 = [[nan]]\nA1 = [["0"]]\n'),
    needles=("s.toml", "A0[0][0]", "'nan'"),
)
case(
    "interval--system-toml-garbage",
    "interval",
    "--system",
    "s.toml",
    setup=write("s.toml", "A0 = [[\n"),
    needles=("s.toml", "TOML"),
)
case("interval--system-missing-file", "interval", "--system", "nope.json", needles="nope.json")
case("interval--system-a-folder", "interval", "--system", "cfg", setup=user_folder("cfg"), needles="cfg")
case(
    "interval--system-and-k1",
    "interval",
    "--system",
    "s.json",
    "--k1",
    "3",
    setup=write("s.json", json.dumps(ONE)),
    needles=("--system", "--k1"),
)
case(
    "interval--system-rho-2e9",
    "interval",
    "--system",
    "s.json",
    "--rho-lo=-2e9",
    setup=write("s.json", json.dumps(ONE)),
    needles=("--rho-lo", "-2000000000", "1e9"),
)
case(
    "interval--system-flag-rho-reversed",
    "interval",
    "--system",
    "s.json",
    "--rho",
    "-1",
    "-2",
    setup=write("s.json", json.dumps(ONE)),
    needles=("--rho HI", "[-1, -2]"),
)
for value in ("0", "nan", "86401"):
    case(f"interval--budget-{value}", "interval", f"--budget={value}", needles=("--budget", value))
case("interval--budget-0-json", "interval", "--budget", "0", "--json", needles="--budget")
case("interval-unknown-flag", "interval", "--bogus", needles="--bogus")
case("interval--out-current-folder", "interval", "--out", ".", needles=("--out", "directory"))
case("interval--out-user-folder", "interval", "--out", "mine", setup=user_folder(), needles=("--out", "mine"))
case("interval--out-under-proc", "interval", "--out", "/proc/x/cert.json", needles=("--out", "/proc/x"))
case("interval--out-dot-json", "interval", "--out", ".", "--json", needles="--out")
case(
    "interval--out-proc-file",
    "interval",
    "--out",
    "/proc/x",
    "--budget",
    "1",
    needles=("--out", "/proc/x"),
    timeout=3,
    when=ROOT,
)

# --------------------------------------------------------------------------- audit: flags
case("audit--k1-nan-json", "audit", "--k1", "nan", "--json", needles="--k1")
case("audit--k2-1500-digits", "audit", "--k2", LONG, needles=("--k2", "1500"))
case("audit--Tc-1e-400-json", "audit", "--Tc", "1e-400", "--json", needles=("--Tc", "400"))
case("audit--Tc-negative", "audit", "--Tc=-1e-4", needles=("--Tc", "> 0"))
case("audit--rho-reversed", "audit", "--rho", "4", "0.1", needles=("--rho", "[4, 0.1]"))
case("audit--rho-missing-value", "audit", "--rho", "0.1", needles=("--rho", "expected 2 arguments"))
case("audit--budget-abc-json", "audit", "--budget", "abc", "--json", needles="--budget")
case("audit-unknown-flag", "audit", "--bogus", needles="--bogus")
case("audit-missing-config", "audit", "nope.toml", needles="nope.toml")
case("audit-config-is-a-folder", "audit", "cfg", setup=user_folder("cfg"), needles=("cfg", "directory"))
case("audit--out-current-folder", "audit", "--out", ".", needles=("--out", "current folder"))
case("audit--out-parent-folder", "audit", "--out", "..", needles=("--out", "current folder"))
case("audit--out-a-file", "audit", "--out", "notes.txt", setup=user_file(), needles=("--out", "notes.txt"))
case(
    "audit--out-user-folder", "audit", "--out", "mine", setup=user_folder(), needles=("--out", "mine", "did not create")
)
case("audit--out-user-folder-json", "audit", "--out", "mine", "--json", setup=user_folder(), needles="--out")
case(
    "audit--out-proc", "audit", "--out", "/proc/x", "--budget", "1", needles=("--out", "/proc/x"), timeout=3, when=ROOT
)

# --------------------------------------------------------------------------- audit: config files
for id_, text, needles in [
    ("toml-syntax-error", SYSTEM + RHO + "[observer\n", ("a.toml", "malformed TOML", "line 7")),
    ("toml-syntax-error-line-48", "\n" * 47 + "k1 = = 3\n", ("a.toml", "line 48")),
    ("toml-duplicate-key", SYSTEM + 'k1 = "20"\n' + RHO, ("a.toml", "malformed TOML")),
    ("toml-duplicate-table", SYSTEM + RHO + SYSTEM, ("a.toml", "system")),
    ("empty-file", "", ("a.toml", "system.k1", "missing")),
    ("unknown-key", SYSTEM.replace("Tc =", "Tc_s =") + RHO, ("system.Tc_s", "unknown key")),
    ("unknown-table", SYSTEM + RHO + "[foo]\nx = 1\n", ("foo", "unknown")),
    ("k1-a-list", SYSTEM.replace('"10"', '["10"]') + RHO, ("system.k1", "list")),
    ("k2-a-bool", SYSTEM.replace('"100"', "true") + RHO, ("system.k2", "bool")),
    ("k2-a-date", SYSTEM.replace('"100"', "1979-05-27") + RHO, ("system.k2", "date")),
    ("Tc-nan", SYSTEM.replace('"1e-4"', "nan") + RHO, ("system.Tc", "nan")),
    ("Tc-1e-400", SYSTEM.replace('"1e-4"', '"1e-400"') + RHO, ("system.Tc", "400")),
    ("k1-1500-digits", SYSTEM.replace('"10"', f'"{LONG}"') + RHO, ("system.k1", "1500")),
    ("k1-out-of-domain", SYSTEM.replace('"10"', '"1e10"') + RHO, ("system.k1", "[1e-9, 1e9]")),
    ("k2-negative", SYSTEM.replace('"100"', '"-100"') + RHO, ("system.k2", "> 0")),
    ("missing-system", RHO, ("system.k1", "missing")),
    ("missing-rho", SYSTEM, ("certificate.rho", "missing")),
    ("rho-a-string", SYSTEM + '[certificate]\nrho = "0.1, 4"\n', ("certificate.rho", "list")),
    ("rho-three-values", SYSTEM + '[certificate]\nrho = ["0.1", "4", "5"]\n', ("certificate.rho", "3 values")),
    ("rho-reversed", SYSTEM + '[certificate]\nrho = ["4", "0.1"]\n', ("certificate.rho", "rho_L < rho_U")),
    # domain edges (issue 22): a config's rho is checked against the domain when loaded, like --rho
    ("rho-1e300", SYSTEM + '[certificate]\nrho = ["0.1", "1e300"]\n', ("certificate.rho[1]", "[1e-9, 1e9]")),
    ("rho-1e-12", SYSTEM + '[certificate]\nrho = ["1e-12", "4"]\n', ("certificate.rho[0]", "[1e-9, 1e9]")),
    (
        "rho-box-beyond-the-domain",
        SYSTEM + RHO + '[plant]\na_range = ["1e8", "1e9"]\nd_range = ["0", "8"]\n[student]\nclip = ["0.5", "12"]\n',
        ("plant.a_range x student.clip", "12000000000", "[1e-9, 1e9]"),
    ),
    ("P-missing-file", SYSTEM + RHO + 'P = "nonexist.json"\n', ("certificate.P", "nonexist.json")),
    ("P-an-int", SYSTEM + RHO + "P = 5\n", ("certificate.P", "string")),
    ("P-non-symmetric", SYSTEM + RHO + 'P = "p.json"\n', ("certificate.P", "symmetric")),
    ("u_max-negative", SYSTEM + RHO + '[actuator]\nu_max = "-5"\n', ("actuator.u_max", "> 0")),
    ("u_max-1e300", SYSTEM + RHO + '[actuator]\nu_max = "1e300"\n', ("actuator.u_max", "[1e-9, 1e9]")),
    ("observer-L-empty", SYSTEM + RHO + "[observer]\nL = []\n", ("observer.L", "at least 1")),
    ("observer-L-negative", SYSTEM + RHO + '[observer]\nL = ["-1"]\n', ("observer.L[0]", "> 0")),
    ("observer-L-1e300", SYSTEM + RHO + '[observer]\nL = ["1e300"]\n', ("observer.L[0]", "[1e-9, 1e9]")),
    ("observer-a-1e300", SYSTEM + RHO + '[observer]\nL = ["100"]\na = ["1e300"]\n', ("observer.a[0]", "[1e-9, 1e9]")),
    ("observer-without-L", SYSTEM + RHO + '[observer]\na = ["1"]\n', ("observer.L", "missing")),
    ("residuals-incomplete", SYSTEM + RHO + '[residuals]\nnu_bar = "1"\n', ("residuals.eps_u_bar", "missing")),
    (
        "residuals-negative",
        SYSTEM + RHO + '[residuals]\nnu_bar = "-1"\neps_u_bar = "1"\na_max = "1"\n',
        ("residuals.nu_bar", ">= 0"),
    ),
    (
        "student-dataset-without-model",
        SYSTEM + RHO + '[student]\ndataset = "d.npz"\n',
        ("student.dataset", "student.model"),
    ),
    ("student-model-missing", SYSTEM + RHO + '[student]\nmodel = "nonexist"\n', ("student.model", "nonexist")),
    ("reporting-unknown-key", SYSTEM + RHO + '[reporting]\nfoo = "x"\n', ("reporting.foo", "unknown key")),
    ("reporting-an-int", SYSTEM + RHO + "[reporting]\ntiming = 5\n", ("reporting.timing", "string")),
    ("title-empty", 'title = ""\n' + SYSTEM + RHO, ("title", "empty")),
]:
    setup = audit_toml(text)
    if id_ == "P-non-symmetric":
        setup = both(setup, write("p.json", cert(P=[["1", "2", "0"], ["0", "1", "0"], ["0", "0", "1"]])))
    case(f"audit-config-{id_}", "audit", "a.toml", setup=setup, needles=needles)
case(
    "audit-config-unknown-key-json",
    "audit",
    "a.toml",
    "--json",
    setup=audit_toml(SYSTEM.replace("k2 =", "K2 =") + RHO),
    needles="system.K2",
)
case("audit-config-binary", "audit", "a.toml", setup=write("a.toml", GARBAGE), needles="a.toml")
case(
    "audit-config-latin1",
    "audit",
    "a.toml",
    setup=write("a.toml", 'title = "caf\xe9"\n'.encode("latin-1")),
    needles=("a.toml", "cannot read", "not UTF-8"),
)
case(
    "audit-config-P-truncated",
    "audit",
    "a.toml",
    setup=both(audit_toml(SYSTEM + RHO + 'P = "p.json"\n'), write("p.json", json.dumps(PAPER_CERT, indent=1)[:700])),
    needles=("certificate.P", "p.json", "not valid JSON"),
    forbid=(" at at ",),
)
case(
    "audit-config-residuals-1e300",
    "audit",
    "a.toml",
    setup=audit_toml(SYSTEM + RHO + '[residuals]\nnu_bar = "1e300"\neps_u_bar = "1e300"\na_max = "1e300"\n'),
    needles="residuals",
    timeout=5,
)
case(
    "audit-config-student-model-corrupt",
    "audit",
    "a.toml",
    "--budget",
    "3",
    setup=both(audit_toml(SYSTEM + RHO + '[student]\nmodel = "m"\n'), model(flip_byte("weights.npz"))),
    needles=("weights.npz",),
    timeout=5,
)
case(
    "audit-config-student-dataset-garbage",
    "audit",
    "a.toml",
    "--budget",
    "3",
    setup=both(
        audit_toml(SYSTEM + RHO + '[student]\nmodel = "m"\ndataset = "d.npz"\n'), model(), write("d.npz", GARBAGE)
    ),
    needles=("d.npz",),
    timeout=5,
)

# --------------------------------------------------------------------------- verify
case("verify-no-file", "verify", needles="CERT.json")
case("verify-no-file-json", "verify", "--json", needles="CERT.json")
case("verify-missing-file", "verify", "nope.json", needles="nope.json")
case("verify-a-folder", "verify", "cfg", setup=user_folder("cfg"), needles=("cfg", "directory"))
case("verify-unknown-flag", "verify", "c.json", "--bogus", setup=write("c.json", cert()), needles="--bogus")
for id_, content, needles in [
    ("empty", "", ("c.json", "not valid JSON")),
    ("binary-garbage", GARBAGE, ("c.json", "UTF-8")),
    ("utf8-bom", "\ufeff" + cert(), ("c.json", "BOM")),
    ("a-list", "[1, 2, 3]", ("c.json", "JSON object")),
    ("duplicate-key", cert()[:-1] + ', "schema": "certify.certificate/1"}', ("duplicate key", "schema")),
    ("NaN", cert_entry("NaN"), "NaN"),
    ("NaN-string", cert_entry('"NaN"'), ("P[0][0]", "'NaN'")),
    ("huge-exponent", cert_entry('"1e999999"'), ("P[0][0]", "exponent")),
    ("1e400-float", cert_entry("1e400"), ("P[0][0]", "400 digits")),
    ("5000-digit-int", cert_entry("1" + "0" * 5000), ("5001 characters",)),
    ("deep-nesting", "[" * 100000 + "]" * 100000, ("c.json", "nested too deeply")),
    ("unknown-schema", cert(schema="other/9"), ("c.json", "'other/9'")),
    ("missing-system", cert(system=None), "'system'"),
    ("k1-negative", cert(system={"k1": "-10", "k2": "100", "Tc": "1e-4"}), ("k1", "> 0")),
    ("k1-1e300", cert(system={"k1": "1e300", "k2": "100", "Tc": "1e-4"}), ("k1", "[1e-9, 1e9]")),
    ("k1-a-bool", cert(system={"k1": True, "k2": "100", "Tc": "1e-4"}), ("system.k1", "True")),
    ("rho-reversed", cert(rho=["4", "0.1"]), ("rho", "lower < upper")),
    ("rho-a-string", cert(rho="0.1,4"), ("rho", "list")),
    ("P-2x2", cert(P=[["1", "0"], ["0", "1"]]), ("P", "3x3")),
    ("P-ragged", cert(P=[["1", "0", "0"], ["0", "1"], ["0", "0", "1"]]), ("P", "row 1")),
    ("P-300x300", cert(P=[["1" if i == j else "0" for j in range(300)] for i in range(300)]), ("P", "300 rows")),
    ("P-non-symmetric", cert(P=[["1", "2", "0"], ["0", "1", "0"], ["0", "0", "1"]]), ("P", "symmetric", "P[0][1]")),
    ("polynomial-missing-fields", json.dumps({"schema": "certify.polynomial/1"}), "missing field"),
    ("polynomial-degree-1e6", poly(degree=10**6), ("degree", "1000000")),
    ("polynomial-degree-a-string", poly(degree="4"), ("degree", "'4'")),
    ("polynomial-Q-non-symmetric", poly(Q=[["1", "2", "0"], ["0", "1", "0"], ["0", "0", "1"]]), ("Q", "symmetric")),
    ("polynomial-basis-exponent-1e9", poly(basis=[[10**9, 0], [1, 1], [0, 2]]), ("basis[0][0]", "1000000000")),
    ("polynomial-gamma-1e400", poly(gamma="1e400"), ("gamma", "400")),
    ("polynomial-no-matrices", poly(matrices=[]), "matrices"),
    ("region-missing-fields", json.dumps({"schema": "certify.region/1"}), "missing field"),
]:
    case(f"verify-{id_}", "verify", "c.json", setup=write("c.json", content), needles=needles)
case(
    "verify-truncated",
    "verify",
    "c.json",
    setup=write("c.json", json.dumps(PAPER_CERT, indent=1)[:700]),
    needles=("c.json", "not valid JSON"),
    forbid=(" at at ",),
)
case("verify-NaN-json", "verify", "c.json", "--json", setup=write("c.json", cert_entry("NaN")), needles="NaN")
case("verify-garbage-json", "verify", "c.json", "--json", "--exact", setup=write("c.json", GARBAGE), needles="c.json")
case("verify-missing-json", "verify", "nope.json", "--json", needles="nope.json")

# --------------------------------------------------------------------------- jsr
M2 = [["1/2", "0"], ["0", "1/2"]]
case("jsr-no-file", "jsr", needles="FILE.json")
case("jsr-missing-file", "jsr", "nope.json", needles="nope.json")
case("jsr-a-folder", "jsr", "cfg", setup=user_folder("cfg"), needles="cfg")
for id_, content, needles in [
    ("empty", "", ("m.json", "not valid JSON")),
    ("binary-garbage", GARBAGE, "m.json"),
    ("truncated", '{"matrices": [[["0.5"', ("m.json", "not valid JSON")),
    ("a-list", [1], "JSON object"),
    ("NaN", '{"matrices": [[[NaN]]]}', "NaN"),
    ("duplicate-key", '{"matrices": [[["1"]]], "matrices": [[["2"]]]}', ("duplicate key", "matrices")),
    ("unknown-field", {"matrices": [M2], "extra": 1}, ("'extra'",)),
    ("wrong-schema", {"foo": 1}, "'foo'"),
    ("no-matrices", {"matrices": []}, ("matrices", "non-empty")),
    ("ragged", {"matrices": [[["1", "2"], ["3"]]]}, ("matrices[0]", "square")),
    ("mixed-sizes", {"matrices": [[["1"]], M2]}, ("matrices[1]", "2x2")),
    ("entry-a-word", {"matrices": [[["abc"]]]}, ("matrices[0][0][0]", "'abc'")),
    ("entry-a-bool", {"matrices": [[[True]]]}, ("matrices[0][0][0]", "True")),
    ("entry-1e500", {"matrices": [[["1e500"]]]}, ("matrices[0][0][0]", "exponent")),
    ("entry-1e-400", {"matrices": [[["1e-400"]]]}, ("matrices[0][0][0]", "400")),
    ("entry-1500-digits", {"matrices": [[[LONG]]]}, ("matrices[0][0][0]", "1500")),
    ("dimension-60", {"matrices": [[["1" if i == j else "0" for j in range(60)] for i in range(60)]]}, ("60 rows",)),
    ("5000-matrices", {"matrices": [[["0.5"]]] * 5000}, ("5000 entries",)),
    ("affine-missing-A1", {"A0": [["0.5"]], "rho": ["0.1", "4"]}, "'A1'"),
    ("affine-rho-reversed", {"A0": [["0.5"]], "A1": [["0.1"]], "rho": ["4", "0.1"]}, ("rho", "lo <= hi")),
    ("affine-rho-a-string", {"A0": [["0.5"]], "A1": [["0.1"]], "rho": "x"}, ("rho", "list")),
    ("affine-no-rho", {"A0": [["0.5"]], "A1": [["0.1"]]}, ("'rho'",)),
    ("affine-non-square", {"A0": [["1", "0"], ["0"]], "A1": [["0", "0"], ["0", "0"]], "rho": [0, 1]}, ("A0", "square")),
    ("affine-nan", {"A0": [["nan"]], "A1": [["0.1"]], "rho": [0, 1]}, ("m.json", "A0[0][0]", "'nan'")),
    ("affine-empty", {"A0": [], "A1": [], "rho": [0, 1]}, ("m.json", "A0", "non-empty")),
    ("affine-17-states", {"A0": [["0"] * 17] * 17, "A1": [["0"] * 17] * 17, "rho": [0, 1]}, ("A0", "17 rows")),
    ("matrices-and-states", {"matrices": [M2], "states": ["a", "b"]}, ("'states'", "not both")),
]:
    case(f"jsr-{id_}", "jsr", "m.json", setup=matrices(content), needles=needles)
# budget overruns (issue 22): a degree whose certificate cannot hold the matrices is refused before any work (it ran
# for ever before); the budget bounds of the searching commands themselves are tests/test_budget_bounds.py
case(
    "jsr-degree-4-on-16x16",
    "jsr",
    "m.json",
    "--degree",
    "4",
    "--seconds",
    "5",
    setup=matrices({"matrices": [[["1" if i == j else "0" for j in range(16)] for i in range(16)]]}),
    needles=("--degree 4 on 16x16", "12x12"),
)
case(
    "jsr-toml-nan",
    "jsr",
    "m.toml",
    setup=write("m.toml", 'A0 = [[nan]]\nA1 = [["0"]]\nrho = ["0", "1"]\n'),
    needles=("m.toml", "A0[0][0]", "'nan'"),
)
case("jsr-NaN-json", "jsr", "m.json", "--json", setup=matrices('{"matrices": [[[NaN]]]}'), needles="NaN")
case(
    "jsr-truncated-in-a-string",
    "jsr",
    "m.json",
    setup=matrices('{"matrices": [[["0.5'),
    needles=("m.json", "not valid JSON"),
    forbid=(" at at ",),
)
for value, needle in (("3", "3"), ("x", "'x'"), ("100000", "100000")):
    case(
        f"jsr--degree-{value}",
        "jsr",
        "m.json",
        "--degree",
        value,
        setup=matrices({"matrices": [M2]}),
        needles=("--degree", needle),
    )
for value in ("nan", "0", "abc"):
    case(
        f"jsr--seconds-{value}",
        "jsr",
        "m.json",
        f"--seconds={value}",
        setup=matrices({"matrices": [M2]}),
        needles=("--seconds", value),
    )
case(
    "jsr--degree-x-json",
    "jsr",
    "m.json",
    "--degree",
    "x",
    "--json",
    setup=matrices({"matrices": [M2]}),
    needles="--degree",
)
case(
    "jsr--out-a-folder",
    "jsr",
    "m.json",
    "--out",
    "cfg",
    setup=both(matrices({"matrices": [M2]}), user_folder("cfg")),
    needles=("--out", "cfg", "directory"),
)
case(
    "jsr-dimension-16-degree-12",
    "jsr",
    "m.json",
    "--degree",
    "12",
    "--seconds",
    "1",
    timeout=3,
    setup=matrices(
        {
            "matrices": [[["1/3" if i == j else "1/100" if j == i + 1 else "0" for j in range(16)] for i in range(16)]]
            * 2
        }
    ),
    needles=("--degree",),
)

# --------------------------------------------------------------------------- sweep
case("sweep-no-grid", "sweep", needles="grid")
case("sweep-missing-grid", "sweep", "nope.toml", needles="nope.toml")
case("sweep-grid-a-folder", "sweep", "cfg", setup=user_folder("cfg"), needles="cfg")
for id_, text, needles in [
    (
        "num-1e12",
        'k2 = { start = "10", stop = "1000", num = 1000000000000 }\nTc = ["1e-4"]\n',
        ("grid", "1000000000000", "--max-points"),
    ),
    (
        "1e6-points",
        'k2 = { start = "10", stop = "1000", num = 1000 }\nTc = { start = "1e-6", stop = "1e-3", num = 1000 }\n',
        ("1000 x 1000", "--max-points"),
    ),
    ("syntax-error", '[oops\nk2 = ["100"]\n', ("grid.toml", "malformed TOML")),
    ("duplicate-key", 'k2 = ["100"]\nk2 = ["200"]\nTc = ["1e-4"]\n', ("grid.toml", "malformed TOML")),
    ("unknown-key", 'k2 = ["100"]\nTc = ["1e-4"]\nfoo = 1\n', ("grid.foo", "unknown key")),
    ("axis-a-word", 'k2 = "abc"\nTc = ["1e-4"]\n', ("grid.k2", "'abc'")),
    ("axis-negative", 'k2 = ["-100"]\nTc = ["1e-4"]\n', ("grid.k2[0]", "> 0")),
    ("axis-nan", 'k2 = [nan]\nTc = ["1e-4"]\n', ("grid.k2[0]", "nan")),
    ("axis-1e400", 'k2 = ["1e400"]\nTc = ["1e-4"]\n', ("grid.k2[0]", "400")),
    ("axis-1e400-float", 'k2 = [1e400]\nTc = ["1e-4"]\n', ("grid.k2[0]", "400")),
    ("axis-1500-digits", f'k2 = ["{LONG}"]\nTc = ["1e-4"]\n', ("grid.k2[0]", "1500")),
    ("axis-out-of-domain", 'k2 = [100000000000000000000000000000]\nTc = ["1e-4"]\n', ("grid.k2[0]", "[1e-9, 1e9]")),
    ("axis-a-bool", 'k2 = [true]\nTc = ["1e-4"]\n', ("grid.k2[0]", "bool")),
    ("axis-nested-list", 'k2 = [["100"]]\nTc = ["1e-4"]\n', ("grid.k2[0]", "list")),
    ("axis-empty-list", 'k2 = []\nTc = ["1e-4"]\n', ("grid.k2", "at least 1")),
    ("axis-repeated", 'k2 = ["100", "100"]\nTc = ["1e-4"]\n', ("grid.k2", "repeated")),
    ("num-a-float", 'k2 = { start = "10", stop = "1000", num = 2.5 }\nTc = ["1e-4"]\n', ("grid.k2.num", "2.5")),
    ("num-missing", 'k2 = { start = "10", stop = "1000" }\nTc = ["1e-4"]\n', ("grid.k2.num", "missing")),
    (
        "spacing-unknown",
        'k2 = { start = "10", stop = "1000", num = 3, spacing = "cubic" }\nTc = ["1e-4"]\n',
        ("grid.k2.spacing", "'cubic'"),
    ),
    (
        "start-out-of-domain",
        'k2 = { start = "1e-12", stop = "1000", num = 3 }\nTc = ["1e-4"]\n',
        ("grid.k2.start", "1e-12"),
    ),
    ("axis-and-base", 'k1 = ["100"]\nk2 = ["100"]\nTc = ["1e-4"]\n', ("system.k1", "grid.k1")),
]:
    case(f"sweep-grid-{id_}", "sweep", "grid.toml", setup=grid(text), needles=needles)
case("sweep-grid-empty-file", "sweep", "grid.toml", setup=write("grid.toml", ""), needles=("grid", "missing or empty"))
case("sweep-grid-binary", "sweep", "grid.toml", setup=write("grid.toml", GARBAGE), needles="grid.toml")
case(
    "sweep-grid-missing-base",
    "sweep",
    "grid.toml",
    setup=write("grid.toml", '[grid]\nk2 = ["100"]\n'),
    needles=("system.k1", "missing"),
)
case(
    "sweep-grid-title-an-int",
    "sweep",
    "grid.toml",
    setup=write("grid.toml", "title = 5\n" + GOOD_GRID),
    needles="title",
)
case(
    "sweep-grid-num-1e12-json",
    "sweep",
    "grid.toml",
    "--json",
    setup=grid('k2 = { start = "1", stop = "2", num = 1000000000000 }\n'),
    needles="--json",
)  # sweep has no --json flag: the argparse error, still one JSON document
for flag, value in (
    ("--workers", "0"),
    ("--workers", "abc"),
    ("--workers", "100000"),
    ("--workers", "２"),
    ("--workers", "1_0"),
    ("--max-points", "0"),
    ("--max-points", "1e3"),
    ("--max-points", "１０"),
):
    case(
        f"sweep{flag}-{value}",
        "sweep",
        "grid.toml",
        f"{flag}={value}",
        setup=write("grid.toml", GOOD_GRID),
        needles=(flag, value),
    )
case(
    "sweep--workers-and--scheduler",
    "sweep",
    "grid.toml",
    "--workers",
    "1",
    "--scheduler",
    "tcp://127.0.0.1:1",
    setup=write("grid.toml", GOOD_GRID),
    needles=("--scheduler", "--workers"),
)
case(
    "sweep--out-current-folder",
    "sweep",
    "grid.toml",
    "--out",
    ".",
    setup=write("grid.toml", GOOD_GRID),
    needles=("--out", "current folder"),
)
case(
    "sweep--out-a-file",
    "sweep",
    "grid.toml",
    "--out",
    "notes.txt",
    setup=both(write("grid.toml", GOOD_GRID), user_file()),
    needles=("--out", "notes.txt"),
)
case(
    "sweep--out-user-folder",
    "sweep",
    "grid.toml",
    "--out",
    "mine",
    setup=both(write("grid.toml", GOOD_GRID), user_folder()),
    needles=("--out", "mine"),
)
case(
    "sweep--out-proc",
    "sweep",
    "grid.toml",
    "--out",
    "/proc/x",
    setup=write("grid.toml", GOOD_GRID),
    needles=("--out", "/proc/x"),
)
for address in ("", "foo", "tcp://"):
    case(
        f"sweep--scheduler-{address or 'empty'}",
        "sweep",
        "grid.toml",
        "--scheduler",
        address,
        "--out",
        "o",
        setup=write("grid.toml", GOOD_GRID),
        needles="--scheduler",
    )

# --------------------------------------------------------------------------- region (the deployed loop)
REGION_BASE = SYSTEM + RHO + '[actuator]\nu_max = "12000"\n'
PLANT = '[plant]\na_range = ["0.1", "0.9"]\nd_range = ["0", "8"]\n'
CLIP = '[student]\nclip = ["0.5", "12"]\n'
for args, needles in [
    (("--clip", "10", "0.5"), ("--clip", "alpha_L must be < alpha_U")),
    (("--clip", "nan", "4"), ("--clip LO", "'nan'")),
    (("--clip", "0.5"), ("--clip", "expected 2 arguments")),
    (("--a", "0", "1"), ("--a LO", "> 0")),
    (("--a", "1e400", "2", "--json"), ("--a LO", "400")),
    (("--a", "0.9", "0.1"), ("--a", "a_min")),
    (("--region-clip", "4", "0.1"), ("--region-clip", "alpha_L")),
    (("--region-clip", "", "4"), ("--region-clip LO", "''")),
    (("--a", "1e8", "1e9"), ("--a x student.clip", "rho box", "[1e-9, 1e9]")),  # domain edge: refused up front
    (("--clip", "1e-9", "2e-9"), ("plant.a_range x --clip", "rho box", "[1e-9, 1e9]")),
    (("--region-clip", "1e-9", "1"), ("--region-clip", "rho box")),
    (("--bogus",), ("--bogus",)),
]:
    label = "-".join(a[2:] if a.startswith("--") else (a or "empty")[:12] for a in args)
    case(f"region-{label}", "region", *args, needles=needles)
case("region-missing-config", "region", "nope.toml", needles="nope.toml")
case(
    "region-config-declares-no-loop",
    "region",
    "a.toml",
    setup=audit_toml(SYSTEM + RHO),
    needles=("a.toml", "no deployed loop"),
)
for id_, text, needles in [
    (
        "a_range-reversed",
        REGION_BASE + PLANT.replace('"0.1", "0.9"', '"0.9", "0.1"') + CLIP,
        ("plant.a_range", "a_min"),
    ),
    ("d_range-nan", REGION_BASE + PLANT.replace('"0", "8"', "nan, 8") + CLIP, ("plant.d_range[0]", "nan")),
    ("d_range-1e400", REGION_BASE + PLANT.replace('"0", "8"', '"0", "1e400"') + CLIP, ("plant.d_range[1]", "400")),
    ("d_range-missing", REGION_BASE + '[plant]\na_range = ["0.1", "0.9"]\n' + CLIP, ("plant.d_range", "missing")),
    ("a_rate-zero", REGION_BASE + PLANT + 'a_rate = "0"\n' + CLIP, ("plant.a_rate", "> 0")),
    ("clip-reversed", REGION_BASE + PLANT + CLIP.replace('"0.5", "12"', '"12", "0.5"'), ("student.clip", "alpha_L")),
    ("plant-unknown-key", REGION_BASE + PLANT + 'a_ranges = ["1", "2"]\n' + CLIP, ("plant.a_ranges", "unknown key")),
]:
    case(f"region-config-{id_}", "region", "a.toml", "--fast", setup=audit_toml(text), needles=needles)
case("region--out-current-folder", "region", "--fast", "--out", ".", needles=("--out", "current folder"))
case("region--out-a-file", "region", "--fast", "--out", "notes.txt", setup=user_file(), needles=("--out", "notes.txt"))
case("region--out-user-folder", "region", "--fast", "--out", "mine", setup=user_folder(), needles=("--out", "mine"))
case(
    "region--out-user-folder-json", "region", "--fast", "--json", "--out", "mine", setup=user_folder(), needles="--out"
)
case("region--out-proc", "region", "--fast", "--out", "/proc/x", needles=("--out", "/proc/x"), timeout=3, when=ROOT)

# --------------------------------------------------------------------------- derive
case("derive-unknown-label", "derive", "nosuch", needles=("LABEL", "'nosuch'", "Ad"))
case("derive-empty-label", "derive", "", needles=("LABEL", "''"))
case("derive-unicode-label", "derive", "Ad", "\u00fcn\u00efc\u00f6de", needles=("LABEL", "\u00fcn\u00efc\u00f6de"))
case("derive-1500-char-label", "derive", LONG, needles=("LABEL", "111"))
case("derive-markdown-and-latex", "derive", "--markdown", "--latex", needles=("--latex", "--markdown"))
case("derive-json-is-unknown", "derive", "--json", needles="--json")
case("derive-unknown-flag", "derive", "--bogus", needles="--bogus")

# --------------------------------------------------------------------------- simulate
case("simulate-no-scenario", "simulate", needles="scenario")
case("simulate-unknown-scenario", "simulate", "nosuch", needles=("'nosuch'", "canonical", "step"))
case("simulate-unknown-scenario-json", "simulate", "nosuch", "--json", needles=("'nosuch'", "step"))
for flag, value, needle in [
    ("--a", "0:1", "> 0"),
    ("--a", "nan", "'nan'"),
    ("--a", "1:2:3", "'1:2:3'"),
    ("--a", "", "''"),
    ("--a", "1e300:0.1", "[1e-9, 1e9]"),
    ("--a", "1e-12", "[1e-9, 1e9]"),
    ("--d", "inf", "'inf'"),
    ("--d", "1e300", "1e300"),
    ("--d", "x:y", "'x'"),
    ("--t-switch", "-1", ">= 0"),
    ("--t-switch", "1e400", "'1e400'"),
    ("--horizon", "-1", "> 0"),
    ("--horizon", "1e400", "'1e400'"),
    ("--Tc", "0", "> 0"),
    ("--Tc", "nan", "'nan'"),
    ("--Tc", "1e-12", "[1e-9, 1e9]"),
    ("--Tc", LONG, "1500"),
    ("--noise", "-1", ">= 0"),
    ("--noise", "1e400", "'1e400'"),
    ("--noise", "1e300", "1e300"),
    ("--L", "0", "> 0"),
    ("--L", ",,", "''"),
    ("--L", "1e300", "[1e-9, 1e9]"),
    ("--controllers", "", "empty"),
    ("--controllers", "expert,pid", "'pid'"),
]:
    label = value if value and len(value) < 20 else ("empty" if not value else "long")
    case(f"simulate-step{flag}-{label}", "simulate", "step", f"{flag}={value}", needles=(flag, needle))
# too long or too short a run: the message names the horizon and Tc it was computed from (the flag is implied)
for flag, value, needles in [
    ("--t-switch", "1e8", ("held samples", "horizon 1e+08 s")),
    ("--horizon", "1e9", ("held samples", "horizon 1e+09 s")),
    ("--horizon", "1e-9", ("holds no sample", "horizon 1e-09 s")),
    ("--Tc", "10", ("holds no sample", "Tc = 10 s")),
    ("--Tc", "1e-9", ("held samples", "Tc = 1e-09 s")),
]:
    case(f"simulate-step{flag}-{value}", "simulate", "step", flag, value, needles=needles)
case("simulate-canonical--Tc-0-json", "simulate", "canonical", "--Tc", "0", "--json", needles="--Tc")
case(
    "simulate-canonical--horizon-1e12-json",
    "simulate",
    "canonical",
    "--horizon",
    "1e12",
    "--json",
    needles="held samples",
)
case("simulate--student-missing", "simulate", "step", "--student", "nope", needles=("--student", "nope"))
case(
    "simulate--student-a-file",
    "simulate",
    "step",
    "--student",
    "notes.txt",
    setup=user_file(),
    needles=("--student", "notes.txt"),
)
case(
    "simulate--student-byte-flipped",
    "simulate",
    "step",
    "--student",
    "m",
    setup=model(flip_byte("weights.npz")),
    needles=("weights.npz", "not a readable .npz"),
)
case(
    "simulate--student-edited-scaler",
    "simulate",
    "step",
    "--student",
    "m",
    "--json",
    setup=model(edit_sidecar(lambda s: s["scaler"]["center"].__setitem__(0, 5.0), rehash=False)),
    needles=("model.json", "model_sha256"),
)
case(
    "simulate--student-direct-policy",
    "simulate",
    "step",
    "--student",
    "m",
    setup=model(edit_sidecar(lambda s: s.update(kind="action"))),
    needles=("m", "direct-action"),
)
case("simulate--out-current-folder", "simulate", "step", "--out", ".", needles=("--out", "current folder"))
case("simulate--out-parent-folder", "simulate", "step", "--out", "..", needles=("--out", "current folder"))
case(
    "simulate--out-a-file", "simulate", "step", "--out", "notes.txt", setup=user_file(), needles=("--out", "notes.txt")
)
case("simulate--out-user-folder", "simulate", "step", "--out", "mine", setup=user_folder(), needles=("--out", "mine"))
case("simulate--out-proc", "simulate", "step", "--out", "/proc/x", needles=("--out", "/proc/x"))
case(
    "simulate--out-user-folder-json",
    "simulate",
    "step",
    "--out",
    "mine",
    "--json",
    setup=user_folder(),
    needles="--out",
)

# --------------------------------------------------------------------------- train
case("train--variant-unknown", "train", "--variant", "foo", needles=("--variant", "'foo'"))
case("train--variant-empty-json", "train", "--variant", "", "--json", needles=("--variant", "''"))
for value, needle in (("0", "0"), ("abc", "'abc'"), ("1e3", "'1e3'"), ("1000000000000", "1000000000000")):
    case(f"train--epochs-{value}", "train", f"--epochs={value}", needles=("--epochs", needle))
for value, needle in (("-1", "-1"), ("abc", "'abc'"), ("1" + "0" * 30, "1" + "0" * 30)):
    case(f"train--seed-{value[:8]}", "train", f"--seed={value}", needles=("--seed", needle))
case("train--out-current-folder", "train", "--fast", "--out", ".", needles=("--out", "current folder"))
case("train--out-parent-folder", "train", "--fast", "--out", "..", needles=("--out", "current folder"))
case("train--out-a-file", "train", "--fast", "--out", "notes.txt", setup=user_file(), needles=("--out", "notes.txt"))
case("train--out-user-folder", "train", "--fast", "--out", "mine", setup=user_folder(), needles=("--out", "mine"))
case("train--out-user-folder-json", "train", "--fast", "--out", "mine", "--json", setup=user_folder(), needles="--out")
case("train--out-proc", "train", "--fast", "--out", "/proc/x", needles=("--out", "/proc/x"), timeout=3, when=ROOT)
case(
    "train--save-dataset-under-proc",
    "train",
    "--fast",
    "--save-dataset",
    "/proc/x/d.npz",
    needles=("--save-dataset", "/proc/x/d.npz"),
)
case(
    "train--save-dataset-a-folder",
    "train",
    "--fast",
    "--save-dataset",
    "mine",
    setup=user_folder(),
    needles=("--save-dataset", "mine", "directory"),
)
case(
    "train--save-dataset-new-folder-and-bad--out",
    "train",
    "--fast",
    "--save-dataset",
    "new/d.npz",
    "--out",
    ".",
    needles=("--out", "current folder"),
)

# --------------------------------------------------------------------------- coverage
case("coverage-no-model", "coverage", needles="DIR")
case("coverage-missing-model", "coverage", "nope", needles=("nope", "does not exist"))
case("coverage-model-a-file", "coverage", "notes.txt", setup=user_file(), needles=("notes.txt", "not a folder"))
MODEL_DEFECTS = [
    ("no-model.json", replace_file("model.json", None), ("model.json", "lacks")),
    ("no-weights", replace_file("weights.npz", None), ("weights.npz", "lacks")),
    ("model.json-a-folder", file_to_dir("model.json"), ("model.json", "lacks")),
    ("weights-empty", replace_file("weights.npz", b""), ("weights.npz", "not a readable .npz")),
    ("weights-truncated", truncate("weights.npz", 1000), ("weights.npz", "not a readable .npz")),
    ("weights-byte-flipped", flip_byte("weights.npz"), ("weights.npz", "not a readable .npz")),
    ("weights-garbage", replace_file("weights.npz", GARBAGE), ("weights.npz", "not a readable .npz")),
    ("weights-NaN-rehashed", edit_weights(lambda a: a["W2"].__setitem__((0, 0), np.nan)), ("NaN",)),
    ("weights-W1-26-inputs-rehashed", edit_weights(lambda a: a.__setitem__("W1", a["W1"][:26])), ("26",)),
    ("model.json-empty", replace_file("model.json", b""), ("model.json", "not valid JSON")),
    ("model.json-truncated", truncate("model.json", 100), ("model.json", "not valid JSON")),
    ("model.json-a-list", replace_file("model.json", b"[1, 2]"), ("model.json", "format")),
    ("model.json-format", edit_sidecar(lambda s: s.update(format="other/1")), ("model.json", "'other/1'")),
    ("model.json-kind-edited", edit_sidecar(lambda s: s.update(kind=5), rehash=False), ("model.json", "model_sha256")),
    (
        "model.json-scaler-edited",
        edit_sidecar(lambda s: s["scaler"].update(halfwidth=[0.0] * 27), rehash=False),
        ("model_sha256",),
    ),
    ("model.json-no-model_sha256", edit_sidecar(lambda s: s.pop("model_sha256"), rehash=False), ("no model_sha256",)),
    (
        "model.json-scaler-NaN-rehashed",
        edit_sidecar(lambda s: s["scaler"]["center"].__setitem__(0, float("nan"))),
        ("scaler",),
    ),
    ("model.json-config-edited", edit_sidecar(lambda s: s["config"].update(seed=99), rehash=False), ("config_hash",)),
    ("domain-garbage", edit_sidecar(lambda s: s.update(domain="garbage")), ("model.json", "domain", "'garbage'")),
    ("domain-duration-1e9", set_domain(duration=1e9), ("model.json", "domain duration")),
    ("domain-Tc-1e-300", set_domain(Tc=1e-300), ("model.json", "domain Tc")),
    ("domain-a_period-1e-12", set_domain(a_period=1e-12), ("model.json", "domain a_period")),
    ("domain-delays-junk", set_domain(delays=[0, 1, "x"]), ("model.json", "domain delays")),
    ("domain-unknown-field", set_domain(bogus=1), ("model.json", "bogus")),
    ("domain-a_range-a-string", set_domain(a_range="0.1"), ("model.json", "a_range")),
    (
        "config-seed-a-word-rehashed",
        edit_sidecar(lambda s: s.update(config={"data": {"seed": "x"}})),
        ("model.json", "config.data.seed"),
    ),
    (
        "config-seed-negative-rehashed",
        edit_sidecar(lambda s: s.update(config={"data": {"seed": -1}})),
        ("model.json", "config.data.seed"),
    ),
    ("config-a-list-rehashed", edit_sidecar(lambda s: s.update(config=[1, 2])), ("model.json", "config")),
]
for id_, tamper, needles in MODEL_DEFECTS:
    case(f"coverage-model-{id_}", "coverage", "m", "--trajectories", "1", setup=model(tamper), needles=needles)
case(
    "coverage-model-byte-flipped-json",
    "coverage",
    "m",
    "--json",
    setup=model(flip_byte("weights.npz")),
    needles="weights.npz",
)
case(
    "coverage-model-domain-garbage-json",
    "coverage",
    "m",
    "--json",
    setup=model(edit_sidecar(lambda s: s.update(domain=[1]))),
    needles="domain",
)
for args, needles in [
    (("--rho", "4", "0.1"), ("--rho", "lower < upper")),
    (("--rho", "nan", "4"), ("--rho", "'nan'")),
    (("--rho", "0.1", "1e400"), ("--rho", "400")),
    (("--rho", "0", "4"), ("--rho", "> 0")),
    (("--rho", "0.1"), ("--rho", "expected 2 arguments")),
    (("--trajectories", "0"), ("--trajectories", "0")),
    (("--trajectories", "abc"), ("--trajectories", "'abc'")),
    (("--trajectories", "1000000000"), ("--trajectories", "1000000000")),
    (("--seed", "-1"), ("--seed", "-1")),
    (("--seed", "1" + "0" * 30), ("--seed", "1" + "0" * 30)),
    (("--min-coverage", "nan"), ("--min-coverage", "nan")),
    (("--min-coverage", "2"), ("--min-coverage", "2")),
    (("--rho", "4", "0.1", "--json"), ("--rho",)),
    (("--seed", "-1", "--json"), ("--seed",)),
]:
    label = "-".join(a[2:] if a.startswith("--") else a[:12] for a in args)
    case(f"coverage-{label}", "coverage", "{model}", *args, needles=needles)
DATASETS = [
    ("missing", None, ("dataset", "nope.npz", "does not exist")),
    ("a-folder", user_folder("d.npz"), ("dataset", "d.npz", "directory")),
    ("empty", write("d.npz", b""), ("d.npz", "empty or truncated")),
    ("binary-garbage", write("d.npz", GARBAGE), ("d.npz", "not a readable .npz")),
    ("pickle", pickled, ("d.npz", "not a readable .npz")),
    ("object-array", npz_object_array, ("d.npz", "object arrays")),
    ("plain-npy", npz_plain_array, ("d.npz", ".npy")),
    ("truncated", corrupt_after(truncate("d.npz", 500)), ("d.npz", "not a readable .npz")),
    ("byte-flipped", corrupt_after(flip_byte("d.npz", 0.3)), ("d.npz", "not a readable .npz")),
    ("no-meta-format", dataset(drop("format", "meta")), ("d.npz", "format")),
    (
        "meta-a-list",
        lambda cwd: np.savez(cwd / "d.npz", traj_split=np.zeros(3, int), meta=np.array("[1, 2]")),
        ("d.npz", "metadata must be a JSON object"),
    ),
    (
        "meta-not-json",
        lambda cwd: np.savez(cwd / "d.npz", traj_split=np.zeros(3, int), meta=np.array("{oops")),
        ("d.npz", "not JSON"),
    ),
    ("meta-domain-garbage", dataset(lambda c, m: m.update(domain="garbage")), ("d.npz", "domain")),
    ("meta-domain-missing", dataset(drop("domain", "meta")), ("d.npz", "domain")),
    ("meta-n_features-wrong", dataset(lambda c, m: m.update(n_features=5)), ("d.npz", "n_features")),
    ("missing-column", dataset(drop("q")), ("d.npz", "column(s) q")),
    ("NaN-features", dataset(lambda c, m: c["features"].__setitem__((0, 0), np.nan)), ("d.npz", "features", "NaN")),
    (
        "features-wrong-shape",
        dataset(lambda c, m: c.update(features=np.zeros((30, 5)))),
        ("d.npz", "features", "shape"),
    ),
    ("u-strings", dataset(lambda c, m: c.update(u=np.array(["x"] * 30))), ("d.npz", "column u", "dtype")),
    ("traj-out-of-range", dataset(lambda c, m: c["traj"].__setitem__(0, 99)), ("d.npz", "traj")),
    ("empty-split", dataset(lambda c, m: np.array([0, 0, 2])), ("d.npz", "split validation is empty")),
    ("traj_split-floats", dataset(lambda c, m: np.array([0.0, 1.0, 2.0])), ("d.npz", "traj_split")),
    ("zero-samples", dataset(no_samples), ("d.npz", "no sample")),
]
for id_, setup, needles in DATASETS:
    name = "nope.npz" if setup is None else "d.npz"
    case(f"coverage--dataset-{id_}", "coverage", "{model}", "--dataset", name, setup=setup, needles=needles)
case(
    "coverage--dataset-garbage-json",
    "coverage",
    "{model}",
    "--dataset",
    "d.npz",
    "--json",
    setup=write("d.npz", GARBAGE),
    needles="d.npz",
)
case(
    "coverage--dataset-no-pickle-hint", "coverage", "{model}", "--dataset", "d.npz", setup=pickled, needles=("d.npz",)
)  # and the line must not suggest allow_pickle (checked in the test below)

# --------------------------------------------------------------------------- evaluate
case("evaluate-no-model", "evaluate", needles="DIR")
case("evaluate-missing-model", "evaluate", "nope", needles="nope")
case(
    "evaluate-model-truncated-weights",
    "evaluate",
    "m",
    setup=model(truncate("weights.npz", 1000)),
    needles="weights.npz",
)
case("evaluate-model-domain-edited", "evaluate", "m", setup=model(set_domain(duration=1e9)), needles="domain duration")
case("evaluate-model-json", "evaluate", "m", "--json", setup=model(flip_byte("weights.npz")), needles="weights.npz")
for value in ("foo", "", ",,", "grid,foo"):
    case(
        f"evaluate--scenarios-{value or 'empty'}",
        "evaluate",
        "{model}",
        f"--scenarios={value}",
        needles=("--scenarios", repr(value)),
    )
case(
    "evaluate--out-current-folder",
    "evaluate",
    "{model}",
    "--scenarios",
    "hard",
    "--out",
    ".",
    needles=("--out", "current folder"),
)
case(
    "evaluate--out-a-file",
    "evaluate",
    "{model}",
    "--scenarios",
    "hard",
    "--out",
    "notes.txt",
    setup=user_file(),
    needles=("--out", "notes.txt"),
)
case(
    "evaluate--out-user-folder",
    "evaluate",
    "{model}",
    "--scenarios",
    "hard",
    "--out",
    "mine",
    setup=user_folder(),
    needles=("--out", "mine"),
)
case(
    "evaluate--out-user-folder-json",
    "evaluate",
    "{model}",
    "--scenarios",
    "hard",
    "--out",
    "mine",
    "--json",
    setup=user_folder(),
    needles="--out",
)
case(
    "evaluate--out-proc",
    "evaluate",
    "{model}",
    "--scenarios",
    "hard",
    "--out",
    "/proc/x",
    needles=("--out", "/proc/x"),
    timeout=3,
    when=ROOT,
)

# --------------------------------------------------------------------------- ablate
for value, needle in (("0", "0"), ("-5", "-5"), ("x", "'x'"), ("100000000", "100000000")):
    case(f"ablate--epochs-{value}", "ablate", "--fast", f"--epochs={value}", needles=("--epochs", needle))
case("ablate--epochs-x-json", "ablate", "--epochs", "x", "--json", needles="--epochs")
case("ablate-unknown-flag", "ablate", "--bogus", needles="--bogus")

# --------------------------------------------------------------------------- paper-check
case("paper-check--fast-and--full", "paper-check", "--fast", "--full", needles=("--full", "--fast"))
case("paper-check--student-missing", "paper-check", "--fast", "--student", "nope", needles="nope")
case(
    "paper-check--student-a-file",
    "paper-check",
    "--fast",
    "--student",
    "notes.txt",
    setup=user_file(),
    needles="notes.txt",
)
case(
    "paper-check--student-byte-flipped-json",
    "paper-check",
    "--fast",
    "--json",
    "--student",
    "m",
    setup=model(flip_byte("weights.npz")),
    needles="weights.npz",
)
case(
    "paper-check--student-domain-edited",
    "paper-check",
    "--fast",
    "--student",
    "m",
    setup=model(edit_sidecar(lambda s: s.update(domain="garbage"))),
    needles=("model.json", "domain"),
)
case("paper-check--out-current-folder", "paper-check", "--fast", "--out", ".", needles=("--out", "current folder"))
case("paper-check--out-parent-json", "paper-check", "--fast", "--out", "..", "--json", needles="--out")
case(
    "paper-check--out-a-file",
    "paper-check",
    "--fast",
    "--out",
    "notes.txt",
    setup=user_file(),
    needles=("--out", "notes.txt"),
)
case(
    "paper-check--out-user-folder",
    "paper-check",
    "--fast",
    "--out",
    "mine",
    setup=user_folder(),
    needles=("--out", "mine"),
)
case(
    "paper-check--out-proc",
    "paper-check",
    "--fast",
    "--out",
    "/proc/x",
    needles=("--out", "/proc/x"),
    timeout=3,
    when=ROOT,
)
case("paper-check-unknown-flag", "paper-check", "--bogus", needles="--bogus")


# --------------------------------------------------------------------------- running a case
GOOD_MODEL: list[Path] = []  #: the session's good model folder (set by the fixture; read by model())


@pytest.fixture(scope="session")
def good_model(tmp_path_factory) -> Path:
    """A tiny structured student (27-64-32-1, random weights), written by TrainedModel.save as certify train does."""
    folder = write_random_student(tmp_path_factory.mktemp("good-model") / "student")
    GOOD_MODEL[:] = [folder]
    return folder


def snapshot(root: Path) -> dict[str, str]:
    """Every entry below ``root``: folders as "dir", files by content hash (so an edited file shows)."""
    out = {}
    for path in sorted(root.rglob("*")):
        rel = path.relative_to(root).as_posix()
        out[rel] = "dir" if path.is_dir() else hashlib.sha256(path.read_bytes()).hexdigest()
    return out


#: Cases that also run as a real ``python -m certify`` process: the module entry point, exit statuses and
#: the two streams as separate file descriptors, for each way a command refuses (argparse, a CertifyError,
#: a bad file, a hostile --out, --json on both kinds of error).  The rest run in-process (cli_runner).
REAL_PROCESS = (
    "no-command",
    "interval--Tc-missing-value-json",
    "interval--k1-nan-json",
    "audit--rho-reversed",
    "audit-config-toml-syntax-error",
    "verify-NaN",
    "jsr-mixed-sizes",
    "sweep--out-a-file",
    "coverage-model-weights-byte-flipped",
    "paper-check--fast-and--full",
)


def _prepare(bad: Bad, good_model: Path, tmp_path: Path) -> tuple[Path, list[str]]:
    cwd = tmp_path / "cwd"  # its parent is this test's own folder, so "--out .." never reaches a shared one
    cwd.mkdir()
    if bad.setup is not None:
        bad.setup(cwd)
    return cwd, [a.replace("{model}", str(good_model)) for a in bad.argv]


def assert_refused_cleanly(bad: Bad, argv: list[str], result: tuple[int, str, str]) -> None:
    """The CLI contract for bad input (module docstring); the working folder is compared by the caller."""
    code, out, err = result
    shown = f"certify {' '.join(argv)[:300]}\nexit {code}\nstderr: {err[-1500:]!r}\nstdout: {out[-500:]!r}"
    assert "Traceback" not in err, shown
    assert code not in (1, 101), shown  # bad input is never "refuted" nor an internal error
    assert code == bad.code, shown
    lines = err.strip().splitlines()
    if bad.one_line:
        assert len(lines) == 1, f"stderr is not one line\n{shown}"
        assert lines[0].startswith("certify") and "error:" in lines[0], shown
    for needle in bad.needles:
        assert needle in err, f"stderr does not name {needle!r}\n{shown}"
    for garbled in bad.forbid:
        assert garbled not in err, f"stderr holds {garbled!r}\n{shown}"
    assert "allow_pickle" not in err and "pickle.load" not in err, shown  # never suggest loading untrusted pickles
    if "--json" in argv:
        doc = json.loads(out)  # exactly one JSON document (json.loads refuses trailing text)
        assert isinstance(doc, dict) and set(doc) == {"error", "exit_code"}, shown
        assert doc["exit_code"] == bad.code and isinstance(doc["error"], str) and doc["error"], shown
        assert doc["error"] in err, shown  # the same message as the stderr line
    else:
        assert out == "", shown


@pytest.mark.parametrize("bad", CASES)
def test_bad_input_is_refused_cleanly(bad: Bad, good_model: Path, tmp_path: Path):
    cwd, argv = _prepare(bad, good_model, tmp_path)
    before = snapshot(tmp_path)  # the working folder and the one above it
    assert_refused_cleanly(bad, argv, run_in_process(argv, cwd, bad.timeout))
    assert snapshot(tmp_path) == before, f"the working folder changed (something left behind or touched): {argv}"


#: the real-process rows of the fast tier: exit 2 with no command, a JSON error document on stdout, a one-line
#: refusal on stderr; the other rows of REAL_PROCESS run in the slow tier
FAST_REAL_PROCESS = ("no-command", "interval--k1-nan-json", "verify-NaN")


@pytest.mark.parametrize(
    "bad",
    [
        # slow: a process start per row (about 1 s each); the same rows run in-process in the fast tier above
        pytest.param(*p.values, id=p.id, marks=[*p.marks, *([] if p.id in FAST_REAL_PROCESS else [pytest.mark.slow])])
        for p in CASES
        if p.id in REAL_PROCESS
    ],
)
def test_a_real_process_refuses_the_same_way(bad: Bad, good_model: Path, tmp_path: Path):
    cwd, argv = _prepare(bad, good_model, tmp_path)
    before = snapshot(tmp_path)
    assert_refused_cleanly(bad, argv, run_subprocess(argv, cwd, bad.timeout))
    assert snapshot(tmp_path) == before, f"the working folder changed (something left behind or touched): {argv}"


def test_every_real_process_case_exists():
    assert set(FAST_REAL_PROCESS) <= set(REAL_PROCESS) <= {p.id for p in CASES}


def test_the_campaign_covers_every_command_with_enough_cases():
    from certify.cli.app import COMMANDS

    counts: dict[str, int] = {}
    for param in CASES:
        argv = param.values[0].argv
        name = argv[0] if argv and not argv[0].startswith("-") else "(certify)"
        counts[name] = counts.get(name, 0) + 1
    assert len(CASES) >= 150, counts
    missing = [mod.NAME for mod in COMMANDS if counts.get(mod.NAME, 0) < 3]
    assert not missing, f"commands with fewer than 3 bad-input cases: {missing}"
    assert len({p.id for p in CASES}) == len(CASES), "case ids must be unique"
