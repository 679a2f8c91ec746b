"""The controllers a simulation compares, as frozen configuration objects.

* :class:`Expert`: the privileged expert (x2r), (up);
* :class:`Observer`: the nominal DOB controller (dobcontrol), (dob), sampled as
  derived in ``certify.derivations.observer_sampled``;
* :class:`Student`: the structured student (studentlaw) with an inverse-gain
  estimator (oracle, constant, the trained MLP, or an externally given alpha_k
  sequence for falsification: :func:`alpha_sequence_student`);
* :class:`MLPPolicy`, :class:`CallablePolicy`: direct-action policies mapping
  the static observation (x1, x2, r) or the 27 history features straight to u;
* :class:`GreedyClip`: the falsification adversary that puts alpha at the clip end maximising |u_k| or the
  next Lyapunov value xi_{k+1}^T P xi_{k+1}, compiled into the engine's loop.

All are saturated at ``u_max`` by the engine.  The control laws themselves are
generated from the derivations in :mod:`certify.sim.laws`; nothing here retypes them.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any

import numpy as np

from certify.errors import ParameterError
from certify.numbers import finite_float
from certify.sim.estimators import (
    ConstantEstimator,
    MLPEstimator,
    MLPWeights,
    OracleEstimator,
    SequenceEstimator,
    check_mlp,
)
from certify.sim.features import N_FEATURES

#: The paper's frozen, independently tuned observer gain (Section 7).
TUNED_L = 19000.0

_INPUTS = {"static": 3, "history": N_FEATURES}


@dataclass(frozen=True)
class Expert:
    """(x2r), (up): u = k2((k1 e - d_k)/a_k - x2); sees the held a_k, d_k."""

    @property
    def label(self) -> str:
        return "expert"


@dataclass(frozen=True)
class Observer:
    """(dobcontrol), (dob) with observer gain L > 0."""

    L: float = TUNED_L

    def __post_init__(self):
        value = finite_float(self.L, "L")
        if value <= 0:
            raise ParameterError(f"observer gain L must be > 0, got {self.L!r}")
        object.__setattr__(self, "L", value)

    @property
    def label(self) -> str:
        return "observer"


Estimator = OracleEstimator | ConstantEstimator | MLPEstimator | SequenceEstimator


@dataclass(frozen=True)
class Student:
    """(studentlaw): u = sat(k2[alpha_k (k1 e_k - dx1_k) + x_{2,k-1} - x_{2,k}])."""

    estimator: Estimator = field(default_factory=OracleEstimator)

    def __post_init__(self):
        if not isinstance(self.estimator, (OracleEstimator, ConstantEstimator, MLPEstimator, SequenceEstimator)):
            raise ParameterError(
                f"estimator must be an Oracle/Constant/MLP/SequenceEstimator, got {type(self.estimator).__name__}"
            )

    @property
    def label(self) -> str:
        if isinstance(self.estimator, OracleEstimator):
            return "student-oracle"
        if isinstance(self.estimator, ConstantEstimator):
            return "student-constant"
        if isinstance(self.estimator, SequenceEstimator):
            return "student-sequence"
        return "student"


@dataclass(frozen=True, eq=False)
class MLPPolicy(MLPWeights):
    """Direct action u = u_center + u_scale * f(z), f a 3-layer ReLU network.

    ``inputs="static"``: raw = (x1_k, x2_k, r_k) (measured); ``"history"``: the 27
    features of (features).  W1 (n_in, H1), ..., W3 (H2, 1), center/halfwidth (n_in,).
    """

    inputs: str = "static"
    u_center: float = 0.0
    u_scale: float = 1.0
    name: str = "direct"

    def __post_init__(self):
        if self.inputs not in _INPUTS:
            raise ParameterError(f"inputs must be one of {', '.join(_INPUTS)}, got {self.inputs!r}")
        check_mlp(self, _INPUTS[self.inputs])
        object.__setattr__(self, "u_center", finite_float(self.u_center, "u_center"))
        object.__setattr__(self, "u_scale", finite_float(self.u_scale, "u_scale"))

    @property
    def label(self) -> str:
        return f"{self.name}-{self.inputs}"


@dataclass(frozen=True, eq=False)
class CallablePolicy:
    """Direct action from a Python callable: ``fn(raw)`` with raw of shape (n, n_in) -> u (n,).

    Runs on the slower step-synchronous path of the engine (one Python call per step
    for the whole batch).
    """

    fn: Callable[[np.ndarray], np.ndarray]
    inputs: str = "static"
    name: str = "callable"

    def __post_init__(self):
        if not callable(self.fn):
            raise ParameterError("fn must be callable")
        if self.inputs not in _INPUTS:
            raise ParameterError(f"inputs must be one of {', '.join(_INPUTS)}, got {self.inputs!r}")

    @property
    def label(self) -> str:
        return self.name


#: the most terms of a polynomial greedy-V level (a form of degree 8 in 3 variables has 45)
MAX_LEVEL_TERMS = 45
#: the largest exponent of one variable in a polynomial greedy-V level
MAX_LEVEL_EXPONENT = 8


@dataclass(frozen=True, eq=False)
class GreedyClip:
    """The structured law (studentlaw) with alpha_k in ``clip`` = (alpha_L, alpha_U) chosen per sample by the loop:
    the end that maximises |u_k| (``P`` and ``level`` None: ``greedy-u``) or V(xi_{k+1}) (``greedy-V``, privileged:
    xi_{k+1} from the held a_{k+1}, d_{k+1}), with V = xi^T P xi or, for a convex regional certificate, the
    polynomial ``level`` = (T, exponents, coefficients): V = sum_m c_m prod_r (T xi)_r^(e_mr)
    (:attr:`certify.engine.convex.region_certificate.ConvexRegionCertificate.float_lyapunov`); ties go to alpha_U.
    Before sample ``start`` alpha is ``settle_alpha`` (the settling phase of an a-step trial).  Evidence only
    (:mod:`certify.sim.falsify`)."""

    clip: tuple[float, float] | tuple[Fraction, Fraction]  # floats after __post_init__
    P: np.ndarray | None = None
    start: int = 0
    settle_alpha: float = 1.0
    name: str = "greedy"
    level: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None

    def __post_init__(self):
        lo, hi = (finite_float(x, "clip") for x in self.clip)
        if not 0 < lo <= hi:
            raise ParameterError(f"clip must be 0 < alpha_L <= alpha_U, got {self.clip!r}")
        object.__setattr__(self, "clip", (lo, hi))
        if self.P is not None:
            P = np.asarray(self.P, dtype=float)
            if P.shape != (3, 3) or not np.all(np.isfinite(P)):
                raise ParameterError(f"P must be a finite 3x3 matrix, got shape {P.shape}")
            object.__setattr__(self, "P", P)
        if self.level is not None:
            if self.P is not None:
                raise ParameterError("give P or level, not both")
            object.__setattr__(self, "level", _checked_level(self.level))
        if isinstance(self.start, bool) or not isinstance(self.start, int) or self.start < 0:
            raise ParameterError(f"start must be a non-negative integer, got {self.start!r}")
        object.__setattr__(self, "settle_alpha", finite_float(self.settle_alpha, "settle_alpha"))

    @property
    def label(self) -> str:
        return self.name


def _checked_level(level: Any) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(T, exponents, coefficients) of a polynomial greedy-V level as float, int and float arrays, or ParameterError."""
    try:
        T_raw, exponents_raw, coefficients_raw = level
    except (TypeError, ValueError):
        raise ParameterError(f"level must be (T, exponents, coefficients), got {type(level).__name__}") from None
    T = np.asarray(T_raw, dtype=float)
    exponents = np.asarray(exponents_raw)
    coefficients = np.asarray(coefficients_raw, dtype=float)
    terms = len(coefficients)
    if T.shape != (3, 3) or not np.all(np.isfinite(T)):
        raise ParameterError(f"level T must be a finite 3x3 matrix, got shape {T.shape}")
    if coefficients.shape != (terms,) or not 0 < terms <= MAX_LEVEL_TERMS or not np.all(np.isfinite(coefficients)):
        raise ParameterError(f"level coefficients must be 1 to {MAX_LEVEL_TERMS} finite numbers, got {terms}")
    if (
        exponents.shape != (terms, 3)
        or not np.issubdtype(exponents.dtype, np.integer)
        or not ((exponents >= 0) & (exponents <= MAX_LEVEL_EXPONENT)).all()
    ):
        raise ParameterError(
            f"level exponents must be {terms} x 3 integers in [0, {MAX_LEVEL_EXPONENT}], got {exponents.dtype} of shape "
            f"{exponents.shape}" + (f" in [{exponents.min()}, {exponents.max()}]" if exponents.size else "")
        )
    return T, exponents.astype(np.int64), coefficients


def alpha_sequence_student(alpha) -> Student:
    """The structured law (studentlaw) applied with an externally given alpha_k sequence (falsification)."""
    estimator = alpha if isinstance(alpha, SequenceEstimator) else SequenceEstimator(alpha)
    return Student(estimator)


Controller = Expert | Observer | Student | MLPPolicy | CallablePolicy | GreedyClip
