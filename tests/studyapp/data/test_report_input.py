"""The report's input frames come from stored rows and equal what the export writes."""

from __future__ import annotations

import pandas as pd
import pytest
from django.core.management import CommandError, call_command

from studyapp.data.analysis.export_io import read_export
from studyapp.data.analysis.schema import CODES_COLUMNS, RESPONSES_LONG_COLUMNS, SCORES_WIDE_COLUMNS
from studyapp.data.coding import services as coding_services
from studyapp.data.report_input import report_input
from studyapp.models import AuditEntry, Session
from tests.studyapp.data_helpers import collect

pytestmark = pytest.mark.django_db


@pytest.fixture
def study(paper_study, researcher):
    collect(paper_study)
    slow = coding_services.code_create(study=paper_study, code="slow", opposite="fast", category="Robot perception",
                                       actor=researcher)
    session = Session.objects.get(participant__code="P001", index=1)
    coding_services.code_assign(session=session, entry=slow, coder=researcher)
    return paper_study


def _canon(frame: pd.DataFrame, columns: tuple[str, ...]) -> pd.DataFrame:
    """Both sides as text, so dtype spelling (bool vs object, Int64 vs int) does not matter."""
    out = frame[list(columns)].copy()
    for col in columns:
        out[col] = out[col].map(lambda v: "" if v is None or (isinstance(v, float) and pd.isna(v)) or v is pd.NA
                                else str(float(v)) if isinstance(v, float) else str(v))
    return out.sort_values(list(columns[:2])).reset_index(drop=True)


def test_frames_have_the_schema_and_types(study):
    data = report_input(study=study)
    assert set(SCORES_WIDE_COLUMNS) <= set(data.scores_wide.columns)
    assert set(RESPONSES_LONG_COLUMNS) <= set(data.responses_long.columns)
    assert set(CODES_COLUMNS) <= set(data.codes.columns)
    wide = data.scores_wide
    assert len(wide) == 18  # 6 participants x 3 sessions; the excluded one is kept, flagged
    assert wide["excluded"].dtype == bool and wide["pilot"].dtype == bool
    assert wide["extraversion"].dtype == float and wide["session_index"].dtype == "int64"
    row = wide[(wide.participant == "P002") & (wide.session_index == 2)].iloc[0]
    assert row.excluded and row.exclusion_reason == "attention_check"
    assert not wide.pilot.any()
    assert data.seed == study.seed and data.study == study.name
    assert list(data.codes.code) == ["slow"] and list(data.codes.opposite) == ["fast"]
    assert data.design == {"pole_rule": "weighted", "memory_persistence": "participant",
                           "self_correction": "at_end", "dominance_rule": "sum"}


def test_pilots_only_when_asked(study):
    assert report_input(study=study, include_pilot=True).scores_wide.pilot.sum() == 3


def test_frames_equal_the_export_csvs(study, tmp_path):
    call_command("export_study", "paper", "--out", str(tmp_path), "--include-excluded")
    exported = read_export(tmp_path)
    data = report_input(study=study)
    pd.testing.assert_frame_equal(_canon(data.scores_wide, SCORES_WIDE_COLUMNS),
                                  _canon(exported.scores_wide, SCORES_WIDE_COLUMNS))
    pd.testing.assert_frame_equal(_canon(data.responses_long, RESPONSES_LONG_COLUMNS),
                                  _canon(exported.responses_long, RESPONSES_LONG_COLUMNS))
    pd.testing.assert_frame_equal(_canon(data.codes, (*CODES_COLUMNS, "category")),
                                  _canon(exported.codes, (*CODES_COLUMNS, "category")))
    assert exported.design == {}  # no session was played, so none recorded its design choices
    behaviour = pd.read_csv(tmp_path / "behaviour.csv")
    behaviour.loc[0, ["pole_rule", "memory_persistence"]] = ["catalogue", "session"]
    behaviour.to_csv(tmp_path / "behaviour.csv", index=False)
    assert read_export(tmp_path).design == {"pole_rule": "catalogue", "memory_persistence": "session"}


def test_study_report_writes_the_report_and_audits(study, tmp_path):
    call_command("study_report", "paper", "--out", str(tmp_path))
    for name in ("report.html", "report.pdf", "table2_poles.csv", "figure_boxplots.png"):
        assert (tmp_path / name).stat().st_size > 0, name
    assert (tmp_path / "report.pdf").read_bytes().startswith(b"%PDF")
    import html

    from studyapp.data.analysis.methods import design_sentence

    stated = design_sentence({"pole_rule": "weighted", "memory_persistence": "participant",
                              "self_correction": "at_end", "dominance_rule": "sum"}).strip()
    assert html.escape(stated) in (tmp_path / "report.html").read_text()  # the methods paragraph says it
    table2 = pd.read_csv(tmp_path / "table2_poles.csv")
    assert {"trait", "condition", "u", "p", "p_holm"} <= set(table2.columns)
    entry = AuditEntry.objects.get(action="report")
    assert entry.study == study and len(entry.data_hash) == 64
    assert len(entry.details["data_sha256"]) == 64
    assert entry.details["data_sha256"] in (tmp_path / "report.html").read_text()


def test_study_report_unknown_study(db, tmp_path):
    with pytest.raises(CommandError, match="no study"):
        call_command("study_report", "nope", "--out", str(tmp_path))


def test_report_of_a_study_without_data(paper_study, tmp_path):
    data = report_input(study=paper_study)
    assert data.scores_wide.empty and data.responses_long.empty and data.codes.empty
    call_command("study_report", "paper", "--out", str(tmp_path))
    assert (tmp_path / "report.html").exists() and (tmp_path / "table2_poles.csv").exists()


def _drop_out(code: str) -> None:
    from studyapp.models import Participant

    Participant.objects.filter(code=code).update(status=Participant.Status.DROPPED_OUT)


def test_report_analyses_completers_and_says_how_many_dropout_sessions_it_left_out(study, tmp_path):
    import html

    _drop_out("P003")
    data = report_input(study=study)
    assert data.scores_wide.dropped_out.sum() == 3 and not data.include_dropouts  # read, flagged
    call_command("study_report", "paper", "--out", str(tmp_path / "completers"))
    sample = pd.read_csv(tmp_path / "completers" / "sample.csv").set_index("condition")
    assert sample.loc["total", "dropouts_left_out"] == 3 and sample.loc["total", "participants"] == 5
    text = html.unescape((tmp_path / "completers" / "report.html").read_text())
    assert "3 sessions of participants who dropped out were left out (completers only)." in text
    call_command("study_report", "paper", "--out", str(tmp_path / "all"), "--include-dropouts")
    sample = pd.read_csv(tmp_path / "all" / "sample.csv").set_index("condition")
    assert sample.loc["total", "dropouts_left_out"] == 0 and sample.loc["total", "participants"] == 6
    text = html.unescape((tmp_path / "all" / "report.html").read_text())
    assert "Sessions of participants who dropped out were included and are flagged in the data." in text
    flags = [e.details["include_dropouts"] for e in AuditEntry.objects.filter(action="report").order_by("pk")]
    assert flags == [False, True]
