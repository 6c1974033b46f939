"""The robot's recorded placements, resampled to a few points each: the export's ``paths.csv``.

The report's Fig. 4-style plot and a researcher's own plots need the shape of every placement
(where the arm went before the grasp and while carrying), not every 20 Hz sample: each phase is
resampled to a fixed number of points, linearly in time, so a study's paths stay a small file
and placements of different durations line up on the same normalised progress axis.
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator, Mapping, Sequence
from typing import Any

from studyapp.data.analysis.schema import APPROACH_SAMPLES, CARRY_SAMPLES
from studyapp.data.behaviour import PLACEMENTS

Point = tuple[float, float, float]
TraceRow = tuple[str, float, float, float, float]  # phase, progress 0..1, x, y, z


def resample(points: Sequence[Point], samples: int) -> list[Point]:
    """``samples`` points evenly spaced in time along ``points`` (linear between stored samples)."""
    if not points:
        return []
    if len(points) == 1 or samples < 2:
        return [points[0]] * max(samples, 1)
    out = []
    last = len(points) - 1
    for k in range(samples):
        at = k * last / (samples - 1)
        i = min(int(at), last - 1)
        f = at - i
        a, b = points[i], points[i + 1]
        out.append((a[0] + (b[0] - a[0]) * f, a[1] + (b[1] - a[1]) * f, a[2] + (b[2] - a[2]) * f))
    return out


def placement_trace(path: Mapping[str, Any]) -> list[TraceRow]:
    """One placement's approach (start → grasp) and carry (grasp → release), resampled; [] without marks."""
    points: list[Point] = [(float(p[0]), float(p[1]), float(p[2])) for p in path.get("points") or ()]
    marks = path.get("marks") or {}
    grasp, release = marks.get("grasp"), marks.get("release")
    if len(points) < 2 or grasp is None or release is None:
        return []
    gi, ri = int(grasp[0]), int(release[0])
    g: Point = (float(grasp[1]), float(grasp[2]), float(grasp[3]))
    r: Point = (float(release[1]), float(release[2]), float(release[3]))
    phases = (("approach", [*points[:gi], g], APPROACH_SAMPLES), ("carry", [g, *points[gi:ri], r], CARRY_SAMPLES))
    rows: list[TraceRow] = []
    for phase, section, samples in phases:
        for k, (x, y, z) in enumerate(resample(section, samples)):
            rows.append((phase, k / (samples - 1), x, y, z))
    return rows


def placement_paths(events: Iterable[tuple[str, Mapping[str, Any]]]
                    ) -> Iterator[tuple[int, Mapping[str, Any], Mapping[str, Any]]]:
    """(placement number, action payload, path payload) of each stored placement path, in order.

    A path belongs to the action stored just before it (the same pairing the behaviour measures use).
    """
    last: Mapping[str, Any] = {}
    n = 0
    for kind, payload in events:
        if kind == "action":
            last = payload
        elif kind == "path" and payload.get("action") in PLACEMENTS and payload.get("action") == last.get("action"):
            n += 1
            yield n, last, payload
