"""The improved serial staggered scheme (ISS; thesis IV.2.2 Algorithm 5, Farhat & Lesoinne):
the fluid lives at the half steps, the bodies at the whole ones.

One step t(n) -> t(n+1) of the bodies, the physics in order:

1. predictor: each body's pose at the fluid's next time t(n) + dt/2 (IV.9),
   s_P = s(n) + (alpha_0 sdot(n) + alpha_1 (sdot(n) - sdot(n-1))) dt/2, the rotation by the
   same rule on the angular velocity;
2. mesh: the ALE mesh to the predicted poses; the walls move with the velocity of that
   motion (pose change over the fluid step), which is also the mesh velocity on them;
3. fluid: the two-phase step from the last fluid time to t(n) + dt/2;
4. added mass (every ``added_mass_every`` steps) and the fluid loads f(n + 1/2), about the
   predicted centres of gravity;
5. bodies: the multibody step t(n) -> t(n+1) under f(n + 1/2) (the midpoint load), with
   the same stabilisation as CSS.

The thesis rejected ISS because the half-step offset needs dt known in advance; here the
fluid simply steps from its last time to t(n) + dt/2, which is dt_{n-1}/2 + dt_n/2, so
the CFL-chosen steps work (the first fluid step is dt/2).  The thesis's other finding,
that the predictor makes ISS less stable than CSS when the added mass is large, is
measured in docs/fsi.md ("ISS").
"""

from __future__ import annotations

import math

import numpy as np
import ngsolve

from moorfsi import rotations
from moorfsi.coupling.css import PLANE, CoupledState, FluidStructureCoupling, wall_pose
from moorfsi.fluid.ale import WallPose

#: (alpha_0, alpha_1) of the predictor IV.9: second order (Farhat & Lesoinne's choice)
DEFAULT_PREDICTOR = (1.0, 0.5)


def _planar_angle(rotation: np.ndarray) -> float:
    """The pitch angle (rad) of a 2x2 x-z rotation [[c, s], [-s, c]] (WallPose.planar)."""
    return math.atan2(rotation[0, 1], rotation[0, 0])


def _rotation_vector(rotation: np.ndarray) -> np.ndarray:
    """The rotation vector (rad) of a 3x3 rotation matrix."""
    from scipy.spatial.transform import Rotation

    return Rotation.from_matrix(rotation).as_rotvec()


class ImprovedSerialStaggeredCoupling(FluidStructureCoupling):
    """:class:`FluidStructureCoupling` stepped by ISS: the same parts, the fluid half a step
    behind the bodies between steps.  ``predictor``: (alpha_0, alpha_1) of IV.9.  ``time`` is the
    bodies' time t(n); the fluid is at t(n) - dt/2 between steps (at 0 before the first)."""

    scheme = "iss"

    def __init__(self, *args, predictor=DEFAULT_PREDICTOR, **kwargs):
        super().__init__(*args, **kwargs)
        alpha_0, alpha_1 = (float(a) for a in predictor)
        if not (math.isfinite(alpha_0) and math.isfinite(alpha_1)):
            raise ValueError(f"ISS predictor (alpha_0, alpha_1) must be finite, got {predictor!r}")
        self.predictor = (alpha_0, alpha_1)
        #: each body's (velocity, angular velocity), global frame, at t(n-1) (None: t(0))
        self._previous_velocities: dict[str, tuple[np.ndarray, np.ndarray]] = {}
        #: each wall's pose at the fluid's present time (the body's pose at t = 0 to start)
        self._fluid_poses = {name: wall_pose(self.multibody.body(name), self.dim) for name in self.walls}

    @property
    def time(self) -> float:
        return float(self.multibody.time)

    def _predicted_pose(self, body, half_step: float) -> WallPose:
        """s_P(n + 1/2) of IV.9 for one body (fluid coordinates)."""
        alpha_0, alpha_1 = self.predictor
        velocity = body.velocity.copy()
        angular = body.rotation() @ body.angular_velocity_body
        old_velocity, old_angular = self._previous_velocities.get(body.name, (velocity, angular))
        predicted_velocity = alpha_0 * velocity + alpha_1 * (velocity - old_velocity)
        predicted_angular = alpha_0 * angular + alpha_1 * (angular - old_angular)
        rotation = rotations.to_matrix(rotations.from_rotation_vector(predicted_angular * half_step)) @ body.rotation()
        position = body.position + predicted_velocity * half_step
        if self.dim == 2:
            return WallPose(rotation[np.ix_(PLANE, PLANE)], position[list(PLANE)])
        return WallPose(rotation, position)

    def _wall_velocity(self, old: WallPose, new: WallPose, fluid_dt: float) -> ngsolve.CoefficientFunction:
        """The rigid velocity field (m/s) that takes the wall from ``old`` to ``new`` in
        ``fluid_dt``: the CoG's displacement over the step plus the rotation increment's
        angular velocity about the new CoG."""
        velocity = (new.reference_point - old.reference_point) / fluid_dt
        if self.dim == 2:
            omega = (_planar_angle(new.rotation) - _planar_angle(old.rotation)) / fluid_dt
            cx, cz = new.reference_point
            return ngsolve.CF((velocity[0] + omega * (ngsolve.y - cz), velocity[1] - omega * (ngsolve.x - cx)))
        omega = _rotation_vector(new.rotation @ old.rotation.T) / fluid_dt
        d = [ngsolve.x - new.reference_point[0], ngsolve.y - new.reference_point[1],
             ngsolve.z - new.reference_point[2]]
        return ngsolve.CF((velocity[0] + omega[1] * d[2] - omega[2] * d[1],
                           velocity[1] + omega[2] * d[0] - omega[0] * d[2],
                           velocity[2] + omega[0] * d[1] - omega[1] * d[0]))

    def step(self, dt: float) -> CoupledState:
        bodies = {name: self.multibody.body(name) for name in self.walls}
        fluid_dt = self.time + dt / 2 - self.fluid.time
        # 1. predictor: the poses at the fluid's next time t(n) + dt/2
        poses = {name: self._predicted_pose(bodies[name], dt / 2) for name in self.walls}
        # 2. mesh to the predicted poses; the walls with the velocity of that motion
        quality = None
        if self.mesh_motion is not None:
            self.mesh_motion.move({wall: poses[name] for name, wall in self.walls.items()}, fluid_dt)
            self.fluid.mesh_moved(self.mesh_motion.vertex_coordinates())
            quality = self.mesh_motion.quality()
        for name, wall in self.walls.items():
            self.fluid.wall_velocities[wall] = self._wall_velocity(self._fluid_poses[name], poses[name], fluid_dt)
        # 3. fluid to t(n) + dt/2
        fluid_info = self.fluid.step(fluid_dt)
        self._fluid_stepped()
        # 4. added mass and loads f(n + 1/2) about the predicted centres of gravity
        points = {name: poses[name].reference_point for name in self.walls}
        diagonal = self._stabilisation(bodies, points)
        loads = self._loads(points)
        # 5. bodies t(n) -> t(n+1) under the midpoint load
        self._previous_velocities = {name: (body.velocity.copy(), body.rotation() @ body.angular_velocity_body)
                                     for name, body in bodies.items()}
        body_state = self.multibody.step(dt, external_forces=loads)
        self._fluid_poses = poses
        self.step_count += 1
        return CoupledState(time=self.time, dt=dt, fluid=fluid_info, loads=loads,
                            added_mass_diagonal=diagonal, mesh_quality=quality, bodies=body_state)

    def snapshot(self) -> dict:
        state = super().snapshot()
        state["iss"] = {
            "previous_velocities": {name: np.concatenate(pair) for name, pair in self._previous_velocities.items()},
            "fluid_rotations": {name: pose.rotation.copy() for name, pose in self._fluid_poses.items()},
            "fluid_points": {name: pose.reference_point.copy() for name, pose in self._fluid_poses.items()},
        }
        return state

    def restore(self, state: dict) -> None:
        super().restore(state)
        iss = state["iss"]
        self._previous_velocities = {name: (np.asarray(values)[:3].copy(), np.asarray(values)[3:].copy())
                                     for name, values in iss["previous_velocities"].items()}
        self._fluid_poses = {name: WallPose(np.asarray(iss["fluid_rotations"][name]),
                                            np.asarray(iss["fluid_points"][name])) for name in self.walls}
