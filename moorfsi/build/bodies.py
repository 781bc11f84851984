"""The free moored body of a case: a rigid body with its linear hydrostatics, released from
the quasi-static equilibrium plus ``body.initial_offset``, and its ANCF lines, joined into
one implicit :class:`~moorfsi.bodies.MultibodySystem` (fairleads and anchors as spherical
joints)."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from moorfsi.bodies import BodyPoint, DofDamper, GroundPoint, MultibodySystem, PointJoint, RigidBody
from moorfsi.bodies import rotations
from moorfsi.bodies.hydrostatics import LinearHydrostatics
from moorfsi.build.mooring import build_cable, system_from_case
from moorfsi.bodies.cable_component import CableComponent
from moorfsi.mooring.cable import catenary_state
from moorfsi.mooring.system import rotation_matrix


@dataclass
class MultibodyModel:
    """A multibody system built from a case, with what its outputs need.

    ``reference_offsets``: per body, its reference point relative to the CoG in body axes
    (m), so :meth:`reference_pose` reports the pose of the case's reference point;
    ``line_joints``: (line name, the joint whose reaction is the fairlead tension)."""

    system: MultibodySystem
    bodies: dict[str, RigidBody]
    reference_offsets: dict[str, np.ndarray]
    line_joints: list[tuple[str, PointJoint]] = field(default_factory=list)

    def reference_pose(self, name: str) -> np.ndarray:
        """surge, sway, heave (m), roll, pitch, yaw (rad) of body ``name``'s reference point."""
        body = self.bodies[name]
        R = rotations.to_matrix(body.orientation)
        return np.concatenate([body.position + R @ self.reference_offsets[name], body.euler_angles])

    def fairlead_tensions(self) -> np.ndarray:
        """Magnitude (N) of each line's fairlead joint reaction, in ``line_joints`` order."""
        return np.array([np.linalg.norm(joint.reaction) for _, joint in self.line_joints])


def build_moored_body(case) -> MultibodyModel:
    """The single ``[body]`` of a case with ``[dynamics]`` and ``body.inertia``."""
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
    components, joints, line_joints = [], [], []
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
        line_joints.append((line.name, fairlead))
    elements = []
    if spec.damping is not None:
        elements = [DofDamper(body, i, c) for i, c in enumerate(spec.damping) if c > 0]
    system = MultibodySystem([body], components=components, joints=joints, elements=elements,
                             gravity=(0, 0, -env.gravity))
    return MultibodyModel(system, {"body": body}, {"body": -cog_body}, line_joints)
