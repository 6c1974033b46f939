"""report.pdf with matplotlib's PdfPages: no LaTeX, no browser, no system libraries.

Same content as the HTML (methods, tables, figure, provenance), laid out on landscape A4
pages; tables are set as monospaced text, and the PDF uses the standard 14 PDF fonts
(Helvetica, Courier) instead of embedding TrueType glyphs — together this takes the PDF
from seconds to a few hundred milliseconds. Text is therefore mapped to Latin-1. The
creation date is omitted so identical data give an identical file.
"""

from __future__ import annotations

import logging
import math
import textwrap
from collections.abc import Mapping
from pathlib import Path

import matplotlib
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.backends.backend_pdf import PdfPages
from matplotlib.figure import Figure

from studyapp.data.analysis.render_html import Section, fmt_p_cell, is_p_column

PAGE = (11.69, 8.27)
ROWS_PER_PAGE = 26
PDF_RC = {
    "pdf.use14corefonts": True,
    "font.family": "sans-serif",
    "font.sans-serif": ["Helvetica"],
    "font.monospace": ["Courier"],
}
_ASCII = str.maketrans({"–": "-", "—": "-", "α": "alpha", "√": "sqrt", "η": "eta",
                        "≥": ">=", "≤": "<=", "×": "x", "’": "'", "“": '"', "”": '"'})


def latin1(text: str) -> str:
    """Text the PDF core fonts can show: common symbols spelled out, the rest replaced."""
    return text.translate(_ASCII).encode("latin-1", "replace").decode("latin-1")


def _cell(x: float) -> str:
    return "" if math.isnan(x) else f"{x:.3f}"


def _footer(fig: Figure, footer: Mapping[str, str], page: int) -> None:
    text = " · ".join(f"{k}: {v}" for k, v in footer.items() if k != "software")
    fig.text(0.02, 0.015, latin1(textwrap.shorten(text, 230)), fontsize=5.5, color="#555")
    fig.text(0.98, 0.015, str(page), fontsize=7, ha="right", color="#555")


def _text_page(title: str, paragraphs: list[str]) -> Figure:
    fig = Figure(figsize=PAGE)
    FigureCanvasAgg(fig)
    fig.text(0.05, 0.93, latin1(title), fontsize=16, weight="bold")
    lines: list[str] = []
    for para in paragraphs:
        lines.extend(textwrap.wrap(latin1(para), 150) or [""])
        lines.append("")
    fig.text(0.05, 0.88, "\n".join(lines), fontsize=8, va="top")
    return fig


def _table_pages(section: Section) -> list[Figure]:
    frame = section.frame
    chunks = [frame.iloc[i:i + ROWS_PER_PAGE] for i in range(0, max(len(frame), 1),
                                                              ROWS_PER_PAGE)]
    pages = []
    for k, chunk in enumerate(chunks):
        fig = Figure(figsize=PAGE)
        FigureCanvasAgg(fig)
        suffix = f" ({k + 1}/{len(chunks)})" if len(chunks) > 1 else ""
        fig.text(0.03, 0.95, latin1(section.title + suffix), fontsize=12, weight="bold")
        caption = textwrap.wrap(latin1(section.caption), 190) if k == 0 else ["(continued)"]
        fig.text(0.03, 0.915, "\n".join(caption), fontsize=6.5, va="top", color="#444")
        top = min(0.86, 0.9 - 0.0135 * len(caption))  # a long caption (the manipulation check's) pushes the table down
        if chunk.empty:
            fig.text(0.03, top, "No rows (not enough data).", va="top")
        else:
            text = chunk.to_string(index=False, na_rep="", float_format=_cell,
                                   formatters={c: fmt_p_cell for c in chunk.columns
                                               if is_p_column(str(c))})
            width = max(len(line) for line in text.splitlines())
            size = min(8.0, 0.93 * PAGE[0] * 72 / (0.62 * width))  # Courier: 0.6 em
            fig.text(0.03, top, latin1(text), fontsize=size, va="top", family="monospace")
        pages.append(fig)
    return pages


def render_pdf(
    path: Path,
    *,
    title: str,
    methods: str,
    results: list[str],
    sections: list[Section],
    figures: Mapping[str, Figure],
    footer: Mapping[str, str],
) -> None:
    """Write the PDF: text page, one or more pages per table, one page per figure."""
    meta = {"Title": title, "Creator": "PersonaLab studyapp.data.analysis", "CreationDate": None}
    font_log = logging.getLogger("matplotlib.font_manager")
    level = font_log.level
    font_log.setLevel(logging.ERROR)  # the core AFM fonts are "medium", not "normal": noise
    try:
        _write(path, meta, title, methods, results, sections, figures, footer)
    finally:
        font_log.setLevel(level)


def _write(path: Path, meta: dict[str, str | None], title: str, methods: str,
           results: list[str], sections: list[Section], figures: Mapping[str, Figure],
           footer: Mapping[str, str]) -> None:
    with matplotlib.rc_context(PDF_RC), PdfPages(path, metadata=meta) as pdf:
        pages = [_text_page(title, ["Methods", methods, "Results at a glance", *results,
                                    "Provenance", *(f"{k}: {v}" for k, v in footer.items())])]
        for section in sections:
            pages.extend(_table_pages(section))
        pages.extend(figures.values())
        for number, fig in enumerate(pages, start=1):
            _footer(fig, footer, number)
            pdf.savefig(fig)

