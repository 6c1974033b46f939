"""Reads of the audit log: who did what to a study's data, when, with which hash."""

from __future__ import annotations

from django.db.models import QuerySet

from studyapp.models import AuditEntry, Study


def audit_entries(*, study: Study, action: str = "") -> QuerySet[AuditEntry]:
    """The study's audit entries, newest first, optionally only one action."""
    qs = AuditEntry.objects.filter(study=study).select_related("actor").order_by("-at", "-id")
    return qs.filter(action=action) if action else qs


def audit_actions(*, study: Study) -> list[str]:
    """The actions that occur in the study's log (for the filter menu)."""
    return sorted(set(AuditEntry.objects.filter(study=study).values_list("action", flat=True)))
