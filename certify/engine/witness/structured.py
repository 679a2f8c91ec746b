"""A structured switching witness for (Ad): block lengths, interval ends and a radius proved in ball arithmetic.

The witness claims: the product Pi = A_d(rho_last)^{n_last} ... A_d(rho_first)^{n_first} of
(Ad), every rho_i in [rho_L, rho_U], has an eigenvalue of modulus >= r with a rational r > 1, so
the periodic switching sequence diverges and no certificate of any kind exists for arbitrary
switching on [rho_L, rho_U].  The claim is re-checkable from the witness's data alone (system,
interval, blocks, r) by :func:`confirm_witness`: it rebuilds the exact rational A_d(rho_i) and
repeats the proof of :mod:`certify.engine.witness.radius_proof` (ball product by repeated squaring, Schur-Cohn
with every comparison certain), whose cost does not grow with the digits of rho or the length.

JSON: the keys of :class:`certify.engine.switching.SwitchingWitness` (``rho``, ``blocks``,
``length``, ``spectral_radius``, ``growth_per_step``, ``proved_radius_at_least``) plus ``schema``,
``kind``, ``system`` (the paper's k1, k2, Tc) or ``family`` (A0, A1 of any affine family: the blocks are then
powers of its vertex matrices A(rho_i)), ``proof`` {``method``, ``precision_bits``} and ``search`` (informative).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from certify.engine.affine import AffineSystem
from certify.engine.certificate import family_json, read_family
from certify.engine.exact_fields import exact_field, integer_field, require
from certify.engine.family import rho_interval
from certify.engine.switching import SwitchingWitness
from certify.engine.system import SampledSystem
from certify.engine.witness.radius_proof import METHOD, prove_radius_at_least
from certify.errors import CertifyError

SCHEMA = "certify.switching-witness/2"


class WitnessFormatError(CertifyError):
    """A witness file or object does not follow ``certify.switching-witness/2``."""


@dataclass(frozen=True)
class StructuredWitness(SwitchingWitness):
    """A :class:`SwitchingWitness` (same fields, same JSON keys) whose radius is proved in ball arithmetic.

    ``radius`` is a rational r > 1 with rho(product) >= r, proved at ``precision_bits``;
    ``spectral_radius``/``growth_per_step`` are estimates (floats, may be inf for huge products).
    """

    system: SampledSystem | AffineSystem
    precision_bits: int
    method: str = METHOD
    search: Mapping[str, Any] = field(default_factory=dict, compare=False, hash=False)

    @property
    def pattern(self) -> tuple[tuple[int, int], ...]:
        """The blocks with letters 0 = rho_L, 1 = rho_U (other rho values: no letter), for seeding searches."""
        letters = {self.rho[0]: 0, self.rho[1]: 1}
        return tuple((letters[r], n) for r, n in self.blocks if r in letters)

    def to_json(self) -> dict[str, Any]:
        out = super().to_json()
        for key in ("spectral_radius", "growth_per_step"):  # JSON has no infinity
            out[key] = out[key] if isinstance(out[key], float) and math.isfinite(out[key]) else None
        out.update(
            {
                "schema": SCHEMA,
                "kind": "structured",
                **_system_json(self.system),
                "proof": {"method": self.method, "precision_bits": self.precision_bits},
                "search": dict(self.search),
            }
        )
        return out

    @classmethod
    def from_json(cls, obj: Any) -> StructuredWitness:
        """Parse a witness object strictly (exact numbers); defects raise WitnessFormatError naming the field."""
        E = WitnessFormatError
        system = _read_system(obj)
        rho = require(obj, "rho", "", E)
        if not isinstance(rho, list) or len(rho) != 2:
            raise E(f"rho must be a list [rho_L, rho_U], got {rho!r}")
        try:
            lo, hi = rho_interval(system, exact_field(rho[0], "rho[0]", E), exact_field(rho[1], "rho[1]", E), "rho")
        except CertifyError as exc:
            raise E(str(exc)) from None
        blocks_obj = require(obj, "blocks", "", E)
        if not isinstance(blocks_obj, list) or not blocks_obj:
            raise E("blocks must be a non-empty list of [rho, repetitions]")
        blocks = []
        for i, b in enumerate(blocks_obj):
            if not isinstance(b, list) or len(b) != 2:
                raise E(f"blocks[{i}] must be [rho, repetitions], got {b!r}")
            blocks.append((exact_field(b[0], f"blocks[{i}][0]", E), integer_field(b[1], f"blocks[{i}][1]", E, 1)))
        radius = exact_field(require(obj, "proved_radius_at_least", "", E), "proved_radius_at_least", E)
        proof = obj.get("proof", {})
        bits = (
            integer_field(proof.get("precision_bits", 128), "proof.precision_bits", E, 32)
            if isinstance(proof, dict)
            else 128
        )
        return cls(
            rho=(lo, hi),
            blocks=tuple(blocks),
            length=sum(n for _, n in blocks),
            spectral_radius=math.nan,
            growth_per_step=math.nan,
            radius=radius,
            system=system,
            precision_bits=min(bits, 1 << 16),
        )


def _system_json(system: SampledSystem | AffineSystem) -> dict[str, Any]:
    """The system a witness is about: {"system": {k1, k2, Tc}} for the paper's loop, {"family": {A0, A1}} else."""
    if isinstance(system, AffineSystem):
        return {"family": family_json(system)}
    return {"system": system.as_dict()}


def _read_system(obj: Any) -> SampledSystem | AffineSystem:
    E = WitnessFormatError
    if isinstance(obj, dict) and "family" in obj:
        if "system" in obj:
            raise E("a witness is about either 'system' (the paper's loop) or 'family', not both")
        try:
            return read_family(obj["family"])
        except CertifyError as exc:
            raise E(str(exc)) from None
    system_obj = require(obj, "system", "", E)
    gains = [exact_field(require(system_obj, k, "system", E), f"system.{k}", E) for k in ("k1", "k2", "Tc")]
    try:
        return SampledSystem(*gains)
    except CertifyError as exc:
        raise E(f"system: {exc}") from None


def witness_problems(witness: SwitchingWitness) -> list[str]:
    """Why the witness's data cannot support its claim (empty if the shape is right; the proof is separate)."""
    problems = []
    lo, hi = witness.rho
    if not witness.radius > 1:
        problems.append(f"the claimed radius {witness.radius} is not > 1")
    if not witness.blocks:
        problems.append("no blocks")
    for r, n in witness.blocks:
        if not lo <= r <= hi:
            problems.append(f"block rho = {r} is outside [{lo}, {hi}]")
        if int(n) != n or n < 1:
            problems.append(f"block length {n} is not a positive integer")
    if witness.length != sum(n for _, n in witness.blocks):
        problems.append(f"length {witness.length} is not the sum of the block lengths")
    return problems


def confirm_witness(witness: StructuredWitness, *, max_bits: int = 8192) -> bool:
    """Re-prove the witness from its data alone: exact A_d(rho) of (Ad), ball product, Schur-Cohn on p(r z)."""
    if witness_problems(witness):
        return False
    blocks = [(witness.system.A_exact(r), int(n)) for r, n in witness.blocks]
    return (
        prove_radius_at_least(blocks, witness.radius, start_bits=witness.precision_bits, max_bits=max_bits) is not None
    )


def confirm_witness_json(obj: Any) -> bool:
    """:func:`confirm_witness` on a decoded JSON object (malformed: WitnessFormatError)."""
    return confirm_witness(StructuredWitness.from_json(obj))


__all__ = [
    "SCHEMA",
    "StructuredWitness",
    "WitnessFormatError",
    "confirm_witness",
    "confirm_witness_json",
    "witness_problems",
]
