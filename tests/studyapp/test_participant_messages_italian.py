"""Every message a participant can get from the server (not from a template; the questionnaire's
refusals are lazy translations already, tested with them) exists in Italian, and
the public link's pages show it in the study's (or, without a study, the browser's) language."""

from __future__ import annotations

import pytest
from django.utils import translation

from studyapp.design import services
from studyapp.journey import public_link
from studyapp.journey.public_link import study_join_link_set
from studyapp.live import consumers, inputs, lifecycle
from studyapp.models import Panel, Study
from studyapp.views import live as live_views
from studyapp.views import participant as participant_views

PARTICIPANT_FACING = [
    public_link.LINK_NOT_ACTIVE, public_link.PANEL_ID_MISSING, public_link.PANEL_ID_TOO_LONG,
    participant_views.UNKNOWN_LINK, live_views.WAV_UNAVAILABLE, lifecycle.LAUNCH_QUEUE_DOWN,
    consumers.ERR_BAD_MESSAGE, consumers.ERR_NO_SESSION, inputs.MOVE_NOT_RUNNING, inputs.MOVE_PAUSED,
    inputs.MOVE_NOT_YOUR_TURN, inputs.MOVE_BAD_CELL, inputs.MOVE_CELL_TAKEN,
]


@pytest.mark.parametrize("message", PARTICIPANT_FACING, ids=lambda m: str(m)[:40])
def test_each_participant_message_has_an_italian_translation(message):
    with translation.override("it"):
        assert translation.gettext(str(message)) != str(message)


def test_an_inactive_link_speaks_the_browsers_language(client, db):
    page = client.get("/join/no-such-code/", HTTP_ACCEPT_LANGUAGE="it")
    with translation.override("it"):
        assert page.status_code == 404 and translation.gettext(public_link.LINK_NOT_ACTIVE) in page.content.decode()


def test_a_missing_panel_id_is_explained_in_the_studys_language(client, db):
    s = services.study_create(name="Studio", slug="studio", seed=3, status=Study.Status.OPEN, language="it",
                              sessions_per_participant=1, participants_per_condition=2)
    Study.objects.filter(pk=s.pk).update(panel=Panel.PROLIFIC)
    s = study_join_link_set(study=Study.objects.get(pk=s.pk), enabled=True, actor="tester")
    page = client.get(f"/join/{s.join_code}/")
    with translation.override("it"):
        expected = translation.gettext(public_link.PANEL_ID_MISSING).format(panel="Prolific")
    assert page.status_code == 400 and expected in page.content.decode().replace("&#x27;", "'")
