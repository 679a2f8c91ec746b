"""``certify verify CERT.json``: exact re-verification of a certificate file, no solver.

Every kind certify writes is checked by its own exact checker (``certify.engine.kinds``):
the quadratic certificate of Theorem 1, the polynomial (SOS) certificate, the regional
certificate of the deployed loop and the rate-bounded certificate P(rho).  Exit 0 valid, 1 invalid, 2 malformed (one-line reason).
Proved bounds are printed rounded in their safe direction (a lower bound down, an upper
bound up); ``--exact`` prints them as exact rationals, and ``--json`` always holds them exactly.
A stored ``sha256`` that does not match the content is reported (``sha256_matches: false``,
one line on stderr) without changing the mathematical verdict of a quadratic certificate.
"""

from __future__ import annotations

import json
from fractions import Fraction

from certify.console import log
from certify.engine import kinds
from certify.engine.certificate import Certificate, family_json
from certify.engine.system import SampledSystem
from certify.errors import ExitCode
from certify.numbers import decimal_text, format_exact, format_lower_bound, format_upper_bound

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


def _sha256_matches(cert) -> bool | None:
    stored = getattr(cert, "stored_sha256", None)
    return None if stored is None else stored == cert.sha256()


def _bound(x: Fraction, lower: bool, exact: bool, digits: int = 8) -> str:
    if exact:
        return format_exact(x)
    return format_lower_bound(x, digits) if lower else format_upper_bound(x, digits)


def _quadratic_lines(cert: Certificate, result, exact: bool) -> list[str]:
    lo, hi = (decimal_text(r) for r in cert.rho)
    s = cert.system
    lines = [
        f"system        k1={decimal_text(s.k1)} k2={decimal_text(s.k2)} Tc={decimal_text(s.Tc)}"
        if isinstance(s, SampledSystem)
        else f"system        {s}",
        f"interval      rho in [{lo}, {hi}]",
        f"lambda_min(P) {result.lambda_min_P:.8g}  (proved > {_bound(result.lambda_min_P_lower, True, exact)})",
    ]
    for r, est, low in zip((lo, hi), result.endpoint_margins, result.endpoint_margin_lower):
        lines.append(f"margin rho={r:<8} lambda_min(P - A^T P A) = {est:.8g}  (proved > {_bound(low, True, exact)})")
    if result.gamma is not None:
        up = (
            f"  (proved <= {_bound(result.gamma_upper_exact, False, exact, 10)})"
            if result.gamma_upper_exact is not None
            else ""
        )
        lines.append(f"gamma         {result.gamma:.10g}{up}")
    return lines


def _generic_lines(result) -> list[str]:
    doc = result.to_json()
    return [f"{key:<13} {value}" for key, value in doc.items() if key not in ("valid", "reasons", "items")]


def run(args) -> int:
    kind, cert = kinds.read(args.certificate)  # CertificateFormatError -> exit 2 in certify.cli.app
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
        print(f"certificate   {args.certificate} ({kind.title}; sha256 {cert.sha256()[:16]}, {stored})")
        lines = _quadratic_lines(cert, result, args.exact) if isinstance(cert, Certificate) else _generic_lines(result)
        print("\n".join(lines))
        for reason in result.reasons:
            print(f"reason        {reason}")
        print(f"verdict       {'VALID' if result.valid else 'INVALID'} (exact rational check)")
    return int(ExitCode.CERTIFIED if result.valid is True else ExitCode.REFUTED)
