"""Questionnaire services: stored shuffle, drafts, exactly-once submit, tampering, flags, exclusion."""

from __future__ import annotations

import pytest

from questionnaires import errors, selectors, services
from questionnaires.errors import QuestionnaireError
from questionnaires.models import Answer, ItemTextOverride, Response
from questionnaires.services import AnswerInput
from studyapp.models import AuditEntry, Participant, Session
from tests.questionnaires.helpers import bfi_values

pytestmark = pytest.mark.django_db


def inputs(values: dict) -> list[AnswerInput]:
    return [AnswerInput(item_id=k, value=v, ms=1500) for k, v in values.items()]


def submit_bfi(p, session, **overrides):
    return services.response_submit(participant=p, session=session, instrument="bfi10",
                                    answers=inputs(bfi_values(**overrides)))


def nothing_written():
    return Answer.objects.count(), Response.objects.filter(status="submitted").count()


def test_shuffle_is_seeded_stored_and_stable(study, enroll):
    p = enroll(study)
    s = p.sessions.get(index=1)
    r1 = services.response_open(participant=p, session=s, instrument="bfi10")
    r2 = services.response_open(participant=p, session=s, instrument="bfi10")
    assert r1.pk == r2.pk and r1.order == r2.order
    assert sorted(r1.order) == sorted(selectors.get_instrument("bfi10").item_ids)
    assert r1.order == services.shuffled_order(selectors.get_instrument("bfi10"), r1.seed)
    assert r1.order != list(selectors.get_instrument("bfi10").item_ids)  # seeded shuffle, not published order
    others = {tuple(services.response_open(participant=q, session=q.sessions.get(index=1), instrument="bfi10").order)
              for q in [enroll(study) for _ in range(4)]}
    assert len(others | {tuple(r1.order)}) > 1  # different responses, different orders


def test_open_question_not_shuffled_and_texts_stored(study, enroll):
    p = enroll(study)
    s = p.sessions.get(index=1)
    r = services.response_open(participant=p, session=s, instrument="open_impression")
    assert r.order == ["open_impression"]
    assert r.texts["open_impression"] == "Write your impression of interacting with the robot."


def test_autosave_positions_and_changes(study, enroll):
    p = enroll(study)
    s = p.sessions.get(index=1)
    a = services.answer_save(participant=p, session=s, instrument="bfi10", item_id="bfi10_3", value="4",
                             ms_on_item=2000)
    r = Response.objects.get()
    assert a.value == 4 and a.position == r.order.index("bfi10_3") + 1 and a.ms_on_item == 2000
    a = services.answer_save(participant=p, session=s, instrument="bfi10", item_id="bfi10_3", value=2,
                             ms_on_item=500)
    assert (a.value, a.changes, a.ms_on_item) == (2, 2, 2500)
    assert Answer.objects.count() == 1
    assert r.status == Response.Status.DRAFT


def test_server_measures_time_when_client_does_not(study, enroll):
    p = enroll(study)
    s = p.sessions.get(index=1)
    a = services.answer_save(participant=p, session=s, instrument="bfi10", item_id="bfi10_1", value=1,
                             ms_on_item="garbage")
    assert 0 <= a.ms_on_item < 60_000


def test_submit_scores_flags_completes_session_and_audits(study, enroll):
    p = enroll(study)
    s = p.sessions.get(index=1)
    res = submit_bfi(p, s, bfi10_1=1, bfi10_6=5)
    assert res.created and not res.session_completed
    r = res.response
    assert r.status == "submitted" and r.attention_ok is True and r.speed_flag is False
    assert r.scores["extraversion"] == 5.0 and r.scores["openness"] == 3.0
    assert r.duration_ms == 11 * 1500
    assert AuditEntry.objects.filter(action="response_submit").count() == 1
    res2 = services.response_submit(participant=p, session=s, instrument="open_impression",
                                    answers=[AnswerInput("open_impression", "Nice robot")])
    assert res2.session_completed
    assert Session.objects.get(pk=s.pk).status == Session.Status.COMPLETED


def test_attention_failure_is_flagged_not_blocked(study, enroll):
    p = enroll(study)
    res = submit_bfi(p, p.sessions.get(index=1), bfi10_attention=3)
    assert res.created and res.response.attention_ok is False


def test_double_submit_yields_one_response(study, enroll):
    p = enroll(study)
    s = p.sessions.get(index=1)
    first = submit_bfi(p, s)
    second = submit_bfi(p, s, bfi10_1=5)  # a retry with different values changes nothing
    assert first.created and not second.created
    assert second.response.pk == first.response.pk
    assert Response.objects.filter(session=s, instrument="bfi10").count() == 1
    assert Answer.objects.get(item_id="bfi10_1").value == 3
    assert AuditEntry.objects.filter(action="response_submit").count() == 1


def test_autosave_after_submit_is_refused(study, enroll):
    p = enroll(study)
    s = p.sessions.get(index=1)
    submit_bfi(p, s)
    with pytest.raises(QuestionnaireError) as exc:
        services.answer_save(participant=p, session=s, instrument="bfi10", item_id="bfi10_1", value=1)
    assert exc.value.message == str(errors.ALREADY_SUBMITTED)


def test_incomplete_submit_keeps_drafts_but_does_not_submit(study, enroll):
    p = enroll(study)
    s = p.sessions.get(index=1)
    values = bfi_values()
    del values["bfi10_7"]
    with pytest.raises(QuestionnaireError) as exc:
        services.response_submit(participant=p, session=s, instrument="bfi10", answers=inputs(values))
    r = Response.objects.get()
    pos = r.order.index("bfi10_7") + 1
    assert exc.value.message == errors.INCOMPLETE.format(positions=str(pos))
    assert r.status == "draft" and r.answers.count() == 10


@pytest.mark.parametrize(
    ("answers", "message"),
    [
        ([AnswerInput("bfi10_1", 6)], errors.VALUE_OUT_OF_RANGE.format(item="bfi10_1", low=1, high=5, value=6)),
        ([AnswerInput("bfi10_1", 0)], errors.VALUE_OUT_OF_RANGE.format(item="bfi10_1", low=1, high=5, value=0)),
        ([AnswerInput("bfi10_1", "3.0")],
         errors.VALUE_OUT_OF_RANGE.format(item="bfi10_1", low=1, high=5, value="3.0")),
        ([AnswerInput("bfi10_1", True)], errors.VALUE_OUT_OF_RANGE.format(item="bfi10_1", low=1, high=5, value=True)),
        ([AnswerInput("bfi10_1", None)], errors.VALUE_OUT_OF_RANGE.format(item="bfi10_1", low=1, high=5, value=None)),
        ([AnswerInput("bfi10_1", "-1")], errors.VALUE_OUT_OF_RANGE.format(item="bfi10_1", low=1, high=5, value="-1")),
        ([AnswerInput("bfi10_2", 3), AnswerInput("bfi10_99", 3)], errors.UNKNOWN_ITEM.format(item="bfi10_99")),
        ([AnswerInput("godspeed_anth_1", 3)], errors.UNKNOWN_ITEM.format(item="godspeed_anth_1")),
        ([AnswerInput("bfi10_2", 3), AnswerInput("bfi10_2", 4)], errors.DUPLICATE_ITEM.format(item="bfi10_2")),
        ([], errors.NO_ANSWERS),
    ],
)
def test_tampered_answers_write_nothing(study, enroll, answers, message):
    p = enroll(study)
    s = p.sessions.get(index=1)
    before = nothing_written()
    with pytest.raises(QuestionnaireError) as exc:
        services.answers_save(participant=p, session=s, instrument="bfi10", answers=answers)
    assert exc.value.message == message
    assert nothing_written() == before
    with pytest.raises(QuestionnaireError):
        services.response_submit(participant=p, session=s, instrument="bfi10", answers=answers)
    assert nothing_written() == before


def test_text_answer_limits(study, enroll):
    p = enroll(study)
    s = p.sessions.get(index=1)
    with pytest.raises(QuestionnaireError) as exc:
        services.answer_save(participant=p, session=s, instrument="open_impression", item_id="open_impression",
                             value="x" * 5001)
    assert exc.value.message == errors.TEXT_TOO_LONG.format(item="open_impression", limit=5000)
    with pytest.raises(QuestionnaireError):
        services.answer_save(participant=p, session=s, instrument="open_impression", item_id="open_impression",
                             value=5)
    assert Answer.objects.count() == 0


def test_another_participants_session_is_refused(study, enroll):
    alice, bob = enroll(study), enroll(study)
    bobs = bob.sessions.get(index=1)
    with pytest.raises(QuestionnaireError) as exc:
        services.answer_save(participant=alice, session=bobs, instrument="bfi10", item_id="bfi10_1", value=3)
    assert exc.value.message == str(errors.WRONG_SESSION)
    with pytest.raises(QuestionnaireError):
        services.response_submit(participant=alice, session=bobs, instrument="bfi10", answers=inputs(bfi_values()))
    with pytest.raises(QuestionnaireError):
        services.response_open(participant=alice, session=bobs, instrument="bfi10")
    assert Response.objects.count() == 0 and Answer.objects.count() == 0


def test_instrument_not_asked_and_session_not_in_questionnaire(study, enroll):
    p = enroll(study)
    with pytest.raises(QuestionnaireError) as exc:
        services.answer_save(participant=p, session=p.sessions.get(index=1), instrument="godspeed",
                             item_id="godspeed_anth_1", value=3)
    assert exc.value.message == errors.INSTRUMENT_NOT_ASKED.format(instrument="godspeed")
    with pytest.raises(QuestionnaireError) as exc:
        services.answer_save(participant=p, session=p.sessions.get(index=2), instrument="bfi10",
                             item_id="bfi10_1", value=3)
    assert exc.value.message == str(errors.QUESTIONNAIRE_CLOSED)
    assert Response.objects.count() == 0


def test_speed_flag_far_below_the_median(study, enroll):
    for _ in range(services.SPEED_MIN_RESPONSES):
        p = enroll(study)
        submit_bfi(p, p.sessions.get(index=1))  # 11 × 1500 ms
    fast = enroll(study)
    s = fast.sessions.get(index=1)
    res = services.response_submit(participant=fast, session=s, instrument="bfi10",
                                   answers=[AnswerInput(k, v, ms=100) for k, v in bfi_values().items()])
    assert res.response.speed_flag is True
    assert res.response.speed_median_ms == 11 * 1500
    normal = enroll(study)
    assert submit_bfi(normal, normal.sessions.get(index=1)).response.speed_flag is False


def test_exclude_keeps_the_response(study, enroll, researcher):
    p = enroll(study)
    r = submit_bfi(p, p.sessions.get(index=1)).response
    with pytest.raises(QuestionnaireError) as exc:
        services.response_exclude(response=r, reason="  ", actor=researcher)
    assert exc.value.message == str(errors.EXCLUSION_REASON_REQUIRED)
    r = services.response_exclude(response=r, reason="talked to the experimenter", actor=researcher)
    assert r.excluded and r.exclusion_reason == "talked to the experimenter" and r.excluded_by == researcher
    assert Response.objects.filter(pk=r.pk).exists() and r.answers.count() == 11
    with pytest.raises(QuestionnaireError):
        services.response_exclude(response=r, reason="again", actor=researcher)
    assert AuditEntry.objects.filter(action="response_exclude").count() == 1


def test_an_exclusion_can_be_undone_and_both_stay_in_the_audit_log(study, enroll, researcher):
    p = enroll(study)
    r = submit_bfi(p, p.sessions.get(index=1)).response
    with pytest.raises(QuestionnaireError) as exc:
        services.response_restore(response=r, reason="mistake", actor=researcher)
    assert exc.value.message == str(errors.NOT_EXCLUDED)
    r = services.response_exclude(response=r, reason="wrong participant", actor=researcher)
    with pytest.raises(QuestionnaireError) as exc:
        services.response_restore(response=r, reason=" ", actor=researcher)
    assert exc.value.message == str(errors.RESTORE_REASON_REQUIRED)
    assert Response.objects.get(pk=r.pk).excluded  # a refused restore writes nothing
    r = services.response_restore(response=r, reason="it was the right participant", actor=researcher)
    assert not r.excluded and r.exclusion_reason == "" and r.excluded_by is None and r.answers.count() == 11
    restore = AuditEntry.objects.get(action="response_restore")
    assert restore.details == {"reason": "it was the right participant", "was_excluded_for": "wrong participant"}
    assert AuditEntry.objects.filter(action="response_exclude").count() == 1


def test_item_text_override_is_shown_and_stored(make_study, enroll):
    study = make_study(slug="ov", language="it")
    ItemTextOverride.objects.create(study=study, instrument="bfi10", item_id="bfi10_1", language="it",
                                    text="Il robot è riservato e schivo.")
    p = enroll(study)
    r = services.response_open(participant=p, session=p.sessions.get(index=1), instrument="bfi10")
    assert r.language == "it"
    assert r.texts["bfi10_1"] == "Il robot è riservato e schivo."
    assert r.texts["bfi10_6"] == "Il robot è estroverso, socievole."


def test_godspeed_selected_per_study(make_study, enroll):
    study = make_study(slug="gs", instruments=("bfi10", "godspeed", "open_impression"))
    p = enroll(study)
    s = p.sessions.get(index=1)
    submit_bfi(p, s)
    gs = selectors.get_instrument("godspeed")
    res = services.response_submit(participant=p, session=s, instrument="godspeed",
                                   answers=[AnswerInput(i, 4) for i in gs.item_ids])
    assert res.response.scores["likeability"] == 4 and not res.session_completed
    assert res.response.order == list(gs.item_ids)


def test_finishing_the_last_session_completes_the_participant(study, enroll, finish):
    p = enroll(study)
    for index in (1, 2):
        if index == 2:
            finish(p, 2)
        s = p.sessions.get(index=index)
        submit_bfi(p, s)
        services.response_submit(participant=p, session=s, instrument="open_impression",
                                 answers=[AnswerInput("open_impression", "ok")])
    assert Participant.objects.get(pk=p.pk).status == Participant.Status.COMPLETED


def test_speed_flags_refresh_judges_early_responses_too(study, enroll):
    fast = enroll(study)
    services.response_submit(participant=fast, session=fast.sessions.get(index=1), instrument="bfi10",
                             answers=[AnswerInput(k, v, ms=50) for k, v in bfi_values().items()])
    for _ in range(services.SPEED_MIN_RESPONSES):
        p = enroll(study)
        submit_bfi(p, p.sessions.get(index=1))
    r = Response.objects.get(session__participant=fast)
    assert r.speed_flag is False  # nobody to compare with when it came in
    assert services.speed_flags_refresh(study=study) == 1
    r.refresh_from_db()
    assert r.speed_flag is True and r.speed_median_ms == 11 * 1500


def test_submitted_answers_reach_the_report_layout(study, enroll, researcher):
    """What questionnaires stores is what the export (and so the report) reads: scores, flags, the open text."""
    from studyapp.data.analysis.schema import SCORES_WIDE_COLUMNS
    from studyapp.data.export.rows import ExportOptions, responses_long_rows, scores_wide_rows

    p = enroll(study)
    s = p.sessions.get(index=1)
    r = submit_bfi(p, s, bfi10_1=1, bfi10_6=5, bfi10_attention=2).response
    services.response_submit(participant=p, session=s, instrument="open_impression",
                             answers=[AnswerInput("open_impression", "Friendly.")])
    services.response_exclude(response=r, reason="phone call", actor=researcher)
    everything = ExportOptions(include_excluded=True)
    rows = list(scores_wide_rows(study, everything))
    assert len(rows) == 1
    row = rows[0]
    assert set(SCORES_WIDE_COLUMNS) <= set(row)
    assert row["extraversion"] == 5.0 and row["attention_ok"] is False and row["open_text"] == "Friendly."
    assert row["excluded"] is True and row["exclusion_reason"].split(";") == ["attention_check", "manual"]
    assert list(scores_wide_rows(study, ExportOptions())) == []  # excluded sessions stay out by default
    long = list(responses_long_rows(study, everything))
    assert [x["position"] for x in long if x["instrument"] == "bfi10"] == list(range(1, 12))
    assert {x["item"] for x in long} == set(bfi_values())  # the open answer lives in scores_wide.open_text


def _autosave_all(p, session, values: dict) -> None:
    services.answers_save(participant=p, session=session, instrument="bfi10", answers=inputs(values))


def test_a_submit_resending_the_autosaved_drafts_submits_them_unchanged(study, enroll):
    p = enroll(study)
    s = p.sessions.get(index=1)
    values = bfi_values(bfi10_1=1)
    _autosave_all(p, s, values)
    before = {a.item_id: (a.value, a.changes, a.ms_on_item) for a in Answer.objects.all()}
    res = services.response_submit(participant=p, session=s, instrument="bfi10",
                                   answers=[AnswerInput(k, str(v)) for k, v in values.items()])
    assert res.created and res.response.status == "submitted"
    assert {a.item_id: (a.value, a.changes, a.ms_on_item) for a in Answer.objects.all()} == before


def test_a_submit_changing_an_autosaved_answer_stores_the_change(study, enroll):
    p = enroll(study)
    s = p.sessions.get(index=1)
    _autosave_all(p, s, bfi_values(bfi10_1=1))
    res = services.response_submit(participant=p, session=s, instrument="bfi10",
                                   answers=inputs(bfi_values(bfi10_1=4)))
    changed = Answer.objects.get(item_id="bfi10_1")
    assert res.created and (changed.value, changed.changes) == (4, 2)
    assert res.response.scores == services.scoring.scale_scores(
        selectors.get_instrument("bfi10"), {a.item_id: a.value for a in Answer.objects.all()})


def test_a_submit_with_a_bad_value_after_autosave_is_refused_and_writes_nothing(study, enroll):
    p = enroll(study)
    s = p.sessions.get(index=1)
    _autosave_all(p, s, bfi_values())
    with pytest.raises(QuestionnaireError):
        services.response_submit(participant=p, session=s, instrument="bfi10",
                                 answers=inputs(bfi_values(bfi10_2=9)))
    assert Response.objects.get().status == "draft" and Answer.objects.get(item_id="bfi10_2").changes == 1


def test_the_study_instruments_are_read_once_per_row_and_forgotten_when_set(make_study, django_assert_num_queries):
    study = make_study(slug="memo")
    study = type(study).objects.get(pk=study.pk)
    with django_assert_num_queries(1):
        first = selectors.study_instruments(study=study)
        assert selectors.study_instruments(study=study) == first
    assert "godspeed" not in first
    services.study_instruments_set(study=study, names=["bfi10", "godspeed", "open_impression"])
    assert "godspeed" in selectors.study_instruments(study=study)



def _read_then(change, study, enroll, monkeypatch):
    """A participant with one draft, whose next autosave reads its (draft) response, then sees
    ``change`` happen (another request) before it writes."""
    p = enroll(study)
    s = p.sessions.get(index=1)
    services.answer_save(participant=p, session=s, instrument="bfi10", item_id="bfi10_1", value=3)
    real_get, pending = selectors.response_get, [change]

    def read_then_change(**kwargs):
        response = real_get(**kwargs)
        if pending:
            pending.pop()(p, s)  # once: the change itself may read the response too
        return response

    monkeypatch.setattr(selectors, "response_get", read_then_change)
    return p, s


@pytest.mark.parametrize(("change", "message"), [
    (lambda p, s: submit_bfi(p, p.sessions.get(index=1)), errors.ALREADY_SUBMITTED),
    (lambda p, s: Session.objects.filter(pk=s.pk).update(status=Session.Status.ABORTED), errors.QUESTIONNAIRE_CLOSED),
    (lambda p, s: Response.objects.filter(session=s).delete(), errors.QUESTIONNAIRE_CLOSED),
], ids=["submitted-meanwhile", "session-closed-meanwhile", "erased-meanwhile"])
def test_what_changes_between_an_autosaves_read_and_its_write_is_seen_under_the_lock(
        change, message, study, enroll, monkeypatch):
    p, s = _read_then(change, study, enroll, monkeypatch)
    with pytest.raises(QuestionnaireError) as err:
        services.answer_save(participant=p, session=s, instrument="bfi10", item_id="bfi10_1", value=5)
    assert err.value.message == str(message)
    assert not Answer.objects.filter(item_id="bfi10_1", value=5).exists()


def test_a_draft_written_by_another_tab_meanwhile_is_updated_not_duplicated(study, enroll, monkeypatch):
    def other_tab(p, s):
        services.answer_save(participant=p, session=p.sessions.get(index=1), instrument="bfi10",
                             item_id="bfi10_2", value=1)

    p, s = _read_then(other_tab, study, enroll, monkeypatch)
    saved = services.answer_save(participant=p, session=s, instrument="bfi10", item_id="bfi10_2", value=4)
    row = Answer.objects.get(item_id="bfi10_2")
    assert saved.pk == row.pk and row.value == 4 and row.changes == 2
