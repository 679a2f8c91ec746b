"""Exact numbers: the single entry point from user text to ``Fraction``.

Gains, sample periods and interval ends are parsed from their decimal strings
straight into :class:`fractions.Fraction` ("1e-4" is exactly 1/10000, not the
binary float nearest to it).  Floats are only for solvers and plots.  All
validation that names a parameter lives here, so every constructor reports bad
input the same way.

**The one syntax of a number in text** (:data:`NUMBER_SYNTAX`), wherever certify reads one (flags,
config values, certificate and matrix-file fields, sweep rows, the Python API): ASCII only, a
decimal ``[+-]digits[.digits][e[+-]digits]`` or a rational ``[+-]digits/digits``, with ASCII blanks
around it.  ``Fraction``, ``int`` and ``float`` alone would also take ``'１０'``, ``'١٠'`` or
``'1_0'``; none of those is a number here.  Integers (:func:`parse_integer`) are ASCII digits with
an optional sign.  Bytes are not text: they are refused, never decoded.
"""

from __future__ import annotations

import math
import re
import sys
from fractions import Fraction
from numbers import Rational
from typing import Any

from certify.errors import ParameterError

Exact = Fraction

#: The one size cap of every exact number certify reads (flags, configs, certificates): at most
#: MAX_DIGITS digits in its numerator and in its denominator, and a decimal exponent of at most
#: MAX_DIGITS.  Fraction("1e-999999999") would build a billion-digit integer (a hang); 400 digits is
#: far beyond any solver output (14 significant digits) and keeps every exact product printable.
MAX_DIGITS = 400
_EXPONENT = re.compile(r"[eE]\s*([+-]?\d+)")
_MAX_TEXT = 2 * MAX_DIGITS + 16  # "p/q" with two MAX_DIGITS-digit parts, a sign, a point and an exponent

#: The supported domain of a system parameter (k1, k2, Tc, rho, a, L, u_max, ...): a positive number in
#: [PARAMETER_MIN, PARAMETER_MAX] with at most PARAMETER_DIGITS digits in its reduced numerator and
#: denominator.  Outside it the float solvers and plots cannot represent the problem faithfully (1e400
#: overflows, Tc = 1e-300 underflows Tc^2 k1 k2), and a 1500-digit gain makes exact arithmetic crawl.
PARAMETER_MIN = Fraction(1, 10**9)
PARAMETER_MAX = Fraction(10**9)
PARAMETER_DIGITS = 40


#: ASCII digits only ([0-9], never \\d, which matches every Unicode digit); no underscores, no blanks inside
_DIGITS = "[0-9]+"
NUMBER_SYNTAX = re.compile(
    rf"[+-]?(?:(?:{_DIGITS}(?:\.[0-9]*)?|\.{_DIGITS})(?:[eE][+-]?{_DIGITS})?|{_DIGITS}/{_DIGITS})"
)
INTEGER_SYNTAX = re.compile(rf"[+-]?{_DIGITS}")
#: the blanks allowed around a number (ASCII only: str.strip() would also drop U+00A0 and U+2009)
BLANKS = " \t\n\r\f\v"
_BYTES = (bytes, bytearray, memoryview)


def check_size(text: str, name: str, error: type[Exception] = ParameterError) -> None:
    """Reject oversized numeric text before parsing it (see MAX_DIGITS); ``error`` names ``name``."""
    text = text.strip(BLANKS)
    if len(text) > _MAX_TEXT:
        raise error(f"{name} has {len(text)} characters; at most {_MAX_TEXT} are supported")
    match = _EXPONENT.search(text)
    if match and abs(int(match.group(1))) > MAX_DIGITS:
        raise error(f"{name} has decimal exponent {match.group(1)}; |exponent| <= {MAX_DIGITS} is supported")


def check_parsed_size(x: Fraction, name: str, error: type[Exception] = ParameterError) -> Fraction:
    """``x`` unless its numerator or denominator has more than MAX_DIGITS digits."""
    limit = 10**MAX_DIGITS
    if abs(x.numerator) >= limit or x.denominator >= limit:
        raise error(f"{name} has more than {MAX_DIGITS} digits in its numerator or denominator")
    return x


def parse_exact(value: Any, name: str) -> Fraction:
    """Return ``value`` as an exact ``Fraction``; ``name`` appears in errors.

    Accepts ``str`` in :data:`NUMBER_SYNTAX` ("10", "1e-4", "1/10000", "0.1"), ``int``, ``Fraction`` and
    finite ``float`` (read through its shortest decimal repr, so 0.1 -> 1/10:
    that is what the user typed).  Rejects bool, bytes, NaN, infinity and anything else.
    """
    if isinstance(value, bool):
        raise ParameterError(f"{name} must be a number, got the boolean {value!r}")
    if isinstance(value, _BYTES):
        raise ParameterError(f"{name} must be a number or a str, got {type(value).__name__} {_shown(value)}")
    if isinstance(value, Fraction):
        return value
    if isinstance(value, Rational):
        return Fraction(int(value.numerator), int(value.denominator))
    if isinstance(value, float):
        if not math.isfinite(value):
            raise ParameterError(f"{name} must be finite, got {value!r}")
        return Fraction(repr(float(value)))  # float(): numpy 2's repr of np.float64 is 'np.float64(0.1)'
    if isinstance(value, str):
        return _parse_text(value, name)
    # numpy scalars and the like: go through float, then its repr.
    if not hasattr(type(value), "__float__"):
        raise ParameterError(f"{name} must be a number, got {type(value).__name__} {_shown(value)}")
    try:
        as_float = float(value)
    except (TypeError, ValueError, OverflowError):
        raise ParameterError(f"{name} must be a number, got {type(value).__name__} {_shown(value)}") from None
    return parse_exact(as_float, name)


def _checked_syntax(value: str, name: str) -> str:
    """``value`` without its ASCII blanks, if it is in :data:`NUMBER_SYNTAX` (and no 'p/0'); else ParameterError."""
    text = value.strip(BLANKS)
    if len(text) <= _MAX_TEXT and NUMBER_SYNTAX.fullmatch(text) and not re.fullmatch(r".*/0+", text):
        return text
    if len(text) > _MAX_TEXT:
        check_size(text, name)  # the length message
    raise ParameterError(
        f"{name} must be a finite decimal or fraction in ASCII digits such as '1e-4' or '1/10000', "
        f"got {_shown(value)!r}"
    )


def _parse_text(value: str, name: str) -> Fraction:
    text = _checked_syntax(value, name)
    check_size(text, name)  # the decimal exponent, before Fraction builds a huge integer
    return check_parsed_size(Fraction(text), name)


def parse_integer(value: Any, name: str, minimum: int | None = None, maximum: int | None = None) -> int:
    """An integer from an ``int`` or from ASCII digits with an optional sign (:data:`INTEGER_SYNTAX`), in
    [minimum, maximum] when given; ``name`` appears in errors.  ``int()`` alone would take '４' and '1_0'."""
    if isinstance(value, bool) or not isinstance(value, (int, str)):  # bytes are neither
        raise ParameterError(f"{name} must be an integer, got {type(value).__name__} {_shown(value)}")
    if isinstance(value, str):
        text = value.strip(BLANKS)
        if len(text) > MAX_DIGITS or not INTEGER_SYNTAX.fullmatch(text):
            raise ParameterError(f"{name} must be an integer in ASCII digits, got {_shown(value)!r}")
        value = int(text)
    if (minimum is not None and value < minimum) or (maximum is not None and value > maximum):
        if maximum is None:
            allowed = f">= {minimum}"
        else:
            allowed = f"<= {maximum}" if minimum is None else f"in [{minimum}, {maximum}]"
        raise ParameterError(f"{name} must be an integer {allowed}, got {_shown(value)}")
    return int(value)


def _shown(value: Any) -> str:
    """A value as the user would recognise it, at most 40 characters."""
    text = (
        value.strip(BLANKS)
        if isinstance(value, str)
        else short_text(value)
        if isinstance(value, Fraction)
        else repr(value)
    )
    return text if len(text) <= 40 else text[:37] + "..."


def parameter(value: Any, name: str) -> Fraction:
    """A system parameter, exactly, inside the supported domain (see PARAMETER_MIN ... PARAMETER_DIGITS).

    Every flag, config key and certificate field that names a gain, a sample period, a rho end, a plant
    gain or an observer gain goes through here, so every entry point rejects the same inputs the same way.
    """
    x = parse_exact(value, name)
    if x <= 0:
        raise ParameterError(f"{name} must be > 0, got {_shown(value)}")
    if not PARAMETER_MIN <= x <= PARAMETER_MAX:
        raise ParameterError(f"{name} = {_shown(value)} is outside the supported range [1e-9, 1e9]")
    limit = 10**PARAMETER_DIGITS
    if abs(x.numerator) >= limit or x.denominator >= limit:
        raise ParameterError(
            f"{name} = {_shown(value)} has more than {PARAMETER_DIGITS} digits; at most "
            f"{PARAMETER_DIGITS} are supported"
        )
    return x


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
    """A finite float for numerical (non-certifying) code paths; text follows :data:`NUMBER_SYNTAX`."""
    if isinstance(value, bool):
        raise ParameterError(f"{name} must be a number, got the boolean {value!r}")
    if isinstance(value, _BYTES):
        parse_exact(value, name)  # refused there, in the same words
    if isinstance(value, str):
        if value.strip(BLANKS).lstrip("+-").lower() in ("nan", "inf", "infinity"):  # what float() alone would take
            raise ParameterError(f"{name} must be finite, got {_shown(value)!r}")
        text = _checked_syntax(value, name)
        # float() of decimal text rounds once (1e400 -> inf, refused below); a rational goes through Fraction
        x = _float_or_inf(Fraction(text)) if "/" in text else float(text)
        if not math.isfinite(x):
            raise ParameterError(f"{name} must be finite, got {_shown(value)!r}")
        return x
    try:
        x = float(value)
    except (TypeError, ValueError, OverflowError):
        raise ParameterError(f"{name} must be a number, got {_shown(value)}") from None
    if not math.isfinite(x):
        raise ParameterError(f"{name} must be finite, got {value!r}")
    return x


def interval(lo: Any, hi: Any, name: str = "rho") -> tuple[Fraction, Fraction]:
    """An exact interval 0 < lo < hi inside the supported domain; reversed or non-positive ends are errors."""
    lo_x = parse_exact(lo, f"{name} lower end")
    hi_x = parse_exact(hi, f"{name} upper end")
    if lo_x <= 0:
        raise ParameterError(f"{name} lower end must be > 0, got {format_exact(lo_x)}")
    parameter(lo_x, f"{name} lower end")
    parameter(hi_x, f"{name} upper end")
    if hi_x <= lo_x:
        raise ParameterError(
            f"{name} interval must satisfy lower < upper, got [{format_exact(lo_x)}, {format_exact(hi_x)}]"
        )
    return lo_x, hi_x


def arb_midpoint(x: Any) -> Fraction:
    """The midpoint of an Arb ball (python-flint ``arb``) as the exact rational m 2^e it is: midpoints are binary
    floats.  Of ``x.lower()`` or ``x.upper()`` (exact balls), it is that end of ``x``."""
    mantissa, exponent = (int(v) for v in x.mid().man_exp())
    return Fraction(mantissa * 2**exponent) if exponent >= 0 else Fraction(mantissa, 2 ** (-exponent))


def format_exact(x: Fraction) -> str:
    """The shortest exact text for ``x``: "10", "1/10000"; parses back with ``Fraction``."""
    return str(x.numerator) if x.denominator == 1 else f"{x.numerator}/{x.denominator}"


def format_optional(x: Fraction | None) -> str | None:
    """:func:`format_exact`, None for None (an optional field of a certificate's JSON)."""
    return None if x is None else format_exact(x)


def decimal_text(x: Fraction) -> str:
    """A readable exact name: the finite decimal when there is one ("0.0001"), else "p/q"."""
    den = x.denominator
    twos = fives = 0
    while den % 2 == 0:
        den //= 2
        twos += 1
    while den % 5 == 0:
        den //= 5
        fives += 1
    if den != 1:
        return format_exact(x)
    digits = max(twos, fives)
    if digits == 0:
        return str(x.numerator)
    scaled = abs(x.numerator) * (10**digits // x.denominator)
    text = str(scaled).rjust(digits + 1, "0")
    sign = "-" if x < 0 else ""
    return f"{sign}{text[:-digits]}.{text[-digits:]}"


def _round_significant(x: Fraction, digits: int, upward: bool) -> Fraction:
    """x rounded to ``digits`` significant decimal digits towards +inf (upward) or -inf, exactly."""
    if x == 0:
        return x
    mag = abs(x)
    # e = floor(log10 |x|), exactly, from the integer lengths (no float: |x| may be beyond the float range)
    e = len(str(mag.numerator)) - len(str(mag.denominator))
    if Fraction(10) ** e > mag:
        e -= 1
    elif Fraction(10) ** (e + 1) <= mag:
        e += 1
    scale = Fraction(10) ** (digits - 1 - e)
    scaled = x * scale
    m = -((-scaled.numerator) // scaled.denominator) if upward else scaled.numerator // scaled.denominator
    return Fraction(m) / scale


def _decimal_string(x: Fraction, digits: int) -> str:
    """A short decimal for an x with at most ``digits`` significant digits ("352157.4", "1.140385e-06")."""
    if x == 0:
        return "0"
    text = f"{x.numerator / x.denominator:.{digits}g}" if abs(x) < 10**300 and abs(x) > Fraction(1, 10**300) else None
    if text is not None and Fraction(text) == x:
        return text
    # beyond the float range (or a float repr that is not x itself): write it out exactly in scientific form
    mag = abs(x)
    e = len(str(mag.numerator)) - len(str(mag.denominator))
    while Fraction(10) ** e > mag:
        e -= 1
    while Fraction(10) ** (e + 1) <= mag:
        e += 1
    # x has at most ``digits`` significant digits, so its mantissa is a finite decimal
    return f"{decimal_text(x / Fraction(10) ** e)}e{e:+03d}"


def format_lower_bound(x: Fraction | float, digits: int = 8) -> str:
    """A proved lower bound for people: rounded *down* to ``digits`` significant digits (352157.4083 -> "352157.4")."""
    return _decimal_string(_round_significant(Fraction(x), digits, upward=False), digits)


def format_upper_bound(x: Fraction | float, digits: int = 8) -> str:
    """A proved upper bound for people: rounded *up* to ``digits`` significant digits (0.99998788 -> "0.99998789")."""
    return _decimal_string(_round_significant(Fraction(x), digits, upward=True), digits)


def lower_bound_float(x: Fraction) -> float:
    """The largest float <= x (a lower bound that stays a lower bound as a JSON float)."""
    f = _float_or_inf(x)
    if not math.isfinite(f):  # beyond the float range: inf is too large, the largest float is below x
        return f if f < 0 else sys.float_info.max
    return f if Fraction(f) <= x else math.nextafter(f, -math.inf)


def upper_bound_float(x: Fraction) -> float:
    """The smallest float >= x (an upper bound that stays an upper bound as a JSON float)."""
    f = _float_or_inf(x)
    if not math.isfinite(f):
        return f if f > 0 else -sys.float_info.max
    return f if Fraction(f) >= x else math.nextafter(f, math.inf)


def json_upper_float(x: Fraction) -> float | None:
    """:func:`upper_bound_float` for a JSON document: None beyond the float range (JSON has no infinity)."""
    f = upper_bound_float(x)
    return f if math.isfinite(f) else None


def _float_or_inf(x: Fraction) -> float:
    try:
        return float(x)
    except OverflowError:
        return math.inf if x > 0 else -math.inf


def format_value(x: Fraction | float | None, digits: int = 6) -> str:
    """A number for people, nearest rounding (for estimates and exact values, never for bounds)."""
    if x is None:
        return "n/a"
    if isinstance(x, Fraction):
        if x.denominator == 1 and abs(x) < 10**digits:
            return str(x.numerator)
        x = _float_or_inf(x)
    return f"{float(x):.{digits}g}"


def short_text(x: Fraction) -> str:
    """Exact and short, for people: "0.1", "1e-09", "66.4827", or "p/q" when x has no finite decimal.

    Parses back to exactly ``x`` (``Fraction(short_text(x)) == x``).
    """
    text = decimal_text(x)
    if "/" in text or len(text) <= 12:
        return text
    significant = len(text.replace("-", "").replace(".", "").strip("0"))
    return _decimal_string(x, significant)
