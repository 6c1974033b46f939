"""report.html: one self-contained file (inline CSS, figures as base64 PNG, no URLs).

A reviewer may open it offline years later, so nothing is fetched: no fonts, scripts or
stylesheets from elsewhere. The same page is the source of report.pdf (``render_pdf``):
its stylesheet (report.css) carries the print rules, so the two can never differ.
"""

from __future__ import annotations

import base64
import html
from collections.abc import Mapping
from dataclasses import dataclass
from functools import cache
from pathlib import Path

import pandas as pd

from studyapp.data.analysis.columns import heading
from studyapp.data.analysis.compute import ReportTables
from studyapp.data.analysis.display import DisplayTable, display_table

CSS_PATH = Path(__file__).with_name("report.css")


@cache
def css() -> str:
    """The report's stylesheet (screen and print)."""
    return CSS_PATH.read_text(encoding="utf-8")


@dataclass(frozen=True)
class Section:
    """One table of the report: anchor id (= CSV stem), title, caption and the frame itself."""

    id: str
    title: str
    caption: str
    frame: pd.DataFrame


def _cls(numeric: bool) -> str:
    return "" if numeric else ' class="text"'


def _head(table: DisplayTable) -> str:
    """Header rows: spanning headings over their columns (rowspan 2 for the others)."""
    if not table.grouped:
        cells = "".join(f'<th scope="col"{_cls(c.numeric)}>{html.escape(c.heading)}</th>'
                        for c in table.columns)
        return f"<thead><tr>{cells}</tr></thead>"
    top: list[str] = []
    sub: list[str] = []
    i = 0
    for group, span in table.spans():
        cols = table.columns[i:i + span]
        i += span
        if group:
            top.append(f'<th scope="colgroup" colspan="{span}" class="group">'
                       f"{html.escape(group)}</th>")
            sub.extend(f'<th scope="col">{html.escape(c.heading)}</th>' for c in cols)
        else:
            top.extend(f'<th scope="col" rowspan="2"{_cls(c.numeric)}>{html.escape(c.heading)}'
                       "</th>" for c in cols)
    return f"<thead><tr>{''.join(top)}</tr><tr>{''.join(sub)}</tr></thead>"


def table_html(section: Section) -> str:
    """A section: heading, then the table with its caption above it (APA), human headings
    and APA numbers; wide tables are marked for a landscape page in the PDF."""
    table = display_table(section.frame)
    caption = f"<caption>{html.escape(section.caption)}</caption>"
    if section.frame.empty:
        body = f'<p class="note">{html.escape(section.caption)}</p><p class="note">No rows (not enough data).</p>'
    else:
        rows = "".join(
            "<tr>" + "".join(f"<td{_cls(c.numeric)}>{html.escape(v)}</td>"
                             for c, v in zip(table.columns, row, strict=True)) + "</tr>"
            for row in table.rows)
        body = (f'<div class="scroll"><table class="t" id="{section.id}">{caption}'
                f"{_head(table)}<tbody>{rows}</tbody></table></div>")
    wide = " wide" if table.wide else ""
    return (f'<section class="table{wide}" id="sec-{section.id}">'
            f"<h2>{html.escape(section.title)}</h2>{body}</section>")


def _figure_html(fig_id: str, caption: str, png: bytes) -> str:
    data = base64.b64encode(png).decode("ascii")
    return (f'<section class="figure wide" id="sec-{fig_id}"><h2>{html.escape(caption.split(".")[0])}'
            f'</h2><figure><img id="{fig_id}" alt="{html.escape(caption)}" '
            f'src="data:image/png;base64,{data}"><figcaption>{html.escape(caption)}'
            "</figcaption></figure></section>")


def _glossary_html(glossary: Mapping[str, str]) -> str:
    """Printed heading, CSV column name and meaning of every column in the report."""
    items = "".join(f"<dt>{html.escape(heading(k))} (<code>{html.escape(k)}</code>)</dt>"
                    f"<dd>{html.escape(v)}</dd>" for k, v in glossary.items())
    return (f'<section id="sec-glossary"><h2>Columns</h2><details id="glossary">'
            f"<summary>What each column means (CSV column names in brackets)</summary>"
            f"<dl>{items}</dl></details></section>")


def render_html(
    *,
    title: str,
    methods: str,
    results: list[str],
    sections: list[Section],
    figures: Mapping[str, tuple[str, bytes]],
    footer: Mapping[str, str],
    glossary: Mapping[str, str] | None = None,
) -> str:
    """The whole page; ``figures`` maps id -> (caption, PNG bytes)."""
    parts = [
        "<!DOCTYPE html>", '<html lang="en"><head><meta charset="utf-8">',
        '<meta name="viewport" content="width=device-width, initial-scale=1">',
        f"<title>{html.escape(title)}</title><style>{css()}</style></head><body>",
        f"<h1>{html.escape(title)}</h1>",
        '<section id="sec-methods"><h2>Methods</h2>',
        f'<p id="methods">{html.escape(methods)}</p></section>',
        '<section id="sec-results"><h2>Results at a glance</h2><ul>',
        *(f"<li>{html.escape(s)}</li>" for s in results),
        "</ul></section>",
        *(table_html(s) for s in sections),
        *(_figure_html(fig_id, caption, png) for fig_id, (caption, png) in figures.items()),
    ]
    if glossary:
        parts.append(_glossary_html(glossary))
    rows = "".join(
        f"<tr><th>{html.escape(k)}</th><td><code>{html.escape(v)}</code></td></tr>"
        for k, v in footer.items()
    )
    parts.append(f'<footer id="provenance"><h2>Provenance</h2><table>{rows}</table></footer>')
    parts.append("</body></html>")
    return "\n".join(parts)


def sections_for(tables: ReportTables, *, paired_note: str, min_theme_count: int) -> list[Section]:
    """The report's table sections with their captions, in report order."""
    return [
        Section("sample", "Sample",
                "Participants and sessions per condition; exclusions by reason (a session may "
                "have more than one reason).", tables.sample),
        Section("reliability", "Reliability",
                "Cronbach's alpha (Feldt 95% CI) per scale; for two-item scales the inter-item "
                "Pearson r and the Spearman-Brown coefficient 2r/(1+r).", tables.reliability),
        Section("table2_poles", "Table 2 — low vs high pole on the perceived trait",
                "Mann-Whitney U (two-sided), U of G1; r = |Z|/sqrt(N); rank-biserial > 0 means "
                "G2 rated higher; Holm over the table. Paired Wilcoxon signed-rank beside each "
                "row (W = sum of positive ranks of G2 - G1). " + paired_note, tables.table2),
        Section("table3_conditions", "Table 3 — Not-Speaking vs Speaking for each pole",
                "Mann-Whitney U between conditions (independent groups), Holm over the table.",
                tables.table3),
        Section("table4_anova", "Table 4 — combination with the other traits",
                "One-way ANOVA of each pole's perceived trait across its combinations with the "
                "other traits, per condition; eta squared.", tables.table4),
        Section("table5_cross", "Table 5 — poles vs the other BFI traits",
                "As Table 2, with the perception of the other BFI traits (including Openness "
                "and Emotional Stability) as dependent variable; Holm over the table.",
                tables.table5),
        Section("table6_themes", "Table 6 — themes of the open answers",
                f"Codes counted once per answer, per pole and condition; each code cancelled "
                f"one for one against its opposite (n_net); themes with n_net >= "
                f"{min_theme_count}.", tables.table6),
    ]
