"""generate_report: ReportInput -> report.html, report.pdf (made from that HTML), every table
as CSV and as LaTeX (``<stem>.tex``), every figure.

The only code here that touches the file system (``generate_report`` and its private
writers); it composes the pure parts (compute, figures, methods) with the renderers and
reports progress so a Celery task can forward it to the dashboard.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

from studyapp.data.analysis.columns import COLUMN_DOCS
from studyapp.data.analysis.compute import ReportTables, compute_tables
from studyapp.data.analysis.csv_cells import neutralise_frame
from studyapp.data.analysis.figures import PRINT_DPI, boxplot_figure, png_bytes
from studyapp.data.analysis.latex import table_latex
from studyapp.data.analysis.methods import methods_paragraph, results_sentences
from studyapp.data.analysis.provenance import data_hash, software_versions
from studyapp.data.analysis.render_html import Section, render_html, sections_for
from studyapp.data.analysis.render_pdf import render_pdf
from studyapp.data.analysis.schema import ReportInput
from studyapp.data.analysis.tables import PAIRED_TEST_NOTE

Progress = Callable[[float, str], None]
HTML_NAME = "report.html"
PDF_NAME = "report.pdf"
BOXPLOT_NAME = "figure_boxplots.png"
BOXPLOT_CAPTION = (
    "Figure 5. Perceived trait (1-5) for the low and high pole of each trait, Not-Speaking vs "
    "Speaking; boxes show quartiles, points are sessions hued by the combination with the "
    "other traits."
)


@dataclass(frozen=True)
class ReportResult:
    """What was written, how long each step took (seconds) and the data's hash."""

    files: list[Path]
    timings: dict[str, float]
    data_hash: str
    tables: ReportTables = field(repr=False)


def glossary(tables: ReportTables) -> dict[str, str]:
    """COLUMN_DOCS for the columns that occur in this report, in first-seen order."""
    seen: dict[str, str] = {}
    for _, frame in tables.named():
        for col in frame.columns:
            seen.setdefault(str(col), COLUMN_DOCS.get(str(col), ""))
    return seen


def _noop(fraction: float, message: str) -> None:
    del fraction, message


class _Stopwatch:
    """Seconds per step of ``generate_report``: the dashboard shows where a slow report spends
    its time, so each step's duration is kept under its name."""

    def __init__(self) -> None:
        self.timings: dict[str, float] = {}
        self._start = self._clock = time.perf_counter()

    def lap(self, name: str) -> None:
        """Record the time since the previous lap (or the start) as step ``name``."""
        now = time.perf_counter()
        self.timings[name] = now - self._clock
        self._clock = now

    def finish(self) -> dict[str, float]:
        """The step timings plus ``total``, the time since the stopwatch was created."""
        self.timings["total"] = time.perf_counter() - self._start
        return self.timings


@dataclass(frozen=True)
class _ReportText:
    """Title, prose, table sections and footer: the content of the page and of the .tex tables."""

    title: str
    methods: str
    results: list[str]
    sections: list[Section]
    footer: dict[str, str]


def _write_csvs(tables: ReportTables, out_dir: Path) -> list[Path]:
    """Every table as ``<stem>.csv`` with LF line ends, so the files hash the same on any OS (text cells
    neutralised for spreadsheets, ``csv_cells``)."""
    files: list[Path] = []
    for stem, frame in tables.named():
        path = out_dir / f"{stem}.csv"
        neutralise_frame(frame).to_csv(path, index=False, lineterminator="\n")
        files.append(path)
    return files


def _report_text(data: ReportInput, tables: ReportTables, digest: str,
                 versions: dict[str, str]) -> _ReportText:
    """Title, prose, table sections and the provenance footer of the report."""
    return _ReportText(
        title=f"PersonaLab report — {data.study}",
        methods=methods_paragraph(tables, versions, include_pilot=data.include_pilot,
                                  min_theme_count=data.min_theme_count, design=data.design,
                                  include_dropouts=data.include_dropouts),
        results=results_sentences(tables) + [PAIRED_TEST_NOTE],
        sections=sections_for(tables, paired_note=PAIRED_TEST_NOTE,
                              min_theme_count=data.min_theme_count),
        footer={
            "study": data.study,
            "data sha256": digest,
            "seed": str(data.seed),
            "pilot data": "included (flagged)" if data.include_pilot else "left out",
            "dropout sessions": "included (flagged)" if data.include_dropouts else "left out",
            "software": ", ".join(f"{k} {v}" for k, v in versions.items()),
        },
    )


def _write_tex(sections: list[Section], out_dir: Path) -> list[Path]:
    """Every table section as ``<stem>.tex`` (booktabs), named like its CSV."""
    files: list[Path] = []
    for section in sections:
        path = out_dir / f"{section.id}.tex"
        path.write_text(table_latex(section), encoding="utf-8")
        files.append(path)
    return files


def _page(text: _ReportText, png: bytes, tables: ReportTables) -> str:
    """The report page, self-contained (the figure inline as PNG bytes): report.html, and the
    source of report.pdf."""
    return render_html(title=text.title, methods=text.methods, results=text.results,
                       sections=text.sections,
                       figures={"figure_boxplots": (BOXPLOT_CAPTION, png)},
                       footer=text.footer, glossary=glossary(tables))


def generate_report(
    data: ReportInput, out_dir: Path, *, progress: Progress | None = None
) -> ReportResult:
    """Compute every table and figure of the report and write them into ``out_dir``."""
    report = progress or _noop
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    watch = _Stopwatch()

    report(0.0, "computing tables")
    tables = compute_tables(data)
    digest = data_hash(data)
    versions = software_versions()
    watch.lap("tables")

    report(0.35, "writing tables")
    files = _write_csvs(tables, out_dir)
    watch.lap("csv")

    report(0.45, "drawing figures")
    fig = boxplot_figure(tables.sessions, seed=data.seed)
    png = png_bytes(fig, dpi=PRINT_DPI)
    (out_dir / BOXPLOT_NAME).write_bytes(png)
    files.append(out_dir / BOXPLOT_NAME)
    watch.lap("figures")

    report(0.6, "writing report.html")
    text = _report_text(data, tables, digest, versions)
    files.extend(_write_tex(text.sections, out_dir))
    page = _page(text, png, tables)
    (out_dir / HTML_NAME).write_text(page, encoding="utf-8")
    files.append(out_dir / HTML_NAME)
    watch.lap("html")

    report(0.75, "writing report.pdf")
    render_pdf(out_dir / PDF_NAME, page)
    files.append(out_dir / PDF_NAME)
    watch.lap("pdf")

    timings = watch.finish()
    report(1.0, "done")
    return ReportResult(files=files, timings=timings, data_hash=digest, tables=tables)
