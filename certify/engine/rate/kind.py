"""The rate-bounded kind as a :class:`certify.engine.kind.Kind` (adapter only).

A parameter-dependent P(rho) proves stability of every rho sequence in the interval whose steps stay within
|rho_(k+1) - rho_k| <= delta: :func:`certify.engine.rate.decide.certify_rate` decides one interval,
:func:`certify.engine.rate.interval.max_upper_rate` searches the largest rho_U at a fixed delta, and
:func:`certify.engine.rate.check.check_rate_certificate` checks a ``certify.rate/1`` file exactly.  The search
modules are imported inside the functions that use them (``certify verify`` loads only the checker).
"""

from __future__ import annotations

from collections.abc import Mapping
from fractions import Fraction
from typing import Any

from certify.display import install
from certify.engine.kind import Kind
from certify.engine.rate import certificate, check


def show() -> None:
    """The one repr (certify.display) for the rate kind's result types."""
    from certify.engine.rate import decide, search, solve  # deferred: off the verify path

    install(decide.RateResult, from_repr=True)
    install(search.RateSearch, from_repr=True)
    install(search.RateCurve)
    install(solve.RateSolution)


def solve(system: Any, lo: Fraction, hi: Fraction, options: Mapping[str, Any]) -> Any:
    from certify.engine.rate import decide  # deferred: off the verify path

    return decide.certify_rate(system, lo, hi, options["delta"], refute=options.get("refute", False))


def reach(system: Any, lo: Fraction, budget: Any, options: Mapping[str, Any]) -> Any:
    from certify.engine.rate import interval  # deferred: off the verify path

    return interval.max_upper_rate(system, lo, options["delta"], budget=budget)


KIND = Kind(
    name="rate",
    title="rate-bounded certificate: P(rho) under |rho_{k+1} - rho_k| <= delta",
    schema=certificate.SCHEMA,
    cls=certificate.RateCertificate,
    parse=certificate.from_decoded,
    exact_check=check.check_rate_certificate,
    fields=certificate.FIELDS,
    solve=solve,
    reach=reach,
    ladder=True,
    needs_delta=True,
    show=show,
)

install(certificate.RateCertificate, from_repr=True)  # the one repr of every public certificate (certify.display)
install(check.RateVerification, from_repr=True)

__all__ = ["KIND", "reach", "show", "solve"]
