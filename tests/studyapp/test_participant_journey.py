"""The participant journey through the real pages: link → consent → demographics → sessions → thanks.

Also: resuming from any point with a fresh browser, stable shuffles, autosave, tampered requests,
the study's language, the dashboard view of it all, and the median page response time.
"""

from __future__ import annotations

import json
import re
import statistics
import time

import pytest
from django.test import Client
from django.urls import reverse
from django.utils.html import escape

from questionnaires import errors
from questionnaires.models import Answer, PageView, Response
from studyapp.models import AuditEntry, Participant, Session
from tests.questionnaires.helpers import bfi_values, enroll, finish_game, make_study

pytestmark = pytest.mark.django_db
TIMINGS_MS: list[float] = []


def timed(method, *args, **kwargs):
    """Call the test client and keep the server's response time for the median."""
    t0 = time.perf_counter()
    response = method(*args, **kwargs)
    TIMINGS_MS.append((time.perf_counter() - t0) * 1000)
    return response


def url(p, name, *args):
    return reverse(f"participant:{name}", args=[p.token, *args])


def shown_order(html: str) -> list[str]:
    return re.findall(r'data-item="([^"]+)"', html)


def autosave(client, p, session, instrument, answers, **headers):
    body = {"session": session.pk, "instrument": instrument,
            "answers": [{"item": k, "value": v, "ms": 1200} for k, v in answers.items()]}
    return timed(client.post, url(p, "answer"), data=json.dumps(body), content_type="application/json", **headers)


def written():
    return (Answer.objects.count(), Response.objects.filter(status="submitted").count(),
            Session.objects.filter(status="completed").count())


@pytest.fixture
def staff(researcher, wizard, observer):
    clients = {}
    for role, user in (("researcher", researcher), ("wizard", wizard), ("observer", observer)):
        c = Client()
        c.force_login(user)
        clients[role] = c
    return clients


def mark_done(staff_client, p, index):
    return timed(staff_client.post, reverse("dashboard:session_game_done", args=[p.study.slug, p.code, index]))


def test_whole_journey_in_english(staff):
    study = make_study(slug="journey", sessions=2)
    p = enroll(study, ready=False)
    c = Client(enforce_csrf_checks=True)

    r = timed(c.get, url(p, "entry"))
    assert r.status_code == 200 and b"Welcome" in r.content
    r = timed(c.get, url(p, "consent"))
    assert r.status_code == 200 and b"I agree to take part" in r.content
    assert PageView.objects.count() == 0 and Participant.objects.get(pk=p.pk).consent_at is None
    csrf = c.cookies["csrftoken"].value
    r = timed(c.post, url(p, "consent"), {"decision": "agree", "csrfmiddlewaretoken": csrf})
    assert r.status_code == 302 and r["Location"] == url(p, "demographics")

    r = timed(c.get, url(p, "demographics"))
    assert r.status_code == 200 and b"About you" in r.content
    view = re.search(r'name="view" value="(\d+)"', r.content.decode()).group(1)
    r = timed(c.post, url(p, "demographics"), {"age": "7", "gender": "female", "robot_experience": "none",
                                               "csrfmiddlewaretoken": csrf, "view": view})
    assert r.status_code == 400 and Participant.objects.get(pk=p.pk).demographics_at is None
    r = timed(c.post, url(p, "demographics"), {"age": "34", "gender": "female", "robot_experience": "some",
                                               "csrfmiddlewaretoken": csrf, "view": view})
    assert r.status_code == 302 and r["Location"] == url(p, "session", 1)
    p.refresh_from_db()
    assert (p.age, p.gender, p.robot_experience) == (34, "female", "some")

    for index in (1, 2):
        r = timed(c.get, url(p, "session", index))
        assert r.status_code == 200 and f"Game {index}".encode() in r.content
        assert b"data-status-url" in r.content and b"session_wait.js" in r.content
        status = timed(c.get, url(p, "session_status", index)).json()
        assert status == {"status": "scheduled", "next": url(p, "session", index)}
        assert mark_done(staff["wizard"], p, index).status_code == 302
        status = timed(c.get, url(p, "session_status", index)).json()
        assert status["status"] == "questionnaire"
        assert status["next"] == url(p, "questionnaire", index, "bfi10")

        r = timed(c.get, status["next"])
        assert r.status_code == 200 and b"The robot is reserved." in r.content
        order = shown_order(r.content.decode())
        session = p.sessions.get(index=index)
        assert order == Response.objects.get(session=session, instrument="bfi10").order
        saved = autosave(c, p, session, "bfi10", bfi_values(), HTTP_X_CSRFTOKEN=csrf)
        assert saved.status_code == 200 and saved.json()["ok"]
        r = timed(c.post, status["next"], {"action": "submit", "csrfmiddlewaretoken": csrf})
        assert r.status_code == 302 and r["Location"] == url(p, "questionnaire", index, "open_impression")
        r = timed(c.get, r["Location"])
        assert b"Write your impression of interacting with the robot." in r.content
        r = timed(c.post, url(p, "questionnaire", index, "open_impression"),
                  {"item_open_impression": "It was polite.", "action": "submit", "csrfmiddlewaretoken": csrf})
        expected = url(p, "session", 2) if index == 1 else url(p, "thanks")
        assert r.status_code == 302 and r["Location"] == expected

    r = timed(c.get, url(p, "thanks"))
    assert r.status_code == 200 and b"Thank you!" in r.content
    p.refresh_from_db()
    assert p.status == Participant.Status.COMPLETED
    assert Response.objects.filter(session__participant=p, status="submitted").count() == 4
    # A finished link only ever shows the thank-you page, never a new run.
    for target in (url(p, "entry"), url(p, "consent"), url(p, "demographics"), url(p, "session", 1),
                   url(p, "questionnaire", 1, "bfi10")):
        r = timed(Client().get, target)
        assert r.status_code == 302 and r["Location"] == url(p, "thanks")
    assert PageView.objects.filter(participant=p, page="questionnaire:bfi10", ms__isnull=False).count() == 2


def test_csrf_is_required_for_autosave():
    study = make_study(slug="csrf")
    p = enroll(study)
    c = Client(enforce_csrf_checks=True)
    timed(c.get, url(p, "entry"), follow=True)
    r = autosave(c, p, p.sessions.get(index=1), "bfi10", {"bfi10_1": 3})
    assert r.status_code == 403 and Answer.objects.count() == 0


def test_reopening_the_link_returns_to_the_same_step():
    study = make_study(slug="resume", sessions=2)
    p = enroll(study, ready=False)
    assert timed(Client().get, url(p, "entry")).status_code == 200  # welcome, before consent
    Client().post(url(p, "consent"), {"decision": "agree"})
    assert timed(Client().get, url(p, "entry"))["Location"] == url(p, "demographics")
    Client().post(url(p, "demographics"), {"age": "40", "gender": "male", "robot_experience": "none"})
    assert timed(Client().get, url(p, "entry"))["Location"] == url(p, "session", 1)
    finish_game(p, 1)
    assert timed(Client().get, url(p, "entry"))["Location"] == url(p, "questionnaire", 1, "bfi10")
    # skipping ahead or back is redirected to where the participant is
    assert timed(Client().get, url(p, "session", 2))["Location"] == url(p, "questionnaire", 1, "bfi10")
    assert timed(Client().get, url(p, "questionnaire", 1, "open_impression"))["Location"] == \
        url(p, "questionnaire", 1, "bfi10")
    # demographics are asked once: a stale second tab cannot overwrite them
    Client().post(url(p, "demographics"), {"age": "41", "gender": "female", "robot_experience": "much"})
    assert Participant.objects.get(pk=p.pk).age == 40


def test_declining_ends_politely_and_is_recorded():
    study = make_study(slug="decline")
    p = enroll(study, ready=False)
    c = Client()
    r = timed(c.post, url(p, "consent"), {"decision": "decline"})
    assert r.status_code == 302 and r["Location"] == url(p, "declined")
    r = timed(c.get, r["Location"])
    assert r.status_code == 200 and b"You chose not to take part" in r.content
    p.refresh_from_db()
    assert p.status == Participant.Status.DECLINED and p.declined_at and p.consent_at is None
    assert AuditEntry.objects.filter(action="participant_decline", target=p.code).count() == 1
    assert PageView.objects.count() == 0 and p.age is None
    assert timed(Client().get, url(p, "entry"))["Location"] == url(p, "declined")
    Client().post(url(p, "consent"), {"decision": "agree"})
    assert Participant.objects.get(pk=p.pk).consent_at is None


def test_unknown_link_is_a_404():
    r = timed(Client().get, "/p/not-a-real-token/")
    assert r.status_code == 404 and b"not valid" in r.content


def test_shuffle_is_stable_across_reloads_and_browsers():
    study = make_study(slug="shuffle")
    p = enroll(study)
    target = url(p, "questionnaire", 1, "bfi10")
    orders = [shown_order(timed(Client().get, target).content.decode()) for _ in range(3)]
    assert orders[0] == orders[1] == orders[2]
    assert sorted(orders[0]) == sorted(bfi_values())
    assert orders[0] != list(bfi_values())
    assert Response.objects.count() == 1


def test_autosave_then_resume_in_a_new_browser_session():
    study = make_study(slug="autosave")
    p = enroll(study)
    session = p.sessions.get(index=1)
    first = Client()
    order = shown_order(timed(first.get, url(p, "questionnaire", 1, "bfi10")).content.decode())
    given = {order[0]: 1, order[3]: 4, order[7]: 5}
    for item, value in given.items():  # one click at a time, as the page sends them
        r = autosave(first, p, session, "bfi10", {item: value})
        assert r.json() == {"ok": True, "saved": [item]}
    del first  # the tab is closed
    again = Client()
    r = timed(again.get, url(p, "entry"), follow=True)
    html = r.content.decode()
    assert shown_order(html) == order
    for item, value in given.items():
        assert re.search(rf'name="item_{item}" value="{value}" required checked', html)
    assert html.count(" checked") == 3
    a = Answer.objects.get(item_id=order[3])
    assert a.position == 4 and a.ms_on_item == 1200


def test_plain_form_fallback_saves_drafts_and_lists_what_is_missing():
    study = make_study(slug="nojs")
    p = enroll(study)
    c = Client()
    target = url(p, "questionnaire", 1, "bfi10")
    order = shown_order(timed(c.get, target).content.decode())
    fields = {f"item_{i}": "3" for i in order[:5]}
    r = timed(c.post, target, {**fields, "action": "save"})
    assert r.status_code == 302 and Answer.objects.count() == 5
    values = bfi_values()
    fields = {f"item_{i}": str(values[i]) for i in order if i != order[6]}
    r = timed(c.post, target, {**fields, "action": "submit"})
    assert r.status_code == 400
    assert errors.INCOMPLETE.format(positions="7") in r.content.decode()
    assert Answer.objects.count() == 10 and Response.objects.get().status == "draft"
    r = timed(c.post, target, {f"item_{order[6]}": "2", "action": "submit"})
    assert r.status_code == 302 and Response.objects.get(instrument="bfi10").status == "submitted"


def test_double_submit_over_http_gives_one_response():
    study = make_study(slug="double")
    p = enroll(study)
    c = Client()
    target = url(p, "questionnaire", 1, "bfi10")
    timed(c.get, target)
    fields = {f"item_{k}": str(v) for k, v in bfi_values().items()} | {"action": "submit"}
    first = timed(c.post, target, fields)
    second = timed(c.post, target, fields | {"item_bfi10_1": "5"})
    assert first.status_code == second.status_code == 302
    assert first["Location"] == second["Location"] == url(p, "questionnaire", 1, "open_impression")
    assert Response.objects.filter(instrument="bfi10").count() == 1
    assert Answer.objects.get(item_id="bfi10_1").value == 3
    # a late autosave from a second tab is refused with a message, and changes nothing
    r = autosave(Client(), p, p.sessions.get(index=1), "bfi10", {"bfi10_1": 5})
    assert r.status_code == 400 and r.json()["error"] == str(errors.ALREADY_SUBMITTED)


@pytest.mark.parametrize(
    ("answers", "message"),
    [
        ({"bfi10_1": 7}, errors.VALUE_OUT_OF_RANGE.format(item="bfi10_1", low=1, high=5, value=7)),
        ({"bfi10_1": "0"}, errors.VALUE_OUT_OF_RANGE.format(item="bfi10_1", low=1, high=5, value="0")),
        ({"bfi10_1": 2.5}, errors.VALUE_OUT_OF_RANGE.format(item="bfi10_1", low=1, high=5, value=2.5)),
        ({"bfi10_2": 3, "bfi10_42": 3}, errors.UNKNOWN_ITEM.format(item="bfi10_42")),
    ],
)
def test_tampered_autosave_is_rejected_with_nothing_written(answers, message):
    study = make_study(slug="tamper")
    p = enroll(study)
    before = written()
    r = autosave(Client(), p, p.sessions.get(index=1), "bfi10", answers)
    assert r.status_code == 400 and r.json() == {"ok": False, "error": message}
    assert written() == before and Answer.objects.count() == 0


def test_other_tampering_over_http():
    study = make_study(slug="tamper2")
    alice, bob = enroll(study), enroll(study)
    c = Client()
    post = lambda body, **kw: timed(c.post, url(alice, "answer"), data=body,  # noqa: E731
                                    content_type="application/json", **kw)
    dup = {"session": alice.sessions.get(index=1).pk, "instrument": "bfi10",
           "answers": [{"item": "bfi10_2", "value": 3}, {"item": "bfi10_2", "value": 4}]}
    r = post(json.dumps(dup))
    assert r.status_code == 400 and r.json()["error"] == errors.DUPLICATE_ITEM.format(item="bfi10_2")
    foreign = {"session": bob.sessions.get(index=1).pk, "instrument": "bfi10", "item": "bfi10_1", "value": 3}
    r = post(json.dumps(foreign))
    assert r.status_code == 400 and r.json()["error"] == str(errors.WRONG_SESSION)
    r = post(json.dumps({**foreign, "session": 10**9}))
    assert r.status_code == 400 and r.json()["error"] == str(errors.WRONG_SESSION)
    r = post("{not json")
    assert r.status_code == 400 and not r.json()["ok"]
    r = post(json.dumps({**foreign, "session": alice.sessions.get(index=1).pk, "instrument": "godspeed"}))
    assert r.json()["error"] == errors.INSTRUMENT_NOT_ASKED.format(instrument="godspeed")
    # duplicated item in a plain form post
    target = url(alice, "questionnaire", 1, "bfi10")
    timed(c.get, target)
    r = timed(c.post, target, {"item_bfi10_3": ["2", "4"], "action": "submit"})
    assert r.status_code == 400 and escape(errors.DUPLICATE_ITEM.format(item="bfi10_3")) in r.content.decode()
    assert Answer.objects.count() == 0 and written() == (0, 0, 0)


def test_italian_pages():
    study = make_study(slug="ita", language="it")
    p = enroll(study, ready=False)
    c = Client()
    r = timed(c.get, url(p, "entry"))
    html = r.content.decode()
    assert '<html lang="it">' in html and "Benvenuto/a" in html and "Continua" in html
    assert "Accetto di partecipare" in timed(c.get, url(p, "consent")).content.decode()
    c.post(url(p, "consent"), {"decision": "agree"})
    assert "Su di te" in timed(c.get, url(p, "demographics")).content.decode()
    c.post(url(p, "demographics"), {"age": "22", "gender": "male", "robot_experience": "little"})
    assert "Partita 1" in timed(c.get, url(p, "session", 1)).content.decode()
    finish_game(p, 1)
    html = timed(c.get, url(p, "questionnaire", 1, "bfi10")).content.decode()
    assert "Il robot è riservato." in html and "Per niente d&#x27;accordo" in html
    assert "Rispondi 5 a questa domanda per dimostrare la tua attenzione." in html
    r = autosave(c, p, p.sessions.get(index=1), "bfi10", {"bfi10_1": 9})
    assert r.json()["error"].startswith("La risposta a 'bfi10_1' deve essere un numero intero da 1 a 5")
    r = timed(c.post, url(p, "questionnaire", 1, "bfi10"), {"item_bfi10_1": "3", "action": "submit"})
    assert "Rispondi a tutte le domande" in r.content.decode()


def test_english_pages():
    study = make_study(slug="eng", language="en")
    p = enroll(study)
    html = timed(Client().get, url(p, "questionnaire", 1, "bfi10")).content.decode()
    assert '<html lang="en">' in html and "Disagree strongly" in html and "Il robot" not in html


def test_phone_friendly_pages():
    study = make_study(slug="phone")
    p = enroll(study)
    html = timed(Client().get, url(p, "questionnaire", 1, "bfi10")).content.decode()
    assert 'name="viewport" content="width=device-width, initial-scale=1"' in html
    assert "questionnaire.css" in html and "questionnaire.js" in html


def test_dashboard_shows_answers_scores_flags_and_excludes(staff):
    study = make_study(slug="dash")
    p = enroll(study)
    c = Client()
    target = url(p, "questionnaire", 1, "bfi10")
    timed(c.get, target)
    fields = {f"item_{k}": str(v) for k, v in bfi_values(bfi10_attention=2, bfi10_6=5).items()}
    timed(c.post, target, fields | {"action": "submit"})
    detail = reverse("dashboard:participant_detail", args=[study.slug, p.code])
    html = timed(staff["observer"].get, detail).content.decode()
    assert "bfi10_attention" not in html and "researchers only" in html  # raw answers: researchers' data
    assert "Exclude" not in html and "Mark game done" not in html
    html = timed(staff["researcher"].get, detail).content.decode()
    assert "attention check failed" in html and "extraversion" in html and "bfi10_attention" in html
    response = Response.objects.get(instrument="bfi10")
    exclude = reverse("dashboard:response_exclude", args=[study.slug, p.code, response.pk])
    assert timed(staff["wizard"].post, exclude, {"reason": "x"}).status_code == 403
    assert timed(staff["researcher"].post, exclude, {"reason": ""}).status_code == 302
    assert not Response.objects.get(pk=response.pk).excluded
    timed(staff["researcher"].post, exclude, {"reason": "failed attention"})
    response.refresh_from_db()
    assert response.excluded and response.exclusion_reason == "failed attention"
    html = timed(staff["researcher"].get, detail).content.decode()
    assert "excluded: failed attention" in html and "Restore" in html
    restore = reverse("dashboard:response_restore", args=[study.slug, p.code, response.pk])
    assert timed(staff["observer"].post, restore, {"reason": "x"}).status_code == 403
    timed(staff["researcher"].post, restore, {"reason": "misread the flag"})
    assert not Response.objects.get(pk=response.pk).excluded
    assert "Count it again" not in timed(staff["researcher"].get, detail).content.decode()
    timed(staff["researcher"].post, exclude, {"reason": "failed attention"})
    assert timed(staff["observer"].post, reverse("dashboard:session_game_done",
                                                 args=[study.slug, p.code, 2])).status_code == 403
    listing = timed(staff["observer"].get, reverse("dashboard:participant_list", args=[study.slug]))
    assert detail in listing.content.decode()
    assert "1 submitted" in listing.content.decode() and "attention failed ×1" in listing.content.decode()


def test_mark_game_done_refuses_a_session_out_of_order(staff):
    study = make_study(slug="order", sessions=2)
    p = enroll(study, game_done=False)
    r = timed(staff["wizard"].post, reverse("dashboard:session_game_done", args=[study.slug, p.code, 2]),
              follow=True)
    assert b"cannot start before session 1" in r.content
    assert p.sessions.get(index=2).status == Session.Status.SCHEDULED


def test_godspeed_page_when_the_study_selects_it():
    study = make_study(slug="gods", language="it", instruments=("bfi10", "godspeed", "open_impression"))
    p = enroll(study)
    c = Client()
    target = url(p, "questionnaire", 1, "bfi10")
    timed(c.get, target)
    fields = {f"item_{k}": str(v) for k, v in bfi_values().items()}
    r = timed(c.post, target, fields | {"action": "submit"})
    assert r["Location"] == url(p, "questionnaire", 1, "godspeed")
    html = timed(c.get, r["Location"]).content.decode()
    assert "Questionario Godspeed" in html and "Pagina 2 di 3" in html
    assert '<span class="q-anchor">Finto</span>' in html and '<span class="q-anchor">Naturale</span>' in html
    assert shown_order(html)[:2] == ["godspeed_anth_1", "godspeed_anth_2"]


def test_zz_median_page_response_time():
    """Runs last in this module: the median of every participant/dashboard request timed above."""
    assert TIMINGS_MS, "the journey tests ran first and timed their requests"
    median = statistics.median(TIMINGS_MS)
    print(f"\nmedian page response time under the test client: {median:.1f} ms over {len(TIMINGS_MS)} requests")
    assert median < 500
