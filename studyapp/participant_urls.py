"""Participant pages, all under the secret link ``/p/<token>/``."""

from __future__ import annotations

from django.urls import path

from studyapp.views import live, participant

app_name = "participant"

urlpatterns = [
    path("<str:token>/", participant.entry, name="entry"),
    path("<str:token>/consent/", participant.consent, name="consent"),
    path("<str:token>/declined/", participant.declined, name="declined"),
    path("<str:token>/about-you/", participant.demographics, name="demographics"),
    path("<str:token>/session/<int:index>/", participant.session_step, name="session"),
    path("<str:token>/session/<int:index>/status/", participant.session_status, name="session_status"),
    path("<str:token>/session/<int:index>/q/<slug:instrument>/", participant.questionnaire, name="questionnaire"),
    path("<str:token>/answer/", participant.answer, name="answer"),
    path("<str:token>/page-left/", participant.page_left, name="page_left"),
    path("<str:token>/thanks/", participant.thanks, name="thanks"),
    path("<str:token>/withdraw/", participant.withdraw, name="withdraw"),
    path("<str:token>/speech/<int:seq>.wav", live.speech_wav, name="speech_wav"),
]
