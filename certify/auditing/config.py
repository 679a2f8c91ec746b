"""The audit configuration: an alias of :mod:`certify.application.audit_config` (the use-case layer holds it)."""

from certify.application.audit_config import (
    PAPER_OBSERVER_A,
    REPORTING_ITEMS,
    AuditConfig,
    ObserverConfig,
    PlantDomain,
    ResidualBounds,
    StudentConfig,
    apply_overrides,
    audit_config_from_dict,
    load_audit_config,
)

__all__ = [
    "AuditConfig",
    "ObserverConfig",
    "PlantDomain",
    "ResidualBounds",
    "StudentConfig",
    "REPORTING_ITEMS",
    "PAPER_OBSERVER_A",
    "load_audit_config",
    "audit_config_from_dict",
    "apply_overrides",
]
