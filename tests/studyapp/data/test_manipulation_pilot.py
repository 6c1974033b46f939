"""The manipulation check on a real pilot's stored data: the report's section, its figure, and the same
section rebuilt from the export folder alone.

The pilot plays the paper's design (12 personalities, 3 sessions each) with 8 simulated participants
on the real PyBullet arm, planner and generator; everything below reads only what the sessions stored.
"""

from __future__ import annotations

import html

import pandas as pd
import pytest

from studyapp.data.analysis.__main__ import main as report_from_folder
from studyapp.data.analysis.export_io import read_export
from studyapp.data.analysis.manipulation import ALL
from studyapp.data.analysis.manipulation_text import TITLE, caption, manipulation_sentences
from studyapp.data.analysis.path_figure import PATH_FIGURE_NAME
from studyapp.data.analysis.report import generate_report
from studyapp.data.export import codebook
from studyapp.data.export.rows import ExportOptions
from studyapp.data.export.writers import export_study
from studyapp.data.report_input import report_input
from studyapp.pilot.simulate import simulate_study

pytestmark = [pytest.mark.django_db(transaction=True), pytest.mark.slow]
PARTICIPANTS = 8


def _html(directory) -> str:
    return html.unescape((directory / "report.html").read_text(encoding="utf-8"))


def _check_report(study, tmp) -> pd.DataFrame:
    """The pilot's own report has the section, the figure and the table; HE placements are faster."""
    data = report_input(study=study, include_pilot=True)
    assert data.behaviour is not None and len(data.behaviour) == 3 * PARTICIPANTS
    assert data.paths is not None and set(data.paths.phase) == {"approach", "carry"}
    table = generate_report(data, tmp / "db").tables.manipulation
    peak = table[(table.trait == "extraversion") & (table.measure == "peak_speed") & (table.condition == ALL)].iloc[0]
    assert peak.g1_n > 0 and peak.g2_n > 0
    assert peak.g2_mean > peak.g1_mean and peak.rank_biserial > 0  # HE placements faster than LE
    page = _html(tmp / "report")  # the pilot's own report, as simulate_study wrote it
    assert TITLE in page and 'id="manipulation_check"' in page and 'id="figure_paths"' in page
    assert caption(table) in page
    assert (tmp / "report" / PATH_FIGURE_NAME).stat().st_size > 10_000
    assert (tmp / "report" / "manipulation_check.csv").exists()
    return table


def test_a_pilot_report_has_the_check_and_an_export_folder_gives_the_same(paper_study, embedded_redis, tmp_path):
    result = simulate_study(study=paper_study, participants=PARTICIPANTS, seed=5, report_dir=tmp_path / "report")
    assert result.sessions == 3 * PARTICIPANTS
    from_db = _check_report(paper_study, tmp_path)
    export = tmp_path / "export"
    counts = export_study(study=paper_study, out_dir=export,
                          options=ExportOptions(include_pilot=True, include_excluded=True))
    assert counts["paths.csv"] > 0
    assert list(pd.read_csv(export / "paths.csv", nrows=0).columns) == codebook.columns("paths.csv")
    assert "paths.csv" in set(pd.read_csv(export / "codebook.csv").file)
    from_folder = generate_report(read_export(export, include_pilot=True), tmp_path / "folder").tables.manipulation
    pd.testing.assert_frame_equal(from_folder, from_db)
    assert report_from_folder([str(export), "--out", str(tmp_path / "cli"), "--include-pilot"]) == 0
    assert caption(from_db) in _html(tmp_path / "cli")
    print("\n".join(manipulation_sentences(from_db)))  # the section's words (pytest -s shows them)
