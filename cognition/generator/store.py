"""Where a trained generator lives and how to tell one exists, without importing torch.

`default_generator` must decide "model or rules?" cheaply at dispatcher start-up, so the
directory layout is defined here, apart from the model code.
"""

from __future__ import annotations

import os
from pathlib import Path

PROJECT_ROOT: Path = Path(__file__).resolve().parents[2]
#: The installation's data directory (the same PERSONALAB_VAR_DIR the Django settings read), so a
#: private stack — a test run, a benchmark — has its own model and never the researcher's.
VAR_DIR: Path = Path(os.environ.get("PERSONALAB_VAR_DIR", PROJECT_ROOT / "var"))
DEFAULT_MODEL_DIR: Path = VAR_DIR / "models" / "generator"

#: Files a complete model directory holds (written by `train.train`).
MANIFEST_FILE = "generator.json"      # config: label schema, encoder shape, mapping version
WEIGHTS_FILE = "model.safetensors"    # encoder + heads
METRICS_FILE = "metrics.json"
CARD_FILE = "MODEL_CARD.md"
TOKENIZER_DIR = "tokenizer"

#: On-disk format written by `train.train`: 1 = heads only, 2 = + the modality head (issue 18).
#: The loader reads every format in READABLE_FORMATS and refuses others with a retrain message.
MODEL_FORMAT = 2
READABLE_FORMATS: frozenset[int] = frozenset({1, 2})


def resolve_model_dir(model_dir: Path | None) -> Path:
    """The given directory, or var/models/generator/ under the project root."""
    return Path(model_dir) if model_dir is not None else DEFAULT_MODEL_DIR


def model_available(model_dir: Path | None = None) -> bool:
    """True when a training run finished writing into the directory (manifest + weights)."""
    directory = resolve_model_dir(model_dir)
    return (directory / MANIFEST_FILE).is_file() and (directory / WEIGHTS_FILE).is_file()
