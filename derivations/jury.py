"""Frozen-rho Schur stability of A_d(rho): characteristic polynomial and Jury conditions.

Not an equation of the paper: a necessary condition for Theorem 1 (a common
Lyapunov matrix at both endpoints forces each A_d(rho_i) to be Schur), used to
bound what any certificate can reach.

Assumptions: (Ad); a real monic cubic z^3 + c2 z^2 + c1 z + c0.  Jury's test
(n = 3, leading coefficient 1): every root lies in the open unit disc iff
p(1) > 0, -p(-1) > 0, |c0| < 1 and |c0^2 - 1| > |c0 c2 - c1|.  Under |c0| < 1
the last one is 1 - c0^2 > |c0 c2 - c1|.  Absolute values are split into two
polynomial inequalities each, so the test is five strict polynomial
inequalities: field arithmetic only, exactly evaluable on Fractions.
"""

from __future__ import annotations

import sympy as sp

from ._core import Derivation, Step, register
from .recursion import augmented_matrix
from .symbols import Tc, k1, k2, rho

ORDER = 40

z = sp.Symbol("z")
c0, c1, c2 = sp.symbols("c_0 c_1 c_2", real=True)

#: names of the five strict inequalities, in the order of :func:`cubic_jury_conditions`
CONDITION_NAMES = (
    "p(1) > 0",
    "-p(-1) > 0",
    "1 - c0 > 0",
    "1 + c0 > 0",
    "1 - c0^2 - |c0 c2 - c1| > 0",
)


def cubic_jury_conditions() -> tuple[sp.Expr, ...]:
    """Jury's conditions of the monic cubic z^3 + c2 z^2 + c1 z + c0 as expressions that must be > 0.

    The fourth Jury row condition |c0^2 - 1| > |c0 c2 - c1| is returned as the
    single expression ``(1 - c0^2)^2 - (c0 c2 - c1)^2`` (> 0 together with
    |c0| < 1 is equivalent to 1 - c0^2 > |c0 c2 - c1|).
    """
    p = z**3 + c2 * z**2 + c1 * z + c0
    return (
        sp.expand(p.subs(z, 1)),
        sp.expand(-p.subs(z, -1)),
        1 - c0,
        1 + c0,
        # 1 - c0^2 > |b| with 1 - c0^2 > 0  <=>  (1 - c0^2)^2 - b^2 > 0
        sp.expand((1 - c0**2) ** 2 - (c0 * c2 - c1) ** 2),
    )


@register("charpoly")
def characteristic_polynomial() -> Derivation:
    """det(z I - A_d(rho)) from the derived A_d, against its hand expansion along the first row."""
    A = augmented_matrix().result
    result = sp.expand((z * sp.eye(3) - A).det())
    # hand expansion along the first row of z I - A_d (typed once as the comparison target)
    paper = sp.expand((z - 1) * (z**2 - (1 - Tc * k2) * z - Tc * k2 * (1 - rho)) + Tc**2 * k1 * k2 * rho * z)
    return Derivation(
        label="charpoly",
        title="Characteristic polynomial of A_d(rho)",
        assumptions=("(Ad)",),
        steps=(Step("det(z I - A_d(rho))", sp.Eq(sp.Symbol("p(z)"), result)),),
        lhs=sp.Symbol("p(z)"),
        result=result,
        paper=paper,
        notes=("not printed in the paper; the target is the first-row expansion",),
    )


def characteristic_coefficients() -> tuple[sp.Expr, sp.Expr, sp.Expr]:
    """(c2, c1, c0) of det(z I - A_d(rho)) = z^3 + c2 z^2 + c1 z + c0."""
    poly = sp.Poly(characteristic_polynomial().result, z)
    if poly.degree() != 3 or poly.LC() != 1:
        raise AssertionError("det(zI - A_d) must be a monic cubic")
    return tuple(sp.expand(poly.coeff_monomial(z**k)) for k in (2, 1, 0))


@register("jury")
def frozen_jury_conditions() -> Derivation:
    """The five Jury inequalities of A_d(rho) as polynomials in rho (frozen-rho Schur stability)."""
    cs = characteristic_coefficients()
    generic = cubic_jury_conditions()
    result = sp.Matrix([sp.factor(sp.expand(g.subs({c2: cs[0], c1: cs[1], c0: cs[2]}))) for g in generic])
    # hand evaluation from the first-row expansion: c2 = Tc k2 - 2, c1 = 1 - 2 Tc k2 + Tc k2 rho + Tc^2 k1 k2 rho, c0 = Tc k2 (1 - rho)
    h2, h1, h0 = Tc * k2 - 2, 1 - 2 * Tc * k2 + Tc * k2 * rho + Tc**2 * k1 * k2 * rho, Tc * k2 * (1 - rho)
    paper = sp.Matrix(
        [
            Tc**2 * k1 * k2 * rho,
            4 - 4 * Tc * k2 + 2 * Tc * k2 * rho + Tc**2 * k1 * k2 * rho,
            1 - h0,
            1 + h0,
            (1 - h0**2) ** 2 - (h0 * h2 - h1) ** 2,
        ]
    )
    return Derivation(
        label="jury",
        title="Jury conditions of A_d(rho) (frozen-rho Schur stability)",
        assumptions=("(charpoly)", "Jury's test for a real monic cubic"),
        steps=(
            Step("coefficients (c2, c1, c0)", sp.Matrix(cs)),
            Step("Jury inequalities, each > 0: " + "; ".join(CONDITION_NAMES), result),
        ),
        lhs=sp.Symbol("jury(rho)"),
        result=result,
        paper=paper,
        notes=("p(1) = Tc^2 k1 k2 rho: rho = 0 is always on the stability boundary",),
    )


def frozen_conditions_in_rho() -> tuple[sp.Expr, ...]:
    """The five derived conditions (each must be > 0) as expressions in k1, k2, Tc, rho."""
    return tuple(frozen_jury_conditions().result)
