"""The public study link: a slot only at consent, one slot per browser and per panel id, clear endings."""

from __future__ import annotations

import pytest
from django.urls import reverse

from studyapp.design import services
from studyapp.journey.endings import PROLIFIC_COMPLETE_URL, EndingKind, ending_for
from studyapp.journey.public_link import LINK_NOT_ACTIVE, PANEL_ID_MISSING, study_join_link_set
from studyapp.models import AuditEntry, Panel, Participant, Study


@pytest.fixture
def study(db):
    s = services.study_create(name="Online", slug="online", seed=2, status=Study.Status.OPEN,
                              sessions_per_participant=1, participants_per_condition=2)
    return study_join_link_set(study=s, enabled=True, actor="tester")


def _url(study: Study, **query: str) -> str:
    from urllib.parse import urlencode

    return reverse("join", args=[study.join_code]) + (f"?{urlencode(query)}" if query else "")


def test_arrival_shows_consent_and_takes_no_slot(client, study):
    page = client.get(_url(study))
    assert page.status_code == 200 and "I agree to take part" in page.content.decode()
    assert not Participant.objects.exists()


def test_consent_takes_the_next_row_and_continues_on_the_secret_link(client, study):
    response = client.post(_url(study), {"decision": "agree", "device_check": "passed"})
    participant = Participant.objects.get()
    assert response.status_code == 302 and response["Location"] == f"/p/{participant.token}/"
    assert participant.consent_at is not None and participant.schedule_row is not None
    again = client.get(_url(study))  # the same browser comes back: same participant, no second slot
    assert again["Location"] == f"/p/{participant.token}/"
    assert Participant.objects.count() == 1


def test_declining_keeps_nothing(client, study):
    page = client.post(_url(study), {"decision": "decline"})
    assert page.status_code == 200 and 'data-ending="declined"' in page.content.decode()
    assert not Participant.objects.exists()


def test_a_tampered_cookie_is_a_new_visitor(client, study):
    client.post(_url(study), {"decision": "agree", "device_check": "passed"})
    client.cookies[f"pl_join_{study.pk}"] = "forged:value"
    page = client.get(_url(study))
    assert page.status_code == 200 and "I agree to take part" in page.content.decode()


@pytest.mark.parametrize("code", ["", "nope", "x" * 44])
def test_unknown_code_is_not_active_and_writes_nothing(client, study, code):
    page = client.get(f"/join/{code}/") if code else client.get("/join/%20/")
    assert page.status_code == 404 and LINK_NOT_ACTIVE in page.content.decode()
    before = AuditEntry.objects.count()
    client.post(f"/join/{code or 'x'}/", {"decision": "agree", "device_check": "passed"})
    assert not Participant.objects.exists() and AuditEntry.objects.count() == before


def test_disabled_or_rotated_link_stops_working(client, study):
    old = _url(study)
    study_join_link_set(study=study, enabled=True, rotate=True, actor="tester")
    study.refresh_from_db()
    assert client.get(old).status_code == 404
    assert client.get(_url(study)).status_code == 200
    study_join_link_set(study=study, enabled=False, actor="tester")
    assert client.get(_url(study)).status_code == 404


def test_prolific_id_is_required_stored_and_returns_to_its_participant(client, study):
    Study.objects.filter(pk=study.pk).update(panel=Panel.PROLIFIC)
    missing = client.get(_url(study))
    assert missing.status_code == 400
    assert PANEL_ID_MISSING.format(panel="Prolific") in missing.content.decode().replace("&#x27;", "'")
    query = {"PROLIFIC_PID": "5f1a2b", "STUDY_ID": "s1", "SESSION_ID": "x9"}
    client.post(_url(study, **query), {"decision": "agree", "device_check": "passed"})
    participant = Participant.objects.get()
    assert participant.panel_id == "5f1a2b" and participant.panel_extra == {"STUDY_ID": "s1", "SESSION_ID": "x9"}
    other_browser = client.__class__()
    back = other_browser.get(_url(study, **query))
    assert back["Location"] == f"/p/{participant.token}/"
    other_browser.post(_url(study, **query), {"decision": "agree", "device_check": "passed"})
    assert Participant.objects.count() == 1


def test_a_full_or_closed_study_shows_the_full_ending(client, study):
    for _ in range(4):  # 2 per condition
        client.__class__().post(_url(study), {"decision": "agree", "device_check": "passed"})
    assert Participant.objects.count() == 4
    page = client.__class__().post(_url(study), {"decision": "agree", "device_check": "passed"})
    assert 'data-ending="full"' in page.content.decode() and Participant.objects.count() == 4
    Study.objects.filter(pk=study.pk).update(status=Study.Status.CLOSED)
    assert 'data-ending="full"' in client.__class__().get(_url(study)).content.decode()


def test_endings_redirect_to_the_panel(study):
    study.panel = Panel.PROLIFIC
    study.panel_endings = {"completed": {"code": "C0DE123"}, "full": {"code": "FULL1", "url": "javascript:alert(1)"}}
    done = ending_for(study=study, kind=EndingKind.COMPLETED)
    assert done.code == "C0DE123" and done.redirect_url == f"{PROLIFIC_COMPLETE_URL}?cc=C0DE123"
    assert ending_for(study=study, kind=EndingKind.FULL).redirect_url == f"{PROLIFIC_COMPLETE_URL}?cc=FULL1"
    study.panel = Panel.SONA
    study.panel_endings = {"completed": {"code": "", "url": "https://uni.sona-systems.com/credit?survey_code={id}"}}
    person = Participant(panel_id="4711")
    assert ending_for(study=study, kind=EndingKind.COMPLETED, participant=person).redirect_url == \
        "https://uni.sona-systems.com/credit?survey_code=4711"
    study.panel_endings = {"declined": {"url": "javascript:alert(1)"}}
    assert ending_for(study=study, kind=EndingKind.DECLINED).redirect_url == ""


def _user(django_user_model, name: str, role: str):
    from django.contrib.auth.models import Group

    user = django_user_model.objects.create_user(name, password="pw-for-tests-123")
    user.groups.add(Group.objects.get(name=role))
    return user


def test_study_page_shows_the_link_with_a_qr_code_and_only_researchers_change_it(client, db, django_user_model):
    s = services.study_create(name="Poster", slug="poster", seed=2, status=Study.Status.OPEN,
                              sessions_per_participant=1, participants_per_condition=2)
    detail = reverse("dashboard:study_detail", args=[s.slug])
    action = reverse("dashboard:study_join_link", args=[s.slug])
    client.force_login(_user(django_user_model, "olga", "observer"))
    assert client.post(action, {"op": "on"}).status_code == 403
    s.refresh_from_db()
    assert not s.join_enabled and s.join_code is None
    client.force_login(_user(django_user_model, "rita", "researcher"))
    client.post(action, {"op": "on"})
    s.refresh_from_db()
    page = client.get(detail).content.decode()
    assert s.join_enabled and f"/join/{s.join_code}/" in page and "<svg" in page
    old = s.join_code
    client.post(action, {"op": "rotate"})
    s.refresh_from_db()
    assert s.join_code != old and f"/join/{old}/" not in client.get(detail).content.decode()
    assert AuditEntry.objects.filter(action="join_link", study=s).count() == 2


def test_consent_waits_for_the_device_check(client, study):
    page = client.get(_url(study)).content.decode()
    assert "data-device-check" in page and 'data-audio="1"' in page  # the paper's design has a speaking condition
    refused = client.post(_url(study), {"decision": "agree"})
    assert refused.status_code == 400 and "finish the device check" in refused.content.decode()
    assert not Participant.objects.exists()
    ending = client.get(reverse("join_ending", args=[study.join_code, "screened_out"]))
    assert 'data-ending="screened_out"' in ending.content.decode()


def test_an_italian_study_checks_the_device_in_italian(client, db):
    s = services.study_create(name="Studio", slug="studio", seed=2, status=Study.Status.OPEN, language="it",
                              sessions_per_participant=1, participants_per_condition=2)
    s = study_join_link_set(study=s, enabled=True, actor="tester")
    page = client.get(_url(s)).content.decode()
    assert "Controllo del dispositivo" in page and "Il tuo browser non può mostrare grafica 3D" in page
    refused = client.post(_url(s), {"decision": "agree"}).content.decode()
    assert "Completa il controllo del dispositivo" in refused


def test_completion_shows_the_code_and_sends_the_person_back_to_prolific(client, study):
    import random

    from django.utils import timezone

    from tests.studyapp.data_helpers import complete_session

    Study.objects.filter(pk=study.pk).update(panel=Panel.PROLIFIC, panel_endings={"completed": {"code": "CK7Q2"}})
    client.post(_url(study, PROLIFIC_PID="pid-done"), {"decision": "agree", "device_check": "passed"})
    participant = Participant.objects.get()
    Participant.objects.filter(pk=participant.pk).update(demographics_at=timezone.now())
    for session in participant.sessions.order_by("index"):
        complete_session(participant, session, random.Random(3))
    page = client.get(reverse("participant:thanks", args=[participant.token])).content.decode()
    assert "CK7Q2" in page and f'href="{PROLIFIC_COMPLETE_URL}?cc=CK7Q2"' in page
