"""Exact bounds of a linear form over the unit ball {V <= 1} of a convex certificate, and norm values.

For V(y) = z^T Q z of degree 2d and a linear form l^T y, an identity

    M V(y) - (l^T y)^(2d) = z^T W z   with W > 0

proves |l^T y| <= M^(1/2d) on {V <= 1} (the right side is >= 0 everywhere).  This is the polynomial
counterpart of (ellipsoidmax): on an ellipsoid the bound is exact (sqrt(v^T P^-1 v)); here it is a
sound SOS bound, checked exactly by :func:`bound_reasons` (coefficient identity, then W > 0 by exact
LDL^T).  :func:`value` evaluates V at a rational point: with N = V^(1/2d), N(x) = value^(1/2d).

No solver is imported here.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from fractions import Fraction

from certify.display import Displayed
from certify.engine.linalg import ExactMatrix, Matrix, is_positive_definite, min_eig_estimate, transpose
from certify.engine.sos.gram import gram_mismatch
from certify.engine.sos.polynomial import Exponent, Form, multiply


def value(V: Mapping[Exponent, Fraction], point: Sequence[Fraction]) -> Fraction:
    """V(point), exactly."""
    out = Fraction(0)
    for m, c in V.items():
        term = Fraction(c)
        for x, e in zip(point, m):
            term *= Fraction(x) ** e
        out += term
    return out


def power_form(direction: Sequence[Fraction], degree: int) -> Form:
    """(l^T y)^degree as a form, exactly."""
    n = len(direction)
    linear = {tuple(int(k == i) for k in range(n)): Fraction(c) for i, c in enumerate(direction) if c}
    out: Form = {tuple([0] * n): Fraction(1)}
    for _ in range(degree):
        out = multiply(out, linear)
    return out


def bound_form(V: Mapping[Exponent, Fraction], M: Fraction, direction: Sequence[Fraction], degree: int) -> Form:
    """M V(y) - (l^T y)^degree, exactly."""
    power = power_form(direction, degree)
    out: Form = {}
    for m in set(V) | set(power):
        c = M * V.get(m, Fraction(0)) - power.get(m, Fraction(0))
        if c:
            out[m] = c
    return out


def in_coordinates(T_inverse: Matrix, direction: Sequence[Fraction]) -> tuple[Fraction, ...]:
    """l = T^{-T} v: the form v^T x written in y = T x (v^T x = v^T T^{-1} y), exactly."""
    Tt = transpose(T_inverse)
    return tuple(
        sum((Tt[i][j] * Fraction(direction[j]) for j in range(len(direction))), Fraction(0)) for i in range(len(Tt))
    )


def image(T: Matrix, x: Sequence[Fraction]) -> tuple[Fraction, ...]:
    """T x, exactly."""
    return tuple(sum((Fraction(T[i][j]) * Fraction(x[j]) for j in range(len(x))), Fraction(0)) for i in range(len(T)))


@dataclass(frozen=True, repr=False)
class LinearBound(Displayed):
    """M and the Gram W of M V - (l^T y)^(2d): |l^T y| <= M^(1/2d) on {V <= 1} once checked."""

    M: Fraction
    W: ExactMatrix


def bound_reasons(
    V: Mapping[Exponent, Fraction],
    basis: Sequence[Exponent],
    bound: LinearBound,
    direction: Sequence[Fraction],
    degree: int,
    name: str,
) -> list[str]:
    """Why ``bound`` does not prove |l^T y| <= M^(1/degree) on {V <= 1} (empty: it does)."""
    reasons = []
    if not bound.M > 0:
        reasons.append(f"{name}: M must be > 0")
    wrong = gram_mismatch(bound.W, basis, bound_form(V, bound.M, direction, degree))
    if wrong:
        reasons.append(
            f"{name}: z^T W z differs from M V - (l^T y)^{degree} at {len(wrong)} monomial(s), e.g. {wrong[0]}"
        )
    if not is_positive_definite(bound.W):
        reasons.append(f"{name}: W is not positive definite (lambda_min ~ {min_eig_estimate(bound.W):.6g})")
    return reasons


__all__ = ["LinearBound", "value", "power_form", "bound_form", "in_coordinates", "image", "bound_reasons"]
