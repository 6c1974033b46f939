"""The audit log page: who did what to a study's data, when, the hash of what it touched, and whether the
study's hash chain is intact."""

from __future__ import annotations

from django.core.paginator import Paginator
from django.http import Http404, HttpRequest, HttpResponse
from django.shortcuts import render

from studyapp import roles
from studyapp.audit import selectors as audit_selectors
from studyapp.audit.verify import audit_verify
from studyapp.data.forms import AuditFilterForm
from studyapp.design import selectors
from studyapp.errors import StudyError

PER_PAGE = 100


@roles.role_required(roles.can_design)
def audit_log(request: HttpRequest, slug: str) -> HttpResponse:
    """Newest first, filterable by action, 100 per page."""
    try:
        study = selectors.study_get(slug=slug)
    except StudyError as exc:
        raise Http404(exc.message) from exc
    form = AuditFilterForm(request.GET)
    data = form.cleaned_data if form.is_valid() else {}
    action = data.get("action") or ""
    page = Paginator(audit_selectors.audit_entries(study=study, action=action), PER_PAGE).get_page(
        data.get("page") or 1)
    return render(request, "studyapp/data/audit.html", {
        "study": study, "page": page, "action": action, "actions": audit_selectors.audit_actions(study=study),
        "chain": audit_verify(study=study)[0],
    })
