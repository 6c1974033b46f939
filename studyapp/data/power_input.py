"""Selectors: the power analysis' inputs (the study's shape and its effects) from stored rows.

The shape is the study's own schedule: each condition's counterbalanced rows rebuilt from the
study's personalities and the condition's seed exactly as the study created them
(``design.schedule.build_schedule`` is prefix-stable, so the first rows *are* the stored ones and
larger simulated samples continue the same balanced blocks). Effects come from the paper's
cited cells or from the study's own sessions, read through ``report_input``; ``power_run`` puts
them together for the command and the dashboard job.
"""

from __future__ import annotations

from collections.abc import Sequence

from cognition.seeds import derived_seed
from studyapp.data.analysis import ReportInput
from studyapp.data.analysis.power import (
    EffectModel,
    PowerDesign,
    PowerResult,
    Progress,
    check_inputs,
    estimate_effects,
    paper_effects,
    power_analysis,
)
from studyapp.data.analysis.schema import CONDITIONS
from studyapp.data.report_input import report_input
from studyapp.design import schedule
from studyapp.models import Study

EFFECT_SOURCES: tuple[str, ...] = ("paper", "pilot", "data")
SOURCE_LABELS = {"pilot": "pilot", "data": "collected (non-pilot)"}


def paper_design(*, participants: int, seed: int) -> PowerDesign:
    """The paper's schedule (12 two-trait personalities, 3 sessions) in both conditions, seeded per
    condition; for the benchmark and tests that have no stored study."""
    return PowerDesign(rows={
        condition: [[p.weights for p in row.personalities] for row in schedule.build_schedule(
            personalities=schedule.paper_personalities(), sessions_per_participant=3,
            participants=participants, seed=derived_seed(seed, condition))]
        for condition in CONDITIONS})


def power_design(*, study: Study, participants: int) -> PowerDesign:
    """Each condition's first ``participants`` schedule rows as (c, e, a) weights per session."""
    specs = [schedule.SchedulePersonality(label=p.label, c=p.w_c, e=p.w_e, a=p.w_a)
             for p in study.personalities.all()]
    rows = {}
    for condition in study.conditions.order_by("order", "key"):
        built = schedule.build_schedule(
            personalities=specs, sessions_per_participant=study.sessions_per_participant,
            participants=participants, seed=derived_seed(study.seed, study.slug, condition.key),
            allow_repeats=study.sessions_per_participant > len(specs),
        )
        rows[condition.key] = [[p.weights for p in row.personalities] for row in built]
    return PowerDesign(rows=rows)


def power_effects(*, study: Study, effects: str, within_r: float | None = None) -> EffectModel:
    """The effect model of ``effects`` (one of EFFECT_SOURCES) for ``study``."""
    if effects == "paper":
        return paper_effects(within_r=within_r)
    full = report_input(study=study, include_pilot=True)
    pilot = full.scores_wide["pilot"].astype(bool)
    keep = pilot if effects == "pilot" else ~pilot
    data = ReportInput(scores_wide=full.scores_wide[keep].reset_index(drop=True),
                       responses_long=full.responses_long, codes=full.codes, study=full.study,
                       seed=full.seed, include_pilot=True)
    return estimate_effects(data, source=SOURCE_LABELS[effects], within_r=within_r)


def power_run(*, study: Study, effects: str, participants: Sequence[int], simulations: int,
              alpha: float, target: float, within_r: float | None, seed: int,
              progress: Progress | None = None) -> PowerResult:
    """The power analysis of ``study`` as the command and the dashboard job run it."""
    check_inputs(participants=participants, simulations=simulations, alpha=alpha, target=target,
                 within_r=within_r)
    model = power_effects(study=study, effects=effects, within_r=within_r)
    return power_analysis(model, power_design(study=study, participants=max(participants)),
                          participants=participants, simulations=simulations, alpha=alpha,
                          target=target, seed=seed, progress=progress)
