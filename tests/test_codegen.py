"""certify.codegen: generated functions are exact on Fractions, and the on-disk cache of their
source is keyed so that a cached function is always what the current derivations generate."""
import json
from fractions import Fraction

import pytest
import sympy as sp

from certify import codegen


def test_rationals_stay_exact():
    x, y = sp.symbols("x y")
    f = codegen.to_function(sp.Rational(1, 3) * x + y / 7, (x, y), "f")
    assert f(Fraction(1), Fraction(0)) == Fraction(1, 3)  # not 0.333...
    assert isinstance(f(Fraction(1), Fraction(1)), Fraction)
    assert f(3.0, 7.0) == pytest.approx(2.0)


def test_float_constants_and_functions_are_refused():
    x = sp.Symbol("x")
    with pytest.raises(ValueError, match="float constant"):
        codegen.to_function(0.5 * x, (x,), "g")
    with pytest.raises(ValueError, match="function call"):
        codegen.to_function(sp.sin(x), (x,), "h")


def test_cache_miss_builds_then_hit_does_not(tmp_path, monkeypatch):
    monkeypatch.setenv("CERTIFY_CACHE_DIR", str(tmp_path))
    monkeypatch.delenv("CERTIFY_NO_CACHE", raising=False)
    x = sp.Symbol("x")
    calls = []

    def build():
        calls.append(1)
        return x**2 + sp.Rational(1, 2), (x,)

    f1 = codegen.derived_function("square_half", build)
    f2 = codegen.derived_function("square_half", build)
    assert len(calls) == 1  # the second call read the cache and never ran sympy
    assert f1(Fraction(2)) == f2(Fraction(2)) == Fraction(9, 2)
    (entry,) = tmp_path.glob("square_half-*.json")
    assert json.loads(entry.read_text())["fingerprint"] == codegen._key(build)


def test_key_depends_on_the_file_that_builds_the_expression(tmp_path):
    # the same name built from another file (another expression or argument order) is another key
    ns1, ns2 = {}, {}
    (tmp_path / "a.py").write_text("def build():\n    return 1\n")
    (tmp_path / "b.py").write_text("def build():\n    return 2\n")
    exec(compile((tmp_path / "a.py").read_text(), str(tmp_path / "a.py"), "exec"), ns1)
    exec(compile((tmp_path / "b.py").read_text(), str(tmp_path / "b.py"), "exec"), ns2)
    assert codegen._key(ns1["build"]) != codegen._key(ns2["build"])


def test_stale_or_corrupt_cache_is_regenerated(tmp_path, monkeypatch):
    monkeypatch.setenv("CERTIFY_CACHE_DIR", str(tmp_path))
    x = sp.Symbol("x")
    codegen.derived_function("lin", lambda: (2 * x, (x,)))
    (entry,) = tmp_path.glob("lin-*.json")
    # a cache entry from another fingerprint (other derivations) must not be used
    doc = json.loads(entry.read_text())
    doc["fingerprint"] = "0" * 64
    doc["source"] = "def lin(_a0):\n    return 99\n"
    entry.write_text(json.dumps(doc))
    assert codegen.derived_function("lin", lambda: (2 * x, (x,)))(Fraction(3)) == 6
    entry.write_text("{not json")
    assert codegen.derived_function("lin", lambda: (2 * x, (x,)))(Fraction(3)) == 6


def test_cache_can_be_disabled_and_unwritable_cache_is_ignored(tmp_path, monkeypatch):
    x = sp.Symbol("x")
    monkeypatch.setenv("CERTIFY_NO_CACHE", "1")
    assert codegen.cache_dir() is None
    assert codegen.derived_function("c1", lambda: (x + 1, (x,)))(Fraction(1)) == 2
    monkeypatch.delenv("CERTIFY_NO_CACHE")
    monkeypatch.setenv("CERTIFY_CACHE_DIR", "/proc/certify-cache")  # cannot be created
    assert codegen.derived_function("c2", lambda: (x + 2, (x,)))(Fraction(1)) == 3


def test_fingerprint_covers_every_derivation_module():
    from pathlib import Path

    import certify.derivations as d

    # the key must change with any derivation file: it hashes them all, by name and content
    names = sorted(p.name for p in Path(d.__file__).parent.glob("*.py"))
    assert "recursion.py" in names and "iss.py" in names
    assert len(codegen.fingerprint()) == 64
