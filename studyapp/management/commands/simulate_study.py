"""``simulate_study STUDY --participants N --seed S [--workers K]``: a pilot with simulated participants."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from django.conf import settings
from django.core.management.base import BaseCommand, CommandError, CommandParser

from questionnaires.errors import QuestionnaireError
from studyapp.audit import services as audit
from studyapp.design import selectors
from studyapp.errors import StudyError
from studyapp.infra.stack import Stack
from studyapp.pilot.bot import BotProfile
from studyapp.pilot.simulate import simulate_study

WARN_NO_MODEL = ("warning: no trained Personality Generator was found, so this pilot's robot follows the "
                 "rule-based mapping, not the fine-tuned model a real session uses. Train it once with "
                 "`python manage.py train_generator` (`make run` does this on first start).")


class Command(BaseCommand):
    help = ("Pilot the study with simulated participants: they enroll (flagged pilot, never counted in the "
            "balance), play every session with the real robot pipeline, answer the questionnaires, and the "
            "report is generated.")

    def add_arguments(self, parser: CommandParser) -> None:
        parser.add_argument("study", help="study slug")
        parser.add_argument("--participants", type=int, required=True)
        parser.add_argument("--seed", type=int, default=0)
        parser.add_argument("--workers", type=int, default=1, help="parallel processes (one arm each)")
        parser.add_argument("--report-dir", type=Path, default=None,
                            help="where the pilot report goes (default var/pilots/STUDY-seed-S)")
        parser.add_argument("--no-report", action="store_true")
        parser.add_argument("--attention-fail-rate", type=float, default=0.05)
        parser.add_argument("--rush-rate", type=float, default=0.05)
        parser.add_argument("--error-rate", type=float, default=0.08, help="illegal moves the robot must correct")

    def handle(self, *args: Any, study: str, participants: int, seed: int, workers: int, report_dir: Path | None,
               no_report: bool, attention_fail_rate: float, rush_rate: float, error_rate: float,
               **options: Any) -> None:
        try:
            obj = selectors.study_get(slug=study)
        except StudyError as exc:
            raise CommandError(exc.message) from exc
        for name, rate in (("attention-fail-rate", attention_fail_rate), ("rush-rate", rush_rate),
                           ("error-rate", error_rate)):
            if not 0 <= rate <= 1:
                raise CommandError(f"--{name} must be between 0 and 1 (got {rate}).")
        from studyapp.live.runner.edges import generator_label, shared_generator

        if generator_label(shared_generator()).startswith("rules"):
            self.stderr.write(WARN_NO_MODEL)
        profile = BotProfile(error_rate=error_rate, rush_rate=rush_rate, attention_fail_rate=attention_fail_rate)
        out = None if no_report else (report_dir or settings.VAR_DIR / "pilots" / f"{study}-seed-{seed}")
        stack = Stack()
        stack.start_redis()  # session events go through the Channels layer, as in a live study
        try:
            result = simulate_study(study=obj, participants=participants, seed=seed, workers=workers,
                                    profile=profile, report_dir=out,
                                    progress=lambda f, msg: self.stdout.write(f"[{f:4.0%}] {msg}"))
        except (ValueError, StudyError, QuestionnaireError) as exc:
            raise CommandError(getattr(exc, "message", str(exc))) from exc
        finally:
            stack.stop()  # only what this command started (nothing when `make run` is up)
        audit.audit_record(actor="command:simulate_study", action="pilot", study=obj, target=study,
                              details=result.summary())
        for key, value in result.summary().items():
            self.stdout.write(f"{key}: {value}")
