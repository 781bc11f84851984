"""A mooring line in a regular-wave CFD tank (issue 16 item 2): the Morison loads from the
CFD's kinematics against those of the wave theory at the same nodes, and the line driven by
each.

The tank is the wave-tank validation's (``moorfsi.validation.wave_tank``: Fenton wave
H/lambda = 0.05, T = 0.8 s, depth 0.4 m, generation zone 1 lambda, working section 2 lambda,
absorption zone 2 lambda), run for ``periods`` periods.  A light line lies in the working
section, in the tank's plane: anchored on the seabed at x = 1.2 m, fixed at a fairlead
(2.7 m, -0.08 m, below the troughs), 1.64 m long, so its lower part rests on the floor and
the rest hangs in the orbital flow.  Two copies of the line are stepped beside the fluid,
one cable step per fluid step (one way: the line does not act on the fluid):

- the *CFD line*: its Morison loads from ``moorfsi.coupling.CfdKinematics`` (the CFD's
  velocity and material acceleration at its nodes, located on the fluid mesh by the walk of
  ``moorfsi.fluid.locate``);
- the *wave-theory line*: its loads from the inlet's Fenton wave itself (the wave the
  generation zone relaxes to, with its ramp), as a mooring run without CFD would have them.

After every fluid step the Morison force per unit length (drag and inertia, ``morison_force``;
buoyancy is the same in both and left out) is evaluated at the wave-theory line's nodes twice,
with the CFD's kinematics and with the wave theory's.  Over the last ``analysis_periods``
whole periods (the wave has passed the line, and the far wall's reflection, through an
absorption zone with K_r of about 1 %, is negligible) the first harmonics of the two are
compared, and the first harmonics of the two lines' fairlead tensions.

Metrics (contract names): ``morison_rel_diff`` = sqrt(sum_nodes |F_cfd - F_wave|^2) /
sqrt(sum_nodes |F_wave|^2), F the complex first-harmonic amplitudes of the x and z force
components (so amplitude and phase both count); ``tension_rel_diff`` = |T_cfd - T_wave| /
|T_wave| of the complex first harmonics of the fairlead tensions.  Goal: both within 5 %
(issue 16 gives 5 % for the loads; the same for the tension is ours).  The reference, the
wave theory, could disagree: the CFD wave is its own numerical solution once it leaves the
generation zone (height error about 2 % and a phase lag that grows along the tank on the
quick mesh, see ``wave-tank``), and the CFD's acceleration is a difference of two fluid
steps.
"""

from __future__ import annotations

import time as wallclock
from dataclasses import asdict, dataclass

import numpy as np

from moorfsi.io.results import pyplot, write_csv
from moorfsi.validation.fluid import build, fixed_steps, step_count
from moorfsi.validation.registry import Metric, ValidationContext, validation_case
from moorfsi.validation.wave_tank import WaveTankSetup, wave_tank_case

MORISON_GOAL = 0.05     # issue 16 item 2: within 5 % where the CFD wave is converged
TENSION_GOAL = 0.05     # ours: "the line's tension matches" read as the same 5 %


@dataclass
class MooringLineSetup:
    """The line in the tank's x-z plane (SI): anchor and fairlead points (m), unstretched
    length (m), ANCF elements, and its line type (diameter m, kg/m, N, Morison
    coefficients).  Submerged weight 0.31 N/m; in still water 0.18 N at the fairlead and
    17 of its 25 nodes on the seabed; in the Fenton wave the fairlead tension's first
    harmonic is 3.7 % of its mean.  (A lighter line, 0.045-0.05 kg/m at 1.60-1.62 m, goes
    nearly slack on the seabed side and its tension turns to irregular snaps between
    0.01 and 0.4 N, which change with a 0.2 % change of the water density: no case to
    compare kinematics with.)"""

    anchor: tuple = (1.2, 0.0, -0.4)
    fairlead: tuple = (2.7, 0.0, -0.08)
    length: float = 1.64
    n_elements: int = 24
    diameter: float = 0.006
    mass_per_length: float = 0.06
    EA: float = 500.0
    cd_normal: float = 1.2
    cd_tangential: float = 0.01
    ca_normal: float = 1.0
    ca_tangential: float = 0.0


#: the rows' growth below the surface band.  The wave-tank validation's 1.3 grades to rows
#: 0.17 m tall at the floor, where 17 of the line's 25 nodes rest; there the CFD velocity
#: carries a two-column (2 dx) error whose phase alternates from node to node (+-0.2 rad
#: on lambda/16 x growth 1.3, +-0.09 with growth 1.1, +-0.07 with lambda/24 and 1.1;
#: docs/fluid.md, "A mooring line in the CFD wave tank")
BOTTOM_GROWTH = 1.1


def quick_tank() -> WaveTankSetup:
    """--quick: lambda/24 x H/6 with rows growing by 1.1 below the band (8,160 triangles),
    dt = T/400, 12 periods, the last 4 analysed (4,800 steps)."""
    return WaveTankSetup(cells_per_wavelength=24, cells_per_height=6.0, growth=BOTTOM_GROWTH,
                         steps_per_period=400, periods=12.0, analysis_periods=4)


def full_tank() -> WaveTankSetup:
    """Full: the wave-tank validation's full mesh (lambda/32 x H/8) with rows growing by 1.1
    below the band, dt = T/800, 12 periods, the last 4 analysed (about 4x the quick cost)."""
    return WaveTankSetup(cells_per_wavelength=32, cells_per_height=8.0, growth=BOTTOM_GROWTH,
                         steps_per_period=800, periods=12.0, analysis_periods=4)


def build_line(line: MooringLineSetup, depth: float, kinematics, fluid_density: float, gravity: float):
    """(Cable, q): the line with both ends fixed, its seabed at the tank floor z = -depth,
    and its static equilibrium in still water (the catenary polished by Newton)."""
    from moorfsi.mooring.cable import Cable, CableSegment, LineType, catenary_state
    from moorfsi.mooring.dynamics import solve_static
    from moorfsi.mooring.seabed import Seabed

    line_type = LineType(diameter=line.diameter, mass_per_length=line.mass_per_length, EA=line.EA,
                         cd_normal=line.cd_normal, cd_tangential=line.cd_tangential,
                         ca_normal=line.ca_normal, ca_tangential=line.ca_tangential)
    cable = Cable([CableSegment(line_type, line.length, line.n_elements)], seabed=Seabed(depth),
                  fluid_density=fluid_density, gravity=gravity)
    anchor, fairlead = np.asarray(line.anchor, float), np.asarray(line.fairlead, float)
    cable.fix_node(0, anchor)
    cable.fix_node(-1, fairlead)
    q, _ = solve_static(cable, catenary_state(cable, anchor, fairlead)[0])
    cable.kinematics = kinematics
    return cable, q


def node_morison_force(cable, state, velocity, acceleration, diameter_line: MooringLineSetup,
                       part: str = "both") -> np.ndarray:
    """Drag + inertia per unit length (N/m, (n_nodes, 3)) at the nodes of ``state`` for the
    fluid ``velocity`` and ``acceleration`` there (``moorfsi.mooring.morison.morison_force``,
    the cable kernel's formula); ``part = "drag"`` or ``"inertia"`` (added mass and
    Froude-Krylov) gives one of the two."""
    from moorfsi.mooring.morison import morison_force

    if part not in ("both", "drag", "inertia"):
        raise ValueError(f"part must be 'both', 'drag' or 'inertia', got {part!r}")
    nodes = state.q.reshape(-1, 6)
    rates = state.v.reshape(-1, 6)[:, :3]
    accelerations = state.acc.reshape(-1, 6)[:, :3]
    line = diameter_line
    drag = 0.0 if part == "inertia" else 1.0
    inertia = 0.0 if part == "drag" else 1.0
    return morison_force(nodes[:, 3:], velocity - rates, inertia * (acceleration - accelerations),
                         inertia * acceleration, line.diameter, cable.fluid_density, drag * line.cd_normal,
                         drag * line.cd_tangential, line.ca_normal, line.ca_tangential)


def run_cfd_mooring_loads(tank: WaveTankSetup, line: MooringLineSetup, progress=None) -> dict:
    """Run the tank with the two lines beside it; returns the records."""
    from moorfsi.build.waves import build_wave
    from moorfsi.coupling.mooring_kinematics import CfdKinematics
    from moorfsi.fluid.probes import VerticalLineGauge
    from moorfsi.mooring.dynamics import CableSimulation
    from moorfsi.mooring.morison import as_kinematics

    case, target = wave_tank_case(tank)
    environment = case.environment
    solver = build(case, compile_forms=tank.compile_forms)
    theory = build_wave(case.waves, environment.depth, environment.gravity)   # the generation zone's wave
    density = float(solver.props.rho_water)          # the CFD's water (kg/m^3)
    line_kinematics = CfdKinematics(solver, wave=theory)
    probe_kinematics = CfdKinematics(solver, wave=theory)
    wave_kinematics = as_kinematics(theory)
    cable_cfd, q0 = build_line(line, environment.depth, line_kinematics, density, environment.gravity)
    cable_wave, _ = build_line(line, environment.depth, wave_kinematics, density, environment.gravity)
    dt = case.fluid.dt_max
    lines = {"cfd": CableSimulation(cable_cfd, q0, step=dt, keep_history=False),
             "wave": CableSimulation(cable_wave, q0, step=dt, keep_history=False)}
    gauge_x = [line.anchor[0], 0.5 * (line.anchor[0] + line.fairlead[0]), line.fairlead[0]]
    gauges = VerticalLineGauge(solver.mesh, gauge_x)
    records = {"time": [], "tension_cfd": [], "tension_wave": [], "force_cfd": [], "force_wave": [],
               "drag_cfd": [], "drag_wave": [], "velocity_cfd": [], "velocity_wave": [],
               "acceleration_cfd": [], "acceleration_wave": [], "cfd_nodes": [], "elevation": []}
    start = wallclock.perf_counter()

    def record(info):
        line_kinematics.fluid_stepped()
        probe_kinematics.fluid_stepped()
        for simulation in lines.values():      # one cable step of the fluid's dt: the same
            simulation.step = info.dt           # sums, so no sliver steps from round-off
            next(simulation.steps())
        state = lines["wave"].state
        positions = cable_wave.positions(state.q)
        cfd_velocity, cfd_acceleration = probe_kinematics(positions, info.time)
        wave_velocity, wave_acceleration = wave_kinematics(positions, info.time)
        records["time"].append(info.time)
        records["tension_cfd"].append(float(np.linalg.norm(lines["cfd"].fairlead_force)))
        records["tension_wave"].append(float(np.linalg.norm(lines["wave"].fairlead_force)))
        records["force_cfd"].append(node_morison_force(cable_wave, state, cfd_velocity, cfd_acceleration, line))
        records["force_wave"].append(node_morison_force(cable_wave, state, wave_velocity, wave_acceleration, line))
        records["drag_cfd"].append(node_morison_force(cable_wave, state, cfd_velocity, cfd_acceleration, line, "drag"))
        records["drag_wave"].append(node_morison_force(cable_wave, state, wave_velocity, wave_acceleration, line,
                                                       "drag"))
        for name, value in (("velocity_cfd", cfd_velocity), ("velocity_wave", wave_velocity),
                            ("acceleration_cfd", cfd_acceleration), ("acceleration_wave", wave_acceleration)):
            records[name].append(value.astype(np.float32))
        records["cfd_nodes"].append(int(np.sum(probe_kinematics.sources == 0)))
        records["elevation"].append(gauges(solver.phi))
        if progress is not None and solver.step_count % tank.steps_per_period == 0:
            progress(info.time, wallclock.perf_counter() - start)

    stopped = fixed_steps(solver, dt, step_count(case.fluid), record)
    run = {key: np.array(value) for key, value in records.items()}
    run.update(wave=target, theory=theory, dt=dt, triangles=solver.mesh.ne, stopped_early=stopped,
               wall_s=wallclock.perf_counter() - start, gauge_x=np.array(gauges.x), n_nodes=cable_wave.n_nodes,
               arc_length=cable_wave.arc_length, static_positions=cable_wave.positions(q0),
               static_tension=float(cable_wave.tension(q0)[-1]), density=density)
    return run


def analyse_cfd_mooring_loads(run: dict, tank: WaveTankSetup) -> dict:
    """First harmonics over the last ``analysis_periods`` whole periods."""
    from moorfsi.analysis import analysis_window, first_harmonic

    period = run["wave"].period
    t = run["time"]
    n = tank.analysis_periods
    start = t[-1] - n * period
    window = analysis_window(t, start, period, n)

    def harmonic(signal):
        return first_harmonic(t, signal, period, start, n)

    def node_harmonics(series):                            # (steps, nodes, 3) -> (nodes, 2)
        return np.array([[harmonic(series[:, node, axis]).complex_amplitude for axis in (0, 2)]
                         for node in range(series.shape[1])])

    def relative(ours, reference):
        return float(np.sqrt(np.sum(np.abs(ours - reference) ** 2) / np.sum(np.abs(reference) ** 2)))

    force = {kind: node_harmonics(run[f"force_{kind}"]) for kind in ("cfd", "wave")}
    drag = {kind: node_harmonics(run[f"drag_{kind}"]) for kind in ("cfd", "wave")}
    inertia = {kind: node_harmonics(run[f"force_{kind}"] - run[f"drag_{kind}"]) for kind in ("cfd", "wave")}
    # the kinematics behind the loads: the fluid velocity and acceleration at the nodes
    velocity = {kind: node_harmonics(run[f"velocity_{kind}"]) for kind in ("cfd", "wave")}
    acceleration = {kind: node_harmonics(run[f"acceleration_{kind}"]) for kind in ("cfd", "wave")}
    difference = force["cfd"] - force["wave"]
    morison_rel_diff = relative(force["cfd"], force["wave"])
    amplitude_ratio = float(np.sqrt(np.sum(np.abs(force["cfd"]) ** 2) / np.sum(np.abs(force["wave"]) ** 2)))
    node_size = np.linalg.norm(force["wave"], axis=1)
    loaded = node_size >= 0.25 * node_size.max()
    node_rel = np.linalg.norm(difference, axis=1) / np.where(node_size > 0, node_size, np.inf)
    # the phase lag of the CFD loads: the weighted mean angle of F_cfd conj(F_wave)
    # (first_harmonic: signal = mean + |A| cos(omega t - arg A), so a lag is a larger arg A)
    phase = float(np.angle(np.sum(force["cfd"] * np.conj(force["wave"]))))
    tension = {kind: harmonic(run[f"tension_{kind}"]) for kind in ("cfd", "wave")}
    tension_rel_diff = float(abs(tension["cfd"].complex_amplitude - tension["wave"].complex_amplitude)
                             / abs(tension["wave"].complex_amplitude))
    wave = run["wave"]
    elevation = {"cfd": [harmonic(run["elevation"][:, g]) for g in range(run["elevation"].shape[1])],
                 "theory": [harmonic(np.asarray(run["theory"].elevation(x, 0.0, t), float))
                            for x in run["gauge_x"]]}
    return {
        "window_start_s": float(start),
        "morison_rel_diff": morison_rel_diff,
        "drag_rel_diff": relative(drag["cfd"], drag["wave"]),
        "inertia_rel_diff": relative(inertia["cfd"], inertia["wave"]),
        "velocity_rel_diff": relative(velocity["cfd"], velocity["wave"]),
        "acceleration_rel_diff": relative(acceleration["cfd"], acceleration["wave"]),
        # per node, the horizontal velocity's first harmonic: CFD / theory amplitude and
        # the CFD's phase lag (rad)
        "velocity_x_ratio": np.abs(velocity["cfd"][:, 0]) / np.abs(velocity["wave"][:, 0]),
        "velocity_x_phase_lag_rad": np.angle(velocity["cfd"][:, 0] / velocity["wave"][:, 0]),
        "morison_amplitude_ratio": amplitude_ratio,
        "morison_phase_lag_rad": phase,
        "morison_node_rel_diff_max_loaded": float(node_rel[loaded].max()),
        "loaded_nodes": int(loaded.sum()),
        "force_amplitude_cfd": np.abs(force["cfd"]), "force_amplitude_wave": np.abs(force["wave"]),
        "node_rel_diff": node_rel,
        "cfd_nodes_min": int(run["cfd_nodes"][window].min()),
        "tension_rel_diff": tension_rel_diff,
        "tension_amplitude_N": {k: float(h.amplitude) for k, h in tension.items()},
        "tension_mean_N": {k: float(h.mean) for k, h in tension.items()},
        "tension_phase_lag_rad": float(np.angle(tension["cfd"].complex_amplitude
                                                / tension["wave"].complex_amplitude)),
        "wave_height_m": {"cfd": [2 * h.amplitude for h in elevation["cfd"]],
                          "theory": [2 * h.amplitude for h in elevation["theory"]]},
        "wave_phase_lag_rad": [float(np.angle(c.complex_amplitude / w.complex_amplitude))
                               for c, w in zip(elevation["cfd"], elevation["theory"])],
        "target_height_m": float(wave.height),
    }


def _plot(run: dict, result: dict, path) -> None:
    plt = pyplot()
    t = run["time"]
    fig, axes = plt.subplots(3, 1, figsize=(8, 8))
    axes[0].plot(t, run["tension_cfd"], label="line driven by the CFD kinematics")
    axes[0].plot(t, run["tension_wave"], "k--", lw=0.8, label="line driven by the Fenton wave")
    axes[0].set_ylabel("fairlead tension (N)")
    axes[0].set_xlabel("t (s)")
    axes[0].axvspan(result["window_start_s"], t[-1], color="0.9")
    axes[0].legend(fontsize=7, loc="lower right")
    node = int(np.argmax(result["force_amplitude_wave"][:, 0]))
    axes[1].plot(t, run["force_cfd"][:, node, 0], label="CFD kinematics")
    axes[1].plot(t, run["force_wave"][:, node, 0], "k--", lw=0.8, label="Fenton wave")
    axes[1].set_ylabel(f"f_x at node {node} (N/m)")
    axes[1].set_xlabel("t (s)")
    axes[1].axvspan(result["window_start_s"], t[-1], color="0.9")
    axes[1].legend(fontsize=7, loc="lower right")
    s = run["arc_length"]
    for axis, name in ((0, "x"), (1, "z")):
        axes[2].plot(s, result["force_amplitude_cfd"][:, axis], "o-", ms=3, label=f"|f_{name}|, CFD")
        axes[2].plot(s, result["force_amplitude_wave"][:, axis], "k--", lw=0.8,
                     label=f"|f_{name}|, Fenton" if axis == 0 else None)
    axes[2].set_xlabel("arc length from the anchor (m)")
    axes[2].set_ylabel("first-harmonic Morison load (N/m)")
    axes[2].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


@validation_case("cfd-mooring-loads", "Issue 16 item 2: a mooring line in the regular-wave CFD "
                 "tank; Morison loads from the CFD kinematics at its nodes against the Fenton wave's, "
                 "and the fairlead tension of the line driven by each")
def cfd_mooring_loads(ctx: ValidationContext) -> dict[str, Metric]:
    import ngsolve

    from moorfsi.runs.threads import choose_threads

    tank, line = (quick_tank() if ctx.quick else full_tank()), MooringLineSetup()
    threads, reason = choose_threads()
    ctx.note(f"NGSolve threads: {reason}.")
    ngsolve.SetNumThreads(threads)
    with ngsolve.TaskManager():
        run = run_cfd_mooring_loads(tank, line)
    t = run["time"]
    write_csv(ctx.out_dir / "cfd_mooring_loads.csv",
              ["time_s", "fairlead_tension_cfd_N", "fairlead_tension_wave_N", "nodes_from_cfd"]
              + [f"eta_x{x:.3f}_m" for x in run["gauge_x"]],
              np.column_stack([t, run["tension_cfd"], run["tension_wave"], run["cfd_nodes"],
                               run["elevation"]]).tolist())
    # every node's loads and kinematics from both sources, for a closer look (float32, about 8 MB)
    np.savez_compressed(ctx.out_dir / "cfd_mooring_node_series.npz", time=t,
                        force_cfd=run["force_cfd"].astype(np.float32),
                        force_wave=run["force_wave"].astype(np.float32), drag_cfd=run["drag_cfd"].astype(np.float32),
                        drag_wave=run["drag_wave"].astype(np.float32), velocity_cfd=run["velocity_cfd"],
                        velocity_wave=run["velocity_wave"], acceleration_cfd=run["acceleration_cfd"],
                        acceleration_wave=run["acceleration_wave"], arc_length=run["arc_length"])
    if run["stopped_early"]:
        raise RuntimeError(f"cfd-mooring-loads: the fluid run stopped early: {run['stopped_early']}")
    result = analyse_cfd_mooring_loads(run, tank)
    write_csv(ctx.out_dir / "cfd_mooring_node_loads.csv",
              ["arc_length_m", "fx_amplitude_cfd_N_m", "fz_amplitude_cfd_N_m", "fx_amplitude_wave_N_m",
               "fz_amplitude_wave_N_m", "rel_diff", "velocity_x_ratio_cfd_over_theory",
               "velocity_x_phase_lag_rad"],
              np.column_stack([run["arc_length"], result["force_amplitude_cfd"], result["force_amplitude_wave"],
                               result["node_rel_diff"], result["velocity_x_ratio"],
                               result["velocity_x_phase_lag_rad"]]).tolist())
    _plot(run, result, ctx.out_dir / "cfd_mooring_loads.png")
    if result["cfd_nodes_min"] < run["n_nodes"]:
        raise RuntimeError(f"cfd-mooring-loads: only {result['cfd_nodes_min']} of {run['n_nodes']} nodes took "
                           "the CFD's kinematics in the window; the comparison needs all of them")
    wave = run["wave"]
    ctx.note(
        f"Tank of `wave-tank` ({'quick' if ctx.quick else 'full'}): Fenton H = {wave.height:.5g} m, T = "
        f"{wave.period} s, depth {tank.depth} m, lambda = {wave.wavelength:.5g} m; dx = lambda/"
        f"{tank.cells_per_wavelength}, dz = H/{tank.cells_per_height:g}, {run['triangles']} triangles, dt = "
        f"T/{tank.steps_per_period}, {tank.periods:g} periods, wall time {run['wall_s']:.0f} s (fluid and both "
        f"lines). Line: {asdict(line)}; still-water fairlead tension {run['static_tension']:.4f} N. "
        f"Analysis over the last {tank.analysis_periods} periods from t = {result['window_start_s']:.3f} s; all "
        f"{run['n_nodes']} nodes took the CFD's kinematics there. Morison loads (first harmonic, x and z, at "
        f"the wave-theory line's nodes): relative difference {result['morison_rel_diff']:.4f} (amplitude ratio "
        f"CFD/theory {result['morison_amplitude_ratio']:.4f}, phase lag {result['morison_phase_lag_rad']:.4f} "
        f"rad; the drag part alone {result['drag_rel_diff']:.4f}, the inertia part (added mass and "
        f"Froude-Krylov) alone {result['inertia_rel_diff']:.4f}; the fluid velocity alone "
        f"{result['velocity_rel_diff']:.4f}, the acceleration {result['acceleration_rel_diff']:.4f}); the largest node difference among the {result['loaded_nodes']} nodes carrying at least a "
        f"quarter of the peak load {result['morison_node_rel_diff_max_loaded']:.4f}. Fairlead tension: "
        f"first-harmonic amplitude {result['tension_amplitude_N']['cfd']:.5f} N (CFD line) against "
        f"{result['tension_amplitude_N']['wave']:.5f} N (wave-theory line), mean "
        f"{result['tension_mean_N']['cfd']:.5f} / {result['tension_mean_N']['wave']:.5f} N, phase lag "
        f"{result['tension_phase_lag_rad']:.4f} rad, complex relative difference "
        f"{result['tension_rel_diff']:.4f}. The CFD wave at x = "
        f"{', '.join(f'{x:.3f}' for x in run['gauge_x'])} m: first-harmonic heights "
        f"{', '.join(f'{h:.5f}' for h in result['wave_height_m']['cfd'])} m against the theory's "
        f"{', '.join(f'{h:.5f}' for h in result['wave_height_m']['theory'])} m, phase lags "
        f"{', '.join(f'{p:.4f}' for p in result['wave_phase_lag_rad'])} rad.")
    return {
        "morison_rel_diff": Metric(result["morison_rel_diff"], reference=MORISON_GOAL,
                                   source="issue 16 goal (the Fenton wave's loads at the same nodes)",
                                   goal="< 0.05", met=result["morison_rel_diff"] < MORISON_GOAL),
        "tension_rel_diff": Metric(result["tension_rel_diff"], reference=TENSION_GOAL,
                                   source="ours (the line driven by the Fenton wave)", goal="< 0.05",
                                   met=result["tension_rel_diff"] < TENSION_GOAL),
        "morison_amplitude_ratio": Metric(result["morison_amplitude_ratio"], reference=1.0,
                                          source="the Fenton wave", goal="reported"),
        "morison_drag_rel_diff": Metric(result["drag_rel_diff"], reference=0.0, source="the Fenton wave",
                                        goal="reported"),
        "morison_inertia_rel_diff": Metric(result["inertia_rel_diff"], reference=0.0, source="the Fenton wave",
                                           goal="reported"),
        "velocity_rel_diff": Metric(result["velocity_rel_diff"], reference=0.0,
                                    source="the Fenton wave at the same nodes", goal="reported"),
        "acceleration_rel_diff": Metric(result["acceleration_rel_diff"], reference=0.0,
                                        source="the Fenton wave at the same nodes", goal="reported"),
        "tension_amplitude_ratio": Metric(result["tension_amplitude_N"]["cfd"] / result["tension_amplitude_N"]["wave"],
                                          reference=1.0, source="the line driven by the Fenton wave",
                                          goal="reported"),
    }
