"""``certify interval --system FILE``: the parts of the command that differ for a user's affine family.

The family A(rho) = A0 + rho A1 comes from a system file (:mod:`certify.engine.system_file`, JSON or TOML).
Everything else is the paper's command: the class ladder, ``--class``, ``--delta``, ``--rho``, ``--out``, the
same human and JSON output.  What differs, and only here:

* **rho.**  Any real with |rho| <= 1e9 (the paper's rho = a alphahat is > 0).  The interval: ``--rho LO HI``, else
  the file's ``rho`` (decided when lo < hi, the start of the search when lo = hi), else a search from rho_L = 0.
* **The frozen interval** is the stable piece of {rho : A(rho) Schur} holding rho_L, exactly, from the Schur-Cohn
  guardian polynomials (:mod:`certify.engine.frozen_affine`); its ``upper`` is a rational upper bound of the
  piece's end (every interval reaching it holds a frozen A(rho) that is not Schur).  Past
  :data:`certify.engine.frozen_affine.EXACT_FROZEN_MAX_STATES` states the piece is reported in floats only
  (``exact: false``; no refuted-from end is claimed from it).
* **Names.**  A(rho) instead of A_d(rho) of (Ad), the Schur-Cohn test instead of Jury's conditions.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from fractions import Fraction

from certify.engine.affine import AffineSystem
from certify.engine.family import frozen_lower_cap, rho_point
from certify.engine.frozen_affine import EXACT_FROZEN_MAX_STATES, RootInterval, frozen_set, stable_range_float
from certify.engine.system_file import SystemFile, load_system
from certify.errors import ParameterError
from certify.numbers import PARAMETER_MAX, format_exact

PAPER_FLAGS = ("k1", "k2", "Tc")


def load(args) -> SystemFile:
    """The system file of ``--system``; the paper's gain flags do not apply to it."""
    given = [f"--{flag}" for flag in PAPER_FLAGS if getattr(args, flag) is not None]
    if given:
        raise ParameterError(f"--system takes the loop from its file; drop {', '.join(given)}")
    return load_system(args.system)


def ends(system: AffineSystem, file_rho, args) -> tuple[Fraction, Fraction | None]:
    """(rho_L, rho_U or None) of a family: the flags first, then the file's rho (see the module docstring)."""
    if args.rho is not None and (args.rho_lo is not None or args.rho_hi is not None):
        raise ParameterError("give either --rho LO HI or --rho-lo/--rho-hi, not both")
    if args.rho is not None:
        (lo_text, hi_text), lo_flag, hi_flag = args.rho, "--rho LO", "--rho HI"
    elif args.rho_lo is not None or args.rho_hi is not None:
        lo_text, hi_text, lo_flag, hi_flag = args.rho_lo or "0", args.rho_hi, "--rho-lo", "--rho-hi"
    elif file_rho is not None:
        lo, hi = file_rho
        return lo, (hi if hi > lo else None)
    else:
        lo_text, hi_text, lo_flag, hi_flag = "0", None, "--rho-lo", "--rho-hi"
    lo = rho_point(system, lo_text, lo_flag)
    hi = None if hi_text is None else rho_point(system, hi_text, hi_flag)
    if hi is not None and hi <= lo and not args.lower:
        raise ParameterError(f"{hi_flag} must be > {lo_flag}, got [{lo_text}, {hi_text}]")
    return lo, hi


def _end_text(end: RootInterval | None, sign: str) -> str:
    return f"{sign}oo" if end is None else end.text()


@dataclass(frozen=True)
class FamilyFrozen:
    """The frozen-stable piece of a family around rho_L, shaped as the paper's FrozenInterval's JSON."""

    pieces: tuple[tuple[str, str], ...]
    pieces_float: tuple[tuple[float, float], ...]
    upper: str | None  # a rational upper bound of the piece's upper end (None: unbounded, empty or float only)
    upper_float: float | None
    exact: bool

    def to_json(self) -> dict:
        finite = lambda x: x if math.isfinite(x) else None  # JSON has no infinity: null, and "oo" in ``pieces``
        return {
            "pieces": [list(p) for p in self.pieces],
            "pieces_float": [[finite(lo), finite(hi)] for lo, hi in self.pieces_float],
            "upper": self.upper,
            "upper_float": self.upper_float,
            "boundary_conditions": [],
            "method": "Schur-Cohn guardians" if self.exact else "float guardian roots (not exact)",
            "exact": self.exact,
        }


def frozen(system: AffineSystem, rho_lo: Fraction) -> FamilyFrozen:
    """The stable piece holding rho_L (empty when A(rho_L) is not Schur): exact up to 8 states, floats past that."""
    if system.n > EXACT_FROZEN_MAX_STATES:
        lo, hi = stable_range_float(system, rho_lo)
        if lo == hi:
            return FamilyFrozen((), (), None, None, False)
        return FamilyFrozen(
            ((f"{lo:.10g}", f"{hi:.10g}"),), ((lo, hi),), None, hi if math.isfinite(hi) else None, False
        )
    piece = frozen_set(system).piece_containing(rho_lo)
    if piece is None:
        return FamilyFrozen((), (), None, None, True)
    left, right = piece
    floats = (-math.inf if left is None else float(left), math.inf if right is None else float(right))
    upper = None if right is None else format_exact(right.hi)
    return FamilyFrozen(
        ((_end_text(left, "-"), _end_text(right, "")),), (floats,), upper, None if right is None else floats[1], True
    )


def lower_stop(system: AffineSystem, rho_lo: Fraction, rho_hi: Fraction) -> Fraction:
    """Where the witness search below rho_L* stops: just past the frozen lower end, else 10^6 |rho_L| below."""
    cap = frozen_lower_cap(system, rho_hi)
    if math.isfinite(cap):
        return max(Fraction(f"{cap - 1e-3 * max(abs(cap), 1.0):.6e}"), -PARAMETER_MAX)
    return max(rho_lo - 10**6 * max(abs(rho_lo), Fraction(1)), -PARAMETER_MAX)


def pieces_line(fi: dict) -> str:
    """The frozen piece for people: each end a decimal of 8 digits, "~" where it is an irrational root."""

    def end(text: str, value: float | None, sign: str) -> str:
        if value is None:
            return f"{sign}oo"
        return f"{value:.8g}" if text.lstrip("-").replace("/", "").replace(".", "").isdigit() else f"~{value:.8g}"

    return " U ".join(
        f"({end(a, lo, '-')}, {end(b, hi, '')})" for (a, b), (lo, hi) in zip(fi["pieces"], fi["pieces_float"])
    )


def system_json(system: AffineSystem) -> dict:
    """The ``system`` field of the output: the family's exact content, its size and name."""
    return {"n": system.n, "name": system.name, **system.to_json()}


def system_line(s: dict) -> str:
    label = f" ({s['name']})" if s.get("name") else ""
    names = f", states {', '.join(s['states'])}" if s.get("states") else ""
    return f"system           A(rho) = A0 + rho A1, n = {s['n']}{label}{names}"


__all__ = ["FamilyFrozen", "frozen", "ends", "load", "lower_stop", "system_json", "system_line"]
