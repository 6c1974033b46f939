"""The one percentile of every benchmark figure: numpy's linear method (type 7)."""

from __future__ import annotations

import random

import numpy as np
import pytest

from cognition.percentile import percentile


def test_matches_numpy_linear_on_random_samples():
    rng = random.Random(5)
    for n in (1, 2, 7, 20, 101):
        values = [rng.expovariate(1.0) for _ in range(n)]
        for q in (0.0, 0.5, 0.95, 1.0):
            assert percentile(values, q) == pytest.approx(float(np.percentile(values, q * 100, method="linear")))


def test_interpolates_between_ranks():
    assert percentile([1.0, 2.0, 3.0, 4.0], 0.5) == 2.5
    assert percentile([10.0, 20.0], 0.95) == pytest.approx(19.5)


def test_empty_is_zero_and_q_is_a_fraction():
    assert percentile([], 0.95) == 0.0
    with pytest.raises(ValueError):
        percentile([1.0], 95)
