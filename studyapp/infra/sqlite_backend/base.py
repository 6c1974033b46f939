"""SQLite as Django ships it, except ``flush``: row triggers keep the audit log append-only, and
PostgreSQL's flush (TRUNCATE) passes them by, so here a flush lifts them for its own statements.

Only the wholesale wipe of every table (``manage.py flush``, test teardown) takes this path;
editing or deleting an entry is still refused.
"""

from __future__ import annotations

from typing import Any

from django.db.backends.sqlite3 import base, operations

from studyapp.audit import append_only


class DatabaseOperations(operations.DatabaseOperations):
    """The stock operations; ``sql_flush`` lifts the audit triggers around the DELETEs."""

    def sql_flush(self, style: Any, tables: Any, *, reset_sequences: bool = False,
                  allow_cascade: bool = False) -> list[str]:
        """Django's DELETE statements, between dropping and re-creating the audit triggers."""
        sql = super().sql_flush(style, tables, reset_sequences=reset_sequences, allow_cascade=allow_cascade)
        if append_only.TABLE not in tables and not any(append_only.TABLE in s for s in sql):
            return sql
        return [*append_only.remove_sql("sqlite"), *sql, *append_only.install_sql("sqlite")]


class DatabaseWrapper(base.DatabaseWrapper):
    """Django's SQLite wrapper with the flush above."""

    ops_class = DatabaseOperations
