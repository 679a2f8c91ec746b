"""delta_max(rho_U): the largest rate bound with an exactly verified certificate, and the curve over rho_U.

For fixed [rho_L, rho_U] the admissible rho sequences shrink as delta does, so a certificate for
delta certifies every smaller delta: the certified deltas form an interval [0, delta_max) or
[0, delta_max], found by bisection (:func:`certify.engine.bisection.bisect`).  Every probe is a
solve *and* an exact check (the check of a rate certificate costs a few hundredths of a second), so
the reported delta always carries an exactly verified certificate of exactly that delta.

* delta >= rho_U - rho_L is arbitrary switching: if it is certified, delta_max is unbounded;
* delta = 0 (frozen rho) is certifiable iff A_d(rho) is Schur on I (for a fine enough grid);
  beyond the frozen limit 1 + (1 - Tc k1)/(Tc k2) nothing is certified at any delta.

A :class:`certify.engine.budget.Budget` bounds the search; a spent budget leaves a wider bracket,
never a wrong one.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

from certify.engine.bisection import bisect, round_digits
from certify.engine.budget import Budget
from certify.engine.frozen import frozen_schur_exact
from certify.engine.rate.certificate import RateCertificate
from certify.engine.rate.check import RateVerification
from certify.engine.rate.decide import attempt
from certify.engine.rate.solve import DEFAULT_CELLS
from certify.engine.system import SampledSystem
from certify.numbers import format_exact, format_optional, format_value, interval

#: relative width of the final delta bracket (the solver's margin resolves about this much)
DELTA_REL_WIDTH = 1e-3
#: significant digits of a bisection point delta written into a certificate
DELTA_DIGITS = 6
#: fractions of rho_U - rho_L probed (largest first) to find a first certified delta > 0
START_FRACTIONS = (Fraction(1, 10), Fraction(1, 100), Fraction(1, 10**3), Fraction(1, 10**4), Fraction(1, 10**6))


@dataclass(frozen=True)
class RateSearch:
    """delta_max on [rho_L, rho_U]: ``delta`` is exactly certified (``certificate``, ``verification``).

    ``unbounded``: delta = rho_U - rho_L (arbitrary switching) is certified.  ``bracket`` =
    (certified, failed) where the bisection stopped; ``delta`` None: not even delta = 0 was certified.
    """

    system: SampledSystem
    rho: tuple[Fraction, Fraction]
    delta: Fraction | None
    unbounded: bool
    certificate: Any | None
    verification: Any | None
    bracket: tuple[Fraction, Fraction] | None
    probes: int
    seconds: float
    cells: int
    stopped: str = ""

    @property
    def certified(self) -> bool:
        return self.verification is not None and self.verification.valid

    @property
    def rate_per_second(self) -> Fraction | None:
        """delta / Tc: the certified bound on |d rho/dt| in 1/s."""
        return None if self.delta is None else self.delta / self.system.Tc

    def to_json(self) -> dict[str, Any]:
        f = format_optional
        return {
            "rho": [f(r) for r in self.rho],
            "rho_U_float": float(self.rho[1]),
            "delta": f(self.delta),
            "delta_float": None if self.delta is None else float(self.delta),
            "unbounded": self.unbounded,
            "rate_per_second_float": None if self.rate_per_second is None else float(self.rate_per_second),
            "bracket": None if self.bracket is None else [f(b) for b in self.bracket],
            "probes": self.probes,
            "seconds": self.seconds,
            "cells": self.cells,
            "certificate_sha256": None if self.certificate is None else self.certificate.sha256(),
            "stopped": self.stopped or None,
        }

    def __repr__(self) -> str:
        lo, hi = (format_value(r, 8) for r in self.rho)
        if self.delta is None:
            return f"<RateSearch [{lo}, {hi}]: nothing certified, {self.probes} probes, {self.seconds:.1f} s>"
        what = (
            "unbounded (arbitrary switching certified)"
            if self.unbounded
            else f"delta_max >= {format_value(self.delta, 6)}"
        )
        return f"<RateSearch [{lo}, {hi}]: {what}, {self.probes} probes, {self.seconds:.1f} s>"


Found = tuple[RateCertificate, RateVerification]
Probe = Callable[[Fraction], Found | None]


def _probe(system: SampledSystem, rho: tuple[Fraction, Fraction], cells: int) -> Probe:
    def probe(delta: Fraction) -> Found | None:
        _, cert, check = attempt(system, rho, delta, cells)
        return (cert, check) if cert is not None and check is not None and check.valid else None

    return probe


def _first_certified(
    probe: Probe, width: Fraction, budget: Budget | None
) -> tuple[Fraction | None, Found | None, Fraction, int]:
    """(good, value, bad, probes): the largest delta of width * START_FRACTIONS that is certified, else delta = 0."""
    bad, probes = width, 0
    for fraction in START_FRACTIONS:
        if budget is not None and budget.expired("rate bracketing"):
            break
        probes += 1
        delta = width * fraction
        if (found := probe(delta)) is not None:
            return delta, found, bad, probes
        bad = delta
    probes += 1
    found = probe(Fraction(0))
    return (Fraction(0), found, bad, probes) if found is not None else (None, None, bad, probes)


def delta_max(
    system: SampledSystem,
    rho_lo: Any,
    rho_hi: Any,
    cells: int = DEFAULT_CELLS,
    rel_width: float = DELTA_REL_WIDTH,
    budget: Budget | None = None,
) -> RateSearch:
    """The largest exactly certified rate bound delta (per sample) on [rho_lo, rho_hi] (bisection on delta)."""
    start = time.perf_counter()
    rho = interval(rho_lo, rho_hi, "rho")
    width = rho[1] - rho[0]

    def result(
        delta: Fraction | None,
        unbounded: bool,
        found: Found | None,
        bracket: tuple[Fraction, Fraction] | None,
        probes: int,
    ) -> RateSearch:
        cert, check = found if found is not None else (None, None)
        stopped = budget.reason() if budget is not None and budget.spent_in else ""
        return RateSearch(
            system, rho, delta, unbounded, cert, check, bracket, probes, time.perf_counter() - start, cells, stopped
        )

    if not all(frozen_schur_exact(system, r) for r in rho):
        return result(None, False, None, None, 0)  # a frozen-unstable end: refuted at every delta
    probe = _probe(system, rho, cells)
    if (found := probe(width)) is not None:
        return result(width, True, found, None, 1)
    good, found, bad, probes = _first_certified(probe, width, budget)
    if good is None:
        return result(None, False, None, None, probes + 1)
    if good == 0:  # only frozen rho is certified: below width * 1e-6 a bisection would only halve towards 0
        return result(good, False, found, (good, bad), probes + 1)
    good, bad, value, probes = bisect(
        good, bad, probe, rel_width=rel_width, digits=DELTA_DIGITS, midpoint="mixed", steps=probes + 1, budget=budget
    )
    return result(good, False, value if value is not None else found, (good, bad), probes)


@dataclass(frozen=True)
class RateCurve:
    """delta_max against rho_U for one rho_L: the data of the figure (:mod:`certify.engine.rate.figure`)."""

    system: SampledSystem
    rho_lo: Fraction
    searches: tuple[RateSearch, ...]
    frozen_limit: Fraction

    def figure_data(self) -> dict[str, Any]:
        """Plain lists for plotting: rho_U, delta_max (None: nothing certified), unbounded flags, failed ends."""
        return {
            "rho_L": float(self.rho_lo),
            "Tc": float(self.system.Tc),
            "frozen_limit": float(self.frozen_limit),
            "rho_U": [float(s.rho[1]) for s in self.searches],
            "delta_max": [None if s.delta is None else float(s.delta) for s in self.searches],
            "rate_per_second": [None if s.rate_per_second is None else float(s.rate_per_second) for s in self.searches],
            "unbounded": [s.unbounded for s in self.searches],
            "failed": [None if s.bracket is None else float(s.bracket[1]) for s in self.searches],
        }

    def to_json(self) -> dict[str, Any]:
        return {
            "system": self.system.as_dict(),
            "rho_L": format_exact(self.rho_lo),
            "frozen_limit": format_exact(self.frozen_limit),
            "searches": [s.to_json() for s in self.searches],
        }


def frozen_limit(system: SampledSystem) -> Fraction:
    """1 + (1 - Tc k1)/(Tc k2): the end of the frozen Schur interval (0, .) of the paper's (Ad), exactly."""
    return 1 + (1 - system.Tc * system.k1) / (system.Tc * system.k2)


def default_rho_hi_values(system: SampledSystem, points: int = 12) -> list[Fraction]:
    """rho_U from 0.6 to 0.999 of the frozen limit, denser near it (short decimals)."""
    limit = float(frozen_limit(system))
    gaps = [
        0.4 * math.exp(math.log(0.001 / 0.4) * i / (points - 1)) for i in range(points)
    ]  # 0.4 .. 0.001 of the limit
    return [round_digits(limit * (1 - g), DELTA_DIGITS) for g in gaps]


def delta_max_curve(
    system: SampledSystem,
    rho_lo: Any,
    rho_hi_values: Sequence[Any] | None = None,
    cells: int = DEFAULT_CELLS,
    rel_width: float = DELTA_REL_WIDTH,
    budget: Budget | None = None,
) -> RateCurve:
    """delta_max for every rho_U of ``rho_hi_values`` (default :func:`default_rho_hi_values`)."""
    values = default_rho_hi_values(system) if rho_hi_values is None else rho_hi_values
    lo = interval(rho_lo, values[0], "rho")[0]
    searches = tuple(delta_max(system, lo, hi, cells, rel_width, budget) for hi in values)
    return RateCurve(system, lo, searches, frozen_limit(system))


__all__ = [
    "DELTA_REL_WIDTH",
    "RateCurve",
    "RateSearch",
    "default_rho_hi_values",
    "delta_max",
    "delta_max_curve",
    "frozen_limit",
]
