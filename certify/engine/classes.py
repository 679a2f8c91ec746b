"""The certificate classes certify tries on an interval, in order of cost, and what each reaches.

For arbitrary switching rho_k in [rho_L, rho_U] (Theorem 1's setting):

| class | Lyapunov function | decide | maximal rho_U |
| --- | --- | --- | --- |
| ``quadratic`` | common quadratic xi^T P xi (lmi) | :func:`certify.engine.decide.certify_interval` | :func:`certify.engine.interval.max_upper` |
| ``sos4``, ``sos6``, ``sos8`` | homogeneous polynomial of degree 4, 6, 8 | :func:`certify.engine.sos.search.certify_switching_sos` | :func:`certify.engine.sos.search.max_upper_sos` |
| ``convex4``, ``convex6``, ``convex8`` | sos-convex polynomial norm of degree 4, 6, 8 (``certify.convex/1``) | :func:`certify.engine.convex.search.decide` | :func:`certify.engine.convex.search.max_interval` |

A certificate of a lower class is one of every higher class (V = (x^T P x)^d, so the
higher classes never lose an interval); each class's verdict is exact.  A proved
switching witness refutes every class (no Lyapunov function of any kind exists).

The convex classes are named, not tried by default (:data:`LADDER`): a degree-2d sos-convex norm is a
degree-2d SOS certificate, so ``convex2d`` never reaches further than ``sos2d`` (measured from rho_L = 0.1:
79.22 / 85.19 / 87.03 against 79.22 / 99.74 / 100.017).  What they add is invariance: every level set of a
convex norm is invariant for every rho of the interval, which the regional certificate needs, and on that
ladder (quadratic, convex4, convex6, convex8) each rung reaches further than the one before it (from
rho_L = 0.05: 0.563, 3.52, 37.59, 55.54; docs/convex.md).

Under a declared rate bound |rho_{k+1} - rho_k| <= delta (per sample) there is one more class,
made by :func:`rate_class`: ``rate``, a parameter-dependent P(rho)
(:func:`certify.engine.rate.decide.certify_rate`, :func:`certify.engine.rate.interval.max_upper_rate`).
It proves a different statement (only rate-bounded sequences), so a switching witness does not
refute it; its refuted-from end is the frozen limit.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

from certify.engine import decide, interval
from certify.engine.budget import Budget
from certify.engine.convex import search as convex_search
from certify.engine.convex.certificate import ConvexCertificate
from certify.engine.family import System, frozen_test_name, matrix_name
from certify.engine.frozen import frozen_schur_exact
from certify.engine.interval import IntervalSearch
from certify.engine.rate import decide as rate_decide
from certify.engine.rate import interval as rate_interval
from certify.engine.sos import search as sos_search
from certify.engine.witness.block_search import SearchBudget
from certify.engine.witness.refutation import refute_structured
from certify.errors import ParameterError
from certify.verdict import Verdict


@dataclass(frozen=True)
class CertificateClass:
    """One class: its name, how to decide one interval, how to search the maximal rho_U."""

    name: str
    title: str
    decide: Callable[[System, Fraction, Fraction], Any]  # result with .verdict, .certificate, .verification
    max_upper: Callable[[System, Fraction, Budget | None], IntervalSearch]
    delta: Fraction | None = None  # the rate bound the class assumes (None: arbitrary switching)


def _sos(degree: int) -> CertificateClass:
    return CertificateClass(
        f"sos{degree}",
        f"homogeneous polynomial Lyapunov function of degree {degree} (SOS)",
        lambda system, lo, hi: sos_search.certify_switching_sos(system, lo, hi, degree, refute=False),
        lambda system, lo, budget: sos_search.max_upper_sos(system, lo, degree, budget=budget),
    )


def _convex_reach(system: System, lo: Fraction, budget: Budget | None, degree: int) -> IntervalSearch:
    """:func:`certify.engine.convex.search.max_interval` as the IntervalSearch the other classes return."""
    reach = convex_search.max_interval(system, lo, budget=budget, degree=degree)
    return IntervalSearch(
        "upper",
        reach.lo,
        reach.hi,
        reach.certificate,
        reach.verification,
        reach.bracket,
        reach.probes,
        None,
        reach.seconds,
        reach.stopped,
    )


def _convex(degree: int) -> CertificateClass:
    return CertificateClass(
        f"convex{degree}",
        f"sos-convex polynomial norm of degree {degree}: every level set invariant for every rho",
        lambda system, lo, hi: convex_search.decide(system, lo, hi, degree=degree),
        lambda system, lo, budget: _convex_reach(system, lo, budget, degree),
    )


_QUADRATIC = CertificateClass(
    "quadratic",
    "common quadratic Lyapunov function (lmi)",
    lambda system, lo, hi: decide.certify_interval(system, lo, hi, refute=False),
    lambda system, lo, budget: interval.max_upper(system, lo, budget=budget),
)

#: Every class by name: the stability ladder cheapest first, then the convex (invariant level set) classes.
CLASSES: dict[str, CertificateClass] = {
    c.name: c for c in (_QUADRATIC, _sos(4), _sos(6), _sos(8), _convex(4), _convex(6), _convex(8))
}

#: The classes ``certify interval`` tries by default, in order: each reaches further than the one before it.
LADDER: tuple[str, ...] = ("quadratic", "sos4", "sos6", "sos8")

RATE = "rate"


def rate_class(delta: Fraction) -> CertificateClass:
    """The rate-bounded class at ``delta`` per sample (refutation off in ``decide``: the caller refutes)."""
    return CertificateClass(
        RATE,
        f"parameter-dependent P(rho) under |rho_(k+1) - rho_k| <= {delta} per sample",
        lambda system, lo, hi: rate_decide.certify_rate(system, lo, hi, delta, refute=False),
        lambda system, lo, budget: rate_interval.max_upper_rate(system, lo, delta, budget=budget),
        delta=delta,
    )


#: Relative width of the unknown zone under which the default search stops trying costlier classes.
TIGHT_ENOUGH = 0.01


def select(names: str | None, delta: Fraction | None = None) -> list[CertificateClass]:
    """The classes of a comma list ("quadratic,sos6,rate"), or all of them (cheapest first) for None.

    ``rate`` needs the rate bound ``delta``; by default it is tried last when ``delta`` is given.
    """
    if names is None:
        return [CLASSES[n] for n in LADDER] + ([rate_class(delta)] if delta is not None else [])
    chosen: list[CertificateClass] = []
    for name in (n.strip() for n in names.split(",")):
        if name == RATE:
            if delta is None:
                raise ParameterError("--class rate needs the rate bound: give --delta D (per sample)")
            cls = rate_class(delta)
        elif name in CLASSES:
            cls = CLASSES[name]
        else:
            raise ParameterError(
                f"--class {name!r} is not a certificate class (choose from {', '.join([*CLASSES, RATE])})"
            )
        if cls.name not in [c.name for c in chosen]:
            chosen.append(cls)
    return chosen


def certifier(
    names: str | None = "quadratic,sos4,sos6", refute: bool = False
) -> Callable[[System, Fraction, Fraction], Any]:
    """A ``certifier(system, lo, hi)`` that tries the classes in order and returns the first certified result
    (else the last one), for the routines that take one (:mod:`certify.engine.region.clip`).

    ``refute``: when no class certifies, look for a proof that none can (a frozen-unstable end, or a structured
    switching product proved in ball arithmetic) and return that refuted result instead.
    """
    chosen = select(names)

    def certify(system: System, lo: Fraction, hi: Fraction) -> Any:
        result = None
        for cls in chosen:
            result = cls.decide(system, lo, hi)
            if result.verdict is Verdict.CERTIFIED:
                return result
        if refute:
            refuted = _refutation(system, lo, hi)
            if refuted is not None:
                return refuted
        return result

    return certify


@dataclass(frozen=True)
class Refuted:
    """No certificate of any class exists on [lo, hi]: the proof in ``refutation``."""

    rho: tuple[Fraction, Fraction]
    reason: str
    refutation: Any
    verdict: Verdict = Verdict.REFUTED
    certificate: None = None
    verification: None = None


def _refutation(system: System, lo: Fraction, hi: Fraction) -> Refuted | None:
    for end in (lo, hi):
        if not frozen_schur_exact(system, end):
            return Refuted(
                (lo, hi),
                f"{matrix_name(system)}({end}) is not Schur stable ({frozen_test_name(system)})",
                {"kind": "frozen", "rho": str(end)},
            )
    witness = refute_structured(system, lo, hi, SearchBudget(seconds=5.0))
    if witness is None:
        return None
    return Refuted(
        (lo, hi),
        "an endpoint switching product has spectral radius > 1 (proved in ball arithmetic)",
        {**witness.to_json(), "kind": "switching"},
    )


def class_of(result: Any) -> str:
    """The class whose certificate ``result`` carries ("quadratic", "sos6", "convex6", ...)."""
    cert = getattr(result, "certificate", None)
    if getattr(result, "delta", None) is not None:
        return RATE
    if isinstance(cert, ConvexCertificate):
        return f"convex{cert.degree}"
    degree = getattr(cert, "degree", None)
    return "quadratic" if degree is None else f"sos{degree}"


def unknown_width(certified: Fraction | None, refuted: Fraction | None, rho_lo: Fraction) -> float | None:
    """(refuted - certified) / refuted: the unknown zone as a fraction of the refuted-from end (None: no refutation)."""
    if refuted is None:
        return None
    reached = certified if certified is not None else rho_lo
    return max(0.0, float((refuted - reached) / refuted))


__all__ = [
    "CertificateClass",
    "CLASSES",
    "LADDER",
    "RATE",
    "rate_class",
    "TIGHT_ENOUGH",
    "select",
    "certifier",
    "class_of",
    "unknown_width",
]
