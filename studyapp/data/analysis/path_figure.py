"""The paper's Fig. 4 from the record: the robot's placements as they were stored, HE vs LE, HA vs LA, HC vs LC.

Drawn from ``paths`` (the export's paths.csv) of the analysed sessions, grouped by pole as Table 2
groups them: a side view (height over the normalised progress of a pick-and-place, the paper's
amplitude) and a view of the carry from above (distance from the straight line over time, its directness).
matplotlib's object API on Agg, as ``figures``; sessions are picked in a fixed order, so the PNG
is the same for the same data.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
from matplotlib.axes import Axes
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.lines import Line2D

from studyapp.data.analysis.poles import TRAIT_SCORE, TRAITS, low_high, pole_column
from studyapp.data.analysis.schema import MIN_CARRY_M, SCORE_LABELS, SESSION_KEY

PATH_FIGURE_NAME = "figure_paths.png"
SESSIONS_PER_POLE = 4
COLOURS = {"high": "#d62728", "low": "#1f77b4"}
GRID = np.linspace(0.0, 1.0, 25)
PLACEMENT_KEY = [*SESSION_KEY, "placement"]
CAPTION = (
    f"Figure 4 (recorded). The robot's placements as stored, low vs high pole of each trait: every "
    f"placement of up to {SESSIONS_PER_POLE} analysed sessions per pole (thin) and the pole's mean over "
    f"all its analysed sessions (thick). Top: height of the end effector above the grasp point over the "
    f"normalised progress of a pick-and-place (0-1 approach to the grasp, 1-2 carry to the release). "
    f"Bottom: the carry seen from above, distance from the straight grasp-to-release line over its "
    f"normalised time."
)


Placement = dict[str, np.ndarray]  # carry (bool), progress, x, y, z of one placement, in time order


def _side(pl: Placement) -> tuple[np.ndarray, np.ndarray]:
    """(progress 0..2, height above the grasp point) of one placement."""
    if not pl["carry"].any():
        return np.array([]), np.array([])
    grasp_z = pl["z"][np.argmax(pl["carry"])]
    return pl["progress"] + pl["carry"], pl["z"] - grasp_z


def _top(pl: Placement) -> tuple[np.ndarray, np.ndarray]:
    """(time progress of the carry, distance from the straight grasp→release line) of one placement.

    Over time, not over the distance along the line: an indirect carry may double back, and its
    deviation must still average with the others on one axis.
    """
    carry = pl["carry"]
    xy = np.column_stack([pl["x"], pl["y"]])[carry]
    if len(xy) < 2:
        return np.array([]), np.array([])
    d = xy[-1] - xy[0]
    length = float(np.hypot(*d))
    if length < MIN_CARRY_M:
        return np.array([]), np.array([])
    rel = xy - xy[0]
    return pl["progress"][carry], np.abs(rel[:, 0] * d[1] - rel[:, 1] * d[0]) / length


def _placements(paths: pd.DataFrame) -> list[Placement]:
    """Each placement's points as arrays (one sort, then split: pandas per group is slow for thousands)."""
    ordered = paths.assign(carry=paths["phase"] == "carry").sort_values(
        [*PLACEMENT_KEY, "carry", "progress"], kind="mergesort")
    starts = np.flatnonzero(~ordered.duplicated(PLACEMENT_KEY).to_numpy())
    columns = {"carry": ordered["carry"].to_numpy(bool),
               **{c: pd.to_numeric(ordered[c], errors="coerce").to_numpy(float) for c in ("progress", "x", "y", "z")}}
    bounds = [*starts, len(ordered)]
    return [{c: v[a:b] for c, v in columns.items()} for a, b in zip(bounds, bounds[1:], strict=False)]


def _draw_pole(axes: tuple[Axes, Axes], paths: pd.DataFrame, colour: str) -> int:
    """Thin lines for the first sessions' placements, the mean over all on the grid; returns placements."""
    shown = paths[list(SESSION_KEY)].drop_duplicates().head(SESSIONS_PER_POLE)
    few = paths.merge(shown, on=list(SESSION_KEY))
    views = (_side, _top)
    for ax, view in zip(axes, views, strict=True):
        for pl in _placements(few):
            x, y = view(pl)
            ax.plot(x, y, color=colour, lw=0.6, alpha=0.35)
    placements = _placements(paths)
    for ax, view, grid in zip(axes, views, (np.concatenate([GRID, 1 + GRID]), GRID), strict=True):
        curves = [np.interp(grid, x, y) for x, y in map(view, placements) if len(x) > 1 and np.all(np.diff(x) >= 0)]
        if curves:
            ax.plot(grid, np.mean(curves, axis=0), color=colour, lw=2.4)
    return len(placements)


def path_figure(paths: pd.DataFrame | None, sessions: pd.DataFrame) -> Figure:
    """Three columns (E, A, C), two rows (side view, carry from above), low vs high pole overlaid."""
    fig = Figure(figsize=(13, 6.4))
    fig.subplots_adjust(left=0.06, right=0.99, top=0.93, bottom=0.08, wspace=0.12, hspace=0.28)
    FigureCanvasAgg(fig)
    grid = fig.subplots(2, len(TRAITS), sharey="row")
    keyed = (paths.merge(sessions[[*SESSION_KEY, *(pole_column(t) for t in TRAITS)]], on=list(SESSION_KEY))
             if paths is not None and len(paths) and len(sessions) else None)
    for i, trait in enumerate(TRAITS):
        side, top = grid[0, i], grid[1, i]
        handles = []
        for kind, pole in zip(("low", "high"), low_high(trait), strict=True):
            mine = keyed[keyed[pole_column(trait)] == pole] if keyed is not None else None
            n = _draw_pole((side, top), mine, COLOURS[kind]) if mine is not None and len(mine) else 0
            handles.append(Line2D([], [], color=COLOURS[kind], lw=2.4, label=f"{pole} ({n} placements)"))
        if keyed is None:
            side.text(0.5, 0.5, "no recorded paths", transform=side.transAxes, ha="center")
        side.set_title(f"{SCORE_LABELS[TRAIT_SCORE[trait]]}: {' vs '.join(reversed(low_high(trait)))}")
        side.axvline(1.0, color="#999999", lw=0.8, ls=":")
        side.set_xlabel("progress (0-1 approach, 1-2 carry)")
        top.set_xlabel("progress of the carry (time)")
        side.legend(handles=handles, fontsize=8, frameon=False, loc="best")
        for ax in (side, top):
            ax.grid(alpha=0.3)
    grid[0, 0].set_ylabel("height above grasp (m)")
    grid[1, 0].set_ylabel("distance from straight line (m)")
    return fig
