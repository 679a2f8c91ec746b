"""The quadratic kind of Theorem 1 (eq. ``lmi``) as one :class:`certify.engine.kind.Kind`.

A common quadratic P on [rho_L, rho_U]: :func:`certify.engine.decide.certify_interval` decides one interval,
:func:`certify.engine.interval.max_interval` searches the largest rho_U, :func:`certify.engine.exact.verify`
checks a ``certify.certificate/1`` file in exact rational arithmetic.
"""

from __future__ import annotations

from collections.abc import Mapping
from fractions import Fraction
from typing import Any

from certify.engine import certificate, exact
from certify.engine.kind import Kind
from certify.numbers import decimal_text, format_exact, format_lower_bound, format_upper_bound


def _bound(x: Fraction, lower: bool, exact_text: bool, digits: int = 8) -> str:
    if exact_text:
        return format_exact(x)
    return format_lower_bound(x, digits) if lower else format_upper_bound(x, digits)


def _system_line(system: Any) -> str:
    if hasattr(system, "k1"):
        return f"system        k1={decimal_text(system.k1)} k2={decimal_text(system.k2)} Tc={decimal_text(system.Tc)}"
    return f"system        {system}"


def lines(result: Any, cert: Any = None, exact_text: bool = False) -> list[str]:
    """``certify verify``'s lines for a quadratic certificate: its system, interval, and proved bounds (lmi)."""
    if cert is None:
        return [f"valid         {result.valid}"]
    lo, hi = (decimal_text(r) for r in cert.rho)
    out = [
        _system_line(cert.system),
        f"interval      rho in [{lo}, {hi}]",
        f"lambda_min(P) {result.lambda_min_P:.8g}  (proved > {_bound(result.lambda_min_P_lower, True, exact_text)})",
    ]
    for r, est, low in zip((lo, hi), result.endpoint_margins, result.endpoint_margin_lower):
        out.append(f"margin rho={r:<8} lambda_min(P - A^T P A) = {est:.8g}  (proved > {_bound(low, True, exact_text)})")
    if result.gamma is not None:
        up = (
            f"  (proved <= {_bound(result.gamma_upper_exact, False, exact_text, 10)})"
            if result.gamma_upper_exact is not None
            else ""
        )
        out.append(f"gamma         {result.gamma:.10g}{up}")
    return out


def solve(system: Any, lo: Fraction, hi: Fraction, options: Mapping[str, Any]) -> Any:
    from certify.engine import decide  # deferred: off the verify path (the solver code)

    return decide.certify_interval(system, lo, hi, refute=options.get("refute", False))


def reach(system: Any, lo: Fraction, budget: Any, options: Mapping[str, Any]) -> Any:
    from certify.engine import interval  # deferred: off the verify path

    return interval.max_interval(system, lo, budget=budget)


KIND = Kind(
    name="quadratic",
    title="common quadratic Lyapunov certificate (Theorem 1)",
    schema=certificate.SCHEMA,
    cls=certificate.Certificate,
    parse=certificate.from_decoded,
    exact_check=exact.verify,
    fields=certificate.FIELDS,
    solve=solve,
    reach=reach,
    lines=lines,
    ladder=True,
)

__all__ = ["KIND", "lines", "reach", "solve"]
