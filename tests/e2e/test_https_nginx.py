"""A remote participant over HTTPS only: nginx (docs/deploy/nginx.conf, a self-signed certificate)
in front of the real stack in online mode, from the panel's public link to the panel's completion URL.

The stack is daphne + a Celery worker + the bundled Redis (tests/stacks.py) with
PERSONALAB_PUBLIC_URL=https://127.0.0.1:<nginx port>; the browser only ever talks to nginx. The
panel's completion page is a tiny HTTP server on loopback that records the code it is given. Every
participant page is checked with axe-core (WCAG 2.1 AA) on the way; screenshots go to
test-artifacts/e2e/3x-https-*.png.
"""

from __future__ import annotations

import http.server
import re
import ssl
import threading
import urllib.error
import urllib.request
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any
from urllib.parse import parse_qs, urlsplit

import pytest

from tests.e2e.axe import AxeLog
from tests.e2e.conftest import ARTIFACTS, Shots
from tests.e2e.nginx_proxy import Proxy, nginx
from tests.stacks import LiveStack, free_port, private_stack

pytestmark = pytest.mark.integration

STEP_MS = 60_000
GAME_MS = 600_000
CODE = "PL-E2E-7Q2K"
PID = "5f0c0ffee0e2e0000000abcd"


@dataclass
class Panel:
    """The panel's completion URL on loopback: what it was asked for."""

    port: int
    seen: list[str] = field(default_factory=list)

    @property
    def url(self) -> str:
        return f"http://127.0.0.1:{self.port}/submissions/complete"


@pytest.fixture(scope="module")
def panel() -> Iterator[Panel]:
    found = Panel(port=free_port())

    class Handler(http.server.BaseHTTPRequestHandler):
        def do_GET(self) -> None:  # noqa: N802 - the stdlib's name
            found.seen.append(self.path)
            body = b"<!doctype html><title>Panel</title><p>Submission recorded.</p>"
            self.send_response(200)
            self.send_header("Content-Type", "text/html")
            self.send_header("Content-Length", str(len(body)))
            self.end_headers()
            self.wfile.write(body)

        def log_message(self, *args: Any) -> None:
            pass

    server = http.server.ThreadingHTTPServer(("127.0.0.1", found.port), Handler)
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    yield found
    server.shutdown()
    server.server_close()


@pytest.fixture(scope="module")
def online(tmp_path_factory, panel) -> Iterator[tuple[LiveStack, Proxy]]:
    """The stack in online mode behind nginx, with a Prolific study whose public link is on."""
    https_port, http_port = free_port(), free_port()
    var = tmp_path_factory.mktemp("httpsvar")
    env = {"PERSONALAB_PUBLIC_URL": f"https://127.0.0.1:{https_port}", "PERSONALAB_VIEWER": "1"}
    with private_stack(var, env=env, train_generator=True) as live, \
            nginx(tmp_path_factory.mktemp("nginx"), https_port=https_port, http_port=http_port,
                  upstream_port=live.port) as proxy:
        yield live, proxy


@pytest.fixture(scope="module")
def study(online, panel) -> dict[str, Any]:
    live, _proxy = online
    return live.py(f"""
from studyapp.design import services
from studyapp.journey.public_link import study_join_link_set
from studyapp.models import Study
s = services.study_create(name="Remote HTTPS study", slug="remote-https", seed=11, status=Study.Status.OPEN,
                          sessions_per_participant=1, participants_per_condition=2)
Study.objects.filter(pk=s.pk).update(panel="prolific", panel_endings={{
    "completed": {{"code": "{CODE}", "url": "{panel.url}"}}}})
s = study_join_link_set(study=Study.objects.get(pk=s.pk), enabled=True, actor="e2e")
other = services.participant_enroll(study=s)
out = {{"code": s.join_code, "token": other.token}}
""")


def _get(url: str) -> tuple[int, dict[str, str]]:
    """One request to nginx without following redirects (the certificate is self-signed)."""
    class NoRedirect(urllib.request.HTTPRedirectHandler):
        def redirect_request(self, *args: Any) -> None:
            return None

    ctx = ssl.create_default_context()
    ctx.check_hostname, ctx.verify_mode = False, ssl.CERT_NONE
    opener = urllib.request.build_opener(NoRedirect, urllib.request.HTTPSHandler(context=ctx))
    try:
        with opener.open(url, timeout=30) as r:
            return r.status, dict(r.headers)
    except urllib.error.HTTPError as e:
        return e.code, dict(e.headers)


def test_the_documented_proxy_terminates_tls_and_keeps_the_dashboard_to_the_lab(online):
    live, proxy = online
    status, headers = _get(f"http://127.0.0.1:{proxy.http_port}/join/x/")
    assert status == 301 and headers["Location"].startswith("https://")
    status, headers = _get(proxy.base_url + "/dashboard/")
    assert status == 403  # loopback is not in the lab's ranges of the documented file
    status, headers = _get(proxy.base_url + "/join/not-a-code/")
    assert status == 404  # through nginx to Django: the inactive-link page
    assert "max-age=" in headers.get("Strict-Transport-Security", "")  # Django saw https (X-Forwarded-Proto)
    status, headers = _get(f"{live.base_url}/join/not-a-code/")
    assert status == 301 and headers["Location"].startswith("https://")  # plain HTTP to daphne is sent to TLS


class Journey:
    """The participant's browser: every request and websocket it opens, screenshots, axe on each page."""

    def __init__(self, browser: Any, proxy: Proxy) -> None:
        self.context = browser.new_context(ignore_https_errors=True, locale="en-US",
                                           viewport={"width": 1280, "height": 900})
        self.requests: list[str] = []
        self.sockets: list[str] = []
        self.context.on("request", lambda r: self.requests.append(r.url))
        self.page = self.context.new_page()
        self.page.on("websocket", lambda ws: self.sockets.append(ws.url))
        self.page.set_default_timeout(STEP_MS)
        self.shots = Shots()
        self.shots.n = 29
        self.axe = AxeLog(ARTIFACTS / "axe-https-journey.json")
        self.proxy = proxy

    def step(self, name: str, *, axe: bool = True) -> Path:
        if axe:
            self.axe.check(self.page, name)
        return self.shots(self.page, f"https-{name}")


def _device_check_and_consent(j: Journey) -> None:
    page = j.page
    page.wait_for_selector('[data-check="webgl"][data-state="ok"]')
    j.step("join")
    if page.locator("[data-play-sound]").count():
        page.click("[data-play-sound]")
        page.click("[data-heard] button[value=yes]")
    page.wait_for_selector('[data-device-check][data-outcome="passed"]')
    j.step("device-check")
    page.click("[data-consent] button[value=agree]")
    page.wait_for_url(re.compile(r"/p/[A-Za-z0-9_\-]+/about-you/$"))
    page.click("#p-withdraw")  # the confirmation page only; going back withdraws nothing
    j.step("withdraw")
    page.go_back()
    page.fill("#id_age", "31")
    page.select_option("#id_gender", "male")
    page.select_option("#id_robot_experience", "little")
    j.step("demographics")
    page.click("button:has-text('Continue')")
    page.wait_for_url(re.compile(r"/session/1/$"))


def _keyboard_move(j: Journey) -> None:
    """Tab into the board, arrow to a free cell, Enter: the block is placed."""
    page = j.page
    page.wait_for_selector('#live-board [role=gridcell][aria-disabled="false"]', timeout=GAME_MS)
    j.step("game-your-turn")
    page.evaluate("document.activeElement && document.activeElement.blur()")
    for _ in range(80):
        page.keyboard.press("Tab")
        if page.evaluate("document.activeElement.getAttribute('role') === 'gridcell'"):
            break
    assert page.evaluate("document.activeElement.getAttribute('role')") == "gridcell", "Tab never reached the board"
    # to the top-left cell, then through every cell in a snake until one is free
    for key in ("ArrowUp", "ArrowUp", "Home", "ArrowRight", "ArrowRight", "ArrowDown", "ArrowLeft", "ArrowLeft",
                "ArrowDown", "ArrowRight", "ArrowRight"):
        if key not in ("ArrowUp", "Home") and _focused_free(page):
            break
        page.keyboard.press(key)
    assert _focused_free(page), "no free cell reached with the arrow keys"
    cell = page.evaluate("document.activeElement.dataset.cell")
    page.keyboard.press("Enter")
    placed = page.locator(f'#live-board [data-cell="{cell}"]')
    page.locator(f'#live-board [data-cell="{cell}"].blue').wait_for()
    assert placed.get_attribute("aria-label").endswith("your blue block")
    j.step("game-keyboard-move", axe=False)


def _focused_free(page: Any) -> bool:
    return page.evaluate("document.activeElement.getAttribute('aria-disabled')") == "false"


def _play_until_questionnaire(j: Journey) -> None:
    page = j.page
    waited = 0
    while "/q/" not in page.url and waited < GAME_MS:
        cells = page.locator('#live-board [role=gridcell][aria-disabled="false"]')
        if cells.count():
            cells.first.click()
        page.wait_for_timeout(500)
        waited += 500
    assert "/q/" in page.url, "the game did not reach the questionnaire"


def _questionnaire(j: Journey) -> None:
    page = j.page
    first = True
    while "/q/" in page.url:
        page.wait_for_selector("#q-submit")
        j.step("questionnaire" if first else "questionnaire-open-question")
        first = False
        items = page.locator("fieldset.q-item:has(input[type=radio])")
        for i in range(items.count()):
            item_id = items.nth(i).get_attribute("data-item")
            page.check(f"fieldset[data-item='{item_id}'] input[value='{5 if 'attention' in item_id else 4}']")
        if page.locator("textarea").count():
            page.fill("textarea", "Friendly, and the 3D view was clear.")
        url = page.url
        page.click("#q-submit")
        page.wait_for_function("u => location.href !== u", arg=url)


def test_a_prolific_participant_over_https_from_link_to_completion(online, study, panel, browser):
    live, proxy = online
    j = Journey(browser, proxy)
    j.page.goto(f"{proxy.base_url}/join/{study['code']}/?PROLIFIC_PID={PID}&STUDY_ID=st-1&SESSION_ID=se-1")
    _device_check_and_consent(j)
    j.page.wait_for_selector("#live-start:not([hidden])")
    j.step("game-start")
    j.page.click("#live-start")
    j.page.wait_for_selector("#live-viewer[src]", timeout=GAME_MS)  # the 3D view answered through nginx
    _keyboard_move(j)
    _play_until_questionnaire(j)
    _questionnaire(j)
    j.page.wait_for_url(re.compile(r"/thanks/$"))
    assert j.page.locator("[data-ending-code]").inner_text() == CODE
    j.step("thanks")
    j.page.wait_for_url(panel.url + "*", timeout=STEP_MS)
    j.shots(j.page, "https-panel-complete")

    completions = [p for p in panel.seen if urlsplit(p).path == urlsplit(panel.url).path]
    assert [parse_qs(urlsplit(p).query).get("cc") for p in completions] == [[CODE]], panel.seen
    assert set(panel.seen) - set(completions) <= {"/favicon.ico"}  # the browser's own, nothing else
    # blob: URLs the viewer makes carry their page's origin (blob:https://…): local, but checked too
    outside = [u for u in j.requests if not u.removeprefix("blob:").startswith(proxy.base_url + "/")
               and not u.startswith("data:")]
    assert outside == [f"{panel.url}?cc={CODE}"], outside  # https only, but for the panel's own page
    wss = f"wss://127.0.0.1:{proxy.https_port}/"
    assert any("/ws/p/" in u for u in j.sockets) and all(u.startswith(wss) for u in j.sockets), j.sockets
    upgraded = [line for line in proxy.access_log() if " 101 " in line]
    assert any(line.startswith("GET /ws/p/") for line in upgraded), upgraded  # the game's socket via nginx
    assert any(re.match(r"GET /p/[^/]+/viewer", line) for line in upgraded), upgraded  # and the 3D view's
    live.py(f"""
from studyapp.models import Participant
p = Participant.objects.get(panel_id="{PID}")
assert p.status == "completed", p.status
assert p.panel_extra == {{"STUDY_ID": "st-1", "SESSION_ID": "se-1"}}, p.panel_extra
out = True
""")
    j.context.close()


def test_the_other_participant_pages_pass_axe_over_https(online, study, browser):
    """The secret link's welcome and consent, declining, the endings, withdrawing, an inactive link."""
    _live, proxy = online
    context = browser.new_context(ignore_https_errors=True, locale="en-US")
    page = context.new_page()
    page.set_default_timeout(STEP_MS)
    axe = AxeLog(ARTIFACTS / "axe-https-other-pages.json")
    shots = Shots()
    shots.n = 49
    base, token = proxy.base_url, study["token"]
    pages = [("welcome", f"/p/{token}/"), ("screened-out", f"/join/{study['code']}/end/screened_out/"),
             ("full", f"/join/{study['code']}/end/full/"), ("inactive-link", "/join/not-a-code/"),
             ("unknown-link", "/p/not-a-token/")]
    for name, path in pages:
        page.goto(base + path)
        axe.check(page, name)
        shots(page, f"https-{name}")
    page.goto(f"{base}/p/{token}/")
    page.click("text=Continue")
    axe.check(page, "consent")
    page.click("text=I do not agree")
    page.wait_for_load_state()
    axe.check(page, "declined")
    shots(page, "https-declined")
    context.close()
