"""Mooring dynamics benchmark: the three-line OC4-DeepCwind system (prototype, thesis
Table V.10), every fairlead moved with the platform in surge (8 m, period 20 s), 600 s.

moorfsi (ANCF, implicit generalised-alpha) against MoorDyn (lumped mass, explicit; its default time scheme),
each with its own ladder of discretisations, judged against one common reference:

* every ladder run is the full benchmark (3 lines, ``--duration`` s), timed once;
  MoorDyn climbs, for each segment count, through steps ``dtM = 0.05 s / n`` (so the
  step divides the 0.05 s coupling step exactly) until a run diverges; moorfsi climbs,
  for each element count and generalised-alpha rho_inf (0.8, the default, and 0), through
  its steps until a run diverges;
* accuracy: the first-harmonic amplitude of line 1's fairlead tension over the last two
  periods; the **common reference** is the mean of one fine run of each code (line 1
  alone: the lines are independent, so line 1 of the three-line run is the same
  computation), and the two fine runs' difference is reported;
* each code's setting is the fastest ladder run within ``--tolerance`` (1 %) of the
  common reference; the two chosen settings are then timed ``--repeat`` more times,
  interleaved (MoorDyn, moorfsi, MoorDyn, ...), and the medians give the ratio.

Every run is reported (ladder and repeats).  ``--json PATH`` writes

    {"wall_s": {"moorfsi": .., "moordyn": ..}, "ratio_moordyn_over_moorfsi": ..,
     "realtime_factor_moorfsi": .., "common_reference_amplitude_N": ..,
     "settings": {"moordyn": {chosen.., "ladder": [...], "reference": {...}, "repeats_s": [...]},
                  "moorfsi": {...}}, ...}

Times are wall-clock seconds of the time loops on one core (OMP/numba threads 1).
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # this checkout's moorfsi
os.environ.setdefault("NUMBA_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")

import numpy as np  # noqa: E402

from moorfsi.analysis import first_harmonic  # noqa: E402
from moorfsi.mooring.dynamics import CableDivergenceError  # noqa: E402
from moorfsi.validation.oc4_moordyn import HARMONIC_SAMPLES, oc4_input, run_moordyn, run_moorfsi  # noqa: E402

PERIOD = 20.0
COUPLING_DT = 0.05  # MoorDyn is called every 0.05 s; its dtM divides this step
# MoorDyn: segments -> substeps n per coupling step (dtM = 0.05 / n), climbed until divergence
MOORDYN_LADDER = {10: [25, 12, 10, 9, 8, 7, 6, 5], 20: [25, 12, 10, 9, 8, 7, 6, 5],
                  40: [25, 12, 10, 9, 8, 7]}
MOORDYN_REFERENCE = (80, 100)  # 80 segments, dtM = 5e-4 s
# moorfsi: (elements, rho_inf) -> steps (s), climbed until a run diverges; rho_inf = 0
# damps the unresolved high frequencies (seabed contact) fully, second order all the same
MOORFSI_LADDER = {(10, 0.8): [0.1, 0.2, 0.4, 0.8], (10, 0.0): [0.1, 0.2, 0.4, 0.8],
                  (20, 0.8): [0.2, 0.4, 0.8], (20, 0.0): [0.2, 0.4, 0.8], (40, 0.8): [0.4, 0.8]}
MOORFSI_REFERENCE = (80, 0.05, 0.8)


def amplitude(t, y, t_from):
    """First-harmonic tension amplitude (N) over the last two periods (the peak-to-peak
    of the raw series is dominated by snap spikes in the slack phase)."""
    return first_harmonic(t, y, PERIOD, t_from, 2, resample=HARMONIC_SAMPLES).amplitude


def _moordyn(tmp: Path, segments: int, substeps: int, duration: float, n_lines: int):
    dtm = COUPLING_DT / substeps
    path = oc4_input(tmp / f"md_{segments}_{substeps}_{n_lines}.dat", segments, dtm, n_lines=n_lines)
    start = time.perf_counter()
    try:
        t, y, _, wall = run_moordyn(path, PERIOD, duration, dt=COUPLING_DT, n_lines=n_lines)
        stable = bool(len(t) and t[-1] >= duration - 1e-9 and np.all(np.isfinite(y))
                      and np.max(y) < 1e3 * np.median(y[:, 0]))
    except Exception as exc:  # MoorDyn reports a failed step as an error
        print(f"    MoorDyn {segments} segments, dtM {dtm:.3g}: {type(exc).__name__}: {exc}")
        t, y, wall, stable = None, None, time.perf_counter() - start, False
    amp = amplitude(t, y[:, 0], duration - 2 * PERIOD) if stable else None
    return {"segments": segments, "dtM_s": dtm, "substeps_per_coupling_step": substeps,
            "amplitude_N": amp, "wall_s": wall, "stable": stable}


def _moorfsi(tmp: Path, elements: int, step: float, rho_inf: float, duration: float, n_lines: int):
    path = oc4_input(tmp / f"mf_{elements}_{n_lines}.dat", elements, 1e-3, n_lines=n_lines)
    start = time.perf_counter()
    try:
        t, y, _, wall = run_moorfsi(path, PERIOD, duration, step, n_lines=n_lines, rho_inf=rho_inf)
        stable = bool(np.all(np.isfinite(y)))
    except CableDivergenceError as exc:
        print(f"    moorfsi {elements} elements, step {step:g} s: diverged: {exc}")
        t, y, wall, stable = None, None, time.perf_counter() - start, False
    amp = amplitude(t, y[:, 0], duration - 2 * PERIOD) if stable else None
    return {"elements": elements, "step_s": step, "rho_inf": rho_inf, "amplitude_N": amp, "wall_s": wall,
            "stable": stable}


def _error(run, reference):
    if run["amplitude_N"] is None:
        return None
    return (run["amplitude_N"] - reference) / reference


def _ladders(tmp: Path, duration: float):
    """Both ladders, a MoorDyn segment count and a moorfsi element count in turn (so that
    load from other jobs falls on both codes alike); each climbs until a run diverges."""
    md_counts, mf_counts = list(MOORDYN_LADDER), list(MOORFSI_LADDER)
    md_rows, mf_rows = [], []
    for k in range(max(len(md_counts), len(mf_counts))):
        if k < len(md_counts):
            segments = md_counts[k]
            for substeps in MOORDYN_LADDER[segments]:
                run = _moordyn(tmp, segments, substeps, duration, 3)
                md_rows.append(run)
                _print_run("moordyn", run)
                if not run["stable"]:
                    break
        if k < len(mf_counts):
            elements, rho_inf = mf_counts[k]
            for step in MOORFSI_LADDER[mf_counts[k]]:
                run = _moorfsi(tmp, elements, step, rho_inf, duration, 3)
                mf_rows.append(run)
                _print_run("moorfsi", run)
                if not run["stable"]:
                    break
    return md_rows, mf_rows


def _print_run(code, run, reference=None):
    setting = (f"{run['segments']:3d} seg., dtM {run['dtM_s']:.3e} s" if code == "moordyn"
               else f"{run['elements']:3d} el., step {run['step_s']:.3g} s, rho {run['rho_inf']:g}")
    amp = f"{run['amplitude_N']:12.1f}" if run["amplitude_N"] is not None else f"{'diverged':>12s}"
    err = ""
    if reference is not None and run["amplitude_N"] is not None:
        err = f"{100 * _error(run, reference):+8.3f} %"
    print(f"  {code:8s} {setting:28s} {amp} {err:>10s} {run['wall_s']:9.2f} s", flush=True)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", type=Path, help="write the results here")
    parser.add_argument("--duration", type=float, default=600.0, help="simulated time (s)")
    parser.add_argument("--repeat", type=int, default=3, help="further timed runs of each chosen setting")
    parser.add_argument("--tolerance", type=float, default=0.01,
                        help="largest relative error of the amplitude against the common reference")
    args = parser.parse_args(argv)
    with tempfile.TemporaryDirectory() as tmp_name:
        tmp = Path(tmp_name)
        print(f"fine runs (line 1, {args.duration:g} s):")
        md_ref = _moordyn(tmp, *MOORDYN_REFERENCE, args.duration, 1)
        _print_run("moordyn", md_ref)
        mf_ref = _moorfsi(tmp, *MOORFSI_REFERENCE, args.duration, 1)
        _print_run("moorfsi", mf_ref)
        reference = 0.5 * (md_ref["amplitude_N"] + mf_ref["amplitude_N"])
        fine_diff = (mf_ref["amplitude_N"] - md_ref["amplitude_N"]) / md_ref["amplitude_N"]
        print(f"  common reference {reference:.1f} N; the fine runs differ by {100 * fine_diff:+.3f} %")
        print(f"ladders (3 lines, {args.duration:g} s, one run each):")
        md_rows, mf_rows = _ladders(tmp, args.duration)
        chosen = {}
        for code, rows in (("moordyn", md_rows), ("moorfsi", mf_rows)):
            for run in rows:
                run["error_vs_reference"] = _error(run, reference)
                run["within_tolerance"] = bool(run["error_vs_reference"] is not None
                                               and abs(run["error_vs_reference"]) <= args.tolerance)
            ok = [run for run in rows if run["within_tolerance"]]
            if not ok:
                raise SystemExit(f"{code}: no ladder run within {args.tolerance:.1%} of the common reference")
            chosen[code] = min(ok, key=lambda run: run["wall_s"])
        print(f"\nladders against the common reference {reference:.1f} N (line 1 first harmonic):")
        print(f"  {'code':8s} {'setting':28s} {'amplitude N':>12s} {'error':>10s} {'wall':>11s}")
        for code, rows in (("moordyn", md_rows), ("moorfsi", mf_rows)):
            for run in rows:
                _print_run(code, run, reference)
        md, mf = chosen["moordyn"], chosen["moorfsi"]
        print(f"\nchosen: MoorDyn {md['segments']} segments, dtM {md['dtM_s']:.3e} s; "
              f"moorfsi {mf['elements']} elements, step {mf['step_s']:g} s, rho_inf {mf['rho_inf']:g}; "
              f"{args.repeat} more runs each, interleaved")
        repeats = {"moordyn": [md["wall_s"]], "moorfsi": [mf["wall_s"]]}
        for _ in range(args.repeat):
            run = _moordyn(tmp, md["segments"], md["substeps_per_coupling_step"], args.duration, 3)
            repeats["moordyn"].append(run["wall_s"])
            run = _moorfsi(tmp, mf["elements"], mf["step_s"], mf["rho_inf"], args.duration, 3)
            repeats["moorfsi"].append(run["wall_s"])
    wall = {k: statistics.median(v) for k, v in repeats.items()}
    settings = {
        "moordyn": {"segments": md["segments"], "dtM_s": md["dtM_s"], "coupling_dt_s": COUPLING_DT,
                    "time_scheme": "MoorDyn default (no tScheme option in the file)", "amplitude_N": md["amplitude_N"],
                    "error_vs_reference": md["error_vs_reference"], "walls_s": repeats["moordyn"],
                    "reference": md_ref, "ladder": md_rows},
        "moorfsi": {"elements": mf["elements"], "step_s": mf["step_s"], "rho_inf": mf["rho_inf"],
                    "amplitude_N": mf["amplitude_N"], "error_vs_reference": mf["error_vs_reference"],
                    "walls_s": repeats["moorfsi"], "reference": mf_ref, "ladder": mf_rows},
    }
    result = {
        "wall_s": wall,
        "ratio_moordyn_over_moorfsi": wall["moordyn"] / wall["moorfsi"],
        "realtime_factor_moorfsi": args.duration / wall["moorfsi"],
        "realtime_factor_moordyn": args.duration / wall["moordyn"],
        "simulated_s": args.duration,
        "common_reference_amplitude_N": reference,
        "fine_runs_relative_difference": fine_diff,
        "tolerance": args.tolerance,
        "settings": settings,
        "line1_tension_amplitude_N": {"moordyn": md["amplitude_N"], "moorfsi": mf["amplitude_N"]},
        "repeats": args.repeat,
        "timing": "wall time of the time loops, median of the ladder run and the repeats",
    }
    print(f"\n3 lines, {args.duration:g} s, median of {args.repeat + 1} runs "
          f"(MoorDyn {', '.join(f'{w:.2f}' for w in repeats['moordyn'])} s; "
          f"moorfsi {', '.join(f'{w:.2f}' for w in repeats['moorfsi'])} s):")
    print(f"  moorfsi {wall['moorfsi']:.3f} s ({result['realtime_factor_moorfsi']:.1f}x real time), "
          f"MoorDyn {wall['moordyn']:.3f} s; ratio MoorDyn / moorfsi = {result['ratio_moordyn_over_moorfsi']:.2f}")
    if args.json:
        args.json.write_text(json.dumps(result, indent=2) + "\n")
    return result


if __name__ == "__main__":
    main()
