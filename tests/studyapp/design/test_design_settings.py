"""Self-correction and the dominance rule as study settings (issue 18): named, paper-closest by
default, refused in words when unknown, shown on the study page, recorded in every session's
start event and stated in the report's methods paragraph."""

import importlib

import pytest
from django.urls import reverse

from cognition.dispatcher import SELF_CORRECTIONS
from cognition.personality import Personality
from cognition.prospection import DOMINANCE_RULES, Prospection
from studyapp import errors
from studyapp.data.analysis.methods import DESIGN_SENTENCES, design_sentence
from studyapp.design import services
from studyapp.design.services import StudyError
from studyapp.live import events as event_schema
from studyapp.live.runner.edges import start_payload
from studyapp.models import DominanceRule, SelfCorrection, Study


def test_the_choices_are_cognitions_and_the_methods_can_state_each():
    assert set(SelfCorrection.values) == set(SELF_CORRECTIONS)
    assert set(DominanceRule.values) == set(DOMINANCE_RULES)
    assert set(DESIGN_SENTENCES["self_correction"]) == set(SELF_CORRECTIONS)
    assert set(DESIGN_SENTENCES["dominance_rule"]) == set(DOMINANCE_RULES)


@pytest.mark.django_db
def test_new_studies_get_the_paper_closest_defaults_and_unknown_values_are_refused():
    new = services.study_create(name="New", slug="new")
    assert (new.self_correction, new.dominance_rule) == ("at_end", "sum")
    with pytest.raises(StudyError) as exc:
        services.study_create(name="X", slug="x", self_correction="later")
    assert exc.value.message == errors.UNKNOWN_SELF_CORRECTION.format(value="later")
    with pytest.raises(StudyError) as exc:
        services.study_create(name="Y", slug="y", dominance_rule="loudest")
    assert exc.value.message == errors.UNKNOWN_DOMINANCE_RULE.format(value="loudest")
    assert not Study.objects.filter(slug__in=("x", "y")).exists()


def test_existing_studies_keep_todays_behaviour_through_the_migration():
    migration = importlib.import_module("studyapp.migrations.0011_issue18_self_correction_dominance")
    added = {op.name: op.field.default for op in migration.Migration.operations
             if type(op).__name__ == "AddField"}
    assert added == {"self_correction": "now", "dominance_rule": "sum"}   # what they ran with
    altered = [op for op in migration.Migration.operations if type(op).__name__ == "AlterField"]
    assert [(op.name, op.field.default) for op in altered] == [("self_correction", "at_end")]


def test_the_form_sets_them_and_the_study_page_shows_them(client, researcher):
    client.force_login(researcher)
    resp = client.post(reverse("dashboard:study_create"), {
        "name": "Mine", "slug": "mine", "language": "en", "conditions": ["speaking"],
        "sessions_per_participant": 1, "participants_per_condition": 2, "seed": 1,
        "instruments": ["bfi10"], "self_correction": "human", "dominance_rule": "either_pole",
    })
    assert resp.status_code == 302
    study = Study.objects.get(slug="mine")
    assert (study.self_correction, study.dominance_rule) == ("human", "either_pole")
    page = client.get(reverse("dashboard:study_detail", args=["mine"])).content.decode()
    assert "own mistakes: Left to the participant: the robot never re-centres its own blocks" in page
    assert "Who starts: The robot starts if it is extrovert or disagreeable" in page
    resp = client.post(reverse("dashboard:study_create"), {
        "name": "Bad", "slug": "bad", "language": "en", "conditions": ["speaking"],
        "sessions_per_participant": 1, "participants_per_condition": 2, "seed": 1,
        "instruments": ["bfi10"], "self_correction": "later",
    })
    assert resp.status_code == 400 and "later" in resp.content.decode()
    assert not Study.objects.filter(slug="bad").exists()


@pytest.mark.django_db
def test_every_start_event_records_them():
    study = services.study_create(name="S", slug="s", status=Study.Status.OPEN, participants_per_condition=1,
                                  self_correction="now", dominance_rule="human_first")
    participant = services.participant_enroll(study=study)
    session = participant.sessions.first()
    person = Personality.parse("E=1")
    pro = Prospection(person, verbal=True, dominance_rule=study.dominance_rule)
    payload = start_payload(session=session, personality=person, verbal=True, prospection=pro,
                            comfort=pro.initial_comfort(), resumed=False, embodiment="text")
    assert (payload["self_correction"], payload["dominance_rule"]) == ("now", "human_first")
    event_schema.validate("start", payload)
    assert not pro.robot_starts()   # an extrovert waits for the participant under human_first


def test_the_methods_paragraph_states_them():
    sentence = design_sentence({"self_correction": "at_end", "dominance_rule": "sum"})
    assert "left the blocks it had itself placed off-centre in sight until the board was full" in sentence
    assert "extroversion weight exceeded its agreeableness weight (ties let the participant start)" in sentence
    assert "never re-centred" in design_sentence({"self_correction": "human"})
