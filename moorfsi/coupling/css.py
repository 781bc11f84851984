"""The coupled fluid-body time step: the conventional serial staggered scheme (CSS; thesis
IV.2.2 Algorithm 4, METHODS 11-14) with the non-iterative added-mass stabilisation.

One step t(n) -> t(n+1), the physics in order:

1. mesh: the ALE mesh is moved to the bodies' poses s(n) (elastostatics); its velocity w
   enters the fluid's convection as u - w;
2. fluid: the two-phase step, each body wall a no-slip wall moving with the body's rigid
   velocity at t(n);
3. added mass: every ``added_mass_every`` steps, the pressure-differential PDE with the new
   density rho(n+1) gives A about each body's centre of gravity (global frame);
4. fluid loads: pressure and viscous force and moment f(n+1) on each wall (IV.4-5);
5. bodies: the multibody step with f(n+1) as the external load and the stabilisation
   (M + C_am A) a(n+1) = f(n+1) + C_am A a(n) + f_e (IV.17).

2D fluid meshes are the vertical x-z plane: a body's pose (x, z, pitch) and its loads
(F_x, F_z, M_y) map to the 3D body at y = 0, all per metre of span.  The fluid package
gets plain arrays and CoefficientFunctions; only this module knows both sides.

Beyond the thesis: several bodies take the PDE's coupled 6N x 6N added mass whole
(``added_mass_coupling = "coupled"``, the default; ``MultibodySystem.
set_coupled_added_mass_estimate``), so the mutual reactions are stabilised as well as each
body's own; ``"per-body"`` keeps each body's 6x6 block only (stable for two bodies, not
always for three: ``moorfsi.bodies.stabilisation.lagged_radius``).  ISS: moorfsi.coupling.iss.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Mapping, Sequence

import numpy as np
import ngsolve

from moorfsi.bodies.multibody import MultibodySystem
from moorfsi.bodies.rigid_body import RigidBody
from moorfsi.fluid.addedmass import AddedMassSolver
from moorfsi.fluid.ale import MeshMotion, WallPose
from moorfsi.fluid.forces import wall_load
from moorfsi.fluid.twophase import TwoPhaseSolver

#: how several bodies' added mass enters the stabilisation: the whole 6N x 6N matrix, or
#: each body's own 6x6 block
ADDED_MASS_COUPLINGS = ("coupled", "per-body")
#: the fluid-plane coordinates of a 3D vector in 2D: x and z
PLANE = (0, 2)


def fluid_point(body: RigidBody, dim: int) -> np.ndarray:
    """The body's centre of gravity in the fluid's coordinates (m)."""
    return body.position[list(PLANE)] if dim == 2 else body.position.copy()


def wall_pose(body: RigidBody, dim: int) -> WallPose:
    """The body's pose as the mesh motion reads it (rotation and CoG position)."""
    rotation = body.rotation()
    if dim == 2:
        return WallPose(rotation[np.ix_(PLANE, PLANE)], body.position[list(PLANE)])
    return WallPose(rotation, body.position.copy())


def rigid_velocity_field(body: RigidBody, dim: int) -> ngsolve.CoefficientFunction:
    """v + omega x (x - c): the velocity of the body's material points (m/s), as a vector
    CoefficientFunction of the fluid's coordinates."""
    omega = body.rotation() @ body.angular_velocity_body
    if dim == 2:
        vx, vz = body.velocity[0], body.velocity[2]
        cx, cz = body.position[0], body.position[2]
        # omega = omega_y e_y: omega x d = (omega_y d_z, -omega_y d_x)
        return ngsolve.CF((vx + omega[1] * (ngsolve.y - cz), vz - omega[1] * (ngsolve.x - cx)))
    d = (ngsolve.x - body.position[0], ngsolve.y - body.position[1], ngsolve.z - body.position[2])
    v = body.velocity
    return ngsolve.CF((v[0] + omega[1] * d[2] - omega[2] * d[1],
                       v[1] + omega[2] * d[0] - omega[0] * d[2],
                       v[2] + omega[0] * d[1] - omega[1] * d[0]))


@dataclass
class CoupledState:
    """What one coupled step yields: time (s), step size (s), the fluid's step info, the
    fluid load on each body (6-vector, N and N m, global axes, about the CoG), the added
    mass diagonal in use per body (kg, kg m^2; None without the PDE), the worst element of
    the moved mesh (``MeshMotion.quality``) and the multibody state."""

    time: float
    dt: float
    fluid: object
    loads: dict
    added_mass_diagonal: dict
    mesh_quality: dict | None
    bodies: dict


class FluidStructureCoupling:
    """Bodies of a multibody system floating in a two-phase fluid, stepped by CSS.

    fluid: the TwoPhaseSolver (built with ``moving_walls`` = the walls, and the mesh
    motion's ``mesh_velocity``); multibody: the bodies (and their joints, dampers,
    cables); walls: {body name: boundary name of its wall}; mesh_motion: the ALE mesh
    motion (None: the mesh stays, e.g. a prescribed body at rest); added_mass: the PDE
    solver for the stabilisation (None: no stabilisation, C_am = 0); added_mass_scale: C_am;
    added_mass_every: steps between PDE solves (1: every step).

    A body that starts away from where it was meshed (an initial offset) moves the mesh at
    construction, with no mesh velocity; set the fluid's initial state (``set_initial``)
    after constructing the coupling, so the free surface is where it should be on the
    moved mesh and not dragged along with the nodes near the body.
    """

    def __init__(self, fluid: TwoPhaseSolver, multibody: MultibodySystem, walls: Mapping[str, str],
                 mesh_motion: MeshMotion | None = None, added_mass: AddedMassSolver | None = None,
                 added_mass_scale: float = 1.0, added_mass_every: int = 1,
                 added_mass_coupling: str = "coupled", cable_kinematics: Sequence = ()):
        for name, wall in walls.items():
            multibody.body(name)
            if wall not in fluid.moving_walls:
                raise ValueError(f"wall {wall!r} of body {name!r} is not one of the fluid's "
                                 f"moving_walls {list(fluid.moving_walls)}")
        if added_mass is not None and [b.wall for b in added_mass.bodies] != list(walls.values()):
            raise ValueError("the added-mass solver's bodies must be the coupled walls, in order")
        if not added_mass_scale >= 0:
            raise ValueError(f"added_mass_scale (C_am) must be >= 0, got {added_mass_scale!r}")
        if int(added_mass_every) < 1:
            raise ValueError(f"added_mass_every must be >= 1 step, got {added_mass_every!r}")
        if added_mass_coupling not in ADDED_MASS_COUPLINGS:
            raise ValueError(f"added_mass_coupling must be one of {ADDED_MASS_COUPLINGS}, got "
                             f"{added_mass_coupling!r}")
        self.added_mass_coupling = added_mass_coupling
        #: the CFD kinematics of the mooring lines (moorfsi.coupling.CfdKinematics): told
        #: after every fluid step, saved in the checkpoints
        self.cable_kinematics = list(cable_kinematics)
        self.fluid, self.multibody, self.walls = fluid, multibody, dict(walls)
        self.mesh_motion, self.added_mass = mesh_motion, added_mass
        self.added_mass_scale, self.added_mass_every = float(added_mass_scale), int(added_mass_every)
        self.dim = fluid.dim
        self.step_count = 0
        self.last_added_mass: np.ndarray | None = None
        if mesh_motion is not None:
            # a body that starts away from where it was meshed (an initial offset): the mesh
            # goes there at once, with no mesh velocity
            self.mesh_motion.move({wall: wall_pose(multibody.body(name), self.dim)
                                   for name, wall in self.walls.items()})
            self.fluid.mesh_moved(self.mesh_motion.vertex_coordinates())

    @property
    def time(self) -> float:
        return self.fluid.time

    def step(self, dt: float) -> CoupledState:
        bodies = {name: self.multibody.body(name) for name in self.walls}
        # 1. mesh to the bodies' poses s(n)
        quality = None
        if self.mesh_motion is not None:
            self.mesh_motion.move({wall: wall_pose(bodies[name], self.dim)
                                   for name, wall in self.walls.items()}, dt)
            self.fluid.mesh_moved(self.mesh_motion.vertex_coordinates())
            quality = self.mesh_motion.quality()
        # 2. fluid, the walls moving with the bodies' velocities at t(n)
        for name, wall in self.walls.items():
            self.fluid.wall_velocities[wall] = rigid_velocity_field(bodies[name], self.dim)
        fluid_info = self.fluid.step(dt)
        self._fluid_stepped()
        # 3. added mass from the PDE with rho(n+1), about each centre of gravity
        points = {name: fluid_point(bodies[name], self.dim) for name in self.walls}
        diagonal = self._stabilisation(bodies, points)
        # 4. fluid loads f(n+1) on each wall
        loads = self._loads(points)
        # 5. bodies: (M + C_am A) a(n+1) = f(n+1) + C_am A a(n) + f_e
        body_state = self.multibody.step(dt, external_forces=loads)
        self.step_count += 1
        return CoupledState(time=self.fluid.time, dt=dt, fluid=fluid_info, loads=loads,
                            added_mass_diagonal=diagonal, mesh_quality=quality, bodies=body_state)

    def _fluid_stepped(self) -> None:
        """The mooring lines' CFD kinematics record the new velocity field (for du/dt)."""
        for kinematics in self.cable_kinematics:
            kinematics.fluid_stepped()

    def _stabilisation(self, bodies: dict, points: dict) -> dict:
        """Every ``added_mass_every`` steps the PDE's added mass with the fluid's present
        density about ``points`` (each body's reference point, fluid coordinates, m), set
        as the bodies' stabilisation (C_am A); returns each body's diagonal in use."""
        diagonal = {}
        if self.added_mass is None:
            return diagonal
        if self.step_count % self.added_mass_every == 0 or self.last_added_mass is None:
            self.last_added_mass = self.added_mass.matrix(self.fluid.rho, [points[name] for name in self.walls])
        if self.added_mass_coupling == "coupled" and len(self.walls) > 1:
            self.multibody.set_coupled_added_mass_estimate(list(self.walls), self.last_added_mass,
                                                           self.added_mass_scale)
        for k, name in enumerate(self.walls):
            block = self.last_added_mass[6 * k:6 * k + 6, 6 * k:6 * k + 6]
            if self.added_mass_coupling == "per-body" or len(self.walls) == 1:
                bodies[name].set_added_mass_estimate(block, self.added_mass_scale)
            diagonal[name] = np.diag(block).copy()
        return diagonal

    def _loads(self, points: dict) -> dict:
        """The fluid's pressure and viscous load on each wall (6-vector, N and N m per
        metre in 2D), the moment about ``points`` (fluid coordinates, m)."""
        return {name: wall_load(self.fluid.mesh, wall, points[name], self.fluid.pressure,
                                self.fluid.velocity, self.fluid.mu)
                for name, wall in self.walls.items()}

    def steps(self, time_step: Callable[["FluidStructureCoupling"], float], t_end: float | None = None):
        """Step until ``t_end`` (s; forever when None), yielding each :class:`CoupledState`;
        ``time_step(coupling) -> dt`` (s) is cut to land on ``t_end``.

        The last two steps share what is left when it is less than two steps, so no step
        is below half the one before: the wall's velocity change of the previous step is
        imposed on the fluid within the new step, so a step of a small fraction of the last
        one multiplies the wall pressure by about that ratio (measured on the 3D box: a
        last step of 0.14 ms after 3.4 ms turned the 23.5 N heave load into -35 N)."""
        while t_end is None or self.time < t_end - 1e-12:
            dt = time_step(self)
            if t_end is not None:
                remaining = t_end - self.time
                dt = remaining if dt >= remaining else (remaining / 2 if dt > remaining / 2 else dt)
            yield self.step(dt)

    def snapshot(self) -> dict:
        state = {"fluid": self.fluid.snapshot(), "multibody": self.multibody.snapshot(),
                 "step_count": self.step_count}
        if self.mesh_motion is not None:
            state["mesh_motion"] = self.mesh_motion.snapshot()
        if self.last_added_mass is not None:
            state["added_mass"] = self.last_added_mass.copy()
        for k, kinematics in enumerate(self.cable_kinematics):
            state[f"cable_kinematics_{k}"] = kinematics.snapshot()
        return state

    def restore(self, state: dict) -> None:
        # the fluid first: a fresh solver builds its forms in restore(), and they must be
        # built on the mesh at the bodies' initial poses, as in the run that was saved
        # (forms that keep element sizes from when they were built would differ otherwise)
        self.fluid.restore(state["fluid"])
        if self.mesh_motion is not None:
            self.mesh_motion.restore(state["mesh_motion"])
            self.fluid.mesh_moved(self.mesh_motion.vertex_coordinates())
        self.multibody.restore(state["multibody"])
        self.step_count = int(state["step_count"])
        self.last_added_mass = None if state.get("added_mass") is None else np.array(state["added_mass"])
        for k, kinematics in enumerate(self.cable_kinematics):
            kinematics.restore(state[f"cable_kinematics_{k}"])
