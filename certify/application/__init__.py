"""The use-cases: what combines the engine's certificates with the simulator and the learning pipeline.

Layers, lowest first (``tests/test_architecture.py`` rejects an import against them): the building blocks
(numbers, errors, files) < ``certify.engine`` < ``certify.sim`` / ``certify.learn`` < the application
(this package, ``certify.auditing``, ``certify.sweep``) < ``certify.report`` < ``certify.cli`` and the API.

* :mod:`certify.application.audit_config` -- the audit configuration (``audits/*.toml``);
* :mod:`certify.application.deployed_loop` -- Theorem 1's three assumptions on a declared domain (the
  regional certificate, the clip, the dwell time, and the falsification in simulation);
* :mod:`certify.application.falsification` -- the simulator against the certificates (``certify simulate
  region`` / ``clip``, ``certify evaluate --clip-compare``).
"""
