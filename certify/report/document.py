"""The audit report as a small document model, rendered by ``markdown.py`` and ``html.py``.

One builder (:func:`build_document`) decides what the report says; the two
renderers only decide how it looks, so the Markdown and HTML reports can never
disagree.  Blocks: :class:`Paragraph`, :class:`BulletList`, :class:`Table`,
:class:`Code`, :class:`Figure`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from certify.engine import registry
from certify.numbers import decimal_text, format_lower_bound, format_upper_bound, format_value


@dataclass(frozen=True)
class Paragraph:
    text: str


@dataclass(frozen=True)
class BulletList:
    items: tuple[str, ...]


@dataclass(frozen=True)
class Table:
    header: tuple[str, ...]
    rows: tuple[tuple[str, ...], ...]


@dataclass(frozen=True)
class Code:
    text: str


@dataclass(frozen=True)
class Figure:
    """A PNG of the report folder (``path`` relative to it) or, when absent, why not."""

    path: str | None
    caption: str
    missing_reason: str = ""


@dataclass(frozen=True)
class Section:
    title: str
    blocks: tuple[Any, ...] = field(default_factory=tuple)


@dataclass(frozen=True)
class Document:
    title: str
    sections: tuple[Section, ...]


#: Theorem 1's assumptions (Section 6, "Step 4"): what the certificate is conditional on.
ASSUMPTIONS = (
    "the actuator is unsaturated on the analysed interval (saturation breaks the homogeneous recursion (augrec));",
    "the plant gain a and the disturbance d are constant on the analysed interval (between switches);",
    "rho_k = a * alpha_hat_k stays in [rho_L, rho_U] at every sample k (an assumption on the learned estimator, not enforced);",
    "the sampled timing of (x1d)-(x2d), with delta x1_k belonging to the interval ending at k, is the one implemented.",
)

#: What the audit does not prove, in the paper's words where it has them.
NOT_PROVED = (
    "That rho_k stays in the interval: empirical coverage supports relevance but does not replace the assumption (Section 6, 'Numerical certificate').",
    "Stability across regime changes: if a or d jumps, w = a x2 + d jumps (jump); arbitrary, infinitely fast changes are not covered.",
    "Stability under actuator saturation: outside the theorem, reported empirically only.",
    "A tight error prediction: the ISS bound (iss) is a sufficient worst-case bound, not an RMSE prediction.",
    "That the network approximates 1/a globally: the certificate tests the implemented unsaturated recursion only (appendix, 'Numerical certificate audit').",
    "That no certificate exists beyond the maximal interval found: the search is for one common quadratic P, which is sufficient and conservative.",
    "Absence of a destabilising switching sequence: the refutation search is bounded; finding none proves nothing.",
    "The observer map: it is the sampled nominal DOB for constant (a, d) and says nothing about the student.",
)


def _verdict(result) -> Section:
    cfg = result.config
    return Section(
        "Verdict",
        (
            Paragraph(f"**{result.verdict.value.upper()}** (exit code {int(result.exit_code)}): {result.reason}."),
            Paragraph(result.deployment + "."),
            Paragraph(f"Audited: {cfg.values_text()}."),
            Paragraph(f"Configuration: {cfg.title} ({cfg.describe()})."),
            Paragraph(
                "A verdict of certified comes only from an exact rational re-verification of a rationalised "
                "Lyapunov matrix P (no solver status, float eigenvalue or tolerance can produce it)."
            ),
            Paragraph(f"Audit time: {result.seconds:.2f} s."),
        ),
    )


def _checklist(result) -> Section:
    rows = tuple(
        (i.id, i.title, i.status.value, "yes" if i.required else "", i.figure or "", i.detail)
        for i in result.items
        if not i.id.startswith("report.")
    )
    return Section("Checklist", (Table(("id", "what it checks", "status", "required", "figure", "detail"), rows),))


def _ranges(result) -> Section | None:
    """Certified, unknown and refuted ranges of rho, from the engine results the audit computed."""
    lo, hi = result.config.rho
    engine = result.engine
    upper = engine.max_upper.rho_hi if engine and engine.max_upper else None
    lower = engine.min_lower.rho_lo if engine and engine.min_lower else None
    pieces = engine.frozen.pieces_float if engine and engine.frozen else None
    threshold = result.figures.refutation if result.figures is not None else None
    ranges = []
    if result.verdict.value == "certified":
        ranges.append(
            f"certified: the configured interval [{decimal_text(lo)}, {decimal_text(hi)}] (exactly verified common quadratic P)."
        )
    if upper is not None:
        ranges.append(
            f"certified: [{decimal_text(lo)}, {format_value(upper, 8)}] for rho_L = {decimal_text(lo)} (maximal exactly verified rho_U*)."
        )
    if lower is not None:
        ranges.append(
            f"certified: [{format_value(lower, 8)}, {decimal_text(hi)}] for rho_U = {decimal_text(hi)} (minimal exactly verified rho_L*)."
        )
    if threshold is not None:
        ranges.append(
            f"refuted by switching: every [{decimal_text(lo)}, rho_U] with rho_U >= {format_upper_bound(threshold.rho_hi, 8)} "
            f"(an endpoint switching product with spectral radius {threshold.witness.spectral_radius:.10g} > 1, proved in ball arithmetic)."
        )
    if pieces is not None:
        stable = " U ".join(f"({a:.6g}, {b:.6g})" for a, b in pieces) or "nowhere"
        ranges.append(
            f"refuted for frozen rho outside {stable}: A_d(rho) is not Schur stable there, so no interval reaching it has any certificate."
        )
    if upper is not None:
        unknown_to = float(threshold.rho_hi) if threshold is not None else (pieces[0][1] if pieces else None)
        if unknown_to is not None:
            ranges.append(
                f"unknown: rho_U in ({format_value(upper, 8)}, {unknown_to:.8g}) for rho_L = {decimal_text(lo)}: "
                "beyond the common quadratic certificate, not refuted by the search."
            )
    return Section("Certified, unknown and refuted ranges of rho", (BulletList(tuple(ranges)),)) if ranges else None


def _certificate(result, cert_doc: dict | None) -> Section:
    if cert_doc is None:
        return Section("Certificate", (Paragraph("No certificate was produced for the configured interval."),))
    lo, hi = result.config.rho
    kind = registry.kind_of(result.certificate)  # the registry's kind of the certificate: its title and schema
    blocks: list[Any] = [
        Paragraph(f"Kind: {kind.file_heading} (`{kind.schema}`, kind `{kind.name}`)."),
        Paragraph(f"SHA-256 ({cert_doc['sha256_covers']}): `{cert_doc['sha256']}`"),
        Paragraph("P (exact rationals, as in `certificate.json`; check it with `certify verify certificate.json`):"),
        Code("\n".join("  ".join(row) for row in cert_doc["P"])),
    ]
    ver = result.verification
    if ver is not None:
        blocks.append(
            BulletList(
                (
                    f"lambda_min(P) >= {format_lower_bound(ver.lambda_min_P_lower, 6)} (rigorous lower bound)",
                    *(
                        f"lambda_min(P - A_d^T P A_d) at rho = {decimal_text(r)} >= {format_lower_bound(m, 6)}"
                        for r, m in zip((lo, hi), ver.endpoint_margin_lower)
                    ),
                )
            )
        )
    prov = cert_doc.get("provenance", {})
    blocks.append(
        Paragraph(
            f"Solver: {prov.get('solver')} (status {prov.get('solver_status')}); libraries: "
            + ", ".join(f"{k} {v}" for k, v in prov.get("libraries", {}).items())
            + "."
        )
    )
    return Section("Certificate", tuple(blocks))


def _reporting(result) -> Section:
    rows = tuple(
        (
            i.id.removeprefix("report."),
            i.title.removeprefix("reporting: "),
            "answered" if i.status.value == "pass" else "MISSING",
            i.detail,
        )
        for i in result.items
        if i.id.startswith("report.")
    )
    return Section(
        "Reporting checklist (paper appendix, 'Recommended reporting checklist')",
        (Table(("item", "what", "status", "answer"), rows),),
    )


#: the file of an audit folder holding the given clip's convex regional certificate
CONVEX_REGION_FILE = "convex_region.json"


def convex_region_certificate(result):
    """The deployed loop's exactly valid ``certify.convex-region/1`` certificate of the given clip, or None."""
    deployed = result.engine.deployed if result.engine is not None else None
    return None if deployed is None else deployed.convex_certificate


def build_document(result, figures: dict[str, tuple[str | None, str, str]], cert_doc: dict | None) -> Document:
    """The report of one audit.

    ``figures`` maps a figure file name to (path or None, caption, reason when missing).
    """
    sections = [_verdict(result), _checklist(result), _ranges(result), _certificate(result, cert_doc)]
    fig_blocks = tuple(Figure(path, caption, reason) for name, (path, caption, reason) in figures.items())
    if fig_blocks:
        sections.append(Section("Figures", fig_blocks))
    sections.append(
        Section(
            "Assumptions of Theorem 1",
            (
                Paragraph(
                    "The certificate proves uniform exponential stability of xi_{k+1} = A_d(rho_k) xi_k (augrec) "
                    "for every sequence rho_k in the interval, under these assumptions:"
                ),
                BulletList(ASSUMPTIONS),
            ),
        )
    )
    sections.append(Section("What is not proved", (BulletList(NOT_PROVED),)))
    deployed = result.engine.deployed if result.engine is not None else None
    if deployed is not None:
        convex = convex_region_certificate(result)
        file_note = (
            ()
            if convex is None
            else (
                Paragraph(
                    f"The convex regional certificate of the given clip is `{CONVEX_REGION_FILE}` "
                    f"(certify.convex-region/1, sha256 {convex.sha256()[:16]}); check it with "
                    f"`certify verify {CONVEX_REGION_FILE}`."
                ),
            )
        )
        sections.append(
            Section(
                "The deployed loop (Theorem 1's three assumptions on the declared domain)",
                (
                    *file_note,
                    Paragraph("Proved (exact arithmetic):"),
                    BulletList(deployed.proved),
                    Paragraph("Not proved:"),
                    BulletList(deployed.not_proved),
                    Paragraph("Evidence only (simulation):"),
                    BulletList(deployed.evidence or ("no falsification run",)),
                ),
            )
        )
    sections.append(_reporting(result))
    # the title names the values actually audited (a --rho override must not hide behind the file's title)
    return Document(
        title=f"certify audit: {result.config.values_text()}", sections=tuple(s for s in sections if s is not None)
    )


__all__ = [
    "CONVEX_REGION_FILE",
    "convex_region_certificate",
    "Document",
    "Section",
    "Paragraph",
    "BulletList",
    "Table",
    "Code",
    "Figure",
    "build_document",
    "ASSUMPTIONS",
    "NOT_PROVED",
]
