"""The public study link ``/join/<code>/``: welcome and consent, then the person's own secret link.

Nothing is written before consent. The same browser coming back finds its participant through a
signed cookie; the same panel id through the participant it is stored on. A tampered cookie is
simply ignored (a new visitor).
"""

from __future__ import annotations

from django.http import HttpRequest, HttpResponse
from django.shortcuts import redirect, render
from django.urls import reverse
from django.utils import translation
from django.utils.translation import gettext_lazy
from django.views.decorators.http import require_http_methods

from questionnaires.forms import ConsentForm
from studyapp.errors import StudyError
from studyapp.journey.endings import EndingKind, ending_for
from studyapp.journey.public_link import (
    LINK_NOT_ACTIVE,
    Arrival,
    StudyClosedError,
    arrival_from_query,
    participant_join,
    participant_of_arrival,
    study_by_join_code,
)
from studyapp.models import Participant, Study

COOKIE_SALT = "personalab.join"
MIN_WIDTH, MIN_HEIGHT = 900, 560  # the board and the 3D view side by side
CHOOSE_CONSENT = gettext_lazy("Please choose whether you agree to take part.")
DEVICE_CHECK_FIRST = gettext_lazy("Please finish the device check above before giving your consent.")
COOKIE_MAX_AGE_S = 90 * 24 * 3600


def _cookie_name(study: Study) -> str:
    return f"pl_join_{study.pk}"


def _returning(request: HttpRequest, study: Study) -> Participant | None:
    """The participant this browser joined as (signed cookie), if it is still theirs."""
    token = request.get_signed_cookie(_cookie_name(study), default=None, salt=COOKIE_SALT)
    if not token:
        return None
    return study.participants.filter(token=token).first()


def _to_participant(request: HttpRequest, study: Study, participant: Participant) -> HttpResponse:
    response = redirect(reverse("participant:entry", args=[participant.token]))
    response.set_signed_cookie(_cookie_name(study), participant.token, salt=COOKIE_SALT, max_age=COOKIE_MAX_AGE_S,
                               httponly=True, samesite="Lax", secure=request.is_secure())
    return response


def _ending(request: HttpRequest, study: Study, kind: EndingKind, status: int = 200) -> HttpResponse:
    ending = ending_for(study=study, kind=kind)
    return render(request, "studyapp/participant/ending.html", {"study": study, "ending": ending}, status=status)


def _inactive(request: HttpRequest) -> HttpResponse:
    """An unknown, disabled or rotated code: nothing is written (in the browser's language, en or it)."""
    return render(request, "studyapp/participant/unknown_link.html",
                  {"message": translation.gettext(LINK_NOT_ACTIVE)}, status=404)


def _full(study: Study) -> bool:
    return study.status != Study.Status.OPEN


@require_http_methods(["GET", "POST"])
def join(request: HttpRequest, code: str) -> HttpResponse:
    """Arrival (GET: welcome + consent) and consent (POST: the slot is taken here, or not at all)."""
    study = study_by_join_code(code=code)
    if study is None:
        return _inactive(request)
    translation.activate(study.language)
    request.LANGUAGE_CODE = study.language
    returning = _returning(request, study)
    if returning is not None:
        return _to_participant(request, study, returning)
    try:
        arrival = arrival_from_query(study=study, query=request.GET)
    except StudyError as exc:
        return render(request, "studyapp/participant/unknown_link.html", {"message": exc.message}, status=400)
    known = participant_of_arrival(study=study, arrival=arrival)
    if known is not None:
        return _to_participant(request, study, known)
    if _full(study):
        return _ending(request, study, EndingKind.FULL)
    if request.method == "POST":
        return _decide(request, study, arrival)
    return _join_page(request, study)


def _join_page(request: HttpRequest, study: Study, error: str = "", status: int = 200) -> HttpResponse:
    """Welcome, device check (sound when the robot may speak, camera when the study uses it), consent."""
    return render(request, "studyapp/participant/join.html", {
        "study": study, "query": request.GET.urlencode(), "error": error, "min_width": MIN_WIDTH,
        "min_height": MIN_HEIGHT, "needs_audio": study.conditions.filter(verbal=True).exists(),
    }, status=status)


def _decide(request: HttpRequest, study: Study, arrival: Arrival) -> HttpResponse:
    form = ConsentForm(request.POST)
    if not form.is_valid():
        return _join_page(request, study, str(CHOOSE_CONSENT), status=400)
    if form.cleaned_data["decision"] != "agree":
        return _ending(request, study, EndingKind.DECLINED)
    if request.POST.get("device_check") != "passed":
        return _join_page(request, study, str(DEVICE_CHECK_FIRST), status=400)
    try:
        participant = participant_join(study=study, arrival=arrival)
    except StudyClosedError:
        return _ending(request, study, EndingKind.FULL)
    return _to_participant(request, study, participant)


def join_ending(request: HttpRequest, code: str, kind: str) -> HttpResponse:
    """An ending reached before consent (e.g. the device check screened the person out)."""
    study = study_by_join_code(code=code)
    if study is None or kind not in (EndingKind.SCREENED_OUT, EndingKind.DECLINED):
        return _inactive(request)
    translation.activate(study.language)
    return _ending(request, study, EndingKind(kind))
