"""Space-time refinement study of the thesis V.2.1 sloshing tank (issue 14, items 1-2).

Each run is the validation's tank (moorfsi/validation/cases/sloshing.toml) with one
setting changed: the surface element size ``h`` (m; h_far = h, or ``--h-far``), the fixed
step ``dt`` (s), the smoothing width factor ``eps`` (eps = factor h), the air artificial
viscosity ``nu_art`` (m^2/s) or ``nu_speed`` (m/s; nu = nu_speed h), the redistancing
interval and the mesh kind.  Every run is scored
against the validation's reference, the third-order Tadjbakhsh & Keller (1960) gauge
signal with the air's linear frequency correction (``sloshing_mode(case)``, +0.121 % on
the period; runs before commit 95aedc1 (2026-12-18) were scored against the single fluid;
docs/sloshing.md) over the first ``--periods`` periods:

- correlation_error: 1 - Pearson of the left-wall mid-depth pressure (the thesis's Fig. V.4);
- period_rel_error: (T - T_ref) / T_ref (signed), T from the up-crossings of the gauge pressure;
- amplitude_loss_per_period: 1 - exp(slope) of a least-squares line through
  log(A_k / A_k^TK), A_k the first-harmonic amplitude over period k of the gauge pressure,
  A_k^TK the same of the third-order pressure: the numerical damping (inviscid sloshing
  does not decay); the same of the wall elevation (the exact P1 zero of the level set on
  the wall line x = 0, noisier on coarse meshes) is reported beside it.

    python benchmarks/sloshing_refinement.py --runs "h=5e-3,dt=1.2e-3" "h=5e-3,dt=6e-4" \
        [--periods 5] [--json study.json]

A run is a comma-separated list of key=value among h, h_far, dt, eps, nu_art, mesh
(netgen|layered), periods, redistance (s between redistancings), nu_speed (m/s: the
air artificial viscosity nu_speed x h instead of nu_art), convection (explicit|skew),
scheme (the time scheme: euler|bdf2).
Beside the three scores each run reports rms_error, the RMS difference (Pa) of the gauge
pressure and the third-order signal, both with their window means removed: the signal
error itself, whose slope against dt is the scheme's order (1 - r is quadratic in it).
Runs go one
after another in this process (one NGSolve thread each); the table is printed as they
finish and the JSON rewritten after each.
"""

from __future__ import annotations

import argparse
import json
import math
import time

import numpy as np

from moorfsi.analysis import correlation_error, mean_period
from moorfsi.validation.fluid import (GAUGE, SLOSHING_PERIOD_BAND, amplitude_loss_per_period, build, case_data,
                                      fixed_steps, sloshing_mode, validated)

KEYS = {"h": float, "h_far": float, "dt": float, "eps": float, "nu_art": float, "mesh": str,
        "periods": int, "redistance": float, "nu_speed": float, "convection": str,
        "scheme": str}


def parse_run(text: str) -> dict:
    run = {}
    for item in text.split(","):
        key, _, value = item.partition("=")
        key = key.strip()
        if key not in KEYS:
            raise SystemExit(f"run {text!r}: unknown key {key!r}; allowed: {', '.join(KEYS)}")
        run[key] = KEYS[key](value)
    for key in ("h", "dt"):
        if key not in run:
            raise SystemExit(f"run {text!r}: {key} is required")
    return run


def study_case(run: dict, periods: int):
    data = case_data("sloshing.toml")
    fluid = data["fluid"]
    tank = fluid["tank"]
    tank["h_surface"] = run["h"]
    tank["h_far"] = run.get("h_far", run["h"])
    if run.get("mesh", "netgen") == "layered":
        tank.update(mesh="layered", dx=run["h"])
    fluid["dt_max"] = run["dt"]
    fluid["redistance_every"] = max(1, round(run.get("redistance", 0.012) / run["dt"]))
    if "eps" in run:
        fluid["epsilon_factor"] = run["eps"]
    if "nu_art" in run:
        fluid["air_artificial_viscosity"] = run["nu_art"]
    if "nu_speed" in run:
        fluid["air_artificial_viscosity_speed"] = run["nu_speed"]
    if "convection" in run:
        fluid["convection"] = run["convection"]
    if "scheme" in run:
        fluid["time_scheme"] = run["scheme"]
    case = validated(data, "sloshing.toml")
    mode = sloshing_mode(case)
    fluid = case.fluid.model_copy(update={"duration": periods * mode.period})
    return case.model_copy(update={"fluid": fluid}), mode


def run_one(run: dict, default_periods: int) -> dict:
    import ngsolve
    ngsolve.SetNumThreads(1)
    periods = run.get("periods", default_periods)
    case, mode = study_case(run, periods)
    solver = build(case)
    from moorfsi.fluid.probes import VerticalLineGauge
    gauge = solver.mesh(*GAUGE)
    wall = VerticalLineGauge(solver.mesh, [0.0])     # the left wall is a mesh line
    times, pressures, elevations = [0.0], [solver.pressure(gauge)], [wall(solver.phi)[0]]

    def record(info):
        times.append(info.time)
        pressures.append(solver.pressure(gauge))
        elevations.append(wall(solver.phi)[0])

    n_steps = math.ceil(case.fluid.duration / run["dt"] - 1e-9)
    start = time.perf_counter()
    stopped = fixed_steps(solver, run["dt"], n_steps, record)
    wall = time.perf_counter() - start
    t, p, eta = np.array(times), np.array(pressures), np.array(elevations)
    result = dict(run, triangles=solver.mesh.ne, steps=len(t) - 1, wall_s=wall, stopped=stopped,
                  eps_m=solver.eps)
    if stopped or len(t) - 1 < n_steps:
        return result
    window = t <= periods * mode.period + 1e-9
    period = mean_period(t[window], p[window], direction="up", band=SLOSHING_PERIOD_BAND, remove_mean=True)
    loss, ratios = amplitude_loss_per_period(t, p, mode.pressure(*GAUGE, t), mode.period, periods)
    eta_loss, eta_ratios = amplitude_loss_per_period(t, eta, mode.elevation(GAUGE[0], t), mode.period, periods)
    reference = mode.pressure(*GAUGE, t[window])
    deviation = (p[window] - p[window].mean()) - (reference - reference.mean())
    result.update(correlation_error=correlation_error(p[window], reference),
                  rms_error=float(np.sqrt(np.mean(deviation ** 2))),
                  period_s=period, period_rel_error=(period - mode.period) / mode.period,
                  amplitude_loss_per_period=loss, pressure_amplitude_ratios=ratios,
                  elevation_loss_per_period=eta_loss, elevation_amplitude_ratios=eta_ratios,
                  elevation_correlation_error=correlation_error(eta[window], mode.elevation(0.0, t[window])))
    return result


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", nargs="+", required=True)
    parser.add_argument("--periods", type=int, default=5)
    parser.add_argument("--json")
    args = parser.parse_args()
    runs = [parse_run(text) for text in args.runs]
    results = []
    print(f"{'run':40s} {'tri':>6s} {'corr err %':>10s} {'rms Pa':>8s} {'T err %':>9s} {'loss/T %':>9s} {'wall s':>7s}")
    for run in runs:
        try:
            result = run_one(run, args.periods)
        except RuntimeError as error:      # e.g. the level set lost its surface (no redistancing)
            result = dict(run, steps=0, stopped=f"{type(error).__name__}: {error}")
        results.append(result)
        label = ",".join(f"{k}={v}" for k, v in run.items())
        if "correlation_error" in result:
            print(f"{label:40s} {result['triangles']:6d} {100 * result['correlation_error']:10.4f} "
                  f"{result['rms_error']:8.4f} {100 * result['period_rel_error']:9.4f} {100 * result['amplitude_loss_per_period']:9.4f} "
                  f"{result['wall_s']:7.1f}", flush=True)
        else:
            print(f"{label:40s} stopped after {result['steps']} steps: {result['stopped']}", flush=True)
        if args.json:
            with open(args.json, "w") as handle:
                json.dump(results, handle, indent=1)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
