"""Every read of questionnaire data (participant pages, dashboard, exports). No writes here.

Studies, participants and sessions are the study app's rows: reached through ForeignKeys and their
related names, never imported.
"""

from __future__ import annotations

from dataclasses import dataclass
from statistics import median

from django.db.models import Model

from questionnaires.instruments import DEFAULT_INSTRUMENTS, Instrument, get_instrument
from questionnaires.models import Answer, ItemTextOverride, PageView, Response, StudyInstrument

#: where ``study_instruments`` keeps its answer on the study row it was given (one request's rows)
INSTRUMENTS_MEMO = "_questionnaires_instruments"


def study_instruments(*, study: Model) -> tuple[str, ...]:
    """The instruments asked after each session, in order (the paper's pair unless the study chose).

    Remembered on the study instance: one page asks this up to four times of the same row (where the
    participant is, the page, its number), and each ask was a query. A fresh row reads it again;
    ``study_instruments_set`` forgets it on the row it changes."""
    memo = study.__dict__.get(INSTRUMENTS_MEMO)
    if memo is not None:
        return memo
    # one study: its own order, without the default ordering's join to the study table
    chosen = tuple(StudyInstrument.objects.filter(study=study).order_by("order", "id")
                   .values_list("instrument", flat=True))
    study.__dict__[INSTRUMENTS_MEMO] = chosen or DEFAULT_INSTRUMENTS
    return chosen or DEFAULT_INSTRUMENTS


def study_language(*, study: Model, instrument: Instrument) -> str:
    """The study's language when the instrument has it, else the instrument's first language."""
    return study.language if study.language in instrument.languages else instrument.languages[0]


def instrument_texts(*, study: Model, instrument: Instrument, lang: str) -> dict[str, str]:
    """Item wording for this study: the data file's text with the study's overrides applied."""
    texts = {it.id: it.wording(lang) for it in instrument.items}
    overrides = ItemTextOverride.objects.filter(study=study, instrument=instrument.id, language=lang)
    for o in overrides:
        if o.item_id not in texts:
            continue
        item = instrument.item(o.item_id)
        if item.kind == "differential":
            left = o.left or item.left.get(lang, "")
            right = o.right or item.right.get(lang, "")
            texts[o.item_id] = f"{left} – {right}"
        elif o.text.strip():
            texts[o.item_id] = o.text.strip()
    return texts


def response_get(*, session: Model, instrument: str) -> Response | None:
    """The response to ``instrument`` after ``session``, if it was opened."""
    try:  # one row by its unique key: get() compiles no ORDER BY
        return Response.objects.get(session=session, instrument=instrument)
    except Response.DoesNotExist:
        return None


def submitted_instruments(*, session: Model) -> set[str]:
    """Which instruments of this session are submitted."""
    return set(
        Response.objects.filter(session=session, status=Response.Status.SUBMITTED).order_by().values_list(
            "instrument", flat=True
        )  # a set: order_by() drops the default ordering's joins up to the study
    )


def answers_by_item(*, response: Response) -> dict[str, Answer]:
    """The saved answers of a response (drafts included), by item id."""
    return {a.item_id: a for a in response.answers.order_by()}  # a dict: no ORDER BY to compile or run


def study_median_duration_ms(
    *, study: Model, instrument: str, exclude: Response | None = None
) -> tuple[float | None, int]:
    """The median active time of the study's submitted responses to ``instrument``, and how many."""
    qs = Response.objects.filter(
        session__participant__study=study, instrument=instrument,
        status=Response.Status.SUBMITTED, duration_ms__isnull=False,
    )
    if exclude is not None:
        qs = qs.exclude(pk=exclude.pk)
    durations = list(qs.order_by().values_list("duration_ms", flat=True))  # a median: no ORDER BY
    return (float(median(durations)) if durations else None), len(durations)


@dataclass(frozen=True)
class AnswerRow:
    """One item as the dashboard shows it, in the order the participant saw it."""

    position: int
    item_id: str
    trait: str | None
    reverse: bool
    text: str
    value: int | None
    answer_text: str
    ms_on_item: int | None
    changes: int


@dataclass(frozen=True)
class ResponseView:
    """A response with everything the dashboard needs to judge it."""

    instrument: str
    response: Response | None
    rows: tuple[AnswerRow, ...]
    page_ms: int | None


@dataclass(frozen=True)
class SessionView:
    """A session and its questionnaire responses, for the participant detail page."""

    session: Model
    responses: tuple[ResponseView, ...]


def _rows(instrument: Instrument, response: Response) -> tuple[AnswerRow, ...]:
    answers = answers_by_item(response=response)
    rows = []
    for pos, item_id in enumerate(response.order, start=1):
        item = instrument.item(item_id) if instrument.has_item(item_id) else None
        a = answers.get(item_id)
        rows.append(
            AnswerRow(
                position=pos, item_id=item_id, trait=item.trait if item else None,
                reverse=item.reverse if item else False, text=response.texts.get(item_id, ""),
                value=a.value if a else None, answer_text=a.text if a else "",
                ms_on_item=a.ms_on_item if a else None, changes=a.changes if a else 0,
            )
        )
    return tuple(rows)


def page_ms(*, participant: Model, page: str, session: Model | None = None) -> int | None:
    """Total measured time on one page (all its showings), or None if never left normally."""
    times = [
        v for v in PageView.objects.filter(participant=participant, page=page, session=session)
        .values_list("ms", flat=True) if v is not None
    ]
    return sum(times) if times else None


def participant_detail(*, participant: Model) -> list[SessionView]:
    """Per session in schedule order: each instrument's response, answers, scores and flags."""
    names = study_instruments(study=participant.study)
    views = []
    for session in participant.sessions.select_related("personality").order_by("index"):
        responses = {r.instrument: r for r in Response.objects.filter(session=session)}
        rvs = []
        for name in names + tuple(sorted(set(responses) - set(names))):
            instrument = get_instrument(name)
            r = responses.get(name)
            rvs.append(
                ResponseView(
                    instrument=name, response=r, rows=_rows(instrument, r) if r else (),
                    page_ms=page_ms(participant=participant, page=f"questionnaire:{name}", session=session),
                )
            )
        views.append(SessionView(session=session, responses=tuple(rvs)))
    return views


def participant_flags(*, study: Model) -> dict[int, dict[str, int]]:
    """Per participant id: how many responses are submitted, flagged (attention, speed) or excluded."""
    flags: dict[int, dict[str, int]] = {}
    rows = Response.objects.filter(session__participant__study=study).values_list(
        "session__participant_id", "status", "attention_ok", "speed_flag", "excluded"
    )
    for pid, status, att, speed, excluded in rows:
        f = flags.setdefault(pid, {"submitted": 0, "attention": 0, "speed": 0, "excluded": 0})
        f["submitted"] += status == Response.Status.SUBMITTED
        f["attention"] += att is False
        f["speed"] += bool(speed)
        f["excluded"] += bool(excluded)
    return flags



ANCHOR_SEPARATOR = " – "


@dataclass(frozen=True)
class ItemView:
    """One question as the participant page renders it, with the draft answer already given."""

    position: int
    id: str
    kind: str
    text: str
    left: str
    right: str
    value: int | None
    answer_text: str
    max_length: int


def questionnaire_items(*, response: Response, instrument: Instrument) -> list[ItemView]:
    """The response's items in its stored order with its stored wording and saved drafts."""
    answers = answers_by_item(response=response)
    views = []
    for pos, item_id in enumerate(response.order, start=1):
        item = instrument.item(item_id)
        text = response.texts.get(item_id, item.wording(response.language))
        left, _, right = text.partition(ANCHOR_SEPARATOR) if item.kind == "differential" else ("", "", "")
        a = answers.get(item_id)
        views.append(
            ItemView(position=pos, id=item_id, kind=item.kind, text=text, left=left, right=right,
                     value=a.value if a else None, answer_text=a.text if a else "",
                     max_length=item.max_length)
        )
    return views


def scale_options(*, instrument: Instrument, lang: str) -> list[tuple[int, str]]:
    """The answer points with their labels (empty labels for semantic differentials)."""
    labels = instrument.point_labels.get(lang, ())
    points = range(instrument.low, instrument.high + 1)
    return [(v, labels[i] if i < len(labels) else "") for i, v in enumerate(points)]


BFI10 = "bfi10"
OPEN_QUESTION = "open_impression"
