"""Participant-side live views that are not the websocket: the spoken sentence as a WAV file."""

from __future__ import annotations

from django.http import Http404, HttpRequest, HttpResponse
from django.utils import translation
from django.utils.translation import gettext_noop
from django.views.decorators.http import require_GET

from cognition.parameters import BehaviourParameters
from studyapp.journey.selectors import participant_by_token
from studyapp.live import selectors as live_selectors

WAV_UNAVAILABLE = gettext_noop("The recorded voice is not available on this server; the text is shown instead.")


@require_GET
def speech_wav(request: HttpRequest, token: str, seq: int) -> HttpResponse:
    """espeak-ng's rendering of a stored sentence, for browsers without a speech voice."""
    from cognition.speech.voice import SpeechSynthesisError, synthesize_wav

    participant = participant_by_token(token=token)
    if participant is None:
        raise Http404
    event = live_selectors.speech_event_of_participant(participant=participant, seq=seq)
    if event is None:
        raise Http404
    payload = event.payload
    level = "high" if payload["volume"] >= 0.95 else "low" if payload["volume"] <= 0.55 else "mid"
    try:
        wav = synthesize_wav(payload["text"], BehaviourParameters(volume=level),
                             language=participant.study.language)  # type: ignore[arg-type]
    except SpeechSynthesisError:
        with translation.override(participant.study.language):
            message = translation.gettext(WAV_UNAVAILABLE)
        return HttpResponse(message, status=503, content_type="text/plain; charset=utf-8")
    response = HttpResponse(wav, content_type="audio/wav")
    response["Cache-Control"] = "private, max-age=3600"
    return response
