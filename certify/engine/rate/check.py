"""The exact checker of a rate-bounded certificate: the only source of "valid" for ``certify.rate/1``.

For the system (the paper's k1, k2, Tc or an affine family A0 + rho A1), I = [rho_L, rho_U], the rate bound delta and P(rho) (affine or
piecewise affine, :mod:`certify.engine.rate.parametrisation`) it proves, in ``Fraction`` and
integer arithmetic only:

1. P_j > 0 at every grid point (exact LDL^T), hence P(rho) > 0 on I (P is affine on each cell);
2. M(rho) = P(rho) - A_d(rho)^T P(rho'(rho)) A_d(rho) > 0 on every piece of (ratewindow)
   (:func:`certify.engine.rate.pieces.decrease_pieces`), each by exact LDL^T at its ends and a
   root-free determinant inside (:mod:`certify.engine.rate.definite`, (ratepivots)).

By (ratewindow) 2. is the decrease condition of (ratedecrease) for every admissible pair
(rho, rho'), |rho' - rho| <= delta.  With the proved margin t (M >= t I on every piece) and
lambda_max(P(rho)) <= Lambda: V(xi_{k+1}, rho_{k+1}) <= (1 - t/Lambda) V(xi_k, rho_k) for every
rho sequence in I with |rho_{k+1} - rho_k| <= delta, i.e. uniform exponential stability.

No solver is imported here; float values only steer which margin to prove.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

from certify.engine.budget import checkpoint
from certify.engine.linalg import is_positive_definite, min_eig_lower_bound
from certify.engine.rate.certificate import RateCertificate
from certify.engine.rate.decrease import affine_dynamics, decrease_matrix
from certify.engine.rate.definite import proved_margin
from certify.engine.rate.parametrisation import Parametrisation
from certify.engine.rate.pieces import decrease_pieces
from certify.numbers import format_exact, format_lower_bound, format_optional


@dataclass(frozen=True)
class RateVerification:
    """The outcome of the exact check of a rate-bounded certificate.

    ``valid`` only if every P_j > 0 and every piece's M(rho) > 0 is proved exactly.  Proved bounds
    (exact rationals, None when not valid): ``lambda_min_P_lower`` < lambda_min(P(rho)) and
    ``lambda_max_P_upper`` > lambda_max(P(rho)) on I; ``decrease_margin_lower`` = t with
    P(rho) - A_d(rho)^T P(rho') A_d(rho) >= t I for every admissible pair (xi coordinates);
    ``scaled_margin_lower`` = t / Tc (the Tc-scaled margin, O(1) across Tc);
    ``gamma_squared_upper`` = 1 - t / lambda_max_P_upper (V decreases at least by this factor per step).
    """

    valid: bool
    reasons: tuple[str, ...]
    pieces: int
    lambda_min_P_lower: Fraction | None
    lambda_max_P_upper: Fraction | None
    decrease_margin_lower: Fraction | None
    scaled_margin_lower: Fraction | None
    gamma_squared_upper: Fraction | None
    sha256_matches: bool | None
    seconds: float

    def to_json(self) -> dict[str, Any]:
        f = format_optional
        return {
            "valid": self.valid,
            "reasons": list(self.reasons),
            "pieces": self.pieces,
            "lambda_min_P_lower": f(self.lambda_min_P_lower),
            "lambda_max_P_upper": f(self.lambda_max_P_upper),
            "decrease_margin_lower": f(self.decrease_margin_lower),
            "scaled_margin_lower": f(self.scaled_margin_lower),
            "gamma_squared_upper": f(self.gamma_squared_upper),
            "sha256_matches": self.sha256_matches,
            "seconds": self.seconds,
        }

    def __repr__(self) -> str:
        if not self.valid or self.scaled_margin_lower is None:  # valid: the margin is proved
            return f"<RateVerification INVALID: {'; '.join(self.reasons)}>"
        return (
            f"<RateVerification VALID: {self.pieces} pieces, Tc-scaled decrease margin >= "
            f"{format_lower_bound(self.scaled_margin_lower, 6)}>"
        )


def _vertex_bounds(param: Parametrisation, reasons: list[str]) -> tuple[Fraction | None, Fraction | None]:
    """(lower bound of lambda_min, upper bound of lambda_max) of P on I, or None where P_j > 0 fails."""
    lows, highs = [], []
    for g, V in zip(param.grid, param.vertices):
        if not is_positive_definite(V):
            reasons.append(
                f"P(rho) is not positive definite at the grid point rho = {format_exact(g)} (an LDL^T pivot is <= 0)"
            )
            continue
        lows.append(min_eig_lower_bound(V))
        highs.append(
            -min_eig_lower_bound(tuple(tuple(-x for x in row) for row in V))
        )  # lambda_max(V) < -lambda_min bound of -V
    if reasons:
        return None, None
    return min(lows), max(highs)


def check_parametrisation(
    system: Any,
    rho: tuple[Fraction, Fraction],
    delta: Fraction,
    param: Parametrisation,
    sha256_matches: bool | None = None,
) -> RateVerification:
    """The exact check of P(rho) on I = rho under |rho_{k+1} - rho_k| <= delta (pure Fractions, no solver)."""
    start = time.perf_counter()
    reasons: list[str] = []
    if param.interval != tuple(rho):
        reasons.append("the grid of P(rho) does not span the certified interval")
    low, high = _vertex_bounds(param, reasons)
    pieces = decrease_pieces(rho, delta, param.grid) if not reasons else ()
    dynamics = affine_dynamics(system)
    margin: Fraction | None = None
    for piece in pieces:
        checkpoint()  # a file may ask for thousands of pieces
        t = proved_margin(decrease_matrix(system, param, piece, dynamics), piece.lo, piece.hi)
        if t is None:
            reasons.append(
                f"the decrease condition is not proved for rho in [{format_exact(piece.lo)}, {format_exact(piece.hi)}] "
                f"({piece.family}: rho' = {piece.describe()})"
            )
            break  # one failed piece decides; the rest would only cost time
        margin = t if margin is None else min(margin, t)
    valid = not reasons
    scaled = margin / system.scale if valid and margin is not None else None
    gamma2 = 1 - margin / high if valid and margin is not None and high is not None else None
    return RateVerification(
        valid,
        tuple(reasons),
        len(pieces),
        low if valid else None,
        high if valid else None,
        margin if valid else None,
        scaled,
        gamma2,
        sha256_matches,
        time.perf_counter() - start,
    )


def check_rate_certificate(cert: RateCertificate) -> RateVerification:
    """Exact re-verification of a :class:`certify.engine.rate.certificate.RateCertificate` (no solver)."""
    return check_parametrisation(cert.system, cert.rho, cert.delta, cert.parametrisation, cert.sha256_matches)


__all__ = ["RateVerification", "check_parametrisation", "check_rate_certificate"]
