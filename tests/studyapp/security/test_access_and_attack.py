"""The study under attack: access matrix, CSRF, XSS in open answers, fuzzed posts — always a
clear 4xx (or a redirect to where the participant belongs), never a 500, nothing written."""

from __future__ import annotations

import json

import pytest
from django.test import Client
from django.urls import reverse
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from questionnaires import services as q
from questionnaires.models import Answer, Response
from studyapp.design import services
from studyapp.journey import consent as participant_services
from studyapp.journey.sessions import session_start
from studyapp.live import lifecycle as live_services
from studyapp.models import AuditEntry, Participant, Study

pytestmark = pytest.mark.django_db

DASHBOARD_GET = [
    ("dashboard:study_list", []),
    ("dashboard:study_create", []),
    ("dashboard:study_detail", ["paper"]),
    ("dashboard:participant_list", ["paper"]),
]


@pytest.fixture
def two_in_questionnaire(paper_study):
    """Participants A and B, both consented, each with session 1 waiting for its questionnaire."""
    people = []
    for code in ("A", "B"):
        p = services.participant_enroll(study=paper_study, code=code)
        participant_services.participant_consent(participant=p)
        participant_services.participant_demographics(participant=p, age=30, gender="female",
                                                      robot_experience="none")
        s = p.sessions.get(index=1)
        session_start(session=s)
        live_services.session_finish_game(session=s)
        people.append(p)
    return people


def _counts() -> tuple[int, int, int]:
    return Answer.objects.count(), Response.objects.filter(status="submitted").count(), Study.objects.count()


def test_anonymous_dashboard_and_admin_redirect_to_login(client, paper_study):
    for name, args in DASHBOARD_GET:
        resp = client.get(reverse(name, args=args))
        assert resp.status_code == 302 and reverse("login") in resp["Location"], name
    assert client.get("/admin/").status_code == 302


def test_tampered_token_is_404_everywhere(client, two_in_questionnaire):
    for name, args in [("participant:entry", []), ("participant:consent", []), ("participant:thanks", []),
                       ("participant:session", [1])]:
        resp = client.get(reverse(name, args=["x" * 43, *args]))
        assert resp.status_code == 404
        assert "not valid" in resp.content.decode()


def test_participant_a_cannot_answer_for_b(client, two_in_questionnaire):
    a, b = two_in_questionnaire
    b_session = b.sessions.get(index=1)
    before = _counts()
    resp = client.post(reverse("participant:answer", args=[a.token]),
                       data=json.dumps({"session": b_session.pk, "instrument": "bfi10",
                                        "answers": [{"item": "bfi10_1", "value": 3}]}),
                       content_type="application/json")
    assert resp.status_code == 400 and resp.json()["ok"] is False
    assert _counts() == before


def test_observer_cannot_act_researcher_can(client, make_user, two_in_questionnaire):
    a, _ = two_in_questionnaire
    make_user("obs", "observer")
    client.login(username="obs", password="pw-for-tests-123")
    assert client.post(reverse("dashboard:participant_enroll", args=["paper"]), {}).status_code == 403
    assert client.post(reverse("dashboard:study_status", args=["paper"]), {"status": "closed"}).status_code == 403
    assert Participant.objects.count() == 2 and Study.objects.get().status == "open"
    make_user("res", "researcher")
    client.login(username="res", password="pw-for-tests-123")
    assert client.post(reverse("dashboard:participant_enroll", args=["paper"]), {}).status_code == 200


def test_csrf_is_enforced_for_experimenters_and_participants(researcher, two_in_questionnaire):
    a, _ = two_in_questionnaire
    strict = Client(enforce_csrf_checks=True)
    strict.force_login(researcher)
    assert strict.post(reverse("dashboard:participant_enroll", args=["paper"]), {}).status_code == 403
    anon = Client(enforce_csrf_checks=True)
    session = a.sessions.get(index=1)
    resp = anon.post(reverse("participant:answer", args=[a.token]),
                     data=json.dumps({"session": session.pk, "instrument": "bfi10",
                                      "answers": [{"item": "bfi10_1", "value": 3}]}),
                     content_type="application/json")
    assert resp.status_code == 403
    assert Participant.objects.count() == 2 and Answer.objects.count() == 0


def test_open_text_xss_is_escaped_on_dashboard_pages(client, researcher, two_in_questionnaire):
    a, _ = two_in_questionnaire
    payload = '<script>alert("pwn")</script><img src=x onerror=alert(1)>'
    session = a.sessions.get(index=1)
    q.response_submit(participant=a, session=session, instrument="open_impression",
                      answers=[q.AnswerInput("open_impression", payload, 1000)])
    Study.objects.filter(slug="paper").update(name="<b>x</b> study")
    client.force_login(researcher)
    pages = [reverse("dashboard:participant_detail", args=["paper", "A"]),
             reverse("dashboard:participant_list", args=["paper"]),
             reverse("dashboard:study_detail", args=["paper"]),
             reverse("dashboard:study_list")]
    seen = False
    for url in pages:
        html = client.get(url).content.decode()
        assert "<script>alert" not in html and "<img src=x" not in html and "<b>x</b>" not in html
        seen |= "&lt;script&gt;alert" in html
    assert seen, "the open answer should be shown (escaped) on the participant detail page"


json_values = st.recursive(
    st.none() | st.booleans() | st.integers(-10**6, 10**6) | st.floats(allow_nan=True) | st.text(max_size=20),
    lambda children: st.lists(children, max_size=4) | st.dictionaries(st.text(max_size=8), children, max_size=4),
    max_leaves=12,
)


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(body=st.dictionaries(st.sampled_from(["session", "instrument", "answers", "item", "value", "ms"]),
                            json_values, max_size=5))
def test_fuzzed_answer_posts_are_4xx_and_write_nothing_invalid(two_in_questionnaire, body):
    a, _ = two_in_questionnaire
    client = Client()
    before = Answer.objects.count()
    resp = client.post(reverse("participant:answer", args=[a.token]), data=json.dumps(body),
                       content_type="application/json")
    assert resp.status_code in (200, 400), resp.status_code
    if resp.status_code == 400:
        assert resp.json()["error"] and Answer.objects.count() == before
    for answer in Answer.objects.all():
        assert answer.value is None or 1 <= answer.value <= 5


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(form=st.dictionaries(st.sampled_from(["age", "gender", "robot_experience", "decision", "code", "pilot"]),
                            st.text(max_size=30), max_size=4))
def test_fuzzed_participant_and_dashboard_forms(paper_study, researcher, form):
    p = Participant.objects.filter(code="F").first() or services.participant_enroll(study=paper_study, code="F")
    client = Client()
    for name in ("participant:consent", "participant:demographics"):
        resp = client.post(reverse(name, args=[p.token]), form)
        assert resp.status_code in (200, 302, 400), (name, resp.status_code)
    client.force_login(researcher)
    before = Participant.objects.count()
    resp = client.post(reverse("dashboard:participant_enroll", args=["paper"]), form)
    assert resp.status_code in (200, 302, 409), resp.status_code
    assert Participant.objects.count() - before in (0, 1)
    p.refresh_from_db()
    assert p.age is None or 16 <= p.age <= 110
    assert AuditEntry.objects.filter(action="participant_enroll").count() == Participant.objects.count()
