"""The experimenter's live monitor: running sessions at a glance, and one session's mind at work.

Pages only render what the selectors read; everything live (event log, comfort plot, board,
plan, controls) arrives over the monitor websockets and is drawn by static/js/monitor.js.
Observers see the monitor; only researchers and wizards get the controls (the consumer checks
again, so a hand-made message from an observer is refused too). The 3D view comes through the
experimenters' own viewer route (``live.viewer_proxy``), so no page here carries a participant's
token.
"""

from __future__ import annotations

from django.http import Http404, HttpRequest, HttpResponse
from django.shortcuts import render

from studyapp import roles
from studyapp.data.behaviour import session_behaviour_table
from studyapp.live import admission
from studyapp.live import selectors as live_selectors
from studyapp.live.inputs import ATTENTIONS, EMOTIONS


@roles.role_required(roles.can_watch)
def monitor_index(request: HttpRequest) -> HttpResponse:
    """Running, paused and interrupted sessions, the waiting room, and the ones that just ended."""
    return render(request, "studyapp/monitor.html", {
        "live": live_selectors.live_sessions(), "recent": live_selectors.recent_sessions(),
        "waiting": admission.waiting_room(), "capacity": admission.live_capacity(),
        "busy": live_selectors.busy_slots(),
    })


@roles.role_required(roles.can_watch)
def monitor_session(request: HttpRequest, session_id: int) -> HttpResponse:
    """One session: event log, comfort vs threshold, board, plan, perception and controls."""
    session = live_selectors.session_for_monitor(session_id=session_id)
    if session is None:
        raise Http404
    return render(request, "studyapp/monitor_session.html", {
        "session": session, "can_act": roles.can_run(request.user), "emotions": EMOTIONS,
        "attentions": ATTENTIONS,
        "behaviour": session_behaviour_table(session=session),
    })
