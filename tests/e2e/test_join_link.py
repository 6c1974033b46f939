"""A remote arrival in a real browser: the public link's device check opens consent, then the secret link.

Headless Chromium with fake media devices: WebGL, the window size, the test sound ("did you hear
it?") and the camera permission are checked by the page itself. Screenshots go to test-artifacts/e2e/.
"""

from __future__ import annotations

import re

import pytest

from tests.e2e.axe import AxeLog
from tests.e2e.conftest import ARTIFACTS

pytestmark = pytest.mark.integration

STEP_MS = 60_000


@pytest.fixture(scope="module")
def join_study(live_stack):
    return live_stack.py("""
from studyapp.design import services
from studyapp.journey.public_link import study_join_link_set
from studyapp.models import Study
s = services.study_create(name="Remote study", slug="remote-e2e", seed=9, status=Study.Status.OPEN,
                          sessions_per_participant=1, participants_per_condition=2, webcam=True)
Study.objects.filter(pk=s.pk).update(panel="prolific")
s = study_join_link_set(study=s, enabled=True, actor="e2e")
out = {"code": s.join_code}
""")


def test_device_check_then_consent_on_the_public_link(live_stack, join_study, browser, shots):
    url = f"{live_stack.base_url}/join/{join_study['code']}/?PROLIFIC_PID=e2e-pid-1&STUDY_ID=s&SESSION_ID=x"
    context = browser.new_context(locale="en-US", viewport={"width": 1280, "height": 800},
                                  permissions=["camera"])
    page = context.new_page()
    page.set_default_timeout(STEP_MS)
    page.goto(url)
    agree = page.locator("[data-consent] button[value=agree]")
    assert agree.is_disabled()
    assert page.locator('[data-check="webgl"]').get_attribute("data-state") == "ok"
    assert page.locator('[data-check="screen"]').get_attribute("data-state") == "ok"
    page.click("[data-play-sound]")
    page.click("[data-heard] button[value=yes]")
    page.click("[data-ask-camera]")
    page.wait_for_selector('[data-device-check][data-outcome="passed"]')
    shots(page, "join-device-check-passed")
    assert agree.is_enabled()
    agree.click()
    page.wait_for_url(re.compile(r"/p/[A-Za-z0-9_\\-]+/about-you/$"))
    shots(page, "join-consented-own-link")
    again = context.new_page()  # the same browser on the public link: back to the same participant
    again.goto(url)
    assert again.url == page.url
    context.close()


def test_a_small_window_fails_the_check_and_offers_the_screen_out_ending(live_stack, join_study, browser, shots):
    url = f"{live_stack.base_url}/join/{join_study['code']}/?PROLIFIC_PID=e2e-pid-2"
    page = browser.new_context(locale="en-US", viewport={"width": 600, "height": 400}).new_page()
    page.set_default_timeout(STEP_MS)
    page.goto(url)
    assert page.locator('[data-check="screen"]').get_attribute("data-state") == "failed"
    assert page.locator('[data-check="screen"] [data-why]').is_visible()
    page.click("[data-play-sound]")
    page.click("[data-heard] button[value=no]")
    page.click("[data-skip-camera]")  # refusing the camera is allowed: the screen and the sound fail here
    assert page.locator('[data-check="webcam"]').get_attribute("data-state") == "declined"
    page.wait_for_selector('[data-device-check][data-outcome="failed"]')
    assert page.locator("[data-consent] button[value=agree]").is_disabled()
    axe = AxeLog(ARTIFACTS / "axe-join-failed-check.json")
    axe.check(page, "device-check-failed")  # the reasons shown, a small window
    shots(page, "join-device-check-failed")
    page.click("[data-screen-out] a")
    page.wait_for_selector('[data-ending="screened_out"]')
    axe.check(page, "screened-out")
    shots(page, "join-screened-out")
