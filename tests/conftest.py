"""Shared fixtures: experimenters of each role, the paper's study, and the real stack.

``live_stack`` starts the stack exactly as ``make run`` does — bundled Redis, a Celery worker and
daphne as subprocesses on a private var/ (migrated SQLite file) — once per test session.
"""

from __future__ import annotations

import os
from collections.abc import Iterator
from pathlib import Path

import pytest

from tests.stacks import LiveStack, private_stack


@pytest.fixture
def make_user(db):
    """A user in the given experimenter role (None = no role)."""
    from django.contrib.auth.models import Group, User

    def _make(username: str, role: str | None = None, password: str = "pw-for-tests-123"):
        user = User.objects.create_user(username=username, password=password)
        if role:
            user.groups.add(Group.objects.get(name=role))
        return user

    return _make


@pytest.fixture
def researcher(make_user):
    return make_user("rita", "researcher")


@pytest.fixture
def wizard(make_user):
    return make_user("walter", "wizard")


@pytest.fixture
def observer(make_user):
    return make_user("olga", "observer")


@pytest.fixture
def paper_study(db):
    """The paper's design, open for enrollment."""
    from studyapp.design import services
    from studyapp.models import Study

    return services.study_create(name="Paper", slug="paper", seed=7, status=Study.Status.OPEN)


@pytest.fixture(scope="session")
def live_stack(tmp_path_factory) -> Iterator[LiveStack]:
    """Migrated SQLite file + trained generator + bundled Redis + a worker + daphne, as ``make run`` starts them."""
    with private_stack(tmp_path_factory.mktemp("stackvar"), train_generator=True) as live:
        yield live


@pytest.fixture(scope="session")
def embedded_redis() -> Iterator[Path | None]:
    """The settings' own Redis (bundled server under settings.VAR_DIR) for in-process code that sends events."""
    from django.conf import settings

    from studyapp.infra.stack import Stack

    stack = Stack(env={**os.environ, "PERSONALAB_VAR_DIR": str(settings.VAR_DIR)})
    try:
        yield stack.start_redis()
    finally:
        stack.stop()  # only if this fixture started it


@pytest.fixture
def eager(settings, tmp_path):
    """Celery runs tasks in-process (unit tests of job views); jobs write under tmp_path.

    Celery reads its configuration once, so overriding Django settings alone is not enough.
    """
    from django.test import override_settings

    from studyapp.celery import app

    settings.PERSONALAB_JOBS_DIR = str(tmp_path / "jobs")
    keys = ("task_always_eager", "task_eager_propagates", "task_store_eager_result")
    old = {k: app.conf[k] for k in keys}
    app.conf.update(task_always_eager=True, task_eager_propagates=True, task_store_eager_result=False)
    with override_settings(CELERY_TASK_ALWAYS_EAGER=True):
        yield
    app.conf.update(old)


@pytest.fixture
def pg_database() -> Iterator[str]:
    """A fresh, empty database on the PostgreSQL at 127.0.0.1:5432 (dropped afterwards), as a DATABASE_URL."""
    import uuid

    psycopg = pytest.importorskip("psycopg")
    name = f"personalab_test_{uuid.uuid4().hex[:8]}"
    try:
        admin = psycopg.connect("postgresql://postgres@127.0.0.1:5432/postgres", autocommit=True, connect_timeout=5)
    except psycopg.OperationalError as exc:
        pytest.fail(f"PostgreSQL at 127.0.0.1:5432 is required for the scale-out tests: {exc}")
    admin.execute(f'CREATE DATABASE "{name}"')
    try:
        yield f"postgres://postgres@127.0.0.1:5432/{name}"
    finally:
        admin.execute(f'DROP DATABASE IF EXISTS "{name}" WITH (FORCE)')
        admin.close()
