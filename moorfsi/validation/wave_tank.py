"""Regular-wave tank (issue 6 item 3): a Fenton wave generated and absorbed by relaxation
zones (thesis III.2.2, III.64-65) in the 2D two-phase solver.

Laboratory scale: depth 0.4 m, T = 0.8 s, H/lambda = 0.05 (H = 0.0505 m, lambda = 1.002 m,
Fenton with zero depth-mean mass transport, so the closed tank needs no return flow),
generation zone 1 lambda at the left wall, working section 2 lambda, absorption zone
2 lambda at the right wall, alpha_0 = 30/T, half-cosine ramp over 2 T.  Three gauges in the
working section at 0.75, 1.0 and 1.5 lambda from the generation zone.  Over the last 5
periods of a 40-period run, which start after the ramp and two round trips of the tank at
the group velocity (the far wall's reflection has come back twice; the analysis refuses an
earlier window): the zero-crossing wave height at each gauge against the target H, the
spread of the per-period heights (``height_drift_last5``), the reflection coefficient of
the fundamental by a least-squares fit to all three gauges (Mansard & Funke 1980; the
two-gauge values of Goda & Suzuki 1976 per pair reported beside it) and the drift of the
period-mean level.

The tank is the case ``moorfsi/validation/cases/wave_tank.toml`` with every number set from
the :class:`WaveTankSetup` (:func:`wave_tank_case`), validated by
``moorfsi.case.loader.load_case_data`` and built by ``moorfsi.build.fluid.build_solver``,
the path of ``moorfsi run``.
"""

from __future__ import annotations

import math
import time as wallclock
from dataclasses import asdict, dataclass

import numpy as np

from moorfsi.io.results import pyplot, write_csv
from moorfsi.validation.fluid import build, case_data, fixed_steps, step_count, validated
from moorfsi.validation.registry import Metric, ValidationContext, validation_case

HEIGHT_GOAL = 0.03          # issue 6: heights within 3 % of the target
REFLECTION_GOAL = 0.05      # issue 6: reflection coefficient below 5 %
MEAN_LEVEL_GOAL = 0.02      # ours: period-mean level drift below 2 % of H over the window


@dataclass
class WaveTankSetup:
    """Parameters of the tank run (SI).  Mesh: ``cells_per_wavelength`` columns per
    lambda, ``cells_per_height`` rows per H in the band |z| <= band_heights H."""

    depth: float = 0.4
    period: float = 0.8
    steepness: float = 0.05
    air_height: float = 0.1
    generation_wavelengths: float = 1.0
    working_wavelengths: float = 2.0
    absorption_wavelengths: float = 2.0
    gauge_offsets: tuple = (0.75, 1.0, 1.5)   # wavelengths from the generation zone's end
    cells_per_wavelength: int = 20
    cells_per_height: float = 6.0
    band_heights: float = 1.0
    growth: float = 1.3
    steps_per_period: int = 400
    ramp_periods: float = 2.0
    periods: float = 16.0
    analysis_periods: int = 4
    relax_level_set_generation: bool = False
    relax_level_set_absorption: bool = True
    n_fourier: int = 20
    redistance_every: int = 10
    air_artificial_viscosity: float = 0.1
    #: the rotational viscosity (TwoPhaseSolver): fixed part (m^2/s) and the C of its
    #: Smagorinsky-like part (C h)^2 |curl u|.  Without it the grid-scale vorticity in the
    #: water below the band grows and the run dies at ~14.6 s; 1e-4 m^2/s holds it back
    #: for 40 periods, C = 0.2 alone does not (docs/wave_tank.md)
    rotational_viscosity: float = 1e-4
    rotational_smagorinsky: float = 0.0
    air: str = "free"                    # generation zone's air: moorfsi.fluid.wavemaker.AIR_MODES
    compile_forms: bool | None = True    # C++ integrands: ~1 min of compiler, then ~2x faster steps


def fenton_target(setup: WaveTankSetup):
    """The target Fenton wave (H/lambda = steepness, zero depth-mean mass transport)."""
    from moorfsi.waves import Fenton
    wavelength = Fenton(0.01, setup.period, setup.depth, setup.n_fourier, criterion="stokes").wavelength
    for _ in range(3):   # H/lambda fixed: lambda depends weakly on H
        wave = Fenton(setup.steepness * wavelength, setup.period, setup.depth, setup.n_fourier,
                      criterion="stokes")
        wavelength = wave.wavelength
    return wave


def wave_tank_case(setup: WaveTankSetup):
    """(Case, target wave): wave_tank.toml with every number from ``setup``: environment
    depth; the Fenton wave, its ramp; the tank of 1 + 2 + 2 wavelengths (generation,
    working, absorption), layered mesh (dx = lambda/cells_per_wavelength, rows
    H/cells_per_height in |z| <= band_heights H, growth, h_far = 20 rows); gauges; dt_max
    = T/steps_per_period for ``periods`` periods; the zones' level-set relaxation, the air
    viscosity, the generation zone's air, the redistancing."""
    wave = fenton_target(setup)     # its height is the one it was given: [waves] rebuilds it
    L, H, T = float(wave.wavelength), float(wave.height), setup.period
    x_gen = setup.generation_wavelengths * L
    x_abs = x_gen + setup.working_wavelengths * L
    length = x_abs + setup.absorption_wavelengths * L
    dz = H / setup.cells_per_height
    data = case_data("wave_tank.toml")
    data["environment"]["depth"] = setup.depth
    data["waves"].update(height=H, period=T, n_fourier=setup.n_fourier, ramp_time=setup.ramp_periods * T)
    fluid = data["fluid"]
    fluid.update(duration=setup.periods * T, dt_max=T / setup.steps_per_period,
                 elevation_gauges=[x_gen + s * L for s in setup.gauge_offsets],
                 air_artificial_viscosity=setup.air_artificial_viscosity, generation_air=setup.air,
                 rotational_viscosity=setup.rotational_viscosity,
                 rotational_smagorinsky=setup.rotational_smagorinsky,
                 redistance_every=setup.redistance_every)
    fluid["tank"].update(length=length, height=setup.depth + setup.air_height, depth=setup.depth,
                         dx=L / setup.cells_per_wavelength, h_surface=dz, band_half_width=setup.band_heights * H,
                         growth=setup.growth, h_far=20 * dz)
    zones = {zone["name"]: zone for zone in fluid["zones"]}
    zones["generation"].update(x_start=0.0, x_end=x_gen, relax_level_set=setup.relax_level_set_generation)
    zones["absorption"].update(x_start=x_abs, x_end=length, relax_level_set=setup.relax_level_set_absorption)
    return validated(data, "wave_tank.toml"), wave


#: periods of a run: the ramp, then at least two round trips of the tank at the group
#: velocity (round_trip_time) and the analysis window after them
RUN_PERIODS = 40.0
#: the analysis window: the last 5 periods (issue 14: heights stable within 2 % there)
ANALYSIS_PERIODS = 5
HEIGHT_DRIFT_GOAL = 0.02


def group_velocity(wave) -> float:
    """Linear group velocity (m/s) of the wave's period and depth (the speed at which a
    reflection travels)."""
    k, d = wave.wavenumber, wave.depth
    return 0.5 * (2 * math.pi / wave.period / k) * (1 + 2 * k * d / math.sinh(2 * k * d))


def round_trip_time(setup: WaveTankSetup, wave) -> float:
    """Seconds for a wave leaving the generation zone to reach the far wall and come back
    to the generation zone, at the group velocity."""
    travel = (setup.working_wavelengths + setup.absorption_wavelengths) * wave.wavelength
    return 2 * travel / group_velocity(wave)


def quick_setup() -> WaveTankSetup:
    """--quick: lambda/16 x H/6 (4,160 triangles), dt = T/400 = 2 ms, 40 periods (the ramp,
    more than two round trips of the tank, 12 s each, and the window), the last 5
    analysed (16,000 steps)."""
    return WaveTankSetup(cells_per_wavelength=16, cells_per_height=6.0, steps_per_period=400,
                         periods=RUN_PERIODS, analysis_periods=ANALYSIS_PERIODS)


def full_setup() -> WaveTankSetup:
    """Full: lambda/32 x H/8 (about 4x the triangles), dt = T/800 = 1 ms, 40 periods, the
    last 5 analysed (about 8x the quick cost)."""
    return WaveTankSetup(cells_per_wavelength=32, cells_per_height=8.0, steps_per_period=800,
                         periods=RUN_PERIODS, analysis_periods=ANALYSIS_PERIODS)


def run_wave_tank(setup: WaveTankSetup, progress=None) -> dict:
    """Run the tank; returns the gauge records, the geometry and the wall time."""
    from moorfsi.fluid.probes import VerticalLineGauge

    case, wave = wave_tank_case(setup)
    fluid = case.fluid
    tank, zones = fluid.tank, {zone.name: zone for zone in fluid.zones}
    solver = build(case, compile_forms=setup.compile_forms)
    gauges = VerticalLineGauge(solver.mesh, fluid.elevation_gauges)
    dt = fluid.dt_max
    times, elevations, volumes, max_velocity = [0.0], [gauges(solver.phi)], [solver.target_volume], [0.0]
    start = wallclock.perf_counter()

    def record(info):
        times.append(info.time)
        elevations.append(gauges(solver.phi))
        volumes.append(info.water_volume)
        max_velocity.append(info.max_velocity)
        if progress is not None and (solver.step_count - 1) % setup.steps_per_period == 0:
            progress(info.time, wallclock.perf_counter() - start, info.max_velocity)

    stopped = fixed_steps(solver, dt, step_count(fluid), record)
    return {"wave": wave, "times": np.array(times), "elevations": np.array(elevations),
            "volumes": np.array(volumes), "max_velocity": np.array(max_velocity),
            "gauge_x": gauges.x, "x_generation_end": zones["generation"].x_end,
            "x_absorption_start": zones["absorption"].x_start, "length": tank.length, "dt": dt,
            "triangles": solver.mesh.ne, "dz": tank.h_surface, "dx": tank.dx, "case": case,
            "wall_s": wallclock.perf_counter() - start, "stopped_early": stopped}


def analyse_wave_tank(run: dict, setup: WaveTankSetup) -> dict:
    """Heights, reflection, mean level over the last ``analysis_periods`` whole periods."""
    from moorfsi.analysis import (analysis_window, first_harmonic, reflection_coefficient,
                                  zero_crossing_heights)
    wave, T = run["wave"], run["wave"].period
    t, eta = run["times"], run["elevations"]
    n = setup.analysis_periods
    start = t[-1] - n * T
    mask = analysis_window(t, start, T, n)
    heights, harmonics, means = [], [], []
    for g in range(eta.shape[1]):
        heights.append(float(np.mean(zero_crossing_heights(t[mask], eta[mask, g]))))
        harmonics.append(first_harmonic(t, eta[:, g], T, start, n).amplitude)
        per_period = [float(np.mean(eta[analysis_window(t, start + p * T, T, 1), g][:-1])) for p in range(n)]
        means.append(per_period)
    x = run["gauge_x"]
    k = wave.wavenumber
    pairs = {}
    for i, j in ((0, 1), (1, 2), (0, 2)):
        try:
            pairs[f"{i + 1}-{j + 1}"] = reflection_coefficient(t, [eta[:, i], eta[:, j]], [x[i], x[j]], T, k,
                                                                start, n)
        except ValueError as error:
            pairs[f"{i + 1}-{j + 1}"] = {"error": str(error)}
    try:
        three_gauges = reflection_coefficient(t, [eta[:, g] for g in range(eta.shape[1])], list(x), T, k, start, n)
    except ValueError as error:
        three_gauges = {"error": str(error)}
    means = np.array(means)
    periods = int(np.floor((t[-1] + 1e-9) / T))
    per_period = [[float(np.ptp(eta[analysis_window(t, p * T, T, 1), g])) / wave.height
                   for g in range(eta.shape[1])] for p in range(periods)]
    # the crest-to-trough heights of the last n whole periods: their spread at each gauge
    last = np.array(per_period[-n:])
    drift = (last.max(axis=0) - last.min(axis=0)) / last.mean(axis=0)
    return {"window_start_s": start, "heights_m": heights, "height_per_period_over_H": per_period,
            "height_rel_errors": [abs(h - wave.height) / wave.height for h in heights],
            "first_harmonic_m": harmonics, "target_first_harmonic_m": float(wave.A[1]),
            "reflection": pairs, "reflection_three_gauges": three_gauges,
            "height_drift_per_gauge": drift.tolist(), "height_drift_last": float(drift.max()),
            "round_trip_time_s": round_trip_time(setup, wave), "group_velocity_m_s": group_velocity(wave),
            "period_mean_levels_m": means.tolist(),
            "mean_level_drift_m": float(np.max(np.abs(means[:, -1] - means[:, 0]))),
            "mean_level_m": float(np.max(np.abs(means.mean(axis=1))))}


@validation_case("wave-tank", "Issue 6 item 3: regular Fenton wave (H/lambda = 0.05) in a 2D "
                 "relaxation-zone tank, 40 periods: gauge heights and their stability, reflection "
                 "(three gauges) over a stationary window, mean level")
def wave_tank(ctx: ValidationContext) -> dict[str, Metric]:
    import ngsolve

    from moorfsi.runs.threads import choose_threads

    setup = quick_setup() if ctx.quick else full_setup()
    threads, reason = choose_threads()       # the free cores, as `moorfsi run` chooses
    ctx.note(f"NGSolve threads: {reason}.")
    ngsolve.SetNumThreads(threads)
    with ngsolve.TaskManager():
        run = run_wave_tank(setup)
    wave = run["wave"]
    t, eta = run["times"], run["elevations"]
    # the records first, so an analysis error loses nothing
    write_csv(ctx.out_dir / "wave_tank_gauges.csv",
              ["time_s"] + [f"eta_x{x:.4f}_m" for x in run["gauge_x"]] + ["water_volume_m2", "max_velocity_m_s"],
              np.column_stack([t, eta, run["volumes"], run["max_velocity"]]).tolist())
    if run["stopped_early"]:
        raise RuntimeError(f"wave-tank: the run stopped early: {run['stopped_early']}")
    result = analyse_wave_tank(run, setup)
    plt = pyplot()
    fig, axes = plt.subplots(eta.shape[1], 1, figsize=(8, 2.2 * eta.shape[1]), sharex=True)
    for g, ax in enumerate(axes):
        ax.plot(t, eta[:, g], label="moorfsi")
        ax.plot(t, wave.elevation(run["gauge_x"][g], 0.0, t), "k--", lw=0.8, label="Fenton (no ramp)")
        ax.axvspan(result["window_start_s"], t[-1], color="0.9")
        ax.set_ylabel(f"eta at x={run['gauge_x'][g]:.3f} m")
    axes[0].legend(fontsize=7, loc="upper left")
    axes[-1].set_xlabel("t (s)")
    fig.tight_layout()
    fig.savefig(ctx.out_dir / "wave_tank_gauges.png", dpi=120)
    plt.close(fig)
    three = result["reflection_three_gauges"]
    if "error" in three:
        raise RuntimeError(f"wave-tank: the three-gauge reflection analysis failed: {three['error']}")
    kr = three["reflection_coefficient"]
    height_error = max(result["height_rel_errors"])
    drift = result["mean_level_drift_m"]
    height_drift = result["height_drift_last"]
    settled = setup.ramp_periods * wave.period + 2 * result["round_trip_time_s"]
    if result["window_start_s"] < settled:
        raise ValueError(f"wave-tank: the analysis window starts at {result['window_start_s']:.2f} s, before "
                         f"the ramp and two round trips of the tank ({settled:.2f} s): run more periods")
    ctx.note(
        f"Fenton wave H = {wave.height:.5g} m, T = {wave.period} s, depth {setup.depth} m, "
        f"lambda = {wave.wavelength:.5g} m (H/lambda = {wave.height / wave.wavelength:.4f}, zero "
        f"depth-mean mass transport), n_fourier {setup.n_fourier}. Tank {run['length']:.4g} m "
        f"(generation {setup.generation_wavelengths} lambda, working {setup.working_wavelengths} "
        f"lambda, absorption {setup.absorption_wavelengths} lambda, alpha_0 = 30/T), air "
        f"{setup.air_height} m. Layered mesh: dx = lambda/{setup.cells_per_wavelength}, dz = "
        f"H/{setup.cells_per_height:g} in |z| <= {setup.band_heights:g} H, graded x{setup.growth} "
        f"outside (h_far {run['case'].fluid.tank.h_far:.4g} m); {run['triangles']} triangles (the case "
        "moorfsi/validation/cases/wave_tank.toml with these numbers, built by moorfsi.build.fluid). "
        f"dt = T/{setup.steps_per_period}, "
        f"{setup.periods:g} periods, ramp {setup.ramp_periods:g} T; generation zone's air: "
        f"{setup.air!r}; level set relaxed in the zones: "
        f"generation {setup.relax_level_set_generation}, absorption {setup.relax_level_set_absorption}. Wall time {run['wall_s']:.0f} s. Analysis over the last "
        f"{setup.analysis_periods} periods from t = {result['window_start_s']:.3f} s. Gauges at x = "
        f"{', '.join(f'{x:.4f}' for x in run['gauge_x'])} m: zero-crossing heights "
        f"{', '.join(f'{h:.5f}' for h in result['heights_m'])} m (target {wave.height:.5f} m; "
        f"relative errors {', '.join(f'{e:.4f}' for e in result['height_rel_errors'])}); first "
        f"harmonic amplitudes {', '.join(f'{a:.5f}' for a in result['first_harmonic_m'])} m "
        f"(Fenton A_1 = {result['target_first_harmonic_m']:.5f} m). The window starts after the ramp and "
        f"two round trips of the tank at the group velocity {result['group_velocity_m_s']:.4f} m/s "
        f"({result['round_trip_time_s']:.2f} s each: generation zone -> far wall -> generation zone), so "
        "the far wall's reflection has come back twice and the tank is stationary. Reflection of the "
        "fundamental, three-gauge least squares (Mansard & Funke 1980; the metric): K_r = "
        f"{kr:.4f}, a_I = {three['incident_amplitude_m']:.5f} m; two-gauge (Goda & Suzuki 1976) per pair: "
        + "; ".join(f"{name}: " + (f"K_r = {p['reflection_coefficient']:.4f}, a_I = "
                                   f"{p['incident_amplitude_m']:.5f} m" if "error" not in p else p["error"])
                    for name, p in result["reflection"].items())
        + ". Crest-to-trough height / H per period (gauges 1-3), periods "
        + f"{max(0, len(result['height_per_period_over_H']) - 8)}.."
        + f"{len(result['height_per_period_over_H']) - 1}: "
        + "; ".join("/".join(f"{h:.3f}" for h in row) for row in result["height_per_period_over_H"][-8:])
        + ". Height spread over the last "
        f"{setup.analysis_periods} periods ((max - min) / mean of the crest-to-trough heights) per gauge: "
        f"{', '.join(f'{d:.4f}' for d in result['height_drift_per_gauge'])}"
        + f". Period-mean level drift over the window {drift:.3g} m, largest period-mean level "
        f"{result['mean_level_m']:.3g} m. Water volume change "
        f"{abs(run['volumes'][-1] / run['volumes'][0] - 1):.2e}.")
    return {
        "height_rel_error_max": Metric(height_error, reference=HEIGHT_GOAL, source="issue 6 goal",
                                       goal="< 0.03", met=height_error < HEIGHT_GOAL),
        "reflection_coefficient": Metric(kr, reference=REFLECTION_GOAL, source="issue 6 goal",
                                         goal="< 0.05", met=kr < REFLECTION_GOAL),
        "height_drift_last5": Metric(height_drift, reference=HEIGHT_DRIFT_GOAL, source="issue 14 goal",
                                     goal="< 0.02", met=height_drift < HEIGHT_DRIFT_GOAL),
        "mean_level_drift_m": Metric(drift, reference=MEAN_LEVEL_GOAL * wave.height,
                                     source="ours: 2 % of H over the analysis window",
                                     goal=f"< {MEAN_LEVEL_GOAL * wave.height:.3g}",
                                     met=drift < MEAN_LEVEL_GOAL * wave.height, unit="m"),
        "first_harmonic_rel_error_max": Metric(
            max(abs(a - result["target_first_harmonic_m"]) / result["target_first_harmonic_m"]
                for a in result["first_harmonic_m"]), goal="reported", met=None,
            source="Fenton A_1"),
    }
