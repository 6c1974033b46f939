"""A simulated participant that plays a live session through the participant websocket.

The pilot (``studyapp.pilot.game``) plugs the bot straight into the Dispatcher; this one walks the
path a person's browser walks instead — ``/ws/p/<token>/session/``: ``sync`` then ``start``, wait
for a ``turn`` event of the human, think (``SimulatedParticipant.think_time`` scaled down for load
tests), send ``move``, take ``ack`` or a ``move_refused`` notice (it misclicks an occupied cell on
purpose now and then, and its colour-rule errors are accepted and corrected by the robot), tell the
robot its emotion and attention (``bot_state``, pilot participants only) when a robot action
changed them, and after a dropped connection reconnect and ``sync`` from the last seq it holds.
The participant websocket is blinded (``live.projection``): it carries no ``action`` or
``sentence`` events, so through it the bot perceives turns, the board and speech only, and its
mood and impression stay where they started (the in-process pilot still perceives the robot's
motions); a test double may still feed those kinds.

So a load test exercises daphne, the consumer, Redis, the Celery worker and the database exactly
as browsers do. Latency of a live event = receive wall time − the envelope's ``sent`` (wall time
at which the worker published it, after commit); replayed events carry no ``sent`` and are not
timed. The move→ack round trip is timed separately. ``answer_over_http`` then fills the
questionnaire pages with what this bot perceived.
"""

from __future__ import annotations

import asyncio
import json
import random
import time
from dataclasses import dataclass, field
from typing import Any

import httpx
import websockets
from websockets.exceptions import ConnectionClosed

from cognition.embodiment import BoardObservation
from cognition.game import parse_board
from studyapp.bench.load import LoadResult
from studyapp.pilot.bot import SimulatedParticipant

END_STATUSES = ("questionnaire", "completed", "aborted", "interrupted")
ERR_TIMEOUT = "{who}: the session did not end within {timeout:.0f} s (last seq {seq})"
ERR_SERVER = "{who}: the server sent an error: {message}"
ERR_NO_HELLO = "{who}: the websocket did not say hello (got {got!r})"
ERR_RECONNECTS = "{who}: gave up after {n} reconnects"
ERR_GAP = "{who}: events missing after the end: seq {missing}"


@dataclass(frozen=True)
class WsBotConfig:
    """How one websocket bot behaves; defaults suit a load test (fast, but every path taken)."""

    think_scale: float = 0.05          # × SimulatedParticipant.think_time(): a person's pace would take hours
    misclick_rate: float = 0.1         # click an occupied cell first (the server must refuse it)
    drop_after_turn: int | None = None  # close the socket at this human turn, reconnect, replay
    timeout_s: float = 600.0
    max_reconnects: int = 5
    send_bot_state: bool = True


@dataclass
class BotRun:
    """What one bot saw and measured: enough to check nothing was lost or duplicated."""

    token: str
    events: dict[int, dict[str, Any]] = field(default_factory=dict)  # seq → envelope, first copy kept
    event_latency_ms: list[float] = field(default_factory=list)
    ack_ms: list[float] = field(default_factory=list)
    moves_accepted: list[int] = field(default_factory=list)
    refused: int = 0
    wire_duplicates: int = 0           # the same seq twice (replay overlapping live): dropped, as a browser does
    out_of_order: int = 0
    reconnects: int = 0
    bot_states: int = 0
    final_status: str = ""
    errors: list[str] = field(default_factory=list)
    wall_s: float = 0.0

    @property
    def last_seq(self) -> int:
        """The highest seq held with no gap below it (what a reconnect asks to continue from)."""
        seq = 0
        while seq + 1 in self.events:
            seq += 1
        return seq


class _Dropped(Exception):  # noqa: N818 - control flow: the bot closed the socket on purpose
    """Raised to reconnect after a deliberate drop."""


class WsBot:
    """One participant's browser, driven by a SimulatedParticipant."""

    def __init__(self, base_ws: str, token: str, bot: SimulatedParticipant, *, origin: str,
                 config: WsBotConfig | None = None, rng: random.Random | None = None) -> None:
        self.url = f"{base_ws}/ws/p/{token}/session/"
        self.origin = origin
        self.bot = bot
        self.config = config or WsBotConfig()
        self.rng = rng or random.Random(token)
        self.run = BotRun(token=token)
        self.who = token[:6]
        self._turns = 0
        self._dropped = False
        self._pending: dict[int, float] = {}   # cell → send time, awaiting ack/refusal
        self._board: tuple[str | None, ...] | None = None
        self._tried: set[int] = set()
        self._moved = False                     # this human turn's move was acknowledged
        self._thinking: asyncio.Task[None] | None = None
        self._attempt = 0
        self._done = False

    async def play(self) -> BotRun:
        """Play until the session leaves the running states; reconnect on drops (bounded)."""
        t0 = time.perf_counter()
        deadline = time.monotonic() + self.config.timeout_s
        start = True
        try:
            while not self._done:
                try:
                    await self._connection(start=start, deadline=deadline)
                except (_Dropped, ConnectionClosed, OSError) as exc:
                    if self._done:
                        break
                    self.run.reconnects += 1
                    if self.run.reconnects > self.config.max_reconnects:
                        self.run.errors.append(ERR_RECONNECTS.format(who=self.who, n=self.run.reconnects - 1))
                        break
                    if not isinstance(exc, _Dropped):
                        await asyncio.sleep(min(2.0, 0.2 * self.run.reconnects))
                start = False
                if time.monotonic() >= deadline:
                    self.run.errors.append(ERR_TIMEOUT.format(who=self.who, timeout=self.config.timeout_s,
                                                              seq=self.run.last_seq))
                    break
        except TimeoutError:
            self.run.errors.append(ERR_TIMEOUT.format(who=self.who, timeout=self.config.timeout_s,
                                                      seq=self.run.last_seq))
        self.run.wall_s = time.perf_counter() - t0
        return self.run

    async def _connection(self, *, start: bool, deadline: float) -> None:
        try:
            await self._connected(start=start, deadline=deadline)
        finally:
            if self._thinking is not None and not self._thinking.done():
                self._thinking.cancel()  # its socket is gone; the reconnect clicks again if needed

    async def _connected(self, *, start: bool, deadline: float) -> None:
        async with websockets.connect(self.url, additional_headers={"Origin": self.origin},
                                      open_timeout=60, ping_interval=20, ping_timeout=60) as ws:
            hello = json.loads(await asyncio.wait_for(ws.recv(), timeout=60))
            if hello.get("type") != "hello":
                self.run.errors.append(ERR_NO_HELLO.format(who=self.who, got=hello))
                self._done = True
                return
            self._pending.clear()  # an ack lost with the old socket: the replay tells what was stored
            await ws.send(json.dumps({"type": "sync", "last_seq": self.run.last_seq}))
            if start:
                await ws.send(json.dumps({"type": "start"}))
            while not self._done:
                remaining = deadline - time.monotonic()
                if remaining <= 0:
                    raise TimeoutError
                msg = json.loads(await asyncio.wait_for(ws.recv(), timeout=remaining))
                await self._handle(ws, msg)
            # the end: fill any gap left by an out-of-order delivery before leaving
            if self.run.last_seq < max(self.run.events, default=0):
                await ws.send(json.dumps({"type": "sync", "last_seq": self.run.last_seq}))
                while True:
                    msg = json.loads(await asyncio.wait_for(ws.recv(), timeout=30))
                    if msg.get("type") == "event":
                        self._take_event(msg)
                    elif msg.get("type") == "synced":
                        break

    async def _handle(self, ws: Any, msg: dict[str, Any]) -> None:
        kind = msg.get("type")
        if kind == "event":
            fresh = self._take_event(msg)
            if fresh:
                await self._react(ws, msg)
        elif kind == "ack" and msg.get("what") == "move":
            sent = self._pending.pop(msg.get("cell"), None)  # type: ignore[arg-type]
            if sent is not None:
                self.run.ack_ms.append((time.perf_counter() - sent) * 1000)
                self.run.moves_accepted.append(int(msg["cell"]))
                self._moved = True
        elif kind == "notice" and msg.get("kind") == "move_refused":
            self.run.refused += 1
            cell = msg.get("cell")
            if self._pending.pop(cell, None) is None and self.run.moves_accepted \
                    and self.run.moves_accepted[-1] == cell:
                self.run.moves_accepted.pop()  # pre-check passed, the worker's own check refused it
                self._moved = False
            if self._board is not None and not self._pending:
                await self._move(ws, self._board)  # choose again, as a person does after the message
        elif kind == "synced" and self._board is not None and not self._pending and not self._moved \
                and (self._thinking is None or self._thinking.done()):
            await self._move(ws, self._board)  # reconnected during our turn: the page shows the board again
        elif kind == "error":
            self.run.errors.append(ERR_SERVER.format(who=self.who, message=msg.get("message")))

    def _take_event(self, msg: dict[str, Any]) -> bool:
        """Keep the first copy of each seq; time live events. True when it is new."""
        seq = int(msg["seq"])
        if seq in self.run.events:
            self.run.wire_duplicates += 1
            return False
        if self.run.events and seq < max(self.run.events):
            self.run.out_of_order += 1
        self.run.events[seq] = msg
        if "sent" in msg:
            self.run.event_latency_ms.append(max(0.0, (time.time() - float(msg["sent"])) * 1000))
        return True

    async def _react(self, ws: Any, msg: dict[str, Any]) -> None:
        kind, payload = msg["kind"], msg["payload"]
        if kind == "start":
            self._attempt = int(msg["attempt"])
        if self._attempt and int(msg["attempt"]) < self._attempt:
            return  # history of an earlier attempt
        if kind == "status" and payload.get("status") in END_STATUSES:
            self.run.final_status = str(payload["status"])
            self._done = True
            return
        if kind == "turn" and payload.get("turn") == "human":
            self._turns += 1
            self._board = parse_board(str(payload["board"]))
            self._tried = set()
            self._moved = False
            if self.config.drop_after_turn == self._turns and not self._dropped:
                self._dropped = True
                await ws.close()
                raise _Dropped
            # think in a task, so events arriving meanwhile are read (and timed) on arrival
            self._thinking = asyncio.create_task(self._move(ws, self._board, think=True))
        elif kind == "turn" or kind == "human_move":
            self._board = None
        elif kind in ("action", "sentence"):
            changed = self.bot.on_event({"kind": kind, "t": msg.get("t", 0.0), **payload})
            if changed and self.config.send_bot_state:
                state = self.bot.current()
                await ws.send(json.dumps({"type": "bot_state", "emotion": state.emotion,
                                          "attention": state.attention}))
                self.run.bot_states += 1

    async def _move(self, ws: Any, board: tuple[str | None, ...], *, think: bool = False) -> None:
        """Think, then click: sometimes an occupied cell on purpose, else the bot's choice."""
        if think:
            t = self.bot.think_time()
            self.bot.think_times.append(t)
            await asyncio.sleep(t * self.config.think_scale)
        free = [c for c, colour in enumerate(board) if colour is None and c not in self._tried]
        taken = [c for c, colour in enumerate(board) if colour is not None and c not in self._tried]
        if taken and think and self.rng.random() < self.config.misclick_rate:
            cell = self.rng.choice(taken)
        elif not free:
            return  # nothing left to try: the worker's next turn event brings a fresh board
        else:
            cell = self.bot.choose_cell(BoardObservation(cells=board))  # type: ignore[arg-type]
            if cell in self._tried:
                cell = self.rng.choice(free)
            self.bot.mood.attention = "attentive"  # playing brings attention back (as in the pilot)
        self._tried.add(cell)
        self._pending[cell] = time.perf_counter()
        try:
            await ws.send(json.dumps({"type": "move", "cell": cell}))
        except ConnectionClosed:
            pass  # the reconnect's replay and ``synced`` decide whether to click again


async def answer_over_http(base_url: str, token: str, bot: SimulatedParticipant, result: LoadResult, *,
                           think_s: tuple[float, float] = (0.05, 0.3), language: str = "en") -> None:
    """After the game, answer the session's questionnaires through the participant pages, as
    ``studyapp.bench.load.participant_flow`` does, but with the bot's own answers: what it perceived in
    this session (``answer_instrument``, ``open_impression``), never the assigned personality."""
    from questionnaires.instruments import get_instrument
    from studyapp.bench.load import _timed, answer_pages
    from studyapp.pilot.participant_model import answer_instrument, open_impression

    assert bot.impression is not None and bot.style is not None
    scores = bot.rating_targets()
    style = bot.style
    answers: dict[str, dict[str, int]] = {}  # per instrument, drawn once when its page opens

    def choose(instrument: str, item: str, page: str) -> Any:
        if instrument not in answers:
            answers[instrument] = answer_instrument(get_instrument(instrument), scores, style, bot.rng)
        value = answers[instrument].get(item)
        return value if value is not None else open_impression(scores, language, bot.rng)

    async with httpx.AsyncClient(base_url=base_url, follow_redirects=True, timeout=60) as client:
        resp = await _timed(result, result.page_ms, client.get(f"/p/{token}/"))
        await answer_pages(client, token, resp, result, choose, bot.rng, think_s, item_ms=1500)
