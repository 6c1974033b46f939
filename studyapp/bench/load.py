"""Many simulated participants at once against a running server, as browsers would behave.

Used by the load test and by ``bench`` (``page_p95_ms_50_users``). ``prepare`` and ``verify`` run
with Django configured on the server's database (``python -m studyapp.bench.load prepare N``); the load
itself is plain HTTP from outside, so it measures the real ASGI server, database and middleware.
"""

from __future__ import annotations

import asyncio
import json
import random
import re
import statistics
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import httpx

from cognition.percentile import percentile

LOAD_STUDY = "load-test"
ITEM_RE = re.compile(r'data-item="([^"]+)"')
SESSION_RE = re.compile(r'data-session="(\d+)"')
INSTRUMENT_RE = re.compile(r'data-instrument="([^"]+)"')
TEXT_ITEM_RE = re.compile(r'<textarea id="t-([^"]+)"')
CSRF_RE = re.compile(r'name="csrfmiddlewaretoken" value="([^"]+)"')
#: the stress pace (seconds to read and answer an item; seconds within which everyone opens their link)
STRESS_THINK_S = (0.5, 2.0)
STRESS_ARRIVE_S = 5.0
#: the trivial view (as the join bench's): ``/`` is a redirect that reads nothing, Django's own floor
TRIVIAL_URL = "/"


def consented_participants(study: Any, n: int, *, pilot: bool = False) -> list[Any]:
    """n new participants who consented and gave demographics: where a load test's browsers begin."""
    from studyapp.design import services
    from studyapp.journey import consent as participant_services

    people = []
    for _ in range(n):
        p = services.participant_enroll(study=study, pilot=pilot)
        participant_services.participant_consent(participant=p)
        participant_services.participant_demographics(participant=p, age=30, gender="prefer_not",
                                                      robot_experience="none")
        people.append(p)
    return people


def prepare(n: int) -> list[str]:
    """n participants of a fresh study, each at the questionnaire of session 1; returns their tokens."""
    import django

    django.setup()
    from studyapp.design import services
    from studyapp.journey.sessions import session_start
    from studyapp.live import lifecycle as live_services
    from studyapp.models import Study

    Study.objects.filter(slug=LOAD_STUDY).delete()
    study = services.study_create(name="Load test", slug=LOAD_STUDY, participants_per_condition=(n + 1) // 2,
                                  status=Study.Status.OPEN, seed=11)
    tokens = []
    for p in consented_participants(study, n):
        s = p.sessions.get(index=1)
        session_start(session=s)
        live_services.session_finish_game(session=s)
        tokens.append(p.token)
    return tokens


def verify() -> dict[str, Any]:
    """What the database holds for the load study: responses and answers per participant."""
    import django

    django.setup()
    from questionnaires.models import Answer, Response

    responses = Response.objects.filter(session__participant__study__slug=LOAD_STUDY)
    per_response = [r.answers.count() for r in responses.filter(status="submitted")]
    return {
        "submitted": responses.filter(status="submitted").count(),
        "drafts": responses.filter(status="draft").count(),
        "answers_per_response": sorted(set(per_response)),
        "answers": Answer.objects.filter(response__in=responses).count(),
        "duplicate_answers": Answer.objects.filter(response__in=responses).count()
        - len(set(Answer.objects.filter(response__in=responses).values_list("response_id", "item_id"))),
    }


@dataclass
class LoadResult:
    """Latencies (ms) of each kind of request, one bucket each, and what went wrong.

    ``page_ms`` is the questionnaire page's GET alone; ``submit_ms`` the submit POST alone (its
    redirect answer); ``entry_ms`` the secret link's redirect; ``other_ms`` pages after the last
    submit (thanks, the next session). ``combined_ms`` is the earlier single "page" figure, kept for
    comparison: link plus first page, and each submit plus the page it redirected to.
    """

    page_ms: list[float] = field(default_factory=list)
    answer_ms: list[float] = field(default_factory=list)
    trivial_ms: list[float] = field(default_factory=list)
    submit_ms: list[float] = field(default_factory=list)
    entry_ms: list[float] = field(default_factory=list)
    other_ms: list[float] = field(default_factory=list)
    combined_ms: list[float] = field(default_factory=list)
    errors: list[str] = field(default_factory=list)
    finished: int = 0

    @staticmethod
    def p95(values: list[float]) -> float:
        """95th percentile (0 when empty); kept because live_load's summary calls it, and it
        delegates so the load figures use the one definition in ``cognition.percentile``."""
        return percentile(values, 0.95)

    def summary(self) -> dict[str, float]:
        """The figures a researcher reads."""
        return {
            "page_p95_ms": round(self.p95(self.page_ms), 1),
            "page_median_ms": round(statistics.median(self.page_ms), 1) if self.page_ms else 0.0,
            "answer_p95_ms": round(self.p95(self.answer_ms), 1),
            "trivial_p95_ms": round(self.p95(self.trivial_ms), 1),
            "submit_p95_ms": round(self.p95(self.submit_ms), 1),
            "entry_p95_ms": round(self.p95(self.entry_ms), 1),
            "combined_page_p95_ms": round(self.p95(self.combined_ms), 1),
            "requests": float(sum(map(len, (self.page_ms, self.answer_ms, self.trivial_ms, self.submit_ms,
                                            self.entry_ms, self.other_ms)))),
            "errors": float(len(self.errors)),
            "finished": float(self.finished),
        }


async def _timed(result: LoadResult, bucket: list[float], coro: Any) -> httpx.Response:
    t0 = time.perf_counter()
    resp = await coro
    bucket.append((time.perf_counter() - t0) * 1000)
    return resp


async def follow(client: httpx.AsyncClient, result: LoadResult, redirect: httpx.Response) -> httpx.Response:
    """GET where a (not followed) redirect points, timed as a questionnaire page when it is one (and
    into ``combined_ms`` together with the redirect itself, the earlier figure's definition)."""
    if not redirect.is_redirect:
        return redirect
    t0 = time.perf_counter()
    resp = await client.get(redirect.headers["location"])
    ms = (time.perf_counter() - t0) * 1000
    (result.page_ms if INSTRUMENT_RE.search(resp.text) else result.other_ms).append(ms)
    result.combined_ms.append(ms + redirect.elapsed.total_seconds() * 1000)
    return resp


#: what a simulated participant answers: (instrument id, item id, the page's HTML) -> value
Chooser = Callable[[str, str, str], Any]


async def answer_pages(client: httpx.AsyncClient, token: str, resp: httpx.Response, result: LoadResult,
                       choose: Chooser, rng: random.Random, think_s: tuple[float, float], *,
                       item_ms: int = 1200) -> None:
    """From the page ``resp``: autosave every item as a participant clicks it, then submit, for each
    questionnaire until the session's pages end (bfi10, the open question, Godspeed if asked)."""
    who = token[:6]
    for _ in range(4):
        session_m, instrument_m = SESSION_RE.search(resp.text), INSTRUMENT_RE.search(resp.text)
        csrf_m = CSRF_RE.search(resp.text)
        if not session_m or not instrument_m or not csrf_m:
            break
        form: dict[str, str] = {"csrfmiddlewaretoken": csrf_m.group(1), "action": "submit"}
        for item in ITEM_RE.findall(resp.text):
            value = choose(instrument_m.group(1), item, resp.text)
            await asyncio.sleep(rng.uniform(*think_s))  # reading the item
            saved = await _timed(result, result.answer_ms, client.post(
                f"/p/{token}/answer/", headers={"X-CSRFToken": client.cookies.get("csrftoken", "")},
                json={"session": int(session_m.group(1)), "instrument": instrument_m.group(1),
                      "answers": [{"item": item, "value": value, "ms": item_ms}]}))
            if saved.status_code != 200:
                result.errors.append(f"{who} autosave {item}: {saved.status_code}")
            form[f"item_{item}"] = str(value)
        page_url = str(resp.url)
        submitted = await _timed(result, result.submit_ms, client.post(page_url, data=form, follow_redirects=False))
        resp = await follow(client, result, submitted)
        if resp.status_code != 200 or str(resp.url) == page_url:
            result.errors.append(f"{who} submit refused on {page_url}: {resp.status_code}")
            return
    result.finished += 1


async def ping_meanwhile(client: httpx.AsyncClient, result: LoadResult, rng: random.Random,
                         think_s: tuple[float, float], done: asyncio.Event) -> None:
    """The trivial view, asked by the same participant about once per item while they answer, so
    its latency is measured under exactly the load the pages see."""
    while not done.is_set():
        await asyncio.sleep(rng.uniform(*think_s))
        if done.is_set():
            return
        resp = await _timed(result, result.trivial_ms, client.get(TRIVIAL_URL, follow_redirects=False))
        if resp.status_code != 302:
            result.errors.append(f"ping: {resp.status_code}")


async def participant_flow(base_url: str, token: str, rng: random.Random, result: LoadResult,
                           think_s: tuple[float, float] = STRESS_THINK_S, *, ping: bool = False,
                           arrive_s: float = STRESS_ARRIVE_S) -> None:
    """Open the link, autosave each answer, submit each questionnaire, until the session's pages end;
    with ``ping`` the trivial view is asked meanwhile (its own random stream: the flow is unchanged)."""

    def choose(instrument: str, item: str, page: str) -> Any:
        if item.endswith("_attention"):
            return 5
        return "Fine, a robot." if item in TEXT_ITEM_RE.findall(page) else rng.randint(1, 5)

    ping_rng = random.Random(token)  # not drawn from rng: the participant's flow stays as without ping
    await asyncio.sleep(rng.uniform(0, arrive_s))  # participants open their links over ``arrive_s`` seconds
    async with httpx.AsyncClient(base_url=base_url, follow_redirects=True, timeout=60) as client:
        done = asyncio.Event()
        pinger = asyncio.create_task(ping_meanwhile(client, result, ping_rng, think_s, done)) if ping else None
        try:
            link = await _timed(result, result.entry_ms, client.get(f"/p/{token}/", follow_redirects=False))
            resp = await follow(client, result, link)
            await answer_pages(client, token, resp, result, choose, rng, think_s)
        finally:
            done.set()
            if pinger is not None:
                await pinger


async def run_users(base_url: str, tokens: list[str], *, seed: int = 0,
                    think_s: tuple[float, float] = STRESS_THINK_S, ping: bool = False,
                    arrive_s: float = STRESS_ARRIVE_S) -> LoadResult:
    """All participants at once (opening their links within ``arrive_s`` seconds), each reading an
    item for ``think_s`` seconds before answering (and asking the trivial view meanwhile with ``ping``)."""
    result = LoadResult()
    rng = random.Random(seed)
    await asyncio.gather(*(participant_flow(base_url, t, random.Random(rng.random()), result, think_s, ping=ping,
                                            arrive_s=arrive_s)
                           for t in tokens))
    return result


def script_main(prepare: Callable[[int], Any], verify: Callable[[], Any], argv: list[str]) -> None:
    """``python -m <load module> prepare N | verify``: the load tests' set-up and check, in the stack's
    own environment (its database), with the result as one JSON line."""
    command = argv[1] if len(argv) > 1 else ""
    if command == "prepare":
        print(json.dumps(prepare(int(argv[2]))))
    elif command == "verify":
        print(json.dumps(verify()))
    else:
        raise SystemExit(f"unknown command {command!r}: use prepare N or verify")


if __name__ == "__main__":
    script_main(prepare, verify, sys.argv)
