"""Every public result, certificate and verification shows itself on one line, from the one Displayed mixin.

The walk starts at the return types of every function of ``certify.api``, every registered kind's certificate
class and its checker's verification type, and every kind's own decision result; it follows the type hints of
every dataclass field it reaches.  Each class found must take ``__repr__``, ``_repr_markdown_`` and
``_repr_html_`` from :class:`certify.display.Displayed` (the same functions, so no class prints its fields).
"""

from __future__ import annotations

import dataclasses
import typing
from fractions import Fraction

import pytest

import certify
from certify import api
from certify.display import MAX_REPR, Displayed, default_summary, install
from certify.engine import registry
from certify.engine.classes import CertificateClass
from certify.engine.convex.search import ConvexDecision, ConvexReach
from certify.engine.protocol import Result, Search
from certify.engine.rate.decide import RateResult
from certify.engine.sos.search import SosResult
from certify.engine.system import SampledSystem
from certify.engine.witness.structured import StructuredWitness

#: classes with their own repr, and why
OWN_REPR = {SampledSystem: "repr(system) is the expression that builds it (eval(repr(s)) == s, tests/test_api.py)"}


def _classes_in(tp: object, out: set) -> None:
    if isinstance(tp, type):
        out.add(tp)
        return
    for arg in typing.get_args(tp):
        _classes_in(arg, out)


def _names() -> dict[str, object]:
    """Every class of a loaded certify module by name: resolves hints a module imports only under TYPE_CHECKING."""
    import sys

    out: dict[str, object] = {}
    for name, module in list(sys.modules.items()):
        if name.startswith("certify") and module is not None:
            out.update({k: v for k, v in vars(module).items() if isinstance(v, type)})
    return out


def hints(obj: object) -> dict[str, object]:
    try:
        return typing.get_type_hints(obj)
    except NameError:
        return typing.get_type_hints(obj, localns=_names())


def _hinted(obj: object) -> set:
    out: set = set()
    for tp in hints(obj).values():
        _classes_in(tp, out)
    return out


def reachable() -> dict[type, str]:
    seeds: list[tuple[type, str]] = []
    for name in api.__all__:
        found: set = set()
        _classes_in(hints(getattr(api, name)).get("return"), found)
        seeds += [(c, name) for c in found]
    for kind in registry.REGISTRY.values():
        seeds.append((type(kind), "registry"))
        if kind.cls is not None:
            seeds.append((kind.cls, kind.name))
        if kind.exact_check is not None:
            found = set()
            _classes_in(hints(kind.exact_check).get("return"), found)
            seeds += [(c, f"{kind.name}.check") for c in found]
    for cls in (
        Result,
        Search,
        SosResult,
        RateResult,
        ConvexDecision,
        ConvexReach,
        StructuredWitness,
        CertificateClass,
    ):
        seeds.append((cls, "a kind's decision"))
    seen: dict[type, str] = {}

    def walk(cls: type, path: str) -> None:
        if cls in seen or not cls.__module__.startswith("certify") or not dataclasses.is_dataclass(cls):
            return
        seen[cls] = path
        for field, classes in ((f, _hinted_field(cls, f)) for f in hints(cls)):
            for c in classes:
                walk(c, f"{path}.{field}")

    for cls, path in seeds:
        walk(cls, path)
    return seen


def _hinted_field(cls: type, name: str) -> set:
    out: set = set()
    _classes_in(hints(cls)[name], out)
    return out


def test_every_public_dataclass_reachable_from_the_api_uses_the_one_mixin():
    found = reachable()
    assert len(found) >= 60  # the audit, the deployed loop, every kind's certificate and verification
    wrong = [
        f"{c.__module__}.{c.__qualname__} (via {path})"
        for c, path in found.items()
        if c not in OWN_REPR
        and not (
            c.__repr__ is Displayed.__repr__
            and c._repr_html_ is not object.__repr__
            and callable(getattr(c, "_repr_markdown_", None))
            and callable(getattr(c, "_summary", None))
        )
    ]
    assert not wrong, wrong


@pytest.fixture(scope="module")
def objects():
    """Real results of the API on the paper's loop: a certified, a refuted and a searched one, and what they hold."""
    system = SampledSystem.paper()
    decided = certify.decide(system, ("0.1", "4"), kind="quadratic")
    sos = certify.decide(system, ("0.1", "70"), kind="sos4")
    rate = certify.decide(system, ("0.1", "1/5"), kind="rate", delta="1/100")
    refuted = certify.decide(system, ("0.1", "200"))
    search = certify.max_interval("0.1", Tc="1e-3")  # today's form: the paper's loop at other gains
    native = registry.get("sos4").decide_native(system, Fraction(1, 10), Fraction(70))
    jsr = certify.jsr([[["1/2", "1"], ["0", "1/2"]], [["1/2", "0"], ["1", "1/2"]]], seconds=5.0)
    out = [decided, sos, rate, refuted, search, native, jsr, jsr.enclosure, jsr.exact, *jsr.rungs]
    out += [r.certificate for r in (decided, sos, rate)] + [r.verification for r in (decided, sos, rate)]
    out += [r.search for r in (decided, sos, rate)] + list(registry.REGISTRY.values())
    return out


def test_reprs_are_one_line_under_the_limit_and_the_notebook_forms_agree(objects):
    for obj in objects:
        text = repr(obj)
        assert "\n" not in text and len(text) <= MAX_REPR and "Fraction(" not in text, text
        assert text.startswith(f"<{type(obj).__name__} ")
        assert obj._repr_markdown_().startswith(f"**{type(obj).__name__}**") and "\n" not in obj._repr_markdown_()
        assert obj._repr_html_().startswith("<span><b>") and "\n" not in obj._repr_html_()


def test_a_long_summary_is_cut_to_the_limit_and_html_is_escaped():
    @dataclasses.dataclass(frozen=True, repr=False)
    class Long(Displayed):
        reason: str

        def _summary(self) -> str:
            return "<b>" + self.reason

    long = Long("x " * 500)
    assert len(repr(long)) == MAX_REPR and repr(long).endswith("...>")
    assert "&lt;b&gt;" in long._repr_html_() and len(long._repr_markdown_()) <= MAX_REPR


def test_the_default_summary_shows_the_verdict_words_and_short_numbers():
    @dataclasses.dataclass(frozen=True)
    class Plain:
        valid: bool
        rho: tuple
        value: Fraction

    install(Plain)
    text = repr(Plain(True, (Fraction(1, 10), Fraction(4)), Fraction(10**30 + 1, 3)))
    assert text == "<Plain valid=True rho=[1/10, 4] value=~3.3333333e+29>"
    assert default_summary(object()) == ""
