"""``bench`` part ``join``: 50 public-link arrivals at the same moment, through consent, via daphne.

Each arrival is what a person's browser does on ``/join/<code>/``: GET the welcome page (device
check, consent form), then POST the consent with the device check passed; the slot is taken
there. ``join_p95_ms_50_arrivals`` is the p95 of that whole arrival (GET + POST). In the same run,
at the same moment, every arrival also asks a trivial view (``/``, a redirect that reads nothing)
so ``join_trivial_p95_ms`` says how much of the figure is the server itself under that load.
The stack is private (``pages.private_stack``): the researcher's database is never touched.
"""

from __future__ import annotations

import asyncio
import re
import sys
import time
from dataclasses import dataclass, field

import httpx

from cognition.percentile import percentile
from studyapp.bench.load import CSRF_RE, script_main

ARRIVALS = 50
JOIN_STUDY = "join-bench"
TOKEN_RE = re.compile(r"^/p/([^/]+)/$")


def prepare(n: int) -> str:
    """A fresh open study with its public link on and room for n arrivals; returns the join code."""
    import django

    django.setup()
    from studyapp.design import services
    from studyapp.journey.public_link import study_join_link_set
    from studyapp.models import Study

    Study.objects.filter(slug=JOIN_STUDY).delete()
    study = services.study_create(name="Join bench", slug=JOIN_STUDY, participants_per_condition=(n + 1) // 2,
                                  status=Study.Status.OPEN, seed=13)
    return study_join_link_set(study=study, enabled=True, actor="bench:join").join_code


def verify() -> dict[str, int]:
    """Participants of the bench study and the distinct schedule rows they hold (must be equal)."""
    import django

    django.setup()
    from studyapp.models import Participant

    people = Participant.objects.filter(study__slug=JOIN_STUDY)
    return {"participants": people.count(), "rows": people.values("schedule_row").distinct().count()}


@dataclass
class JoinResult:
    """Per-arrival latency (ms), the trivial view's latencies, the participant tokens, the failures."""

    arrival_ms: list[float] = field(default_factory=list)
    trivial_ms: list[float] = field(default_factory=list)
    tokens: list[str] = field(default_factory=list)
    errors: list[str] = field(default_factory=list)


async def _arrive(client: httpx.AsyncClient, code: str, result: JoinResult) -> None:
    t0 = time.perf_counter()
    page = await client.get(f"/join/{code}/")
    csrf = CSRF_RE.search(page.text)
    if page.status_code != 200 or not csrf:
        result.errors.append(f"welcome page: {page.status_code}")
        return
    consent = await client.post(f"/join/{code}/", data={"csrfmiddlewaretoken": csrf.group(1), "decision": "agree",
                                                      "device_check": "passed"})
    result.arrival_ms.append((time.perf_counter() - t0) * 1000)
    token = TOKEN_RE.match(consent.headers.get("location", ""))
    if consent.status_code != 302 or not token:
        result.errors.append(f"consent: {consent.status_code} {consent.headers.get('location', '')}")
        return
    result.tokens.append(token.group(1))


async def _trivial(client: httpx.AsyncClient, result: JoinResult) -> None:
    t0 = time.perf_counter()
    resp = await client.get("/")
    result.trivial_ms.append((time.perf_counter() - t0) * 1000)
    if resp.status_code != 302:
        result.errors.append(f"trivial view: {resp.status_code}")


async def run_arrivals(base_url: str, code: str, n: int) -> JoinResult:
    """n browsers (own cookies each) arriving at once, each with one trivial request beside it."""
    result = JoinResult()
    clients = [httpx.AsyncClient(base_url=base_url, follow_redirects=False, timeout=120) for _ in range(2 * n)]
    try:
        await asyncio.gather(*(_arrive(clients[i], code, result) for i in range(n)),
                             *(_trivial(clients[n + i], result) for i in range(n)))
    finally:
        await asyncio.gather(*(c.aclose() for c in clients))
    if len(set(result.tokens)) != len(result.tokens):
        result.errors.append("two arrivals were given the same participant")
    return result


def run_bench(quick: bool = False) -> dict[str, float]:
    """Start a private stack, let the arrivals in at once, report both p95s."""
    from studyapp.bench.pages import private_stack

    n = 10 if quick else ARRIVALS
    with private_stack("studyapp.bench.join", "prepare", str(n)) as (base, code, module):
        result = asyncio.run(run_arrivals(base, str(code), n))
        stored = module("studyapp.bench.join", "verify")
    if stored != {"participants": len(result.tokens), "rows": len(result.tokens)}:
        result.errors.append(f"stored {stored} for {len(result.tokens)} arrivals")
    return {"join_p95_ms_50_arrivals": round(percentile(result.arrival_ms, 0.95), 1),
            "join_trivial_p95_ms": round(percentile(result.trivial_ms, 0.95), 1),
            "join_arrivals": float(len(result.tokens)), "join_errors": float(len(result.errors))}


if __name__ == "__main__":
    script_main(prepare, verify, sys.argv)
