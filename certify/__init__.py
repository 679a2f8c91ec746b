"""certify: formal verification and certificate auditing of a learned
sampled-data controller (plant x1' = a x2 + d, x2' = u).

A verdict of *certified* comes only from exact rational arithmetic on a
rationalised Lyapunov matrix, never from a solver status.
"""
from certify.errors import CertifyError, ExitCode
from certify.system import SampledSystem

__version__ = "0.1.0"

__all__ = ["CertifyError", "ExitCode", "SampledSystem", "__version__"]
