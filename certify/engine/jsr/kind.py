"""The JSR kinds as :class:`certify.engine.kind.Kind` values (adapter only).

``jsr_polytope``: JSR{A_i} = lambda exactly, an invariant polytope of a spectrum-maximising product
(``certify.jsr_polytope/1``, :func:`certify.engine.jsr.polytope_check.check_jsr_polytope`).
``jsr``: the proved enclosure lower <= JSR{A(rho_L), A(rho_U)} <= upper of an interval's vertex set
(:func:`certify.engine.jsr.enclosure.jsr_enclosure`).  A lower bound > 1 is a proved diverging product and
refutes the interval; an upper bound < 1 is proved by a quadratic or SOS certificate, which the ``quadratic``
and ``sos*`` kinds write and ``certify verify`` checks, so this kind's decision never says certified itself.
"""

from __future__ import annotations

import time
from collections.abc import Mapping
from fractions import Fraction
from typing import Any

from certify.display import install
from certify.engine.jsr import polytope_certificate, polytope_check
from certify.engine.jsr.matrix_set import MatrixSet
from certify.engine.kind import Kind
from certify.engine.protocol import Result, Search
from certify.numbers import decimal_text
from certify.verdict import Verdict


def vertex_set(system: Any, lo: Fraction, hi: Fraction) -> MatrixSet:
    """{A(lo), A(hi)}: A(rho) is affine in rho, so its JSR over [lo, hi] is the JSR of the two vertices."""
    return MatrixSet((system.A_exact(lo), system.A_exact(hi)), {"kind": "vertices", "rho": [str(lo), str(hi)]})


def enclose(system: Any, lo: Fraction, hi: Fraction, options: Mapping[str, Any]) -> Result:
    """REFUTED when the proved lower bound exceeds 1, else INCONCLUSIVE with the proved enclosure as its reason."""
    from certify.engine.jsr.enclosure import jsr_enclosure  # deferred: off the verify path

    start = time.perf_counter()
    found = jsr_enclosure(vertex_set(system, lo, hi))
    search = Search(solver="ball arithmetic + cvxpy + Clarabel", seconds=time.perf_counter() - start)
    upper = "none" if found.upper is None else decimal_text(found.upper.value)
    bounds = f"JSR of the vertices in [{decimal_text(found.lower.value)}, {upper}] (proved)"
    if found.lower.value > 1:
        refutation = {"kind": "jsr_lower_bound", **found.lower.to_json()}
        return Result("jsr", Verdict.REFUTED, (lo, hi), search=search, reason=bounds, refutation=refutation)
    return Result("jsr", Verdict.INCONCLUSIVE, (lo, hi), search=search, reason=bounds)


def show() -> None:
    """The one repr (certify.display) for the JSR results (also what :func:`certify.jsr` returns)."""
    from certify.engine.jsr import bounds, enclosure, exact, ladder, smp  # deferred: off the verify path

    for cls in (ladder.JsrResult, ladder.Rung, enclosure.JsrEnclosure, bounds.LowerBound, bounds.UpperBound):
        install(cls)
    install(exact.ExactJsr)
    install(smp.Candidate)


ENCLOSURE = Kind(
    name="jsr",
    title="proved enclosure of the joint spectral radius of the interval's vertex matrices",
    schema="",
    solve=enclose,
    show=show,
)

POLYTOPE = Kind(
    name="jsr_polytope",
    title="exact joint spectral radius: invariant polytope of a spectrum-maximising product",
    schema=polytope_certificate.SCHEMA,
    cls=polytope_certificate.JsrPolytopeCertificate,
    parse=polytope_certificate.from_decoded,
    exact_check=polytope_check.check_jsr_polytope,
    fields=polytope_certificate.FIELDS,
)


install(MatrixSet)  # the one repr of every public certificate and verification (certify.display)
install(polytope_certificate.JsrPolytopeCertificate, from_repr=True)
install(polytope_check.JsrPolytopeVerification, from_repr=True)

__all__ = ["ENCLOSURE", "POLYTOPE", "enclose", "show", "vertex_set"]
