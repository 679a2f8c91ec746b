"""certify.report: the report folder (md, self-contained html, certificate.json, PNGs), written atomically."""
import base64
import json
import re

import pytest

from certify.audit import AuditResult
from certify.checklist import CheckItem, Verdict, VerdictName
from certify.config import load_audit_config
from certify.report.document import ASSUMPTIONS, NOT_PROVED
from certify.report.write import write_report

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"
have_engine = all(__import__("importlib.util").util.find_spec(m) for m in ("certify.lmi", "certify.exact", "certify.necessary"))


@pytest.fixture(scope="module")
def paper_result():
    if not have_engine:
        pytest.skip("certificate engine not available")
    from certify.audit import run_audit

    return run_audit(load_audit_config())


@pytest.fixture(scope="module")
def paper_report(paper_result, tmp_path_factory):
    return write_report(paper_result, tmp_path_factory.mktemp("r") / "audit")


def bare_result():
    cfg = load_audit_config()
    items = (CheckItem("exact", "exact check", "inconclusive", "no certificate", required=True),
             CheckItem("report.timing", "reporting: timing", "fail", "MISSING: add reporting.timing"))
    return AuditResult(cfg, items, Verdict(VerdictName.INCONCLUSIVE, "no certificate"))


def test_report_files_and_certificate(paper_report, paper_result):
    names = {p.name for p in paper_report.iterdir()}
    assert {"report.md", "report.html", "certificate.json", "audit.json", "frozen_spectral_radius.png",
            "endpoint_margin.png", "lyapunov_ellipsoid.png"} <= names
    for png in paper_report.glob("*.png"):
        assert png.read_bytes()[:8] == PNG_MAGIC
    from certify.certificate import load
    from certify.exact import verify

    cert = load(paper_report / "certificate.json")  # what `certify verify` reads
    doc = json.loads((paper_report / "certificate.json").read_text())
    assert doc["sha256"] == cert.sha256() == paper_result.certificate.sha256()
    assert verify(cert).valid is True
    assert doc["audit"]["verdict"] == paper_result.verdict.name.value
    assert set(doc["provenance"]) >= {"solver", "solver_status", "tolerances", "libraries"}


def test_html_is_self_contained_with_embedded_figures(paper_report):
    html = (paper_report / "report.html").read_text()
    sources = re.findall(r'src="([^"]*)"', html)
    assert sources and all(s.startswith("data:image/png;base64,") for s in sources)
    assert not re.search(r'(href|src)="(https?:|//)', html) and "<link" not in html and "<script" not in html
    png_files = {p.read_bytes() for p in paper_report.glob("*.png")}
    embedded = {base64.b64decode(s.split(",", 1)[1]) for s in sources}
    assert embedded == png_files  # every drawn figure is embedded, byte for byte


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
