"""``study_report STUDY --out DIR [--include-pilot] [--include-dropouts]``: the paper's tables, figures and report."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from django.core.management.base import BaseCommand, CommandError, CommandParser

from studyapp.data import jobs
from studyapp.design import selectors
from studyapp.errors import StudyError


class Command(BaseCommand):
    help = ("Write report.html, report.pdf, every table as CSV and every figure as PNG, computed from the "
            "stored data (excluded sessions counted by reason, pilots only with --include-pilot, "
            "dropouts' sessions only with --include-dropouts).")

    def add_arguments(self, parser: CommandParser) -> None:
        parser.add_argument("study", help="study slug")
        parser.add_argument("--out", type=Path, required=True, help="output directory")
        parser.add_argument("--include-pilot", action="store_true", help="include (flagged) pilot participants")
        parser.add_argument("--include-dropouts", action="store_true",
                            help="include the (flagged) sessions of participants who dropped out")

    def handle(self, *args: Any, study: str, out: Path, include_pilot: bool, include_dropouts: bool,
               **options: Any) -> None:
        try:
            obj = selectors.study_get(slug=study)
        except StudyError as exc:
            raise CommandError(exc.message) from exc
        if out.exists() and not out.is_dir():
            raise CommandError(f"--out {out} is a file; give a directory for the report.")
        verbose = int(options.get("verbosity", 1)) > 1
        result = jobs.report_build(
            study=obj, out_dir=out, include_pilot=include_pilot, include_dropouts=include_dropouts,
            actor="command:study_report",
            progress=(lambda f, m: self.stdout.write(f"{f:5.0%} {m}")) if verbose else None,
        )
        for path in result.files:
            self.stdout.write(str(path))
        self.stdout.write(self.style.SUCCESS(
            f"Report written to {out} in {result.timings['wall']:.2f} s (data sha256 {result.data_hash[:12]}…)"))
