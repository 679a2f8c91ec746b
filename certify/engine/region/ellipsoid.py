"""Exact facts about a Lyapunov ellipsoid E = {xi : xi^T P xi <= 1} of the loop (augrec).

All in ``Fraction`` arithmetic, from the derivations (never retyped):

* (cornerbound) u = k2 v(s, alphahat)^T xi with v = ``derived.action_per_gain``; on the box
  s in [1/a_max, 1/a_min], alphahat in [alpha_L, alpha_U] its extreme is at a corner;
* (ellipsoidmax) max_E v^T xi = sqrt(v^T P^{-1} v), and t^2 - v^T P^{-1} v is the last pivot of
  the exact LDL^T of [[P, v], [v^T, t^2]] (:func:`corner_margins` with t = u_max/k2);
* (reststep) the direction of a reference step at rest, (jumpdir) the direction h of a
  regime change and e_2 of its Tc Delta a u part;
* the Lyapunov and contraction inequalities P - A_i^T P A_i > 0, g2 P - A_i^T P A_i > 0 at
  the ends of the rho box (the Lemma extends them to the box), decided by exact LDL^T.

No solver is imported here.
"""

from __future__ import annotations

from collections.abc import Sequence
from fractions import Fraction
from typing import Any

from certify import derived
from certify.engine.linalg import Matrix, congruence, is_positive_definite, ldl_pivots, subtract
from certify.engine.region.domain import Domain
from certify.engine.system import SampledSystem

Vector = tuple[Fraction, Fraction, Fraction]


def _vector(entries: Any) -> Vector:
    x, y, z = (Fraction(e) for e in entries)
    return x, y, z


def step_direction() -> Vector:
    """[1, 0, 0]: a reference step at rest (reststep), per unit of Delta r."""
    return _vector(derived.reference_step_direction())


def jump_direction(system: SampledSystem) -> Vector:
    """h = [-Tc, 1, 1]: a regime change at rest, per unit of Delta w (jumpdir)."""
    return _vector(derived.regime_jump_direction(system.Tc))


def action_direction() -> Vector:
    """e_2: the direction of the Tc Delta a u_{k-1} part of a regime change (jumpdir)."""
    return _vector(derived.action_jump_direction())


def quadratic_form(P: Matrix, x: Sequence[Fraction]) -> Fraction:
    """x^T P x, exactly."""
    return sum((Fraction(x[i]) * P[i][j] * Fraction(x[j]) for i in range(3) for j in range(3)), Fraction(0))


def _bordered(P: Matrix, x: Sequence[Fraction], corner: Fraction) -> tuple[Any, ...]:
    return tuple(tuple(P[i]) + (Fraction(x[i]),) for i in range(3)) + (
        tuple(Fraction(v) for v in x) + (Fraction(corner),),
    )


def schur_complement(P: Matrix, x: Sequence[Fraction], corner: Fraction) -> Fraction | None:
    """corner - x^T P^{-1} x as the last LDL^T pivot of [[P, x], [x^T, corner]] (ellipsoidmax); None unless P > 0."""
    pivots = ldl_pivots(_bordered(P, x, corner))
    if len(pivots) < 4 or any(d <= 0 for d in pivots[:3]):
        return None
    return pivots[3]


def inverse_form(P: Matrix, x: Sequence[Fraction]) -> Fraction | None:
    """x^T P^{-1} x = (max over E of x^T xi)^2 (ellipsoidmax), exactly; None unless P > 0."""
    margin = schur_complement(P, x, Fraction(0))
    return None if margin is None else -margin


def corner_vectors(system: SampledSystem, domain: Domain) -> tuple[tuple[Fraction, Fraction, Vector], ...]:
    """(s, alphahat, v) at the four corners of [1/a_max, 1/a_min] x [alpha_L, alpha_U] (cornerbound)."""
    return tuple(
        (s, alpha, _vector(derived.action_per_gain(alpha, s, system.k1)))
        for s in domain.s_range
        for alpha in domain.clip
    )


def action_bound_squared(system: SampledSystem, domain: Domain) -> Fraction:
    """(u_max / k2)^2: the corner of the corner LMI."""
    return (domain.u_max / system.k2) ** 2


def corner_margins(system: SampledSystem, domain: Domain, P: Matrix) -> tuple[Fraction | None, ...]:
    """(u_max/k2)^2 - v^T P^{-1} v at the four corners; all >= 0 iff |u| <= u_max on E for every a, alphahat."""
    t2 = action_bound_squared(system, domain)
    return tuple(schur_complement(P, v, t2) for _, _, v in corner_vectors(system, domain))


def lyapunov_holds(system: SampledSystem, rho: tuple[Fraction, Fraction], P: Matrix) -> tuple[bool, bool]:
    """P - A_d(rho_i)^T P A_d(rho_i) > 0 at rho_L, rho_U (exact)."""
    lo, hi = (is_positive_definite(subtract(P, congruence(system.A_exact(r), P))) for r in rho)
    return lo, hi


def contraction_holds(
    system: SampledSystem, rho: tuple[Fraction, Fraction], P: Matrix, gamma_squared: Fraction
) -> bool:
    """gamma^2 P - A_d(rho_i)^T P A_d(rho_i) > 0 at both ends (exact), so gamma of (iss) is < sqrt(gamma_squared)."""
    scaled = tuple(tuple(gamma_squared * x for x in row) for row in P)
    return all(is_positive_definite(subtract(scaled, congruence(system.A_exact(r), P))) for r in rho)


def symmetric(P: Matrix) -> bool:
    return all(P[i][j] == P[j][i] for i in range(3) for j in range(i))


__all__ = [
    "Vector",
    "step_direction",
    "jump_direction",
    "action_direction",
    "quadratic_form",
    "schur_complement",
    "inverse_form",
    "corner_vectors",
    "action_bound_squared",
    "corner_margins",
    "lyapunov_holds",
    "contraction_holds",
    "symmetric",
]
