"""Plain helpers shared by the questionnaire and journey tests (conftest fixtures wrap them)."""

from __future__ import annotations


def make_study(slug: str = "small", language: str = "en", sessions: int = 2, instruments: tuple[str, ...] = ()):
    """A small open study (1 condition, ``sessions`` sessions, 2 personalities) in ``language``."""
    from studyapp.design import services
    from studyapp.design.services import ConditionSpec, PersonalitySpec
    from studyapp.models import Study

    study = services.study_create(
        name=f"Study {slug}", slug=slug, language=language, status=Study.Status.OPEN, seed=3,
        conditions=[ConditionSpec(key="speaking", label="Speaking", verbal=True)],
        personalities=[PersonalitySpec("HC+HE", 1, 1, 0), PersonalitySpec("LC+LA", -1, 0, -1)],
        sessions_per_participant=sessions, participants_per_condition=40,
    )
    if instruments:
        from questionnaires.models import StudyInstrument

        for i, name in enumerate(instruments):
            StudyInstrument.objects.create(study=study, instrument=name, order=i)
    return study


def finish_game(participant, index: int):
    """What the experimenter's "mark game done" does."""
    from studyapp.journey.sessions import session_start
    from studyapp.live import lifecycle as live_services

    session = participant.sessions.get(index=index)
    session = session_start(session=session)
    return live_services.session_finish_game(session=session)


def enroll(study, *, code: str | None = None, ready: bool = True, game_done: bool = True):
    """Enroll a participant, optionally consented with demographics and its first game done."""
    from studyapp.design import services
    from studyapp.journey import consent as participant_services

    p = services.participant_enroll(study=study, code=code)
    if ready:
        participant_services.participant_consent(participant=p)
        participant_services.participant_demographics(participant=p, age=30, gender="female",
                                                      robot_experience="none")
        if game_done:
            finish_game(p, 1)
    p.refresh_from_db()
    return p


def bfi_values(**overrides: int) -> dict[str, int]:
    """A full set of BFI-10 answers (attention check passed)."""
    values = {f"bfi10_{i}": 3 for i in range(1, 11)} | {"bfi10_attention": 5}
    values.update(overrides)
    return values
