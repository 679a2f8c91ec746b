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
