"""The ``certify`` command line: parse, call the library, render, map verdicts
to exit codes (:class:`certify.errors.ExitCode`).

Subcommands live one per module in :mod:`certify.cli` (listed by :func:`commands`);
each defines ``NAME``, ``HELP``, ``add_arguments(parser)`` and ``run(args) -> int``.
Heavy third-party libraries (cvxpy, torch, matplotlib, dask) are imported only
where they are used, so ``certify --help`` stays fast.
"""

from __future__ import annotations

import argparse
import json
import signal
import sys
import traceback
from functools import cache

from certify import __version__
from certify.cli.interrupt import INTERRUPTED, early_command, exit_interrupted, release_sigint, report_interrupt
from certify.engine.budget import BudgetSpent
from certify.errors import CertifyError, ExitCode


@cache
def commands() -> tuple:
    """Every subcommand module, in the order ``certify --help`` lists them.

    Imported on first use, inside :func:`main`'s ``try``: the command modules take about a second to
    import, and a Ctrl-C in that second must exit 130 with one line, not print a traceback.
    """
    from certify.cli import (  # deferred on purpose: see the docstring
        ablate,
        audit,
        coverage,
        derive,
        evaluate,
        interval,
        jsr,
        paper_check,
        region,
        simulate,
        sweep,
        train,
        verify,
    )

    return (
        audit,
        sweep,
        verify,
        interval,
        jsr,
        region,
        derive,
        simulate,
        train,
        coverage,
        ablate,
        evaluate,
        paper_check,
    )


def __getattr__(name: str):
    if name == "COMMANDS":  # PEP 562: the tuple of :func:`commands`, for callers that list the commands
        return commands()
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


class _Parser(argparse.ArgumentParser):
    """argparse with one-line errors: ``certify CMD: error: ...`` and exit 2 (bad input)."""

    json_errors = False  # set by main() when the command line asks for --json

    def error(self, message: str):
        if self.json_errors:
            _json_error(f"{message} (see {self.prog} --help)", ExitCode.BAD_INPUT)
        self.exit(int(ExitCode.BAD_INPUT), f"{self.prog}: error: {message} (see {self.prog} --help)\n")


def _json_error(message: str, code: ExitCode) -> None:
    """With --json, stdout still holds exactly one JSON document, also on error."""
    sys.stdout.write(json.dumps({"error": message, "exit_code": int(code)}) + "\n")
    sys.stdout.flush()


def build_parser(command: str | None = None) -> argparse.ArgumentParser:
    """The parser of every subcommand; with ``command``, only that one's arguments are added (the others are
    listed by name and help: a command line parses one command, and adding all arguments costs about 5 ms)."""
    parser = _Parser(
        prog="certify",
        description="Formal verification and certificate auditing of a learned sampled-data controller.",
        epilog=(
            "Exit codes: 0 certified/valid, 1 refuted/invalid, 2 bad input, 3 inconclusive, 130 interrupted, "
            "101 internal error."
        ),
    )
    parser.add_argument("--version", action="version", version=f"certify {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    for mod in commands():
        p = sub.add_parser(mod.NAME, help=mod.HELP, description=getattr(mod, "DESCRIPTION", mod.HELP))
        if command is None or mod.NAME == command:
            mod.add_arguments(p)
        p.set_defaults(_run=mod.run)
    return parser


def _fail(args, message: str, code: ExitCode) -> int:
    """One line on stderr (and the JSON error document on stdout under --json); the exit code."""
    line = " ".join(str(message).split())  # one line, whatever the message held
    if getattr(args, "json", False):
        _json_error(line, code)
    who = f"certify {args.command}" if getattr(args, "command", None) else "certify"
    print(f"{who}: {'error' if code == ExitCode.BAD_INPUT else 'stopped'}: {line}", file=sys.stderr)
    return int(code)


def _early_args(argv: list[str]) -> argparse.Namespace:
    """What is known of the command line before it is parsed (for an interrupt during the imports)."""
    return argparse.Namespace(command=early_command(argv), json="--json" in argv)


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else list(argv)
    _Parser.json_errors = "--json" in argv
    args = _early_args(argv)
    try:
        parser = build_parser(early_command(argv))  # imports every command module (about a second): inside the try
        release_sigint()  # a Ctrl-C held back during the imports (certify.cli.start) is raised here
        args = parser.parse_args(argv)  # argparse exits 2 on bad flags, as the contract says
        if not getattr(args, "_run", None):
            parser.print_help(sys.stderr)
            return int(ExitCode.BAD_INPUT)
        code = args._run(args)
    except CertifyError as exc:
        return _fail(args, str(exc), ExitCode.BAD_INPUT)
    except BudgetSpent as exc:  # a step the command's budget cut short: nothing decided (commands catch it first)
        return _fail(args, f"inconclusive: {exc}", ExitCode.INCONCLUSIVE)
    except KeyboardInterrupt:
        return _fail(args, INTERRUPTED, ExitCode.INTERRUPTED)
    except BrokenPipeError:
        return 0
    except Exception as exc:
        traceback.print_exc(file=sys.stderr)
        if getattr(args, "json", False):
            _json_error(f"internal error: {type(exc).__name__}: {exc}", ExitCode.INTERNAL_ERROR)
        print(
            f"certify {args.command}: internal error (a bug in certify, please report it): {type(exc).__name__}: {exc}",
            file=sys.stderr,
        )
        return int(ExitCode.INTERNAL_ERROR)
    return int(code)


def entry() -> None:  # pragma: no cover - console-script shim (tests run it through python -m certify)
    """The console command: :func:`main`, and 130 with one line for a Ctrl-C at any moment around it.

    A second Ctrl-C can arrive while :func:`main` handles the first, or while the interpreter shuts down
    (a sweep's worker pool is being joined): once the exit code is known nothing is left to interrupt.
    """
    argv = sys.argv[1:]
    try:
        code = main(argv)
    except KeyboardInterrupt:  # while main() handled another one, or returned
        report_interrupt(argv)
        code = int(ExitCode.INTERRUPTED)
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # the exit code is decided: shutdown is not interruptible
    if code == ExitCode.INTERRUPTED:
        exit_interrupted()  # not sys.exit: see certify.cli.interrupt.exit_interrupted
    sys.exit(code)


if __name__ == "__main__":  # pragma: no cover
    entry()
