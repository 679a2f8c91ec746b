"""``certify audit [CONFIG.toml] [--k1 X] [--k2 X] [--Tc X] [--rho LO HI] [--budget S] [--out DIR] [--json]``.

Runs the checklist of :mod:`certify.auditing` on a configuration (default: the
embedded ``audits/paper.toml``, flags override the file), prints the table to
stdout (or, with ``--json``, exactly one JSON document) and exits with the
verdict: 0 certified, 1 refuted / a required check failed, 2 bad input, 3 inconclusive, 130 interrupted.
``--out DIR`` writes report.md, a self-contained report.html, certificate.json
and the PNG figures, atomically.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

from certify.application.audit_config import apply_overrides, load_audit_config
from certify.atomic import check_output_dir
from certify.auditing.checklist import format_table
from certify.auditing.context import check_student_files
from certify.auditing.run import run_audit
from certify.cli.arguments import add_force, seconds
from certify.console import log
from certify.engine.budget import DEFAULT_SECONDS, Budget
from certify.report.audit_json import audit_document
from certify.report.certificate_file import certificate_document
from certify.report.write import COMMAND as REPORT_COMMAND
from certify.report.write import write_report

NAME = "audit"
HELP = "run the audit checklist on a configuration (default: the paper's)"
DESCRIPTION = (
    "Run the audit checklist on CONFIG.toml (default: the embedded audits/paper.toml; "
    "flags override the file). Exit 0 certified, 1 refuted or a required check failed, "
    "2 bad input, 3 inconclusive, 101 internal error."
)


def add_arguments(parser) -> None:
    parser.add_argument(
        "config", nargs="?", help="audit TOML (default: the embedded audits/paper.toml; keys in audits/README.md)"
    )
    parser.add_argument("--k1", metavar="X", help="outer gain k1 [1/s] (overrides system.k1)")
    parser.add_argument("--k2", metavar="X", help="inner gain k2 [1/s] (overrides system.k2)")
    parser.add_argument("--Tc", metavar="X", help="sample period Tc [s] (overrides system.Tc)")
    parser.add_argument(
        "--rho", nargs=2, metavar=("LO", "HI"), help="interval of rho = a * alpha_hat [-] (overrides certificate.rho)"
    )
    parser.add_argument(
        "--out", metavar="DIR", help="write report.md, report.html, certificate.json and figures to DIR (atomically)"
    )
    add_force(parser)
    parser.add_argument(
        "--budget",
        type=seconds,
        default=DEFAULT_SECONDS,
        metavar="SECONDS",
        help=f"time budget of the searches [s] (default {DEFAULT_SECONDS:g}); a search it stops is inconclusive",
    )
    parser.add_argument("--json", action="store_true", help="print exactly one JSON document to stdout")


def run(args) -> int:
    config = apply_overrides(
        load_audit_config(args.config), k1=args.k1, k2=args.k2, Tc=args.Tc, rho=tuple(args.rho) if args.rho else None
    )
    if args.out:
        check_output_dir(
            Path(args.out), "--out", REPORT_COMMAND, args.force
        )  # fail fast (exit 2) before any work on an unwritable --out
    check_student_files(config)  # a corrupt model folder or dataset: one line, before any work
    log(f"certify audit: {config.describe()}")
    result = run_audit(config, figures=bool(args.out), budget=Budget(args.budget, label="certify audit", report=True))
    cert_doc = certificate_document(result)
    if args.out:
        write_report(result, args.out, cert_doc, force=args.force)
        log(f"certify audit: report written to {args.out}")
    if args.json:
        sys.stdout.write(json.dumps(audit_document(result, cert_doc), indent=2) + "\n")
    else:
        print(format_table(result.items))
        print()
        print(f"verdict: {result.verdict.value} (exit {int(result.exit_code)}): {result.reason}")
        print(result.deployment)
        log(f"certify audit: {result.seconds:.2f} s")
    return int(result.exit_code)
