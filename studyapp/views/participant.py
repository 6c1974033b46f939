"""Participant pages, all under the secret link ``/p/<token>/``, in the study's language.

Every page first asks ``journey.participant_position`` where the participant is and redirects
there if the URL asks for anything else: reopening the link resumes, and nothing can be skipped.
Views only parse the request and call services (writes) and selectors (reads).
"""

from __future__ import annotations

import json
from collections.abc import Callable
from functools import wraps
from typing import Any

from django.http import HttpRequest, HttpResponse, HttpResponseRedirect, JsonResponse
from django.shortcuts import redirect, render
from django.urls import reverse
from django.utils import translation
from django.utils.translation import gettext_lazy, gettext_noop
from django.views.decorators.http import require_GET, require_http_methods, require_POST

from questionnaires import errors as q_errors
from questionnaires import selectors as q_selectors
from questionnaires import services as q_services
from questionnaires.errors import QuestionnaireError
from questionnaires.forms import ConsentForm, DemographicsForm
from questionnaires.instruments import get_instrument
from questionnaires.models import Response
from studyapp.design import selectors
from studyapp.errors import StudyError
from studyapp.journey import consent as participant_services
from studyapp.journey.activity import participant_seen
from studyapp.journey.endings import EndingKind, ending_for
from studyapp.journey.erasure import participant_erase
from studyapp.journey.position import Position, Step, participant_position
from studyapp.journey.selectors import participant_by_token
from studyapp.journey.withdrawal import participant_withdraw
from studyapp.models import Participant

UNKNOWN_LINK = gettext_noop("This link is not valid. Please check it, or contact the researcher who sent it.")
BAD_REQUEST_BODY = gettext_lazy("The request could not be read, so nothing was saved.")
SESSION_POLL_MS = 3000

ParticipantView = Callable[..., HttpResponse]


def participant_view(view: ParticipantView) -> Callable[..., HttpResponse]:
    """Resolve the token (404 page when tampered), switch to the study's language, pass the participant."""

    @wraps(view)
    def wrapped(request: HttpRequest, token: str, *args: Any, **kwargs: Any) -> HttpResponse:
        participant = participant_by_token(token=token)
        if participant is None:
            message = translation.gettext(UNKNOWN_LINK)
            return render(request, "studyapp/participant/unknown_link.html", {"message": message}, status=404)
        translation.activate(participant.study.language)
        request.LANGUAGE_CODE = participant.study.language
        if participant.consent_at is not None:
            participant_seen(participant=participant)
        return view(request, participant, *args, **kwargs)

    return wrapped


def step_url(participant: Participant, position: Position) -> str:
    """The URL of the page for a journey position."""
    token = participant.token
    if position.step == Step.SESSION and position.session is not None:
        return reverse("participant:session", args=[token, position.session.index])
    if position.step == Step.QUESTIONNAIRE and position.session is not None:
        return reverse("participant:questionnaire", args=[token, position.session.index, position.instrument])
    names = {
        Step.WELCOME: "participant:entry", Step.DECLINED: "participant:declined",
        Step.WITHDRAWN: "participant:thanks", Step.DEMOGRAPHICS: "participant:demographics",
        Step.THANKS: "participant:thanks",
    }
    return reverse(names[position.step], args=[token])


def _go(participant: Participant, position: Position) -> HttpResponseRedirect:
    return redirect(step_url(participant, position))


def _context(participant: Participant, position: Position, **extra: Any) -> dict[str, Any]:
    return {"participant": participant, "study": participant.study, "position": position, **extra}


@participant_view
def entry(request: HttpRequest, participant: Participant) -> HttpResponse:
    """The secret link: the welcome page before consent, afterwards wherever the participant is."""
    position = participant_position(participant=participant)
    if position.step != Step.WELCOME:
        return _go(participant, position)
    return render(request, "studyapp/participant/welcome.html", _context(participant, position))


@require_http_methods(["GET", "POST"])
@participant_view
def consent(request: HttpRequest, participant: Participant) -> HttpResponse:
    """The study's consent text; nothing is recorded about the participant before they agree."""
    position = participant_position(participant=participant)
    if position.step != Step.WELCOME:
        return _go(participant, position)
    if request.method == "POST":
        form = ConsentForm(request.POST)
        if form.is_valid():
            if form.cleaned_data["decision"] == "agree":
                participant = participant_services.participant_consent(participant=participant)
            else:
                participant = participant_services.participant_decline(participant=participant)
            return _go(participant, participant_position(participant=participant))
    return render(request, "studyapp/participant/consent.html", _context(participant, position))


@require_GET
@participant_view
def declined(request: HttpRequest, participant: Participant) -> HttpResponse:
    """The polite goodbye after declining consent."""
    position = participant_position(participant=participant)
    if position.step != Step.DECLINED:
        return _go(participant, position)
    return render(request, "studyapp/participant/declined.html", _context(participant, position))


@require_http_methods(["GET", "POST"])
@participant_view
def demographics(request: HttpRequest, participant: Participant) -> HttpResponse:
    """Age, gender and prior robot experience, once, before the first session."""
    position = participant_position(participant=participant)
    if position.step != Step.DEMOGRAPHICS:
        return _go(participant, position)
    form = DemographicsForm(request.POST or None)
    if request.method == "POST" and form.is_valid():
        try:
            participant = participant_services.participant_demographics(
                participant=participant, **form.cleaned_data
            )
        except StudyError as exc:
            form.add_error(None, exc.message)
        else:
            q_services.page_left(participant=participant, view_id=request.POST.get("view", ""))
            return _go(participant, participant_position(participant=participant))
    view = q_services.page_shown(participant=participant, page="demographics") if request.method == "GET" else None
    return render(
        request, "studyapp/participant/demographics.html",
        _context(participant, position, form=form, view_id=view.pk if view else request.POST.get("view", "")),
        status=400 if form.errors else 200,
    )


@require_GET
@participant_view
def session_step(request: HttpRequest, participant: Participant, index: int) -> HttpResponse:
    """The session step of the current session.

    Until the live session arrives (issue 7) this is a waiting page: the experimenter marks the game
    done from the dashboard, and the page polls ``session_status`` and moves on by itself. The live
    part plugs into the template's ``live`` block and can add context here (see LIVE SESSION below).
    """
    position = participant_position(participant=participant)
    if position.step != Step.SESSION or position.session is None or position.session.index != index:
        return _go(participant, position)
    view = q_services.page_shown(participant=participant, page="session", session=position.session)
    context = _context(
        participant, position, session=position.session, view_id=view.pk, poll_ms=SESSION_POLL_MS,
        status_url=reverse("participant:session_status", args=[participant.token, index]),
    )
    # LIVE SESSION: the live-session helper adds its context here (websocket URL, board, 3D viewer)
    # and fills the ``live`` block of templates/studyapp/participant/session.html.
    return render(request, "studyapp/participant/session.html", context)


@require_GET
@participant_view
def session_status(request: HttpRequest, participant: Participant, index: int) -> JsonResponse:
    """What the waiting page polls: the session's status and the page the participant should be on."""
    position = participant_position(participant=participant)
    session = participant.sessions.filter(index=index).first()
    return JsonResponse({
        "status": session.status if session else None,
        "next": step_url(participant, position),
    })


def _questionnaire_context(
    participant: Participant, position: Position, response: Response, view_id: object, error: str = ""
) -> dict[str, Any]:
    instrument = get_instrument(response.instrument)
    names = q_selectors.study_instruments(study=participant.study)
    return _context(
        participant, position, session=position.session, response=response, instrument=instrument,
        title=instrument.title.get(response.language, ""), stem=instrument.stem.get(response.language, ""),
        items=q_selectors.questionnaire_items(response=response, instrument=instrument),
        options=q_selectors.scale_options(instrument=instrument, lang=response.language),
        view_id=view_id, error=error, page_number=names.index(response.instrument) + 1, page_count=len(names),
        answer_url=reverse("participant:answer", args=[participant.token]),
        left_url=reverse("participant:page_left", args=[participant.token]),
    )


@require_http_methods(["GET", "POST"])
@participant_view
def questionnaire(request: HttpRequest, participant: Participant, index: int, instrument: str) -> HttpResponse:
    """One questionnaire after a session: stored order, drafts filled in, submitted exactly once."""
    position = participant_position(participant=participant)
    session = position.session
    if (position.step != Step.QUESTIONNAIRE or session is None or session.index != index
            or position.instrument != instrument):
        return _go(participant, position)
    if request.method == "POST":
        answers = q_services.answers_from_fields(request.POST.lists())
        try:
            if request.POST.get("action") == "save":
                if answers:
                    q_services.answers_save(participant=participant, session=session, instrument=instrument,
                                            answers=answers)
            else:
                q_services.response_submit(participant=participant, session=session, instrument=instrument,
                                           answers=answers, page_view_id=_int_or_none(request.POST.get("view")))
                return _go(participant, participant_position(participant=participant))
        except QuestionnaireError as exc:
            response = q_selectors.response_get(session=session, instrument=instrument)
            if response is None:
                response = q_services.response_open(participant=participant, session=session, instrument=instrument)
            return render(
                request, "questionnaires/questionnaire.html",
                _questionnaire_context(participant, position, response, request.POST.get("view", ""), exc.message),
                status=400,
            )
        return redirect(request.path)
    response, view = q_services.response_show(participant=participant, session=session, instrument=instrument)
    return render(request, "questionnaires/questionnaire.html",
                  _questionnaire_context(participant, position, response, view.pk))


def _int_or_none(raw: object) -> int | None:
    try:
        return int(str(raw))
    except ValueError:
        return None


def _payload(request: HttpRequest) -> dict[str, Any]:
    """The autosave body: JSON from fetch, or form fields from the beacon / a plain form."""
    if request.content_type == "application/json":
        data = json.loads(request.body or b"{}")
        if not isinstance(data, dict):
            raise ValueError("not an object")
        return data
    data: dict[str, Any] = {k: v[0] if len(v) == 1 else v for k, v in request.POST.lists()}
    return data


def _answer_inputs(data: dict[str, Any]) -> list[q_services.AnswerInput]:
    raw = data.get("answers")
    if raw is None:
        raw = [{"item": data.get("item"), "value": data.get("value"), "ms": data.get("ms")}]
    if not isinstance(raw, list) or not all(isinstance(a, dict) for a in raw):
        raise ValueError("answers must be a list of objects")
    return [q_services.AnswerInput(item_id=a.get("item"), value=a.get("value"), ms=a.get("ms")) for a in raw]


@require_POST
@participant_view
def answer(request: HttpRequest, participant: Participant) -> JsonResponse:
    """Autosave: one answer (or a few) the moment it is given; all or nothing, with a clear message."""
    try:
        data = _payload(request)
        inputs = _answer_inputs(data)
    except (ValueError, UnicodeDecodeError):
        return JsonResponse({"ok": False, "error": str(BAD_REQUEST_BODY)}, status=400)
    session = selectors.session_by_id(participant=participant, session_id=data.get("session"))
    try:
        if session is None:  # garbage, unknown or someone else's session: one answer
            raise QuestionnaireError(str(q_errors.WRONG_SESSION))
        saved = q_services.answers_save(participant=participant, session=session,
                                        instrument=str(data.get("instrument", "")), answers=inputs)
    except QuestionnaireError as exc:
        return JsonResponse({"ok": False, "error": exc.message}, status=400)
    return JsonResponse({"ok": True, "saved": [a.item_id for a in saved]})


@require_POST
@participant_view
def page_left(request: HttpRequest, participant: Participant) -> JsonResponse:
    """The beacon a page sends when it is hidden or closed: closes its page view with its duration."""
    view = q_services.page_left(participant=participant, view_id=request.POST.get("view", ""))
    return JsonResponse({"ok": view is not None})


@require_http_methods(["GET", "POST"])
@participant_view
def withdraw(request: HttpRequest, participant: Participant) -> HttpResponse:
    """Withdraw from the study: a confirmation page, then the POST ends the participation."""
    position = participant_position(participant=participant)
    if participant.status != Participant.Status.ACTIVE:
        return _go(participant, position)  # nothing to withdraw from (or already withdrawn)
    if request.method == "POST":
        try:
            participant = participant_withdraw(participant=participant)
        except StudyError:
            pass  # ended meanwhile (another tab): the position below shows where they are
        if request.POST.get("erase") == "1" and participant.status == Participant.Status.WITHDRAWN:
            return _erase_on_withdrawal(request, participant)
        return _go(participant, participant_position(participant=participant))
    return render(request, "studyapp/participant/withdraw.html",
                  _context(participant, position, back_url=step_url(participant, position)))


def _erase_on_withdrawal(request: HttpRequest, participant: Participant) -> HttpResponse:
    """The participant asked for what was recorded to be erased too: their link dies with it, so the
    goodbye is shown here, not at the link."""
    participant_erase(participant=participant, actor=participant_services.participant_actor(participant))
    ending = ending_for(study=participant.study, kind=EndingKind.WITHDRAWN)
    return render(request, "studyapp/participant/ending.html",
                  {"study": participant.study, "ending": ending, "erased": True})


@require_GET
@participant_view
def thanks(request: HttpRequest, participant: Participant) -> HttpResponse:
    """The end: every session done (or the participant withdrew). Never starts a new run."""
    position = participant_position(participant=participant)
    if position.step not in (Step.THANKS, Step.WITHDRAWN):
        return _go(participant, position)
    kind = EndingKind.COMPLETED if position.step == Step.THANKS else EndingKind.WITHDRAWN
    ending = ending_for(study=participant.study, kind=kind, participant=participant)
    return render(request, "studyapp/participant/thanks.html", _context(participant, position, ending=ending))
