"""Errors a researcher may see, worded for them; tests assert on these constants."""

from __future__ import annotations

WEIGHT_OUT_OF_RANGE = "Personality {label}: every weight must be between -1 and 1 (got {trait}={value})."
DUPLICATE_PARTICIPANT_CODE = "A participant with code {code!r} already exists in this study."
STUDY_NOT_OPEN = "Study {study!r} is {status}: participants can only be enrolled while it is open."
STUDY_FULL = (
    "Study {study!r} is full: every planned schedule row of every condition is taken. "
    "Raise 'participants per condition' to enroll more."
)
UNKNOWN_STUDY = "There is no study with the slug {slug!r}."
DUPLICATE_STUDY_SLUG = "A study with the slug {slug!r} already exists."
NO_CONDITIONS = "A study needs at least one condition."
UNKNOWN_POLE_RULE = "Unknown pole rule {rule!r}: choose 'weighted' (the paper's) or 'catalogue'."
UNKNOWN_SELF_CORRECTION = (
    "Unknown self-correction {value!r}: choose 'at_end' (the paper's), 'now' or 'human'."
)
UNKNOWN_DOMINANCE_RULE = (
    "Unknown dominance rule {value!r}: choose 'sum' (the paper's), 'sum_robot_ties', 'either_pole' or 'human_first'."
)
UNKNOWN_MEMORY_PERSISTENCE = (
    "Unknown memory setting {value!r}: choose 'participant' (carried over, the paper's) or 'session' (fresh)."
)
NO_PERSONALITIES = "A study needs at least one personality."
DUPLICATE_PERSONALITY = "Personality label {label!r} is used twice."
DUPLICATE_CONDITION = "Condition key {key!r} is used twice."
BAD_SESSIONS_PER_PARTICIPANT = "Sessions per participant must be between 1 and {maximum} (got {value})."
SESSION_NOT_STARTABLE = "Session {session} cannot start: it is {status}."
SESSION_OUT_OF_ORDER = "Session {session} cannot start before session {previous} is completed."
PARTICIPANT_NO_CONSENT = "The participant has not given consent yet."


class StudyError(Exception):
    """A request that would break the study design or its data; nothing was written."""

    def __init__(self, message: str) -> None:
        super().__init__(message)
        self.message = message
SESSION_NOT_RUNNING = "Session {session} is {status}, so its game cannot be marked finished."
SESSION_NOT_IN_QUESTIONNAIRE = "Session {session} is {status}, not waiting for its questionnaire."
BAD_PARTICIPANT_CODE = (
    "Participant code {code!r} is not allowed: use 1–40 letters, digits, '-', '_' or '.' (it appears in URLs)."
)
SESSION_PLAYED_BY_WORKER = (
    "Session {session} is being played by a worker right now; pause or abort it from the live monitor first."
)
LABEL_TOO_LONG = "Personality label {label!r} is too long: at most {maximum} characters."
