"""The frozen-rho necessary condition of Theorem 1: the Schur interval of A_d(rho) in closed form.

* **Frozen interval.**  A common Lyapunov matrix at both endpoints forces
  A_d(rho_i) to be Schur at each endpoint, and by the Lemma at every rho in
  between.  The set of rho > 0 where A_d(rho) is Schur follows in closed form
  from the five Jury inequalities of its characteristic polynomial, derived in
  ``certify.derivations.jury`` (labels ``charpoly``, ``jury``).  For given
  k1, k2, Tc each inequality is a polynomial in rho with rational
  coefficients; its real roots are exact algebraic numbers (sympy), and the
  stable set is the union of the pieces between roots where all five hold.
Exact Jury tests decide; float spectral radii are diagnostics.

:func:`has_root_outside` (Jury's test on p(r z) of an exact 3x3 matrix) is an exact radius test of one
matrix.  Switching witnesses are proved in ball arithmetic (:mod:`certify.engine.witness`, certify's one
refutation path); the tests compare that proof with this exact test on products short enough to multiply out.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from fractions import Fraction
from functools import lru_cache
from typing import Any

import numpy as np

from certify import derived
from certify.display import Displayed
from certify.engine.affine import AffineSystem
from certify.engine.linalg import ExactMatrix
from certify.engine.schur import is_schur_matrix
from certify.engine.system import SampledSystem
from certify.numbers import positive


def frozen_schur_exact(system: SampledSystem | AffineSystem, rho: Any) -> bool:
    """Exactly: is A_d(rho) Schur stable (all eigenvalues in the open unit disc)?

    The paper's loop by its closed-form Jury conditions; any other affine family A(rho) = A0 + rho A1
    (:class:`certify.engine.affine.AffineSystem`) by the Schur-Cohn test of its exact characteristic
    polynomial (:mod:`certify.engine.schur`).
    """
    if isinstance(system, AffineSystem):
        return is_schur_matrix(system.A_exact(rho))
    r = positive(rho, "rho")
    return all(v > 0 for v in derived.frozen_jury(system.k1, system.k2, system.Tc, r))


def spectral_radius(system: SampledSystem, rho: float) -> float:
    """max |eig A_d(rho)| in floating point (a diagnostic, not a proof)."""
    return float(max(abs(np.linalg.eigvals(system.A(rho)))))


def cubic_is_schur_exact(coefficients: tuple[Fraction, Fraction, Fraction]) -> bool:
    """Jury's test on z^3 + c2 z^2 + c1 z + c0 with exact rational coefficients."""
    return all(v > 0 for v in derived.cubic_jury(*coefficients))


def charpoly_coefficients(M: ExactMatrix) -> tuple[Fraction, Fraction, Fraction]:
    """(c2, c1, c0) of det(z I - M) for a 3x3 M: c2 = -tr M, c1 = sum of principal 2x2 minors, c0 = -det M."""
    tr = M[0][0] + M[1][1] + M[2][2]
    minors = (
        (M[0][0] * M[1][1] - M[0][1] * M[1][0])
        + (M[0][0] * M[2][2] - M[0][2] * M[2][0])
        + (M[1][1] * M[2][2] - M[1][2] * M[2][1])
    )
    det = (
        M[0][0] * (M[1][1] * M[2][2] - M[1][2] * M[2][1])
        - M[0][1] * (M[1][0] * M[2][2] - M[1][2] * M[2][0])
        + M[0][2] * (M[1][0] * M[2][1] - M[1][1] * M[2][0])
    )
    return (-tr, minors, -det)


def has_root_outside(M: ExactMatrix, radius: Fraction) -> bool:
    """Exactly: does M have an eigenvalue of modulus >= radius?  (Jury's test fails for p(radius z).)"""
    c2, c1, c0 = charpoly_coefficients(M)
    # p(r z) / r^3 = z^3 + (c2/r) z^2 + (c1/r^2) z + c0/r^3
    return not cubic_is_schur_exact((c2 / radius, c1 / radius**2, c0 / radius**3))


# frozen interval ---------------------------------------------------------------
@dataclass(frozen=True, repr=False)
class FrozenInterval(Displayed):
    """{rho > 0 : A_d(rho) Schur} as a union of open intervals with exact algebraic ends.

    ``pieces`` holds (lo, hi) as sympy-printable strings (``"oo"`` for no upper
    end), ``pieces_float`` the same as floats.  ``upper``/``upper_float``: the
    end of the piece starting at rho = 0 (rho = 0 itself is on the boundary:
    p(1) = Tc^2 k1 k2 rho).
    """

    system: SampledSystem
    pieces: tuple[tuple[str, str], ...]
    pieces_float: tuple[tuple[float, float], ...]
    boundary_conditions: tuple[str, ...]  # which Jury condition vanishes at each piece's upper end

    @property
    def upper(self) -> str | None:
        first = self.pieces[0] if self.pieces else None
        return first[1] if first and self.pieces_float[0][0] == 0.0 else None

    @property
    def upper_float(self) -> float | None:
        return self.pieces_float[0][1] if self.pieces and self.pieces_float[0][0] == 0.0 else None

    def to_json(self) -> dict[str, Any]:
        return {
            "pieces": [list(p) for p in self.pieces],
            # an unbounded piece ends at "oo" in ``pieces`` and null here (JSON has no infinity)
            "pieces_float": [[lo, hi if math.isfinite(hi) else None] for lo, hi in self.pieces_float],
            "upper": self.upper,
            "upper_float": self.upper_float,
            "boundary_conditions": list(self.boundary_conditions),
        }


def _fraction(x: Any) -> Fraction:
    return Fraction(int(x.p), int(x.q))  # a sympy Rational, exactly


@dataclass
class _Root:
    """A positive real root of a Jury condition: the sympy number, its isolating interval [lo, hi] (exact),
    the indices of the conditions that vanish there, and the irreducible factor it is a root of."""

    value: Any
    lo: Fraction
    hi: Fraction
    conditions: set[int]
    factor: Any

    def refine(self) -> None:
        """Halve the isolating interval (a degenerate one, a rational root, stays as it is)."""
        import sympy as sp  # deferred on purpose: see frozen_interval

        if self.lo == self.hi:
            return
        width = self.hi - self.lo
        a, b = self.factor.refine_root(
            sp.Rational(self.lo.numerator, self.lo.denominator),
            sp.Rational(self.hi.numerator, self.hi.denominator),
            eps=sp.Rational(width.numerator, width.denominator) / 2,
        )
        self.lo, self.hi = _fraction(a), _fraction(b)


def _positive_roots(conditions: list[Any], rho: Any) -> list[_Root]:
    """Every positive real root of the Jury conditions, in exact increasing order, with disjoint intervals.

    The order is decided on the isolating intervals, refined until they are disjoint, never on floats: two
    roots 10^18 and 10^18 + 1 are one float apart from nothing.
    """
    import sympy as sp  # deferred on purpose: see frozen_interval

    by_factor: dict[Any, set[int]] = {}
    for index, cond in enumerate(conditions):
        if cond.free_symbols:
            for factor, _ in sp.factor_list(cond, rho)[1]:
                by_factor.setdefault(sp.Poly(factor, rho).monic(), set()).add(index)
    roots = []
    for factor, indices in by_factor.items():
        for value, ((a, b), _) in zip(factor.real_roots(), factor.intervals(), strict=True):
            root = _Root(value, _fraction(a), _fraction(b), indices, factor)
            while root.lo < 0 < root.hi:  # 0 is a root of the factor rho only: refine off it
                root.refine()
            if root.lo > 0 or root.lo == 0 < root.hi:
                roots.append(root)
    roots.sort(key=lambda r: r.lo)
    changed = True
    while changed:  # distinct irreducible factors share no root, so refinement separates every pair
        changed = False
        for left, right in zip(roots[:-1], roots[1:]):
            if not left.hi < right.lo:
                left.refine()
                right.refine()
                changed = True
        roots.sort(key=lambda r: r.lo)
    return roots


@lru_cache(maxsize=256)
def frozen_interval(system: SampledSystem) -> FrozenInterval:
    """The frozen-rho Schur set of A_d(rho), in closed form from the Jury conditions (cached per system)."""
    import sympy as sp  # deferred on purpose: only the closed-form roots need sympy (0.3 s to import)

    from certify.derivations.jury import CONDITION_NAMES

    rho = sp.Symbol("rho", positive=True)
    # the shipped Jury conditions (certify.derived) are field arithmetic: on sympy Rationals and a symbol
    # they give the exact polynomials in rho of this system
    k1, k2, Tc = (sp.Rational(x.numerator, x.denominator) for x in (system.k1, system.k2, system.Tc))
    conditions = [sp.expand(c) for c in derived.frozen_jury(k1, k2, Tc, rho)]
    roots = _positive_roots(conditions, rho)
    # one rational sample point strictly inside each piece between consecutive roots (exact, from the
    # disjoint isolating intervals): 0 < p_0 < r_1 <= b_1 < p_1 < a_2 <= r_2 < ... < r_n <= b_n < p_n
    ends = [(Fraction(0), Fraction(0))] + [(root.lo, root.hi) for root in roots]
    samples = [(left[1] + right[0]) / 2 for left, right in zip(ends[:-1], ends[1:])] + [ends[-1][1] + 1]
    cuts = [(sp.Integer(0), ())] + [(root.value, tuple(sorted(root.conditions))) for root in roots] + [(sp.oo, ())]
    pieces: list[tuple[Any, Any, tuple[int, ...]]] = []  # (lo, hi, the conditions vanishing at hi)
    for (lo, _), (hi, vanishing), q in zip(cuts[:-1], cuts[1:], samples, strict=True):
        if all(v > 0 for v in derived.frozen_jury(system.k1, system.k2, system.Tc, q)):
            if pieces and pieces[-1][1] is lo:  # a root that is not a sign change: merge
                pieces[-1] = (pieces[-1][0], hi, vanishing)
            else:
                pieces.append((lo, hi, vanishing))
    names = tuple(
        "none" if hi == sp.oo else ", ".join(CONDITION_NAMES[i] for i in vanishing) for _, hi, vanishing in pieces
    )
    return FrozenInterval(
        system=system,
        pieces=tuple((sp.sstr(sp.radsimp(lo)), sp.sstr(sp.radsimp(hi))) for lo, hi, _ in pieces),
        pieces_float=tuple((float(lo), float(hi) if hi != sp.oo else math.inf) for lo, hi, _ in pieces),
        boundary_conditions=names,
    )


# the same end, fast and in floats: a cap for searches and a sweep column, never a claim ----------------
JURY_DEGREE = 4  # the Jury conditions of A_d(rho) are polynomials of degree <= 4 in rho


def _jury_polynomials(system: SampledSystem) -> list[list[Fraction]]:
    """Exact coefficients (constant first) of each Jury condition in rho, by Newton interpolation at rho = 0..4.

    In integers: with the values at the nodes over their common denominator D, the Newton coefficient of order j
    is the j-th forward difference over j!, so 4! D times every coefficient is an integer and only the final
    coefficients become Fractions (the same values as divided differences in Fractions).
    """
    nodes = range(JURY_DEGREE + 1)
    values = [derived.frozen_jury(system.k1, system.k2, system.Tc, Fraction(r)) for r in nodes]
    factorial = math.factorial(JURY_DEGREE)
    polys = []
    for i in range(len(values[0])):
        exact = [Fraction(values[r][i]) for r in nodes]
        D = math.lcm(*[v.denominator for v in exact])
        differences = [v.numerator * (D // v.denominator) for v in exact]
        weights = []  # 4! / j! times the j-th forward difference at 0: integers
        for j in range(len(differences)):
            weights.append(differences[0] * (factorial // math.factorial(j)))
            differences = [b - a for a, b in zip(differences, differences[1:])]
        coeffs = [0] * len(weights)  # expand the Newton form: sum weights[j] prod_{m<j} (rho - m)
        for j in range(len(weights) - 1, -1, -1):
            coeffs = [(coeffs[m - 1] if m else 0) - j * coeffs[m] for m in range(len(coeffs))]
            coeffs[0] += weights[j]
        polys.append([Fraction(c, factorial * D) for c in coeffs])
    return polys


@lru_cache(maxsize=64)  # a sweep point asks for its cap, then its search does; SampledSystem is frozen
def frozen_upper_float(system: SampledSystem) -> float | None:
    """``frozen_interval(system).upper_float`` without sympy (about 1 ms instead of 40): float roots of the Jury
    polynomials, each piece's stability decided exactly at a rational point inside it.  None: rho just above 0
    is not stable; inf: no upper end.  A float estimate for capping searches, never a verdict."""
    import numpy as np

    roots = set()
    for coeffs in _jury_polynomials(system):
        while coeffs and coeffs[-1] == 0:
            coeffs = coeffs[:-1]
        if len(coeffs) > 1:
            for r in np.roots([float(c) for c in reversed(coeffs)]):
                if abs(r.imag) <= 1e-7 * max(1.0, abs(r.real)) and r.real > 0:
                    roots.add(float(r.real))
    cuts = [0.0, *sorted(roots), math.inf]
    end = None
    for lo, hi in zip(cuts[:-1], cuts[1:]):
        inside = Fraction(lo + 1.0) if hi == math.inf else Fraction((lo + hi) / 2)
        if not all(v > 0 for v in derived.frozen_jury(system.k1, system.k2, system.Tc, inside)):
            break
        end = hi  # stable here: the piece from 0 reaches at least hi (a root without a sign change merges)
    return end


__all__ = [
    "FrozenInterval",
    "frozen_interval",
    "frozen_upper_float",
    "JURY_DEGREE",
    "frozen_schur_exact",
    "spectral_radius",
    "cubic_is_schur_exact",
    "charpoly_coefficients",
    "has_root_outside",
]
