"""Agreement of two signals sampled at the same times."""

from __future__ import annotations

import numpy as np


def correlation(a, b) -> float:
    """Pearson correlation coefficient (dimensionless, -1 .. 1) of two signals on the same
    times (any units; offsets and scale factors do not count)."""
    return float(np.corrcoef(a, b)[0, 1])


def correlation_error(a, b) -> float:
    """1 - Pearson correlation coefficient of two signals on the same times
    (dimensionless, 0 for signals equal up to an offset and a positive factor; the
    sloshing measure of the thesis, Fig. V.4)."""
    return 1.0 - correlation(a, b)
