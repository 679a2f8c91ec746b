"""Coverage of rho by construction: the clip of (alphaout) bounds rho = a alphahat for every network.

Assumption (1) of Theorem 1 is rho_k in [rho_L, rho_U].  For a in [a_min, a_max] and
alphahat in [alpha_L, alpha_U] (which the clip of (alphaout) enforces for any network and
any input), rho = a alphahat lies in the box [a_min alpha_L, a_max alpha_U].  So the
assumption holds *by construction* once that box is certified; no empirical coverage is
needed.  This module answers:

* :func:`certify_box` -- is the box of a clip certified?  (default routine:
  :func:`certify.engine.decide.certify_interval`, exact);
* :func:`clip_frontier` -- the certified clips: (alpha_L, alpha_U) is certified iff
  a_max alpha_U <= rho_U*(a_min alpha_L), the frontier of :func:`certify.engine.interval.max_upper`;
* :func:`recommend_clip` -- the widest certified clip that still contains the correct
  estimates [1/a_max, 1/a_min].  "Widest" is ``criterion="balanced"`` (default): the
  largest factor M with clip = (1/(a_max M), M/a_min), i.e. the estimator may be wrong by a
  factor M either way before the clip acts; ``criterion="ratio"``: the largest
  alpha_U/alpha_L (it puts alpha_L at 1/a_max, no room below);
* :func:`protected_a_range` -- the a for which [a alpha_L, a alpha_U] lies in a certified
  interval, proved on a continuum by a chain of certified links.

Every function takes the certification routine as a parameter, ``certifier(system, rho_lo,
rho_hi)`` returning an object with ``.verdict`` (a :class:`certify.verdict.Verdict`), so a
stronger (e.g. SOS) certificate plugs in; only a "certified" verdict counts.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

from certify.display import Displayed
from certify.engine import decide, interval
from certify.engine.bisection import bisect, bracket_outwards
from certify.engine.frozen import frozen_interval
from certify.engine.rational import round_down, round_up
from certify.engine.region.domain import Pair, clip_range, gain_range
from certify.engine.system import SampledSystem
from certify.numbers import PARAMETER_MAX, format_exact, format_optional, positive
from certify.verdict import Verdict

Certifier = Callable[[SampledSystem, Fraction, Fraction], Any]
QUADRATIC: Certifier = decide.certify_interval
#: significant digits of reported clip ends and chain points (short exact decimals)
CLIP_DIGITS = 4
#: the first balanced margin tried for a known gain a_min = a_max, whose tight clip (1/a, 1/a) is a point
KNOWN_GAIN_MARGIN = Fraction(101, 100)
CHAIN_DIGITS = 6


def is_certified(result: Any) -> bool:
    """Only a "certified" verdict counts (a certifier's other outcomes never do)."""
    verdict = getattr(result, "verdict", None)
    return verdict is Verdict.CERTIFIED or verdict == Verdict.CERTIFIED.value


@dataclass(frozen=True, repr=False)
class Evidence(Displayed):
    """A certified rho interval and whatever the certifier returned for it."""

    rho: Pair
    result: Any

    def to_json(self) -> dict[str, Any]:
        return {"rho": [format_exact(x) for x in self.rho], **certificate_json(self.result)}


def certificate_json(result: Any) -> dict[str, Any]:
    """The certificate a certifier's result carries, as its file content (``certify verify`` re-checks it) and sha256,
    so that every printed claim resting on it can be re-derived from the output alone."""
    cert = getattr(result, "certificate", None)
    if cert is None or not hasattr(cert, "to_json"):
        return {"certificate_sha256": None, "certificate": None}
    return {"certificate_sha256": cert.sha256(), "certificate": cert.to_json()}


@dataclass(frozen=True, repr=False)
class BoxVerdict(Displayed):
    """The rho box of a clip and whether it is certified (exactly, by the certifier)."""

    a_range: Pair
    clip: Pair
    box: Pair
    certified: bool
    result: Any

    def to_json(self) -> dict[str, Any]:
        f = format_exact
        return {
            "a_range": [f(x) for x in self.a_range],
            "clip": [f(x) for x in self.clip],
            "rho_box": [f(x) for x in self.box],
            "certified": self.certified,
            "verdict": str(getattr(self.result, "verdict", "")),
            "reason": getattr(self.result, "reason", ""),
            **certificate_json(self.result),
        }


def certify_box(system: SampledSystem, a_range: Any, clip: Any, certifier: Certifier = QUADRATIC) -> BoxVerdict:
    """Is the box [a_min alpha_L, a_max alpha_U] of this clip certified?"""
    a, c = gain_range(a_range), clip_range(clip)
    box = (a[0] * c[0], a[1] * c[1])
    result = certifier(system, box[0], box[1])
    return BoxVerdict(a, c, box, is_certified(result), result)


def _frozen_cap(system: SampledSystem) -> Fraction:
    """Past the frozen Schur limit no certificate of any kind exists (necessary condition); past PARAMETER_MAX
    nothing is searched (the supported range of rho)."""
    upper = frozen_interval(system).upper_float
    cap = Fraction(1e6) if upper is None or not math.isfinite(upper) else Fraction(upper)
    return min(cap, PARAMETER_MAX)


def upper_end(system: SampledSystem, rho_lo: Fraction, certifier: Certifier = QUADRATIC) -> Evidence | None:
    """The certified interval [rho_lo, rho_U*] with the largest rho_U found (None if none)."""
    if certifier is QUADRATIC:
        search = interval.max_upper(system, rho_lo)
        found = search.certified_interval
        return Evidence(found, search) if found is not None else None
    cap = _frozen_cap(system)
    return _generic_end(system, rho_lo, cap, certifier, lambda x: (rho_lo, x))


def lower_end(system: SampledSystem, rho_hi: Fraction, certifier: Certifier = QUADRATIC) -> Evidence | None:
    """The certified interval [rho_L*, rho_hi] with the smallest rho_L found (None if none)."""
    if certifier is QUADRATIC:
        search = interval.min_lower(system, rho_hi)
        found = search.certified_interval
        return Evidence(found, search) if found is not None else None
    return _generic_end(system, rho_hi, rho_hi * Fraction(1, 10**8), certifier, lambda x: (x, rho_hi))


def _generic_end(
    system: SampledSystem,
    fixed: Fraction,
    limit: Fraction,
    certifier: Certifier,
    interval_of: Callable[[Fraction], tuple[Fraction, Fraction]],
) -> Evidence | None:
    """Bracket outwards from ``fixed`` towards ``limit`` in log steps, then bisect on the certifier's verdict."""

    def probe(x: Fraction) -> Any:
        lo, hi = interval_of(x)
        result = certifier(system, lo, hi)
        return result if is_certified(result) else None

    ratio = float(limit / fixed)
    candidates = [
        round_down(fixed * Fraction(ratio**f), CHAIN_DIGITS + 2)
        if ratio > 1
        else round_up(fixed * Fraction(ratio**f), CHAIN_DIGITS + 2)
        for f in (1e-6, 1e-4, 1e-2, 0.1, 0.3)
    ]
    candidates = [c for c in candidates if c != fixed]
    good, value, bad, _ = bracket_outwards(candidates, probe, limit)
    if good is None:
        return None
    good, _, found, _ = bisect(good, bad, probe, rel_width=1e-4, digits=CHAIN_DIGITS, midpoint="geometric")
    return Evidence(interval_of(good), found if found is not None else value)


# certified clips ---------------------------------------------------------------------------
@dataclass(frozen=True, repr=False)
class ClipFrontierPoint(Displayed):
    """For this alpha_L every alpha_U <= alpha_U_max gives a certified clip (box inside ``evidence.rho``)."""

    alpha_L: Fraction
    alpha_U_max: Fraction
    evidence: Evidence

    def to_json(self) -> dict[str, Any]:
        return {
            "alpha_L": format_exact(self.alpha_L),
            "alpha_U_max": format_exact(self.alpha_U_max),
            "alpha_L_float": float(self.alpha_L),
            "alpha_U_max_float": float(self.alpha_U_max),
            **self.evidence.to_json(),
        }


def clip_frontier(
    system: SampledSystem, a_range: Any, alpha_L_values: Sequence[Any], certifier: Certifier = QUADRATIC
) -> list[ClipFrontierPoint]:
    """alpha_U*(alpha_L) = rho_U*(a_min alpha_L)/a_max for each alpha_L (points without a certificate are left out)."""
    a_lo, a_hi = gain_range(a_range)
    out = []
    for value in alpha_L_values:
        alpha_L = positive(value, "alpha_L")
        end = upper_end(system, a_lo * alpha_L, certifier)
        if end is not None:
            out.append(ClipFrontierPoint(alpha_L, round_down(end.rho[1] / a_hi, CHAIN_DIGITS), end))
    return out


@dataclass(frozen=True, repr=False)
class ClipRecommendation(Displayed):
    """The widest certified clip containing [1/a_max, 1/a_min] (None fields when there is none)."""

    criterion: str
    clip: Pair | None
    margin: Fraction | None  # balanced: M; ratio: alpha_U/alpha_L
    box: BoxVerdict | None
    reason: str = ""

    def to_json(self) -> dict[str, Any]:
        f = format_optional
        return {
            "criterion": self.criterion,
            "clip": None if self.clip is None else [f(x) for x in self.clip],
            "clip_float": None if self.clip is None else [float(x) for x in self.clip],
            "margin": f(self.margin),
            "margin_float": None if self.margin is None else float(self.margin),
            "box": None if self.box is None else self.box.to_json(),
            "reason": self.reason,
        }


def balanced_clip(a_range: Pair, margin: Fraction) -> Pair:
    """(1/(a_max M), M/a_min) rounded inwards to CLIP_DIGITS digits (a narrower clip, so no certificate is lost),
    but never past the correct estimates [1/a_max, 1/a_min] (then the exact end is kept)."""
    lo, hi = round_up(1 / (a_range[1] * margin), CLIP_DIGITS), round_down(margin / a_range[0], CLIP_DIGITS)
    return min(lo, 1 / a_range[1]), max(hi, 1 / a_range[0])


def uniform_a_range(system: SampledSystem, clip: Any, a_max: Any, certifier: Certifier = QUADRATIC) -> Pair | None:
    """The widest [a_lo, a_max] whose box [a_lo alpha_L, a_max alpha_U] is certified: one P for every a in it,
    so (unlike :func:`protected_a_range`) a may also vary inside it (None if even a = a_max is not protected)."""
    c = clip_range(clip)
    top = gain_range((a_max, a_max))[1]
    end = lower_end(system, top * c[1], certifier)
    if end is None or end.rho[0] > top * c[0]:
        return None
    return round_up(end.rho[0] / c[0], CHAIN_DIGITS), top


def recommend_clip(
    system: SampledSystem, a_range: Any, certifier: Certifier = QUADRATIC, criterion: str = "balanced"
) -> ClipRecommendation:
    """The widest certified clip that contains [1/a_max, 1/a_min]; see the module docstring for "widest"."""
    a = gain_range(a_range)
    if criterion == "balanced":
        return _recommend_balanced(system, a, certifier)
    if criterion == "ratio":
        return _recommend_ratio(system, a, certifier)
    raise ValueError(f"criterion must be 'balanced' or 'ratio', got {criterion!r}")


def tightest_margin(a: Pair) -> Fraction:
    """The smallest balanced margin M whose clip is an interval: 1, the tight clip [1/a_max, 1/a_min]; for a known
    gain (a_min = a_max) that clip is the point 1/a, so the search starts at :data:`KNOWN_GAIN_MARGIN`."""
    return Fraction(1) if a[0] < a[1] else KNOWN_GAIN_MARGIN


def _recommend_balanced(system: SampledSystem, a: Pair, certifier: Certifier) -> ClipRecommendation:
    def probe(margin: Fraction) -> BoxVerdict | None:
        verdict = certify_box(system, a, balanced_clip(a, margin), certifier)
        return verdict if verdict.certified else None

    tight = tightest_margin(a)
    first = probe(tight)
    if first is None:
        box = certify_box(system, a, balanced_clip(a, tight), certifier)
        return ClipRecommendation(
            "balanced", None, None, box, reason="even the tight clip (1/a_max, 1/a_min) has an uncertified rho box"
        )
    cap = _frozen_cap(system) * a[0] / a[1]  # a_max M / a_min below the frozen limit
    candidates = [Fraction(x) for x in ("1.01", "1.1", "1.5", "2", "4", "8") if tight < Fraction(x) < cap]
    good, value, bad, _ = bracket_outwards(candidates, probe, cap)
    if good is None:
        good, value, bad = tight, first, candidates[0] if candidates else cap
    good, _, found, _ = bisect(good, bad, probe, rel_width=1e-3, digits=CLIP_DIGITS, midpoint="geometric")
    best = found if found is not None else value
    return ClipRecommendation("balanced", best.clip, good, best)


def _recommend_ratio(system: SampledSystem, a: Pair, certifier: Certifier) -> ClipRecommendation:
    top = a[0] / a[1]  # rho_L = a_min alpha_L with alpha_L <= 1/a_max
    best = None
    for f in (1, Fraction(9, 10), Fraction(8, 10), Fraction(7, 10), Fraction(6, 10), Fraction(1, 2)):
        rho_L = round_down(top * f, CLIP_DIGITS)
        end = upper_end(system, rho_L, certifier)
        if end is None:
            continue
        clip = (round_up(rho_L / a[0], CLIP_DIGITS), round_down(end.rho[1] / a[1], CLIP_DIGITS))
        if clip[1] < 1 / a[0] or clip[0] > 1 / a[1]:
            continue
        if best is None or clip[1] / clip[0] > best[1] / best[0]:
            best = clip
    if best is None:
        return ClipRecommendation("ratio", None, None, None, reason="no certified clip contains [1/a_max, 1/a_min]")
    verdict = certify_box(system, a, best, certifier)
    if not verdict.certified:
        return ClipRecommendation("ratio", None, None, verdict, reason="the rounded clip lost its certificate")
    return ClipRecommendation("ratio", best, best[1] / best[0], verdict)


# protected a-range ----------------------------------------------------------------------------
@dataclass(frozen=True, repr=False)
class ProtectedRange(Displayed):
    """Every a in [a_lo, a_hi] keeps [a alpha_L, a alpha_U] in a certified interval (proved link by link).

    ``links`` are (a_i, a_{i+1}, evidence) with [a_i alpha_L, a_{i+1} alpha_U] inside the certified
    ``evidence.rho``, contiguous from a_lo to a_hi; a varying a is covered only inside one link.
    """

    clip: Pair
    a_lo: Fraction | None
    a_hi: Fraction | None
    links: tuple[Any, ...]

    @property
    def empty(self) -> bool:
        return self.a_lo is None

    def contains(self, a_range: Any) -> bool:
        lo, hi = gain_range(a_range)
        return self.a_lo is not None and self.a_hi is not None and self.a_lo <= lo and hi <= self.a_hi

    def to_json(self) -> dict[str, Any]:
        f = format_optional
        return {
            "clip": [f(x) for x in self.clip],
            "a_lo": f(self.a_lo),
            "a_hi": f(self.a_hi),
            "a_lo_float": None if self.a_lo is None else float(self.a_lo),
            "a_hi_float": None if self.a_hi is None else float(self.a_hi),
            "links": [{"a": [f(lo), f(hi)], **ev.to_json()} for lo, hi, ev in self.links],
        }


def protected_a_range(
    system: SampledSystem, clip: Any, certifier: Certifier = QUADRATIC, max_links: int = 10, rel_step: float = 1e-3
) -> ProtectedRange:
    """The a-range a clip protects, from the geometric centre a_c = 1/sqrt(alpha_L alpha_U) outwards.

    Upwards a_{i+1} = rho_U*(a_i alpha_L)/alpha_U, downwards a_{i-1} = rho_L*(a_i alpha_U)/alpha_L; the
    chain stops when a link grows by less than ``rel_step`` (the ends accumulate at the edge) or after
    ``max_links`` links each way.
    """
    c = clip_range(clip)
    centre = round_down(Fraction(1 / math.sqrt(c[0] * c[1])), CHAIN_DIGITS)
    upward = _chain(
        centre,
        lambda a_i: upper_end(system, a_i * c[0], certifier),
        lambda ev: round_down(ev.rho[1] / c[1], CHAIN_DIGITS),
        max_links,
        rel_step,
        up=True,
    )
    downward = _chain(
        centre,
        lambda a_i: lower_end(system, a_i * c[1], certifier),
        lambda ev: round_up(ev.rho[0] / c[0], CHAIN_DIGITS),
        max_links,
        rel_step,
        up=False,
    )
    if not upward and not downward:
        return ProtectedRange(c, None, None, ())
    links = tuple(reversed(downward)) + tuple(upward)
    return ProtectedRange(c, links[0][0], links[-1][1], links)


def _chain(
    start: Fraction,
    extend: Callable[[Fraction], Any],
    next_point: Callable[..., Any],
    max_links: int,
    rel_step: float,
    up: bool,
) -> list[Any]:
    links, a_i = [], start
    for _ in range(max_links):
        evidence = extend(a_i)
        if evidence is None:
            break
        a_next = next_point(evidence)
        if (up and a_next <= a_i) or (not up and a_next >= a_i):
            break  # a_i itself is not protected, or the chain has reached the edge
        links.append((a_i, a_next, evidence) if up else (a_next, a_i, evidence))
        if abs(a_next - a_i) <= rel_step * a_i:
            break
        a_i = a_next
    return links


__all__ = [
    "Certifier",
    "QUADRATIC",
    "is_certified",
    "Evidence",
    "BoxVerdict",
    "certify_box",
    "upper_end",
    "lower_end",
    "ClipFrontierPoint",
    "clip_frontier",
    "ClipRecommendation",
    "recommend_clip",
    "balanced_clip",
    "ProtectedRange",
    "protected_a_range",
    "uniform_a_range",
]
