"""The free moored bodies of a case joined into one implicit
:class:`~moorfsi.bodies.MultibodySystem` (fairleads and anchors as spherical joints).

- :func:`build_moored_body`: the single ``[body]`` with its linear hydrostatics, released
  from the quasi-static equilibrium plus ``body.initial_offset``, and its ANCF lines;
- :func:`build_multibody`: the ``[[bodies]]`` list with ``[[joints]]``, ``[[springs]]``,
  ``[[dampers]]`` and ANCF lines from anchors or other bodies, released from the given
  poses plus each ``initial_offset`` with the lines on their catenaries (no equilibrium
  solve)."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from moorfsi.bodies import (BodyPoint, DofDamper, GroundPoint, HingeJoint, LinearSpring,
                            MultibodySystem, PointJoint, RigidBody)
from moorfsi import rotations
from moorfsi.bodies.cable_component import CableComponent
from moorfsi.bodies.hydrostatics import MeshHydrostatics
from moorfsi.build.mooring import build_cable, system_from_case
from moorfsi.linear_hydrostatics import LinearHydrostatics
from moorfsi.mooring.cable import catenary_state
from moorfsi.rotations import rotation_matrix


@dataclass
class MultibodyModel:
    """A multibody system built from a case, with what its outputs need.

    ``reference_offsets``: per body, its reference point relative to the CoG in body axes
    (m), so :meth:`reference_pose` reports the pose of the case's reference point;
    ``line_joints``: (line name, the joint whose reaction is the fairlead tension);
    ``joints``: the ``[[joints]]`` of the case by name (``joint.name`` or ``"joint K"``)."""

    system: MultibodySystem
    bodies: dict[str, RigidBody]
    reference_offsets: dict[str, np.ndarray]
    line_joints: list[tuple[str, PointJoint]] = field(default_factory=list)
    joints: dict[str, object] = field(default_factory=dict)
    #: the potential-flow loads (``moorfsi.hydro.PotentialFlowLoads``) of the body, when
    #: ``hydrodynamics = "potential"``: record() after each step, snapshot() / restore()
    hydro: object = None
    coefficients: object = None

    def reference_pose(self, name: str) -> np.ndarray:
        """surge, sway, heave (m), roll, pitch, yaw (rad) of body ``name``'s reference point."""
        body = self.bodies[name]
        R = rotations.to_matrix(body.orientation)
        return np.concatenate([body.position + R @ self.reference_offsets[name], body.euler_angles])

    def joint_gap(self, name: str) -> float:
        """Distance (m) between the two points joint ``name`` holds together."""
        return joint_gap(self.joints[name])

    def hinge_misalignment(self, name: str) -> float:
        """Relative rotation (rad) of hinge ``name``'s bodies about axes normal to its axis."""
        return hinge_misalignment(self.joints[name])

    def fairlead_tensions(self) -> np.ndarray:
        """Magnitude (N) of each line's fairlead joint reaction, in ``line_joints`` order."""
        return np.array([np.linalg.norm(joint.reaction) for _, joint in self.line_joints])



def line_end_joints(line, component, anchor_point, fairlead_point):
    """The anchor and fairlead joints of one mooring line (``LineSpec``) whose cable is
    ``component`` (node 0 at the anchor, node -1 at the fairlead); the end named by the
    line's ``failure_end`` carries its ``breaking_load`` (N) and ``failure_time`` (s).
    A line whose starting tension at that end already exceeds its breaking load is refused."""
    if line.breaking_load is not None:
        start = float(component.tension()[0 if line.failure_end == "anchor" else -1])
        if start > line.breaking_load:
            raise ValueError(f"[[mooring.lines]] {line.name!r}: its {line.failure_end} tension at the "
                             f"start, {start:.4g} N, is above its breaking_load {line.breaking_load:.4g} N, "
                             "so it would break at the first step; raise breaking_load, or let it go "
                             "at a time with failure_time")
    failure = dict(breaking_load=line.breaking_load, release_time=line.failure_time)
    ends = {"anchor": (component.point(0), anchor_point), "fairlead": (component.point(-1), fairlead_point)}
    return tuple(PointJoint(*ends[end], name=f"line {line.name} {end}",
                            **(failure if end == line.failure_end else {}))
                 for end in ("anchor", "fairlead"))


def build_moored_body(case, base_dir=None, log=None) -> MultibodyModel:
    """The single ``[body]`` of a case with ``[dynamics]`` and ``body.inertia``; with
    ``hydrodynamics = "potential"`` also its radiation-diffraction loads (A_inf in the mass
    matrix, radiation memory, wave excitation, drag; ``moorfsi.build.hydro``), with
    ``base_dir`` the folder relative paths of ``[potential]`` are read from."""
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
    hydro = coefficients = added_mass = None
    wave = _case_wave(case, base_dir)
    if case.hydrodynamics == "potential":
        from moorfsi.build.hydro import build_coefficients, build_potential_loads

        coefficients = build_coefficients(case, base_dir, log)
        if case.potential.restoring == "mesh":
            forces[0] = LinearHydrostatics(coefficients.stiffness, rest_cog,
                                           displaced_volume=coefficients.volume,
                                           density=env.water_density, gravity=env.gravity)
        # the RAOs of the mean drift: the hydrostatics in use and the lines' linearised
        # stiffness at the equilibrium, about the CoG
        lines = lines_stiffness_about_cog(case, quasi_static, equilibrium)
        hydro = build_potential_loads(case, coefficients, wave,
                                      stiffness=forces[0].stiffness + lines)
        forces.append(hydro)
        added_mass = hydro.added_mass_infinite
    body = RigidBody("body", spec.mass, spec.inertia, position=start[:3] + R @ cog_body,
                     orientation=rotations.from_euler(*start[3:]), free_dofs=spec.free_dofs,
                     forces=forces, added_mass=added_mass, added_mass_frame="global")
    components, joints, line_joints = [], [], []
    for line in case.mooring.lines:
        cable = build_cable(case, line, wave)
        anchor = np.array(line.anchor, dtype=float)
        fairlead_rel_cog = np.array(line.fairlead, dtype=float) - cog_body
        q0, _ = catenary_state(cable, anchor, body.position + R @ fairlead_rel_cog)
        component = CableComponent(f"line {line.name}", cable, q0, sparse=True)
        components.append(component)
        anchor_joint, fairlead = line_end_joints(line, component, GroundPoint(anchor),
                                                 BodyPoint(body, fairlead_rel_cog))
        joints += [anchor_joint, fairlead]
        line_joints.append((line.name, fairlead))
    elements = []
    if spec.damping is not None:
        elements = [DofDamper(body, i, c) for i, c in enumerate(spec.damping) if c > 0]
    system = MultibodySystem([body], components=components, joints=joints, elements=elements,
                             gravity=(0, 0, -env.gravity))
    return MultibodyModel(system, {"body": body}, {"body": -cog_body}, line_joints,
                          hydro=hydro, coefficients=coefficients)


def lines_stiffness_about_cog(case, quasi_static, equilibrium) -> np.ndarray:
    """The 6x6 stiffness (N/m, N/rad, N m/rad) of the case's lines linearised at the
    quasi-static ``equilibrium`` pose of ``[body]``, about its CoG in global axes (zero
    without lines)."""
    if not case.mooring.lines:
        return np.zeros((6, 6))
    from moorfsi.build.hydro import stiffness_about_cog

    cog_body = np.array(case.body.centre_of_gravity, dtype=float)
    return stiffness_about_cog(quasi_static.stiffness(equilibrium),
                               -rotation_matrix(*equilibrium[3:]) @ cog_body)


def frequency_domain_model(case, base_dir=None, log=None) -> dict:
    """The linear model of a potential-flow ``[body]`` about its quasi-static equilibrium,
    the one the time-domain run uses: ``coefficients`` (A, B, excitation of the BEM, cached),
    ``mass`` (6x6 about the CoG, global axes), ``stiffness`` (the hydrostatics in use,
    ``[potential] restoring``, plus the lines linearised at the equilibrium), ``damping``
    (the body's linear DOF dampers, diagonal), ``free_dofs`` (indices), ``heading`` (rad),
    ``equilibrium`` (the pose, m and rad)."""
    from moorfsi.build.hydro import body_mass_matrix, build_coefficients, headings
    from moorfsi.rotations import DOF_NAMES

    if case.hydrodynamics != "potential" or case.body is None or case.bodies:
        raise ValueError("a frequency-domain model needs hydrodynamics = \"potential\" and a single "
                         "[body] ([[bodies]] are not supported yet)")
    spec = case.body
    quasi_static, hydrostatics = system_from_case(case)
    equilibrium = quasi_static.equilibrium(hydrostatics, external_force=spec.external_force,
                                           initial_pose=spec.pose)
    coefficients = build_coefficients(case, base_dir, log)
    restoring = coefficients.stiffness if case.potential.restoring == "mesh" else hydrostatics.stiffness
    damping = np.diag(np.array(spec.damping, dtype=float)) if spec.damping is not None else np.zeros((6, 6))
    return {"coefficients": coefficients, "mass": body_mass_matrix(case),
            "stiffness": restoring + lines_stiffness_about_cog(case, quasi_static, equilibrium),
            "damping": damping, "free_dofs": [DOF_NAMES.index(d) for d in spec.free_dofs],
            "heading": headings(case)[0], "equilibrium": equilibrium}


def _case_wave(case, base_dir=None):
    """The wave of the case's ``[waves]`` (with its ramp), or None without one."""
    if case.waves is None:
        return None
    from moorfsi.build.waves import build_wave

    env = case.environment
    return build_wave(case.waves, env.depth, env.gravity, base_dir)


def linear_stiffness(spec, mass: float, environment) -> np.ndarray:
    """The 6x6 hydrostatic stiffness of a linear ``hydrostatics`` table (the ``[body]`` rule:
    the given matrix, or heave rho g A and roll/pitch rho g V GM)."""
    if spec.stiffness is not None:
        return np.array(spec.stiffness, dtype=float).reshape(6, 6)
    return LinearHydrostatics.from_metacentric_heights(
        spec.displaced_volume, spec.waterplane_area, spec.metacentric_height_roll,
        spec.metacentric_height_pitch, mass, environment.water_density,
        environment.gravity).stiffness


def _hydrostatics(spec, environment):
    """The buoyancy callback of one ``[[bodies]]`` entry (None without hydrostatics)."""
    hs = spec.hydrostatics
    if hs is None:
        return None
    rho, g = environment.water_density, environment.gravity
    if hs.box is not None:
        box = hs.box
        return MeshHydrostatics.box(box.length, box.width, box.height, box.centre,
                                    density=rho, gravity=g)
    return LinearHydrostatics(linear_stiffness(hs, spec.mass, environment), spec.cog,
                              displaced_volume=hs.displaced_volume,
                              equilibrium_orientation=rotations.from_euler(*spec.orientation),
                              density=rho, gravity=g)


def _point(bodies, name, point):
    """A body point (``name`` given) or a ground point at ``point`` (global, given poses)."""
    if name is None:
        return GroundPoint(np.array(point, dtype=float))
    return BodyPoint.at_global(bodies[name], np.array(point, dtype=float))


def _release(body: RigidBody, spec) -> None:
    """Move ``body`` from its given pose by ``spec.initial_offset``: the roll, pitch, yaw
    offsets are added to the Euler angles with the pivot (default the CoG) kept in place,
    then the body is translated; the initial velocities are kept (global axes)."""
    offset = np.array(spec.initial_offset, dtype=float)
    if not np.any(offset):
        return
    omega = body.angular_velocity
    R0 = body.rotation()
    pivot = body.position if spec.pivot is None else np.array(spec.pivot, dtype=float)
    body.orientation = rotations.from_euler(*(np.array(spec.orientation) + offset[3:]))
    R = body.rotation()
    body.position = pivot + R @ R0.T @ (body.position - pivot) + offset[:3]
    body.angular_velocity_body = R.T @ omega


def joint_gap(joint) -> float:
    """Distance (m) between the two points a joint holds together (0 while it holds)."""
    point_joint = joint.point_joint if isinstance(joint, HingeJoint) else joint
    a, b = point_joint.points
    return float(np.linalg.norm(a.position(0.0) - b.position(0.0)))


def hinge_misalignment(joint: HingeJoint) -> float:
    """The relative rotation (rad) of a hinge's bodies since set-up about the axes normal to
    the hinge axis (:meth:`HingeJoint.misalignment`): 0 while the hinge holds."""
    return float(np.linalg.norm(joint.misalignment()))


def build_multibody(case, base_dir=None, log=None) -> MultibodyModel:
    """The ``[[bodies]]`` of a case with ``[dynamics]``: rigid bodies (hydrostatics, dampers,
    constant forces), joints, springs and the ANCF lines, released from the given poses plus
    each ``initial_offset`` with every line on its catenary between its ends; with
    ``hydrodynamics = "potential"`` the bodies that have ``[[potential.shapes]]`` share one
    radiation-diffraction solution (``moorfsi.build.hydro.build_shared_potential_loads``):
    their infinite-frequency added mass with its mutual blocks, one radiation memory, the
    excitation with each one's diffraction onto the others."""
    env = case.environment
    bodies, forces_of = {}, {}
    elements = []
    potential = coefficients = None
    if case.hydrodynamics == "potential":
        from moorfsi.build.hydro import build_shared_potential_loads

        coefficients, potential = build_shared_potential_loads(case, base_dir, log)
    for spec in case.bodies:
        forces = []
        hydro = _hydrostatics(spec, env)
        if hydro is not None:
            forces.append(hydro)
        external = np.array(spec.external_force, dtype=float)
        if np.any(external):
            forces.append(lambda body, t, external=external: external)
        added_mass = None
        if potential is not None and spec.name in potential.body_names:
            forces.append(potential.force_on(spec.name))
            k = potential.body_names.index(spec.name)
            added_mass = potential.added_mass_infinite[6 * k:6 * k + 6, 6 * k:6 * k + 6]
        bodies[spec.name] = RigidBody(
            spec.name, spec.mass, spec.inertia, position=spec.cog,
            orientation=rotations.from_euler(*spec.orientation), velocity=spec.velocity,
            angular_velocity=spec.angular_velocity, free_dofs=spec.free_dofs, pivot=spec.pivot,
            forces=forces, added_mass=added_mass, added_mass_frame="global")
        forces_of[spec.name] = forces
        if spec.damping is not None:
            elements += [DofDamper(bodies[spec.name], i, c) for i, c in enumerate(spec.damping) if c > 0]
    # joints, springs and line ends are fixed to the bodies at the given poses
    joints, joint_specs = {}, []
    for k, spec in enumerate(case.joints):
        name = spec.name or f"joint {k}"
        a = bodies[spec.body_a]
        b = None if spec.body_b is None else bodies[spec.body_b]
        if spec.type == "hinge":
            joint = HingeJoint(a, spec.point, spec.axis, body_b=b)
        else:
            joint = PointJoint(_point(bodies, spec.body_a, spec.point),
                               _point(bodies, spec.body_b, spec.point))
        joints[name] = joint
        joint_specs.append(spec)
    for spec in case.springs:
        elements.append(LinearSpring(_point(bodies, spec.body_a, spec.point_a),
                                     _point(bodies, spec.body_b, spec.point_b), spec.stiffness,
                                     damping=spec.damping, rest_length=spec.rest_length))
    for spec in case.dampers:
        body = bodies[spec.body]
        if spec.coefficient is not None:
            elements.append(DofDamper(body, spec.dof, spec.coefficient))
        else:
            elements.append(DofDamper.from_critical_fraction(body, spec.dof, spec.critical_fraction,
                                                             spec.stiffness))
    lines = case.mooring.lines if case.mooring is not None else []
    ends = []
    for line in lines:
        fairlead_body, anchor_body = case.line_bodies(line)
        ends.append((_point(bodies, anchor_body, line.anchor),
                     _point(bodies, fairlead_body, line.fairlead)))
    for spec in case.bodies:
        _release(bodies[spec.name], spec)
    for (name, joint), spec in zip(joints.items(), joint_specs):
        gap = joint_gap(joint)
        if gap > 1e-9:
            raise ValueError(
                f"joints: {name!r}: its points on {spec.body_a!r} and "
                f"{spec.body_b or 'the ground'!r} are {gap:.3g} m apart after the bodies' "
                "initial_offset; offset joined bodies together (rotate each about the joint "
                "point: pivot = the joint point)")
        if isinstance(joint, HingeJoint) and hinge_misalignment(joint) > 1e-9:
            raise ValueError(
                f"joints: {name!r}: after the initial_offset its bodies are turned "
                f"{hinge_misalignment(joint):.3g} rad relative to each other "
                "about an axis normal to the hinge axis; offset them about the hinge axis only")
    components, line_joints, line_constraints = [], [], []
    wave = _case_wave(case, base_dir) if lines else None
    for line, (anchor, fairlead) in zip(lines, ends):
        cable = build_cable(case, line, wave)
        q0, _ = catenary_state(cable, anchor.position(0.0), fairlead.position(0.0))
        component = CableComponent(f"line {line.name}", cable, q0, sparse=True)
        components.append(component)
        anchor_joint, fairlead_joint = line_end_joints(line, component, anchor, fairlead)
        line_constraints += [anchor_joint, fairlead_joint]
        line_joints.append((line.name, fairlead_joint))
    system = MultibodySystem(list(bodies.values()), components=components,
                             joints=list(joints.values()) + line_constraints, elements=elements,
                             gravity=(0, 0, -env.gravity))
    if potential is not None:
        system.set_mutual_added_mass(potential.body_names, potential.added_mass_infinite)
        potential.bind(bodies)
    return MultibodyModel(system, bodies, {name: np.zeros(3) for name in bodies}, line_joints,
                          joints, hydro=potential, coefficients=coefficients)
