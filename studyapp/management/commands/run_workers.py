"""``make worker``: Celery workers for an extra machine (scale-out; needs REDIS_URL).

Not named ``runworker``: Channels has a command of that name, and it wins (it is installed first)."""

from __future__ import annotations

import os
from dataclasses import replace
from typing import Any

from django.core.management.base import BaseCommand, CommandError, CommandParser

from studyapp.infra.capacity import worker_plan
from studyapp.infra.routing import QUEUES, parse_queues
from studyapp.infra.stack import Stack


class Command(BaseCommand):
    help = "Run only Celery workers against REDIS_URL / DATABASE_URL (for extra worker machines)."

    def add_arguments(self, parser: CommandParser) -> None:
        parser.add_argument("--queues", default=os.environ.get("QUEUES", ""),
                            help=f"comma-separated, among {', '.join(QUEUES)} (default: all)")
        parser.add_argument("--concurrency", type=int, default=None,
                            help="processes per queue (default: from the cores and the measured capacity)")

    def handle(self, *args: Any, queues: str, concurrency: int | None, **options: Any) -> None:
        try:
            chosen = parse_queues(queues)
            plan = worker_plan()
        except ValueError as exc:
            raise CommandError(str(exc)) from None
        if concurrency is not None:
            plan = replace(plan, live=concurrency, jobs=concurrency, maintenance=concurrency)
        stack = Stack()
        try:
            stack.start_redis()  # no-op when REDIS_URL is set
            stack.start_workers(plan, queues=chosen, beat=False)
            sizes = ", ".join(f"{q}: {plan.for_queue(q)}" for q in chosen)
            self.stdout.write(self.style.SUCCESS(f"Workers ready ({sizes}; Ctrl-C stops them)."))
            stack.serve_forever(lambda dead: self.stderr.write(f"{', '.join(dead)} stopped unexpectedly."))
        except KeyboardInterrupt:
            pass
        finally:
            stack.stop()
