"""One shape for every certificate kind: the :class:`CertificateKind` protocol and the :class:`Result` it returns.

A *kind* is a class of Lyapunov certificates with its own file schema and exact checker (quadratic,
polynomial of a degree, convex norm of a degree, rate-bounded, ...).  Each kind, whatever its mathematics,
offers the same members, so that ``certify interval``, ``certify verify``, the audit, the report and the
Python API treat them alike and a new kind is one package plus one registry line
(:mod:`certify.engine.registry`):

======================  ======================================================================
member                  what
======================  ======================================================================
``name``, ``title``     "sos6", "polynomial Lyapunov function of degree 6 (SOS)"
``schema``              the file's ``schema`` ("certify.polynomial/1"); several kinds may share one
``decide``              ``decide(system, interval, budget, **options) -> Result`` on one interval
``max_interval``        ``max_interval(system, lo, budget, **options) -> IntervalSearch`` or None
``check``               ``check(certificate) -> Verification``: exact, no solver, no float decides
``from_json``/``load``  a strictly decoded file -> the certificate; ``to_json``/``dump`` back
``describe``            the lines the report and the CLI print for a verification
======================  ======================================================================

The :class:`Result` of every kind has the same five parts, and keeps apart what the package promises to
keep apart: the ``verdict`` comes from the exact check only; ``claimed`` is what the solver said (its
status and margin), which can never turn into a verdict.
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any, Protocol, runtime_checkable

from certify.display import Displayed
from certify.numbers import decimal_text
from certify.verdict import Verdict


@runtime_checkable
class Verification(Protocol):
    """What every exact check returns: ``valid`` (decided in exact arithmetic) and the reasons it is not."""

    @property
    def valid(self) -> bool: ...

    @property
    def reasons(self) -> tuple[str, ...]: ...

    def to_json(self) -> dict[str, Any]:
        """The verification as JSON (``certify verify --json`` prints its keys)."""
        ...


@dataclass(frozen=True, repr=False)
class Search(Displayed):
    """How a result was found (informative, never a verdict): solver, its status, wall time, probes, attempt."""

    solver: str = ""
    status: str = ""
    seconds: float = 0.0
    probes: int = 0
    attempt: str = ""

    def _summary(self) -> str:
        parts = [p for p in (self.solver, self.status, self.attempt) if p]
        return f"{', '.join(parts) or 'no solver'}; {self.probes} probe(s) in {self.seconds:.3g} s"

    def to_json(self) -> dict[str, Any]:
        return {k: getattr(self, k) for k in ("solver", "status", "seconds", "probes", "attempt")}


@dataclass(frozen=True, repr=False)
class Result(Displayed):
    """The outcome of one kind on one interval, in the one shape every kind returns.

    ``verdict``: CERTIFIED only with a ``verification`` whose ``valid`` is True (enforced here); REFUTED only
    with a ``refutation`` (a proof that no certificate of the class can exist); INCONCLUSIVE otherwise.
    ``claimed``: what the solver reported, kept apart; ``search``: how it was found.
    """

    kind: str
    verdict: Verdict
    rho: tuple[Fraction, Fraction]
    certificate: Any = None
    verification: Any = None
    claimed: Mapping[str, Any] = field(default_factory=dict)
    search: Search = field(default_factory=Search)
    reason: str = ""
    refutation: Mapping[str, Any] | None = None
    assumption: str = ""  # what the statement assumes beyond rho in the interval (a rate bound), or ""

    def __post_init__(self) -> None:
        object.__setattr__(self, "verdict", Verdict(self.verdict))
        if self.verdict is Verdict.CERTIFIED and not (
            self.verification is not None and self.verification.valid is True and self.certificate is not None
        ):
            raise ValueError("a 'certified' result needs a certificate whose exact verification is valid")
        if self.verdict is Verdict.REFUTED and self.refutation is None:
            raise ValueError("a 'refuted' result needs its refutation")

    @property
    def certified(self) -> bool:
        return self.verdict is Verdict.CERTIFIED

    def _summary(self) -> str:
        lo, hi = self.rho
        text = f"{self.kind} {self.verdict.value} on [{decimal_text(lo)}, {decimal_text(hi)}]"
        if self.assumption:
            text += f" ({self.assumption})"
        return text + (f": {self.reason}" if self.reason and not self.certified else "")

    def to_json(self) -> dict[str, Any]:
        from certify.numbers import format_exact

        return {
            "kind": self.kind,
            "verdict": self.verdict.value,
            "rho": [format_exact(self.rho[0]), format_exact(self.rho[1])],
            "claimed": dict(self.claimed),
            "search": self.search.to_json(),
            "reason": self.reason,
            "refutation": None if self.refutation is None else dict(self.refutation),
            "assumption": self.assumption or None,
            "certificate_sha256": None if self.certificate is None else self.certificate.sha256(),
        }


class CertificateKind(Protocol):
    """The members every kind offers (module docstring); :mod:`certify.engine.registry` lists the kinds."""

    name: str
    title: str
    schema: str

    def decide(self, system: Any, interval: tuple[Fraction, Fraction], budget: Any = None, **options: Any) -> Result:
        """One interval: a solver proposes, the exact check decides."""
        ...

    def max_interval(self, system: Any, lo: Fraction, budget: Any = None, **options: Any) -> Any:
        """The largest [lo, hi] the kind certifies (an IntervalSearch), or None where not meaningful."""
        ...

    def check(self, certificate: Any) -> Any:
        """The exact check of a certificate of this kind (no solver)."""
        ...

    def from_json(self, obj: Any) -> Any:
        """A strictly decoded certificate file of this kind's schema -> the certificate object."""
        ...

    def to_json(self, certificate: Any) -> dict[str, Any]: ...

    def load(self, path: str | os.PathLike[str]) -> Any: ...

    def dump(self, certificate: Any, path: str | os.PathLike[str]) -> None: ...

    def describe(self, verification: Any) -> list[str]:
        """The lines the CLI and the report print for a verification of this kind."""
        ...


__all__ = ["CertificateKind", "Result", "Search", "Verification"]
