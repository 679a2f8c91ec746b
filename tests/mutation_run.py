"""``make mutation``: mutmut on the trust-critical list, its score, and every surviving mutant.

    python tests/mutation_run.py [--max-children N] [--report-only] [--kind NAME ...]

1. checks that pyproject.toml's ``[tool.mutmut]`` names every module and test file of
   tests/trust_critical.py (the one list);
2. runs ``mutmut run`` on the mutants of exactly the trust-critical functions (name globs built
   from the list; named mutants are always re-run and the test-to-function map is collected afresh,
   so every run is a full, fresh measurement), with
   ``CI=1`` so hypothesis draws the same examples every time (tests/conftest.py);
3. prints the score over those mutants and lists every one that was not killed, with its diff;
4. exits 1 if any survivor is not judged equivalent in docs/testing.md (section "Surviving mutants
   judged equivalent"), or if a mutant had no test, was suspicious or was not checked.

Not a test module (no ``test_`` prefix): it is the Makefile's entry point.
"""

from __future__ import annotations

import argparse
import json
import os
import re
import subprocess
import sys
import time
import tomllib
from collections import Counter
from fnmatch import fnmatch
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))

import trust_critical  # noqa: E402 - found on the sys.path entry above

DOC = ROOT / "docs" / "testing.md"
#: mutmut forks each mutant's test run from a process that has run the tests: a BLAS or OpenMP thread pool
#: started there does not survive the fork, and a child that calls into it waits on its futex forever (seen:
#: every mutant of the audit's convex items "timed out" at 0% CPU, and a timeout counts as killed).  With one
#: thread per library no pool is started, so a timeout is a real one.
SINGLE_THREADED = {
    name: "1"
    for name in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "NUMBA_NUM_THREADS", "RAYON_NUM_THREADS")
}
EQUIVALENT_SECTION = "## Surviving mutants judged equivalent"


def mutmut_config() -> dict:
    """pyproject.toml's ``[tool.mutmut]``."""
    return tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))["tool"]["mutmut"]


def config_problems() -> list[str]:
    cfg = mutmut_config()
    problems = []
    listed = {m.path for m in trust_critical.modules()}
    if set(cfg.get("only_mutate", [])) != listed:
        problems.append(f"pyproject [tool.mutmut] only_mutate must be exactly {sorted(listed)}")
    selection = {a for a in cfg.get("pytest_add_cli_args_test_selection", []) if a.endswith(".py")}
    if selection != set(trust_critical.test_files()):
        problems.append(
            f"pyproject [tool.mutmut] pytest_add_cli_args_test_selection must be exactly {trust_critical.test_files()}"
        )
    return problems


def globs(kinds: list[str] | None = None) -> list[str]:
    """Mutant-name globs of the critical functions (of the named kinds only, if given)."""
    chosen = None if not kinds else [k for k in trust_critical.KINDS if k.name in kinds]
    modules = trust_critical.modules() if chosen is None else [m for k in chosen for m in k.modules]
    out = []
    for module in modules:
        source = (ROOT / module.path).read_text(encoding="utf-8")
        out += [trust_critical.mutant_glob(module.path, f) for f in trust_critical.critical_functions(module, source)]
    return out


def documented_equivalent() -> set[str]:
    text = DOC.read_text(encoding="utf-8") if DOC.exists() else ""
    if EQUIVALENT_SECTION not in text:
        return set()
    section = text.split(EQUIVALENT_SECTION, 1)[1].split("\n## ", 1)[0]
    return set(re.findall(r"`([\w.ǁ]+__mutmut_\d+)`", section))


def results(mutants_dir: Path, patterns: list[str]) -> dict[str, int | None]:
    out: dict[str, int | None] = {}
    for meta in mutants_dir.rglob("*.py.meta"):
        for key, code in json.loads(meta.read_text(encoding="utf-8"))["exit_code_by_key"].items():
            if any(fnmatch(key, p) for p in patterns):
                out[key] = code
    return out


KILLED = ("killed", "timeout", "caught by type check")


def print_kinds(status: dict[str, str], kinds: list[str] | None) -> None:
    """One line per entry of the list: its mutants, how they ended, its score."""
    print(f"\n{'kind':22s} {'mutants':>7s} {'killed':>7s} {'timeout':>7s} {'survived':>8s} {'other':>6s} {'score':>8s}")
    for kind in trust_critical.KINDS:
        if kinds and kind.name not in kinds:
            continue
        patterns = globs([kind.name])
        mine = Counter(s for key, s in status.items() if any(fnmatch(key, p) for p in patterns))
        total = sum(mine.values())
        other = total - mine["killed"] - mine["timeout"] - mine["survived"]
        score = f"{100 * sum(mine[k] for k in KILLED) / total:.2f}%" if total else "-"
        print(
            f"{kind.name:22s} {total:7d} {mine['killed']:7d} {mine['timeout']:7d} {mine['survived']:8d} {other:6d} {score:>8s}"
        )


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n", 1)[0])
    parser.add_argument("--max-children", type=int, default=2)
    parser.add_argument("--report-only", action="store_true", help="do not run mutmut; report the last run")
    parser.add_argument(
        "--kind",
        action="append",
        metavar="NAME",
        help="only this entry of tests/trust_critical.py (e.g. certify.rate/1, core); repeatable",
    )
    args = parser.parse_args()
    names = {k.name for k in trust_critical.KINDS}
    unknown = sorted(set(args.kind or ()) - names)
    if unknown:
        print(f"unknown kind {unknown[0]!r}; known: {', '.join(sorted(names))}", file=sys.stderr)
        return 2
    os.chdir(ROOT)
    problems = config_problems()
    if problems:
        print("\n".join(problems), file=sys.stderr)
        return 2
    patterns = globs(args.kind)
    mutmut = Path(sys.executable).with_name("mutmut")
    start = time.perf_counter()
    mutants_dir = ROOT / mutmut_config().get("mutants_dir", "mutants")
    if not args.report_only:
        # mutmut re-collects its test-to-function map only for changed test files: a function added to the
        # source and reached by unchanged tests would stay "no tests".  A fresh map every run.
        (mutants_dir / "mutmut-stats.json").unlink(missing_ok=True)
        env = dict(os.environ, CI="1", **SINGLE_THREADED)
        run = subprocess.run(
            [str(mutmut), "run", "--max-children", str(args.max_children), *patterns], env=env, check=False
        )
        if run.returncode not in (0,):
            print(f"mutmut run exited {run.returncode}", file=sys.stderr)
            return run.returncode or 1
    seconds = time.perf_counter() - start
    from mutmut.stats import status_by_exit_code  # the installed mutmut's own table of exit codes

    found = results(mutants_dir, patterns)
    status = {key: status_by_exit_code[code] for key, code in found.items()}
    counts = Counter(status.values())
    killed = sum(counts[k] for k in KILLED)
    total = len(status)
    print()
    print(f"trust-critical list: {total} mutants, {killed} killed ({dict(counts)})")
    print(f"mutation score (critical list): {100 * killed / total:.2f}%" if total else "no mutants")
    if not args.report_only:
        print(f"mutmut run took {seconds / 60:.1f} min")
    print_kinds(status, args.kind)
    equivalent = documented_equivalent()
    not_killed = sorted(k for k, s in status.items() if s not in KILLED)
    undocumented = [k for k in not_killed if not (status[k] == "survived" and k in equivalent)]
    if not_killed:
        from mutmut.mutation.diff_apply import find_mutant, get_diff_for_mutant

        print(
            f"\nnot killed ({len(not_killed)}; {len(not_killed) - len(undocumented)} judged equivalent in {DOC.name}):"
        )
        for key in not_killed:
            mark = "equivalent" if key in equivalent and status[key] == "survived" else "UNEXPLAINED"
            print(f"\n  {key}: {status[key]} [{mark}]")
            try:
                diff = get_diff_for_mutant(key, path=find_mutant(key).path)
                print(
                    "\n".join(
                        "    " + line
                        for line in diff.splitlines()
                        if line[:1] in "+-" and line[:3] not in ("+++", "---")
                    )
                )
            except Exception as exc:
                print(f"    (no diff: {exc})")
    stale = sorted(equivalent - set(not_killed))
    if stale:
        print(
            f"\nnote: {len(stale)} mutant(s) judged equivalent in {DOC.name} no longer survive (or no longer exist): "
            + ", ".join(stale)
        )
    if undocumented:
        print(f"\nFAIL: {len(undocumented)} mutant(s) neither killed nor judged equivalent in {DOC.name}")
        return 1
    print("\nOK: every mutant of the trust-critical list is killed or judged equivalent")
    return 0


if __name__ == "__main__":
    sys.exit(main())
