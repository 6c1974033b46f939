"""The pilot: simulated participants walk the whole design through the real services and pipeline.

Each bot is enrolled as a *pilot* participant (its own schedule rows, never counted in the real
balance), consents, gives demographics, plays every scheduled session with the real Dispatcher,
planner, generator and headless arm, answers the questionnaires through the questionnaire
services, and finally the report is generated from the stored rows (pilot data included).
"""

from __future__ import annotations

import multiprocessing as mp
import time
from collections import Counter
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from cognition.seeds import stream
from studyapp.pilot.bot import BotProfile

Progress = Callable[[float, str], None]
GENDERS = ("female", "male", "non_binary", "prefer_not")
EXPERIENCE = ("none", "little", "some", "much")
ERR_PARTICIPANTS = "A pilot needs at least one simulated participant (got {n})."
ERR_WORKERS = "Workers must be between 1 and 16 (got {n})."


@dataclass
class PilotResult:
    """What the researcher reads after a pilot: counts, validity and where the time went."""

    participants: int = 0
    sessions: int = 0
    valid_boards: int = 0
    wall_s: float = 0.0
    seconds: Counter[str] = field(default_factory=Counter)
    report_dir: Path | None = None
    generator: str = ""  # which Personality Generator shaped the robot: "model:<mapping>" or "rules"

    @property
    def sessions_per_s(self) -> float:
        """Throughput of the whole pilot."""
        return self.sessions / self.wall_s if self.wall_s else 0.0

    def summary(self) -> dict[str, Any]:
        """A flat dict for commands, tasks and the bench."""
        return {
            "participants": self.participants, "sessions": self.sessions, "valid_boards": self.valid_boards,
            "wall_s": round(self.wall_s, 2), "sessions_per_s": round(self.sessions_per_s, 3),
            "generator": self.generator,
            **{f"time_{k}_s": round(v, 2) for k, v in sorted(self.seconds.items())},
            "report_dir": str(self.report_dir) if self.report_dir else "",
        }


def pilot_participant(study_id: int, index: int, seed: int, profile: BotProfile) -> dict[str, Any]:
    """One simulated participant from enrollment to the last questionnaire."""
    from studyapp.design import services
    from studyapp.journey import consent as participant_services
    from studyapp.journey.sessions import session_start
    from studyapp.models import Study
    from studyapp.pilot.answers import answer_questionnaires
    from studyapp.pilot.bot import SimulatedParticipant
    from studyapp.pilot.game import play_pilot_game

    rng = stream(seed, str(index))
    bot = SimulatedParticipant(rng, profile=profile)
    times: Counter[str] = Counter()
    t0 = time.perf_counter()
    study = Study.objects.get(pk=study_id)
    p = services.participant_enroll(study=study, pilot=True)
    participant_services.participant_consent(participant=p)
    participant_services.participant_demographics(
        participant=p, age=rng.randint(19, 68), gender=rng.choice(GENDERS), robot_experience=rng.choice(EXPERIENCE))
    times["enroll"] += time.perf_counter() - t0
    valid = 0
    sessions = list(p.sessions.order_by("index"))
    for s in sessions:
        t0 = time.perf_counter()
        session_start(session=s)
        game = play_pilot_game(session=s, bot=bot)
        valid += game.valid
        times["games"] += time.perf_counter() - t0
        times.update({f"game_{part}": seconds for part, seconds in game.timings.items()})
        t0 = time.perf_counter()
        answer_questionnaires(participant=p, session=s, bot=bot)
        times["questionnaires"] += time.perf_counter() - t0
    return {"sessions": len(sessions), "valid": valid, "times": dict(times)}


def _init_worker() -> None:
    import django

    django.setup()


def _run_one(args: tuple[int, int, int, BotProfile]) -> dict[str, Any]:
    from django.db import connections

    try:
        return pilot_participant(*args)
    finally:
        connections.close_all()


def simulate_study(
    *, study: Any, participants: int, seed: int, workers: int = 1, profile: BotProfile | None = None,
    report_dir: Path | None = None, progress: Progress | None = None,
) -> PilotResult:
    """Run the pilot; ``workers`` processes play participants in parallel (one PyBullet client each)."""
    if participants < 1:
        raise ValueError(ERR_PARTICIPANTS.format(n=participants))
    if not 1 <= workers <= 16:
        raise ValueError(ERR_WORKERS.format(n=workers))
    from studyapp.live.runner.edges import generator_label, shared_generator

    profile = profile or BotProfile()
    result = PilotResult(generator=generator_label(shared_generator()))
    t_start = time.perf_counter()
    jobs = [(study.pk, i, seed, profile) for i in range(participants)]

    def take(outcome: dict[str, Any]) -> None:
        result.participants += 1
        result.sessions += outcome["sessions"]
        result.valid_boards += outcome["valid"]
        result.seconds.update(outcome["times"])
        if progress:
            progress(0.9 * result.participants / participants,
                     f"{result.participants}/{participants} simulated participants done")

    if workers == 1:
        for job in jobs:
            take(pilot_participant(*job))
    else:
        from django.db import connections

        connections.close_all()
        with mp.get_context("spawn").Pool(workers, initializer=_init_worker) as pool:
            for outcome in pool.imap_unordered(_run_one, jobs):
                take(outcome)
    if report_dir is not None:
        t0 = time.perf_counter()
        if progress:
            progress(0.92, "generating the report")
        _report(study, report_dir)
        result.seconds["report"] += time.perf_counter() - t0
        result.report_dir = report_dir
    result.wall_s = time.perf_counter() - t_start
    if progress:
        progress(1.0, "pilot finished")
    return result


def _report(study: Any, out_dir: Path) -> None:
    from studyapp.data.analysis.report import generate_report
    from studyapp.data.report_input import report_input

    generate_report(report_input(study=study, include_pilot=True), out_dir)
