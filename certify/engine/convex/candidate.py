"""From a solver's sos-convex candidate to an exact :class:`ConvexCertificate` (rounding and projection).

One attempt on the vertices A(lo), A(hi) of an :class:`certify.engine.affine.AffineSystem`:

1. coordinates y = T x, T = R S: S the system's solver coordinates (the eta = [e, w, w - w_prev] of
   (lmi) for the paper loop, I otherwise), R the dyadic balancing of the max-margin quadratic
   candidate on the largest sub-interval [lo, lo + 0.8^k (hi - lo)] where it has a positive margin
   (as :func:`certify.engine.sos.search.interval_balancing` does for the polynomial class);
2. the sos-convex candidate on A~_i = T A_i T^{-1} (:func:`certify.engine.convex.solve.solve_norm`);
3. Q rounded to ROUND_DIGITS significant digits (exactly symmetric), V = z^T Q z exactly; each S_i and
   the Hessian Gram H rounded and projected onto their exact identities (Peyrl-Parrilo,
   :func:`certify.engine.sos.gram.project_gram`).

The result is a candidate certificate; nothing here says it is valid.
"""

from __future__ import annotations

import functools
from collections.abc import Sequence
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

import numpy as np

from certify.engine.affine import AffineSystem
from certify.engine.bisection import round_digits
from certify.engine.certificate import rationalize_symmetric
from certify.engine.convex.certificate import ConvexCertificate
from certify.engine.convex.hessian import hessian_form
from certify.engine.convex.solve import NormCandidate, solve_norm
from certify.engine.linalg import ExactMatrix, matmul
from certify.engine.sos.coordinates import dyadic_balancing, identity, inverse, transform
from certify.engine.sos.gram import decrease_form, project_gram
from certify.engine.sos.polynomial import gram_form
from certify.engine.sos.solve import solve_sos
from certify.errors import CertificateFormatError
from certify.tolerances import RHO_DIGITS, ROUND_DIGITS

#: the balancing's quadratic comes from [lo, lo + BALANCING_SHRINK^k (hi - lo)], the first k with a positive margin
BALANCING_SHRINK = Fraction(4, 5)


@dataclass(frozen=True)
class NormAttempt:
    """One attempt: the exact candidate certificate (None if the solver gave no positive margin or the rounded
    file is not valid data), the solver's candidate and the coordinates used."""

    certificate: ConvexCertificate | None
    candidate: NormCandidate
    coordinates: ExactMatrix
    reason: str = ""


@functools.lru_cache(maxsize=64)
def norm_coordinates(system: AffineSystem, lo: Fraction, hi: Fraction, tries: int = 12) -> ExactMatrix:
    """T = R S (module docstring, step 1); exact and invertible (R is dyadic upper-triangular)."""
    S, S_inverse, _ = system.solver_coordinates
    h, last = hi, None
    for _ in range(tries):
        vertices = [transform(S, S_inverse, system.A_exact(r)) for r in (lo, h)]
        quadratic = solve_sos(vertices, 2, scale=system.scale)
        last = quadratic if quadratic.Q is not None else last
        if quadratic.ok:
            break
        h = round_digits(float(lo + (h - lo) * BALANCING_SHRINK), RHO_DIGITS)
        if not h > lo:
            break
    R = identity(system.n) if last is None or last.Q is None else dyadic_balancing(last.Q)  # last: a Q
    return matmul(R, S)


def solved_S(candidate: NormCandidate) -> tuple[np.ndarray, ...]:
    """The decrease Grams S_i of a candidate the solver returned (only those are rounded)."""
    if candidate.S is None:
        raise AssertionError("only a solved candidate is rounded")
    return candidate.S


def round_norm(candidate: NormCandidate, transformed: Sequence[ExactMatrix]) -> tuple[Any, ...]:
    """Exact (Q, H, S_i): Q rounded; H and each S_i rounded and projected onto their exact identities."""
    Q = rationalize_symmetric(candidate.Q, ROUND_DIGITS)
    V = gram_form(Q, candidate.basis)
    n = len(transformed[0])
    H = project_gram(rationalize_symmetric(candidate.G, ROUND_DIGITS), candidate.hessian_basis, hessian_form(V, n))
    S = tuple(
        project_gram(
            rationalize_symmetric(G, ROUND_DIGITS),
            candidate.basis,
            decrease_form(V, A, candidate.decay, candidate.scale),
        )
        for G, A in zip(solved_S(candidate), transformed)
    )
    return Q, H, S


def _meta(candidate: NormCandidate) -> dict[str, Any]:
    import clarabel  # deferred on purpose: versions go into the certificate's meta
    import cvxpy

    return {
        "generator": "certify.convex",
        "solver": "CLARABEL",
        "status": candidate.status,
        "scaled_margin": candidate.margin,
        "seconds": candidate.seconds,
        "coordinates": "V is a form in y = coordinates x, x the state of the family",
        "tolerances": {"ROUND_DIGITS": ROUND_DIGITS},
        "versions": {"cvxpy": cvxpy.__version__, "clarabel": getattr(clarabel, "__version__", "?")},
    }


def norm_attempt(system: AffineSystem, lo: Fraction, hi: Fraction, degree: int) -> NormAttempt:
    """Solve, round and project one degree-``degree`` sos-convex candidate for the vertices A(lo), A(hi)."""
    T = norm_coordinates(system, lo, hi)
    T_inverse = inverse(T)
    if T_inverse is None:  # never: norm_coordinates returns an invertible T
        raise ArithmeticError("the norm coordinates are singular")
    transformed = [transform(T, T_inverse, system.A_exact(r)) for r in (lo, hi)]
    candidate = solve_norm(transformed, degree, scale=system.scale)
    if not candidate.ok:
        return NormAttempt(None, candidate, T, f"solver margin {candidate.margin:.3g} ({candidate.status})")
    Q, H, S = round_norm(candidate, transformed)
    try:
        cert = ConvexCertificate(
            degree=degree,
            coordinates=T,
            Q=Q,
            H=H,
            S=S,
            family=(system.A0, system.A1),
            rho=(lo, hi),
            scale=system.scale,
            meta=_meta(candidate),
        )
    except CertificateFormatError as exc:  # e.g. an exact number beyond the file's size cap
        return NormAttempt(None, candidate, T, f"the rounded candidate is not a valid file: {exc}")
    return NormAttempt(cert, candidate, T)


__all__ = ["BALANCING_SHRINK", "NormAttempt", "norm_coordinates", "round_norm", "norm_attempt"]
