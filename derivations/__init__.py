"""Symbolic derivations (sympy) of every identity of the paper.

Installed as ``certify.derivations``.  Each module derives its identities from
stated assumptions and registers them under the paper's equation label with
``@register``; ``all_derivations()`` returns them in the paper's order (each
module's ``ORDER``, then registration order).
"""

from __future__ import annotations

import importlib
import pkgutil

from ._core import Derivation, Step, registry

_loaded = False


def _load() -> None:
    global _loaded
    if _loaded:
        return
    for m in pkgutil.iter_modules(__path__):
        if not m.name.startswith("_") and m.name != "symbols":
            importlib.import_module(f".{m.name}", __name__)
    _loaded = True


def all_labels() -> list[str]:
    """The registered labels in the paper's order, without deriving anything (a derivation takes up to seconds)."""
    _load()
    import sys

    def order(label: str) -> float:
        module = sys.modules[registry()[label].__module__]  # lru_cache copies the builder's __module__
        return getattr(module, "ORDER", 50)

    return sorted(registry(), key=order)  # sorted() is stable: registration order within a module


def all_derivations() -> list[Derivation]:
    return [registry()[label]() for label in all_labels()]


def get(label: str) -> Derivation:
    _load()
    try:
        return registry()[label]()
    except KeyError:
        raise KeyError(f"no derivation labelled {label!r}; known: {', '.join(registry())}") from None


__all__ = ["Derivation", "Step", "all_derivations", "all_labels", "get"]
