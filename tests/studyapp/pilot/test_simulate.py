"""A small pilot through the real pipeline: PyBullet arm, planner, generator, services, report."""

from __future__ import annotations

import pytest
from django.core.management import call_command

from questionnaires.models import Response
from studyapp.design import selectors, services
from studyapp.design.services import ConditionSpec, PersonalitySpec
from studyapp.models import Session, SessionEvent, Study
from studyapp.pilot.simulate import simulate_study

pytestmark = pytest.mark.django_db(transaction=True)


@pytest.fixture
def small_study(db, embedded_redis):
    return services.study_create(
        name="Pilot me", slug="pilot-me", status=Study.Status.OPEN, participants_per_condition=4,
        conditions=[ConditionSpec("speaking", "Speaking", True), ConditionSpec("not_speaking", "Not-Speaking", False)],
        personalities=[PersonalitySpec("HE+LA", 0, 1, -1), PersonalitySpec("LE+HA", 0, -1, 1)],
        sessions_per_participant=1,
    )


def test_pilot_runs_real_sessions_and_never_touches_the_balance(small_study, tmp_path):
    result = simulate_study(study=small_study, participants=2, seed=4, report_dir=tmp_path / "report")
    assert result.participants == 2 and result.sessions == 2 and result.valid_boards == 2
    sessions = Session.objects.filter(participant__study=small_study)
    assert all(s.participant.pilot and s.status == Session.Status.COMPLETED for s in sessions)
    for s in sessions:
        kinds = set(SessionEvent.objects.filter(session=s).values_list("kind", flat=True))
        assert {"start", "action", "human_move", "perception", "plan", "end"} <= kinds
        start = SessionEvent.objects.get(session=s, kind="start").payload
        assert start["generator"].split(":")[0] in ("model", "rules")  # the data says which generator acted
        assert result.generator == start["generator"]  # ... and so does the pilot's summary
        assert start["pole_rule"] == "weighted" and start["memory_from"] is None  # the study's design choices
        assert (start["self_correction"], start["dominance_rule"]) == ("at_end", "sum")
        assert s.memory["episodic_end"]["condition"] == s.participant.condition.key  # kept for a next session
        perception = SessionEvent.objects.filter(session=s, kind="perception").first().payload
        assert perception["source"] == "bot"
        assert Response.objects.filter(session=s, status="submitted").count() == 2
    for table in selectors.study_balance(study=small_study):
        assert table.enrolled == 0
    assert (tmp_path / "report" / "report.html").exists()
    assert result.summary()["sessions_per_s"] > 0
    assert set(result.seconds) >= {"enroll", "games", "questionnaires", "report"}


def test_pilot_command_and_bad_input(small_study, tmp_path):
    with pytest.raises(ValueError, match="at least one simulated participant"):
        simulate_study(study=small_study, participants=0, seed=1)
    from django.core.management import CommandError

    with pytest.raises(CommandError, match="between 0 and 1"):
        call_command("simulate_study", "pilot-me", "--participants", "1", "--rush-rate", "2")
    with pytest.raises(CommandError, match="no study"):
        call_command("simulate_study", "nope", "--participants", "1")


def test_pilot_command_warns_when_the_robot_would_follow_the_rules(small_study, monkeypatch):
    """Without a trained model the pilot still runs, but the researcher is told it is not the real robot."""
    from io import StringIO

    from cognition.generator.rules import RuleBasedGenerator
    from studyapp.live.runner import edges

    monkeypatch.setattr(edges, "_GENERATOR", RuleBasedGenerator())
    out, err = StringIO(), StringIO()
    call_command("simulate_study", "pilot-me", "--participants", "1", "--no-report", stdout=out, stderr=err)
    assert "no trained Personality Generator" in err.getvalue()
    assert "generator: rules:" in out.getvalue()
