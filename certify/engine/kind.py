"""One certificate kind as a value: the :class:`Kind` that implements :class:`certify.engine.protocol.CertificateKind`.

A kind's package supplies plain functions (its solver-backed decision, its maximal-interval search, its file
parser and its exact checker); :class:`Kind` gives them the one shape of the protocol:

* ``decide(system, interval, budget, **options)`` always returns a :class:`certify.engine.protocol.Result`
  (:func:`as_result` turns the package's own result into it: the verdict is the package's exact verdict, the
  solver's status and margin go to ``claimed``, never to the verdict);
* ``max_interval(system, lo, budget, **options)`` the package's search (an ``IntervalSearch``-like value), or
  None where a largest interval is not meaningful for the kind;
* ``check``, ``from_json``/``load``, ``to_json``/``dump``, ``describe``.

The registry of every kind is :mod:`certify.engine.registry`.
"""

from __future__ import annotations

import os
import time
from collections.abc import Callable, Collection, Mapping
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

from certify.display import Displayed
from certify.engine.affine import AffineSystem
from certify.engine.protocol import Result, Search, Verification
from certify.errors import CertificateFormatError, ParameterError
from certify.numbers import decimal_text
from certify.verdict import Verdict

#: (system, lo, hi, options) -> the package's own result (verdict, rho, certificate, verification, reason, ...)
Solve = Callable[[Any, Fraction, Fraction, Mapping[str, Any]], Any]
#: (system, lo, budget, options) -> the package's maximal-interval search
Reach = Callable[[Any, Fraction, Any, Mapping[str, Any]], Any]


def _default_lines(verification: Any, certificate: Any = None, exact: bool = False) -> list[str]:
    doc = verification.to_json() if hasattr(verification, "to_json") else {}
    return [f"{key:<13} {value}" for key, value in doc.items() if key not in ("valid", "reasons", "items")]


@dataclass(frozen=True, repr=False)
class Kind(Displayed):
    """One kind: its name, file schema, certificate class, parser, exact checker and (where meaningful) its
    decision and maximal-interval search.  ``ladder``: tried by the class ladder of ``certify interval``;
    ``needs_delta``: the kind proves a rate-bounded statement and needs the rate bound ``delta``."""

    name: str
    title: str
    schema: str  # the file's ``schema``, "" for a kind that writes no certificate file
    cls: type | None = None  # the certificate's Python class (``None``: the kind writes no certificate)
    parse: Callable[[Any], Any] | None = None  # strictly decoded JSON object -> certificate
    exact_check: Callable[[Any], Any] | None = None  # certificate -> its exact verification
    fields: Collection[str] = ()  # the top-level fields a file of this kind may hold
    solve: Solve | None = None
    reach: Reach | None = None
    lines: Callable[..., list[str]] = _default_lines
    ladder: bool = False
    needs_delta: bool = False
    default: bool = True  # on the ladder: tried by default (False: only when named, e.g. --class convex4)
    file_title: str = ""  # what ``certify verify`` calls a file of the schema, when kinds share it ("" = title)
    #: gives the kind's result types the one repr (certify.display.install); run before the kind's first
    #: decision, so that the search code stays off the verify path (it is imported only when a kind decides)
    show: Callable[[], None] | None = None
    #: decides an :class:`certify.engine.affine.AffineSystem` (any A0 + rho A1), not only the paper's loop
    family: bool = True

    def accepts(self, system: Any) -> bool:
        """Whether the kind's decision and search take ``system`` (the paper's loop always)."""
        return self.family or not isinstance(system, AffineSystem)

    def _require(self, system: Any) -> None:
        if not self.accepts(system):
            raise ParameterError(
                f"kind: {self.name!r} decides the paper's SampledSystem only (for now), got an AffineSystem"
            )

    @property
    def file_heading(self) -> str:
        return self.file_title or self.title

    def _summary(self) -> str:
        return f"{self.name}: {self.title}" + (f" ({self.schema})" if self.schema else "")

    # -- the decision ----------------------------------------------------------------------------------------
    def decide(self, system: Any, interval: tuple[Fraction, Fraction], budget: Any = None, **options: Any) -> Result:
        """Decide one interval: the package's solver proposes, its exact check decides (one :class:`Result`)."""
        if self.solve is None:
            raise ParameterError(f"kind: {self.name!r} decides no interval (it only checks certificates)")
        lo, hi = interval
        if self.needs_delta and options.get("delta") is None:
            raise ParameterError(f"delta: the {self.name!r} kind needs the rate bound delta, got None")
        start = time.perf_counter()
        native = self.decide_native(system, lo, hi, **options)
        return as_result(self.name, native, time.perf_counter() - start)

    def decide_native(self, system: Any, lo: Fraction, hi: Fraction, **options: Any) -> Any:
        """The package's own result (for the callers that print its solver records); the verdict is the same."""
        if self.solve is None:
            raise ParameterError(f"kind: {self.name!r} decides no interval (it only checks certificates)")
        self._require(system)
        self.show_results()
        return self.solve(system, lo, hi, options)

    def max_interval(self, system: Any, lo: Fraction, budget: Any = None, **options: Any) -> Any:
        """The largest certified [lo, hi] (an ``IntervalSearch``), or None where not meaningful for the kind."""
        if self.reach is None:
            return None
        self._require(system)
        self.show_results()
        return self.reach(system, lo, budget, options)

    def show_results(self) -> None:
        """Give the kind's result types the one repr (idempotent; imports the kind's search code)."""
        if self.show is not None:
            self.show()

    # -- the certificate -------------------------------------------------------------------------------------
    def check(self, certificate: Any) -> Verification:
        if self.exact_check is None:
            raise ParameterError(f"kind: {self.name!r} writes no certificate to check")
        verification: Verification = self.exact_check(certificate)
        return verification

    def from_json(self, obj: Any) -> Any:
        if self.parse is None:
            raise CertificateFormatError(f"kind: {self.name!r} has no certificate file")
        return self.parse(obj)

    def to_json(self, certificate: Any) -> dict[str, Any]:
        doc: dict[str, Any] = certificate.to_json()
        return doc

    def load(self, path: str | os.PathLike[str]) -> Any:
        from certify.engine.certificate import decode, read_certificate_text

        return self.from_json(decode(read_certificate_text(path), str(path)))

    def dump(self, certificate: Any, path: str | os.PathLike[str]) -> None:
        certificate.dump(path)

    def describe(self, verification: Any, certificate: Any = None, exact: bool = False) -> list[str]:
        """The lines ``certify verify`` and the report print for a verification of this kind."""
        return self.lines(verification, certificate, exact)


def _solver_record(native: Any) -> Any:
    for name in ("lmi", "candidate", "solution"):
        record = getattr(native, name, None)
        if record is not None:
            return record
    return None


def _claimed(native: Any) -> dict[str, Any]:
    """What the solver said (its status and margin): a record kept apart from the verdict."""
    claimed = getattr(native, "claimed", None)
    if isinstance(claimed, Mapping):
        return dict(claimed)
    if isinstance(claimed, str) and claimed:
        return {"status": claimed}
    record = _solver_record(native)
    out: dict[str, Any] = {}
    for key in ("status", "margin"):
        value = getattr(record, key, None)
        if value is not None:
            out[key] = value if isinstance(value, (int, float)) else str(value)
    return out


def _search(native: Any, seconds: float) -> Search:
    found = getattr(native, "search", None)
    if isinstance(found, Search):
        return found
    record = _solver_record(native)
    attempts = getattr(native, "attempts", ())
    status = str(getattr(record, "status", "") or "")
    return Search(
        solver="cvxpy + Clarabel" if record is not None else "",
        status=status,
        seconds=float(getattr(native, "seconds", 0.0) or seconds),
        probes=len(attempts) or (1 if record is not None else 0),
        attempt=str(getattr(native, "attempt", "") or ""),
    )


def _refutation(native: Any, verdict: Verdict) -> dict[str, Any] | None:
    ref = getattr(native, "refutation", None)
    if ref is None:
        return None if verdict is not Verdict.REFUTED else {"kind": "frozen", "reason": getattr(native, "reason", "")}
    if isinstance(ref, Mapping):
        return dict(ref)
    return {**ref.to_json(), "kind": "switching"}  # a proved switching witness object


def as_result(kind: str, native: Any, seconds: float = 0.0) -> Result:
    """A package's own decision as the one :class:`Result` (a :class:`Result` is returned as it is)."""
    if isinstance(native, Result):
        return native
    verdict = Verdict(native.verdict)
    delta = getattr(native, "delta", None)
    return Result(
        kind=kind,
        verdict=verdict,
        rho=tuple(native.rho),
        certificate=native.certificate,
        verification=native.verification,
        claimed=_claimed(native),
        search=_search(native, seconds),
        reason=getattr(native, "reason", "") or "",
        refutation=_refutation(native, verdict),
        assumption="" if delta is None else f"|rho_(k+1) - rho_k| <= {decimal_text(delta)} per sample",
    )


__all__ = ["Kind", "Reach", "Solve", "as_result"]
