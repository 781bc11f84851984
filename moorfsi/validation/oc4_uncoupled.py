"""OC4-DeepCwind 1:50, uncoupled mooring check (thesis V.6.2, issue 16 item 3): the three
lines driven by a prescribed platform motion, dynamic (ANCF) against quasi-static
(catenary) fairlead tensions.

The thesis drove its lines with the measured platform motion (MARIN, low-pass filtered at
1 Hz) and found the quasi-statics underestimating the measured tension response by 71.6,
60.0 and 57.8 % (lines 1-3) and lagging it by about 60 degrees, while the dynamic model was
in phase and 14.9, 12.9 and 25.4 % above the measurement.  We have no motion record, so the
platform moves in a sinusoid at the wave period T = 1.71 s, surge, heave and pitch with the
amplitudes and phases of our potential-flow response to the thesis's wave
(``oc4-potential``, 2026-12-17: first harmonics over its last 10 periods) about a mean
surge offset of 0.062 m (the experiment's mean offset, thesis V.6.3), ramped in over two
periods.  Pitch turns the platform about its centre of gravity (0.198 m below the still
water line: Table V.9, 0.202 m above the keel at 0.4 m draft).

- Dynamic: ``moorfsi.mooring`` ANCF lines (Table V.10, fresh water 998.2 kg/m^3, the
  adjusted lengths 16.674 / 16.699 / 16.699 m that match the measured pretensions, seabed
  3e6 Pa/m, 1 Pa s/m, friction 0.3), in still water, their fairleads prescribed.
- Quasi-static: the elastic catenary (``moorfsi.mooring.catenary.solve_lines``) at every
  output time, for the fairlead's position then (the statics have no friction).

Metrics per line over the last ``analysis_periods`` periods (first harmonics of the fairlead
tension): ``tension_amplitude_dynamic_N_line{i}``, ``tension_amplitude_quasi_static_N_line{i}``,
``quasi_static_over_dynamic_line{i}`` beside the thesis's ratio of its two models'
responses, (1 - 0.716) / (1 + 0.149) etc. (both its numbers are against the experiment, so
the experiment cancels in the ratio; the motions differ, ours a sinusoid, its the measured
record), and ``quasi_static_phase_lag_deg_line{i}`` (how far the quasi-static tension lags
the dynamic one) beside the thesis's "about 60 degrees".

A peer for the dynamic model: MoorDyn v2 (lumped mass) driven by the same fairlead motion,
from one MoorDyn input file that both codes read (``moorfsi.mooring.moordyn_input``), the
same segment count, and the seabed without friction in both (the file has no friction
model; moorfsi's run from it has none either).  Both lines carry the same internal damping
BA (N s), which MoorDyn's explicit scheme needs.  ``dynamic_vs_moordyn_line{i}`` is
|T_moorfsi - T_MoorDyn| / |T_MoorDyn| of the complex first harmonics.  MoorDyn is a test
and benchmark dependency: without it the comparison is skipped and the report says so.
"""

from __future__ import annotations

import math
import time as wallclock
from dataclasses import dataclass

import numpy as np

from moorfsi.io.results import pyplot, write_csv
from moorfsi.validation.oc4_moordyn import moordyn_text, quiet_stdout
from moorfsi.validation.registry import Metric, ValidationContext, validation_case

#: thesis V.6.2 (CASES.md): quasi-statics below the measured tension response, dynamic above
THESIS_QS_UNDERESTIMATE = (0.716, 0.600, 0.578)
THESIS_DYNAMIC_OVERESTIMATE = (0.149, 0.129, 0.254)
THESIS_QS_LAG_DEG = 60.0

#: the platform's response to the V.6 wave from our potential-flow model (oc4-potential,
#: 2026-12-17, its last 10 periods): y = mean + amplitude cos(omega t - phase); m, m, rad
MOTION_AMPLITUDES = {"surge": 0.05675, "heave": 0.02602, "pitch": 0.02257}
MOTION_PHASES = {"surge": 1.5855, "heave": 0.0062, "pitch": -1.6066}
MEAN_SURGE_OFFSET = 0.062     # m, the experiment's mean offset (thesis V.6.3)
WAVE_PERIOD = 1.71            # s
CENTRE_OF_GRAVITY_Z = -0.4 + 0.202   # m: keel at the 0.4 m draft, CoG 0.202 m above it

ANCHORS = np.array([[-16.752, 0.0, -4.0], [8.376, 14.507658, -4.0], [8.376, -14.507658, -4.0]])
FAIRLEADS = np.array([[-0.817, 0.0, -0.28], [0.4085, 0.707543, -0.28], [0.4085, -0.707543, -0.28]])
LENGTHS = (16.674, 16.699, 16.699)      # m, the adjusted lengths (thesis V.6)


@dataclass
class UncoupledSetup:
    """Elements per line, time step (s), periods run and analysed, ramp periods."""

    elements: int = 100
    step: float = 0.002
    periods: int = 24
    analysis_periods: int = 10
    ramp_periods: float = 2.0
    output_every: int = 5
    #: MoorDyn's step (s), below its explicit limit for this segment length
    moordyn_step: float = 1e-4


def quick_setup() -> UncoupledSetup:
    """--quick: 25 elements per line, 14 periods, the last 6 analysed."""
    return UncoupledSetup(elements=25, periods=14, analysis_periods=6, moordyn_step=4e-4)


def platform_motion(t, setup: UncoupledSetup):
    """Surge, heave (m) and pitch (rad) at t (s), and their first and second derivatives;
    the oscillation ramped in over ``ramp_periods`` by a half-cosine (C1)."""
    omega = 2 * math.pi / WAVE_PERIOD
    ramp_time = setup.ramp_periods * WAVE_PERIOD
    s = min(max(t / ramp_time, 0.0), 1.0)
    r = 0.5 * (1 - math.cos(math.pi * s))
    dr = 0.5 * math.pi / ramp_time * math.sin(math.pi * s) if 0 < s < 1 else 0.0
    ddr = 0.5 * (math.pi / ramp_time) ** 2 * math.cos(math.pi * s) if 0 < s < 1 else 0.0
    values = {}
    for name, amplitude in MOTION_AMPLITUDES.items():
        phase = omega * t - MOTION_PHASES[name]
        y, dy, ddy = amplitude * math.cos(phase), -amplitude * omega * math.sin(phase), \
            -amplitude * omega ** 2 * math.cos(phase)
        values[name] = (r * y, dr * y + r * dy, ddr * y + 2 * dr * dy + r * ddy)
    surge = values["surge"]
    values["surge"] = (surge[0] + MEAN_SURGE_OFFSET, surge[1], surge[2])
    return values


def fairlead_motion(index: int, setup: UncoupledSetup):
    """The ``PrescribedMotion`` of fairlead ``index``: the platform's surge and heave and its
    pitch about the centre of gravity (rotation about +y, x' = x cos + z sin)."""
    from moorfsi.mooring.cable import PrescribedMotion

    arm = FAIRLEADS[index] - np.array([0.0, 0.0, CENTRE_OF_GRAVITY_Z])

    def kinematics(t):
        m = platform_motion(t, setup)
        (x, dx, ddx), (z, dz, ddz), (p, dp, ddp) = m["surge"], m["heave"], m["pitch"]
        c, s = math.cos(p), math.sin(p)
        rotated = np.array([c * arm[0] + s * arm[2], arm[1], -s * arm[0] + c * arm[2]])
        d_rotated = np.array([-s * arm[0] + c * arm[2], 0.0, -c * arm[0] - s * arm[2]])   # d/dp
        position = np.array([x, 0.0, CENTRE_OF_GRAVITY_Z + z]) + rotated
        velocity = np.array([dx, 0.0, dz]) + dp * d_rotated
        in_plane = np.array([rotated[0], 0.0, rotated[2]])     # -d2/dp2 of the rotated arm
        acceleration = np.array([ddx, 0.0, ddz]) + ddp * d_rotated - dp ** 2 * in_plane
        return position, velocity, acceleration

    return PrescribedMotion(lambda t: kinematics(t)[0], lambda t: kinematics(t)[1], lambda t: kinematics(t)[2])


def oc4_line(index: int, setup: UncoupledSetup):
    """(Cable, q0): line ``index`` (0-2) with its anchor fixed, its fairlead moving, at rest
    on the catenary through the fairlead's position at t = 0."""
    from moorfsi.constants import FRESH_WATER_DENSITY
    from moorfsi.mooring.cable import Cable, CableSegment, LineType, catenary_state
    from moorfsi.mooring.dynamics import solve_static
    from moorfsi.mooring.seabed import Seabed

    chain = LineType(diameter=0.002675, mass_per_length=0.0466, EA=6029.0, cd_normal=1.08,
                     cd_tangential=0.213, ca_normal=0.865, ca_tangential=0.269)
    seabed = Seabed(depth=4.0, stiffness=3.0e6, damping=1.0, friction_axial=0.3, friction_transverse=0.3)
    cable = Cable([CableSegment(chain, LENGTHS[index], setup.elements)], seabed=seabed,
                  fluid_density=FRESH_WATER_DENSITY)
    motion = fairlead_motion(index, setup)
    cable.fix_node(0, ANCHORS[index])
    cable.prescribe_node(-1, motion)
    q, _ = solve_static(cable, catenary_state(cable, ANCHORS[index], motion.position(0.0))[0])
    return cable, q


def quasi_static_tensions(index: int, fairleads: np.ndarray) -> np.ndarray:
    """Fairlead tension (N) of the elastic catenary of line ``index`` for each fairlead
    position (n, 3): no friction, no dynamics."""
    from moorfsi.constants import FRESH_WATER_DENSITY, GRAVITY
    from moorfsi.mooring.catenary import solve_lines

    delta = fairleads - ANCHORS[index]
    weight = (0.0466 - FRESH_WATER_DENSITY * math.pi * 0.002675 ** 2 / 4) * GRAVITY
    solution = solve_lines(np.hypot(delta[:, 0], delta[:, 1]), delta[:, 2], LENGTHS[index], weight, 6029.0)
    return solution.fairlead_tension_magnitude


#: the 1:50 model's line type row and options for ``oc4_moordyn.moordyn_text``
MOORDYN_1TO50 = dict(title="OC4-DeepCwind 1:50 mooring (thesis Table V.10, adjusted lengths), written by moorfsi",
                     line_type="chain     0.002675  0.0466   6029.0   {ba:.6g}       0     1.08   0.865  0.213  0.269",
                     cbot="1.0", rho="998.2", depth="4.0", tmax_ic="60.0")


def internal_damping(setup: UncoupledSetup) -> float:
    """BA (N s): 0.8 of critical for one segment's axial mode at ``setup.elements``
    segments, 0.8 (L/N) sqrt(EA m), the same physical value in both codes."""
    return 0.8 * (LENGTHS[0] / setup.elements) * math.sqrt(6029.0 * 0.0466)


def moordyn_file(path, setup: UncoupledSetup):
    """The MoorDyn v2 input of the three lines with their fairleads at t = 0 (coupled)."""
    from pathlib import Path

    points, lines = [], []
    for i in range(3):
        fairlead = fairlead_motion(i, setup).position(0.0)
        points.append(f"{2 * i + 1}  Fixed  {ANCHORS[i][0]:.6f}  {ANCHORS[i][1]:.6f}  {ANCHORS[i][2]:.6f}  0 0 0 0")
        points.append(f"{2 * i + 2}  Coupled  {fairlead[0]:.9f}  {fairlead[1]:.9f}  {fairlead[2]:.9f}  0 0 0 0")
        lines.append(f"{i + 1}  chain  {2 * i + 1}  {2 * i + 2}  {LENGTHS[i]}  {setup.elements}  -")
    path = Path(path)
    path.write_text(moordyn_text(points, lines, setup.moordyn_step, internal_damping(setup), **MOORDYN_1TO50))
    return path


def run_moordyn_lines(path, setup: UncoupledSetup) -> dict:
    """MoorDyn with the three fairleads moved by the platform: times and tensions (n, 3)."""
    import moordyn

    motions = [fairlead_motion(i, setup) for i in range(3)]
    dt = setup.moordyn_step
    n_steps = int(round(setup.periods * WAVE_PERIOD / dt))
    every = max(1, int(round(setup.output_every * setup.step / dt)))
    times, tensions = [], []
    start = wallclock.perf_counter()
    with quiet_stdout():
        system = moordyn.Create(str(path))
        x0 = np.concatenate([m.position(0.0) for m in motions])
        moordyn.Init(system, x0.tolist(), [0.0] * 9)
        points = [moordyn.GetPoint(system, 2 * i + 2) for i in range(3)]
        for k in range(n_steps):
            t = k * dt
            x = np.concatenate([m.position(t) for m in motions])
            v = np.concatenate([m.velocity(t) for m in motions])
            moordyn.Step(system, x.tolist(), v.tolist(), t, dt)
            if (k + 1) % every == 0:
                times.append(t + dt)
                tensions.append([np.linalg.norm(moordyn.GetPointForce(p)) for p in points])
        moordyn.Close(system)
    return {"time": np.array(times), "tension": np.array(tensions), "wall_s": wallclock.perf_counter() - start}


def run_moorfsi_from_file(path, setup: UncoupledSetup) -> dict:
    """moorfsi's lines read from the same MoorDyn file (no friction), same motion."""
    from moorfsi.mooring.dynamics import CableSimulation
    from moorfsi.mooring.moordyn_input import build_cables, read_moordyn, static_lines

    model = read_moordyn(path)
    cables = build_cables(model, setup.elements)
    statics = static_lines(model, cables)
    times, tensions = None, []
    start = wallclock.perf_counter()
    for i in range(3):
        cable = cables[str(i + 1)]
        cable.prescribe_node(-1, fairlead_motion(i, setup))
        simulation = CableSimulation(cable, statics[str(i + 1)][0], step=setup.step, output_every=setup.output_every)
        simulation.advance(setup.periods * WAVE_PERIOD)
        times = np.asarray(simulation.history.time)
        tensions.append(simulation.history.fairlead_tension)
    return {"time": times, "tension": np.array(tensions).T, "wall_s": wallclock.perf_counter() - start}


def compare_with_moordyn(out_dir, setup: UncoupledSetup) -> dict | None:
    """Both codes from one file; None when MoorDyn is not installed."""
    from moorfsi.analysis import first_harmonic

    try:
        import moordyn  # noqa: F401
    except ImportError:
        return None
    path = moordyn_file(out_dir / "oc4_uncoupled_moordyn.txt", setup)
    runs = {"moordyn": run_moordyn_lines(path, setup), "moorfsi": run_moorfsi_from_file(path, setup)}
    result = {"runs": runs, "lines": {}}
    for i in range(3):
        harmonics = {}
        for code, run in runs.items():
            t = run["time"]
            start = t[-1] - setup.analysis_periods * WAVE_PERIOD
            harmonics[code] = first_harmonic(t, run["tension"][:, i], WAVE_PERIOD, start, setup.analysis_periods)
        ours, peer = harmonics["moorfsi"].complex_amplitude, harmonics["moordyn"].complex_amplitude
        result["lines"][i] = {"rel_diff": float(abs(ours - peer) / abs(peer)),
                              "amplitude_moorfsi": float(abs(ours)), "amplitude_moordyn": float(abs(peer)),
                              "mean_moorfsi": float(harmonics["moorfsi"].mean),
                              "mean_moordyn": float(harmonics["moordyn"].mean)}
    return result


def run_uncoupled(setup: UncoupledSetup) -> dict:
    from moorfsi.mooring.dynamics import CableSimulation

    duration = setup.periods * WAVE_PERIOD
    records = {}
    start = wallclock.perf_counter()
    for index in range(3):
        cable, q = oc4_line(index, setup)
        simulation = CableSimulation(cable, q, step=setup.step, output_every=setup.output_every)
        simulation.advance(duration)
        history = simulation.history
        t = np.asarray(history.time)
        motion = cable.constraints[cable.n_nodes - 1]
        fairleads = np.array([motion.position(time) for time in t])
        records[index] = {"time": t, "dynamic": history.fairlead_tension,
                          "quasi_static": quasi_static_tensions(index, fairleads), "fairlead": fairleads}
    return {"lines": records, "wall_s": wallclock.perf_counter() - start}


def analyse_uncoupled(run: dict, setup: UncoupledSetup) -> dict:
    from moorfsi.analysis import first_harmonic

    result = {}
    for index, record in run["lines"].items():
        t = record["time"]
        start = t[-1] - setup.analysis_periods * WAVE_PERIOD
        dynamic = first_harmonic(t, record["dynamic"], WAVE_PERIOD, start, setup.analysis_periods)
        quasi = first_harmonic(t, record["quasi_static"], WAVE_PERIOD, start, setup.analysis_periods)
        # A e^{-i omega t}: a lag is a larger phase; quasi-static lag behind the dynamic tension
        lag = math.degrees(np.angle(quasi.complex_amplitude / dynamic.complex_amplitude))
        thesis_ratio = (1 - THESIS_QS_UNDERESTIMATE[index]) / (1 + THESIS_DYNAMIC_OVERESTIMATE[index])
        result[index] = {"dynamic_amplitude": float(dynamic.amplitude), "dynamic_mean": float(dynamic.mean),
                         "quasi_static_amplitude": float(quasi.amplitude), "quasi_static_mean": float(quasi.mean),
                         "ratio": float(quasi.amplitude / dynamic.amplitude), "thesis_ratio": thesis_ratio,
                         "lag_deg": float(lag), "window_start_s": float(start),
                         "dynamic_max": float(record["dynamic"][t >= start].max()),
                         "dynamic_min": float(record["dynamic"][t >= start].min())}
    return result


@validation_case("oc4-uncoupled", "Thesis V.6.2: OC4-DeepCwind 1:50 lines driven by a prescribed "
                 "surge/heave/pitch sinusoid at the wave period; dynamic (ANCF) against quasi-static "
                 "tension amplitudes and phase lag")
def oc4_uncoupled(ctx: ValidationContext) -> dict[str, Metric]:
    setup = quick_setup() if ctx.quick else UncoupledSetup()
    run = run_uncoupled(setup)
    result = analyse_uncoupled(run, setup)
    peer = compare_with_moordyn(ctx.out_dir, setup)
    rows = []
    for index, record in run["lines"].items():
        for k, time in enumerate(record["time"]):
            rows.append([index + 1, time, record["dynamic"][k], record["quasi_static"][k], *record["fairlead"][k]])
    write_csv(ctx.out_dir / "oc4_uncoupled_tensions.csv",
              ["line", "time_s", "tension_dynamic_N", "tension_quasi_static_N", "fairlead_x_m", "fairlead_y_m",
               "fairlead_z_m"], rows)
    plt = pyplot()
    fig, axes = plt.subplots(3, 1, figsize=(8, 7.5), sharex=True)
    for index, ax in enumerate(axes):
        record = run["lines"][index]
        ax.plot(record["time"], record["dynamic"], label="dynamic (ANCF)")
        ax.plot(record["time"], record["quasi_static"], "k--", lw=0.9, label="quasi-static (catenary)")
        ax.axvspan(result[index]["window_start_s"], record["time"][-1], color="0.9")
        ax.set_ylabel(f"line {index + 1} tension (N)")
    axes[0].legend(fontsize=7, loc="upper left")
    axes[-1].set_xlabel("t (s)")
    fig.tight_layout()
    fig.savefig(ctx.out_dir / "oc4_uncoupled_tensions.png", dpi=120)
    plt.close(fig)
    ctx.note(
        f"{setup.elements} ANCF elements per line, step {setup.step} s, {setup.periods} periods of "
        f"T = {WAVE_PERIOD} s (ramp {setup.ramp_periods:g} T), the last {setup.analysis_periods} analysed; wall time "
        f"{run['wall_s']:.0f} s for the three lines. Platform motion: mean surge {MEAN_SURGE_OFFSET} m, amplitudes "
        + ", ".join(f"{k} {v}" for k, v in MOTION_AMPLITUDES.items()) + " (m, m, rad), phases "
        + ", ".join(f"{k} {v}" for k, v in MOTION_PHASES.items()) + " rad (our potential-flow response, "
        "oc4-potential). Per line (first harmonic of the fairlead tension): "
        + "; ".join(f"line {i + 1}: dynamic {r['dynamic_amplitude']:.3f} N about {r['dynamic_mean']:.3f} N "
                    f"(range {r['dynamic_min']:.3f}-{r['dynamic_max']:.3f} N), quasi-static "
                    f"{r['quasi_static_amplitude']:.3f} N about {r['quasi_static_mean']:.3f} N, ratio "
                    f"{r['ratio']:.3f} (thesis's two models {r['thesis_ratio']:.3f}), quasi-static lag "
                    f"{r['lag_deg']:.1f} deg" for i, r in result.items())
        + ". The thesis's ratio is (1 - its quasi-static underestimate) / (1 + its dynamic overestimate), "
        "both against the MARIN measurement under the measured motion; ours is under the sinusoid.")
    if peer is None:
        ctx.note("MoorDyn is not installed (pip install moordyn): the peer comparison was skipped.")
    else:
        ctx.note(
            f"Peer, both codes from {setup.elements} segments / elements, no seabed friction, internal damping "
            f"BA = {internal_damping(setup):.4g} N s, MoorDyn dtM = {setup.moordyn_step} s, moorfsi step "
            f"{setup.step} s (wall {peer['runs']['moordyn']['wall_s']:.1f} s and "
            f"{peer['runs']['moorfsi']['wall_s']:.1f} s): "
            + "; ".join(f"line {i + 1}: first-harmonic tension {r['amplitude_moorfsi']:.4f} N (moorfsi) against "
                        f"{r['amplitude_moordyn']:.4f} N (MoorDyn), means {r['mean_moorfsi']:.4f} / "
                        f"{r['mean_moordyn']:.4f} N, complex relative difference {r['rel_diff']:.4f}"
                        for i, r in peer["lines"].items()) + ".")
    metrics = {}
    for index, r in result.items():
        line = index + 1
        metrics[f"tension_amplitude_dynamic_N_line{line}"] = Metric(r["dynamic_amplitude"], unit="N", goal="reported")
        metrics[f"tension_amplitude_quasi_static_N_line{line}"] = Metric(r["quasi_static_amplitude"], unit="N",
                                                                         goal="reported")
        metrics[f"quasi_static_over_dynamic_line{line}"] = Metric(
            r["ratio"], reference=r["thesis_ratio"], goal="reported",
            source="thesis V.6.2: (1 - QS underestimate) / (1 + dynamic overestimate), measured motion")
        metrics[f"quasi_static_phase_lag_deg_line{line}"] = Metric(
            r["lag_deg"], reference=THESIS_QS_LAG_DEG, unit="deg", goal="reported",
            source="thesis V.6.2: quasi-statics about 60 deg out of phase (against the measurement)")
        if peer is not None:
            metrics[f"dynamic_vs_moordyn_line{line}"] = Metric(
                peer["lines"][index]["rel_diff"], reference=0.0, goal="reported",
                source="MoorDyn v2, same file, same motion, no friction")
    return metrics
