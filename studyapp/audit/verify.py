"""Checking the audit chains: the first entry that was edited, deleted or inserted, named.

A read of stored rows only. Each chain is walked in order: a gap in the numbering is a deleted
entry; an entry whose stored hash is not the hash of its content and its predecessor's hash was
edited (or forged); an entry past the chain head's length was appended outside ``audit_record``;
a head longer than the entries means entries were deleted from the end.

Tamper-evident, not tamper-proof: someone with write access who drops the triggers and rewrites
every later entry and the head hides an edit, unless the head hash was noted somewhere else
(``audit_verify`` prints it for that).
"""

from __future__ import annotations

from dataclasses import dataclass

from studyapp.audit.chain import GENESIS, chain_key, entry_hash
from studyapp.models import AuditChain, AuditEntry, Study

EDITED = "entry #{seq} of {chain} (id {id}, {action} at {at}) was edited: its content no longer matches its hash"
RELINKED = ("entry #{seq} of {chain} (id {id}, {action} at {at}) was inserted or edited: it does not link to "
            "the entry before it")
DELETED = "entry #{seq} of {chain} is missing: it was deleted"
DELETED_TAIL = "entries #{first}–#{last} of {chain} are missing: deleted from the end of the log"
INSERTED = ("entry #{seq} of {chain} (id {id}, {action} at {at}) was inserted: it is past the chain head "
            "(length {length}), so audit_record did not write it")
HEAD_EDITED = "the head of {chain} does not match its last entry: the chain head was edited"
NO_HEAD = "{chain} has entries but no chain head: its entries were inserted outside audit_record"


@dataclass(frozen=True)
class ChainCheck:
    """One chain's verdict: how many entries were checked and the first break, if any."""

    chain: str
    entries: int
    problem: str = ""
    head_hash: str = ""

    @property
    def ok(self) -> bool:
        """True when no entry was edited, deleted or inserted."""
        return not self.problem


def _named(entry: AuditEntry, template: str, **extra: object) -> str:
    return template.format(seq=entry.seq, chain=entry.chain, id=entry.pk, action=entry.action,
                           at=entry.at.isoformat(timespec="seconds"), **extra)


def _first_break(key: str, entries: list[AuditEntry], head: AuditChain | None) -> str:
    if head is None:
        return NO_HEAD.format(chain=key) if entries else ""
    prev, expected = GENESIS, 1
    for entry in entries:
        if entry.seq > head.length:
            return _named(entry, INSERTED, length=head.length)
        if entry.seq != expected:
            return DELETED.format(seq=expected, chain=key)
        digest = entry_hash(chain=entry.chain, seq=entry.seq, prev_hash=entry.prev_hash, at=entry.at,
                            actor_label=entry.actor_label, study_id=entry.study_id, action=entry.action,
                            target=entry.target, data_hash=entry.data_hash, details=entry.details)
        if entry.chain != key or digest != entry.entry_hash:
            return _named(entry, EDITED)
        if entry.prev_hash != prev:
            return _named(entry, RELINKED)
        prev, expected = entry.entry_hash, expected + 1
    if expected <= head.length:
        return DELETED_TAIL.format(first=expected, last=head.length, chain=key)
    if head.head_hash != prev:
        return HEAD_EDITED.format(chain=key)
    return ""


def chain_check(key: str) -> ChainCheck:
    """Walk one chain from its first entry and report the first break."""
    entries = list(AuditEntry.objects.filter(chain=key).order_by("seq"))
    head = AuditChain.objects.filter(key=key).first()
    return ChainCheck(chain=key, entries=len(entries), problem=_first_break(key, entries, head),
                      head_hash=head.head_hash if head is not None else "")


def audit_verify(*, study: Study | None = None) -> list[ChainCheck]:
    """Every chain (or only the study's) checked; entries filed under the wrong chain count as edited."""
    if study is not None:
        return [chain_check(chain_key(study.pk))]
    keys = set(AuditChain.objects.values_list("key", flat=True)) | set(
        AuditEntry.objects.values_list("chain", flat=True).distinct())
    return [chain_check(key) for key in sorted(keys)]
