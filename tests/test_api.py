"""The Python API a notebook user lives in: certify.audit, certify_interval, max_interval, verify, load_config."""

from fractions import Fraction

import pytest

import certify
from certify import AffineSystem, AuditConfig, SampledSystem, Verdict
from certify.auditing.checklist import Status
from certify.errors import CertifyError, ConfigError, ExitCode


@pytest.fixture(scope="module")
def paper(paper_audit):
    return paper_audit  # certify.audit() of the paper's config (tests/conftest.py: one run per test process)


def test_audit_of_the_paper_is_certified_with_typed_results(paper):
    assert paper.verdict is Verdict.CERTIFIED and paper.exit_code == ExitCode.CERTIFIED
    assert paper.item("exact").status is Status.PASS and paper.item("exact").required
    assert paper.verification.valid is True and paper.certificate.rho == (Fraction(1, 10), Fraction(4))
    assert paper.engine.max_upper.rho_hi > 66 and paper.engine.frozen.upper_float == pytest.approx(100.9)
    # the observer item's data is the exact Jury grid: L = 20000 unstable for every a < 1 (Section 7)
    grid = paper.engine.observer_grid
    j = list(grid.L).index(20000)
    assert [grid.state[i][j] for i, a in enumerate(grid.a) if a < 1] == ["unstable"] * 6
    assert paper.figures is None  # figure data only when asked for


def test_reprs_are_one_short_line(paper):
    for obj in (
        paper,
        paper.verification,
        paper.certificate,
        paper.engine.max_upper,
        paper.engine.certify_result,
        SampledSystem.paper(),
    ):
        text = repr(obj)
        assert "\n" not in text and len(text) < 250 and "Fraction(" not in text, text
    assert repr(paper).startswith("<AuditResult certified: rho in [0.1, 4]")
    assert "| exact | pass | yes |" in paper._repr_markdown_() and "<table>" in paper._repr_html_()
    assert eval(repr(SampledSystem("10", "100", "1e-4"))) == SampledSystem("10", "100", "1e-4")


def test_overrides_are_exact_and_named():
    result = certify.audit(rho=("0.2", "3"))
    assert result.config.rho == (Fraction(1, 5), Fraction(3)) and result.verdict is Verdict.CERTIFIED
    assert "[0.2, 3]" in result.config.describe()
    with pytest.raises(CertifyError, match="unknown override 'kk'"):
        certify.audit(kk=1)


def test_certify_interval_max_interval_and_verify(tmp_path):
    r = certify.certify_interval("0.1", "4")
    assert r.verdict is Verdict.CERTIFIED and r.verification.valid
    assert certify.certify_interval("0.1", "200").verdict is Verdict.REFUTED  # beyond the frozen limit 100.9
    search = certify.max_interval("0.1", Tc="1e-3")
    assert search.certified and search.rho_lo == Fraction(1, 10)
    path = tmp_path / "c.json"
    r.certificate.dump(path)
    assert certify.verify(path).valid is True and certify.verify(r.certificate).valid is True


def test_hand_built_config_validates_like_the_loader():
    cfg = AuditConfig(system={"k1": "10", "k2": "100", "Tc": "1e-4"}, rho=("0.1", 4))
    assert cfg.system == SampledSystem.paper() and cfg.rho == (Fraction(1, 10), Fraction(4))
    assert AuditConfig(system=SampledSystem.paper(), rho=(0.1, 4)).rho[0] == Fraction(1, 10)  # float via its repr
    with pytest.raises(ConfigError, match=r"rho: expected two numbers 0 < lo < hi, got \(4, '0.1'\)"):
        AuditConfig(system=SampledSystem.paper(), rho=(4, "0.1"))
    with pytest.raises(ConfigError, match="rho: expected two numbers lo < hi"):
        AuditConfig(system=SampledSystem.paper(), rho="0.1 4")
    with pytest.raises(ConfigError, match="system: missing Tc"):
        AuditConfig(system={"k1": "10", "k2": "100"}, rho=("0.1", "4"))
    with pytest.raises(CertifyError, match="k1 must be > 0, got -1"):
        AuditConfig(system={"k1": "-1", "k2": "100", "Tc": "1e-4"}, rho=("0.1", "4"))
    assert certify.audit(cfg).verdict is Verdict.CERTIFIED


def test_load_config_is_the_embedded_paper_config():
    cfg = certify.load_config()
    assert cfg.system == SampledSystem.paper() and cfg.supplied_P_label == "audits/paper_P.json"


PAPER = SampledSystem.paper()
FAMILY = AffineSystem([["1/2", "0"], ["0", "1/4"]], [["1/10", "0"], ["0", "0"]])


# every public function refuses bad input with a CertifyError naming its Python argument (was IndexError,
# TypeError or AttributeError), before any work
API_BAD = [
    ("audit-rho-one-end", lambda: certify.audit(rho=("0.1",)), "rho must be a pair"),
    ("audit-rho-a-string", lambda: certify.audit(rho="0.1"), "rho must be a pair"),
    ("audit-rho-a-float", lambda: certify.audit(rho=0.1), "rho must be a pair"),
    ("audit-rho-three-ends", lambda: certify.audit(rho=(1, 2, 3)), "rho must be a pair"),
    ("audit-rho-a-dict", lambda: certify.audit(rho={"lo": 1, "hi": 2}), "rho must be a pair"),
    ("audit-rho-reversed", lambda: certify.audit(rho=(4, 0.1)), "rho: expected lo < hi, got (4, 0.1)"),
    ("audit-config-an-int", lambda: certify.audit(42), "config must be a path"),
    ("audit-config-bytes", lambda: certify.audit(b"a.toml"), "config must be a path"),
    ("audit-k1-bytes", lambda: certify.audit(k1=b"10"), "k1 must be a number or a str, got bytes"),
    ("audit-k1-fullwidth", lambda: certify.audit(k1="\uff11\uff10"), "k1 must be a finite decimal"),
    ("audit-k2-arabic-indic", lambda: certify.audit(k2="\u0661\u0660"), "k2 must be a finite decimal"),
    ("audit-Tc-underscore", lambda: certify.audit(Tc="1_0e-4"), "Tc must be a finite decimal"),
    ("audit-figures-a-string", lambda: certify.audit(figures="yes"), "figures must be True or False"),
    ("interval-reversed", lambda: certify.certify_interval("4", "0.1"), "rho_hi must be > rho_lo"),
    ("interval-bytes", lambda: certify.certify_interval(b"0.1", "4"), "rho_lo must be a number or a str"),
    ("interval-system-an-int", lambda: certify.certify_interval("0.1", "4", system=42), "system must be"),
    ("max-interval-system-no-file", lambda: certify.max_interval(system="x.json"), "system: cannot read system file"),
    ("max-interval-system-an-int-list", lambda: certify.max_interval(system=[1]), "system must be a SampledSystem"),
    ("max-interval-rho-fullwidth", lambda: certify.max_interval("\uff10.1"), "rho_lo must be a finite decimal"),
    ("verify-an-int", lambda: certify.verify(42), "cert_or_path must be a certificate"),
    ("verify-bytes", lambda: certify.verify(b"c.json"), "cert_or_path must be a path"),
    ("load-config-an-int", lambda: certify.load_config(42), "path must be a path"),
    ("decide-rho-reversed", lambda: certify.decide(PAPER, (4, 0.1)), "rho: expected lo < hi, got (4, 0.1)"),
    ("decide-rho-one-number", lambda: certify.decide(PAPER, 4), "rho must be a pair"),
    ("decide-kind-unknown", lambda: certify.decide(PAPER, (0.1, 4), kind="sos5"), "kind: expected one of auto,"),
    ("decide-kind-check-only", lambda: certify.decide(PAPER, (0.1, 4), kind="region"), "got 'region'"),
    ("decide-rate-without-delta", lambda: certify.decide(PAPER, (0.1, 4), kind="rate"), "delta: the 'rate' kind"),
    ("decide-delta-negative", lambda: certify.decide(PAPER, (0.1, 4), delta=-1), "delta must be >= 0"),
    ("decide-system-an-int", lambda: certify.decide(42, (0.1, 4)), "system must be a SampledSystem, an Affine"),
    ("max-interval-kind-witness", lambda: certify.max_interval(PAPER, "0.1", kind="witness"), "kind: expected"),
    ("max-interval-rate-no-delta", lambda: certify.max_interval(PAPER, "0.1", kind="rate"), "delta: the 'rate'"),
    ("max-interval-budget-zero", lambda: certify.max_interval(PAPER, "0.1", budget=0), "budget: expected seconds"),
    ("jsr-not-matrices", lambda: certify.jsr("A0"), "matrices: expected a MatrixSet"),
    ("jsr-empty", lambda: certify.jsr([]), "matrices: expected a MatrixSet"),
    ("jsr-affine-no-rho", lambda: certify.jsr(FAMILY), "rho: an AffineSystem's JSR needs its interval"),
    ("jsr-affine-rho-reversed", lambda: certify.jsr(FAMILY, rho=(1, 0)), "rho: expected lo < hi, got (1, 0)"),
    ("jsr-degree-odd", lambda: certify.jsr([[["1/2"]]], degree=3), "degree: expected an even integer"),
    ("jsr-not-square", lambda: certify.jsr([[["1", "2"]]]), "matrices[0]"),
    (
        "region-clip-reversed",
        lambda: certify.region(clip=("2", "0.5")),
        "clip: alpha_L must be < alpha_U, got (2, 1/2)",
    ),
    ("region-a-one-end", lambda: certify.region(a=("1",)), "a must be a pair"),
    ("region-falsify-a-string", lambda: certify.region(falsify="no"), "falsify must be True or False"),
    ("system-bytes", lambda: SampledSystem(b"10", "100", "1e-4"), "k1 must be a number or a str"),
]


@pytest.mark.parametrize("call, needle", [c[1:] for c in API_BAD], ids=[c[0] for c in API_BAD])
def test_the_api_names_the_python_argument(call, needle):
    with pytest.raises(CertifyError) as info:
        call()
    assert needle in str(info.value) and "\n" not in str(info.value)
    assert "--" not in str(info.value)  # the Python argument, not a CLI flag


def test_decide_on_an_affine_family_is_the_exact_verdict_of_its_blocks():
    """A(rho) = diag(1/2 + rho/10, 1/4): Schur exactly for rho < 5; certified on [0, 4], refuted on [0, 6]."""
    certified = certify.decide(FAMILY, ("0", "4"), kind="quadratic")
    assert certified.verdict is Verdict.CERTIFIED and certify.verify(certified.certificate).valid is True
    assert certified.kind == "quadratic" and certified.claimed.get("status")  # the solver's word, kept apart
    refuted = certify.decide(FAMILY, ("0", "6"), kind="quadratic")
    assert refuted.verdict is Verdict.REFUTED and refuted.refutation["kind"] == "frozen"


def test_max_interval_and_jsr_of_an_affine_family_match_its_blocks():
    """JSR of {A(0), A(4)} = 9/10, the larger diagonal entry (commuting diagonal matrices); the frozen end is 5."""
    search = certify.max_interval(FAMILY, "0")
    assert search.certified and Fraction(4) < search.rho_hi < 5
    found = certify.jsr(FAMILY, rho=("0", "4"), seconds=10.0)
    assert found.lower <= Fraction(9, 10) <= found.upper  # both ends proved, the true value between them
    # the ladder stops at a relative gap of 1e-6 or when its 10 s are spent: 1e-4 leaves room for the latter
    assert found.upper - found.lower < Fraction(1, 10**4)


def test_region_is_the_deployed_loop_and_its_certificate_verifies():
    result = certify.region()
    assert result.box.certified and result.certificate is not None
    assert certify.verify(result.certificate).valid is True  # the exact checker, independent of the search
    assert repr(result).startswith("<DeployedLoopResult box certified")


def test_dir_lists_the_public_names_only():
    names = dir(certify)
    assert names == sorted(certify.__all__)
    assert {"decide", "max_interval", "jsr", "region", "verify", "Result", "AffineSystem"} <= set(names)
    assert not {"Any", "annotations", "importlib", "_LAZY"} & set(names)
    for name in certify.__all__:
        assert getattr(certify, name) is not None


def test_the_public_signatures_are_typed_without_any():
    import inspect
    import typing

    for name in certify.api.__all__:
        hints = typing.get_type_hints(getattr(certify.api, name))
        params = inspect.signature(getattr(certify.api, name)).parameters
        assert "return" in hints, name
        for p in params.values():
            if p.kind is not p.VAR_KEYWORD:
                assert p.name in hints and hints[p.name] is not typing.Any, (name, p.name)
        assert typing.Any not in typing.get_args(hints["return"]) and hints["return"] is not typing.Any, name


# two Schur matrices (both eigenvalues 1/2) whose product M1 M2 = [[17/4, 1], [1, 1/4]] has spectral radius
# (9/2 + sqrt(20)) / 2 > 1; as a family A(1) = M1, A(2) = M2
M1 = [[Fraction(1, 2), Fraction(2)], [Fraction(0), Fraction(1, 2)]]
M2 = [[Fraction(1, 2), Fraction(0)], [Fraction(2), Fraction(1, 2)]]
DIVERGENT = AffineSystem(
    [[2 * M1[i][j] - M2[i][j] for j in range(2)] for i in range(2)],
    [[M2[i][j] - M1[i][j] for j in range(2)] for i in range(2)],
)


def test_a_divergent_pair_of_schur_matrices_is_refuted_with_a_proof_checked_here():
    import numpy as np

    assert certify.decide(DIVERGENT, ("1", "2")).verdict is Verdict.REFUTED  # the ladder, then its refutation
    result = certify.decide(DIVERGENT, ("1", "2"), kind="jsr")
    assert result.verdict is Verdict.REFUTED and result.kind == "jsr"
    proof = result.refutation
    assert proof["kind"] == "jsr_lower_bound" and Fraction(proof["value"]) > 1
    # the product it names, rebuilt from M1, M2 here: its growth per factor reaches the proved value
    product = np.eye(2)
    for index, times in proof["product"]:
        factor = np.array([[float(x) for x in row] for row in (M1, M2)[index]])
        product = np.linalg.matrix_power(factor, times) @ product
    growth = max(abs(np.linalg.eigvals(product))) ** (1 / proof["length"])
    assert growth >= float(Fraction(proof["value"])) * (1 - 1e-12)  # float rounding of a 2x2 product only
    assert growth == pytest.approx(np.sqrt((4.5 + np.sqrt(20)) / 2), rel=1e-9)  # = sqrt(rho(M1 M2))
