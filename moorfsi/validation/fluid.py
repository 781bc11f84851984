"""Two-phase flow validations: still water (issue 6 item 1) and sloshing (thesis V.2.1)."""

from __future__ import annotations

import math
import time

import numpy as np

from moorfsi.analysis import correlation_error, mean_period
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
QUICK_STEPS = [2.4e-3, 1.2e-3, 6e-4]   # s; h = 5 mm
# up-crossings of the gauge pressure counted between -/+ 0.5 of its amplitude (the
# redistancing makes ~0.2 Pa step-to-step jumps)
SLOSHING_PERIOD_BAND = 0.5
GAUGE = (0.0, -0.025)         # left wall, mid-depth (thesis V.2.1: x3 = 0.5 h_mwl above the bed)


def _run_sloshing(h, dt, duration, mode):
    """Left-wall gauge pressure of a two-phase run from the third-order initial state."""
    import ngsolve
    from moorfsi.fluid.sloshing import third_order_initial_state
    from moorfsi.fluid.twophase import FluidProperties
    ngsolve.SetNumThreads(1)
    solver = _solver(mode.tank_length, 0.1, mode.depth, h,
                     properties=FluidProperties(nu_water=0.0, nu_air=0.0),
                     redistance_every=max(1, round(REDISTANCE_INTERVAL / dt)))
    solver.set_initial(*third_order_initial_state(mode))
    gauge = solver.mesh(*GAUGE)
    times, pressures, volumes = [0.0], [solver.pressure(gauge)], [solver.target_volume]
    for _ in range(int(round(duration / dt))):
        info = solver.step(dt)
        times.append(info.time)
        pressures.append(solver.pressure(gauge))
        volumes.append(info.water_volume)
    return np.array(times), np.array(pressures), np.array(volumes), solver.mesh.ne


def _fmt(values, digits=4):
    return "[" + ", ".join(f"{v:.{digits}g}" for v in values) + "]"


def _order(steps, values):
    """Least-squares slope of log(values) against log(steps)."""
    return float(np.polyfit(np.log(steps), np.log(values), 1)[0])


def sloshing_convergence(runs: dict, steps: list, mode, linear, periods: int = 5) -> dict:
    """Errors of gauge signals runs[dt] = {"t", "p"} (s, Pa) over the first ``periods``
    periods of ``mode``: correlation error (1 - Pearson) against the third-order and the
    linear signal, mean period, and two temporal orders over the dt in ``steps``
    (decreasing, each an integer fraction of the first):

    self_order: log(d1 / d2) / log(dt0 / dt1), d_i the RMS difference of the signals of
        steps[i] and steps[i + 1] on the coarsest step's times (no interpolation);
    rms_error: RMS of (p - p_third_order) minus its mean (Pa; the air column offsets p);
    order_vs_reference: least-squares slope of log(correlation error vs third order)
        against log(dt) (the thesis's Fig. V.4 measure; it includes the spatial error).
    """
    out = {"correlation_error": [], "correlation_error_linear": [], "period": [], "rms_error": []}
    end = periods * mode.period + 1e-9
    for dt in steps:
        t, p = runs[dt]["t"], runs[dt]["p"]
        window = t <= end
        out["correlation_error"].append(correlation_error(p[window], mode.pressure(*GAUGE, t[window])))
        out["correlation_error_linear"].append(correlation_error(p[window], linear.pressure(*GAUGE, t[window])))
        out["period"].append(mean_period(t[window], p[window], direction="up", band=SLOSHING_PERIOD_BAND,
                                         remove_mean=True))
        deviation = p[window] - mode.pressure(*GAUGE, t[window])
        out["rms_error"].append(float(np.sqrt(np.mean((deviation - deviation.mean()) ** 2))))
    coarse = runs[steps[0]]["t"] <= end
    samples = []
    for dt in steps:
        stride = int(round(steps[0] / dt))
        if abs(stride * dt - steps[0]) > 1e-9 * steps[0]:
            raise ValueError(f"sloshing_convergence: dt = {dt} does not divide {steps[0]}")
        samples.append(runs[dt]["p"][::stride][:int(coarse.sum())])
    out["rms_differences"] = [float(np.sqrt(np.mean((a - b) ** 2))) for a, b in zip(samples, samples[1:])]
    d = out["rms_differences"]
    out["self_order"] = float(math.log(d[0] / d[1]) / math.log(steps[0] / steps[1])) if len(d) >= 2 else float("nan")
    # the same order period by period (a late instability shows up as a falling order)
    times = runs[steps[0]]["t"][coarse]
    out["self_order_per_period"] = []
    for k in range(periods):
        part = (times >= k * mode.period) & (times < (k + 1) * mode.period)
        dk = [np.sqrt(np.mean((a[part] - b[part]) ** 2)) for a, b in zip(samples, samples[1:])]
        out["self_order_per_period"].append(
            float(math.log(dk[0] / dk[1]) / math.log(steps[0] / steps[1])) if len(dk) >= 2 else float("nan"))
    out["order_vs_reference"] = _order(steps, out["correlation_error"])
    out["period_rel_error"] = [abs(T - mode.period) / mode.period for T in out["period"]]
    out["period_rel_error_linear"] = [abs(T - linear.period) / linear.period for T in out["period"]]
    return out


@validation_case("sloshing", "Thesis V.2.1: first-mode sloshing in a 0.1 m tank, left-wall "
                 "pressure vs the third-order standing wave, temporal convergence")
def sloshing(ctx: ValidationContext) -> dict[str, Metric]:
    from moorfsi.fluid.sloshing import LinearSloshingMode, ThirdOrderSloshingMode
    mode = ThirdOrderSloshingMode(tank_length=0.1, depth=0.05, amplitude=0.005)
    linear = LinearSloshingMode(tank_length=0.1, depth=0.05, amplitude=0.005)
    periods = 5
    # dt halves, so every coarse time is also a fine time; the largest dt is near the
    # gravity-wave limit of the splitting (docs/fluid.md)
    if ctx.quick:
        h, steps, duration = 5e-3, QUICK_STEPS, periods * mode.period
    else:
        h, steps, duration = 2.5e-3, [1.2e-3, 6e-4, 3e-4], 3.0     # thesis: T_sim = 3 s
    runs = {}
    for dt in steps:
        start = time.perf_counter()
        t, p, vol, ne = _run_sloshing(h, dt, duration, mode)
        runs[dt] = dict(t=t, p=p, vol=vol, wall=time.perf_counter() - start)
    c = sloshing_convergence(runs, steps, mode, linear, periods)
    finest = runs[steps[-1]]
    write_csv(ctx.out_dir / "sloshing_errors.csv",
              ["dt_s", "correlation_error_vs_third_order", "correlation_error_vs_linear", "mean_period_s",
               "period_rel_error_vs_third_order", "rms_deviation_Pa", "wall_s"],
              [[dt, c["correlation_error"][i], c["correlation_error_linear"][i], c["period"][i],
                c["period_rel_error"][i], c["rms_error"][i], runs[dt]["wall"]] for i, dt in enumerate(steps)])
    write_csv(ctx.out_dir / "sloshing_pressure.csv", ["time_s", "p_moorfsi_Pa", "p_third_order_Pa", "p_linear_Pa"],
              np.column_stack([finest["t"], finest["p"], mode.pressure(*GAUGE, finest["t"]),
                               linear.pressure(*GAUGE, finest["t"])]).tolist())
    _plot_sloshing(ctx, runs, steps, mode, linear)
    volume_drift = float(np.abs(finest["vol"] / finest["vol"][0] - 1).max())
    error, period_error, self_order = c["correlation_error"][-1], c["period_rel_error"][-1], c["self_order"]
    ctx.note(
        f"h = {h} m ({ne} triangles), dt = {steps} s, {duration:.3f} s simulated; metrics over the first "
        f"{periods} periods of the third-order (Tadjbakhsh & Keller 1960) standing wave, T = {mode.period:.5f} s "
        f"(linear {linear.period:.5f} s). Initial state: third-order eta at t = 0, fluid at rest, pressure "
        "from the solver's projection. Water inviscid; the air carries the artificial viscosity 1e-2 m^2/s "
        "(docs/fluid.md). Gauge at the left wall, mid-depth. correlation_error and period_rel_error are for "
        f"the finest dt. Per dt: correlation error vs third order {_fmt(c['correlation_error'])}, vs linear "
        f"{_fmt(c['correlation_error_linear'])}; mean periods {_fmt(c['period'], 6)} s; RMS deviation from the "
        f"third-order signal (mean removed) {_fmt(c['rms_error'])} Pa. "
        f"temporal_order = self-convergence of the gauge signal (RMS differences of successive dt "
        f"{_fmt(c['rms_differences'])} Pa; the same order period by period {_fmt(c['self_order_per_period'], 3)}); "
        "temporal_order_vs_reference = slope of the correlation error against "
        "the third-order signal over dt (the thesis's Fig. V.4 measure, which includes the spatial error). "
        f"Max water-volume change {volume_drift:.2e} (relative).")
    return {
        "correlation_error": Metric(error, reference=None, source="thesis V.2.1 (Fig. V.4, figure only)",
                                    goal="reported", met=None),
        "correlation_error_vs_linear": Metric(c["correlation_error_linear"][-1], goal="reported", met=None),
        "period_rel_error": Metric(period_error, reference=0.0,
                                   source="third-order period (Tadjbakhsh & Keller 1960)", goal="reported",
                                   met=None),
        "period_rel_error_vs_linear": Metric(c["period_rel_error_linear"][-1], goal="reported", met=None),
        "temporal_order": Metric(self_order, reference=0.8, source="thesis V.2.1 (Fig. V.4)",
                                 goal=">= 0.8", met=self_order >= 0.8),
        "temporal_order_vs_reference": Metric(c["order_vs_reference"], reference=0.8,
                                              source="thesis V.2.1 (Fig. V.4)", goal="reported", met=None),
        "temporal_order_first_period": Metric(c["self_order_per_period"][0], reference=1.0,
                                              source="backward Euler", goal="reported", met=None),
        "volume_change_rel": Metric(volume_drift, goal="< 1e-4", met=volume_drift < 1e-4),
    }


def _plot_sloshing(ctx, runs, steps, mode, linear):
    plt = pyplot()
    fig, (ax, phase) = plt.subplots(1, 2, figsize=(10, 3.6), gridspec_kw=dict(width_ratios=[2, 1]))
    finest = runs[steps[-1]]
    t = np.linspace(0, finest["t"][-1], 3000)
    for dt in steps:
        ax.plot(runs[dt]["t"], runs[dt]["p"], lw=0.8, label=f"moorfsi dt={dt:g} s")
    ax.plot(t, mode.pressure(*GAUGE, t), "k--", lw=1, label="third order (TK 1960)")
    ax.plot(t, linear.pressure(*GAUGE, t), "k:", lw=1, label="linear")
    ax.set_xlabel("t (s)")
    ax.set_ylabel("p at left wall, z = -h/2 (Pa)")
    ax.legend(fontsize=7)
    # dp/dt over the coarsest dt: the step-to-step pressure noise (~0.2 Pa jumps at each
    # redistancing) would dominate a finest-dt difference quotient
    stride = int(round(steps[0] / steps[-1]))
    ts, ps = finest["t"][::stride], finest["p"][::stride]
    phase.plot(ps, np.gradient(ps, ts), lw=0.6, label=f"moorfsi dt={steps[-1]:g} s (sampled every {steps[0]:g} s)")
    phase.plot(mode.pressure(*GAUGE, t), np.gradient(mode.pressure(*GAUGE, t), t), "k--", lw=1, label="third order")
    phase.set_xlabel("p (Pa)")
    phase.set_ylabel("dp/dt (Pa/s)")
    phase.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(ctx.out_dir / "sloshing_pressure.png", dpi=120)
    plt.close(fig)
