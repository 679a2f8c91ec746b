"""Search side: lambda = rho(Pi)^(1/k) as an algebraic number, and the leading eigenvectors of Pi over Q(lambda).

For a word w of length k, Pi = A_{w_k} ... A_{w_1} (exact).  When Pi's eigenvalues of largest modulus are
real, mu = s lambda^k (s = +-1, lambda > 0), and lambda is a root of chi_Pi(s x^k) (chi_Pi the characteristic
polynomial).  That polynomial is factored over Q (FLINT) and lambda's minimal polynomial q is the factor with
a root at lambda; an isolating interval of that root is checked exactly
(:meth:`certify.engine.polytope.algebraic.RealAlgebraic.problems`).  Then the eigenspace of Pi for s lambda^k
is computed over Q(lambda) = Q[x]/(q) (q irreducible: the zero polynomial is the only zero, so Gaussian
elimination is exact).  A complex leading eigenvalue returns None: a real polytope cannot be extremal for it.

Nothing here is trusted: the checker (:mod:`certify.engine.jsr.polytope_check`) re-proves Pi v = s lambda^k v.
"""

from __future__ import annotations

import math
import time
from collections.abc import Sequence
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

import numpy as np
from flint import acb, fmpq, fmpq_mat, fmpq_poly

from certify.engine.jsr.smp import Word
from certify.engine.linalg import ExactMatrix, Matrix, matmul, to_float
from certify.engine.polytope.algebraic import RealAlgebraic
from certify.engine.polytope.field import Element, NumberField, Vector
from certify.engine.witness.ball_product import lower_end, upper_end

#: relative distance below which an eigenvalue modulus counts as the leading one, and an imaginary part as 0
LEADING = 1e-9
#: the eigenspace is computed only when n^3 deg(q)^2 (its cost in Fraction products) is at most this
MAX_WORK = 4_000_000
#: significant digits of the ends of the isolating interval (the shortest decimals that still isolate the root)
SHORT_DIGITS = 10


@dataclass(frozen=True)
class Leading:
    """Pi v = sign * lambda^k v for every v of ``eigenvectors`` (a basis of that eigenspace, over ``field``)."""

    word: Word
    field: NumberField
    sign: int
    eigenvectors: tuple[Vector, ...]

    @property
    def root(self) -> RealAlgebraic:
        return self.field.root


def word_product(matrices: Sequence[Matrix], word: Word) -> ExactMatrix:
    """A_{w_k} ... A_{w_1}, exactly (the first letter is applied first)."""
    n = len(matrices[0])
    product: ExactMatrix = tuple(tuple(Fraction(int(i == j)) for j in range(n)) for i in range(n))
    for i in word:
        product = matmul(matrices[i], product)
    return product


def _leading_signs(Pi: ExactMatrix) -> list[int] | None:
    """The signs s of the real eigenvalues of largest modulus (+1 first), or None if one of them is complex."""
    values = np.linalg.eigvals(to_float(Pi) / max(1.0, float(np.max(np.abs(to_float(Pi))))))
    top = float(np.max(np.abs(values)))
    if not top > 0:
        return None
    leading = [v for v in values if abs(v) >= top * (1 - LEADING)]
    if any(abs(v.imag) > LEADING * top for v in leading):
        return None
    return sorted({1 if v.real > 0 else -1 for v in leading}, reverse=True)


def _minimal_root(chi: Sequence[Fraction], k: int, sign: int, estimate: float) -> RealAlgebraic | None:
    """The root of chi(sign x^k) nearest ``estimate`` as (its irreducible factor, an isolating interval)."""
    substituted = [Fraction(0)] * (k * (len(chi) - 1) + 1)
    for t, c in enumerate(chi):
        substituted[k * t] = c * sign**t
    poly = fmpq_poly([fmpq(c.numerator, c.denominator) for c in substituted])
    best = None
    for factor, _ in poly.factor()[1]:
        # python-flint's stub says list[acb]; fmpq_poly.complex_roots returns (root, multiplicity) pairs
        roots: list[tuple[acb, int]] = factor.complex_roots()  # type: ignore[assignment]
        for z, _ in roots:
            real = z.real
            if z.imag.is_zero() and real > 0 and abs(float(real.mid()) - estimate) <= 1e-6 * estimate:
                distance = abs(float(real.mid()) - estimate)
                if best is None or distance < best[0]:
                    best = (distance, factor, real)
    if best is None:
        return None
    _, factor, real = best
    lead = factor.coeffs()[-1]
    monic = tuple(Fraction(int(c.p), int(c.q)) / Fraction(int(lead.p), int(lead.q)) for c in factor.coeffs())
    width = max(upper_end(real) - lower_end(real), Fraction(1, 10**30))
    for widen in (1, 2, 8, 64):
        root = RealAlgebraic(monic, max(lower_end(real) - widen * width, Fraction(0)), upper_end(real) + widen * width)
        if not root.problems():
            return _short(root)
    return None


def _short(root: RealAlgebraic) -> RealAlgebraic:
    """The same root with the isolating interval of shortest decimal ends, at least SHORT_DIGITS significant."""
    magnitude = len(str(int(root.high)))
    for places in range(max(SHORT_DIGITS - magnitude, 0), 60):
        scale = 10**places
        low = Fraction(math.floor(root.low * scale), scale)
        high = Fraction(math.ceil(root.high * scale), scale)
        candidate = RealAlgebraic(root.polynomial, low, high)
        if low < high and not candidate.problems():
            return candidate
    return root


class _OutOfTime(Exception):
    """The exact elimination passed its deadline (the candidate is then not proved, never wrongly proved)."""


def _nullspace(field: NumberField, M: list[list[Any]], deadline: float | None = None) -> list[Vector]:
    """A basis of {v : M v = 0} over the field (q irreducible: exact reduced row echelon form).

    Each pivot column looks at the clock (``deadline``, from :func:`time.perf_counter`; the exact step's share of
    the command's budget): over Q(lambda) of degree 16 one 16 x 16 elimination took 100 s.
    """
    n = len(M)
    rows = [list(r) for r in M]
    pivots: list[int] = []
    for col in range(n):
        r = next((r for r in range(len(pivots), n) if not field.is_zero(rows[r][col])), None)
        if r is None:
            continue
        top = len(pivots)
        rows[top], rows[r] = rows[r], rows[top]
        if deadline is not None and time.perf_counter() > deadline:
            raise _OutOfTime
        inv = field.inverse(rows[top][col])
        if inv is None:  # q irreducible: every nonzero element is a unit
            raise ArithmeticError("a nonzero pivot has no inverse: the minimal polynomial is reducible")
        rows[top] = [field.mul(inv, e) for e in rows[top]]
        for other in range(n):
            if other != top and not field.is_zero(rows[other][col]):
                f = rows[other][col]
                rows[other] = [field.sub(e, field.mul(f, p)) for e, p in zip(rows[other], rows[top])]
        pivots.append(col)
    basis = []
    for free in (c for c in range(n) if c not in pivots):
        v = [field.zero] * n
        v[free] = field.one
        for row, col in enumerate(pivots):
            v[col] = field.neg(rows[row][free])
        basis.append(tuple(v))
    return basis


def eigenspace(field: NumberField, Pi: ExactMatrix, mu: Element, deadline: float | None = None) -> list[Vector]:
    """A basis of ker(Pi - mu I) over the field, each vector scaled to a first nonzero entry of 1."""
    n = len(Pi)
    M = [[field.sub(field.rational(Pi[r][c]), mu if r == c else field.zero) for c in range(n)] for r in range(n)]
    out = []
    for v in _nullspace(field, M, deadline):
        first = next(x for x in v if not field.is_zero(x))
        inv = field.inverse(first)
        if inv is None:  # q irreducible: every nonzero element is a unit
            raise ArithmeticError("a nonzero entry has no inverse: the minimal polynomial is reducible")
        out.append(field.times(inv, v))
    return out


def leading(
    matrices: Sequence[Matrix], word: Word, estimate: float, deadline: float | None = None
) -> tuple[Leading | None, str]:
    """(lambda of ``word`` and Pi's leading eigenvectors, '') or (None, why not); ``estimate``: its float growth;
    ``deadline`` (:func:`time.perf_counter`): past it, (None, the time budget ran out)."""
    Pi = word_product(matrices, word)
    signs = _leading_signs(Pi)
    if not signs:
        return None, "the best product's leading eigenvalue is complex (a real polytope cannot be extremal for it)"
    chi = [
        Fraction(int(c.p), int(c.q))
        for c in fmpq_mat([[fmpq(x.numerator, x.denominator) for x in r] for r in Pi]).charpoly().coeffs()
    ]
    why = "lambda was not isolated as a root of chi(s x^k)"
    for sign in signs:
        root = _minimal_root(chi, len(word), sign, estimate)
        if root is None:
            continue
        if len(Pi) ** 3 * root.degree**2 > MAX_WORK:
            why = f"lambda has degree {root.degree}: the exact eigenspace in dimension {len(Pi)} would be too costly"
            continue
        field = NumberField(root)
        mu = field.scale(field.power(field.generator, len(word)), Fraction(sign))
        try:
            vectors = eigenspace(field, Pi, mu, deadline)
        except _OutOfTime:
            return (
                None,
                f"the time budget ran out computing the exact leading eigenvector (lambda of degree {root.degree})",
            )
        if vectors:
            return Leading(tuple(word), field, sign, tuple(vectors)), ""
    return None, why


def same_value(
    matrices: Sequence[Matrix], word: Word, field: NumberField, deadline: float | None = None
) -> list[tuple[int, Vector]]:
    """(s, v) with Pi_word v = s lambda^k v for the field's lambda: a tie of the best candidate, exactly.

    Past ``deadline`` the eigenvectors not yet found are left out: a tie left out only makes the polytope
    harder to close (the exact check of the polytope decides, not this list)."""
    Pi = word_product(matrices, word)
    out = []
    for sign in (1, -1):
        mu = field.scale(field.power(field.generator, len(word)), Fraction(sign))
        try:
            out += [(sign, v) for v in eigenspace(field, Pi, mu, deadline)]
        except _OutOfTime:
            break
    return out


__all__ = ["LEADING", "Leading", "eigenspace", "leading", "same_value", "word_product"]
