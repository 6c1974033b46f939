"""Reading a PDF back as a reader sees it (poppler-utils' pdftotext, pdfinfo), and the row of
table2_poles.csv as the paper prints it, for the tests of report.pdf and the .tex tables."""

from __future__ import annotations

import re
import shutil
import subprocess
from pathlib import Path

import pandas as pd

from studyapp.data.analysis.apa import fmt_bounded, fmt_number, fmt_p
from studyapp.data.analysis.schema import SCORE_LABELS, condition_label


def tool(name: str, package: str = "poppler-utils") -> str:
    """The path of a command-line tool, or a failure that says how to get it."""
    path = shutil.which(name)
    assert path, f"{name} is missing: `make` installs it (Debian package {package})"
    return path


def pdf_pages(pdf: Path) -> list[str]:
    """The text of each page, laid out as on the page."""
    run = subprocess.run([tool("pdftotext"), "-layout", str(pdf), "-"], capture_output=True,
                         text=True, check=True, timeout=120)
    return run.stdout.split("\f")[:-1]


def page_count(pdf: Path) -> int:
    info = subprocess.run([tool("pdfinfo"), str(pdf)], capture_output=True, text=True,
                          check=True, timeout=60).stdout
    return int(re.search(r"^Pages:\s+(\d+)", info, re.M).group(1))


def squash(text: str) -> str:
    """Text without any white space: column spacing differs between renderers."""
    return re.sub(r"\s+", "", text)


def table2_row_text(row: pd.Series) -> str:
    """One row of the paper's Table 2 as printed: the two poles, trait, condition, G1 and G2 (Mean, Median, SD, N),
    U, p, r, rank-biserial, Holm p, then the paired test."""
    cells = [f"{row.g1} – {row.g2}", SCORE_LABELS[row.trait], condition_label(row.condition)]
    for g in ("g1", "g2"):
        cells += [fmt_number(row[f"{g}_mean"]), fmt_number(row[f"{g}_median"]),
                  fmt_number(row[f"{g}_sd"]), str(int(row[f"{g}_n"]))]
    cells += [fmt_number(row.u), fmt_p(row.p), fmt_bounded(row.r), fmt_bounded(row.rank_biserial),
              fmt_p(row.p_holm), fmt_number(row.wilcoxon_w), fmt_p(row.wilcoxon_p),
              str(int(row.wilcoxon_n)), fmt_bounded(row.wilcoxon_rbc),
              fmt_p(row.wilcoxon_p_holm)]
    return squash("".join(cells))
