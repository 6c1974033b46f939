"""The role matrix of the README, cell by cell: researcher / wizard / observer × every experimenter
page and action of the URL map.

Allowed → 200 or a redirect; refused → 403 and nothing written (the database's studyapp and
questionnaires rows and the jobs folder are compared before and after). A completeness check
fails when a dashboard URL is added without its row here. The websocket controls and the 3D
viewer route have their cells in tests/studyapp/live/ (test_consumers, test_viewer_proxy).
"""

from __future__ import annotations

import io
import random
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pytest
from django.core.management import call_command
from django.urls import reverse

from questionnaires import services as q
from questionnaires.models import Response
from studyapp import roles
from studyapp.data import jobs
from studyapp.data.coding import services as coding_services
from studyapp.design import services
from studyapp.journey import consent as participant_services
from studyapp.journey.sessions import session_start
from studyapp.models import AuditEntry, Participant, Study
from studyapp.urls import dashboard_patterns
from tests.studyapp.data_helpers import complete_session

pytestmark = pytest.mark.django_db

R, W, OBS = roles.RESEARCHER, roles.WIZARD, roles.OBSERVER
EVERYONE = frozenset({R, W, OBS})
RESEARCHERS = frozenset({R})
RUNNERS = frozenset({R, W})


@dataclass(frozen=True)
class World:
    slug: str
    done: Participant  # session 1 completed and answered (bfi10 excluded once, open answer coded)
    running: Participant  # session 1 running
    job_id: str
    job_file: str
    response_id: int
    session_id: int


@pytest.fixture
def world(researcher, settings, tmp_path) -> World:
    settings.PERSONALAB_JOBS_DIR = str(tmp_path / "jobs")
    study = services.study_create(name="Small", slug="small", seed=7, status=Study.Status.OPEN,
                                        sessions_per_participant=1, participants_per_condition=2)
    done = participant_services.participant_consent(participant=services.participant_enroll(study=study))
    participant_services.participant_demographics(participant=done, age=34, gender="female",
                                                  robot_experience="little")
    session = done.sessions.get(index=1)
    complete_session(done, session, random.Random(1), text="Slow and careful.")
    bfi = Response.objects.get(session=session, instrument="bfi10")
    q.response_exclude(response=bfi, reason="tested", actor=researcher)
    entry = coding_services.code_create(study=study, code="slow", actor=researcher)
    coding_services.code_assign(session=session, entry=entry, coder=researcher)
    coding_services.code_create(study=study, code="unused", actor=researcher)
    running = participant_services.participant_consent(participant=services.participant_enroll(study=study))
    session_start(session=running.sessions.get(index=1))
    status = jobs.job_create(kind="export", study=study, user=researcher, params={})
    (jobs.job_dir(status.id) / "scores.csv").write_text("participant,score\n")
    status.state, status.files = "SUCCESS", ["scores.csv"]
    jobs._write_status(status)
    return World(slug=study.slug, done=done, running=running, job_id=status.id, job_file="scores.csv",
                 response_id=bfi.pk, session_id=session.pk)


@dataclass(frozen=True)
class Cell:
    """One row of the matrix: a URL name, how to call it, and who may."""

    name: str
    method: str
    args: Callable[[World], list[Any]]
    allowed: frozenset[str]
    data: Callable[[World], dict[str, Any]] = lambda w: {}
    runs_job: bool = False  # the job really runs (Celery eager) when the role may start it
    model_ready: bool = False  # the generator counts as trained, so a retry queues no training


def _study(w: World) -> list[Any]:
    return [w.slug]


def _done(w: World) -> list[Any]:
    return [w.slug, w.done.code]


NEW_STUDY = {"name": "New", "slug": "new-study", "language": "en", "conditions": ["speaking"],
             "sessions_per_participant": 2, "participants_per_condition": 2, "seed": 3, "consent_text": "ok",
             "personalities": "EXT: C=0,E=1,A=0\nINT: C=0,E=-1,A=0", "instruments": ["bfi10"]}

MATRIX: list[Cell] = [
    Cell("study_list", "get", lambda w: [], EVERYONE),
    Cell("study_create", "get", lambda w: [], RESEARCHERS),
    Cell("study_create", "post", lambda w: [], RESEARCHERS, lambda w: NEW_STUDY),
    Cell("study_detail", "get", _study, EVERYONE),
    Cell("study_status", "post", _study, RESEARCHERS, lambda w: {"status": "closed"}),
    Cell("study_join_link", "post", _study, RESEARCHERS, lambda w: {"op": "on"}),
    Cell("participant_list", "get", _study, EVERYONE),
    Cell("participant_enroll", "post", _study, RESEARCHERS, lambda w: {"code": "Z7"}),
    Cell("participant_link_reveal", "post", _done, RESEARCHERS),
    Cell("participant_erase", "post", _done, RESEARCHERS, lambda w: {"confirm": w.done.code}),
    Cell("monitor", "get", lambda w: [], EVERYONE),
    Cell("monitor_session", "get", lambda w: [w.running.sessions.get(index=1).pk], EVERYONE),
    Cell("participant_detail", "get", _done, EVERYONE),
    Cell("response_exclude", "post", lambda w: [*_done(w), w.response_id], RESEARCHERS, lambda w: {"reason": "x"}),
    Cell("response_restore", "post", lambda w: [*_done(w), w.response_id], RESEARCHERS, lambda w: {"reason": "y"}),
    Cell("session_game_done", "post", lambda w: [w.slug, w.running.code, 1], RUNNERS),
    Cell("data", "get", _study, RESEARCHERS),
    Cell("export_start", "post", _study, RESEARCHERS, runs_job=True),
    Cell("report_start", "post", _study, RESEARCHERS, runs_job=True),
    # A pilot would play whole games: an invalid count is refused by the form after the role check.
    Cell("pilot_start", "post", _study, RESEARCHERS, lambda w: {"participants": "0", "seed": "1"}),
    # Power simulations are minutes of CPU: an invalid size is refused by the form after the role check.
    Cell("power_start", "post", _study, RESEARCHERS, lambda w: {"participants": "0", "simulations": "1"}),
    Cell("job_status", "get", lambda w: [w.slug, w.job_id], RESEARCHERS),
    Cell("job_file", "get", lambda w: [w.slug, w.job_id, w.job_file], RESEARCHERS),
    Cell("coding", "get", _study, RESEARCHERS),
    Cell("code_save", "post", _study, RESEARCHERS, lambda w: {"code": "fast", "label": "Fast"}),
    Cell("code_delete", "post", _study, RESEARCHERS, lambda w: {"code": "unused"}),
    Cell("code_assign", "post", _study, RESEARCHERS, lambda w: {"session": w.session_id, "code": "unused"}),
    Cell("code_unassign", "post", _study, RESEARCHERS, lambda w: {"session": w.session_id, "code": "slow"}),
    Cell("audit_log", "get", _study, RESEARCHERS),
    Cell("generator_status", "get", lambda w: [], EVERYONE),
    Cell("generator_retry", "post", lambda w: [], RESEARCHERS, model_ready=True),
]


def snapshot(jobs_dir: Path) -> tuple[str, list[str]]:
    """Every row the app and the questionnaires hold, and every file under the jobs folder."""
    out = io.StringIO()
    call_command("dumpdata", "studyapp", "questionnaires", stdout=out)
    files = sorted(str(p.relative_to(jobs_dir)) for p in jobs_dir.rglob("*")) if jobs_dir.exists() else []
    return out.getvalue(), files


def test_every_dashboard_url_has_its_row():
    names = {p.name for p in dashboard_patterns[0]}
    assert names == {cell.name for cell in MATRIX}


@pytest.mark.parametrize("role", [R, W, OBS])
@pytest.mark.parametrize("cell", MATRIX, ids=lambda c: f"{c.method}:{c.name}")
def test_cell(client, make_user, world, settings, request, monkeypatch, role, cell):
    if cell.runs_job and role in cell.allowed:
        request.getfixturevalue("eager")
    if cell.model_ready:  # the matrix asks who may press retry; training itself: test_generator_views.py
        monkeypatch.setattr("cognition.generator.store.model_available", lambda model_dir=None: True)
    client.force_login(make_user(f"{role}_user", role))
    url = reverse(f"dashboard:{cell.name}", args=cell.args(world))
    jobs_dir = Path(settings.PERSONALAB_JOBS_DIR)
    before = snapshot(jobs_dir)
    resp = getattr(client, cell.method)(url, cell.data(world))
    if role in cell.allowed:
        assert resp.status_code in (200, 302), (resp.status_code, url)
    else:
        assert resp.status_code == 403, (resp.status_code, url)
        assert snapshot(jobs_dir) == before, "a refused request wrote something"


def _participant_page(client, world: World) -> str:
    return client.get(reverse("dashboard:participant_detail", args=_done(world))).content.decode()


@pytest.mark.parametrize("role,reads", [(R, True), (W, False), (OBS, False)])
def test_raw_answers_and_demographics_are_researchers_only(client, make_user, world, role, reads):
    client.force_login(make_user(f"{role}_user", role))
    html = _participant_page(client, world)
    assert ("Slow and careful." in html) is reads  # the open answer
    assert ("little" in html and "34" in html) is reads  # robot experience and age
    assert ("bfi10_1" in html) is reads  # the questionnaire's item rows
    assert world.done.sessions.get(index=1).personality.label in html  # every role sees what was played


@pytest.mark.parametrize("role", [R, W, OBS])
def test_no_experimenter_page_carries_a_participant_token(client, make_user, world, role):
    client.force_login(make_user(f"{role}_user", role))
    tokens = list(Participant.objects.values_list("token", flat=True))
    for cell in MATRIX:
        if cell.method == "get" and role in cell.allowed and cell.name != "job_file":
            html = client.get(reverse(f"dashboard:{cell.name}", args=cell.args(world))).content.decode()
            assert not [t for t in tokens if t in html], cell.name


def test_a_researcher_reveals_a_link_on_purpose_and_it_is_audited(client, researcher, world):
    client.force_login(researcher)
    url = reverse("dashboard:participant_link_reveal", args=_done(world))
    assert client.get(url).status_code == 405  # a GET (a prefetch, a crawler) reveals nothing
    resp = client.post(url)
    assert resp.status_code == 200 and world.done.token in resp.content.decode()
    entry = AuditEntry.objects.filter(action="participant_link_reveal").get()
    assert entry.actor == researcher and entry.target == world.done.code
    assert world.done.token not in str(entry.details)
    assert client.post(reverse("dashboard:participant_link_reveal", args=[world.slug, "NOPE"])).status_code == 404


def test_the_admin_does_not_show_the_link_either(client, world, make_user):
    from django.contrib.auth.models import User

    User.objects.create_superuser("admin_ada", password="pw-for-tests-123")
    client.login(username="admin_ada", password="pw-for-tests-123")
    page = client.get(reverse("admin:studyapp_participant_change", args=[world.done.pk]))
    assert page.status_code == 200 and world.done.token not in page.content.decode()
