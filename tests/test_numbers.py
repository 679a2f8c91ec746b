"""Exact parsing of user numbers (certify.numbers): a table of good and bad inputs."""

from fractions import Fraction

import pytest

from certify.errors import CertifyError, ParameterError
from certify.numbers import arb_midpoint, format_exact, interval, parse_exact, positive


@pytest.mark.parametrize(
    "text, expected",
    [
        ("1e-4", Fraction(1, 10000)),
        ("1/10000", Fraction(1, 10000)),
        ("0.1", Fraction(1, 10)),
        ("10", Fraction(10)),
        (0.1, Fraction(1, 10)),
        (4, Fraction(4)),
        (Fraction(3, 7), Fraction(3, 7)),
        (" 2.5 ", Fraction(5, 2)),
    ],
)
def test_parse_exact_reads_the_decimal_not_the_binary_float(text, expected):
    assert parse_exact(text, "x") == expected


@pytest.mark.parametrize("bad", ["nan", "inf", "-inf", float("nan"), float("inf"), "abc", "", None, True, [1], "1/0"])
def test_parse_exact_rejects_non_finite_and_non_numbers_naming_the_parameter(bad):
    with pytest.raises(ParameterError, match="Tc"):
        parse_exact(bad, "Tc")


@pytest.mark.parametrize("bad", ["0", "-1", "-1e-4", 0.0])
def test_positive_rejects_zero_and_negative(bad):
    with pytest.raises(ParameterError, match=r"k1 must be > 0"):
        positive(bad, "k1")


def test_errors_are_value_errors():
    assert issubclass(CertifyError, ValueError)


@pytest.mark.parametrize("lo, hi", [("4", "0.1"), ("1", "1"), ("0", "4"), ("-1", "4")])
def test_interval_rejects_reversed_empty_and_non_positive(lo, hi):
    with pytest.raises(ParameterError, match="rho"):
        interval(lo, hi)


def test_format_exact_round_trips():
    for x in [Fraction(1, 10000), Fraction(10), Fraction(-3, 7)]:
        assert Fraction(format_exact(x)) == x


# one syntax, one parser: ASCII decimal and rational text only (Fraction, int and float alone take all of these)
NOT_ASCII_NUMBERS = [
    "\uff11\uff10",  # fullwidth 10
    "\u0661\u0660",  # Arabic-Indic 10
    "\u0968",  # Devanagari 2
    "1_0",  # an underscore (Python's literal syntax)
    "1_0/3",
    "1e1_0",
    "\u00a010",  # a no-break space: only ASCII blanks may surround a number
    "1\u20090",
    "\U0001d7cf",  # mathematical bold digit one
    "1e\uff14",
    "1/\u0662",
]


@pytest.mark.parametrize("text", NOT_ASCII_NUMBERS)
def test_only_ascii_decimal_and_rational_syntax_is_a_number(text):
    from certify.numbers import finite_float, parameter, parse_integer

    for parse in (parse_exact, parameter, finite_float):
        with pytest.raises(ParameterError, match="ASCII digits"):
            parse(text, "k1")
    with pytest.raises(ParameterError, match="ASCII digits"):
        parse_integer(text, "--degree")


@pytest.mark.parametrize("text", ["10", " 10 ", "\t1e-4\n", "+1/3", "-0.5", ".5", "5.", "1E+3", "007"])
def test_ascii_numbers_with_ascii_blanks_are_read_exactly(text):
    assert parse_exact(text, "x") == Fraction(text.strip())


@pytest.mark.parametrize("value", [b"10", bytearray(b"10"), memoryview(b"10")])
def test_bytes_are_not_numbers(value):
    from certify.numbers import finite_float, parse_integer

    for parse in (parse_exact, finite_float, parse_integer):
        with pytest.raises(ParameterError, match="k1 must be"):
            parse(value, "k1")


def test_parse_integer_ranges_and_types():
    from certify.numbers import parse_integer

    assert parse_integer(" 12 ", "--degree", 2, 12) == 12 and parse_integer(-3, "n") == -3
    for bad, needle in [("13", r"in \[2, 12\]"), ("1.0", "ASCII digits"), (4.0, "got float"), (True, "got bool")]:
        with pytest.raises(ParameterError, match=needle):
            parse_integer(bad, "--degree", 2, 12)


@pytest.mark.parametrize(
    "flag_type, text", [("seconds", "\uff15"), ("seconds", "1_0"), ("positive_int", "\u0664"), ("integer", "1_000")]
)
def test_argparse_types_use_the_same_rule(flag_type, text):
    import argparse

    from certify.cli import arguments

    with pytest.raises(argparse.ArgumentTypeError):
        getattr(arguments, flag_type)(text)


def test_arb_midpoint_is_the_exact_binary_rational():
    from flint import arb

    assert arb_midpoint(arb("0.75")) == Fraction(3, 4)  # m 2^e with e < 0
    assert arb_midpoint(arb(2**70 + 2**20)) == 2**70 + 2**20  # e > 0: an integer beyond a double's 53 bits
    assert arb_midpoint(arb(-5) / 2**40) == Fraction(-5, 2**40)
    ball = arb("1.5 +/- 0.25")  # the radius is stored rounded outwards: the ends are at or beyond 1.25 and 1.75
    lo, hi = arb_midpoint(ball.lower()), arb_midpoint(ball.upper())
    assert Fraction(5, 4) - Fraction(1, 10**8) < lo <= Fraction(5, 4) and Fraction(7, 4) <= hi < Fraction(
        7, 4
    ) + Fraction(1, 10**8)
