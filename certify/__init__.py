"""certify: formal verification and certificate auditing of a learned sampled-data
controller (plant x1' = a x2 + d, x2' = u).

A verdict of *certified* comes only from exact rational arithmetic on a
rationalised Lyapunov matrix, never from a solver status.  The Python API
(:mod:`certify.api`): :func:`audit`, :func:`certify_interval`, :func:`max_interval`,
:func:`verify`, :func:`load_config`, :class:`SampledSystem`, :class:`Verdict`.
"""
from certify.api import audit, certify_interval, load_config, max_interval, verify
from certify.auditing.config import AuditConfig
from certify.engine.system import SampledSystem
from certify.errors import CertifyError, ExitCode
from certify.verdict import Verdict

__version__ = "0.1.0"

__all__ = [
    "audit", "certify_interval", "max_interval", "verify", "load_config", "AuditConfig", "SampledSystem", "Verdict",
    "CertifyError", "ExitCode", "__version__",
]
