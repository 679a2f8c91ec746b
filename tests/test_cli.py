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


def _commands():
    from certify.cli.app import COMMANDS

    return [module.NAME for module in COMMANDS]


def test_every_command_has_help(capsys):
    """--help of every command prints and exits 0 (a '%' in a help string once made argparse raise)."""
    import pytest

    for name in _commands():
        with pytest.raises(SystemExit) as exc:
            main([name, "--help"])
        assert exc.value.code == 0, name
        out = capsys.readouterr().out
        assert f"usage: certify {name}" in out and ":func:" not in out and "``" not in out, name


def test_physical_flags_give_their_units():
    """Issue 13 #13: every flag that takes a gain, a period, a rho or a time names its unit."""
    from certify.cli.app import build_parser

    units = {
        "k1": "[1/s]",
        "k2": "[1/s]",
        "Tc": "[s]",
        "rho": "[-]",
        "rho_lo": "[-]",
        "rho_hi": "[-]",
        "budget": "[s]",
        "seconds": "[s]",
        "clip": "[-]",
        "a": "[-]",
        "delta": "[-]",
    }
    parser = build_parser()
    sub = next(a for a in parser._actions if a.__class__.__name__ == "_SubParsersAction")
    checked = 0
    for name, command in sub.choices.items():
        for action in command._actions:
            if action.dest in units and action.help:
                assert units[action.dest] in action.help, (name, action.dest, action.help)
                checked += 1
    assert checked >= 12


def test_a_parser_built_for_one_command_parses_it_as_the_full_parser_does():
    """main() builds only the named command's arguments: its help, the top-level help and a parse are the full
    parser's; another command is listed but has no arguments of its own."""
    from certify.cli.app import build_parser

    def subparsers(parser):
        return next(a for a in parser._actions if a.__class__.__name__ == "_SubParsersAction").choices

    full, region = build_parser(), build_parser("region")
    assert region.format_help() == full.format_help()
    assert subparsers(region)["region"].format_help() == subparsers(full)["region"].format_help()
    argv = ["region", "--clip", "1", "10", "--fast", "--json"]
    assert vars(region.parse_args(argv)) == vars(full.parse_args(argv))
    assert [a.dest for a in subparsers(region)["audit"]._actions] == ["help"]
    assert len(subparsers(full)["audit"]._actions) > 5


def _interrupted_after_start(argv: list[str], delay: float) -> tuple[int, str]:
    """``python -X importtime -m certify argv``, SIGINT ``delay`` s after certify's first module is imported.

    -X importtime prints a line as each module finishes importing: the line of certify.cli.start says certify's
    own code runs (the interpreter's start before it, about 50 ms, is out of certify's reach).
    """
    import os
    import signal
    import time

    proc = subprocess.Popen(
        [sys.executable, "-X", "importtime", "-m", "certify", *argv],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        # a background job of a non-interactive shell inherits SIGINT ignored: give it the default, as a terminal
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
    )
    lines = []
    for line in proc.stderr:
        lines.append(line)
        if line.rstrip().endswith("certify.cli.start"):
            break
    time.sleep(delay)
    os.kill(proc.pid, signal.SIGINT)
    _, rest = proc.communicate(timeout=60)
    err = "".join(line for line in [*lines, *rest.splitlines(keepends=True)] if not line.startswith("import time:"))
    return proc.returncode, err


def test_ctrl_c_in_the_first_second_exits_130_with_one_line():
    # the command modules take about a second to import: a Ctrl-C then printed a traceback and the process
    # ended by SIGINT (exit -2); 0.0 s falls in certify.cli.start's own imports, 0.3-0.9 s in the commands'
    for delay in (0.0, 0.3, 0.6, 0.9):
        code, err = _interrupted_after_start(["interval", "--k2", "1e-3", "--budget", "5"], delay)
        assert code == 130 and "Traceback" not in err, (delay, code, err[-2000:])
        assert err.strip().splitlines() == ["certify interval: stopped: interrupted (SIGINT); completed work was kept"]
