"""Appending to the audit log (hash-chained, under the chain's lock), and the one way an actor is named
in it and in session events."""

from __future__ import annotations

import hashlib
import json
from typing import Any

from django.db import transaction
from django.utils import timezone

from studyapp.audit.chain import GENESIS, chain_key, entry_hash
from studyapp.models import AuditChain, AuditEntry, Study


def actor_label(actor: Any) -> str:
    """An experimenter by user name, anything else (``participant:P001``, ``task:…``) as given."""
    if getattr(actor, "is_authenticated", False):
        return str(actor.username)
    return str(actor or "system")


def data_hash(obj: object) -> str:
    """sha256 of a JSON rendering, so the audit log can prove what a step touched."""
    return hashlib.sha256(json.dumps(obj, sort_keys=True, default=str).encode()).hexdigest()


def _locked_head(key: str) -> AuditChain:
    """The chain's head row, locked until the caller's transaction ends.

    PostgreSQL: a row lock (``SELECT … FOR UPDATE``), so concurrent appends to one chain queue
    and appends to different studies' chains do not. SQLite: transactions begin IMMEDIATE
    (settings), so the whole append already holds the database's write lock.
    """
    head = AuditChain.objects.select_for_update().filter(key=key).first()
    if head is not None:
        return head
    # A new chain: two first appends may race to create it; the loser's insert is ignored and it waits on the row.
    AuditChain.objects.bulk_create([AuditChain(key=key, length=0, head_hash=GENESIS)], ignore_conflicts=True)
    return AuditChain.objects.select_for_update().get(key=key)


@transaction.atomic
def audit_record(
    *, actor: Any, action: str, study: Study | None = None, target: str = "",
    details: dict[str, Any] | None = None, data: object = None,
) -> AuditEntry:
    """Append one entry to its study's chain (never updated, never deleted: triggers refuse it)."""
    details = details or {}
    study_id = study.pk if study is not None else None
    key = chain_key(study_id)
    head = _locked_head(key)
    entry = AuditEntry(
        actor=actor if getattr(actor, "is_authenticated", False) else None,
        actor_label=actor_label(actor)[:150],
        study_id=study_id,
        action=action,
        target=target[:200],
        data_hash=data_hash(data if data is not None else details),
        details=details,
        chain=key,
        seq=head.length + 1,
        prev_hash=head.head_hash,
        at=timezone.now(),
    )
    entry.entry_hash = entry_hash(
        chain=key, seq=entry.seq, prev_hash=entry.prev_hash, at=entry.at, actor_label=entry.actor_label,
        study_id=study_id, action=action, target=entry.target, data_hash=entry.data_hash,
        details=json.loads(json.dumps(details, default=str)),
    )
    entry.save(force_insert=True)
    AuditChain.objects.filter(pk=head.pk).update(length=entry.seq, head_hash=entry.entry_hash)
    return entry
