"""The audit table refuses UPDATE and DELETE, and concurrent appends never fork a chain — SQLite and PostgreSQL."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
from django.db import DatabaseError, connection, transaction

from studyapp.audit import append_only
from studyapp.audit.services import audit_record
from studyapp.models import AuditEntry
from tests.studyapp.audit.audit_race import PER_PROCESS

ROOT = Path(__file__).resolve().parents[3]
SCRIPT = Path(__file__).with_name("audit_race.py")
N = 6


def _race(env_extra: dict[str, str], tmp_path: Path) -> dict:
    env = dict(os.environ, PERSONALAB_VAR_DIR=str(tmp_path / "var"), PYTHONPATH=str(ROOT), **env_extra)
    proc = subprocess.run([sys.executable, str(SCRIPT), str(N)], cwd=ROOT, env=env, capture_output=True,
                          text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr[-3000:]
    return json.loads(proc.stdout.strip().splitlines()[-1])


def _assert_one_chain_and_refusals(out: dict) -> None:
    assert not [r for r in out["results"] if "crash" in r], out["results"]
    total = 1 + N * PER_PROCESS  # study_create's entry, then the race
    assert out["seqs"] == list(range(1, total + 1))
    assert out["problem"] == "" and out["entries"] == total
    assert append_only.REFUSED in out["update"] and "UPDATE" in out["update"]
    assert append_only.REFUSED in out["delete"] and "DELETE" in out["delete"]
    assert out["left"] == total


def test_postgresql_refuses_update_delete_and_appends_never_fork(pg_database, tmp_path):
    _assert_one_chain_and_refusals(_race({"DATABASE_URL": pg_database}, tmp_path))


def test_sqlite_file_refuses_update_delete_and_appends_never_fork(tmp_path):
    _assert_one_chain_and_refusals(_race({}, tmp_path))


@pytest.mark.django_db
def test_orm_update_and_delete_of_an_entry_are_refused(paper_study):
    entry = audit_record(actor="system", action="probe", study=paper_study, details={"a": 1})
    for attempt in (lambda: AuditEntry.objects.filter(pk=entry.pk).update(target="forged"),
                    lambda: AuditEntry.objects.filter(pk=entry.pk).delete()):
        with pytest.raises(DatabaseError, match=append_only.REFUSED), transaction.atomic():
            attempt()
    assert AuditEntry.objects.get(pk=entry.pk).target == ""


@pytest.mark.django_db(transaction=True)
def test_a_flush_still_wipes_the_database(paper_study):
    """Test teardown (and ``manage.py flush``) empties every table, the audit table included, as TRUNCATE does."""
    from django.core.management import call_command

    audit_record(actor="system", action="probe", study=paper_study)
    call_command("flush", interactive=False, verbosity=0)
    assert not AuditEntry.objects.exists()
    with connection.cursor() as cursor:  # the triggers are back after the flush
        cursor.execute("SELECT name FROM sqlite_master WHERE type = 'trigger'")
        names = {row[0] for row in cursor.fetchall()}
    assert {"studyapp_auditentry_no_update", "studyapp_auditentry_no_delete"} <= names


@pytest.mark.django_db
def test_deleting_a_study_or_a_user_leaves_its_log_intact(researcher):
    """The log outlives what it names: no cascade or SET NULL reaches the append-only table."""
    from studyapp.audit.verify import audit_verify
    from studyapp.models import Study

    draft = Study.objects.create(name="Draft", slug="draft", seed=1)
    audit_record(actor=researcher, action="probe", study=draft)
    audit_record(actor="system", action="probe", study=draft)
    key = f"study:{draft.pk}"
    researcher.delete()
    draft.delete()
    entries = AuditEntry.objects.filter(chain=key).order_by("seq")
    assert [(e.seq, e.actor_label) for e in entries] == [(1, "rita"), (2, "system")]
    assert all(check.ok for check in audit_verify())
