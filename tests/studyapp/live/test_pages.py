"""The live pages: the participant's game page, the WAV fallback, the monitor's role matrix."""

from __future__ import annotations

import pytest
from django.urls import reverse

from studyapp.live import record
from studyapp.models import Session

pytestmark = pytest.mark.django_db


def test_the_session_step_is_the_live_game(client, participant):
    resp = client.get(reverse("participant:session", args=[participant.token, 1]))
    assert resp.status_code == 200
    html = resp.content.decode()
    assert 'id="live-session"' in html and f'/ws/p/{participant.token}/session/' in html
    assert f"/p/{participant.token}/viewer/" in html and "js/session.js" in html
    assert "data-status-url" in html  # the page still moves on by itself when the game is over


def test_speech_wav_fallback(client, participant, redis, sent):
    session = participant.sessions.get()
    row = record.event_record(session_id=session.pk, kind="speech", t=1.0, payload={
        "text": "Your turn.", "lang": "en-GB", "volume": 1.0, "rate": 1.1, "pitch": 1.15})
    resp = client.get(reverse("participant:speech_wav", args=[participant.token, row.seq]))
    from cognition.speech.voice import espeak_available

    if espeak_available():
        assert resp.status_code == 200 and resp["Content-Type"] == "audio/wav" and resp.content[:4] == b"RIFF"
    else:
        assert resp.status_code == 503
    assert client.get(reverse("participant:speech_wav", args=["nope", row.seq])).status_code == 404
    assert client.get(reverse("participant:speech_wav", args=[participant.token, row.seq + 5])).status_code == 404


@pytest.mark.parametrize("role,status,controls", [
    (None, 403, False), ("observer", 200, False), ("wizard", 200, True), ("researcher", 200, True),
])
def test_monitor_role_matrix(client, make_user, participant, role, status, controls):
    session = participant.sessions.get()
    Session.objects.filter(pk=session.pk).update(status=Session.Status.RUNNING)
    make_user("u", role)
    client.login(username="u", password="pw-for-tests-123")
    index = client.get(reverse("dashboard:monitor"))
    detail = client.get(reverse("dashboard:monitor_session", args=[session.pk]))
    assert index.status_code == detail.status_code == status
    if status == 200:
        assert participant.code in index.content.decode()
        assert ('id="m-controls"' in detail.content.decode()) is controls


def test_monitor_needs_login(client, participant):
    resp = client.get(reverse("dashboard:monitor"))
    assert resp.status_code == 302 and resp["Location"].startswith(reverse("login"))
    assert client.get(reverse("dashboard:monitor_session", args=[999999])).status_code == 302
