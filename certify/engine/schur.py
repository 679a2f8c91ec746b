"""Exact Schur stability of a rational matrix of any size: characteristic polynomial and Schur-Cohn test.

A matrix M is Schur stable when every eigenvalue lies in the open unit disc.  Decided exactly, in
``Fraction`` arithmetic, for the frozen systems A(rho) of :mod:`certify.engine.affine` (the 3x3
paper loop has its own closed form, the Jury conditions of (charpoly)/(jury) in
:mod:`certify.engine.frozen`; the two agree, tests/test_schur.py):

* :func:`charpoly` -- det(z I - M) by the Faddeev-LeVerrier recursion
  (M_k = M M_{k-1} + c_{n-k+1} I, c_{n-k} = -tr(M M_k)/k), exact over the rationals;
* :func:`is_schur` -- the Schur-Cohn recursion on a real polynomial p of degree n: p is Schur iff
  |p_0| < |p_n| and the polynomial (p_n p(z) - p_0 z^n p(1/z)) / z of degree n - 1 is Schur
  (the leading coefficient of the reduced polynomial, p_n^2 - p_0^2, is then > 0, and the reduced polynomial
  is divided by it: a positive factor, which keeps the roots and the sizes of the exact numbers small);
* :func:`has_eigenvalue_outside` -- some eigenvalue of modulus >= r: p(r z) is not Schur.
"""

from __future__ import annotations

from collections.abc import Sequence
from fractions import Fraction

from certify.engine.linalg import ExactMatrix

Coefficients = tuple[Fraction, ...]  #: (c_0, c_1, ..., c_n): p(z) = sum c_k z^k


def charpoly(M: ExactMatrix) -> Coefficients:
    """det(z I - M) as (c_0, ..., c_n) with c_n = 1 (Faddeev-LeVerrier, exact)."""
    n = len(M)
    coeffs = [Fraction(0)] * n + [Fraction(1)]
    Mk = [[Fraction(0)] * n for _ in range(n)]  # M_0 = 0
    for k in range(1, n + 1):
        # M_k = M M_{k-1} + c_{n-k+1} I
        prod = [[sum((M[i][m] * Mk[m][j] for m in range(n)), Fraction(0)) for j in range(n)] for i in range(n)]
        for i in range(n):
            prod[i][i] += coeffs[n - k + 1]
        Mk = prod
        # c_{n-k} = -tr(M M_k) / k
        trace = sum((M[i][m] * Mk[m][i] for i in range(n) for m in range(n)), Fraction(0))
        coeffs[n - k] = -trace / k
    return tuple(coeffs)


def is_schur(coefficients: Sequence[Fraction]) -> bool:
    """Exactly: are all roots of sum c_k z^k in the open unit disc?  (Schur-Cohn; c_n != 0.)"""
    p = [Fraction(c) for c in coefficients]
    while len(p) > 1 and p[-1] == 0:
        p.pop()
    if p[-1] == 0:
        raise ValueError("the zero polynomial has no roots to locate")
    while len(p) > 1:
        lead, const = p[-1], p[0]
        if abs(const) >= abs(lead):
            return False
        # (lead p(z) - const z^n p(1/z)) / z: degree drops by one, the new constant term is lead p_1 - const p_{n-1};
        # its leading coefficient lead^2 - const^2 is > 0 here, and dividing by it keeps the roots (and the sizes of
        # the numbers: without it they square at every step, 16 steps took 95 s at n = 16)
        n = len(p) - 1
        reduced = [lead * p[k + 1] - const * p[n - k - 1] for k in range(n)]
        p = [c / reduced[-1] for c in reduced]
    return True


def is_schur_matrix(M: ExactMatrix) -> bool:
    """Exactly: is every eigenvalue of M inside the open unit disc?"""
    return is_schur(charpoly(M))


def has_eigenvalue_outside(M: ExactMatrix, radius: Fraction) -> bool:
    """Exactly: does M have an eigenvalue of modulus >= radius (> 0)?  p(radius z) is not Schur."""
    coeffs = charpoly(M)
    return not is_schur([c * radius**k for k, c in enumerate(coeffs)])


__all__ = ["Coefficients", "charpoly", "has_eigenvalue_outside", "is_schur", "is_schur_matrix"]
