"""certify: formal verification and certificate auditing of a learned sampled-data
controller (plant x1' = a x2 + d, x2' = u).

A verdict of *certified* comes only from exact rational arithmetic on a
rationalised certificate, never from a solver status.  The Python API
(:mod:`certify.api`), for every certificate kind of :mod:`certify.engine.registry`:
:func:`decide`, :func:`max_interval`, :func:`jsr`, :func:`region`, :func:`verify`,
:func:`audit`, :func:`load_config`; the systems :class:`SampledSystem` (the paper's loop) and
:class:`AffineSystem` (any A0 + rho A1); the result shape :class:`Result`; today's
:func:`certify_interval` stays.

The names are imported on first use (PEP 562), so ``python -m certify verify`` does not
pay for the audit pipeline it never runs.
"""

from __future__ import annotations

import importlib

__version__ = "0.1.0"

_LAZY = {
    "audit": "certify.api",
    "certify_interval": "certify.api",
    "decide": "certify.api",
    "jsr": "certify.api",
    "max_interval": "certify.api",
    "region": "certify.api",
    "verify": "certify.api",
    "load_config": "certify.api",
    "AffineSystem": "certify.engine.affine",
    "Result": "certify.engine.protocol",
    "AuditConfig": "certify.auditing.config",
    "SampledSystem": "certify.engine.system",
    "CertifyError": "certify.errors",
    "ExitCode": "certify.errors",
    "Verdict": "certify.verdict",
}


def __getattr__(name: str) -> object:  # no typing import here: it is on the path of every command's start
    if name in _LAZY:
        value = getattr(importlib.import_module(_LAZY[name]), name)
        globals()[name] = value  # once: later lookups are plain attribute access
        return value
    raise AttributeError(f"module 'certify' has no attribute {name!r}")


def __dir__() -> list[str]:
    """The public names only (no imports, helpers or module attributes): what ``import certify`` offers."""
    return sorted(__all__)


__all__ = [
    "audit",
    "certify_interval",
    "decide",
    "jsr",
    "max_interval",
    "region",
    "verify",
    "load_config",
    "AffineSystem",
    "Result",
    "AuditConfig",
    "SampledSystem",
    "Verdict",
    "CertifyError",
    "ExitCode",
    "__version__",
]
