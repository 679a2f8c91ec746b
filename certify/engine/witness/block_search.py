"""Float search for switching patterns of fast growth: words, block grids, integer hill climbing.

A *pattern* is a tuple of blocks (letter, repetitions), first block first; its product is
M_{i_last}^{n_last} ... M_{i_first}^{n_first} and its score the log growth per step
log rho(Pi) / length.  Near-identity matrices (A_d of (Ad) with small Tc) have their fastest
growing products thousands of steps long, so besides short words the search scans two-block
patterns A_i^m A_j^n on a geometric grid of lengths (up to the slowest letter's time scale),
refines the best by integer coordinate search on the block lengths (plus a few climbs from random
block patterns, fixed seed), and grows them into longer block patterns
(A_i^{m1} A_j^{n1} A_i^{m2} A_j^{n2} ...) refined the same way.

Everything here is floating point and decides nothing: it ranks candidates for the rigorous
proof of :mod:`certify.engine.witness.radius_proof`.  Every search is bounded by a :class:`SearchBudget`
(seconds and evaluations, the seconds capped by the command's active budget) and stops early when every
climb has converged.
"""

from __future__ import annotations

import math
import time
from collections.abc import Iterator, Sequence
from dataclasses import dataclass

import numpy as np

from certify.engine.budget import active_remaining

Pattern = tuple[tuple[int, int], ...]

#: grid ratio between consecutive block lengths past 12 (about 16 lengths per decade)
GRID_RATIO = 1.15
MAX_BLOCK_CAP = 10**9
#: cond(V) above which powers use repeated squaring instead of the eigendecomposition
EIGEN_CONDITION_LIMIT = 1e7
#: block prefixes whose products a scorer keeps (about 100 bytes each for 3 x 3 letters)
PREFIX_CACHE_LIMIT = 100_000


@dataclass(frozen=True)
class SearchBudget:
    """Bounds on one search.  ``max_block`` None: from the letters' slowest time scale (capped)."""

    seconds: float = 5.0
    evaluations: int = 200_000
    max_block: int | None = None
    word_length: int = 10  # exhaustive (Lyndon) words up to this length, as far as the budget goes
    pattern_blocks: int = 6  # longest block pattern the climb grows to
    keep: int = 6  # candidates returned
    restarts: int = 8  # climbs from random block patterns (a fixed seed: the search is reproducible)


@dataclass(frozen=True)
class Candidate:
    """A pattern and its float log growth per step (a ranking, not a claim)."""

    pattern: Pattern
    log_growth: float

    @property
    def length(self) -> int:
        return sum(n for _, n in self.pattern)


class Meter:
    """Counts evaluations and time against a budget (its seconds capped by what the command's active budget,
    :func:`certify.engine.budget.active_remaining`, has left when the search starts)."""

    def __init__(self, budget: SearchBudget):
        self.budget = budget
        self.start = time.perf_counter()
        self.evaluations = 0
        self.limit = min(budget.seconds, active_remaining())

    @property
    def seconds(self) -> float:
        return time.perf_counter() - self.start

    def exhausted(self) -> bool:
        return self.evaluations >= self.budget.evaluations or self.seconds >= self.limit


class PowerTable:
    """M^n as (matrix with max |entry| 1, log of the scale), for any n >= 0, without overflow."""

    def __init__(self, M: np.ndarray):
        self.M = np.asarray(M, dtype=float)
        self.cache: dict[int, tuple[np.ndarray, float]] = {}
        w, V = np.linalg.eig(self.M)
        usable = np.all(np.isfinite(V)) and np.all(w != 0) and np.linalg.cond(V) < EIGEN_CONDITION_LIMIT
        self.eigen = (np.log(w.astype(complex)), V, np.linalg.inv(V)) if usable else None

    def power(self, n: int) -> tuple[np.ndarray, float]:
        if n not in self.cache:
            if len(self.cache) > 4096:  # a long climb visits many lengths: keep memory bounded
                self.cache.clear()
            self.cache[n] = self._eigen_power(n) if self.eigen is not None else self._squaring_power(n)
        return self.cache[n]

    def _eigen_power(self, n: int) -> tuple[np.ndarray, float]:
        if self.eigen is None:  # power() calls this only with an eigendecomposition
            raise AssertionError("no usable eigendecomposition")
        logw, V, Vi = self.eigen
        exponent = n * logw
        shift = float(np.max(exponent.real))
        M = ((V * np.exp(exponent - shift)) @ Vi).real
        return _normalised(M, shift)

    def _squaring_power(self, n: int) -> tuple[np.ndarray, float]:
        result, log_scale = np.eye(len(self.M)), 0.0
        base, base_log = _normalised(self.M, 0.0)
        while n:
            if n & 1:
                result, log_scale = _normalised(base @ result, log_scale + base_log)
            n >>= 1
            if n:
                base, base_log = _normalised(base @ base, 2 * base_log)
        return result, log_scale


def _normalised(M: np.ndarray, log_scale: float) -> tuple[np.ndarray, float]:
    biggest = float(np.abs(M).max()) if M.size else 0.0  # the method, not np.max: its dispatch is most of the cost
    if not (biggest > 0 and math.isfinite(biggest)):
        return np.zeros_like(M), -math.inf
    return M / biggest, log_scale + math.log(biggest)


class GrowthScorer:
    """log rho(Pi) / length of a pattern, from cached normalised powers; counts evaluations on a meter."""

    def __init__(self, matrices: Sequence[np.ndarray], meter: Meter):
        self.tables = [PowerTable(M) for M in matrices]
        self.meter = meter
        self.memo: dict[Pattern, float] = {}
        # (normalised product, log scale) of each block prefix scored: a climb moves one block at a time, so its
        # trials share the product of the blocks before the moved one (the same operations, the same bits)
        self.prefixes: dict[Pattern, tuple[np.ndarray, float]] = {}

    def __call__(self, pattern: Pattern) -> float:
        pattern = canonical(pattern)
        if pattern not in self.memo:
            self.meter.evaluations += 1
            self.memo[pattern] = self._score(pattern)
        return self.memo[pattern]

    def two_block_row(self, first: tuple[int, int], letter: int, lengths: Sequence[int]) -> None:
        """Score (first, (letter, n)) for every n of ``lengths`` (letter != first's) in one stacked product and
        one stacked eigenvalue call.

        The scores are :meth:`_score`'s bit for bit (numpy's stacked matmul and eigvals compute each slice as the
        2-d call does, and the sums are taken in the same order); each new pattern counts one evaluation.  The
        two-block grid is most of a search's evaluations (about 8,000 of 10,000 on the paper's letters), and one
        call per pattern spends nearly all its time in numpy's per-call overhead on 3 x 3 matrices."""
        i, m = first
        if letter == i:  # one block (i, m + n): its score is the power's, not a product of two
            raise ValueError(f"two_block_row needs two letters, got {letter} twice")
        keys = {n: canonical(((i, m), (letter, n))) for n in lengths}
        todo = [n for n in lengths if keys[n] not in self.memo]
        if not todo:
            return
        self.meter.evaluations += len(todo)
        P, s = self.tables[i].power(m)
        powers = [self.tables[letter].power(n) for n in todo]
        scores = [-math.inf] * len(todo)
        if s != -math.inf:
            with np.errstate(all="ignore"):
                products = np.array([Q for Q, _ in powers]) @ P
                biggest = np.abs(products).max(axis=(1, 2))
            finite = [k for k, b in enumerate(biggest) if b > 0 and math.isfinite(b) and powers[k][1] != -math.inf]
            if finite:
                with np.errstate(all="ignore"):
                    normed = products[finite] / biggest[finite][:, None, None]
                    radii = np.abs(np.linalg.eigvals(normed)).max(axis=1)
                for k, rad in zip(finite, radii.tolist()):
                    if rad > 0 and math.isfinite(rad):
                        log_scale = s + powers[k][1] + math.log(float(biggest[k]))
                        scores[k] = (math.log(rad) + log_scale) / (m + todo[k])
        for n, score in zip(todo, scores):
            self.memo[keys[n]] = score

    def _score(self, pattern: Pattern) -> float:
        M, log_scale, start = self._longest_prefix(pattern)
        for k in range(start, len(pattern)):
            letter, reps = pattern[k]
            P, s = self.tables[letter].power(reps)
            M, log_scale = _normalised(P @ M, log_scale + s)
            if log_scale == -math.inf:
                return -math.inf
            if k + 1 < len(pattern):
                self.prefixes[pattern[: k + 1]] = (M, log_scale)
        with np.errstate(all="ignore"):
            rad = float(np.abs(np.linalg.eigvals(M)).max())
        if not (rad > 0 and math.isfinite(rad)):
            return -math.inf
        return (math.log(rad) + log_scale) / sum(r for _, r in pattern)

    def _longest_prefix(self, pattern: Pattern) -> tuple[np.ndarray, float, int]:
        """(product, log scale, blocks done) of the longest proper prefix already scored (none: the identity)."""
        if len(self.prefixes) > PREFIX_CACHE_LIMIT:  # a long search visits many prefixes: keep memory bounded
            self.prefixes.clear()
        for k in range(len(pattern) - 1, 0, -1):
            found = self.prefixes.get(pattern[:k])
            if found is not None:
                return found[0], found[1], k
        return np.eye(len(self.tables[0].M)), 0.0, 0


def canonical(pattern: Pattern) -> Pattern:
    """Merge equal neighbours (cyclically), drop the repetition of a shorter period, rotate to the least form."""
    blocks: list[tuple[int, int]] = []
    for letter, reps in pattern:
        if reps <= 0:
            continue
        if blocks and blocks[-1][0] == letter:
            blocks[-1] = (letter, blocks[-1][1] + reps)
        else:
            blocks.append((letter, int(reps)))
    if len(blocks) > 1 and blocks[0][0] == blocks[-1][0]:  # the product is a cycle: first and last join
        blocks[0] = (blocks[0][0], blocks[0][1] + blocks.pop()[1])
    k = len(blocks)
    for period in range(1, k):
        if k % period == 0 and blocks == blocks[period:] + blocks[:period]:
            blocks = blocks[:period]
            break
    if not blocks:
        return ()
    return min(tuple(blocks[i:] + blocks[:i]) for i in range(len(blocks)))


def lyndon_words(letters: int, max_length: int) -> Iterator[tuple[int, ...]]:
    """Lyndon words over range(letters) up to ``max_length`` (Duval): one word per cyclic class of primitive words."""
    word = [-1]
    while word:
        word[-1] += 1
        yield tuple(word)
        m = len(word)
        while len(word) < max_length:
            word.append(word[-m])
        while word and word[-1] == letters - 1:
            word.pop()


def default_max_block(matrices: Sequence[np.ndarray]) -> int:
    """About 30 times the slowest time scale of the letters: decay 1/|log rho|, period 2 pi/theta,
    and mode separation 1/log(|l1|/|l2|), capped at MAX_BLOCK_CAP."""
    scale = 1.0
    for M in matrices:
        values = np.linalg.eigvals(M)
        moduli = np.sort(np.abs(values))[::-1]
        top = values[np.argmax(np.abs(values))]
        if moduli[0] > 0:
            scale = max(scale, 1.0 / max(abs(math.log(moduli[0])), 1e-300))
            if abs(np.angle(top)) > 0:
                scale = max(scale, 2 * math.pi / abs(np.angle(top)))
            below = [m for m in moduli[1:] if m < moduli[0] * (1 - 1e-12)]
            if below and below[0] > 0:
                scale = max(scale, 1.0 / math.log(moduli[0] / below[0]))
    return int(min(MAX_BLOCK_CAP, max(16, 30 * scale)))


def length_grid(max_block: int) -> list[int]:
    """1 .. 12, then geometric with ratio GRID_RATIO, up to ``max_block``."""
    out, x = set(range(1, min(max_block, 12) + 1)), 12.0
    while x < max_block:
        x *= GRID_RATIO
        out.add(min(max_block, round(x)))
    return sorted(out)


def run_length(word: Sequence[int]) -> Pattern:
    """A word (letters, first applied first) as blocks (letter, repetitions)."""
    blocks: list[tuple[int, int]] = []
    for letter in word:
        if blocks and blocks[-1][0] == letter:
            blocks[-1] = (letter, blocks[-1][1] + 1)
        else:
            blocks.append((letter, 1))
    return tuple(blocks)


def natural_lengths(matrices: Sequence[np.ndarray], max_block: int) -> list[int]:
    """Quarter periods of each letter's dominant rotation (its frozen eigenvector structure), up to max_block."""
    out: set[int] = set()
    for M in matrices:
        values = np.linalg.eigvals(M)
        theta = abs(float(np.angle(values[np.argmax(np.abs(values))])))
        if theta > 0:
            out.update(round(k * math.pi / (2 * theta)) for k in range(1, 9))
    return sorted(n for n in out if 1 <= n <= max_block)


class PatternSearch:
    """One bounded search over the patterns of a list of float matrices (letters 0..k-1)."""

    def __init__(self, matrices: Sequence[np.ndarray], budget: SearchBudget):
        self.budget = budget
        self.meter = Meter(budget)
        self.letters = len(matrices)
        self.score = GrowthScorer(matrices, self.meter)
        self.max_block = budget.max_block or default_max_block(matrices)
        self.grid = sorted(set(length_grid(self.max_block)) | set(natural_lengths(matrices, self.max_block)))

    def _out_of(self, share: float) -> bool:
        b, m = self.budget, self.meter
        return m.evaluations >= share * b.evaluations or m.seconds >= share * m.limit

    def seeds(self) -> None:
        """Frozen letters, Lyndon words (a quarter of the budget), the two-block grid (up to half)."""
        for i in range(self.letters):
            self.score(((i, 1),))
        for word in lyndon_words(self.letters, self.budget.word_length):
            if self._out_of(0.25):
                break
            self.score(run_length(word))
        for i in range(self.letters):
            for j in range(i + 1, self.letters):
                for m in self.grid:
                    if self._out_of(0.5):
                        return
                    self.score.two_block_row((i, m), j, self.grid)

    def climb(self, pattern: Pattern) -> Candidate:
        """Integer coordinate search on the block lengths (letters fixed), with doubling/halving steps."""
        letters = [letter for letter, _ in pattern]
        lengths = [n for _, n in pattern]
        best = self.score(pattern)
        steps = [max(1, n // 4) for n in lengths]
        while not self.meter.exhausted():
            improved, settled = False, True
            for k in range(len(lengths)):
                trials = [lengths[:k] + [lengths[k] + s * steps[k]] + lengths[k + 1 :] for s in (1, -1)]
                moved = self._try(letters, trials, best)
                if moved is not None:
                    best, lengths = moved
                    steps[k] = min(2 * steps[k], max(1, lengths[k] // 2))
                    improved, settled = True, False
                else:
                    settled = settled and steps[k] == 1
                    steps[k] = max(1, steps[k] // 2)
            # a move along the ridge: every length scaled together
            scaled = [[max(1, round(n * f)) for n in lengths] for f in (1 + 1 / 16, 1 - 1 / 16)]
            moved = self._try(letters, scaled, best)
            if moved is not None:
                (best, lengths), improved, settled = moved, True, False
            if settled and not improved:
                break
        return Candidate(canonical(tuple(zip(letters, lengths))), best)

    def _try(self, letters: list[int], trials: list[list[int]], best: float) -> tuple[float, list[int]] | None:
        for trial in trials:
            if all(1 <= n <= self.max_block for n in trial):
                value = self.score(tuple(zip(letters, trial)))
                if value > best:
                    return value, trial
        return None

    def grow(self, pattern: Pattern) -> list[Pattern]:
        """Longer block patterns near ``pattern``: its square with one block rescaled, and splits of a block."""
        out: list[Pattern] = []
        doubled = list(pattern) * 2
        for k in range(len(pattern), len(doubled)):
            for factor in (0.5, 0.8, 1.25, 2.0):
                trial = list(doubled)
                trial[k] = (trial[k][0], max(1, round(trial[k][1] * factor)))
                out.append(tuple(trial))
        for k, (letter, n) in enumerate(pattern):
            for other in range(self.letters):
                if other != letter and n >= 4:
                    for cut in (n // 4, n // 2, 3 * n // 4):
                        for reps in (1, 2, 3):
                            out.append(
                                pattern[:k] + ((letter, cut), (other, reps), (letter, n - cut)) + pattern[k + 1 :]
                            )
        return [p for p in out if len(canonical(p)) <= self.budget.pattern_blocks]

    def random_pattern(self, rng: np.random.Generator) -> Pattern:
        """2 to pattern_blocks blocks of cycling letters, lengths log-uniform in [1, max_block]."""
        blocks = int(rng.integers(2, max(2, self.budget.pattern_blocks) + 1))
        top = math.log(self.max_block)
        return tuple((k % self.letters, max(1, int(math.exp(rng.uniform(0, top))))) for k in range(blocks))

    def ranked(self) -> list[Candidate]:
        best: dict[Pattern, float] = {}
        for pattern, value in self.score.memo.items():
            if math.isfinite(value):
                best[pattern] = value
        order = sorted(best.items(), key=lambda item: -item[1])
        return [Candidate(p, v) for p, v in order]


def search_patterns(
    matrices: Sequence[np.ndarray], budget: SearchBudget = SearchBudget(), seeds: Sequence[Pattern] = ()
) -> list[Candidate]:
    """The ``budget.keep`` fastest-growing patterns found (best first), within the budget.

    ``seeds`` (e.g. the witness of a neighbouring interval) are climbed first; then the frozen
    letters, short words and the two-block grid seed the climbs; the best climbed patterns grow
    into longer block patterns, climbed again.  Float scores only: the proof is elsewhere.
    """
    search = PatternSearch([np.asarray(M, dtype=float) for M in matrices], budget)
    for seed in seeds:
        seed = canonical(tuple((int(i), int(n)) for i, n in seed))
        if seed and all(0 <= i < search.letters for i, _ in seed):
            search.climb(seed)
    search.seeds()
    climbed: dict[Pattern, float] = {}
    for candidate in search.ranked()[: budget.keep]:
        if search.meter.exhausted():
            break
        result = search.climb(candidate.pattern)
        climbed[result.pattern] = result.log_growth
    rng = np.random.default_rng(0)
    for _ in range(budget.restarts):
        if search.meter.exhausted():
            break
        result = search.climb(search.random_pattern(rng))
        climbed[result.pattern] = max(result.log_growth, climbed.get(result.pattern, -math.inf))
    for pattern in sorted(climbed, key=lambda p: -climbed[p])[:2]:
        for grown in search.grow(pattern):
            if search.meter.exhausted():
                break
            if search.score(grown) > climbed[pattern]:
                result = search.climb(grown)
                climbed[result.pattern] = result.log_growth
    # distinct local optima first (neighbours of one optimum would crowd the list), then the rest
    ranked = [Candidate(p, climbed[p]) for p in sorted(climbed, key=lambda p: -climbed[p])]
    ranked += [c for c in search.ranked() if c.pattern not in climbed]
    return ranked[: budget.keep]


__all__ = [
    "Candidate",
    "GrowthScorer",
    "Meter",
    "Pattern",
    "PatternSearch",
    "PowerTable",
    "SearchBudget",
    "canonical",
    "default_max_block",
    "length_grid",
    "lyndon_words",
    "natural_lengths",
    "run_length",
    "search_patterns",
]
