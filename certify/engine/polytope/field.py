"""Exact arithmetic in Q(lambda) = Q[x]/(q): rational polynomials of degree < deg q, modulo q.

lambda is a :class:`~certify.engine.polytope.algebraic.RealAlgebraic` (q monic, lambda its unique root in an
isolating interval).  An element is the tuple of its d = deg q rational coefficients, constant first; it stands
for the real number e(lambda).  Sums and products are those of polynomials reduced modulo q, so every identity
proved here holds at lambda (evaluation at a root of q is a ring homomorphism), whether or not q is irreducible.

Decisions:

* **zero**: the zero polynomial is 0 (:meth:`NumberField.is_zero`); an identity is checked as "the difference is
  the zero polynomial";
* **sign**: exact for a rational element; otherwise e(lambda) is enclosed in an arb ball from the isolating
  interval, refined (more bisections, more bits) until the ball excludes 0 (:meth:`NumberField.sign`).  A
  nonzero polynomial whose value the refinement cannot separate from 0 is *undecided* (None), never guessed:
  with q irreducible that cannot happen, and with q reducible such an element may be 0 at lambda;
* **inverse**: by the extended Euclidean algorithm, returned only after a*b = 1 is checked in the ring.

For lambda rational q = x - lambda, d = 1 and every element is a ``Fraction``: no ball is ever needed.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from fractions import Fraction
from typing import Any

from flint import arb, fmpq

from certify.engine.budget import checkpoint
from certify.engine.linalg import Matrix
from certify.engine.polytope.algebraic import RealAlgebraic, with_precision

Element = tuple[Fraction, ...]
Vector = tuple[Element, ...]

#: bisection steps (and precision bits) tried in turn to separate a value from 0
SIGN_STEPS = (64, 128, 256, 512, 1024, 2048, 4096)


def _trim(p: list[Fraction]) -> list[Fraction]:
    while p and p[-1] == 0:
        p.pop()
    return p


def _poly_divmod(a: list[Fraction], b: list[Fraction]) -> tuple[list[Fraction], list[Fraction]]:
    """(quotient, remainder) of a by b != 0 (lists, constant first, trimmed)."""
    a = list(a)
    quotient = [Fraction(0)] * max(len(a) - len(b) + 1, 0)
    lead = b[-1]
    while len(a) >= len(b) and a:
        c = a[-1] / lead
        shift = len(a) - len(b)
        quotient[shift] = c
        for i, bi in enumerate(b):
            a[i + shift] -= c * bi
        _trim(a)
    return _trim(quotient), a


def _poly_mul(a: Sequence[Fraction], b: Sequence[Fraction]) -> list[Fraction]:
    out = [Fraction(0)] * (len(a) + len(b) - 1) if a and b else []
    for i, x in enumerate(a):
        if x:
            for j, y in enumerate(b):
                if y:
                    out[i + j] += x * y
    return _trim(out)


def _poly_sub(a: Sequence[Fraction], b: Sequence[Fraction]) -> list[Fraction]:
    n = max(len(a), len(b))
    return _trim([(a[i] if i < len(a) else Fraction(0)) - (b[i] if i < len(b) else Fraction(0)) for i in range(n)])


class NumberField:
    """Q(lambda) for one real algebraic lambda; elements are d-tuples of Fractions (see the module docstring)."""

    def __init__(self, root: RealAlgebraic):
        self.root = root
        self.modulus = tuple(Fraction(c) for c in root.polynomial)
        self.degree = len(self.modulus) - 1
        self.zero: Element = (Fraction(0),) * self.degree
        self.one: Element = self.rational(1)
        self.generator: Element = self.element([0, 1])  # lambda itself (x mod q)

    def __repr__(self) -> str:
        return f"NumberField(degree {self.degree})"

    # construction ------------------------------------------------------------------------------------------
    def rational(self, r: int | Fraction) -> Element:
        return (Fraction(r),) + (Fraction(0),) * (self.degree - 1)

    def element(self, coefficients: Iterable[Any]) -> Element:
        """The class of the polynomial with these coefficients (constant first, any length) modulo q."""
        return self._reduce([Fraction(c) for c in coefficients])

    def _reduce(self, p: list[Fraction]) -> Element:
        q, d = self.modulus, self.degree
        for top in range(len(p) - 1, d - 1, -1):
            c = p[top]
            if c:
                for i in range(d):
                    p[top - d + i] -= c * q[i]
                p[top] = Fraction(0)
        p = p[:d] + [Fraction(0)] * (d - len(p))
        return tuple(p)

    # arithmetic ------------------------------------------------------------------------------------------
    @staticmethod
    def is_zero(a: Element) -> bool:
        return not any(a)

    @staticmethod
    def is_rational(a: Element) -> bool:
        return not any(a[1:])

    @staticmethod
    def add(a: Element, b: Element) -> Element:
        return tuple(x + y for x, y in zip(a, b))

    @staticmethod
    def sub(a: Element, b: Element) -> Element:
        return tuple(x - y for x, y in zip(a, b))

    @staticmethod
    def neg(a: Element) -> Element:
        return tuple(-x for x in a)

    @staticmethod
    def scale(a: Element, r: Fraction) -> Element:
        return tuple(r * x for x in a)

    def mul(self, a: Element, b: Element) -> Element:
        if self.is_rational(a):
            return self.scale(b, a[0])
        if self.is_rational(b):
            return self.scale(a, b[0])
        return self._reduce(_poly_mul(a, b))

    def power(self, a: Element, k: int) -> Element:
        result, base = self.one, a
        while k:
            if k & 1:
                result = self.mul(result, base)
            k >>= 1
            if k:
                base = self.mul(base, base)
        return result

    def inverse(self, a: Element) -> Element | None:
        """1/a in the ring (extended Euclid), or None if a has no inverse; the result is checked: a * (1/a) = 1."""
        r0, r1 = list(self.modulus), _trim(list(a))
        s0, s1 = [], [Fraction(1)]  # s_i a = r_i (mod q)
        while r1 and len(r1) > 1:
            quotient, remainder = _poly_divmod(r0, r1)
            r0, r1 = r1, remainder
            s0, s1 = s1, _poly_sub(s0, _poly_mul(quotient, s1))
        if not r1:
            return None  # gcd(a, q) is not constant: a shares a factor with q
        candidate = self.element([c / r1[0] for c in s1])
        return candidate if self.mul(a, candidate) == self.one else None

    # decisions ---------------------------------------------------------------------------------------------
    def ball(self, a: Element, steps: int) -> arb:
        """An arb ball containing a(lambda), from lambda's interval after ``steps`` bisections (precision ``steps``)."""
        with with_precision(steps + 32):
            lam = self.root.ball(steps)
            acc = arb(0)
            for c in reversed(a):
                acc = acc * lam + arb(fmpq(c.numerator, c.denominator))
            return acc

    def sign(self, a: Element) -> int | None:
        """The sign of a(lambda): exact for rational elements, else by balls that exclude 0; None if undecided."""
        if self.is_rational(a):
            return (a[0] > 0) - (a[0] < 0)
        for steps in SIGN_STEPS:
            value = self.ball(a, steps)
            if value > 0:
                return 1
            if value < 0:
                return -1
        return None

    def to_float(self, a: Element) -> float:
        """a(lambda) as a float (searches and display only)."""
        if self.is_rational(a):
            return float(a[0])
        return float(self.ball(a, 64).mid())

    # vectors ---------------------------------------------------------------------------------------------
    def image(self, A: Matrix, v: Vector) -> Vector:
        """A v for a rational matrix A."""
        out = []
        for row in A:
            checkpoint()  # the exact-JSR product multiplies the entries' sizes at each step
            acc = [Fraction(0)] * self.degree
            for a, x in zip(row, v):
                if a:
                    for t, c in enumerate(x):
                        acc[t] += a * c
            out.append(tuple(acc))
        return tuple(out)

    def times(self, e: Element, v: Vector) -> Vector:
        return tuple(self.mul(e, x) for x in v)

    def combination(self, terms: Iterable[tuple[int, Element]], vectors: Sequence[Vector], n: int) -> Vector:
        """sum_k c_k v_k over the (index, coefficient) terms."""
        acc = [self.zero] * n
        for k, c in terms:
            acc = [self.add(s, t) for s, t in zip(acc, self.times(c, vectors[k]))]
        return tuple(acc)


__all__ = ["SIGN_STEPS", "Element", "NumberField", "Vector"]
