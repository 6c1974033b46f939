"""Retention: purge_study removes identifying data past the study's period and keeps the anonymous scores."""

from __future__ import annotations

from datetime import timedelta
from io import StringIO

import pytest
from django.core.management import CommandError, call_command
from django.urls import reverse

from questionnaires.models import Answer
from studyapp import errors
from studyapp.data.export.rows import ExportOptions, participants_rows, scores_wide_rows
from studyapp.journey import consent
from studyapp.journey.retention import participation_ended_at
from studyapp.models import AuditEntry, Participant, Study
from tests.studyapp.data_helpers import collect

pytestmark = pytest.mark.django_db


def _backdate(p: Participant, days: int) -> None:
    """Move every moment of the participation ``days`` into the past."""
    delta = timedelta(days=days)
    Participant.objects.filter(pk=p.pk).update(
        consent_at=p.consent_at - delta, last_seen_at=(p.last_seen_at or p.consent_at) - delta,
        demographics_at=(p.demographics_at or p.consent_at) - delta)
    for s in p.sessions.all():
        s.ended_at = s.ended_at - delta
        s.save(update_fields=["ended_at"])


@pytest.fixture
def study(paper_study: Study) -> Study:
    """Four completed participants with demographics and panel ids; P001 and P002 ended 400 days ago."""
    collect(paper_study, participants=4, pilots=0)
    for i, p in enumerate(paper_study.participants.order_by("code")):
        consent.participant_demographics(participant=p, age=30 + i, gender="female", robot_experience="some")
        Participant.objects.filter(pk=p.pk).update(panel_id=f"PANEL-{i}", panel_extra={"session": f"s{i}"})
    for p in paper_study.participants.filter(code__in=["P001", "P002"]):
        _backdate(p, 400)
    return paper_study


def _snapshot(study: Study) -> dict[str, tuple]:
    return {p.code: (p.age, p.gender, p.robot_experience, p.panel_id, p.panel_extra, p.token,
                     sorted(Answer.objects.filter(response__session__participant=p).values_list("text", flat=True)))
            for p in study.participants.all()}


def _without_text(rows: list[dict]) -> list[dict]:
    return [{k: v for k, v in r.items() if k != "open_text"} for r in rows]


def _run(*args: str) -> str:
    out = StringIO()
    call_command("purge_study", *args, stdout=out)
    return out.getvalue()


def test_old_participations_are_purged_and_the_scores_stay(study):
    assert all(p.status == Participant.Status.COMPLETED for p in study.participants.all())
    scores = list(scores_wide_rows(study, ExportOptions()))
    before = _snapshot(study)
    text = _run("paper")
    assert "Removed the identifying data of 2 participant(s) of study paper" in text and "P001, P002" in text
    after = _snapshot(study)
    for code in ("P001", "P002"):
        age, gender, experience, panel_id, extra, token, texts = after[code]
        assert (age, gender, experience, panel_id, extra) == (None, "", "", "", {})
        assert token != before[code][5] and len(token) >= 40  # the old link is dead
        assert set(texts) <= {""} and set(before[code][6]) - {""}
    for code in ("P003", "P004"):
        assert after[code] == before[code]  # inside the period: untouched
    after_scores = list(scores_wide_rows(study, ExportOptions()))
    purged = [r for r in after_scores if r["participant"] in ("P001", "P002")]
    assert purged and all(r["open_text"] == "" for r in purged)  # free text is identifying: gone
    assert _without_text(after_scores) == _without_text(scores)  # every score identical
    exported = {r["participant"]: r for r in participants_rows(study, ExportOptions())}
    assert exported["P001"]["age"] == "" and exported["P001"]["panel_id"] == "" and exported["P003"]["age"] == 32
    entry = AuditEntry.objects.get(action="study_purge")
    assert entry.details["participants"] == 2 and entry.actor_label.startswith("command:purge_study")
    assert "P001" not in str(entry.details) and "PANEL" not in str(entry.details)  # a tombstone, no content
    assert "0 participant(s)" in _run("paper")  # a second run finds nothing left
    assert AuditEntry.objects.filter(action="study_purge").count() == 1


def test_dry_run_changes_nothing(study):
    before, audit = _snapshot(study), AuditEntry.objects.count()
    text = _run("paper", "--dry-run")
    assert text.startswith("Would remove the identifying data of 2 participant(s)")
    assert _snapshot(study) == before and AuditEntry.objects.count() == audit


def test_a_running_participation_is_never_purged(study):
    p = study.participants.get(code="P001")
    Participant.objects.filter(pk=p.pk).update(status=Participant.Status.ACTIVE)
    p.refresh_from_db()
    assert participation_ended_at(p) is None
    assert "1 participant(s)" in _run("paper", "--dry-run")


def test_unknown_study_is_a_clear_error():
    with pytest.raises(CommandError) as exc:
        _run("nope")
    assert str(exc.value) == errors.UNKNOWN_STUDY.format(slug="nope")


def test_the_study_page_shows_the_retention_period(client, researcher, paper_study):
    Study.objects.filter(pk=paper_study.pk).update(retention_days=90)
    client.force_login(researcher)
    page = client.get(reverse("dashboard:study_detail", args=["paper"])).content.decode()
    assert "kept 90 days after a participation ends" in page and "purge_study paper" in page


def test_a_purged_participants_old_link_leads_nowhere(client, study):
    p = study.participants.get(code="P001")
    old = p.token  # (opening it now would count as activity and restart the retention clock)
    _run("paper")
    p.refresh_from_db()
    assert p.token != old and client.get(reverse("participant:entry", args=[p.token])).status_code == 302
    assert client.get(reverse("participant:entry", args=[old])).status_code == 404
