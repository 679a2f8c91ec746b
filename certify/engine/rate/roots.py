"""Exact positivity of a rational polynomial on a closed interval, by Sturm sequences in integers.

Sturm's theorem: for p != 0 with the sequence p_0 = p, p_1 = p', p_{i+1} = -rem(p_{i-1}, p_i)
(down to the last nonzero remainder), and a < b with p(a) != 0 and p(b) != 0, the number of
*distinct* real roots of p in (a, b) is V(a) - V(b), V(x) the number of sign changes of
(p_0(x), p_1(x), ...) with zeros skipped.  It holds for p with repeated roots too (every member
is then the Sturm sequence of the square-free p/gcd(p, p') times the same gcd, which does not
vanish at a or b).  Hence p > 0 on [a, b] iff p(a) > 0, p(b) > 0 and V(a) = V(b).

Every member is kept as a primitive integer polynomial: multiplying a member by a positive
constant changes no sign, and the pseudo-remainder lc(B)^k A = Q B + R is turned back into
-rem(A, B) up to a positive factor by the sign of lc(B)^k.  Signs at a rational x = n/d
(d > 0) are signs of the integer d^deg p(n/d).  Integers and Fractions only: this is a proof.
"""

from __future__ import annotations

import math
from fractions import Fraction
from functools import reduce
from itertools import pairwise

from certify.engine.budget import checkpoint
from certify.engine.rate.polynomial import Poly

IntPoly = tuple[int, ...]  # constant first, no trailing zeros, content 1, any sign


def primitive(p: Poly) -> IntPoly:
    """A positive rational multiple of p with coprime integer coefficients (same sign everywhere)."""
    if not p:
        return ()
    common = reduce(lambda acc, c: acc * c.denominator // math.gcd(acc, c.denominator), p, 1)
    ints = [int(c * common) for c in p]
    return _primitive_int(ints)


def _gcd(a: int, b: int) -> int:
    return math.gcd(a, b)


def _primitive_int(coeffs: list[int]) -> IntPoly:
    while coeffs and coeffs[-1] == 0:
        coeffs.pop()
    if not coeffs:
        return ()
    g = abs(reduce(_gcd, coeffs))  # > 0: some coefficient is nonzero (abs: reduce returns a lone element as is)
    return tuple(c // g for c in coeffs)


def derivative(p: IntPoly) -> IntPoly:
    return _primitive_int([i * c for i, c in enumerate(p)][1:])


def negated_remainder(A: IntPoly, B: IntPoly) -> IntPoly:
    """A positive multiple of -rem(A, B) (pseudo-division: lc(B)^k A = Q B + R, k = deg A - deg B + 1)."""
    remainder = list(A)
    lead, dB = B[-1], len(B) - 1
    k = 0
    while len(remainder) - 1 >= dB and remainder:
        checkpoint()  # a file's degree-64 polynomial of 400-digit coefficients costs minutes per Sturm chain
        top = remainder[-1]
        shift = len(remainder) - 1 - dB
        remainder = [c * lead for c in remainder]
        for i, b in enumerate(B):
            remainder[i + shift] -= top * b
        remainder.pop()  # the leading term cancelled exactly
        while remainder and remainder[-1] == 0:
            remainder.pop()
        k += 1
    sign = -1 if (lead < 0 and k % 2 == 1) else 1  # sign of lc(B)^k
    return _primitive_int([-sign * c for c in remainder])


def sturm_sequence(p: IntPoly) -> list[IntPoly]:
    """p, p', -rem(p, p'), ... (each up to a positive factor), down to the last nonzero member."""
    sequence = [p]
    if len(p) > 1:
        sequence.append(derivative(p))
        while len(sequence[-1]) > 1:
            nxt = negated_remainder(sequence[-2], sequence[-1])
            if not nxt:
                break
            sequence.append(nxt)
    return sequence


def sign_at(p: IntPoly, x: Fraction) -> int:
    """The sign of p(x) for rational x, in integers: sign(d^deg p(n/d)) with x = n/d, d > 0."""
    n, d = x.numerator, x.denominator
    deg = len(p) - 1
    if deg < 0:
        return 0
    acc = p[-1]
    d_power = 1
    for c in reversed(p[:-1]):
        d_power *= d
        acc = acc * n + c * d_power
    return (acc > 0) - (acc < 0)


def sign_changes(sequence: list[IntPoly], x: Fraction) -> int:
    signs = [s for s in (sign_at(q, x) for q in sequence) if s]
    return sum(1 for u, v in pairwise(signs) if u != v)


def distinct_roots_between(p: Poly, a: Fraction, b: Fraction) -> int:
    """The number of distinct real roots of p in (a, b), for p(a) != 0 != p(b), a < b (Sturm)."""
    q = primitive(p)
    if not q:
        raise ValueError("the zero polynomial has a root everywhere")
    if sign_at(q, a) == 0 or sign_at(q, b) == 0:
        raise ValueError("Sturm's count needs p(a) != 0 and p(b) != 0")
    sequence = sturm_sequence(q)
    return sign_changes(sequence, a) - sign_changes(sequence, b)


def positive_on(p: Poly, a: Fraction, b: Fraction) -> bool:
    """p(rho) > 0 for every rho in [a, b] (a <= b), decided exactly."""
    q = primitive(p)
    if not q or sign_at(q, a) <= 0 or sign_at(q, b) <= 0:
        return False
    if a == b or len(q) == 1:
        return True
    sequence = sturm_sequence(q)
    return sign_changes(sequence, a) == sign_changes(sequence, b)


__all__ = ["IntPoly", "distinct_roots_between", "positive_on", "primitive", "sign_at", "sign_changes", "sturm_sequence"]
