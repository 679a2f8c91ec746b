"""The frozen Schur set {rho : A(rho) Schur} of an affine family A(rho) = A0 + rho A1, exactly, any size.

Theorem 1's necessary condition for any certificate on [rho_L, rho_U]: every frozen A(rho) in the
interval is Schur stable.  As rho moves, an eigenvalue leaves the open unit disc only through z = 1,
z = -1 or a pair with lambda_i lambda_j = 1 (a complex pair on the circle), so the boundary points are
real roots of the guardian polynomials (Saydy, Tits and Abed's guardian map for the unit disc):

    g_+(rho) = det(I - A(rho)),   g_-(rho) = det(I + A(rho)),   g_2(rho) = det(C_2(A(rho)) - I),

where C_2 is the second compound matrix (its eigenvalues are the products lambda_i lambda_j, i < j).
Each is a polynomial in rho with rational coefficients (degrees n, n and n(n-1)), found exactly by
evaluating the determinants at deg + 1 rational points and interpolating.  Their real roots are isolated
in rational intervals (FLINT's factorisation and certified root isolation, :func:`_real_roots`); between
two consecutive roots stability is constant and is decided by the exact Schur-Cohn test
(:mod:`certify.engine.schur`) at one rational point.
A root with stable pieces on both sides is kept as a boundary (an eigenvalue may touch the circle there),
so the stable set reported is an inner approximation only at such isolated points, never beyond them.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass
from fractions import Fraction
from functools import lru_cache
from typing import Any

import numpy as np

from certify.engine.affine import AffineSystem
from certify.engine.linalg import ExactMatrix
from certify.engine.rational import round_down, round_up
from certify.engine.schur import is_schur_matrix
from certify.numbers import arb_midpoint, format_exact


def determinant(M: Sequence[Sequence[Fraction | int]]) -> Fraction:
    """det M exactly: each row scaled to integers, then Bareiss's fraction-free elimination in Python integers
    (every division is exact), about ten times faster than Fraction elimination on the 28 x 28 C_2 of n = 8."""
    rows: list[list[int]] = []
    scale = Fraction(1)
    for row in M:
        if all(isinstance(x, int) for x in row):
            rows.append([int(x) for x in row])
            continue
        common = math.lcm(*(Fraction(x).denominator for x in row)) if row else 1
        rows.append([int(Fraction(x) * common) for x in row])
        scale /= common
    n, sign, previous = len(rows), 1, 1
    for k in range(n - 1):
        if rows[k][k] == 0:
            pivot = next((r for r in range(k + 1, n) if rows[r][k] != 0), None)
            if pivot is None:
                return Fraction(0)
            rows[k], rows[pivot] = rows[pivot], rows[k]
            sign = -sign
        head, top = rows[k][k], rows[k]
        for i in range(k + 1, n):
            lead, row = rows[i][k], rows[i]
            for j in range(k + 1, n):
                row[j] = (head * row[j] - lead * top[j]) // previous  # exact (Sylvester's identity)
        previous = head
    return sign * rows[n - 1][n - 1] * scale if n else Fraction(1)


def second_compound(M: Sequence[Sequence[Any]] | np.ndarray) -> list[list[Any]]:
    """C_2(M): the 2x2 minors of M, rows and columns indexed by the pairs i < j in lexicographic order."""
    pairs = list(itertools.combinations(range(len(M)), 2))
    return [[M[i][k] * M[j][m] - M[i][m] * M[j][k] for k, m in pairs] for i, j in pairs]


def _guardians(A: ExactMatrix) -> tuple[Fraction, Fraction, Fraction]:
    """(g_+, g_-, g_2) at one A, in integers: with A = M / d (M integer), I -+ A = (d I -+ M) / d and
    C_2(A) - I = (C_2(M) - d^2 I) / d^2, so every determinant is of an integer matrix."""
    n = len(A)
    d = math.lcm(*(x.denominator for row in A for x in row))
    M = [[int(x * d) for x in row] for row in A]
    plus = determinant([[d * (i == j) - M[i][j] for j in range(n)] for i in range(n)]) / Fraction(d) ** n
    minus = determinant([[d * (i == j) + M[i][j] for j in range(n)] for i in range(n)]) / Fraction(d) ** n
    pairs = list(itertools.combinations(range(n), 2))
    C2 = [
        [M[i][k] * M[j][m] - M[i][m] * M[j][k] - d * d * (p == q) for q, (k, m) in enumerate(pairs)]
        for p, (i, j) in enumerate(pairs)
    ]
    pair = determinant(C2) / Fraction(d) ** (2 * len(pairs)) if C2 else Fraction(1)
    return plus, minus, pair


def interpolate(xs: list[Fraction], ys: list[Fraction]) -> tuple[Fraction, ...]:
    """Coefficients (c_0, ..., c_d) of the polynomial through (xs, ys), exactly (Newton's divided differences)."""
    d = len(xs)
    table = list(ys)
    for level in range(1, d):
        for i in range(d - 1, level - 1, -1):
            table[i] = (table[i] - table[i - 1]) / (xs[i] - xs[i - level])
    coeffs = [Fraction(0)] * d
    for k in range(d - 1, -1, -1):  # Horner on the Newton form
        coeffs = [table[k] + (-xs[k]) * coeffs[0]] + [coeffs[i - 1] - xs[k] * coeffs[i] for i in range(1, d)]
    while len(coeffs) > 1 and coeffs[-1] == 0:
        coeffs.pop()
    return tuple(coeffs)


def guardian_polynomials(system: AffineSystem) -> tuple[tuple[Fraction, ...], ...]:
    """(g_+, g_-, g_2) as coefficient tuples in rho (module docstring)."""
    n = system.n
    degrees = (n, n, n * (n - 1))
    points = [Fraction(k) for k in range(max(degrees) + 1)]
    values = [_guardians(system.A_exact(x)) for x in points]
    return tuple(interpolate(points[: d + 1], [v[which] for v in values[: d + 1]]) for which, d in enumerate(degrees))


@dataclass(frozen=True)
class RootInterval:
    """A real algebraic root of ``polynomial`` isolated in [lo, hi] (lo == hi when it is rational)."""

    lo: Fraction
    hi: Fraction

    def __float__(self) -> float:
        return float((self.lo + self.hi) / 2)

    def text(self) -> str:
        if self.lo == self.hi:
            return format_exact(self.lo)
        return f"root in [{format_exact(self.lo)}, {format_exact(self.hi)}]"


def _real_roots(polys: tuple[tuple[Fraction, ...], ...], width: Fraction) -> list[RootInterval]:
    """The distinct real roots of the product of ``polys``, isolated in disjoint rational intervals of width below
    ``width``, sorted.

    FLINT factors the product over the integers: a linear factor is a rational root, kept exact (lo == hi);
    every other factor's real roots come from FLINT's certified complex root isolation
    (``arb_fmpz_poly_complex_roots``: disjoint enclosures, one root each, and, as FLINT documents, the real roots
    first with their imaginary parts set exactly to zero), taken at doubling precision until every interval is
    narrower than ``width`` and all of them, over all factors, are disjoint (distinct roots: this ends).  Each ball
    end is checked to bracket a sign change of its factor in exact arithmetic.  sympy's continued-fraction
    isolation, used before, took 33 s to minutes on 4-state families whose float-converted coefficients have
    17-digit numerators.
    """
    from flint import fmpq, fmpq_poly  # deferred: exact real-root isolation is needed only for a frozen set

    product = fmpq_poly([1])
    for coeffs in polys:
        product *= fmpq_poly([fmpq(c.numerator, c.denominator) for c in coeffs])
    if product.degree() <= 0:
        return []
    _, factors = product.numer().factor()
    exact = [
        RootInterval(Fraction(-int(f[0]), int(f[1])), Fraction(-int(f[0]), int(f[1])))
        for f, _ in factors
        if f.degree() == 1
    ]
    irreducible = [f for f, _ in factors if f.degree() > 1]
    bits = 64
    while True:
        roots = sorted(exact + [r for f in irreducible for r in _real_balls(f, bits)], key=lambda r: r.lo)
        narrow = all(r.hi - r.lo < width for r in roots)
        if narrow and all(left.hi < right.lo for left, right in zip(roots, roots[1:])):
            return _shortened(roots, width)
        bits *= 2


def _shortened(roots: list[RootInterval], width: Fraction) -> list[RootInterval]:
    """Each isolating interval widened outwards to the fewest significant decimal digits that keep it narrower than
    ``width`` and disjoint from its neighbours (so it still holds its one root and no other): the Arb ends are
    binary fractions with 20-digit numerators, unreadable in a report."""
    out: list[RootInterval] = []
    for k, root in enumerate(roots):
        left = out[-1].hi if out else None
        right = roots[k + 1].lo if k + 1 < len(roots) else None
        shorter = root
        if root.lo != root.hi:
            for digits in range(4, 40):
                lo, hi = round_down(root.lo, digits), round_up(root.hi, digits)
                if hi - lo < width and (left is None or left < lo) and (right is None or hi < right):
                    shorter = RootInterval(lo, hi)
                    break
        out.append(shorter)
    return out


def _real_balls(factor: Any, bits: int) -> list[RootInterval]:
    """The real roots of an irreducible integer polynomial of degree >= 2, as rational intervals from its Arb
    root balls at ``bits`` precision; each interval's ends are checked to give the factor opposite signs."""
    from flint import ctx, fmpq

    with ctx.workprec(bits):  # the ends too: arb.lower() rounds to the working precision
        balls = [c.real for c, _ in factor.complex_roots() if c.imag == 0]
        ends = [(arb_midpoint(ball.lower()), arb_midpoint(ball.upper())) for ball in balls]
    out = []
    for lo, hi in ends:
        at_lo, at_hi = (factor(fmpq(x.numerator, x.denominator)) for x in (lo, hi))
        if not (at_lo * at_hi < 0):  # a simple root strictly inside: FLINT's isolation would be wrong otherwise
            raise ArithmeticError(f"the root ball [{float(lo)}, {float(hi)}] does not bracket a sign change")
        out.append(RootInterval(lo, hi))
    return out


@dataclass(frozen=True)
class FrozenSet:
    """The frozen Schur set: sorted disjoint open pieces (lo, hi) with root-interval ends (None: unbounded)."""

    system: AffineSystem
    pieces: tuple[tuple[RootInterval | None, RootInterval | None], ...]
    boundary: tuple[RootInterval, ...]  # every real root of a guardian polynomial, sorted
    never: bool = False  # a guardian vanishes identically: no frozen A(rho) is Schur

    def piece_containing(self, rho: Fraction) -> tuple[RootInterval | None, RootInterval | None] | None:
        """The stable piece that holds ``rho`` strictly inside (None if rho is not frozen-stable)."""
        for lo, hi in self.pieces:
            if (lo is None or lo.hi < rho) and (hi is None or rho < hi.lo):
                return lo, hi
        return None


def _sample_between(left: RootInterval | None, right: RootInterval | None) -> Fraction:
    if left is not None and right is not None:
        return (left.hi + right.lo) / 2
    if left is not None:
        return left.hi + 1
    return Fraction(0) if right is None else right.lo - 1


@lru_cache(maxsize=64)
def frozen_set(system: AffineSystem, width: Fraction = Fraction(1, 10**12)) -> FrozenSet:
    """{rho real : A(rho) Schur} with its boundary roots isolated to ``width`` (relative to 1)."""
    polys = guardian_polynomials(system)
    if any(all(c == 0 for c in p) for p in polys):
        return FrozenSet(system, (), (), never=True)
    merged = _real_roots(polys, width)
    edges: list[RootInterval | None] = [None, *merged, None]
    pieces = []
    for left, right in zip(edges, edges[1:]):
        if is_schur_matrix(system.A_exact(_sample_between(left, right))):
            pieces.append((left, right))
    return FrozenSet(system, tuple(pieces), tuple(merged))


# the same boundary in floats, for any n: a cap for the interval searches, never a verdict -------------------------
#: past this size the exact guardian g_2 (degree n(n-1), determinants of C_2 of order n(n-1)/2) costs seconds to
#: minutes; larger families get the float boundary below and their frozen refutations from Schur-Cohn at the ends
EXACT_FROZEN_MAX_STATES = 8


def _finite_real(values: np.ndarray) -> list[float]:
    return [float(v.real) for v in values if np.isfinite(v) and abs(v.imag) <= 1e-7 * max(1.0, abs(v.real))]


def guardian_roots_float(system: AffineSystem) -> list[float]:
    """Float real roots of g_+, g_- and g_2 (module docstring) as generalised eigenvalues, sorted.

    g_+(rho) = 0 iff (I - A0) v = rho A1 v; g_- likewise with I + A0, -A1; g_2 is the quadratic eigenvalue problem
    (C_2(A0) - I) + rho M_1 + rho^2 C_2(A1) with M_1 = C_2(A0 + A1) - C_2(A0) - C_2(A1), linearised.
    """
    from scipy.linalg import eigvals  # deferred: only the float cap needs it

    n = system.n
    A0, A1, eye = system.A(0), system.A(1) - system.A(0), np.eye(n)
    roots = []
    with np.errstate(all="ignore"):
        roots += _finite_real(eigvals(eye - A0, A1))
        roots += _finite_real(eigvals(eye + A0, -A1))
        if n > 1:

            def C(M: np.ndarray) -> np.ndarray:  # float minors of a float matrix
                return np.array(second_compound(M), dtype=float)

            C0, C2 = C(A0), C(A1)
            C1 = C(A0 + A1) - C0 - C2
            m = len(C0)
            zero, one = np.zeros((m, m)), np.eye(m)
            roots += _finite_real(
                eigvals(np.block([[zero, one], [one - C0, -C1]]), np.block([[one, zero], [zero, C2]]))
            )
    return sorted(roots)


def stable_range_float(system: AffineSystem, rho: Fraction) -> tuple[float, float]:
    """(lo, hi) in floats around ``rho`` within which A stays Schur (+-inf: unbounded); (rho, rho) if A(rho) is not.

    A(rho) is tested exactly (Schur-Cohn); each float guardian root on either side is accepted as the end only if
    A just past it is not Schur (exactly, at a rational point), so a spurious root of an ill-conditioned pencil
    does not cut the range short.  A cap for searches: every end a search reports is verified exactly.
    """
    if not is_schur_matrix(system.A_exact(rho)):
        return float(rho), float(rho)
    roots = guardian_roots_float(system)
    x = float(rho)
    above = [r for r in roots if r > x]
    below = [r for r in reversed(roots) if r < x]
    return _first_exit(system, below, -1), _first_exit(system, above, 1)


def _first_exit(system: AffineSystem, roots: list[float], direction: int) -> float:
    for r in roots:
        past = Fraction(r + direction * 1e-9 * max(1.0, abs(r)))
        if not is_schur_matrix(system.A_exact(past)):
            return r
    return direction * math.inf


__all__ = [
    "EXACT_FROZEN_MAX_STATES",
    "guardian_roots_float",
    "stable_range_float",
    "FrozenSet",
    "RootInterval",
    "determinant",
    "frozen_set",
    "guardian_polynomials",
    "interpolate",
    "second_compound",
]
