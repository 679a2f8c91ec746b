"""One rule for the top level of every certificate kind: a field the schema does not define is malformed.

The sha256 of each kind covers only its mathematical content, so an added ``"coverage_note": "every rho in
[0.1, 1000]"`` would verify with "sha256 matches" and be read as part of the proof.  Every kind of
``certify.engine.kinds.KINDS`` is iterated here, so a new kind is covered as soon as it is registered (it must
add a sample below, or the first test fails).
"""

from __future__ import annotations

import json
from fractions import Fraction as F

import pytest

from certify.cli.app import main
from certify.engine import kinds
from certify.engine.convex import search as convex_search
from certify.engine.convex.region_solve import solve_convex_region
from certify.engine.rate.certificate import RateCertificate
from certify.engine.region import lmi as region_lmi
from certify.engine.region.domain import Domain
from certify.engine.sos.candidate import lifted_certificate
from certify.engine.supplied import paper_certificate
from certify.engine.system import SampledSystem
from certify.errors import CertificateFormatError

NOTE = "coverage_note"


def _quadratic():
    return paper_certificate()


def _polynomial():
    return lifted_certificate(paper_certificate(), 4)  # V = (xi^T P xi)^2: exact, no solver


def _rate():
    P = paper_certificate().P  # the constant P(rho) = P of [0.1, 4]: valid at every delta
    zero = tuple(tuple(F(0) for _ in row) for row in P)
    return RateCertificate(SampledSystem.paper(), (F(1, 10), F(4)), F(39, 10), "affine", (P, zero))


TIGHT = Domain.of(("1/10", "9/10"), ("0", "8"), ("10/9", "10"), "12000")


def _region():
    return region_lmi.solve_region(SampledSystem.paper(), TIGHT, "balanced", dwell_budget=(8, 0)).certificate


def _convex():
    return convex_search.decide(SampledSystem.paper(), "0.1", "4").certificate  # one degree-6 attempt, ~1 s


def _convex_region():
    return solve_convex_region(SampledSystem.paper(), TIGHT, degree=2).certificate  # the ellipsoid of this kind


def _jsr_polytope():
    from certify.engine.jsr.exact import exact_jsr
    from certify.engine.jsr.matrix_set import matrix_set

    return exact_jsr(matrix_set([[[1, 1], [0, 1]], [[1, 0], [1, 1]]])).certificate  # the golden pair, exact


#: a valid certificate of every kind (schema -> builder)
SAMPLES = {
    "certify.certificate/1": _quadratic,
    "certify.polynomial/1": _polynomial,
    "certify.rate/1": _rate,
    "certify.region/1": _region,
    "certify.convex/1": _convex,
    "certify.convex-region/1": _convex_region,
    "certify.jsr_polytope/1": _jsr_polytope,
}


@pytest.fixture(scope="session")
def built():
    """The samples built so far in this test run (each builder runs once per run, not once per test that needs it;
    a session fixture, so every run, mutmut's per-mutant runs included, builds its own)."""
    return {}


def _sample(built, schema):
    if schema not in built:
        built[schema] = SAMPLES[schema]()
    return built[schema]


def test_every_kind_has_a_sample_and_declares_its_fields(built):
    assert set(SAMPLES) == set(kinds.KINDS), "a new certificate kind needs a sample in SAMPLES"
    for schema, kind in kinds.KINDS.items():
        doc = _sample(built, schema).to_json()
        assert set(doc) <= set(kind.fields), (schema, sorted(set(doc) - set(kind.fields)))


@pytest.fixture(scope="module", params=sorted(kinds.KINDS))
def sample_file(request, tmp_path_factory, built):
    schema = request.param
    path = tmp_path_factory.mktemp("fields") / "cert.json"
    doc = _sample(built, schema).to_json()
    path.write_text(json.dumps(doc), encoding="utf-8")
    return schema, doc, path


def test_the_sample_verifies_and_an_unknown_field_is_refused_naming_it(sample_file, tmp_path, capsys):
    schema, doc, path = sample_file
    assert main(["verify", str(path)]) == 0  # the clean file is valid
    capsys.readouterr()
    tampered = tmp_path / "tampered.json"
    tampered.write_text(json.dumps({**doc, NOTE: "every rho in [0.1, 1000]"}), encoding="utf-8")
    assert main(["verify", str(tampered)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and f"unknown field '{NOTE}' in a {schema} file" in err[0], err
    with pytest.raises(CertificateFormatError, match=f"unknown field '{NOTE}' in a {schema} file"):
        kinds.read(tampered)


def test_the_rule_comes_before_any_other_field_check(sample_file):
    """from_json of every kind refuses the unknown field first, even in a document missing everything else."""
    schema, _, _ = sample_file
    with pytest.raises(CertificateFormatError, match=f"^unknown field '{NOTE}' in a {schema} file$"):
        kinds.KINDS[schema].from_json({"schema": schema, NOTE: 1})


def test_json_output_of_verify_has_no_ignored_fields_list(sample_file, capsys):
    _, _, path = sample_file
    assert main(["verify", str(path), "--json"]) == 0
    assert "unknown_fields" not in json.loads(capsys.readouterr().out)
