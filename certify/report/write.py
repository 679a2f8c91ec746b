"""Write an audit report folder atomically: report.md, report.html, certificate.json, audit.json, PNGs.

Everything is built in a temporary sibling folder and moved into place whole
(:func:`certify.atomic.atomic_dir`), so a failure leaves the old report or none.
"""
from __future__ import annotations

import json
from pathlib import Path

from certify.atomic import atomic_dir


def write_report(result, out: str | Path) -> Path:
    from certify.commands.audit import audit_json
    from certify.report.certificate_file import certificate_document
    from certify.report.document import build_document
    from certify.report.figures import draw_all
    from certify.report.html import render_html
    from certify.report.markdown import render_markdown

    cert_doc = certificate_document(result)
    with atomic_dir(out, flag="--out") as tmp:
        figures = draw_all(result, tmp)
        doc = build_document(result, figures, cert_doc)
        (tmp / "report.md").write_text(render_markdown(doc), encoding="utf-8")
        (tmp / "report.html").write_text(render_html(doc, tmp), encoding="utf-8")
        if cert_doc is not None:
            (tmp / "certificate.json").write_text(json.dumps(cert_doc, indent=2) + "\n", encoding="utf-8")
        (tmp / "audit.json").write_text(json.dumps(audit_json(result, cert_doc), indent=2) + "\n", encoding="utf-8")
    return Path(out)


__all__ = ["write_report"]
