"""``export_schedule STUDY [--out FILE]``: who meets which personality in which session."""

from __future__ import annotations

import csv
from pathlib import Path
from typing import Any

from django.core.management.base import BaseCommand, CommandError, CommandParser

from studyapp.data.analysis.csv_cells import neutralise_row
from studyapp.design import selectors
from studyapp.errors import StudyError

COLUMNS = ["participant", "condition", "session_index", "personality", "w_c", "w_e", "w_a"]


class Command(BaseCommand):
    help = "Write the enrolled participants' schedules as CSV: " + ",".join(COLUMNS)

    def add_arguments(self, parser: CommandParser) -> None:
        parser.add_argument("study", help="study slug")
        parser.add_argument("--out", type=Path, default=None, help="CSV file (default: stdout)")
        parser.add_argument("--include-pilot", action="store_true")

    def handle(self, *args: Any, study: str, out: Path | None, include_pilot: bool, **options: Any) -> None:
        try:
            obj = selectors.study_get(slug=study)
        except StudyError as exc:
            raise CommandError(exc.message) from exc
        try:
            fh = open(out, "w", newline="") if out else self.stdout  # noqa: SIM115
        except OSError as exc:
            raise CommandError(f"Cannot write the schedule to {out}: {exc.strerror}.") from exc
        try:
            writer = csv.DictWriter(fh, fieldnames=COLUMNS)
            writer.writeheader()
            for row in selectors.schedule_rows(study=obj, include_pilot=include_pilot):
                writer.writerow(neutralise_row(row))
        finally:
            if out:
                fh.close()
