"""``certify region [CONFIG.toml] [--clip LO HI] [--a LO HI] [--region-clip LO HI] [--json] [--out DIR]``.

The deployed loop on the config's declared domain ([plant], [student] clip, [actuator] u_max),
each of Theorem 1's three assumptions proved or refuted (:func:`certify.application.deployed_loop.deployed_loop`):
the rho box of the clip and whether it is certified, the recommended clip, the regional
certificate (admissible reference step, regime jumps, initial set; on the unit ball of a convex norm
when the clip's box has no quadratic certificate), the dwell time, which
scenarios of Section 7 lie inside the theorem, and the falsification in simulation with its
conservatism ratios.  Exit 0 when all three assumptions are proved for the given clip, 1 when the
box is refuted, 3 otherwise, 2 on bad input.
"""

from __future__ import annotations

import json
from fractions import Fraction
from pathlib import Path

from certify import deployed_convex
from certify.application.audit_config import PlantDomain, StudentConfig, load_audit_config
from certify.application.deployed_loop import DeployedLoopResult, deployed_loop
from certify.atomic import atomic_dir, check_output_dir
from certify.cli.arguments import add_force
from certify.console import log
from certify.engine import classes
from certify.engine.region.domain import check_rho_box, clip_range, gain_range
from certify.engine.region.tradeoff import tradeoff_figure
from certify.errors import ParameterError
from certify.numbers import format_exact, parameter, short_text
from certify.verdict import Verdict

NAME = "region"
COMMAND = "certify region"  #: named in the marker of its output folder
HELP = "the deployed loop: rho coverage by the clip, no-saturation region, dwell time (proved on the declared domain)"
DESCRIPTION = (
    __doc__.split("\n\n", 1)[1].strip().replace(" (:func:`certify.application.deployed_loop.deployed_loop`)", "")
)


def add_arguments(parser) -> None:
    parser.add_argument(
        "config",
        nargs="?",
        help="audit TOML with [plant], [student] clip, [actuator] u_max (default: the embedded audits/paper.toml)",
    )
    parser.add_argument(
        "--clip", nargs=2, metavar=("LO", "HI"), help="output clip (alpha_L, alpha_U) [-] (overrides student.clip)"
    )
    parser.add_argument(
        "--a", nargs=2, metavar=("LO", "HI"), help="plant-gain range [a_min, a_max] [-] (overrides plant.a_range)"
    )
    parser.add_argument(
        "--region-clip",
        nargs=2,
        metavar=("LO", "HI"),
        help="clip of the ellipsoid's regional analysis (default: the given clip if its box has a quadratic "
        "certificate, else the recommended clip, beside the convex region of the given clip)",
    )
    parser.add_argument(
        "--fast", action="store_true", help="skip the falsification in simulation and the trade-off curve"
    )
    parser.add_argument("--json", action="store_true", help="print one JSON document on stdout")
    parser.add_argument(
        "--out",
        metavar="DIR",
        help="write region.json (the ellipsoid's regional certificate), convex_region.json (the convex one), "
        "deployed_loop.json and the trade-off figure to DIR (atomically)",
    )
    add_force(parser)


def _pair(values, check, flag: str) -> tuple[Fraction, Fraction]:
    exact = [parameter(v, f"{flag} {end}") for v, end in zip(values, ("LO", "HI"))]
    return check(exact, flag)


def _domain(args):
    config = load_audit_config(args.config)
    plant = config.plant
    if args.a is not None:
        a = _pair(args.a, gain_range, "--a")
        plant = (
            PlantDomain(a, plant.d_range, plant.a_rate, plant.d_rate)
            if plant
            else PlantDomain(a, (Fraction(0), Fraction(0)))
        )
    student = config.student if args.clip is None else StudentConfig(clip=_pair(args.clip, clip_range, "--clip"))
    if plant is None or student.clip is None or config.u_max is None:
        raise ParameterError(
            f"{config.source} declares no deployed loop: give [plant] a_range and d_range, "
            "[student] clip and [actuator] u_max (or --a and --clip)"
        )
    names = ("--a" if args.a is not None else "plant.a_range", "--clip" if args.clip is not None else "student.clip")
    check_rho_box(plant.a_range, student.clip, " x ".join(names))  # before any work: the box must be searchable
    return config, plant, student.clip


def run(args) -> int:
    config, plant, clip = _domain(args)
    region_clip = None if args.region_clip is None else _pair(args.region_clip, clip_range, "--region-clip")
    if region_clip is not None:
        check_rho_box(plant.a_range, region_clip, "--region-clip")
    if args.out:
        check_output_dir(Path(args.out), "--out", COMMAND, args.force)  # before any work
    s = short_text
    log(
        f"certify region: {config.values_text()}; a in [{s(plant.a_range[0])}, {s(plant.a_range[1])}], "
        f"clip ({s(clip[0])}, {s(clip[1])})"
    )
    r = config.residuals
    result = deployed_loop(
        config.system,
        plant.a_range,
        plant.d_range,
        config.u_max,
        clip,
        (plant.d_rate, plant.a_rate),
        None if r is None else (r.nu_bar, r.eps_u_bar),
        box_certifier=classes.certifier(refute=True),
        region_clip=region_clip,
        falsify=not args.fast,
        tradeoff_points=0 if args.fast else 6,
    )
    doc = region_document(result)
    if args.out:
        _write(result, doc, Path(args.out), float(config.system.Tc), args.force)
    if args.json:
        print(json.dumps(doc, indent=2))
    else:
        _print(result, doc)
    return int(Verdict(doc["verdict"]).exit_code)


def _verdict(result: DeployedLoopResult) -> tuple[Verdict, str]:
    given = result.analysed_clip is not None and tuple(result.analysed_clip) == tuple(result.domain.clip)
    if result.box.result.verdict is Verdict.REFUTED:
        return Verdict.REFUTED, "the rho box of the clip is refuted: some rho sequence in it diverges"
    convex = result.convex
    if convex is not None and convex.dwell_proved:  # its norm certifies the box too (contraction at every rho)
        return Verdict.CERTIFIED, (
            "rho coverage, no saturation from B (the unit ball of a convex norm) and the dwell time are proved for "
            "the given clip"
        )
    if not result.box.certified:
        return Verdict.INCONCLUSIVE, "the rho box of the clip is not certified"
    if result.certificate is None or not given:
        why = result.analysed_reason if convex is None else deployed_convex.summary(convex)
        return Verdict.INCONCLUSIVE, f"no regional certificate for the given clip ({why})"
    if result.dwell is None or result.dwell.samples is None:
        return Verdict.INCONCLUSIVE, "no dwell time for the declared regime changes"
    return Verdict.CERTIFIED, "rho coverage, no saturation from E and the dwell time are proved for the given clip"


def region_document(result: DeployedLoopResult) -> dict:
    """The ``--json`` document: rho_box, clip, recommended_clip, reference_step, jumps, dwell, conservatism, verdict,
    certificate (exact values as rational strings), plus the whole analysis under ``deployed_loop``."""
    full = result.to_json()
    cert = result.certificate
    verdict, reason = _verdict(result)
    claims = full["region_certificate"]["claims"] if cert is not None else None
    falsification = full["falsification"]
    return {
        "verdict": verdict.value,
        "reason": reason,
        "rho_box": full["rho_box"],
        "clip": [format_exact(x) for x in result.domain.clip],
        "recommended_clip": full["recommended_clip"],
        "analysed_clip": full["analysed_clip"],
        "reference_step": None if claims is None else claims["reference_step"],
        "jumps": None if claims is None else {k: claims.get(k) for k in ("regime_jump", "d_step", "a_step")},
        "dwell": full["dwell"],
        "conservatism": None if falsification is None else falsification["conservatism"],
        "certificate": full["region_certificate"],
        "certificate_reason": None if cert is not None else result.analysed_reason,
        "convex_region": full["convex_region"],
        # the kind the verdict's claims (2) and (3) rest on: reference_step, jumps and dwell above are the
        # ellipsoid's (of analysed_clip); a convex region's are under convex_region
        "regional_kind": _regional_kind(result),
        "proved": full["proved"],
        "not_proved": full["not_proved"],
        "evidence": full["evidence"],
        "deployed_loop": full,
    }


def _regional_kind(result: DeployedLoopResult) -> str | None:
    if result.convex is not None and result.convex.dwell_proved:
        return "certify.convex-region/1"
    given = result.analysed_clip is not None and tuple(result.analysed_clip) == tuple(result.domain.clip)
    return "certify.region/1" if given and result.certificate is not None else None


def _write(result: DeployedLoopResult, doc: dict, out: Path, Tc: float, force: bool) -> None:
    with atomic_dir(out, command=COMMAND, force=force) as tmp:
        (tmp / "deployed_loop.json").write_text(json.dumps(doc, indent=2) + "\n", encoding="utf-8")
        if result.certificate is not None:
            result.certificate.dump(tmp / "region.json")
        if result.convex_certificate is not None:
            result.convex_certificate.dump(tmp / "convex_region.json")
        if result.tradeoff:
            tradeoff_figure(result.tradeoff, tmp / "deployed_tradeoff.png", Tc=Tc)
    log(f"certify region: written to {out}")


def _print(result: DeployedLoopResult, doc: dict) -> None:
    print(f"verdict   {doc['verdict']}: {doc['reason']}")
    for title, lines in (("proved", result.proved), ("not proved", result.not_proved), ("evidence", result.evidence)):
        for line in lines:
            print(f"{title:<9} {line}")
    if doc["conservatism"]:
        ratios = ", ".join(f"{c['claim']} {c['ratio']:.3g}" for c in doc["conservatism"] if c.get("ratio") is not None)
        print(f"conservatism (smallest saturating size / proved bound): {ratios}")


__all__ = ["NAME", "HELP", "add_arguments", "run", "region_document"]
