"""The verdict on [rho_L, rho_U] under |rho_{k+1} - rho_k| <= delta: refute, propose, prove exactly.

:func:`certify_rate`:

* **refuted** -- an end rho_i is frozen-unstable (exact Jury test: the constant sequence rho_i is
  admissible for every delta); or delta >= rho_U - rho_L (every switching sequence is admissible)
  and :func:`certify.engine.witness.refutation.refute_structured` proves an endpoint product with spectral
  radius > 1 (ball arithmetic);
* **certified** -- the solver's maximised-margin P(rho), rounded to rationals, passes
  :func:`certify.engine.rate.check.check_rate_certificate` (the only way to this verdict);
* **inconclusive** -- anything else.

A :class:`RateResult` refuses to be built as certified without an exactly valid verification.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any

from certify.engine.family import System, frozen_test_name, matrix_name, rho_interval
from certify.engine.frozen import frozen_schur_exact
from certify.engine.rate.certificate import RateCertificate
from certify.engine.rate.check import RateVerification, check_rate_certificate
from certify.engine.rate.solve import DEFAULT_CELLS, RateSolution, candidate_certificate, solve_rate_lmi
from certify.engine.witness.refutation import refute_structured
from certify.errors import ParameterError
from certify.numbers import decimal_text, format_exact, nonnegative
from certify.verdict import Verdict

#: the rate class on an affine family: its LMI has (cells + 1) n(n+1)/2 unknowns and 2n x 2n slacks per piece
MAX_STATES = 8


def accepts(system: System) -> bool:
    """Can the rate class run on ``system`` (the paper's loop, or a family of at most MAX_STATES states)?"""
    return system.n <= MAX_STATES


@dataclass(frozen=True)
class RateResult:
    """Verdict on [rho_L, rho_U] at rate bound delta: "certified" only with an exactly valid certificate."""

    verdict: Verdict
    rho: tuple[Fraction, Fraction]
    delta: Fraction
    certificate: RateCertificate | None
    verification: RateVerification | None
    solution: RateSolution | None
    reason: str = ""
    refutation: Any | None = field(default=None)

    def __post_init__(self) -> None:
        object.__setattr__(self, "verdict", Verdict(self.verdict))
        if self.verdict is Verdict.CERTIFIED and (self.verification is None or not self.verification.valid):
            raise ValueError("a 'certified' result needs an exactly valid verification")

    def __repr__(self) -> str:
        lo, hi = self.rho
        head = f"<RateResult {self.verdict.value} on [{decimal_text(lo)}, {decimal_text(hi)}] at |Delta rho| <= {decimal_text(self.delta)}"
        return head + (f": {self.reason}>" if self.reason else ">")


def _frozen_refutation(system: System, rho: tuple[Fraction, Fraction], delta: Fraction) -> RateResult | None:
    for r in rho:
        if not frozen_schur_exact(system, r):
            return RateResult(
                Verdict.REFUTED,
                rho,
                delta,
                None,
                None,
                None,
                reason=f"{matrix_name(system)}(rho) is not Schur stable at rho = {format_exact(r)} "
                f"({frozen_test_name(system)}); the constant sequence is admissible at every rate",
                refutation={"kind": "frozen", "rho": format_exact(r)},
            )
    return None


def attempt(
    system: System, rho: tuple[Fraction, Fraction], delta: Fraction, cells: int = DEFAULT_CELLS
) -> tuple[RateSolution, RateCertificate | None, RateVerification | None]:
    """(solution, certificate or None, verification or None): one solve, rounded and checked exactly."""
    solution = solve_rate_lmi(system, rho[0], rho[1], delta, cells)
    if not solution.ok:
        return solution, None, None
    cert = candidate_certificate(system, solution)
    return solution, cert, check_rate_certificate(cert)


def certify_rate(
    system: Any, rho_lo: Any, rho_hi: Any, delta: Any, cells: int = DEFAULT_CELLS, refute: bool = True
) -> RateResult:
    """Decide stability on [rho_lo, rho_hi] for every rho sequence with |rho_{k+1} - rho_k| <= delta (the paper's
    loop or an affine family of at most :data:`MAX_STATES` states)."""
    rho = rho_interval(system, rho_lo, rho_hi)
    if not accepts(system):
        raise ParameterError(f"the rate class takes at most {MAX_STATES} states, got {system.n}")
    rate = nonnegative(delta, "delta")
    if refute and (refuted := _frozen_refutation(system, rho, rate)) is not None:
        return refuted
    solution, cert, check = attempt(system, rho, rate, cells)
    if check is not None and check.valid:
        return RateResult(Verdict.CERTIFIED, rho, rate, cert, check, solution)
    if refute and rate >= rho[1] - rho[0]:
        witness = refute_structured(system, *rho)
        if witness is not None:
            return RateResult(
                Verdict.REFUTED,
                rho,
                rate,
                None,
                check,
                solution,
                reason="delta >= rho_U - rho_L admits every switching sequence, and an endpoint product "
                f"has spectral radius >= {decimal_text(witness.radius)} > 1 (proved in ball arithmetic)",
                refutation=witness,
            )
    if solution.ok and check is not None:
        reason = f"exact check failed (normalised margin {solution.margin:.3g}): " + "; ".join(check.reasons)
    else:
        reason = f"solver returned no candidate ({solution.status})"
    return RateResult(Verdict.INCONCLUSIVE, rho, rate, None, check, solution, reason=reason)


__all__ = ["MAX_STATES", "RateResult", "accepts", "attempt", "certify_rate"]
