"""The sampled closed loop of the structured student: A_d(rho) of (Ad).

A :class:`SampledSystem` holds the exact gains k1, k2 and sample period Tc and
evaluates A_d(rho) = I + Tc F(rho) (eq. Ad) from the sympy derivation in
``certify.derivations.recursion``, shipped as ``certify.derived``: the matrix is never typed in here.  Exact
evaluation (``Fraction`` in, ``Fraction`` out) feeds the certificate checks;
float evaluation feeds solvers and plots.
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction
from typing import Any

import numpy as np

from certify import derived
from certify.engine.affine import AffineSystem
from certify.engine.linalg import ExactMatrix
from certify.numbers import decimal_text, format_exact, parameter, positive


def _reshape3(entries: tuple[Any, ...]) -> tuple[Any, ...]:
    return tuple(tuple(entries[3 * i : 3 * i + 3]) for i in range(3))


def _exact3(entries: tuple[Any, ...]) -> ExactMatrix:
    # sympy prints integer entries as int literals; make every entry a Fraction.
    return _reshape3(tuple(Fraction(x) for x in entries))


#: The solver's coordinates of the paper loop: eta = S xi = [e_k, w_k, w_k - w_{k-1}] (S integer, an involution)
#: and J = diag(1, 1, 0), the Tc -> 0 limit of S A_d S^-1 (certify.engine.lmi, "Modelling decisions")
PAPER_COORDINATES = (
    ((1, 0, 0), (0, 1, 0), (0, 1, -1)),
    ((1, 0, 0), (0, 1, 0), (0, 1, -1)),
    ((1, 0, 0), (0, 1, 0), (0, 0, 0)),
)


def _exact3x3(M: tuple[tuple[int, ...], ...]) -> ExactMatrix:
    return tuple(tuple(Fraction(x) for x in row) for row in M)


_PAPER_COORDINATES_EXACT: tuple[ExactMatrix, ExactMatrix, ExactMatrix] = (
    _exact3x3(PAPER_COORDINATES[0]),
    _exact3x3(PAPER_COORDINATES[1]),
    _exact3x3(PAPER_COORDINATES[2]),
)

#: The paper's gains and sample period (Section 6), as exact decimal text: the one place they are typed.
PAPER_GAINS = {"k1": "10", "k2": "100", "Tc": "1e-4"}


@dataclass(frozen=True)
class SampledSystem:
    """Gains k1, k2 > 0 and sample period Tc > 0, held exactly.

    Construct from decimal strings to keep them exact:
    ``SampledSystem("10", "100", "1e-4")``.  Floats are read through their
    shortest repr (0.1 -> 1/10).
    """

    k1: Fraction
    k2: Fraction
    Tc: Fraction

    def __init__(self, k1: Any, k2: Any, Tc: Any):
        object.__setattr__(self, "k1", parameter(k1, "k1"))
        object.__setattr__(self, "k2", parameter(k2, "k2"))
        object.__setattr__(self, "Tc", parameter(Tc, "Tc"))

    @classmethod
    def paper(cls) -> SampledSystem:
        """k1 = 10, k2 = 100, Tc = 1e-4 s (Section 6)."""
        return cls(PAPER_GAINS["k1"], PAPER_GAINS["k2"], PAPER_GAINS["Tc"])

    # exact -------------------------------------------------------------
    def A_exact(self, rho: Any) -> ExactMatrix:
        """A_d(rho) of (Ad) with exact rational entries."""
        r = positive(rho, "rho")
        return _exact3(derived.A_d_entries(self.k1, self.k2, self.Tc, r))

    def F_exact(self, rho: Any) -> ExactMatrix:
        """F(rho) = (A_d(rho) - I)/Tc with exact rational entries."""
        r = positive(rho, "rho")
        return _exact3(derived.F_entries(self.k1, self.k2, self.Tc, r))

    # float -------------------------------------------------------------
    def A(self, rho: float) -> np.ndarray:
        """A_d(rho) in floating point (for solvers and plots, never for verdicts)."""
        r = float(rho)
        return np.array(derived.A_d_entries(float(self.k1), float(self.k2), float(self.Tc), r), dtype=float).reshape(
            3, 3
        )

    def F(self, rho: float) -> np.ndarray:
        r = float(rho)
        return np.array(derived.F_entries(float(self.k1), float(self.k2), float(self.Tc), r), dtype=float).reshape(3, 3)

    def affine(self) -> AffineSystem:
        """A_d(rho) of (Ad) as the affine family A0 + rho A1 (A0 = A_d(0), A1 = A_d(1) - A_d(0), exactly),
        with the solver hints of the paper path: scale Tc and the coordinates eta = [e, w, w - w_prev]."""
        at = [_exact3(derived.A_d_entries(self.k1, self.k2, self.Tc, Fraction(r))) for r in (0, 1)]
        A1 = tuple(tuple(b - a for a, b in zip(r0, r1)) for r0, r1 in zip(*at))
        return AffineSystem(
            at[0],
            A1,
            states=("e", "w", "w_prev"),
            name=f"(Ad) k1={decimal_text(self.k1)} k2={decimal_text(self.k2)} Tc={decimal_text(self.Tc)}",
            scale=self.Tc,
            coordinates=_PAPER_COORDINATES_EXACT,
        )

    # the interface every system of the engine offers (certify.engine.affine.AffineSystem offers the same) ------
    @property
    def n(self) -> int:
        """The state dimension: xi = [e_k, w_k, w_{k-1}] of (augrec)."""
        return 3

    @property
    def scale(self) -> Fraction:
        """The time scale h of A_d(rho) = I + Tc F(rho): the sample period Tc (the solvers' margins are /Tc)."""
        return self.Tc

    @property
    def solver_coordinates(self) -> tuple[ExactMatrix, ExactMatrix, ExactMatrix]:
        """(S, S^-1, J) of the solvers' coordinates eta = S xi (:data:`PAPER_COORDINATES`), exact."""
        return _PAPER_COORDINATES_EXACT

    def vertices(self, lo: Any, hi: Any) -> tuple[ExactMatrix, ExactMatrix]:
        """A_d(lo), A_d(hi): the vertices of the segment {A_d(rho) : rho in [lo, hi]} ((Ad) is affine in rho)."""
        return self.A_exact(lo), self.A_exact(hi)

    def as_dict(self) -> dict[str, str]:
        """Exact strings, as the certificate schema stores them."""
        return {"k1": format_exact(self.k1), "k2": format_exact(self.k2), "Tc": format_exact(self.Tc)}

    def __repr__(self) -> str:
        # decimal text parses back exactly: SampledSystem(k1="10", k2="100", Tc="0.0001") is this system
        return (
            f'SampledSystem(k1="{decimal_text(self.k1)}", k2="{decimal_text(self.k2)}", Tc="{decimal_text(self.Tc)}")'
        )


__all__ = ["SampledSystem", "ExactMatrix", "PAPER_GAINS"]
