"""The certificate kinds keyed by file ``schema``: a thin alias of :mod:`certify.engine.registry`.

``KINDS`` (schema -> :class:`certify.engine.kind.Kind`), ``read``, ``check`` and ``kind_of`` are the
registry's; they stay importable under these names.  A new kind is added to the registry, never here.
"""

from __future__ import annotations

from certify.engine.kind import Kind
from certify.engine.registry import SCHEMAS as KINDS
from certify.engine.registry import check, kind_of, read

__all__ = ["Kind", "KINDS", "read", "check", "kind_of"]
