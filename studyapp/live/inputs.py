"""What a running session receives from outside the worker: clicks, webcam frames, overrides.

Pre-checks for instant feedback; the worker checks again against the robot's perception, which
stays the source of truth. Nothing is stored here: moves, frames and controls go to Redis.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from django.utils.translation import gettext_noop

from studyapp.audit.services import actor_label, audit_record
from studyapp.errors import StudyError
from studyapp.live import state as live_state
from studyapp.live.lifecycle import NOT_ACTIVE, PAUSED_BY_TIMEOUT, RUNNING_STATUSES
from studyapp.models import Session

EMOTIONS = ("neutral", "happy", "sad", "surprise", "disgust", "fear", "anger")
ATTENTIONS = ("attentive", "distracted")

MOVE_NOT_RUNNING = gettext_noop("The game is not running right now.")
MOVE_PAUSED = gettext_noop("The robot is paused; please wait for the experimenter.")
MOVE_NOT_YOUR_TURN = gettext_noop("Please wait: it is the robot's turn.")
MOVE_BAD_CELL = gettext_noop("Please click one of the nine cells of the board.")
MOVE_CELL_TAKEN = gettext_noop("That cell already holds a block; please choose a free one.")
BAD_WIZARD_STATE = "Unknown emotion or attention for the wizard override."
WEBCAM_OFF = "This study does not use the webcam."


@dataclass(frozen=True)
class MoveVerdict:
    """Whether a click was queued for the robot, and if not, what to tell the participant."""

    accepted: bool
    message: str = ""


def human_move_submit(*, session: Session, cell: Any) -> MoveVerdict:
    """Queue a click if it can be a move now; otherwise say why (nothing is queued).

    This is a pre-check for instant feedback; the worker checks again against the robot's
    perception of the board, which stays the source of truth.
    """
    if not isinstance(cell, int) or isinstance(cell, bool) or not 0 <= cell <= 8:
        return MoveVerdict(False, MOVE_BAD_CELL)
    status = Session.objects.filter(pk=session.pk).values_list("status", flat=True).first()
    if status == Session.Status.PAUSED:
        state = live_state.get_state(session.pk)
        if state.get("paused") != PAUSED_BY_TIMEOUT:
            return MoveVerdict(False, MOVE_PAUSED)
    elif status != Session.Status.RUNNING:
        return MoveVerdict(False, MOVE_NOT_RUNNING)
    state = live_state.get_state(session.pk)
    if state.get("turn") != "human":
        return MoveVerdict(False, MOVE_NOT_YOUR_TURN)
    board = str(state.get("board", "")).replace("/", "")
    if len(board) == 9 and board[cell] != ".":
        return MoveVerdict(False, MOVE_CELL_TAKEN)
    if not live_state.claim_turn(session.pk):
        return MoveVerdict(False, MOVE_NOT_YOUR_TURN)  # this turn already has its click
    live_state.push_move(session.pk, cell)
    return MoveVerdict(True)


def frame_submit(*, session: Session, study_webcam: bool, data: bytes) -> bool:
    """Pass one consented webcam frame to the worker, in memory only; False if not wanted."""
    if not study_webcam or session.status != Session.Status.RUNNING or not data:
        return False
    live_state.push_frame(session.pk, data)
    return True


def wizard_override(*, session_id: int, emotion: str | None, attention: str | None, actor: Any) -> None:
    """The experimenter decides what the robot perceives (None, None releases the override)."""
    if emotion is not None and emotion not in EMOTIONS or attention is not None and attention not in ATTENTIONS:
        raise StudyError(BAD_WIZARD_STATE)
    session = Session.objects.get(pk=session_id)
    if session.status not in RUNNING_STATUSES:
        raise StudyError(NOT_ACTIVE.format(session=session.index, status=session.status))
    live_state.push_control(session_id, {"op": "wizard", "emotion": emotion, "attention": attention,
                                         "by": actor_label(actor)})
    audit_record(actor=actor, study=session.participant.study, action="wizard_override",
                 target=f"{session.participant.code}/{session.index}",
                 details={"emotion": emotion, "attention": attention})


def bot_state(*, session_id: int, emotion: str, attention: str) -> None:
    """A pilot bot expresses an emotion and attention (the robot perceives it as source "bot")."""
    if emotion not in EMOTIONS or attention not in ATTENTIONS:
        raise StudyError(BAD_WIZARD_STATE)
    live_state.push_control(session_id, {"op": "bot_state", "emotion": emotion, "attention": attention})
