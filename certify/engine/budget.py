"""A time budget for a whole command, which also reports progress on long work.

Every search that could run long (bisections, switching-witness searches) takes a
:class:`Budget`.  When it is spent, the search stops and says so: its result is then
"inconclusive: budget of N s spent", never a verdict it did not prove.  After
``quiet_seconds`` the budget also reports progress on stderr, at most once a second.

One budget bounds the whole command, solves included: a command makes its budget *active*
(``with budget.bounding(): ...``) and every solver reads :func:`solver_time_limit` before it
starts (Clarabel's ``time_limit``), every witness search :func:`active_remaining`.  So the
overrun past the budget is at most one solve's own overhead (setting up the problem and the
iteration in which the time limit is noticed), documented as :data:`SOLVE_OVERRUN_SECONDS`.
"""

from __future__ import annotations

import contextlib
import math
import sys
import time
from collections.abc import Iterator
from contextvars import ContextVar
from dataclasses import dataclass, field
from typing import Any

#: The default budget of one command's searches, in seconds (``--budget`` changes it).
DEFAULT_SECONDS = 120.0
#: The documented overrun of a command past its budget: at most one solve's overhead beyond its time limit
#: (problem setup before the limit applies, the iteration that notices it, the exact check of its result).
#: tests/test_budget_bounds.py holds every searching command to budget + this on the hard cases.
SOLVE_OVERRUN_SECONDS = 3.0
#: the shortest time limit handed to a solver: below it a solve is not started (the budget counts as spent)
MIN_SOLVE_SECONDS = 0.05


@dataclass
class Budget:
    """``seconds`` of wall time from construction (``math.inf``: unbounded); ``label`` prefixes progress lines."""

    seconds: float = DEFAULT_SECONDS
    label: str = ""
    report: bool = False
    quiet_seconds: float = 2.0
    start: float = field(default_factory=time.monotonic)
    _last_report: float = 0.0
    spent_in: str = ""  # which search ran out of time (for the reason line)
    flag: str = "--budget"  # the command's flag that sets it (named in the reason line)

    @classmethod
    def unlimited(cls) -> Budget:
        return cls(math.inf)

    @property
    def elapsed(self) -> float:
        return time.monotonic() - self.start

    def expired(self, where: str = "") -> bool:
        """True once the budget is spent (and remembers ``where`` for :meth:`reason`)."""
        if self.elapsed >= self.seconds:
            self.spent_in = self.spent_in or where
            return True
        return False

    def tick(self, message: str) -> None:
        """Report progress (stderr) when the work has taken longer than ``quiet_seconds``."""
        now = time.monotonic()
        if self.report and now - self.start >= self.quiet_seconds and now - self._last_report >= 1.0:
            self._last_report = now
            print(
                f"{self.label}{': ' if self.label else ''}{message} ({now - self.start:.1f} s)",
                file=sys.stderr,
                flush=True,
            )

    def reason(self) -> str:
        where = f" in {self.spent_in}" if self.spent_in else ""
        return f"budget of {self.seconds:g} s spent{where} (raise it with {self.flag})"

    def remaining(self) -> float:
        """Seconds left (0 once spent; inf for an unlimited budget)."""
        return max(0.0, self.seconds - self.elapsed)

    @contextlib.contextmanager
    def bounding(self) -> Iterator[Budget]:
        """Make this the active budget of the work inside the block (solves and witness searches read it)."""
        token = _ACTIVE.set(self)
        try:
            yield self
        finally:
            _ACTIVE.reset(token)


_ACTIVE: ContextVar[Budget | None] = ContextVar("certify_active_budget", default=None)


def active() -> Budget | None:
    """The budget of the command running now (None outside :meth:`Budget.bounding`: unbounded)."""
    return _ACTIVE.get()


def active_remaining() -> float:
    """Seconds the active budget has left (inf without one)."""
    budget = _ACTIVE.get()
    return math.inf if budget is None else budget.remaining()


def solver_time_limit(where: str = "a solve") -> float | None:
    """The time limit of the next solve: what the active budget has left (None: no active budget).

    0.0 means the budget is spent (the caller does not start the solve; ``where`` is recorded as where it ran out).
    """
    budget = _ACTIVE.get()
    if budget is None or not math.isfinite(budget.seconds):
        return None
    left = budget.remaining()
    if left < MIN_SOLVE_SECONDS:
        budget.expired(where)
        budget.spent_in = budget.spent_in or where
        return 0.0
    return left


def solver_options(where: str = "a solve") -> dict[str, Any] | None:
    """Clarabel options bounding the next solve by the active budget: ``{}`` (no active budget),
    ``{"time_limit": seconds}``, or None when the budget is spent (do not start the solve)."""
    limit = solver_time_limit(where)
    if limit is None:
        return {}
    return None if limit == 0.0 else {"time_limit": limit}


#: the status a solve reports when the budget was spent before it started (no candidate)
BUDGET_SPENT = "budget_spent"


class BudgetSpent(Exception):
    """The active budget ran out inside a long exact step (raised by :func:`checkpoint`).

    The step that raised it decides nothing: a probe of a bisection that ends this way is not counted
    (:mod:`certify.engine.bisection`), a class search or a decision stops with the budget's reason, and the
    command reports "inconclusive" (exit 3).  It is never a verdict.
    """


class SizeLimitReached(BudgetSpent):
    """An exact step would hold integers past certify's size limits (:data:`certify.engine.linalg.MAX_DENOMINATOR_BITS`,
    :data:`certify.engine.linalg.MAX_ELIMINATION_BITS`): like a spent budget, it decides nothing (exit 3).

    A file's many unrelated 400-digit numbers can ask for gigabytes of integers before the next checkpoint; the
    limit refuses that work before it starts, where a budget would only stop it after the memory is spent.
    """


def checkpoint(where: str = "a long exact step") -> None:
    """Raise :class:`BudgetSpent` if the active budget is spent (called in the loops of long exact steps:
    building and checking large polynomial certificates, so that no step outlives the command's budget)."""
    budget = _ACTIVE.get()
    if budget is not None and budget.expired(where):
        raise BudgetSpent(budget.reason())


__all__ = [
    "BUDGET_SPENT",
    "Budget",
    "BudgetSpent",
    "SizeLimitReached",
    "checkpoint",
    "DEFAULT_SECONDS",
    "MIN_SOLVE_SECONDS",
    "SOLVE_OVERRUN_SECONDS",
    "active",
    "active_remaining",
    "solver_options",
    "solver_time_limit",
]
