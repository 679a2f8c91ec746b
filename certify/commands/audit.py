"""``certify audit``: placeholder until the certificate engine lands (issue 3/4).

It never fakes a verdict: it says so and exits 3 (inconclusive).
"""
from __future__ import annotations

import sys

from certify.errors import ExitCode

NAME = "audit"
HELP = "run the audit checklist on a configuration (default: the paper's)"
ORDER = 10


def add_arguments(parser) -> None:
    parser.add_argument("config", nargs="?", help="audit TOML (default: the embedded audits/paper.toml)")
    parser.add_argument("--out", help="report folder")


def run(args) -> int:
    print("certify audit: not yet implemented; no verdict is given", file=sys.stderr)
    return int(ExitCode.INCONCLUSIVE)
