"""Dashboard pages for what participants answered: the participant detail, exclusions, marking a game done."""

from __future__ import annotations

from collections.abc import Callable

from django.contrib import messages
from django.http import Http404, HttpRequest, HttpResponse
from django.shortcuts import redirect, render
from django.views.decorators.http import require_POST

from questionnaires import selectors as q_selectors
from questionnaires import services as q_services
from questionnaires.errors import QuestionnaireError
from questionnaires.forms import ExcludeForm
from questionnaires.models import Response
from studyapp import roles
from studyapp.errors import StudyError
from studyapp.journey.erasure import participant_erase as erase_service
from studyapp.journey.sessions import session_start
from studyapp.live import lifecycle as live_services
from studyapp.models import Participant, Session, Study
from studyapp.views.common import study_or_404

GAME_MARKED_DONE = "Session {index}: game marked done; the participant now sees the questionnaire."
RESPONSE_EXCLUDED = "Response excluded: {reason}"
RESPONSE_RESTORED = "Response counts again: {reason}"
ERASED = "Participant {code} was erased: sessions, events, answers, demographics, panel id and link are gone."
ERASE_CONFIRM = "Nothing was erased: type the participant code {code} to confirm the erasure."



def _participant(study: Study, code: str) -> Participant:
    participant = study.participants.select_related("condition").filter(code=code).first()
    if participant is None:
        raise Http404(f"No participant {code!r} in this study.")
    return participant


@roles.role_required(roles.can_watch)
def participant_detail(request: HttpRequest, slug: str, code: str) -> HttpResponse:
    """Per session: questionnaire status, answers in shown order, scores, flags, exclusion.

    Demographics and the answers themselves are researchers' data: wizards and observers see the
    sessions' status (and wizards the game-done control) but no answer, score or demographic."""
    study = study_or_404(slug)
    participant = _participant(study, code)
    return render(
        request,
        "studyapp/participant_detail.html",
        {
            "study": study,
            "participant": participant,
            "sessions": q_selectors.participant_detail(participant=participant),
            "can_design": roles.can_design(request.user),
            "can_run": roles.can_run(request.user),
            "exclude_form": ExcludeForm(),
        },
    )


def _exclusion_change(request: HttpRequest, slug: str, code: str, response_id: int,
                      change: Callable[..., Response], done: str) -> HttpResponse:
    """Exclude or restore one of this participant's responses, with a reason; back to the detail page."""
    study = study_or_404(slug)
    participant = _participant(study, code)
    response = Response.objects.filter(pk=response_id, session__participant=participant).first()
    if response is None:
        raise Http404("No such response.")
    form = ExcludeForm(request.POST)
    reason = form.cleaned_data["reason"] if form.is_valid() else ""
    try:
        change(response=response, reason=reason, actor=request.user)
    except QuestionnaireError as exc:
        messages.error(request, exc.message)
    else:
        messages.success(request, done.format(reason=reason))
    return redirect("dashboard:participant_detail", slug=slug, code=code)


@require_POST
@roles.role_required(roles.can_design)
def response_exclude(request: HttpRequest, slug: str, code: str, response_id: int) -> HttpResponse:
    """Exclude one response from the analysis, with a reason (researchers only; kept, never deleted)."""
    return _exclusion_change(request, slug, code, response_id, q_services.response_exclude, RESPONSE_EXCLUDED)


@require_POST
@roles.role_required(roles.can_design)
def response_restore(request: HttpRequest, slug: str, code: str, response_id: int) -> HttpResponse:
    """Count an excluded response again, with a reason (the exclusion stays in the audit log)."""
    return _exclusion_change(request, slug, code, response_id, q_services.response_restore, RESPONSE_RESTORED)


@require_POST
@roles.role_required(roles.can_run)
def session_game_done(request: HttpRequest, slug: str, code: str, index: int) -> HttpResponse:
    """The placeholder for the live game: the experimenter marks the session's game as done."""
    study = study_or_404(slug)
    participant = _participant(study, code)
    session = participant.sessions.filter(index=index).first()
    if session is None:
        raise Http404("No such session.")
    try:
        if session.status == Session.Status.SCHEDULED:
            session = session_start(session=session)
        live_services.session_finish_game(session=session, actor=request.user)
    except StudyError as exc:
        messages.error(request, exc.message)
    else:
        messages.success(request, GAME_MARKED_DONE.format(index=index))
    return redirect("dashboard:participant_detail", slug=slug, code=code)


@require_POST
@roles.role_required(roles.can_design)
def participant_erase(request: HttpRequest, slug: str, code: str) -> HttpResponse:
    """Erase a participant on request, once the code is typed to confirm (researchers only; audited)."""
    study = study_or_404(slug)
    participant = _participant(study, code)
    if request.POST.get("confirm", "").strip() != participant.code:
        messages.error(request, ERASE_CONFIRM.format(code=participant.code))
        return redirect("dashboard:participant_detail", slug=slug, code=code)
    try:
        erase_service(participant=participant, actor=request.user)
    except StudyError as exc:
        messages.error(request, exc.message)
    else:
        messages.success(request, ERASED.format(code=participant.code))
    return redirect("dashboard:participant_detail", slug=slug, code=code)
