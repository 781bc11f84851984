"""Mooring dynamics benchmark: the three-line OC4-DeepCwind system (prototype, thesis
Table V.10), every fairlead moved with the platform in surge (8 m, period 20 s), 600 s.

moorfsi (ANCF, implicit generalised-alpha) against MoorDyn (lumped mass, explicit), in
one run, each at the coarsest of its settings whose tension amplitude stays within 1 %
of its own finest setting (calibrated here on line 1 over 100 s).  Prints wall times,
real-time factor and the ratio; ``--json PATH`` writes

    {"wall_s": {"moorfsi": .., "moordyn": ..}, "ratio_moordyn_over_moorfsi": ..,
     "realtime_factor_moorfsi": .., ...}

"Tension amplitude" is the first-harmonic amplitude of line 1's fairlead tension.
Times are medians of ``--repeat`` runs on one core (set OMP/numba threads to 1).
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import tempfile
from pathlib import Path

os.environ.setdefault("NUMBA_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")

import numpy as np  # noqa: E402

from moorfsi.analysis import first_harmonic  # noqa: E402
from moorfsi.validation.oc4_moordyn import HARMONIC_SAMPLES, oc4_input, run_moordyn, run_moorfsi  # noqa: E402

PERIOD = 20.0
# (segments, dtM) for MoorDyn and (elements, step) for moorfsi, cheapest first; last = finest
MOORDYN_LADDER = [(10, 4e-3), (20, 2e-3), (40, 1e-3), (80, 5e-4)]
MOORFSI_LADDER = [(10, 0.4), (10, 0.2), (20, 0.4), (20, 0.2), (20, 0.1), (40, 0.1), (80, 0.05)]


def amplitude(t, y, t_from):
    """First-harmonic tension amplitude (N) over the last two periods (the peak-to-peak
    of the raw series is dominated by snap spikes in the slack phase)."""
    return first_harmonic(t, y, PERIOD, t_from, 2, resample=HARMONIC_SAMPLES).amplitude


def calibrate(tmp: Path, duration: float):
    """Coarsest setting of each code within 1 % of its finest (line 1, `duration` s)."""
    rows = {"moordyn": [], "moorfsi": []}
    for segments, dtm in MOORDYN_LADDER:
        path = oc4_input(tmp / f"md_{segments}.dat", segments, dtm)
        t, y, _, wall = run_moordyn(path, PERIOD, duration, dt=0.05)
        rows["moordyn"].append(((segments, dtm), amplitude(t, y[:, 0], duration - 2 * PERIOD), wall))
    for elements, step in MOORFSI_LADDER:
        path = oc4_input(tmp / f"mf_{elements}.dat", elements, 1e-3)
        t, y, _, wall = run_moorfsi(path, PERIOD, duration, step)
        rows["moorfsi"].append(((elements, step), amplitude(t, y[:, 0], duration - 2 * PERIOD), wall))
    chosen = {}
    for code, table in rows.items():
        reference = table[-1][1]
        ok = [r for r in table if abs(r[1] - reference) / reference <= 0.01]
        chosen[code] = min(ok, key=lambda r: r[2])
    return rows, chosen


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", type=Path, help="write the results here")
    parser.add_argument("--duration", type=float, default=600.0, help="simulated time (s)")
    parser.add_argument("--repeat", type=int, default=3, help="timed runs per code (median)")
    parser.add_argument("--calibration", type=float, default=100.0, help="calibration run length (s)")
    args = parser.parse_args(argv)
    with tempfile.TemporaryDirectory() as tmp_name:
        tmp = Path(tmp_name)
        rows, chosen = calibrate(tmp, args.calibration)
        print("calibration (line 1, %g s): setting, tension amplitude (N), wall (s)" % args.calibration)
        for code, table in rows.items():
            for setting, amp, wall in table:
                mark = "  <- chosen" if setting == chosen[code][0] else ""
                print(f"  {code:8s} {str(setting):14s} {amp:12.1f} {wall:8.3f}{mark}")
        (segments, dtm), (elements, step) = chosen["moordyn"][0], chosen["moorfsi"][0]
        md_path = oc4_input(tmp / "md3.dat", segments, dtm, n_lines=3)
        mf_path = oc4_input(tmp / "mf3.dat", elements, 1e-3, n_lines=3)
        walls = {"moordyn": [], "moorfsi": []}
        amps = {}
        for _ in range(args.repeat):
            t, y, _, wall = run_moordyn(md_path, PERIOD, args.duration, dt=0.05, n_lines=3)
            walls["moordyn"].append(wall)
            amps["moordyn"] = amplitude(t, y[:, 0], args.duration - 2 * PERIOD)
            t, y, _, wall = run_moorfsi(mf_path, PERIOD, args.duration, step, n_lines=3)
            walls["moorfsi"].append(wall)
            amps["moorfsi"] = amplitude(t, y[:, 0], args.duration - 2 * PERIOD)
    wall = {k: statistics.median(v) for k, v in walls.items()}
    result = {
        "wall_s": wall,
        "ratio_moordyn_over_moorfsi": wall["moordyn"] / wall["moorfsi"],
        "realtime_factor_moorfsi": args.duration / wall["moorfsi"],
        "realtime_factor_moordyn": args.duration / wall["moordyn"],
        "simulated_s": args.duration,
        "settings": {"moordyn": {"segments": segments, "dtM_s": dtm, "coupling_dt_s": 0.05},
                     "moorfsi": {"elements": elements, "step_s": step}},
        "line1_tension_amplitude_N": amps,
        "repeats": args.repeat,
    }
    print(f"\n3 lines, {args.duration:g} s, median of {args.repeat}:")
    print(f"  {'code':8s} {'setting':22s} {'wall (s)':>9s} {'x real time':>12s}")
    print(f"  {'moorfsi':8s} {f'{elements} el., dt {step} s':22s} {wall['moorfsi']:9.3f} "
          f"{result['realtime_factor_moorfsi']:12.1f}")
    print(f"  {'moordyn':8s} {f'{segments} seg., dtM {dtm} s':22s} {wall['moordyn']:9.3f} "
          f"{result['realtime_factor_moordyn']:12.1f}")
    print(f"  ratio moordyn / moorfsi = {result['ratio_moordyn_over_moorfsi']:.2f}")
    if args.json:
        args.json.write_text(json.dumps(result, indent=2) + "\n")
    return result


if __name__ == "__main__":
    main()
