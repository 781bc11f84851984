"""How large a step the splitting takes on a free surface: the gravity-wave limit's ladder.

`moorfsi.fluid.run.stable_time_step` caps the step at omega_dt / omega_max, omega_max =
sqrt(g pi / h) the fastest gravity wave a surface mesh of size h resolves, and the case key
`[fluid] gravity_wave_omega_dt` sets omega_dt (default 0.11).  This script measures where
the cap can go, on two problems:

- the sloshing tank of the validation (moorfsi/validation/cases/sloshing.toml, inviscid,
  5 mm amplitude, the third-order initial state) on a coarse mesh (``--h``, default 5 mm:
  the wave one element high, the hardest case), for ``--periods`` periods at a fixed step
  omega_dt / omega_max for each omega_dt of ``--ladder``, and for each predictor and time
  scheme of ``--variants``.  Per run: the largest wall elevation in every period (mm) and
  the largest second difference of the wall elevation per period (mm), which stays at
  the smooth signal's level, (omega dt)^2 times the crest, while the run is sound and
  jumps when the surface breaks up; ``smooth`` is True when no second difference exceeds
  ``ROUGHNESS_LIMIT_MM`` (a step-to-step kink of about a tenth of the 5 mm amplitude)
  and the last period's crest is within ``CREST_RANGE`` of the first's (a collapse or a
  blow-up; the inviscid coarse tank's crest grows by some 20 % over ten periods at any
  step);
- with ``--tank``, the quick wave tank of `moorfsi validate wave-tank` (Fenton wave,
  40 periods, the skew predictor) at ``--tank-steps`` steps per period: its heights,
  reflection and height drift against the issue's goals.

    python benchmarks/gravity_wave_step.py [--h 5e-3] [--periods 10] [--ladder 0.11 0.3 0.4 0.5 0.7]
        [--variants euler/explicit bdf2/explicit euler/skew] [--tank --tank-steps 400 240 160]
        [--json out.json]

Runs go one after another (one NGSolve thread each); a sloshing run is 0.5-2.5 minutes, a
tank run 10-40 minutes.
"""

from __future__ import annotations

import argparse
import json
import math
import time
from pathlib import Path

import numpy as np

GRAVITY = 9.81
#: mm: the largest second difference of the wall elevation a sound run shows (the smooth
#: signal's is (omega dt)^2 x crest, 0.02-0.15 mm on the ladder)
ROUGHNESS_LIMIT_MM = 0.5
#: the last period's crest over the first's, for a run that neither collapses nor blows up
CREST_RANGE = (0.75, 1.5)


def omega_max(h: float) -> float:
    """The fastest gravity wave a surface mesh of size h (m) resolves, rad/s."""
    return math.sqrt(GRAVITY * math.pi / h)


def sloshing_run(h: float, omega_dt: float, periods: int, scheme: str, convection: str) -> dict:
    from moorfsi.validation.fluid import run_sloshing, sloshing_case, sloshing_mode

    dt = omega_dt / omega_max(h)
    period = sloshing_mode(sloshing_case(h, dt)).period
    start = time.perf_counter()
    row = {"omega_dt": omega_dt, "dt_s": dt, "scheme": scheme, "convection": convection}
    try:
        t, _, _, elevation, _ = run_sloshing(h, dt, periods * period + dt, scheme, convection=convection)
    except RuntimeError as error:          # a run that stopped early
        return {**row, "stopped": str(error), "smooth": False, "wall_s": time.perf_counter() - start}
    which = np.minimum((t // period).astype(int), periods - 1)
    crest = [float(np.max(np.abs(elevation[which == k]))) * 1e3 for k in range(periods)]
    roughness = [float(np.max(np.abs(np.diff(elevation[which == k], 2)))) * 1e3 for k in range(periods)]
    return {**row, "stopped": None, "crest_mm": crest, "second_difference_mm": roughness,
            "smooth": smooth(crest, roughness), "wall_s": time.perf_counter() - start}


def smooth(crest: list[float], roughness: list[float]) -> bool:
    """The run neither broke up (no kink above ROUGHNESS_LIMIT_MM) nor collapsed or blew
    up (the last crest within CREST_RANGE of the first); mm."""
    low, high = CREST_RANGE
    return bool(max(roughness) <= ROUGHNESS_LIMIT_MM and low <= crest[-1] / crest[0] <= high)


def tank_run(steps_per_period: int) -> dict:
    import ngsolve

    from moorfsi.validation.wave_tank import (HEIGHT_DRIFT_GOAL, HEIGHT_GOAL, REFLECTION_GOAL, analyse_wave_tank,
                                              quick_setup, run_wave_tank)
    setup = quick_setup()
    setup.steps_per_period = steps_per_period
    with ngsolve.TaskManager():
        run = run_wave_tank(setup)
    row = {"steps_per_period": steps_per_period, "dt_s": run["dt"],
           "omega_dt": omega_max(run["dz"]) * run["dt"], "h_surface_m": run["dz"],
           "wall_s": run["wall_s"], "stopped": run["stopped_early"]}
    if run["stopped_early"]:
        return row
    result = analyse_wave_tank(run, setup)
    heights = result["height_rel_errors"]
    kr = result["reflection_three_gauges"].get("reflection_coefficient")
    return {**row, "height_rel_errors": heights, "reflection_coefficient": kr,
            "height_drift_last5": result["height_drift_last"],
            "meets_goals": bool(max(heights) <= HEIGHT_GOAL and kr is not None and kr <= REFLECTION_GOAL
                                and result["height_drift_last"] <= HEIGHT_DRIFT_GOAL)}


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--h", type=float, default=5e-3, help="sloshing mesh size (m)")
    parser.add_argument("--periods", type=int, default=10)
    parser.add_argument("--ladder", type=float, nargs="+", default=[0.11, 0.3, 0.4, 0.5, 0.7])
    parser.add_argument("--variants", nargs="+", default=["euler/explicit", "bdf2/explicit", "euler/skew"],
                        help="time_scheme/convection pairs")
    parser.add_argument("--tank", action="store_true", help="also the quick wave tank (slow)")
    parser.add_argument("--tank-steps", type=int, nargs="+", default=[400, 240, 160])
    parser.add_argument("--json", type=Path)
    args = parser.parse_args(argv)
    import ngsolve
    ngsolve.SetNumThreads(1)

    sloshing = []
    print(f"sloshing, h = {args.h * 1e3:g} mm, {args.periods} periods (crest and second difference in mm, "
          "first / last period)")
    print(f"{'variant':>16} {'omega_dt':>8} {'dt (ms)':>8} {'crest':>15} {'2nd diff':>15} {'smooth':>6} {'wall':>6}")
    for variant in args.variants:
        scheme, convection = variant.split("/")
        for omega_dt in args.ladder:
            row = sloshing_run(args.h, omega_dt, args.periods, scheme, convection)
            sloshing.append(row)
            if row["stopped"]:
                print(f"{variant:>16} {omega_dt:8.2f} {row['dt_s'] * 1e3:8.3f}  stopped: {row['stopped'][:60]}")
                continue
            print(f"{variant:>16} {omega_dt:8.2f} {row['dt_s'] * 1e3:8.3f} "
                  f"{row['crest_mm'][0]:7.2f}/{row['crest_mm'][-1]:<7.2f} "
                  f"{row['second_difference_mm'][0]:7.3f}/{max(row['second_difference_mm']):<7.3f} "
                  f"{str(row['smooth']):>6} {row['wall_s']:6.0f}", flush=True)
    tank = []
    if args.tank:
        print("quick wave tank (skew predictor, 40 periods, the last 5 analysed)")
        for steps in args.tank_steps:
            row = tank_run(steps)
            tank.append(row)
            if row["stopped"]:
                print(f"  T/{steps}: omega_dt {row['omega_dt']:.3f}: stopped: {row['stopped'][:60]}")
            else:
                print(f"  T/{steps}: omega_dt {row['omega_dt']:.3f}: height errors "
                      f"{', '.join(f'{e:.3f}' for e in row['height_rel_errors'])}, K_r "
                      f"{row['reflection_coefficient']:.3f}, drift {row['height_drift_last5']:.3f}, "
                      f"goals met: {row['meets_goals']} ({row['wall_s']:.0f} s)", flush=True)
    if args.json:
        args.json.write_text(json.dumps({"h_m": args.h, "periods": args.periods, "sloshing": sloshing,
                                         "tank": tank}, indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
