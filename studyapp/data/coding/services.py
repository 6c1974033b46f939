"""Thematic coding writes: the study codebook and the codes given to open answers. All audited.

Opposites are kept symmetric here (A↔B), because Table 6 cancels a code against its opposite
and the analysis refuses a code with two different opposites.
"""

from __future__ import annotations

import re
from typing import Any

from django.db import transaction

from questionnaires.models import Answer, Response
from studyapp.audit.services import audit_record
from studyapp.errors import StudyError
from studyapp.models import CodeAssignment, CodebookEntry, Session, Study

OPEN_INSTRUMENT = "open_impression"
CODE_PATTERN = re.compile(r"[a-z0-9][a-z0-9_-]{0,59}")

BAD_CODE = "A code is 1-60 lowercase letters, digits, '-' or '_' (got {code!r})."
DUPLICATE_CODE = "The codebook already has the code {code!r}."
OPPOSITE_IS_SELF = "A code cannot be its own opposite ({code!r})."
WRONG_STUDY = "Code {code!r} belongs to another study than this session."
NO_OPEN_ANSWER = "Session {session} has no submitted open answer to code."
CODE_GONE = "Code {code!r} is no longer in the codebook (removed meanwhile); nothing was changed."
CODE_IN_USE = ("Code {code!r} is given to {n} answer(s); take it back from them first, so no coding is lost "
               "by accident.")


def _clean_code(code: str) -> str:
    code = (code or "").strip().lower()
    if not CODE_PATTERN.fullmatch(code):
        raise StudyError(BAD_CODE.format(code=code))
    return code


def _set_opposite(entry: CodebookEntry, opposite: str) -> None:
    """Link ``entry`` and ``opposite`` both ways (creating the opposite if new); empty unlinks."""
    previous = entry.opposite
    if not opposite:
        target = None
    else:
        code = _clean_code(opposite)
        if code == entry.code:
            raise StudyError(OPPOSITE_IS_SELF.format(code=code))
        target, _ = CodebookEntry.objects.get_or_create(
            study=entry.study, code=code, defaults={"category": entry.category}
        )
    if previous is not None and previous != target and previous.opposite_id == entry.pk:
        previous.opposite = None
        previous.save(update_fields=["opposite"])
    if target is not None and target.opposite_id not in (None, entry.pk):
        stale = target.opposite
        if stale is not None and stale.opposite_id == target.pk:
            stale.opposite = None
            stale.save(update_fields=["opposite"])
    entry.opposite = target
    entry.save(update_fields=["opposite"])
    if target is not None and target.opposite_id != entry.pk:
        target.opposite = entry
        target.save(update_fields=["opposite"])


@transaction.atomic
def code_create(
    *, study: Study, code: str, label: str = "", category: str = "", opposite: str = "", actor: Any = None
) -> CodebookEntry:
    """Add a code to the study's codebook; naming an opposite links (or creates) it too."""
    code = _clean_code(code)
    if CodebookEntry.objects.filter(study=study, code=code).exists():
        raise StudyError(DUPLICATE_CODE.format(code=code))
    entry = CodebookEntry.objects.create(study=study, code=code, label=label.strip(), category=category.strip())
    _set_opposite(entry, opposite)
    audit_record(actor=actor, study=study, action="code_create", target=code,
                 details={"label": entry.label, "category": entry.category, "opposite": opposite or ""})
    return entry


@transaction.atomic
def code_update(
    *, entry: CodebookEntry, label: str, category: str, opposite: str, actor: Any = None
) -> CodebookEntry:
    """Change a code's label, category or opposite (the code itself is fixed: exports cite it)."""
    entry = CodebookEntry.objects.select_for_update().get(pk=entry.pk)
    entry.label, entry.category = label.strip(), category.strip()
    entry.save(update_fields=["label", "category"])
    _set_opposite(entry, opposite)
    audit_record(actor=actor, study=entry.study, action="code_update", target=entry.code,
                 details={"label": entry.label, "category": entry.category, "opposite": opposite or ""})
    return entry


@transaction.atomic
def code_delete(*, entry: CodebookEntry, actor: Any = None) -> None:
    """Remove a code nobody gave (a typo, a dropped theme); its opposite is unlinked, not removed."""
    locked = CodebookEntry.objects.select_for_update().filter(pk=entry.pk).first()
    if locked is None:
        raise StudyError(CODE_GONE.format(code=entry.code))
    entry = locked  # assignments lock the code too, so none can slip in between count and delete
    given = CodeAssignment.objects.filter(code=entry).count()
    if given:
        raise StudyError(CODE_IN_USE.format(code=entry.code, n=given))
    CodebookEntry.objects.filter(opposite=entry).update(opposite=None)
    audit_record(actor=actor, study=entry.study, action="code_delete", target=entry.code,
                 details={"label": entry.label, "category": entry.category,
                          "opposite": entry.opposite.code if entry.opposite else ""})
    entry.delete()


def _open_text(session: Session) -> str | None:
    answer = Answer.objects.filter(
        response__session=session, response__instrument=OPEN_INSTRUMENT,
        response__status=Response.Status.SUBMITTED,
    ).first()
    return answer.text if answer is not None else None


def _check(session: Session, entry: CodebookEntry) -> CodebookEntry:
    """The code, locked for this write (a colleague may have just removed it), and of this study."""
    locked = CodebookEntry.objects.select_for_update().filter(pk=entry.pk).first()
    if locked is None:
        raise StudyError(CODE_GONE.format(code=entry.code))
    if session.participant.study_id != locked.study_id:
        raise StudyError(WRONG_STUDY.format(code=locked.code))
    return locked


@transaction.atomic
def code_assign(*, session: Session, entry: CodebookEntry, coder: Any) -> CodeAssignment:
    """Give a code to a session's open answer; giving it again changes nothing (no second audit)."""
    session = Session.objects.select_related("participant").get(pk=session.pk)
    entry = _check(session, entry)
    text = _open_text(session)
    if text is None:
        raise StudyError(NO_OPEN_ANSWER.format(session=f"{session.participant.code}/{session.index}"))
    existing = CodeAssignment.objects.filter(session=session, code=entry).first()
    if existing is not None:
        return existing
    assignment = CodeAssignment.objects.create(
        session=session, code=entry, coder=coder if getattr(coder, "is_authenticated", False) else None
    )
    audit_record(actor=coder, study=entry.study, action="code_assign",
                 target=f"{session.participant.code}/{session.index}", details={"code": entry.code},
                 data={"code": entry.code, "text": text})
    return assignment


@transaction.atomic
def code_unassign(*, session: Session, entry: CodebookEntry, coder: Any) -> bool:
    """Take a code back from an answer; returns whether there was one to take."""
    session = Session.objects.select_related("participant").get(pk=session.pk)
    entry = _check(session, entry)
    deleted, _ = CodeAssignment.objects.filter(session=session, code=entry).delete()
    if deleted:
        audit_record(actor=coder, study=entry.study, action="code_unassign",
                     target=f"{session.participant.code}/{session.index}", details={"code": entry.code})
    return bool(deleted)
