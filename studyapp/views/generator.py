"""The Personality Generator's first training as the dashboard shows it: progress, failure, retry."""

from __future__ import annotations

from django.contrib import messages
from django.http import HttpRequest, HttpResponse, JsonResponse
from django.shortcuts import redirect
from django.utils.http import url_has_allowed_host_and_scheme
from django.views.decorators.http import require_GET, require_POST

from studyapp import roles
from studyapp.infra.model_job import training_enqueue
from studyapp.infra.model_training import model_readiness

TRAINING = "The robot's Personality Generator is being trained: {percent} % ({left}). Sessions started now wait for it."
QUEUED = "The robot's Personality Generator will be trained as soon as a worker is free; sessions wait for it."
FAILED = ("Training the robot's Personality Generator failed: {error}. Until it is trained, participants are told "
          "the robot is not available.")
ABSENT = "The robot's Personality Generator is not trained yet; participants are told the robot is not available."
RETRY_QUEUED = "The Personality Generator's training was queued again."


def _left(eta_s: float | None) -> str:
    if eta_s is None:
        return "estimating the time left"
    if eta_s < 60:
        return "less than a minute left"
    return f"about {round(eta_s / 60)} min left"


def generator_banner_state() -> dict[str, object]:
    """What the banner says, in words: nothing once the model is ready."""
    state, status = model_readiness()
    text = ""
    if state == "training" and status is not None and status.state == "queued":
        text = QUEUED
    elif state == "training" and status is not None:
        text = TRAINING.format(percent=round(100 * status.fraction), left=_left(status.eta_s))
    elif state == "failed" and status is not None:
        text = FAILED.format(error=status.error or "no reason was recorded")
    elif state == "absent":
        text = ABSENT
    return {"state": state, "text": text, "fraction": status.fraction if status else 0.0,
            "retry": state in ("failed", "absent")}


@require_GET
@roles.role_required(roles.can_watch)
def generator_status(request: HttpRequest) -> JsonResponse:
    """The banner polls this while the model trains."""
    return JsonResponse(generator_banner_state())


@require_POST
@roles.role_required(roles.can_design)
def generator_retry(request: HttpRequest) -> HttpResponse:
    """Queue the training again after a failure (one at a time: a running one is kept)."""
    status = training_enqueue()
    if status is not None and status.state == "failed":
        messages.error(request, FAILED.format(error=status.error))
    else:
        messages.success(request, RETRY_QUEUED)
    back = request.POST.get("next", "")
    if not url_has_allowed_host_and_scheme(back, allowed_hosts={request.get_host()}):
        back = "/dashboard/"
    return redirect(back)
