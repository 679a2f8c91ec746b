"""The xdist work units of tests/conftest.py: SHARED_STATE_GROUPS and LONGEST_FIRST name real modules and groups."""

from collections import Counter
from pathlib import Path

from conftest import LONGEST_FIRST, SHARED_STATE_GROUPS, shared_state_group

TESTS = Path(__file__).resolve().parent


def test_every_grouped_module_exists_and_is_in_one_group():
    named = [m for modules in SHARED_STATE_GROUPS.values() for m in modules]
    assert [m for m, n in Counter(named).items() if n > 1] == []
    assert [m for m in named if not (TESTS / f"{m}.py").is_file()] == []


def test_a_grouped_module_is_one_work_unit_and_others_keep_their_own():
    assert shared_state_group("tests/test_api.py::test_overrides_are_exact_and_named") == "paper"
    assert shared_state_group("tests/test_derivations.py::test_x[Ad]") == "paper"
    assert shared_state_group("tests/test_sim_cli.py::test_y") == "simulation"
    assert shared_state_group("tests/test_bad_inputs.py::test_z") is None
    assert shared_state_group("tests/test_api_extra.py::test_w") is None  # a prefix is not the module


def test_the_longest_units_named_are_groups_or_modules():
    assert len(set(LONGEST_FIRST)) == len(LONGEST_FIRST)
    assert [u for u in LONGEST_FIRST if u not in SHARED_STATE_GROUPS and not (TESTS.parent / u).is_file()] == []
