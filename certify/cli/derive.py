"""``certify derive``: print the sympy derivations of the paper's identities.

Each derivation is shown with its assumptions, its steps, the derived result
and the check against the paper's printed form (``simplify(derived - printed)
== 0``), as plain text, Markdown (``--markdown``) or a LaTeX document
(``--latex``).  Exit 0 when every selected derivation matches the paper,
1 when any does not, 2 for an unknown label.
"""

from __future__ import annotations

import sys

from certify.errors import ExitCode, ParameterError

NAME = "derive"
HELP = "print the symbolic derivations and check each against the paper's printed form"
DESCRIPTION = (
    "Print every derivation (or the LABELs given: the paper's equation labels, e.g. Ad factor iss) with its "
    "assumptions, steps, derived result and the check simplify(derived - paper) == 0. "
    "Exit 0 if all hold, 1 if any fails."
)


def add_arguments(parser) -> None:
    fmt = parser.add_mutually_exclusive_group()
    fmt.add_argument("--markdown", action="store_true", help="Markdown with $$-delimited LaTeX math")
    fmt.add_argument("--latex", action="store_true", help="a complete LaTeX document (amsmath)")
    parser.add_argument(
        "labels", nargs="*", metavar="LABEL", help="equation labels to print (default: all, in the paper's order)"
    )


def known_labels() -> list[str]:
    """Every registered label in the paper's order (each module's ``ORDER``, then registration order),
    read from the registry without running a derivation (building all of them takes seconds of sympy)."""
    import sys

    import certify.derivations as derivations

    derivations._load()
    registry = derivations.registry()
    return sorted(registry, key=lambda label: getattr(sys.modules[registry[label].__wrapped__.__module__], "ORDER", 50))


def select(labels: list[str]):
    """The registered derivations named by ``labels`` (all when empty; else in the order given, once each).

    Labels are checked before any derivation is built, so an unknown label is refused at once.
    """
    from certify.derivations import all_derivations, get

    if not labels:
        return all_derivations()
    known = known_labels()
    unknown = [label for label in labels if label not in known]
    if unknown:
        raise ParameterError(f"LABEL: no derivation labelled {unknown[0]!r:.60}; known: {', '.join(known)}")
    return [get(label) for label in dict.fromkeys(labels)]


def _relation_word(d) -> str:
    return "bound" if d.relation == "<=" else "identity"


def _indented(label: str, text: str, indent: int) -> list[str]:
    """``label`` then ``text`` (possibly several lines from the pretty printer) aligned under its first line."""
    first, *rest = text.splitlines() or [""]
    pad = " " * (indent + len(label))
    return [" " * indent + label + first] + [pad + line for line in rest]


def _relation_text(relation, lhs, rhs) -> str:
    from certify.cli.unicode_math import plain

    try:
        return plain(relation(lhs, rhs, evaluate=False))
    except (TypeError, ValueError):  # sides sympy will not relate (matrices): draw them apart
        return f"{plain(lhs)} {'≤' if relation.__name__ == 'LessThan' else '='} {plain(rhs)}"


def render_text(d, holds: bool) -> str:
    """One derivation as unicode text (sympy's pretty printer; LaTeX only under ``--latex``)."""
    import sympy as sp

    from certify.cli.unicode_math import display_name as prose
    from certify.cli.unicode_math import plain

    lines = [f"({d.label}) {prose(d.title)}", "  assumptions:"]
    lines += [f"    - {prose(a)}" for a in d.assumptions]
    lines.append("  steps:")
    for i, step in enumerate(d.steps, 1):
        lines.append(f"    {i}. {prose(step.text)}")
        lines += _indented("", _COLLAPSED if step.collapsed() else plain(step.expr), 7)
    relation = sp.Le if d.relation == "<=" else sp.Eq
    lines += _indented("derived: ", _relation_text(relation, d.lhs, d.result), 2)
    lines += _indented("paper:   ", _relation_text(relation, d.lhs, d.paper), 2)
    verdict = "HOLDS" if holds else "FAILS"
    lines += _indented("check:   ", f"simplify(derived - paper) = {plain(d.difference())}  -> {verdict}", 2)
    lines += [f"  note: {prose(n)}" for n in d.notes]
    return "\n".join(lines)


_COLLAPSED = (
    "(display error: this step's equation evaluated to a bare True/False; build it with sp.Eq(..., evaluate=False))"
)


def _latex(expr) -> str:
    import sympy as sp

    if isinstance(expr, sp.logic.boolalg.BooleanAtom):
        return r"\text{" + _COLLAPSED + "}"
    return sp.latex(expr)


def _relation_latex(d) -> str:
    return r"\le" if d.relation == "<=" else "="


def render_markdown(d, holds: bool) -> str:
    rel = _relation_latex(d)
    out = [f"## ({d.label}) {d.title}", "", "**Assumptions**", ""]
    out += [f"- {a}" for a in d.assumptions]
    out += ["", "**Steps**", ""]
    for i, step in enumerate(d.steps, 1):
        out += [f"{i}. {step.text}", "", f"   $$ {_latex(step.expr)} $$", ""]
    out += [
        f"**Derived {_relation_word(d)}**",
        "",
        f"$$ {_latex(d.lhs)} {rel} {_latex(d.result)} $$",
        "",
        f"**Paper ({d.label})**",
        "",
        f"$$ {_latex(d.lhs)} {rel} {_latex(d.paper)} $$",
        "",
        f"**Check**: $\\operatorname{{simplify}}(\\text{{derived}} - \\text{{paper}}) = {_latex(d.difference())}$ "
        f"— {'holds' if holds else '**FAILS**'}",
    ]
    if d.notes:
        out += [""] + [f"*Note:* {n}" for n in d.notes]
    return "\n".join(out) + "\n"


def _tex_text(text: str) -> str:
    for a, b in (
        ("\\", r"\textbackslash{}"),
        ("_", r"\_"),
        ("^", r"\^{}"),
        ("&", r"\&"),
        ("%", r"\%"),
        ("#", r"\#"),
        ("{", r"\{"),
        ("}", r"\}"),
    ):
        text = text.replace(a, b) if a != "\\" else text.replace(a, "\x00")
    return text.replace("\x00", r"\textbackslash{}")


def render_latex(d, holds: bool) -> str:
    rel = _relation_latex(d)
    out = [f"\\section*{{({_tex_text(d.label)}) {_tex_text(d.title)}}}", "\\paragraph{Assumptions}", "\\begin{itemize}"]
    out += [f"  \\item {_tex_text(a)}" for a in d.assumptions]
    out += ["\\end{itemize}", "\\paragraph{Steps}", "\\begin{enumerate}"]
    for step in d.steps:
        out += [f"  \\item {_tex_text(step.text)}", f"  \\[ {_latex(step.expr)} \\]"]
    out += [
        "\\end{enumerate}",
        f"\\paragraph{{Derived}} \\[ {_latex(d.lhs)} {rel} {_latex(d.result)} \\]",
        f"\\paragraph{{Paper}} \\[ {_latex(d.lhs)} {rel} {_latex(d.paper)} \\]",
        f"\\paragraph{{Check}} $\\operatorname{{simplify}}(\\mathrm{{derived}} - \\mathrm{{paper}}) = {_latex(d.difference())}$: "
        f"{'holds' if holds else 'FAILS'}.",
    ]
    out += [f"\\par\\emph{{Note:}} {_tex_text(n)}" for n in d.notes]
    return "\n".join(out) + "\n"


def render(derivations, fmt: str = "text") -> tuple[str, list[str]]:
    """Render ``derivations`` in ``fmt`` ('text', 'markdown', 'latex'); return (document, failing labels)."""
    renderer = {"text": render_text, "markdown": render_markdown, "latex": render_latex}[fmt]
    parts, failing = [], []
    for d in derivations:
        holds = d.holds()
        if not holds:
            failing.append(d.label)
        parts.append(renderer(d, holds))
    summary = f"{len(derivations)} derivations, {len(derivations) - len(failing)} match the paper" + (
        f"; FAILING: {', '.join(failing)}" if failing else ""
    )
    if fmt == "markdown":
        doc = "# Derivations of certify\n\n" + "\n".join(parts) + f"\n---\n\n{summary}\n"
    elif fmt == "latex":
        doc = (
            "\\documentclass{article}\n\\usepackage{amsmath,amssymb}\n\\allowdisplaybreaks\n\\begin{document}\n"
            + "\n".join(parts)
            + f"\n\\paragraph{{Summary}} {_tex_text(summary)}.\n\\end{{document}}\n"
        )
    else:
        doc = "\n\n".join(parts) + f"\n\n{summary}\n"
    return doc, failing


def run(args) -> int:
    fmt = "markdown" if args.markdown else "latex" if args.latex else "text"
    doc, failing = render(select(list(args.labels)), fmt)
    sys.stdout.write(doc)
    if failing:
        print(
            f"certify derive: {len(failing)} derivation(s) do not match the paper: {', '.join(failing)}",
            file=sys.stderr,
        )
        return int(ExitCode.REFUTED)
    return int(ExitCode.CERTIFIED)
