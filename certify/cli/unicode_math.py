"""Derivations as plain unicode text: sympy's pretty printer on symbols renamed from their LaTeX names.

The derivations name symbols in LaTeX (``x_{1\\,k-1}``, ``\\hat{d}_k``, ``\\lambda_{\\min}(P)``) so that
``--latex`` and ``--markdown`` typeset them; for a terminal each name becomes unicode (``x₁,ₖ₋₁``,
``d̂ₖ``, ``λₘᵢₙ(P)``) and the expression is drawn by :func:`sympy.pretty`.
"""

from __future__ import annotations

import re
from typing import Any

import sympy as sp

_GREEK = {
    "alpha": "α",
    "beta": "β",
    "gamma": "γ",
    "delta": "δ",
    "Delta": "Δ",
    "epsilon": "ε",
    "varepsilon": "ε",
    "lambda": "λ",
    "mu": "μ",
    "nu": "ν",
    "xi": "ξ",
    "rho": "ρ",
    "sigma": "σ",
    "tau": "τ",
    "omega": "ω",
}
_SYMBOLS = {"infty": "∞", "nabla": "∇", "in": "∈", "|": "‖"}
_ACCENTS = {"hat": "\u0302", "bar": "\u0304", "tilde": "\u0303", "dot": "\u0307"}
_SUBSCRIPT = str.maketrans("0123456789+-=()aehijklmnoprstuvx", "₀₁₂₃₄₅₆₇₈₉₊₋₌₍₎ₐₑₕᵢⱼₖₗₘₙₒₚᵣₛₜᵤᵥₓ")
_SUPERSCRIPT = str.maketrans("0123456789+-=()Tinu*", "⁰¹²³⁴⁵⁶⁷⁸⁹⁺⁻⁼⁽⁾ᵀⁱⁿᵘ*")
_GREEK_WORD = "|".join(sorted(_GREEK, key=len, reverse=True))
# the accent's argument: {group}, a command, a spelled-out Greek letter, or one character
_ACCENT = re.compile(r"\\(hat|bar|tilde|dot)\s*(?:\{([^{}]*)\}|(\\[A-Za-z]+|(?:" + _GREEK_WORD + r")(?![a-z])|\w))")


def _script(text: str, table: dict, marker: str) -> str:
    """``text`` in sub/superscript glyphs when every character has one, else ``marker`` + text."""
    text = text.replace(" ", "")
    translated = text.translate(table)
    if all(c != o or c in ",*" for c, o in zip(translated, text)):
        return translated
    return marker + (text if len(text) == 1 or "," not in text else f"({text})")


def _command(match: re.Match) -> str:
    word = match.group(1)
    return _GREEK.get(word) or _SYMBOLS.get(word) or word


def _accented(match: re.Match) -> str:
    body = _commands(_ACCENT.sub(_accented, match.group(2) or match.group(3)))
    return body + _ACCENTS[match.group(1)]


def _commands(text: str) -> str:
    """Greek letters and symbols for ``\\word`` and spelled-out Greek names (``alpha_U``)."""
    text = re.sub(r"\\(" + _GREEK_WORD + r")(?![a-zA-Z])\s*", lambda m: _GREEK[m.group(1)], text)
    text = re.sub(r"\\([A-Za-z]+|\|)", _command, text)
    return re.sub(r"(?<![A-Za-z])(" + _GREEK_WORD + r")(?![a-z])", lambda m: _GREEK[m.group(1)], text)


def display_name(name: str) -> str:
    """A LaTeX symbol name as unicode text: ``\\delta x_{1\\,k}`` -> ``δx₁,ₖ``, ``\\bar g`` -> ``ḡ``."""
    text = name.replace("T_c", "Tc").replace("\\,", ",").replace("\\ ", " ").replace("alphahat", "\\hat\\alpha")
    text = _ACCENT.sub(_accented, text)  # an accent's argument is rendered first: \dot{\hat d}
    text = _commands(text)
    text = re.sub(r"_\{([^{}]*)\}", lambda m: _script(m.group(1), _SUBSCRIPT, "_"), text)
    text = re.sub(r"_([^\s_^{}(),|‖'\-+*/]+|[+\-])", lambda m: _script(m.group(1), _SUBSCRIPT, "_"), text)
    text = re.sub(r"\^\{([^{}]*)\}", lambda m: _script(m.group(1), _SUPERSCRIPT, "^"), text)
    text = re.sub(r"\^([A-Za-z0-9*])", lambda m: _script(m.group(1), _SUPERSCRIPT, "^"), text)
    return text.replace("{", "").replace("}", "")


def plain(expr) -> str:
    """``expr`` drawn by sympy's unicode pretty printer, every symbol renamed by :func:`display_name`."""
    if isinstance(expr, sp.logic.boolalg.BooleanAtom):
        return str(expr)
    symbols: set[Any] = getattr(expr, "free_symbols", set())
    renamed = {s: sp.Symbol(display_name(s.name), **s.assumptions0) for s in symbols}
    return sp.pretty(_renamed(expr, renamed) if renamed else expr, use_unicode=True, wrap_line=False)


def _renamed(expr, renamed: dict):
    """``expr`` with symbols renamed; a relation is rebuilt unevaluated (xreplace would turn Eq(x, Matrix) into False)."""
    if isinstance(expr, sp.core.relational.Relational):
        return type(expr)(_renamed(expr.lhs, renamed), _renamed(expr.rhs, renamed), evaluate=False)
    return expr.xreplace(renamed)


__all__ = ["display_name", "plain"]
