"""Seeds and streams: one definition, stable across processes and releases (stored seeds depend on it)."""

from __future__ import annotations

import hashlib
import subprocess
import sys

from cognition.seeds import derived_seed, stream


def test_derived_seed_is_the_documented_sha256_rule():
    """Stored studies' session seeds were made with this rule; changing it would change their games."""
    digest = hashlib.sha256(b"7|paper|speaking").digest()
    assert derived_seed(7, "paper", "speaking") == int.from_bytes(digest[:8], "big") >> 1
    assert 0 <= derived_seed(7, "paper", "speaking") < 2**63


def test_derived_seed_does_not_depend_on_python_hash_randomisation():
    code = "from cognition.seeds import derived_seed; print(derived_seed(1, 'a', 2))"
    runs = {subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True,
                           env={"PYTHONHASHSEED": str(h), "PATH": ""}).stdout for h in (1, 2)}
    assert runs == {f"{derived_seed(1, 'a', 2)}\n"}


def test_streams_are_reproducible_and_independent():
    a, b = stream(3, "dispatcher"), stream(3, "dispatcher")
    assert [a.random() for _ in range(5)] == [b.random() for _ in range(5)]
    assert stream(3, "dispatcher").random() != stream(3, "prospection").random()
    assert stream(3, "x").random() != stream(4, "x").random()
