"""The audit chain's format: which chain an entry belongs to and the hash that links it to the last one.

Pure (no Django), so the migration that chains existing rows computes exactly what
``audit_record`` computes and ``audit_verify`` checks. Changing anything here breaks every stored
chain: it is a file format.
"""

from __future__ import annotations

import hashlib
import json
from datetime import UTC, datetime
from typing import Any

GENESIS = "0" * 64
SITE_CHAIN = "site"


def chain_key(study_id: int | None) -> str:
    """One chain per study (so ``audit_verify STUDY`` reads one chain), one for site-wide entries (logins)."""
    return SITE_CHAIN if study_id is None else f"study:{study_id}"


def entry_hash(
    *, chain: str, seq: int, prev_hash: str, at: datetime, actor_label: str, study_id: int | None,
    action: str, target: str, data_hash: str, details: dict[str, Any],
) -> str:
    """sha256 over an entry's content and the previous entry's hash: editing any entry breaks every link after it."""
    content = {
        "chain": chain, "seq": seq, "prev": prev_hash, "at": at.astimezone(UTC).isoformat(timespec="microseconds"),
        "actor": actor_label, "study": study_id, "action": action, "target": target, "data": data_hash,
        "details": details,
    }
    return hashlib.sha256(json.dumps(content, sort_keys=True, default=str).encode()).hexdigest()
