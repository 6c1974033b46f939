"""Each report table as a LaTeX ``table`` with booktabs rules, to paste into a manuscript.

Same printed form as the HTML and PDF (``display``): human headings, spanning headings
with ``\\cmidrule``, APA numbers. Everything that comes from data or prose is escaped, and
the Unicode the report uses (α, η², −, –) is spelled as LaTeX so plain pdflatex compiles it.
Needs ``\\usepackage{booktabs}`` and, for wide tables (scaled to the line width),
``\\usepackage{graphicx}``.
"""

from __future__ import annotations

import re

from studyapp.data.analysis.display import DisplayTable, display_table
from studyapp.data.analysis.render_html import Section

_SPECIALS = {
    "\\": r"\textbackslash{}", "&": r"\&", "%": r"\%", "$": r"\$", "#": r"\#", "_": r"\_",
    "{": r"\{", "}": r"\}", "~": r"\textasciitilde{}", "^": r"\textasciicircum{}",
    "<": r"$<$", ">": r"$>$", "|": r"\textbar{}",
    "α": r"$\alpha$", "η": r"$\eta$", "²": r"$^2$", "−": r"$-$", "–": "--", "—": "---",
    "≥": r"$\geq$", "≤": r"$\leq$", "×": r"$\times$", "√": r"$\surd$", "’": "'",
    "“": "``", "”": "''", "\u00a0": "~",
}
_SPECIAL_RE = re.compile("|".join(re.escape(k) for k in _SPECIALS))
_TITLE_NUMBER = re.compile(r"^Table \d+\s*[—–-]\s*")
SCALE_ABOVE = 8  # columns: wider tables are scaled to \linewidth


def escape(text: str) -> str:
    """``text`` as LaTeX source that prints it verbatim (specials and the report's Unicode)."""
    return _SPECIAL_RE.sub(lambda m: _SPECIALS[m.group(0)], text)


def _row(cells: list[str]) -> str:
    return " & ".join(cells) + r" \\"


def _head(table: DisplayTable) -> list[str]:
    """Spanning headings with a \\cmidrule under each, then the column headings."""
    lines: list[str] = []
    if table.grouped:
        top, rules, start = [], [], 1
        for group, span in table.spans():
            if group:
                top.append(rf"\multicolumn{{{span}}}{{c}}{{{escape(group)}}}")
                rules.append(rf"\cmidrule(lr){{{start}-{start + span - 1}}}")
            else:
                top.extend([""] * span)
            start += span
        lines += [_row(top), " ".join(rules)]
    lines.append(_row([escape(c.heading) for c in table.columns]))
    return lines


def _caption(section: Section) -> str:
    """The report title without its "Table N —" (LaTeX numbers tables itself), then the caption."""
    title = _TITLE_NUMBER.sub("", section.title)
    title = title[:1].upper() + title[1:]
    return escape(f"{title}. {section.caption}".strip())


def table_latex(section: Section) -> str:
    """The whole ``table`` float: caption above, label ``tab:<csv stem>``, booktabs rules."""
    table = display_table(section.frame)
    spec = "".join("r" if c.numeric else "l" for c in table.columns) or "l"
    body = [_row([escape(v) for v in row]) for row in table.rows] or [
        rf"\multicolumn{{{max(len(table.columns), 1)}}}{{l}}{{No rows (not enough data).}} \\"]
    tabular = [rf"\begin{{tabular}}{{{spec}}}", r"\toprule", *_head(table), r"\midrule",
               *body, r"\bottomrule", r"\end{tabular}"]
    if len(table.columns) > SCALE_ABOVE:
        tabular = [r"\resizebox{\linewidth}{!}{%", *tabular[:-1], r"\end{tabular}%", "}"]
    return "\n".join([
        f"% {section.id}.tex, written by PersonaLab's report; needs \\usepackage{{booktabs}}"
        + (" and \\usepackage{graphicx}" if len(table.columns) > SCALE_ABOVE else ""),
        r"\begin{table}[htbp]", r"\centering", rf"\caption{{{_caption(section)}}}",
        rf"\label{{tab:{section.id}}}", r"\small", *tabular, r"\end{table}", "",
    ])
