"""Writers take turns on the SQLite file: a second writer waits in the kernel until the first is done,
inside and outside transactions, and a reader never waits. Real SQLite files, real threads."""

from __future__ import annotations

import threading
from collections.abc import Callable, Iterator
from pathlib import Path

import pytest
from django.db import connections, transaction

from studyapp.infra.sqlite_backend.base import DatabaseWrapper
from studyapp.infra.sqlite_backend.turnstile import Turnstile, is_write

ALIAS = "turnstile_probe"


def test_statements_that_take_the_write_lock_are_told_apart():
    assert is_write('UPDATE "p" SET x = 1') and is_write("  insert into t values (1)") and is_write("DELETE FROM t")
    assert not is_write("SELECT 1") and not is_write("BEGIN IMMEDIATE") and not is_write("PRAGMA foreign_keys = ON")


def _in_thread(fn: Callable[[], None]) -> tuple[threading.Thread, threading.Event]:
    done = threading.Event()

    def run() -> None:
        fn()
        done.set()

    thread = threading.Thread(target=run, daemon=True)
    thread.start()
    return thread, done


def test_a_second_writer_waits_for_the_first_and_then_goes(tmp_path: Path):
    first, second = Turnstile(str(tmp_path / "db")), Turnstile(str(tmp_path / "db"))
    first.enter()
    thread, entered = _in_thread(second.enter)
    assert not entered.wait(0.5)  # still queued: the first writer has the turn
    first.leave()
    assert entered.wait(10) and second.held
    second.close()
    first.close()


def test_a_turn_dropped_without_close_is_given_back(tmp_path: Path):
    import gc

    lost = Turnstile(str(tmp_path / "db"))
    lost.enter()
    del lost
    gc.collect()
    thread, entered = _in_thread(Turnstile(str(tmp_path / "db")).enter)
    assert entered.wait(10)


@pytest.fixture
def probe_db(tmp_path: Path, django_db_blocker) -> Iterator[Callable[[], DatabaseWrapper]]:
    """A connection factory on a SQLite file with the project's settings (IMMEDIATE transactions)."""
    settings_dict = {**connections["default"].settings_dict, "NAME": str(tmp_path / "probe.sqlite3")}
    opened: list[DatabaseWrapper] = []

    def connect() -> DatabaseWrapper:
        wrapper = DatabaseWrapper(settings_dict, alias=ALIAS)
        connections[ALIAS] = wrapper  # this thread's connection under ALIAS (atomic() looks it up)
        opened.append(wrapper)
        return wrapper

    with django_db_blocker.unblock():
        with connect().cursor() as cursor:
            cursor.execute("CREATE TABLE t (x INTEGER)")
        yield connect
    for wrapper in opened:
        wrapper.inc_thread_sharing()  # some were opened by the tests' threads
        wrapper.close()


def test_writes_outside_and_inside_transactions_wait_for_the_turn_reads_do_not(probe_db, django_db_blocker):
    holder = Turnstile(probe_db().settings_dict["NAME"])
    holder.enter()
    results: list[object] = []

    def read() -> None:
        with django_db_blocker.unblock(), probe_db().cursor() as cursor:
            cursor.execute("SELECT count(*) FROM t")
            results.append(cursor.fetchone()[0])

    def write_plain() -> None:
        with django_db_blocker.unblock(), probe_db().cursor() as cursor:
            cursor.execute("INSERT INTO t VALUES (1)")

    def write_in_transaction() -> None:
        with django_db_blocker.unblock(), transaction.atomic(using=probe_db().alias):
            connections[ALIAS].cursor().execute("INSERT INTO t VALUES (2)")

    reader, read_done = _in_thread(read)
    assert read_done.wait(10) and results == [0]
    writers = [_in_thread(write_plain), _in_thread(write_in_transaction)]
    assert not any(done.wait(0.5) for _, done in writers)  # both queued behind the holder
    holder.close()
    assert all(done.wait(10) for _, done in writers)
    read_done.clear()
    reader, read_done = _in_thread(read)
    assert read_done.wait(10) and results[-1] == 2


def test_the_turn_is_given_back_after_commit_rollback_and_failure(probe_db):
    wrapper = probe_db()
    with transaction.atomic(using=ALIAS):
        wrapper.cursor().execute("INSERT INTO t VALUES (3)")
        assert wrapper.turnstile.held
    assert not wrapper.turnstile.held
    with pytest.raises(RuntimeError), transaction.atomic(using=ALIAS):
        wrapper.cursor().execute("INSERT INTO t VALUES (4)")
        raise RuntimeError("refused")
    assert not wrapper.turnstile.held
    with pytest.raises(Exception, match="no such table"):
        wrapper.cursor().execute("INSERT INTO missing VALUES (1)")
    assert not wrapper.turnstile.held
    with wrapper.cursor() as cursor:
        cursor.execute("SELECT x FROM t")
        assert [r[0] for r in cursor.fetchall()] == [3]
