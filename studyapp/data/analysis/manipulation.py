"""The manipulation check: did the robot express the designed personality? High vs low pole contrasts
of what the robot did (the stored behaviour measures), per condition and overall.

Sessions are grouped by their poles exactly as Table 2 groups them (``poles.with_poles`` on the
weights, the analysed sessions only), and compared with the report's own Mann–Whitney wrapper, so
the check and the perception tables speak of the same sessions with the same tests. Each measure
the paper designs to differ between a trait's poles carries its designed direction; a difference
counts as expressed when it lies that way with Holm p < .05. Holm's families: the designed contrasts
(the check's hypotheses, every condition) and, apart, the remaining contrasts (exploratory), so the many
undesigned rows do not dilute the check.
"""

from __future__ import annotations

from collections.abc import Mapping

import pandas as pd

from studyapp.data.analysis import stats
from studyapp.data.analysis.poles import TRAIT_SCORE, TRAITS, low_high, pole_column
from studyapp.data.analysis.schema import SESSION_KEY, ordered_conditions
from studyapp.data.analysis.tables import DESCRIPTIVE_COLUMNS, compare

ALL = "all"  # the condition label of the pooled rows
ALPHA = 0.05

MOTION_MEASURES: tuple[str, ...] = (
    "peak_speed", "mean_speed", "pre_grasp_height", "post_grasp_height", "straightness",
)
COUNT_MEASURES: tuple[str, ...] = ("n_actions", "n_replacements", "n_wrong_placements", "n_verbal")


def trait_measures(trait: str) -> tuple[str, ...]:
    """The measures contrasted for a trait: motion, counts, the motivational actions of its two poles, speech."""
    low, high = low_high(trait)
    return (*MOTION_MEASURES, "n_actions", f"n_motivational_{high}", f"n_motivational_{low}",
            *COUNT_MEASURES[1:], "speech_volume")


#: the designed differences (paper §3.3, §3.6 and Fig. 4): which pole shows more of the measure
DESIGNED: Mapping[tuple[str, str], str] = {
    ("E", "peak_speed"): "HE", ("E", "mean_speed"): "HE", ("E", "pre_grasp_height"): "HE",
    ("E", "post_grasp_height"): "HE", ("E", "speech_volume"): "HE",
    ("E", "n_motivational_HE"): "HE", ("E", "n_motivational_LE"): "LE",
    ("A", "straightness"): "LA", ("A", "n_replacements"): "LA", ("A", "n_actions"): "LA",
    ("A", "n_motivational_HA"): "HA", ("A", "n_motivational_LA"): "LA",
    ("C", "straightness"): "LC", ("C", "n_wrong_placements"): "LC",
    ("C", "n_motivational_HC"): "HC", ("C", "n_motivational_LC"): "LC",
}

MANIPULATION_COLUMNS: tuple[str, ...] = (
    "trait", "measure", "condition", "g1", "g2", *DESCRIPTIVE_COLUMNS,
    "u", "p", "r", "rank_biserial", "cohens_d", "p_holm", "expected", "expressed",
)


def behaviour_sessions(behaviour: pd.DataFrame | None, sessions: pd.DataFrame) -> pd.DataFrame:
    """The analysed sessions (with their poles) joined with their behaviour rows; empty without data."""
    if behaviour is None or behaviour.empty:
        return sessions.iloc[0:0]
    measures = [c for c in behaviour.columns if c not in sessions.columns or c in SESSION_KEY]
    right = behaviour[measures].copy()
    for col in SESSION_KEY:
        right[col] = right[col].astype(sessions[col].dtype) if len(sessions) else right[col]
    return sessions.merge(right, on=list(SESSION_KEY), how="inner")


def _expected(trait: str, measure: str) -> str:
    pole = DESIGNED.get((trait, measure), "")
    if not pole:
        return ""
    low, high = low_high(trait)
    return f"{high} > {low}" if pole == high else f"{low} > {high}"


def _row(trait: str, measure: str, condition: str, lows: pd.Series, highs: pd.Series) -> dict[str, object]:
    low, high = low_high(trait)
    row: dict[str, object] = {"trait": TRAIT_SCORE[trait], "measure": measure, "condition": condition,
                              "g1": low, "g2": high, **compare(lows, highs)}
    row["cohens_d"] = stats.cohens_d(lows, highs)
    row["expected"] = _expected(trait, measure)
    return row


def _expressed(row: pd.Series) -> str:
    """For a designed difference: yes (Holm p < .05 its way), direction_only (its way, not significant),
    no (no difference or the other way, not significant), opposite (significant the other way); '' untested."""
    if not row["expected"] or row["p_holm"] != row["p_holm"]:
        return ""
    its_way = (row["rank_biserial"] > 0) == row["expected"].startswith("H") and row["rank_biserial"] != 0
    if row["p_holm"] >= ALPHA:
        return "direction_only" if its_way else "no"
    return "yes" if its_way else "opposite"


def manipulation_table(frame: pd.DataFrame) -> pd.DataFrame:
    """Per trait, measure and condition (each, then pooled as "all"): low vs high pole of the behaviour."""
    rows = []
    conditions = ordered_conditions(frame["condition"]) if len(frame) else []
    for trait in TRAITS:
        low, high = low_high(trait)
        col = pole_column(trait)
        for measure in (m for m in trait_measures(trait) if m in frame):
            for condition in (*conditions, ALL):
                part = frame if condition == ALL else frame[frame["condition"] == condition]
                values = pd.to_numeric(part[measure], errors="coerce")
                rows.append(_row(trait, measure, condition, values[part[col] == low], values[part[col] == high]))
    table = pd.DataFrame(rows, columns=[c for c in MANIPULATION_COLUMNS if c not in ("p_holm", "expressed")])
    if table.empty:
        return pd.DataFrame(columns=list(MANIPULATION_COLUMNS))
    designed = table["expected"] != ""
    table["p_holm"] = float("nan")
    for family in (designed, ~designed):
        table.loc[family, "p_holm"] = stats.holm(table.loc[family, "p"])
    table["expressed"] = table.apply(_expressed, axis=1)
    for col in ("g1_n", "g2_n"):
        table[col] = table[col].astype(int)
    return table[list(MANIPULATION_COLUMNS)]


def designed_outcomes(table: pd.DataFrame, condition: str = ALL) -> dict[str, list[str]]:
    """The designed differences of one condition by outcome (yes, direction_only, no, opposite, untested),
    each as e.g. "HE > LE peak_speed"."""
    out: dict[str, list[str]] = {"yes": [], "direction_only": [], "no": [], "opposite": [], "untested": []}
    if table.empty:
        return out
    part = table[(table["condition"] == condition) & (table["expected"] != "")]
    for _, row in part.iterrows():
        out[row["expressed"] or "untested"].append(f"{row['expected']} {row['measure']}")
    return out
