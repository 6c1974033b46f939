"""Every exported column, documented once: the codebook file and the SPSS labels come from here."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

from studyapp.data.analysis.csv_cells import CODEBOOK_NOTE


@dataclass(frozen=True)
class Column:
    """One column of one exported file."""

    name: str
    type: str
    allowed: str
    meaning: str


def _c(name: str, type_: str, allowed: str, meaning: str) -> Column:
    return Column(name, type_, allowed, meaning)


PARTICIPANT = _c("participant", "string", "study-unique code", "Pseudonymous participant code")
SESSION_INDEX = _c("session_index", "integer", "1..k", "Position of the session in the participant's schedule")
CONDITION = _c("condition", "string", "condition keys of the study (e.g. not_speaking, speaking)",
               "Between-subjects condition")
PILOT = _c("pilot", "boolean", "true/false", "Simulated pilot participant (left out unless --include-pilot)")
PERSONALITY = _c("personality", "string", "label such as HC+LA", "Robot personality of the session")
WEIGHTS = [
    _c("w_c", "float", "-1..1", "Conscientiousness weight of the robot personality"),
    _c("w_e", "float", "-1..1", "Extroversion weight of the robot personality"),
    _c("w_a", "float", "-1..1", "Agreeableness weight of the robot personality"),
]
BFI_SCORES = [
    _c("extraversion", "float", "1..5", "BFI-10 Extraversion about the robot: mean of items 1 (reversed) and 6"),
    _c("agreeableness", "float", "1..5", "BFI-10 Agreeableness: mean of items 2 and 7 (reversed)"),
    _c("conscientiousness", "float", "1..5", "BFI-10 Conscientiousness: mean of items 3 (reversed) and 8"),
    _c("emotional_stability", "float", "1..5",
       "BFI-10 Emotional Stability (reversed Neuroticism): mean of item 4 and item 9 (reversed)"),
    _c("openness", "float", "1..5", "BFI-10 Openness: mean of items 5 (reversed) and 10"),
]
GODSPEED_SCORES = [
    _c("godspeed_anthropomorphism", "float", "1..5", "Godspeed Anthropomorphism (mean of its items)"),
    _c("godspeed_animacy", "float", "1..5", "Godspeed Animacy (mean of its items)"),
    _c("godspeed_likeability", "float", "1..5", "Godspeed Likeability (mean of its items)"),
    _c("godspeed_perceived_intelligence", "float", "1..5", "Godspeed Perceived Intelligence (mean of its items)"),
    _c("godspeed_perceived_safety", "float", "1..5", "Godspeed Perceived Safety (mean of its items)"),
]

FILES: Mapping[str, list[Column]] = {
    "participants.csv": [
        PARTICIPANT, CONDITION, PILOT,
        _c("consent_at", "datetime", "ISO 8601 UTC or empty", "When consent was given"),
        _c("age", "integer", "years or empty", "Self-reported age"),
        _c("gender", "string", "free text as chosen", "Self-reported gender"),
        _c("robot_experience", "string", "answer option", "Prior experience with robots"),
        _c("status", "string", "invited, declined, active, completed, withdrawn", "Participant status at export"),
        _c("panel_id", "string", "the panel's id or empty",
           "IDENTIFIES A PERSON: their id on the recruitment panel (Prolific PID, SONA id), kept to pay or "
           "credit them; remove this column before sharing the data"),
    ],
    "sessions.csv": [
        PARTICIPANT, SESSION_INDEX, PERSONALITY, *WEIGHTS,
        _c("status", "string", "scheduled, running, paused, questionnaire, completed, aborted, interrupted",
           "Session status at export"),
        _c("started_at", "datetime", "ISO 8601 UTC or empty", "When the game started"),
        _c("ended_at", "datetime", "ISO 8601 UTC or empty", "When the session (questionnaire included) ended"),
        _c("seed", "integer", "", "Seed of the session's robot decisions (same seed, same game)"),
        _c("n_actions", "integer", ">= 0", "Robot actions executed (last attempt)"),
        _c("n_motivational", "integer", ">= 0", "Motivational (Table 1) actions executed"),
        _c("n_wrong_placements", "integer", ">= 0", "Blocks the robot placed wrongly (pick_place_wrong)"),
        _c("n_replacements", "integer", ">= 0", "Times the robot took the human's turn (replace_human)"),
    ],
    "responses_long.csv": [
        PARTICIPANT, SESSION_INDEX,
        _c("instrument", "string", "bfi10, godspeed", "Questionnaire"),
        _c("item", "string", "bfi10_1 … bfi10_10 (published order), bfi10_attention, godspeed_*",
           "Item id, stable across studies"),
        _c("position", "integer", "1..n", "Position at which the item was shown (shuffled per response)"),
        _c("value", "integer", "1..5", "Raw answer, never reverse-keyed"),
        _c("answered_at", "datetime", "ISO 8601 UTC", "Last time the answer was given or changed"),
        _c("ms_on_item", "integer", ">= 0", "Time spent on the item (ms, summed over changes)"),
    ],
    "scores_wide.csv": [
        PARTICIPANT, CONDITION, SESSION_INDEX, PERSONALITY, *WEIGHTS, PILOT,
        _c("attention_ok", "boolean", "true/false/empty", "The attention-check item was answered as instructed"),
        _c("excluded", "boolean", "true/false", "Excluded from analysis (attention check, speed flag or manual)"),
        _c("exclusion_reason", "string", "attention_check, speed_flag, manual (';'-joined)", "Why it is excluded"),
        *BFI_SCORES, *GODSPEED_SCORES,
        _c("open_text", "string", "free text", "Answer to 'Write your impression of interacting with the robot'"),
        _c("speed_flag", "boolean", "true/false", "Questionnaire answered far faster than the study median"),
        _c("dropped_out", "boolean", "true/false",
           "The participant dropped out later: this completed session is kept, their schedule row went to a "
           "replacement"),
    ],
    "events.csv": [
        PARTICIPANT, SESSION_INDEX,
        _c("t", "float", ">= 0", "Seconds since the session started"),
        _c("kind", "string", "action, path, human_move, perception, plan, sentence, memory, correction, error, end, …",
           "Event type (schema in studyapp/event_schema.py)"),
        _c("action", "string", "catalogue action id or empty", "Robot action of the event"),
        _c("pole", "string", "HC, LC, HE, LE, HA, LA or empty", "Personality pole the action expresses"),
        _c("role", "string", "task, complementary, motivational or empty", "Role of the action in the plan"),
        _c("payload", "JSON", "object", "The whole event as stored"),
    ],
    "behaviour.csv": [
        PARTICIPANT, CONDITION, SESSION_INDEX, PERSONALITY, *WEIGHTS, PILOT,
        _c("status", "string", "running, questionnaire, completed, aborted, interrupted, …",
           "Session status at export"),
        _c("embodiment", "string", "pybullet, text", "The body that acted; the text board records no arm path"),
        _c("pole_rule", "string", "weighted, catalogue",
           "Which pole shaped each action: drawn by |weight| (weighted, the paper's) or the action's own (catalogue)"),
        _c("memory_persistence", "string", "participant, session",
           "Whether the robot's Episodic Memory carried over between the participant's sessions"),
        _c("memory_from", "integer", "session index or empty",
           "The session whose final Episodic Memory this game started from (empty: the initial table)"),
        _c("self_correction", "string", "at_end, now, human",
           "When the robot re-centred its own off-centre blocks: once the board was full (at_end, the paper-closest), "
           "at once (now), or never (human)"),
        _c("dominance_rule", "string", "sum, sum_robot_ties, either_pole, human_first",
           "Who placed the first block: w_E - w_A > 0 with ties to the participant (sum, the paper's), ties to the "
           "robot, either dominant pole, or always the participant"),
        _c("n_actions", "integer", ">= 0", "Robot actions executed (current attempt)"),
        _c("n_placements", "integer", ">= 0",
           "Blocks the robot picked and placed (precise, wrong, replacing the human, corrections)"),
        _c("n_paths", "integer", ">= 0", "Actions whose end-effector path is stored (20 Hz)"),
        *(_c(f"n_motivational_{p}", "integer", ">= 0", f"Motivational (Table 1) actions motivating {p}")
          for p in ("HC", "LC", "HE", "LE", "HA", "LA")),
        _c("n_replacements", "integer", ">= 0", "Times the robot took the human's turn (replace_human)"),
        _c("n_wrong_placements", "integer", ">= 0", "Blocks the robot placed wrongly (pick_place_wrong)"),
        _c("n_verbal", "integer", ">= 0", "Verbal actions (0 in the Not-Speaking condition)"),
        _c("peak_speed", "float", "m/s or empty", "Highest end-effector speed during the placements (20 Hz path)"),
        _c("mean_speed", "float", "m/s or empty", "Mean over placements of path length ÷ duration"),
        _c("pre_grasp_height", "float", "m or empty",
           "Mean over placements of the highest point above the block before the grasp, above the grasp point"),
        _c("post_grasp_height", "float", "m or empty",
           "Mean over placements of the highest point above the block after the grasp, above the grasp point"),
        _c("straightness", "float", ">= 1 or empty",
           "Mean over placements of the carry's horizontal path length ÷ straight distance (1 = direct)"),
        _c("speech_volume", "float", "1..3 or empty", "Mean volume of the verbal actions (low 1, mid 2, high 3)"),
        _c("style_tags", "string", "'Tag:count' joined by ';', most used first",
           "Language-style tags of the verbal actions"),
    ],
    "paths.csv": [
        PARTICIPANT, SESSION_INDEX,
        _c("placement", "integer", "1..k", "The robot's k-th placement with a stored path in the session"),
        _c("action", "string", "pick_place_precise, pick_place_wrong, replace_human",
           "The placement action whose end-effector path this is"),
        _c("pole", "string", "HC, LC, HE, LE, HA, LA or empty", "Personality pole the placement expressed"),
        _c("phase", "string", "approach, carry",
           "approach: from the action's start to the grasp; carry: from the grasp to the release"),
        _c("progress", "float", "0..1",
           "Time within the phase, normalised (each phase resampled to a fixed number of points from the "
           "stored 20 Hz path, linearly in time)"),
        _c("x", "float", "m", "End-effector x (the simulation's world frame)"),
        _c("y", "float", "m", "End-effector y (the simulation's world frame)"),
        _c("z", "float", "m", "End-effector height (the simulation's world frame)"),
    ],
    "codes.csv": [
        PARTICIPANT, SESSION_INDEX,
        _c("code", "string", "codes of the study codebook", "Thematic code given to the session's open answer"),
        _c("category", "string", "free text or empty", "Codebook category of the code (e.g. Robot perception)"),
        _c("opposite", "string", "a code of the codebook or empty",
           "The code's opposite; Table 6 cancels the two one for one"),
        _c("coder", "string", "experimenter username or empty", "Who assigned the code"),
        _c("coded_at", "datetime", "ISO 8601 UTC", "When the code was assigned"),
    ],
}


# Variables data.sav adds to the scores_wide columns (one row per session; see export.spss).
SAV_COLUMNS: tuple[Column, ...] = (
    _c("condition_code", "integer", "1..k", "Condition as a number (see value labels)"),
    _c("session_s", "float", ">= 0 or -9 (missing)", "Session duration in seconds, game start to questionnaire end"),
    _c("questionnaire_s", "float", ">= 0 or -9 (missing)",
       "Seconds spent on the questionnaire items (sum of ms_on_item / 1000)"),
    _c("<item id>", "integer", "1..5 or -9 (missing)",
       "Raw answer to the item (never reverse-keyed), one variable per item answered in the study "
       "(bfi10_1 … bfi10_10, bfi10_attention, godspeed_*); its label is the item's wording"),
)


def columns(file: str) -> list[str]:
    """Column names of one exported file, in order."""
    return [c.name for c in FILES[file]]


def codebook_rows() -> list[dict[str, str]]:
    """One row per column of every file (file, column, type, allowed, meaning), then the rule for text cells."""
    return [
        {"file": file, "column": c.name, "type": c.type, "allowed": c.allowed, "meaning": c.meaning}
        for file, cols in (*FILES.items(), ("data.sav", SAV_COLUMNS))
        for c in cols
    ] + [{"file": "(every CSV)", "column": "(text cells)", "type": "rule", "allowed": "", "meaning": CODEBOOK_NOTE}]
