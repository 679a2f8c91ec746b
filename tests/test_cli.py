"""The CLI contract: exit codes and one-line errors, never a traceback for bad input."""
import subprocess
import sys

from certify.cli import main
from certify.errors import ExitCode


def test_exit_codes_are_the_documented_numbers():
    assert [int(c) for c in ExitCode] == [0, 1, 2, 3, 101]


def test_unknown_command_is_bad_input(capsys):
    try:
        code = main(["no-such-command"])
    except SystemExit as exc:
        code = exc.code
    assert code == 2


def test_console_script_runs_as_module():
    out = subprocess.run([sys.executable, "-m", "certify", "--help"], capture_output=True, text=True, check=True)
    assert "Exit codes" in out.stdout
