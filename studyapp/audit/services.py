"""Appending to the audit log, and the one way an actor is named in it and in session events."""

from __future__ import annotations

import hashlib
import json
from typing import Any

from studyapp.models import AuditEntry, Study


def actor_label(actor: Any) -> str:
    """An experimenter by user name, anything else (``participant:P001``, ``task:…``) as given."""
    if getattr(actor, "is_authenticated", False):
        return str(actor.username)
    return str(actor or "system")


def data_hash(obj: object) -> str:
    """sha256 of a JSON rendering, so the audit log can prove what a step touched."""
    return hashlib.sha256(json.dumps(obj, sort_keys=True, default=str).encode()).hexdigest()


def audit_record(
    *, actor: Any, action: str, study: Study | None = None, target: str = "",
    details: dict[str, Any] | None = None, data: object = None,
) -> AuditEntry:
    """Append one line to the audit log (never updated, never deleted)."""
    details = details or {}
    return AuditEntry.objects.create(
        actor=actor if getattr(actor, "is_authenticated", False) else None,
        actor_label=actor_label(actor),
        study=study,
        action=action,
        target=target,
        data_hash=data_hash(data if data is not None else details),
        details=details,
    )
