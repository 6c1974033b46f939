"""``purge_study STUDY [--dry-run]``: remove identifying data past the study's retention period."""

from __future__ import annotations

import getpass
from typing import Any

from django.core.management.base import BaseCommand, CommandError, CommandParser

from studyapp.design import selectors
from studyapp.errors import StudyError
from studyapp.journey.retention import purge_summary, study_purge


class Command(BaseCommand):
    help = ("Remove demographics, open text, panel ids and links of participants whose participation ended "
            "longer ago than the study's retention period; anonymous scores stay. Audited.")

    def add_arguments(self, parser: CommandParser) -> None:
        parser.add_argument("study", help="study slug")
        parser.add_argument("--dry-run", action="store_true", help="say what would be removed, change nothing")

    def handle(self, *args: Any, study: str, dry_run: bool, **options: Any) -> None:
        try:
            obj = selectors.study_get(slug=study)
        except StudyError as exc:
            raise CommandError(exc.message) from exc
        result = study_purge(study=obj, actor=f"command:purge_study ({getpass.getuser()})", dry_run=dry_run)
        self.stdout.write(purge_summary(result, study=obj))
