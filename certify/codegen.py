"""Turn derived sympy expressions into plain Python functions: the single path
by which the symbolic results of ``certify.derivations`` reach numerical code.

The generated source uses only ``+ - * /``, integer literals and
``Fraction(p, q)`` for rationals, so the same function evaluates

* exactly when called with ``Fraction`` arguments (certificate checks),
* in floating point with ``float`` / numpy arguments (solvers, plots),
* inside numba-compiled loops (``numba.njit`` of the returned function), as
  long as the expression has no non-integer rational constant.
"""
from __future__ import annotations

import hashlib
import json
import os
import sys
import tempfile
from fractions import Fraction
from functools import lru_cache
from pathlib import Path
from typing import Callable, Sequence

import sympy as sp
from sympy.printing.pycode import PythonCodePrinter


class _ExactPrinter(PythonCodePrinter):
    """Prints rationals as ``Fraction(p, q)`` instead of the float ``p/q``."""

    def _print_Rational(self, expr):  # noqa: N802 (sympy's naming)
        return f"Fraction({expr.p}, {expr.q})"

    def _print_Half(self, expr):  # noqa: N802
        return self._print_Rational(expr)


def to_function(expr: sp.Basic | Sequence[sp.Basic], args: Sequence[sp.Symbol], name: str = "f") -> Callable:
    """Compile ``expr`` (a scalar or a flat tuple of scalars) into ``name(*args)``.

    Raises if the expression needs anything beyond field arithmetic (so no
    float constant or transcendental function can slip into an exact path).
    """
    exprs = tuple(expr) if isinstance(expr, (tuple, list)) else (expr,)
    for e in exprs:
        bad = [atom for atom in sp.sympify(e).atoms() if isinstance(atom, sp.Float)]
        if bad:
            raise ValueError(f"{name}: float constant {bad[0]} in a derived expression")
        if sp.sympify(e).atoms(sp.Function):
            raise ValueError(f"{name}: function call in a derived expression; only field arithmetic is allowed")
    printer = _ExactPrinter({"fully_qualified_modules": False})
    params = [f"_a{i}" for i in range(len(args))]
    mapping = dict(zip(args, sp.symbols(params)))
    body = [printer.doprint(sp.sympify(e).xreplace(mapping)) for e in exprs]
    ret = body[0] if not isinstance(expr, (tuple, list)) else "(" + ", ".join(body) + (",)" if len(body) == 1 else ")")
    source = f"def {name}({', '.join(params)}):\n    return {ret}\n"
    doc = f"Generated from {sp.sstr(expr)} with arguments {', '.join(map(str, args))}."
    return _compile(source, name, doc)


def _compile(source: str, name: str, doc: str) -> Callable:
    namespace: dict = {"Fraction": Fraction}
    exec(compile(source, f"<certify.codegen:{name}>", "exec"), namespace)  # noqa: S102 - source is generated here
    fn = namespace[name]
    fn.__doc__ = doc
    fn.source = source
    return fn


# ----------------------------------------------------------------------------- cache
# Deriving (sympy) is what makes a command's first call slow (the (iss) derivation alone
# takes ~0.8 s); the generated source is tiny.  It is cached on disk under a key that
# changes whenever any derivation, this module, sympy or Python changes, so a cached
# function is always the one the current derivations would generate.
def cache_dir() -> Path | None:
    """``$CERTIFY_CACHE_DIR``, else ``~/.cache/certify/codegen``; None if ``CERTIFY_NO_CACHE`` is set."""
    if os.environ.get("CERTIFY_NO_CACHE"):
        return None
    root = os.environ.get("CERTIFY_CACHE_DIR")
    return Path(root) if root else Path.home() / ".cache" / "certify" / "codegen"


@lru_cache(maxsize=None)
def fingerprint() -> str:
    """SHA-256 over every derivation module, this module, and the sympy and Python versions."""
    import certify.derivations as derivations

    h = hashlib.sha256()
    for path in sorted(Path(derivations.__file__).parent.glob("*.py")) + [Path(__file__)]:
        h.update(path.name.encode() + b"\0" + path.read_bytes() + b"\0")
    h.update(f"sympy {sp.__version__} python {sys.version_info[:3]}".encode())
    return h.hexdigest()


def _key(build: Callable) -> str:
    """fingerprint() plus the file that defines ``build`` (which expression, which argument order)."""
    h = hashlib.sha256(fingerprint().encode())
    try:
        h.update(Path(build.__code__.co_filename).read_bytes())
    except (AttributeError, OSError):
        h.update(repr(build).encode())  # no file to hash: a key that never repeats across processes
    h.update(getattr(build, "__qualname__", "").encode())
    return h.hexdigest()


def derived_function(name: str, build: Callable[[], tuple]) -> Callable:
    """``to_function(*build(), name)``, with the generated source cached on disk.

    ``build()`` returns ``(expr, args)``; it runs (and sympy derives) only on a cache miss.
    The key covers every derivation module, this module, sympy, Python and the file that
    defines ``build`` (so a change of expression or argument order is a miss).
    An unreadable, stale or unwritable cache is ignored: the function is then generated.
    """
    folder = cache_dir()
    key = _key(build) if folder is not None else ""
    entry = folder / f"{name}-{key[:32]}.json" if folder is not None else None
    if entry is not None:
        try:
            cached = json.loads(entry.read_text(encoding="utf-8"))
            if cached.get("fingerprint") == key and cached.get("name") == name:
                return _compile(cached["source"], name, cached["doc"])
        except (OSError, ValueError, KeyError, SyntaxError):
            pass
    fn = to_function(*build(), name=name)
    if entry is not None:
        try:
            entry.parent.mkdir(parents=True, exist_ok=True)
            fd, tmp = tempfile.mkstemp(prefix=f".{entry.name}.", dir=entry.parent)
            with os.fdopen(fd, "w", encoding="utf-8") as fh:
                json.dump({"name": name, "fingerprint": key, "source": fn.source, "doc": fn.__doc__}, fh)
            os.replace(tmp, entry)
        except OSError:
            pass  # a read-only home is no reason to fail: the function is already built
    return fn
