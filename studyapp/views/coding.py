"""The thematic coding page: read the open answers (optionally blind), code them, edit the codebook."""

from __future__ import annotations

from urllib.parse import urlencode

from django.contrib import messages
from django.http import HttpRequest, HttpResponse
from django.shortcuts import redirect, render
from django.urls import reverse
from django.views.decorators.http import require_POST

from studyapp import roles
from studyapp.data.coding import selectors as coding_selectors
from studyapp.data.coding import services as coding_services
from studyapp.data.forms import AssignForm, CodeForm, CodingViewForm
from studyapp.errors import StudyError
from studyapp.models import CodebookEntry, Session, Study
from studyapp.views.common import study_or_404

BAD_FORM = "The form was incomplete."
NO_SUCH_CODE = "There is no such code in this study's codebook."
CODE_DELETED = "Code {code!r} removed from the codebook."



def _back(study: Study, request: HttpRequest) -> HttpResponse:
    """Back to the coding page in the same view state (rebuilt from validated fields, never a raw URL)."""
    state = CodingViewForm(request.POST).state()
    if state["mode"] == "one" and request.POST.get("advance"):
        state["i"] = int(state["i"]) + 1  # "assign and next": the coder moves on without a click
    query = {k: ("1" if v is True else v) for k, v in state.items() if v not in (False, None)}
    return redirect(reverse("dashboard:coding", args=[study.slug]) + "?" + urlencode(query))


@roles.role_required(roles.can_design)
def coding(request: HttpRequest, slug: str) -> HttpResponse:
    """The answers (all, or one at a time), their codes, and the codebook with counts."""
    study = study_or_404(slug)
    state = CodingViewForm(request.GET).state()
    page = coding_selectors.coding_page(study=study, blind=bool(state["blind"]), include_pilot=bool(state["pilot"]),
                                        one=state["mode"] == "one", position=int(state["i"]))
    return render(request, "studyapp/data/coding.html", {
        "study": study, "page": page, "state": state, "codebook": coding_selectors.codebook(study=study),
        "code_form": CodeForm(),
        "themes": coding_selectors.theme_preview(study=study, include_pilot=bool(state["pilot"]))
        if state["themes"] else None,
    })


@require_POST
@roles.role_required(roles.can_design)
def code_save(request: HttpRequest, slug: str) -> HttpResponse:
    """Create a code, or (if it exists) change its label, category and opposite."""
    study = study_or_404(slug)
    form = CodeForm(request.POST)
    if not form.is_valid() or not form.cleaned_data["code"]:
        messages.error(request, BAD_FORM)
        return _back(study, request)
    data = form.cleaned_data
    existing = coding_selectors.code_of_study(study=study, code=data["code"].strip().lower())
    try:
        if existing is None:
            coding_services.code_create(study=study, code=data["code"], label=data["label"],
                                        category=data["category"], opposite=data["opposite"], actor=request.user)
        else:
            coding_services.code_update(entry=existing, label=data["label"], category=data["category"],
                                        opposite=data["opposite"], actor=request.user)
    except StudyError as exc:
        messages.error(request, exc.message)
    return _back(study, request)


@require_POST
@roles.role_required(roles.can_design)
def code_delete(request: HttpRequest, slug: str) -> HttpResponse:
    """Remove a code that was never given (one that was is refused, with what to do)."""
    study = study_or_404(slug)
    form = CodeForm(request.POST)
    entry = (coding_selectors.code_of_study(study=study, code=form.cleaned_data["code"].strip().lower())
             if form.is_valid() and form.cleaned_data["code"] else None)
    if entry is None:
        messages.error(request, NO_SUCH_CODE)
        return _back(study, request)
    try:
        coding_services.code_delete(entry=entry, actor=request.user)
        messages.success(request, CODE_DELETED.format(code=entry.code))
    except StudyError as exc:
        messages.error(request, exc.message)
    return _back(study, request)


def _assign_args(request: HttpRequest, study: Study) -> tuple[Session, CodebookEntry] | None:
    form = AssignForm(request.POST)
    if not form.is_valid():
        return None
    session = coding_selectors.session_of_study(study=study, session_id=form.cleaned_data["session"])
    entry = coding_selectors.code_of_study(study=study, code=form.cleaned_data["code"])
    if session is None or entry is None:
        return None
    return session, entry


@require_POST
@roles.role_required(roles.can_design)
def code_assign(request: HttpRequest, slug: str) -> HttpResponse:
    """Give a code to an open answer."""
    study = study_or_404(slug)
    args = _assign_args(request, study)
    if args is None:
        messages.error(request, BAD_FORM)
        return _back(study, request)
    try:
        coding_services.code_assign(session=args[0], entry=args[1], coder=request.user)
    except StudyError as exc:
        messages.error(request, exc.message)
    return _back(study, request)


@require_POST
@roles.role_required(roles.can_design)
def code_unassign(request: HttpRequest, slug: str) -> HttpResponse:
    """Take a code back from an open answer."""
    study = study_or_404(slug)
    args = _assign_args(request, study)
    if args is None:
        messages.error(request, BAD_FORM)
        return _back(study, request)
    coding_services.code_unassign(session=args[0], entry=args[1], coder=request.user)
    return _back(study, request)
