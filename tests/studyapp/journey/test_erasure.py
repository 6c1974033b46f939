"""Erasure on request: a participant's recorded data go (database and old job files), a tombstone
stays in the audit log, exports and reports no longer hold them; refused while their game runs."""

from __future__ import annotations

import zipfile
from pathlib import Path

import pytest
from django.urls import reverse

from questionnaires.models import Answer, PageView, Response
from studyapp.data import jobs
from studyapp.data.export.rows import FILE_ROWS, ExportOptions
from studyapp.data.report_input import report_input
from studyapp.design import services
from studyapp.errors import StudyError
from studyapp.journey import consent
from studyapp.journey.erasure import ALREADY_ERASED, ERASE_WHILE_RUNNING, participant_erase
from studyapp.journey.sessions import session_start
from studyapp.models import AuditEntry, CodeAssignment, Participant, SessionEvent, Study
from studyapp.views.responses import ERASE_CONFIRM, ERASED
from tests.studyapp.data_helpers import collect

pytestmark = pytest.mark.django_db


@pytest.fixture
def study(paper_study: Study, settings, tmp_path) -> Study:
    """Four completed participants with demographics and panel ids; jobs in a folder of the test's own."""
    settings.PERSONALAB_JOBS_DIR = str(tmp_path / "jobs")
    collect(paper_study, participants=4, pilots=0)
    for i, p in enumerate(paper_study.participants.order_by("code")):
        consent.participant_demographics(participant=p, age=30 + i, gender="female", robot_experience="some")
        Participant.objects.filter(pk=p.pk).update(panel_id=f"PANEL-{i}")
    return paper_study


def _job(study: Study, researcher, files: dict[str, bytes], *, zipped: bool = False) -> str:
    status = jobs.job_create(kind="export", study=study, user=researcher, params={})
    directory = jobs.job_dir(status.id)
    if zipped:
        with zipfile.ZipFile(directory / "export.zip", "w", zipfile.ZIP_DEFLATED) as archive:
            for name, data in files.items():
                archive.writestr(name, data)
    else:
        for name, data in files.items():
            (directory / name).write_bytes(data)
    return status.id


def _everything_exported(study: Study) -> str:
    options = ExportOptions(include_pilot=True, include_excluded=True)
    return "\n".join(str(row) for rows in FILE_ROWS.values() for row in rows(study, options))


def test_erasure_removes_the_participant_everywhere_and_leaves_a_tombstone(study, researcher):
    p = study.participants.get(code="P002")
    old_token, row = p.token, p.schedule_row
    assert "'P002'" in _everything_exported(study)
    mentions = _job(study, researcher, {"scores_wide.csv": b"participant,x\nP001,1\nP002,2\n"})
    zipped = _job(study, researcher, {"participants.csv": b"participant\nP002\n"}, zipped=True)
    other = _job(study, researcher, {"scores_wide.csv": b"participant,x\nP001,1\nP0021,3\n"})
    out = participant_erase(participant=p, actor=researcher)
    assert out.status == Participant.Status.ERASED and out.schedule_row is None and out.token != old_token
    assert (out.age, out.gender, out.robot_experience, out.panel_id, out.panel_extra) == (None, "", "", "", {})
    assert not out.sessions.exists() and not PageView.objects.filter(participant=p).exists()
    assert not SessionEvent.objects.filter(session__participant=p).exists()
    assert not Response.objects.filter(session__participant=p).exists()
    assert not Answer.objects.filter(response__session__participant=p).exists()
    assert not CodeAssignment.objects.filter(session__participant=p).exists()
    exported = _everything_exported(study)
    assert "'P002'" not in exported and "PANEL-1" not in exported and "'P001'" in exported
    report = report_input(study=study)
    assert "P002" not in set(report.scores_wide["participant"]) | set(report.responses_long["participant"])
    assert not jobs.job_dir(mentions).exists() and not jobs.job_dir(zipped).exists()
    assert jobs.job_dir(other).exists()  # P0021 is someone else
    entry = AuditEntry.objects.get(action="participant_erase")
    assert entry.actor == researcher and entry.target == "P002"
    assert entry.details == {"sessions": 3, "job_directories_deleted": 2}  # counts, no content
    with pytest.raises(StudyError) as exc:
        participant_erase(participant=p, actor=researcher)
    assert exc.value.message == ALREADY_ERASED.format(code="P002")
    replacement = services.participant_enroll(study=study)
    assert replacement.code != "P002" and replacement.schedule_row == row  # the slot is refilled


def test_a_running_game_is_refused_with_what_to_do(paper_study, researcher):
    p = consent.participant_consent(participant=services.participant_enroll(study=paper_study))
    session_start(session=p.sessions.get(index=1))
    events, audit = SessionEvent.objects.count(), AuditEntry.objects.count()
    with pytest.raises(StudyError) as exc:
        participant_erase(participant=p, actor=researcher)
    assert exc.value.message == ERASE_WHILE_RUNNING.format(code=p.code, index=1, status="running")
    p.refresh_from_db()
    assert p.status == Participant.Status.ACTIVE and p.sessions.count() == paper_study.sessions_per_participant
    assert (SessionEvent.objects.count(), AuditEntry.objects.count()) == (events, audit)


def test_the_dashboard_action_needs_the_code_typed(client, researcher, study):
    client.force_login(researcher)
    url = reverse("dashboard:participant_erase", args=["paper", "P003"])
    page = reverse("dashboard:participant_detail", args=["paper", "P003"])
    assert "Erase this participant" in client.get(page).content.decode()
    resp = client.post(url, {"confirm": "P00"}, follow=True)
    assert ERASE_CONFIRM.format(code="P003") in resp.content.decode()
    assert study.participants.get(code="P003").status == Participant.Status.COMPLETED
    resp = client.post(url, {"confirm": "P003"}, follow=True)
    assert ERASED.format(code="P003") in resp.content.decode()
    assert study.participants.get(code="P003").status == Participant.Status.ERASED
    assert "Erase this participant" not in resp.content.decode()
    assert client.get(url).status_code == 405


def test_erased_job_files_are_only_the_studys(study, researcher, tmp_path):
    other = services.study_create(name="Other", slug="other", seed=1, status=Study.Status.OPEN)
    foreign = _job(other, researcher, {"scores_wide.csv": b"participant\nP001\n"})
    participant_erase(participant=study.participants.get(code="P001"), actor=researcher)
    assert jobs.job_dir(foreign).exists() and Path(jobs.job_dir(foreign) / "scores_wide.csv").exists()


def test_an_erased_participants_old_link_leads_nowhere(client, study, researcher):
    p = study.participants.get(code="P004")
    assert client.get(reverse("participant:entry", args=[p.token])).status_code in (200, 302)
    participant_erase(participant=p, actor=researcher)
    assert client.get(reverse("participant:entry", args=[p.token])).status_code == 404
