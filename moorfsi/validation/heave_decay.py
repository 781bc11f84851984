"""Thesis V.4.1: heave free decay of a half-immersed horizontal cylinder (issue 15 item 3).

Ours: ``cases/fluid_heave_decay.toml`` (D = 0.1524 m, density 0.5, released 2.54 cm
below rest, water 1.22 m) run by the coupled CSS loop, exactly as ``moorfsi run`` runs it.
The reference is linear potential theory for the same section, solved on its own:
A(w) and B(w) per metre from ``moorfsi.hydro.section2d`` (frequency-domain FE), then

- the Cummins time-domain decay (m + A_inf) x'' + int K(t - s) x'(s) ds + C x = 0 from the
  same release, A_inf = rho pi a^2 / 2 (exact for a half-immersed circle: the full circle's
  heave potential is odd in z), K(t) the retardation function of B, C = 2 rho g a; the
  period and the decrement are taken from both series by the same analysis
  (``decay_measures``);
- the complex root of the Cummins equation, beside it.

Metrics: ``period_s`` (twice the mean interval between zero crossings of the heave about
the rest level z = 0, where the case's water settles) and ``mean_crest_log_decrement``
(mean ln of successive crest ratios, per cycle) over the cycles whose crests in the
reference stand above the noise floor, 5 % of the release (``analysis_window``: the same
number of crossings and crests in both series), and ``period_rel_error``, ``decrement_rel_error`` against the Cummins series over
the same cycles.  The goals are the issue's: period within 2 %, decrement within 10 %.
The full version also runs the case on a finer mesh (``FINE_MESH``: 2/3 of the band and
wall sizes, over the analysis window only) on the other core: the same metrics there
(``*_fine_mesh``) and how far they moved (``*_mesh_change``), the space convergence.
Beside them, the same analysis over the whole record (``*_whole_record``: after about 2 s
the motion is at the fluid's own residual level, 0.3-0.5 mm, where linear theory has
0.1-0.3 mm; docs/fsi.md, V.4.1) and over the first two periods.
"""

from __future__ import annotations

import csv
import math
import time

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from moorfsi.validation._plots import finish_figure  # noqa: E402
from moorfsi.validation._side_by_side import replace_keys, run_side_by_side, wall_text  # noqa: E402
from moorfsi.validation.registry import Metric, ValidationContext, validation_case  # noqa: E402

RADIUS = 0.0762
DEPTH = 1.22
DENSITY = 998.2
GRAVITY = 9.81
RELEASE = -0.0254
#: s: the first two periods, the quick run's whole record
EARLY_WINDOW = 1.25
#: the finer mesh of the full validation (2/3 of the case's band and wall sizes), run over
#: the analysis window only (its six crossings end at 1.71 s)
FINE_MESH = {"duration": "2.0", "fluid.tank.h_surface": "0.008", "h_wall": "0.004"}


def decay_measures(t, z, level: float | None = None) -> dict:
    """Period (s) and crest log decrement (per cycle) of a decaying heave record.

    Zero crossings of z about ``level`` (m; default the mean of its last second, or 0 for
    a record of 2 s or less) give the half periods; crests are the maxima between an up-
    and a down-crossing."""
    t, z = np.asarray(t, float), np.asarray(z, float)
    if level is None:
        level = np.mean(z[t > t[-1] - 1.0]) if t[-1] > 2.0 else 0.0
    x = z - level
    sign = np.sign(x)
    index = np.nonzero(sign[1:] * sign[:-1] < 0)[0]
    crossings = t[index] - x[index] * (t[index + 1] - t[index]) / (x[index + 1] - x[index])
    period = 2 * float(np.mean(np.diff(crossings))) if len(crossings) >= 2 else float("nan")
    crests = []
    for a, b in zip(index[:-1], index[1:]):
        piece = x[a + 1:b + 1]
        if len(piece) and piece.max() > 0 and abs(piece.max()) >= abs(piece.min()):
            crests.append(piece.max())
    crests = np.array(crests)
    ratios = crests[:-1] / crests[1:] if len(crests) >= 2 else np.array([])
    ratios = ratios[ratios > 0]
    decrement = float(np.mean(np.log(ratios))) if len(ratios) else float("nan")
    return {"period": period, "decrement": decrement, "crossings": crossings, "crests": crests,
            "level": level}


#: crests below this fraction of the release are left out of the windowed measures: on the
#: case's mesh the fluid's own residual motion is 0.3-0.5 mm (1-2 % of the release) after 2 s
#: (docs/fsi.md, V.4.1), and a crest must stand well above it for its ratio to mean anything
FLOOR_FRACTION = 0.05


def analysis_window(reference: dict, release: float, floor_fraction: float = FLOOR_FRACTION) -> tuple[int, int]:
    """(zero crossings, crests) of the reference decay ``reference`` (``decay_measures``)
    above the floor: its crests while they exceed ``floor_fraction`` x |release| (m), and
    the zero crossings around them (an up- and a down-crossing per crest, the motion
    starting from a trough)."""
    floor = floor_fraction * abs(release)
    crests = 0
    while crests < len(reference["crests"]) and reference["crests"][crests] > floor:
        crests += 1
    if crests < 2:
        raise ValueError(f"the reference has {crests} crest(s) above {floor * 1000:.2f} mm: no decrement")
    return min(2 * crests, len(reference["crossings"])), crests


def window_measures(measures: dict, crossings: int, crests: int) -> dict:
    """Period (s) from the first ``crossings`` zero crossings and crest log decrement from
    the first ``crests`` crests of ``decay_measures``'s result (the same counts for both
    series: the reference's, ``analysis_window``)."""
    times, peaks = measures["crossings"][:crossings], measures["crests"][:crests]
    if len(times) < crossings or len(peaks) < crests:
        return {"period": float("nan"), "decrement": float("nan")}
    return {"period": 2 * float(np.mean(np.diff(times))),
            "decrement": float(np.mean(np.log(peaks[:-1] / peaks[1:])))}


def linear_reference(quick: bool, duration: float, dt: float = 1e-3) -> dict:
    """The linear potential-theory decay: coefficients, the Cummins series and its root."""
    from moorfsi.hydro.cummins import retardation_function
    from moorfsi.hydro.frequency import cummins_root
    from moorfsi.hydro.section2d import SurfaceCircle, radiation_coefficients

    omegas = np.arange(1.0, 21.0, 1.5 if quick else 0.75)
    added, damping = radiation_coefficients(SurfaceCircle(RADIUS), omegas, DEPTH, DENSITY, GRAVITY,
                                            h_wall=RADIUS / (12 if quick else 24))
    mass = DENSITY * math.pi * RADIUS ** 2 / 2
    added_infinite = mass                 # rho pi a^2 / 2: the displaced mass, also A(inf)
    stiffness = 2 * DENSITY * GRAVITY * RADIUS
    times = np.arange(0.0, duration + dt, dt)
    kernel = retardation_function(omegas, damping, times)[:, 2, 2]
    # the Cummins equation, semi-implicit Euler with the convolution by the trapezoid rule
    x, v = np.zeros_like(times), np.zeros_like(times)
    x[0] = RELEASE
    total = mass + added_infinite
    for n in range(len(times) - 1):
        memory = dt * (np.dot(kernel[n::-1][1:n], v[1:n]) + 0.5 * (kernel[n] * v[0] + kernel[0] * v[n])) \
            if n > 0 else 0.0
        acceleration = -(memory + stiffness * x[n]) / total
        v[n + 1] = v[n] + dt * acceleration
        x[n + 1] = x[n] + dt * v[n + 1]
    omega_guess = math.sqrt(stiffness / (mass + float(np.interp(10.0, omegas, added[:, 2, 2]))))
    # the root's Laplace transform of K over 10 s (K has decayed there), whatever the record
    root_times = np.arange(0.0, 10.0 + dt, dt)
    root_kernel = retardation_function(omegas, damping, root_times)[:, 2, 2]
    root = cummins_root(mass, added_infinite, stiffness, root_times, root_kernel,
                        complex(-0.1 * omega_guess, omega_guess))
    return {"omegas": omegas, "added": added[:, 2, 2], "damping": damping[:, 2, 2], "time": times,
            "heave": x, "root": root, "mass": mass, "stiffness": stiffness}


#: the fluid's own damping (issue 15 item 8): a standing wave of this many half
#: wavelengths in a closed tank of three wavelengths, the wavelength that of the heave period
STANDING_MODE = 6
STANDING_AMPLITUDE = 0.005


def fluid_own_damping(fluid, heave_period: float, periods: int) -> dict:
    """The numerical damping of the case's fluid at the radiated wave: a linear standing
    wave (amplitude 5 mm, the wavelength of ``heave_period``, s) released from rest in a
    closed tank of three wavelengths with the case's vertical mesh (h_surface, band,
    transition, h_far), no body and no zones.  Returns the crest log decrement per period
    (its physical viscous value, 2 nu k^2 T, is about 1e-4) and the crests (m)."""
    from moorfsi.build.fluid import build_solver
    from moorfsi.fluid.probes import ElevationGauge
    from moorfsi.fluid.run import stable_time_step
    from moorfsi.waves.dispersion import wavenumber

    period = heave_period
    length = 3 * 2 * math.pi / wavenumber(2 * math.pi / period, fluid.tank.depth, GRAVITY)
    tank = fluid.tank.model_copy(update={"length": length})
    standing = fluid.model_copy(update={
        "tank": tank, "bodies": [], "zones": [], "elevation_gauges": [], "pressure_gauges": [],
        "duration": (periods + 0.25) * period,
        "initial": fluid.initial.model_copy(update={"kind": "sloshing_linear", "amplitude": STANDING_AMPLITUDE,
                                                    "mode": STANDING_MODE})})
    solver = build_solver(standing)
    antinodes = [j * length / STANDING_MODE for j in range(1, STANDING_MODE)]
    signs = np.array([(-1) ** j for j in range(1, STANDING_MODE)])
    gauge = ElevationGauge(solver.mesh, antinodes, -4 * STANDING_AMPLITUDE, 4 * STANDING_AMPLITUDE, samples=401)
    times, amplitude = [0.0], [STANDING_AMPLITUDE]
    def step_limit(s):
        return stable_time_step(s, standing.dt_max, standing.cfl_max, standing.gravity_wave_omega_dt)

    for _ in solver.steps(step_limit, standing.duration):
        times.append(solver.time)
        amplitude.append(float(np.mean(signs * gauge(solver.phi))))
    times, amplitude = np.array(times), np.array(amplitude)
    crests = [float(amplitude[(times > (j - 0.25) * period) & (times < (j + 0.25) * period)].max())
              for j in range(1, periods + 1)]
    decrements = [math.log(a / b) for a, b in zip([STANDING_AMPLITUDE] + crests[:-1], crests)]
    return {"length": length, "period": period, "elements": solver.mesh.ne, "crests": crests,
            "decrements": decrements, "time": times, "amplitude": amplitude}


@validation_case("heave-decay", "Thesis V.4.1: heave free decay of a half-immersed cylinder by the "
                 "coupled Navier-Stokes run, against linear potential theory (Cummins)")
def heave_decay(ctx: ValidationContext) -> dict[str, Metric]:
    from pathlib import Path

    from moorfsi.case.loader import load_case_text
    from moorfsi.runs import run_case

    case_path = ctx.case_path("fluid_heave_decay.toml")
    text = case_path.read_text()
    duration = EARLY_WINDOW if ctx.quick else 4.0      # quick: two periods (two crests)
    if ctx.quick:      # a coarser mesh and a shorter record; the physics and case are the same
        text = replace_keys(text, {"duration": str(duration), "fluid.tank.h_surface": "0.02", "h_wall": "0.01",
                                   "h_far": "0.2", "added_mass_every": "5", "dt_max": "4e-3"})
    run_path = Path(ctx.out_dir) / "case.toml"
    run_path.write_text(text)
    case = load_case_text(text, source=str(run_path))
    start = time.perf_counter()
    fine = None
    if ctx.quick:
        status = run_case(case, run_path, Path(ctx.out_dir) / "run")
        run_folder = Path(ctx.out_dir) / "run"
    else:
        # the case's mesh for the whole record and, beside it on the other core, the finer
        # mesh over the analysis window (FINE_MESH): the space convergence of the metrics
        statuses = run_side_by_side({"case_mesh": text, "fine_mesh": replace_keys(text, FINE_MESH)},
                                    Path(ctx.out_dir), resume=True, skipped=(skipped := []),
                                    resumed=(resumed := []))
        ctx.processes = 2
        status = max(statuses.values())
        run_folder = Path(ctx.out_dir) / "case_mesh" / "run"
        fine = np.genfromtxt(Path(ctx.out_dir) / "fine_mesh" / "run" / "motions.csv", delimiter=",", names=True)
    run_wall = time.perf_counter() - start
    if status != 0:
        raise RuntimeError(f"the coupled run stopped with status {status}; see {ctx.out_dir}")
    data = np.genfromtxt(run_folder / "motions.csv", delimiter=",", names=True)
    ours = decay_measures(data["t_s"], data["cylinder_heave_m"])
    linear = linear_reference(ctx.quick, duration)
    theirs = decay_measures(linear["time"], linear["heave"])
    # the cycles above the noise floor (the reference's: crests over 5 % of the release),
    # both about the rest level z = 0: the case starts the water at the held cylinder's
    # level, so it settles there; the last second's mean (the whole record's level) carries
    # the long wave back from the tank's ends (at 2.9 s in the 10 m tank; docs/fsi.md)
    theirs_at_rest = decay_measures(linear["time"], linear["heave"], level=0.0)
    crossings, crests = analysis_window(theirs_at_rest, RELEASE)
    ours_window = window_measures(decay_measures(data["t_s"], data["cylinder_heave_m"], level=0.0),
                                  crossings, crests)
    theirs_window = window_measures(theirs_at_rest, crossings, crests)
    ours_window_settled = window_measures(ours, crossings, crests)
    fine_window = None if fine is None else window_measures(
        decay_measures(fine["t_s"], fine["cylinder_heave_m"], level=0.0), crossings, crests)

    with open(ctx.out_dir / "linear_coefficients.csv", "w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(["omega_rad_s", "A33_kg_per_m", "B33_Ns_per_m2"])
        writer.writerows(zip(linear["omegas"], linear["added"], linear["damping"]))
    figure, axis = plt.subplots(figsize=(7, 4))
    scale = math.sqrt(GRAVITY / RADIUS)
    axis.plot(data["t_s"] * scale, data["cylinder_heave_m"] / RELEASE, label="moorfsi (Navier-Stokes, CSS)")
    if fine is not None:
        axis.plot(fine["t_s"] * scale, fine["cylinder_heave_m"] / RELEASE, ":",
                  label=f"moorfsi, finer mesh (h_surface {FINE_MESH['fluid.tank.h_surface']} m)")
    axis.plot(linear["time"] * scale, linear["heave"] / RELEASE, "--", label="linear theory (Cummins)")
    axis.set_xlabel("t sqrt(g / (D/2))")
    axis.set_ylabel("heave / heave(0)")
    axis.set_title("Heave decay of a half-immersed cylinder (thesis V.4.1)")
    finish_figure(figure, axis, ctx.out_dir / "heave_decay.png")

    # item 8: the fluid's own damping at the radiated wave, beside the body's decrement
    start = time.perf_counter()
    own = fluid_own_damping(case.fluid, theirs["period"], periods=3 if ctx.quick else 5)
    own_wall = time.perf_counter() - start
    with open(ctx.out_dir / "fluid_own_damping.csv", "w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(["t_s", "standing_wave_amplitude_m"])
        writer.writerows(zip(own["time"], own["amplitude"]))
    figure, axis = plt.subplots(figsize=(7, 3.5))
    axis.plot(own["time"] / own["period"], own["amplitude"] / STANDING_AMPLITUDE)
    axis.set_xlabel("t / T")
    axis.set_ylabel("amplitude / initial")
    axis.set_title(f"The fluid's own damping: standing wave, T = {own['period']:.3f} s, no body")
    finish_figure(figure, axis, ctx.out_dir / "fluid_own_damping.png")

    period_error = ours_window["period"] / theirs_window["period"] - 1
    decrement_error = ours_window["decrement"] / theirs_window["decrement"] - 1
    # the same analysis over the first two periods only (the quick run's whole record), beside
    ours_early, theirs_early = data["t_s"] <= EARLY_WINDOW, linear["time"] <= EARLY_WINDOW
    early_ours = decay_measures(data["t_s"][ours_early], data["cylinder_heave_m"][ours_early])
    early_theirs = decay_measures(linear["time"][theirs_early], linear["heave"][theirs_early])
    runs_text = (f"Coupled run: {run_wall:.0f} s wall for {duration} s simulated" if ctx.quick else
                 f"Coupled runs, the case's mesh ({duration} s) and the finer one ({FINE_MESH['duration']} s) "
                 f"side by side on two cores: "
                 f"{wall_text(None if skipped or resumed else run_wall, skipped, resumed)}")
    ctx.note(f"{runs_text} (thesis: 96 cores x 9.4 h for 4 s).  Cummins root: period "
             f"{linear['root']['period']:.4f} s, decrement {linear['root']['decrement']:.4f} (the series: "
             f"{theirs['period']:.4f} s, {theirs['decrement']:.4f}).  Our equilibrium level "
             f"{ours['level'] * 1000:.2f} mm.  The fluid's own damping (item 8): a standing wave "
             f"of T = {own['period']:.3f} s in a closed {own['length']:.3f} m tank with the case's vertical "
             f"mesh ({own['elements']} triangles, {own_wall:.0f} s): crest log decrements per period "
             + ", ".join(f"{d:+.3f}" for d in own["decrements"]) + " (negative: a gain).  Zero crossings "
             "(s), ours / linear theory: " + ", ".join(f"{a:.3f}/{b:.3f}" for a, b in zip(
                 ours["crossings"][:crossings], theirs["crossings"][:crossings]))
             + "; crests (mm): " + ", ".join(f"{1e3 * a:.2f}/{1e3 * b:.2f}" for a, b in zip(
                 ours["crests"], theirs["crests"])) + ".")
    window = (f"the first {crossings} zero crossings and {crests} crests (the reference's crests above "
              f"{100 * FLOOR_FRACTION:.0f} % of the release)")
    metrics = {}
    if fine_window is not None:
        fine_period_error = fine_window["period"] / theirs_window["period"] - 1
        fine_decrement_error = fine_window["decrement"] / theirs_window["decrement"] - 1
        mesh_keys = ", ".join(f"{key} = {value}" for key, value in FINE_MESH.items())
        metrics = {
            "period_rel_error_fine_mesh": Metric(
                fine_period_error, reference=0.0, goal="|e| <= 2 % (issue 15), on the finer mesh too",
                met=abs(fine_period_error) <= 0.02, source=f"the same analysis, the case with {mesh_keys}"),
            "decrement_rel_error_fine_mesh": Metric(
                fine_decrement_error, reference=0.0, goal="|e| <= 10 % (issue 15), on the finer mesh too",
                met=abs(fine_decrement_error) <= 0.10, source=f"the same analysis, the case with {mesh_keys}"),
            "period_mesh_change": Metric(
                fine_window["period"] / ours_window["period"] - 1,
                source="finer mesh against the case's (a self-comparison of two of our runs, no external reference): "
                       "how far the case's mesh is from converged"),
            "decrement_mesh_change": Metric(
                fine_window["decrement"] / ours_window["decrement"] - 1,
                source="finer mesh against the case's (a self-comparison of two of our runs, no external reference)"),
        }
    return metrics | {
        "period_s": Metric(ours_window["period"], reference=theirs_window["period"],
                           source="linear potential theory: Cummins series from FE A(w), B(w); over " + window,
                           unit="s"),
        "mean_crest_log_decrement": Metric(ours_window["decrement"], reference=theirs_window["decrement"],
                                           source="the same analysis of the Cummins series, over " + window),
        "period_rel_error": Metric(period_error, reference=0.0, goal="|e| <= 2 % (issue 15)",
                                   met=abs(period_error) <= 0.02),
        "decrement_rel_error": Metric(decrement_error, reference=0.0, goal="|e| <= 10 % (issue 15)",
                                      met=abs(decrement_error) <= 0.10),
        "period_rel_error_about_last_second": Metric(
            ours_window_settled["period"] / theirs_window["period"] - 1, reference=0.0,
            source="the same cycles, our crossings about the mean of our last second instead of z = 0 "
                   f"({1e3 * ours['level']:.2f} mm; reported beside)"),
        "decrement_rel_error_about_last_second": Metric(
            ours_window_settled["decrement"] / theirs_window["decrement"] - 1, reference=0.0,
            source="the same cycles and crests about the mean of our last second (reported beside)"),
        "analysis_crests": Metric(float(crests), source="crests in the analysis window (the reference's "
                                  f"above {100 * FLOOR_FRACTION:.0f} % of the release)"),
        "period_rel_error_whole_record": Metric(
            ours["period"] / theirs["period"] - 1, reference=0.0,
            source="every zero crossing of both series (reported beside: the late motion is at the "
                   "fluid's own residual level)"),
        "decrement_rel_error_whole_record": Metric(
            ours["decrement"] / theirs["decrement"] - 1, reference=0.0,
            source="every crest of both series (reported beside)"),
        "fluid_log_decrement_per_period": Metric(
            float(np.mean(own["decrements"])),
            source="the fluid alone (no body): a standing wave at the heave period in a closed tank with "
                   "the case's vertical mesh, mean crest log decrement per period (physical viscous value "
                   f"~1e-4; beside it, the body's decrement of linear theory, {theirs['decrement']:.3f})"),
        "cummins_root_period_s": Metric(linear["root"]["period"], source="complex root of the Cummins "
                                        "equation (beside the series)", unit="s"),
        "period_rel_error_first_two_periods": Metric(
            early_ours["period"] / early_theirs["period"] - 1, reference=0.0,
            source=f"the same analysis over t <= {EARLY_WINDOW} s of both series (reported beside)"),
        "decrement_rel_error_first_two_periods": Metric(
            early_ours["decrement"] / early_theirs["decrement"] - 1, reference=0.0,
            source=f"the same analysis over t <= {EARLY_WINDOW} s of both series (reported beside)"),
    }
