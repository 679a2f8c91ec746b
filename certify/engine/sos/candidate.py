"""From a solver's SOS candidate to an exact :class:`PolynomialCertificate` (rounding and projection).

:func:`sos_attempt` chains the steps of one attempt on vertex matrices A_i (in x):

1. coordinates y = R S x: S given (the integer matrix of (lmi) for the paper's
   system), R the dyadic balancing of a quadratic (degree-2) candidate on S A_i S^{-1}
   (:func:`certify.engine.sos.coordinates.dyadic_balancing`);
2. the degree-2d SOS candidate on A~_i = T A_i T^{-1} (:func:`certify.engine.sos.solve.solve_sos`);
3. Q rounded to ROUND_DIGITS significant digits (exactly symmetric), V = z^T Q z
   exactly, and each S_i rounded and projected onto the exact Gram matrices of
   (gamma^(2d) V - V(A~_i y)) / scale (:func:`certify.engine.sos.gram.project_gram`).

The result is a candidate certificate; nothing here says it is valid.
:func:`lifted_certificate` wraps an exactly verified quadratic certificate of
(lmi) as a degree-2d one (:mod:`certify.engine.sos.lift`).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

from certify.engine.certificate import Certificate, rationalize_symmetric
from certify.engine.linalg import ExactMatrix, congruence, matmul
from certify.engine.lmi import SCALING
from certify.engine.sos.certificate import PolynomialCertificate
from certify.engine.sos.coordinates import dyadic_balancing, exact_matrix, identity, inverse, transform
from certify.engine.sos.gram import decrease_form, project_gram
from certify.engine.sos.lift import lifted_grams
from certify.engine.sos.polynomial import gram_form, monomial_basis
from certify.engine.sos.solve import SosCandidate, solve_sos
from certify.engine.system import SampledSystem
from certify.errors import CertificateFormatError
from certify.numbers import parse_exact
from certify.tolerances import ROUND_DIGITS


@dataclass(frozen=True)
class SosAttempt:
    """One attempt: the exact candidate certificate (None if the solver gave no positive margin), the solver's
    candidate, and the balancing R used."""

    certificate: PolynomialCertificate | None
    candidate: SosCandidate
    balancing: ExactMatrix
    reason: str = ""


def paper_scaling() -> ExactMatrix:
    """S of (lmi): eta = S xi = [e_k, w_k, w_k - w_{k-1}] (integer, an involution)."""
    return exact_matrix(SCALING)


def system_scaling(system: Any) -> ExactMatrix:
    """S of the system's solver coordinates: the paper's (lmi) S, or a family's own (identity when none given)."""
    return paper_scaling() if isinstance(system, SampledSystem) else system.solver_coordinates[0]


def balancing_for(scaled: Sequence[ExactMatrix], gamma: Fraction, scale: Fraction) -> ExactMatrix:
    """Dyadic R from the degree-2 candidate on the matrices ``scaled`` (= S A_i S^{-1}); I if the solver fails."""
    quadratic = solve_sos(scaled, 2, gamma=gamma, scale=scale)
    if quadratic.Q is None:
        return identity(len(scaled[0]))
    return dyadic_balancing(quadratic.Q)


def round_candidate(
    candidate: SosCandidate, transformed: Sequence[ExactMatrix]
) -> tuple[ExactMatrix, tuple[ExactMatrix, ...]]:
    """Exact (Q, S_i): Q rounded, each S_i rounded and projected onto the exact decrease form of V = z^T Q z."""
    Q = rationalize_symmetric(candidate.Q, ROUND_DIGITS)
    V = gram_form(Q, candidate.basis)
    gamma_power = candidate.gamma**candidate.degree
    S = tuple(
        project_gram(
            rationalize_symmetric(G, ROUND_DIGITS), candidate.basis, decrease_form(V, A, gamma_power, candidate.scale)
        )
        for G, A in zip(_solved_S(candidate), transformed)
    )
    return Q, S


def _solved_S(candidate: SosCandidate) -> tuple[Any, ...]:
    """The decrease Grams S_i of a candidate the solver returned (only those are rounded)."""
    if candidate.S is None:
        raise AssertionError("only a solved candidate is rounded")
    return tuple(candidate.S)


def _inverse(T: ExactMatrix) -> ExactMatrix:
    """T^-1 of coordinates built invertible (a dyadic triangular balancing times the fixed scaling)."""
    T_inverse = inverse(T)
    if T_inverse is None:
        raise ArithmeticError("the SOS coordinates are singular")
    return T_inverse


def _meta(candidate: SosCandidate, source: str) -> dict[str, Any]:
    import clarabel  # deferred on purpose (like certify.engine.lmi): versions go into the certificate's meta
    import cvxpy

    return {
        "generator": "certify.sos",
        "source": source,
        "solver": "CLARABEL",
        "status": candidate.status,
        "attempt": candidate.attempt,  # 1-based: which of certify.engine.sos.solve.SOLVER_ATTEMPTS produced it
        "scaled_margin": candidate.margin,
        "seconds": candidate.seconds,
        "coordinates": "V is a form in y = balancing scaling x; x = xi = [e_k, w_k, w_{k-1}] of (augrec) for the system",
        "tolerances": {"ROUND_DIGITS": ROUND_DIGITS},
        "versions": {"cvxpy": cvxpy.__version__, "clarabel": getattr(clarabel, "__version__", "?")},
    }


def sos_attempt(
    vertices: Sequence[ExactMatrix],
    degree: int,
    *,
    scaling: ExactMatrix,
    gamma: Any = 1,
    scale: Any = 1,
    system: Any = None,
    rho: tuple[Fraction, Fraction] | None = None,
    balancing: ExactMatrix | None = None,
) -> SosAttempt:
    """Solve, round and project one degree-``degree`` candidate for ``vertices`` (exact matrices in x).

    With ``system`` and ``rho`` the certificate is a system certificate (its vertices are re-derived from them
    by the checker), otherwise it stores ``vertices`` as its matrices.
    """
    g, s = parse_exact(gamma, "gamma"), parse_exact(scale, "scale")
    S_inverse = _inverse(scaling)
    if balancing is None:
        balancing = balancing_for([transform(scaling, S_inverse, A) for A in vertices], g, s)
    T = matmul(balancing, scaling)
    transformed = [transform(T, _inverse(T), A) for A in vertices]
    candidate = solve_sos(transformed, degree, gamma=g, scale=s)
    if not candidate.ok:
        return SosAttempt(None, candidate, balancing, f"solver margin {candidate.margin:.3g} ({candidate.status})")
    Q, grams = round_candidate(candidate, transformed)
    try:
        cert = PolynomialCertificate(
            degree=degree,
            basis=candidate.basis,
            Q=Q,
            S=grams,
            scaling=scaling,
            balancing=balancing,
            system=system,
            rho=rho,
            matrices=None if system is not None else tuple(vertices),
            gamma=g,
            scale=s,
            meta=_meta(candidate, "sos"),
        )
    except CertificateFormatError as exc:  # e.g. an exact number beyond the file's size cap
        return SosAttempt(None, candidate, balancing, f"the rounded candidate is not a valid file: {exc}")
    return SosAttempt(cert, candidate, balancing)


def lifted_certificate(quadratic: Certificate, degree: int) -> PolynomialCertificate:
    """V = (eta^T P~ eta)^(degree/2) from an (lmi) certificate P (in xi), in eta = S xi, exact (see sos_lift)."""
    system = quadratic.system
    S = system_scaling(system)
    S_inverse = _inverse(S)
    P_eta = congruence(S_inverse, quadratic.P)  # S^{-T} P S^{-1}
    vertices = [transform(S, S_inverse, system.A_exact(r)) for r in quadratic.rho]
    Q, grams = lifted_grams(P_eta, vertices, degree, Fraction(1), system.scale)
    return PolynomialCertificate(
        degree=degree,
        basis=monomial_basis(system.n, degree // 2),
        Q=Q,
        S=grams,
        scaling=S,
        balancing=identity(system.n),
        system=system,
        rho=quadratic.rho,
        scale=system.scale,
        meta={
            "generator": "certify.sos",
            "source": "quadratic lift: V = (x^T P x)^d of an exactly verified (lmi) P",
            "quadratic_sha256": quadratic.sha256(),
        },
    )


__all__ = [
    "SosAttempt",
    "paper_scaling",
    "system_scaling",
    "balancing_for",
    "round_candidate",
    "sos_attempt",
    "lifted_certificate",
]
