"""Which sessions are analysed, and the sample table that says so (and why not).

``excluded`` in scores_wide is authoritative (the researcher may overrule a flag); the
reasons only explain it. Pilot data, and the sessions of participants who dropped out
(the report analyses completers), are out of scope unless the caller asks for them.
"""

from __future__ import annotations

import re

import pandas as pd

from studyapp.data.analysis.poles import with_poles
from studyapp.data.analysis.schema import (
    EXCLUSION_REASONS,
    SCORE_COLUMNS,
    ReportInput,
    ordered_conditions,
)

SAMPLE_COLUMNS: tuple[str, ...] = (
    "condition",
    "participants",
    "sessions",
    "excluded_sessions",
    "excluded_attention_check",
    "excluded_speed_flag",
    "excluded_manual",
    "analysed_participants",
    "analysed_sessions",
    "pilot_sessions",
    "pilot_left_out",
    "dropouts_left_out",
)
TOTAL = "total"
_ALIASES = {
    "attention": "attention_check",
    "attention_check": "attention_check",
    "speed": "speed_flag",
    "speed_flag": "speed_flag",
    "too_fast": "speed_flag",
}


def _truthy(series: pd.Series) -> pd.Series:
    """Booleans from bools, 0/1 or "true"/"false" text (CSV round trips)."""
    if series.dtype == bool:
        return series
    text = series.astype(str).str.strip().str.lower()
    return text.isin(("true", "1", "1.0", "yes", "y", "t"))


def dropped_out(scores: pd.DataFrame) -> pd.Series:
    """Which sessions belong to a participant who dropped out; none in data without the column."""
    if "dropped_out" not in scores:
        return pd.Series(False, index=scores.index)
    return _truthy(scores["dropped_out"])


def in_scope(data: ReportInput) -> pd.DataFrame:
    """The sessions the report speaks about: all, minus pilots and dropouts unless included."""
    scores = data.scores_wide.copy()
    scores["dropped_out"] = dropped_out(scores)
    for col in ("pilot", "attention_ok", "excluded", "speed_flag"):
        scores[col] = _truthy(scores[col])
    reason = scores["exclusion_reason"]
    scores["exclusion_reason"] = reason.astype(object).where(reason.notna(), "").astype(str)
    scores["condition"] = scores["condition"].astype(str)
    if not data.include_pilot:
        scores = scores[~scores["pilot"]]
    if not data.include_dropouts:
        scores = scores[~scores["dropped_out"]]
    return scores.reset_index(drop=True)


def analysed(scope: pd.DataFrame) -> pd.DataFrame:
    """Sessions that enter the statistics, with pole and combination columns."""
    keep = scope[~scope["excluded"]].copy()
    for col in SCORE_COLUMNS:
        keep[col] = pd.to_numeric(keep[col], errors="coerce")
    return with_poles(keep).reset_index(drop=True)


def exclusion_reasons(row: pd.Series) -> tuple[str, ...]:
    """Normalised reasons for one excluded session; falls back on the flags."""
    parts = [p.strip().lower() for p in re.split(r"[;,|]", str(row["exclusion_reason"]))]
    reasons = {_ALIASES.get(p, "manual") for p in parts if p}
    if not reasons:
        if not row["attention_ok"]:
            reasons.add("attention_check")
        if row["speed_flag"]:
            reasons.add("speed_flag")
    return tuple(r for r in EXCLUSION_REASONS if r in reasons) or ("manual",)


def sample_table(data: ReportInput) -> pd.DataFrame:
    """Participants and sessions per condition, exclusions by reason, plus a total row."""
    scope = in_scope(data)
    all_pilot = data.scores_wide[_truthy(data.scores_wide["pilot"])]
    pilot_ok = data.include_pilot | ~_truthy(data.scores_wide["pilot"])
    left_dropouts = data.scores_wide[pilot_ok & dropped_out(data.scores_wide)]
    rows = []
    groups = [(c, scope["condition"] == c) for c in ordered_conditions(scope["condition"])]
    groups.append((TOTAL, pd.Series(True, index=scope.index)))
    for condition, mask in groups:
        part = scope[mask]
        excl = part[part["excluded"]]
        counts = dict.fromkeys(EXCLUSION_REASONS, 0)
        for _, row in excl.iterrows():
            for reason in exclusion_reasons(row):
                counts[reason] += 1
        kept = part[~part["excluded"]]
        pilot_cond, dropout_cond = (
            (frame if condition == TOTAL else frame[frame["condition"].astype(str) == condition])
            for frame in (all_pilot, left_dropouts)
        )
        rows.append(
            {
                "condition": condition,
                "participants": part["participant"].nunique(),
                "sessions": len(part),
                "excluded_sessions": len(excl),
                "excluded_attention_check": counts["attention_check"],
                "excluded_speed_flag": counts["speed_flag"],
                "excluded_manual": counts["manual"],
                "analysed_participants": kept["participant"].nunique(),
                "analysed_sessions": len(kept),
                "pilot_sessions": int(part["pilot"].sum()),
                "pilot_left_out": 0 if data.include_pilot else len(pilot_cond),
                "dropouts_left_out": 0 if data.include_dropouts else len(dropout_cond),
            }
        )
    return pd.DataFrame(rows, columns=list(SAMPLE_COLUMNS))
