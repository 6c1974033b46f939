"""Every report table as a booktabs .tex file that compiles in a manuscript (pdflatex) and
prints the same headings and APA values as the report."""

from __future__ import annotations

import re
import subprocess
from pathlib import Path

import pandas as pd

from studyapp.data.analysis.compute import TABLE_FILES
from studyapp.data.analysis.latex import escape, table_latex
from studyapp.data.analysis.render_html import Section
from tests.studyapp.data.analysis.print_helpers import pdf_pages, squash, table2_row_text, tool

WRAPPER = r"""\documentclass{article}
\usepackage[a4paper,margin=2cm]{geometry}
\usepackage{booktabs}
\usepackage{graphicx}
\begin{document}
%s
\end{document}
"""


def test_escape_latex_specials_and_the_reports_unicode():
    assert escape("n_net & 50% of #1 {x} ~ ^ \\ $") == (
        r"n\_net \& 50\% of \#1 \{x\} \textasciitilde{} \textasciicircum{} \textbackslash{} \$")
    assert escape("< .001") == r"$<$ .001"
    assert escape("Cronbach's α, η², −.45, LE – HE") == (
        r"Cronbach's $\alpha$, $\eta$$^2$, $-$.45, LE -- HE")


def test_tex_has_booktabs_rules_caption_above_and_label(report):
    out, _, _ = report
    for _, stem in TABLE_FILES:
        tex = (out / f"{stem}.tex").read_text(encoding="utf-8")
        assert tex.index(r"\caption{") < tex.index(r"\begin{tabular}"), stem
        assert rf"\label{{tab:{stem}}}" in tex, stem
        assert all(rule in tex for rule in (r"\toprule", r"\midrule", r"\bottomrule")), stem
        assert r"\hline" not in tex and "|" not in tex.split(r"\begin{tabular}")[1].split("}")[0]
    t2 = (out / "table2_poles.tex").read_text(encoding="utf-8")
    assert r"\multicolumn{4}{c}{G1}" in t2 and r"\cmidrule(lr){4-7}" in t2
    assert r"\caption{Low vs high pole on the perceived trait. Mann-Whitney" in t2


def _compile(tex_dir: Path, stems: list[str]) -> Path:
    body = "\n\\clearpage\n".join(rf"\input{{{s}.tex}}" for s in stems)
    (tex_dir / "tables.tex").write_text(WRAPPER % body, encoding="utf-8")
    run = subprocess.run([tool("pdflatex", "texlive-latex-recommended"), "-interaction=nonstopmode",
                          "-halt-on-error", "tables.tex"], cwd=tex_dir, capture_output=True,
                         text=True, timeout=300)
    log = (tex_dir / "tables.log").read_text(encoding="latin-1")
    assert run.returncode == 0, log[-3000:]
    assert "Overfull \\hbox" not in log, log  # every table fits the text width
    return tex_dir / "tables.pdf"


def test_every_tex_table_compiles_and_prints_headings_and_values(report, tmp_path: Path):
    out, _, _ = report
    stems = [stem for _, stem in TABLE_FILES]
    for stem in stems:
        (tmp_path / f"{stem}.tex").write_bytes((out / f"{stem}.tex").read_bytes())
    pages = pdf_pages(_compile(tmp_path, stems))
    text = "\n".join(pages)
    flat = squash(text)
    assert len(re.findall(r"Table \d+:", text)) == len(stems)
    assert "MeanMedianSDNMeanMedianSDN" in flat and "PairedWilcoxonsigned-rank" in flat
    assert "Cronbach" in text and "Spearman–Brown" in text and "Excluded: attention check" in text
    for _, row in pd.read_csv(out / "table2_poles.csv").iterrows():
        assert table2_row_text(row) in flat, table2_row_text(row)
    assert not re.search(r"\b(g[12]_\w+|p_holm|rank_biserial|n_net)\b", text)


def test_an_empty_table_still_compiles(tmp_path: Path):
    section = Section("table4_anova", "Table 4 — combination", "Nothing yet: 50% & more_text.",
                      pd.DataFrame(columns=["pole", "condition", "f", "p"]))
    (tmp_path / "table4_anova.tex").write_text(table_latex(section), encoding="utf-8")
    text = "\n".join(pdf_pages(_compile(tmp_path, ["table4_anova"])))
    assert "No rows (not enough data)." in text and "50% & more" in text  # OT1 draws \_ as a rule
