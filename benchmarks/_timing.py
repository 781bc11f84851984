"""Timing helpers shared by the benchmark scripts (run them from the repository root or
from benchmarks/: the scripts put this folder on sys.path)."""

from __future__ import annotations

import statistics
import time


def time_it(function, repeats: int) -> float:
    """Median wall time (s) of ``function()`` over ``repeats`` runs."""
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        function()
        times.append(time.perf_counter() - start)
    return statistics.median(times)
