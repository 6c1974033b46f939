"""``audit_verify`` passes on a clean log and names the first edited, deleted or inserted entry otherwise."""

from __future__ import annotations

import os
import shutil
import sqlite3
import subprocess
import sys
from pathlib import Path

import pytest
from django.core.management import CommandError, call_command
from django.db import connection
from django.utils import timezone

from studyapp.audit import append_only, verify
from studyapp.audit.chain import chain_key, entry_hash
from studyapp.audit.services import audit_record
from studyapp.models import AuditChain, AuditEntry

ROOT = Path(__file__).resolve().parents[3]
pytestmark = pytest.mark.django_db


@pytest.fixture
def log(paper_study, researcher):
    """study_create's entry plus four more, by a person and by a command."""
    for i in range(4):
        audit_record(actor=researcher if i % 2 else "command:test", action="probe", study=paper_study,
                     target=f"t{i}", details={"i": i, "x": -0.5})
    return list(AuditEntry.objects.filter(study=paper_study).order_by("seq"))


def _raw(sql: str, params: tuple = ()) -> None:
    """Tampering as someone with the database file would: triggers dropped, SQL straight to the table."""
    append_only.remove(connection)
    with connection.cursor() as cursor:
        cursor.execute(sql, params)
    append_only.install(connection)


def _problem(study) -> str:
    return verify.audit_verify(study=study)[0].problem


def test_a_clean_log_verifies(paper_study, log):
    checks = verify.audit_verify(study=paper_study)
    assert [(c.chain, c.entries, c.ok) for c in checks] == [(chain_key(paper_study.pk), 5, True)]
    assert [e.seq for e in log] == [1, 2, 3, 4, 5]
    assert [e.prev_hash for e in log[1:]] == [e.entry_hash for e in log[:-1]]
    call_command("audit_verify", paper_study.slug)  # no CommandError


def test_chains_are_per_study_and_site_wide(paper_study, log):
    audit_record(actor="anonymous", action="login_failed", target="mallory")
    assert {c.chain for c in verify.audit_verify()} == {chain_key(paper_study.pk), "site"}
    assert AuditChain.objects.get(key="site").length == 1


def test_edited_details_are_named(paper_study, log):
    _raw("UPDATE studyapp_auditentry SET details = %s WHERE id = %s", ('{"i": 99, "x": -0.5}', log[2].pk))
    assert _problem(paper_study) == verify.EDITED.format(
        seq=3, chain=log[2].chain, id=log[2].pk, action="probe", at=log[2].at.isoformat(timespec="seconds"))
    with pytest.raises(CommandError, match="tampered"):
        call_command("audit_verify", paper_study.slug)


def test_a_deleted_entry_is_named(paper_study, log):
    _raw("DELETE FROM studyapp_auditentry WHERE id = %s", (log[1].pk,))
    assert _problem(paper_study) == verify.DELETED.format(seq=2, chain=log[1].chain)


def test_entries_deleted_from_the_end_are_named(paper_study, log):
    _raw("DELETE FROM studyapp_auditentry WHERE id IN (%s, %s)", (log[3].pk, log[4].pk))
    assert _problem(paper_study) == verify.DELETED_TAIL.format(first=4, last=5, chain=log[0].chain)


def _forge(study, seq: int, prev: str, **content) -> AuditEntry:
    """An entry inserted straight into the table, with a correctly computed hash (the careful forger)."""
    fields = {"chain": chain_key(study.pk), "seq": seq, "prev_hash": prev, "at": timezone.now(), "actor_label": "rita",
              "study_id": study.pk, "action": "export", "target": "forged", "data_hash": "", "details": {}} | content
    digest = entry_hash(**fields)
    return AuditEntry.objects.create(entry_hash=digest, **fields)


def test_an_entry_appended_outside_audit_record_is_named(paper_study, log):
    forged = _forge(paper_study, 6, log[-1].entry_hash)
    assert _problem(paper_study) == verify.INSERTED.format(
        seq=6, chain=forged.chain, id=forged.pk, action="export", at=forged.at.isoformat(timespec="seconds"),
        length=5)


def test_an_entry_forged_into_a_deleted_place_is_named(paper_study, log):
    _raw("DELETE FROM studyapp_auditentry WHERE id = %s", (log[2].pk,))
    forged = _forge(paper_study, 3, "f" * 64)  # the forger does not know the deleted entry's predecessor link
    assert _problem(paper_study) == verify.RELINKED.format(
        seq=3, chain=forged.chain, id=forged.pk, action="export", at=forged.at.isoformat(timespec="seconds"))


def test_the_command_on_a_tampered_copy_of_the_database_exits_non_zero(tmp_path):
    """The real command on a real file: a copy of a log, one entry's details edited with the trigger dropped."""
    env = dict(os.environ, PERSONALAB_VAR_DIR=str(tmp_path / "var"), PYTHONPATH=str(ROOT))
    manage = [sys.executable, str(ROOT / "manage.py")]
    for argv in (["migrate", "-v0"], ["seed_demo"]):
        subprocess.run(manage + argv, cwd=ROOT, env=env, check=True, capture_output=True, timeout=300)
    original = tmp_path / "var" / "personalab.sqlite3"
    ok = subprocess.run(manage + ["audit_verify"], cwd=ROOT, env=env, capture_output=True, text=True, timeout=300)
    assert ok.returncode == 0 and ", ok" in ok.stdout, ok.stdout + ok.stderr
    copy = tmp_path / "copy.sqlite3"
    db = sqlite3.connect(original)
    db.execute("PRAGMA wal_checkpoint(FULL)")
    db.close()
    shutil.copy(original, copy)
    db = sqlite3.connect(copy)
    with pytest.raises(sqlite3.DatabaseError, match=append_only.REFUSED):
        db.execute("UPDATE studyapp_auditentry SET details = '{}'")
    for statement in append_only.remove_sql("sqlite"):
        db.execute(statement)
    db.execute("UPDATE studyapp_auditentry SET details = '{\"edited\": true}' WHERE seq = 1")
    db.commit()
    db.close()
    bad = subprocess.run(manage + ["audit_verify", "kinova-personality"], cwd=ROOT,
                         env=dict(env, DATABASE_URL=f"sqlite:///{copy}"), capture_output=True, text=True, timeout=300)
    assert bad.returncode != 0
    assert "entry #1 of study:1" in bad.stdout and "was edited" in bad.stdout
    assert "tampered" in bad.stderr


def test_the_command_prints_each_head_hash_to_anchor_the_log(paper_study, log, capsys):
    call_command("audit_verify", paper_study.slug)
    head = AuditChain.objects.get(key=chain_key(paper_study.pk)).head_hash
    assert capsys.readouterr().out.strip() == f"{chain_key(paper_study.pk)}: 5 entries, ok (head {head})"
    assert head == log[-1].entry_hash
