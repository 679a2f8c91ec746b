"""argparse types shared by the commands: each refuses bad text with one line naming what it expects."""
from __future__ import annotations

import argparse


def seconds(text: str) -> float:
    """A time budget in seconds, in (0, 86400]."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a number of seconds, got {text!r}") from None
    if not 0 < value <= 86400:
        raise argparse.ArgumentTypeError(f"must be in (0, 86400] seconds, got {text!r}")
    return value


def positive_int(text: str) -> int:
    """A positive integer (worker counts, point limits)."""
    try:
        n = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a positive integer, got {text!r}") from None
    if n < 1:
        raise argparse.ArgumentTypeError(f"must be a positive integer, got {text!r}")
    return n


__all__ = ["seconds", "positive_int"]
