"""Running an audit: every checklist item of :data:`certify.auditing.items.ITEMS` on one config.

:func:`run_audit` builds an :class:`~certify.auditing.context.AuditContext`, runs each
item (an item that raises a non-input error becomes ``inconclusive`` naming the error;
it can only lower the verdict), appends the paper's reporting items and decides with
:func:`certify.auditing.checklist.decide`, which says "certified" only when
:func:`certify.engine.exact.verify` returned ``valid`` for a certificate of exactly the
configured system and interval.  Bad input (:class:`CertifyError`) propagates (exit 2).
"""

from __future__ import annotations

import html
import time
import traceback
from dataclasses import dataclass
from typing import Any

from certify.application.audit_config import REPORTING_ITEMS, AuditConfig
from certify.application.deployed_loop import DeployedLoopResult
from certify.auditing.checklist import CheckResult, Decision, Status, decide, exactly_verified
from certify.auditing.context import AuditContext, ObserverGrid
from certify.auditing.figure_data import FigureData, compute_figure_data
from certify.auditing.items import ITEMS, Finding, Item, reporting
from certify.console import log
from certify.display import Displayed
from certify.engine.budget import Budget, BudgetSpent
from certify.engine.certificate import Certificate
from certify.engine.contraction import BoundResult
from certify.engine.decide import CertifyResult
from certify.engine.exact import ExactVerification
from certify.engine.frozen import FrozenInterval
from certify.engine.interval import IntervalSearch
from certify.engine.supplied import MatrixAudit
from certify.engine.switching import SwitchingWitness
from certify.errors import CertifyError, ExitCode
from certify.numbers import decimal_text, format_lower_bound, format_value
from certify.verdict import Verdict


@dataclass(frozen=True, repr=False)
class EngineResults(Displayed):
    """The engine results the audit computed (None: not computed, not applicable, or failed)."""

    certify_result: CertifyResult | None
    frozen: FrozenInterval | None
    witness: SwitchingWitness | None
    max_upper: IntervalSearch | None
    min_lower: IntervalSearch | None
    supplied_audit: MatrixAudit | None
    observer_grid: ObserverGrid | None
    ultimate_bound: BoundResult | None
    coverage: Any  # certify.learn.coverage.CoverageResult | None
    deployed: DeployedLoopResult | None

    @classmethod
    def of(cls, ctx: AuditContext) -> EngineResults:
        return cls(**{name: ctx.computed(name) for name in cls.__dataclass_fields__})


@dataclass(frozen=True, repr=False)
class AuditResult(Displayed):
    """Everything a report needs: the config, the items, the decision, and the engine's typed results."""

    config: AuditConfig
    items: tuple[CheckResult, ...]
    decision: Decision
    certificate: Certificate | None = None
    verification: ExactVerification | None = None
    engine: EngineResults | None = None
    figures: FigureData | None = None
    seconds: float = 0.0
    deployment: str = ""  # the second verdict line: the deployed loop on the declared domain

    @property
    def verdict(self) -> Verdict:
        return self.decision.verdict

    @property
    def reason(self) -> str:
        return self.decision.reason

    @property
    def exit_code(self) -> ExitCode:
        return self.decision.exit_code

    def item(self, item_id: str) -> CheckResult:
        for i in self.items:
            if i.id == item_id:
                return i
        raise KeyError(item_id)

    def has(self, item_id: str) -> bool:
        return any(i.id == item_id for i in self.items)

    # --- notebooks ---------------------------------------------------------------------
    def _key_numbers(self) -> str:
        parts = []
        if self.verification is not None and self.verification.valid:
            parts.append(f"lambda_min(P) >= {format_lower_bound(self.verification.lambda_min_P_lower, 6)}")
        search = self.engine.max_upper if self.engine is not None else None
        if search is not None and search.rho_hi is not None:
            parts.append(f"rho_U* = {format_value(search.rho_hi, 6)}")
        return ", ".join(parts)

    def _summary(self) -> str:
        lo, hi = self.config.rho
        s = self.config.system
        counts = sum(i.status is Status.PASS for i in self.items)
        extra = self._key_numbers()
        return (
            f"{self.verdict.value}: rho in [{decimal_text(lo)}, {decimal_text(hi)}], k1={decimal_text(s.k1)} "
            f"k2={decimal_text(s.k2)} Tc={decimal_text(s.Tc)}; {counts}/{len(self.items)} items pass"
            + (f"; {extra}" if extra else "")
        )

    def _repr_markdown_(self) -> str:
        rows = [
            f"**{self.verdict.value.upper()}** (exit {int(self.exit_code)}): {self.reason}",
            "",
            f"{self.config.describe()}",
            "",
            "| id | status | required | detail |",
            "| --- | --- | --- | --- |",
        ]
        rows += [
            f"| {i.id} | {i.status.value} | {'yes' if i.required else ''} | {i.detail.replace('|', '/')} |"
            for i in self.items
            if not i.id.startswith("report.")
        ]
        return "\n".join(rows)

    def _repr_html_(self) -> str:
        cells = "".join(
            f"<tr><td>{html.escape(i.id)}</td><td>{i.status.value}</td><td>{'yes' if i.required else ''}</td>"
            f"<td>{html.escape(i.detail)}</td></tr>"
            for i in self.items
            if not i.id.startswith("report.")
        )
        return (
            f"<p><b>{self.verdict.value.upper()}</b> (exit {int(self.exit_code)}): {html.escape(self.reason)}</p>"
            f"<p>{html.escape(self.config.describe())}</p><table><tr><th>id</th><th>status</th><th>required</th>"
            f"<th>detail</th></tr>{cells}</table>"
        )


def _run_item(ctx: AuditContext, item: Item) -> CheckResult:
    start = time.perf_counter()
    try:
        finding = item.check(ctx)
    except CertifyError:
        raise
    except BudgetSpent as spent:  # the audit's budget ran out inside this check: it decides nothing
        finding = Finding(Status.INCONCLUSIVE, f"stopped: {spent}")
    except Exception as exc:
        log(f"audit: check {item.id} raised {type(exc).__name__}: {exc}")
        log(traceback.format_exc().rstrip())
        finding = Finding(Status.INCONCLUSIVE, f"internal error in this check: {type(exc).__name__}: {exc}")
    title = item.title.format(lo=decimal_text(ctx.rho[0]), hi=decimal_text(ctx.rho[1]))
    data = dict(finding.data, seconds=time.perf_counter() - start)
    required = item.is_required(ctx)
    return CheckResult(
        item.id,
        title,
        _informative(finding.status, required),
        finding.detail,
        figure=item.figure,
        required=required,
        data=data,
    )


def _informative(status: Status, required: bool) -> Status:
    """ "fail" is for a required proof obligation; an informative item that finds a problem warns."""
    return Status.WARN if status is Status.FAIL and not required else status


def run_audit(
    config: AuditConfig, *, search_max: bool = True, figures: bool = False, budget: Budget | None = None
) -> AuditResult:
    """Run every checklist item on ``config``; ``figures`` also computes the report's figure data (about a second).

    ``budget`` bounds the searches (default :data:`certify.engine.budget.DEFAULT_SECONDS`); a search it stops
    makes its item inconclusive, never a pass it did not earn.
    """
    t0 = time.perf_counter()
    ctx = AuditContext(config, search_max=search_max, budget=budget, thorough=figures)
    with ctx.budget.bounding():  # one budget for the whole audit, solves and witness searches included
        results = [_run_item(ctx, item) for item in ITEMS]
        coverage = next((Finding(r.status, r.detail, r.data) for r in results if r.id == "coverage"), None)
        for key, what in REPORTING_ITEMS:
            f = reporting(ctx, key, coverage)
            results.append(CheckResult(f"report.{key}", f"reporting: {what}", _informative(f.status, False), f.detail))
        certificate, verification = ctx.computed("certify_result"), ctx.computed("verification")
        certificate = certificate.certificate if certificate is not None else None
        decision = decide(results, exactly_verified(verification, certificate, config.system, config.rho))
        figure_data = compute_figure_data(ctx) if figures else None
    return AuditResult(
        config=config,
        items=tuple(results),
        decision=decision,
        certificate=certificate,
        verification=verification,
        engine=EngineResults.of(ctx),
        figures=figure_data,
        seconds=time.perf_counter() - t0,
        deployment=deployment_line(results),
    )


DEPLOYMENT_ITEMS = ("assumption.rho", "assumption.saturation", "assumption.regimes")


def deployment_line(results: list[CheckResult]) -> str:
    """ "deployed loop: certified on the declared domain" only if all three assumption items pass, else the first reason."""
    items = [r for r in results if r.id in DEPLOYMENT_ITEMS]
    if not items or all(r.status is Status.SKIP for r in items):
        return "deployed loop: not declared ([plant], [student] clip and [actuator] u_max in the config)"
    for r in items:
        if r.status is not Status.PASS:
            return f"deployed loop: not certified: {r.id} {r.status.value}: {r.detail}"
    return "deployed loop: certified on the declared domain"


__all__ = ["AuditResult", "EngineResults", "run_audit"]
