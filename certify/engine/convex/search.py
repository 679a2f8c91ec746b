"""Decide an interval, and find the maximal one, with sos-convex norm certificates (``certify.convex/1``).

For an affine family A(rho) = A0 + rho A1 (:class:`certify.engine.affine.AffineSystem`; the paper loop is
``SampledSystem(...).affine()``, and a ``SampledSystem`` is converted):

* :func:`decide` -- one interval [lo, hi]: **certified** only when a certificate passes
  :func:`certify.engine.convex.check.check_convex_certificate`; **refuted** when a vertex A(lo) or A(hi) is
  not Schur (exact Schur-Cohn test, :func:`certify.engine.frozen_affine.is_schur_matrix`: then no Lyapunov
  function of any kind exists); **inconclusive** otherwise.  What the solver said is kept apart as ``claimed``.
* :func:`max_interval` -- the largest hi with a certified [lo, hi]: outward bracket of exact attempts, then
  a bisection steered by the solver's margin, the reached end checked exactly (and, if it fails, an exact
  bisection between the last exactly certified end and it).  ``claimed`` is the solver-only frontier.

A certified interval's level sets {V <= c} are invariant for every rho in it (the norm argument of
:mod:`certify.engine.convex.certificate`), which is what the regional certificate needs.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

from certify.display import Displayed
from certify.engine.affine import AffineSystem
from certify.engine.bisection import bisect, bracket_outwards, round_digits
from certify.engine.budget import Budget
from certify.engine.convex.candidate import NormAttempt, norm_attempt
from certify.engine.convex.certificate import ConvexCertificate
from certify.engine.convex.check import ConvexVerification, check_convex_certificate
from certify.engine.frozen_affine import frozen_set
from certify.engine.schur import is_schur_matrix
from certify.errors import ParameterError
from certify.numbers import format_exact, format_optional, parse_exact
from certify.tolerances import BISECTION_REL_WIDTH, RHO_DIGITS
from certify.verdict import Verdict

#: the degree the convex class uses by default: the lowest that certifies the paper's clip box (measured)
DEFAULT_DEGREE = 6


def as_family(system: Any) -> AffineSystem:
    """An AffineSystem as is; a SampledSystem (anything with ``affine()``) as its affine family."""
    if isinstance(system, AffineSystem):
        return system
    affine = getattr(system, "affine", None)
    if affine is None:
        raise TypeError(f"system must be an AffineSystem or have .affine(), got {type(system).__name__}")
    family: AffineSystem = affine()
    return family


@dataclass(frozen=True, repr=False)
class ConvexDecision(Displayed):
    """Verdict on [lo, hi] from the exact check only; ``claimed`` is the solver's status and margin (a hint)."""

    verdict: Verdict
    rho: tuple[Fraction, Fraction]
    degree: int
    certificate: ConvexCertificate | None
    verification: ConvexVerification | None
    claimed: str
    reason: str = ""
    seconds: float = 0.0

    def __post_init__(self) -> None:
        if self.verdict is Verdict.CERTIFIED and (self.verification is None or not self.verification.valid):
            raise ValueError("a 'certified' result needs an exactly valid verification")

    def to_json(self) -> dict[str, Any]:
        return {
            "verdict": str(self.verdict),
            "rho": [format_exact(r) for r in self.rho],
            "degree": self.degree,
            "claimed": self.claimed,
            "reason": self.reason,
            "seconds": self.seconds,
            "verification": None if self.verification is None else self.verification.to_json(),
            "certificate_sha256": None if self.certificate is None else self.certificate.sha256(),
        }


def _interval(lo: Any, hi: Any) -> tuple[Fraction, Fraction]:
    """[lo, hi] of any real family parameter (an AffineSystem's rho may be <= 0), lo < hi."""
    a, b = parse_exact(lo, "rho_lo"), parse_exact(hi, "rho_hi")
    if not a < b:
        raise ParameterError(
            f"rho must be an interval with rho_lo < rho_hi, got [{format_exact(a)}, {format_exact(b)}]"
        )
    return a, b


def _claim(attempt: NormAttempt) -> str:
    c = attempt.candidate
    return f"{c.status}, margin {c.margin:.4g}"


def decide(system: Any, lo: Any, hi: Any, budget: Budget | None = None, degree: int = DEFAULT_DEGREE) -> ConvexDecision:
    """Decide [lo, hi] with one degree-``degree`` sos-convex attempt (module docstring)."""
    start = time.perf_counter()
    family = as_family(system)
    lo, hi = _interval(lo, hi)

    def elapsed() -> float:
        return time.perf_counter() - start

    for r in (lo, hi):
        if not is_schur_matrix(family.A_exact(r)):
            reason = f"A(rho) is not Schur stable at the vertex rho = {format_exact(r)} (exact Schur-Cohn test)"
            return ConvexDecision(Verdict.REFUTED, (lo, hi), degree, None, None, "", reason, elapsed())
    if budget is not None and budget.expired("convex norm"):
        return ConvexDecision(Verdict.INCONCLUSIVE, (lo, hi), degree, None, None, "", budget.reason(), elapsed())
    attempt = norm_attempt(family, lo, hi, degree)
    if attempt.certificate is None:
        return ConvexDecision(
            Verdict.INCONCLUSIVE, (lo, hi), degree, None, None, _claim(attempt), attempt.reason, elapsed()
        )
    check = check_convex_certificate(attempt.certificate)
    if check.valid:
        return ConvexDecision(
            Verdict.CERTIFIED, (lo, hi), degree, attempt.certificate, check, _claim(attempt), "", elapsed()
        )
    reason = "exact check failed: " + "; ".join(check.reasons)
    return ConvexDecision(Verdict.INCONCLUSIVE, (lo, hi), degree, None, check, _claim(attempt), reason, elapsed())


@dataclass(frozen=True, repr=False)
class ConvexReach(Displayed):
    """The largest certified [lo, hi]: ``hi`` None if nothing was certified.  ``bracket`` = (certified, failed);
    ``claimed`` the largest hi where the solver alone reported a positive margin (a hint, never a verdict)."""

    lo: Fraction
    hi: Fraction | None
    degree: int
    certificate: ConvexCertificate | None
    verification: ConvexVerification | None
    bracket: tuple[Fraction, Fraction] | None
    claimed: Fraction | None
    probes: int
    seconds: float
    stopped: str = ""

    @property
    def certified(self) -> bool:
        return self.verification is not None and self.verification.valid

    def to_json(self) -> dict[str, Any]:
        f = format_optional
        return {
            "rho_L": f(self.lo),
            "rho_U": f(self.hi),
            "degree": self.degree,
            "bracket": None if self.bracket is None else [f(x) for x in self.bracket],
            "claimed": f(self.claimed),
            "probes": self.probes,
            "seconds": self.seconds,
            "stopped": self.stopped or None,
            "certificate_sha256": None if self.certificate is None else self.certificate.sha256(),
        }


def _frozen_cap(family: AffineSystem, lo: Fraction) -> Fraction | None:
    """The upper end of the frozen-stable piece holding lo (past it a vertex is not Schur), None if unbounded."""
    piece = frozen_set(family).piece_containing(lo)
    if piece is None:
        return lo
    return None if piece[1] is None else piece[1].lo


Probe = Callable[[Fraction], tuple[ConvexCertificate, ConvexVerification] | None]


def _exact(family: AffineSystem, lo: Fraction, degree: int) -> Probe:
    def probe(hi: Fraction) -> tuple[ConvexCertificate, ConvexVerification] | None:
        attempt = norm_attempt(family, lo, hi, degree)
        if attempt.certificate is None:
            return None
        check = check_convex_certificate(attempt.certificate)
        return (attempt.certificate, check) if check.valid else None

    return probe


def max_interval(
    system: Any,
    lo: Any,
    budget: Budget | None = None,
    degree: int = DEFAULT_DEGREE,
    hi_max: Any | None = None,
    rel_width: float = BISECTION_REL_WIDTH,
) -> ConvexReach:
    """The largest hi (at most the frozen limit or ``hi_max``) with an exactly certified [lo, hi] (module docstring)."""
    start = time.perf_counter()
    family = as_family(system)
    lo = parse_exact(lo, "rho_lo")
    cap = _frozen_cap(family, lo)
    if hi_max is not None:
        limit = parse_exact(hi_max, "hi_max")
        cap = limit if cap is None else min(cap, limit)
    cap = lo + Fraction(10**6) * max(Fraction(1), abs(lo)) if cap is None else cap
    if not cap > lo:
        return ConvexReach(lo, None, degree, None, None, None, None, 0, time.perf_counter() - start)
    exact = _exact(family, lo, degree)
    span = float(cap - lo)
    steps = sorted({round_digits(float(lo) + f * span, RHO_DIGITS + 2) for f in (1e-4, 1e-3, 1e-2, 0.1, 0.3)})
    good, best, bad, probes = bracket_outwards([h for h in steps if lo < h < cap], exact, cap, budget)
    if good is None:
        return ConvexReach(lo, None, degree, None, None, None, None, probes, time.perf_counter() - start)
    claimed = [good]

    def steer(hi: Fraction) -> ConvexCertificate | None:
        cert = norm_attempt(family, lo, hi, degree).certificate
        if cert is not None:
            claimed[0] = max(claimed[0], hi)
        return cert

    g, b, cert, probes = bisect(
        good, bad, steer, rel_width=rel_width, digits=RHO_DIGITS, midpoint="arithmetic", steps=probes, budget=budget
    )
    if cert is not None:
        check = check_convex_certificate(cert)
        if check.valid:
            good, best, bad = g, (cert, check), b
        else:
            good2, bad, found, probes = bisect(
                good,
                g,
                exact,
                rel_width=rel_width,
                digits=RHO_DIGITS,
                midpoint="arithmetic",
                steps=probes,
                budget=budget,
            )
            good, best = (good2, found) if found is not None else (good, best)
    else:
        bad = b
    stopped = budget.reason() if budget is not None and budget.spent_in else ""
    return ConvexReach(
        lo, good, degree, best[0], best[1], (good, bad), claimed[0], probes, time.perf_counter() - start, stopped
    )


__all__ = ["DEFAULT_DEGREE", "ConvexDecision", "ConvexReach", "as_family", "decide", "max_interval"]
