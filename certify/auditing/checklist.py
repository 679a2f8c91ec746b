"""The audit checklist: typed item results, and the verdict they imply.

A :class:`CheckResult` says what was checked, how it came out (pass / fail /
warn / inconclusive / skip), why, which figure shows it, its data, and whether
the verdict depends on it (``required``).  :func:`decide` turns the results into
the audit's :class:`Decision`:

* **certified** (exit 0) only if every required item passes **and** an exact
  rational verification (:func:`certify.engine.exact.verify`) of a certificate
  for exactly the configured system and interval returned ``valid``.  No solver
  status, float eigenvalue or item status alone can produce it;
* **refuted** (exit 1) if any required item fails (a frozen-unstable rho inside
  the interval, a switching witness, a wrong derivation);
* **inconclusive** (exit 3) otherwise: nothing proved, nothing refuted.

``warn`` is for an informative item that found a problem outside the theorem
(e.g. the nominal observer is unstable at some L); it never changes the verdict.
"""

from __future__ import annotations

import shutil
import textwrap
from collections.abc import Iterable
from dataclasses import dataclass, field
from enum import Enum
from fractions import Fraction
from typing import Any

from certify.display import Displayed
from certify.engine.certificate import Certificate
from certify.engine.exact import ExactVerification
from certify.engine.system import SampledSystem
from certify.errors import ExitCode
from certify.verdict import Verdict


class Status(str, Enum):
    """The outcomes of one checklist item."""

    PASS = "pass"
    FAIL = "fail"
    WARN = "warn"  # informative item that found a problem; never part of the verdict
    INCONCLUSIVE = "inconclusive"
    SKIP = "skip"


@dataclass(frozen=True, repr=False)
class CheckResult(Displayed):
    """One row of the checklist: id, what it checks, status, why, and its data."""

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
        if self.required and self.status is Status.WARN:
            raise ValueError(f"check {self.id}: a required item passes or fails, it cannot warn")

    def as_json(self) -> dict[str, Any]:
        return {
            "id": self.id,
            "title": self.title,
            "status": self.status.value,
            "required": self.required,
            "detail": self.detail,
            "figure": self.figure,
        }

    def _summary(self) -> str:
        return f"{self.id}: {self.status.value}{' (required)' if self.required else ''}"


@dataclass(frozen=True, repr=False)
class Decision(Displayed):
    """The verdict of an audit and the reason for it."""

    verdict: Verdict
    reason: str

    @property
    def exit_code(self) -> ExitCode:
        return self.verdict.exit_code

    def __str__(self) -> str:
        return self.verdict.value


def exactly_verified(
    verification: ExactVerification | None,
    certificate: Certificate | None,
    system: SampledSystem,
    rho: tuple[Fraction, Fraction],
) -> tuple[bool, str]:
    """Whether ``verification`` is an exact ``valid`` result for a certificate of exactly (system, rho).

    ``valid`` must be the boolean ``True`` (not a truthy float or string), and the
    certificate must name the same exact gains, sample period and a covering interval.
    """
    if verification is None or certificate is None:
        return False, "no exactly verified certificate"
    if verification.valid is not True:
        reasons = "; ".join(verification.reasons) or "exact check did not return valid"
        return False, f"exact verification failed: {reasons}"
    if not isinstance(certificate.system, SampledSystem) or certificate.system.as_dict() != system.as_dict():
        return False, "the verified certificate is for a different system"
    lo, hi = certificate.rho
    if not (lo <= rho[0] and rho[1] <= hi):
        return False, "the verified certificate does not cover the configured interval"
    return True, "exact rational verification passed"


def decide(items: Iterable[CheckResult], verified: tuple[bool, str]) -> Decision:
    """The decision of an audit (see the module docstring); ``verified`` from :func:`exactly_verified`."""
    items = list(items)
    required = [i for i in items if i.required]
    failed = [i for i in required if i.status is Status.FAIL]
    if failed:
        return Decision(Verdict.REFUTED, "required check(s) failed: " + ", ".join(i.id for i in failed))
    not_passed = [i for i in required if i.status is not Status.PASS]
    if not_passed:
        return Decision(
            Verdict.INCONCLUSIVE,
            "required check(s) not passed: " + ", ".join(f"{i.id} ({i.status.value})" for i in not_passed),
        )
    ok, why = verified
    if ok is not True:
        return Decision(Verdict.INCONCLUSIVE, why)
    if not required:
        return Decision(Verdict.INCONCLUSIVE, "no required checks")
    return Decision(Verdict.CERTIFIED, f"all {len(required)} required checks pass; {why}")


def format_table(items: Iterable[CheckResult], width: int | None = None) -> str:
    """The checklist for a terminal: one line per item (id, status, required, what it checks), the detail
    wrapped on indented lines, all within ``width`` columns (default: the terminal's, at least 60)."""
    items = list(items)
    width = max(60, width or shutil.get_terminal_size((100, 24)).columns)
    id_w = max([len("id")] + [len(i.id) for i in items])
    status_w = max(len("status"), max((len(i.status.value) for i in items), default=0))
    head = f"{'id'.ljust(id_w)}  {'status'.ljust(status_w)}  req  what it checks"
    lines = [head, "-" * min(width, max(len(head), 40))]
    title_w = max(20, width - id_w - status_w - 9)
    detail_indent = " " * (id_w + 2) + "-> "
    for i in items:
        title = textwrap.shorten(i.title, title_w, placeholder="...")
        lines.append(
            f"{i.id.ljust(id_w)}  {i.status.value.ljust(status_w)}  {'yes' if i.required else '   '}  {title}".rstrip()
        )
        lines += textwrap.wrap(
            i.detail,
            width,
            initial_indent=detail_indent,
            subsequent_indent=" " * len(detail_indent),
            break_long_words=False,
            break_on_hyphens=False,
        ) or [detail_indent]
    return "\n".join(lines)


__all__ = ["Status", "CheckResult", "Decision", "decide", "exactly_verified", "format_table"]
