"""How a result, certificate or verification shows itself: one line, and the same line for notebooks.

Every public object certify returns mixes in :class:`Displayed` and says what it is in a few words
(:meth:`Displayed._summary`).  From that one method come:

* ``repr(obj)`` -- ``<Name summary>`` on one line, at most :data:`MAX_REPR` characters (a notebook user
  never sees 2,000 characters of ``Fraction(...)``; the exact numbers stay in the attributes and JSON);
* ``obj._repr_markdown_()`` -- ``**Name** summary`` for Jupyter;
* ``obj._repr_html_()`` -- the same, escaped, in a ``<span>``.

A dataclass that mixes it in is declared with ``@dataclass(repr=False)`` so that its generated
``__repr__`` does not replace this one (``tests/test_display.py`` checks every public class).
"""

from __future__ import annotations

import dataclasses
import html
from collections.abc import Callable
from enum import Enum
from fractions import Fraction

#: the longest repr of any public object
MAX_REPR = 200

#: the attributes a default summary shows, in this order, when an object has them (what it is, then its verdict)
SUMMARY_FIELDS = (
    "name",
    "kind",
    "schema",
    "verdict",
    "valid",
    "status",
    "rho",
    "degree",
    "delta",
    "value",
    "lower",
    "upper",
    "gamma",
    "reason",
)


def one_line(text: str, limit: int) -> str:
    """``text`` on one line, cut to ``limit`` characters with an ellipsis."""
    flat = " ".join(str(text).split())
    return flat if len(flat) <= limit else flat[: limit - 3] + "..."


def short(value: object) -> str | None:
    """A value in a few characters: an exact number as decimal text when short (else ~ its float), a verdict by
    its word, a pair as [lo, hi]; None for what a summary should not show (matrices, nested objects)."""
    if isinstance(value, Enum):
        return str(value.value)
    if isinstance(value, (bool, int, float)):
        return f"{value:.6g}" if isinstance(value, float) else str(value)
    if isinstance(value, Fraction):
        text = str(value)
        return text if len(text) <= 14 else f"~{float(value):.8g}"
    if isinstance(value, str):
        if not value:
            return None
        return value if len(value) <= 60 else value[:57] + "..."
    if isinstance(value, tuple) and len(value) == 2 and all(isinstance(v, (int, Fraction)) for v in value):
        return f"[{short(value[0])}, {short(value[1])}]"
    return None


def default_summary(obj: object) -> str:
    """``field=value`` for the :data:`SUMMARY_FIELDS` an object has (short values only), else its field count."""
    parts = []
    for name in SUMMARY_FIELDS:
        try:
            value = getattr(obj, name)
        except Exception:  # a property that cannot be computed is not shown
            continue
        text = None if callable(value) or value is None else short(value)
        if text is not None:
            parts.append(f"{name}={text}")
    if parts:
        return " ".join(parts)
    count = len(dataclasses.fields(obj)) if dataclasses.is_dataclass(obj) else 0
    return f"({count} fields)" if count else ""


class Displayed:
    """Mixin: ``__repr__``, ``_repr_markdown_`` and ``_repr_html_`` from :meth:`_summary`."""

    def _summary(self) -> str:
        """What the object is in a few words; the default shows its :data:`SUMMARY_FIELDS` (override to say more)."""
        return default_summary(self)

    def _display_name(self) -> str:
        return type(self).__name__

    def __repr__(self) -> str:
        name = self._display_name()
        return "<" + one_line(f"{name} {self._summary()}", MAX_REPR - 2) + ">"

    def _repr_markdown_(self) -> str:
        name = self._display_name()
        return f"**{name}** " + one_line(self._summary(), MAX_REPR - len(name) - 5)

    def _repr_html_(self) -> str:
        name = self._display_name()
        text = one_line(self._summary(), MAX_REPR - len(name) - 1)
        return f"<span><b>{html.escape(name)}</b> {html.escape(text)}</span>"


def _from_repr(old: Callable[[object], str]) -> Callable[[object], str]:
    """A summary from a class's own ``<Name words>`` repr: the words."""

    def summary(obj: object) -> str:
        text = old(obj).strip()
        text = text[1:-1] if text.startswith("<") and text.endswith(">") else text
        return text.split(" ", 1)[1] if " " in text else text

    return summary


def install(cls: type, summary: Callable[[object], str] | None = None, from_repr: bool = False) -> type:
    """Give an existing class the mixin's ``__repr__``, ``_repr_markdown_`` and ``_repr_html_`` (the same
    functions), for a module that cannot take the mixin itself (another package's result types, adapted by their
    package's ``kind.py``).  ``summary``: the class's few words (default :func:`default_summary`);
    ``from_repr``: the words of the class's own ``<Name words>`` repr."""
    own: Callable[[object], str] = vars(cls).get("__repr__", object.__repr__)
    if own is not vars(Displayed)["__repr__"]:
        chosen = summary or (_from_repr(own) if from_repr else default_summary)
        for name in ("__repr__", "_repr_markdown_", "_repr_html_", "_display_name"):
            setattr(cls, name, getattr(Displayed, name))
        setattr(cls, "_summary", chosen)  # noqa: B010 - a class built elsewhere, set from outside
    return cls


__all__ = ["MAX_REPR", "SUMMARY_FIELDS", "Displayed", "default_summary", "install", "one_line", "short"]
