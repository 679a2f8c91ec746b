"""Search side: candidate spectrum-maximising products, ranked by rho(Pi)^(1/k) in floats.

A product Pi = A_{w_k} ... A_{w_1} of the word w = (w_1, ..., w_k) (first applied first) is a *spectrum-
maximising product* (s.m.p.) when rho(Pi)^(1/k) = JSR.  Candidates come from every primitive word up to the
length an evaluation budget allows (Lyndon words: one per cyclic class, no powers, as cyclic rotations and
powers have the same growth), evaluated in batches, plus the longer block products the witness search finds
(:func:`certify.engine.witness.block_search.search_patterns`, e.g. A_0^12 A_1 for Gripenberg's pair).
Floats only rank; whether the best candidate is an s.m.p. is proved or not by the invariant polytope
(:mod:`certify.engine.jsr.exact`).
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass

import numpy as np

from certify.engine.jsr.matrix_set import MatrixSet
from certify.engine.witness.block_search import Pattern

Word = tuple[int, ...]
#: products evaluated by the exhaustive part (all primitive words up to the length this allows)
EVALUATIONS = 40_000
#: longest word taken from a block pattern (longer products make the exact field too large)
MAX_WORD = 64
#: candidates within this relative distance of the best growth count as ties
TIE = 1e-9


@dataclass(frozen=True)
class Candidate:
    """A primitive word in its least rotation and its float growth rate rho(Pi)^(1/k) (a ranking, not a claim)."""

    word: Word
    growth: float

    @property
    def length(self) -> int:
        return len(self.word)


def canonical(word: Sequence[int]) -> Word:
    """The primitive root of ``word`` (w = u^r -> u) in its lexicographically least cyclic rotation."""
    w = tuple(word)
    k = len(w)
    for period in range(1, k + 1):
        if k % period == 0 and w == w[:period] * (k // period):
            w = w[:period]
            break
    return min(w[i:] + w[:i] for i in range(len(w)))


def _is_lyndon(word: Word) -> bool:
    """``word`` is strictly smaller than each of its proper rotations: Duval's scan, in one pass, finds its first
    Lyndon factor, which is the whole word exactly when it is one (the rotations test was a tenth of a JSR search)."""
    k, j = 0, 1
    while j < len(word) and word[k] <= word[j]:
        k = 0 if word[k] < word[j] else k + 1
        j += 1
    return j == len(word) and k == 0


def _growth(products: np.ndarray, logs: np.ndarray, length: int) -> np.ndarray:
    radii = np.max(np.abs(np.linalg.eigvals(products)), axis=-1)
    with np.errstate(divide="ignore"):
        growth: np.ndarray = np.exp((np.log(radii) + logs) / length)
    return growth


def _normalised(products: np.ndarray, logs: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    scale = np.max(np.abs(products), axis=(1, 2))
    scale = np.where(scale > 0, scale, 1.0)
    return products / scale[:, None, None], logs + np.log(scale)


def exhaustive(floats: Sequence[np.ndarray], evaluations: int = EVALUATIONS) -> list[Candidate]:
    """Every Lyndon word up to the longest length whose words all fit in ``evaluations`` products (<= MAX_WORD)."""
    m = len(floats)
    letters = np.stack(floats)
    words: list[Word] = [(i,) for i in range(m)]
    products, logs = _normalised(letters.copy(), np.zeros(m))
    out: list[Candidate] = []
    length, spent = 1, m
    while True:
        keep = [t for t, w in enumerate(words) if _is_lyndon(w)]
        growth = _growth(products[keep], logs[keep], length)
        out += [Candidate(words[t], float(g)) for t, g in zip(keep, growth)]
        if spent + m * len(words) > evaluations or length >= MAX_WORD or m == 1:
            return out  # (one letter: its powers have the growth of the letter itself)
        spent += m * len(words)
        products, logs = _normalised(
            np.concatenate([letters[a] @ products for a in range(m)]), np.concatenate([logs] * m)
        )
        words = [w + (a,) for a in range(m) for w in words]
        length += 1


def pattern_word(pattern: Pattern) -> Word:
    return tuple(i for i, n in pattern for _ in range(n))


def growth_of(floats: Sequence[np.ndarray], word: Word) -> float:
    """rho(Pi)^(1/k) of one word, with the products normalised as they grow (no overflow)."""
    product, log_scale = np.eye(len(floats[0])), 0.0
    for i in word:
        product = floats[i] @ product
        biggest = float(np.max(np.abs(product)))
        if biggest == 0:
            return 0.0
        product, log_scale = product / biggest, log_scale + math.log(biggest)
    radius = float(np.max(np.abs(np.linalg.eigvals(product))))
    return math.exp((math.log(radius) + log_scale) / len(word)) if radius > 0 else 0.0


def candidates(matrices: MatrixSet, extra: Iterable[Pattern] = (), evaluations: int = EVALUATIONS) -> list[Candidate]:
    """Candidates best first (one per cyclic class), from the exhaustive words and the ``extra`` block patterns."""
    floats, e = matrices.scaled_floats()  # growth of the scaled set: every ranking is the same
    found = {c.word: c for c in exhaustive(floats, max(evaluations // max(matrices.dimension, 1) ** 2 * 4, 64))}
    for pattern in extra:
        if not 0 < sum(n for _, n in pattern) <= MAX_WORD:
            continue  # a block product thousands of steps long (near-identity sets): no exact field for it
        word = canonical(pattern_word(pattern))
        if word not in found:
            found[word] = Candidate(word, growth_of(floats, word))
    ranked = sorted(found.values(), key=lambda c: (-c.growth, c.length, c.word))
    return [Candidate(c.word, _unscaled(c.growth, e)) for c in ranked]


def _unscaled(growth: float, e: int) -> float:
    """growth 2^e as a float, inf beyond the float range (a 399-digit entry): the ranking above is exact anyway."""
    try:
        return math.ldexp(growth, e)
    except OverflowError:
        return math.inf


def ties(ranked: Sequence[Candidate]) -> list[Candidate]:
    """The candidates whose growth is within :data:`TIE` of the best (the best first)."""
    if not ranked:
        return []
    top = ranked[0].growth
    return [c for c in ranked if c.growth >= top * (1 - TIE)]


__all__ = ["EVALUATIONS", "MAX_WORD", "TIE", "Candidate", "Word", "canonical", "candidates", "exhaustive", "ties"]
