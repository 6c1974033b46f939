"""The experimenter dashboard: studies, their balance, participants and enrollment."""

from __future__ import annotations

import segno
from django.conf import settings
from django.contrib import messages
from django.http import Http404, HttpRequest, HttpResponse, HttpResponseNotAllowed
from django.shortcuts import redirect, render
from django.urls import reverse
from django.views.decorators.http import require_POST

from questionnaires import selectors as q_selectors
from questionnaires.instruments import researcher_label
from studyapp import roles
from studyapp.design import selectors, services
from studyapp.design.forms import EnrollForm, StudyCreateForm
from studyapp.design.services import PAPER_CONDITIONS
from studyapp.errors import StudyError
from studyapp.journey.public_link import panel_param, study_join_link_set
from studyapp.models import Study
from studyapp.views.common import study_or_404


def absolute_link(request: HttpRequest, path: str) -> str:
    """A link for participants: from the public URL online, else from the address the request used."""
    public = getattr(settings, "PUBLIC_SITE", None)
    return public.absolute(path) if public is not None else request.build_absolute_uri(path)


def participant_link(request: HttpRequest, token: str) -> str:
    """The absolute secret link a participant opens."""
    return absolute_link(request, reverse("participant:entry", args=[token]))


@roles.role_required(roles.can_watch)
def study_list(request: HttpRequest) -> HttpResponse:
    """All studies at a glance."""
    return render(
        request,
        "studyapp/study_list.html",
        {"studies": selectors.study_list(), "can_design": roles.can_design(request.user)},
    )


@roles.role_required(roles.can_design)
def study_create(request: HttpRequest) -> HttpResponse:
    """Create a study: the paper's design unless custom personalities are given."""
    form = StudyCreateForm(request.POST or None)
    if request.method == "POST" and form.is_valid():
        data = form.cleaned_data
        try:
            study = services.study_create(
                name=data["name"],
                slug=data["slug"],
                language=data["language"],
                conditions=[c for c in PAPER_CONDITIONS if c.key in data["conditions"]],
                personalities=data["personalities"],
                sessions_per_participant=data["sessions_per_participant"],
                participants_per_condition=data["participants_per_condition"],
                seed=data["seed"],
                consent_text=data["consent_text"],
                created_by=request.user,
                instruments=data["instruments"],
                webcam=data["webcam"],
                pole_rule=data["pole_rule"],
                memory_persistence=data["memory_persistence"],
                self_correction=data["self_correction"],
                dominance_rule=data["dominance_rule"],
            )
        except StudyError as exc:
            form.add_error(None, exc.message)
        else:
            messages.success(request, f"Study {study.name!r} created with its schedule.")
            return redirect("dashboard:study_detail", slug=study.slug)
    return render(request, "studyapp/study_create.html", {"form": form}, status=400 if form.errors else 200)


@roles.role_required(roles.can_watch)
def study_detail(request: HttpRequest, slug: str) -> HttpResponse:
    """Design, conditions and the balance table (personality × session position)."""
    study = study_or_404(slug)
    return render(
        request,
        "studyapp/study_detail.html",
        {
            "study": study,
            "balance": selectors.study_balance(study=study),
            "can_design": roles.can_design(request.user),
            "enroll_form": EnrollForm(),
            "instruments": [researcher_label(name) for name in q_selectors.study_instruments(study=study)],
            **_join_link(request, study),
        },
    )


def _join_link(request: HttpRequest, study: Study) -> dict[str, str]:
    """The public link as participants open it (absolute, from the public URL online) and its QR code."""
    if not (study.join_enabled and study.join_code):
        return {}
    url = absolute_link(request, reverse("join", args=[study.join_code]))
    return {"join_url": url, "join_qr": segno.make(url, error="m").svg_inline(scale=4, title="QR code"),
            "panel_param": panel_param(study)}


@require_POST
@roles.role_required(roles.can_design)
def study_join_link(request: HttpRequest, slug: str) -> HttpResponse:
    """Turn the public link on or off, or rotate it."""
    study = study_or_404(slug)
    op = request.POST.get("op", "")
    if op not in ("on", "off", "rotate"):
        messages.error(request, f"Unknown public-link action {op!r}.")
    else:
        study_join_link_set(study=study, enabled=op != "off", rotate=op == "rotate", actor=request.user)
        messages.success(request, {"on": "The public link is on.", "off": "The public link is off.",
                                   "rotate": "The public link has a new address; the old one no longer works."}[op])
    return redirect("dashboard:study_detail", slug=study.slug)


@require_POST
@roles.role_required(roles.can_design)
def study_status(request: HttpRequest, slug: str) -> HttpResponse:
    """Open or close enrollment."""
    study = study_or_404(slug)
    status = request.POST.get("status", "")
    if status not in Study.Status.values:
        messages.error(request, f"Unknown study status {status!r}.")
    else:
        services.study_set_status(study=study, status=status, actor=request.user)
        messages.success(request, f"Study is now {status}.")
    return redirect("dashboard:study_detail", slug=study.slug)


@roles.role_required(roles.can_watch)
def participant_list(request: HttpRequest, slug: str) -> HttpResponse:
    """Each participant's schedule and status; no links (a researcher reveals one on purpose)."""
    study = study_or_404(slug)
    flags = q_selectors.participant_flags(study=study)
    participants = [(p, flags.get(p.pk)) for p in selectors.participant_list(study=study)]
    return render(
        request,
        "studyapp/participant_list.html",
        {"study": study, "participants": participants, "can_design": roles.can_design(request.user)},
    )


@require_POST
@roles.role_required(roles.can_design)
def participant_link_reveal(request: HttpRequest, slug: str, code: str) -> HttpResponse:
    """Show one participant's secret link again (researchers only; audited)."""
    study = study_or_404(slug)
    participant = study.participants.filter(code=code).first()
    if participant is None:
        raise Http404(f"No participant {code!r} in this study.")
    token = services.participant_link_reveal(participant=participant, actor=request.user)
    return render(request, "studyapp/participant_link.html",
                  {"study": study, "participant": participant, "link": participant_link(request, token)})


@roles.role_required(roles.can_design)
def participant_enroll(request: HttpRequest, slug: str) -> HttpResponse:
    """Enroll a participant and show the link to send them."""
    if request.method != "POST":
        return HttpResponseNotAllowed(["POST"])
    study = study_or_404(slug)
    form = EnrollForm(request.POST)
    if not form.is_valid():
        messages.error(request, "The enrollment form was invalid: " + form.errors.as_text())
        return redirect("dashboard:study_detail", slug=study.slug)
    try:
        participant = services.participant_enroll(
            study=study, code=form.cleaned_data["code"], pilot=form.cleaned_data["pilot"], actor=request.user
        )
    except StudyError as exc:
        messages.error(request, exc.message)
        return render(
            request,
            "studyapp/study_detail.html",
            {
                "study": study,
                "balance": selectors.study_balance(study=study),
                "can_design": True,
                "enroll_form": form,
            },
            status=409,
        )
    return render(
        request,
        "studyapp/enrolled.html",
        {"study": study, "participant": participant, "link": participant_link(request, participant.token)},
    )
