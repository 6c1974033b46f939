"""The waiting room: past capacity Start gives a place (first come, first served) and an expected
wait; a freed slot starts the first one still there; who left loses their place."""

from __future__ import annotations

import time

import pytest
from django.utils import timezone

from studyapp.design import services
from studyapp.infra.capacity import BAD_NUMBER
from studyapp.live import abandonment, admission
from studyapp.live import lifecycle as live_services
from studyapp.live import selectors as live_selectors
from studyapp.live import state as live_state
from studyapp.models import Session


@pytest.fixture
def one_slot(monkeypatch) -> None:
    monkeypatch.setenv("PERSONALAB_LIVE_CAPACITY", "1")


def _sessions(study, n: int) -> list[Session]:
    out = []
    for _ in range(n):
        p = services.participant_enroll(study=study)
        p.consent_at = p.demographics_at = timezone.now()
        p.status = "active"
        p.save()
        session = p.sessions.get()
        abandonment.participant_connected(session_id=session.pk, channel=f"tab-{session.pk}")
        out.append(session)
    return out


@pytest.mark.django_db(transaction=True)
def test_past_capacity_start_waits_in_line_and_a_freed_slot_starts_the_first(
        redis, small_study, sent, published, one_slot):
    a, b, c = _sessions(small_study, 3)
    assert admission.session_request_start(session=a) == admission.Admission(admitted=True)
    waiting_b = admission.session_request_start(session=b)
    assert waiting_b == admission.Admission(admitted=False, place=1, expected_wait_s=live_selectors.DEFAULT_GAME_S)
    assert admission.session_request_start(session=c).place == 2
    assert admission.session_request_start(session=b).place == 1  # asking again keeps the place
    assert waiting_b.to_message() == {"type": "waiting", "place": 1, "expected_wait_s": 600.0}
    assert published == [a.pk]
    assert admission.admission_advance() == []  # the slot is still taken
    assert [(w.session.pk, w.place) for w in admission.waiting_room()] == [(b.pk, 1), (c.pk, 2)]

    live_services.session_interrupt(session_id=a.pk, reason="test: game over")
    assert admission.admission_advance() == [b.pk]
    assert Session.objects.get(pk=b.pk).status == Session.Status.RUNNING
    assert published == [a.pk, b.pk]
    assert [sid for sid, _ in live_state.admission_line()] == [c.pk]


@pytest.mark.django_db(transaction=True)
def test_who_left_loses_their_place_but_a_reload_does_not(redis, small_study, sent, published, one_slot):
    a, b, c = _sessions(small_study, 3)
    admission.session_request_start(session=a)
    admission.session_request_start(session=b)
    admission.session_request_start(session=c)
    abandonment.participant_disconnected(session_id=b.pk, channel=f"tab-{b.pk}")
    live_services.session_interrupt(session_id=a.pk, reason="test: game over")
    assert admission.admission_advance() == [c.pk]  # b is reloading: kept, c goes first
    assert [sid for sid, _ in live_state.admission_line()] == [b.pk]
    live_services.session_interrupt(session_id=c.pk, reason="test: game over")
    assert admission.admission_advance(now=time.time() + admission.GONE_GRACE_S + 1) == []  # b is gone
    assert live_state.admission_line() == []


def test_capacity_setting():
    assert admission.live_capacity({"PERSONALAB_LIVE_CAPACITY": "3"}) == 3
    assert admission.live_capacity({"PERSONALAB_LIVE_SLOTS": "5"}) == 5
    with pytest.raises(ValueError) as err:
        admission.live_capacity({"PERSONALAB_LIVE_CAPACITY": "lots"})
    assert str(err.value) == BAD_NUMBER.format(name="PERSONALAB_LIVE_CAPACITY", value="lots")


def test_expected_wait_spreads_the_line_over_the_slots():
    assert live_selectors.expected_wait_s(place=3, capacity=2, mean_s=100.0) == 150.0


@pytest.mark.django_db(transaction=True)
def test_the_monitor_shows_the_line(redis, small_study, sent, published, one_slot, client, make_user):
    a, b = _sessions(small_study, 2)
    admission.session_request_start(session=a)
    admission.session_request_start(session=b)
    client.force_login(make_user("rita", "researcher"))
    page = client.get("/dashboard/monitor/").content.decode()
    assert "1 of 1 live slots taken" in page
    assert f'<tr data-session="{b.pk}"><td>1</td>' in page and b.participant.code in page
