"""``certify interval``: how far the endpoint certificate class of Theorem 1 goes.

For rho_L fixed: the largest exactly certified rho_U (bisection, bracket), the
frozen-rho Schur interval (Jury, closed form) and the smallest rho_U at which an
explicit switching witness (spectral radius > 1, proved) was found, i.e. the
certified / unknown / refuted ranges side by side.  With ``--rho-hi`` it decides
the single interval [rho_L, rho_U] instead.

Exit 0 certified, 1 refuted, 2 bad input, 3 inconclusive.
"""
from __future__ import annotations

import json

from certify.console import log
from certify.engine.certificate import check_size
from certify.engine.decide import certify_interval
from certify.engine.frozen import frozen_interval, frozen_schur_exact
from certify.engine.interval import max_upper, min_lower
from certify.engine.switching import refutation_threshold, refutation_threshold_lower, refute_switching
from certify.engine.system import PAPER_GAINS, SampledSystem
from certify.errors import ExitCode, ParameterError
from certify.numbers import format_exact, positive
from certify.numbers import interval as exact_interval

NAME = "interval"
HELP = "maximal certifiable rho interval, frozen-rho limit and switching refutation"


def add_arguments(parser) -> None:
    parser.add_argument("--k1", default=PAPER_GAINS["k1"], help=f"outer gain k1 [1/s] (default {PAPER_GAINS['k1']})")
    parser.add_argument("--k2", default=PAPER_GAINS["k2"], help=f"inner gain k2 [1/s] (default {PAPER_GAINS['k2']})")
    parser.add_argument("--Tc", default=PAPER_GAINS["Tc"], help=f"sample period Tc [s] (default {PAPER_GAINS['Tc']})")
    parser.add_argument("--rho-lo", default="0.1", help="lower interval end rho_L (default 0.1)")
    parser.add_argument("--rho-hi", default=None, help="decide [rho_L, rho_U] for this rho_U instead of searching the largest one")
    parser.add_argument("--lower", action="store_true", help="with --rho-hi: search the smallest certified rho_L instead (the other direction)")
    parser.add_argument("--no-refute", action="store_true", help="skip the switching-refutation search")
    parser.add_argument("--out", default=None, metavar="CERT.json", help="write the exactly verified certificate here (atomic)")
    parser.add_argument("--json", action="store_true", help="print the result as JSON on stdout")


def _ranges(rho_lo, certified_hi, refuted_hi, frozen_upper):
    f = lambda x: None if x is None else format_exact(x)  # noqa: E731
    return {
        "certified": None if certified_hi is None else [f(rho_lo), f(certified_hi)],
        "unknown": [f(certified_hi) if certified_hi is not None else f(rho_lo), f(refuted_hi) if refuted_hi is not None else frozen_upper],
        "refuted_from": f(refuted_hi) if refuted_hi is not None else frozen_upper,
    }


def run(args) -> int:

    for flag, value in (("--k1", args.k1), ("--k2", args.k2), ("--Tc", args.Tc), ("--rho-lo", args.rho_lo), ("--rho-hi", args.rho_hi)):
        if value is not None:
            check_size(value, flag)  # "1e-999999" would build a million-digit integer and hang the exact arithmetic
    system = SampledSystem(args.k1, args.k2, args.Tc)
    rho_lo = positive(args.rho_lo, "--rho-lo")
    frozen = frozen_interval(system)
    out: dict = {"system": system.as_dict(), "rho_L": format_exact(rho_lo), "frozen_interval": frozen.to_json()}
    if args.lower:
        if args.rho_hi is None:
            raise ParameterError("--lower needs --rho-hi (the fixed upper end)")
        code, cert, check = _lower(system, positive(args.rho_hi, "--rho-hi"), args, out)
    elif args.rho_hi is not None:
        lo, hi = exact_interval(rho_lo, args.rho_hi, "rho")
        result = certify_interval(system, lo, hi)
        cert, check = result.certificate, result.verification
        out.update({"mode": "decide", "rho_U": format_exact(hi), "verdict": result.verdict, "reason": result.reason,
                    "refutation": result.refutation})
        if result.verdict != "certified" and not args.no_refute and result.verdict != "refuted":
            witness = refute_switching(system, lo, hi)
            if witness is not None:
                out.update({"verdict": "refuted", "refutation": {"kind": "switching", **witness.to_json()},
                            "reason": "an endpoint switching sequence has spectral radius > 1 (proved): no certificate can exist"})
        code = {"certified": ExitCode.CERTIFIED, "refuted": ExitCode.REFUTED, "inconclusive": ExitCode.INCONCLUSIVE}[out["verdict"]]
    else:
        if not frozen_schur_exact(system, rho_lo):
            out.update({"mode": "search", "rho_U": None, "verdict": "refuted", "bracket": None, "certificate": None,
                        "refutation": {"kind": "frozen", "rho": format_exact(rho_lo)}})
            cert = check = None
            code = ExitCode.REFUTED
        else:
            log(f"certify interval: bisection on rho_U for rho_L = {format_exact(rho_lo)} (frozen limit {frozen.upper})")
            search = max_upper(system, rho_lo)
            cert, check = search.certificate, search.verification
            refutation = None
            if not args.no_refute:
                log("certify interval: searching switching witnesses between the endpoints")
                start = search.rho_hi if search.rho_hi is not None else rho_lo
                refutation = refutation_threshold(system, rho_lo, start)
            out.update({
                "mode": "search",
                "rho_U": None if search.rho_hi is None else format_exact(search.rho_hi),
                "rho_U_float": None if search.rho_hi is None else float(search.rho_hi),
                "verdict": "certified" if search.certified else "inconclusive",
                "bracket": search.to_json()["bracket"],
                "iterations": search.iterations,
                "seconds": search.seconds,
                "refutation": None if refutation is None else {"kind": "switching", **refutation.to_json()},
                "ranges": _ranges(rho_lo, search.rho_hi, None if refutation is None else refutation.rho_hi, frozen.upper),
            })
            code = ExitCode.CERTIFIED if search.certified else ExitCode.INCONCLUSIVE
    if cert is not None and check is not None and check.valid:
        out["certificate"] = cert.to_json()
        out["certificate_sha256"] = cert.sha256()
        out["verification"] = check.to_json()
        if args.out:
            cert.dump(args.out)
            out["certificate_file"] = args.out
    else:
        out.setdefault("certificate", None)
        if args.out:
            log(f"certify interval: no exactly verified certificate, so {args.out} was not written")
    if args.json:
        print(json.dumps(out, indent=2))
    else:
        _print_text(out)
    return int(code)


def _lower(system, rho_hi, args, out):
    """Smallest certified rho_L for fixed rho_U, and the largest rho_L with a proved switching witness."""
    f = lambda x: None if x is None else format_exact(x)  # noqa: E731
    if not frozen_schur_exact(system, rho_hi):
        # A_d(rho_U) itself is not Schur (exact Jury test): no rho_L can be certified, and every interval is refuted
        out.update({"mode": "lower", "rho_L": None, "rho_U": format_exact(rho_hi), "verdict": "refuted", "bracket": None,
                    "refutation": {"kind": "frozen", "rho": format_exact(rho_hi)},
                    "ranges_rho_L": {"certified_from": None, "unknown": None, "refuted_up_to": format_exact(rho_hi)}})
        return ExitCode.REFUTED, None, None
    log(f"certify interval: bisection on rho_L for rho_U = {format_exact(rho_hi)}")
    search = min_lower(system, rho_hi)
    refutation = None
    if not args.no_refute and search.rho_lo is not None:
        log("certify interval: searching switching witnesses below rho_L* (long blocks: this can take a minute)")
        refutation = refutation_threshold_lower(system, rho_hi, search.rho_lo, search.rho_lo / 100, rel_width=1e-2)
    out.update({
        "mode": "lower",
        "rho_L": f(search.rho_lo),
        "rho_L_float": None if search.rho_lo is None else float(search.rho_lo),
        "rho_U": format_exact(rho_hi),
        "verdict": "certified" if search.certified else "inconclusive",
        "bracket": search.to_json()["bracket"],
        "iterations": search.iterations,
        "seconds": search.seconds,
        "refutation": None if refutation is None else {"kind": "switching", **refutation.to_json()},
        "ranges_rho_L": {
            "certified_from": f(search.rho_lo),
            "unknown": [f(refutation.rho_lo) if refutation else "0", f(search.rho_lo)],
            "refuted_up_to": f(refutation.rho_lo) if refutation else None,
        },
    })
    code = ExitCode.CERTIFIED if search.certified else ExitCode.INCONCLUSIVE
    return code, search.certificate, search.verification


def _print_text(out: dict) -> None:
    fi = out["frozen_interval"]
    print(f"system           k1={out['system']['k1']} k2={out['system']['k2']} Tc={out['system']['Tc']}")
    print(f"rho_L            {out['rho_L']}")
    rho_u = out.get("rho_U")
    rho_u_text = "none certified" if rho_u is None else f"{rho_u}" + (f" (~{out['rho_U_float']:.8g})" if out.get("rho_U_float") else "")
    print(f"rho_U            {rho_u_text}")
    if out.get("bracket"):
        print(f"bracket          certified {out['bracket'][0]}, failed {out['bracket'][1]}")
    print(f"verdict          {out['verdict']}" + (f" ({out['reason']})" if out.get("reason") else ""))
    if out.get("certificate"):
        v = out["verification"]
        where = f", written to {out['certificate_file']}" if out.get("certificate_file") else " (use --out to save it)"
        print(f"certificate      sha256 {out['certificate_sha256'][:16]}, exactly verified{where}")
        print(f"                 lambda_min(P) ~ {v['lambda_min_P']:.6g}, endpoint margins ~ {v['endpoint_margins'][0]:.6g}, {v['endpoint_margins'][1]:.6g}")
    else:
        print("certificate      none")
    pieces = " U ".join(f"({a}, {b})" for a, b in fi["pieces"]) or "empty"
    approx = f"; ~{fi['upper_float']:.10g}" if fi["upper_float"] is not None else ""
    print(f"frozen_interval  {pieces}  (A_d(rho) Schur, Jury conditions{approx})")
    ref = out.get("refutation")
    if ref is None:
        print("refutation       none found")
    elif ref.get("kind") == "frozen":
        print(f"refutation       A_d({ref['rho']}) is not Schur stable (frozen)")
    else:
        w = ref if "blocks" in ref else ref["witness"]
        seq = " ".join(f"A({r})^{n}" for r, n in reversed(w["blocks"]))
        at = f"rho_L = {w['rho'][0]}" if out.get("mode") == "lower" else f"rho_U = {ref.get('rho_U', w['rho'][1])}"
        print(f"refutation       from {at}: {seq} has spectral radius {w['spectral_radius']:.10g} > 1 (proved >= {w['proved_radius_at_least']})")
    if out.get("ranges_rho_L"):
        r = out["ranges_rho_L"]
        unknown = f"({r['unknown'][0]}, {r['unknown'][1]})" if r["unknown"] else "none"
        print(f"ranges (rho_L)   certified from {r['certified_from']}; unknown {unknown}; "
              f"refuted up to {r['refuted_up_to'] or 'nothing found'}")
    if out.get("ranges"):
        r = out["ranges"]
        cert = f"[{r['certified'][0]}, {r['certified'][1]}]" if r["certified"] else "none"
        print(f"ranges (rho_U)   certified {cert}; unknown ({r['unknown'][0]}, {r['unknown'][1]}); refuted from {r['refuted_from']}")
