"""``certify audit [CONFIG.toml] [--k1 X] [--k2 X] [--Tc X] [--rho LO HI] [--out DIR] [--json]``.

Runs the checklist of :mod:`certify.audit` on a configuration (default: the
embedded ``audits/paper.toml``, flags override the file), prints the table to
stdout (or, with ``--json``, exactly one JSON document) and exits with the
verdict: 0 certified, 1 refuted / a required check failed, 3 inconclusive.
``--out DIR`` writes report.md, a self-contained report.html, certificate.json
and the PNG figures, atomically.
"""
from __future__ import annotations

import json
import sys

NAME = "audit"
HELP = "run the audit checklist on a configuration (default: the paper's)"
DESCRIPTION = (
    "Run the audit checklist on CONFIG.toml (default: the embedded audits/paper.toml; "
    "flags override the file). Exit 0 certified, 1 refuted or a required check failed, "
    "2 bad input, 3 inconclusive, 101 internal error."
)
ORDER = 10


def add_arguments(parser) -> None:
    parser.add_argument("config", nargs="?", help="audit TOML (default: the embedded audits/paper.toml; keys in audits/README.md)")
    parser.add_argument("--k1", metavar="X", help="outer gain k1 [1/s] (overrides system.k1)")
    parser.add_argument("--k2", metavar="X", help="inner gain k2 [1/s] (overrides system.k2)")
    parser.add_argument("--Tc", metavar="X", help="sample period Tc [s] (overrides system.Tc)")
    parser.add_argument("--rho", nargs=2, metavar=("LO", "HI"), help="interval of rho = a * alpha_hat (overrides certificate.rho)")
    parser.add_argument("--out", metavar="DIR", help="write report.md, report.html, certificate.json and figures to DIR (atomically)")
    parser.add_argument("--json", action="store_true", help="print exactly one JSON document to stdout")


def audit_json(result, cert_doc) -> dict:
    """The ``--json`` document: verdict, checks [{id, status, detail, ...}], certificate."""
    return {
        "verdict": result.verdict.name.value,
        "exit_code": int(result.verdict.exit_code),
        "reason": result.verdict.reason,
        "config": result.config.as_dict(),
        "overrides": list(result.config.overrides),
        "checks": [item.as_json() for item in result.items],
        "certificate": cert_doc,
        "seconds": result.seconds,
    }


def run(args) -> int:
    from certify.atomic import _check_parent
    from certify.audit import run_audit
    from certify.checklist import format_table
    from certify.config import apply_overrides, load_audit_config
    from certify.console import log
    from certify.report.certificate_file import certificate_document

    config = apply_overrides(load_audit_config(args.config), k1=args.k1, k2=args.k2, Tc=args.Tc, rho=tuple(args.rho) if args.rho else None)
    from pathlib import Path

    from certify.errors import ParameterError

    for key, value in (("student.model", config.student.model), ("student.dataset", config.student.dataset),
                       ("certificate.P", config.supplied_P)):
        if value is not None and not Path(value).exists():
            raise ParameterError(f"{key} {value}: no such file or folder")  # before any work
    if config.supplied_P is not None:
        from certify.certificate import load
        from certify.errors import CertificateFormatError

        try:
            load(config.supplied_P)  # a malformed file is bad input, reported before any work
        except CertificateFormatError as exc:
            raise CertificateFormatError(f"certificate.P {config.supplied_P}: {exc}") from None
    if args.out:
        _check_parent(Path(args.out), "--out")  # fail fast (exit 2) before any work on an unwritable --out
    log(f"certify audit: {config.describe()}")
    result = run_audit(config, extended=bool(args.out))
    cert_doc = certificate_document(result)
    if args.out:
        from certify.report.write import write_report

        write_report(result, args.out)
        log(f"certify audit: report written to {args.out}")
    if args.json:
        sys.stdout.write(json.dumps(audit_json(result, cert_doc), indent=2) + "\n")
    else:
        print(format_table(result.items))
        print()
        print(f"verdict: {result.verdict.name.value} (exit {int(result.verdict.exit_code)}): {result.verdict.reason}")
        log(f"certify audit: {result.seconds:.2f} s")
    return int(result.verdict.exit_code)
