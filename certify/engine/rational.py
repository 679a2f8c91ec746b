"""Rigorous rational bounds: square roots, powers and decimal rounding in a chosen direction.

Every function returns a ``Fraction`` on the stated side of the true value, proved by
integer arithmetic (``math.isqrt``, floor/ceil of exact rationals), so a claim built
from them ("J ||h||_P + gamma^N <= 1") is decided exactly although the quantities
themselves are irrational.  Results are rounded to ``digits`` significant decimal
digits so they stay short (certificate files, reports) and exact powers do not blow up.

No solver and no float decides anything here.
"""

from __future__ import annotations

import math
from fractions import Fraction

from certify.errors import ParameterError

#: significant digits of the bounds by default: far below any physical meaning, far above solver accuracy
DIGITS = 16


def _at_least_power(n: int, d: int, e: int) -> bool:
    """10^e <= n/d (n, d > 0), in integers."""
    return bool(10**e * d <= n if e >= 0 else d <= n * 10 ** (-e))


def _exponent10(x: Fraction) -> int:
    """floor(log10(x)) for x > 0, exactly (integer comparisons from an estimate by bit lengths)."""
    return _exponent10_of(x.numerator, x.denominator)


def _exponent10_of(n: int, d: int) -> int:
    """floor(log10(n/d)) for n, d > 0, whether or not n/d is reduced (only its value is compared)."""
    e = (n.bit_length() - d.bit_length()) * 30103 // 100000  # about log10(2) per bit: corrected below
    while not _at_least_power(n, d, e):
        e -= 1
    while _at_least_power(n, d, e + 1):
        e += 1
    return e


def _decimal(x: Fraction, digits: int, up: bool) -> Fraction:
    """x > 0 rounded to ``digits`` significant decimal digits, upwards or downwards (:func:`_decimal_of`)."""
    return _decimal_of(x.numerator, x.denominator, digits, up)


def _decimal_of(n: int, d: int, digits: int, up: bool) -> Fraction:
    """n/d > 0 (n, d > 0, not necessarily reduced) rounded to ``digits`` significant decimal digits, upwards or
    downwards, in integers: ceil or floor of n 10^k / d over 10^k (k = digits - 1 - floor(log10 n/d))."""
    k = digits - 1 - _exponent10_of(n, d)
    if k >= 0:
        scale = 10**k
        return Fraction(-((-n * scale) // d) if up else (n * scale) // d, scale)
    scale = 10 ** (-k)
    return Fraction((-((-n) // (d * scale)) if up else n // (d * scale)) * scale)


def round_down(x: Fraction, digits: int = DIGITS) -> Fraction:
    """The largest decimal with ``digits`` significant digits that is <= x."""
    x = Fraction(x)
    if x == 0:
        return x
    if x < 0:
        return -round_up(-x, digits)
    return _decimal(x, digits, up=False)


def round_up(x: Fraction, digits: int = DIGITS) -> Fraction:
    """The smallest decimal with ``digits`` significant digits that is >= x."""
    x = Fraction(x)
    if x == 0:
        return x
    if x < 0:
        return -round_down(-x, digits)
    return _decimal(x, digits, up=True)


def round_up_quotient(n: int, d: int, digits: int = DIGITS) -> Fraction:
    """``round_up(Fraction(n, d), digits)`` for integers n and d != 0, without reducing n/d first.

    The rounding reads only the value n/d, so the gcd that ``Fraction`` would take of two long products is skipped
    (the dwell recursion rounds one such sum per changing sample, tens of thousands per scenario).
    """
    if d == 0:
        raise ZeroDivisionError(f"round_up_quotient: {n}/0")
    if d < 0:
        n, d = -n, -d
    if n == 0:
        return Fraction(0)
    if n < 0:
        return -_decimal_of(-n, d, digits, up=False)
    return _decimal_of(n, d, digits, up=True)


def _check_nonnegative(x: Fraction, name: str) -> Fraction:
    x = Fraction(x)
    if x < 0:
        raise ParameterError(f"{name} must be >= 0, got {x}")
    return x


def sqrt_lower(x: Fraction, digits: int = DIGITS) -> Fraction:
    """A rational r with 0 <= r <= sqrt(x) (r^2 <= x holds exactly), ``digits`` significant digits."""
    x = _check_nonnegative(x, "sqrt argument")
    if x == 0:
        return x
    m = digits - 1 - _exponent10(x) // 2  # decimal places of the result
    if m >= 0:
        return Fraction(math.isqrt(math.floor(x * 10 ** (2 * m))), 10**m)
    return Fraction(math.isqrt(math.floor(x / 10 ** (-2 * m))) * 10 ** (-m))


def sqrt_upper(x: Fraction, digits: int = DIGITS) -> Fraction:
    """A rational r with r >= sqrt(x) (r^2 >= x holds exactly), ``digits`` significant digits."""
    x = _check_nonnegative(x, "sqrt argument")
    if x == 0:
        return x
    r = sqrt_lower(x, digits)
    if r * r == x:
        return r
    m = digits - 1 - _exponent10(x) // 2
    step = Fraction(1, 10**m) if m >= 0 else Fraction(10 ** (-m))
    r += step  # isqrt(n) + 1 > sqrt(n + 1) >= the true root on this grid
    assert r * r >= x
    return r


def pow_upper(x: Fraction, n: int, digits: int = 30) -> Fraction:
    """A rational >= x^n for 0 <= x and integer n >= 0, by squaring with upward rounding.

    Every partial product is rounded up to ``digits`` significant digits, so the result
    is an upper bound (all factors are >= 0) whose size does not grow with n.
    """
    x = _check_nonnegative(x, "base")
    if isinstance(n, bool) or not isinstance(n, int) or n < 0:
        raise ParameterError(f"exponent must be a non-negative integer, got {n!r}")
    result, base = Fraction(1), x
    while n:
        if n & 1:
            result = round_up(result * base, digits)
        n >>= 1
        if n:
            base = round_up(base * base, digits)
    return result


def pow_upper_at_most(x: Fraction, n: int, bound: Fraction, digits: int = 30) -> bool:
    """``pow_upper(x, n, digits) <= bound``: the same answer, computed with numbers no longer than ``bound``'s square.

    Why: an exponent read from a file (a dwell of up to 1e12 samples) makes pow_upper's result a number of billions
    of digits (0.99^(1e12) is 10^(-4.4e9)), though the comparison is decided long before.

    pow_upper(x, n) is monotone in n: non-increasing for x < 1, non-decreasing for x > 1. (With R the upward
    rounding, b_0 = x and b_(k+1) = R(b_k^2), pow_upper folds acc -> R(acc b_k) over the set bits k of n. For n
    even, n + 1 starts the fold from R(x) instead of 1; for n = H + 2^t - 1, n + 1 replaces the partial product q_t
    of bits 0..t-1 by b_t, and q_t >= b_t for x < 1 (q_1 = R(x) >= R(x^2) = b_1, q_(t+1) = R(q_t b_t) >= R(b_t^2)),
    q_t <= b_t for x > 1 alike.) The loop's squared bases are b_k = pow_upper(x, 2^k) with 2^k <= n (k >= 1), so
    for x < 1 the answer is True once one of them is <= bound, and for x > 1 False once one is > bound. Until then
    every base, and every partial product pow_upper(x, m) >= b_k (m < 2^k), lies beyond bound^2 on x's side.
    """
    x = _check_nonnegative(x, "base")
    if isinstance(n, bool) or not isinstance(n, int) or n < 0:
        raise ParameterError(f"exponent must be a non-negative integer, got {n!r}")
    bound = Fraction(bound)
    shrinking = x < 1  # x = 0 or 1: every squared base is x itself
    result, base = Fraction(1), x
    while n:
        if n & 1:
            result = round_up(result * base, digits)
        n >>= 1
        if n:
            base = round_up(base * base, digits)
            if (base <= bound) == shrinking:  # x < 1: proved <= bound; x > 1: proved > bound
                return shrinking
    return result <= bound


def pow_lower(x: Fraction, n: int, digits: int = 30) -> Fraction:
    """A rational <= x^n for 0 <= x and integer n >= 0 (squaring with downward rounding)."""
    x = _check_nonnegative(x, "base")
    if isinstance(n, bool) or not isinstance(n, int) or n < 0:
        raise ParameterError(f"exponent must be a non-negative integer, got {n!r}")
    result, base = Fraction(1), x
    while n:
        if n & 1:
            result = round_down(result * base, digits)
        n >>= 1
        if n:
            base = round_down(base * base, digits)
    return result


__all__ = [
    "DIGITS",
    "round_down",
    "round_up",
    "round_up_quotient",
    "sqrt_lower",
    "sqrt_upper",
    "pow_upper",
    "pow_upper_at_most",
    "pow_lower",
]
