"""The rate-bounded kind as a :class:`certify.engine.kind.Kind` (adapter only).

A parameter-dependent P(rho) proves stability of every rho sequence in the interval whose steps stay within
|rho_(k+1) - rho_k| <= delta: :func:`certify.engine.rate.decide.certify_rate` decides one interval,
:func:`certify.engine.rate.interval.max_upper_rate` searches the largest rho_U at a fixed delta, and
:func:`certify.engine.rate.check.check_rate_certificate` checks a ``certify.rate/1`` file exactly.
"""

from __future__ import annotations

from certify.display import install
from certify.engine.kind import Kind
from certify.engine.rate import certificate, check, decide, interval, search, solve

KIND = Kind(
    name="rate",
    title="rate-bounded certificate: P(rho) under |rho_{k+1} - rho_k| <= delta",
    schema=certificate.SCHEMA,
    cls=certificate.RateCertificate,
    parse=certificate.from_decoded,
    exact_check=check.check_rate_certificate,
    fields=certificate.FIELDS,
    solve=lambda system, lo, hi, o: decide.certify_rate(system, lo, hi, o["delta"], refute=o.get("refute", False)),
    reach=lambda system, lo, budget, o: interval.max_upper_rate(system, lo, o["delta"], budget=budget),
    ladder=True,
    needs_delta=True,
)

__all__ = ["KIND"]

install(decide.RateResult, from_repr=True)  # the one repr of every public result (certify.display), from the adapter
install(certificate.RateCertificate, from_repr=True)
install(check.RateVerification, from_repr=True)
install(search.RateSearch, from_repr=True)
install(search.RateCurve)
install(solve.RateSolution)
