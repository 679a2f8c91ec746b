"""The two kinds of proved bound on a joint spectral radius, and the protocol of upper-bound strategies.

* :class:`LowerBound` -- JSR >= value because a product Pi of length k of the set has
  rho(Pi) >= value^k, proved in ball arithmetic as rho(product of A_i / value) >= 1
  (:func:`certify.engine.witness.radius_proof.prove_growth_at_least`); JSR >= rho(Pi)^{1/k} for every product.
* :class:`UpperBound` -- JSR <= value by an exactly verified certificate of some strategy
  (a common quadratic norm, a lifted one, later the SOS certificates of ``certify.engine.sos.solve*``).

An :class:`UpperBoundStrategy` proposes (``bound``, may use a solver) and re-checks (``check``:
exact arithmetic only, from the certificate data alone).  The JSR engine tries a list of them.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any, Protocol, runtime_checkable

from certify.engine.jsr.matrix_set import MatrixSet
from certify.engine.witness.block_search import Pattern
from certify.numbers import format_exact, json_upper_float, lower_bound_float


@dataclass(frozen=True)
class LowerBound:
    """JSR >= ``value``.  ``pattern`` = ((matrix index, repetitions), ...), first applied first;
    its product Pi has rho(Pi) >= value^length (proved at ``precision_bits``).  value = 0 (no
    product) is the trivial bound."""

    value: Fraction
    pattern: Pattern = ()
    precision_bits: int | None = None
    method: str = ""

    @property
    def length(self) -> int:
        return sum(n for _, n in self.pattern)

    def to_json(self) -> dict[str, Any]:
        return {
            "value": format_exact(self.value),
            "value_float": lower_bound_float(self.value),
            "product": [[i, n] for i, n in self.pattern],
            "length": self.length,
            "claim": "rho(product) >= value^length, proved as rho(product of A_i / value) >= 1"
            if self.pattern
            else "JSR >= 0",
            "precision_bits": self.precision_bits,
            "method": self.method,
        }


@dataclass(frozen=True)
class UpperBound:
    """JSR <= ``value``, by the certificate of strategy ``strategy`` (degree of its Lyapunov function)."""

    value: Fraction
    strategy: str
    degree: int
    certificate: Mapping[str, Any] = field(default_factory=dict, compare=False, hash=False)
    seconds: float = 0.0

    def to_json(self) -> dict[str, Any]:
        return {
            "value": format_exact(self.value),
            "value_float": json_upper_float(self.value),
            "strategy": self.strategy,
            "degree": self.degree,
            "certificate": dict(self.certificate),
            "seconds": self.seconds,
        }


@runtime_checkable
class UpperBoundStrategy(Protocol):
    """Proposes an upper bound (``bound``; None if it finds none) and re-checks one exactly (``check``)."""

    name: str
    degree: int

    def bound(self, matrices: MatrixSet, hint: float | None = None) -> UpperBound | None:
        """``hint``: a float lower estimate of the JSR (to scale the search), or None."""
        ...

    def check(self, matrices: MatrixSet, upper: UpperBound) -> bool:
        """Exact re-verification of ``upper`` for ``matrices`` from its certificate data alone."""
        ...


__all__ = ["LowerBound", "UpperBound", "UpperBoundStrategy"]
