"""Turn derived sympy expressions into plain Python source: the single path by which
the symbolic results of ``certify.derivations`` reach numerical code.

The generated source uses only ``+ - * /``, integer literals and
``Fraction(p, q)`` for rationals, so the same function evaluates

* exactly when called with ``Fraction`` arguments (certificate checks),
* in floating point with ``float`` / numpy arguments (solvers, plots),
* inside numba-compiled loops (``numba.njit`` of the function), as long as the
  expression has no non-integer rational constant.

The functions the package uses at run time are generated once into the shipped
module ``certify/derived.py`` (see :mod:`certify.derived_specs`); nothing is cached
on disk at run time.  :func:`to_function` compiles a one-off expression in-process
(derivation checks and tests).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from fractions import Fraction

import sympy as sp
from sympy.printing.pycode import PythonCodePrinter


class _ExactPrinter(PythonCodePrinter):
    """Prints rationals as ``Fraction(p, q)`` instead of the float ``p/q``."""

    def _print_Rational(self, expr):
        return f"Fraction({expr.p}, {expr.q})"

    def _print_Half(self, expr):
        return self._print_Rational(expr)


def _field_arithmetic_only(exprs: Sequence[sp.Basic], name: str) -> None:
    """No float constant or function call may slip into an exact path."""
    for e in exprs:
        bad = [atom for atom in sp.sympify(e).atoms() if isinstance(atom, sp.Float)]
        if bad:
            raise ValueError(f"{name}: float constant {bad[0]} in a derived expression")
        if sp.sympify(e).atoms(sp.Function):
            raise ValueError(f"{name}: function call in a derived expression; only field arithmetic is allowed")


def function_source(
    expr: sp.Basic | Sequence[sp.Basic],
    args: Sequence[sp.Symbol],
    name: str = "f",
    description: str = "",
    annotated: bool = False,
) -> str:
    """The Python source of ``def name(*args): return expr`` (a flat tuple for a sequence of expressions).

    ``annotated``: every argument and the result typed ``Any`` (the module then imports it): the same code runs
    on Fractions (exact), floats and under numba, so no narrower type is true of all three.
    """
    exprs = tuple(expr) if isinstance(expr, (tuple, list)) else (expr,)
    _field_arithmetic_only(exprs, name)
    printer = _ExactPrinter({"fully_qualified_modules": False})
    params = [f"_a{i}" for i in range(len(args))]
    mapping = dict(zip(args, sp.symbols(params)))
    body = [printer.doprint(sp.sympify(e).xreplace(mapping)) for e in exprs]
    ret = body[0] if not isinstance(expr, (tuple, list)) else "(" + ", ".join(body) + (",)" if len(body) == 1 else ")")
    arguments = ", ".join(f"{p} = {sp.sstr(s)}" for p, s in zip(params, args))
    doc = "; ".join(part for part in (description, f"arguments {arguments}" if arguments else "") if part)
    signature = ", ".join(f"{p}: Any" for p in params) + ") -> Any" if annotated else ", ".join(params) + ")"
    return f"def {name}({signature}:\n    {repr(doc)}\n    return {ret}\n"


def to_function(expr: sp.Basic | Sequence[sp.Basic], args: Sequence[sp.Symbol], name: str = "f") -> Callable:
    """Compile ``expr`` (a scalar or a flat tuple of scalars) into ``name(*args)``, in-process.

    Raises if the expression needs anything beyond field arithmetic.
    """
    source = function_source(expr, args, name)
    namespace: dict = {"Fraction": Fraction}
    exec(compile(source, f"<certify.codegen:{name}>", "exec"), namespace)
    fn = namespace[name]
    fn.source = source
    return fn


__all__ = ["to_function", "function_source"]
