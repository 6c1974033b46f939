"""One percentile definition for every benchmark figure.

numpy's "linear" method, i.e. Hyndman & Fan type 7 (the default of numpy, R and Excel's
PERCENTILE.INC), so a p95 means the same everywhere: in the cognition, generator and planner
benches, the live-session bench and the load tests.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np


def percentile(values: Sequence[float], q: float) -> float:
    """The ``q`` quantile of ``values`` (``q`` a fraction in [0, 1], e.g. 0.95 for p95).

    Linear interpolation between the closest ranks (numpy ``method="linear"``); an empty input
    gives 0.0 so a benchmark that measured nothing reports 0 instead of failing.
    """
    if not 0.0 <= q <= 1.0:
        raise ValueError(f"q must be a fraction in [0, 1], got {q!r}")
    if len(values) == 0:
        return 0.0
    return float(np.percentile(values, q * 100, method="linear"))
