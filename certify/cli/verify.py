"""``certify verify CERT.json``: exact re-verification of a certificate file, no solver.

Exit 0 valid, 1 invalid, 2 malformed (one-line reason).  Only
``certify.certificate`` and ``certify.exact`` are imported: Fractions all the way.
"""
from __future__ import annotations

import json

from certify.engine.certificate import load
from certify.engine.exact import verify
from certify.engine.linalg import safe_float
from certify.errors import ExitCode
from certify.numbers import format_exact

NAME = "verify"
HELP = "re-check a certificate file exactly (no solver): exit 0 valid, 1 invalid, 2 malformed"
DESCRIPTION = (
    "Re-check P > 0 and P - A_d(rho)^T P A_d(rho) > 0 at both interval ends in exact rational "
    "arithmetic (Theorem 1 with the matrix-convexity Lemma).  No solver is used."
)


def add_arguments(parser) -> None:
    parser.add_argument("certificate", metavar="CERT.json", help="certificate file (schema certify.certificate/1)")
    parser.add_argument("--json", action="store_true", help="print the result as JSON on stdout")


def run(args) -> int:
    cert = load(args.certificate)  # CertificateFormatError -> exit 2 in certify.cli.main
    result = verify(cert)
    if args.json:
        out = {
            "certificate": args.certificate,
            "sha256": cert.sha256(),
            "system": cert.system.as_dict(),
            "rho": [format_exact(r) for r in cert.rho],
            **result.to_json(),
        }
        print(json.dumps(out, indent=2))
    else:
        lo, hi = (format_exact(r) for r in cert.rho)
        print(f"certificate   {args.certificate} (sha256 {cert.sha256()[:16]})")
        print(f"system        k1={cert.system.as_dict()['k1']} k2={cert.system.as_dict()['k2']} Tc={cert.system.as_dict()['Tc']}")
        print(f"interval      rho in [{lo}, {hi}]")
        print(f"lambda_min(P) {result.lambda_min_P:.8g}  (proved > {safe_float(result.lambda_min_P_lower):.8g})")
        for r, est, low in zip((lo, hi), result.endpoint_margins, result.endpoint_margin_lower):
            print(f"margin rho={r:<8} lambda_min(P - A^T P A) = {est:.8g}  (proved > {safe_float(low):.8g})")
        if result.gamma is not None:
            up = f"  (proved <= {result.gamma_upper:.10g})" if result.gamma_upper is not None else ""
            print(f"gamma         {result.gamma:.10g}{up}")
        for reason in result.reasons:
            print(f"reason        {reason}")
        print(f"verdict       {'VALID' if result.valid else 'INVALID'} (exact rational check)")
    return int(ExitCode.CERTIFIED if result.valid else ExitCode.REFUTED)
