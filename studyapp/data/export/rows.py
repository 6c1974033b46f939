"""Export rows: each function yields the rows of one file, read from stored data only.

Pilot participants and excluded sessions are left out unless asked for, and flagged (``pilot``,
``excluded``) when included. Writers (CSV, SPSS, zip) never compute anything.
"""

from __future__ import annotations

import json
from collections import Counter
from collections.abc import Iterator
from dataclasses import dataclass
from datetime import datetime
from typing import Any

from django.db.models import Prefetch, QuerySet

from questionnaires.models import Answer, Response
from studyapp.data.behaviour import behaviour_measures, rounded
from studyapp.data.path_trace import placement_paths, placement_trace
from studyapp.models import CodeAssignment, Participant, Session, SessionEvent, Study

BFI = "bfi10"
GODSPEED = "godspeed"
OPEN = "open_impression"
AUTO_EXCLUSIONS = ("attention_check", "speed_flag")


@dataclass(frozen=True)
class ExportOptions:
    """What the researcher asked to include."""

    include_pilot: bool = False
    include_excluded: bool = False


def _iso(value: datetime | None) -> str:
    return value.isoformat() if value else ""


def _participants(study: Study, options: ExportOptions) -> QuerySet[Participant]:
    qs = (study.participants.exclude(status=Participant.Status.ERASED)
          .select_related("condition").order_by("created_at", "id"))
    return qs if options.include_pilot else qs.filter(pilot=False)


def _sessions(study: Study, options: ExportOptions) -> QuerySet[Session]:
    qs = (
        Session.objects.filter(participant__study=study)
        .select_related("participant__condition", "personality")
        .prefetch_related(Prefetch("questionnaire_responses", queryset=Response.objects.order_by("id")))
        .order_by("participant__created_at", "participant__id", "index")
    )
    return qs if options.include_pilot else qs.filter(participant__pilot=False)


def exclusion_reasons(responses: list[Response]) -> list[str]:
    """Why a session is out of the analysis: failed attention check, speeding, or by hand."""
    reasons = []
    if any(r.attention_ok is False for r in responses):
        reasons.append("attention_check")
    if any(r.speed_flag for r in responses):
        reasons.append("speed_flag")
    if any(r.excluded for r in responses):
        reasons.append("manual")
    return reasons


def participants_rows(study: Study, options: ExportOptions) -> Iterator[dict[str, Any]]:
    """participants.csv"""
    for p in _participants(study, options):
        yield {
            "participant": p.code, "condition": p.condition.key, "pilot": p.pilot,
            "consent_at": _iso(p.consent_at), "age": p.age if p.age is not None else "",
            "gender": p.gender, "robot_experience": p.robot_experience, "status": p.status,
            "panel_id": p.panel_id,
        }


def _action_counts(session: Session) -> Counter[str]:
    counts: Counter[str] = Counter()
    events = SessionEvent.objects.filter(session=session, attempt=session.attempt, kind="action")
    for payload in events.values_list("payload", flat=True):
        counts["n_actions"] += 1
        counts["n_motivational"] += payload.get("role") == "motivational"
        counts["n_wrong_placements"] += payload.get("action") == "pick_place_wrong"
        counts["n_replacements"] += payload.get("action") == "replace_human"
    return counts


def sessions_rows(study: Study, options: ExportOptions) -> Iterator[dict[str, Any]]:
    """sessions.csv"""
    for s in _sessions(study, options):
        counts = _action_counts(s)
        yield {
            "participant": s.participant.code, "session_index": s.index, "personality": s.personality.label,
            "w_c": s.personality.w_c, "w_e": s.personality.w_e, "w_a": s.personality.w_a,
            "status": s.status, "started_at": _iso(s.started_at), "ended_at": _iso(s.ended_at), "seed": s.seed,
            **{k: counts[k] for k in ("n_actions", "n_motivational", "n_wrong_placements", "n_replacements")},
        }


def _completed(study: Study, options: ExportOptions) -> Iterator[tuple[Session, list[Response], list[str]]]:
    for s in _sessions(study, options).filter(status=Session.Status.COMPLETED):
        responses = [r for r in s.questionnaire_responses.all() if r.status == Response.Status.SUBMITTED]
        reasons = exclusion_reasons(responses)
        if reasons and not options.include_excluded:
            continue
        yield s, responses, reasons


def responses_long_rows(study: Study, options: ExportOptions) -> Iterator[dict[str, Any]]:
    """responses_long.csv — rated items only; the open answer is in scores_wide.open_text."""
    for s, responses, _ in _completed(study, options):
        for r in responses:
            if r.instrument == OPEN:
                continue
            for a in Answer.objects.filter(response=r, value__isnull=False).order_by("position"):
                yield {
                    "participant": s.participant.code, "session_index": s.index, "instrument": r.instrument,
                    "item": a.item_id, "position": a.position, "value": a.value,
                    "answered_at": _iso(a.answered_at), "ms_on_item": a.ms_on_item,
                }


def scores_wide_rows(study: Study, options: ExportOptions) -> Iterator[dict[str, Any]]:
    """scores_wide.csv — one row per completed session."""
    for s, responses, reasons in _completed(study, options):
        by_instrument = {r.instrument: r for r in responses}
        bfi = by_instrument.get(BFI)
        godspeed = by_instrument.get(GODSPEED)
        open_answer = by_instrument.get(OPEN)
        bfi_scores = (bfi.scores or {}) if bfi else {}
        gs_scores = (godspeed.scores or {}) if godspeed else {}
        open_text = ""
        if open_answer is not None:
            open_text = next((a.text for a in open_answer.answers.all()), "")
        yield {
            "participant": s.participant.code, "condition": s.participant.condition.key,
            "session_index": s.index, "personality": s.personality.label,
            "w_c": s.personality.w_c, "w_e": s.personality.w_e, "w_a": s.personality.w_a,
            "pilot": s.participant.pilot,
            "attention_ok": bfi.attention_ok if bfi and bfi.attention_ok is not None else "",
            "excluded": bool(reasons), "exclusion_reason": ";".join(reasons),
            **{k: bfi_scores.get(k, "") for k in
               ("extraversion", "agreeableness", "conscientiousness", "emotional_stability", "openness")},
            **{f"godspeed_{k}": gs_scores.get(k, "") for k in
               ("anthropomorphism", "animacy", "likeability", "perceived_intelligence", "perceived_safety")},
            "open_text": open_text, "speed_flag": any(r.speed_flag for r in responses),
            "dropped_out": s.participant.status == Participant.Status.DROPPED_OUT,
        }


def events_rows(study: Study, options: ExportOptions) -> Iterator[dict[str, Any]]:
    """events.csv — every stored event of the sessions' current attempts, in order."""
    for s in _sessions(study, options):
        for e in SessionEvent.objects.filter(session=s).order_by("seq").iterator():
            p = e.payload or {}
            yield {
                "participant": s.participant.code, "session_index": s.index, "t": e.t, "kind": e.kind,
                "action": p.get("action") or "", "pole": p.get("pole") or "", "role": p.get("role") or "",
                "payload": json.dumps(p, sort_keys=True, ensure_ascii=False),
            }


def behaviour_rows(study: Study, options: ExportOptions) -> Iterator[dict[str, Any]]:
    """behaviour.csv — what the robot did in each played session (the manipulation check)."""
    for s in _sessions(study, options):
        rows = SessionEvent.objects.filter(session=s, attempt=s.attempt, kind__in=("start", "action", "path"))
        events = list(rows.order_by("seq").values_list("kind", "payload"))
        start = next((payload for kind, payload in events if kind == "start"), None)
        if start is None:
            continue  # never played: nothing to measure
        yield {
            "participant": s.participant.code, "condition": s.participant.condition.key,
            "session_index": s.index, "personality": s.personality.label,
            "w_c": s.personality.w_c, "w_e": s.personality.w_e, "w_a": s.personality.w_a,
            "pilot": s.participant.pilot, "status": s.status, "embodiment": start.get("embodiment", ""),
            "pole_rule": start.get("pole_rule", ""), "memory_persistence": start.get("memory_persistence", ""),
            "memory_from": start.get("memory_from") or "",
            "self_correction": start.get("self_correction", ""), "dominance_rule": start.get("dominance_rule", ""),
            **rounded(behaviour_measures(events)),
        }


def paths_rows(study: Study, options: ExportOptions) -> Iterator[dict[str, Any]]:
    """paths.csv — each placement's recorded end-effector path, resampled (``path_trace``; Fig. 4)."""
    for s in _sessions(study, options):
        rows = SessionEvent.objects.filter(session=s, attempt=s.attempt, kind__in=("action", "path"))
        for n, action, path in placement_paths(rows.order_by("seq").values_list("kind", "payload").iterator()):
            for phase, progress, x, y, z in placement_trace(path):
                yield {
                    "participant": s.participant.code, "session_index": s.index, "placement": n,
                    "action": path.get("action") or "", "pole": action.get("pole") or "", "phase": phase,
                    "progress": round(progress, 4), "x": round(x, 4), "y": round(y, 4), "z": round(z, 4),
                }


def codes_rows(study: Study, options: ExportOptions) -> Iterator[dict[str, Any]]:
    """codes.csv — thematic codes given to the open answers of the exported sessions."""
    sessions = {s.pk: s for s, _, _ in _completed(study, options)}
    assignments = (
        CodeAssignment.objects.filter(session_id__in=list(sessions))
        .select_related("code__opposite", "coder")
        .order_by("code__code")
    )
    by_session: dict[int, list[CodeAssignment]] = {}
    for a in assignments:
        by_session.setdefault(a.session_id, []).append(a)
    for pk, s in sessions.items():
        for a in by_session.get(pk, []):
            yield {
                "participant": s.participant.code, "session_index": s.index, "code": a.code.code,
                "category": a.code.category, "opposite": a.code.opposite.code if a.code.opposite else "",
                "coder": a.coder.username if a.coder else "", "coded_at": _iso(a.created_at),
            }


FILE_ROWS = {
    "participants.csv": participants_rows,
    "sessions.csv": sessions_rows,
    "responses_long.csv": responses_long_rows,
    "scores_wide.csv": scores_wide_rows,
    "events.csv": events_rows,
    "behaviour.csv": behaviour_rows,
    "paths.csv": paths_rows,
    "codes.csv": codes_rows,
}
