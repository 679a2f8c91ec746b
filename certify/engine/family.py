"""The systems the engine's certificate kinds accept: the paper's sampled loop or any affine family.

Every kind that is not tied to the paper's plant (the quadratic decision of (lmi) and its maximal interval,
the polynomial and rate-bounded classes, the frozen interval, the switching witnesses) reads a system through
one interface, offered by both :class:`certify.engine.system.SampledSystem` (A_d(rho) of (Ad), 3 states) and
:class:`certify.engine.affine.AffineSystem` (A(rho) = A0 + rho A1, 1 to 16 states):

    ``n``, ``A_exact(rho)``, ``A(rho)`` (floats, for solvers), ``vertices(lo, hi)``, ``scale`` (h), ``solver_coordinates``

Where the two differ, this module says how (and nothing else does):

* **rho.**  The paper's rho = a alphahat is > 0, within [1e-9, 1e9] (:func:`certify.numbers.interval`); a
  family's rho is any real with |rho| <= 1e9.
* **Names in messages.**  "A_d(rho)" and the "exact Jury test" of (jury) for the paper, "A(rho)" and the
  "exact Schur-Cohn test" (:mod:`certify.engine.schur`) for a family
  (:func:`certify.engine.frozen.frozen_schur_exact` decides both).
* **Frozen caps** of the searches (floats, never a verdict): the paper's closed-form end
  (:func:`certify.engine.frozen.frozen_upper_float`), a family's stable range around the fixed end
  (:func:`certify.engine.frozen_affine.stable_range_float`).
"""

from __future__ import annotations

import math
from fractions import Fraction
from functools import lru_cache
from typing import Any

from certify.engine.affine import AffineSystem
from certify.engine.frozen import frozen_upper_float
from certify.engine.frozen_affine import stable_range_float
from certify.engine.system import SampledSystem
from certify.errors import ParameterError
from certify.numbers import PARAMETER_MAX, format_exact, interval, parameter, parse_exact

System = SampledSystem | AffineSystem


def is_family(system: Any) -> bool:
    """Is ``system`` a general affine family (not the paper's loop)?"""
    return isinstance(system, AffineSystem)


def as_family(system: Any) -> AffineSystem:
    """An AffineSystem as is; the paper's SampledSystem as its affine family (:meth:`SampledSystem.affine`)."""
    if isinstance(system, AffineSystem):
        return system
    if isinstance(system, SampledSystem):
        return system.affine()
    raise TypeError(f"system must be a SampledSystem or an AffineSystem, got {type(system).__name__}")


def rho_point(system: Any, value: Any, name: str = "rho") -> Fraction:
    """One exact value of rho: > 0 for the paper's loop, any real with |rho| <= 1e9 for a family."""
    if not is_family(system):
        return parameter(value, name)
    x = parse_exact(value, name)
    if abs(x) > PARAMETER_MAX:
        raise ParameterError(f"{name} = {format_exact(x)} is outside the supported range [-1e9, 1e9] of a family's rho")
    if x == 0:
        return x
    return -parameter(-x, name) if x < 0 else parameter(x, name)  # the digit cap of every parameter


def rho_interval(system: Any, lo: Any, hi: Any, name: str = "rho") -> tuple[Fraction, Fraction]:
    """An exact interval lo < hi of rho for ``system`` (see the module docstring for the domains)."""
    if not is_family(system):
        return interval(lo, hi, name)
    a = rho_point(system, lo, f"{name} lower end")
    b = rho_point(system, hi, f"{name} upper end")
    if not a < b:
        raise ParameterError(f"{name} interval must satisfy lower < upper, got [{format_exact(a)}, {format_exact(b)}]")
    return a, b


def matrix_name(system: Any) -> str:
    """How messages name the system matrix: A_d (the paper's (Ad)) or A."""
    return "A" if is_family(system) else "A_d"


def frozen_test_name(system: Any) -> str:
    """The exact test that decides frozen stability of ``system`` (for messages)."""
    return "exact Schur-Cohn test" if is_family(system) else "exact Jury test"


def frozen_upper_cap(system: Any, lo: Fraction) -> float:
    """A float cap on rho_U for [lo, rho_U] (inf: none): past it A(rho_U) is not Schur.  Never a verdict."""
    if not is_family(system):
        upper = frozen_upper_float(system)
        return math.inf if upper is None else upper
    return _stable_range(system, lo)[1]


def frozen_lower_cap(system: Any, hi: Fraction) -> float:
    """A float cap on rho_L for [rho_L, hi] (-inf: none; the paper's loop: 0, always on its boundary)."""
    if not is_family(system):
        return 0.0
    return _stable_range(system, hi)[0]


@lru_cache(maxsize=256)  # the searches ask at every probe; systems are frozen dataclasses
def _stable_range(system: AffineSystem, rho: Fraction) -> tuple[float, float]:
    return stable_range_float(system, rho)


__all__ = [
    "System",
    "as_family",
    "frozen_lower_cap",
    "frozen_test_name",
    "frozen_upper_cap",
    "is_family",
    "matrix_name",
    "rho_interval",
    "rho_point",
]
