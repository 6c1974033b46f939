"""``make worker``: one Celery worker for an extra machine (scale-out; needs REDIS_URL)."""

from __future__ import annotations

from typing import Any

from django.core.management.base import BaseCommand, CommandParser

from studyapp.infra.stack import Stack


class Command(BaseCommand):
    help = "Run only a Celery worker against REDIS_URL / DATABASE_URL (for extra worker machines)."

    def add_arguments(self, parser: CommandParser) -> None:
        parser.add_argument("--concurrency", type=int, default=None)

    def handle(self, *args: Any, concurrency: int | None, **options: Any) -> None:
        stack = Stack()
        try:
            stack.start_redis()  # no-op when REDIS_URL is set
            stack.start_worker(concurrency=concurrency)
            self.stdout.write(self.style.SUCCESS("Worker ready (Ctrl-C stops it)."))
            stack.serve_forever(lambda dead: self.stderr.write(f"{', '.join(dead)} stopped unexpectedly."))
        except KeyboardInterrupt:
            pass
        finally:
            stack.stop()
