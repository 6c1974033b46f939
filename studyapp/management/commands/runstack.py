"""``make run``: prepare the database, then run Redis, a Celery worker and daphne until Ctrl-C."""

from __future__ import annotations

import os
import secrets
import time
from typing import Any

from django.contrib.auth import get_user_model
from django.contrib.auth.models import Group
from django.core.management import call_command
from django.core.management.base import BaseCommand, CommandParser

from studyapp.infra.capacity import worker_plan
from studyapp.infra.stack import Stack
from studyapp.models import Study
from studyapp.roles import RESEARCHER


def ensure_experimenter(stdout: Any) -> None:
    """Create the first researcher account once: from the environment, else generated and printed."""
    User = get_user_model()
    username = os.environ.get("PERSONALAB_ADMIN_USER", "admin")
    if User.objects.filter(username=username).exists():
        return
    password = os.environ.get("PERSONALAB_ADMIN_PASSWORD") or secrets.token_urlsafe(12)
    user = User.objects.create_superuser(username=username, password=password, email="")
    user.groups.add(Group.objects.get(name=RESEARCHER))
    if "PERSONALAB_ADMIN_PASSWORD" in os.environ:
        stdout.write(f"Experimenter account {username!r} created from PERSONALAB_ADMIN_PASSWORD.")
    else:
        stdout.write(f"Experimenter account created — username: {username}  password: {password}")
        stdout.write("(shown once; change it in the admin)")


class Command(BaseCommand):
    help = "Set up (migrate, seed, account) and run the whole PersonaLab stack until Ctrl-C."

    def add_arguments(self, parser: CommandParser) -> None:
        parser.add_argument("--host", default=os.environ.get("HOST", "127.0.0.1"))
        parser.add_argument("--port", type=int, default=int(os.environ.get("PORT", "8000")))
        parser.add_argument("--no-setup", action="store_true", help="skip migrate/seed/account")

    def handle(self, *args: Any, host: str, port: int, no_setup: bool, **options: Any) -> None:
        t0 = time.monotonic()
        if not no_setup:
            call_command("migrate", interactive=False, verbosity=0)
            if not Study.objects.exists():
                call_command("seed_demo", stdout=self.stdout)
            ensure_experimenter(self.stdout)
            self._train_generator_once()
        stack = Stack()
        try:
            stack.start_redis()
            plan = worker_plan()
            stack.start_workers(plan, beat=True)
            self.stdout.write(f"workers: {plan.live} live-session slots, {plan.jobs} for jobs, "
                              f"{plan.maintenance} for the periodic checks")
            stack.start_daphne(host=host, port=port)
            self.stdout.write(self.style.SUCCESS(f"PersonaLab is running at http://{host}:{port}/  (Ctrl-C stops it)"))
            self.stdout.write(f"ready in {time.monotonic() - t0:.1f} s; logs in {stack.log_dir}")
            stack.serve_forever(lambda dead: self.stderr.write(
                f"{', '.join(dead)} stopped unexpectedly; see {stack.log_dir}. Shutting down."))
        except KeyboardInterrupt:
            pass
        finally:
            self.stdout.write("Stopping web server, worker and broker…")
            stack.stop()
            self.stdout.write("Stopped.")

    def _train_generator_once(self) -> None:
        """The Personality Generator is trained locally the first time (no model hub)."""
        from cognition.generator.store import model_available

        if model_available():
            return
        self.stdout.write("No trained Personality Generator yet: training it once (a few minutes, offline)…")
        try:
            call_command("train_generator", stdout=self.stdout)
        except Exception as exc:  # the app still runs, with the rule-based mapping, and says so
            self.stderr.write(f"Training the Personality Generator failed ({exc}); sessions use the rule-based "
                              "mapping until `python manage.py train_generator` succeeds.")
