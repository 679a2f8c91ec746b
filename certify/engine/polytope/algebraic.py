"""A real algebraic number: the unique root lambda of a monic rational polynomial q in an open interval (low, high).

:meth:`RealAlgebraic.problems` checks, in integers and ``Fraction`` only, that the pair (q, (low, high)) names
one number: q is monic of degree 1 to :data:`MAX_DEGREE`, 0 <= low < high, q(low) and q(high) are nonzero with
opposite signs, and q has exactly one distinct real root in (low, high) (Sturm's theorem,
:func:`certify.engine.rate.roots.distinct_roots_between`).  That root lambda is then of odd multiplicity and
lambda > 0.  q need not be irreducible for anything proved with it (:mod:`certify.engine.polytope.field` decides
a nonzero sign only from a ball that excludes 0); :func:`is_irreducible` says whether it is the minimal polynomial.

:meth:`RealAlgebraic.interval` refines (low, high) by exact bisection on the sign of q, so every interval it
returns contains lambda; :meth:`RealAlgebraic.ball` encloses one in an arb ball (outward rounding) for the sign
decisions of the number field.  A JSR proved exact by an invariant polytope
(:mod:`certify.engine.jsr.polytope_check`) is printed as such a number.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from fractions import Fraction
from typing import TYPE_CHECKING

from flint import arb, ctx, fmpq, fmpq_poly

from certify.display import Displayed
from certify.engine.budget import checkpoint

if TYPE_CHECKING:  # the stub's class: flint builds the manager in C
    from flint.flint_base.flint_context import PrecisionManager

from certify.engine.rate.roots import distinct_roots_between, primitive, sign_at
from certify.numbers import format_exact

#: largest degree of q a certificate may use (the checker's products cost degree^2 per multiplication)
MAX_DEGREE = 64
#: most bisection steps :meth:`RealAlgebraic.interval` takes (beyond them the interval is far below any ball)
MAX_BITS = 8192


@dataclass(frozen=True, repr=False)
class RealAlgebraic(Displayed):
    """The unique root of ``polynomial`` (monic, constant first) in the open interval (``low``, ``high``).

    Meaningful only when :meth:`problems` is empty; every other method presumes it.
    """

    polynomial: tuple[Fraction, ...]
    low: Fraction
    high: Fraction
    _bisection: dict[int, tuple[Fraction, Fraction]] = field(
        default_factory=dict, compare=False, hash=False, repr=False
    )  # steps -> interval

    @property
    def degree(self) -> int:
        return len(self.polynomial) - 1

    def problems(self) -> list[str]:
        """Why (q, (low, high)) does not isolate one positive root of odd multiplicity; empty when it does."""
        q, low, high = self.polynomial, self.low, self.high
        if not 1 <= self.degree <= MAX_DEGREE:
            return [f"the polynomial must have degree 1 to {MAX_DEGREE}, got {self.degree}"]
        if q[-1] != 1:
            return [f"the polynomial must be monic, its leading coefficient is {format_exact(q[-1])}"]
        if not 0 <= low < high:
            return [
                f"the isolating interval must satisfy 0 <= low < high, got ({format_exact(low)}, {format_exact(high)})"
            ]
        at_low, at_high = self.sign_at(low), self.sign_at(high)
        if at_low == 0 or at_high == 0:
            return ["the polynomial vanishes at an end of the isolating interval"]
        if at_low == at_high:
            return ["the polynomial has the same sign at both ends of the isolating interval"]
        count = distinct_roots_between(q, low, high)
        if count != 1:
            return [f"the polynomial has {count} distinct roots in the isolating interval, not exactly one"]
        return []

    def sign_at(self, x: Fraction) -> int:
        """The sign of q(x), exactly."""
        return sign_at(primitive(self.polynomial), Fraction(x))

    def interval(self, steps: int) -> tuple[Fraction, Fraction]:
        """(lo, hi) containing lambda, of width (high - low) / 2^steps, by exact bisection on the sign of q.

        lo == hi when a midpoint is a root: lambda is that rational.  ``steps`` is capped at :data:`MAX_BITS`.
        """
        steps = min(max(int(steps), 0), MAX_BITS)
        done = max((s for s in self._bisection if s <= steps), default=0)
        lo, hi = self._bisection.get(done, (self.low, self.high))
        sign_lo = self.sign_at(lo)
        for _ in range(done, steps):
            if lo == hi:
                break
            checkpoint()  # each step evaluates q of degree up to 64 at a point of up to 8192 more bits
            mid = (lo + hi) / 2
            at_mid = self.sign_at(mid)
            if at_mid == 0:
                lo = hi = mid
            elif at_mid == sign_lo:
                lo = mid
            else:
                hi = mid
        self._bisection[steps] = (lo, hi)
        return lo, hi

    def ball(self, steps: int) -> arb:
        """An arb ball containing lambda (the interval after ``steps`` bisections), at the current precision."""
        lo, hi = self.interval(steps)
        return _ball(lo).union(_ball(hi))

    def enclosure(self, digits: int) -> tuple[Fraction, Fraction]:
        """(lo, hi) containing lambda with hi - lo <= 10^-digits * max(1, high)."""
        steps = 0
        while True:
            lo, hi = self.interval(steps)
            if hi - lo <= Fraction(1, 10**digits) * max(Fraction(1), self.high) or steps >= MAX_BITS:
                return lo, hi
            steps += 16

    def to_float(self) -> float:
        """lambda rounded to a float (for searches and display, never for a decision)."""
        lo, hi = self.interval(64)
        return float((lo + hi) / 2)


def _ball(x: Fraction) -> arb:
    return arb(fmpq(x.numerator, x.denominator))


def is_irreducible(polynomial: tuple[Fraction, ...]) -> bool:
    """q irreducible over Q (FLINT's factorisation): q is then lambda's minimal polynomial.  Informative only."""
    factors = fmpq_poly([fmpq(c.numerator, c.denominator) for c in polynomial]).factor()[1]
    return len(factors) == 1 and factors[0][1] == 1


def polynomial_text(polynomial: tuple[Fraction, ...], variable: str = "x") -> str:
    """q as text, highest power first: 'x^4 - 13*x^2 - 36'."""
    terms = []
    for power in range(len(polynomial) - 1, -1, -1):
        c = polynomial[power]
        if c == 0:
            continue
        sign = "-" if c < 0 else "+"
        size = abs(c)
        monomial = "" if power == 0 else variable if power == 1 else f"{variable}^{power}"
        if power == 0:
            body = format_exact(size)
        elif size == 1:
            body = monomial
        else:
            body = f"{format_exact(size)}*{monomial}"
        terms.append((sign, body))
    if not terms:
        return "0"
    first_sign, first = terms[0]
    text = ("-" if first_sign == "-" else "") + first
    return text + "".join(f" {s} {b}" for s, b in terms[1:])


def with_precision(bits: int) -> PrecisionManager:
    """Context manager: python-flint's working precision set to ``bits`` inside."""
    return ctx.workprec(int(bits))


__all__ = ["MAX_BITS", "MAX_DEGREE", "RealAlgebraic", "is_irreducible", "polynomial_text", "with_precision"]
