"""Exact linear algebra on small ``Fraction`` matrices, and rigorous eigenvalue bounds.

Positive definiteness of a symmetric M is decided by Sylvester's criterion: every leading
principal minor D_k > 0.  The minors come from fraction-free (Bareiss) elimination of the
integer matrix N = d M, d > 0 the common denominator, so the decision takes integer products
and exact integer divisions only; D_k / D_{k-1} are the pivots of M's LDL^T without pivoting
(:func:`ldl_pivots`, the same test in Fractions).  A rigorous lower bound t on lambda_min(M) is a
rational for which M - t I > 0 is proved exactly this way.  Float helpers (:func:`scaled_float`,
:func:`min_eig_estimate`) only steer the search for t; they never decide.

No solver is imported here.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from fractions import Fraction
from itertools import chain

import numpy as np

from certify.engine.budget import SizeLimitReached, checkpoint

Matrix = Sequence[Sequence[Fraction]]
ExactMatrix = tuple[tuple[Fraction, ...], ...]

#: Size limits of exact integer work: past them a step decides nothing (SizeLimitReached, exit 3), before it holds
#: the integers.  A file may carry hundreds of unrelated 400-digit numbers, whose common denominator alone has
#: hundreds of thousands of digits; certify's own certificates stay below 400 bits in every test.
#: The common denominator of one matrix, in bits (the lcm of about 49 unrelated 400-digit denominators).
MAX_DENOMINATOR_BITS = 2**16
#: n^3 b for the elimination of an n x n matrix of b-bit integers: Bareiss's step-k entries are (k+1)-minors, so the
#: widest step holds about n^3 b / 13.5 bits (about 320 MB at this limit; n = 16 allows b = 8.4 million bits).
MAX_ELIMINATION_BITS = 2**35


def _over_common_denominator(entries: Sequence[Fraction]) -> tuple[list[int], int]:
    """(numerators, d) with entries = numerators / d, d the lcm of the entries' denominators."""
    d = math.lcm(*[x.denominator for x in entries])
    return [x.numerator * (d // x.denominator) for x in entries], d


def matmul(X: Matrix, Y: Matrix) -> ExactMatrix:
    """X Y, exactly: each entry one integer dot product over the common denominators of its row and column.

    The same values as summing Fraction products (a third of the time: one gcd per entry instead of one per
    product and sum); entries without ``numerator``/``denominator`` (floats) take the plain Fraction sum.
    """
    n, m, p = len(X), len(Y), len(Y[0])
    try:
        rows = [_over_common_denominator(X[i]) for i in range(n)]
        columns = [_over_common_denominator([Y[k][j] for k in range(m)]) for j in range(p)]
    except AttributeError:
        return tuple(tuple(sum((X[i][k] * Y[k][j] for k in range(m)), Fraction(0)) for j in range(p)) for i in range(n))
    return tuple(tuple(Fraction(sum(a * b for a, b in zip(r, c)), dr * dc) for c, dc in columns) for r, dr in rows)


def transpose(X: Matrix) -> ExactMatrix:
    return tuple(tuple(X[i][j] for i in range(len(X))) for j in range(len(X[0])))


def integer_form(M: Matrix) -> tuple[list[list[int]], int]:
    """(N, d) with M = N / d exactly: d > 0 the lcm of the entries' denominators, N integer.

    An entry that is neither an int nor a Fraction (a float) is first converted exactly by ``Fraction``.
    Raises :class:`SizeLimitReached` (nothing decided) when d would pass :data:`MAX_DENOMINATOR_BITS` bits.
    """
    rows = [[x if isinstance(x, (int, Fraction)) else Fraction(x) for x in row] for row in M]
    denominators = {x.denominator for row in rows for x in row}  # each distinct one once: the lcm of a set
    if sum(map(int.bit_length, denominators)) <= MAX_DENOMINATOR_BITS:  # bits(lcm) <= bits(product): within
        d = math.lcm(*denominators)
    else:
        d = 1
        for q in denominators:
            d = math.lcm(d, q)
            if d.bit_length() > MAX_DENOMINATOR_BITS:  # the fold stops here: its cost is bounded by the limit
                raise SizeLimitReached(
                    f"the common denominator of a {len(rows)} x {len(rows[0])} matrix has more than "
                    f"{MAX_DENOMINATOR_BITS} bits (certify's size limit of one exact matrix)"
                )
    return [[x.numerator * (d // x.denominator) for x in row] for row in rows], d


def _integer_product(X: Sequence[Sequence[int]], Y: Sequence[Sequence[int]]) -> list[list[int]]:
    columns = list(zip(*Y))
    product = []
    for row in X:
        checkpoint()  # n^2 products of up to 2^16-bit integers per row
        product.append([sum(a * b for a, b in zip(row, column)) for column in columns])
    return product


def _integer_congruence(A: Matrix, P: Matrix) -> tuple[list[list[int]], int, list[list[int]], int]:
    """(N_A^T N_P N_A, a^2, N_P, p) with A = N_A / a and P = N_P / p (:func:`integer_form`): A^T P A is the first
    over a^2 p."""
    NA, a = integer_form(A)
    NP, p = integer_form(P)
    return _integer_product(list(zip(*NA)), _integer_product(NP, NA)), a * a, NP, p


def congruence(A: Matrix, P: Matrix) -> ExactMatrix:
    """A^T P A, exactly: N_A^T N_P N_A / (a^2 p) over integers (A = N_A / a, P = N_P / p), one Fraction per entry.

    The same values as ``matmul(transpose(A), matmul(P, A))`` (Fractions are canonical); the intermediate P A is
    never normalised.
    """
    product, a2, _, p = _integer_congruence(A, P)
    denominator = a2 * p
    return tuple(tuple(Fraction(x, denominator) for x in row) for row in product)


def stein(A: Matrix, P: Matrix) -> ExactMatrix:
    """P - A^T P A, exactly: (a^2 N_P - N_A^T N_P N_A) / (a^2 p) over integers, one Fraction per entry.

    The same values as ``subtract(P, congruence(A, P))``, the matrix of the Lyapunov (Stein) inequality (lmi).
    """
    product, a2, NP, p = _integer_congruence(A, P)
    denominator = a2 * p
    return tuple(
        tuple(Fraction(a2 * x - y, denominator) for x, y in zip(row_P, row)) for row_P, row in zip(NP, product)
    )


def subtract(X: Matrix, Y: Matrix) -> ExactMatrix:
    return tuple(tuple(X[i][j] - Y[i][j] for j in range(len(X[0]))) for i in range(len(X)))


def shift(M: Matrix, t: Fraction) -> ExactMatrix:
    """M - t I."""
    return tuple(tuple(M[i][j] - (t if i == j else 0) for j in range(len(M))) for i in range(len(M)))


def ldl_pivots(M: Matrix) -> tuple[Fraction, ...]:
    """Pivots d_1..d_k of M = L D L^T (no pivoting), stopping at the first pivot <= 0.

    M is symmetric positive definite iff all n pivots are returned and are > 0.
    """
    n = len(M)
    work = [list(map(Fraction, row)) for row in M]
    pivots = []
    for k in range(n):
        d = work[k][k]
        pivots.append(d)
        if d <= 0:
            break
        for i in range(k + 1, n):
            factor = work[i][k] / d
            if factor:
                for j in range(k + 1, i + 1):
                    work[i][j] -= factor * work[k][j]
                    work[j][i] = work[i][j]
    return tuple(pivots)


def leading_minors_positive(N: Sequence[Sequence[int]]) -> bool:
    """Sylvester's test of the symmetric integer matrix N: is every leading principal minor D_1..D_n > 0?

    Fraction-free elimination (Bareiss): at step k the pivot work[k][k] is D_{k+1}, and every update
    (D_{k+1} w_ij - w_ki w_kj) / D_k divides exactly (Sylvester's identity), so the entries stay integers
    (minors of N).  The elimination keeps N's symmetry, so only the upper triangle is updated and read.  It
    stops at the first minor <= 0; until then each divisor D_k is > 0.  Raises :class:`SizeLimitReached` (nothing
    decided) before any work when n^3 b > :data:`MAX_ELIMINATION_BITS` (b the largest entry's bits).
    """
    n = len(N)
    bits = max(map(int.bit_length, map(abs, chain.from_iterable(N))), default=0)
    if n**3 * bits > MAX_ELIMINATION_BITS:
        raise SizeLimitReached(
            f"the elimination of a {n} x {n} matrix of {bits}-bit integers would hold about "
            f"{n**3 * bits // (27 * 2**22)} MB at its widest step (certify's size limit: n^3 b <= 2^35)"
        )
    work = [list(row) for row in N]
    previous = 1
    for k in range(n):
        pivot = work[k][k]
        if pivot <= 0:
            return False
        row_k = work[k]
        checkpoint()  # a row of 400-digit entries costs seconds: a command's budget binds here
        for i in range(k + 1, n):
            row_i, w_ki = work[i], row_k[i]
            for j in range(i, n):
                row_i[j] = (pivot * row_i[j] - w_ki * row_k[j]) // previous
        previous = pivot
    return True


def is_positive_definite(M: Matrix) -> bool:
    """Exact test of M > 0 for a symmetric rational M: symmetric, and Sylvester's test of N = d M."""
    if any(M[i][j] != M[j][i] for i in range(len(M)) for j in range(i)):
        return False
    N, _ = integer_form(M)
    return leading_minors_positive(N)


def to_float(M: Matrix) -> np.ndarray:
    """M rounded to floats entrywise (raises OverflowError beyond the float range; see :func:`scaled_float`)."""
    return np.array([[float(x) for x in row] for row in M], dtype=float)


def safe_float(x: Fraction) -> float:
    """float(x), or +-inf when |x| is beyond the float range (for printing estimates and bounds)."""
    try:
        return float(x)
    except OverflowError:
        return math.inf if x > 0 else -math.inf


def scaled_float(M: Matrix) -> tuple[np.ndarray, int]:
    """(M 2^-e as floats, e) with max |entry| of M 2^-e in [1/2, 2]: no overflow for any rational M.

    Scaling by a power of two is exact, so eigenvalue estimates of M are
    2^e times those of the returned matrix; entries far below the largest
    underflow to 0, which only costs accuracy relative to |M|.
    """
    rows = [[x if isinstance(x, (int, Fraction)) else Fraction(x) for x in row] for row in M]
    biggest = max(abs(x) for row in rows for x in row)
    if biggest == 0:
        return np.zeros((len(M), len(M[0]))), 0
    e = biggest.numerator.bit_length() - biggest.denominator.bit_length()
    # p / (q 2^e) as one correctly rounded integer division: the float of the exact value x 2^-e, as float() of
    # that Fraction would give, without normalising a Fraction per entry
    if e >= 0:
        scaled = [[x.numerator / (x.denominator << e) for x in row] for row in rows]
    else:
        scaled = [[(x.numerator << -e) / x.denominator for x in row] for row in rows]
    return np.array(scaled, dtype=float), e


def _ldexp(x: float, e: int) -> float:
    try:
        return math.ldexp(x, e)
    except OverflowError:
        return math.copysign(math.inf, x)


def _scaled_min_eig(M: Matrix) -> tuple[float, int]:
    Ms, e = scaled_float(M)
    return float(np.linalg.eigvalsh(Ms)[0]), e


def min_eig_estimate(M: Matrix) -> float:
    """lambda_min of the exact symmetric M as a float (an estimate, not a proof; +-inf beyond the float range)."""
    lam, e = _scaled_min_eig(M)
    return _ldexp(lam, e)


def min_eig_lower_bound(M: Matrix, digits: int = 12) -> Fraction:
    """A t with M - t I > 0 proved exactly, so lambda_min(M) > t.

    Tries t just below the float estimate first (relative backoffs 1e-9 .. 1),
    so the bound is tight when the estimate is good and rigorous always.  The
    search runs on M 2^-e (:func:`scaled_float`), so huge or tiny M neither
    overflow nor lose the bound; t = t_s 2^e is exact.
    """
    estimate, e = _scaled_min_eig(M)
    power = Fraction(2) ** e
    for backoff in (1e-9, 1e-6, 1e-3, 1e-1, 1.0):
        # step below the estimate; at least a 1e-12 fraction of |M| (= 1 after scaling) so a zero estimate still moves
        delta = max(abs(estimate), 1e-12) * backoff
        t = Fraction(f"{estimate - delta:.{digits - 1}e}") * power
        if is_positive_definite(shift(M, t)):
            return t
    # Gershgorin: lambda_min >= min_i (m_ii - sum_j |m_ij|); minus 1 so the inequality is strict.
    return min(M[i][i] - sum(abs(M[i][j]) for j in range(len(M)) if j != i) for i in range(len(M))) - 1


__all__ = [
    "Matrix",
    "ExactMatrix",
    "matmul",
    "transpose",
    "congruence",
    "integer_form",
    "MAX_DENOMINATOR_BITS",
    "MAX_ELIMINATION_BITS",
    "stein",
    "leading_minors_positive",
    "subtract",
    "shift",
    "ldl_pivots",
    "is_positive_definite",
    "to_float",
    "safe_float",
    "scaled_float",
    "min_eig_estimate",
    "min_eig_lower_bound",
]
