"""Ball enclosures of exact matrix products (python-flint ``arb``): rationals in, rigorous balls out.

Every entry of an exact ``Fraction`` matrix becomes an ``arb`` ball that contains it, and every
``arb`` operation returns a ball containing the exact result for every point of its input balls
(the inclusion principle of Arb).  A product of block powers M_last^{n_last} ... M_first^{n_first}
computed here by repeated squaring therefore *contains* the exact rational product, at a cost of
O(log n) ball multiplications at fixed precision -- no growing integers, whatever the length of
the product or the size of the rationals (a 400-digit rho costs the same as rho = 1/10).

Also here: exact rational values of ball endpoints and the shortest decimal in a rational interval,
so that claims derived from balls are short exact numbers.
"""

from __future__ import annotations

from collections.abc import Sequence
from fractions import Fraction
from typing import TYPE_CHECKING

from flint import arb, arb_mat, ctx, fmpq

from certify.engine.linalg import Matrix
from certify.numbers import arb_midpoint

if TYPE_CHECKING:  # the stub's class: flint builds the manager in C
    from flint.flint_base.flint_context import PrecisionManager

#: (matrix, repetitions) applied in order, first block first.
Block = tuple[Matrix, int]


def working_precision(bits: int) -> PrecisionManager:
    """Context manager: python-flint's (process-wide) precision set to ``bits`` inside, restored after."""
    return ctx.workprec(int(bits))


def to_ball(M: Matrix) -> arb_mat:
    """An arb matrix whose balls contain the exact rational entries of M (at the current precision)."""
    rows = [[arb(fmpq(Fraction(x).numerator, Fraction(x).denominator)) for x in row] for row in M]
    return arb_mat(rows)


def identity(n: int) -> arb_mat:
    return arb_mat([[arb(int(i == j)) for j in range(n)] for i in range(n)])


def power(B: arb_mat, n: int) -> arb_mat:
    """B^n by repeated squaring (n >= 0): log2(n) squarings, each a rigorous ball product."""
    if n < 0:
        raise ValueError(f"a block length must be >= 0, got {n}")
    result, base = identity(B.nrows()), B
    while n:
        if n & 1:
            result = base * result
        n >>= 1
        if n:
            base = base * base
    return result


def block_product(blocks: Sequence[Block], bits: int) -> arb_mat:
    """A ball containing M_last^{n_last} ... M_first^{n_first} exactly, computed at ``bits`` precision."""
    with working_precision(bits):
        dimension = len(blocks[0][0])
        product = identity(dimension)
        powers: dict[tuple[int, int], arb_mat] = {}  # a pattern repeats its letters: reuse their powers
        for M, n in blocks:
            key = (id(M), int(n))
            if key not in powers:
                powers[key] = power(to_ball(M), int(n))
            product = powers[key] * product
        return product


def lower_end(x: arb) -> Fraction:
    """An exact rational <= every point of the ball x (its lower endpoint)."""
    return arb_midpoint(x.lower())


def upper_end(x: arb) -> Fraction:
    """An exact rational >= every point of the ball x (its upper endpoint)."""
    return arb_midpoint(x.upper())


def shortest_decimal(lo: Fraction, hi: Fraction) -> Fraction:
    """A decimal q with lo <= q <= hi and as few significant digits as possible (lo <= hi, both > 0)."""
    if not 0 < lo <= hi:
        raise ValueError(f"need 0 < lo <= hi, got {lo}, {hi}")
    # 10^top > hi: start with one significant digit and add digits until a multiple of 10^-k fits
    top = len(str(hi.numerator // hi.denominator)) if hi >= 1 else -len(str(hi.denominator // hi.numerator)) + 1
    for digits in range(1, 200):
        scale = Fraction(10) ** (top - digits)
        q = (hi // scale) * scale  # the largest multiple of the scale <= hi
        if q >= lo and q > 0:
            return q
    return hi  # beyond 200 digits the interval is a point for every practical purpose


__all__ = [
    "Block",
    "block_product",
    "identity",
    "lower_end",
    "power",
    "shortest_decimal",
    "to_ball",
    "upper_end",
    "working_precision",
]
