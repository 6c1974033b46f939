"""Every write to study data. Keyword-only, typed, atomic; views and commands only call these."""

from __future__ import annotations

import math
import re
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from django.db import IntegrityError, transaction
from django.db.models import Count, Q

from cognition.seeds import derived_seed
from studyapp import errors
from studyapp.audit.services import audit_record
from studyapp.design import schedule
from studyapp.errors import StudyError
from studyapp.models import (
    Condition,
    DominanceRule,
    MemoryPersistence,
    Participant,
    Personality,
    PoleRule,
    ScheduleEntry,
    ScheduleRow,
    SelfCorrection,
    Session,
    Study,
)

MAX_SESSIONS_PER_PARTICIPANT = 20
PARTICIPANT_CODE = re.compile(r"[A-Za-z0-9_.-]{1,40}")
PILOT_ROW_BATCH = 12


@dataclass(frozen=True)
class ConditionSpec:
    """A condition as a study design lists it."""

    key: str
    label: str
    verbal: bool


@dataclass(frozen=True)
class PersonalitySpec:
    """A personality as a study design lists it."""

    label: str
    w_c: float
    w_e: float
    w_a: float


PAPER_CONDITIONS = (
    ConditionSpec(key="not_speaking", label="Not-Speaking", verbal=False),
    ConditionSpec(key="speaking", label="Speaking", verbal=True),
)


def paper_personalities() -> tuple[PersonalitySpec, ...]:
    """The paper's 12 personalities (two traits at ±1, the third neutral)."""
    return tuple(
        PersonalitySpec(label=p.label, w_c=p.c, w_e=p.e, w_a=p.a) for p in schedule.paper_personalities()
    )


def _validate_design(
    conditions: Sequence[ConditionSpec], personalities: Sequence[PersonalitySpec], sessions: int
) -> None:
    if not conditions:
        raise StudyError(errors.NO_CONDITIONS)
    if not personalities:
        raise StudyError(errors.NO_PERSONALITIES)
    if not 1 <= sessions <= MAX_SESSIONS_PER_PARTICIPANT:
        raise StudyError(
            errors.BAD_SESSIONS_PER_PARTICIPANT.format(maximum=MAX_SESSIONS_PER_PARTICIPANT, value=sessions)
        )
    seen_keys: set[str] = set()
    for c in conditions:
        if c.key in seen_keys:
            raise StudyError(errors.DUPLICATE_CONDITION.format(key=c.key))
        seen_keys.add(c.key)
    seen_labels: set[str] = set()
    label_max = Personality._meta.get_field("label").max_length
    for p in personalities:
        if len(p.label) > label_max:
            raise StudyError(errors.LABEL_TOO_LONG.format(label=p.label, maximum=label_max))
        if p.label in seen_labels:
            raise StudyError(errors.DUPLICATE_PERSONALITY.format(label=p.label))
        seen_labels.add(p.label)
        for trait, value in (("C", p.w_c), ("E", p.w_e), ("A", p.w_a)):
            if not isinstance(value, int | float) or not math.isfinite(value) or not -1 <= value <= 1:
                raise StudyError(errors.WEIGHT_OUT_OF_RANGE.format(label=p.label, trait=trait, value=value))


def _schedule_specs(study: Study) -> list[schedule.SchedulePersonality]:
    return [
        schedule.SchedulePersonality(label=p.label, c=p.w_c, e=p.w_e, a=p.w_a) for p in study.personalities.all()
    ]


def _build_rows(study: Study, participants: int, seed: int) -> list[schedule.ScheduleRow]:
    """Balanced rows; more sessions than personalities means some are met twice, evenly."""
    specs = _schedule_specs(study)
    try:
        return schedule.build_schedule(
            personalities=specs,
            sessions_per_participant=study.sessions_per_participant,
            participants=participants,
            seed=seed,
            allow_repeats=study.sessions_per_participant > len(specs),
        )
    except schedule.ScheduleError as exc:
        raise StudyError(str(exc)) from exc


def _write_rows(*, study: Study, condition: Condition, rows: Sequence[schedule.ScheduleRow], pilot: bool,
                start_index: int) -> None:
    by_label = {p.label: p for p in study.personalities.all()}
    for offset, row in enumerate(rows):
        db_row = ScheduleRow.objects.create(
            study=study, condition=condition, index=start_index + offset, pilot=pilot
        )
        ScheduleEntry.objects.bulk_create(
            ScheduleEntry(row=db_row, position=pos, personality=by_label[spec.label])
            for pos, spec in enumerate(row.personalities, start=1)
        )


def _check_robot_choices(pole_rule: str, memory_persistence: str, self_correction: str = SelfCorrection.AT_END,
                         dominance_rule: str = DominanceRule.SUM) -> None:
    """The robot's design choices are named settings: an unknown one is refused, in words."""
    if pole_rule not in PoleRule.values:
        raise StudyError(errors.UNKNOWN_POLE_RULE.format(rule=pole_rule))
    if memory_persistence not in MemoryPersistence.values:
        raise StudyError(errors.UNKNOWN_MEMORY_PERSISTENCE.format(value=memory_persistence))
    if self_correction not in SelfCorrection.values:
        raise StudyError(errors.UNKNOWN_SELF_CORRECTION.format(value=self_correction))
    if dominance_rule not in DominanceRule.values:
        raise StudyError(errors.UNKNOWN_DOMINANCE_RULE.format(value=dominance_rule))


def _set_instruments(study: Study, instruments: Sequence[str], actor: Any) -> None:
    """What is asked after each session: questionnaires checks the names and the BFI-10 rule."""
    from questionnaires import services as q_services
    from questionnaires.errors import QuestionnaireError

    try:
        q_services.study_instruments_set(study=study, names=instruments, actor=actor)
    except QuestionnaireError as exc:
        raise StudyError(exc.message) from exc


def _write_design(study: Study, conditions: Sequence[ConditionSpec], personalities: Sequence[PersonalitySpec]) -> None:
    """Conditions, personalities and each condition's counterbalanced rows (seeded per condition)."""
    Condition.objects.bulk_create(
        Condition(study=study, key=c.key, label=c.label, verbal=c.verbal, order=i)
        for i, c in enumerate(conditions)
    )
    Personality.objects.bulk_create(
        Personality(study=study, label=p.label, w_c=p.w_c, w_e=p.w_e, w_a=p.w_a, order=i)
        for i, p in enumerate(personalities)
    )
    for condition in study.conditions.all():
        rows = _build_rows(study, study.participants_per_condition, derived_seed(study.seed, study.slug, condition.key))
        _write_rows(study=study, condition=condition, rows=rows, pilot=False, start_index=1)


@transaction.atomic
def study_create(
    *,
    name: str,
    slug: str,
    conditions: Sequence[ConditionSpec] = PAPER_CONDITIONS,
    personalities: Sequence[PersonalitySpec] | None = None,
    sessions_per_participant: int = 3,
    participants_per_condition: int = 24,
    language: str = Study.Language.EN,
    seed: int = 0,
    consent_text: str = "",
    status: str = Study.Status.DRAFT,
    created_by: Any = None,
    instruments: Sequence[str] | None = None,
    webcam: bool = False,
    pole_rule: str = PoleRule.WEIGHTED,
    memory_persistence: str = MemoryPersistence.PARTICIPANT,
    self_correction: str = SelfCorrection.AT_END,
    dominance_rule: str = DominanceRule.SUM,
) -> Study:
    """Create a study with its design and its whole counterbalanced schedule, or nothing at all.

    ``instruments``: what is asked after each session (None: the paper's BFI-10 + open question);
    ``webcam``: participants are asked for their camera so the robot perceives their emotion;
    ``pole_rule``: which of the robot's poles shapes each action (`cognition.dispatcher.POLE_RULES`);
    ``memory_persistence``: whether the robot's Episodic Memory of a participant carries over;
    ``self_correction``: when the robot re-centres its own off-centre blocks (`cognition.dispatcher`);
    ``dominance_rule``: who places the first block (`cognition.prospection.dominance`).
    """
    personalities = list(personalities if personalities is not None else paper_personalities())
    _validate_design(conditions, personalities, sessions_per_participant)
    if Study.objects.filter(slug=slug).exists():
        raise StudyError(errors.DUPLICATE_STUDY_SLUG.format(slug=slug))
    _check_robot_choices(pole_rule, memory_persistence, self_correction, dominance_rule)
    study = Study.objects.create(
        name=name, slug=slug, sessions_per_participant=sessions_per_participant,
        participants_per_condition=participants_per_condition, language=language, seed=seed,
        consent_text=consent_text, status=status, created_by=created_by, webcam=webcam,
        pole_rule=pole_rule, memory_persistence=memory_persistence, self_correction=self_correction,
        dominance_rule=dominance_rule,
    )
    if instruments is not None:
        _set_instruments(study, instruments, created_by)
    _write_design(study, conditions, personalities)
    audit_record(actor=created_by, study=study, action="study_create", target=slug,
                 details={"conditions": [c.key for c in conditions], "personalities": len(personalities),
                          "pole_rule": pole_rule, "memory_persistence": memory_persistence,
                          "self_correction": self_correction, "dominance_rule": dominance_rule})
    return study


@transaction.atomic
def study_set_status(*, study: Study, status: str, actor: Any = None) -> Study:
    """Open or close a study (enrollment only happens while open)."""
    study.status = Study.Status(status)
    study.save(update_fields=["status"])
    audit_record(actor=actor, study=study, action="study_status", target=study.slug, details={"status": status})
    return study


def _least_filled_condition(study: Study, *, pilot: bool) -> list[Condition]:
    """Conditions ordered by how many participants of the same kind (real, or pilot) they already have.

    Real participants are balanced among real ones only, so pilots never shift the real balance;
    pilots are balanced among pilots, so a pilot covers every condition too. Withdrawn participants
    do not count: their condition's freed row goes to the replacement.
    """
    return list(
        study.conditions.annotate(
            # who holds a row: a dropout or a withdrawal gave theirs back, so their condition is refilled first
            n=Count("participants", filter=Q(participants__pilot=pilot, participants__schedule_row__isnull=False))
        ).order_by("n", "order", "id")
    )


def _next_code(study: Study, pilot: bool) -> str:
    prefix = "PILOT" if pilot else "P"
    n = study.participants.filter(pilot=pilot).count() + 1
    while study.participants.filter(code=f"{prefix}{n:03d}").exists():
        n += 1
    return f"{prefix}{n:03d}"


def _extend_pilot_rows(study: Study, condition: Condition) -> None:
    """Pilot rows come from their own seed stream, so pilots never touch the real balance."""
    start = (ScheduleRow.objects.filter(condition=condition, pilot=True).count()) + 1
    rows = _build_rows(study, PILOT_ROW_BATCH, derived_seed(study.seed, study.slug, condition.key, "pilot", start))
    _write_rows(study=study, condition=condition, rows=rows, pilot=True, start_index=start)


@transaction.atomic
def participant_enroll(
    *, study: Study, code: str | None = None, pilot: bool = False, actor: Any = None
) -> Participant:
    """Give a new participant the least-filled condition and that condition's next unused row.

    The study row is locked first (``SELECT … FOR UPDATE`` on PostgreSQL; SQLite transactions are
    IMMEDIATE, so the whole write is serialised), which is what makes two simultaneous enrollments
    never share a row. Pilot participants use pilot rows and are not counted in the balance.
    """
    study = Study.objects.select_for_update().get(pk=study.pk)
    if study.status != Study.Status.OPEN:
        raise StudyError(errors.STUDY_NOT_OPEN.format(study=study.slug, status=study.get_status_display().lower()))
    code = (code or "").strip() or _next_code(study, pilot)
    if not PARTICIPANT_CODE.fullmatch(code):
        raise StudyError(errors.BAD_PARTICIPANT_CODE.format(code=code))
    if study.participants.filter(code=code).exists():
        raise StudyError(errors.DUPLICATE_PARTICIPANT_CODE.format(code=code))
    row: ScheduleRow | None = None
    for condition in _least_filled_condition(study, pilot=pilot):
        free = ScheduleRow.objects.filter(condition=condition, pilot=pilot, participant__isnull=True)
        row = free.order_by("index").first()
        if row is None and pilot:
            _extend_pilot_rows(study, condition)
            row = free.order_by("index").first()
        if row is not None:
            break
    if row is None:
        raise StudyError(errors.STUDY_FULL.format(study=study.slug))
    try:
        with transaction.atomic():
            participant = Participant.objects.create(
                study=study, code=code, condition=row.condition, schedule_row=row, pilot=pilot
            )
    except IntegrityError as exc:  # the unique constraints are the last line of defence
        raise StudyError(errors.DUPLICATE_PARTICIPANT_CODE.format(code=code)) from exc
    Session.objects.bulk_create(
        Session(
            participant=participant,
            index=entry.position,
            personality=entry.personality,
            seed=derived_seed(study.seed, study.slug, participant.code, entry.position),
        )
        for entry in row.entries.select_related("personality")
    )
    audit_record(actor=actor, study=study, action="participant_enroll", target=code,
                 details={"condition": row.condition.key, "row": row.index, "pilot": pilot})
    return participant


@transaction.atomic
def participant_link_reveal(*, participant: Participant, actor: Any) -> str:
    """A researcher asks to see a participant's secret link again: recorded in the audit log
    (who, when, which code), because anyone holding the link can take part in that name."""
    audit_record(actor=actor, study=participant.study, action="participant_link_reveal", target=participant.code)
    return participant.token
