"""``moorfsi run`` for a case with ``[dynamics]``: ANCF lines whose fairleads follow the
prescribed body motion; tension time series, plots and a VTK series per line."""

from __future__ import annotations

import math
import shutil
from pathlib import Path

import numpy as np

from moorfsi.io.results import prepare_folder, pyplot, write_csv, write_json
from moorfsi.mooring.cable import Cable, CableSegment, LineType, PrescribedMotion, catenary_state
from moorfsi.mooring.dynamics import CableSimulation, solve_static, write_vtk_series
from moorfsi.mooring.seabed import Seabed
from moorfsi.mooring.system import DOF_NAMES, rotation_matrix


def body_pose_function(case):
    """pose(t) (6,) of the body: the case's pose plus the ramped sinusoidal motion."""
    base = np.array(case.body.pose, dtype=float)
    motion = case.dynamics.motion
    if motion is None:
        return lambda t: base
    index = DOF_NAMES.index(motion.dof)
    ramp = motion.period if motion.ramp_time is None else motion.ramp_time

    def pose(t):
        factor = 1.0 if t >= ramp or ramp == 0 else 0.5 * (1 - math.cos(math.pi * t / ramp))
        p = base.copy()
        p[index] += factor * motion.amplitude * math.sin(2 * math.pi * t / motion.period)
        return p

    return pose


def build_cable(case, spec) -> Cable:
    """The ANCF cable of one ``[[mooring.lines]]`` entry, anchor = node 0."""
    env, dyn = case.environment, case.dynamics
    types = {t.name: t for t in case.mooring.line_types}
    segments = []
    for seg in spec.segments:
        t = types[seg.type]
        line_type = LineType(diameter=t.diameter, mass_per_length=t.mass_per_length, EA=t.EA,
                             EI=t.EI, damping=t.internal_damping, cd_normal=t.cd_normal,
                             cd_tangential=t.cd_tangential, ca_normal=t.ca_normal,
                             ca_tangential=t.ca_tangential)
        segments.append(CableSegment(line_type, seg.length,
                                     max(1, math.ceil(seg.length / dyn.element_length))))
    seabed = None
    if abs(spec.anchor[2] + env.depth) < 1e-6 * env.depth:
        mu = case.mooring.seabed_friction
        seabed = Seabed(depth=env.depth, stiffness=dyn.seabed_stiffness,
                        damping=dyn.seabed_damping, friction_axial=mu, friction_transverse=mu)
    return Cable(segments, seabed=seabed, fluid_density=env.water_density, gravity=env.gravity)


def seabed_contact_period(case) -> float:
    """Shortest period (s) of a line bouncing on the penalty seabed,
    2 pi sqrt(m' / (k d)), with m' the mass plus normal added mass per length (kg/m), k the
    seabed stiffness (Pa/m) and d the diameter (m)."""
    env, dyn = case.environment, case.dynamics
    periods = []
    for t in case.mooring.line_types:
        added = t.ca_normal * env.water_density * math.pi * t.diameter**2 / 4
        periods.append(2 * math.pi * math.sqrt((t.mass_per_length + added)
                                               / (dyn.seabed_stiffness * t.diameter)))
    return min(periods)


def run_mooring_dynamics(case, case_path: Path, out_dir: Path, console) -> dict:
    """Static equilibrium at t = 0, then the dynamics of every line over the duration."""
    from rich.progress import BarColumn, Progress, TextColumn, TimeRemainingColumn

    dyn = case.dynamics
    out = prepare_folder(out_dir)
    pose = body_pose_function(case)
    output_interval = dyn.output_interval or dyn.time_step
    summary = {"case": case.name, "lines": {}, "warnings": []}
    contact_period = seabed_contact_period(case)
    if dyn.time_step > contact_period / 3:
        warning = (f"dynamics.time_step = {dyn.time_step} s is more than a third of the "
                   f"seabed contact period {contact_period:.3g} s (2 pi sqrt(m'/(k d))): "
                   "lines that slap the seabed may end in a wrong state; use at most "
                   f"{contact_period / 3:.3g} s or a softer seabed_stiffness")
        summary["warnings"].append(warning)
        console.print(f"[yellow]warning[/yellow]: {warning}")
    histories = {}
    with Progress(TextColumn("{task.description}"), BarColumn(),
                  TextColumn("t = {task.completed:.2f} / {task.total:.2f} s"),
                  TimeRemainingColumn(), console=console) as progress:
        for spec in case.mooring.lines:
            cable = build_cable(case, spec)
            anchor = np.array(spec.anchor, dtype=float)
            fairlead_body = np.array(spec.fairlead, dtype=float)

            def fairlead_at(t, fairlead_body=fairlead_body):
                p = pose(t)
                return p[:3] + rotation_matrix(*p[3:]) @ fairlead_body

            cable.fix_node(0, anchor)
            cable.fix_node(-1, fairlead_at(0.0))
            q0, _ = catenary_state(cable, anchor, fairlead_at(0.0))
            q, _ = solve_static(cable, q0)
            cable.prescribe_node(-1, PrescribedMotion.from_function(fairlead_at))
            sim = CableSimulation(cable, q, step=dyn.time_step,
                                  output_every=max(1, round(output_interval / dyn.time_step)),
                                  record_positions=True,
                                  failure_path=out / f"line_{spec.name}_last_state.npz")
            task = progress.add_task(f"line {spec.name}", total=dyn.duration)
            try:
                sim.advance(dyn.duration,
                            callback=lambda s, task=task: progress.update(task, completed=s.state.t))
            finally:
                history = sim.history
                histories[spec.name] = history
                write_vtk_series(cable, history, out / "vtk", name=f"line_{spec.name}",
                                 every=max(1, round(len(history.time) / 200)))
            tension = np.asarray(history.fairlead_tension)
            summary["lines"][spec.name] = {
                "static_fairlead_tension_N": float(tension[0]),
                "max_fairlead_tension_N": float(tension.max()),
                "min_fairlead_tension_N": float(tension.min()),
                "max_anchor_tension_N": float(np.max(history.anchor_tension)),
                "energy": sim.energy_report(),
            }
    # lines may record at different times (a step is halved where Newton struggles):
    # report all of them on one uniform grid
    time = np.linspace(0.0, dyn.duration, int(round(dyn.duration / output_interval)) + 1)
    names = list(histories)
    columns = [np.interp(time, histories[n].time, histories[n].fairlead_tension) for n in names]
    write_csv(out / "fairlead_tension.csv", ["t_s"] + [f"fairlead_tension_{n}_N" for n in names],
              np.column_stack([time] + columns).tolist())
    write_json(out / "dynamics.json", summary)
    shutil.copyfile(case_path, out / "case.toml")
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(8, 4))
    for name, column in zip(names, columns):
        ax.plot(time, column, label=f"line {name}")
    ax.set_xlabel("t (s)")
    ax.set_ylabel("fairlead tension (N)")
    ax.set_title(f"{case.name}: ANCF mooring dynamics")
    ax.legend()
    fig.tight_layout()
    fig.savefig(out / "fairlead_tension.png", dpi=110)
    plt.close(fig)
    for name, line in summary["lines"].items():
        console.print(f"line {name}: static {line['static_fairlead_tension_N']:.6g} N, "
                      f"range {line['min_fairlead_tension_N']:.6g} .. "
                      f"{line['max_fairlead_tension_N']:.6g} N")
    console.print(f"wrote {out / 'fairlead_tension.csv'}, {out / 'fairlead_tension.png'}, "
                  f"{out / 'vtk'}")
    return summary
