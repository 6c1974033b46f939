"""The manipulation check: what the robot actually did in a session, from its stored events only.

A researcher asks "did the robot express the designed personality?". The answer must come from
the record, not from what the robot was told to do, so every measure is computed from stored
``action`` and ``path`` events (the arm's end-effector path, sampled at 20 Hz):

- speed: peak and mean end-effector speed of the placements (path length ÷ duration), m/s;
- height: pre-grasp and post-grasp height above the grasp point (the paper's amplitude), m —
  the highest point of the path directly above the grasped block (within 1 cm horizontally)
  before the grasp, and after it while carrying;
- straightness: the carry's horizontal path length ÷ the straight horizontal distance from grasp
  to release (1 = direct; the paper's indirect trajectories are larger). Horizontal, so the lift
  height (amplitude) does not count as indirectness; carries shorter than 2 cm (re-centring a
  block) are left out;
- counts: actions, motivational actions by pole, replacements, wrong placements, verbal actions;
- speech: mean volume of the verbal actions (low 1, mid 2, high 3) and their style tags.

The text embodiment records no path: those sessions have the counts and empty path measures.
"""

from __future__ import annotations

import math
from collections import Counter
from collections.abc import Iterable, Mapping, Sequence
from typing import Any

from cognition.personality import POLES
from studyapp.data.analysis.schema import MIN_CARRY_M
from studyapp.models import Session, SessionEvent

PLACEMENTS = frozenset({"pick_place_precise", "pick_place_wrong", "replace_human"})
VOLUME_CODE = {"low": 1, "mid": 2, "high": 3}
ABOVE_BLOCK_M = 0.01

PATH_MEASURES: tuple[str, ...] = (
    "peak_speed", "mean_speed", "pre_grasp_height", "post_grasp_height", "straightness",
)
COUNT_MEASURES: tuple[str, ...] = (
    "n_actions", "n_placements", "n_paths", *(f"n_motivational_{p}" for p in POLES), "n_replacements",
    "n_wrong_placements", "n_verbal",
)
MEASURES: tuple[str, ...] = (*COUNT_MEASURES, *PATH_MEASURES, "speech_volume", "style_tags")

#: how the dashboard names each measure (unit in brackets)
LABELS: Mapping[str, str] = {
    "n_actions": "Actions", "n_placements": "Placements", "n_paths": "Stored arm paths",
    **{f"n_motivational_{p}": f"Motivational actions for {p}" for p in POLES},
    "n_replacements": "Replacements of the human", "n_wrong_placements": "Wrong placements",
    "n_verbal": "Verbal actions", "peak_speed": "Peak end-effector speed (m/s)",
    "mean_speed": "Mean end-effector speed (m/s)", "pre_grasp_height": "Pre-grasp height (m)",
    "post_grasp_height": "Post-grasp height (m)", "straightness": "Path straightness (length ÷ direct)",
    "speech_volume": "Speech volume (low 1 … high 3)", "style_tags": "Language-style tags",
}

Point = Sequence[float]


def _distance(a: Point, b: Point, dims: int = 3) -> float:
    return math.sqrt(sum((a[i] - b[i]) ** 2 for i in range(dims)))


def _length(points: Sequence[Point], dims: int = 3) -> float:
    return sum(_distance(a, b, dims) for a, b in zip(points, points[1:], strict=False))


def _mean(values: Sequence[float]) -> float | None:
    return sum(values) / len(values) if values else None


def placement_measures(path: Mapping[str, Any]) -> dict[str, float | None]:
    """Speed, heights and straightness of one stored placement path (a ``path`` event payload)."""
    points: list[Point] = [tuple(p) for p in path.get("points") or ()]
    hz = float(path.get("hz") or 0.0)
    out: dict[str, float | None] = dict.fromkeys(PATH_MEASURES)
    if len(points) < 2 or hz <= 0:
        return out
    steps = [_distance(a, b) * hz for a, b in zip(points, points[1:], strict=False)]
    out["peak_speed"] = max(steps)
    out["mean_speed"] = _length(points) * hz / (len(points) - 1)
    marks = path.get("marks") or {}
    grasp, release = marks.get("grasp"), marks.get("release")
    if grasp is None:
        return out
    gi, g = int(grasp[0]), tuple(grasp[1:])

    def height(section: Sequence[Point]) -> float | None:
        above = [p[2] for p in section if _distance(p, g, 2) < ABOVE_BLOCK_M]
        return max(above) - g[2] if above else None

    out["pre_grasp_height"] = height(points[:gi])
    if release is None:
        return out
    ri, r = int(release[0]), tuple(release[1:])
    out["post_grasp_height"] = height(points[gi:ri])
    direct = _distance(g, r, 2)
    if direct >= MIN_CARRY_M:
        out["straightness"] = _length([g, *points[gi:ri], r], 2) / direct
    return out


def behaviour_measures(events: Iterable[tuple[str, Mapping[str, Any]]]) -> dict[str, Any]:
    """One session's measures from its stored (kind, payload) events, in order (MEASURES keys)."""
    counts: Counter[str] = Counter()
    per_placement: dict[str, list[float]] = {name: [] for name in PATH_MEASURES}
    volumes: list[int] = []
    tags: Counter[str] = Counter()
    last_action = ""
    for kind, payload in events:
        if kind == "action":
            last_action = str(payload.get("action") or "")
            counts["n_actions"] += 1
            counts["n_placements"] += last_action in PLACEMENTS
            counts["n_replacements"] += last_action == "replace_human"
            counts["n_wrong_placements"] += last_action == "pick_place_wrong"
            if payload.get("role") == "motivational" and payload.get("pole") in POLES:
                counts[f"n_motivational_{payload['pole']}"] += 1
            if payload.get("verbal"):
                counts["n_verbal"] += 1
                params = payload.get("params") or {}
                if params.get("volume") in VOLUME_CODE:
                    volumes.append(VOLUME_CODE[params["volume"]])
                tags.update(params.get("language_style") or ())
        elif kind == "path":
            counts["n_paths"] += 1
            if payload.get("action") in PLACEMENTS and payload.get("action") == last_action:
                for name, value in placement_measures(payload).items():
                    if value is not None:
                        per_placement[name].append(value)
    out: dict[str, Any] = {name: counts[name] for name in COUNT_MEASURES}
    peaks = per_placement["peak_speed"]
    out["peak_speed"] = max(peaks) if peaks else None
    for name in PATH_MEASURES[1:]:
        out[name] = _mean(per_placement[name])
    out["speech_volume"] = _mean([float(v) for v in volumes])
    out["style_tags"] = ";".join(f"{tag}:{n}" for tag, n in sorted(tags.items(), key=lambda kv: (-kv[1], kv[0])))
    return out


def rounded(measures: Mapping[str, Any], digits: int = 4) -> dict[str, Any]:
    """For files and pages: floats to `digits` places, missing measures as empty strings."""
    return {k: ("" if v is None else round(v, digits) if isinstance(v, float) else v) for k, v in measures.items()}


def session_behaviour(*, session: Session) -> dict[str, Any]:
    """The measures of a session's current attempt, read from its stored events."""
    rows = SessionEvent.objects.filter(session=session, attempt=session.attempt,
                                       kind__in=("action", "path")).order_by("seq")
    return behaviour_measures(rows.values_list("kind", "payload").iterator())


def session_behaviour_table(*, session: Session) -> list[tuple[str, Any]]:
    """(label, value) rows for the session page; a measure the record cannot give shows "–"."""
    measures = rounded(session_behaviour(session=session), 3)
    return [(LABELS[name], measures[name] if measures[name] != "" else "–") for name in MEASURES]
