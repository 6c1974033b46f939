"""report.pdf is the report's HTML printed: human headings, APA numbers, captions above their
tables, print-resolution figures; page images go to test-artifacts/report/ for a person to look at."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest
from PIL import Image

from studyapp.data.analysis.compute import TABLE_FILES
from studyapp.data.analysis.render_pdf import PdfUnavailable
from studyapp.data.analysis.report import generate_report
from studyapp.data.analysis.synthetic import SyntheticDesign, make_synthetic_study
from tests.studyapp.data.analysis.print_helpers import (
    page_count,
    pdf_pages,
    squash,
    table2_row_text,
    tool,
)

ROOT = Path(__file__).resolve().parents[4]
ARTIFACTS = ROOT / "test-artifacts" / "report"
TABLE2_TITLE = "Table 2 — low vs high pole on the perceived trait"
WORD = re.compile(r'<word xMin="([\d.]+)" yMin="([\d.]+)" xMax="([\d.]+)" yMax="([\d.]+)">'
                  r"([^<]*)</word>")


def _page_of(pages: list[str], title: str) -> int:
    """1-based number of the page that shows ``title``."""
    found = [i for i, text in enumerate(pages, start=1) if title in text]
    assert found, f"{title!r} on no page"
    return found[0]


def test_table2_page_has_human_headings_and_apa_values(report):
    out, _, _ = report
    pages = pdf_pages(out / "report.pdf")
    text = pages[_page_of(pages, TABLE2_TITLE) - 1]
    flat = squash(text)
    assert "MeanMedianSDNMeanMedianSDN" in flat
    assert re.search(r"^\s*G1\s+G2\s+Paired Wilcoxon signed-rank\s*$", text, re.M)  # spanning row
    assert re.search(r"\bTrait\s+Condition\s+Mean\s+Median\s+SD\s+N\s+Mean\b", text, re.M)
    assert text.count("(Holm)") >= 2
    for _, row in pd.read_csv(out / "table2_poles.csv").iterrows():
        assert table2_row_text(row) in flat, (table2_row_text(row), text)
    assert "< .001" in text or "<.001" in flat


def test_table_pages_print_no_machine_names_and_page_count_is_sane(report):
    out, _, _ = report
    pages = pdf_pages(out / "report.pdf")
    assert 9 <= page_count(out / "report.pdf") == len(pages) <= 20
    table_pages = [p for p in pages if re.search(r"^\s*Table \d —", p, re.M)]
    assert len(table_pages) == 5  # Tables 2-6
    for text in table_pages:
        assert not re.search(r"\b(g[12]_\w+|p_holm|rank_biserial|wilcoxon_\w+)\b", text), text
    assert all(re.search(r"Page \d+ of \d+", p) for p in pages)  # page numbers in the footer
    size = subprocess.run([tool("pdfinfo"), "-f", "1", "-l", str(len(pages)), str(out / "report.pdf")],
                          capture_output=True, text=True, check=True).stdout
    n = _page_of(pages, TABLE2_TITLE)
    assert re.search(rf"Page\s+{n} size:\s+841.\d+ x 595.\d+", size), size  # landscape A4
    assert re.search(r"Page\s+1 size:\s+595.\d+ x 841.\d+", size), size  # portrait A4


def _words(pdf: Path, page: int) -> list[tuple[float, float, float, float, str]]:
    """Every word of one page with its box (x0, y0, x1, y1; y grows downwards), in reading order."""
    xml = subprocess.run([tool("pdftotext"), "-bbox-layout", "-f", str(page), "-l", str(page),
                          str(pdf), "-"], capture_output=True, text=True, check=True).stdout
    return [(float(a), float(b), float(c), float(d), w) for a, b, c, d, w in WORD.findall(xml)]


def _overlap(a: tuple[float, ...], b: tuple[float, ...]) -> bool:
    return a[0] < b[2] and b[0] < a[2] and a[1] < b[3] and b[1] < a[3]


def test_table2_caption_is_above_the_table_and_never_overlaps_it(report):
    out, _, _ = report
    pdf = out / "report.pdf"
    words = _words(pdf, _page_of(pdf_pages(pdf), TABLE2_TITLE))
    texts = [w[4] for w in words]
    start = texts.index("Mann-Whitney")              # the caption's first word ...
    end = texts.index("exclusions.", start)          # ... and its last (the paired-test note)
    caption, table = words[start:end + 1], words[end + 1:]
    header = [w for w in table if w[4] in ("G1", "Paired", "Mean")]
    assert header and table
    assert max(w[3] for w in caption) < min(w[1] for w in header)
    assert not [(c, t) for c in caption for t in table if _overlap(c, t)]
    first_body = next(w for w in table if w[4] == "LE")  # LE – HE, Extraversion, Not-Speaking
    assert first_body[1] > max(w[3] for w in header)


def test_figure_is_embedded_at_print_resolution(report):
    out, _, _ = report
    listing = subprocess.run([tool("pdfimages"), "-list", str(out / "report.pdf")],
                             capture_output=True, text=True, check=True).stdout.splitlines()[2:]
    images = [line.split() for line in listing if line.split()[2] == "image"]
    assert images, listing
    for cols in images:
        assert int(cols[12]) >= 300 and int(cols[13]) >= 300, cols  # x-ppi, y-ppi


def test_page_images_for_a_person_to_look_at(report):
    out, _, _ = report
    ARTIFACTS.mkdir(parents=True, exist_ok=True)
    for old in ARTIFACTS.glob("page-*.png"):
        old.unlink()
    subprocess.run([tool("pdftoppm"), "-r", "80", "-png", str(out / "report.pdf"),
                    str(ARTIFACTS / "page")], check=True, timeout=300)
    images = sorted(ARTIFACTS.glob("page-*.png"))
    assert len(images) == page_count(out / "report.pdf")
    for path in images:
        with Image.open(path) as im:
            assert im.convert("L").getextrema()[0] < 100, path  # something is printed on it


def test_every_table_has_its_section_in_the_pdf(report):
    out, _, _ = report
    flat = squash(" ".join(pdf_pages(out / "report.pdf")))
    for title in ("Sample", "Reliability", "Table3—Not-SpeakingvsSpeaking",
                  "Table4—combination", "Table5—polesvs", "Table6—themes"):
        assert title in flat, title
    assert len(TABLE_FILES) == 7


def test_without_weasyprint_the_researcher_is_told_and_keeps_the_html(tmp_path, monkeypatch):
    monkeypatch.setitem(sys.modules, "weasyprint", None)  # as on a machine without it
    small = make_synthetic_study(seed=3, design=SyntheticDesign(participants_per_condition=6))
    with pytest.raises(PdfUnavailable, match="make setup"):
        generate_report(small, tmp_path)
    assert (tmp_path / "report.html").stat().st_size > 0
    assert (tmp_path / "table2_poles.csv").exists() and (tmp_path / "table2_poles.tex").exists()
