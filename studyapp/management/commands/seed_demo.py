"""``seed_demo``: the paper's design, ready to enroll into."""

from __future__ import annotations

from typing import Any

from django.core.management.base import BaseCommand, CommandError, CommandParser

from studyapp.design import services
from studyapp.errors import StudyError
from studyapp.models import Study

DEMO_SLUG = "kinova-personality"
DEMO_CONSENT = (
    "You will play a short board game with a simulated robot arm, three times, and describe the robot "
    "after each game. Your answers are stored under a pseudonymous code. You may stop at any time."
)


class Command(BaseCommand):
    help = (
        "Create the paper's study: conditions not_speaking and speaking, 24 participants each, "
        "3 sessions, the 12 two-trait personalities, counterbalanced."
    )

    def add_arguments(self, parser: CommandParser) -> None:
        parser.add_argument("--slug", default=DEMO_SLUG)
        parser.add_argument("--seed", type=int, default=2024)
        parser.add_argument("--language", choices=["en", "it"], default="en")

    def handle(self, *args: Any, slug: str, seed: int, language: str, **options: Any) -> None:
        if Study.objects.filter(slug=slug).exists():
            self.stdout.write(f"Study {slug!r} already exists; nothing to do.")
            return
        try:
            study = services.study_create(
                name="Robotic personality in a Kinova arm (Nardelli et al.)",
                slug=slug,
                language=language,
                seed=seed,
                consent_text=DEMO_CONSENT,
                status=Study.Status.OPEN,
            )
        except StudyError as exc:
            raise CommandError(exc.message) from exc
        rows = study.schedule_rows.filter(pilot=False).count()
        self.stdout.write(self.style.SUCCESS(f"Created study {slug!r} with {rows} schedule rows."))
