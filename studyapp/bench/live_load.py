"""Many simulated participants playing live sessions at once against a running stack.

The live-session half of "under load": ``prepare`` (Django, on the server's database) enrolls N
pilot participants at the session step; ``run_bots`` (plain websockets from outside) lets N
``WsBot``s play at once through daphne, the consumer, Redis and the Celery workers, then
optionally answer the questionnaire over HTTP with what each bot perceived (``answer_over_http``,
the same pages and autosaves as ``studyapp.bench.load.participant_flow``); ``verify``
(Django again) reads back what was stored. ``check`` compares the two sides: every session over,
events 1..n with no gap or duplicate, the browser saw exactly its projection of the stored events, and each move the
server acknowledged is stored once as a ``human_move``.

Pilot participants, because ``bot_state`` (the bot's emotion and attention) is accepted only from
them, and the runner plays their sessions headless and not wall-paced — the real PyBullet arm at
CPU speed, so N sessions fit in minutes.
"""

from __future__ import annotations

import asyncio
import random
import statistics
import sys
import time
from dataclasses import dataclass, field
from typing import Any

from studyapp.bench.load import LoadResult
from studyapp.bench.ws_bot import BotRun, WsBot, WsBotConfig, answer_over_http
from studyapp.pilot.bot import BotProfile, SimulatedParticipant

LIVE_LOAD_STUDY = "live-load-test"
DONE_STATUSES = ("questionnaire", "completed")
ERR_STATUS = "{who}: session ended {status!r}, not questionnaire/completed"
ERR_SEQ = "{who}: stored seqs are not 1..{n} (gaps or duplicates)"
ERR_SEEN = "{who}: the browser saw {seen} events, the database holds {stored}"
ERR_MOVES = "{who}: acknowledged moves {acked} but stored human moves {stored}"
ERR_TURNS = "{who}: {turns} human turns but {moves} stored human moves"
ERR_ANSWERS = "{who}: {submitted} questionnaires submitted, {drafts} drafts left, {dup} duplicate answers"


def prepare(n: int) -> list[dict[str, Any]]:
    """n pilot participants of a fresh one-session study, consented, at their game; tokens and session ids."""
    import django

    django.setup()
    from studyapp.bench.load import consented_participants
    from studyapp.design import services
    from studyapp.models import Study

    Study.objects.filter(slug=LIVE_LOAD_STUDY).delete()
    study = services.study_create(name="Live load test", slug=LIVE_LOAD_STUDY, sessions_per_participant=1,
                                  participants_per_condition=(n + 1) // 2, status=Study.Status.OPEN, seed=13)
    # No pause while a bot waits for a busy worker; reminders still fire on slow turns.
    Study.objects.filter(pk=study.pk).update(human_turn_reminder_s=30, human_turn_timeout_s=3600)
    return [{"token": p.token, "session": p.sessions.get(index=1).pk}
            for p in consented_participants(study, n, pilot=True)]


def verify() -> dict[str, dict[str, Any]]:
    """What the database holds per participant token: status, seqs, human moves and turns."""
    import django

    django.setup()
    from questionnaires.models import Answer, Response
    from studyapp.live.projection import participant_event
    from studyapp.models import Session, SessionEvent

    out: dict[str, dict[str, Any]] = {}
    for s in Session.objects.filter(participant__study__slug=LIVE_LOAD_STUDY).select_related("participant"):
        rows = list(SessionEvent.objects.filter(session=s).order_by("seq").values_list("seq", "kind", "payload"))
        answers = list(Answer.objects.filter(response__session=s).values_list("response_id", "item_id"))
        out[s.participant.token] = {
            "responses_submitted": Response.objects.filter(session=s, status="submitted").count(),
            "response_drafts": Response.objects.filter(session=s, status="draft").count(),
            "duplicate_answers": len(answers) - len(set(answers)),
            "status": s.status,
            "seqs": [seq for seq, _, _ in rows],
            "visible_seqs": [seq for seq, k, p in rows if participant_event({"seq": seq, "kind": k, "payload": p})],
            "human_moves": [p["cell"] for _, k, p in rows if k == "human_move"],
            "human_turns": sum(1 for _, k, p in rows if k == "turn" and p.get("turn") == "human"),
            "end_valid": [p["valid"] for _, k, p in rows if k == "end"],
            "kinds": sorted({k for _, k, _ in rows}),
            "generator": [p.get("generator") for _, k, p in rows if k == "start"],
        }
    return out


@dataclass
class LiveLoadResult:
    """Every bot's run, the questionnaire half's timings, and the wall time of the whole load."""

    runs: list[BotRun] = field(default_factory=list)
    questionnaire: LoadResult = field(default_factory=LoadResult)
    wall_s: float = 0.0
    errors: list[str] = field(default_factory=list)

    def summary(self, stored: dict[str, dict[str, Any]] | None = None) -> dict[str, float]:
        """The figures a researcher reads (``event_latency_p95_ms`` is the bench key); with the
        stored side (``verify``) also how many sessions the database holds as completed."""
        latency = [x for r in self.runs for x in r.event_latency_ms]
        acks = [x for r in self.runs for x in r.ack_ms]
        p95 = LoadResult.p95
        completed = sum(1 for db in (stored or {}).values() if db["status"] == "completed")
        return {
            "participants": float(len(self.runs)),
            "sessions_completed": float(completed) if stored is not None else -1.0,
            "sessions_over": float(sum(1 for r in self.runs if r.final_status in DONE_STATUSES)),
            "event_latency_p95_ms": round(p95(latency), 1),
            "event_latency_median_ms": round(statistics.median(latency), 1) if latency else 0.0,
            "move_ack_p95_ms": round(p95(acks), 1),
            "events": float(sum(len(r.events) for r in self.runs)),
            "moves": float(sum(len(r.moves_accepted) for r in self.runs)),
            "refused": float(sum(r.refused for r in self.runs)),
            "bot_states": float(sum(r.bot_states for r in self.runs)),
            "reconnects": float(sum(r.reconnects for r in self.runs)),
            "wire_duplicates_dropped": float(sum(r.wire_duplicates for r in self.runs)),
            "page_p95_ms": round(p95(self.questionnaire.page_ms), 1),
            "questionnaires_finished": float(self.questionnaire.finished),
            "wall_s": round(self.wall_s, 1),
            "errors": float(len(self.errors) + sum(len(r.errors) for r in self.runs)
                            + len(self.questionnaire.errors)),
        }

    def all_errors(self) -> list[str]:
        """Every problem the bots and the questionnaire flow met."""
        return [*self.errors, *(e for r in self.runs for e in r.errors), *self.questionnaire.errors]


async def _one(base_url: str, token: str, index: int, seed: int, config: WsBotConfig, drop_every: int,
               questionnaire: bool, think_s: tuple[float, float], result: LiveLoadResult) -> BotRun:
    rng = random.Random(f"{seed}:{index}")
    await asyncio.sleep(rng.uniform(0, 2.0))  # participants press start over a couple of seconds
    bot = SimulatedParticipant(random.Random(rng.random()), profile=BotProfile())
    drop = 1 + index % 3 if drop_every and index % drop_every == 0 else None
    cfg = WsBotConfig(**{**config.__dict__, "drop_after_turn": drop})
    ws = WsBot(base_url.replace("http://", "ws://", 1), token, bot, origin=base_url, config=cfg,
               rng=random.Random(rng.random()))
    run = await ws.play()
    if questionnaire and run.final_status in DONE_STATUSES and not run.errors:
        await answer_over_http(base_url, token, bot, result.questionnaire, think_s=think_s)
    return run


async def run_bots(base_url: str, tokens: list[str], *, seed: int = 0, config: WsBotConfig | None = None,
                   drop_every: int = 4, questionnaire: bool = True,
                   think_s: tuple[float, float] = (0.05, 0.3)) -> LiveLoadResult:
    """All bots at once; every ``drop_every``-th one drops its connection once mid-game."""
    result = LiveLoadResult()
    t0 = time.perf_counter()
    config = config or WsBotConfig()
    runs = await asyncio.gather(*(_one(base_url, t, i, seed, config, drop_every, questionnaire, think_s, result)
                                  for i, t in enumerate(tokens)), return_exceptions=True)
    for token, run in zip(tokens, runs, strict=True):
        if isinstance(run, BaseException):
            result.errors.append(f"{token[:6]}: {type(run).__name__}: {run}")
            result.runs.append(BotRun(token=token))
        else:
            result.runs.append(run)
    result.wall_s = time.perf_counter() - t0
    return result


def check(result: LiveLoadResult, stored: dict[str, dict[str, Any]], *, questionnaire: bool) -> list[str]:
    """Compare what each browser saw with what the database holds; empty when nothing was lost."""
    problems: list[str] = []
    for run in result.runs:
        who, db = run.token[:6], stored.get(run.token)
        if db is None:
            problems.append(f"{who}: no session stored")
            continue
        wanted = ("completed",) if questionnaire else DONE_STATUSES
        if db["status"] not in wanted:
            problems.append(ERR_STATUS.format(who=who, status=db["status"]))
        seqs = db["seqs"]
        if seqs != list(range(1, len(seqs) + 1)):
            problems.append(ERR_SEQ.format(who=who, n=len(seqs)))
        visible = db["visible_seqs"]  # the participant's projection of the stored events
        game = [s for s in visible if s <= max(run.events, default=0)]
        if sorted(run.events) != game or len(game) < len(visible) - 2:  # the questionnaire adds ≤ 1 status event
            problems.append(ERR_SEEN.format(who=who, seen=len(run.events), stored=len(visible)))
        if run.moves_accepted != db["human_moves"]:
            problems.append(ERR_MOVES.format(who=who, acked=run.moves_accepted, stored=db["human_moves"]))
        if db["human_turns"] != len(db["human_moves"]):
            problems.append(ERR_TURNS.format(who=who, turns=db["human_turns"], moves=len(db["human_moves"])))
        if questionnaire and (db["responses_submitted"] < 2 or db["response_drafts"] or db["duplicate_answers"]):
            problems.append(ERR_ANSWERS.format(who=who, submitted=db["responses_submitted"],
                                               drafts=db["response_drafts"], dup=db["duplicate_answers"]))
    return problems


if __name__ == "__main__":
    from studyapp.bench.load import script_main

    script_main(prepare, verify, sys.argv)
