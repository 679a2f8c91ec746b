"""The audit checklist: items, their statuses, and the verdict they imply.

A :class:`CheckItem` says what was checked, how it came out (pass / fail /
inconclusive / skip), why, which figure shows it, and whether the verdict
depends on it (``required``).  :func:`decide` turns a list of items into the
verdict and exit code of ``certify audit``:

* **certified** (exit 0) only if every required item passes **and** an exact
  rational verification (``certify.exact.verify``) of a certificate for exactly
  the configured system and interval returned ``valid``.  No solver status,
  float eigenvalue or item status alone can produce it;
* **refuted** (exit 1) if any required item fails (a frozen-unstable rho inside
  the interval, a switching witness, a wrong derivation);
* **inconclusive** (exit 3) otherwise: nothing proved, nothing refuted.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from enum import Enum
from fractions import Fraction
from typing import Any, Iterable

from certify.errors import ExitCode


class Status(str, Enum):
    """The four outcomes of one checklist item."""

    PASS = "pass"
    FAIL = "fail"
    INCONCLUSIVE = "inconclusive"
    SKIP = "skip"


class VerdictName(str, Enum):
    CERTIFIED = "certified"
    REFUTED = "refuted"
    INCONCLUSIVE = "inconclusive"


_EXIT = {
    VerdictName.CERTIFIED: ExitCode.CERTIFIED,
    VerdictName.REFUTED: ExitCode.REFUTED,
    VerdictName.INCONCLUSIVE: ExitCode.INCONCLUSIVE,
}


@dataclass(frozen=True)
class CheckItem:
    """One row of the checklist table."""

    id: str
    title: str
    status: Status
    detail: str
    figure: str | None = None
    required: bool = False
    data: dict[str, Any] = field(default_factory=dict, compare=False)

    def __post_init__(self) -> None:
        if not self.id or not self.id.replace("-", "").replace(".", "").replace("_", "").isalnum():
            raise ValueError(f"check id must be a short slug, got {self.id!r}")
        object.__setattr__(self, "status", Status(self.status))
        if not self.detail:
            raise ValueError(f"check {self.id}: a detail saying why is required")

    def as_json(self) -> dict[str, Any]:
        return {
            "id": self.id,
            "title": self.title,
            "status": self.status.value,
            "required": self.required,
            "detail": self.detail,
            "figure": self.figure,
        }


@dataclass(frozen=True)
class Verdict:
    name: VerdictName
    reason: str

    @property
    def exit_code(self) -> ExitCode:
        return _EXIT[self.name]

    def __str__(self) -> str:
        return self.name.value


def exactly_verified(verification: Any, certificate: Any, system: Any, rho: tuple[Fraction, Fraction]) -> tuple[bool, str]:
    """Whether ``verification`` is an exact ``valid`` result for a certificate of exactly (system, rho).

    Duck-typed on ``certify.exact.ExactVerification``: ``valid`` must be the
    boolean ``True`` (not a truthy float or string), and the certificate must name
    the same exact gains, sample period and interval as the audit.
    """
    if verification is None or certificate is None:
        return False, "no exactly verified certificate"
    if getattr(verification, "valid", None) is not True:
        reasons = "; ".join(getattr(verification, "reasons", ()) or ()) or "exact check did not return valid"
        return False, f"exact verification failed: {reasons}"
    cert_system = getattr(certificate, "system", None)
    if cert_system is None or cert_system.as_dict() != system.as_dict():
        return False, "the verified certificate is for a different system"
    cert_rho = tuple(Fraction(x) for x in getattr(certificate, "rho", ()))
    if len(cert_rho) != 2 or not (cert_rho[0] <= rho[0] and rho[1] <= cert_rho[1]):
        return False, "the verified certificate does not cover the configured interval"
    return True, "exact rational verification passed"


def decide(items: Iterable[CheckItem], verified: tuple[bool, str]) -> Verdict:
    """The verdict of an audit: see the module docstring.

    ``verified`` is the result of :func:`exactly_verified`; it is the only way
    to "certified".
    """
    items = list(items)
    required = [i for i in items if i.required]
    failed = [i for i in required if i.status is Status.FAIL]
    if failed:
        return Verdict(VerdictName.REFUTED, "required check(s) failed: " + ", ".join(i.id for i in failed))
    not_passed = [i for i in required if i.status is not Status.PASS]
    if not_passed:
        return Verdict(
            VerdictName.INCONCLUSIVE,
            "required check(s) not passed: " + ", ".join(f"{i.id} ({i.status.value})" for i in not_passed),
        )
    ok, why = verified
    if ok is not True:
        return Verdict(VerdictName.INCONCLUSIVE, why)
    if not required:
        return Verdict(VerdictName.INCONCLUSIVE, "no required checks")
    return Verdict(VerdictName.CERTIFIED, f"all {len(required)} required checks pass; {why}")


def format_table(items: Iterable[CheckItem], width: int = 100) -> str:
    """The checklist as a plain-text table (id, what it checks, status, figure, detail)."""
    items = list(items)
    rows = [("id", "what it checks", "status", "req", "figure")] + [
        (i.id, i.title, i.status.value, "yes" if i.required else "", i.figure or "") for i in items
    ]
    widths = [max(len(r[c]) for r in rows) for c in range(5)]
    lines = []
    for n, row in enumerate(rows):
        lines.append("  ".join(cell.ljust(widths[c]) for c, cell in enumerate(row)).rstrip())
        if n == 0:
            lines.append("  ".join("-" * w for w in widths))
        else:
            detail = items[n - 1].detail
            lines.append(" " * (widths[0] + 2) + "-> " + detail)
    return "\n".join(lines)


__all__ = ["Status", "CheckItem", "Verdict", "VerdictName", "decide", "exactly_verified", "format_table"]
