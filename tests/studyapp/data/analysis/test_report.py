"""generate_report writes every file; the HTML is self-contained and parses; reproducible."""

from __future__ import annotations

import ast
import base64
import hashlib
from html.parser import HTMLParser
from pathlib import Path

import pandas as pd

from studyapp.data.analysis.compute import TABLE_FILES
from studyapp.data.analysis.provenance import data_hash
from studyapp.data.analysis.report import BOXPLOT_NAME, generate_report
from studyapp.data.analysis.synthetic import SyntheticDesign, make_synthetic_study
from studyapp.data.analysis.tables import PAIRED_TEST_NOTE, TABLE2_COLUMNS

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"
# The paper's Table 2 layout: spanning headings row, then each group's statistics.
TABLE2_HEADINGS = [
    "G1\u00a0–\u00a0G2", "Trait", "Condition", "G1", "G2", "U", "p", "r", "Rank-biserial r", "p\u00a0(Holm)",
    "Paired Wilcoxon signed-rank",
    "Mean", "Median", "SD", "N", "Mean", "Median", "SD", "N", "W", "p", "N", "Rank-biserial r",
    "p\u00a0(Holm)",
]


class _Collector(HTMLParser):
    """Table ids, their header cells, image sources and every URL-bearing attribute."""

    def __init__(self) -> None:
        super().__init__()
        self.tables: dict[str, list[str]] = {}
        self.images: list[str] = []
        self.urls: list[str] = []
        self.ids: set[str] = set()
        self._table: str | None = None
        self._in_th = False
        self.text: list[str] = []

    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        a = dict(attrs)
        if a.get("id"):
            self.ids.add(a["id"])
        if tag == "table" and a.get("id"):
            self._table = a["id"]
            self.tables[self._table] = []
        if tag == "th":
            self._in_th = True
        if tag == "img":
            self.images.append(a.get("src") or "")
        for key in ("src", "href"):
            if a.get(key) and tag != "img":
                self.urls.append(a[key])
        if tag in ("link", "script"):
            self.urls.append(tag)

    def handle_endtag(self, tag: str) -> None:
        if tag == "table":
            self._table = None
        if tag == "th":
            self._in_th = False

    def handle_data(self, data: str) -> None:
        self.text.append(data)
        if self._in_th and self._table:
            self.tables[self._table].append(data.strip())


def test_all_files_written_and_timed(report):
    out, result, calls = report
    names = {p.name for p in result.files}
    expected = {f"{stem}.{ext}" for _, stem in TABLE_FILES for ext in ("csv", "tex")} | {
        "report.html", "report.pdf", BOXPLOT_NAME}
    assert names == expected
    assert all((out / n).stat().st_size > 0 for n in names)
    assert set(result.timings) >= {"tables", "figures", "html", "pdf", "total"}
    fractions = [f for f, _ in calls]
    assert fractions == sorted(fractions) and fractions[0] == 0.0 and fractions[-1] == 1.0


def test_csv_tables_have_the_issue_columns(report):
    out, _, _ = report
    t2 = pd.read_csv(out / "table2_poles.csv")
    assert tuple(t2.columns) == TABLE2_COLUMNS
    assert list(t2.columns[:17]) == [
        "trait", "condition", "g1", "g2", "g1_mean", "g1_median", "g1_sd", "g1_n",
        "g2_mean", "g2_median", "g2_sd", "g2_n", "u", "p", "r", "rank_biserial", "p_holm"]
    t4 = pd.read_csv(out / "table4_anova.csv")
    assert list(t4.columns) == ["pole", "condition", "f", "df_between", "df_within", "p",
                                "eta_sq"]
    t5 = pd.read_csv(out / "table5_cross.csv")
    assert "dependent" in t5.columns and len(t5) == 24


def test_html_is_self_contained_and_has_every_table(report, study):
    out, result, _ = report
    page = (out / "report.html").read_text(encoding="utf-8")
    parser = _Collector()
    parser.feed(page)
    for _, stem in TABLE_FILES:
        assert stem in parser.tables, stem
    assert parser.tables["table2_poles"] == TABLE2_HEADINGS
    for stem, headings in parser.tables.items():  # the CSVs keep the machine names, not the page
        assert not [h for h in headings if "_" in h], stem
    assert parser.urls == []                       # no link, script, href or external src
    assert len(parser.images) == 1 and parser.images[0].startswith("data:image/png;base64,")
    png = base64.b64decode(parser.images[0].split(",", 1)[1])
    assert png == (out / BOXPLOT_NAME).read_bytes() and png.startswith(PNG_MAGIC)
    text = " ".join(parser.text)
    assert result.data_hash in text and data_hash(study) == result.data_hash
    assert "seed" in text and str(study.seed) in text
    assert "pingouin" in text and "scipy" in text
    assert PAIRED_TEST_NOTE in text
    assert {"methods", "provenance", "figure_boxplots", "glossary"} <= parser.ids


def test_every_table_column_is_documented(tables):
    from studyapp.data.analysis.columns import COLUMN_DOCS

    for stem, frame in tables.named():
        missing = [c for c in frame.columns if not COLUMN_DOCS.get(c)]
        assert not missing, (stem, missing)


def test_methods_paragraph_has_the_numbers(report, tables):
    out, _, _ = report
    parser = _Collector()
    parser.feed((out / "report.html").read_text(encoding="utf-8"))
    text = " ".join(parser.text)
    total = tables.sample.set_index("condition").loc["total"]
    assert f"{int(total.participants)} participants" in text
    assert f"completed {int(total.sessions)} sessions" in text
    assert f"{int(total.excluded_sessions)} sessions were excluded" in text
    assert f"leaving {int(total.analysed_sessions)} sessions" in text
    assert "3 failed attention check" in text
    first = tables.table2.iloc[0]
    assert f"U = {first.u:.1f}" in text


def test_pdf_written(report):
    out, _, _ = report
    pdf = (out / "report.pdf").read_bytes()
    assert pdf.startswith(b"%PDF-") and pdf.rstrip().endswith(b"%%EOF")
    # page count and the text on the pages: tests/studyapp/data/analysis/test_print.py


def test_same_data_same_files(tmp_path: Path):
    small = make_synthetic_study(seed=11, design=SyntheticDesign(participants_per_condition=8))
    a = generate_report(small, tmp_path / "a")
    b = generate_report(small, tmp_path / "b")
    assert a.data_hash == b.data_hash
    for name in ("report.html", "report.pdf", BOXPLOT_NAME, "table2_poles.csv"):
        da = hashlib.sha256((tmp_path / "a" / name).read_bytes()).hexdigest()
        db = hashlib.sha256((tmp_path / "b" / name).read_bytes()).hexdigest()
        assert da == db, name


def test_data_hash_ignores_row_order_but_not_values(study):
    from dataclasses import replace

    shuffled = study.scores_wide.sample(frac=1.0, random_state=1)
    assert data_hash(replace(study, scores_wide=shuffled)) == data_hash(study)
    changed = study.scores_wide.copy()
    changed.loc[0, "extraversion"] = 5.0 if changed.loc[0, "extraversion"] != 5.0 else 1.0
    assert data_hash(replace(study, scores_wide=changed)) != data_hash(study)


def test_analysis_package_never_imports_django():
    # The report must run without Django (the lead's selectors feed it DataFrames).
    root = Path(__file__).resolve().parents[4] / "studyapp" / "data" / "analysis"
    files = sorted(root.glob("*.py"))
    assert len(files) > 10, root  # the check must look at the package, wherever it lives
    for path in files:
        tree = ast.parse(path.read_text(encoding="utf-8"))
        for node in ast.walk(tree):
            names = ([a.name for a in node.names] if isinstance(node, ast.Import)
                     else [node.module or ""] if isinstance(node, ast.ImportFrom) else [])
            for name in names:
                top = name.split(".")[0]
                assert top not in {"django", "celery", "channels"}, (path.name, name)
                if top == "studyapp":
                    assert name.startswith("studyapp.data.analysis"), (path.name, name)


def test_report_before_any_data(tmp_path: Path):
    # The dashboard may ask for a report before the first session completes.
    from studyapp.data.analysis import ReportInput
    from studyapp.data.analysis.schema import RESPONSES_LONG_COLUMNS, SCORES_WIDE_COLUMNS

    empty = ReportInput(scores_wide=pd.DataFrame(columns=list(SCORES_WIDE_COLUMNS)),
                        responses_long=pd.DataFrame(columns=list(RESPONSES_LONG_COLUMNS)))
    result = generate_report(empty, tmp_path)
    assert (tmp_path / "report.html").exists() and (tmp_path / "report.pdf").exists()
    assert result.tables.sample["sessions"].tolist() == [0]
    assert tuple(pd.read_csv(tmp_path / "table2_poles.csv").columns) == TABLE2_COLUMNS


def test_counts_agree_with_their_nouns():
    from studyapp.data.analysis.methods import count

    assert count(1, "session") == "1 session" and count(0, "session") == "0 sessions"
    assert count(2, "pilot session") == "2 pilot sessions"
