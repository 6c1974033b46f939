"""``export_study STUDY --out DIR [--include-pilot] [--include-excluded]``: the data, ready for analysis."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from django.core.management.base import BaseCommand, CommandError, CommandParser

from studyapp.audit import services as audit
from studyapp.data.export.rows import ExportOptions
from studyapp.data.export.writers import directory_hash, export_study
from studyapp.design import selectors
from studyapp.errors import StudyError


class Command(BaseCommand):
    help = ("Export participants.csv, sessions.csv, responses_long.csv, scores_wide.csv, events.csv, "
            "codebook.csv and data.sav (SPSS).")

    def add_arguments(self, parser: CommandParser) -> None:
        parser.add_argument("study", help="study slug")
        parser.add_argument("--out", type=Path, required=True, help="output directory")
        parser.add_argument("--include-pilot", action="store_true", help="include (flagged) pilot participants")
        parser.add_argument("--include-excluded", action="store_true", help="include (flagged) excluded sessions")

    def handle(self, *args: Any, study: str, out: Path, include_pilot: bool, include_excluded: bool,
               **options: Any) -> None:
        try:
            obj = selectors.study_get(slug=study)
        except StudyError as exc:
            raise CommandError(exc.message) from exc
        if out.exists() and not out.is_dir():
            raise CommandError(f"--out {out} is a file; give a directory for the export.")
        opts = ExportOptions(include_pilot=include_pilot, include_excluded=include_excluded)
        counts = export_study(study=obj, out_dir=out, options=opts)
        digest = directory_hash(out)
        audit.audit_record(actor="command:export_study", action="export", study=obj, target=str(out),
                              details={"include_pilot": include_pilot, "include_excluded": include_excluded,
                                       "rows": counts}, data=digest)
        for name, n in counts.items():
            self.stdout.write(f"{name}: {n} rows")
        self.stdout.write(self.style.SUCCESS(f"Exported to {out} (sha256 {digest[:12]}…)"))
