"""The polynomial (SOS) kinds sos4, sos6, sos8 as :class:`certify.engine.kind.Kind` values (adapter only).

A homogeneous polynomial V of degree d whose decrease holds at the interval's vertices (SOS) proves every
switching sequence stable; :func:`certify.engine.sos.search.certify_switching_sos` decides one interval,
:func:`certify.engine.sos.search.max_upper_sos` searches the largest rho_U, and
:func:`certify.engine.sos.check.check_polynomial_certificate` checks a ``certify.polynomial/1`` file exactly.
"""

from __future__ import annotations

from certify.display import install
from certify.engine.kind import Kind
from certify.engine.sos import certificate, check, search, solve

#: the degrees of the class ladder
DEGREES = (4, 6, 8)
#: the title ``certify verify`` prints for any ``certify.polynomial/1`` file (every degree shares the schema)
FILE_TITLE = "polynomial (SOS) Lyapunov certificate, arbitrary switching"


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
        solve=lambda system, lo, hi, o: search.certify_switching_sos(
            system, lo, hi, degree, refute=o.get("refute", False)
        ),
        reach=lambda system, lo, budget, o: search.max_upper_sos(system, lo, degree, budget=budget),
        ladder=True,
        file_title=FILE_TITLE,
    )


SOS4, SOS6, SOS8 = (sos_kind(d) for d in DEGREES)

__all__ = ["DEGREES", "FILE_TITLE", "SOS4", "SOS6", "SOS8", "sos_kind"]

for _cls in (search.SosResult, solve.SosCandidate, certificate.PolynomialCertificate, check.PolynomialVerification):
    install(_cls)  # the one repr of every public result (certify.display), from the adapter
