"""Temporal order of the two time schemes on the thesis V.2.1 sloshing tank (issue 14 item 1).

For each scheme (``euler``: the thesis's backward-Euler splitting; ``bdf2``: the
second-order option) the validation's tank (moorfsi/validation/cases/sloshing.toml) runs
at one mesh size ``--h`` with the step halved along ``--steps``, over ``--periods``
periods, and ``sloshing_convergence`` (moorfsi.validation.fluid) scores every signal:

- self_order: the slope of the RMS difference of successive signals (dt, dt/2) against dt,
  the scheme's own order (no reference needed, so the spatial error does not enter);
- correlation_error, rms_error, period error and amplitude loss per period against the
  third-order Tadjbakhsh & Keller signal with the air correction (the spatial error of
  the mesh is part of these, so they floor as dt -> 0).

    python benchmarks/sloshing_time_scheme.py --h 5e-3 --steps 4.8e-3 2.4e-3 1.2e-3 6e-4 \
        --periods 2 [--schemes euler bdf2] [--json out.json]

Runs go one after another in this process (one NGSolve thread each).
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import numpy as np

from moorfsi.fluid.sloshing import LinearSloshingMode
from moorfsi.validation.fluid import (REDISTANCE_INTERVAL, run_sloshing, sloshing_case, sloshing_convergence,
                                      sloshing_mode)


def study(h: float, steps: list[float], periods: int, scheme: str, redistance: float) -> dict:
    case = sloshing_case(h, steps[0], time_scheme=scheme)
    mode = sloshing_mode(case)
    linear = LinearSloshingMode(tank_length=mode.tank_length, depth=mode.depth, amplitude=mode.amplitude,
                                gravity=mode.gravity, rho_water=mode.rho_water)
    duration = periods * mode.period + steps[0]     # whole periods (the step count rounds down)
    runs, walls = {}, []
    for dt in steps:
        start = time.perf_counter()
        t, p, _, eta, triangles = run_sloshing(h, dt, duration, scheme, redistance)
        walls.append(time.perf_counter() - start)
        runs[dt] = {"t": t, "p": p, "eta": eta}
    out = sloshing_convergence(runs, steps, mode, linear, periods)
    keep = ("correlation_error", "rms_error", "period_rel_error", "amplitude_loss_per_period", "rms_differences",
            "self_order", "self_order_per_period", "order_vs_reference", "signal_order_vs_reference")
    result = {key: out[key] for key in keep}
    result.update(scheme=scheme, h=h, steps=steps, periods=periods, triangles=triangles, wall_s=walls,
                  redistance_interval_s=redistance)
    # the self-convergence of the wall elevation too (the exact P1 zero of the level set on
    # the wall: no pressure jumps from the redistancing in it)
    coarse = runs[steps[0]]["t"] <= periods * mode.period + 1e-9
    samples = [runs[dt]["eta"][::int(round(steps[0] / dt))][:int(coarse.sum())] for dt in steps]
    result["elevation_rms_differences"] = [float(np.sqrt(np.mean((a - b) ** 2))) for a, b in zip(samples, samples[1:])]
    # the signed period error (sloshing_convergence reports |e|)
    result["period_signed_error"] = [(T - mode.period) / mode.period for T in out["period"]]
    return result


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--h", type=float, default=5e-3, help="surface element size (m)")
    parser.add_argument("--steps", type=float, nargs="+", default=[4.8e-3, 2.4e-3, 1.2e-3, 6e-4],
                        help="the dt ladder (s), each half the one before")
    parser.add_argument("--periods", type=int, default=2)
    parser.add_argument("--schemes", nargs="+", default=["euler", "bdf2"])
    parser.add_argument("--redistance", type=float, default=REDISTANCE_INTERVAL,
                        help="s between redistancings (0: never; default the validation's)")
    parser.add_argument("--json")
    args = parser.parse_args()
    results = []
    for scheme in args.schemes:
        result = study(args.h, args.steps, args.periods, scheme, args.redistance)
        results.append(result)
        print(f"\n{scheme}: h = {args.h * 1000:g} mm, {result['triangles']} triangles, {args.periods} periods")
        print(f"{'dt ms':>7s} {'corr err %':>10s} {'rms Pa':>8s} {'T err %':>8s} {'loss/T %':>9s} "
              f"{'rms diff Pa':>11s} {'wall s':>7s}")
        differences = result["rms_differences"] + [float("nan")]
        for i, dt in enumerate(args.steps):
            print(f"{dt * 1000:7.3g} {100 * result['correlation_error'][i]:10.4f} {result['rms_error'][i]:8.4f} "
                  f"{100 * result['period_signed_error'][i]:8.4f} {100 * result['amplitude_loss_per_period'][i]:9.4f} "
                  f"{differences[i]:11.4g} {result['wall_s'][i]:7.1f}")
        orders = np.log(np.array(result["rms_differences"][:-1]) / np.array(result["rms_differences"][1:])) / np.log(2)
        elevation = np.array(result["elevation_rms_differences"])
        print("wall elevation rms differences (m): " + ", ".join(f"{d:.3g}" for d in elevation) + "; orders "
              + ", ".join(f"{o:.2f}" for o in np.log(elevation[:-1] / elevation[1:]) / np.log(2)))
        print(f"self-convergence orders (successive): {', '.join(f'{o:.2f}' for o in orders)}; "
              f"order vs reference (rms): {result['signal_order_vs_reference']:.2f}", flush=True)
        if args.json:      # rewritten after each scheme, so a stopped study keeps its results
            Path(args.json).write_text(json.dumps(results, indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
