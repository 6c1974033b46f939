"""Seeds and random streams: every random choice of a game derives from its one seed.

One definition for headless play, live sessions, pilots and the study design, so "same seed,
same game" never depends on copies staying in step.
"""

from __future__ import annotations

import hashlib
import random


def stream(seed: int, name: str) -> random.Random:
    """An independent, reproducible random stream per component (str seeds hash with SHA-512)."""
    return random.Random(f"{seed}:{name}")


def derived_seed(*parts: object) -> int:
    """A stable 63-bit seed from a base seed and names, independent of Python's hash randomisation."""
    digest = hashlib.sha256("|".join(str(p) for p in parts).encode()).digest()
    return int.from_bytes(digest[:8], "big") >> 1
