"""OC4-DeepCwind 1:50 moored with three ANCF lines in the multibody system (issue 5, item 4).

The model is the case file ``validation/cases/oc4_moored_1to50.toml`` (the same body and
lines as ``cases/moored_decay_oc4.toml``, fresh water of 998.2 kg/m^3 as the statics use);
its cables come from ``moorfsi.build``.  The bodies and the quasi-static system are set up
here with the frame origin at the CoG, with relaxation dampers for the statics.

``oc4-moored-static-consistency`` is a consistency check: every reference is moorfsi's own
(the quasi-static ``moorfsi.mooring.system`` of the same lines, and the linear periods of
its stiffness matrix), so it shows that the dynamic path (ANCF cables, joints, rigid body)
and the quasi-static path agree, not that either agrees with the thesis or the tank.  The
comparison with the thesis's V.6 numbers belongs to the 3D coupling issue.
"""

from __future__ import annotations

import csv
import json
import math
import tomllib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from moorfsi.analysis import log_increment_per_swing, mean_period  # noqa: E402
from moorfsi.bodies import (BodyPoint, DofDamper, GroundPoint, MultibodySystem, PointJoint,  # noqa: E402
                            RigidBody)
from moorfsi.bodies.cable_component import CableComponent  # noqa: E402
from moorfsi.build import build_cable  # noqa: E402
from moorfsi.case.loader import load_case_data  # noqa: E402
from moorfsi.linear_hydrostatics import LinearHydrostatics  # noqa: E402
from moorfsi.mooring.cable import catenary_state  # noqa: E402
from moorfsi.mooring.catenary import Segment  # noqa: E402
from moorfsi.mooring.system import MooredLine, MooringSystem  # noqa: E402
from moorfsi.validation.registry import Metric, ValidationContext, validation_case  # noqa: E402



def oc4_case(n_elements: int, drag: bool = True):
    """The OC4 1:50 case file of this validation (``validation/cases/oc4_moored_1to50.toml``)
    with ``n_elements`` ANCF elements per line, and without line drag if ``drag`` is false."""
    data = tomllib.loads(ValidationContext.case_path("oc4_moored_1to50.toml").read_text())
    length = sum(segment["length"] for segment in data["mooring"]["lines"][0]["segments"])
    data["dynamics"]["element_length"] = length / n_elements * (1 + 1e-6)
    if not drag:
        for line_type in data["mooring"]["line_types"]:
            line_type["cd_normal"] = line_type["cd_tangential"] = 0.0
    return load_case_data(data, "oc4_moored_1to50.toml")


def build_oc4(n_elements, horizontal_force=0.0, relaxation=False, scheme="backward-euler", drag=True):
    """The moored OC4 model: RigidBody + 3 ANCF CableComponents + fairlead/anchor joints,
    and the quasi-static MooringSystem of the same lines (frame origin at the CoG), every
    number from the case file (``oc4_case``) and the cables from ``moorfsi.build``."""
    case = oc4_case(n_elements, drag)
    env, spec = case.environment, case.body
    rho, gravity = env.water_density, env.gravity
    z_cog = spec.centre_of_gravity[2]
    hs = spec.hydrostatics
    qs_hydro = LinearHydrostatics.from_metacentric_heights(
        hs.displaced_volume, hs.waterplane_area, hs.metacentric_height_roll,
        hs.metacentric_height_pitch, spec.mass, density=rho, gravity=gravity)
    K = qs_hydro.stiffness
    body = RigidBody("oc4", spec.mass, spec.inertia, position=(0, 0, z_cog),
                     forces=[LinearHydrostatics(K, (0, 0, z_cog), displaced_volume=hs.displaced_volume,
                                                density=rho, gravity=gravity),
                             lambda b, t: [horizontal_force, 0, 0, 0, 0, 0]])
    types = {t.name: t for t in case.mooring.line_types}
    components, joints, qs_lines = [], [], []
    for k, line in enumerate(case.mooring.lines):
        fairlead = np.array(line.fairlead) - [0, 0, z_cog]            # body axes, from the CoG
        anchor = np.array(line.anchor, dtype=float)
        cable = build_cable(case, line)
        if relaxation:
            cable.mass_damping = 2.0
        q0, _ = catenary_state(cable, anchor, fairlead + np.array([0, 0, z_cog]))
        component = CableComponent(f"line{k + 1}", cable, q0, sparse=True)
        components.append(component)
        joints.append(PointJoint(component.point(0), GroundPoint(anchor)))
        joints.append(PointJoint(component.point(-1), BodyPoint(body, fairlead)))
        qs_lines.append(MooredLine(f"line{k + 1}", anchor - np.array([0, 0, z_cog]), fairlead,
                                   [Segment(segment.length, types[segment.type].weight_in_water(env),
                                            types[segment.type].EA) for segment in line.segments]))
    elements = []
    if relaxation:   # dampers to reach the static state quickly (statics only)
        elements = [DofDamper(body, i, c) for i, c in enumerate([120, 120, 800, 250, 250, 250])]
    system = MultibodySystem([body], components=components, joints=joints, elements=elements,
                             gravity=(0, 0, -gravity), scheme=scheme, max_newton=80)
    qs = MooringSystem(qs_lines, depth=env.depth + z_cog,
                       seabed_friction=case.mooring.seabed_friction)
    return system, body, joints, qs, qs_hydro, z_cog


def _pose(body, z_cog):
    return np.concatenate([body.position - [0, 0, z_cog], body.euler_angles])


def _static(n_elements, force, steps, dt=0.1):
    system, body, joints, qs, qs_hydro, z_cog = build_oc4(n_elements, force, relaxation=True)
    for _ in range(steps):
        system.step(dt)
    tensions = np.array([np.linalg.norm(j.reaction) for j in joints[1::2]])
    return _pose(body, z_cog), tensions, qs, qs_hydro


@validation_case("oc4-moored-static-consistency",
                 "Consistency check (moorfsi against moorfsi): OC4-DeepCwind 1:50 moored by 3 "
                 "ANCF lines in the multibody system, static offset and tensions vs our "
                 "quasi-static system, surge/pitch free-decay periods vs our linear estimate")
def oc4_moored_static(ctx: ValidationContext) -> dict[str, Metric]:
    n_elements = 10 if ctx.quick else 20
    force = 1.0                                           # N, constant along +x
    pose, tensions, qs, qs_hydro = _static(n_elements, force, 250 if ctx.quick else 400)
    qs_pose = qs.equilibrium(qs_hydro, external_force=[force, 0, 0, 0, 0, 0], initial_pose=np.zeros(6))
    qs_tensions = np.array([s.fairlead_tension for s in qs.loads(qs_pose).lines])
    offset_diff = abs(pose[0] / qs_pose[0] - 1)
    tension_diff = float(np.max(np.abs(tensions / qs_tensions - 1)))

    # linear estimate at the unloaded equilibrium: M^-1 (K_mooring + K_hydro), surge-heave-pitch
    rest = qs.equilibrium(qs_hydro, initial_pose=np.zeros(6))
    K = qs.stiffness(rest) + qs_hydro.stiffness
    _, body, _, _, _, _ = build_oc4(n_elements, 0.0)
    M = body.mass_matrix()
    sub = [0, 2, 4]
    eigenvalues, vectors = np.linalg.eig(np.linalg.solve(M[np.ix_(sub, sub)], K[np.ix_(sub, sub)]))
    periods = 2 * np.pi / np.sqrt(eigenvalues.real)
    surge_mode = int(np.argmax(np.abs(vectors[0])))
    pitch_mode = int(np.argmax(np.abs(vectors[2])))
    surge_linear, pitch_linear = periods[surge_mode], periods[pitch_mode]

    results = {}
    static_pose, _, _, _ = _static(n_elements, 0.0, 150 if ctx.quick else 250)
    for name, dof, offset, linear in (("surge", 0, 0.05, surge_linear), ("pitch", 4, 0.02, pitch_linear)):
        # release from the unloaded equilibrium displaced in one DOF (lines re-initialised
        # on their catenaries); backward Euler, 150 steps per linear period; the run
        # without line drag gives the numerical damping of the scheme
        start = static_pose.copy()
        start[dof] += offset
        dt = linear / 150
        n_steps = int(round((2 if ctx.quick else 3) * linear / dt))
        runs = {}
        for drag in (True, False):
            system, body, joints, _, _, z_cog = _released(n_elements, start, drag)
            signal = np.empty(n_steps)
            for k in range(n_steps):
                system.step(dt)
                signal[k] = _pose(body, z_cog)[dof] - static_pose[dof]
            increment = log_increment_per_swing(signal)
            runs[drag] = (signal, -increment / math.sqrt(math.pi ** 2 + increment ** 2))
        time = dt * np.arange(1, n_steps + 1)
        signal, zeta = runs[True]
        results[name] = dict(period=mean_period(time, signal, direction="both"), linear=linear, zeta=zeta,
                             zeta_numerical=runs[False][1], time=time, signal=signal)

    with open(ctx.out_dir / "oc4_moored_static.csv", "w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(["quantity", "ancf_multibody", "quasi_static_or_linear"])
        writer.writerow(["surge_offset_m", pose[0], qs_pose[0]])
        writer.writerow(["heave_offset_m", pose[2], qs_pose[2]])
        writer.writerow(["pitch_rad", pose[4], qs_pose[4]])
        for k in range(3):
            writer.writerow([f"line{k + 1}_fairlead_tension_N", tensions[k], qs_tensions[k]])
        for name in ("surge", "pitch"):
            writer.writerow([f"{name}_period_s", results[name]["period"], results[name]["linear"]])
            writer.writerow([f"{name}_damping_ratio_total", results[name]["zeta"], ""])
            writer.writerow([f"{name}_damping_ratio_without_line_drag", results[name]["zeta_numerical"], ""])
    fig, axes = plt.subplots(2, 1, figsize=(7, 5))
    for ax, name in zip(axes, ("surge", "pitch")):
        ax.plot(results[name]["time"], results[name]["signal"])
        ax.set_ylabel(name + (" (m)" if name == "surge" else " (rad)"))
    axes[1].set_xlabel("t (s)")
    fig.tight_layout()
    fig.savefig(ctx.out_dir / "oc4_free_decay.png", dpi=120)
    plt.close(fig)
    surge_diff = abs(results["surge"]["period"] / surge_linear - 1)
    pitch_diff = abs(results["pitch"]["period"] / pitch_linear - 1)
    ctx.note(f"3 ANCF lines x {n_elements} elements (moorfsi.mooring.cable), frictionless seabed "
             f"contact (k = 3e6 Pa/m), Morison drag and added mass on the lines, joined to the "
             f"6-DOF platform (mass {body.mass} kg, gyration radii from the reference) by "
             f"fairlead joints; linear hydrostatics (V, A_wp, GM of the case file "
             f"validation/cases/oc4_moored_1to50.toml) and a constant {force} N surge force.  Statics: backward Euler "
             f"with relaxation dampers.  ANCF: surge {pose[0]:.6f} m, tensions "
             f"{np.round(tensions, 4).tolist()} N; quasi-static (moorfsi.mooring.system, same "
             f"lines and hydrostatics): surge {qs_pose[0]:.6f} m, tensions "
             f"{np.round(qs_tensions, 4).tolist()} N.  Free decays (backward Euler, linear period / 150 "
             f"per step; the mid-point scheme did not converge with the seabed contact at "
             f"these steps), released "
             f"from the unloaded equilibrium + 0.05 m surge or + 0.02 rad pitch): surge "
             f"{results['surge']['period']:.4f} s vs linear {surge_linear:.4f} s, pitch "
             f"{results['pitch']['period']:.4f} s vs {pitch_linear:.4f} s (linear: eigenvalues "
             f"of M^-1 K in surge-heave-pitch, K = quasi-static mooring stiffness + hydrostatic, "
             f"M = rigid platform, no platform added mass: there is no fluid model here).  "
             f"Damping ratio (log decrement per swing): surge {results['surge']['zeta']:.4f}, "
             f"pitch {results['pitch']['zeta']:.4f}; the same runs without line drag give "
             f"{results['surge']['zeta_numerical']:.4f} and {results['pitch']['zeta_numerical']:.4f} "
             f"(numerical damping of backward Euler on the lines), so the lines' drag adds "
             f"{results['surge']['zeta'] - results['surge']['zeta_numerical']:.4f} (surge) and "
             f"{results['pitch']['zeta'] - results['pitch']['zeta_numerical']:.4f} (pitch).")
    return {
        "offset_rel_diff": Metric(value=offset_diff, reference=float(qs_pose[0]),
                                  source="consistency: moorfsi.mooring.system (quasi-static)", goal="< 0.01",
                                  met=bool(offset_diff < 0.01)),
        "tension_rel_diff_max": Metric(value=tension_diff, reference=qs_tensions.tolist(),
                                       source="consistency: moorfsi.mooring.system (quasi-static)", goal="< 0.01",
                                       met=bool(tension_diff < 0.01)),
        "surge_period_rel_diff": Metric(value=surge_diff, reference=float(surge_linear),
                                        source="consistency: moorfsi linear estimate from its stiffness matrix",
                                        goal="< 0.02", met=bool(surge_diff < 0.02)),
        "pitch_period_rel_diff": Metric(value=pitch_diff, reference=float(pitch_linear),
                                        source="consistency: moorfsi linear estimate from its stiffness matrix",
                                        goal="< 0.02", met=bool(pitch_diff < 0.02)),
        "surge_damping_ratio_line_drag": Metric(
            value=results["surge"]["zeta"] - results["surge"]["zeta_numerical"],
            source="decay with minus without line drag", goal="reported", met=None),
        "pitch_damping_ratio_line_drag": Metric(
            value=results["pitch"]["zeta"] - results["pitch"]["zeta_numerical"],
            source="decay with minus without line drag", goal="reported", met=None),
        "surge_damping_ratio_numerical": Metric(value=results["surge"]["zeta_numerical"],
                                                source="decay without line drag", goal="reported", met=None),
        "pitch_damping_ratio_numerical": Metric(value=results["pitch"]["zeta_numerical"],
                                                source="decay without line drag", goal="reported", met=None),
    }


def _released(n_elements, pose, drag=True):
    """The OC4 model with the platform at ``pose`` (CoG displacement, roll/pitch/yaw) at
    rest and each line on its catenary to the displaced fairlead."""
    from moorfsi import rotations
    system, body, joints, qs, _, z_cog = build_oc4(n_elements, 0.0, drag=drag)
    body.position = np.array([0, 0, z_cog]) + pose[:3]
    body.orientation = rotations.from_euler(*pose[3:])
    for k, component in enumerate(system.components):
        anchor = joints[2 * k].points[1].position()
        fairlead = joints[2 * k + 1].points[1].position()
        q0, _ = catenary_state(component.cable, anchor, fairlead)
        component.positions = q0
        component.velocities = np.zeros_like(q0)
    return system, body, joints, qs, None, z_cog
