"""Poles of the CEA traits, derived from the stored weights (never from the label text).

The weights are the ground truth of what the robot displayed; deriving poles from them
keeps the report right for any personality set, not only the paper's twelve.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import pandas as pd

# Paper order (Tables 2–5 list Extroversion, Agreeableness, Conscientiousness).
TRAITS: tuple[str, ...] = ("E", "A", "C")
TRAIT_SCORE: Mapping[str, str] = {
    "E": "extraversion",
    "A": "agreeableness",
    "C": "conscientiousness",
}
WEIGHT_COLUMN: Mapping[str, str] = {"C": "w_c", "E": "w_e", "A": "w_a"}
# Same threshold as cognition.personality.Personality.poles(): |w| >= 1/3 is a pole.
POLE_THRESHOLD = 1.0 / 3.0
POLE_ORDER: tuple[str, ...] = ("HE", "LE", "HA", "LA", "HC", "LC")


def pole_column(trait: str) -> str:
    """Name of the derived column holding a trait's pole ("HE", "LE" or "")."""
    return f"pole_{trait}"


def combination_column(trait: str) -> str:
    """Name of the derived column naming the other traits' poles, e.g. "HC" or "HC+LA"."""
    return f"combo_{trait}"


def low_high(trait: str) -> tuple[str, str]:
    """The (low, high) pole names of a trait: G1 and G2 of the paper's Table 2."""
    return f"L{trait}", f"H{trait}"


def pole_trait(pole: str) -> str:
    """The trait letter of a pole name ("HE" -> "E")."""
    return pole[1:]


def with_poles(scores: pd.DataFrame) -> pd.DataFrame:
    """A copy of ``scores`` with ``pole_<T>`` and ``combo_<T>`` columns for each trait."""
    out = scores.copy()
    for trait in ("C", "E", "A"):
        w = out[WEIGHT_COLUMN[trait]].astype(float).to_numpy()
        low, high = low_high(trait)
        out[pole_column(trait)] = np.select(
            [w >= POLE_THRESHOLD, w <= -POLE_THRESHOLD], [high, low], default=""
        )
    for trait in TRAITS:
        first, second = (out[pole_column(t)].astype(str) for t in ("C", "E", "A") if t != trait)
        combo = first.str.cat(second, sep="+").str.strip("+")
        out[combination_column(trait)] = combo.where(combo != "", "neutral")
    return out
