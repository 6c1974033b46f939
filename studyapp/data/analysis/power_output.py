"""A power analysis as files and text: the power curve (PNG), power.csv, power.json, a summary.

Separate from ``power`` so the simulation stays free of matplotlib and file layout; the command
and the dashboard job write the same files through :func:`write_power`.
"""

from __future__ import annotations

import io
import json
from pathlib import Path

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from studyapp.data.analysis.power import FAMILY_LABELS, PowerResult

POWER_FILES: tuple[str, ...] = ("power.csv", "power.json", "power_curve.png")
FIGURE_DPI = 150


def power_curve_png(result: PowerResult) -> bytes:
    """One panel per family (Holm within it): power against participants per condition, with the
    Monte Carlo interval as a band and the target as a dashed line."""
    families = [f for f in FAMILY_LABELS if (result.table["family"] == f).any()]
    fig = Figure(figsize=(5.0 * len(families), 5.4))
    FigureCanvasAgg(fig)
    axes = fig.subplots(1, len(families), squeeze=False)[0]
    for ax, family in zip(axes, families, strict=True):
        part = result.table[result.table["family"] == family]
        for test, rows in part.groupby("test", sort=False):
            x = rows["participants"].to_numpy()
            line, = ax.plot(x, rows["power"].to_numpy(), marker="o", label=str(test))
            ax.fill_between(x, rows["power_low"].to_numpy(), rows["power_high"].to_numpy(),
                            color=line.get_color(), alpha=0.15, linewidth=0)
        ax.axhline(result.target, color="0.3", linestyle="--", linewidth=1)
        ax.set_ylim(0, 1.02)
        ax.set_xticks(np.asarray(result.participants))
        ax.set_xlabel("participants per condition")
        ax.set_ylabel(f"power (Holm, alpha = {result.alpha:g})")
        ax.set_title(FAMILY_LABELS[family], fontsize=10)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.16), frameon=False)
    fig.suptitle(f"Power by simulation ({result.simulations} studies per size; effects: "
                 f"{result.model.source}; r = {result.model.within_r:.2f})", fontsize=10)
    fig.tight_layout()
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=FIGURE_DPI)
    return buffer.getvalue()


def summary_lines(result: PowerResult) -> list[str]:
    """The table a researcher reads in a terminal: power [interval] per test and size."""
    sizes = list(result.participants)
    lines = [f"Power under Holm (alpha {result.alpha:g}), {result.simulations} simulated studies per "
             f"size; effects: {result.model.source}; within-participant r {result.model.within_r:.2f}; "
             f"sessions excluded {result.model.exclusion_rate:.1%}",
             f"{'test':58s}" + "".join(f"{f'N={n}':>20s}" for n in sizes)]
    for family, label in FAMILY_LABELS.items():
        part = result.table[result.table["family"] == family]
        if part.empty:
            continue
        lines.append(label)
        for test, rows in part.groupby("test", sort=False):
            cells = [f"{r.power:.2f} [{r.power_low:.2f}, {r.power_high:.2f}]"
                     for r in rows.itertuples()]
            lines.append(f"  {str(test):56s}" + "".join(f"{c:>20s}" for c in cells))
    lines.append(f"Smallest N per condition reaching {result.target:.0%} (Table 2):")
    for test, n in result.smallest_n.items():
        lines.append(f"  {test:70s} {n if n is not None else f'not reached by {max(sizes)}'}")
    return lines


def write_power(result: PowerResult, out_dir: Path) -> list[Path]:
    """power.csv, power.json and power_curve.png in ``out_dir`` (created)."""
    out_dir.mkdir(parents=True, exist_ok=True)
    paths = [out_dir / name for name in POWER_FILES]
    result.table.to_csv(paths[0], index=False)
    paths[1].write_text(json.dumps(result.to_json(), indent=2), encoding="utf-8")
    paths[2].write_bytes(power_curve_png(result))
    return paths
