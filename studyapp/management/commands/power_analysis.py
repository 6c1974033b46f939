"""``power_analysis STUDY --effects paper|pilot|data --participants N,N,… --simulations K``.

Power of every test of the report's Tables 2–3 (and the paired Wilcoxon) for the study's own
design, by simulating whole studies through the report's tests (``studyapp.data.analysis.power``).
"""

from __future__ import annotations

import json as jsonlib
from pathlib import Path
from typing import Any

from django.core.management.base import BaseCommand, CommandError, CommandParser

from studyapp.data.analysis.power import (
    DEFAULT_ALPHA,
    DEFAULT_TARGET,
    PowerError,
    check_inputs,
    parse_participants,
)
from studyapp.data.analysis.power_output import summary_lines, write_power
from studyapp.data.power_input import EFFECT_SOURCES, power_run
from studyapp.design import selectors
from studyapp.errors import StudyError


class Command(BaseCommand):
    help = ("Power of each test of the report (Tables 2-3 and the paired Wilcoxon) under Holm, for the "
            "study's own schedule and exclusions, by simulating whole studies: power per sample size "
            "with a Monte Carlo interval, a power-curve PNG and the smallest N reaching the target.")

    def add_arguments(self, parser: CommandParser) -> None:
        parser.add_argument("study", help="study slug")
        parser.add_argument("--effects", choices=EFFECT_SOURCES, required=True,
                            help="paper: the paper's Table 2; pilot / data: the study's pilot / real sessions")
        parser.add_argument("--participants", required=True,
                            help="participants per condition, comma-separated (e.g. 24,36,48,72)")
        parser.add_argument("--simulations", type=int, default=1000, help="simulated studies per size")
        parser.add_argument("--alpha", type=float, default=DEFAULT_ALPHA)
        parser.add_argument("--target", type=float, default=DEFAULT_TARGET, help="power to reach")
        parser.add_argument("--within-r", type=float, default=None,
                            help="within-participant correlation (default: estimated, or 0.38 for paper)")
        parser.add_argument("--seed", type=int, default=0)
        parser.add_argument("--json", action="store_true", help="print the result as one JSON object")
        parser.add_argument("--out", type=Path, default=None,
                            help="directory for power.csv, power.json and power_curve.png")

    def handle(self, *args: Any, study: str, effects: str, participants: str, simulations: int,
               alpha: float, target: float, within_r: float | None, seed: int, json: bool,
               out: Path | None, **options: Any) -> None:
        try:
            obj = selectors.study_get(slug=study)
        except StudyError as exc:
            raise CommandError(exc.message) from exc
        if out is not None and out.exists() and not out.is_dir():
            raise CommandError(f"--out {out} is a file; give a directory for the power analysis.")
        try:
            sizes = parse_participants(participants)
            check_inputs(participants=sizes, simulations=simulations, alpha=alpha, target=target,
                         within_r=within_r)
            result = power_run(study=obj, effects=effects, participants=sizes, simulations=simulations,
                               alpha=alpha, target=target, within_r=within_r, seed=seed)
        except PowerError as exc:
            raise CommandError(str(exc)) from exc
        files = write_power(result, out) if out is not None else []
        if json:
            self.stdout.write(jsonlib.dumps(result.to_json()))
            return
        for line in summary_lines(result):
            self.stdout.write(line)
        for path in files:
            self.stdout.write(str(path))
