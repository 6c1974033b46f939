"""report.html: one self-contained file (inline CSS, figures as base64 PNG, no URLs).

A reviewer may open it offline years later, so nothing is fetched: no fonts, scripts or
stylesheets from elsewhere.
"""

from __future__ import annotations

import base64
import html
from collections.abc import Mapping
from dataclasses import dataclass

import pandas as pd

from studyapp.data.analysis import manipulation_text
from studyapp.data.analysis.compute import ReportTables

CSS = """
body{font-family:system-ui,-apple-system,"Segoe UI",Helvetica,Arial,sans-serif;margin:2em auto;
max-width:1200px;padding:0 1em;color:#222;line-height:1.45}
h1{font-size:1.6em;margin-bottom:.2em}h2{font-size:1.2em;margin-top:2em;border-bottom:1px solid #ccc}
p.note{color:#555;font-size:.92em}
table.t{border-collapse:collapse;font-size:.82em;margin:.6em 0;display:block;overflow-x:auto}
table.t th,table.t td{border:1px solid #ddd;padding:3px 6px;text-align:right;white-space:nowrap}
table.t th{background:#f2f2f2}table.t td:first-child,table.t th:first-child{text-align:left}
table.t tr:nth-child(even){background:#fafafa}
img{max-width:100%;height:auto}
footer{margin-top:3em;border-top:1px solid #ccc;font-size:.82em;color:#555}
code{font-size:.95em}dl{font-size:.88em}dt{font-weight:600;margin-top:.4em}dd{margin-left:1.5em}
"""


@dataclass(frozen=True)
class Section:
    """One table of the report: anchor id, title, caption and the frame itself."""

    id: str
    title: str
    caption: str
    frame: pd.DataFrame


def _fmt(x: float) -> str:
    return f"{x:.3f}"


def fmt_p_cell(x: float) -> str:
    """p values below .001 as "<.001" (a printed 0.000 reads as an impossible p = 0)."""
    if x != x:  # NaN
        return ""
    return "<.001" if x < 0.001 else f"{x:.3f}"


def is_p_column(column: str) -> bool:
    return column in ("p", "p_holm") or column.startswith("wilcoxon_p")


def table_html(section: Section) -> str:
    """A section with heading, caption and the table (numbers to 3 decimals)."""
    body = (
        section.frame.to_html(index=False, na_rep="", float_format=_fmt, border=0,
                              classes="t", table_id=section.id,
                              formatters={c: fmt_p_cell for c in section.frame.columns
                                          if is_p_column(str(c))})
        if not section.frame.empty else '<p class="note">No rows (not enough data).</p>'
    )
    return (f'<section id="sec-{section.id}"><h2>{html.escape(section.title)}</h2>'
            f'<p class="note">{html.escape(section.caption)}</p>{body}</section>')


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
        f"<title>{html.escape(title)}</title><style>{CSS}</style></head><body>",
        f"<h1>{html.escape(title)}</h1>",
        '<section id="sec-methods"><h2>Methods</h2>',
        f'<p id="methods">{html.escape(methods)}</p></section>',
        '<section id="sec-results"><h2>Results at a glance</h2><ul>',
        *(f"<li>{html.escape(s)}</li>" for s in results),
        "</ul></section>",
        *(table_html(s) for s in sections),
    ]
    for fig_id, (caption, png) in figures.items():
        data = base64.b64encode(png).decode("ascii")
        parts.append(
            f'<section id="sec-{fig_id}"><h2>{html.escape(caption.split(".")[0])}</h2>'
            f'<figure><img id="{fig_id}" alt="{html.escape(caption)}" '
            f'src="data:image/png;base64,{data}"><figcaption class="note">'
            f"{html.escape(caption)}</figcaption></figure></section>"
        )
    if glossary:
        items = "".join(f"<dt><code>{html.escape(k)}</code></dt><dd>{html.escape(v)}</dd>"
                        for k, v in glossary.items())
        parts.append(f'<section id="sec-glossary"><h2>Columns</h2><details id="glossary">'
                     f"<summary>What each column means</summary><dl>{items}</dl></details>"
                     "</section>")
    rows = "".join(
        f"<tr><th>{html.escape(k)}</th><td><code>{html.escape(v)}</code></td></tr>"
        for k, v in footer.items()
    )
    parts.append(f'<footer id="provenance"><table class="t">{rows}</table></footer>')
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
        Section("manipulation_check", manipulation_text.TITLE, manipulation_text.caption(tables.manipulation),
                tables.manipulation),
    ]
