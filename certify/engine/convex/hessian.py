"""Exact Hessian forms of homogeneous polynomials: the convexity half of an sos-convex norm.

A form V(x) of degree 2d in n variables is convex iff its Hessian form

    H(x, y) = y^T (nabla^2 V)(x) y = sum_{i,j} y_i y_j d^2 V / dx_i dx_j (x)

is >= 0 for every x and y.  H is bihomogeneous (degree 2d - 2 in x, 2 in y), so it is a sum
of squares iff H = w^T G w with G >= 0 on the monomials w = (x^alpha y_i), |alpha| = d - 1
(:func:`hessian_basis`): V is then *sos-convex* (Helton-Nie 2010; Ahmadi-Parrilo 2013).

Forms here are those of :mod:`certify.engine.sos.polynomial` in 2n variables, x first and y
last: {exponent tuple of length 2n: Fraction}.  No solver is imported here.
"""

from __future__ import annotations

from collections.abc import Mapping
from fractions import Fraction

from certify.engine.sos.polynomial import Exponent, Form, monomial_basis


def hessian_basis(variables: int, half_degree: int) -> tuple[Exponent, ...]:
    """The monomials x^alpha y_i (|alpha| = d - 1, i = 1..n) as exponents of length 2n, x-part descending first."""
    if variables < 1 or half_degree < 1:
        raise ValueError(f"a Hessian basis needs variables >= 1 and half_degree >= 1, got {variables}, {half_degree}")

    def unit(i: int) -> Exponent:
        return tuple(int(k == i) for k in range(variables))

    return tuple(
        tuple(alpha) + unit(i) for alpha in monomial_basis(variables, half_degree - 1) for i in range(variables)
    )


def hessian_form(V: Mapping[Exponent, Fraction], variables: int) -> Form:
    """H(x, y) = sum_{i,j} y_i y_j d_i d_j V(x), exactly (x first, y last in each exponent).

    d_i d_j x^m = m_i (m_j - [i = j]) x^(m - e_i - e_j); the pairs (i, j) and (j, i) give the same
    monomial y_i y_j, so an off-diagonal second derivative enters twice.
    """
    out: Form = {}
    for m, c in V.items():
        if len(m) != variables:
            raise ValueError(f"the form has an exponent of length {len(m)}, expected {variables}")
        for i in range(variables):
            for j in range(variables):
                factor = m[i] * (m[j] - (i == j))
                if factor == 0:
                    continue
                x_part = [e - (k == i) - (k == j) for k, e in enumerate(m)]
                y_part = [(k == i) + (k == j) for k in range(variables)]
                key = tuple(x_part) + tuple(y_part)
                out[key] = out.get(key, Fraction(0)) + factor * Fraction(c)
    return {m: c for m, c in out.items() if c}


__all__ = ["hessian_basis", "hessian_form"]
