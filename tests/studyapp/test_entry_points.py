"""Modules that run before Django is set up (spawned pilot workers, load scripts) import cleanly.

A spawned pool child unpickles its initializer by importing the module first, and the load scripts
call ``django.setup()`` in their own ``main``: a model import at module level breaks them both.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
BEFORE_SETUP = ("studyapp.pilot.simulate", "studyapp.bench.load", "studyapp.bench.live_load", "studyapp.bench.pages",
                "studyapp.bench.live", "studyapp.bench.pilot", "studyapp.bench.admission", "studyapp.bench.first_start")


@pytest.mark.parametrize("module", BEFORE_SETUP)
def test_imports_before_django_setup(module, tmp_path):
    env = dict(os.environ, DJANGO_SETTINGS_MODULE="studyapp.settings", PERSONALAB_VAR_DIR=str(tmp_path),
               PYTHONPATH=str(ROOT))
    proc = subprocess.run([sys.executable, "-c", f"import {module}"], cwd=ROOT, env=env, capture_output=True,
                          text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr[-2000:]
