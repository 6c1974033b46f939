"""Dropouts give their schedule row back, so replacements complete the counterbalancing."""

from __future__ import annotations

from datetime import timedelta

import pytest
from django.utils import timezone

from studyapp.design import selectors, services
from studyapp.design.dropouts import participant_drop_out, participants_drop_inactive
from studyapp.journey.activity import participant_seen
from studyapp.journey.consent import participant_consent
from studyapp.journey.position import Step, participant_position
from studyapp.journey.sessions import session_start
from studyapp.models import AuditEntry, Participant, Session, Study


@pytest.fixture
def study(db):
    return services.study_create(name="Drops", slug="drops", seed=4, status=Study.Status.OPEN,
                                 sessions_per_participant=2, participants_per_condition=1)


def _consented(study: Study) -> Participant:
    return participant_consent(participant=services.participant_enroll(study=study))


def _age(participant: Participant, hours: float) -> None:
    then = timezone.now() - timedelta(hours=hours)
    Participant.objects.filter(pk=participant.pk).update(consent_at=then, last_seen_at=then)


def test_an_inactive_participant_drops_out_and_the_next_arrival_gets_their_row(study):
    first, other = _consented(study), _consented(study)
    row = first.schedule_row
    _age(first, 3)
    assert participants_drop_inactive() == [first.pk]
    first.refresh_from_db()
    assert first.status == Participant.Status.DROPPED_OUT and first.schedule_row is None
    assert first.released_row == row
    assert set(first.sessions.values_list("status", flat=True)) == {Session.Status.ABORTED}
    replacement = services.participant_enroll(study=study)  # the study was full without the released row
    assert replacement.schedule_row == row and replacement.condition == first.condition
    assert other.schedule_row != row
    assert participant_position(participant=first).step == Step.WITHDRAWN
    assert AuditEntry.objects.filter(action="participant_dropout", target=first.code).exists()


def test_recent_activity_or_a_running_game_keeps_a_participant_in(study):
    seen, playing = _consented(study), _consented(study)
    _age(seen, 3)
    participant_seen(participant=seen)
    _age(playing, 3)
    Participant.objects.filter(pk=playing.pk).update(demographics_at=timezone.now())
    session_start(session=playing.sessions.get(index=1))
    assert participants_drop_inactive() == []
    assert participant_drop_out(participant_id=seen.pk, now=timezone.now()) is False


def test_completed_sessions_stay_and_are_flagged_in_the_export(study):
    from studyapp.data.export.rows import ExportOptions, scores_wide_rows
    from tests.studyapp.data_helpers import complete_session

    p = _consented(study)
    import random

    complete_session(p, p.sessions.get(index=1), random.Random(1))
    _age(p, 5)
    Participant.objects.filter(pk=p.pk).update(last_seen_at=timezone.now() - timedelta(hours=5))
    assert participants_drop_inactive() == [p.pk]
    assert p.sessions.get(index=1).status == Session.Status.COMPLETED
    rows = list(scores_wide_rows(study, ExportOptions()))
    assert [r["dropped_out"] for r in rows] == [True]


def test_balance_shows_completed_in_progress_planned_and_dropouts(study):
    p = _consented(study)
    _age(p, 3)
    participants_drop_inactive()
    services.participant_enroll(study=study)
    tables = selectors.study_balance(study=study)
    assert sum(t.dropped_out for t in tables) == 1
    assert sum(t.in_progress for t in tables) == 1 and sum(t.completed for t in tables) == 0
    assert sum(t.planned for t in tables) == 2
