"""``audit_verify [STUDY]``: check the audit chains; names the first broken entry and exits non-zero."""

from __future__ import annotations

from typing import Any

from django.core.management.base import BaseCommand, CommandError, CommandParser

from studyapp.audit.verify import audit_verify
from studyapp.design import selectors
from studyapp.errors import StudyError

BROKEN = "The audit log was tampered with: {count} chain(s) broken."


class Command(BaseCommand):
    help = "Check the hash chain of the audit log (one study's, or all); non-zero exit naming the first broken entry."

    def add_arguments(self, parser: CommandParser) -> None:
        parser.add_argument("study", nargs="?", default=None, help="study slug (default: every chain)")

    def handle(self, *args: Any, study: str | None, **options: Any) -> None:
        try:
            obj = selectors.study_get(slug=study) if study else None
        except StudyError as exc:
            raise CommandError(exc.message) from exc
        checks = audit_verify(study=obj)
        for check in checks:
            verdict = f"ok (head {check.head_hash})" if check.ok else check.problem
            self.stdout.write(f"{check.chain}: {check.entries} entries, {verdict}")
        broken = [c for c in checks if not c.ok]
        if broken:
            raise CommandError(BROKEN.format(count=len(broken)))
