"""``eval_generator [--json] [--model-dir DIR]``: held-out accuracy of the trained generator.

Thin wrapper: the logic is cognition.generator.evaluate.evaluate.
"""

from __future__ import annotations

import json
from pathlib import Path

from django.core.management.base import BaseCommand, CommandError, CommandParser

from cognition.generator.cli import eval_generator
from cognition.generator.errors import GeneratorError
from cognition.generator.evaluate import format_table
from cognition.generator.heldout import format_heldout


class Command(BaseCommand):
    help = ("Per-parameter accuracy and exact match of the Personality Generator on held-out "
            "personality vectors, held-out template paraphrases and the hand-written held-out "
            "phrasings of tests/data/generator_heldout.toml (by modality, language, misses).")

    def add_arguments(self, parser: CommandParser) -> None:
        parser.add_argument("--json", action="store_true", help="print one JSON object")
        parser.add_argument("--model-dir", type=Path, default=None,
                            help="trained model directory (default var/models/generator/)")

    def handle(self, *args: object, **options: object) -> None:
        try:
            result = eval_generator(model_dir=options["model_dir"])  # type: ignore[arg-type]
        except GeneratorError as exc:
            raise CommandError(str(exc)) from exc
        if options["json"]:
            self.stdout.write(json.dumps(result))
            return
        self.stdout.write(format_table(result))
        if result.get("heldout"):
            self.stdout.write(format_heldout(result["heldout"]))  # type: ignore[arg-type]
        if not result["mapping_current"]:
            self.stdout.write("warning: mapping.toml changed since training; "
                              "run `python manage.py train_generator`")
