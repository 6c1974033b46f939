"""`python -m robot.demo --personality "C=0,E=1,A=-1" --out DIR`: scripted actions, CSV + plots.

Runs a short scripted game for the personality (trajectory.csv: t, x, y, z, action) and, like the
paper's Fig. 4, one 3D plot per trait comparing the end-effector paths of its two poles (negative
pole green, positive red) under the same script and seed. Parameters come from the fine-tuned
Personality Generator when one is trained (as in a study), else from the rule-based mapping it
learns (``--rules`` forces the mapping); summary.json says which.
"""

from __future__ import annotations

import argparse
import csv
import json
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from cognition.actions import CATALOGUE, get_action  # noqa: E402
from cognition.generator import RuleBasedGenerator, default_generator  # noqa: E402
from cognition.parameters import ParameterGenerator  # noqa: E402
from cognition.personality import TRAITS, Personality  # noqa: E402
from robot.embodiment import PyBulletEmbodiment, TrajectorySample  # noqa: E402

ROBOT_CELLS = (4, 0, 8, 2, 6)
HUMAN_CELLS = (1, 3, 5, 7)
TASK_VARIANT = {"LC": "pick_place_wrong"}  # how the robot places its own blocks
HUMAN_VARIANT = {"LA": "replace_human"}  # the disagreeable robot takes the human's turn
POLE_NAMES = {"C": ("LC", "HC"), "E": ("LE", "HE"), "A": ("LA", "HA")}
CSV_HEADER = ("t", "x", "y", "z", "action")


@dataclass(frozen=True)
class Step:
    """One scripted move: a robot action, or the human placing a block."""

    action_id: str  # catalogue id, or "human_place"
    robot_turn: bool = True


def pole_gestures(pole: str) -> tuple[str, ...]:
    """The pole's non-verbal Table 1 actions, in catalogue order."""
    return tuple(a.id for a in CATALOGUE.values()
                 if a.pole == pole and a.kind == "motivational" and not a.verbal)


def script_for(personality: Personality, *, quick: bool = False) -> list[Step]:
    """Alternate turns with each pole's gestures in between (a short, fixed game)."""
    poles = personality.poles()
    task = next((TASK_VARIANT[p] for p in poles if p in TASK_VARIANT), "pick_place_precise")
    human = next((HUMAN_VARIANT[p] for p in poles if p in HUMAN_VARIANT), "human_place")
    gestures = [g for p in poles for g in pole_gestures(p)]
    steps = [Step(task), Step(human, robot_turn=False)]
    if gestures:
        steps.insert(1, Step(gestures[0]))
    if quick:
        return steps
    steps += [Step(task), Step(human, robot_turn=False), Step(task)]
    for k, g in enumerate(gestures[1:], start=1):
        steps.insert(min(len(steps), 2 + 2 * k), Step(g))
    return steps


def run_script(body: PyBulletEmbodiment, personality: Personality, generator: ParameterGenerator,
               steps: Sequence[Step], seed: int) -> list[TrajectorySample]:
    """Execute a script from a reset and return the recorded end-effector path."""
    body.reset(seed)
    occupied: set[int] = set()
    for step in steps:
        if step.action_id == "human_place" or not step.robot_turn:
            cell = next(c for c in HUMAN_CELLS if c not in occupied)
            if step.action_id == "human_place":
                body.place_human_block(cell)
                occupied.add(cell)
                continue
        elif get_action(step.action_id).places_block:
            cell = next(c for c in ROBOT_CELLS if c not in occupied)
        else:
            cell = None
        action = get_action(step.action_id)
        params = generator.parameters(personality, action.description)
        result = body.perform(action, params, cell=cell, colour="R")
        if result.placed_cell is not None:
            occupied.add(result.placed_cell)
    return list(body.trajectory)


def write_csv(samples: Sequence[TrajectorySample], path: Path) -> None:
    """trajectory.csv: t, x, y, z, action (simulated seconds, metres, world frame)."""
    with path.open("w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(CSV_HEADER)
        for s in samples:
            writer.writerow((f"{s.t:.4f}", f"{s.x:.5f}", f"{s.y:.5f}", f"{s.z:.5f}", s.action))


def _board_outline(ax: plt.Axes, body: PyBulletEmbodiment) -> None:
    lay = body.layout
    half = 1.5 * lay.cell_size
    cx, cy = lay.board_centre
    for k in range(4):
        off = -half + k * lay.cell_size
        ax.plot([cx - half, cx + half], [cy + off] * 2, [lay.board_top] * 2, color="0.6", lw=0.6)
        ax.plot([cx + off] * 2, [cy - half, cy + half], [lay.board_top] * 2, color="0.6", lw=0.6)


def plot_paths(paths: dict[str, tuple[Sequence[TrajectorySample], str]], title: str,
               body: PyBulletEmbodiment, path: Path) -> None:
    """3D end-effector paths, one colour per label (the paper's Fig. 4 style)."""
    fig = plt.figure(figsize=(6.4, 5.2), dpi=110)
    ax = fig.add_subplot(projection="3d")
    _board_outline(ax, body)
    for label, (samples, colour) in paths.items():
        ax.plot([s.x for s in samples], [s.y for s in samples], [s.z for s in samples],
                color=colour, lw=1.2, label=label)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_zlabel("z [m]")
    ax.set_title(title)
    ax.legend(loc="upper left")
    ax.view_init(elev=28, azim=-60)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def run_demo(personality: Personality, out: Path, *, seed: int = 0, quick: bool = False,
             generator: ParameterGenerator | None = None) -> dict[str, object]:
    """Write trajectory.csv, personality.png and trait_{C,E,A}.png into `out`."""
    out.mkdir(parents=True, exist_ok=True)
    gen = generator or default_generator()
    body = PyBulletEmbodiment(seed=seed)
    body.setup()
    summary: dict[str, object] = {"personality": personality.as_text(), "seed": seed,
                                  "generator": "rules" if isinstance(gen, RuleBasedGenerator) else "model"}
    try:
        main = run_script(body, personality, gen, script_for(personality, quick=quick), seed)
        write_csv(main, out / "trajectory.csv")
        plot_paths({personality.label: (main, "tab:blue")}, f"{personality.as_text()}", body,
                   out / "personality.png")
        summary["duration_s"] = main[-1].t if main else 0.0
        for trait in TRAITS:
            low, high = POLE_NAMES[trait]
            runs = {}
            for pole, weight, colour in ((low, -1.0, "tab:green"), (high, 1.0, "tab:red")):
                pers = Personality(**{k.lower(): (weight if k == trait else 0.0) for k in TRAITS})
                runs[pole] = (run_script(body, pers, gen, script_for(pers, quick=quick), seed),
                              colour)
                summary[f"duration_{pole}_s"] = runs[pole][0][-1].t
            plot_paths(runs, f"{trait}: {low} (green) vs {high} (red)", body,
                       out / f"trait_{trait}.png")
    finally:
        body.close()
    (out / "summary.json").write_text(json.dumps(summary, indent=2))
    return summary


def main(argv: Sequence[str] | None = None) -> int:
    """CLI entry point."""
    parser = argparse.ArgumentParser(prog="python -m robot.demo", description=__doc__)
    parser.add_argument("--personality", required=True, help='e.g. "C=0,E=1,A=-1"')
    parser.add_argument("--out", required=True, type=Path, help="output directory")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--quick", action="store_true", help="a three-step script (for tests)")
    parser.add_argument("--rules", action="store_true", help="use the rule-based mapping, not the trained model")
    args = parser.parse_args(argv)
    summary = run_demo(Personality.parse(args.personality), args.out, seed=args.seed,
                       quick=args.quick, generator=RuleBasedGenerator() if args.rules else None)
    print(json.dumps(summary))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
