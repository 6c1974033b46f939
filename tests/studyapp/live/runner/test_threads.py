"""Webcam frames: consented frames cross Redis in memory only and reach the camera perception;
the heartbeat keeps the 3D view advertised."""

from __future__ import annotations

import threading
import time

import pytest

from studyapp.live import inputs as live_inputs
from studyapp.live import state as live_state
from studyapp.live.runner.threads import FrameFeeder, Heartbeat
from studyapp.models import Session


def _jpeg() -> bytes:
    import cv2
    from skimage import data

    ok, buf = cv2.imencode(".jpg", cv2.cvtColor(data.astronaut(), cv2.COLOR_RGB2BGR))
    assert ok
    return buf.tobytes()


def test_frames_feed_the_camera_and_leave_no_copy(redis):
    from cognition.perception.user import CameraPerception

    camera = CameraPerception()
    feeder = FrameFeeder(42, camera)
    feeder.start()
    try:
        live_state.push_frame(42, _jpeg())
        deadline = time.monotonic() + 60
        while feeder.frames == 0 and time.monotonic() < deadline:
            time.sleep(0.05)
        assert feeder.frames == 1
        state = camera.current()
        assert state.source == "camera" and state.attention == "attentive"
        assert redis.exists(live_state.key(42, "frames")) == 0  # consumed: nothing kept
    finally:
        feeder.stopped.set()
        feeder.join(timeout=3)


@pytest.mark.django_db
def test_frames_only_when_the_study_uses_the_webcam(redis, participant):
    session = participant.sessions.get()
    Session.objects.filter(pk=session.pk).update(status=Session.Status.RUNNING)
    session.refresh_from_db()
    assert not live_inputs.frame_submit(session=session, study_webcam=False, data=b"x")
    assert redis.exists(live_state.key(session.pk, "frames")) == 0
    assert live_inputs.frame_submit(session=session, study_webcam=True, data=b"x")
    assert redis.ttl(live_state.key(session.pk, "frames")) <= live_state.FRAME_TTL_S


def test_a_beat_advertises_the_3d_view_again_after_redis_lost_it(redis):
    """A restarted Redis starts empty: the next beat puts the session's viewer address back."""
    beat = Heartbeat(41, "w-test", 3600, threading.Event(), viewer=("127.0.0.1", 8123))
    live_state.set_viewer(41, "127.0.0.1", 8123)
    redis.flushall()
    assert live_state.viewer(41) is None
    beat._advertise()
    assert live_state.viewer(41) == ("127.0.0.1", 8123)
    Heartbeat(42, "w-test", 3600, threading.Event())._advertise()  # no 3D view: nothing to advertise
    assert live_state.viewer(42) is None
