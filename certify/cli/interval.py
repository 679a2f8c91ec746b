"""``certify interval``: how far the endpoint certificate class of Theorem 1 goes.

For rho_L fixed: the largest exactly certified rho_U (bisection, bracket), the
frozen-rho Schur interval (Jury, closed form) and the smallest rho_U at which an
explicit switching witness (spectral radius > 1, proved) was found, i.e. the
certified / unknown / refuted ranges side by side.  With ``--rho LO HI`` it decides
the single interval [rho_L, rho_U]; with ``--lower`` it searches the smallest rho_L.
``--system FILE`` runs the same on a user's affine family A(rho) = A0 + rho A1 (a system file, JSON or TOML;
:mod:`certify.cli.interval_system` says what differs).

Every search is bounded by ``--budget`` seconds (then: inconclusive, with the reason)
and reports progress on stderr when it takes longer than 2 s.  People read decimals
rounded in the safe direction (certified ends down, refuted-from ends up); ``--exact``
and ``--json`` give the exact rationals.  Exit 0 certified, 1 refuted, 2 bad input,
3 inconclusive.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from fractions import Fraction
from pathlib import Path

from certify.atomic import check_output_file
from certify.cli import interval_system
from certify.cli.arguments import add_force, seconds
from certify.console import log
from certify.engine.affine import AffineSystem
from certify.engine.budget import DEFAULT_SECONDS, Budget, BudgetSpent
from certify.engine.classes import CLASSES, LADDER, RATE, TIGHT_ENOUGH, select, unknown_width
from certify.engine.family import System, is_family
from certify.engine.frozen import FrozenInterval, frozen_interval, frozen_schur_exact
from certify.engine.interval import IntervalSearch, min_lower
from certify.engine.rate import decide as rate_decide
from certify.engine.switching import SwitchingWitness
from certify.engine.system import PAPER_GAINS, SampledSystem
from certify.engine.witness.block_search import SearchBudget
from certify.engine.witness.refutation import (
    refutation_frontier,
    refutation_frontier_lower,
    refute_structured,
    search_cap_note,
)
from certify.errors import ParameterError
from certify.numbers import (
    PARAMETER_MIN,
    decimal_text,
    format_exact,
    format_lower_bound,
    format_upper_bound,
    nonnegative,
    parameter,
)
from certify.verdict import Verdict

NAME = "interval"
HELP = "maximal certifiable rho interval, frozen-rho limit and switching refutation"
DEFAULT_RHO_L = "0.1"


def add_arguments(parser) -> None:
    parser.add_argument(
        "--system",
        default=None,
        metavar="FILE",
        help="a system file (JSON or .toml) of your own loop A(rho) = A0 + rho A1 instead of the paper's; its "
        "optional rho = [lo, hi] is decided (or searched from, when lo = hi) unless --rho is given",
    )
    parser.add_argument("--k1", metavar="X", default=None, help=f"outer gain k1 [1/s] (default {PAPER_GAINS['k1']})")
    parser.add_argument("--k2", metavar="X", default=None, help=f"inner gain k2 [1/s] (default {PAPER_GAINS['k2']})")
    parser.add_argument("--Tc", metavar="X", default=None, help=f"sample period Tc [s] (default {PAPER_GAINS['Tc']})")
    parser.add_argument(
        "--rho",
        nargs=2,
        metavar=("LO", "HI"),
        help="decide the interval [LO, HI] of rho = a * alpha_hat [-] instead of searching",
    )
    parser.add_argument(
        "--rho-lo",
        default=None,
        metavar="LO",
        help=f"lower end rho_L [-] of the search (default {DEFAULT_RHO_L}); alias of --rho's LO",
    )
    parser.add_argument(
        "--rho-hi", default=None, metavar="HI", help="upper end rho_U [-]: decide [rho_L, HI]; alias of --rho's HI"
    )
    parser.add_argument(
        "--lower", action="store_true", help="with an upper end: search the smallest certified rho_L instead"
    )
    parser.add_argument(
        "--class",
        dest="classes",
        default=None,
        metavar="NAMES",
        help=f"certificate classes to try, a comma list of {', '.join(CLASSES)}, rate (default: "
        f"{', '.join(LADDER)}, cheapest first, until the unknown zone is under {TIGHT_ENOUGH * 100:.0f}%% or the "
        "budget is spent; the convex classes, whose level sets are invariant for every rho, only when named)",
    )
    parser.add_argument(
        "--delta",
        default=None,
        metavar="D",
        help="rate bound |rho_(k+1) - rho_k| <= D per sample [-]: adds the class 'rate' (a parameter-"
        "dependent P(rho)), which certifies only sequences within that rate",
    )
    parser.add_argument("--no-refute", action="store_true", help="skip the switching-refutation search")
    parser.add_argument(
        "--budget",
        type=seconds,
        default=DEFAULT_SECONDS,
        metavar="SECONDS",
        help=f"time budget of the searches [s] (default {DEFAULT_SECONDS:g}); when spent: inconclusive",
    )
    parser.add_argument(
        "--out", default=None, metavar="CERT.json", help="write the exactly verified certificate here (atomic)"
    )
    add_force(parser)
    parser.add_argument("--exact", action="store_true", help="print exact rationals instead of safely rounded decimals")
    parser.add_argument("--json", action="store_true", help="print the result as one JSON document on stdout")


def _ends(args) -> tuple[Fraction, Fraction | None]:
    """(rho_L, rho_U or None) from --rho LO HI or the --rho-lo / --rho-hi aliases; errors name the flag."""
    if args.rho is not None and (args.rho_lo is not None or args.rho_hi is not None):
        raise ParameterError("give either --rho LO HI or --rho-lo/--rho-hi, not both")
    lo_text, lo_flag = (args.rho[0], "--rho LO") if args.rho else (args.rho_lo or DEFAULT_RHO_L, "--rho-lo")
    hi_text, hi_flag = (args.rho[1], "--rho HI") if args.rho else (args.rho_hi, "--rho-hi")
    lo = parameter(lo_text, lo_flag)
    hi = None if hi_text is None else parameter(hi_text, hi_flag)
    if hi is not None and hi <= lo and not args.lower:
        raise ParameterError(f"{hi_flag} must be > {lo_flag}, got [{lo_text}, {hi_text}]")
    return lo, hi


def _f(x: Fraction | None) -> str | None:
    return None if x is None else format_exact(x)


def _decide(system: System, lo: Fraction, hi: Fraction, args, budget: Budget) -> tuple[dict, object]:
    """Each class in order until one certifies [lo, hi]; else a proved witness refutes it.

    For a family a short witness search runs right after the first switching class that does not certify (the
    SOS classes cost far more at n states than the search), and a witness found skips the other switching
    classes: it refutes every one of them (the rate class, a different statement, is still tried)."""
    result, tried, last, witness, searched = None, [], None, None, False
    for cls in select(args.classes, args.delta):
        if witness is not None and cls.name != RATE:
            continue
        if budget.expired(f"the {cls.name} class"):
            break
        last = cls
        # the rate class refutes by itself: a frozen-unstable end, or a witness when delta admits every sequence
        try:
            result = (
                cls.decide(system, lo, hi, refute=not args.no_refute)
                if cls.kind.needs_delta
                else cls.decide(system, lo, hi)
            )
        except BudgetSpent as spent:  # the class's solve or exact check did not finish: it decides nothing
            result = Stopped(str(spent))
        tried.append({"class": cls.name, "verdict": result.verdict.value, **_solver_record(result)})
        if result.verdict is not Verdict.INCONCLUSIVE:
            break
        if is_family(system) and cls.name != RATE and not searched and not args.no_refute:
            witness, searched = refute_structured(system, lo, hi, _early_budget(budget)), True
    if result is None:  # the budget was spent before the first class
        result = Stopped(budget.reason())
    out = {
        "mode": "decide",
        "rho_U": format_exact(hi),
        "verdict": result.verdict.value,
        "reason": result.reason,
        "refutation": getattr(result, "refutation", None),
        "classes": tried,
        "class": tried[-1]["class"] if tried else None,
    }
    if last is not None and last.name == RATE and last.delta is not None:
        out["assumes"] = _rate_assumption(last.delta, system)
        if isinstance(out["refutation"], SwitchingWitness):
            out["refutation"] = {**out["refutation"].to_json(), "kind": "switching"}
    elif result.verdict is Verdict.INCONCLUSIVE and not args.no_refute:
        if witness is None:  # the full search (a family's early one had a few seconds only)
            witness = refute_structured(system, lo, hi, _search_budget(budget))
        if witness is not None:
            out.update(
                {
                    "verdict": Verdict.REFUTED.value,
                    "refutation": {**witness.to_json(), "kind": "switching"},
                    "reason": "an endpoint switching sequence has spectral radius > 1 (proved): no certificate can exist",
                }
            )
        elif budget.spent_in:
            out["reason"] = f"{result.reason}; switching search stopped: {budget.reason()}"
    return out, result


@dataclass(frozen=True)
class Stopped:
    """A class decision the command's budget cut short: inconclusive, with the budget's reason."""

    reason: str
    verdict: Verdict = Verdict.INCONCLUSIVE
    certificate: None = None
    verification: None = None
    refutation: None = None


def _solver_record(result) -> dict:
    """The quadratic class's solver record: the status and the attempt of the candidate it reports (a record only)."""
    attempts = getattr(result, "attempts", ())
    if not attempts:
        return {}
    return {"solver_status": result.status, "attempt": result.attempt, "attempts": [list(a) for a in attempts]}


#: the seconds of a family's witness search between the classes (the golden pair's took 0.5 s, the 6-state
#: family's 2.6 s); when it finds nothing the full search runs after the last class, as for the paper's loop
EARLY_WITNESS_SECONDS = 3.0


def _early_budget(budget: Budget) -> SearchBudget:
    return SearchBudget(seconds=max(0.01, min(EARLY_WITNESS_SECONDS, budget.remaining())))


def _search_budget(budget: Budget) -> SearchBudget:
    """One witness search's own budget: at most 20 s, and never more than the command's budget has left (every
    search also reads the active budget, so a bisection of probes stops when the command's time is up)."""
    return SearchBudget(seconds=max(0.01, min(20.0, budget.remaining())))


def _search_upper(
    system: System, rho_lo: Fraction, frozen: FrozenInterval | interval_system.FamilyFrozen, args, budget: Budget
):
    if not frozen_schur_exact(system, rho_lo):
        return {
            "mode": "search",
            "rho_U": None,
            "verdict": Verdict.REFUTED.value,
            "bracket": None,
            "refutation": {"kind": "frozen", "rho": format_exact(rho_lo)},
        }, None
    limit = f"{frozen.upper_float:.8g}" if frozen.upper_float is not None else "none"
    log(f"certify interval: bisection on rho_U for rho_L = {decimal_text(rho_lo)} (frozen limit {limit})")
    searches: list[tuple[str, IntervalSearch]] = []
    refutation, rate = None, None
    for cls in select(args.classes, args.delta):
        if budget.expired(f"the {cls.name} class"):
            break
        if (
            cls.name == RATE and cls.delta is not None
        ):  # a different statement (rate-bounded sequences only): its own row, after the others
            log(f"certify interval: class rate (|rho_(k+1) - rho_k| <= {decimal_text(cls.delta)} per sample)")
            rate = (cls, cls.max_upper(system, rho_lo, budget))
            continue
        if searches and refutation is not None and _tight(searches, refutation, rho_lo) and args.classes is None:
            continue  # the default skips costlier classes when the unknown zone is already narrow
        log(f"certify interval: class {cls.name}")
        searches.append((cls.name, cls.max_upper(system, rho_lo, budget)))
        if refutation is None and not args.no_refute and not budget.expired():
            log("certify interval: searching switching witnesses (structured endpoint products)")
            best = _best(searches)[1]
            refutation = refutation_frontier(system, rho_lo, start=best.rho_hi or rho_lo, budget=_search_budget(budget))
    if not searches and rate is not None:  # only the rate class was asked for: it is the answer
        return _rate_only(system, rho_lo, frozen, rate, budget)
    name, search = _best(searches) if searches else ("quadratic", None)
    refuted_from = refutation.rho_hi if refutation is not None else None
    out = {
        "mode": "search",
        "class": name,
        "rho_U": _f(search.rho_hi) if search else None,
        "rho_U_float": None if search is None or search.rho_hi is None else float(search.rho_hi),
        "verdict": (Verdict.CERTIFIED if search is not None and search.certified else Verdict.INCONCLUSIVE).value,
        "bracket": search.to_json()["bracket"] if search else None,
        "iterations": sum(s.iterations for _, s in searches),
        "seconds": budget.elapsed,
        "refutation": None if refutation is None else {"kind": "switching", **refutation.to_json()},
        "classes": [_class_row(n, s, refuted_from, rho_lo) for n, s in searches],
        "ranges": {
            "certified": None if search is None or search.rho_hi is None else [_f(rho_lo), _f(search.rho_hi)],
            "unknown": [
                _f(search.rho_hi if search and search.rho_hi is not None else rho_lo),
                _f(refuted_from) or frozen.upper,
            ],
            "refuted_from": _f(refuted_from) or frozen.upper,
            "unknown_percent": _percent(unknown_width(search.rho_hi if search else None, refuted_from, rho_lo)),
        },
    }
    if rate is not None:
        out["classes"].append(_rate_row(rate, frozen, rho_lo, system))
    if refutation is None and (note := search_cap_note(system, rho_lo)):
        out["domain_note"] = note  # a derived end past the supported range: searched up to its end, and said so
    return out, search


def _rate_assumption(delta: Fraction, system: System) -> dict:
    loop = (
        "for xi_(k+1) = A(rho_k) xi_k"
        if is_family(system)
        else "for xi_(k+1) = A_d(rho_k) xi_k of (Ad) (a constant plant gain a; a changing a adds the (jumpdir) term)"
    )
    return {
        "rate_bound": format_exact(delta),
        "rate_bound_float": float(delta),
        "statement": f"every rho sequence in the interval with |rho_(k+1) - rho_k| <= {decimal_text(delta)} per sample, "
        + loop,
    }


def _rate_row(rate, frozen: FrozenInterval | interval_system.FamilyFrozen, rho_lo: Fraction, system: System) -> dict:
    """The rate class's row: refuted from the frozen limit (the constant sequence is admissible at every rate)."""
    cls, search = rate
    limit = Fraction(frozen.upper) if frozen.upper is not None and _is_rational(frozen.upper) else None
    row = _class_row(RATE, search, limit, rho_lo)
    row["assumes"] = _rate_assumption(cls.delta, system)
    return row


def _rate_only(
    system: System, rho_lo: Fraction, frozen: FrozenInterval | interval_system.FamilyFrozen, rate, budget: Budget
):
    cls, search = rate
    row = _rate_row(rate, frozen, rho_lo, system)
    out = {
        "mode": "search",
        "class": RATE,
        "assumes": row["assumes"],
        "rho_U": _f(search.rho_hi),
        "rho_U_float": None if search.rho_hi is None else float(search.rho_hi),
        "verdict": (Verdict.CERTIFIED if search.certified else Verdict.INCONCLUSIVE).value,
        "bracket": search.to_json()["bracket"],
        "iterations": search.iterations,
        "seconds": budget.elapsed,
        "refutation": {"kind": "frozen", "rho": frozen.upper} if frozen.upper is not None else None,
        "classes": [row],
        "ranges": {
            "certified": None if search.rho_hi is None else [_f(rho_lo), _f(search.rho_hi)],
            "unknown": [_f(search.rho_hi) or _f(rho_lo), frozen.upper],
            "refuted_from": frozen.upper,
            "unknown_percent": row["unknown_percent"],
        },
    }
    return out, search


def _best(searches: list[tuple[str, IntervalSearch]]) -> tuple[str, IntervalSearch]:
    """The class that certified the widest interval (the first tried on a tie)."""
    certified = [(n, s) for n, s in searches if s.certified]
    return (
        max(certified, key=lambda item: item[1].rho_hi or Fraction(0)) if certified else searches[0]
    )  # certified: rho_hi set


def _tight(searches: list[tuple[str, IntervalSearch]], refutation, rho_lo: Fraction) -> bool:
    width = unknown_width(_best(searches)[1].rho_hi, refutation.rho_hi, rho_lo)
    return width is not None and width <= TIGHT_ENOUGH


def _percent(width: float | None) -> float | None:
    return None if width is None else round(100 * width, 4)


def _class_row(name: str, search, refuted_from, rho_lo: Fraction) -> dict:
    return {
        "class": name,
        "certified_up_to": _f(search.rho_hi),
        "certified_up_to_float": None if search.rho_hi is None else float(search.rho_hi),
        "refuted_from": _f(refuted_from),
        "unknown_percent": _percent(unknown_width(search.rho_hi, refuted_from, rho_lo)),
        "seconds": round(search.seconds, 3),
        "stopped": search.stopped or None,
    }


def _search_lower(system: System, rho_hi: Fraction, args, budget: Budget):
    """Smallest certified rho_L for fixed rho_U, and the largest rho_L with a proved switching witness."""
    if not frozen_schur_exact(system, rho_hi):
        # A_d(rho_U) itself is not Schur (exact Jury test): no rho_L can be certified, and every interval is refuted
        return {
            "mode": "lower",
            "rho_L": None,
            "rho_U": format_exact(rho_hi),
            "verdict": Verdict.REFUTED.value,
            "bracket": None,
            "refutation": {"kind": "frozen", "rho": format_exact(rho_hi)},
            "ranges_rho_L": {"certified_from": None, "unknown": None, "refuted_up_to": format_exact(rho_hi)},
        }, None
    log(f"certify interval: bisection on rho_L for rho_U = {decimal_text(rho_hi)}")
    search = min_lower(system, rho_hi, budget=budget)
    refutation, note = None, ""
    if not args.no_refute and search.rho_lo is not None and not budget.expired():
        log("certify interval: searching switching witnesses below rho_L* (long blocks: this can take a minute)")
        stop = (
            interval_system.lower_stop(system, search.rho_lo, rho_hi)
            if isinstance(system, AffineSystem)
            else search.rho_lo / 100
        )
        if not is_family(system) and stop < PARAMETER_MIN:  # a derived end past the supported range: say so
            stop = PARAMETER_MIN
            note = "the switching search below rho_L* stops at rho = 1e-9, the end of the supported range [1e-9, 1e9]"
        refutation = refutation_frontier_lower(
            system, rho_hi, search.rho_lo, stop, rel_width=1e-2, budget=_search_budget(budget)
        )
    out = {
        "mode": "lower",
        "rho_L": _f(search.rho_lo),
        "rho_L_float": None if search.rho_lo is None else float(search.rho_lo),
        "rho_U": format_exact(rho_hi),
        "verdict": (Verdict.CERTIFIED if search.certified else Verdict.INCONCLUSIVE).value,
        "bracket": search.to_json()["bracket"],
        "iterations": search.iterations,
        "seconds": search.seconds,
        "refutation": None if refutation is None else {"kind": "switching", **refutation.to_json()},
        "ranges_rho_L": {
            "certified_from": _f(search.rho_lo),
            "unknown": [_f(refutation.rho_lo) if refutation else "0", _f(search.rho_lo)],
            "refuted_up_to": _f(refutation.rho_lo) if refutation else None,
        },
    }
    if note and refutation is None:
        out["domain_note"] = note
    return out, search


def _delta(text: str | None) -> Fraction | None:
    """--delta: 0 (frozen rho) or a number in the supported parameter domain."""
    if text is None:
        return None
    return Fraction(0) if nonnegative(text, "--delta") == 0 else parameter(text, "--delta")


def _system(args) -> tuple[System, tuple[Fraction, Fraction | None]]:
    """The system and (rho_L, rho_U or None): the paper's loop of --k1 --k2 --Tc, or the family of --system."""
    if args.system is not None:
        found = interval_system.load(args)
        return found.system, interval_system.ends(found.system, found.rho, args)
    gains = {
        flag: PAPER_GAINS[flag] if getattr(args, flag) is None else getattr(args, flag) for flag in ("k1", "k2", "Tc")
    }
    system = SampledSystem(*(parameter(gains[flag], f"--{flag}") for flag in ("k1", "k2", "Tc")))
    return system, _ends(args)


def run(args) -> int:
    args.delta = _delta(args.delta)
    select(args.classes, args.delta)  # a bad --class is refused before any work
    system, (rho_lo, rho_hi) = _system(args)
    if args.delta is not None and not rate_decide.accepts(system):
        raise ParameterError(f"--delta: the rate class takes at most {rate_decide.MAX_STATES} states, got {system.n}")
    if args.lower and rho_hi is None:
        raise ParameterError("--lower needs an upper end (--rho LO HI or --rho-hi HI)")
    if args.lower and (args.classes is not None or args.delta is not None):
        raise ParameterError("--lower searches the quadratic class only; drop --class / --delta")
    if args.out:
        check_output_file(Path(args.out), "--out", args.force)  # before any search: a bad --out costs nothing
    budget = Budget(args.budget, label="certify interval", report=True)
    frozen: FrozenInterval | interval_system.FamilyFrozen
    if isinstance(system, AffineSystem):
        frozen, described = interval_system.frozen(system, rho_lo), interval_system.system_json(system)
    else:
        frozen, described = frozen_interval(system), system.as_dict()
    out: dict = {"system": described, "rho_L": format_exact(rho_lo), "frozen_interval": frozen.to_json()}
    with budget.bounding():  # one budget for the whole command: every search, solve and witness proof reads it
        if args.lower and rho_hi is not None:  # rho_hi None was refused above
            part, found = _search_lower(system, rho_hi, args, budget)
        elif rho_hi is not None:
            part, found = _decide(system, rho_lo, rho_hi, args, budget)
        else:
            part, found = _search_upper(system, rho_lo, frozen, args, budget)
    out.update(part)
    out["stopped"] = budget.reason() if budget.spent_in else None
    _attach_certificate(out, found, args)
    if args.json:
        print(json.dumps(out, indent=2))
    else:
        _print_text(out, args.exact)
    return int(Verdict(out["verdict"]).exit_code)


def _attach_certificate(out: dict, found, args) -> None:
    cert = getattr(found, "certificate", None)
    check = getattr(found, "verification", None)
    if cert is not None and check is not None and check.valid is True:
        out.update(certificate=cert.to_json(), certificate_sha256=cert.sha256(), verification=check.to_json())
        if args.out:
            cert.dump(args.out, force=args.force, flag="--out")
            out["certificate_file"] = args.out
    else:
        out.setdefault("certificate", None)
        if args.out:
            log(f"certify interval: no exactly verified certificate, so {args.out} was not written")


def _num(text: str | None, exact: bool, certified_end: bool) -> str:
    """A people-facing number: certified ends rounded down, refuted-from ends rounded up (exact with --exact)."""
    if text is None:
        return "none"
    if exact or text == "oo" or not _is_rational(text):
        return text
    x = Fraction(text)
    return format_lower_bound(x, 8) if certified_end else format_upper_bound(x, 8)


def _piece_end(text: str, exact: bool) -> str:
    """An end of a frozen-stable piece: exact decimal text when it is rational (1009/10 -> 100.9), else as derived."""
    return text if exact or not _is_rational(text) else decimal_text(Fraction(text))


def _is_rational(text: str) -> bool:
    try:
        Fraction(text)
    except (ValueError, ZeroDivisionError):
        return False
    return True


def _print_text(out: dict, exact: bool) -> None:
    fi, s = out["frozen_interval"], out["system"]
    if "A0" in s:
        print(interval_system.system_line(s))
    else:
        shown = {k: (s[k] if exact else decimal_text(Fraction(s[k]))) for k in ("k1", "k2", "Tc")}
        print(f"system           k1={shown['k1']} k2={shown['k2']} Tc={shown['Tc']}")
    lower_mode = out.get("mode") == "lower"
    print(f"rho_L            {_num(out['rho_L'], exact, not lower_mode) if out.get('rho_L') else 'none certified'}")
    print(f"rho_U            {_num(out.get('rho_U'), exact, True) if out.get('rho_U') else 'none certified'}")
    if out.get("bracket"):
        print(
            f"bracket          certified {_num(out['bracket'][0], exact, True)}, failed {_num(out['bracket'][1], exact, False)}"
        )
    print(f"verdict          {out['verdict']}" + (f" ({out['reason']})" if out.get("reason") else ""))
    if out.get("assumes"):
        print(f"assumes          {out['assumes']['statement']} (rate class; not arbitrary switching)")
    if out.get("stopped"):
        print(f"stopped          {out['stopped']}")
    if out.get("domain_note"):
        print(f"domain           {out['domain_note']}")
    if out.get("certificate"):
        v = out["verification"]
        where = f", written to {out['certificate_file']}" if out.get("certificate_file") else " (use --out to save it)"
        print(f"certificate      sha256 {out['certificate_sha256'][:16]}, exactly verified{where}")
        if "decrease_margin_lower" in v:  # a rate-bounded certificate P(rho)
            print(
                f"                 P(rho) on {v.get('pieces', '?')} pieces: lambda_min(P) > "
                f"{_num(v['lambda_min_P_lower'], exact, True)}, decrease margin > {_num(v['decrease_margin_lower'], exact, True)}"
            )
        elif "lambda_min_P_lower" in v:  # a quadratic certificate (lmi)
            print(
                f"                 lambda_min(P) > {_num(v['lambda_min_P_lower'], exact, True)}, endpoint margins > "
                f"{_num(v['endpoint_margin_lower'][0], exact, True)}, {_num(v['endpoint_margin_lower'][1], exact, True)}"
            )
        else:  # a polynomial (SOS) certificate: V = z^T Q z, decrease Gram matrices S_i
            margins = ", ".join(_num(m, exact, True) for m in v.get("margin_lower") or ())
            print(
                f"                 degree {v['degree']}: lambda_min(Q) > {_num(v['lambda_min_Q_lower'], exact, True)}, "
                f"Gram margins > {margins}; covers the interval by the vertex JSR argument"
            )
    else:
        print("certificate      none")
    pieces = " U ".join(f"({_piece_end(a, exact)}, {_piece_end(b, exact)})" for a, b in fi["pieces"]) or "empty"
    if "A0" in s and not exact:  # a family's ends are algebraic roots: people read them as decimals (exact: --exact)
        pieces = interval_system.pieces_line(fi) or pieces
    approx = f"; ~{fi['upper_float']:.10g}" if fi["upper_float"] is not None else ""
    test = f"A(rho) Schur, {fi['method']}" if "A0" in s else "A_d(rho) Schur, Jury conditions"
    print(f"frozen_interval  {pieces}  ({test}{approx})")
    _print_refutation(out, exact)
    _print_ranges(out, exact)


def _print_refutation(out: dict, exact: bool) -> None:
    ref = out.get("refutation")
    if ref is None:
        print("refutation       none found")
    elif ref.get("kind") == "frozen":
        matrix = "A" if "A0" in out["system"] else "A_d"
        print(f"refutation       {matrix}({_num(ref['rho'], exact, False)}) is not Schur stable (frozen)")
    else:
        w = ref if "blocks" in ref else ref["witness"]
        seq = " ".join(f"A({_num(r, exact, False)})^{n}" for r, n in reversed(w["blocks"]))
        at = (
            f"rho_L = {_num(w['rho'][0], exact, True)}"
            if out.get("mode") == "lower"
            else f"rho_U = {_num(ref.get('rho_U', w['rho'][1]), exact, False)}"
        )
        print(
            f"refutation       from {at}: {seq} has spectral radius {w['spectral_radius']:.10g} > 1 "
            f"(proved >= {_num(w['proved_radius_at_least'], exact, True)})"
        )


def _print_ranges(out: dict, exact: bool) -> None:
    if out.get("ranges_rho_L"):
        r = out["ranges_rho_L"]
        unknown = (
            f"({_num(r['unknown'][0], exact, False)}, {_num(r['unknown'][1], exact, True)})" if r["unknown"] else "none"
        )
        refuted = _num(r["refuted_up_to"], exact, True) if r["refuted_up_to"] else "nothing found"
        print(
            f"ranges (rho_L)   certified from {_num(r['certified_from'], exact, False)}; unknown {unknown}; refuted up to {refuted}"
        )
    if out.get("ranges"):
        r = out["ranges"]
        cert = (
            f"[{_num(r['certified'][0], exact, False)}, {_num(r['certified'][1], exact, True)}]"
            if r["certified"]
            else "none"
        )
        width = (
            f" ({r['unknown_percent']:.2f}% of the refuted-from end)" if r.get("unknown_percent") is not None else ""
        )
        print(
            f"ranges (rho_U)   certified {cert}; unknown ({_num(r['unknown'][0], exact, True)}, "
            f"{_num(r['unknown'][1], exact, False)}){width}; refuted from {_num(r['refuted_from'], exact, False)}"
        )
    if out.get("mode") == "decide" and len(out.get("classes") or ()) > 1:
        print("classes          " + ", ".join(f"{row['class']} {row['verdict']}" for row in out["classes"]))
    elif out.get("mode") == "search":
        print("classes          class       certified up to   unknown   seconds")
        for row in out.get("classes") or ():
            up = _num(row.get("certified_up_to"), exact, True) if row.get("certified_up_to") else "none"
            width = f"{row['unknown_percent']:.2f}%" if row.get("unknown_percent") is not None else "-"
            assumes = (
                f"   under |rho_(k+1) - rho_k| <= {decimal_text(Fraction(row['assumes']['rate_bound']))}"
                if row.get("assumes")
                else ""
            )
            print(f"                 {row['class']:<11} {up:<17} {width:<9} {row.get('seconds', 0):.2f}{assumes}")
