"""Write an audit report folder atomically: report.md, report.html, certificate.json, audit.json, PNGs, and
convex_region.json when the deployed loop's given clip rests on a convex regional certificate.

Everything is built in a temporary sibling folder and moved into place whole
(:func:`certify.atomic.atomic_dir`), so a failure leaves the old report or none.
The report renders what the audit computed; it runs no solver.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from certify.atomic import atomic_dir
from certify.report import html, markdown
from certify.report.audit_json import audit_document
from certify.report.certificate_file import certificate_document
from certify.report.document import CONVEX_REGION_FILE, build_document, convex_region_certificate
from certify.report.figures import draw_all

#: the command named in the marker of an audit report folder
COMMAND = "certify audit"


def write_report(result, out: str | Path, cert_doc: dict[str, Any] | None = None, force: bool = False) -> Path:
    """Render ``result`` into the folder ``out``; ``cert_doc`` is :func:`certificate_document` of it, if already built.
    ``force``: replace a certify folder of another command (see :func:`certify.atomic.atomic_dir`)."""
    if cert_doc is None:
        cert_doc = certificate_document(result)
    with atomic_dir(out, flag="--out", command=COMMAND, force=force) as tmp:
        figures = draw_all(result, tmp)
        doc = build_document(result, figures, cert_doc)
        (tmp / "report.md").write_text(markdown.render_markdown(doc), encoding="utf-8")
        (tmp / "report.html").write_text(html.render_html(doc, tmp), encoding="utf-8")
        if cert_doc is not None:
            (tmp / "certificate.json").write_text(json.dumps(cert_doc, indent=2) + "\n", encoding="utf-8")
        convex = convex_region_certificate(result)
        if convex is not None:
            convex.dump(tmp / CONVEX_REGION_FILE)
        (tmp / "audit.json").write_text(json.dumps(audit_document(result, cert_doc), indent=2) + "\n", encoding="utf-8")
    return Path(out)


__all__ = ["COMMAND", "write_report"]
