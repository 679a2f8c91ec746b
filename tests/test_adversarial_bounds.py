"""Adversarial data for printing proved bounds and reading exact numbers (certify.numbers).

A proved lower bound printed with nearest rounding can be *above* what was proved (352157.4083
printed "352157.41"), and a proved upper bound can be printed below it; a float "bound" can be on
the wrong side by half an ulp.  The yardstick here is Python's ``decimal`` with ROUND_FLOOR /
ROUND_CEILING, which rounds the exact quotient correctly (not the code under test), and exact
``Fraction`` comparisons.  Inputs: values whose nearest rounding goes the wrong way, runs of 9s that
carry into a new decade, negative numbers (floor is away from zero), exact decimals (no rounding at
all), and numbers far beyond the float range.
"""

import math
from decimal import ROUND_CEILING, ROUND_FLOOR, Decimal, localcontext
from fractions import Fraction

import pytest
from _strategies import fractions
from hypothesis import given, settings
from hypothesis import strategies as st

from certify.errors import ParameterError
from certify.numbers import (
    check_size,
    decimal_text,
    format_exact,
    format_lower_bound,
    format_upper_bound,
    interval,
    lower_bound_float,
    nonnegative,
    parameter,
    parse_exact,
    positive,
    upper_bound_float,
)

F = Fraction


def reference(x: Fraction, digits: int, rounding) -> Fraction:
    """x rounded to ``digits`` significant digits in the direction ``rounding``, by decimal (exact quotient)."""
    with localcontext() as ctx:
        ctx.prec, ctx.rounding, ctx.Emax, ctx.Emin = digits, rounding, 10**6, -(10**6)
        return F(Decimal(x.numerator) / Decimal(x.denominator))


HARD = [
    F("352157.40836"),
    F("0.99999999999"),
    F("0.99998788") + F(1, 10**12),
    F(-1234567, 10**6),
    F(999999, 10**4),
    F(1000),
    F(5, 2),
    F(1, 3),
    F(-1, 3),
    F(2, 3) * F(10) ** -12,
    F(10) ** 400 * F(3, 2),
    F(1, 3) * F(10) ** -400,
    F(19999999, 10**7),
    F(-9999999999, 10**10),
    F(1) - F(1, 10**40),
]


@pytest.mark.parametrize("digits", [1, 3, 6, 8, 10])
@pytest.mark.parametrize("x", HARD, ids=[f"x{i}" for i in range(len(HARD))])
def test_printed_bounds_are_rounded_in_their_safe_direction(x, digits):
    low, high = format_lower_bound(x, digits), format_upper_bound(x, digits)
    assert F(low) == reference(x, digits, ROUND_FLOOR) <= x
    assert F(high) == reference(x, digits, ROUND_CEILING) >= x


@settings(max_examples=300, deadline=None)
@given(fractions(min_value=-(10**6), max_value=10**6, max_denominator=10**9), st.integers(1, 12), st.integers(-30, 30))
def test_printed_bounds_property(x, digits, exponent):
    x = x * F(10) ** exponent
    if x == 0:
        assert format_lower_bound(x, digits) == format_upper_bound(x, digits) == "0"
        return
    assert F(format_lower_bound(x, digits)) == reference(x, digits, ROUND_FLOOR)
    assert F(format_upper_bound(x, digits)) == reference(x, digits, ROUND_CEILING)


def test_nearest_rounding_would_print_a_false_bound_here():
    # the premise of the tests above, on the two numbers the engine prints most: lambda_min(P) of the
    # paper's P (a lower bound) and its gamma (an upper bound)
    lam, gam = F("352157.40836"), F("0.999832946642")
    assert F(f"{float(lam):.8g}") > lam and F(format_lower_bound(lam, 8)) < lam  # "352157.41" vs "352157.4"
    assert F(f"{float(gam):.10g}") < gam and F(format_upper_bound(gam, 10)) > gam
    assert format_lower_bound(lam, 8) == "352157.4" and format_upper_bound(gam, 10) == "0.9998329467"
    assert format_lower_bound(F(-1234567, 10**6), 3) == "-1.24" and format_upper_bound(F(-1234567, 10**6), 3) == "-1.23"
    assert format_lower_bound(F(10) ** 400 * F(3, 2), 5) == "1.5e+400"  # beyond the float range: exact text
    assert format_upper_bound(F(1, 3) * F(10) ** -400, 4) == "3.334e-401"


@pytest.mark.parametrize(
    "x", [F(1, 3), F(-1, 3), F(1, 10), F(2) ** -1074 / 3, F(10) ** 300 / 7, F(5, 4), F(-7, 8), F(0)]
)
def test_float_bounds_are_the_nearest_floats_on_the_safe_side(x):
    low, high = lower_bound_float(x), upper_bound_float(x)
    assert F(low) <= x <= F(high)
    assert F(math.nextafter(low, math.inf)) > x and F(math.nextafter(high, -math.inf)) < x or F(low) == x == F(high)
    if F(float(x)) == x:  # exactly a float: both bounds are that float
        assert low == high == float(x)


def test_float_bounds_below_the_float_range():
    tiny = F(1, 10**400)
    assert lower_bound_float(tiny) == 0.0 and upper_bound_float(tiny) == 5e-324
    assert lower_bound_float(-tiny) == -5e-324 and upper_bound_float(-tiny) == 0.0


def test_float_bounds_beyond_the_float_range():
    huge = F(10) ** 400
    assert lower_bound_float(huge) == 1.7976931348623157e308 and upper_bound_float(huge) == math.inf
    assert lower_bound_float(-huge) == -math.inf and upper_bound_float(-huge) == -1.7976931348623157e308


def test_exact_texts_parse_back_exactly():
    for x in (F(1, 10000), F(10), F(-3, 7), F(0), F(-1, 8), F(123456789, 1000), F(1, 3), F(-5, 2)):
        assert F(format_exact(x)) == x and F(decimal_text(x)) == x
    assert decimal_text(F(1, 10000)) == "0.0001" and decimal_text(F(-1, 8)) == "-0.125"
    assert decimal_text(F(5, 2)) == "2.5" and decimal_text(F(10)) == "10" and decimal_text(F(1, 3)) == "1/3"
    assert decimal_text(F(-1, 20)) == "-0.05" and decimal_text(F(1009, 10)) == "100.9"
    assert format_exact(F(1, 10000)) == "1/10000" and format_exact(F(-4)) == "-4"


@pytest.mark.parametrize(
    "text, value",
    [
        ("1e-4", F(1, 10000)),
        ("0.1", F(1, 10)),
        (0.1, F(1, 10)),
        ("1/3", F(1, 3)),
        ("1e-399", F(1, 10**399)),
        (F(2, 7), F(2, 7)),
        (7, F(7)),
        ("0.1000000000000000000001", F("0.1000000000000000000001")),
    ],
)
def test_parse_exact_reads_the_text_not_the_nearest_float(text, value):
    assert parse_exact(text, "x") == value


@pytest.mark.parametrize("bad", ["1e-401", "1e401", "1" * 401, "1/" + "3" * 401, "9" * 900, True, "nan", float("inf")])
def test_parse_exact_rejects_what_it_cannot_hold_exactly(bad):
    with pytest.raises(ParameterError, match="x"):
        parse_exact(bad, "x")


def test_parameter_domain_and_interval_ends():
    assert parameter("1e-9", "Tc") == F(1, 10**9) and parameter("1e9", "k1") == 10**9
    for bad in ("0", "-1", "1e-10", "1000000001", "1/" + "7" * 41, "1" * 41):
        with pytest.raises(ParameterError, match="Tc"):
            parameter(bad, "Tc")
    assert interval("0.1", "4") == (F(1, 10), F(4))
    for lo, hi in (("4", "0.1"), ("1", "1"), ("0", "1"), ("1e-10", "1"), ("1", "1e10")):
        with pytest.raises(ParameterError):
            interval(lo, hi)
    assert positive("1e-399", "x") == F(1, 10**399) and nonnegative("0", "x") == 0
    with pytest.raises(ParameterError):
        positive("0", "x")
    with pytest.raises(ParameterError):
        nonnegative("-1e-399", "x")
    check_size("1e-400", "x")  # the text check allows exponent 400 (the parsed value is checked separately)
    for text in ("1e-401", "1" * 1000):
        with pytest.raises(ParameterError):
            check_size(text, "x")


def test_parse_exact_reads_other_number_types_exactly():
    import numpy as np

    assert parse_exact(np.int64(7), "x") == 7 and parse_exact(np.float32(0.5), "x") == F(1, 2)
    assert parse_exact(True + 0, "x") == 1  # an int, not the boolean
    from decimal import Decimal as D

    assert parse_exact(D("0.25"), "x") == F(1, 4)  # not a Rational, not a float: through float(), exactly here
    with pytest.raises(ParameterError, match="^x must be a number, got list"):
        parse_exact([1], "x")


def test_size_and_domain_limits_are_exact_at_the_boundary():
    from certify.numbers import check_parsed_size

    assert check_parsed_size(F(10**400 - 1), "x") == 10**400 - 1
    assert check_parsed_size(F(1, 10**400 - 1), "x") == F(1, 10**400 - 1)
    for bad in (F(10**400), F(-(10**400)), F(1, 10**400)):
        with pytest.raises(ParameterError, match="more than 400 digits"):
            check_parsed_size(bad, "x")
    from certify.numbers import PARAMETER_DIGITS

    ok = F(10**PARAMETER_DIGITS - 1, 10 ** (PARAMETER_DIGITS - 1))  # 40 digits over 40 digits: in the domain
    assert parameter(ok, "x") == ok and parameter(F(1, 10**9), "x") == F(1, 10**9)
    for bad in (F(10**PARAMETER_DIGITS + 1, 10**PARAMETER_DIGITS), F(10**PARAMETER_DIGITS, 10**PARAMETER_DIGITS - 1)):
        with pytest.raises(ParameterError, match="more than 40 digits"):
            parameter(bad, "x")
    with pytest.raises(ParameterError, match="^x must be > 0"):
        parameter("0", "x")
    with pytest.raises(ParameterError, match="^rho lower end must be > 0, got 0"):
        interval("0", "1")
    with pytest.raises(ParameterError, match="^rho upper end = 10000000000 is outside"):
        interval("1", "1e10")
    with pytest.raises(ParameterError, match="^rho lower end must be a finite"):
        interval("abc", "1")
    with pytest.raises(ParameterError, match="^rho upper end must be a finite"):
        interval("1", "abc")
    with pytest.raises(ParameterError, match="^y lower end = .* is outside"):
        interval("1e-10", "1", "y")
    with pytest.raises(ParameterError, match="^k must be >= 0"):
        nonnegative("-1", "k")
    with pytest.raises(ParameterError, match="^k must be a finite"):
        nonnegative("abc", "k")
    with pytest.raises(ParameterError, match="^k must be a finite"):
        positive("abc", "k")
    from certify.numbers import _MAX_TEXT

    check_size("1" * _MAX_TEXT, "x")
    with pytest.raises(ParameterError):
        check_size("1" * (_MAX_TEXT + 1), "x")


@pytest.mark.parametrize(
    "x",
    [F(10) ** k for k in (-320, -300, -299, -1, 0, 1, 7, 299, 300, 301, 320)]
    + [-(F(10) ** 300), F(10) ** 300 + 1, F(10) ** 300 - 1, F(10) ** -300 * F(3, 2)],
)
def test_powers_of_ten_and_the_float_range_edges_print_exactly(x):
    for digits in (1, 6, 10):
        assert F(format_lower_bound(x, digits)) == reference(x, digits, ROUND_FLOOR)
        assert F(format_upper_bound(x, digits)) == reference(x, digits, ROUND_CEILING)
    assert F(format_lower_bound(x)) == reference(x, 8, ROUND_FLOOR)  # the default: 8 significant digits
    assert F(format_upper_bound(x)) == reference(x, 8, ROUND_CEILING)


def test_decimal_text_with_denominators_beyond_float_precision():
    x = F(3, 2**80)  # 80 halvings: a float division of the denominator would lose it
    assert F(decimal_text(x)) == x and F(decimal_text(F(7, 5**60))) == F(7, 5**60)
    assert decimal_text(F(0)) == "0" and decimal_text(-F(3, 2**80)).startswith("-0.")


def test_parse_exact_reads_numpy_float64():
    import numpy as np

    assert parse_exact(np.float64(0.1), "x") == F(1, 10)
