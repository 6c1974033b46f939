"""The auto-written methods and results paragraphs, every number taken from the tables.

Writing the prose from the same tables the CSVs hold means the text can never disagree
with them after the data change; numbers follow APA style (no leading zero for p and r).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping

import pandas as pd

from studyapp.data.analysis.compute import ReportTables
from studyapp.data.analysis.sample import TOTAL
from studyapp.data.analysis.schema import SCORE_LABELS, condition_label


def fmt_p(p: float) -> str:
    """APA p: "p < .001" or "p = .013"; "p = n/a" when the test could not run."""
    if p is None or not math.isfinite(p):
        return "p = n/a"
    if p < 0.001:
        return "p < .001"
    return "p = " + f"{p:.3f}".replace("0.", ".", 1)


def fmt_num(x: float, digits: int = 2, *, leading_zero: bool = True) -> str:
    """A number to ``digits`` places; "n/a" for NaN; optionally drop the leading zero."""
    if x is None or not math.isfinite(float(x)):
        return "n/a"
    text = f"{float(x):.{digits}f}"
    if not leading_zero:
        text = text.replace("0.", ".", 1)
    return text


def _range(series: pd.Series, digits: int = 2) -> str:
    s = pd.to_numeric(series, errors="coerce").dropna()
    if s.empty:
        return "n/a"
    lo, hi = fmt_num(s.min(), digits), fmt_num(s.max(), digits)
    return lo if lo == hi else f"{lo}–{hi}"


def count(n: int, noun: str, plural: str | None = None) -> str:
    """"1 session", "2 sessions": a report is read by people, so numbers agree with their nouns."""
    return f"{n} {noun if n == 1 else plural or noun + 's'}"


def _per_condition(sample: pd.DataFrame) -> str:
    """"24 Not-Speaking, 24 Speaking": the participants per condition, without the total row."""
    return ", ".join(
        f"{int(row.participants)} {condition_label(str(c))}"
        for c, row in sample.drop(index=TOTAL).iterrows()
    )


def _exclusion_clause(total: pd.Series) -> str:
    """How many sessions were excluded and why; reasons that excluded nothing are left out."""
    reasons = [
        f"{int(total[col])} {label}"
        for col, label in (("excluded_attention_check", "failed attention check"),
                           ("excluded_speed_flag", "answered too fast"),
                           ("excluded_manual", "excluded manually"))
        if int(total[col])
    ]
    n_excl = int(total.excluded_sessions)
    return (f"{count(n_excl, 'session')} {'was' if n_excl == 1 else 'were'} excluded ({'; '.join(reasons)})"
            if n_excl else "no session was excluded")


def _pilot_sentence(total: pd.Series, *, include_pilot: bool) -> str:
    """What happened to pilot sessions; empty when none were left out, so the prose omits it."""
    n_pilot = int(total.pilot_left_out)
    return ("Pilot sessions were included and are flagged in the data." if include_pilot
            else f"{count(n_pilot, 'pilot session')} {'was' if n_pilot == 1 else 'were'} left out."
            if n_pilot else "")


def _reliability_clause(reliability: pd.DataFrame) -> str:
    """Cronbach's α over all conditions, with the two-item alternatives beside it (α alone is
    misleading for two-item scales); a fallback sentence when no α could be computed."""
    rel = reliability[reliability["condition"] == "all"]
    low = rel.loc[rel["alpha"].idxmin()] if rel["alpha"].notna().any() else None
    return (
        f"Cronbach's α was {_range(rel['alpha'])} across scales (lowest: "
        f"{SCORE_LABELS.get(str(low['scale']), low['scale'])}); because every scale has two "
        f"items we also report the inter-item correlation (r = {_range(rel['inter_item_r'])}) "
        f"and the Spearman–Brown coefficient ({_range(rel['spearman_brown'])})"
        if low is not None else "Reliability could not be computed"
    )


#: how the methods paragraph states each robot design choice (analysis never imports studyapp models)
DESIGN_SENTENCES: dict[str, dict[str, str]] = {
    "pole_rule": {
        "weighted": "each action's behavioural parameters came from one of the robot's expressed poles, "
                    "drawn by weighted random choice on the absolute trait weights",
        "catalogue": "a task action's behavioural parameters came from the action's own catalogue pole when "
                     "the robot had that pole, otherwise from a pole drawn by weighted random choice on the "
                     "absolute trait weights",
    },
    "memory_persistence": {
        "participant": "the robot's Episodic Memory of a participant carried over from one of their sessions "
                       "to the next",
        "session": "the robot's Episodic Memory started from the same initial table in every session",
    },
    "self_correction": {
        "at_end": "the robot left the blocks it had itself placed off-centre in sight until the board was full "
                  "and re-centred them then",
        "now": "the robot re-centred a block it had itself placed off-centre straight away",
        "human": "the robot never re-centred the blocks it had itself placed off-centre",
    },
    "dominance_rule": {
        "sum": "the robot placed the first block when its extroversion weight exceeded its agreeableness weight "
               "(ties let the participant start)",
        "sum_robot_ties": "the robot placed the first block when its extroversion weight was at least its "
                          "agreeableness weight",
        "either_pole": "the robot placed the first block when it was extrovert or disagreeable",
        "human_first": "the participant always placed the first block",
    },
}


def design_sentence(design: Mapping[str, str]) -> str:
    """"Robot. …": the design choices that shaped what participants saw; empty when unknown."""
    clauses = [DESIGN_SENTENCES[key][value] for key, value in design.items()
               if value in DESIGN_SENTENCES.get(key, {})]
    return f"Robot. In every session {'; '.join(clauses)}. " if clauses else ""


def dropout_sentence(total: pd.Series, *, include_dropouts: bool) -> str:
    """What happened to the sessions of participants who dropped out (completers by default)."""
    if include_dropouts:
        return "Sessions of participants who dropped out were included and are flagged in the data."
    n_drop = int(total.dropouts_left_out)
    if not n_drop:
        return "No session came from a participant who dropped out."
    return (f"{count(n_drop, 'session')} of participants who dropped out "
            f"{'was' if n_drop == 1 else 'were'} left out (completers only).")


MANIPULATION_METHODS = (
    "Manipulation check. What the robot did was measured from the stored record of each session (the "
    "end effector's path at 20 Hz and the executed actions): peak and mean speed, pre- and post-grasp "
    "height and straightness of its placements, and counts of actions, motivational actions by pole, "
    "replacements, wrong placements and verbal actions, and speech volume; these were compared between "
    "the low and the high pole of each trait with two-sided Mann–Whitney U tests per condition and "
    "pooled (rank-biserial correlation and Cohen's d; Holm over the designed contrasts, and apart over the "
    "others). "
)


def methods_paragraph(tables: ReportTables, versions: dict[str, str], *,
                      include_pilot: bool, min_theme_count: int, design: Mapping[str, str] | None = None,
                      include_dropouts: bool = False) -> str:
    """One paragraph describing sample, robot, measures and analysis with the numbers filled in."""
    sample = tables.sample.set_index("condition")
    total = sample.loc[TOTAL]
    per = _per_condition(sample)
    excl = _exclusion_clause(total)
    pilot = _pilot_sentence(total, include_pilot=include_pilot)
    dropouts = dropout_sentence(total, include_dropouts=include_dropouts)
    alpha_text = _reliability_clause(tables.reliability)
    return (
        f"Participants. {count(int(total.participants), 'participant')} ({per}) completed "
        f"{count(int(total.sessions), 'session')}; {excl}, leaving "
        f"{count(int(total.analysed_sessions), 'session')} from "
        f"{count(int(total.analysed_participants), 'participant')} for analysis. {pilot} {dropouts} "
        f"{design_sentence(design or {})}"
        f"Measures. After each session participants rated the robot on the BFI-10 (observer "
        f"form, 5-point Likert scale); a trait score is the mean of its two items after reverse "
        f"keying. {alpha_text}. "
        f"Analysis. Perceived traits were compared between the low and the high pole of each "
        f"displayed trait with two-sided Mann–Whitney U tests, separately for each condition "
        f"(Table 2), between conditions for each pole (Table 3) and on the other BFI traits "
        f"(Table 5). Effect sizes are r = |Z|/√N and the rank-biserial correlation; p values "
        f"are Holm-adjusted within each table. Because every participant rated both poles of "
        f"each trait, Wilcoxon signed-rank tests on each participant's two ratings are reported "
        f"beside Table 2. One-way ANOVAs tested whether the combination with the other traits "
        f"changed the perception of each pole (Table 4, η²). Open answers were coded "
        f"thematically; codes were counted per pole and condition, each code cancelled against "
        f"its opposite, and themes with at least {min_theme_count} remaining occurrences are "
        f"listed (Table 6). {MANIPULATION_METHODS if not tables.manipulation.empty else ''}"
        f"Computed with Python {versions.get('python')}, scipy "
        f"{versions.get('scipy')}, pingouin {versions.get('pingouin')} and statsmodels "
        f"{versions.get('statsmodels')}."
    ).replace("  ", " ")


def _significant(table: pd.DataFrame, label: Callable[[pd.Series], str],
                 column: str = "p_holm", alpha: float = 0.05) -> str:
    hits = [label(row) for _, row in table.iterrows() if row[column] < alpha]
    return ", ".join(hits) if hits else "none"


def results_sentences(tables: ReportTables) -> list[str]:
    """One sentence per Table 2 row, then one summary line each for Tables 3–5."""
    out = []
    for row in tables.table2.itertuples(index=False):
        out.append(
            f"{condition_label(row.condition)}: perceived {SCORE_LABELS[row.trait]} "
            f"{row.g2} Mdn = {fmt_num(row.g2_median)} (n = {row.g2_n}) vs {row.g1} "
            f"Mdn = {fmt_num(row.g1_median)} (n = {row.g1_n}), U = {fmt_num(row.u, 1)}, "
            f"{fmt_p(row.p)} (Holm {fmt_p(row.p_holm)[2:]}), "
            f"r = {fmt_num(row.r, leading_zero=False)}; paired Wilcoxon W = "
            f"{fmt_num(row.wilcoxon_w, 1)}, {fmt_p(row.wilcoxon_p)}, "
            f"n = {row.wilcoxon_n} pairs."
        )
    t3, t4, t5 = tables.table3, tables.table4, tables.table5
    if not t3.empty:
        out.append("Table 3, poles whose perception differs between conditions (Holm p < .05): "
                   + _significant(t3, lambda r: str(r["pole"])) + ".")
    if not t4.empty:
        out.append("Table 4, poles whose perception depends on the combination with the other "
                   "traits (uncorrected p < .05): "
                   + _significant(t4, lambda r: f"{r['pole']} ({condition_label(r['condition'])})",
                                  column="p") + ".")
    if not t5.empty:
        out.append("Table 5, cross-perceptions (Holm p < .05): " + _significant(
            t5, lambda r: f"{r['g1']}-{r['g2']} on {SCORE_LABELS[r['dependent']]} "
                          f"({condition_label(r['condition'])})") + ".")
    return out

