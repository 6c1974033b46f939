"""The report's input contract: which DataFrames come in, with which columns and meanings.

The lead's selectors turn stored rows into these frames; everything downstream trusts
only what is checked here, so a renamed column fails loudly at the door instead of
silently producing an empty table.

``scores_wide`` — one row per completed session (the export's ``scores_wide.csv``):

==================== ======== ==========================================================
column               type     meaning
==================== ======== ==========================================================
participant          str      participant code, unique within the study
condition            str      ``not_speaking`` | ``speaking`` (other names are allowed)
session_index        int      position of the session in the participant's schedule
personality          str      label such as ``HC+LA`` (informative; poles come from w_*)
w_c, w_e, w_a        float    personality weights in [-1, 1]; |w| >= 1/3 is a pole
pilot                bool     pilot participant (left out unless ``include_pilot``)
attention_ok         bool     the attention-check item was answered as instructed
excluded             bool     the session is excluded from analysis (authoritative)
exclusion_reason     str      ``attention_check`` / ``speed_flag`` / ``manual`` (";"-joined)
extraversion …       float    BFI-10 trait scores, 1–5 (mean of the two keyed items):
                              extraversion, agreeableness, conscientiousness,
                              emotional_stability, openness
open_text            str      answer to the open question
speed_flag           bool     questionnaire answered implausibly fast
==================== ======== ==========================================================

Optional: ``dropped_out`` (bool, the participant dropped out; their sessions are left out
unless ``include_dropouts``; data without the column have no dropouts).
Extra columns (e.g. Godspeed scores) are allowed and ignored.

``responses_long`` — one row per answered item: participant, session_index, instrument
(``bfi10``), item (``bfi10_1`` … ``bfi10_10`` in published order, ``bfi10_attention``),
position (shown order), value (raw answer 1–5, *not* reverse-keyed).

``codes`` (optional) — one row per code assigned to an open answer: participant,
session_index, code, opposite (the code's opposite in the study codebook, or empty);
an optional ``category`` column (e.g. "Human feelings", "Robot perception") is kept.

``behaviour`` (optional) — one row per played session (the export's ``behaviour.csv``): the
session key, the measures of what the robot did (``studyapp/data/behaviour.py``; among them
peak_speed, mean_speed, pre_grasp_height, post_grasp_height, straightness, n_actions,
n_motivational_<pole>, n_replacements, n_wrong_placements, n_verbal, speech_volume); empty
cells are missing measures (the text board records no path).

``paths`` (optional) — the robot's placements as recorded (the export's ``paths.csv``): one row
per resampled point: participant, session_index, placement (1.. in the session), action, pole
(the pole the action expressed), phase (``approach`` to the grasp, ``carry`` to the release),
progress (0–1 within the phase), x, y, z (metres, the end effector in the simulation's world frame).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

import pandas as pd

SCORE_COLUMNS: tuple[str, ...] = (
    "extraversion",
    "agreeableness",
    "conscientiousness",
    "emotional_stability",
    "openness",
)
SCORES_WIDE_COLUMNS: tuple[str, ...] = (
    "participant",
    "condition",
    "session_index",
    "personality",
    "w_c",
    "w_e",
    "w_a",
    "pilot",
    "attention_ok",
    "excluded",
    "exclusion_reason",
    *SCORE_COLUMNS,
    "open_text",
    "speed_flag",
)
RESPONSES_LONG_COLUMNS: tuple[str, ...] = (
    "participant",
    "session_index",
    "instrument",
    "item",
    "position",
    "value",
)
CODES_COLUMNS: tuple[str, ...] = ("participant", "session_index", "code", "opposite")
BEHAVIOUR_COLUMNS: tuple[str, ...] = ("participant", "session_index")
#: points per phase of a placement in paths.csv (approach: start -> grasp; carry: grasp -> release)
APPROACH_SAMPLES = 16
CARRY_SAMPLES = 24
#: shorter carries are re-centrings, not carries: no straightness, not drawn in the path figure
MIN_CARRY_M = 0.02
PATHS_COLUMNS: tuple[str, ...] = (
    "participant", "session_index", "placement", "action", "pole", "phase", "progress", "x", "y", "z",
)
SESSION_KEY: tuple[str, str] = ("participant", "session_index")

CONDITIONS: tuple[str, ...] = ("not_speaking", "speaking")
CONDITION_LABELS: Mapping[str, str] = {"not_speaking": "Not-Speaking", "speaking": "Speaking"}
SCORE_LABELS: Mapping[str, str] = {
    "extraversion": "Extraversion",
    "agreeableness": "Agreeableness",
    "conscientiousness": "Conscientiousness",
    "emotional_stability": "Emotional Stability",
    "openness": "Openness",
}
EXCLUSION_REASONS: tuple[str, ...] = ("attention_check", "speed_flag", "manual")
BFI10_INSTRUMENT = "bfi10"

# Keying relative to the *reported* scale direction (Rammstedt & John 2007; Emotional
# Stability is Neuroticism reversed, so item 4 "relaxed" is direct and item 9 reversed).
BFI10_SCALES: Mapping[str, tuple[tuple[str, bool], ...]] = {
    "extraversion": (("bfi10_1", True), ("bfi10_6", False)),
    "agreeableness": (("bfi10_2", False), ("bfi10_7", True)),
    "conscientiousness": (("bfi10_3", True), ("bfi10_8", False)),
    "emotional_stability": (("bfi10_4", False), ("bfi10_9", True)),
    "openness": (("bfi10_5", True), ("bfi10_10", False)),
}
LIKERT_MIN, LIKERT_MAX = 1, 5

MISSING_COLUMNS = "{frame} is missing required columns: {columns}"
NOT_A_DATAFRAME = "{frame} must be a pandas DataFrame, got {type_name}"
DUPLICATE_SESSIONS = "scores_wide has duplicate (participant, session_index) rows: {examples}"
BAD_WEIGHTS = "personality weights must lie in [-1, 1]; offending rows: {examples}"


class SchemaError(ValueError):
    """The input frames do not follow the documented report schema."""


@dataclass(frozen=True)
class ReportInput:
    """Everything the report is computed from; the frames are never mutated.

    ``seed`` is the study's seed (shown in the footer; also seeds the plot jitter).
    ``scales`` maps each reported scale to its (item, reverse-keyed) pairs.
    ``behaviour`` and ``paths`` feed the manipulation check; None when the study recorded none.
    ``design`` names the study's robot design choices the methods paragraph states
    (``pole_rule``: weighted|catalogue, ``memory_persistence``: participant|session,
    ``self_correction``: at_end|now|human, ``dominance_rule``: sum|sum_robot_ties|either_pole|
    human_first); empty
    when unknown (an export folder from before they were recorded).
    """

    scores_wide: pd.DataFrame
    responses_long: pd.DataFrame
    codes: pd.DataFrame | None = None
    study: str = "study"
    seed: int = 0
    include_pilot: bool = False
    include_dropouts: bool = False
    min_theme_count: int = 5
    scales: Mapping[str, tuple[tuple[str, bool], ...]] = field(
        default_factory=lambda: dict(BFI10_SCALES)
    )
    design: Mapping[str, str] = field(default_factory=dict)
    behaviour: pd.DataFrame | None = None
    paths: pd.DataFrame | None = None

    def __post_init__(self) -> None:
        validate_input(self)


def _require(frame: object, name: str, columns: tuple[str, ...]) -> None:
    if not isinstance(frame, pd.DataFrame):
        raise SchemaError(NOT_A_DATAFRAME.format(frame=name, type_name=type(frame).__name__))
    missing = [c for c in columns if c not in frame.columns]
    if missing:
        raise SchemaError(MISSING_COLUMNS.format(frame=name, columns=", ".join(missing)))


def validate_input(data: ReportInput) -> None:
    """Fail early, with a message naming the problem, on frames that break the schema."""
    _require(data.scores_wide, "scores_wide", SCORES_WIDE_COLUMNS)
    _require(data.responses_long, "responses_long", RESPONSES_LONG_COLUMNS)
    if data.codes is not None:
        _require(data.codes, "codes", CODES_COLUMNS)
    if data.behaviour is not None:
        _require(data.behaviour, "behaviour", BEHAVIOUR_COLUMNS)
    if data.paths is not None:
        _require(data.paths, "paths", PATHS_COLUMNS)
    scores = data.scores_wide
    dup = scores.duplicated(list(SESSION_KEY), keep=False)
    if dup.any():
        examples = scores.loc[dup, list(SESSION_KEY)].head(3).to_dict("records")
        raise SchemaError(DUPLICATE_SESSIONS.format(examples=examples))
    weights = scores[["w_c", "w_e", "w_a"]].astype(float)
    bad = ((weights < -1) | (weights > 1)).any(axis=1)
    if bad.any():
        raise SchemaError(BAD_WEIGHTS.format(examples=scores.loc[bad, list(SESSION_KEY)]
                                              .head(3).to_dict("records")))


def ordered_conditions(values: pd.Series) -> list[str]:
    """The paper's conditions first, in its order, then any others alphabetically."""
    present = {str(v) for v in values.dropna().unique()}
    known = [c for c in CONDITIONS if c in present]
    return known + sorted(present - set(known))


def condition_label(condition: str) -> str:
    """Human label for a condition id (unknown ids are title-cased)."""
    return CONDITION_LABELS.get(condition, condition.replace("_", " ").title())
