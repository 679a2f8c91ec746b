"""The engine results of one audit, each computed once, on first use by a checklist item.

:class:`AuditContext` is what every item function of :mod:`certify.auditing.items`
receives.  Each property runs one engine computation (the certificate search, the
exact verification, gamma, the frozen interval, ...) the first time an item asks
for it and remembers the outcome, an exception included, so an engine failure is
reported by every item that needs it and computed only once.  Bad input
(:class:`certify.errors.CertifyError`) is never swallowed: it reaches the CLI as exit 2.

The exact verification is its own step (:attr:`verification`): it calls
:func:`certify.engine.exact.verify` on the certificate the engine returned,
looked up on the module at call time, so the verdict rests on that call alone.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from fractions import Fraction
from typing import Any, Generic, TypeVar, overload

from certify.application.audit_config import AuditConfig
from certify.application.deployed_loop import DeployedLoopResult, deployed_loop
from certify.display import Displayed
from certify.engine import classes, contraction, exact, frozen, interval, registry, supplied
from certify.engine.budget import Budget
from certify.engine.certificate import Certificate
from certify.engine.contraction import BoundResult
from certify.engine.decide import CertifyResult
from certify.engine.exact import ExactVerification
from certify.engine.frozen import FrozenInterval
from certify.engine.interval import IntervalSearch
from certify.engine.rate.deployed import DomainRate, domain_rate
from certify.engine.supplied import MatrixAudit
from certify.engine.switching import SwitchingWitness
from certify.engine.witness.refutation import refute_structured
from certify.errors import CertifyError
from certify.learn import coverage as learn_coverage
from certify.learn import dataset as learn_dataset
from certify.learn.model import load_model
from certify.observer import stability_map

T = TypeVar("T")

#: The derivations Theorem 1 rests on, in the paper's order: the sampled timing,
#: the student law in (e, w) coordinates, A_d of (Ad) and the convexity lemma.
#: The audit re-derives these (about half a second of sympy); the rest of the
#: registry is checked by ``certify derive`` and the test suite.
THEOREM_CHAIN = (
    "x1d",
    "x2d",
    "dxid",
    "dreplace",
    "x2rfact",
    "factor",
    "qdelta",
    "wrho",
    "erec",
    "au",
    "wrec",
    "Ad",
    "convexity",
)


class engine_result(Generic[T]):
    """A read-only property computed once; a raised non-input exception is remembered and re-raised."""

    def __init__(self, method: Callable[[Any], T]) -> None:
        self.method = method
        self.name = method.__name__
        self.__doc__ = method.__doc__  # as property shows its getter's

    @overload
    def __get__(self, obj: None, owner: type | None = None) -> engine_result[T]: ...

    @overload
    def __get__(self, obj: object, owner: type | None = None) -> T: ...

    def __get__(self, obj: Any, owner: type | None = None) -> engine_result[T] | T:
        if obj is None:
            return self
        memo = obj._memo
        if self.name not in memo:
            try:
                memo[self.name] = (True, self.method(obj))
            except CertifyError:
                raise
            except Exception as exc:
                memo[self.name] = (False, exc)
        ok, value = memo[self.name]
        if not ok:
            raise value
        result: T = value
        return result

    def __set__(self, obj: object, value: object) -> None:
        raise AttributeError(f"property {self.name!r} of {type(obj).__name__!r} object has no setter")


@dataclass(frozen=True, repr=False)
class ObserverGrid(Displayed):
    """Stability of the sampled DOB loop at each configured (a, L), by the exact Jury test."""

    a: tuple[Fraction, ...]
    L: tuple[Fraction, ...]
    state: tuple[tuple[str, ...], ...]  # state[i][j] for a[i], L[j]: "stable" | "marginal" | "unstable"


class AuditContext:
    """The configured system and interval, and every engine result an item may need."""

    def __init__(
        self, config: AuditConfig, *, search_max: bool = True, budget: Budget | None = None, thorough: bool = False
    ) -> None:
        self.config = config
        self.system = config.system
        self.rho = config.rho
        self.search_max = search_max
        self.thorough = thorough  # also the slower evidence (falsification, trade-off curve): for a written report
        self.budget = budget if budget is not None else Budget(label="certify audit", report=True)
        self._memo: dict[str, tuple[bool, Any]] = {}

    # --- Theorem 1 -----------------------------------------------------------------
    @engine_result
    def derivation_checks(self) -> tuple[tuple[str, bool], ...]:
        """(label, derived form equals the paper's) for every derivation of :data:`THEOREM_CHAIN`."""
        import certify.derivations as derivations  # deferred on purpose: sympy (0.3 s) only for the item that re-derives

        return tuple((label, derivations.get(label).holds()) for label in THEOREM_CHAIN)

    @engine_result
    def certify_result(self) -> CertifyResult:
        # through the registry's quadratic kind (its own result: the checklist reads its solver records)
        return registry.get("quadratic").decide_native(self.system, *self.rho, refute=True)

    @property
    def certificate(self) -> Certificate | None:
        return self.certify_result.certificate

    @engine_result
    def verification(self) -> ExactVerification | None:
        """The exact check of the engine's certificate, run here again: the only source of "valid"."""
        return None if self.certificate is None else exact.verify(self.certificate)

    @engine_result
    def supplied_certificate(self) -> Certificate | None:
        return self.config.load_supplied_certificate()

    @engine_result
    def supplied_audit(self) -> MatrixAudit | None:
        """The appendix audit of the supplied P on the configured interval (validity from the exact check)."""
        cert = self.supplied_certificate
        return None if cert is None else supplied.audit_matrix(self.system, self.rho, cert.P)

    # --- contraction and residuals ---------------------------------------------------
    @engine_result
    def gamma_estimate(self) -> float | None:
        return None if self.certificate is None else contraction.gamma_of(self.system, self.rho, self.certificate.P)

    @engine_result
    def iss_estimate(self) -> float | None:
        return None if self.certificate is None else contraction.iss_constant(self.system, self.rho, self.certificate.P)

    @engine_result
    def iss_proved(self) -> float | None:
        """An upper bound on the (iss) constant of the certificate's P, from its proved bounds."""
        if self.certificate is None or self.verification is None:
            return None
        return contraction.proved_iss_constant(self.verification, self.certificate.P)

    @engine_result
    def ultimate_bound(self) -> BoundResult | None:
        r = self.config.residuals
        if r is None:
            return None
        return contraction.ultimate_bound(self.system, self.rho, r.nu_bar, r.eps_u_bar, r.a_max)

    # --- necessary conditions --------------------------------------------------------
    @engine_result
    def frozen(self) -> FrozenInterval:
        return frozen.frozen_interval(self.system)

    @engine_result
    def frozen_ends(self) -> tuple[bool, bool]:
        """Exactly: is A_d Schur at rho_L, at rho_U?"""
        lo, hi = (frozen.frozen_schur_exact(self.system, r) for r in self.rho)
        return lo, hi

    @engine_result
    def witness(self) -> SwitchingWitness | None:
        """A proved switching witness on the interval (ball arithmetic), within the audit's active budget."""
        return refute_structured(self.system, *self.rho)

    # --- how far the class goes ----------------------------------------------------
    @engine_result
    def max_upper(self) -> IntervalSearch:
        return registry.get("quadratic").max_interval(self.system, self.rho[0], self.budget)

    @engine_result
    def min_lower(self) -> IntervalSearch:
        return interval.min_lower(self.system, self.rho[1], budget=self.budget)

    # --- observer and student -------------------------------------------------------
    @engine_result
    def observer_grid(self) -> ObserverGrid | None:
        obs = self.config.observer
        if obs is None:
            return None
        s = self.system
        state = []
        for a in obs.a:
            row = []
            for L in obs.L:
                strict, marginal = stability_map.jury(a, L, s.k1, s.k2, s.Tc)
                row.append("stable" if strict else "marginal" if marginal else "unstable")
            state.append(tuple(row))
        return ObserverGrid(obs.a, obs.L, tuple(state))

    @engine_result
    def coverage(self) -> Any:
        """Empirical rho coverage of the configured student (``certify.learn.coverage.CoverageResult``)."""
        student = self.config.student
        if student.model is None:
            return None

        return learn_coverage.measure_coverage(student.model, dataset=student.dataset, rho=self.rho, show=False)

    # --- the deployed loop ------------------------------------------------------------
    @engine_result
    def deployed(self) -> DeployedLoopResult | None:
        """Coverage by the clip, the regional certificate and the dwell time on the declared domain (or None)."""
        declared = self.config.deployment
        if declared is None:
            return None
        a_range, d_range, u_max, clip, rates = declared
        r = self.config.residuals
        return deployed_loop(
            self.system,
            a_range,
            d_range,
            u_max,
            clip,
            rates,
            None if r is None else (r.nu_bar, r.eps_u_bar),
            box_certifier=classes.certifier(refute=True),
            # the slower evidence only for a written report (certify region has all of it)
            scenarios=self.thorough,
            falsify=self.thorough,
            tradeoff_points=6 if self.thorough else 0,
            protected_links=10 if self.thorough else 0,
            own_optima=False,
        )

    @engine_result
    def domain_rate(self) -> DomainRate | None:
        """The rate bound |rho_(k+1) - rho_k| <= delta implied by the declared domain and the rate verdict on its box."""
        declared = self.config.deployment
        if declared is None:
            return None
        a_range, _, _, clip, (_, a_rate) = declared
        return domain_rate(self.system, a_range, a_rate, clip, self.config.student.slew)

    def computed(self, name: str) -> Any:
        """The result of ``name`` if it was computed without error, else None (never computes)."""
        ok, value = self._memo.get(name, (False, None))
        return value if ok else None


def check_student_files(config: AuditConfig) -> None:
    """Load the configured student folder and dataset once, so a corrupt one is bad input (exit 2) before any work."""
    if config.student.model is not None:
        load_model(config.student.model)
    if config.student.dataset is not None:
        learn_dataset.load(config.student.dataset)


__all__ = ["AuditContext", "check_student_files", "ObserverGrid", "THEOREM_CHAIN", "engine_result"]
