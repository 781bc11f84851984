"""OC4-DeepCwind 1:50 moored with three ANCF lines in the multibody system (issue 5, item 4).

Needs ``moorfsi.mooring.cable`` (the ANCF cable, joined through
``moorfsi.bodies.cable_component.CableComponent``) and
``moorfsi.mooring.system`` (quasi-static mooring system); the case is registered only
when both are importable.
"""

from __future__ import annotations

import csv
import json
import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from moorfsi.analysis import log_increment_per_swing, mean_period  # noqa: E402
from moorfsi.bodies import (BodyPoint, DofDamper, GroundPoint, MultibodySystem, PointJoint,  # noqa: E402
                            RigidBody)
from moorfsi.bodies.cable_component import CableComponent  # noqa: E402
from moorfsi.constants import GRAVITY, SEAWATER_DENSITY  # noqa: E402
from moorfsi.linear_hydrostatics import LinearHydrostatics  # noqa: E402
from moorfsi.validation.registry import Metric, ValidationContext, validation_case  # noqa: E402

try:
    from moorfsi.mooring import cable as cable_model
    from moorfsi.mooring.catenary import Segment
    from moorfsi.mooring.seabed import Seabed
    from moorfsi.mooring.system import MooredLine, MooringSystem
    AVAILABLE = True
except ImportError:  # the mooring modules are not merged yet
    AVAILABLE = False

RHO, G = SEAWATER_DENSITY, GRAVITY


def oc4_data(ctx=None):
    path = ValidationContext.reference_path("oc4_deepcwind_1to50.json")
    return json.loads(path.read_text())


def oc4_hydrostatics(data):
    """Model-scale displaced volume (m^3), waterplane area (m^2) and GM (m).

    Volume from the reference (13917 m^3 prototype / 50^3); waterplane = main column +
    three offset columns; GM = z_B + I_wp / V - z_G with z_B and I_wp from the columns
    alone (braces and pontoons neglected: an approximation, used identically by both
    models compared here, so it does not enter the comparison)."""
    geo, s = data["geometry_prototype"], 50.0
    main, upper, base = geo["main_column"], geo["offset_columns_upper"], geo["offset_columns_base"]
    r = upper["centre_radius_m"]
    areas = {"main": math.pi / 4 * main["diameter_m"] ** 2, "upper": math.pi / 4 * upper["diameter_m"] ** 2,
             "base": math.pi / 4 * base["diameter_m"] ** 2}
    parts = [(areas["main"] * main["bottom_below_swl_m"], -main["bottom_below_swl_m"] / 2),
             (3 * areas["upper"] * upper["bottom_below_swl_m"], -upper["bottom_below_swl_m"] / 2),
             (3 * areas["base"] * (base["bottom_below_swl_m"] - base["top_below_swl_m"]),
              -(base["bottom_below_swl_m"] + base["top_below_swl_m"]) / 2)]
    z_b = sum(v * z for v, z in parts) / sum(v for v, _ in parts)
    i_wp = (math.pi / 64 * main["diameter_m"] ** 4
            + 3 * (math.pi / 64 * upper["diameter_m"] ** 4 + areas["upper"] * r ** 2 / 2))
    volume = geo["displaced_volume_m3"]
    z_g = -geo["draft_m"] + data["platform_with_turbine"]["cog_above_keel_m"] * s
    gm = z_b + i_wp / volume - z_g
    waterplane = areas["main"] + 3 * areas["upper"]
    return volume / s ** 3, waterplane / s ** 2, gm / s


def build_oc4(n_elements, horizontal_force=0.0, relaxation=False, scheme="backward-euler", drag=True):
    """The moored OC4 model: RigidBody + 3 ANCF CableComponents + fairlead/anchor joints,
    and the quasi-static MooringSystem of the same lines (frame origin at the CoG)."""
    data = oc4_data()
    m = data["mooring"]
    depth = data["water_depth_m"]
    platform = data["platform_with_turbine"]
    z_cog = -data["draft_m"] + platform["cog_above_keel_m"]
    mass = platform["mass_kg"]
    inertia = mass * np.array([platform["roll_gyration_m"], platform["pitch_gyration_m"],
                               platform["yaw_gyration_m"]]) ** 2
    volume, waterplane, gm = oc4_hydrostatics(data)
    K = LinearHydrostatics.from_metacentric_heights(volume, waterplane, gm, gm, mass,
                                                    density=RHO, gravity=G).stiffness
    diameter = m["equivalent_diameter_mm"] / 1e3
    weight = (m["linear_density_kg_per_m"] - RHO * math.pi * diameter ** 2 / 4) * G
    line_type = cable_model.LineType(diameter=diameter, mass_per_length=m["linear_density_kg_per_m"],
                                     EA=m["EA_N"], cd_normal=m["Cd_normal"] if drag else 0.0,
                                     cd_tangential=m["Cd_tangential"] if drag else 0.0,
                                     ca_normal=m["Ca_normal"], ca_tangential=m["Ca_tangential"])
    body = RigidBody("oc4", mass, inertia, position=(0, 0, z_cog),
                     forces=[LinearHydrostatics(K, (0, 0, z_cog), displaced_volume=volume, density=RHO, gravity=G),
                             lambda b, t: [horizontal_force, 0, 0, 0, 0, 0]])
    # line 1 upstream (-x), lines 2 and 3 at 60 deg from it
    angles = np.deg2rad([180.0, 60.0, 300.0])
    components, joints, qs_lines = [], [], []
    for k, angle in enumerate(angles):
        u = np.array([np.cos(angle), np.sin(angle), 0.0])
        fairlead = m["fairlead_radius_m"] * u + np.array([0, 0, -m["fairlead_depth_m"] - z_cog])  # body axes
        anchor = m["anchor_radius_m"] * u + np.array([0, 0, -depth])
        cable = cable_model.Cable([cable_model.CableSegment(line_type, m["length_m"], n_elements)],
                                  seabed=Seabed(depth=depth, stiffness=m["seabed"]["normal_stiffness_Pa_per_m"]),
                                  fluid_density=RHO, gravity=G, mass_damping=2.0 if relaxation else 0.0)
        q0, _ = cable_model.catenary_state(cable, anchor, fairlead + np.array([0, 0, z_cog]))
        component = CableComponent(f"line{k + 1}", cable, q0, sparse=True)
        components.append(component)
        joints.append(PointJoint(component.point(0), GroundPoint(anchor)))
        joints.append(PointJoint(component.point(-1), BodyPoint(body, fairlead)))
        qs_lines.append(MooredLine(f"line{k + 1}", anchor - np.array([0, 0, z_cog]), fairlead,
                                   [Segment(m["length_m"], weight, m["EA_N"])]))
    elements = []
    if relaxation:   # dampers to reach the static state quickly (statics only)
        elements = [DofDamper(body, i, c) for i, c in enumerate([120, 120, 800, 250, 250, 250])]
    system = MultibodySystem([body], components=components, joints=joints, elements=elements,
                             gravity=(0, 0, -G), scheme=scheme, max_newton=80)
    qs = MooringSystem(qs_lines, depth=depth + z_cog)
    return system, body, joints, qs, qs_hydro, z_cog


def _pose(body, z_cog):
    return np.concatenate([body.position - [0, 0, z_cog], body.euler_angles])


def _static(n_elements, force, steps, dt=0.1):
    system, body, joints, qs, qs_hydro, z_cog = build_oc4(n_elements, force, relaxation=True)
    for _ in range(steps):
        system.step(dt)
    tensions = np.array([np.linalg.norm(j.reaction) for j in joints[1::2]])
    return _pose(body, z_cog), tensions, qs, qs_hydro


if AVAILABLE:
    @validation_case("oc4-moored-static",
                     "OC4-DeepCwind 1:50 moored by 3 ANCF lines in the multibody system: static "
                     "offset and tensions vs the quasi-static system; surge/pitch free-decay "
                     "periods vs the linear estimate")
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
                 f"fairlead joints; linear hydrostatics (V, A_wp, GM from the column geometry, see "
                 f"oc4_hydrostatics) and a constant {force} N surge force.  Statics: backward Euler "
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
                                      source="moorfsi.mooring.system (quasi-static)", goal="< 0.01",
                                      met=bool(offset_diff < 0.01)),
            "tension_rel_diff_max": Metric(value=tension_diff, reference=qs_tensions.tolist(),
                                           source="moorfsi.mooring.system (quasi-static)", goal="< 0.01",
                                           met=bool(tension_diff < 0.01)),
            "surge_period_rel_diff": Metric(value=surge_diff, reference=float(surge_linear),
                                            source="linear estimate from the stiffness matrix",
                                            goal="< 0.02", met=bool(surge_diff < 0.02)),
            "pitch_period_rel_diff": Metric(value=pitch_diff, reference=float(pitch_linear),
                                            source="linear estimate from the stiffness matrix",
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
        q0, _ = cable_model.catenary_state(component.cable, anchor, fairlead)
        component.positions = q0
        component.velocities = np.zeros_like(q0)
    return system, body, joints, qs, None, z_cog
