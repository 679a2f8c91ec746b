"""The polynomial (SOS) kinds sos4, sos6, sos8 as :class:`certify.engine.kind.Kind` values (adapter only).

A homogeneous polynomial V of degree d whose decrease holds at the interval's vertices (SOS) proves every
switching sequence stable; :func:`certify.engine.sos.search.certify_switching_sos` decides one interval,
:func:`certify.engine.sos.search.max_upper_sos` searches the largest rho_U, and
:func:`certify.engine.sos.check.check_polynomial_certificate` checks a ``certify.polynomial/1`` file exactly.
The search modules are imported inside the functions that use them: ``certify verify`` loads only the
certificate and its checker.
"""

from __future__ import annotations

from collections.abc import Mapping
from fractions import Fraction
from typing import Any

from certify.display import install
from certify.engine.kind import Kind, Reach, Solve
from certify.engine.sos import certificate, check

#: the degrees of the class ladder
DEGREES = (4, 6, 8)
#: the title ``certify verify`` prints for any ``certify.polynomial/1`` file (every degree shares the schema)
FILE_TITLE = "polynomial (SOS) Lyapunov certificate, arbitrary switching"


def show() -> None:
    """The one repr (certify.display) for the sos kinds' result types."""
    from certify.engine.sos import search, solve  # deferred: off the verify path

    install(search.SosResult)
    install(solve.SosCandidate)


def _decide(degree: int) -> Solve:
    def solve(system: Any, lo: Fraction, hi: Fraction, options: Mapping[str, Any]) -> Any:
        from certify.engine.sos import search  # deferred: off the verify path

        return search.certify_switching_sos(system, lo, hi, degree, refute=options.get("refute", False))

    return solve


def _reach(degree: int) -> Reach:
    def reach(system: Any, lo: Fraction, budget: Any, options: Mapping[str, Any]) -> Any:
        from certify.engine.sos import search  # deferred: off the verify path

        return search.max_upper_sos(system, lo, degree, budget=budget)

    return reach


def sos_kind(degree: int) -> Kind:
    """The kind ``sos<degree>``: all degrees share the file schema ``certify.polynomial/1`` and its checker."""
    return Kind(
        name=f"sos{degree}",
        title=f"homogeneous polynomial Lyapunov function of degree {degree} (SOS)",
        schema=certificate.SCHEMA,
        cls=certificate.PolynomialCertificate,
        parse=certificate.from_decoded,
        exact_check=check.check_polynomial_certificate,
        fields=certificate.FIELDS,
        solve=_decide(degree),
        reach=_reach(degree),
        ladder=True,
        file_title=FILE_TITLE,
        show=show,
    )


SOS4, SOS6, SOS8 = (sos_kind(d) for d in DEGREES)

install(certificate.PolynomialCertificate)  # the one repr of every public certificate (certify.display)
install(check.PolynomialVerification)

__all__ = ["DEGREES", "FILE_TITLE", "SOS4", "SOS6", "SOS8", "show", "sos_kind"]
