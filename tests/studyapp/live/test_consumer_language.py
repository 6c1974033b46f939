"""The game's websocket speaks the study's language: refusals and errors reach an Italian
participant in Italian (websockets pass no locale middleware, so the consumer translates)."""

from __future__ import annotations

import pytest
from channels.testing import WebsocketCommunicator
from django.utils import translation

from studyapp.live import consumers
from studyapp.live import inputs as live_inputs
from studyapp.models import Study
from tests.studyapp.live.test_consumers import app

pytestmark = [pytest.mark.django_db(transaction=True), pytest.mark.anyio]


@pytest.fixture
def anyio_backend():
    return "asyncio"


@pytest.fixture(autouse=True)
def memory_layer(settings):
    settings.CHANNEL_LAYERS = {"default": {"BACKEND": "channels.layers.InMemoryChannelLayer"}}


@pytest.fixture
def italian(participant):
    Study.objects.filter(pk=participant.study_id).update(language="it")
    return participant


async def test_an_italian_participant_reads_refusals_in_italian(redis, italian, sent):
    comm = WebsocketCommunicator(app(), f"/ws/p/{italian.token}/session/")
    connected, _ = await comm.connect()
    assert connected
    assert (await comm.receive_json_from())["type"] == "hello"
    await comm.send_json_to({"type": "move", "cell": 4})
    refused = (await comm.receive_json_from())["message"]
    await comm.send_json_to({"type": "what"})
    error = (await comm.receive_json_from())["message"]
    await comm.disconnect()
    with translation.override("it"):
        assert refused == translation.gettext(live_inputs.MOVE_NOT_RUNNING) != live_inputs.MOVE_NOT_RUNNING
        assert error == translation.gettext(consumers.ERR_BAD_MESSAGE) != consumers.ERR_BAD_MESSAGE
