"""Migration 0005 chains the entries written before it, in the order they were written, and then locks the table."""

from __future__ import annotations

import os
import sqlite3
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[3]


def test_existing_entries_are_chained_and_verify(tmp_path):
    env = dict(os.environ, PERSONALAB_VAR_DIR=str(tmp_path / "var"), PYTHONPATH=str(ROOT))
    manage = [sys.executable, str(ROOT / "manage.py")]

    def run(*argv: str) -> subprocess.CompletedProcess:
        return subprocess.run(manage + list(argv), cwd=ROOT, env=env, capture_output=True, text=True, timeout=300)

    assert run("migrate", "studyapp", "0004", "-v0").returncode == 0
    db = sqlite3.connect(tmp_path / "var" / "personalab.sqlite3")
    db.execute("INSERT INTO studyapp_study (name, slug, status, language, sessions_per_participant,"
               " participants_per_condition, seed, consent_text, human_turn_reminder_s, human_turn_timeout_s,"
               " created_at, webcam) VALUES ('Old', 'old', 'open', 'en', 1, 2, 1, '', 20, 120, '2026-01-01', 0)")
    rows = [("2026-01-01 10:00:00.000001", 1, "export"), ("2026-01-01 09:00:00", None, "login"),
            ("2026-01-02 10:00:00", 1, "report")]
    for at, study, action in rows:
        db.execute("INSERT INTO studyapp_auditentry (at, actor_label, study_id, action, target, data_hash, details)"
                   " VALUES (?, 'rita', ?, ?, '', '', '{\"n\": -1}')", (at, study, action))
    db.commit()
    db.close()
    migrated = run("migrate", "-v0")
    assert migrated.returncode == 0, migrated.stderr
    db = sqlite3.connect(tmp_path / "var" / "personalab.sqlite3")
    chained = db.execute("SELECT chain, seq, action FROM studyapp_auditentry ORDER BY chain, seq").fetchall()
    assert chained == [("site", 1, "login"), ("study:1", 1, "export"), ("study:1", 2, "report")]
    db.close()
    checked = run("audit_verify")
    assert checked.returncode == 0, checked.stdout + checked.stderr
    assert "study:1: 2 entries, ok" in checked.stdout and "site: 1 entries, ok" in checked.stdout
