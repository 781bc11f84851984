"""Catenary speed: moorfsi (single-line API and batched numba path) against MoorPy's
``catenary`` on the same 10,000 random single-segment lines, in one run.

    python benchmarks/catenary.py [--lines 10000] [--repeats 3] [--json PATH]

Prints a table of median wall time per line and writes JSON with the keys
``per_line_us`` ({"moorfsi", "moorpy", ...}) and ``ratio_moorpy_over_moorfsi``
(MoorPy time / moorfsi single-line time).  Accuracy is reported beside the timing: the
largest tension difference between the two codes, relative to the fairlead tension, over
the lines where both are valid (see tests/test_catenary_moorpy.py for the two classes of
lines where MoorPy is wrong; they are excluded from the accuracy figure, not the timing).
"""

from __future__ import annotations

import argparse
import os
import platform
import sys
import warnings
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _timing import time_it, write_json  # noqa: E402

os.environ.setdefault("PYTHONBREAKPOINT", "0")


def make_lines(n: int, seed: int = 7):
    """Random lines mixing partly grounded, fully lifted, taut and slack configurations."""
    rng = np.random.default_rng(seed)
    L = 10 ** rng.uniform(1, 3, n)
    w = 10 ** rng.uniform(0, 3.3, n)
    EA = 10 ** rng.uniform(5, 10, n)
    Z = L * rng.uniform(0.05, 0.9, n)
    chord_max = np.sqrt(L**2 - Z**2)
    mode = rng.integers(0, 4, n)
    X = np.where(mode == 0, (L - Z) + rng.uniform(0.02, 0.98, n) * (chord_max - (L - Z)),
        np.where(mode == 1, chord_max * rng.uniform(0.98, 1.0, n),
        np.where(mode == 2, np.sqrt((L * (1 + 10 ** rng.uniform(-5, -2.5, n))) ** 2 - Z**2),
                 (L - Z) * rng.uniform(0.0, 0.999, n))))
    mu = np.where(rng.random(n) < 0.5, 0.0, rng.uniform(0, 1, n))
    return X, Z, L, w, EA, mu


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--lines", type=int, default=10_000)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--json", help="write the results to this JSON file")
    args = parser.parse_args()

    from moorpy.Catenary import catenary

    from moorfsi.mooring.catenary import Segment, solve_line, solve_lines

    X, Z, L, w, EA, mu = make_lines(args.lines)
    n = args.lines
    # warm up the numba kernels (compilation is not timed)
    solve_line(X[0], Z[0], [Segment(L[0], w[0], EA[0])], seabed_friction=mu[0])
    solve_lines(X[:10], Z[:10], L[:10], w[:10], EA[:10], mu[:10])
    solve_lines(X[:10], Z[:10], L[:10], w[:10], EA[:10], mu[:10], parallel=False)

    ours = {}

    def moorfsi_single():
        for k in range(n):
            ours[k] = solve_line(X[k], Z[k], [Segment(L[k], w[k], EA[k])], seabed_friction=mu[k])

    theirs = {}

    def moorpy(tol):
        def run():
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                for k in range(n):
                    try:
                        theirs[k] = catenary(X[k], Z[k], L[k], EA[k], w[k], CB=mu[k], Tol=tol,
                                             MaxIter=500)
                    except Exception:  # noqa: BLE001 - a failure is reported, not timed away
                        theirs[k] = None
        return run

    t_single = time_it(moorfsi_single, args.repeats)
    t_batch = time_it(lambda: solve_lines(X, Z, L, w, EA, mu), args.repeats)
    t_batch_serial = time_it(lambda: solve_lines(X, Z, L, w, EA, mu, parallel=False),
                             args.repeats)
    t_moorpy_default = time_it(moorpy(1e-6), args.repeats)
    failures_default = sum(v is None for v in theirs.values())
    t_moorpy_tight = time_it(moorpy(1e-12), args.repeats)
    failures_tight = sum(v is None for v in theirs.values())

    # accuracy against the tight MoorPy run
    differences = []
    for k in range(n):
        result = theirs.get(k)
        if result is None or result[4]["ProfileType"] == -1:
            continue
        fAH, fAV, fBH, fBV, _ = result
        sol = ours[k]
        if fAV < -1e-9 * sol.fairlead_tension_magnitude:
            continue
        mine = np.array([*sol.fairlead_tension, *sol.anchor_tension])
        differences.append(np.max(np.abs(mine - np.array([-fBH, -fBV, fAH, fAV])))
                           / sol.fairlead_tension_magnitude)

    per_line = {
        "moorfsi": t_single / n * 1e6,
        "moorfsi_batched": t_batch / n * 1e6,
        "moorfsi_batched_1thread": t_batch_serial / n * 1e6,
        "moorpy": t_moorpy_default / n * 1e6,
        "moorpy_tol_1e-12": t_moorpy_tight / n * 1e6,
    }
    result = {
        "lines": n,
        "repeats": args.repeats,
        "per_line_us": per_line,
        "ratio_moorpy_over_moorfsi": per_line["moorpy"] / per_line["moorfsi"],
        "ratio_moorpy_over_moorfsi_batched_1thread": per_line["moorpy"]
        / per_line["moorfsi_batched_1thread"],
        "accuracy": {"lines_compared": len(differences),
                     "max_rel_tension_difference": float(np.max(differences)),
                     "median_rel_tension_difference": float(np.median(differences)),
                     "moorpy_failures_tol_1e-6": failures_default,
                     "moorpy_failures_tol_1e-12": failures_tight},
        "machine": {"python": platform.python_version(), "processor": platform.processor(),
                    "cores": os.cpu_count()},
    }
    print(f"catenary benchmark: {n} lines, median of {args.repeats} runs")
    print(f"{'solver':34s} {'us per line':>12s} {'MoorPy / this':>14s}")
    for key, value in per_line.items():
        print(f"{key:34s} {value:12.2f} {per_line['moorpy'] / value:14.1f}")
    acc = result["accuracy"]
    print(f"accuracy vs MoorPy (Tol 1e-12), {acc['lines_compared']} lines: max relative "
          f"difference {acc['max_rel_tension_difference']:.2e}, median "
          f"{acc['median_rel_tension_difference']:.2e}; MoorPy failures: "
          f"{acc['moorpy_failures_tol_1e-6']} (Tol 1e-6), {acc['moorpy_failures_tol_1e-12']} "
          "(Tol 1e-12)")
    write_json(args.json, result)


if __name__ == "__main__":
    main()
