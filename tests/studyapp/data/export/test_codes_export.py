"""codes.csv: documented, filtered like scores_wide, and a report from the export equals one from the DB."""

from __future__ import annotations

import pandas as pd
import pytest
from django.core.management import call_command

from studyapp.data.analysis import compute_tables
from studyapp.data.analysis.export_io import read_export
from studyapp.data.coding import services as coding_services
from studyapp.data.export import codebook
from studyapp.data.report_input import report_input
from studyapp.models import CodebookEntry, Session
from tests.studyapp.data_helpers import collect

pytestmark = pytest.mark.django_db


@pytest.fixture
def coded(paper_study, researcher):
    collect(paper_study, participants=4)
    slow = coding_services.code_create(study=paper_study, code="slow", opposite="fast", category="Robot",
                                       actor=researcher)
    fast = CodebookEntry.objects.get(code="fast")
    for s in Session.objects.filter(participant__study=paper_study):
        coding_services.code_assign(session=s, entry=fast if s.index == 3 else slow, coder=researcher)
    return paper_study


def test_codes_csv_columns_and_filters(coded, tmp_path):
    call_command("export_study", "paper", "--out", str(tmp_path / "a"))
    codes = pd.read_csv(tmp_path / "a" / "codes.csv", keep_default_na=False)
    assert list(codes.columns) == codebook.columns("codes.csv")
    book = pd.read_csv(tmp_path / "a" / "codebook.csv", keep_default_na=False)
    assert list(book[book.file == "codes.csv"].column) == list(codes.columns)
    assert len(codes) == 11  # 12 sessions minus the excluded P002/2; no pilot
    assert not ((codes.participant == "P002") & (codes.session_index == 2)).any()
    assert set(codes.coder) == {"rita"} and set(codes.category) == {"Robot"}
    assert dict(zip(codes.code, codes.opposite, strict=False)) == {"slow": "fast", "fast": "slow"}
    call_command("export_study", "paper", "--out", str(tmp_path / "b"), "--include-pilot", "--include-excluded")
    assert len(pd.read_csv(tmp_path / "b" / "codes.csv")) == 15


def test_table6_from_export_equals_table6_from_database(coded, tmp_path):
    call_command("export_study", "paper", "--out", str(tmp_path), "--include-excluded")
    from_db = compute_tables(report_input(study=coded, min_theme_count=1)).table6
    exported = read_export(tmp_path)
    from_csv = compute_tables(type(exported)(scores_wide=exported.scores_wide,
                                             responses_long=exported.responses_long, codes=exported.codes,
                                             min_theme_count=1)).table6
    assert len(from_db) > 0
    pd.testing.assert_frame_equal(from_db.reset_index(drop=True), from_csv.reset_index(drop=True),
                                  check_dtype=False)
