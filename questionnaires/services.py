"""Every questionnaire write: open a response, save answers as they are given, submit, exclude.

Keyword-only, typed, atomic. Every input is validated in full before the first write, so a tampered
request (bad value, unknown or duplicated item, someone else's session) writes nothing at all.
Participants, sessions and studies are the host's rows; whether a session takes answers, the audit
log and completing the session are the host's rules (``questionnaires.host``).
"""

from __future__ import annotations

import hashlib
import random
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from datetime import datetime
from typing import Any

from django.db import IntegrityError, transaction
from django.db.models import Model
from django.utils import timezone

from questionnaires import errors, scoring, selectors
from questionnaires.errors import QuestionnaireError
from questionnaires.host import host
from questionnaires.instruments import Instrument, InstrumentError, Item, get_instrument
from questionnaires.models import Answer, PageView, Response, StudyInstrument

# A response is "far below the study's median" under this fraction of it, once enough responses exist.
SPEED_FRACTION = 0.5
SPEED_MIN_RESPONSES = 5
# Client-reported time on an item above this is a stale tab, not attention: it is capped.
MAX_ITEM_MS = 30 * 60 * 1000
#: one checked answer: the item, its value as stored (a number or a text), the client's ms (None: unknown)
ParsedAnswer = tuple[Item, int | str, int | None]


@dataclass(frozen=True)
class AnswerInput:
    """One answer as a request carries it: raw value (validated here) and optional client timing."""

    item_id: str
    value: object
    ms: object = None


@dataclass(frozen=True)
class SubmitResult:
    """What a submit did: ``created`` is False when it was already submitted (a double submit)."""

    response: Response
    created: bool
    session_completed: bool


def _seed(session: Model, instrument: str) -> int:
    """A stable per-response shuffle seed from the session's seed (independent of Python's hash)."""
    digest = hashlib.sha256(f"{session.seed}|{session.pk}|{instrument}".encode()).digest()
    return int.from_bytes(digest[:8], "big") >> 1


def shuffled_order(instrument: Instrument, seed: int) -> list[str]:
    """The item order a seed gives (published order when the instrument is not shuffled)."""
    order = list(instrument.item_ids)
    if instrument.shuffle:
        random.Random(seed).shuffle(order)
    return order


def _instrument_for(session: Model, name: str) -> Instrument:
    if name not in selectors.study_instruments(study=session.participant.study):
        raise QuestionnaireError(errors.INSTRUMENT_NOT_ASKED.format(instrument=name))
    try:
        return get_instrument(name)
    except InstrumentError as exc:
        raise QuestionnaireError(errors.INSTRUMENT_NOT_ASKED.format(instrument=name)) from exc


def _locked_session(session: Model) -> Model:
    """Lock only the session row: autosaves of different participants never wait on each other."""
    sessions = type(session)._default_manager
    return sessions.select_for_update(of=("self",)).select_related("participant__study").get(pk=session.pk)


def _locked_response(session: Model, instrument: str) -> Response | None:
    """The response row, read once and locked (on SQLite the transaction's BEGIN IMMEDIATE already
    holds the write lock, so a second read of the same row only cost a query)."""
    try:
        return Response.objects.select_for_update().get(session=session, instrument=instrument)
    except Response.DoesNotExist:
        return None


def _check_owner(participant: Model, session: Model) -> None:
    if session.participant_id != participant.pk:
        raise QuestionnaireError(errors.WRONG_SESSION)


def response_open(*, participant: Model, session: Model, instrument: str) -> Response:
    """The response the participant is shown, created once: seed, shuffled order and wording stored.

    Reopening (every page load after the first) only reads: no transaction, so no write lock."""
    _check_owner(participant, session)
    inst = _instrument_for(session, instrument)
    existing = selectors.response_get(session=session, instrument=instrument)
    if existing is not None:
        return existing
    return _response_create(session=session, instrument=instrument, inst=inst)


def response_show(*, participant: Model, session: Model, instrument: str) -> tuple[Response, PageView]:
    """The questionnaire page being shown: its response (``response_open``) and its page view.

    The first showing creates both in one transaction, so it takes the database's write lock once
    rather than twice; a reopening only reads the response and writes the page view."""
    _check_owner(participant, session)
    inst = _instrument_for(session, instrument)
    page = f"questionnaire:{instrument}"
    response = selectors.response_get(session=session, instrument=instrument)
    if response is not None:
        return response, page_shown(participant=participant, page=page, session=session)
    with transaction.atomic():
        response = _response_create(session=session, instrument=instrument, inst=inst)
        return response, page_shown(participant=participant, page=page, session=session)


@transaction.atomic
def _response_create(*, session: Model, instrument: str, inst: Instrument) -> Response:
    existing = selectors.response_get(session=session, instrument=instrument)  # again, under the write lock
    if existing is not None:
        return existing
    if not host().questionnaire_open(session):
        raise QuestionnaireError(errors.QUESTIONNAIRE_CLOSED)
    study = session.participant.study
    lang = selectors.study_language(study=study, instrument=inst)
    seed = _seed(session, instrument)
    try:
        with transaction.atomic():
            return Response.objects.create(
                session=session, instrument=instrument, language=lang, seed=seed,
                order=shuffled_order(inst, seed),
                texts=selectors.instrument_texts(study=study, instrument=inst, lang=lang),
            )
    except IntegrityError:  # two tabs opened it at once: the first one's order wins
        return Response.objects.get(session=session, instrument=instrument)


def _parse_value(inst: Instrument, item: Item, raw: object) -> int | str:
    if item.kind == "text":
        if not isinstance(raw, str):
            raise QuestionnaireError(errors.TEXT_NOT_TEXT.format(item=item.id))
        if len(raw) > item.max_length:
            raise QuestionnaireError(errors.TEXT_TOO_LONG.format(item=item.id, limit=item.max_length))
        return raw
    bad = QuestionnaireError(
        errors.VALUE_OUT_OF_RANGE.format(item=item.id, low=inst.low, high=inst.high, value=raw)
    )
    if isinstance(raw, bool):
        raise bad
    if isinstance(raw, int):
        value = raw
    elif isinstance(raw, str) and raw.strip().isdigit() and raw.strip().isascii():
        value = int(raw.strip())
    else:
        raise bad
    if not inst.low <= value <= inst.high:
        raise bad
    return value


def _parse_ms(raw: object) -> int | None:
    """Client timing if it is a plausible whole number of milliseconds, else None (server measures)."""
    if isinstance(raw, bool):
        return None
    if isinstance(raw, str) and raw.strip().isdigit():
        raw = int(raw.strip())
    if isinstance(raw, int | float) and 0 <= raw:
        return int(min(raw, MAX_ITEM_MS))
    return None


def _validated(inst: Instrument, answers: Sequence[AnswerInput]) -> list[ParsedAnswer]:
    if not answers:
        raise QuestionnaireError(errors.NO_ANSWERS)
    seen: set[str] = set()
    parsed = []
    for a in answers:
        item_id = a.item_id if isinstance(a.item_id, str) else repr(a.item_id)
        if not inst.has_item(item_id):
            raise QuestionnaireError(errors.UNKNOWN_ITEM.format(item=item_id))
        if item_id in seen:
            raise QuestionnaireError(errors.DUPLICATE_ITEM.format(item=item_id))
        seen.add(item_id)
        item = inst.item(item_id)
        parsed.append((item, _parse_value(inst, item, a.value), _parse_ms(a.ms)))
    return parsed


def _server_ms(response: Response, now: datetime) -> int:
    """Without client timing: time since the previous answer (or since the response was opened)."""
    last = response.answers.order_by("-answered_at").values_list("answered_at", flat=True).first()
    since = max(filter(None, [last, response.started_at]))
    return int(min(max((now - since).total_seconds() * 1000, 0), MAX_ITEM_MS))


def answers_save(
    *, participant: Model, session: Model, instrument: str, answers: Sequence[AnswerInput]
) -> list[Answer]:
    """Save draft answers the moment they are given; all are checked before any is written.

    What only reads (the instrument, the values, the response) is done before the transaction: on
    SQLite the write lock is held from BEGIN to COMMIT by one writer at a time, and under load the
    autosaves' time in it was the participants' wait. Inside, only what the writes depend on is read
    (the session's and the response's state, these items' drafts), so a submit, a closed session or
    another tab in between is still seen."""
    _check_owner(participant, session)
    inst = _instrument_for(session, instrument)
    parsed = _validated(inst, answers)
    response = selectors.response_get(session=session, instrument=instrument)
    if response is not None and response.status == Response.Status.SUBMITTED:
        raise QuestionnaireError(errors.ALREADY_SUBMITTED)
    if response is None:  # answered before the page was shown (no script, another tab): open it now
        session.refresh_from_db(fields=["status"])
        response = response_open(participant=participant, session=session, instrument=instrument)
    return _write_answers(session, response, parsed)


def _unchanged(answer: Answer | None, item: Item, value: int | str) -> bool:
    return answer is not None and (answer.value, answer.text) == _stored_form(item, value)


@transaction.atomic
def _write_answers(session: Model, response: Response, parsed: list[ParsedAnswer]) -> list[Answer]:
    """The writes of ``answers_save``, under the write lock, after the state they need is read again."""
    # order_by(): the models' default ordering would join participant and study (and lock them too)
    sessions = type(session)._default_manager.select_for_update(of=("self",)).filter(pk=session.pk).order_by()
    session.status = next(iter(sessions.values_list("status", flat=True)), None)
    if not host().questionnaire_open(session):
        raise QuestionnaireError(errors.QUESTIONNAIRE_CLOSED)
    state = Response.objects.select_for_update(of=("self",)).filter(pk=response.pk).order_by().values_list(
        "status", flat=True)
    status = next(iter(state), None)
    if status is None:  # erased meanwhile (the participant withdrew with erasure)
        raise QuestionnaireError(errors.QUESTIONNAIRE_CLOSED)
    if status == Response.Status.SUBMITTED:
        raise QuestionnaireError(errors.ALREADY_SUBMITTED)
    now = timezone.now()
    ids = [item.id for item, _value, _ms in parsed]
    existing = {a.item_id: a for a in Answer.objects.filter(response=response, item_id__in=ids).order_by()}
    saved = []
    for item, value, ms in parsed:
        stored_value, stored_text = _stored_form(item, value)
        answer = existing.get(item.id)
        if _unchanged(answer, item, value):  # a submit re-sends what was autosaved: nothing to write
            saved.append(answer)
            continue
        spent = ms if ms is not None else _server_ms(response, now)
        if answer is None:
            answer = Answer.objects.create(
                response=response, item_id=item.id, position=response.order.index(item.id) + 1,
                answered_at=now, ms_on_item=spent, value=stored_value, text=stored_text,
            )
        else:
            answer.value, answer.text = stored_value, stored_text
            answer.answered_at = now
            answer.ms_on_item = min(answer.ms_on_item + spent, MAX_ITEM_MS)
            answer.changes += 1
            answer.save(update_fields=["value", "text", "answered_at", "ms_on_item", "changes"])
        saved.append(answer)
    return saved


def answer_save(
    *, participant: Model, session: Model, instrument: str, item_id: str, value: object,
    ms_on_item: object = None,
) -> Answer:
    """Save one draft answer (the autosave of one click)."""
    return answers_save(
        participant=participant, session=session, instrument=instrument,
        answers=[AnswerInput(item_id=item_id, value=value, ms=ms_on_item)],
    )[0]


def response_submit(
    *, participant: Model, session: Model, instrument: str,
    answers: Sequence[AnswerInput] = (), page_view_id: int | None = None,
) -> SubmitResult:
    """Submit a response exactly once; answers sent along are saved first as drafts.

    The drafts are committed in their own transaction on purpose: a submit refused because an item
    is missing must not lose the answers that were given. A second submit (double click, second
    tab, retry) returns the first result with ``created=False`` and changes nothing. The study's
    median time (for the speed flag) is read before the write lock is taken: a study-wide figure
    that another submit meanwhile moves by one response at most.
    """
    current = selectors.response_get(session=session, instrument=instrument)
    submitted = current is not None and current.status == Response.Status.SUBMITTED
    if answers and not submitted and not _all_autosaved(current, instrument, answers):
        try:
            answers_save(participant=participant, session=session, instrument=instrument, answers=answers)
        except QuestionnaireError:
            if not _is_submitted(session, instrument):
                raise  # a real refusal; if a racing request submitted meanwhile, answer like a double submit
    median = selectors.study_median_duration_ms(study=participant.study, instrument=instrument, exclude=current)
    return _finalize(participant=participant, session=session, instrument=instrument, page_view_id=page_view_id,
                     median=median)


def _stored_form(item: Any, value: Any) -> tuple[Any, str]:
    """(value, text) as an Answer row holds this answer: the one rule both the save and the
    autosaved check compare with."""
    return (None, value) if item.kind == "text" else (value, "")


def _all_autosaved(response: Response | None, instrument: str, answers: Sequence[AnswerInput]) -> bool:
    """Whether the submitted form only re-sends the drafts already stored (the usual submit, after
    every click was autosaved): then the drafts' write transaction would write nothing, and is
    skipped. Read-only; anything else (a change, a new or bad answer) goes through ``answers_save``."""
    if response is None:
        return False
    try:
        parsed = _validated(get_instrument(instrument), answers)
    except (QuestionnaireError, InstrumentError):
        return False  # answers_save gives the participant the message
    stored = selectors.answers_by_item(response=response)
    return all(_unchanged(stored.get(item.id), item, value) for item, value, _ms in parsed)


def _is_submitted(session: Model, instrument: str) -> bool:
    return Response.objects.filter(
        session=session, instrument=instrument, status=Response.Status.SUBMITTED
    ).exists()


@transaction.atomic
def _finalize(*, participant: Model, session: Model, instrument: str, page_view_id: int | None,
              median: tuple[float | None, int]) -> SubmitResult:
    session = _locked_session(session)
    _check_owner(participant, session)
    inst = _instrument_for(session, instrument)
    response = _locked_response(session, instrument)
    if response is not None:
        if response.status == Response.Status.SUBMITTED:
            return SubmitResult(response=response, created=False, session_completed=False)
    if not host().questionnaire_open(session):
        raise QuestionnaireError(errors.QUESTIONNAIRE_CLOSED)
    if response is None:
        response = response_open(participant=participant, session=session, instrument=instrument)
    answers = selectors.answers_by_item(response=response)
    missing = [
        pos for pos, item_id in enumerate(response.order, start=1)
        if item_id not in answers
        or (answers[item_id].value is None and not answers[item_id].text.strip())
    ]
    if missing:
        raise QuestionnaireError(errors.INCOMPLETE.format(positions=", ".join(map(str, missing))))
    values = {i: a.value for i, a in answers.items() if a.value is not None}
    page_view = page_left(participant=participant, view_id=page_view_id) if page_view_id else None
    if page_view is None:  # no (or a stale) id from the form: close this page's latest open showing
        latest = PageView.objects.filter(
            participant=participant, page=f"questionnaire:{instrument}", session=session, left_at__isnull=True
        ).order_by("-shown_at", "-id").first()
        page_view = _page_close(latest) if latest else None
    item_ms = sum(a.ms_on_item for a in answers.values())
    study = session.participant.study
    median_ms, n = median
    if n < SPEED_MIN_RESPONSES:
        median_ms = None
    response.duration_ms = item_ms or (page_view.ms if page_view else None) or 0
    response.scores = scoring.scale_scores(inst, values) if inst.scales else None
    response.attention_ok = scoring.attention_ok(inst, values)
    response.speed_flag = scoring.is_speeding(response.duration_ms, median_ms, fraction=SPEED_FRACTION)
    response.speed_median_ms = median_ms
    response.status = Response.Status.SUBMITTED
    response.submitted_at = timezone.now()
    response.save()
    code = session.participant.code
    host().audit(
        actor=f"participant:{code}", action="response_submit", study=study,
        target=f"{code}/{session.index}/{instrument}",
        details={"attention_ok": response.attention_ok, "speed_flag": response.speed_flag},
        data={i: (a.value, a.text) for i, a in sorted(answers.items())},
    )
    done = selectors.submitted_instruments(session=session) | {instrument}
    completed = all(name in done for name in selectors.study_instruments(study=study))
    if completed:
        host().all_submitted(session)
    return SubmitResult(response=response, created=True, session_completed=completed)


REQUIRED_INSTRUMENT = "bfi10"


def ordered_instruments(names: Iterable[str]) -> tuple[str, ...]:
    """Rated instruments first (BFI-10 leading), the open question last: the order participants see."""
    chosen = {get_instrument(n).id for n in names}
    return tuple(sorted(chosen, key=lambda n: (n != REQUIRED_INSTRUMENT, get_instrument(n).kind == "text", n)))


@transaction.atomic
def study_instruments_set(*, study: Model, names: Iterable[str], actor: Any = None) -> tuple[str, ...]:
    """Choose what a study asks after each session. BFI-10 is required (the report analyses it);
    an unknown name is refused with the known ones, and nothing is written."""
    try:
        ordered = ordered_instruments(names)
    except InstrumentError as exc:
        raise QuestionnaireError(str(exc)) from exc
    if REQUIRED_INSTRUMENT not in ordered:
        raise QuestionnaireError(errors.BFI_REQUIRED)
    study.__dict__.pop(selectors.INSTRUMENTS_MEMO, None)
    StudyInstrument.objects.filter(study=study).delete()
    StudyInstrument.objects.bulk_create(
        StudyInstrument(study=study, instrument=name, order=i) for i, name in enumerate(ordered))
    host().audit(actor=actor, action="instruments_set", study=study, target=str(getattr(study, "slug", "")),
                 details={"instruments": list(ordered)})
    return ordered


def _locked_with_reason(response: Response, reason: str, missing: str) -> tuple[Response, str]:
    """An exclusion decision needs a reason, and the row locked while it is taken."""
    reason = (reason or "").strip()
    if not reason:
        raise QuestionnaireError(missing)
    locked = (
        Response.objects.select_for_update(of=("self",))
        .select_related("session__participant__study")
        .get(pk=response.pk)
    )
    return locked, reason


@transaction.atomic
def response_exclude(*, response: Response, reason: str, actor: Any) -> Response:
    """Mark a response excluded from analysis, with a reason; it is kept, never deleted."""
    response, reason = _locked_with_reason(response, reason, errors.EXCLUSION_REASON_REQUIRED)
    if response.excluded:
        raise QuestionnaireError(errors.ALREADY_EXCLUDED)
    response.excluded = True
    response.exclusion_reason = reason[:300]
    response.excluded_at = timezone.now()
    response.excluded_by = actor if getattr(actor, "is_authenticated", False) else None
    response.save(update_fields=["excluded", "exclusion_reason", "excluded_at", "excluded_by"])
    p = response.session.participant
    host().audit(
        actor=actor, action="response_exclude", study=p.study,
        target=f"{p.code}/{response.session.index}/{response.instrument}", details={"reason": reason},
    )
    return response


@transaction.atomic
def response_restore(*, response: Response, reason: str, actor: Any) -> Response:
    """Undo an exclusion (a mistake, a decision revised): the response counts again. The audit log
    keeps both the exclusion and the restore with their reasons, so the history is never lost."""
    response, reason = _locked_with_reason(response, reason, errors.RESTORE_REASON_REQUIRED)
    if not response.excluded:
        raise QuestionnaireError(errors.NOT_EXCLUDED)
    was = response.exclusion_reason
    response.excluded, response.exclusion_reason, response.excluded_at, response.excluded_by = False, "", None, None
    response.save(update_fields=["excluded", "exclusion_reason", "excluded_at", "excluded_by"])
    p = response.session.participant
    host().audit(
        actor=actor, action="response_restore", study=p.study,
        target=f"{p.code}/{response.session.index}/{response.instrument}",
        details={"reason": reason, "was_excluded_for": was},
    )
    return response


@transaction.atomic
def speed_flags_refresh(*, study: Any, instrument: str = "bfi10") -> int:
    """Re-judge every submitted response against today's study median (early ones had none).

    Returns how many flags changed. Flags only: nothing is excluded or blocked by this.
    """
    responses = list(Response.objects.select_for_update().filter(
        session__participant__study=study, instrument=instrument, status=Response.Status.SUBMITTED,
        duration_ms__isnull=False,
    ))
    changed = 0
    for r in responses:
        median_ms, n = selectors.study_median_duration_ms(study=study, instrument=instrument, exclude=r)
        median_ms = median_ms if n >= SPEED_MIN_RESPONSES else None
        flag = scoring.is_speeding(r.duration_ms or 0, median_ms, fraction=SPEED_FRACTION)
        if flag != r.speed_flag or median_ms != r.speed_median_ms:
            changed += flag != r.speed_flag
            r.speed_flag, r.speed_median_ms = flag, median_ms
            r.save(update_fields=["speed_flag", "speed_median_ms"])
    return changed


def page_shown(*, participant: Model, page: str, session: Model | None = None) -> PageView:
    """Record that a page was shown (only after consent: nothing is recorded before it)."""
    return PageView.objects.create(participant=participant, page=page, session=session)


def page_left(*, participant: Model, view_id: object) -> PageView | None:
    """Close a page showing with its duration; unknown, foreign or already closed ids are ignored."""
    try:
        pk = int(str(view_id))
    except ValueError:
        return None
    view = PageView.objects.filter(pk=pk, participant=participant, left_at__isnull=True).first()
    return None if view is None else _page_close(view)


def _page_close(view: PageView) -> PageView:
    view.left_at = timezone.now()
    view.ms = int((view.left_at - view.shown_at).total_seconds() * 1000)
    view.save(update_fields=["left_at", "ms"])
    return view


def answers_from_fields(
    fields: Iterable[tuple[str, Sequence[object]]], *, prefix: str = "item_"
) -> list[AnswerInput]:
    """``item_<id>`` form fields as answer inputs, every repeated value kept so duplicates are caught."""
    return [
        AnswerInput(item_id=key[len(prefix):], value=v)
        for key, values in fields if key.startswith(prefix)
        for v in values
    ]
