"""certify.report: the report folder (md, self-contained html, certificate.json, PNGs), written atomically."""

import base64
import json
import re

import pytest

from certify.auditing.checklist import CheckResult, Decision
from certify.auditing.config import load_audit_config
from certify.auditing.run import AuditResult, run_audit
from certify.report.document import ASSUMPTIONS, NOT_PROVED
from certify.report.write import write_report
from certify.verdict import Verdict

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


@pytest.fixture(scope="module")
def paper_result():
    return run_audit(load_audit_config(), figures=True)


@pytest.fixture(scope="module")
def paper_report(paper_result, tmp_path_factory):
    return write_report(paper_result, tmp_path_factory.mktemp("r") / "audit")


def bare_result():
    cfg = load_audit_config()
    items = (
        CheckResult("exact", "exact check", "inconclusive", "no certificate", required=True),
        CheckResult("report.timing", "reporting: timing", "fail", "MISSING: add reporting.timing"),
    )
    return AuditResult(cfg, items, Decision(Verdict.INCONCLUSIVE, "no certificate"))


@pytest.mark.slow  # slow: the paper's audit with figures and the deployed loop's falsification runs (about 30 s)
def test_report_files_and_certificate(paper_report, paper_result):
    names = {p.name for p in paper_report.iterdir()}
    assert {
        "report.md",
        "report.html",
        "certificate.json",
        "audit.json",
        "frozen_spectral_radius.png",
        "endpoint_margin.png",
        "lyapunov_ellipsoid.png",
    } <= names
    for png in paper_report.glob("*.png"):
        assert png.read_bytes()[:8] == PNG_MAGIC
    from certify.engine.certificate import load
    from certify.engine.exact import verify

    cert = load(paper_report / "certificate.json")  # what `certify verify` reads
    doc = json.loads((paper_report / "certificate.json").read_text())
    assert doc["sha256"] == cert.sha256() == paper_result.certificate.sha256()
    assert verify(cert).valid is True
    assert doc["audit"]["verdict"] == paper_result.verdict.value
    assert set(doc["provenance"]) >= {"solver", "solver_status", "tolerances", "libraries"}


@pytest.mark.slow  # slow: the paper's audit with figures and the deployed loop's falsification runs (about 30 s)
def test_the_report_holds_and_renders_the_convex_region_of_the_papers_clip(paper_report, paper_result):
    """The paper's clip (0.5, 12) rests on certify.convex-region/1: the folder holds it (re-checked exactly, no
    solver), the markdown names it with its hash and lists its proved sentences and its falsification as evidence."""
    from certify.engine import kinds

    kind, cert = kinds.read(paper_report / "convex_region.json")
    assert kind.schema == "certify.convex-region/1" and kind.check(cert).valid is True
    assert cert.sha256() == paper_result.engine.deployed.convex_certificate.sha256()
    md = (paper_report / "report.md").read_text(encoding="utf-8")
    assert f"sha256 {cert.sha256()[:16]}" in md and "`certify verify convex_region.json`" in md
    assert "- At rest, into B: reference steps" in md and "keep xi in B: no saturation." in md
    assert "- Falsification of the convex region (B): 10 trials at 0.99 of the bounds" in md


@pytest.mark.slow  # slow: the paper's audit with figures and the deployed loop's falsification runs (about 30 s)
def test_html_is_self_contained_with_embedded_figures(paper_report):
    html = (paper_report / "report.html").read_text()
    sources = re.findall(r'src="([^"]*)"', html)
    assert sources and all(s.startswith("data:image/png;base64,") for s in sources)
    assert not re.search(r'(href|src)="(https?:|//)', html) and "<link" not in html and "<script" not in html
    png_files = {p.read_bytes() for p in paper_report.glob("*.png")}
    embedded = {base64.b64decode(s.split(",", 1)[1]) for s in sources}
    assert embedded == png_files  # every drawn figure is embedded, byte for byte


@pytest.mark.slow  # slow: the paper's audit with figures and the deployed loop's falsification runs (about 30 s)
def test_markdown_states_assumptions_not_proved_and_reporting(paper_report, paper_result):
    md = (paper_report / "report.md").read_text()
    for text in ASSUMPTIONS + NOT_PROVED:
        assert text in md
    assert "Recommended reporting checklist" in md and paper_result.config.describe() in md
    for item in paper_result.items:
        assert f"| {item.id} |" in md or f"| {item.id.removeprefix('report.')} |" in md
    for png in paper_report.glob("*.png"):
        assert f"]({png.name})" in md


def test_report_without_certificate_says_why_figures_are_missing(tmp_path):
    out = write_report(bare_result(), tmp_path / "bare")
    names = {p.name for p in out.iterdir()}
    assert "certificate.json" not in names and "report.html" in names
    md = (out / "report.md").read_text()
    assert "No certificate was produced" in md and "not drawn (no certificate" in md and "MISSING" in md


def test_report_is_written_atomically(tmp_path, monkeypatch):
    import certify.report.html as html_mod

    target = tmp_path / "rep"
    write_report(bare_result(), target)
    before = {p.name: p.read_bytes() for p in target.iterdir()}

    def broken(*a, **k):
        raise RuntimeError("renderer crashed")

    monkeypatch.setattr(html_mod, "render_html", broken)
    with pytest.raises(RuntimeError):
        write_report(bare_result(), target)
    assert {p.name: p.read_bytes() for p in target.iterdir()} == before  # old report intact
    assert [p.name for p in tmp_path.iterdir()] == ["rep"]  # no temporary folder left behind


@pytest.mark.slow  # slow: the paper's audit with figures and the deployed loop's falsification runs (about 30 s)
def test_report_never_prints_this_machines_paths(paper_report):
    """Issue 13 #16: files are shown by the path the user gave or by their package-relative name."""
    from pathlib import Path

    import certify

    package = str(Path(certify.__file__).resolve().parent.parent)
    for name in ("report.md", "report.html", "audit.json", "certificate.json"):
        text = (paper_report / name).read_text()
        assert package not in text and str(Path.home()) + "/" not in text, name
    assert "audits/paper_P.json" in (paper_report / "report.md").read_text()
