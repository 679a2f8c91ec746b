"""The audit checklist as a typed pipeline: config -> context (engine results, once) -> items -> decision.

Named ``auditing`` so that ``certify.audit`` can be the notebook function."""
