"""A deterministic synthetic study in the paper's design, with known effects injected.

Tests and the bench need data with the real shape (2 conditions × 24 participants ×
3 sessions, 12 two-trait personalities, every participant meeting all six poles, item
level BFI-10 answers, coded open answers) and with effects whose direction is known, so
that a sign error in a table shows up as a failed test.

Schedule: a participant is defined by a sign triple (c, e, a) ∈ {±1}³ and meets
(C=c, E=e), (C=−c, A=a), (E=−e, A=−a) in a shuffled order; 24 participants = 3 of each
of the 8 triples, so each personality occurs 6 times and each pole 24 times per
condition (paper §4.3).
"""

from __future__ import annotations

import itertools
from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np
import pandas as pd

from studyapp.data.analysis.schema import (
    BFI10_INSTRUMENT,
    BFI10_SCALES,
    CONDITIONS,
    SCORE_COLUMNS,
    ReportInput,
)

TRAIT_OF_SCORE: Mapping[str, str] = {
    "extraversion": "E", "agreeableness": "A", "conscientiousness": "C",
}
# Half the distance between the high and the low pole on the 1–5 scale, per condition.
DEFAULT_EFFECTS: Mapping[str, Mapping[str, float]] = {
    "not_speaking": {"E": 0.30, "A": 0.25, "C": 0.60},
    "speaking": {"E": 0.45, "A": 0.75, "C": 0.70},
}
# condition -> {score: shift of every session}: speaking raises perceived extraversion
# and lowers agreeableness, so HE and LA differ between conditions (the paper's Table 3).
DEFAULT_CONDITION_SHIFT: Mapping[str, Mapping[str, float]] = {
    "speaking": {"extraversion": 0.45, "agreeableness": -0.45},
}
# (condition, trait) -> {score: shift per unit weight}: the paper's cross-perceptions.
DEFAULT_CROSS: Mapping[tuple[str, str], Mapping[str, float]] = {
    ("speaking", "A"): {"emotional_stability": 0.6, "extraversion": 0.15},
    ("not_speaking", "C"): {"emotional_stability": 0.4},
    ("speaking", "E"): {"openness": 0.2},
}
# pole -> codes (code, opposite, category) a participant tends to write about.
THEMES: Mapping[str, tuple[tuple[str, str, str], ...]] = {
    "HE": (("engaging", "boring", "Human feelings"), ("fast", "slow", "Robot perception"),
           ("visible_movements", "minimal_movements", "Robot perception")),
    "LE": (("boring", "engaging", "Human feelings"), ("slow", "fast", "Robot perception"),
           ("minimal_movements", "visible_movements", "Robot perception")),
    "HA": (("pleasant", "annoyed", "Human feelings"),
           ("collaborative", "replaces_me", "Robot perception")),
    "LA": (("annoyed", "pleasant", "Human feelings"),
           ("replaces_me", "collaborative", "Robot perception")),
    "HC": (("competent", "confused", "Human feelings"),
           ("accurate", "distracted", "Robot perception")),
    "LC": (("confused", "competent", "Human feelings"),
           ("distracted", "accurate", "Robot perception"),
           ("makes_mistakes", "", "Robot perception")),
}
ITEM_IDS: tuple[str, ...] = tuple(f"bfi10_{i}" for i in range(1, 11)) + ("bfi10_attention",)


@dataclass(frozen=True)
class SyntheticDesign:
    """Knobs of the generated study; defaults reproduce the paper's design, no exclusions."""

    participants_per_condition: int = 24
    conditions: tuple[str, ...] = CONDITIONS
    effects: Mapping[str, Mapping[str, float]] = field(default_factory=lambda: DEFAULT_EFFECTS)
    cross: Mapping[tuple[str, str], Mapping[str, float]] = field(
        default_factory=lambda: DEFAULT_CROSS
    )
    condition_shift: Mapping[str, Mapping[str, float]] = field(
        default_factory=lambda: DEFAULT_CONDITION_SHIFT
    )
    participant_sd: float = 0.35
    session_sd: float = 0.45
    item_sd: float = 0.45
    theme_p: float = 0.45
    stray_theme_p: float = 0.08
    attention_failures: int = 0
    speed_flags: int = 0
    manual_exclusions: int = 0
    pilot_participants: int = 0
    dropout_participants: int = 0  # per condition, the first ones: their sessions flagged dropped_out


def _schedule(n: int, rng: np.random.Generator) -> list[list[dict[str, int]]]:
    """Per participant, three sessions of weights covering all six poles."""
    triples = list(itertools.product((1, -1), repeat=3))
    people = []
    for i in range(n):
        c, e, a = triples[i % len(triples)]
        sessions = [{"C": c, "E": e, "A": 0}, {"C": -c, "E": 0, "A": a},
                    {"C": 0, "E": -e, "A": -a}]
        people.append([sessions[j] for j in rng.permutation(3)])
    return people


def _label(w: Mapping[str, int]) -> str:
    parts = [("H" if w[t] > 0 else "L") + t for t in ("C", "E", "A") if w[t] != 0]
    return "+".join(parts) or "neutral"


def _to_likert(latent: np.ndarray) -> np.ndarray:
    return np.clip(np.rint(latent), 1, 5).astype(int)


_Row = dict[str, object]


@dataclass
class _Rows:
    """The three long tables being built, so each per-session helper can append its rows."""

    scores: list[_Row] = field(default_factory=list)
    responses: list[_Row] = field(default_factory=list)
    codes: list[_Row] = field(default_factory=list)


def make_synthetic_study(seed: int = 0, design: SyntheticDesign | None = None) -> ReportInput:
    """Generate a complete ReportInput (scores_wide, responses_long, codes) from a seed."""
    design = design or SyntheticDesign()
    rng = np.random.default_rng(seed)
    rows = _Rows()
    pid = 0
    dropouts: set[str] = set()
    for condition in design.conditions:
        n_total = design.participants_per_condition + design.pilot_participants
        people = _schedule(n_total, rng)
        for k, sessions in enumerate(people):
            pid += 1
            pilot = k >= design.participants_per_condition
            _add_participant(rows, f"P{pid:03d}", condition, pilot, sessions, design, rng)
            if k < design.dropout_participants:
                dropouts.add(f"P{pid:03d}")
    scores_wide = pd.DataFrame(rows.scores)
    scores_wide["dropped_out"] = scores_wide["participant"].isin(dropouts)
    responses = pd.DataFrame(rows.responses)
    _inject_exclusions(scores_wide, responses, design, rng)
    return ReportInput(scores_wide=scores_wide, responses_long=responses,
                       codes=pd.DataFrame(rows.codes), study="synthetic", seed=seed)


def _add_participant(rows: _Rows, participant: str, condition: str, pilot: bool,
                     sessions: list[dict[str, int]], design: SyntheticDesign,
                     rng: np.random.Generator) -> None:
    """All rows of one participant's sessions. The random draws happen in a fixed order (bias,
    then per session: latent, items, item order, themes) so a seed always gives the same study."""
    bias = rng.normal(0.0, design.participant_sd, size=len(SCORE_COLUMNS))
    for index, w in enumerate(sessions, start=1):
        latent = _latent(condition, w, bias, design, rng)
        raw, scores = _bfi10_answers(latent, design, rng)
        rows.responses.extend(_response_rows(participant, index, raw, rng))
        texts = _add_codes(rows, participant, index, w, design, rng)
        rows.scores.append({
            "participant": participant, "condition": condition,
            "session_index": index, "personality": _label(w),
            "w_c": float(w["C"]), "w_e": float(w["E"]), "w_a": float(w["A"]),
            "pilot": pilot, "attention_ok": True, "excluded": False,
            "exclusion_reason": "", **scores,
            "open_text": ("The robot seemed " + ", ".join(texts) + ".") if texts else "",
            "speed_flag": False,
        })


def _latent(condition: str, w: Mapping[str, int], bias: np.ndarray, design: SyntheticDesign,
            rng: np.random.Generator) -> dict[str, float]:
    """One session's true perception per scale: 3 + participant bias + session noise, plus the
    injected condition shift, pole effects and cross-perceptions whose signs the tests know."""
    latent = {s: 3.0 + bias[j] + rng.normal(0.0, design.session_sd)
              for j, s in enumerate(SCORE_COLUMNS)}
    for score, shift in design.condition_shift.get(condition, {}).items():
        latent[score] += shift
    effects = design.effects.get(condition, {})
    for score, trait in TRAIT_OF_SCORE.items():
        latent[score] += effects.get(trait, 0.0) * w[trait]
    for trait in ("C", "E", "A"):
        for score, shift in design.cross.get((condition, trait), {}).items():
            latent[score] += shift * w[trait]
    return latent


def _bfi10_answers(latent: Mapping[str, float], design: SyntheticDesign,
                   rng: np.random.Generator) -> tuple[dict[str, int], dict[str, float]]:
    """Item answers as given (reverse-keyed items flipped back) and the keyed scale means, so the
    analysis has to undo the reverse keying to recover the injected effects."""
    raw: dict[str, int] = {}
    scores: dict[str, float] = {}
    for score, spec in BFI10_SCALES.items():
        keyed = _to_likert(latent[score] + rng.normal(0, design.item_sd, len(spec)))
        for (item, reverse), value in zip(spec, keyed, strict=True):
            raw[item] = int(6 - value) if reverse else int(value)
        scores[score] = float(np.mean(keyed))
    raw["bfi10_attention"] = 5
    return raw, scores


def _response_rows(participant: str, index: int, raw: Mapping[str, int],
                   rng: np.random.Generator) -> list[_Row]:
    """responses_long rows of one session, items shown in a shuffled order as the app does."""
    order = rng.permutation(len(ITEM_IDS))
    return [
        {"participant": participant, "session_index": index, "instrument": BFI10_INSTRUMENT,
         "item": ITEM_IDS[j], "position": position, "value": raw[ITEM_IDS[j]]}
        for position, j in enumerate(order, start=1)
    ]


def _add_codes(rows: _Rows, participant: str, index: int, w: Mapping[str, int],
               design: SyntheticDesign, rng: np.random.Generator) -> list[str]:
    """Coded themes of one session's open answer: mostly the displayed poles' themes, sometimes
    the opposite pole's (the noise Table 6 cancels). Returns the words for the answer's text."""
    texts: list[str] = []
    for trait in ("C", "E", "A"):
        if w[trait] == 0:
            continue
        pole = ("H" if w[trait] > 0 else "L") + trait
        anti = ("L" if w[trait] > 0 else "H") + trait
        for pool, p in ((THEMES[pole], design.theme_p), (THEMES[anti], design.stray_theme_p)):
            for code, opposite, category in pool:
                if rng.random() < p:
                    texts.append(code.replace("_", " "))
                    rows.codes.append({"participant": participant, "session_index": index,
                                       "code": code, "opposite": opposite, "category": category})
    return texts


def _inject_exclusions(scores: pd.DataFrame, responses: pd.DataFrame,
                       design: SyntheticDesign, rng: np.random.Generator) -> None:
    """Mark distinct non-pilot sessions as failed attention / too fast / manually excluded."""
    wanted = design.attention_failures + design.speed_flags + design.manual_exclusions
    if not wanted:
        return
    candidates = scores.index[~scores["pilot"]].to_numpy()
    chosen = rng.choice(candidates, size=wanted, replace=False)
    att = chosen[: design.attention_failures]
    speed = chosen[design.attention_failures: design.attention_failures + design.speed_flags]
    manual = chosen[design.attention_failures + design.speed_flags:]
    for idx in att:
        row = scores.loc[idx]
        hit = ((responses["participant"] == row["participant"])
               & (responses["session_index"] == row["session_index"])
               & (responses["item"] == "bfi10_attention"))
        responses.loc[hit, "value"] = int(rng.integers(1, 5))
    scores.loc[att, ["attention_ok", "excluded", "exclusion_reason"]] = [
        False, True, "attention_check"]
    scores.loc[speed, ["speed_flag", "excluded", "exclusion_reason"]] = [
        True, True, "speed_flag"]
    scores.loc[manual, ["excluded", "exclusion_reason"]] = [True, "manual"]
