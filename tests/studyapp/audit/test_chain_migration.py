"""Migration 0005 chains the entries written before it, in the order they were written, then locks the table —
on the SQLite default and on PostgreSQL."""

from __future__ import annotations

import os
import sqlite3
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[3]
STUDY = ("INSERT INTO studyapp_study (name, slug, status, language, sessions_per_participant,"
         " participants_per_condition, seed, consent_text, human_turn_reminder_s, human_turn_timeout_s,"
         " created_at, webcam)"
         " VALUES ('Old', 'old', 'open', 'en', 1, 2, 1, '', 20, 120, '2026-01-01', {false})")
ENTRY = ("INSERT INTO studyapp_auditentry (at, actor_label, study_id, action, target, data_hash, details)"
         " VALUES ({p}, 'rita', {p}, {p}, '', '', '{{\"n\": -1.5}}')")
ROWS = [("2026-01-01 10:00:00.000001+00:00", 1, "export"), ("2026-01-01 09:00:00+00:00", None, "login"),
        ("2026-01-02 10:00:00+00:00", 1, "report")]


def _sqlite(var: Path):
    return sqlite3.connect(var / "personalab.sqlite3"), "?", "0"


def _postgres(url: str):
    import psycopg

    return psycopg.connect(url.replace("postgres://", "postgresql://")), "%s", "false"


@pytest.mark.parametrize("vendor", ["sqlite", "postgresql"])
def test_existing_entries_are_chained_and_verify(vendor, tmp_path, request):
    env = dict(os.environ, PERSONALAB_VAR_DIR=str(tmp_path / "var"), PYTHONPATH=str(ROOT))
    if vendor == "postgresql":
        env["DATABASE_URL"] = request.getfixturevalue("pg_database")
    manage = [sys.executable, str(ROOT / "manage.py")]

    def run(*argv: str) -> subprocess.CompletedProcess:
        return subprocess.run(manage + list(argv), cwd=ROOT, env=env, capture_output=True, text=True, timeout=300)

    assert run("migrate", "studyapp", "0004", "-v0").returncode == 0

    def connect():
        return _postgres(env["DATABASE_URL"]) if vendor == "postgresql" else _sqlite(tmp_path / "var")

    db, p, false = connect()
    db.execute(STUDY.format(false=false))
    for row in ROWS:
        db.execute(ENTRY.format(p=p), row)
    db.commit()
    db.close()
    migrated = run("migrate", "-v0")
    assert migrated.returncode == 0, migrated.stderr
    db, _, _ = connect()
    chained = db.execute("SELECT chain, seq, action FROM studyapp_auditentry ORDER BY chain, seq").fetchall()
    db.close()
    assert [tuple(r) for r in chained] == [("site", 1, "login"), ("study:1", 1, "export"), ("study:1", 2, "report")]
    checked = run("audit_verify")
    assert checked.returncode == 0, checked.stdout + checked.stderr
    assert "study:1: 2 entries, ok" in checked.stdout and "site: 1 entries, ok" in checked.stdout
