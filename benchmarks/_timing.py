"""Timing helpers shared by the benchmark scripts (run them from the repository root or
from benchmarks/: the scripts put this folder on sys.path)."""

from __future__ import annotations

import json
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


def write_json(path, result: dict) -> None:
    """Write a benchmark's result to ``path`` (indented JSON), if one is given, and say so."""
    if path:
        with open(path, "w") as handle:
            json.dump(result, handle, indent=2)
        print(f"wrote {path}")
