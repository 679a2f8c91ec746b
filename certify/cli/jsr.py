"""``certify jsr FILE.json``: the joint spectral radius of a switched linear system, exact when an invariant polytope proves it.

FILE holds ``{"matrices": [M1, M2, ...]}`` or ``{"A0": M, "A1": M, "rho": [lo, hi]}`` (see
:mod:`certify.engine.jsr.file`).  At the defaults (:func:`certify.engine.jsr.ladder.jsr_ladder`): a product
proved in ball arithmetic bounds the JSR from below; an invariant polytope of the best candidate product,
checked in exact arithmetic in Q(lambda), proves JSR = lambda exactly (printed as an algebraic number); else
Lyapunov certificates of degree 2, 4, 6, ... (each checked exactly) climb until the relative gap is at most
1e-6 or ``--seconds`` is spent, and the output says which.  ``--degree D`` runs every degree up to D instead.
``--out FILE`` writes the exact certificate (``certify.jsr_polytope/1``), or else the best SOS certificate
(``certify.polynomial/1``); both are re-checked by ``certify verify``.  Exit 0 proved (an upper bound or the
exact value), 2 bad input, 3 no upper bound proved.  cvxpy is loaded only inside the solver steps.
"""

from __future__ import annotations

import json
import math
from fractions import Fraction
from pathlib import Path

from certify.atomic import check_output_file
from certify.cli.arguments import add_force
from certify.console import log
from certify.engine.budget import Budget
from certify.engine.jsr.file import load_matrix_set
from certify.engine.jsr.ladder import DEFAULT_SECONDS, GAP, JsrResult, jsr_ladder
from certify.engine.sos.certificate import MAX_DIMENSION, MAX_GRAM_SIZE, PolynomialCertificate
from certify.errors import ExitCode, ParameterError
from certify.numbers import decimal_text, format_lower_bound, format_upper_bound, parse_exact, parse_integer

NAME = "jsr"
HELP = "joint spectral radius of a matrix set or affine family, exact when an invariant polytope proves it: exit 0 proved, 2 bad input, 3 no upper bound"
DESCRIPTION = (
    "The joint spectral radius of a finite set of rational matrices (or of the family A0 + rho A1, rho in [lo, hi], "
    "through its two vertices).  lower = rho(Pi)^(1/k) of a product Pi proved in ball arithmetic; if an invariant "
    "polytope of a spectrum-maximising product closes, JSR = lambda exactly (checked in exact arithmetic in "
    "Q(lambda)); otherwise quadratic and SOS Lyapunov certificates of increasing degree (checked in exact rational "
    f"arithmetic) until the relative gap is at most {float(GAP):.0e} or the time budget is spent."
)


def _degree(text: str | None) -> int | None:
    if text is None:
        return None
    try:
        value = parse_integer(text, "--degree")
    except ParameterError:
        raise ParameterError(f"--degree must be an even integer >= 2, got {text!r}") from None
    if value < 2 or value % 2 or value > 12:
        raise ParameterError(f"--degree must be an even integer between 2 and 12, got {value}")
    return value


def add_arguments(parser) -> None:
    parser.add_argument(
        "file", metavar="FILE.json", help='{"matrices": [...]} or {"A0": ..., "A1": ..., "rho": [lo, hi]}'
    )
    parser.add_argument(
        "--degree",
        default=None,
        metavar="D",
        help="run every Lyapunov degree up to D (2 quadratic, 4, 6, ... SOS) instead of climbing until the gap "
        f"is at most {float(GAP):.0e} (default: climb)",
    )
    parser.add_argument(
        "--seconds",
        default=str(int(DEFAULT_SECONDS)),
        metavar="S",
        help=f"time budget of the whole command [s] (default {int(DEFAULT_SECONDS)}): the product search, the exact "
        "polytope attempt, every solve and exact check; when spent, what is proved so far is reported",
    )
    parser.add_argument(
        "--out",
        default=None,
        metavar="CERT.json",
        help="write the exact certificate (certify.jsr_polytope/1), else the best SOS certificate (atomic)",
    )
    add_force(parser)
    parser.add_argument("--json", action="store_true", help="print exactly one JSON document on stdout")


def _seconds(text: str) -> float:
    try:
        value = parse_exact(text, "--seconds")
    except ParameterError:
        raise ParameterError(f"--seconds must be a number, got {text!r}") from None
    if not 0 < value <= 3600:
        raise ParameterError(f"--seconds must be in (0, 3600], got {text}")
    return float(value)


def _product_text(word) -> str:
    """A_{w_k} ... A_{w_1} with runs as powers (the first letter is applied first, so it is written last)."""
    runs: list[list[int]] = []
    for i in reversed(word):
        if runs and runs[-1][0] == i:
            runs[-1][1] += 1
        else:
            runs.append([i, 1])
    return " ".join(f"A{i}^{n}" if n > 1 else f"A{i}" for i, n in runs) or "(none)"


def _decimal(x, digits: int, lower: bool) -> str:
    """x rounded down (lower) or up to ``digits`` significant digits, written out as a plain decimal."""
    text = format_lower_bound(x, digits) if lower else format_upper_bound(x, digits)
    return decimal_text(Fraction(text))


def _exact_lines(result: JsrResult) -> list[str]:
    exact = result.exact
    v = exact.verification
    if not exact.proved or v is None:
        return [f"exact         not proved: {exact.reason}"]
    minimal = "its minimal polynomial" if v.irreducible else "not irreducible"
    lo, hi = v.interval
    return [
        f"JSR           = {_decimal(v.lower, 16, True)}... exactly (invariant polytope, {v.vertices} vertices, "
        f"{v.pairs} exact memberships)",
        f"              lambda = the root of {v.polynomial} in ({decimal_text(lo)}, {decimal_text(hi)}) "
        f"(degree {v.degree}, {minimal})",
        f"              enclosure [{_decimal(v.lower, 25, True)}, {_decimal(v.upper, 25, False)}]",
        f"              s.m.p. {_product_text(v.product)} (length {len(v.product)}): JSR = rho(product)^(1/{len(v.product)})",
    ]


def _render(result: JsrResult) -> None:
    cover = result.enclosure
    lower, upper = cover.lower, cover.upper
    origin = cover.matrices.origin
    print(
        f"input         {len(cover.matrices)} matrices of dimension {cover.matrices.dimension} ({origin.get('kind')})"
    )
    print("\n".join(_exact_lines(result)))
    product = _product_text([i for i, n in lower.pattern for _ in range(n)])
    # bounds rounded on their safe side, exactly (a 399-digit entry gives a JSR far beyond the float range)
    print(
        f"lower         {format_lower_bound(lower.value, 12)}  (= {lower.value}; product {product}, length {lower.length})"
    )
    if lower.pattern:
        print(
            f"              rho(product) >= lower^{lower.length} proved in ball arithmetic ({lower.precision_bits} bits)"
        )
    if upper is None:
        print("upper         none proved by a Lyapunov certificate")
    else:
        print(
            f"upper         {format_upper_bound(upper.value, 12)}  (= {upper.value}; {upper.strategy} certificate of "
            f"degree {upper.degree}, exact check)"
        )
    for rung in result.rungs:
        value = (
            "skipped: " + rung.skipped
            if rung.skipped
            else "none"
            if rung.upper is None
            else format_upper_bound(Fraction(rung.upper), 12)
        )
        print(f"ladder        {rung.strategy} degree {rung.degree}: {value} ({rung.seconds:.2f} s)")
    gap = result.gap
    if gap is None:
        print(f"relative gap  none ({'no upper bound' if result.upper is None else 'the lower bound is 0'})")
    else:
        print(f"relative gap  {format_upper_bound(Fraction(gap), 3)}")
    print(f"stopped       {result.stopped}")
    print(f"seconds       {cover.seconds:.2f} (budget {result.budget:g})")


def _check_basis(matrices, degree: int | None) -> None:
    """Refuse a degree whose certificate file could not hold the matrices or the Gram matrix (before any work)."""
    if degree is None:
        return
    n = len(matrices.matrices[0])
    if degree > 2 and n > MAX_DIMENSION:
        raise ParameterError(
            f"--degree {degree} on {n}x{n} matrices: polynomial certificates (certify.polynomial/1) hold matrices "
            f"of at most {MAX_DIMENSION}x{MAX_DIMENSION} (use --degree 2)"
        )
    size = math.comb(n + degree // 2 - 1, degree // 2)
    if degree > 2 and size > MAX_GRAM_SIZE:
        raise ParameterError(
            f"--degree {degree} on {n}x{n} matrices needs a basis of {size} monomials; "
            f"at most {MAX_GRAM_SIZE} are supported (choose a lower degree)"
        )


def _write(result: JsrResult, path: str, force: bool) -> str | None:
    """Write the exact certificate, else the best SOS one; the schema written (None: nothing to write)."""
    exact = result.exact.certificate
    if result.exact.proved and exact is not None:
        exact.dump(path, force=force, flag="--out")
        return str(exact.to_json()["schema"])
    best = result.enclosure.upper
    if best is not None and best.strategy == "polynomial-sos":
        cert = PolynomialCertificate.from_json(dict(best.certificate))
        cert.dump(path, force=force, flag="--out")
        return cert.to_json()["schema"]
    log(
        f"certify jsr: nothing written to {path}: no exact value and no SOS certificate (the quadratic one is in --json)"
    )
    return None


def run(args) -> int:
    degree = _degree(args.degree)
    seconds = _seconds(args.seconds)
    if args.out:
        check_output_file(Path(args.out), "--out", args.force)  # before any search: a bad --out costs nothing
    matrices = load_matrix_set(args.file)  # JsrInputError -> exit 2 in certify.cli.app.main
    _check_basis(matrices, degree)
    budget = Budget(seconds, label="certify jsr", flag="--seconds")
    with budget.bounding():  # one budget: search, exact attempt, solves and exact checks
        result = jsr_ladder(matrices, seconds=seconds, degree=degree)
    written = _write(result, args.out, args.force) if args.out else None
    if args.json:
        print(
            json.dumps(
                {"file": args.file, **result.to_json(), "certificate_file": args.out if written else None}, indent=2
            )
        )
    else:
        _render(result)
        if written:
            print(f"certificate   {args.out} ({written}; re-check with certify verify)")
    return int(ExitCode.CERTIFIED if result.upper is not None else ExitCode.INCONCLUSIVE)
