"""No saturation on a Lyapunov level set: the action in xi (actionxi), its affine
form in (1/a, alphahat) (cornerbound), the largest linear form on an ellipsoid
(ellipsoidmax), and the state a reference step gives at rest (reststep).

Assumptions: as in ``recursion`` (a, d, r constant on the analysed interval; the
unsaturated student law (studentlaw); xi_k = [e_k, w_k, w_{k-1}]).  The regional
certificate of ``certify.engine.region.certificate`` rests on these four facts:

* (actionxi) a u_k = k2 c(rho_k)^T xi_k with c(rho) = [rho k1, -1, 1 - rho], read off (au);
* (cornerbound) u_k = k2 v^T xi_k with v = c(a alphahat)/a = [alphahat k1, -s, s - alphahat],
  s = 1/a: affine in (s, alphahat), so max |u| over a box of (s, alphahat) and a convex
  set of xi is attained at one of the four corners of the box;
* (ellipsoidmax) max {v^T xi : xi^T P xi <= 1} = sqrt(v^T P^{-1} v), and the last pivot of
  the LDL^T of [[P, v], [v^T, t^2]] is t^2 - v^T P^{-1} v (the corner LMI as a Schur complement);
* (reststep) at rest (e = 0, x2 = -d/a) xi = 0, and a reference step Delta r gives
  xi = [Delta r, 0, 0].
"""

from __future__ import annotations

import sympy as sp

from ._core import Derivation, Step, register
from .recursion import XI, _student_action_in_xi, _x2_of_w, augmented_matrix, implemented_action
from .symbols import a, alpha_hat, d, k1, k2, r, rho, w_k, x1_k, x2_k

ORDER = 47

#: s = 1/a, the coordinate in which the action is affine (cornerbound)
s = sp.Symbol("s", positive=True)
delta_r = sp.Symbol("\\Delta r", real=True)
u_bound = sp.Symbol("t", positive=True)  # a bound on |v^T xi| (u_max / k2 in the corner LMI)


def _gradient(expr: sp.Expr, variables) -> sp.Matrix:
    return sp.Matrix([sp.diff(expr, x) for x in variables])


def _linear_part(expr: sp.Expr, variables) -> tuple[sp.Matrix, sp.Expr]:
    """(gradient, offset) of an expression that must be linear in ``variables``."""
    grad = _gradient(expr, variables)
    offset = sp.simplify(expr - (grad.T * sp.Matrix(variables))[0, 0])
    return grad.applyfunc(sp.simplify), offset


@register("actionxi")
def action_in_xi() -> Derivation:
    """a u_k = k2 c(rho)^T xi_k: the gradient of (au) in xi, which has no constant part."""
    a_u = implemented_action().result
    grad, offset = _linear_part(a_u, XI)
    if offset != 0:
        raise AssertionError(f"(au) has a part that is not linear in xi: {offset}")
    c = (grad / k2).applyfunc(sp.simplify)
    return Derivation(
        label="actionxi",
        title="The implemented action as a linear form of xi",
        assumptions=("(au)", "xi_k = [e_k, w_k, w_{k-1}]"),
        steps=(
            Step("gradient of a u_k of (au) in xi_k", sp.Eq(sp.Symbol("\\nabla_\\xi (a u_k)"), grad, evaluate=False)),
            Step("a u_k - grad^T xi_k (must vanish: (au) is linear in xi)", offset),
            Step("c(rho) = grad / k2", sp.Eq(sp.Symbol("c(\\rho)"), c, evaluate=False)),
        ),
        lhs=sp.Symbol("c(\\rho)"),
        result=c,
        paper=sp.Matrix([rho * k1, -1, 1 - rho]),
        notes=("the paper prints (au) but not c; this is the vector of the brief, a u = k2 c^T xi",),
    )


def action_vector() -> sp.Matrix:
    """v(s, alphahat) with u_k = k2 v^T xi_k (cornerbound), as derived."""
    return cornerbound().result


@register("cornerbound")
def cornerbound() -> Derivation:
    """u = k2 v^T xi with v = c(a alphahat)/a, affine in (s, alphahat) with s = 1/a."""
    c = action_in_xi().result
    v = (c.subs(rho, a * alpha_hat) / a).applyfunc(sp.expand).subs(a, 1 / s).applyfunc(sp.expand)
    # independent route: the unsaturated student action itself, written in xi (recursion), divided by k2
    u = sp.expand(_student_action_in_xi().subs(rho, a * alpha_hat).subs(a, 1 / s))
    grad, offset = _linear_part(u, XI)
    if offset != 0 or any(sp.simplify(g / k2 - x) != 0 for g, x in zip(grad, v)):
        raise AssertionError("the student action is not k2 v^T xi with v = c(a alphahat)/a")
    hessians = [sp.hessian(entry, (s, alpha_hat)) for entry in v]
    if any(h != sp.zeros(2, 2) for h in hessians):
        raise AssertionError("v is not affine in (s, alphahat)")
    return Derivation(
        label="cornerbound",
        title="The action per unit k2 is affine in (1/a, alphahat)",
        assumptions=("(actionxi)", "rho = a alphahat (wrho)", "s = 1/a > 0"),
        steps=(
            Step("v = c(a alphahat)/a with a = 1/s", sp.Eq(sp.Symbol("v(s, \\hat\\alpha)"), v, evaluate=False)),
            Step(
                "the student action in xi, divided by k2, has gradient v and no constant part",
                sp.Eq(sp.Symbol("u_k / k_2"), u / k2),
            ),
            Step(
                "Hessian of each entry of v in (s, alphahat) is zero: v is affine",
                sp.Matrix([h.norm() for h in hessians]),
            ),
            Step(
                "max over xi in a convex set of |v^T xi| is a norm of an affine function of (s, alphahat): "
                "convex, so its max over the box [1/a_max, 1/a_min] x [alpha_L, alpha_U] is at a corner",
                sp.Symbol("\\max_{box} = \\max_{corners}"),
            ),
        ),
        lhs=sp.Symbol("v(s, \\hat\\alpha)"),
        result=v,
        paper=sp.Matrix([alpha_hat * k1, -s, s - alpha_hat]),
    )


def _normalised(expr: sp.Expr) -> sp.Expr:
    """A value that must come out a number (1, 0): ``cancel`` of the rational function when it gives one (exact,
    and 3-5x faster than ``simplify`` on these: 0.36 s against 1.2 s), else ``simplify``."""
    try:
        value = sp.cancel(sp.together(expr))
    except sp.PolynomialError:
        return sp.simplify(expr)
    return value if value.is_Number else sp.simplify(expr)


def _cholesky_factor() -> sp.Matrix:
    """A generic lower-triangular L with positive diagonal: every P > 0 is L L^T."""
    diag = sp.symbols("l_{11} l_{22} l_{33}", positive=True)
    off = sp.symbols("l_{21} l_{31} l_{32}", real=True)
    return sp.Matrix([[diag[0], 0, 0], [off[0], diag[1], 0], [off[1], off[2], diag[2]]])


@register("ellipsoidmax")
def ellipsoid_maximum() -> Derivation:
    """max v^T xi over xi^T P xi <= 1 is sqrt(v^T P^{-1} v); the corner LMI is its Schur complement."""
    L = _cholesky_factor()
    P = L * L.T
    vec = sp.Matrix(sp.symbols("v_1 v_2 v_3", real=True))
    P_inv = P.inv()
    quad = sp.simplify((vec.T * P_inv * vec)[0, 0])
    y = L.solve(vec)  # L^{-1} v: v^T xi = (L^{-1} v)^T (L^T xi), and |L^T xi|^2 = xi^T P xi <= 1
    cauchy_schwarz = sp.sqrt(sp.simplify((y.T * y)[0, 0]))
    maximiser = P_inv * vec / sp.sqrt(quad)
    on_boundary = _normalised((maximiser.T * P * maximiser)[0, 0])
    attained = _normalised((vec.T * maximiser)[0, 0] - sp.sqrt(quad))
    if on_boundary != 1 or attained != 0:
        raise AssertionError("the maximiser P^{-1} v / sqrt(v^T P^{-1} v) does not attain the bound on the ellipsoid")
    # LDL^T of [[P, v], [v^T, t^2]]: eliminating the P block leaves the pivot t^2 - v^T P^{-1} v
    block = P.row_join(vec).col_join(vec.T.row_join(sp.Matrix([[u_bound**2]])))
    last_pivot = sp.simplify(block.det() / P.det())
    if sp.simplify(last_pivot - (u_bound**2 - quad)) != 0:
        raise AssertionError("the Schur complement of the corner block is not t^2 - v^T P^{-1} v")
    return Derivation(
        label="ellipsoidmax",
        title="The largest linear form on a Lyapunov ellipsoid",
        assumptions=("P = L L^T > 0 (generic Cholesky factor)", "E = {xi : xi^T P xi <= 1}"),
        steps=(
            Step(
                "Cauchy-Schwarz: v^T xi = (L^{-1} v)^T (L^T xi) <= |L^{-1} v| |L^T xi| <= |L^{-1} v|",
                sp.Eq(sp.Symbol("|L^{-1} v|"), cauchy_schwarz),
            ),
            Step("xi* = P^{-1} v / sqrt(v^T P^{-1} v) lies on the boundary: xi*^T P xi*", on_boundary),
            Step("and attains it: v^T xi* - sqrt(v^T P^{-1} v)", attained),
            Step("last LDL^T pivot of [[P, v], [v^T, t^2]] = det / det P", sp.Eq(sp.Symbol("d_4"), last_pivot)),
        ),
        lhs=sp.Symbol("\\max_{\\xi \\in E} v^T \\xi"),
        result=cauchy_schwarz,
        paper=sp.sqrt(quad),
        relation="<=",
        notes=(
            "attained, so the bound is the maximum; |u| <= u_max on E iff the pivot with t = u_max/k2 is >= 0 at every corner",
        ),
    )


@register("reststep")
def rest_and_reference_step() -> Derivation:
    """At rest xi = 0 is an equilibrium of (augrec); a reference step Delta r gives xi = [Delta r, 0, 0]."""
    at_rest = {x1_k: r, x2_k: -d / a}  # e = 0 and w = a x2 + d = 0
    w_rest = sp.simplify((a * x2_k + d).subs(at_rest))
    xi_rest = sp.Matrix([sp.simplify((r - x1_k).subs(at_rest)), w_rest, w_rest])
    held = sp.simplify(augmented_matrix().result * xi_rest)
    if any(entry != 0 for entry in xi_rest) or any(entry != 0 for entry in held):
        raise AssertionError(f"rest is not the origin of (augrec): xi = {xi_rest.T}, A_d xi = {held.T}")
    # the reference moves to r + Delta r; x1, x2 (hence w) are physical states and do not move
    after = sp.Matrix([sp.simplify((r + delta_r - x1_k).subs(at_rest)), w_rest, w_rest])
    x2_from_w = sp.simplify(_x2_of_w(w_k).subs(w_k, 0))
    return Derivation(
        label="reststep",
        title="Rest and a reference step in xi",
        assumptions=(
            "(wrho)",
            "rest: e_k = 0 and x_{2,k} = x_{2,k-1} = -d/a",
            "the reference steps r -> r + Delta r at sample k",
        ),
        steps=(
            Step("at rest w_k = w_{k-1} = a(-d/a) + d", sp.Eq(w_k, w_rest)),
            Step("x_2 at w = 0", sp.Eq(sp.Symbol("x_2"), x2_from_w)),
            Step("A_d(rho) applied to the rest state (an equilibrium for every rho)", held),
            Step(
                "after the step e_k = r + Delta r - x_{1,k}, w unchanged",
                sp.Eq(sp.Symbol("\\xi_k"), after, evaluate=False),
            ),
        ),
        lhs=sp.Symbol("\\xi_k"),
        result=after,
        paper=sp.Matrix([delta_r, 0, 0]),
    )


def reference_step_direction() -> sp.Matrix:
    """[1, 0, 0]: the direction in xi of a reference step at rest (reststep), per unit Delta r."""
    return rest_and_reference_step().result.diff(delta_r)


__all__ = [
    "action_in_xi",
    "cornerbound",
    "action_vector",
    "ellipsoid_maximum",
    "rest_and_reference_step",
    "reference_step_direction",
    "s",
    "delta_r",
]
