"""Study creation and enrollment: balance, pilots, and bad input writing nothing."""

from __future__ import annotations

from collections import Counter

import pytest

from studyapp import errors
from studyapp.design import selectors, services
from studyapp.design.services import ConditionSpec, PersonalitySpec
from studyapp.errors import StudyError
from studyapp.journey.sessions import session_complete, session_start
from studyapp.live import lifecycle as live_services
from studyapp.models import Participant, ScheduleRow, Session, Study

pytestmark = pytest.mark.django_db


def test_paper_study_has_balanced_rows_per_condition(paper_study):
    assert [c.key for c in paper_study.conditions.all()] == ["not_speaking", "speaking"]
    assert paper_study.personalities.count() == 12
    for condition in paper_study.conditions.all():
        rows = ScheduleRow.objects.filter(condition=condition, pilot=False)
        assert rows.count() == 24
        labels = Counter(e.personality.label for r in rows for e in r.entries.all())
        assert set(labels.values()) == {6}


def test_enrollment_alternates_conditions_and_uses_rows_in_order(paper_study):
    people = [services.participant_enroll(study=paper_study) for _ in range(6)]
    assert Counter(p.condition.key for p in people) == {"not_speaking": 3, "speaking": 3}
    for key in ("not_speaking", "speaking"):
        idx = [p.schedule_row.index for p in people if p.condition.key == key]
        assert idx == [1, 2, 3]
    p = people[0]
    sessions = list(p.sessions.order_by("index"))
    assert [s.personality_id for s in sessions] == [
        e.personality_id for e in p.schedule_row.entries.order_by("position")
    ]
    assert len({s.seed for s in sessions}) == 3


def test_full_design_enrolls_48_then_refuses(paper_study):
    for _ in range(48):
        services.participant_enroll(study=paper_study)
    with pytest.raises(StudyError) as exc:
        services.participant_enroll(study=paper_study)
    assert exc.value.message == errors.STUDY_FULL.format(study="paper")
    assert Participant.objects.count() == 48
    for table in selectors.study_balance(study=paper_study):
        for _, cells, total in table.rows:
            assert total.filled == total.planned == 6
            assert all(c.filled == c.planned == 2 for c in cells)


def test_pilots_never_consume_or_count_toward_balance(paper_study):
    pilots = [services.participant_enroll(study=paper_study, pilot=True) for _ in range(30)]
    assert all(p.schedule_row.pilot for p in pilots)
    assert Counter(p.condition.key for p in pilots) == {"not_speaking": 15, "speaking": 15}
    assert ScheduleRow.objects.filter(pilot=False, participant__isnull=False).count() == 0
    real = services.participant_enroll(study=paper_study)
    assert real.schedule_row.index == 1 and not real.schedule_row.pilot
    assert all(t.enrolled == (1 if t.condition == real.condition else 0)
               for t in selectors.study_balance(study=paper_study))


def test_duplicate_code_is_refused_and_nothing_written(paper_study):
    services.participant_enroll(study=paper_study, code="X1")
    before = (Participant.objects.count(), Session.objects.count())
    with pytest.raises(StudyError) as exc:
        services.participant_enroll(study=paper_study, code="X1")
    assert exc.value.message == errors.DUPLICATE_PARTICIPANT_CODE.format(code="X1")
    assert (Participant.objects.count(), Session.objects.count()) == before


@pytest.mark.parametrize("status", [Study.Status.DRAFT, Study.Status.CLOSED])
def test_enrolling_into_a_study_that_is_not_open_is_refused(paper_study, status):
    services.study_set_status(study=paper_study, status=status)
    with pytest.raises(StudyError) as exc:
        services.participant_enroll(study=paper_study)
    assert "can only be enrolled while it is open" in exc.value.message
    assert Participant.objects.count() == 0


@pytest.mark.parametrize("bad", [1.5, -1.01, float("nan")])
def test_weights_out_of_range_write_nothing(db, bad):
    with pytest.raises(StudyError) as exc:
        services.study_create(
            name="Bad", slug="bad", personalities=[PersonalitySpec("X", bad, 0, 0)]
        )
    assert "between -1 and 1" in exc.value.message
    assert Study.objects.count() == 0


def test_duplicate_slug_and_unknown_slug(paper_study):
    with pytest.raises(StudyError) as exc:
        services.study_create(name="Again", slug="paper")
    assert exc.value.message == errors.DUPLICATE_STUDY_SLUG.format(slug="paper")
    with pytest.raises(StudyError) as exc:
        services.study_create(name="Rule", slug="rule", pole_rule="strongest")
    assert exc.value.message == errors.UNKNOWN_POLE_RULE.format(rule="strongest")
    with pytest.raises(StudyError) as exc:
        services.study_create(name="Mem", slug="mem", memory_persistence="forever")
    assert exc.value.message == errors.UNKNOWN_MEMORY_PERSISTENCE.format(value="forever")
    new = services.study_create(name="New", slug="new")
    assert (new.pole_rule, new.memory_persistence) == ("weighted", "participant")  # the paper-closest defaults
    with pytest.raises(StudyError) as exc:
        selectors.study_get(slug="nope")
    assert exc.value.message == errors.UNKNOWN_STUDY.format(slug="nope")


def test_custom_design_single_condition_two_sessions(db):
    study = services.study_create(
        name="Custom", slug="custom",
        conditions=[ConditionSpec("speaking", "Speaking", True)],
        personalities=[PersonalitySpec("HE", 0, 1, 0), PersonalitySpec("LE", 0, -1, 0),
                       PersonalitySpec("HA", 0, 0, 1)],
        sessions_per_participant=2, participants_per_condition=9, status=Study.Status.OPEN,
    )
    people = [services.participant_enroll(study=study) for _ in range(9)]
    counts = Counter(s.personality.label for p in people for s in p.sessions.all())
    assert sum(counts.values()) == 18 and max(counts.values()) - min(counts.values()) <= 1
    assert all(len({s.personality_id for s in p.sessions.all()}) == 2 for p in people)


def test_session_start_walks_the_schedule_in_order(paper_study):
    from django.utils import timezone

    p = services.participant_enroll(study=paper_study)
    first, second, _ = p.sessions.order_by("index")
    with pytest.raises(StudyError) as exc:
        session_start(session=first)
    assert exc.value.message == errors.PARTICIPANT_NO_CONSENT
    p.consent_at = timezone.now()
    p.save()
    with pytest.raises(StudyError):
        session_start(session=second)
    session_start(session=first)
    live_services.session_finish_game(session=first)
    session_complete(session=first)
    assert session_start(session=second).status == Session.Status.RUNNING


def test_more_sessions_than_personalities_repeats_evenly(db):
    study = services.study_create(
        name="Rep", slug="rep", conditions=[ConditionSpec("speaking", "Speaking", True)],
        personalities=[PersonalitySpec("HE", 0, 1, 0), PersonalitySpec("LE", 0, -1, 0)],
        sessions_per_participant=4, participants_per_condition=3, status=Study.Status.OPEN,
    )
    p = services.participant_enroll(study=study)
    assert Counter(s.personality.label for s in p.sessions.all()) == {"HE": 2, "LE": 2}


@pytest.mark.parametrize("code", ["a/b", "<b>x</b>", "x" * 41, "sp ace"])
def test_participant_codes_that_would_break_urls_are_refused(paper_study, code):
    with pytest.raises(StudyError) as exc:
        services.participant_enroll(study=paper_study, code=code)
    assert exc.value.message == errors.BAD_PARTICIPANT_CODE.format(code=code)
    assert Participant.objects.count() == 0


def test_personality_labels_longer_than_the_column_are_refused(db):
    with pytest.raises(StudyError) as exc:
        services.study_create(name="Long", slug="long", personalities=[PersonalitySpec("X" * 41, 1, 0, 0)])
    assert exc.value.message == errors.LABEL_TOO_LONG.format(label="X" * 41, maximum=40)
    assert not Study.objects.exists()


def test_ending_a_game_by_hand_is_recorded_and_refused_while_a_worker_plays(paper_study, researcher):
    from django.utils import timezone

    from studyapp.models import SessionEvent

    p = services.participant_enroll(study=paper_study)
    p.consent_at = timezone.now()
    p.save()
    session = p.sessions.get(index=1)
    session_start(session=session)
    Session.objects.filter(pk=session.pk).update(worker="worker@host")
    with pytest.raises(StudyError) as exc:
        live_services.session_finish_game(session=session, actor=researcher)
    assert exc.value.message == errors.SESSION_PLAYED_BY_WORKER.format(session=1)
    Session.objects.filter(pk=session.pk).update(worker="")
    live_services.session_finish_game(session=session, actor=researcher)
    event = SessionEvent.objects.get(session=session, kind="status")
    assert event.payload["by"] == "rita" and "by the experimenter" in event.payload["reason"]


def test_study_create_chooses_instruments_and_webcam(db):
    from questionnaires import selectors as q_selectors
    from questionnaires.models import StudyInstrument

    study = services.study_create(name="G", slug="g", instruments=["open_impression", "godspeed", "bfi10"], webcam=True)
    assert q_selectors.study_instruments(study=study) == ("bfi10", "godspeed", "open_impression") and study.webcam
    assert services.study_create(name="D", slug="d").webcam is False
    assert q_selectors.study_instruments(study=Study.objects.get(slug="d")) == ("bfi10", "open_impression")
    for names, message in ((["godspeed"], "BFI-10"), (["bfi10", "sus"], "sus")):
        with pytest.raises(StudyError, match=message):
            services.study_create(name="X", slug="x", instruments=names)
        assert not Study.objects.filter(slug="x").exists()  # nothing at all was written
    assert StudyInstrument.objects.count() == 3


def test_study_pole_rules_are_the_dispatchers():
    from cognition.dispatcher import POLE_RULES
    from studyapp.models import PoleRule

    assert tuple(PoleRule.values) == POLE_RULES
