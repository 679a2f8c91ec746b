"""The class ladder: the kinds of :mod:`certify.engine.registry` certify tries on an interval, cheapest first.

For arbitrary switching rho_k in [rho_L, rho_U] (Theorem 1's setting) the default ladder is the registry's
kinds with ``ladder`` and ``default`` set, in registry order: ``quadratic`` (a common quadratic xi^T P xi, lmi),
then ``sos4``, ``sos6``, ``sos8`` (homogeneous polynomials of degree 4, 6, 8).  A certificate of a lower class is
one of every higher class (V = (x^T P x)^d, so the higher classes never lose an interval); each class's verdict
is exact.  A proved switching witness refutes every class (no Lyapunov function of any kind exists).

The convex classes ``convex4``, ``convex6``, ``convex8`` (sos-convex polynomial norms, ``certify.convex/1``) are
named, not tried by default (:data:`LADDER`): a degree-2d sos-convex norm is a degree-2d SOS certificate, so
``convex2d`` never reaches further than ``sos2d`` (measured from rho_L = 0.1: 79.22 / 85.19 / 87.03 against
79.22 / 99.74 / 100.017).  What they add is invariance: every level set of a convex norm is invariant for every
rho of the interval, which the regional certificate needs, and on that ladder (quadratic, convex4, convex6,
convex8) each rung reaches further than the one before it (from rho_L = 0.05: 0.563, 3.52, 37.59, 55.54;
docs/convex.md).

Under a declared rate bound |rho_{k+1} - rho_k| <= delta (per sample) there is one more class, made by
:func:`rate_class`: ``rate``, a parameter-dependent P(rho).  It proves a different statement (only
rate-bounded sequences), so a switching witness does not refute it; its refuted-from end is the frozen limit.

A :class:`CertificateClass` is a registry kind bound to the rate bound it assumes; ``CLASSES`` (name -> class)
is read from the registry at each lookup, so a kind added there is a class with no edit here.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Mapping
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

from certify.display import Displayed
from certify.engine import registry
from certify.engine.budget import Budget
from certify.engine.convex.certificate import ConvexCertificate
from certify.engine.family import System, frozen_test_name, matrix_name
from certify.engine.frozen import frozen_schur_exact
from certify.engine.interval import IntervalSearch
from certify.engine.kind import Kind
from certify.engine.protocol import Result
from certify.engine.witness.block_search import SearchBudget
from certify.engine.witness.refutation import refute_structured
from certify.errors import ParameterError
from certify.numbers import decimal_text
from certify.verdict import Verdict


@dataclass(frozen=True, repr=False)
class CertificateClass(Displayed):
    """A registry kind on the ladder, with the rate bound ``delta`` it assumes (None: arbitrary switching)."""

    kind: Kind
    delta: Fraction | None = None

    @property
    def name(self) -> str:
        return self.kind.name

    @property
    def title(self) -> str:
        return self.kind.title

    def decide(self, system: Any, lo: Fraction, hi: Fraction, **options: Any) -> Any:
        """The kind's own result on [lo, hi] (refutation off unless ``refute=True``: the caller refutes)."""
        return self.kind.decide_native(system, lo, hi, delta=self.delta, **options)

    def max_interval(self, system: Any, lo: Fraction, budget: Budget | None = None) -> IntervalSearch:
        search: IntervalSearch = self.kind.max_interval(system, lo, budget, delta=self.delta)
        return search

    #: the name before the registry (one name per concept: ``max_interval``)
    max_upper = max_interval

    def _summary(self) -> str:
        rate = "" if self.delta is None else f" at |Delta rho| <= {decimal_text(self.delta)}"
        return f"{self.name}: {self.title}{rate}"


class _Ladder(Mapping[str, CertificateClass]):
    """name -> class of the arbitrary-switching ladder, read from the registry at each lookup."""

    def _table(self) -> dict[str, CertificateClass]:
        return {kind.name: CertificateClass(kind) for kind in registry.ladder(named=True)}

    def __getitem__(self, name: str) -> CertificateClass:
        return self._table()[name]

    def __iter__(self) -> Iterator[str]:
        return iter(self._table())

    def __len__(self) -> int:
        return len(self._table())


#: Every class by name (the default ladder, then the named-only classes such as convex4/6/8), from the registry.
CLASSES: Mapping[str, CertificateClass] = _Ladder()

#: The classes ``certify interval`` tries by default, in order: each reaches further than the one before it
#: (the registry's ladder kinds marked ``default``: quadratic, sos4, sos6, sos8).
LADDER: tuple[str, ...] = tuple(kind.name for kind in registry.ladder())

RATE = "rate"


def rate_class(delta: Fraction) -> CertificateClass:
    """The rate-bounded class at ``delta`` per sample (refutation off in ``decide``: the caller refutes)."""
    return CertificateClass(registry.get(RATE), delta)


#: Relative width of the unknown zone under which the default search stops trying costlier classes.
TIGHT_ENOUGH = 0.01


def select(names: str | None, delta: Fraction | None = None) -> list[CertificateClass]:
    """The classes of a comma list ("quadratic,sos6,rate"), or all of them (cheapest first) for None.

    ``rate`` needs the rate bound ``delta``; by default it is tried last when ``delta`` is given.
    """
    if names is None:
        return [
            CertificateClass(kind, delta if kind.needs_delta else None) for kind in registry.ladder(delta is not None)
        ]
    chosen: list[CertificateClass] = []
    ladder = {kind.name: kind for kind in registry.ladder(True, named=True)}
    for name in (n.strip() for n in names.split(",")):
        kind = ladder.get(name)
        if kind is None:
            raise ParameterError(f"--class {name!r} is not a certificate class (choose from {', '.join(ladder)})")
        if kind.needs_delta and delta is None:
            raise ParameterError(f"--class {name} needs the rate bound: give --delta D (per sample)")
        cls = CertificateClass(kind, delta if kind.needs_delta else None)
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
            refuted = refutation(system, lo, hi)
            if refuted is not None:
                return refuted
        return result

    return certify


def refuted(rho: tuple[Fraction, Fraction], reason: str, refutation: Any) -> Result:
    """No certificate of any class exists on [lo, hi]: a refuted :class:`Result` with the proof in ``refutation``."""
    return Result("refutation", Verdict.REFUTED, rho, reason=reason, refutation=refutation)


def refutation(system: System, lo: Fraction, hi: Fraction) -> Result | None:
    """A proof that no class certifies [lo, hi] (a frozen-unstable end, or a proved switching witness), or None."""
    for end in (lo, hi):
        if not frozen_schur_exact(system, end):
            return refuted(
                (lo, hi),
                f"{matrix_name(system)}({end}) is not Schur stable ({frozen_test_name(system)})",
                {"kind": "frozen", "rho": str(end)},
            )
    witness = refute_structured(system, lo, hi, SearchBudget(seconds=5.0))
    if witness is None:
        return None
    return refuted(
        (lo, hi),
        "an endpoint switching product has spectral radius > 1 (proved in ball arithmetic)",
        {**witness.to_json(), "kind": "switching"},
    )


def class_of(result: Any) -> str:
    """The class whose certificate ``result`` carries ("quadratic", "sos6", "convex6", ...)."""
    if isinstance(result, Result) and result.kind in registry.REGISTRY:
        return result.kind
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
    "refutation",
    "class_of",
    "unknown_width",
]
