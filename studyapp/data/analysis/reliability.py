"""Reliability of each scale from the item-level answers (responses_long).

The paper reports Cronbach's alpha only; for a two-item scale alpha is a poor summary,
so the inter-item r and the Spearman–Brown coefficient (the recommended figure for two
items) are reported beside it. Computed on the analysed sessions, overall and per
condition.
"""

from __future__ import annotations

from collections.abc import Mapping

import pandas as pd

from studyapp.data.analysis import stats
from studyapp.data.analysis.schema import (
    BFI10_INSTRUMENT,
    LIKERT_MAX,
    LIKERT_MIN,
    SESSION_KEY,
    ordered_conditions,
)

RELIABILITY_COLUMNS: tuple[str, ...] = (
    "scale", "condition", "items", "n_items", "n", "alpha", "alpha_ci_low", "alpha_ci_high",
    "inter_item_r", "spearman_brown",
)
ALL_CONDITIONS = "all"


def keyed_items(
    responses: pd.DataFrame,
    sessions: pd.DataFrame,
    scales: Mapping[str, tuple[tuple[str, bool], ...]],
) -> pd.DataFrame:
    """One row per analysed session, one column per item, reverse-keyed items flipped.

    Keeps ``condition`` so reliability can be split by condition.
    """
    key = list(SESSION_KEY)
    items = {item: rev for scale in scales.values() for item, rev in scale}
    resp = responses[responses["instrument"].astype(str) == BFI10_INSTRUMENT]
    resp = resp[resp["item"].astype(str).isin(items)]
    wide = resp.assign(
        participant=resp["participant"].astype(str),
        value=pd.to_numeric(resp["value"], errors="coerce"),
    ).pivot_table(index=key, columns="item", values="value", aggfunc="first")
    for item, reverse in items.items():
        if item not in wide:
            wide[item] = float("nan")
        elif reverse:
            wide[item] = LIKERT_MIN + LIKERT_MAX - wide[item]
    frame = sessions[key + ["condition"]].assign(participant=sessions["participant"].astype(str))
    wide = wide.reset_index()
    wide["session_index"] = wide["session_index"].astype(frame["session_index"].dtype)
    return frame.merge(wide, on=key, how="left")


def reliability_table(
    responses: pd.DataFrame,
    sessions: pd.DataFrame,
    scales: Mapping[str, tuple[tuple[str, bool], ...]],
) -> pd.DataFrame:
    """Alpha (Feldt CI), inter-item r and Spearman–Brown per scale, overall and by condition."""
    keyed = keyed_items(responses, sessions, scales)
    groups = [(ALL_CONDITIONS, keyed)] + [
        (c, keyed[keyed["condition"] == c]) for c in ordered_conditions(keyed["condition"])
    ]
    rows = []
    for scale, spec in scales.items():
        cols = [item for item, _ in spec]
        for condition, part in groups:
            data = part[cols].dropna()
            alpha, lo, hi = stats.cronbach_alpha(data)
            two = len(cols) == 2
            rows.append({
                "scale": scale, "condition": condition, "items": " ".join(cols),
                "n_items": len(cols), "n": len(data), "alpha": alpha,
                "alpha_ci_low": lo, "alpha_ci_high": hi,
                "inter_item_r": stats.pearson_r(data[cols[0]], data[cols[1]]) if two else None,
                "spearman_brown": stats.spearman_brown(data) if two else None,
            })
    return pd.DataFrame(rows, columns=list(RELIABILITY_COLUMNS))
