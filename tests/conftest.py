"""Test-suite settings.

Under CI (``CI`` set, as ``.ci/run`` is run) hypothesis draws the same examples every
run (``derandomize``), so a landing is judged on the examples the suite was reviewed
with; locally it explores new random examples each run and remembers failures.
"""

import os
import sys

import pytest
from hypothesis import settings

settings.register_profile("ci", derandomize=True, print_blob=True)
if os.environ.get("CI"):
    settings.load_profile("ci")


class _StoppedEarly:
    """A Clarabel solution relabelled as an InsufficientProgress stop: its x and z are kept, only the status lies."""

    def __init__(self, solution):
        self._solution = solution
        self.status = "InsufficientProgress"

    def __getattr__(self, name):
        return getattr(self._solution, name)


@pytest.fixture
def clarabel_stops_early(monkeypatch):
    """Every cvxpy + Clarabel solve reports InsufficientProgress (what Clarabel said of valid quadratic
    certificates in issue 23); its iterate is the converged one, so only the handling of the status is tested."""
    from cvxpy.reductions.solvers.conic_solvers.clarabel_conif import CLARABEL

    real = CLARABEL.solve_via_data
    monkeypatch.setattr(
        CLARABEL, "solve_via_data", lambda self, *args, **kwargs: _StoppedEarly(real(self, *args, **kwargs))
    )


@pytest.fixture
def clarabel_binding_stops_early(monkeypatch):
    """The same lie for the solves that call Clarabel's binding directly (the rate LMI's conic form): every
    ``clarabel.DefaultSolver(...).solve()`` reports InsufficientProgress and keeps its converged iterate."""
    import clarabel

    real = clarabel.DefaultSolver

    class StopsEarly:
        def __init__(self, *args, **kwargs):
            self._solver = real(*args, **kwargs)

        def solve(self):
            return _StoppedEarly(self._solver.solve())

        def __getattr__(self, name):
            return getattr(self._solver, name)

    monkeypatch.setattr(clarabel, "DefaultSolver", StopsEarly)


@pytest.fixture
def short_numbers(monkeypatch):
    """Every rounding in certify.engine.rational fails on a number longer than 4096 bits: a size guard that fails
    at once where an unbounded exact power (an exponent read from a file) would run for days."""
    from fractions import Fraction

    from certify.engine import rational

    real = rational.round_up

    def guarded(x, digits=rational.DIGITS):
        x = Fraction(x)
        assert max(x.numerator.bit_length(), x.denominator.bit_length()) <= 4096, "a number grew past the guard"
        return real(x, digits)

    monkeypatch.setattr(rational, "round_up", guarded)


#: node id -> marked slow, for every test this run collected, before -m, -k or --deselect drop any (filled by the
#: hook below; test_mutation_guard.py reads it instead of collecting the suite again in a subprocess)
COLLECTED_SLOW_MARKS: dict[str, bool] = {}


@pytest.hookimpl(tryfirst=True)
def pytest_collection_modifyitems(items):
    COLLECTED_SLOW_MARKS.update({item.nodeid: item.get_closest_marker("slow") is not None for item in items})


@pytest.fixture
def collected_slow_marks() -> dict[str, bool]:
    """{node id: marked slow} of every test this run collected (see COLLECTED_SLOW_MARKS)."""
    return COLLECTED_SLOW_MARKS


def _certify_caches():
    """Every functools cache of a loaded certify module (frozen_interval, frozen_set, the compiled LMI maps...)."""
    for name, module in list(sys.modules.items()):
        if name == "certify" or name.startswith("certify."):
            for value in list(vars(module).values()):
                if callable(getattr(value, "cache_clear", None)) and getattr(value, "__module__", None) == name:
                    yield value


@pytest.fixture(autouse=True)
def _cold_caches_under_mutmut():
    """Under mutmut, each test starts with every certify cache empty.

    mutmut forks each mutant's run from a process that has already run the tests: a cached function's result
    (``frozen_interval`` of the paper's system, say) is warm in every child, the cached function returns it
    without calling the mutated code under it, and the mutant survives without having run.  Outside mutmut the
    caches stay as they are (clearing them only costs time)."""
    if os.environ.get("MUTANT_UNDER_TEST"):
        for cached in _certify_caches():
            cached.cache_clear()
    yield


@pytest.fixture(scope="session")
def paper_audit():
    """``certify.audit()`` of the paper's config, run once per test process (several files read the same result)."""
    import certify

    return certify.audit()


@pytest.fixture(scope="session")
def paper_region(tmp_path_factory):
    """``certify region --fast --json --out DIR`` of the paper's config, run once per test process: the JSON document
    it printed (with its ``exit_code``) and DIR (``paper_region["out"]``, which tests must not change)."""
    import json

    from cli_runner import run_in_process

    out = tmp_path_factory.mktemp("paper_region") / "o"
    code, stdout, _ = run_in_process(["region", "--fast", "--json", "--out", str(out)], out.parent, timeout=120)
    return {**json.loads(stdout), "exit_code": code, "out": out}


#: Test modules that share one expensive per-process state, run on one xdist worker: the paper's audit and region
#: (the session fixtures above) and every derivation (computed once per process, each a few seconds of sympy); the
#: simulator's compiled numba kernels and torch.  Split across workers, each worker pays for them again.
SHARED_STATE_GROUPS = {
    "paper": (
        "test_api",
        "test_audit_cli",
        "test_paper_audit",
        "test_printed_claims",
        "test_rate_class",
        "test_region_cli",
        "test_derivations",
        "test_derive_cli",
        "test_derived",
        "test_identities",
        "test_paper_check",
        "test_rate_properties",
        "test_necessary",
    ),
    "simulation": (
        "test_sim_cli",
        "test_sim_clip",
        "test_sim_controllers",
        "test_sim_discretization",
        "test_sim_faithfulness",
        "test_sim_features",
        "test_sim_region",
        "test_sim_schedules",
        "test_falsify",
        "test_observer_map",
        "test_learn_ablation",
        "test_learn_labels",
        "test_learn_model",
        "test_learn_pipeline",
        "test_learn_realizability",
    ),
}
_GROUP_OF = {f"tests/{m}.py": group for group, modules in SHARED_STATE_GROUPS.items() for m in modules}


#: Work units handed out first, longest first (seconds measured over both tiers, make check): xdist's loadscope
#: orders units by test count, which put the 100-s test_quadratic_tightness (5 tests) last and left the other
#: worker idle for 52 s.  A unit not named keeps xdist's order after these.
LONGEST_FIRST = (
    "tests/test_mutation_guard.py",  # 167 s
    "tests/test_quadratic_tightness.py",  # 100 s
    "paper",  # 95 s (64 s in the fast tier)
    "tests/test_budget_bounds.py",  # 48 s
    "simulation",  # 45 s (24 s in the fast tier)
)


def shared_state_group(nodeid: str) -> str | None:
    """The SHARED_STATE_GROUPS entry a test's module belongs to, or None."""
    return _GROUP_OF.get(nodeid.split("::", 1)[0])


@pytest.hookimpl(optionalhook=True)  # without xdist (mutmut runs plain pytest) no such hook exists
def pytest_xdist_make_scheduler(config, log):
    """--dist loadscope, with the modules of one SHARED_STATE_GROUPS entry as one work unit and LONGEST_FIRST first.

    Measured on the fast tier: derivations computed by both workers 31 -> 4 (2.0 s of sympy), the simulator's numba
    kernels (3 s) and the paper's audit (2 s) computed by one worker instead of both."""
    if config.getoption("dist") != "loadscope":
        return None
    from xdist.scheduler import LoadScopeScheduling

    class SharedStateScheduling(LoadScopeScheduling):
        ordered = False  # LONGEST_FIRST applied to the work queue (once, when the first unit is handed out)

        def _split_scope(self, nodeid: str) -> str:
            return shared_state_group(nodeid) or super()._split_scope(nodeid)

        def _assign_work_unit(self, node) -> None:
            if not self.ordered:
                for unit in reversed(LONGEST_FIRST):
                    if unit in self.workqueue:
                        self.workqueue.move_to_end(unit, last=False)
                self.ordered = True
            super()._assign_work_unit(node)

    return SharedStateScheduling(config, log)
