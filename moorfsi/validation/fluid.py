"""Two-phase flow validations: still water (issue 6 item 1) and sloshing (thesis V.2.1)."""

from __future__ import annotations

import math
import time

import numpy as np

from moorfsi.io.results import pyplot, write_csv
from moorfsi.validation.registry import Metric, ValidationContext, validation_case


def _solver(length, height, depth, h, **kwargs):
    import ngsolve
    from moorfsi.fluid.mesh import Tank, tank_mesh
    from moorfsi.fluid.twophase import TwoPhaseSolver
    mesh = tank_mesh(Tank(length=length, height=height, depth=depth, h_far=h, h_surface=h))
    return TwoPhaseSolver(mesh, h, **kwargs)


@validation_case("still-water", "Issue 6 item 1: still water in a 2D air-water tank for 5 s: "
                 "spurious velocity and water-volume change")
def still_water(ctx: ValidationContext) -> dict[str, Metric]:
    import ngsolve
    from moorfsi.fluid.twophase import FluidProperties
    # quick: 0.2 m x 0.1 m tank, h = 1 cm; full: 0.4 m x 0.2 m, h = 4 mm
    length, height, h, dt = (0.2, 0.1, 1e-2, 2e-3) if ctx.quick else (0.4, 0.2, 4e-3, 1e-3)
    duration = 5.0
    solver = _solver(length, height, 0.5 * height, h, properties=FluidProperties())
    solver.set_initial(ngsolve.y)
    volume0 = solver.target_volume
    rows = []
    start = time.perf_counter()
    while solver.time < duration - 1e-9:
        info = solver.step(dt)
        rows.append([info.time, info.max_velocity, (info.water_volume - volume0) / volume0])
    wall = time.perf_counter() - start
    rows = np.array(rows)
    write_csv(ctx.out_dir / "still_water.csv", ["time_s", "max_velocity_m_s", "volume_change_rel"], rows.tolist())
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(6, 3.5))
    ax.semilogy(rows[:, 0], np.maximum(rows[:, 1], 1e-20))
    ax.set_xlabel("t (s)")
    ax.set_ylabel("max |u| (m/s)")
    fig.tight_layout()
    fig.savefig(ctx.out_dir / "still_water_velocity.png", dpi=120)
    plt.close(fig)
    umax = float(rows[:, 1].max())
    dv = float(np.abs(rows[:, 2]).max())
    ctx.note(f"Tank {length} m x {height} m, depth {0.5 * height} m, h = {h} m ({solver.mesh.ne} triangles), dt = {dt} s, "
             f"{len(rows)} steps, thesis default densities and viscosities plus the air artificial "
             f"viscosity 1e-2 m^2/s; wall time {wall:.1f} s. The balanced-force split p = p_d + P(phi) "
             "makes the still-water force vanish identically; the velocity is roundoff.")
    return {
        "max_spurious_velocity_m_s": Metric(umax, reference=1e-3, source="issue 6 goal", goal="< 1e-3",
                                            met=umax < 1e-3, unit="m/s"),
        "volume_change_rel": Metric(dv, reference=1e-4, source="issue 6 goal", goal="< 1e-4", met=dv < 1e-4),
    }


REDISTANCE_INTERVAL = 0.012  # s: the same physical interval for every dt


def _run_sloshing(h, dt, duration, mode):
    import ngsolve
    from moorfsi.fluid.twophase import FluidProperties
    solver = _solver(mode.tank_length, 0.1, mode.depth, h,
                     properties=FluidProperties(nu_water=0.0, nu_air=0.0),
                     redistance_every=max(1, round(REDISTANCE_INTERVAL / dt)))
    k = mode.wavenumber
    solver.set_initial(ngsolve.y - mode.amplitude * ngsolve.cos(k * ngsolve.x))
    gauge = solver.mesh(0.0, -0.5 * mode.depth)
    times, pressures, volumes = [0.0], [solver.pressure(gauge)], [solver.target_volume]
    n = int(round(duration / dt))
    for _ in range(n):
        info = solver.step(dt)
        times.append(info.time)
        pressures.append(solver.pressure(gauge))
        volumes.append(info.water_volume)
    return np.array(times), np.array(pressures), np.array(volumes), solver.mesh.ne


@validation_case("sloshing", "Thesis V.2.1: first-mode sloshing in a 0.1 m tank, left-wall "
                 "pressure vs the analytical standing wave, temporal convergence")
def sloshing(ctx: ValidationContext) -> dict[str, Metric]:
    from moorfsi.fluid.sloshing import LinearSloshingMode, correlation_error, mean_period
    mode = LinearSloshingMode(tank_length=0.1, depth=0.05, amplitude=0.005)
    periods = 5
    duration = periods * mode.period
    if ctx.quick:
        h, steps = 5e-3, [1.2e-3, 8.5e-4, 6e-4]
    else:
        h, steps = 2e-3, [5e-4, 2.5e-4, 1.25e-4]   # the thesis's finest dt is 1.25e-4 s
    runs = {}
    for dt in steps:
        start = time.perf_counter()
        t, p, vol, ne = _run_sloshing(h, dt, duration, mode)
        runs[dt] = dict(t=t, p=p, vol=vol, wall=time.perf_counter() - start)
    finest = steps[-1]
    common_t = np.linspace(0, duration, 2000)
    errors, period_errors, on_grid = [], [], {}
    for dt in steps:
        r = runs[dt]
        reference = mode.pressure(0.0, -0.5 * mode.depth, r["t"])
        errors.append(correlation_error(r["p"], reference))
        period_errors.append(abs(mean_period(r["t"], r["p"]) - mode.period) / mode.period)
        on_grid[dt] = np.interp(common_t, r["t"], r["p"])
    slope_vs_reference = float(np.polyfit(np.log(steps), np.log(errors), 1)[0])
    d1 = np.sqrt(np.mean((on_grid[steps[0]] - on_grid[steps[1]]) ** 2))
    d2 = np.sqrt(np.mean((on_grid[steps[1]] - on_grid[steps[2]]) ** 2))
    self_order = float(math.log(d1 / d2) / math.log(steps[0] / steps[1]))
    write_csv(ctx.out_dir / "sloshing_errors.csv", ["dt_s", "correlation_error", "period_rel_error", "wall_s"],
              [[dt, e, pe, runs[dt]["wall"]] for dt, e, pe in zip(steps, errors, period_errors)])
    r = runs[finest]
    write_csv(ctx.out_dir / "sloshing_pressure.csv", ["time_s", "p_moorfsi_Pa", "p_linear_Pa"],
              np.column_stack([r["t"], r["p"], mode.pressure(0.0, -0.5 * mode.depth, r["t"])]).tolist())
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(7, 3.5))
    for dt in steps:
        ax.plot(runs[dt]["t"], runs[dt]["p"], label=f"moorfsi dt={dt:g} s")
    ax.plot(r["t"], mode.pressure(0.0, -0.5 * mode.depth, r["t"]), "k--", label="linear standing wave")
    ax.set_xlabel("t (s)")
    ax.set_ylabel("p at left wall, z = -h/2 (Pa)")
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(ctx.out_dir / "sloshing_pressure.png", dpi=120)
    plt.close(fig)
    volume_drift = float(np.abs(r["vol"] / r["vol"][0] - 1).max())
    ctx.note(f"h = {h} m ({ne} triangles), dt = {steps} s, {periods} linear periods "
             f"(T = {mode.period:.4f} s). Reference: the LINEAR standing wave, not the thesis's "
             "third-order Tadjbakhsh & Keller solution (not implemented). Water inviscid; the air "
             "carries the artificial viscosity 1e-2 m^2/s (see docs/fluid.md). correlation_error "
             f"and period_rel_error are for the finest dt; correlation errors per dt {errors}; "
             f"temporal_order is the self-convergence order of the gauge signal over dt "
             f"{steps} (RMS differences {d1:.4g}, {d2:.4g} Pa); the slope of the correlation error "
             f"against the linear reference is {slope_vs_reference:.3f}. Max water-volume change "
             f"{volume_drift:.2e} (relative).")
    return {
        "correlation_error": Metric(errors[-1], reference=None, source="thesis V.2.1 (Fig. V.4, figure only)",
                                    goal="reported", met=None),
        "period_rel_error": Metric(period_errors[-1], reference=0.0, source="linear dispersion relation",
                                   goal="reported", met=None),
        "temporal_order": Metric(self_order, reference=0.8, source="thesis V.2.1 (Fig. V.4)",
                                 goal=">= 0.8", met=self_order >= 0.8),
        "temporal_order_vs_linear_reference": Metric(slope_vs_reference, reference=0.8,
                                                     source="thesis V.2.1 (Fig. V.4)", goal="reported", met=None),
        "volume_change_rel": Metric(volume_drift, goal="< 1e-4", met=volume_drift < 1e-4),
    }
