"""One grid point of a sweep: the maximal exactly verified rho_U, the frozen limit and the gap.

:func:`evaluate_point` is what a worker runs.  It takes and returns plain dicts of
strings, so nothing heavier crosses a process or network boundary, and it never
raises: a failure is a row with status ``failed`` and its reason.
"""

from __future__ import annotations

import math
import time
from fractions import Fraction
from typing import Any

from certify.engine import decide, frozen, interval
from certify.engine.system import SampledSystem
from certify.numbers import format_exact, lower_bound_float, parameter, parse_exact
from certify.sweep.config import SWEEP_AXES
from certify.verdict import Verdict

#: The CSV columns and what each holds (also written to the sweep folder's sweep.json).
COLUMN_MEANING = {
    "k1": "outer gain k1 [1/s], exact",
    "k2": "inner gain k2 [1/s], exact",
    "Tc": "sample period Tc [s], exact",
    "rho_L": "lower end of the interval [-], exact",
    "status": "certified (rho_U found, exactly verified) | refuted (A_d(rho_L) frozen-unstable: nothing starting there "
    "can be certified) | inconclusive (no certified rho_U above rho_L) | failed (an error; see reason)",
    "rho_U": "the largest exactly verified rho_U of the common quadratic class (exact); empty if none",
    "rho_U_float": "rho_U as the largest float <= rho_U (a certified end, rounded in the safe direction)",
    "frozen_limit": "end of the frozen-rho Schur interval (0, limit) of A_d, a float estimate (beyond the exact end no certificate exists; the audit prints it in closed form)",
    "gap": "frozen_limit - rho_U: how far the quadratic class stays from the necessary limit (float)",
    "ratio": "rho_U / frozen_limit (1: no conservatism gap) (float)",
    "iterations": "LMI probes of the bisection",
    "seconds": "wall time of this point [s]",
    "reason": "why a point is refuted, inconclusive or failed",
}
COLUMNS = tuple(COLUMN_MEANING)
FAILED = "failed"
STATUSES = tuple(v.value for v in Verdict) + (FAILED,)


#: the reason of a refuted row (the claim it states, re-proved on resume)
REFUTED_REASON = "A_d(rho_L) is not Schur stable (exact Jury test)"


def point_key(point: dict[str, Any]) -> tuple[str, ...]:
    """The exact identity of a grid point (for resuming); text goes through certify's one number parser."""
    return tuple(format_exact(parse_exact(point[n], n)) for n in SWEEP_AXES)


def _claim_columns(system: SampledSystem, rho_U: Fraction | None, limit: float | None) -> dict[str, str]:
    """The columns that follow from the system and the certified rho_U alone (recomputed on resume);
    ``limit`` is :func:`certify.engine.frozen.frozen_upper_float` of the system (computed once per point)."""
    out = {"frozen_limit": "" if limit is None else repr(float(limit)), "rho_U": "", "rho_U_float": ""}
    out.update(gap="", ratio="")
    if rho_U is not None:
        out.update(rho_U=format_exact(rho_U), rho_U_float=repr(lower_bound_float(rho_U)))
        if limit is not None and math.isfinite(limit):
            out.update(gap=repr(float(limit) - float(rho_U)), ratio=repr(float(rho_U) / float(limit)))
    return out


def evaluate_point(point: dict[str, str]) -> dict[str, str]:
    """Evaluate one grid point (exact strings for k1, k2, Tc, rho_L); never raises."""
    start = time.perf_counter()
    row = dict.fromkeys(COLUMNS, "")
    row.update(dict(zip(SWEEP_AXES, point_key(point), strict=True)), status=FAILED)
    try:
        system = SampledSystem(point["k1"], point["k2"], point["Tc"])
        rho_L = parameter(point["rho_L"], "rho_L")
        limit = frozen.frozen_upper_float(system)  # its search asks for the same cap
        row.update(_claim_columns(system, None, limit))
        if not frozen.frozen_schur_exact(system, rho_L):
            row.update(status=Verdict.REFUTED.value, reason=REFUTED_REASON)
        else:
            search = interval.max_upper(system, rho_L)
            row["iterations"] = str(search.iterations)
            if search.certified:
                row.update(status=Verdict.CERTIFIED.value, **_claim_columns(system, search.rho_hi, limit))
            else:
                row.update(
                    status=Verdict.INCONCLUSIVE.value,
                    reason=search.stopped or "no exactly verified interval above rho_L",
                )
    except Exception as exc:
        row.update(status=FAILED, reason=" ".join(f"{type(exc).__name__}: {exc}".split())[:300])
    row["seconds"] = f"{time.perf_counter() - start:.4f}"
    return row


def recheck_row(row: dict[str, str]) -> str | None:
    """None when the claim of a row read back from a sweep CSV is proved again here; else why not.

    Nothing in the file is trusted: the axes are parsed by certify's one number parser, every column
    that follows from the claim is recomputed and compared, and the claim itself is proved afresh: a
    certified row's [rho_L, rho_U] by :func:`certify.engine.decide.certify_interval` (the solver proposes,
    the exact check decides), a refuted row's frozen-unstable rho_L by the exact Jury test.  An
    inconclusive row claims nothing but must be consistent; a failed row is always computed again.
    A row that does not re-check is computed again by the sweep, never kept.
    """
    try:
        status = row.get("status")
        if status not in STATUSES or status == FAILED:
            return "a failed point is computed again" if status == FAILED else f"unknown status {status!r}"
        system = SampledSystem(row["k1"], row["k2"], row["Tc"])
        rho_L = parameter(row["rho_L"], "rho_L")
        certified = status == Verdict.CERTIFIED.value
        rho_U = parameter(row["rho_U"], "rho_U") if certified else None
        limit = frozen.frozen_upper_float(system)
        expected = dict(zip(SWEEP_AXES, point_key(row), strict=True), **_claim_columns(system, rho_U, limit))
        if status == Verdict.REFUTED.value:
            expected["reason"] = REFUTED_REASON
        for column, value in expected.items():
            if row.get(column) != value:
                return f"{column} is {row.get(column)!r:.60}, but the row's claim gives {value!r:.60}"
        stable = frozen.frozen_schur_exact(system, rho_L)
        if stable == (status == Verdict.REFUTED.value):
            return "A_d(rho_L) is Schur stable (exact Jury test)" if stable else REFUTED_REASON
        if rho_U is not None:  # the certified rows
            if rho_U <= rho_L:
                return f"rho_U = {row['rho_U']:.60} is not above rho_L"
            result = decide.certify_interval(system, rho_L, rho_U)
            if result.verdict is not Verdict.CERTIFIED:
                return f"[rho_L, rho_U] is not certified when checked again ({result.reason[:160]})"
        return None
    except Exception as exc:
        return " ".join(f"{type(exc).__name__}: {exc}".split())[:200]


def recheck(row: dict[str, str]) -> tuple[dict[str, str], str | None]:
    """(row, :func:`recheck_row` of it): what a worker returns, so rows can come back in any order."""
    return row, recheck_row(row)


__all__ = [
    "COLUMNS",
    "COLUMN_MEANING",
    "STATUSES",
    "FAILED",
    "REFUTED_REASON",
    "evaluate_point",
    "point_key",
    "recheck",
    "recheck_row",
]
