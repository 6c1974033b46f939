"""``export_schedule`` writes the documented CSV and fails clearly on an unknown study."""

from __future__ import annotations

import csv
import io

import pytest
from django.core.management import CommandError, call_command

from studyapp.design import services

pytestmark = pytest.mark.django_db


def test_export_schedule_columns_and_rows(paper_study, tmp_path):
    for _ in range(4):
        services.participant_enroll(study=paper_study)
    services.participant_enroll(study=paper_study, pilot=True)
    out = tmp_path / "schedule.csv"
    call_command("export_schedule", "paper", "--out", str(out))
    rows = list(csv.DictReader(out.open()))
    assert list(rows[0]) == ["participant", "condition", "session_index", "personality", "w_c", "w_e", "w_a"]
    assert len(rows) == 12
    assert {r["participant"] for r in rows} == {"P001", "P002", "P003", "P004"}
    for r in rows:
        weights = [float(r[k]) for k in ("w_c", "w_e", "w_a")]
        assert sorted(abs(w) for w in weights) == [0.0, 1.0, 1.0]


def test_export_schedule_stdout_and_unknown_study(paper_study):
    buf = io.StringIO()
    call_command("export_schedule", "paper", stdout=buf)
    assert buf.getvalue().startswith("participant,condition")
    with pytest.raises(CommandError, match="no study with the slug 'missing'"):
        call_command("export_schedule", "missing")


def test_seed_demo_is_the_papers_design(db):
    from studyapp.models import Study

    call_command("seed_demo", stdout=io.StringIO())
    call_command("seed_demo", stdout=io.StringIO())  # idempotent
    study = Study.objects.get()
    assert study.status == "open" and study.sessions_per_participant == 3
    assert {c.key: c.verbal for c in study.conditions.all()} == {"not_speaking": False, "speaking": True}
    assert study.schedule_rows.filter(pilot=False).count() == 48


def test_unwritable_out_paths_are_clear_errors(paper_study, tmp_path):
    afile = tmp_path / "afile"
    afile.write_text("x")
    with pytest.raises(CommandError, match="Cannot write the schedule"):
        call_command("export_schedule", "paper", "--out", str(tmp_path / "missing" / "x.csv"))
    with pytest.raises(CommandError, match="is a file"):
        call_command("export_study", "paper", "--out", str(afile))
    with pytest.raises(CommandError, match="is a file"):
        call_command("study_report", "paper", "--out", str(afile))
