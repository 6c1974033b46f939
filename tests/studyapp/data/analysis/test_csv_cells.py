"""Formula-like text is quoted, numbers never are, the rule is exactly reversible, and no CSV the project
writes (export, schedule, report tables) carries a cell a spreadsheet would run."""

from __future__ import annotations

import csv
import math

import pandas as pd
import pytest
from django.core.management import call_command

from questionnaires.models import Answer
from studyapp.data.analysis import csv_cells
from studyapp.data.analysis.csv_cells import CODEBOOK_NOTE, FORMULA_STARTS
from studyapp.data.analysis.export_io import read_export
from studyapp.data.analysis.report import generate_report
from studyapp.data.analysis.synthetic import SyntheticDesign, make_synthetic_study
from studyapp.models import Participant
from tests.studyapp.data_helpers import collect


@pytest.mark.parametrize(("cell", "written"), [
    ("=HYPERLINK(\"http://x\")", "'=HYPERLINK(\"http://x\")"),
    ("+1+2", "'+1+2"), ("-2+3", "'-2+3"), ("@SUM(A1)", "'@SUM(A1)"), ("\tx", "'\tx"), ("\r=1", "'\r=1"),
    ("-", "'-"), ("'=x", "''=x"), ("''-y", "'''-y"),
    ("-0.5", "-0.5"), ("+3", "+3"), ("-1e3", "-1e3"), ("plain", "plain"), ("'quoted", "'quoted"), ("", ""),
    ("HC+LA", "HC+LA"), (-0.5, -0.5), (3, 3), (True, True), (None, None),
])
def test_neutralise_quotes_formulas_only(cell, written):
    assert csv_cells.neutralise(cell) == written
    assert csv_cells.restore(csv_cells.neutralise(cell)) == cell


def test_frames_keep_numeric_columns_and_round_trip():
    frame = pd.DataFrame({"w": [-0.5, 1.0, math.nan], "text": ["=1+1", "-0.25", None], "n": [1, -2, 3]})
    out = csv_cells.neutralise_frame(frame)
    assert out["w"].tolist()[:2] == [-0.5, 1.0] and out["n"].tolist() == [1, -2, 3]
    assert out["text"].tolist()[:2] == ["'=1+1", "-0.25"]
    assert frame["text"][0] == "=1+1"  # a copy: the caller's frame is not changed
    back = csv_cells.restore_frame(out)
    assert back["text"].tolist()[:2] == ["=1+1", "-0.25"]


ATTACK = '=HYPERLINK("http://evil.example/?"&A1,"click")'


def _cells(path):
    with open(path, newline="", encoding="utf-8") as fh:
        return [cell for row in csv.reader(fh) for cell in row]


def _runnable(cells):
    def number(text):
        try:
            float(text)
        except ValueError:
            return False
        return True

    return [c for c in cells if c and c[0] in FORMULA_STARTS and not number(c)]


@pytest.mark.django_db
def test_export_files_are_safe_and_read_back_unchanged(paper_study, tmp_path):
    collect(paper_study, participants=2, pilots=0)
    Participant.objects.filter(code="P001").update(gender="@cmd|' /C calc'!A0")
    Answer.objects.filter(item_id="open_impression").update(text=ATTACK)
    call_command("export_study", "paper", "--out", str(tmp_path))
    for path in tmp_path.glob("*.csv"):
        assert not _runnable(_cells(path)), path.name
    wide = _cells(tmp_path / "scores_wide.csv")
    assert "'" + ATTACK in wide and "-1.0" in wide  # the attack quoted, a negative weight still a number
    assert "'@cmd|' /C calc'!A0" in _cells(tmp_path / "participants.csv")
    assert set(read_export(tmp_path).scores_wide["open_text"]) == {ATTACK}
    assert CODEBOOK_NOTE in _cells(tmp_path / "codebook.csv")


@pytest.mark.django_db
def test_schedule_export_is_safe(paper_study, tmp_path):
    paper_study.conditions.filter(key="speaking").update(key="-speaking+1")
    collect(paper_study, participants=2, pilots=0)
    call_command("export_schedule", "paper", "--out", str(tmp_path / "schedule.csv"))
    cells = _cells(tmp_path / "schedule.csv")
    assert "'-speaking+1" in cells and "-1.0" in cells and not _runnable(cells)


def test_report_tables_are_safe(tmp_path):
    data = make_synthetic_study(seed=3, design=SyntheticDesign(participants_per_condition=12))
    data.codes["category"] = "=cmd()"
    generate_report(data, tmp_path)
    themes = _cells(tmp_path / "table6_themes.csv")
    assert "'=cmd()" in themes
    for path in tmp_path.glob("*.csv"):
        assert not _runnable(_cells(path)), path.name
