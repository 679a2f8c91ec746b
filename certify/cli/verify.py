"""``certify verify CERT.json``: exact re-verification of a certificate file, no solver.

Every kind certify writes is checked by its own exact checker (``certify.engine.registry``):
the quadratic certificate of Theorem 1, the polynomial (SOS) certificate, the regional
certificate of the deployed loop and the rate-bounded certificate P(rho).  Exit 0 valid, 1 invalid, 2 malformed (one-line reason), 3 when ``--budget`` (default 120 s) is spent first.
Proved bounds are printed rounded in their safe direction (a lower bound down, an upper
bound up); ``--exact`` prints them as exact rationals, and ``--json`` always holds them exactly.
A stored ``sha256`` that does not match the content is reported (``sha256_matches: false``,
one line on stderr) without changing the mathematical verdict of a quadratic certificate.
"""

from __future__ import annotations

import json

from certify.cli.arguments import seconds
from certify.console import log
from certify.engine import registry
from certify.engine.budget import DEFAULT_SECONDS, Budget
from certify.engine.certificate import Certificate, family_json
from certify.engine.system import SampledSystem
from certify.errors import ExitCode
from certify.numbers import format_exact

NAME = "verify"
HELP = "re-check a certificate file exactly (no solver): exit 0 valid, 1 invalid, 2 malformed"
DESCRIPTION = (
    "Re-check a certificate file in exact rational arithmetic, without any solver: a quadratic certificate "
    "(P > 0 and P - A_d(rho)^T P A_d(rho) > 0 at both interval ends, Theorem 1 with the matrix-convexity "
    "Lemma), a polynomial (SOS) certificate, a regional certificate or a rate-bounded certificate.  "
    "Exit 0 valid, 1 invalid, 2 malformed."
)


def add_arguments(parser) -> None:
    parser.add_argument(
        "certificate",
        metavar="CERT.json",
        help="certificate file (schema certify.certificate/1, certify.polynomial/1, certify.region/1 or "
        "certify.rate/1)",
    )
    parser.add_argument("--json", action="store_true", help="print the result as one JSON document on stdout")
    parser.add_argument("--exact", action="store_true", help="print proved bounds as exact rationals")
    parser.add_argument(
        "--budget",
        type=seconds,
        default=DEFAULT_SECONDS,
        metavar="SECONDS",
        help=f"wall-time budget of the check [s] (default {DEFAULT_SECONDS:g}); when it is spent the check decides "
        "nothing: exit 3, one line on stderr, nothing on stdout",
    )


def _sha256_matches(cert) -> bool | None:
    stored = getattr(cert, "stored_sha256", None)
    return None if stored is None else stored == cert.sha256()


def run(args) -> int:
    _, cert = registry.read(args.certificate)  # CertificateFormatError -> exit 2 in certify.cli.app
    kind = registry.kind_of(cert)  # the registry's kind (a polynomial file: the sos kind of its degree)
    # a file can ask for hours of exact work within the readers' limits (many 400-digit entries, thousands of rate
    # pieces): the check runs under a budget, and BudgetSpent (exit 3, certify.cli.app) decides nothing
    with Budget(args.budget, label="certify verify", report=True).bounding():
        result = kind.check(cert)
    matches = _sha256_matches(cert)
    if matches is False:
        log(
            f"certify verify: warning: the stored sha256 does not match the content of {args.certificate} "
            "(the file was edited after it was written); the verdict below is the exact check of the content"
        )
    if args.json:
        out = {
            "certificate": args.certificate,
            "schema": kind.schema,
            "sha256": cert.sha256(),
            "sha256_matches": matches,
            **result.to_json(),
        }
        if isinstance(cert, Certificate):
            system = cert.system.as_dict() if isinstance(cert.system, SampledSystem) else family_json(cert.system)
            out.update(system=system, rho=[format_exact(r) for r in cert.rho])
        print(json.dumps(out, indent=2))
    else:
        stored = {True: "matches the stored sha256", False: "DOES NOT match the stored sha256", None: "none stored"}[
            matches
        ]
        print(f"certificate   {args.certificate} ({kind.file_heading}; sha256 {cert.sha256()[:16]}, {stored})")
        print("\n".join(kind.describe(result, cert, args.exact)))
        for reason in result.reasons:
            print(f"reason        {reason}")
        print(f"verdict       {'VALID' if result.valid else 'INVALID'} (exact rational check)")
    return int(ExitCode.CERTIFIED if result.valid is True else ExitCode.REFUTED)
