"""Proved upper bounds on the joint spectral radius of any finite set of rational n x n matrices (SOS).

:func:`jsr_upper_bound_sos` bisects on gamma: at each probe a degree-2d SOS
candidate for gamma^(2d) V(y) - V(A_i y) (:func:`certify.engine.sos.candidate.sos_attempt`,
coordinates y = R x with a dyadic balancing R) steers the search; the smallest
gamma reached is then checked exactly
(:func:`certify.engine.sos.check.check_polynomial_certificate`), with exact checks
at every probe if that end fails.  The result is a certificate file of
``certify.polynomial/1`` over ``matrices`` and a proved bound JSR{A_i} < gamma
(and the tighter ``verification.jsr_upper``).  Because the JSR of the convex hull
of a finite set equals the JSR of the set, the bound holds for every product of
matrices of the convex hull too -- by that vertex argument, not by convexity of V.

``lower_estimate`` = max_i rho(A_i) (float) is only where the bisection starts:
JSR >= rho(A_i) for every i, but the float is not a proof.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

import numpy as np

from certify.engine.bisection import bisect, round_digits
from certify.engine.linalg import ExactMatrix
from certify.engine.sos.candidate import sos_attempt
from certify.engine.sos.certificate import PolynomialCertificate
from certify.engine.sos.check import PolynomialVerification, check_polynomial_certificate
from certify.engine.sos.coordinates import dyadic_balancing, identity
from certify.engine.sos.solve import SosCandidate, exact_matrices, solve_sos
from certify.numbers import format_exact, parse_exact

#: significant digits of a bisection point gamma (short exact decimals, finer than any rel_width used)
GAMMA_DIGITS = 12


@dataclass(frozen=True)
class JsrUpperBound:
    """JSR{A_i} < ``gamma``, proved by ``certificate`` (None: nothing proved).  ``bracket`` = (proved, failed)."""

    gamma: Fraction | None
    certificate: PolynomialCertificate | None
    verification: PolynomialVerification | None
    lower_estimate: float
    bracket: tuple[Fraction, Fraction] | None
    iterations: int
    seconds: float

    @property
    def proved(self) -> bool:
        return self.certificate is not None and self.verification is not None and self.verification.valid

    def to_json(self) -> dict[str, Any]:
        return {
            "proved": self.proved,
            "gamma": None if self.gamma is None else format_exact(self.gamma),
            "gamma_float": None if self.gamma is None else float(self.gamma),
            "jsr_upper": None if self.verification is None else self.verification.jsr_upper,
            "lower_estimate": self.lower_estimate,
            "bracket": None if self.bracket is None else [format_exact(b) for b in self.bracket],
            "iterations": self.iterations,
            "seconds": self.seconds,
            "certificate_sha256": None if self.certificate is None else self.certificate.sha256(),
            "coverage": None if self.certificate is None else self.certificate.coverage,
        }


def _candidate(
    matrices: Sequence[ExactMatrix], degree: int, gamma: Fraction, scale: Fraction, balancing: ExactMatrix | None
) -> PolynomialCertificate | None:
    return sos_attempt(
        matrices, degree, scaling=identity(len(matrices[0])), gamma=gamma, scale=scale, balancing=balancing
    ).certificate


def certify_jsr_sos(
    matrices: Sequence[Sequence[Sequence[Any]]],
    degree: int,
    gamma: Any,
    *,
    scale: Any = 1,
    balancing: ExactMatrix | None = None,
) -> tuple[PolynomialCertificate, PolynomialVerification] | None:
    """(certificate, verification) proving JSR < gamma at this degree, or None (one attempt, exact check).

    ``balancing``: the dyadic R of the coordinates y = R x (default: from the degree-2 candidate at gamma).
    """
    exact = exact_matrices(matrices)
    cert = _candidate(exact, degree, parse_exact(gamma, "gamma"), parse_exact(scale, "scale"), balancing)
    if cert is None:
        return None
    check = check_polynomial_certificate(cert)
    return (cert, check) if check.valid else None


def quadratic_bound(
    exact: Sequence[ExactMatrix], scale: Fraction, lower: float, rel_width: float = 1e-6
) -> tuple[Fraction, ExactMatrix]:
    """(gamma_2, R): the smallest gamma (to rel_width) at which the degree-2 candidate has a positive margin, and the
    dyadic balancing of that quadratic (the best ellipsoidal norm: the coordinates of the degree-2d search)."""
    norm = max(float(np.linalg.norm(np.array(A, dtype=float), 2)) for A in exact)
    hi = round_digits(max(norm, lower, 1e-12) * (1 + 1e-3) + 1e-12, GAMMA_DIGITS)

    def probe(g: Fraction) -> SosCandidate | None:
        c = solve_sos(exact, 2, gamma=g, scale=scale)
        return c if c.ok else None

    first = probe(hi)
    if first is None:
        return hi, identity(len(exact[0]))
    floor = round_digits(max(lower, float(hi) * 1e-9), GAMMA_DIGITS)
    g, _, found, _ = bisect(hi, floor, probe, rel_width=rel_width, digits=GAMMA_DIGITS, midpoint="arithmetic")
    Q = (found or first).Q
    if Q is None:  # an ok candidate has its Q
        raise AssertionError("a candidate with a positive margin has no Q")
    return g, dyadic_balancing(Q)


def _starting_gamma(
    exact: Sequence[ExactMatrix], degree: int, scale: Fraction, lower: float
) -> tuple[Fraction | None, tuple[PolynomialCertificate, PolynomialVerification] | None, ExactMatrix, int]:
    """(gamma, (certificate, verification), R, probes): a gamma just above the quadratic bound, proved exactly
    at ``degree`` (the degree-2d class contains the quadratic one), or (None, None, R, probes)."""
    gamma2, R = quadratic_bound(exact, scale, lower)
    for probes, slack in enumerate((1e-6, 1e-4, 1e-2, 1e-1, 1.0), 1):
        gamma = round_digits(float(gamma2) * (1 + slack), GAMMA_DIGITS)
        result = certify_jsr_sos(exact, degree, gamma, scale=scale, balancing=R)
        if result is not None:
            return gamma, result, R, probes
    return None, None, R, 5


def jsr_upper_bound_sos(
    matrices: Sequence[Sequence[Sequence[Any]]],
    degree: int = 4,
    *,
    gamma: Any | None = None,
    scale: Any = 1,
    rel_width: float = 1e-6,
) -> JsrUpperBound:
    """The smallest gamma (to ``rel_width``) with an exactly verified proof of JSR{A_i} < gamma at ``degree``.

    With ``gamma`` given, one attempt at that gamma.  ``scale`` divides the decrease (Tc for the paper's
    Tc-stiff matrices; it changes the numerics, not the claim).  Coordinates: y = R x with R the dyadic
    balancing of the best quadratic (:func:`quadratic_bound`), fixed for the whole bisection.
    """
    start = time.perf_counter()
    exact = exact_matrices(matrices)
    s = parse_exact(scale, "scale")
    lower = max(float(max(abs(np.linalg.eigvals(np.array(A, dtype=float))))) for A in exact)

    def done(
        g: Fraction | None,
        best: tuple[PolynomialCertificate, PolynomialVerification] | None,
        bracket: tuple[Fraction, Fraction] | None,
        steps: int,
    ) -> JsrUpperBound:
        return JsrUpperBound(
            g,
            None if best is None else best[0],
            None if best is None else best[1],
            lower,
            bracket,
            steps,
            time.perf_counter() - start,
        )

    if gamma is not None:
        g = parse_exact(gamma, "gamma")
        best = certify_jsr_sos(exact, degree, g, scale=s)
        return done(g if best else None, best, None, 1)
    good, best, R, steps = _starting_gamma(exact, degree, s, lower)
    if good is None:
        return done(None, None, None, steps)
    floor = round_digits(max(lower, float(good) * 1e-9), GAMMA_DIGITS)
    g, b, cert, steps = bisect(
        good,
        floor,
        lambda x: _candidate(exact, degree, x, s, R),
        rel_width=rel_width,
        digits=GAMMA_DIGITS,
        midpoint="arithmetic",
        steps=steps,
    )
    if cert is not None:
        check = check_polynomial_certificate(cert)
        if check.valid:
            return done(g, (cert, check), (g, b), steps)
        # the steered end failed the exact check: bisect exactly between the last proved gamma and it
        good2, b, found, steps = bisect(
            good,
            g,
            lambda x: certify_jsr_sos(exact, degree, x, scale=s, balancing=R),
            rel_width=rel_width,
            digits=GAMMA_DIGITS,
            midpoint="arithmetic",
            steps=steps,
        )
        good, best = (good2, found) if found is not None else (good, best)
    return done(good, best, (good, b), steps)


__all__ = ["GAMMA_DIGITS", "JsrUpperBound", "certify_jsr_sos", "quadratic_bound", "jsr_upper_bound_sos"]
