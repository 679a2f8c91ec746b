"""One registry of certificate kinds: every kind has the protocol's members, and a new kind is one registry line.

The toy kind below is a package of its own (a certificate class, a parser, an exact checker, a decision) and
one ``REGISTRY`` entry (monkeypatched in, as a line in ``certify/engine/registry.py`` would add it).  With no
other edit it dispatches through ``certify verify``, :func:`certify.verify`, ``Kind.decide`` and
``certify interval --class``.
"""

from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass
from fractions import Fraction

import pytest

from certify.cli.app import main
from certify.display import MAX_REPR, Displayed
from certify.engine import classes, decide, exact, kinds, registry
from certify.engine.certificate import from_decoded
from certify.engine.kind import Kind
from certify.engine.protocol import Result
from certify.engine.supplied import paper_certificate
from certify.engine.system import SampledSystem
from certify.errors import CertificateFormatError, ParameterError
from certify.verdict import Verdict

TOY_SCHEMA = "certify.toy/1"


@dataclass(frozen=True, repr=False)
class ToyCertificate(Displayed):
    """A quadratic certificate under another schema: its check is the exact check of (lmi)."""

    inner: object

    def _summary(self) -> str:
        return f"toy around {self.inner.sha256()[:12]}"

    def to_json(self) -> dict:
        return {"schema": TOY_SCHEMA, "inner": self.inner.to_json()}

    def sha256(self) -> str:
        return hashlib.sha256(json.dumps(self.to_json(), sort_keys=True).encode()).hexdigest()

    def dump(self, path, force: bool = False, flag: str = "") -> None:
        with open(path, "w", encoding="utf-8") as f:
            json.dump(self.to_json(), f)


def _toy_from_json(obj: dict) -> ToyCertificate:
    if set(obj) != {"schema", "inner"}:
        raise CertificateFormatError(f"a toy file holds schema and inner, got {sorted(obj)}")
    return ToyCertificate(from_decoded(obj["inner"]))


def _toy_solve(system, lo, hi, options):
    found = decide.certify_interval(system, lo, hi, refute=False)
    cert = None if found.certificate is None else ToyCertificate(found.certificate)
    return Result("toy", found.verdict, (lo, hi), cert, found.verification, reason=found.reason)


TOY = Kind(
    name="toy",
    title="toy kind (a quadratic certificate under another schema)",
    schema=TOY_SCHEMA,
    cls=ToyCertificate,
    parse=_toy_from_json,
    exact_check=lambda cert: exact.verify(cert.inner),
    fields=("schema", "inner"),
    solve=_toy_solve,
    reach=lambda system, lo, budget, options: None,
    ladder=True,
)


@pytest.fixture
def toy(monkeypatch):
    monkeypatch.setitem(registry.REGISTRY, TOY.name, TOY)  # the one registry line
    return TOY


def test_every_kind_offers_the_protocol_members_and_a_short_repr():
    assert len(registry.REGISTRY) >= 11
    for name, kind in registry.REGISTRY.items():
        assert kind.name == name and kind.title
        for member in ("decide", "max_interval", "check", "from_json", "to_json", "load", "dump", "describe"):
            assert callable(getattr(kind, member)), (name, member)
        assert len(repr(kind)) <= MAX_REPR and "\n" not in repr(kind)
    assert {"quadratic", "sos4", "sos6", "sos8", "rate", "convex4", "convex6", "convex8"} <= set(registry.REGISTRY)
    assert {"region", "convex-region"} <= set(registry.REGISTRY)
    assert {"witness", "jsr", "jsr_polytope"} <= set(registry.REGISTRY)


def test_the_old_names_are_views_of_the_registry(toy):
    assert kinds.KINDS[TOY_SCHEMA] is toy  # read at each lookup: never a stale copy
    assert "toy" in classes.CLASSES and classes.CLASSES["toy"].kind is toy
    assert [c.name for c in classes.select(None)][:4] == ["quadratic", "sos4", "sos6", "sos8"]
    assert classes.select(None)[-1].name == "toy"
    assert set(kinds.KINDS) == {k.schema for k in registry.REGISTRY.values() if k.schema}


def test_a_toy_kind_dispatches_through_verify_and_decide_with_no_other_edit(toy, tmp_path, capsys):
    import certify

    cert = ToyCertificate(paper_certificate())
    path = tmp_path / "toy.json"
    cert.dump(path)
    assert main(["verify", str(path)]) == 0
    out = capsys.readouterr().out
    assert "toy kind" in out and "VALID" in out
    assert certify.verify(path).valid is True and certify.verify(cert).valid is True
    result = toy.decide(SampledSystem.paper(), (Fraction(1, 10), Fraction(4)))
    assert isinstance(result, Result) and result.verdict is Verdict.CERTIFIED
    assert result.certificate.inner.rho == (Fraction(1, 10), Fraction(4))


def test_a_tampered_toy_file_is_invalid_through_the_registry(toy, tmp_path, capsys):
    doc = ToyCertificate(paper_certificate()).to_json()
    doc["inner"]["P"][2][2] = str(int(doc["inner"]["P"][2][2]) + 10**5)  # breaks an endpoint LMI (test_verify_cli)
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(doc))
    assert main(["verify", str(path)]) == 1
    assert "INVALID" in capsys.readouterr().out


def test_a_toy_kind_is_a_class_of_certify_interval(toy, capsys):
    code = main(["interval", "--class", "toy", "--rho", "0.1", "4", "--json", "--no-refute"])
    data = json.loads(capsys.readouterr().out)
    assert code == 0 and data["verdict"] == "certified" and data["class"] == "toy"
    assert data["certificate"]["schema"] == TOY_SCHEMA


def test_without_the_registry_line_the_toy_is_unknown(tmp_path):
    path = tmp_path / "toy.json"
    ToyCertificate(paper_certificate()).dump(path)
    with pytest.raises(CertificateFormatError, match="unknown schema 'certify.toy/1'"):
        registry.read(path)
    with pytest.raises(ParameterError, match="--class 'toy' is not a certificate class"):
        classes.select("toy")
    with pytest.raises(ParameterError, match="^kind: expected one of quadratic, .*, got 'toy'$"):
        registry.get("toy")


def test_every_deciding_kind_returns_the_one_result_shape():
    """quadratic, sos4 and rate on a short interval of the paper's loop, witness on a divergent one: a Result each."""
    system = SampledSystem.paper()
    lo, hi = Fraction(1, 10), Fraction(1, 5)
    for name, options in (("quadratic", {}), ("sos4", {}), ("rate", {"delta": Fraction(1, 100)})):
        result = registry.get(name).decide(system, (lo, hi), **options)
        assert isinstance(result, Result) and result.kind == name and result.verdict is Verdict.CERTIFIED
        assert result.verification.valid is True and registry.check(result.certificate).valid is True
        assert len(repr(result)) <= MAX_REPR
    assert "delta" in registry.get("rate").decide(system, (lo, hi), delta=Fraction(1, 100)).assumption.replace(
        "rho_k| <=", "delta"
    )
    with pytest.raises(ParameterError, match="^delta: "):
        registry.get("rate").decide(system, (lo, hi))
    with pytest.raises(ParameterError, match="^kind: 'region' decides no interval"):
        registry.get("region").decide(system, (lo, hi))


def test_the_witness_and_jsr_kinds_refute_a_divergent_interval():
    """[0.1, 100.6]: frozen-stable ends (limit 100.9), but a switching product diverges (refuted from 100.46)."""
    system = SampledSystem.paper()
    interval = (Fraction(1, 10), Fraction(1006, 10))
    witness = registry.get("witness").decide(system, interval, seconds=10.0)
    assert witness.verdict is Verdict.REFUTED and witness.refutation["kind"] == "switching"
    assert Fraction(witness.refutation["proved_radius_at_least"]) > 1
    jsr = registry.get("jsr").decide(system, interval)
    assert jsr.verdict is Verdict.REFUTED and jsr.refutation["kind"] == "jsr_lower_bound"
    assert Fraction(jsr.refutation["value"]) > 1


def test_a_kind_that_takes_only_the_papers_loop_refuses_a_family_in_one_line():
    import dataclasses

    import certify

    paper_only = dataclasses.replace(registry.get("sos4"), family=False)
    family = certify.AffineSystem([["1/2", "0"], ["0", "1/4"]], [["1/10", "0"], ["0", "0"]])
    with pytest.raises(ParameterError, match="^kind: 'sos4' decides the paper's SampledSystem only"):
        paper_only.decide(family, (Fraction(0), Fraction(1)))
    assert paper_only.accepts(SampledSystem.paper()) and not paper_only.accepts(family)
