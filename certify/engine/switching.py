"""Switching refutation, as data: a witness (an endpoint product with spectral radius > 1) and a threshold.

If some finite product Pi = A_d(rho_{i_m}) ... A_d(rho_{i_1}) of endpoint matrices has spectral
radius > 1, the periodic switching sequence diverges, so no certificate of *any* kind exists for
arbitrary switching on [rho_L, rho_U].  certify has one way to find and prove such a product:
:mod:`certify.engine.witness` (a float search ranks candidates; the exact rational A_d(rho_i) are
multiplied in ball arithmetic and Schur-Cohn on charpoly(r z) proves a root of modulus >= r > 1 with
every comparison certain).  Its witnesses are :class:`certify.engine.witness.structured.StructuredWitness`,
a subclass of :class:`SwitchingWitness` with the same JSON keys.  (A second path, exact Fraction
products confirmed by Jury's test, was removed: it proved the same claims, but its cost grew with the
length and the digits of the product, minutes where the ball path takes seconds.)
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction
from typing import Any

from certify.display import Displayed
from certify.numbers import format_exact


@dataclass(frozen=True, repr=False)
class SwitchingWitness(Displayed):
    """An endpoint switching sequence whose product has spectral radius >= ``radius`` > 1 (proved).

    ``blocks`` lists (rho, repetitions) applied in order (first block first), so the
    product is A_d(rho_last)^{n_last} ... A_d(rho_first)^{n_first}.  ``radius`` is a
    rational r > 1 for which the characteristic polynomial of the exact product has a root of
    modulus >= r (proved by :mod:`certify.engine.witness.radius_proof`).
    """

    rho: tuple[Fraction, Fraction]
    blocks: tuple[tuple[Fraction, int], ...]
    length: int
    spectral_radius: float
    growth_per_step: float
    radius: Fraction

    def to_json(self) -> dict[str, Any]:
        return {
            "rho": [format_exact(r) for r in self.rho],
            "blocks": [[format_exact(r), n] for r, n in self.blocks],
            "length": self.length,
            "spectral_radius": self.spectral_radius,
            "growth_per_step": self.growth_per_step,
            "proved_radius_at_least": format_exact(self.radius),
        }


@dataclass(frozen=True, repr=False)
class RefutationThreshold(Displayed):
    """The rho end at which a search found a proved switching witness, with the other end fixed.

    Upper (rho_L fixed): every [rho_L, rho_U'] with rho_U' >= ``rho_hi`` contains the witness's endpoint
    matrices in its convex hull (A_d is affine in rho), so it is refuted too.  Lower (rho_U fixed): every
    [rho_L', rho_U] with rho_L' <= ``rho_lo``.  ``bracket`` = (no witness found, witness found).  Beyond
    ``bracket[0]`` nothing is claimed.
    """

    rho_lo: Fraction
    rho_hi: Fraction
    witness: SwitchingWitness
    bracket: tuple[Fraction, Fraction]
    iterations: int

    def to_json(self) -> dict[str, Any]:
        return {
            "rho_L": format_exact(self.rho_lo),
            "rho_U": format_exact(self.rho_hi),
            "rho_U_float": float(self.rho_hi),
            "bracket": [format_exact(b) for b in self.bracket],
            "witness": self.witness.to_json(),
            "iterations": self.iterations,
        }


__all__ = ["SwitchingWitness", "RefutationThreshold"]
