"""Behaviour and recorded paths that follow the design, for a synthetic study: the bench and tests.

A generated study has ratings but no robot; the manipulation check and its figure still need timing
and testing at the paper's scale, so each session gets measures and placement paths whose poles
differ as designed (HE faster and higher, LA and LC less direct, LA replaces, LC misplaces), with
seeded noise. Never used for a real study's report.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from studyapp.data.analysis.path_figure import PLACEMENT_KEY
from studyapp.data.analysis.poles import with_poles
from studyapp.data.analysis.schema import APPROACH_SAMPLES, CARRY_SAMPLES, PATHS_COLUMNS, SESSION_KEY

PLACEMENTS_PER_SESSION = 8
APPROACH, CARRY = np.linspace(0, 1, APPROACH_SAMPLES), np.linspace(0, 1, CARRY_SAMPLES)


def synthetic_behaviour(scores_wide: pd.DataFrame, *, seed: int = 0) -> pd.DataFrame:
    """One behaviour row per session (the behaviour.csv measures the check contrasts)."""
    s = with_poles(scores_wide)
    rng = np.random.default_rng(seed)
    n = len(s)
    he, la, lc = (s.pole_E == "HE").to_numpy(), (s.pole_A == "LA").to_numpy(), (s.pole_C == "LC").to_numpy()
    speaking = (s.condition == "speaking").to_numpy()
    out = s[list(SESSION_KEY)].copy()
    out["peak_speed"] = 0.26 + 0.07 * he + rng.normal(0, 0.02, n)
    out["mean_speed"] = 0.10 + 0.02 * he + rng.normal(0, 0.01, n)
    out["pre_grasp_height"] = 0.09 + 0.06 * he + rng.normal(0, 0.01, n)
    out["post_grasp_height"] = 0.08 + 0.06 * he + rng.normal(0, 0.01, n)
    out["straightness"] = 1.03 + 0.1 * la + 0.08 * lc + rng.normal(0, 0.02, n)
    out["n_actions"] = 20 + rng.integers(0, 5, n) + 2 * la
    for pole in ("HC", "LC", "HE", "LE", "HA", "LA"):
        mine = (s[f"pole_{pole[1]}"] == pole).to_numpy()
        out[f"n_motivational_{pole}"] = np.where(mine, rng.integers(2, 8, n), 0)
    out["n_replacements"] = np.where(la, rng.integers(1, 4, n), 0)
    out["n_wrong_placements"] = np.where(lc, rng.integers(2, 6, n), 0)
    out["n_verbal"] = np.where(speaking, rng.integers(3, 9, n), 0)
    out["speech_volume"] = np.where(speaking, 1.6 + 0.9 * he + rng.normal(0, 0.2, n), np.nan)
    return out


def synthetic_paths(behaviour: pd.DataFrame, *, seed: int = 0) -> pd.DataFrame:
    """paths.csv rows: each session's placements as arcs whose height and sideways bulge follow its measures."""
    rng = np.random.default_rng(seed)
    frames = []
    for row in behaviour.itertuples(index=False):
        for placement in range(1, PLACEMENTS_PER_SESSION + 1):
            start = rng.uniform(0.25, 0.45, 2)
            grasp, release = rng.uniform(0.3, 0.6, 2), rng.uniform(0.3, 0.6, 2)
            bulge = (row.straightness - 1.0) * float(np.hypot(*(release - grasp)))
            normal = np.array([-(release - grasp)[1], (release - grasp)[0]])
            normal = normal / (np.hypot(*normal) or 1.0)
            approach_xy = start + np.outer(APPROACH, grasp - start)
            carry_xy = grasp + np.outer(CARRY, release - grasp) + np.outer(np.sin(np.pi * CARRY) * bulge, normal)
            z = np.concatenate([0.02 + (0.2 - 0.02) * (1 - APPROACH) + row.pre_grasp_height * np.sin(np.pi * APPROACH),
                                0.02 + row.post_grasp_height * np.sin(np.pi * CARRY)])
            xy = np.vstack([approach_xy, carry_xy])
            frames.append(pd.DataFrame({
                "participant": row.participant, "session_index": row.session_index, "placement": placement,
                "action": "pick_place_precise", "pole": "",
                "phase": ["approach"] * len(APPROACH) + ["carry"] * len(CARRY),
                "progress": np.concatenate([APPROACH, CARRY]), "x": xy[:, 0], "y": xy[:, 1], "z": z,
            }))
    paths = pd.concat(frames, ignore_index=True) if frames else pd.DataFrame(columns=list(PATHS_COLUMNS))
    return paths.sort_values(PLACEMENT_KEY, kind="mergesort")[list(PATHS_COLUMNS)]
