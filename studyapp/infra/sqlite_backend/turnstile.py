"""One writer at a time, in arrival order, across every PersonaLab process that opens the SQLite file.

SQLite has a single write lock. A connection that finds it taken does not queue: its busy handler
sleeps and retries (1, 2, 5, 10 … 100 ms), so under load a writer waits far longer than the write it
waits for, and a newcomer can overtake a writer that has waited for seconds. With 50 participants
autosaving at once that polling, not the writes, made most of the pages' p95. Here a writer first
takes an exclusive ``flock`` on a file next to the database: the kernel queues the waiters and wakes
the next one the moment the lock is released, with the GIL released meanwhile. SQLite's own lock
(and its busy timeout) stays underneath for anything that does not come through this backend.
"""

from __future__ import annotations

import fcntl
import os
from pathlib import Path

WRITE_VERBS = ("INSERT", "UPDATE", "DELETE", "REPLACE", "CREATE", "DROP", "ALTER")


def is_write(sql: str) -> bool:
    """Whether a statement run outside a transaction takes SQLite's write lock."""
    return sql.lstrip()[:7].upper().startswith(WRITE_VERBS)


class Turnstile:
    """The write turn of one connection (one thread): taken before its write, given back after."""

    def __init__(self, database: str) -> None:
        self.path = Path(f"{database}-turnstile")
        self.fd: int | None = None
        self.pid = os.getpid()
        self.held = False

    def enter(self) -> None:
        """Wait for this connection's turn to write (re-entering while held is a no-op)."""
        self._forget_if_forked()
        if self.held:
            return
        if self.fd is None:
            self.fd = os.open(self.path, os.O_RDWR | os.O_CREAT | os.O_CLOEXEC, 0o600)
            self.pid = os.getpid()
        fcntl.flock(self.fd, fcntl.LOCK_EX)
        self.held = True

    def leave(self) -> None:
        """Give the turn to the next writer."""
        self._forget_if_forked()
        if self.held and self.fd is not None:
            fcntl.flock(self.fd, fcntl.LOCK_UN)
        self.held = False

    def close(self) -> None:
        """Give the turn back and close the lock file (the connection is closing)."""
        self.leave()
        if self.fd is not None:
            os.close(self.fd)
            self.fd = None

    def __del__(self) -> None:
        """A connection dropped without being closed must not keep every other writer waiting."""
        if self.fd is not None and self.pid == os.getpid():
            os.close(self.fd)  # closing the descriptor releases its lock

    def _forget_if_forked(self) -> None:
        """A forked child (a Celery pool process) shares the parent's lock: it must never unlock it,
        only drop its copy of the descriptor (the lock lasts while the parent's stays open)."""
        if self.fd is not None and self.pid != os.getpid():
            os.close(self.fd)
            self.fd, self.held = None, False
