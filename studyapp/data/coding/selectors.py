"""Thematic coding reads: the open answers to code, with their codes, and the counts per code."""

from __future__ import annotations

import hashlib
from dataclasses import dataclass

from django.db.models import Count, QuerySet

from questionnaires.models import Answer, Response
from studyapp.data.coding.services import OPEN_INSTRUMENT
from studyapp.models import CodeAssignment, CodebookEntry, Session, Study


@dataclass(frozen=True)
class OpenAnswer:
    """One session's open answer as the coding page shows it (personality hidden when blind)."""

    session: Session
    participant: str
    session_index: int
    condition: str
    personality: str
    pilot: bool
    text: str
    codes: tuple[str, ...]


def codebook(*, study: Study) -> QuerySet[CodebookEntry]:
    """The study's codes with how often each was given."""
    return (
        CodebookEntry.objects.filter(study=study)
        .select_related("opposite")
        .annotate(n=Count("assignments"))
        .order_by("category", "code")
    )


def open_answers(*, study: Study, include_pilot: bool = True) -> list[OpenAnswer]:
    """Every submitted, non-empty open answer of the study, in participant and session order."""
    answers = (
        Answer.objects.filter(
            response__instrument=OPEN_INSTRUMENT, response__status=Response.Status.SUBMITTED,
            response__session__participant__study=study,
        )
        .exclude(text="")
        .select_related("response__session__participant__condition", "response__session__personality")
        .order_by("response__session__participant__created_at", "response__session__participant__id",
                  "response__session__index")
    )
    if not include_pilot:
        answers = answers.filter(response__session__participant__pilot=False)
    rows = list(answers)
    given: dict[int, list[str]] = {}
    for session_id, code in (
        CodeAssignment.objects.filter(session__participant__study=study)
        .order_by("code__code").values_list("session_id", "code__code")
    ):
        given.setdefault(session_id, []).append(code)
    result = []
    for a in rows:
        s = a.response.session
        result.append(OpenAnswer(
            session=s, participant=s.participant.code, session_index=s.index,
            condition=s.participant.condition.key, personality=s.personality.label, pilot=s.participant.pilot,
            text=a.text, codes=tuple(given.get(s.pk, ())),
        ))
    return result


def session_of_study(*, study: Study, session_id: int) -> Session | None:
    """A session by id, only if it belongs to this study (ids from forms are never trusted)."""
    return Session.objects.select_related("participant").filter(pk=session_id, participant__study=study).first()


def code_of_study(*, study: Study, code: str) -> CodebookEntry | None:
    """A codebook entry by code within this study."""
    return CodebookEntry.objects.filter(study=study, code=code).first()


@dataclass(frozen=True)
class CodingPage:
    """What the coding page shows: every answer, or the ``position``-th one of ``total``."""

    answers: tuple[OpenAnswer, ...]
    total: int
    position: int
    blind: bool


def _blind_key(answer: OpenAnswer) -> str:
    """A fixed order unrelated to participant, session position or personality."""
    return hashlib.sha256(f"blind|{answer.session.pk}".encode()).hexdigest()


def coding_page(*, study: Study, blind: bool, include_pilot: bool, one: bool, position: int = 1) -> CodingPage:
    """The answers to code; blind coding shuffles them so order does not betray the schedule."""
    answers = open_answers(study=study, include_pilot=include_pilot)
    if blind:
        answers.sort(key=_blind_key)
    total = len(answers)
    position = min(max(position, 1), max(total, 1))
    shown = tuple(answers[position - 1:position]) if one else tuple(answers)
    return CodingPage(answers=shown, total=total, position=position, blind=blind)


def theme_preview(*, study: Study, include_pilot: bool, min_count: int = 1) -> list[dict[str, object]]:
    """Table 6 as the report will compute it (opposites cancelled), at any threshold, for the coder."""
    from studyapp.data.analysis.sample import analysed, in_scope
    from studyapp.data.analysis.themes import table6_themes
    from studyapp.data.report_input import report_input

    data = report_input(study=study, include_pilot=include_pilot, min_theme_count=min_count)
    return table6_themes(analysed(in_scope(data)), data.codes, min_count=min_count).to_dict("records")
