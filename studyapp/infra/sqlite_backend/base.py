"""SQLite as Django ships it, except two things.

``flush``: row triggers keep the audit log append-only, and PostgreSQL's flush (TRUNCATE) passes
them by, so here a flush lifts them for its own statements. Only the wholesale wipe of every table
(``manage.py flush``, test teardown) takes this path; editing or deleting an entry is still refused.

Writers queue (``turnstile``): a transaction that takes the write lock at BEGIN (IMMEDIATE, as the
settings ask), and a write statement outside a transaction, first wait for their turn in the kernel
instead of in SQLite's sleeping busy handler.
"""

from __future__ import annotations

import contextlib
from collections.abc import Iterable, Iterator
from typing import Any

from django.db.backends.sqlite3 import base, operations

from studyapp.audit import append_only
from studyapp.infra.sqlite_backend.turnstile import Turnstile, is_write


class DatabaseOperations(operations.DatabaseOperations):
    """The stock operations; ``sql_flush`` lifts the audit triggers around the DELETEs."""

    def sql_flush(self, style: Any, tables: Any, *, reset_sequences: bool = False,
                  allow_cascade: bool = False) -> list[str]:
        """Django's DELETE statements, between dropping and re-creating the audit triggers."""
        sql = super().sql_flush(style, tables, reset_sequences=reset_sequences, allow_cascade=allow_cascade)
        if append_only.TABLE not in tables and not any(append_only.TABLE in s for s in sql):
            return sql
        return [*append_only.remove_sql("sqlite"), *sql, *append_only.install_sql("sqlite")]


class TurnstileCursor(base.SQLiteCursorWrapper):
    """A write outside a transaction waits for its turn, and gives it back once it has run."""

    wrapper: DatabaseWrapper

    def execute(self, query: str, params: Any = None) -> Any:
        with self.wrapper.write_turn(query):
            return super().execute(query, params)

    def executemany(self, query: str, param_list: Iterable[Any]) -> Any:
        with self.wrapper.write_turn(query):
            return super().executemany(query, param_list)


class DatabaseWrapper(base.DatabaseWrapper):
    """Django's SQLite wrapper with the flush above and writers taking turns."""

    ops_class = DatabaseOperations

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        mode = str(self.settings_dict.get("OPTIONS", {}).get("transaction_mode") or "").upper()
        queued = mode in ("IMMEDIATE", "EXCLUSIVE") and not self.is_in_memory_db()
        self.turnstile = Turnstile(self.settings_dict["NAME"]) if queued else None

    def create_cursor(self, name: str | None = None) -> TurnstileCursor:
        cursor = self.connection.cursor(factory=TurnstileCursor)
        cursor.wrapper = self
        return cursor

    @contextlib.contextmanager
    def write_turn(self, sql: str) -> Iterator[None]:
        """Hold the turn around ``sql`` if it writes outside a transaction (which holds it already)."""
        if self.turnstile is None or self.turnstile.held or self.in_atomic_block or not is_write(sql):
            yield
            return
        self.turnstile.enter()
        try:
            yield
        finally:
            self.turnstile.leave()

    def _start_transaction_under_autocommit(self) -> None:
        """BEGIN IMMEDIATE takes the write lock: wait for the turn first, keep it until the end."""
        if self.turnstile is not None:
            self.turnstile.enter()
        try:
            super()._start_transaction_under_autocommit()
        except BaseException:
            self._leave_turn()
            raise

    def _leave_turn(self) -> None:
        if self.turnstile is not None:
            self.turnstile.leave()

    def _commit(self) -> None:
        try:
            super()._commit()
        finally:
            self._leave_turn()

    def _rollback(self) -> None:
        try:
            super()._rollback()
        finally:
            self._leave_turn()

    def _close(self) -> None:
        try:
            super()._close()
        finally:
            if self.turnstile is not None:
                self.turnstile.close()
