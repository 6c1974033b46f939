"""The Data page: start an export or a report job, poll it, download or read what it wrote."""

from __future__ import annotations

from uuid import UUID

from django.contrib import messages
from django.forms import Form
from django.http import FileResponse, Http404, HttpRequest, HttpResponse, JsonResponse
from django.shortcuts import redirect, render
from django.urls import reverse
from django.views.decorators.clickjacking import xframe_options_sameorigin
from django.views.decorators.http import require_GET, require_POST

from studyapp import roles
from studyapp.audit.services import audit_record
from studyapp.data import jobs
from studyapp.data.forms import ExportJobForm, PilotJobForm, PowerJobForm, ReportJobForm
from studyapp.models import Study
from studyapp.views.common import study_or_404

# The report is generated from participants' text: shown inline, it may run nothing and load nothing.
REPORT_CSP = "default-src 'none'; img-src data:; style-src 'unsafe-inline'; base-uri 'none'; form-action 'none'"
INLINE_TYPES = {".html": "text/html; charset=utf-8", ".pdf": "application/pdf", ".png": "image/png"}



def _job(study: Study, job_id: UUID) -> jobs.JobStatus:
    status = jobs.job_status(job_id=str(job_id))
    if status is None or status.study != study.slug:
        raise Http404("No such job for this study.")
    return status


def _job_json(study: Study, status: jobs.JobStatus) -> dict[str, object]:
    def url(name: str, inline: bool = False) -> str:
        base = reverse("dashboard:job_file", args=[study.slug, status.id, name])
        return base + ("?inline=1" if inline else "")

    files = [{"name": n, "url": url(n)} for n in status.files]
    shown = next((n for n in (jobs.HTML_NAME, jobs.CURVE_NAME) if n in status.files), "")
    view = url(shown, inline=True) if shown else ""
    return {"id": status.id, "kind": status.kind, "state": status.state, "fraction": status.fraction,
            "message": status.message, "error": status.error, "done": status.done, "files": files,
            "view_url": view, "result": status.result,
            "status_url": reverse("dashboard:job_status", args=[study.slug, status.id])}


def _wants_json(request: HttpRequest) -> bool:
    return request.headers.get("X-Requested-With") == "fetch" or "application/json" in request.headers.get(
        "Accept", "")


@roles.role_required(roles.can_design)
def data_page(request: HttpRequest, slug: str) -> HttpResponse:
    """Export and report forms and the study's recent jobs."""
    study = study_or_404(slug)
    recent = [_job_json(study, s) for s in jobs.study_jobs(study=study)]
    return render(request, "studyapp/data/data.html", {
        "study": study, "export_form": ExportJobForm(), "report_form": ReportJobForm(), "pilot_form": PilotJobForm(),
        "power_form": PowerJobForm(),
        "jobs": recent,
    })


def _started(request: HttpRequest, study: Study, status: jobs.JobStatus) -> HttpResponse:
    if _wants_json(request):
        return JsonResponse(_job_json(study, status), status=202)
    return redirect("dashboard:data", slug=study.slug)


def _refused(request: HttpRequest, study: Study, form: Form, what: str) -> HttpResponse:
    """An invalid job form: the problems in plain words (JSON 400, or a message on the page)."""
    problems = "; ".join(f"{field}: {message}" for field, errors in form.errors.items() for message in errors)
    if _wants_json(request):
        return JsonResponse({"error": problems}, status=400)
    messages.error(request, f"The {what} form was invalid: {problems}")
    return redirect("dashboard:data", slug=study.slug)


@require_POST
@roles.role_required(roles.can_design)
def export_start(request: HttpRequest, slug: str) -> HttpResponse:
    """Queue an export job (zip download when done)."""
    study = study_or_404(slug)
    form = ExportJobForm(request.POST)
    form.is_valid()
    status = jobs.export_enqueue(study=study, include_pilot=form.cleaned_data.get("include_pilot", False),
                                 include_excluded=form.cleaned_data.get("include_excluded", False),
                                 user=request.user)
    return _started(request, study, status)


@require_POST
@roles.role_required(roles.can_design)
def report_start(request: HttpRequest, slug: str) -> HttpResponse:
    """Queue a report job (report.html to read, everything else to download)."""
    study = study_or_404(slug)
    form = ReportJobForm(request.POST)
    form.is_valid()
    status = jobs.report_enqueue(study=study, include_pilot=form.cleaned_data.get("include_pilot", False),
                                 include_dropouts=form.cleaned_data.get("include_dropouts", False),
                                 user=request.user)
    return _started(request, study, status)


@require_POST
@roles.role_required(roles.can_design)
def pilot_start(request: HttpRequest, slug: str) -> HttpResponse:
    """Queue a pilot with simulated participants (its report includes the pilot data, flagged)."""
    study = study_or_404(slug)
    form = PilotJobForm(request.POST)
    if not form.is_valid():
        return _refused(request, study, form, "pilot")
    status = jobs.pilot_enqueue(study=study, participants=form.cleaned_data["participants"],
                                seed=form.cleaned_data["seed"], user=request.user)
    return _started(request, study, status)


@require_POST
@roles.role_required(roles.can_design)
def power_start(request: HttpRequest, slug: str) -> HttpResponse:
    """Queue a power analysis (power table, smallest N per Table 2 row, the power curve)."""
    study = study_or_404(slug)
    form = PowerJobForm(request.POST)
    if not form.is_valid():
        return _refused(request, study, form, "power analysis")
    data = form.cleaned_data
    status = jobs.power_enqueue(study=study, effects=data["effects"], participants=data["participants"],
                                simulations=data["simulations"], alpha=data["alpha"], target=data["target"],
                                seed=data["seed"], user=request.user)
    return _started(request, study, status)


@require_GET
@roles.role_required(roles.can_design)
def job_status(request: HttpRequest, slug: str, job_id: UUID) -> JsonResponse:
    """The job's state and progress, polled by static/js/jobs.js."""
    study = study_or_404(slug)
    response = JsonResponse(_job_json(study, _job(study, job_id)))
    response["Cache-Control"] = "no-store"
    return response


@require_GET
@xframe_options_sameorigin  # the Data page shows the report inline, in a sandboxed same-origin frame
@roles.role_required(roles.can_design)
def job_file(request: HttpRequest, slug: str, job_id: UUID, name: str) -> FileResponse:
    """A finished job's file, streamed; ``?inline=1`` shows the report in the browser."""
    study = study_or_404(slug)
    status = _job(study, job_id)
    path = jobs.job_file(status=status, name=name)
    if path is None:
        raise Http404("No such file.")
    inline = request.GET.get("inline") == "1" and path.suffix in INLINE_TYPES
    audit_record(actor=request.user, action="download", study=study, target=f"{status.kind}/{status.id}/{name}",
                 details={"job": status.id, "file": name, "inline": inline})
    response = FileResponse(path.open("rb"), as_attachment=not inline,
                            filename=path.name if inline else f"{study.slug}-{path.name}",
                            content_type=INLINE_TYPES.get(path.suffix) if inline else None)
    response["Content-Security-Policy"] = REPORT_CSP
    response["X-Content-Type-Options"] = "nosniff"
    return response
