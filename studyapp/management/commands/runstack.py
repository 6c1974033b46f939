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
        stack = Stack()
        try:
            stack.start_redis()
            # The dashboard first: a researcher sees the login page while the workers boot (a Start
            # pressed meanwhile waits in the broker) and the generator trains.
            stack.start_daphne(host=host, port=port)
            self.stdout.write(self.style.SUCCESS(f"PersonaLab is running at http://{host}:{port}/  (Ctrl-C stops it)"))
            self.stdout.write(f"web server up in {time.monotonic() - t0:.1f} s")
            self._train_generator_in_background()
            plan = worker_plan()
            stack.start_workers(plan, beat=True)
            self.stdout.write(f"workers: {plan.live} live-session slots, {plan.jobs} for jobs, "
                              f"{plan.maintenance} for the periodic checks")
            self.stdout.write(f"ready in {time.monotonic() - t0:.1f} s; logs in {stack.log_dir}")
            stack.serve_forever(lambda dead: self.stderr.write(
                f"{', '.join(dead)} stopped unexpectedly; see {stack.log_dir}. Shutting down."))
        except KeyboardInterrupt:
            pass
        finally:
            self.stdout.write("Stopping web server, worker and broker…")
            stack.stop()
            self.stdout.write("Stopped.")

    def _train_generator_in_background(self) -> None:
        """The Personality Generator is trained locally the first time (no model hub), as a job once
        the dashboard is up: the banner shows its progress and sessions wait for it."""
        from studyapp.infra.model_job import training_enqueue

        status = training_enqueue()
        if status is None:
            return
        if status.state == "failed":
            self.stderr.write(f"The Personality Generator could not be trained: {status.error}")
        else:
            self.stdout.write("No trained Personality Generator yet: training it in the background (a few "
                              "minutes, offline); the dashboard shows its progress, sessions wait for it.")
