"""The deployed loop's regional certificate on a convex invariant set, for a clip whose box has no quadratic one.

The ellipsoid E of :mod:`certify.engine.region` needs a common quadratic Lyapunov function on the clip's rho box;
the paper's clip (0.5, 12) puts rho in [0.05, 10.8], where the quadratic class stops at 0.563.  The unit ball
B = {V <= 1} of an sos-convex norm (``certify.convex-region/1``, :mod:`certify.engine.convex.region_check`) is
invariant for every rho of the box, so it carries the same claims as E: no saturation on B (cornerbound), the
reference step (reststep), the regime jump, d- and a-steps (jumpdir), and the dwell time (dwell) for full-range
d-changes.  This module solves it for the given clip (:func:`solve`), re-checks it exactly (only the check makes it
valid), and words each claim from the certificate's fields (:func:`statements`); :mod:`certify.deployed_loop`
calls it, ``certify region`` and the audit print it.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, cast

from certify.display import Displayed
from certify.engine.convex.region_certificate import SCHEMA, ConvexRegionCertificate
from certify.engine.convex.region_solve import ConvexRegionResult, solve_convex_region
from certify.engine.region.certificate import dwell_statement
from certify.engine.region.domain import Domain
from certify.engine.system import SampledSystem
from certify.numbers import format_exact, format_lower_bound, format_upper_bound, short_text
from certify.sim import falsify as falsify_mod

#: the degree of the deployed loop's convex norm: the lowest that certifies the paper's clip box (degree 4 stops
#: at rho_U = 3.52 from 0.05, docs/convex.md)
DEGREE = 6
#: the multiple of every bound at which the falsification must saturate (evidence that the bounds are not vacuous)
BREAK_FACTOR = 3.0
#: the objective of the regional SDP: the admissible reference step (one SDP; ``balanced`` adds two own-optimum
#: solves and ends 0.1% lower in step and jump on the paper's clip, 3.0-3.7 s against 0.8-1.1 s, docs/convex.md)
OBJECTIVE = "reference_step"


@dataclass(frozen=True, repr=False)
class ConvexRegion(Displayed):
    """The solve on the given clip and its exact check (``valid`` only from :func:`region_check.check`)."""

    result: ConvexRegionResult

    @property
    def certificate(self) -> ConvexRegionCertificate | None:
        return self.result.certificate if self.valid else None

    @property
    def valid(self) -> bool:
        return self.result.valid  # the check solve_convex_region ran: region_check.check, exact

    @property
    def dwell_proved(self) -> bool:
        cert = self.certificate
        return cert is not None and cert.claims.dwell is not None

    def to_json(self) -> dict:
        r, cert = self.result, self.certificate
        claims = None if cert is None else cert.claims.core()
        return {
            "schema": None if cert is None else SCHEMA,
            "valid": self.valid,
            "degree": r.degree,
            "objective": r.objective,
            "contraction_c": r.contraction,
            "status": r.status,
            "seconds": round(r.seconds, 3),
            "reference_step": None if claims is None else claims["reference_step"],
            "jumps": None if claims is None else {k: claims[k] for k in ("regime_jump", "d_step", "a_step")},
            "dwell": None if claims is None else claims["dwell"],
            "certificate": None if cert is None else cert.to_json(),
        }


def solve(system: SampledSystem, domain: Domain, degree: int = DEGREE, objective: str = OBJECTIVE) -> ConvexRegion:
    """The convex regional certificate on ``domain`` (its clip's rho box), solved and checked exactly."""
    return ConvexRegion(solve_convex_region(system, domain, degree=degree, objective=objective))


@dataclass(frozen=True, repr=False)
class ConvexEvidence(Displayed):
    """Falsification in simulation of the convex region's claims: evidence, never proof.  ``near`` at 0.99 of every
    bound (with the conservatism ratios), ``far`` at :data:`BREAK_FACTOR` times them (which should saturate)."""

    near: falsify_mod.FalsificationSummary
    far: falsify_mod.FalsificationSummary
    greedy: bool

    def to_json(self) -> dict:
        return {
            "greedy": self.greedy,
            "near": self.near.to_json(),
            "far": {"factor": BREAK_FACTOR, **self.far.to_json()},
        }

    def sentence(self) -> str:
        near, far = self.near, self.far
        adversaries = "open-loop and greedy alphahat adversaries" if self.greedy else "open-loop alphahat adversaries"
        ratios = ", ".join(f"{c.claim} {c.ratio:.3g}" for c in near.conservatism if c.ratio is not None)
        return (
            f"Falsification of the convex region (B): {len(near.trials)} trials at 0.99 of the bounds against "
            f"{adversaries}, {len(near.broken)} saturated or diverged"
            + (" -- A PROOF BUG: investigate" if near.broken else "")
            + f"; at {BREAK_FACTOR:g} times the bounds {len(far.broken)} of {len(far.trials)} saturate"
            + (f"; smallest saturating size / proved bound: {ratios}." if ratios else ".")
        )


def falsify(region: ConvexRegion, greedy: bool = False) -> ConvexEvidence | None:
    """Try to break every claim of a valid convex region in simulation (:func:`certify.sim.falsify.falsify`).

    ``greedy`` adds the greedy-u and greedy-V adversaries, compiled into the simulator's loop with the certificate's
    polynomial V (measured on the paper's clip: 0.48 s with them, 0.48 s without; when greedy-V called the
    certificate's V from Python at every sample it took 9-10 s).
    """
    if region.certificate is None:
        return None
    # falsify takes a convex regional certificate too (greedy-V reads the certificate's own V, float_lyapunov)
    cert = cast(Any, region.certificate)
    near = falsify_mod.falsify(cert, greedy=greedy)
    far = falsify_mod.falsify(cert, factor=BREAK_FACTOR, greedy=False, ratios=False)
    return ConvexEvidence(near, far, greedy)


def statements(region: ConvexRegion) -> tuple[list[str], list[str]]:
    """(proved, not proved) sentences of the convex region; every number read from the certificate's claims, sizes
    rounded down and bounds up (``tests/test_printed_claims.py`` re-derives each from the certificate)."""
    cert = region.certificate
    if cert is None:
        return [], [f"No saturation on a convex invariant set of the given clip: {region.result.status}."]
    cl, dom, Tc = cert.claims, cert.domain, cert.system.Tc
    low, up, f = (lambda x: format_lower_bound(x, 6)), (lambda x: format_upper_bound(x, 6)), short_text
    lo, hi = dom.rho_box
    proved = [
        f"With clip ({f(dom.clip[0])}, {f(dom.clip[1])}): every trajectory starting in B = {{N(xi) <= 1}}, the unit "
        f"ball of a degree-{cert.norm.degree} sos-convex norm contracting at every rho in [{f(lo)}, {f(hi)}], stays "
        "in B and never saturates, for any alphahat sequence in the clip and a, d constant (convex regional "
        "certificate, exact).",
        f"At rest, into B: reference steps |Delta r| <= {low(cl.reference_step)}, regime changes |Delta w| <= "
        f"{low(cl.regime_jump)} along h = [-Tc, 1, 1], d-steps |Delta d| <= {low(cl.d_step)}"
        + ("" if cl.a_step is None else f", a-steps |Delta a| <= {low(cl.a_step)} at the worst rest x2")
        + " never saturate.",
        f"On B: |x2| <= {up(cl.x2_bound)}, |e| <= {up(cl.error_bound)}, |u| <= {up(cl.action_bound)}.",
    ]
    not_proved = []
    if cl.dwell is not None:
        d = cl.dwell
        proved.append(dwell_statement(d.samples, d.jump_mass, d.gain_mass, cl.x2_bound, Tc, "B"))
    else:
        not_proved.append("Regime changes on B: no dwell time keeps xi in B for the declared jump budget.")
    return proved, not_proved


def summary(region: ConvexRegion) -> str:
    """One line for a verdict: the kind and the claims (decimals on their safe side)."""
    cert = region.certificate
    if cert is None:
        return f"no convex regional certificate ({region.result.status})"
    cl = cert.claims
    dwell = (
        ""
        if cl.dwell is None
        else f", N* = {cl.dwell.samples} samples ({format_exact(cl.dwell.samples * cert.system.Tc)} s)"
    )
    return (
        f"convex regional certificate (degree {cert.norm.degree}): steps <= {format_lower_bound(cl.reference_step, 6)}, "
        f"jumps <= {format_lower_bound(cl.regime_jump, 6)}"
        + ("" if cl.a_step is None else f", a-steps <= {format_lower_bound(cl.a_step, 6)}")
        + dwell
    )


__all__ = [
    "DEGREE",
    "OBJECTIVE",
    "BREAK_FACTOR",
    "ConvexRegion",
    "ConvexEvidence",
    "solve",
    "falsify",
    "statements",
    "summary",
]
