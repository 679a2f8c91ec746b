"""certify.engine.affine, system_file and statespace: the general system type, its file and python-control."""

from __future__ import annotations

import importlib
import json
from fractions import Fraction as F

import numpy as np
import pytest
from _lazy import Lazy

from certify import derived
from certify.engine.affine import MAX_STATES, AffineSystem, SystemDefinitionError
from certify.engine.statespace import StateSpaceError
from certify.engine.system import SampledSystem
from certify.engine.system_file import SystemFileError, load_system, loads_system

# python-control on first use: collecting this file in every pytest worker need not import it (about 1 s)
control = Lazy(lambda: importlib.import_module("control"))


def test_entries_are_read_exactly_floats_by_their_shortest_repr():
    s = AffineSystem([["1/3", 0.1], [2, "1e-4"]], [[0, 0], [0, F(1, 7)]])
    assert s.A0 == ((F(1, 3), F(1, 10)), (F(2), F(1, 10000)))
    assert s.A_exact("1/2") == ((F(1, 3), F(1, 10)), (F(2), F(1, 10000) + F(1, 14)))
    assert np.allclose(s.A(0.5), [[1 / 3, 0.1], [2, 1e-4 + 1 / 14]])


@pytest.mark.parametrize(
    ("A0", "A1", "needle"),
    [
        ([[1, 2]], [[1]], "A0 must be square (1x1): row 0 has 2 entries"),
        ([[1]], [[1, 0], [0, 1]], "A1 is 2x2 but A0 is 1x1"),
        ([], [[1]], "A0 must be a non-empty list of rows"),
        ([[float("nan")]], [[1]], "A0[0][0] must be finite"),
        ([["1/0"]], [[1]], "A0[0][0]"),
        ([[True]], [[1]], "A0[0][0] must be a number"),
        ([[0] * 17 for _ in range(17)], [[0] * 17 for _ in range(17)], f"at most {MAX_STATES} states"),
    ],
)
def test_malformed_matrices_name_the_matrix_and_the_entry(A0, A1, needle):
    with pytest.raises(SystemDefinitionError) as info:
        AffineSystem(A0, A1)
    assert needle in str(info.value) and "\n" not in str(info.value)


def test_state_names_are_checked():
    assert AffineSystem([[0, 0], [0, 0]], [[0, 0], [0, 0]], states=("x", "v")).states == ("x", "v")
    for bad, needle in ((("x",), "all 2 states"), (("x", "x"), "distinct"), (("x", ""), "states[1]")):
        with pytest.raises(SystemDefinitionError, match=needle.replace("[", r"\[").replace("]", r"\]")):
            AffineSystem([[0, 0], [0, 0]], [[0, 0], [0, 0]], states=bad)


def test_the_paper_loop_is_an_affine_family_built_from_the_derivation():
    system = SampledSystem("10", "100", "1e-4")
    family = system.affine()
    for rho in (F(1, 10), F(4), F(1009, 10), F(7, 3)):
        assert family.A_exact(rho) == system.A_exact(rho)  # affine in rho, exactly
    assert family.scale == F(1, 10000) and family.states == ("e", "w", "w_prev")
    # A1 is the rho-column of (Ad): only the middle row depends on rho
    entries = derived.A_d_entries(system.k1, system.k2, system.Tc, F(1))
    assert family.A1[1] == (system.Tc * system.k1 * system.k2, F(0), -system.Tc * system.k2)
    assert len(entries) == 9


def test_repr_is_one_short_line():
    text = repr(SampledSystem("10", "100", "1e-4").affine())
    assert len(text) < 200 and "\n" not in text and "n = 3" in text


# -------------------------------------------------------------------------------- system files
def test_a_json_system_file_round_trips(tmp_path):
    system = AffineSystem([["1/2", "1e-3"], [0, "0.9"]], [[0, 0], ["-1/10", 0]], states=("x", "v"), scale="1e-3")
    path = tmp_path / "s.json"
    path.write_text(json.dumps({**system.to_json(), "rho": ["0.1", "4"], "meta": {"who": "me"}}))
    loaded = load_system(path)
    assert loaded.system == system and loaded.rho == (F(1, 10), F(4))


def test_a_toml_system_file_reads_bare_floats_by_their_text(tmp_path):
    path = tmp_path / "s.toml"
    path.write_text('A0 = [[0.1, 0], [0, "1/3"]]\nA1 = [[1, 0], [0, 0]]\nrho = [-1, 0.5]\nname = "toy"\n')
    loaded = load_system(path)
    assert loaded.system.A0[0][0] == F(1, 10) and loaded.rho == (F(-1), F(1, 2))
    assert loaded.system.name == "toy"


@pytest.mark.parametrize(
    ("text", "needle"),
    [
        ('{"A0": [[1]]}', "missing key 'A1'"),
        ('{"A0": [[1]], "A1": [[1]], "B": 1}', "unknown key 'B'"),
        ('{"A0": [[1, 2], [3]], "A1": [[1, 2], [3, 4]]}', "row 1 has 1 entries"),
        ('{"A0": [[1]], "A1": [[1]], "rho": [2, 1]}', "rho must satisfy lo <= hi"),
        ('{"A0": [[1]], "A1": [[1]], "rho": [1]}', "rho must be a list [lo, hi]"),
        ('{"A0": [[NaN]], "A1": [[1]]}', "NaN"),
        ('{"A0": [["x"]], "A1": [[1]]}', "A0[0][0]"),
        ('{"A0": [[null]], "A1": [[1]]}', "A0[0][0] must be an exact number"),
        ('{"A0": [], "A1": [[1]]}', "A0 must be a non-empty list"),
        ("[1, 2]", "must be an object"),
        ('{"A0": [[1]], "A1": [[1]], "name": 3}', "name must be a string"),
    ],
)
def test_malformed_system_files_give_one_line(text, needle):
    with pytest.raises(SystemFileError) as info:
        loads_system(text, "s.json")
    message = str(info.value)
    assert needle in message and "\n" not in message, message


def test_unreadable_system_files(tmp_path):
    with pytest.raises(SystemFileError, match="no such file"):
        load_system(tmp_path / "missing.json")
    with pytest.raises(SystemFileError, match="is a directory"):
        load_system(tmp_path)
    (tmp_path / "bad.toml").write_text("A0 = [[1]\n")
    with pytest.raises(SystemFileError, match="malformed TOML"):
        load_system(tmp_path / "bad.toml")


# -------------------------------------------------------------------------------- python-control
def _loop(rho: float, dt=0.01) -> control.StateSpace:
    # a sampled mass-spring-damper with a feedback gain that scales with rho
    A = [[1.0, dt], [-0.5 * dt * rho, 1.0 - 0.2 * dt]]
    return control.ss(A, [[0.0], [dt]], [[1.0, 0.0]], [[0.0]], dt, states=["pos", "vel"])


def test_from_two_statespace_objects_and_back():
    system = AffineSystem.from_statespace(_loop(0.0), _loop(1.0))
    assert system.states == ("pos", "vel")
    # 0.01 and -0.5 * 0.01 are read by their shortest repr: the numbers the user typed
    assert system.A0[0][1] == F(1, 100) and system.A1[1][0] == F(-1, 200)
    back = system.to_statespace("0.5")
    assert np.allclose(back.A, _loop(0.5).A) and back.dt == 0.01
    assert np.allclose(back.B, _loop(0.5).B) and np.allclose(back.C, _loop(0.5).C)


def test_an_A1_matrix_may_stand_for_the_second_statespace():
    system = AffineSystem.from_statespace(_loop(0.0), [[0, 0], ["-0.005", 0]])
    assert system == AffineSystem.from_statespace(_loop(0.0), _loop(1.0))


@pytest.mark.parametrize(
    ("inputs", "needle"),
    [
        (lambda: (control.ss([[-1.0]], [[1.0]], [[1.0]], [[0.0]]), None), "discrete-time"),
        (lambda: (_loop(0.0), _loop(1.0, dt=0.02)), "same sample time"),
        (lambda: ("A", None), "StateSpace"),
        (lambda: (_loop(0.0), None), "ss1 is required"),
    ],
    ids=["continuous", "two-sample-times", "not-a-statespace", "one-statespace"],
)
def test_statespace_input_is_checked(inputs, needle):
    ss0, ss1 = inputs()  # built in the test, so that collecting the file does not import python-control
    with pytest.raises((SystemDefinitionError, StateSpaceError), match=needle):
        AffineSystem.from_statespace(ss0, ss1)


def test_dlyap_solution_passes_the_exact_lyapunov_check_of_the_frozen_system():
    """python-control as a cross-check: control.dlyap's X for a frozen A(rho), rounded to rationals, satisfies
    A X A^T - X = -Q up to its rounding, and X is positive definite exactly (LDL^T of certify.engine.linalg)."""
    from certify.engine.linalg import is_positive_definite

    system = AffineSystem.from_statespace(_loop(0.0), _loop(1.0))
    A = system.A(2.0)
    X = control.dlyap(A.T, np.eye(2))  # A^T X A - X + I = 0
    Xr = tuple(tuple(F(float(x)).limit_denominator(10**12) for x in row) for row in (X + X.T) / 2)
    assert is_positive_definite(Xr)
    Ae = system.A_exact(2)
    decrease = [
        [Xr[i][j] - sum(Ae[k][i] * Xr[k][m] * Ae[m][j] for k in range(2) for m in range(2)) for j in range(2)]
        for i in range(2)
    ]
    assert is_positive_definite(tuple(map(tuple, decrease)))  # X - A^T X A ~ I > 0, exactly
