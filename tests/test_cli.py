"""The CLI contract: exit codes and one-line errors, never a traceback for bad input."""
import subprocess
import sys

from certify.cli.app import main
from certify.errors import ExitCode


def test_exit_codes_are_the_documented_numbers():
    assert [int(c) for c in ExitCode] == [0, 1, 2, 3, 130, 101]


def test_unknown_command_is_bad_input(capsys):
    try:
        code = main(["no-such-command"])
    except SystemExit as exc:
        code = exc.code
    assert code == 2


def test_console_script_runs_as_module():
    out = subprocess.run([sys.executable, "-m", "certify", "--help"], capture_output=True, text=True, check=True)
    assert "Exit codes" in out.stdout


def test_bad_flags_give_one_line_and_exit_2():
    for argv in (["audit", "--bogus"], ["verify"], ["interval", "--k1"]):
        out = subprocess.run([sys.executable, "-m", "certify", *argv], capture_output=True, text=True)
        assert out.returncode == 2, argv
        assert out.stdout == ""
        assert len(out.stderr.strip().splitlines()) == 1, out.stderr
        assert "error:" in out.stderr


def test_huge_exponent_is_rejected_not_parsed():
    import pytest

    from certify.errors import ParameterError
    from certify.numbers import parse_exact

    with pytest.raises(ParameterError, match="exponent"):
        parse_exact("1e-999999999", "Tc")  # would build a billion-digit integer
