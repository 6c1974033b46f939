"""Withdrawal: reachable from every page of an ongoing participation, confirmed, idempotent; it stops
the game, frees the schedule row for a replacement, and is audited once."""

from __future__ import annotations

import pytest
from django.test import Client
from django.urls import reverse

from studyapp.design import services
from studyapp.errors import StudyError
from studyapp.journey import consent
from studyapp.journey.sessions import session_start
from studyapp.journey.withdrawal import WITHDRAW_NOTHING_TO_END, WITHDRAW_REASON, participant_withdraw
from studyapp.models import AuditEntry, Participant, Session, SessionEvent, Study

pytestmark = pytest.mark.django_db


@pytest.fixture
def study() -> Study:
    """Two schedule rows (one per condition): two participants fill it."""
    return services.study_create(name="Tiny", slug="tiny", seed=2, status=Study.Status.OPEN,
                                 sessions_per_participant=2, participants_per_condition=1)


def _active(study: Study, *, demographics: bool = True) -> Participant:
    p = consent.participant_consent(participant=services.participant_enroll(study=study))
    if demographics:
        p = consent.participant_demographics(participant=p, age=40, gender="male", robot_experience="none")
    return p


def _writes() -> tuple[int, int]:
    return AuditEntry.objects.count(), SessionEvent.objects.count()


def test_withdrawing_stops_the_game_frees_the_row_and_is_recorded_once(study):
    p = _active(study)
    row = p.schedule_row
    session_start(session=p.sessions.get(index=1))
    out = participant_withdraw(participant=p)
    assert out.status == Participant.Status.WITHDRAWN and out.withdrawn_at is not None and out.schedule_row is None
    sessions = {s.index: s for s in p.sessions.all()}
    assert {s.status for s in sessions.values()} == {Session.Status.ABORTED}
    assert sessions[1].status_reason == WITHDRAW_REASON
    entry = AuditEntry.objects.get(action="participant_withdraw")
    assert entry.actor_label == f"participant:{p.code}" and entry.target == p.code
    assert entry.details == {"stopped_sessions": [1, 2], "freed_row": row.index}
    before = _writes()
    assert participant_withdraw(participant=p).status == Participant.Status.WITHDRAWN  # twice → once
    assert _writes() == before


def test_the_freed_row_goes_to_the_replacement(study):
    first, second = _active(study), _active(study)
    with pytest.raises(StudyError):
        services.participant_enroll(study=study)  # full
    row, condition = first.schedule_row, first.condition
    participant_withdraw(participant=first)
    replacement = services.participant_enroll(study=study)
    assert replacement.schedule_row == row and replacement.condition == condition
    assert [s.personality_id for s in replacement.sessions.order_by("index")] == \
        [s.personality_id for s in first.sessions.order_by("index")]
    assert second.schedule_row is not None


@pytest.mark.parametrize("state", ["invited", "declined", "completed"])
def test_nothing_to_withdraw_from_is_refused_in_words(study, state):
    p = services.participant_enroll(study=study)
    if state == "declined":
        p = consent.participant_decline(participant=p)
    elif state == "completed":
        Participant.objects.filter(pk=p.pk).update(status=Participant.Status.COMPLETED)
    before = _writes()
    with pytest.raises(StudyError) as err:
        participant_withdraw(participant=p)
    assert err.value.message == str(WITHDRAW_NOTHING_TO_END)
    assert _writes() == before and Participant.objects.get(pk=p.pk).schedule_row is not None


def _page(client: Client, url: str) -> str:
    resp = client.get(url, follow=True)
    assert resp.status_code == 200
    return resp.content.decode()


def test_every_page_of_an_ongoing_participation_links_to_withdraw(study):
    client = Client()
    p = _active(study, demographics=False)
    link = reverse("participant:withdraw", args=[p.token])
    assert link in _page(client, reverse("participant:demographics", args=[p.token]))
    p = consent.participant_demographics(participant=p, age=40, gender="male", robot_experience="none")
    assert link in _page(client, reverse("participant:session", args=[p.token, 1]))
    session = p.sessions.get(index=1)
    Session.objects.filter(pk=session.pk).update(status=Session.Status.QUESTIONNAIRE)
    resp = client.get(reverse("participant:entry", args=[p.token]), follow=True)
    assert "/q/" in resp.redirect_chain[-1][0] and link in resp.content.decode()  # the questionnaire page
    invited = services.participant_enroll(study=study)  # before consent the way out is declining
    assert "/withdraw/" not in _page(client, reverse("participant:entry", args=[invited.token]))
    assert "/withdraw/" not in _page(client, reverse("participant:consent", args=[invited.token]))


def test_withdraw_asks_first_then_ends_and_a_second_post_changes_nothing(study):
    client = Client()
    p = _active(study)
    url = reverse("participant:withdraw", args=[p.token])
    confirm = client.get(url)
    assert confirm.status_code == 200 and 'id="withdraw-confirm"' in confirm.content.decode()
    assert Participant.objects.get(pk=p.pk).status == Participant.Status.ACTIVE  # a GET withdraws nothing
    done = client.post(url)
    assert done.status_code == 302 and done["Location"] == reverse("participant:thanks", args=[p.token])
    before = _writes()
    again = client.post(url)
    assert again.status_code == 302 and again["Location"] == reverse("participant:thanks", args=[p.token])
    assert _writes() == before and AuditEntry.objects.filter(action="participant_withdraw").count() == 1
    for name, args in [("entry", []), ("session", [1]), ("demographics", []), ("withdraw", [])]:
        resp = client.get(reverse(f"participant:{name}", args=[p.token, *args]))
        assert resp.status_code == 302 and resp["Location"] == reverse("participant:thanks", args=[p.token])
    thanks = _page(client, reverse("participant:thanks", args=[p.token]))
    assert "Your participation has ended" in thanks and "/withdraw/" not in thanks


def test_withdrawing_can_erase_what_was_recorded(study):
    client = Client()
    p = _active(study)
    session_start(session=p.sessions.get(index=1))
    url = reverse("participant:withdraw", args=[p.token])
    assert 'id="withdraw-erase"' in client.get(url).content.decode()
    done = client.post(url, {"erase": "1"})
    assert done.status_code == 200 and "data-erased" in done.content.decode()
    p.refresh_from_db()
    assert p.status == Participant.Status.ERASED and p.age is None and not p.sessions.exists()
    assert list(AuditEntry.objects.filter(target=p.code).values_list("action", flat=True).order_by("id"))[-2:] == [
        "participant_withdraw", "participant_erase"]
    assert client.get(url).status_code == 404  # the old link died with the data
    assert services.participant_enroll(study=study).schedule_row is not None  # the row went to a replacement
