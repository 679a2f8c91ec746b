"""The verdict on one interval: a solver proposes, the exact check proves, a witness refutes.

:func:`certify_interval` implements Theorem 1 (eq. lmi) for [rho_L, rho_U]:

* **refuted** -- an endpoint A_d(rho_i) is not Schur stable (exact Jury test of
  (charpoly)/(jury)), so no P can satisfy (lmi);
* **certified** -- the solver's maximised-margin P, rounded to rationals, passes
  :func:`certify.engine.exact.verify` (the only way to this verdict);
* **inconclusive** -- anything else (solver trouble, margin <= 0, rounding broke it).

The solver's status decides nothing: every finite candidate is checked exactly, and when the direct
solve gives none that passes, the retries of :func:`certify.engine.lmi.solve_until` run (the direct
form rescaled, then the same problem through cvxpy).  The result names the attempt and the solver's status.

A :class:`CertifyResult` refuses to be built as certified without an exactly
valid verification.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any

from certify.display import Displayed
from certify.engine import exact, lmi
from certify.engine.affine import AffineSystem
from certify.engine.certificate import Certificate
from certify.engine.exact import ExactVerification
from certify.engine.family import frozen_test_name, matrix_name, rho_interval
from certify.engine.frozen import frozen_schur_exact
from certify.engine.lmi import LmiSolution
from certify.engine.system import SampledSystem
from certify.numbers import decimal_text, format_exact, format_lower_bound
from certify.verdict import Verdict


@dataclass(frozen=True, repr=False)
class CertifyResult(Displayed):
    """Verdict on [rho_L, rho_U]: "certified" only with an exactly valid certificate."""

    verdict: Verdict
    rho: tuple[Fraction, Fraction]
    certificate: Certificate | None
    verification: ExactVerification | None
    lmi: LmiSolution | None
    reason: str = ""
    refutation: Any | None = field(default=None)
    attempts: tuple[tuple[str, str], ...] = ()  # (attempt, solver status) of every solve run, in order

    @property
    def attempt(self) -> str:
        """The attempt of :data:`certify.engine.lmi.ATTEMPTS` whose candidate is reported ("" if none was solved)."""
        return "" if self.lmi is None else getattr(self.lmi, "attempt", "")

    @property
    def status(self) -> str:
        """The solver's status for the reported candidate (a record: it decides nothing)."""
        return "" if self.lmi is None else str(self.lmi.status)

    def __post_init__(self) -> None:
        object.__setattr__(self, "verdict", Verdict(self.verdict))
        if self.verdict is Verdict.CERTIFIED and (self.verification is None or not self.verification.valid):
            raise ValueError("a 'certified' result needs an exactly valid verification")

    def _summary(self) -> str:
        lo, hi = self.rho
        head = f"{self.verdict.value} on [{decimal_text(lo)}, {decimal_text(hi)}]"
        if self.verdict is Verdict.CERTIFIED and self.verification is not None:  # certified: a verification
            return head + f": lambda_min(P) >= {format_lower_bound(self.verification.lambda_min_P_lower, 6)}"
        return head + (f": {self.reason}" if self.reason else "")


def certify_interval(
    system: SampledSystem | AffineSystem, rho_lo: Any, rho_hi: Any, refute: bool = True
) -> CertifyResult:
    """Solve (lmi) on [rho_lo, rho_hi], round, and decide by the exact check (the paper's loop or any family).

    "certified": the rounded P passes :func:`certify.exact.verify`.
    "refuted": an endpoint is frozen-unstable (exact Jury test), so no P can exist.
    "inconclusive": anything else (solver trouble, margin <= 0, rounding broke it).
    """
    lo, hi = rho_interval(system, rho_lo, rho_hi)
    if refute:
        for r in (lo, hi):
            if not frozen_schur_exact(system, r):
                return CertifyResult(
                    Verdict.REFUTED,
                    (lo, hi),
                    None,
                    None,
                    None,
                    reason=f"{matrix_name(system)}(rho) is not Schur stable at the endpoint rho = {format_exact(r)} "
                    f"({frozen_test_name(system)})",
                    refutation={"kind": "frozen", "rho": format_exact(r)},
                )
    tried = lmi.solve_until(system, lo, hi, lambda candidate: _exact_decision(system, candidate))
    solution, history = tried.solution, tried.history
    if tried.outcome is None:
        return CertifyResult(
            Verdict.INCONCLUSIVE,
            (lo, hi),
            None,
            None,
            solution,
            reason=f"solver returned no candidate ({solution.status})",
            attempts=history,
        )
    cert = tried.outcome
    check = exact.verify(cert)  # in full, with its bounds, for the one candidate reported
    if check.valid:
        return CertifyResult(Verdict.CERTIFIED, (lo, hi), cert, check, solution, attempts=history)
    return CertifyResult(
        Verdict.INCONCLUSIVE,
        (lo, hi),
        None,
        check,
        solution,
        reason=f"exact check failed (normalised margin {solution.margin:.3g}): " + "; ".join(check.reasons),
        attempts=history,
    )


def _exact_decision(system: SampledSystem | AffineSystem, solution: LmiSolution) -> tuple[bool, Certificate]:
    """(exactly valid, certificate): the rounded candidate through :func:`certify.engine.exact.decide` (what
    :func:`certify.engine.exact.verify` calls valid, without its bounds: the retry loop needs only the decision)."""
    cert = lmi.candidate_certificate(system, solution)
    return exact.decide(cert.system, cert.rho, cert.P).valid, cert


__all__ = ["CertifyResult", "certify_interval"]
