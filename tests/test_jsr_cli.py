"""``certify jsr FILE.json``: one JSON document with exact bounds, strict input, exit codes 0 / 2 / 3."""

from __future__ import annotations

import json
import math
from fractions import Fraction

import pytest

import certify.engine.jsr.enclosure as jsr_engine
from certify.cli.app import main
from certify.engine.system import SampledSystem


def _write(tmp_path, obj, name="in.json") -> str:
    path = tmp_path / name
    path.write_text(obj if isinstance(obj, str) else json.dumps(obj), encoding="utf-8")
    return str(path)


def test_json_output_is_one_document_with_exact_bounds(tmp_path, capsys):
    # the golden pair: JSR = (1 + sqrt 5)/2 (Jungers 2009); entries as JSON integers and as strings
    path = _write(tmp_path, {"matrices": [[[1, 1], [0, 1]], [["1", "0"], ["1", "1"]]]})
    assert main(["jsr", path, "--json", "--seconds", "10"]) == 0
    out = json.loads(capsys.readouterr().out)  # exactly one document
    lower, upper = Fraction(out["lower"]), Fraction(out["upper"])
    assert lower <= (1 + math.sqrt(5)) / 2 <= upper
    assert out["witness"]["product"] and out["certificate"]["certificate"]["P"]


@pytest.mark.slow  # slow: the paper family's JSR through the CLI (about 3 s); test_jsr certifies the same family fast
def test_affine_family_of_the_paper(tmp_path, capsys):
    system = SampledSystem.paper()
    one, two = system.A_exact(1), system.A_exact(2)
    A1 = [[str(b - a) for a, b in zip(r1, r2)] for r1, r2 in zip(one, two)]
    A0 = [[str(a - (b - a)) for a, b in zip(r1, r2)] for r1, r2 in zip(one, two)]
    path = _write(tmp_path, {"A0": A0, "A1": A1, "rho": ["0.1", "4"]})
    assert main(["jsr", path, "--json", "--seconds", "10"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert Fraction(out["lower"]) <= Fraction(out["upper"]) < 1  # stable under arbitrary switching on [0.1, 4]
    assert out["input"]["origin"] == {"kind": "affine", "rho": ["1/10", "4"]}


def test_human_output_and_degree(tmp_path, capsys):
    path = _write(tmp_path, {"matrices": [[[1, 0], [1, 0]], [[0, 1], [0, -1]]]})  # [PJ08] Ex. 2.8: JSR 1
    assert main(["jsr", path, "--degree", "4", "--seconds", "10"]) == 0
    text = capsys.readouterr().out
    assert "lower" in text and "upper" in text and "degree 4" in text


@pytest.mark.parametrize(
    "content, field",
    [
        ({"matrices": [[[1, "x"], [0, 1]]]}, "matrices[0][0][1]"),
        ({"matrices": [[[1, 2], [3]]]}, "matrices[0]"),
        ({"matrices": [[[1]], [[1, 0], [0, 1]]]}, "matrices[1]"),
        ({"matrices": []}, "matrices"),
        ({"matrices": [[[True]]]}, "matrices[0][0][0]"),
        ({"matrices": [[["1e999999"]]]}, "matrices[0][0][0]"),
        ({"A0": [[1]], "A1": [[1]]}, "rho"),
        ({"A0": [[1]], "A1": [[1]], "rho": ["2", "1"]}, "rho"),
        ({"A0": [[1]], "A1": [[1, 0], [0, 1]], "rho": [0, 1]}, "A1"),
        ({"matrices": [[[1]]], "extra": 1}, "extra"),
        ('{"matrices": [[[1]]], "matrices": [[[2]]]}', "duplicate key"),
        ('{"matrices": [[[NaN]]]}', "NaN"),
        ("[1, 2", "not valid JSON"),
    ],
)
def test_malformed_input_is_exit_2_with_a_one_line_message(tmp_path, capsys, content, field):
    assert main(["jsr", _write(tmp_path, content)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and field in err


@pytest.mark.parametrize("flag", [["--degree", "3"], ["--degree", "two"], ["--seconds", "-1"]])
def test_bad_flags_are_exit_2(tmp_path, capsys, flag):
    assert main(["jsr", _write(tmp_path, {"matrices": [[[1]]]}), *flag]) == 2


def test_missing_file_is_exit_2(tmp_path, capsys):
    assert main(["jsr", str(tmp_path / "absent.json")]) == 2


def test_no_upper_bound_is_exit_3(tmp_path, capsys, monkeypatch):
    monkeypatch.setattr(jsr_engine, "default_strategies", lambda degree=2: [])  # no strategy: nothing proved above
    path = _write(tmp_path, {"matrices": [[[1, 1], [0, 1]]]})
    assert main(["jsr", path, "--json", "--seconds", "0.5"]) == 3
    out = json.loads(capsys.readouterr().out)
    assert out["upper"] is None and Fraction(out["lower"]) <= 1


def test_a_budget_spent_in_the_exact_attempt_still_reports_the_enclosure(tmp_path, capsys, monkeypatch):
    """The exact attempt's polytope growth checks the command's budget at every product; spent there, the attempt
    proves nothing and the command still prints its document (exit 3), not an error in place of the lower bound."""
    import certify.engine.jsr.ladder as ladder
    from certify.engine.budget import checkpoint

    def exact_step_past_the_budget(*args, **kwargs):
        while True:  # a long exact step: only the command's budget ends it
            checkpoint()

    monkeypatch.setattr(ladder, "exact_jsr", exact_step_past_the_budget)
    path = _write(tmp_path, {"matrices": [[[1, 1], [0, 1]], [["1", "0"], ["1", "1"]]]})
    assert main(["jsr", path, "--json", "--seconds", "0.5"]) == 3
    out = json.loads(capsys.readouterr().out)
    assert out["upper"] is None and Fraction(out["lower"]) > 1  # the witness bound proved before the exact attempt
    assert out["exact"]["proved"] is False and "budget of 0.5 s spent" in out["exact"]["reason"]
    assert "budget of 0.5 s spent" in out["stopped"]


def test_seconds_bounds_the_whole_command_and_a_spent_budget_is_reported(tmp_path, capsys):
    """--seconds is the budget of the search, the solves and the exact checks together; when it runs out before an
    upper bound is proved, the output says so (exit 3), never a bound it did not prove."""
    path = _write(tmp_path, {"matrices": [[[1, 1], [0, 1]], [["1", "0"], ["1", "1"]]]})
    assert main(["jsr", path, "--json", "--seconds", "0.01"]) == 3
    out = json.loads(capsys.readouterr().out)
    assert out["upper"] is None and "budget of 0.01 s spent" in out["stopped"] and "--seconds" in out["stopped"]


def test_a_399_digit_entry_is_printed_exactly_not_through_a_float(tmp_path, capsys):
    # the JSR of diag(10^398, 1) is 10^398, far beyond the float range: _render's float() raised OverflowError
    path = _write(tmp_path, {"matrices": [[["1" + "0" * 398, "0"], ["0", "1"]]]})
    assert main(["jsr", path, "--seconds", "10"]) == 0
    out = capsys.readouterr().out
    lower, upper = (line.split()[1] for line in out.splitlines() if line.startswith(("lower", "upper")))
    assert Fraction(lower) <= 10**398 <= Fraction(upper)  # rounded on their safe sides, exactly
    assert main(["jsr", path, "--json", "--seconds", "10"]) == 0
    doc = json.loads(capsys.readouterr().out)  # strict JSON: no Infinity
    assert Fraction(doc["lower"]) <= 10**398 <= Fraction(doc["upper"])
    assert doc["upper_float"] is None and doc["lower_float"] <= 10**398  # no float above the bound exists


def test_json_floats_are_their_decimal_text_and_python_floats_their_shortest_repr(tmp_path):
    from certify.engine.jsr.file import load_matrix_set
    from certify.engine.jsr.matrix_set import MatrixSet, matrix_set

    path = _write(tmp_path, '{"matrices": [[[0.3, 1e-4], [0, 0.1]]]}')
    assert load_matrix_set(path).matrices[0] == ((Fraction(3, 10), Fraction(1, 10000)), (0, Fraction(1, 10)))
    # the Python API: a float is read through its shortest repr, never as the binary fraction Fraction(0.3)
    assert matrix_set([[[0.3]]]).matrices[0][0][0] == Fraction(3, 10)
    assert MatrixSet.affine([[0.3]], [[1]], 0.1, 0.2).matrices == (((Fraction(2, 5),),), ((Fraction(1, 2),),))


@pytest.mark.parametrize(
    "argv, fragment",
    [
        (["--degree", "\uff14"], "--degree"),
        (["--degree", "\u0664"], "--degree"),
        (["--degree", "1_0"], "--degree"),  # int() reads 10, an even degree main accepted
        (["--seconds", "\uff11"], "--seconds"),
        (["--seconds", "1_0"], "--seconds"),
    ],
    ids=["degree-fullwidth", "degree-arabic-indic", "degree-underscore", "seconds-fullwidth", "seconds-underscore"],
)
def test_flags_take_ascii_digits_only(tmp_path, capsys, argv, fragment):
    path = _write(tmp_path, {"matrices": [[["1/2"]]]})
    assert main(["jsr", path, *argv]) == 2
    err = capsys.readouterr().err
    assert fragment in err and len(err.strip().splitlines()) == 1
