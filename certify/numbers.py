"""Exact numbers: the single entry point from user text to ``Fraction``.

Gains, sample periods and interval ends are parsed from their decimal strings
straight into :class:`fractions.Fraction` ("1e-4" is exactly 1/10000, not the
binary float nearest to it).  Floats are only for solvers and plots.  All
validation that names a parameter lives here, so every constructor reports bad
input the same way.
"""
from __future__ import annotations

import math
import re
from fractions import Fraction
from numbers import Rational
from typing import Any

from certify.errors import ParameterError

Exact = Fraction

#: The largest decimal exponent and digit count accepted in exact text.  Fraction("1e-999999999")
#: would build a billion-digit integer (a hang); 400 digits is far beyond any gain or sample period.
MAX_DIGITS = 400
_EXPONENT = re.compile(r"[eE]\s*([+-]?\d+)")


def check_size(text: str, name: str, error: type[Exception] = ParameterError) -> None:
    """Reject oversized numeric text before parsing it (see MAX_DIGITS); ``error`` names ``name``."""
    text = text.strip()
    if len(text) > 4 * MAX_DIGITS:
        raise error(f"{name} has {len(text)} characters; at most {4 * MAX_DIGITS} are supported")
    match = _EXPONENT.search(text)
    if match and abs(int(match.group(1))) > MAX_DIGITS:
        raise error(f"{name} has decimal exponent {match.group(1)}; |exponent| <= {MAX_DIGITS} is supported")


def parse_exact(value: Any, name: str) -> Fraction:
    """Return ``value`` as an exact ``Fraction``; ``name`` appears in errors.

    Accepts ``str`` ("10", "1e-4", "1/10000", "0.1"), ``int``, ``Fraction`` and
    finite ``float`` (read through its shortest decimal repr, so 0.1 -> 1/10:
    that is what the user typed).  Rejects bool, NaN, infinity and anything else.
    """
    if isinstance(value, bool):
        raise ParameterError(f"{name} must be a number, got the boolean {value!r}")
    if isinstance(value, Fraction):
        return value
    if isinstance(value, Rational):
        return Fraction(int(value.numerator), int(value.denominator))
    if isinstance(value, float):
        if not math.isfinite(value):
            raise ParameterError(f"{name} must be finite, got {value!r}")
        return Fraction(repr(value))
    if isinstance(value, str):
        text = value.strip()
        check_size(text, name)
        try:
            return Fraction(text)
        except (ValueError, ZeroDivisionError):
            raise ParameterError(
                f"{name} must be a finite decimal or fraction such as '1e-4' or '1/10000', got {value!r}"
            ) from None
    # numpy scalars and the like: go through float, then its repr.
    try:
        as_float = float(value)
    except (TypeError, ValueError):
        raise ParameterError(f"{name} must be a number, got {type(value).__name__} {value!r}") from None
    return parse_exact(as_float, name)


def positive(value: Any, name: str) -> Fraction:
    """Parse ``value`` exactly and require it to be > 0."""
    x = parse_exact(value, name)
    if x <= 0:
        raise ParameterError(f"{name} must be > 0, got {format_exact(x)}")
    return x


def nonnegative(value: Any, name: str) -> Fraction:
    """Parse ``value`` exactly and require it to be >= 0."""
    x = parse_exact(value, name)
    if x < 0:
        raise ParameterError(f"{name} must be >= 0, got {format_exact(x)}")
    return x


def finite_float(value: Any, name: str) -> float:
    """A finite float for numerical (non-certifying) code paths."""
    if isinstance(value, bool):
        raise ParameterError(f"{name} must be a number, got the boolean {value!r}")
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise ParameterError(f"{name} must be a number, got {value!r}") from None
    if not math.isfinite(x):
        raise ParameterError(f"{name} must be finite, got {value!r}")
    return x


def interval(lo: Any, hi: Any, name: str = "rho") -> tuple[Fraction, Fraction]:
    """An exact interval 0 < lo < hi; reversed or non-positive ends are errors."""
    lo_x = parse_exact(lo, f"{name} lower end")
    hi_x = parse_exact(hi, f"{name} upper end")
    if lo_x <= 0:
        raise ParameterError(f"{name} lower end must be > 0, got {format_exact(lo_x)}")
    if hi_x <= lo_x:
        raise ParameterError(
            f"{name} interval must satisfy lower < upper, got [{format_exact(lo_x)}, {format_exact(hi_x)}]"
        )
    return lo_x, hi_x


def format_exact(x: Fraction) -> str:
    """The shortest exact text for ``x``: "10", "1/10000"; parses back with ``Fraction``."""
    return str(x.numerator) if x.denominator == 1 else f"{x.numerator}/{x.denominator}"
