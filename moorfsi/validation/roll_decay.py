"""Thesis V.4.2: roll free decay of a hinged rectangular caisson (issue 15 item 4).

Ours: ``cases/fluid_roll_decay.toml`` (beam 0.3 m, height 0.1 m, half immersed, hinged at
its centre on the still water level, roll inertia 0.236 kg m^2 over the 0.9 m tank,
released from 15 degrees) run by the coupled CSS loop exactly as ``moorfsi run`` runs it,
once with no hinge damping and once with the thesis's hinge friction C_d = 0.275 (its two
scenarios), the two runs side by side in two processes.

References (``../shared/reference/roll_decay_periods_tableV4.csv``, CASES.md V.4.2):

- the experiment (Jung, Chang & Jo 2006, thesis [81]): natural period 0.93 s; its fitted
  linear decay phi'' + 2 eta omega_n phi' + omega_n^2 phi = 0 with eta = 0.106, whose
  extinction slope (loss per swing over mean swing amplitude) is 2 (1 - q) / (1 + q) with
  q = exp(-pi eta / sqrt(1 - eta^2)): 0.332;
- the thesis's own numbers: the peak-to-peak periods of Table V.4, extinction slopes
  0.345 (C_d = 0.275) and 0.197 (C_d = 0).

C_d enters as a linear hinge damper of C_d N m s/rad on the whole 0.9 m caisson, C_d / 0.9
per metre of span.  The thesis does not say how it applied C_d; CASES.md read it as a
damping ratio, but a ratio of 0.275 would give an extinction slope near 0.9, not the
thesis's 0.345: a 0.275 N m s/rad damper adds a ratio of about 0.056 (c / (2 I omega_n) with
I = C44 / omega_n^2 = 0.40 kg m^2 per metre), which with the 0.197 the thesis measured at
C_d = 0 gives about 0.35, the thesis's number.  This module takes that reading.

Metrics: ``mean_period_s`` (C_d = 0: the mean of the four peak-to-peak periods, against
0.93 s, goal 1 %), ``mean_period_s_cd0275``, ``periods_cd0`` and ``periods_cd0275`` (beside
Table V.4), ``extinction_slope`` (C_d = 0.275, against the experiment's 0.332 and the
thesis's 0.345), ``extinction_slope_cd0`` (the thesis: 0.197).  The quick version runs a
coarser mesh (h = 2 cm at the surface, 1 cm on the caisson) for the same 4.2 s.
"""

from __future__ import annotations

import csv
import math
import time
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from moorfsi.validation._plots import finish_figure  # noqa: E402
from moorfsi.validation._side_by_side import replace_keys, run_side_by_side  # noqa: E402
from moorfsi.validation.registry import Metric, ValidationContext, validation_case  # noqa: E402

BEAM, DRAFT = 0.3, 0.05                  # m
SPAN = 0.9                               # m, the caisson's length across the tank
DENSITY, GRAVITY = 998.2, 9.81
OMEGA_N = 6.78                           # rad/s, the experiment's fit (Eq. V.14)
ETA_EXPERIMENT = 0.106                   # damping ratio of the experiment's fit
PERIOD_EXPERIMENT = 0.93                 # s
THESIS_SLOPES = {0.0: 0.197, 0.275: 0.345}
SCENARIOS = (0.0, 0.275)
RELEASE_DEG = 15.0                       # the case's initial_pitch_deg


def roll_stiffness() -> float:
    """Hydrostatic roll stiffness of the half-immersed box about the hinge on the still
    water level (N m/rad per metre): rho g (B^3 / 12 + V z_B), V = B d, z_B = -d / 2."""
    return DENSITY * GRAVITY * (BEAM ** 3 / 12 - BEAM * DRAFT ** 2 / 2)


def hinge_damping(coefficient: float) -> float:
    """The hinge damper per metre of span (N m s/rad per metre) of the thesis's C_d (N m s/rad
    on the whole 0.9 m wide caisson; see the module docstring for this reading)."""
    return coefficient / SPAN


def linear_extinction_slope(eta: float) -> float:
    """Loss per swing over mean swing amplitude of a linear decay of damping ratio eta."""
    q = math.exp(-math.pi * eta / math.sqrt(1 - eta ** 2))
    return 2 * (1 - q) / (1 + q)


def swings(t, phi) -> tuple[np.ndarray, np.ndarray]:
    """Times (s) and values of the successive extrema (alternating signs) of a decaying
    oscillation about zero, the release at t[0] the first; each interior extremum refined
    by the parabola through its sample and the two beside it."""
    t, phi = np.asarray(t, float), np.asarray(phi, float)
    sign = np.sign(phi)
    crossings = np.nonzero(sign[1:] * sign[:-1] < 0)[0]
    times, values = [t[0]], [phi[0]]
    edges = list(crossings) + [len(phi) - 1]
    for a, b in zip(edges[:-1], edges[1:]):
        piece = np.abs(phi[a + 1:b + 1])
        if len(piece) < 3:
            continue
        k = a + 1 + int(np.argmax(piece))
        if k <= 0 or k >= len(phi) - 1 or k == b:
            continue            # the record ends before this swing turns
        y0, y1, y2 = phi[k - 1], phi[k], phi[k + 1]
        denominator = y0 - 2 * y1 + y2
        shift = 0.5 * (y0 - y2) / denominator if denominator != 0 else 0.0
        shift = float(np.clip(shift, -1.0, 1.0))
        step = 0.5 * (t[k + 1] - t[k - 1])
        times.append(t[k] + shift * step)
        values.append(y1 - 0.25 * (y0 - y2) * shift)
    return np.array(times), np.array(values)


def decay_measures(t, phi) -> dict:
    """Peak-to-peak periods (s, between successive extrema of the release's sign, the
    release the first) and the extinction slope: loss per swing |phi_k| - |phi_k+1| against
    the mean |phi_k + phi_k+1| / 2, fitted through the origin by least squares."""
    times, values = swings(t, phi)
    same_sign = times[::2]
    periods = np.diff(same_sign)
    amplitude = np.abs(values)
    loss = amplitude[:-1] - amplitude[1:]
    mean = 0.5 * (amplitude[:-1] + amplitude[1:])
    slope = float(loss @ mean / (mean @ mean)) if len(mean) else float("nan")
    return {"periods": periods, "swing_times": times, "swing_values": values, "loss": loss,
            "mean_amplitude": mean, "extinction_slope": slope}


def _table_v4() -> dict[float, list[float]]:
    rows = {}
    path = Path(ValidationContext.reference_path("roll_decay_periods_tableV4.csv"))
    with open(path) as f:
        for row in csv.reader(line for line in f if not line.startswith("#")):
            if row[0] == "Cd":
                continue
            rows[float(row[0])] = [float(v) for v in row[1:]]
    return rows


def _scenario_text(text: str, coefficient: float, quick: bool) -> str:
    changes = {"pitch_damping": f"{hinge_damping(coefficient):.6g}"}
    if quick:      # a coarser mesh; the physics, the record and the case are the same
        changes.update({"h_surface": "0.02", "h_wall": "0.01", "h_far": "0.2", "dt_max": "4e-3"})
    return replace_keys(text, changes)


@validation_case("roll-decay", "Thesis V.4.2: roll free decay of a hinged caisson by the coupled "
                 "Navier-Stokes run, C_d = 0 and 0.275, against the experiment and Table V.4")
def roll_decay(ctx: ValidationContext) -> dict[str, Metric]:
    text = ctx.case_path("fluid_roll_decay.toml").read_text()
    start = time.perf_counter()
    status = run_side_by_side({f"cd_{c:g}": _scenario_text(text, c, ctx.quick) for c in SCENARIOS},
                              Path(ctx.out_dir))
    for label, code in status.items():
        if code != 0:
            raise RuntimeError(f"the {label} run stopped with status {code}; see {ctx.out_dir}/{label}/run.log")
    wall = time.perf_counter() - start
    ctx.processes = len(SCENARIOS)
    table = _table_v4()
    measures, series = {}, {}
    for ratio in SCENARIOS:
        data = np.genfromtxt(Path(ctx.out_dir) / f"cd_{ratio:g}" / "run" / "motions.csv", delimiter=",",
                             names=True)
        # motions.csv starts after the first step: the release at rest, t = 0, goes first
        t = np.concatenate([[0.0], data["t_s"]])
        phi = np.concatenate([[math.radians(RELEASE_DEG)], np.radians(data["caisson_pitch_deg"])])
        series[ratio] = (t, phi)
        measures[ratio] = decay_measures(t, phi)

    figure, (left, right) = plt.subplots(1, 2, figsize=(11, 4))
    for ratio in SCENARIOS:
        t, phi = series[ratio]
        left.plot(t, np.degrees(phi), label=f"moorfsi, C_d = {ratio}")
        m = measures[ratio]
        right.plot(np.degrees(m["mean_amplitude"]), np.degrees(m["loss"]), "o-", label=f"moorfsi, C_d = {ratio}")
    grid = np.linspace(0, 15, 50)
    right.plot(grid, linear_extinction_slope(ETA_EXPERIMENT) * grid, "k--",
               label=f"experiment's fit (eta = {ETA_EXPERIMENT}): slope {linear_extinction_slope(ETA_EXPERIMENT):.3f}")
    for ratio, slope in THESIS_SLOPES.items():
        right.plot(grid, slope * grid, ":", label=f"thesis, C_d = {ratio}: slope {slope}")
    left.set_xlabel("t (s)")
    left.set_ylabel("roll (deg)")
    left.set_title("Roll decay of the hinged caisson (thesis V.4.2)")
    right.set_xlabel("mean swing amplitude (deg)")
    right.set_ylabel("loss per swing (deg)")
    right.set_title("Extinction")
    finish_figure(figure, [left, right], ctx.out_dir / "roll_decay.png", legend_size=7)

    with open(ctx.out_dir / "periods.csv", "w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(["Cd", "interval", "moorfsi_s", "thesis_s"])
        for ratio in SCENARIOS:
            for k, period in enumerate(measures[ratio]["periods"]):
                thesis = table[ratio][k] if k < len(table[ratio]) else ""
                writer.writerow([ratio, f"{k}-{k + 1}", f"{period:.4f}", thesis])
    lines = ["| C_d | interval | moorfsi (s) | thesis Table V.4 (s) |", "|---|---|---|---|"]
    for ratio in SCENARIOS:
        for k, period in enumerate(measures[ratio]["periods"][:4]):
            lines.append(f"| {ratio} | {k}-{k + 1} | {period:.4f} | {table[ratio][k]:.3f} |")
    ctx.note("\n".join(lines))
    ctx.note(f"Both runs {wall:.0f} s wall, side by side in two processes (one core each) "
             f"for {series[0.0][0][-1]:.2f} s simulated each.  Hinge damper for C_d = 0.275: "
             f"{hinge_damping(0.275):.4f} N m s/rad per metre, a damping ratio of about "
             f"{hinge_damping(0.275) * OMEGA_N / (2 * roll_stiffness()):.3f} (C44 = {roll_stiffness():.3f} "
             "N m/rad per metre).  Experiment's fit: eta = 0.106, omega_n = 6.78 rad/s.")

    def mean_period(ratio):
        periods = measures[ratio]["periods"][:4]
        return float(np.mean(periods)) if len(periods) else float("nan")

    period = mean_period(0.0)
    period_error = period / PERIOD_EXPERIMENT - 1
    slope_reference = linear_extinction_slope(ETA_EXPERIMENT)
    return {
        "mean_period_s": Metric(period, reference=PERIOD_EXPERIMENT, unit="s",
                                source="experiment [81] (thesis V.4.2: +0.35 % with C_d = 0)",
                                goal="within 1 % (issue 15)", met=abs(period_error) <= 0.01),
        "mean_period_rel_error": Metric(period_error, reference=0.0035,
                                        source="thesis: mean of four periods +0.35 % (C_d = 0)"),
        "mean_period_s_cd0275": Metric(mean_period(0.275), reference=PERIOD_EXPERIMENT, unit="s",
                                       source="experiment [81] (thesis: +1.49 % with C_d = 0.275)"),
        "periods_cd0": Metric([float(p) for p in measures[0.0]["periods"][:4]], reference=table[0.0],
                              unit="s", source="thesis Table V.4, C_d = 0"),
        "periods_cd0275": Metric([float(p) for p in measures[0.275]["periods"][:4]], reference=table[0.275],
                                 unit="s", source="thesis Table V.4, C_d = 0.275"),
        "extinction_slope": Metric(measures[0.275]["extinction_slope"], reference=slope_reference,
                                   source="experiment's fitted decay, eta = 0.106 (thesis: 0.345 with "
                                   "C_d = 0.275, 4.02 % off)"),
        "extinction_slope_cd0": Metric(measures[0.0]["extinction_slope"], reference=THESIS_SLOPES[0.0],
                                       source="thesis V.4.2 with C_d = 0 (the experiment's fit: "
                                       f"{slope_reference:.3f})"),
        "run_wall_time_s": Metric(wall, unit="s", source="both 4 s decays side by side on two cores "
                                  "(thesis: no cost given for V.4.2; V.4.1 took 96 cores x 9.4 h)"),
    }
