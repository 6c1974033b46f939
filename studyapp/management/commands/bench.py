"""``bench [--json] [--only NAME…]``: measure the figures the issues ask for, on this machine.

Each part lives next to what it measures (``<package>/bench.py`` with ``run_bench(quick)``); this
command only runs them and prints one object, omitting parts that do not exist yet.
"""

from __future__ import annotations

import contextlib
import importlib
import json as jsonlib
import sys
import time
from typing import Any

from django.core.management.base import BaseCommand, CommandError, CommandParser

PARTS: dict[str, str] = {
    "planner": "cognition.prospection.bench",
    "game": "cognition.bench",  # run with planner=False: the planner part measures that
    "generator": "cognition.generator.bench",
    "sim": "robot.bench",
    "perception": "cognition.perception.bench",
    "live": "studyapp.bench.live",
    "report": "studyapp.bench.report",
    "power": "studyapp.bench.power",
    "pilot": "studyapp.bench.pilot",
    "pages": "studyapp.bench.pages",
    "join": "studyapp.bench.join",
    "faults": "studyapp.bench.faults",
    "first_start": "studyapp.bench.first_start",
    "admission": "studyapp.bench.admission",
}


class Command(BaseCommand):
    help = "Run the benchmarks and print their figures (" + ", ".join(PARTS) + ")."

    def add_arguments(self, parser: CommandParser) -> None:
        parser.add_argument("--json", action="store_true", help="print one JSON object")
        parser.add_argument("--only", nargs="+", choices=sorted(PARTS), default=None)
        parser.add_argument("--quick", action="store_true", help="smaller samples (smoke run)")

    def handle(self, *args: Any, json: bool, only: list[str] | None, quick: bool, **options: Any) -> None:
        figures: dict[str, float] = {}
        timings: dict[str, float] = {}
        for name in only or list(PARTS):
            try:
                module = importlib.import_module(PARTS[name])
            except ModuleNotFoundError as exc:
                if exc.name and PARTS[name].startswith(exc.name):
                    if only:
                        raise CommandError(f"benchmark part {name!r} is not available yet") from exc
                    continue
                raise
            t0 = time.perf_counter()
            # --json prints one object: whatever a part prints (viser's banner, progress) goes to stderr.
            with contextlib.redirect_stdout(sys.stderr) if json else contextlib.nullcontext():
                result = module.run_bench(quick=quick, **({"planner": False} if name == "game" else {}))
            timings[name] = time.perf_counter() - t0
            figures.update({k: float(v) for k, v in result.items() if isinstance(v, int | float)})
            if not json:
                self.stdout.write(f"[{name}] ({timings[name]:.1f} s)")
                for key, value in result.items():
                    self.stdout.write(f"  {key}: {value}")
        if json:
            self.stdout.write(_dumps(figures))


def _dumps(obj: dict[str, float]) -> str:
    return jsonlib.dumps(obj, sort_keys=True)
