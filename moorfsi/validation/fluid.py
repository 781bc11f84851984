"""Two-phase flow validations: still water (issue 6 item 1) and sloshing (thesis V.2.1).

Each tank is a case file of ``moorfsi/validation/cases`` (still_water.toml, sloshing.toml),
modified for the run (the full tank, the refinement ladder), validated by
``moorfsi.case.loader.load_case_data`` and built by ``moorfsi.build.fluid.build_solver``,
the path of ``moorfsi run``; :func:`fixed_steps` steps it at the case's ``dt_max``."""

from __future__ import annotations

import math
import time
import tomllib

import numpy as np

from moorfsi.analysis import correlation_error, mean_period
from moorfsi.case.loader import load_case_data
from moorfsi.io.results import pyplot, write_csv
from moorfsi.validation.registry import Metric, ValidationContext, validation_case


def case_data(filename: str) -> dict:
    """The parsed TOML of ``moorfsi/validation/cases/<filename>``, a dict to modify."""
    return tomllib.loads(ValidationContext.case_path(filename).read_text(encoding="utf-8"))


def validated(data: dict, filename: str):
    """``data`` (from :func:`case_data`, modified) as a validated Case (CaseError names the key)."""
    return load_case_data(data, f"{filename} (as set by the validation)")


def build(case, **keywords):
    """The TwoPhaseSolver of ``case`` (``moorfsi.build.fluid.build_solver``)."""
    from moorfsi.build.fluid import build_solver
    return build_solver(case.fluid, case.waves, case.environment, **keywords)


def fixed_steps(solver, dt: float, n_steps: int, record) -> str | None:
    """``n_steps`` steps of ``dt`` (s) through ``solver.steps``, ``record(info)`` after each
    (a progress bar under ``moorfsi validate``).

    Returns None, or the message of the ``FluidDivergenceError`` that stopped the run (the
    solver is back at its last good step; the records end there).  No ``t_end``: ``steps``
    would cut the last step to land on it, and n dt summed in floating point misses n dt
    by up to ~1e-12 s (the last step an ulp short, or for 12,800 steps of 1 ms a 12,801st
    step of 1.7e-12 s)."""
    from itertools import islice

    from moorfsi.fluid.twophase import FluidDivergenceError
    from moorfsi.validation.registry import progress

    with progress(f"{n_steps} fluid steps of {dt:.3g} s", n_steps) as advance:
        try:
            for info in islice(solver.steps(lambda s: dt), n_steps):
                record(info)
                advance()
        except FluidDivergenceError as error:
            return str(error)
    return None


def step_count(fluid) -> int:
    """Fixed steps of ``fluid.dt_max`` in ``fluid.duration`` (rounded)."""
    return int(round(fluid.duration / fluid.dt_max))


#: the full still-water tank (the quick one is still_water.toml): m, m, m, s
STILL_WATER_FULL = dict(length=0.4, height=0.2, h=4e-3, dt=1e-3)


def still_water_case(quick: bool = True, duration: float | None = None):
    """The still-water tank: still_water.toml (quick) or STILL_WATER_FULL; ``duration``
    (s) shortens it."""
    data = case_data("still_water.toml")
    fluid = data["fluid"]
    if not quick:
        full = STILL_WATER_FULL
        fluid["tank"].update(length=full["length"], height=full["height"], depth=0.5 * full["height"],
                             h_far=full["h"])
        fluid["dt_max"] = full["dt"]
    if duration is not None:
        fluid["duration"] = duration
    return validated(data, "still_water.toml")


def run_still_water(case) -> tuple[np.ndarray, int, float, str | None]:
    """Rows (time s, max |u| m/s, relative volume change) of the still-water case, the
    triangles, the wall time (s) and the stopped-early message (or None)."""
    solver = build(case)
    volume0 = solver.target_volume
    rows = []
    start = time.perf_counter()
    stopped = fixed_steps(solver, case.fluid.dt_max, step_count(case.fluid), lambda info: rows.append(
        [info.time, info.max_velocity, (info.water_volume - volume0) / volume0]))
    return np.array(rows), solver.mesh.ne, time.perf_counter() - start, stopped


@validation_case("still-water", "Issue 6 item 1: still water in a 2D air-water tank for 5 s: "
                 "spurious velocity and water-volume change")
def still_water(ctx: ValidationContext) -> dict[str, Metric]:
    case = still_water_case(ctx.quick)
    tank, dt = case.fluid.tank, case.fluid.dt_max
    length, height, h = tank.length, tank.height, tank.h_far
    rows, triangles, wall, stopped = run_still_water(case)
    if stopped:
        raise RuntimeError(f"still-water: the run stopped early: {stopped}")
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
    ctx.note(f"Tank {length} m x {height} m, depth {tank.depth} m, h = {h} m ({triangles} triangles), dt = {dt} s, "
             f"{len(rows)} steps (the case moorfsi/validation/cases/still_water.toml"
             f"{'' if ctx.quick else ', enlarged and refined'}, built by moorfsi.build.fluid), "
             "thesis default densities and viscosities plus the air artificial "
             f"viscosity 1e-2 m^2/s; wall time {wall:.1f} s. The balanced-force split p = p_d + P(phi) "
             "makes the still-water force vanish identically; the velocity is roundoff.")
    return {
        "max_spurious_velocity_m_s": Metric(umax, reference=1e-3, source="issue 6 goal", goal="< 1e-3",
                                            met=umax < 1e-3, unit="m/s"),
        "volume_change_rel": Metric(dv, reference=1e-4, source="issue 6 goal", goal="< 1e-4", met=dv < 1e-4),
    }


REDISTANCE_INTERVAL = 0.0192  # s: the same physical interval for every dt
#: the dt ladder (s) of the quick (h = 2.5 mm) and full (h = 1.25 mm) validation; its largest
#: step is at the edge of the range omega_max dt < ~0.3 where the explicit surface's error is
#: temporal (omega_max = sqrt(g pi / h): 0.27 at 2.5 mm, 0.38 at 1.25 mm; docs/sloshing.md)
SLOSHING_STEPS = [2.4e-3, 1.2e-3, 6e-4]
SLOSHING_MESH = {"quick": 2.5e-3, "full": 1.25e-3}   # m
CORRELATION_GOAL = 4e-4      # issue 14: a third of the 0.12 % of the explicit predictor's full run
PERIOD_GOAL = 1e-3           # issue 14
# up-crossings of the gauge pressure counted between -/+ 0.5 of its amplitude (the
# redistancing makes ~0.2 Pa step-to-step jumps)
SLOSHING_PERIOD_BAND = 0.5
GAUGE = (0.0, -0.025)         # left wall, mid-depth (thesis V.2.1: x3 = 0.5 h_mwl above the bed)


def sloshing_case(h: float | None = None, dt: float | None = None, duration: float | None = None,
                  time_scheme: str | None = None, redistance_interval: float = REDISTANCE_INTERVAL,
                  convection: str | None = None):
    """sloshing.toml with the ladder's mesh size ``h`` (m), fixed ``dt`` (s; the redistancing
    every ``redistance_interval`` s, 0: never), ``duration`` (s), ``time_scheme``
    ("euler", "bdf2") and the predictor's ``convection`` ("explicit", "skew")."""
    data = case_data("sloshing.toml")
    fluid = data["fluid"]
    if time_scheme is not None:
        fluid["time_scheme"] = time_scheme
    if convection is not None:
        fluid["convection"] = convection
    if h is not None:
        fluid["tank"]["h_far"] = h
    if dt is not None:
        fluid["dt_max"] = dt
        fluid["redistance_every"] = max(1, round(redistance_interval / dt)) if redistance_interval else 0
    if duration is not None:
        fluid["duration"] = duration
    return validated(data, "sloshing.toml")


def sloshing_mode(case, air: bool = True):
    """The third-order standing wave of the sloshing case's tank and initial amplitude;
    ``air``: with the linear frequency correction for the case's air above the water, up
    to the tank's lid (``two_layer_frequency_ratio``: +0.12 % on the period here), the
    two-phase system the solver solves; ``air = False``: Tadjbakhsh & Keller's single
    fluid."""
    from moorfsi.fluid.sloshing import ThirdOrderSloshingMode
    fluid = case.fluid
    gas = dict(rho_air=fluid.rho_air, air_height=fluid.tank.height - fluid.tank.depth) if air else {}
    return ThirdOrderSloshingMode(tank_length=fluid.tank.length, depth=fluid.tank.depth,
                                  amplitude=fluid.initial.amplitude, gravity=case.environment.gravity,
                                  rho_water=fluid.rho_water, **gas)


def amplitude_loss_per_period(t, signal, reference, period: float, periods: int) -> tuple[float, list[float]]:
    """Numerical damping: 1 - exp(s), s the least-squares slope over k of log(A_k / R_k),
    A_k and R_k the first-harmonic amplitudes of ``signal`` and ``reference`` (arrays on
    the times ``t``, s) over period k = 0 .. periods - 1 of ``period`` (s).  Positive: the
    signal loses amplitude against the reference; negative: it gains.  Returns the loss
    per period and the ratios A_k / R_k.  Only the periods the record covers whole are
    used (at least two are needed)."""
    from moorfsi.analysis import first_harmonic
    t = np.asarray(t, dtype=float)
    periods = min(periods, int(np.floor((t[-1] - t[0]) / period * (1 + 1e-12))))
    if periods < 2:
        raise ValueError(f"amplitude_loss_per_period: the record ({t[-1] - t[0]:.6g} s) covers fewer than "
                         f"two periods of {period:.6g} s")
    ratios = []
    for k in range(periods):
        ours = first_harmonic(t, signal, period, k * period, 1, resample=256).amplitude
        theirs = first_harmonic(t, reference, period, k * period, 1, resample=256).amplitude
        ratios.append(float(ours / theirs))
    slope = float(np.polyfit(np.arange(periods), np.log(ratios), 1)[0])
    return 1.0 - math.exp(slope), ratios


def run_sloshing(h, dt, duration, time_scheme: str | None = None,
                 redistance_interval: float = REDISTANCE_INTERVAL, convection: str | None = None):
    """Left-wall gauge pressure and wall elevation of a two-phase run from the third-order
    initial state: times (s), pressures (Pa), water volumes, elevations at x = 0 (m; the
    exact P1 zero of the level set on the wall line) and the triangle count."""
    import ngsolve

    from moorfsi.fluid.probes import VerticalLineGauge
    ngsolve.SetNumThreads(1)
    case = sloshing_case(h, dt, duration, time_scheme, redistance_interval, convection)
    solver = build(case)
    gauge = solver.mesh(*GAUGE)
    wall = VerticalLineGauge(solver.mesh, [GAUGE[0]])
    times, pressures, volumes = [0.0], [solver.pressure(gauge)], [solver.target_volume]
    elevations = [wall(solver.phi)[0]]

    def record(info):
        times.append(info.time)
        pressures.append(solver.pressure(gauge))
        volumes.append(info.water_volume)
        elevations.append(wall(solver.phi)[0])

    stopped = fixed_steps(solver, dt, step_count(case.fluid), record)
    if stopped:
        raise RuntimeError(f"sloshing (h = {h} m, dt = {dt} s): the run stopped early: {stopped}")
    return np.array(times), np.array(pressures), np.array(volumes), np.array(elevations), solver.mesh.ne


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
    out["signal_order_vs_reference"] = _order(steps, out["rms_error"])
    # numerical damping: the gauge pressure's first harmonic period by period against the
    # third-order one (the wall elevation's, noisier on coarse meshes, beside it)
    out["amplitude_loss_per_period"], out["amplitude_ratios"], out["elevation_loss_per_period"] = [], [], []
    for dt in steps:
        t = runs[dt]["t"]
        loss, ratios = amplitude_loss_per_period(t, runs[dt]["p"], mode.pressure(*GAUGE, t), mode.period, periods)
        out["amplitude_loss_per_period"].append(loss)
        out["amplitude_ratios"].append(ratios)
        if "eta" in runs[dt]:
            out["elevation_loss_per_period"].append(amplitude_loss_per_period(
                t, runs[dt]["eta"], mode.elevation(GAUGE[0], t), mode.period, periods)[0])
    out["period_rel_error"] = [abs(T - mode.period) / mode.period for T in out["period"]]
    out["period_rel_error_linear"] = [abs(T - linear.period) / linear.period for T in out["period"]]
    return out


@validation_case("sloshing", "Thesis V.2.1: first-mode sloshing in a 0.1 m tank, left-wall "
                 "pressure vs the third-order standing wave, temporal convergence")
def sloshing(ctx: ValidationContext) -> dict[str, Metric]:
    from moorfsi.fluid.sloshing import LinearSloshingMode
    case = sloshing_case()
    if tuple(case.fluid.pressure_gauges[0]) != GAUGE:
        raise ValueError(f"sloshing.toml: pressure_gauges[0] = {case.fluid.pressure_gauges[0]}, the "
                         f"validation's gauge is {GAUGE}")
    mode = sloshing_mode(case)                      # with the air's frequency correction
    single_phase = sloshing_mode(case, air=False)   # Tadjbakhsh & Keller's single fluid
    linear = LinearSloshingMode(tank_length=mode.tank_length, depth=mode.depth, amplitude=mode.amplitude,
                                gravity=mode.gravity, rho_water=mode.rho_water)
    periods = 5
    # dt halves, so every coarse time is also a fine time (the ladder: SLOSHING_STEPS)
    h, steps = SLOSHING_MESH["quick" if ctx.quick else "full"], SLOSHING_STEPS
    duration = periods * mode.period
    runs = {}
    for dt in steps:
        start = time.perf_counter()
        t, p, vol, eta, ne = run_sloshing(h, dt, duration)
        runs[dt] = dict(t=t, p=p, vol=vol, eta=eta, wall=time.perf_counter() - start)
    c = sloshing_convergence(runs, steps, mode, linear, periods)
    c_single = sloshing_convergence(runs, steps, single_phase, linear, periods)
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
        f"h = {h} m ({ne} triangles), dt = {steps} s, {duration:.3f} s simulated (the case "
        "moorfsi/validation/cases/sloshing.toml with the ladder's h_far, dt_max, duration and "
        "redistance_every, built by moorfsi.build.fluid; explicit convection, air artificial viscosity 2 m/s x h, "
        f"redistancing every {REDISTANCE_INTERVAL} s); metrics over the first {periods} periods. Reference: the "
        "third-order (Tadjbakhsh & Keller 1960) standing wave with its frequency scaled by the linear two-layer "
        "factor for the air above the water up to the lid (Lamb 1932, art. 231; the air's inertia lengthens "
        f"the period by {100 * (single_phase.angular_frequency / mode.angular_frequency - 1):.3f} %): "
        f"T = {mode.period:.5f} s (single fluid {single_phase.period:.5f} s, linear {linear.period:.5f} s). "
        "Initial state: third-order eta at t = 0, fluid at rest, pressure from the solver's projection. Water "
        "inviscid. Gauge at the left wall, mid-depth. correlation_error and period_rel_error are for the finest "
        f"dt. Per dt: correlation error {_fmt(c['correlation_error'])} (against the single fluid "
        f"{_fmt(c_single['correlation_error'])}, the linear wave {_fmt(c['correlation_error_linear'])}); mean "
        f"periods {_fmt(c['period'], 6)} s; RMS deviation from the reference signal (means removed) "
        f"{_fmt(c['rms_error'])} Pa (single fluid {_fmt(c_single['rms_error'])} Pa). "
        f"temporal_order = self-convergence of the gauge signal (RMS differences of successive dt "
        f"{_fmt(c['rms_differences'])} Pa; the same order period by period {_fmt(c['self_order_per_period'], 3)}); "
        "temporal_order_vs_reference = slope of the correlation error against the reference signal over dt "
        "(the thesis's Fig. V.4 measure; 1 - r is quadratic in the signal error, so a first-order signal "
        "error gives 2); signal_order_vs_reference = the slope of the RMS deviation. "
        "amplitude_loss_per_period: 1 - exp(slope) of log(A_k / A_k^ref) over the whole periods k the "
        "record covers, A_k the first harmonic of the gauge pressure over period k (positive: numerical "
        "damping; negative: a numerical gain); per dt "
        f"{_fmt(c['amplitude_loss_per_period'])}, ratios A_k / A_k^ref at the finest dt "
        f"{_fmt(c['amplitude_ratios'][-1])}; the same from the wall elevation (x = 0, the level set's zero "
        f"on the wall line) {_fmt(c['elevation_loss_per_period'])}. "
        f"Max water-volume change {volume_drift:.2e} (relative).")
    order, loss = c["order_vs_reference"], c["amplitude_loss_per_period"][-1]
    reference = "third-order standing wave with the air's frequency correction (Tadjbakhsh & Keller 1960; Lamb 1932)"
    return {
        "correlation_error": Metric(error, reference=CORRELATION_GOAL, source=reference + "; goal: issue 14",
                                    goal=f"<= {CORRELATION_GOAL}", met=error <= CORRELATION_GOAL),
        "correlation_error_single_phase": Metric(c_single["correlation_error"][-1],
                                                 source="Tadjbakhsh & Keller 1960 (no air)", goal="reported"),
        "correlation_error_vs_linear": Metric(c["correlation_error_linear"][-1], goal="reported", met=None),
        "period_rel_error": Metric(period_error, reference=PERIOD_GOAL, source=reference + "; goal: issue 14",
                                   goal=f"< {PERIOD_GOAL}", met=period_error < PERIOD_GOAL),
        "period_rel_error_single_phase": Metric(c_single["period_rel_error"][-1],
                                                source="Tadjbakhsh & Keller 1960 (no air)", goal="reported"),
        "period_rel_error_vs_linear": Metric(c["period_rel_error_linear"][-1], goal="reported", met=None),
        # the self-convergence has no thesis number beside it: the thesis's 0.8 (Fig. V.4) is
        # the slope against the analytical signal, temporal_order_vs_reference (issue 14)
        "temporal_order": Metric(self_order, reference=1.0, source="backward Euler (self-convergence)",
                                 goal="reported", met=None),
        "temporal_order_vs_reference": Metric(order, reference=0.8, source="thesis V.2.1 (Fig. V.4)",
                                              goal=">= 0.8", met=order >= 0.8),
        "signal_order_vs_reference": Metric(c["signal_order_vs_reference"], reference=1.0,
                                            source="backward Euler", goal="reported"),
        "amplitude_loss_per_period": Metric(loss, reference=0.005,
                                            source="issue 14 goal (inviscid sloshing does not decay)",
                                            goal="|loss| <= 0.005", met=abs(loss) <= 0.005),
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
