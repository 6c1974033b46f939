"""The manipulation check in words: what a researcher reads above its table.

Every number comes from the manipulation table (``manipulation``), in the report's APA style
(``methods.fmt_p`` / ``fmt_num``), so the words cannot drift from the CSV.
"""

from __future__ import annotations

from collections.abc import Mapping

import pandas as pd

from studyapp.data.analysis.manipulation import ALL, ALPHA, designed_outcomes
from studyapp.data.analysis.methods import fmt_num, fmt_p
from studyapp.data.analysis.schema import condition_label, ordered_conditions

TITLE = "Did the robot express the designed personality?"
CAPTION = (
    "Manipulation check from the stored record: what the robot did in each analysed session (the "
    "behaviour measures of behaviour.csv), low (G1) vs high (G2) pole of each trait, sessions grouped "
    "by pole as in Table 2, per condition and pooled (all). Two-sided Mann-Whitney U (U of G1); r = "
    "|Z|/sqrt(N); rank-biserial (= Cliff's delta) and Cohen's d > 0 mean the high pole shows more. "
    "expected: the difference the design intends (paper Sections 3.3 and 3.6, Fig. 4); Holm over the "
    "designed contrasts (all conditions) and, apart, over the other contrasts. expressed: yes when Holm "
    "p < .05 in the designed direction, direction_only when that way but not significant after Holm, "
    "opposite when significant the other way, no otherwise."
)
NO_DATA = (
    "No behaviour data: the study's record (or export folder) holds no behaviour measures for the "
    "analysed sessions (an export made before the robot's actions were measured, or no session played "
    "on the arm), so the manipulation check cannot be made."
)

#: how a sentence states a measure: ({more} is the pole designed to show more), unit, digits
PHRASES: Mapping[str, tuple[str, str, int]] = {
    "peak_speed": ("{more} robots' placements peaked at {a} vs {b} for {less}", " m/s", 2),
    "mean_speed": ("{more} robots' placements moved at {a} on average vs {b} for {less}", " m/s", 2),
    "pre_grasp_height": ("{more} robots rose {a} above the block before the grasp vs {b} for {less}", " m", 3),
    "post_grasp_height": ("{more} robots lifted the block {a} vs {b} for {less}", " m", 3),
    "straightness": ("{more} robots' carries were {a} times the direct distance vs {b} for {less}", "", 2),
    "n_actions": ("{more} robots took {a} actions per session vs {b} for {less}", "", 1),
    "n_replacements": ("{more} robots replaced the human {a} times per session vs {b} for {less}", "", 1),
    "n_wrong_placements": ("{more} robots placed a block wrongly {a} times per session vs {b} for {less}", "", 1),
    "n_verbal": ("{more} robots spoke {a} times per session vs {b} for {less}", "", 1),
    "speech_volume": ("{more} robots spoke at volume {a} (low 1 to high 3) vs {b} for {less}", "", 2),
}
MOTIVATIONAL = ("{more} robots made {a} motivational actions for {pole} per session vs {b} for {less}", "", 1)


def _phrase(measure: str) -> tuple[str, str, int]:
    if measure.startswith("n_motivational_"):
        template, unit, digits = MOTIVATIONAL
        return template.replace("{pole}", measure.rsplit("_", 1)[1]), unit, digits
    return PHRASES[measure]


def contrast_sentence(row: pd.Series) -> str:
    """"HE robots' placements peaked at 0.33 m/s vs 0.26 m/s for LE (means; U = …, r = …, p …)."""
    template, unit, digits = _phrase(str(row["measure"]))
    high_more = str(row["expected"] or "H").startswith("H")
    more, less = (row["g2"], row["g1"]) if high_more else (row["g1"], row["g2"])
    a, b = (row["g2_mean"], row["g1_mean"]) if high_more else (row["g1_mean"], row["g2_mean"])
    text = template.format(more=more, less=less, a=fmt_num(a, digits) + unit, b=fmt_num(b, digits) + unit)
    return (f"{text} (means; n = {row['g2_n']} vs {row['g1_n']} sessions; U = {fmt_num(row['u'], 1)}, "
            f"{fmt_p(row['p'])}, Holm {fmt_p(row['p_holm'])[2:]}, r = {fmt_num(row['r'], leading_zero=False)}, "
            f"rank-biserial = {fmt_num(row['rank_biserial'])}, d = {fmt_num(row['cohens_d'])}).")


def _outcome_sentence(table: pd.DataFrame, condition: str) -> str:
    outcomes = designed_outcomes(table, condition)
    where = "All sessions" if condition == ALL else condition_label(condition)
    parts = [f"expressed: {', '.join(outcomes['yes']) or 'none'}"]
    if outcomes["direction_only"]:
        parts.append("in the designed direction but not significant after Holm: "
                     + ", ".join(outcomes["direction_only"]))
    parts.append(f"not expressed: {', '.join(outcomes['no']) or 'none'}")
    if outcomes["opposite"]:
        parts.append(f"the opposite of the design: {', '.join(outcomes['opposite'])}")
    if outcomes["untested"]:
        parts.append(f"not testable (no data in a group): {', '.join(outcomes['untested'])}")
    return f"{where} — designed differences {'; '.join(parts)}."


def manipulation_sentences(table: pd.DataFrame) -> list[str]:
    """Which designed differences were (not) expressed, per condition, then each designed contrast pooled."""
    if table.empty:
        return [NO_DATA]
    conditions = [c for c in ordered_conditions(table["condition"]) if c != ALL]
    out = [_outcome_sentence(table, c) for c in (ALL, *conditions)]
    designed = table[(table["condition"] == ALL) & (table["expected"] != "")]
    out += [contrast_sentence(row) for _, row in designed.iterrows()]
    return out


def caption(table: pd.DataFrame) -> str:
    """The section's caption: how to read the table, then what it says."""
    if table.empty:
        return NO_DATA
    return " ".join([CAPTION, *manipulation_sentences(table)])


def summary_sentence(table: pd.DataFrame) -> str:
    """One line for "Results at a glance"."""
    if table.empty:
        return "Manipulation check: no behaviour data."
    outcomes = designed_outcomes(table, ALL)
    n = sum(len(v) for v in outcomes.values())
    return (f"Manipulation check (all sessions, Holm p < {fmt_num(ALPHA, 2, leading_zero=False)}): "
            f"{len(outcomes['yes'])} of {n} designed behaviour differences expressed"
            + (f" ({', '.join(outcomes['yes'])})" if outcomes["yes"] else "")
            + f", {len(outcomes['direction_only'])} more in the designed direction without significance.")
