"""The deployed loop: an alias of :mod:`certify.application.deployed_loop` (the use-case layer holds it)."""

from certify.application.deployed_loop import DWELL_CURVE, DeployedLoopResult, deployed_loop, statements

__all__ = ["DeployedLoopResult", "deployed_loop", "statements", "DWELL_CURVE"]
