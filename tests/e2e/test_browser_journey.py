"""End to end in a real browser: the experimenter sets up, a participant plays and answers, the
experimenter finds the data. Screenshots of every step go to test-artifacts/e2e/."""

from __future__ import annotations

import re

import pytest
from playwright.sync_api import TimeoutError as PlaywrightTimeoutError

pytestmark = pytest.mark.integration

USER, PASSWORD = "e2e-researcher", "e2e-pass-123456"
STEP_MS = 60_000
GAME_MS = 420_000


@pytest.fixture(scope="module")
def experimenter(live_stack):
    live_stack.manage("shell", "-c", (
        "from django.contrib.auth.models import User, Group;"
        f"u=User.objects.create_user('{USER}', password='{PASSWORD}');"
        "u.groups.add(Group.objects.get(name='researcher'))"
    ))
    return USER


def _login(page, base_url):
    page.goto(base_url + "/dashboard/")
    page.fill("#id_username", USER)
    page.fill("#id_password", PASSWORD)
    page.click("button[type=submit]")
    page.wait_for_url(re.compile(r"/dashboard/$"))


def test_experimenter_then_participant_then_data(live_stack, experimenter, browser, shots):
    base = live_stack.base_url
    exp = browser.new_context().new_page()
    exp.set_default_timeout(STEP_MS)
    _login(exp, base)
    shots(exp, "experimenter-studies")
    exp.click("text=New study")
    exp.fill("#id_name", "Browser study")
    exp.fill("#id_slug", "browser-study")
    exp.uncheck("input[name=conditions][value=not_speaking]")
    exp.fill("#id_sessions_per_participant", "1")
    exp.fill("#id_participants_per_condition", "2")
    shots(exp, "experimenter-create-study")
    exp.click("text=Create study and schedule")
    exp.wait_for_url(re.compile(r"/dashboard/studies/browser-study/$"))
    exp.click("button[value=open]")
    exp.click("text=Enroll participant")
    link = exp.input_value("#participant-link")
    assert "/p/" in link
    shots(exp, "experimenter-enrolled")
    exp.click("text=Live monitor")
    exp.wait_for_url(re.compile(r"/dashboard/monitor/$"))
    shots(exp, "experimenter-monitor")

    participant = browser.new_context(locale="en-US").new_page()
    participant.set_default_timeout(STEP_MS)
    participant.goto(link)
    shots(participant, "participant-welcome")
    participant.click("text=Continue")
    participant.click("text=I agree to take part")
    participant.fill("#id_age", "29")
    participant.select_option("#id_gender", "female")
    participant.select_option("#id_robot_experience", "little")
    shots(participant, "participant-demographics")
    participant.click("button:has-text('Continue')")
    participant.wait_for_url(re.compile(r"/session/1/$"))
    shots(participant, "participant-session")
    _play_until_questionnaire(participant, shots)

    items = participant.locator("fieldset.q-item")
    n = items.count()
    assert n == 11
    half = [items.nth(i).get_attribute("data-item") for i in range(0, n, 2)]
    for item_id in half:
        value = "5" if item_id.endswith("attention") else "3"
        participant.check(f"fieldset[data-item='{item_id}'] input[value='{value}']")
    participant.wait_for_timeout(1500)  # autosave round trips
    shots(participant, "participant-questionnaire-half")
    participant.reload()
    for item_id in half:
        value = "5" if item_id.endswith("attention") else "3"
        assert participant.is_checked(f"fieldset[data-item='{item_id}'] input[value='{value}']"), item_id
    shots(participant, "participant-questionnaire-after-reload")
    for i in range(n):
        item_id = items.nth(i).get_attribute("data-item")
        if item_id not in half:
            participant.check(f"fieldset[data-item='{item_id}'] input[value='{5 if 'attention' in item_id else 4}']")
    participant.click("#q-submit")
    participant.wait_for_selector("textarea")
    participant.fill("textarea", "It was <b>friendly</b> and quick.")
    participant.click("#q-submit")
    participant.wait_for_url(re.compile(r"/thanks/$"))
    shots(participant, "participant-thanks")
    participant.goto(link)
    assert participant.url.endswith("/thanks/")

    exp.goto(base + "/dashboard/studies/browser-study/participants/")
    assert "Completed" in exp.content()
    shots(exp, "experimenter-participants")
    exp.click("text=P001")
    page = exp.content()
    assert "&lt;b&gt;friendly&lt;/b&gt;" in page and "<b>friendly</b>" not in page
    shots(exp, "experimenter-participant-detail")

    exp.goto(base + "/dashboard/studies/browser-study/data/")
    exp.click("text=Start export")
    exp.wait_for_selector("#job-live [data-job-files] a:has-text('export.zip')", timeout=GAME_MS)
    with exp.expect_download() as download:
        exp.click("#job-live [data-job-files] a:has-text('export.zip')")
    assert download.value.suggested_filename.endswith(".zip")
    shots(exp, "experimenter-export")
    exp.click("text=Start report")
    exp.wait_for_selector("#job-live a:has-text('Open report.html')", timeout=GAME_MS)
    exp.frame_locator("#job-live [data-job-view]").get_by_text("Table 2").first.wait_for()  # shown inline too
    assert exp.locator("#job-list tr[data-job-row]").count() == 2  # export and report joined the list
    with exp.context.expect_page() as report_page:
        exp.click("#job-live a:has-text('Open report.html')")
    report = report_page.value
    report.wait_for_load_state()
    assert "Table 2" in report.content() or "table2" in report.content().lower()
    shots(report, "experimenter-report")

    exp.bring_to_front()  # a one-bot pilot from the dashboard: real session in the worker, then its summary
    exp.fill("input[name=participants]", "1")
    exp.click("button:has-text('Run pilot')")
    summary = exp.wait_for_selector("#job-live [data-job-summary]:has-text('simulated participant')", timeout=GAME_MS)
    assert "1 simulated participant, 1 session (1 valid board)" in summary.inner_text()
    assert "fine-tuned Personality Generator" in summary.inner_text()
    exp.frame_locator("#job-live [data-job-view]").get_by_text("Table 2").first.wait_for()  # the pilot's report
    shots(exp, "experimenter-pilot")


def _play_until_questionnaire(page, shots) -> None:
    """Click a free cell whenever the page offers one, until the questionnaire page opens."""
    start = page.locator("#live-start")
    deadline_ms = GAME_MS
    waited = 0
    clicked = 0
    while "/q/" not in page.url and waited < deadline_ms:
        if start.count() and start.is_visible():
            try:  # the page may hide it meanwhile (the game's status arrived): then there is nothing to click
                start.click(timeout=2000)
            except PlaywrightTimeoutError:
                pass
        cells = page.locator('#live-board [role=gridcell][aria-disabled="false"]')
        if cells.count():
            cells.first.click()
            clicked += 1
            if clicked == 1:
                shots(page, "participant-first-move")
        page.wait_for_timeout(500)
        waited += 500
    assert "/q/" in page.url, f"the game did not reach the questionnaire (clicked {clicked} cells)"
