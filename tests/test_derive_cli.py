"""`certify derive`: formats, label selection, exit codes, and A_d(rho) shown equal to (Ad)."""

from __future__ import annotations

import subprocess
import sys

import pytest
import sympy as sp
from certify.derivations import Derivation, Step, get

from certify.cli import derive
from certify.cli.app import main
from certify.cli.unicode_math import display_name, plain
from certify.errors import ExitCode


def run(argv, capsys):
    code = main(["derive", *argv])
    out, err = capsys.readouterr()
    return code, out, err


@pytest.fixture(scope="module")
def all_plain():
    """`certify derive` with no label (every derivation, unicode text), run once for the tests that read it all."""
    import contextlib
    import io

    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = main(["derive"])
    return code, out.getvalue(), err.getvalue()


def test_markdown_shows_derived_A_d_equal_to_printed_Ad(capsys):
    code, out, _ = run(["--markdown", "Ad"], capsys)
    assert code == ExitCode.CERTIFIED
    A = get("Ad")
    derived = f"$$ {sp.latex(A.lhs)} = {sp.latex(A.result)} $$"
    printed = f"$$ {sp.latex(A.lhs)} = {sp.latex(A.paper)} $$"
    assert derived in out and printed in out
    assert sp.latex(sp.zeros(3, 3)) in out and "— holds" in out
    # the Jacobian step shows the matrix, not a collapsed "False"
    assert "False" not in out
    assert "1 derivations, 1 match the paper" in out


def test_plain_text_lists_assumptions_steps_and_check(capsys):
    code, out, _ = run(["factor"], capsys)
    assert code == 0
    d = get("factor")
    for assumption in d.assumptions:
        assert f"- {display_name(assumption)}" in out
    assert display_name(d.steps[0].text) in out
    assert f"derived: {plain(sp.Eq(d.lhs, d.result, evaluate=False))}" in out
    assert "derived: uₚ,ₖ = " in out and "δx₁,ₖ" in out
    assert "-> HOLDS" in out


@pytest.mark.slow  # slow: renders every derivation as text (sympy, about 5 s); one derivation is rendered fast above and every derivation is checked fast in test_derivations
def test_plain_text_has_no_latex(all_plain):
    """Issue 13 #14: the terminal format is unicode from sympy's pretty printer; LaTeX only under --latex."""
    code, out, _ = all_plain
    assert code == 0
    latex = [line for line in out.splitlines() if "\\" in line or "_{" in line or "^{" in line]
    assert latex == []
    # a matrix relation is drawn, not re-evaluated to a bare False (Eq(symbol, Matrix) under xreplace)
    assert not [line for line in out.splitlines() if line.strip() in ("derived: False", "paper:   False", "False")]
    assert out.count("A_d(ρ) = ⎢") >= 3  # (Ad): the step, the derived and the printed form
    assert "α\u0302" in out and "ξₖ" in out and "≤" in out  # a hat, a Greek subscript and a bound survive


@pytest.mark.parametrize(
    ("latex", "text"),
    [
        ("\\delta x_{1\\,k}", "δx₁,ₖ"),
        ("\\dot{\\hat d}", "d\u0302\u0307"),
        ("\\bar\\nu", "ν\u0304"),
        ("alphahat_{k+1}", "α\u0302ₖ₊₁"),
        ("\\lambda_{\\min}(P)", "λₘᵢₙ(P)"),
        ("\\|\\xi_{k_0}\\|_P", "‖ξₖ₀‖_P"),
        ("A^T P A", "Aᵀ P A"),
        ("\\tilde u_{\\alpha,k}", "u\u0303_(α,k)"),
        ("T_c", "Tc"),
        ("w_-", "w₋"),
    ],
)
def test_symbol_names_become_unicode(latex, text):
    assert display_name(latex) == text


def test_bounds_print_as_inequalities(capsys):
    code, out, _ = run(["--markdown", "iss", "labelbound", "rhobound"], capsys)
    assert code == 0
    assert out.count(r"\le ") >= 6  # derived and printed form of each of the three bounds
    assert "Derived bound" in out


def test_latex_of_one_derivation_is_a_complete_document(capsys):
    code, out, _ = run(["--latex", "Ad"], capsys)
    assert code == 0
    assert out.startswith("\\documentclass") and out.rstrip().endswith("\\end{document}")
    assert out.count("\\section*{") == 1
    assert out.count("{") - out.count("\\{") == out.count("}") - out.count("\\}")


@pytest.mark.slow  # slow: renders every derivation as LaTeX (sympy, about 4 s); one derivation's LaTeX is fast above
def test_latex_is_a_complete_document(capsys):
    code, out, _ = run(["--latex"], capsys)
    assert code == 0
    assert out.startswith("\\documentclass") and out.rstrip().endswith("\\end{document}")
    assert out.count("\\section*{") == len(derive.select([]))
    # braces balance (a cheap well-formedness check without a TeX install)
    assert out.count("{") - out.count("\\{") == out.count("}") - out.count("\\}")


@pytest.mark.slow  # slow: renders every derivation as text (sympy, about 5 s, shared with the test above); the order is checked fast in test_derivations
def test_all_derivations_in_paper_order_by_default(all_plain):
    code, out, _ = all_plain
    assert code == 0
    assert out.index("(x1d)") < out.index("(factor)") < out.index("(Ad)") < out.index("(iss)")


def test_repeated_labels_are_printed_once(capsys):
    _, out, _ = run(["Ad", "Ad"], capsys)
    assert out.count("(Ad) ") == 1


def test_unknown_label_is_bad_input_with_one_line(capsys):
    code, out, err = run(["Ad", "no-such-label"], capsys)
    assert code == ExitCode.BAD_INPUT
    assert out == ""  # nothing half-written
    assert err.strip().count("\n") == 0 and "LABEL" in err and "no-such-label" in err


def test_markdown_and_latex_are_exclusive(capsys):
    with pytest.raises(SystemExit) as exc:
        main(["derive", "--markdown", "--latex"])
    assert exc.value.code == 2


def test_a_failing_derivation_exits_1(monkeypatch, capsys):
    good = get("dxid")
    wrong = Derivation(good.label, good.title, good.assumptions, good.steps, good.lhs, good.result, good.paper + 1)
    monkeypatch.setattr(derive, "select", lambda labels: [wrong])
    code, out, err = run(["dxid"], capsys)
    assert code == ExitCode.REFUTED
    assert "FAILS" in out and "dxid" in err


def test_render_flags_collapsed_steps():
    d = Derivation("demo", "demo", ("none",), (Step("bad", sp.false),), sp.Symbol("x"), sp.Integer(0), sp.Integer(0))
    doc, failing = derive.render([d], "text")
    assert "display error" in doc and failing == []


def test_console_script(tmp_path):
    out = subprocess.run(
        [sys.executable, "-m", "certify", "derive", "--markdown", "Ad"], capture_output=True, text=True
    )
    assert out.returncode == 0, out.stderr
    assert "## (Ad)" in out.stdout
