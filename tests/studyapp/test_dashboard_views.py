"""Dashboard pages: login required, roles enforced, forms validated, balance shown."""

from __future__ import annotations

import re

import pytest
from django.urls import reverse

from questionnaires import selectors as selectors_q
from studyapp.models import Participant, Study

pytestmark = pytest.mark.django_db

PAGES = ["dashboard:study_list", "dashboard:study_create"]


@pytest.mark.parametrize("name", PAGES)
def test_anonymous_is_sent_to_login(client, name):
    resp = client.get(reverse(name))
    assert resp.status_code == 302 and resp["Location"].startswith(reverse("login"))


def test_anonymous_study_pages_redirect(client, paper_study):
    for name in ("dashboard:study_detail", "dashboard:participant_list"):
        resp = client.get(reverse(name, args=["paper"]))
        assert resp.status_code == 302


def test_user_without_role_gets_403(client, make_user, paper_study):
    make_user("nobody")
    client.login(username="nobody", password="pw-for-tests-123")
    assert client.get(reverse("dashboard:study_list")).status_code == 403


@pytest.mark.parametrize("role,can_create,can_enroll,sees_links", [
    ("researcher", True, True, False),  # links only on purpose: tests/studyapp/test_roles.py
    ("wizard", False, False, False),
    ("observer", False, False, False),
])
def test_role_matrix(client, make_user, paper_study, role, can_create, can_enroll, sees_links):
    make_user("u", role)
    client.login(username="u", password="pw-for-tests-123")
    assert client.get(reverse("dashboard:study_list")).status_code == 200
    assert client.get(reverse("dashboard:study_detail", args=["paper"])).status_code == 200
    assert (client.get(reverse("dashboard:study_create")).status_code == 200) is can_create
    resp = client.post(reverse("dashboard:participant_enroll", args=["paper"]), {"code": "Z9"})
    assert (resp.status_code == 200) is can_enroll
    assert Participant.objects.filter(code="Z9").exists() is can_enroll
    if not can_enroll:
        assert resp.status_code == 403
        from studyapp.design import services
        services.participant_enroll(study=paper_study, code="Z9")
    page = client.get(reverse("dashboard:participant_list", args=["paper"])).content.decode()
    token = Participant.objects.get(code="Z9").token
    assert (token in page) is sees_links
    status = client.post(reverse("dashboard:study_status", args=["paper"]), {"status": "closed"})
    assert (status.status_code == 302) is can_create
    assert Study.objects.get().status == ("closed" if can_create else "open")


def test_create_study_via_form_paper_and_custom(client, researcher):
    client.force_login(researcher)
    resp = client.post(reverse("dashboard:study_create"), {
        "name": "Mine", "slug": "mine", "language": "it", "conditions": ["speaking"],
        "sessions_per_participant": 2, "participants_per_condition": 6, "seed": 3,
        "consent_text": "ok", "personalities": "EXT: C=0,E=1,A=0\nINT: C=0,E=-1,A=0",
        "instruments": ["open_impression", "godspeed", "bfi10"], "webcam": "on", "pole_rule": "catalogue",
        "memory_persistence": "session",
    })
    assert resp.status_code == 302
    study = Study.objects.get(slug="mine")
    assert [p.label for p in study.personalities.all()] == ["EXT", "INT"]
    assert study.schedule_rows.count() == 6 and study.language == "it" and study.webcam
    assert selectors_q.study_instruments(study=study) == ("bfi10", "godspeed", "open_impression")
    page = client.get(reverse("dashboard:study_detail", args=["mine"])).content.decode()
    assert "0 / 3" in page  # EXT at session 1: none enrolled of 3 planned
    assert ("After each session: bfi10 — Your impression of the robot; godspeed — Godspeed questionnaire; "
            "open_impression — In your own words · webcam asked") in page
    assert study.pole_rule == "catalogue" and study.memory_persistence == "session"
    assert "memory of a participant: Fresh: every session starts from the initial memory" in page
    assert "Pole of each action: Catalogue pole: an action expresses its own pole when the robot has it" in page


@pytest.mark.parametrize("personalities,message", [
    ("X: C=2,E=0,A=0", "must be a finite number in [-1, 1]"),
    ("no label here", "expected &#x27;LABEL: C=…,E=…,A=…&#x27;"),
    ("X: C=1,Q=1", "unknown trait"),
])
def test_create_study_bad_input_writes_nothing(client, researcher, personalities, message):
    client.force_login(researcher)
    resp = client.post(reverse("dashboard:study_create"), {
        "name": "Bad", "slug": "bad", "language": "en", "conditions": ["speaking"],
        "sessions_per_participant": 3, "participants_per_condition": 6, "seed": 0,
        "personalities": personalities, "instruments": ["bfi10"],
    })
    assert resp.status_code == 400
    assert message in resp.content.decode()
    assert not Study.objects.exists()


def test_create_study_without_the_bfi_is_refused_in_words(client, researcher):
    client.force_login(researcher)
    resp = client.post(reverse("dashboard:study_create"), {
        "name": "NoBFI", "slug": "nobfi", "language": "en", "conditions": ["speaking"],
        "sessions_per_participant": 3, "participants_per_condition": 6, "seed": 0, "instruments": ["godspeed"]})
    assert resp.status_code == 400 and "The BFI-10 is required" in resp.content.decode()
    assert not Study.objects.exists()
    form = client.get(reverse("dashboard:study_create")).content.decode()
    checked = set(re.findall(r'name="instruments" value="(\w+)"[^>]*checked', form))
    assert checked == {"bfi10", "open_impression"} and 'value="godspeed"' in form  # the paper's, by default


def test_enroll_shows_link_and_full_study_says_so(client, researcher, db):
    from studyapp.design import services

    services.study_create(name="Tiny", slug="tiny", participants_per_condition=1, status="open")
    client.force_login(researcher)
    for _ in range(2):
        resp = client.post(reverse("dashboard:participant_enroll", args=["tiny"]), {})
        assert resp.status_code == 200
        token = Participant.objects.order_by("-id").first().token
        assert f"/p/{token}/" in resp.content.decode()
    resp = client.post(reverse("dashboard:participant_enroll", args=["tiny"]), {})
    assert resp.status_code == 409 and "is full" in resp.content.decode()
    assert Participant.objects.count() == 2


def test_unknown_study_is_404(client, researcher):
    client.force_login(researcher)
    assert client.get(reverse("dashboard:study_detail", args=["nope"])).status_code == 404


def test_login_page_and_admin_registered(client, researcher):
    assert client.get(reverse("login")).status_code == 200
    from django.contrib import admin

    from studyapp import models
    for m in (models.Study, models.Condition, models.Personality, models.Participant, models.Session,
              models.ScheduleRow, models.SessionEvent, models.AuditEntry, models.CodebookEntry,
              models.CodeAssignment):
        assert admin.site.is_registered(m)


def test_participant_list_costs_the_same_queries_for_4_or_16_participants(client, researcher, paper_study):
    """The questionnaire flags come from one query per page, not one per participant row."""
    from django.db import connection
    from django.test.utils import CaptureQueriesContext

    from studyapp.design import services

    client.force_login(researcher)
    url = reverse("dashboard:participant_list", args=["paper"])
    counts = []
    for target in (4, 16):
        while Participant.objects.count() < target:
            services.participant_enroll(study=paper_study)
        with CaptureQueriesContext(connection) as queries:
            assert client.get(url).status_code == 200
        counts.append(len(queries))
    assert counts[0] == counts[1]
