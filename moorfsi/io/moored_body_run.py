"""``moorfsi run`` for a free moored body: the rigid body, its linear hydrostatics and its
ANCF lines stepped as one implicit multibody system (fairleads and anchors as spherical
joints).  Time series of the six DOFs and the fairlead tensions, plots, a JSON summary."""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np

from moorfsi.bodies import (BodyPoint, CableComponent, DofDamper, GroundPoint, MultibodySystem, PointJoint,
                            RigidBody)
from moorfsi.bodies import rotations
from moorfsi.bodies.hydrostatics import LinearHydrostatics
from moorfsi.io.dynamics_run import build_cable
from moorfsi.io.results import prepare_folder, pyplot, write_csv, write_json
from moorfsi.mooring.cable import catenary_state
from moorfsi.mooring.system import DOF_NAMES, rotation_matrix, system_from_case


def build_moored_body(case):
    """(system, body, fairlead joints, reference-point pose function) of the case; the body
    starts at the quasi-static equilibrium plus ``body.initial_offset``."""
    env, spec = case.environment, case.body
    quasi_static, hydrostatics = system_from_case(case)
    # release from the quasi-static equilibrium (lines, hydrostatics, weight, steady force)
    equilibrium = quasi_static.equilibrium(hydrostatics, external_force=spec.external_force,
                                           initial_pose=spec.pose)
    start = equilibrium + np.array(spec.initial_offset, dtype=float)
    R = rotation_matrix(*start[3:])
    cog_body = np.array(spec.centre_of_gravity, dtype=float)
    rest_cog = np.array(spec.pose[:3]) + rotation_matrix(*spec.pose[3:]) @ cog_body
    forces = [LinearHydrostatics(hydrostatics.stiffness, rest_cog,
                                 displaced_volume=hydrostatics.buoyancy
                                 / (env.water_density * env.gravity),
                                 equilibrium_orientation=rotations.from_euler(*spec.pose[3:]),
                                 density=env.water_density, gravity=env.gravity)]
    external = np.array(spec.external_force, dtype=float)
    if np.any(external):
        forces.append(lambda body, t: external)
    body = RigidBody("body", spec.mass, spec.inertia, position=start[:3] + R @ cog_body,
                     orientation=rotations.from_euler(*start[3:]), free_dofs=spec.free_dofs,
                     forces=forces)
    components, joints, fairlead_joints = [], [], []
    for line in case.mooring.lines:
        cable = build_cable(case, line)
        anchor = np.array(line.anchor, dtype=float)
        fairlead_rel_cog = np.array(line.fairlead, dtype=float) - cog_body
        q0, _ = catenary_state(cable, anchor, body.position + R @ fairlead_rel_cog)
        component = CableComponent(f"line {line.name}", cable, q0, sparse=True)
        components.append(component)
        joints.append(PointJoint(component.point(0), GroundPoint(anchor)))
        fairlead = PointJoint(component.point(-1), BodyPoint(body, fairlead_rel_cog))
        joints.append(fairlead)
        fairlead_joints.append((line.name, fairlead))
    elements = []
    if spec.damping is not None:
        elements = [DofDamper(body, i, c) for i, c in enumerate(spec.damping) if c > 0]
    system = MultibodySystem([body], components=components, joints=joints, elements=elements,
                             gravity=(0, 0, -env.gravity))

    def reference_pose():
        R_now = rotations.to_matrix(body.orientation)
        return np.concatenate([body.position - R_now @ cog_body, body.euler_angles])

    return system, body, fairlead_joints, reference_pose


def run_moored_body(case, case_path: Path, out_dir: Path, console) -> dict:
    """Release the body from pose + initial_offset and step body and lines together."""
    from rich.progress import BarColumn, Progress, TextColumn, TimeRemainingColumn

    dyn = case.dynamics
    out = prepare_folder(out_dir)
    system, body, fairleads, reference_pose = build_moored_body(case)
    # the multibody system steps by backward Euler (L-stable): unlike the generalised-alpha
    # cable runs, steps longer than the seabed contact period damp the contact out
    n_steps = int(round(dyn.duration / dyn.time_step))
    time = np.empty(n_steps + 1)
    pose = np.empty((n_steps + 1, 6))
    tension = np.empty((n_steps + 1, len(fairleads)))
    time[0], pose[0] = 0.0, reference_pose()
    tension[0] = np.nan  # joint reactions exist after the first step
    with Progress(TextColumn("moored body"), BarColumn(),
                  TextColumn("t = {task.completed:.2f} / {task.total:.2f} s"),
                  TimeRemainingColumn(), console=console) as progress:
        task = progress.add_task("run", total=dyn.duration)
        for k in range(1, n_steps + 1):
            system.step(dyn.time_step)
            time[k], pose[k] = system.time, reference_pose()
            tension[k] = [np.linalg.norm(joint.reaction) for _, joint in fairleads]
            if not np.all(np.isfinite(pose[k])):
                raise RuntimeError(f"moored body diverged at t = {time[k]:.6g} s")
            progress.update(task, completed=time[k])
    names = [name for name, _ in fairleads]
    write_csv(out / "body_motion.csv", ["t_s"] + [f"{d}" for d in DOF_NAMES]
              + [f"fairlead_tension_{n}_N" for n in names],
              np.column_stack([time, pose, tension]).tolist())
    summary = {"case": case.name, "final_pose": pose[-1],
               "pose_min": pose.min(axis=0), "pose_max": pose.max(axis=0),
               "fairlead_tension_max_N": dict(zip(names, np.nanmax(tension, axis=0))),
               "fairlead_tension_final_N": dict(zip(names, tension[-1]))}
    write_json(out / "moored_body.json", summary)
    shutil.copyfile(case_path, out / "case.toml")
    plt = pyplot()
    fig, axes = plt.subplots(3, 1, figsize=(8, 7), sharex=True)
    for i, name in ((0, "surge"), (2, "heave")):
        axes[0].plot(time, pose[:, i], label=f"{name} (m)")
    axes[0].legend()
    axes[1].plot(time, np.degrees(pose[:, 4]), label="pitch (deg)")
    axes[1].plot(time, np.degrees(pose[:, 3]), label="roll (deg)")
    axes[1].legend()
    for j, name in enumerate(names):
        axes[2].plot(time, tension[:, j], label=f"line {name}")
    axes[2].set_ylabel("fairlead tension (N)")
    axes[2].set_xlabel("t (s)")
    axes[2].legend()
    fig.suptitle(f"{case.name}: moored body")
    fig.tight_layout()
    fig.savefig(out / "moored_body.png", dpi=110)
    plt.close(fig)
    console.print("final pose: " + ", ".join(f"{n} {v:.5g}" for n, v in zip(DOF_NAMES, pose[-1])))
    console.print(f"wrote {out / 'body_motion.csv'}, {out / 'moored_body.png'}")
    return summary
