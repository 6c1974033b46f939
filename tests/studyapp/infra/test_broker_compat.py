"""The guard that keeps a worker alive when its Redis broker restarts (``infra.broker_compat``),
against a real bundled redis-server and kombu's real Redis transport: a channel holding an
unacknowledged message whose transport was detached (what the worker's consumer does to a broken
connection before closing it again) is closed without the AttributeError that stopped the worker."""

from __future__ import annotations

import subprocess
import time
from collections.abc import Iterator
from pathlib import Path

import pytest
from kombu import Connection, Exchange, Queue
from kombu.transport.redis import QoS

from studyapp.infra import broker_compat
from studyapp.infra.stack import redis_server_binary


@pytest.fixture
def broker(tmp_path) -> Iterator[Path]:
    sock = tmp_path / "broker.sock"
    proc = subprocess.Popen([str(redis_server_binary()), "--port", "0", "--unixsocket", str(sock), "--save", "",
                             "--appendonly", "no"], stdout=subprocess.DEVNULL)
    deadline = time.monotonic() + 15
    while not sock.exists() and time.monotonic() < deadline:
        time.sleep(0.05)
    yield sock
    proc.kill()
    proc.wait()


def _unacked_channel(sock: Path) -> tuple[Connection, object]:
    """A connection whose default channel holds one delivered, unacknowledged message."""
    conn = Connection(f"redis+socket://{sock}")
    queue = Queue("live", Exchange("live"), "live")
    with conn.Producer() as producer:
        producer.publish({"session": 1}, exchange=queue.exchange, routing_key="live", declare=[queue])
    got: list[object] = []
    conn.Consumer(queue, callbacks=[lambda body, message: got.append(message)], accept=["json"]).consume()
    conn.drain_events(timeout=5)
    assert len(got) == 1
    return conn, conn.default_channel


def test_without_the_guard_kombu_crashes_on_a_detached_transport(broker):
    """The bug the guard is for, in kombu's own code (if a kombu upgrade fixes it, the guard can go)."""
    broker_compat.apply()
    conn, channel = _unacked_channel(broker)
    conn._do_close_transport()
    channel._disconnect_pools()  # as Channel.close() does before it restores
    with pytest.raises(AttributeError, match="hostname"):
        QoS.restore_unacked._personalab_original(channel.qos)
    channel.qos._delivered.clear()  # nothing left for kombu's finaliser to restore at exit


def test_a_detached_transport_skips_the_restore_instead_of_crashing(broker, caplog):
    broker_compat.apply()
    broker_compat.apply()  # idempotent: one guard
    assert not hasattr(QoS.restore_unacked._personalab_original, "_personalab_original")
    conn, channel = _unacked_channel(broker)
    conn._do_close_transport()  # what Connection.collect() leaves behind
    with caplog.at_level("WARNING"):
        channel.close()  # restores unacked messages first: the step that raised before
    assert "restore_unacked of 1 unacknowledged message(s)" in caplog.text
    assert not channel.qos._delivered


def test_acknowledging_through_a_detached_transport_is_skipped(broker, caplog):
    """A game that ends after the reconnect acknowledges its message on the old channel."""
    broker_compat.apply()
    conn, channel = _unacked_channel(broker)
    tag = next(iter(channel.qos._delivered))
    conn._do_close_transport()
    channel._disconnect_pools()
    with pytest.raises(AttributeError):
        QoS.ack._personalab_original(channel.qos, tag)  # kombu's own ack: the worker's crash
    with caplog.at_level("WARNING"):
        channel.qos.ack(tag)
    assert "ack of 1 unacknowledged message(s) skipped" in caplog.text
    channel.qos._delivered.clear()


def test_with_the_transport_attached_kombu_restores_as_always(broker):
    broker_compat.apply()
    conn, channel = _unacked_channel(broker)
    channel.close()  # put back on the queue by kombu's own code
    with Connection(f"redis+socket://{broker}") as again:
        message = again.SimpleQueue("live").get(timeout=5)
        assert message.payload == {"session": 1}
        message.ack()
    conn.release()
