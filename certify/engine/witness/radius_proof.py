"""A rigorous lower bound on the spectral radius of an exact matrix product, in ball arithmetic.

Claim: rho(Pi) >= r for Pi = M_last^{n_last} ... M_first^{n_first} (exact rational M_i) and a
rational r > 0.  Proof: a ball enclosure of Pi (:func:`certify.engine.witness.ball_product.block_product`),
the ball characteristic polynomial p of that enclosure (Arb's ``charpoly``: it contains the exact
characteristic polynomial), and the Schur-Cohn test on p(r z) with every comparison certain
(:func:`certify.engine.witness.schur_cohn.root_of_modulus_at_least`): p(r z) has a root of modulus >= 1,
so Pi has an eigenvalue of modulus >= r.  Too wide balls leave the test undecided; the precision
is then doubled, up to a cap, so the cost stays O(log length) ball products per attempt.

:func:`prove_growth_at_least` states the claim per step: rho(Pi) >= g^length, proved as
rho(product of M_i / g) >= 1 on the exactly scaled matrices, so no astronomically large radius is
ever written down (the joint-spectral-radius lower bound of :mod:`certify.engine.jsr.enclosure`).
Float or approximate eigenvalues only choose which r (or g) to try; they never decide.
"""

from __future__ import annotations

import math
import time
from collections.abc import Sequence
from dataclasses import dataclass
from fractions import Fraction

from flint import acb_mat, arb, fmpq

from certify.engine.witness.ball_product import Block, block_product, shortest_decimal, working_precision
from certify.engine.witness.schur_cohn import root_of_modulus_at_least
from certify.numbers import arb_midpoint

METHOD = "arb ball product by repeated squaring; Schur-Cohn test on charpoly(r z), every comparison certain"
START_BITS = 128
MAX_BITS = 8192


@dataclass(frozen=True)
class RadiusProof:
    """rho(product of ``blocks``) >= ``radius``, proved at ``precision_bits`` (re-check: :func:`prove_radius_at_least`)."""

    radius: Fraction
    precision_bits: int
    estimate: float  # the spectral radius the approximate eigenvalues suggested (a hint, not a claim)
    method: str = METHOD


def _decide_at(blocks: Sequence[Block], radius: Fraction, bits: int) -> bool | None:
    with working_precision(bits):
        coefficients = block_product(blocks, bits).charpoly().coeffs()
        return root_of_modulus_at_least(coefficients, arb(fmpq(radius.numerator, radius.denominator)))


def prove_radius_at_least(
    blocks: Sequence[Block],
    radius: Fraction,
    *,
    start_bits: int = START_BITS,
    max_bits: int = MAX_BITS,
    deadline: float | None = None,
) -> int | None:
    """The precision (bits) at which rho(product) >= radius was proved, or None (not proved).

    Doubles the precision while the test is undecided; stops at ``max_bits``, at ``deadline``
    (a ``time.perf_counter()`` value), or as soon as the test proves the opposite.
    """
    if not radius > 0:
        return None
    bits = max(32, int(start_bits))
    while bits <= max_bits:
        verdict = _decide_at(blocks, radius, bits)
        if verdict is not None:
            return bits if verdict else None
        if deadline is not None and time.perf_counter() > deadline:
            return None
        bits *= 2
    return None


def radius_estimate(blocks: Sequence[Block], bits: int = START_BITS) -> arb | None:
    """max |eigenvalue| of the product's midpoint, from approximate eigenvalues (a hint; None if they fail).

    A ball midpoint, never converted to a Fraction here: a product of 10^9 steps can have a spectral
    radius of 10^(10^8), whose exact binary value would not fit in memory.
    """
    with working_precision(bits):
        product = block_product(blocks, bits)
        try:
            values = acb_mat(product).eig(algorithm="approx")
        except (ValueError, ZeroDivisionError):
            return None
        moduli = [abs(v).mid() for v in values]
        if not moduli or not all(m.is_finite() for m in moduli):
            return None
        largest: arb = max(moduli, key=lambda m: m.mid())
        return largest


def _moderate(x: arb) -> Fraction:
    """The exact midpoint of a ball of moderate size (the callers cap it)."""
    return arb_midpoint(x)


def prove_best_radius(
    blocks: Sequence[Block],
    *,
    floor: Fraction = Fraction(1),
    start_bits: int = START_BITS,
    max_bits: int = MAX_BITS,
    deadline: float | None = None,
) -> RadiusProof | None:
    """The largest short decimal r in (floor, 2 floor] below rho(product) that the test proves, or None.

    Candidates r sit a fraction delta of the way from min(estimate, 2 floor) down to ``floor``
    (delta = 1e-9 ... 1/3); the first one proved is returned.  ``floor = 1`` asks for rho > 1 (a
    switching refutation); the cap keeps r a short number however large rho(product) is.
    """
    if not floor > 0:
        raise ValueError(f"floor must be > 0, got {floor}")
    estimate = radius_estimate(blocks, start_bits)
    if estimate is None:
        return None
    with working_precision(start_bits):
        if not estimate > arb(fmpq(floor.numerator, floor.denominator)):
            return None
        top = _moderate(estimate) if estimate < arb(fmpq(2 * floor.numerator, floor.denominator)) else 2 * floor
    gap = top - floor
    for delta in (Fraction(1, 10**9), Fraction(1, 10**6), Fraction(1, 10**3), Fraction(1, 10), Fraction(1, 3)):
        r = shortest_decimal(floor + gap * (1 - 2 * delta), floor + gap * (1 - delta))
        if not r > floor:
            continue
        bits = prove_radius_at_least(blocks, r, start_bits=start_bits, max_bits=max_bits, deadline=deadline)
        if bits is not None:
            return RadiusProof(radius=r, precision_bits=bits, estimate=_float(estimate))
        if deadline is not None and time.perf_counter() > deadline:
            return None
    return None


def _float(x: arb) -> float:
    """A ball midpoint as a float (inf beyond the float range)."""
    try:
        value = float(x.mid())
    except (OverflowError, ValueError):
        return math.inf
    return value if math.isfinite(value) else math.inf


def scaled_blocks(blocks: Sequence[Block], growth: Fraction) -> list[Block]:
    """Every matrix divided by ``growth`` (exactly): rho of the product falls by growth^length."""
    return [(tuple(tuple(Fraction(x) / growth for x in row) for row in M), n) for M, n in blocks]


def prove_growth_at_least(
    blocks: Sequence[Block],
    growth: Fraction,
    *,
    start_bits: int = START_BITS,
    max_bits: int = MAX_BITS,
    deadline: float | None = None,
) -> int | None:
    """Bits at which rho(product) >= growth^length was proved, as rho(product of M_i / growth) >= 1; or None."""
    if not growth > 0:
        return None
    return prove_radius_at_least(
        scaled_blocks(blocks, growth), Fraction(1), start_bits=start_bits, max_bits=max_bits, deadline=deadline
    )


def growth_estimate(blocks: Sequence[Block], bits: int = START_BITS) -> Fraction | None:
    """rho(product)^(1/length) from approximate eigenvalues (a hint, moderate in size; None if 0 or failed)."""
    estimate = radius_estimate(blocks, bits)
    length = sum(n for _, n in blocks)
    if estimate is None or length < 1:
        return None
    with working_precision(bits):
        if not estimate > 0:
            return None
        return _moderate((estimate.log() / length).exp())


def prove_best_growth(
    blocks: Sequence[Block], *, start_bits: int = START_BITS, max_bits: int = MAX_BITS, deadline: float | None = None
) -> tuple[Fraction, int] | None:
    """(g, bits): the largest short decimal g tried with rho(product) >= g^length proved, or None."""
    estimate = growth_estimate(blocks, start_bits)
    if estimate is None or not estimate > 0:
        return None
    for delta in (Fraction(1, 10**12), Fraction(1, 10**9), Fraction(1, 10**6), Fraction(1, 10**3), Fraction(1, 10)):
        g = shortest_decimal(estimate * (1 - 2 * delta), estimate * (1 - delta))
        bits = prove_growth_at_least(blocks, g, start_bits=start_bits, max_bits=max_bits, deadline=deadline)
        if bits is not None:
            return g, bits
        if deadline is not None and time.perf_counter() > deadline:
            return None
    return None


__all__ = [
    "METHOD",
    "RadiusProof",
    "growth_estimate",
    "prove_best_growth",
    "prove_best_radius",
    "prove_growth_at_least",
    "prove_radius_at_least",
    "radius_estimate",
    "scaled_blocks",
]
