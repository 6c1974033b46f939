"""The paper's Fig. 5: perceived trait by pole and condition, points hued by combination.

Uses matplotlib's object API on the Agg canvas (no pyplot state, no display), so it
runs inside a Celery worker and in tests alike; jitter is seeded for identical PNGs.
"""

from __future__ import annotations

import io

import numpy as np
import pandas as pd
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.lines import Line2D

from studyapp.data.analysis.poles import (
    TRAIT_SCORE,
    TRAITS,
    combination_column,
    low_high,
    pole_column,
)
from studyapp.data.analysis.schema import SCORE_LABELS, condition_label, ordered_conditions

PALETTE: tuple[str, ...] = (
    "#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f",
)
FIGURE_DPI = 110  # on screen
PRINT_DPI = 300  # in the report: the PDF prints it at this resolution or finer


def boxplot_figure(sessions: pd.DataFrame, *, seed: int = 0) -> Figure:
    """One panel per trait: low/high pole × condition boxes, jittered points by combination."""
    rng = np.random.default_rng(seed)
    fig = Figure(figsize=(13, 4.6))
    fig.subplots_adjust(left=0.05, right=0.99, top=0.92, bottom=0.16, wspace=0.08)
    FigureCanvasAgg(fig)
    axes = fig.subplots(1, len(TRAITS), sharey=True)
    conditions = ordered_conditions(sessions["condition"])
    for ax, trait in zip(np.atleast_1d(axes), TRAITS, strict=True):
        dv, pcol, ccol = TRAIT_SCORE[trait], pole_column(trait), combination_column(trait)
        combos = sorted(c for c in sessions.loc[sessions[pcol] != "", ccol].unique())
        colour = {c: PALETTE[i % len(PALETTE)] for i, c in enumerate(combos)}
        positions, data, ticks = [], [], []
        for ci, condition in enumerate(conditions):
            for pi, pole in enumerate(low_high(trait)):
                x = ci * 2.6 + pi
                part = sessions[(sessions["condition"] == condition) & (sessions[pcol] == pole)]
                values = part[dv].dropna()
                positions.append(x)
                data.append(values.to_numpy())
                ticks.append(pole)
                jitter = rng.uniform(-0.18, 0.18, size=len(part))
                ax.scatter(x + jitter, part[dv], s=16, alpha=0.8, zorder=3,
                           c=[colour.get(c, "#333333") for c in part[ccol]], linewidths=0)
        if positions:
            ax.boxplot(data, positions=positions, widths=0.6, showfliers=False,
                       patch_artist=True, boxprops={"facecolor": "#eeeeee", "alpha": 0.7},
                       medianprops={"color": "black"})
        else:
            ax.text(0.5, 0.5, "no analysed sessions", transform=ax.transAxes, ha="center")
        ax.set_xticks(positions, ticks)
        for ci, condition in enumerate(conditions):
            ax.annotate(condition_label(condition), xy=(ci * 2.6 + 0.5, 0), xytext=(0, -22),
                        xycoords=("data", "axes fraction"), textcoords="offset points",
                        ha="center", va="top", fontsize=9, weight="bold")
        ax.set_title(SCORE_LABELS[dv])
        ax.set_ylim(0.8, 5.9)
        ax.set_yticks([1, 2, 3, 4, 5])
        ax.grid(axis="y", alpha=0.3)
        handles = [Line2D([], [], marker="o", linestyle="", color=colour[c], label=c)
                   for c in combos]
        ax.legend(handles=handles, title="combined with", fontsize=7.5, title_fontsize=7.5,
                  loc="upper center", ncols=max(len(combos), 1), frameon=False,
                  handletextpad=0.2, columnspacing=0.8)
    np.atleast_1d(axes)[0].set_ylabel("perceived trait (1-5)")
    return fig


def png_bytes(fig: Figure, *, dpi: int = FIGURE_DPI) -> bytes:
    """The figure as PNG bytes (matplotlib adds no timestamp to PNGs: reproducible)."""
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi)
    return buf.getvalue()
