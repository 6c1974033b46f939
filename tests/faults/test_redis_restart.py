"""The embedded Redis restarted mid-game (``kill -9`` of the bundled redis-server, a new one on the
same socket): everything Redis held is gone — broker messages, the Channels groups, the live state
of the turn, the participant's presence — and the game must recover from what the database holds.

What survives, asserted: the worker and daphne reconnect by themselves (no process restarted but
Redis), the participant's page reconnects and replays from its last seq, the open human turn is
answered, the game goes on to its end, every stored ``seq`` is 1..n with no gap or duplicate, and
the page holds exactly its projection of the stored record. The stack's periodic checks and a new
game works afterwards: the worker that held the game through the restart is still alive (kombu
used to stop it, see ``studyapp/infra/broker_compat.py``).
"""

from __future__ import annotations

import asyncio

import pytest

from tests.faults.conftest import child, kill, play_reconnecting, visible_seqs
from tests.integration.test_live_session import enroll, play, stored

pytestmark = pytest.mark.integration


def _restart_redis(live) -> None:
    """``kill -9`` the bundled Redis and start a fresh, empty one on the same unix socket."""
    kill(live, "redis")
    live.stack.start_redis()


def test_redis_restarted_mid_game_the_game_recovers(faulty):
    who = enroll(faulty, "faults-redis")
    others = {n: p.pid for n, p in faulty.stack.procs if n != "redis"}
    old_redis = child(faulty, "redis").pid
    seen = asyncio.run(play_reconnecting(faulty, who["token"], fault_at_turn=2,
                                         fault=lambda: _restart_redis(faulty)))
    assert child(faulty, "redis").pid != old_redis
    assert {n: p.pid for n, p in faulty.stack.procs if n != "redis"} == others  # nothing else restarted
    assert all(p.poll() is None for _, p in faulty.stack.procs)
    data = stored(faulty, who["session"])
    assert seen["events"][-1]["payload"]["status"] == "questionnaire", data["events"][-3:]
    assert data["status"] == "questionnaire" and data["attempt"] == 1
    seqs = [s for s, *_ in data["events"]]
    assert seqs == list(range(1, len(seqs) + 1)), seqs  # no gap, no duplicate
    assert [e["seq"] for e in seen["events"]] == visible_seqs(data)  # the page holds its projection, whole
    assert [k for _, _, k, _ in data["events"]].count("end") == 1
    assert [k for _, _, k, _ in data["events"]].count("start") == 1


def test_after_the_restart_a_new_game_runs_through_the_new_redis(faulty):
    who = enroll(faulty, "faults-redis-after")
    seen = asyncio.run(play(faulty, who["token"]))
    assert seen["events"][-1]["payload"]["status"] == "questionnaire", seen["events"][-1]
    assert stored(faulty, who["session"])["status"] == "questionnaire"
    assert all(p.poll() is None for _, p in faulty.stack.procs)  # the workers outlived the old game's ack
