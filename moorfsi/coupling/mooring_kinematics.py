"""Fluid-to-mooring coupling, one way (thesis IV.4.2-4.3, METHODS.md section 21): the fluid
velocity and acceleration at the cable nodes for their Morison loads.

Where a node is inside the fluid mesh and in the water (phi < 0), the kinematics come from
the CFD: the corrected (discretely divergence-free) velocity u~ = u* - dt grad(psi)/rho of
the last fluid step, interpolated into the velocity's P2 space, at the node, located on
the present (possibly deformed) mesh by the walk of :mod:`moorfsi.fluid.locate` from the
node's element of the last call, and the material acceleration

    Du/Dt = (u(x, t_n) - u(x, t_{n-1})) / (t_n - t_{n-1}) + (grad u) u   at the node,

the time derivative from the velocity field of the last two fluid steps at the same
physical point (a copy of the previous field is kept by :meth:`CfdKinematics.fluid_stepped`).
The gradient in the convective term is the recovered one: grad u of the P2 field (piecewise
linear, discontinuous between elements) projected back into continuous P2 (``Set``, which
averages the element values at shared degrees of freedom), once after each fluid step
that a node asks for.  The element gradient of the CFD field carries the field's
element-scale noise: in the full ``cfd-mooring-loads`` case the convective term's first
harmonic at the suspended nodes near the fairlead was 0.066 of the acceleration where the
wave theory's is 0.004, and the material acceleration 0.076 from the theory's; recovered,
0.038 (the velocity's own 0.036), and the Morison loads 0.034 from the theory's instead of
0.075 (docs/fluid.md).  ``recovered_gradient=False`` keeps the element
gradient.
u~ and not the predictor's u*: in the quick wave tank the step-to-step noise of the
difference quotient is 3-5 times smaller with u~ (0.006-0.03 against 0.02-0.075 m/s^2 on
wave accelerations of 0.25-0.94 m/s^2), the first harmonics are the same.
Where a node is outside the mesh the wave theory of the case (the inlet's wave) gives
them, where it is neither (no wave, or above the wave's surface, or in the CFD's air)
the water is at rest.  2D fluid meshes are the x-z plane: the node's (x, z) is looked
up and its y velocity is zero.  A node resting on the seabed penetrates it by the contact's
penetration (about 1e-5 m, ``moorfsi.mooring.seabed``): a node below the mesh's floor (its
lowest vertex, which the mesh motion slides along and never lifts) by at most ``floor_tolerance`` is looked up on the floor, so it takes the
CFD's near-bed velocity and not the wave theory's.

The callable has the mooring's signature ``(points (n, 3), t) -> (velocity (n, 3),
acceleration (n, 3))`` (``moorfsi.mooring.morison.FluidKinematics``), so a ``Cable`` takes
it as its ``kinematics``.
"""

from __future__ import annotations

import numpy as np
import ngsolve

from moorfsi.fluid import parallel
from moorfsi.fluid.locate import PointLocator

#: where each node's kinematics came from (``CfdKinematics.sources``)
SOURCE_CFD, SOURCE_WAVE, SOURCE_STILL = 0, 1, 2


class CfdKinematics:
    """Fluid kinematics at cable nodes from a ``TwoPhaseSolver`` (``fluid``), with
    ``wave`` (a ``moorfsi.waves`` wave, or None) outside its mesh.

    Call :meth:`fluid_stepped` after every fluid step (it keeps the velocity field of the
    step before, for the time derivative); before the second step the acceleration is the
    convective part only.  ``deformation``: the ALE mesh displacement (None: a fixed mesh);
    ``mesh_velocity``: the ALE mesh velocity w (m/s; None: a fixed mesh), so the convective
    part is (grad u)(u - w) beside the time derivative along the moving nodes.
    ``floor_tolerance`` (m): how far below the mesh's floor a node is still taken as on it.
    ``recovered_gradient``: the convective term's grad u projected into continuous P2
    (default) or the P2 field's own element gradient.
    """

    def __init__(self, fluid, wave=None, deformation: ngsolve.GridFunction | None = None,
                 floor_tolerance: float = 1e-3, mesh_velocity: ngsolve.GridFunction | None = None,
                 recovered_gradient: bool = True):
        if not floor_tolerance >= 0:
            raise ValueError(f"CfdKinematics: floor_tolerance must be >= 0 m, got {floor_tolerance!r}")
        self.fluid, self.wave, self.mesh_velocity = fluid, wave, mesh_velocity
        self.dim = fluid.mesh.dim
        self.locator = PointLocator(fluid.mesh, deformation)
        self.floor_tolerance = float(floor_tolerance)
        #: the tank floor (m): the lowest vertex of the undeformed mesh (its walls slide)
        self._floor = parallel.global_min(self.locator.vertex_coordinates()[:, -1].min(initial=np.inf), fluid.mesh)
        self._previous = ngsolve.GridFunction(fluid.velocity.space)
        self._previous_time: float | None = None
        self._current = ngsolve.GridFunction(fluid.velocity.space)
        self._current_time: float | None = None
        self._elements: np.ndarray | None = None
        self.recovered_gradient = bool(recovered_gradient)
        self._gradient = ngsolve.GridFunction(ngsolve.H1(fluid.mesh, order=2, dim=self.dim * self.dim)) \
            if self.recovered_gradient else None
        self._gradient_stale = True
        #: per node of the last call: SOURCE_CFD, SOURCE_WAVE or SOURCE_STILL
        self.sources = np.zeros(0, dtype=int)

    def fluid_stepped(self) -> None:
        """Record the fluid's velocity after a step (the last two give du/dt)."""
        if self._current_time is not None:
            self._previous.vec.data = self._current.vec
            self._previous_time = self._current_time
        self._current.Set(self.fluid.corrected_velocity)
        self._current_time = float(self.fluid.time)
        self._gradient_stale = True

    def _velocity_gradient(self):
        """grad u of the recorded velocity (1/s): recovered into continuous P2 (computed
        at most once per recorded field) or the element gradient."""
        if not self.recovered_gradient:
            return ngsolve.grad(self._current)
        if self._gradient_stale:
            self._gradient.Set(ngsolve.grad(self._current))
            self._gradient_stale = False
        return self._gradient

    def snapshot(self) -> dict:
        """The recorded fields and times, and the nodes' last elements (checkpoints)."""
        return {"previous": self._previous.vec.FV().NumPy().copy(),
                "current": self._current.vec.FV().NumPy().copy(),
                "previous_time": np.nan if self._previous_time is None else self._previous_time,
                "current_time": np.nan if self._current_time is None else self._current_time,
                "elements": np.zeros(0, dtype=np.int64) if self._elements is None else self._elements.copy()}

    def restore(self, state: dict) -> None:
        self._previous.vec.FV().NumPy()[:] = state["previous"]
        self._current.vec.FV().NumPy()[:] = state["current"]
        self._previous_time = None if np.isnan(state["previous_time"]) else float(state["previous_time"])
        self._current_time = None if np.isnan(state["current_time"]) else float(state["current_time"])
        self._elements = None if len(state["elements"]) == 0 else np.array(state["elements"], dtype=np.int64)
        self._gradient_stale = True

    def __call__(self, points, t: float) -> tuple[np.ndarray, np.ndarray]:
        points = np.atleast_2d(np.asarray(points, dtype=float))
        count = len(points)
        velocity, acceleration = np.zeros((count, 3)), np.zeros((count, 3))
        sources = np.full(count, SOURCE_STILL)
        plane = (points[:, [0, 2]] if self.dim == 2 else points).copy()
        resting = (plane[:, -1] < self._floor) & (plane[:, -1] >= self._floor - self.floor_tolerance)
        plane[resting, -1] = self._floor
        start = self._elements if self._elements is not None and len(self._elements) == count else None
        location = self.locator.locate(plane, start=start)
        self._elements = location.elements
        if self._current_time is None:
            self.fluid_stepped()
        # on a distributed mesh each rank evaluates the nodes in its piece; the values are
        # averaged over the ranks that hold a node (all ranks ask for the same nodes: the
        # multibody system is stepped on every rank)
        held = location.found
        width = 1 + 2 * self.dim
        local = np.full((count, width), np.nan)
        if held.any():
            phi = self.locator.evaluate(self.fluid.phi, location)[held]
            u = self.locator.evaluate(self._current, location)[held].reshape(-1, self.dim)
            gradient = self.locator.evaluate(self._velocity_gradient(), location)[held].reshape(-1, self.dim, self.dim)
            # (grad u)(u - w): the time derivative below follows the mesh nodes, which move
            # at w on an ALE mesh (IV.39's convective velocity)
            convective = u if self.mesh_velocity is None else \
                u - self.locator.evaluate(self.mesh_velocity, location)[held].reshape(-1, self.dim)
            material = np.einsum("nij,nj->ni", gradient, convective)
            if self._previous_time is not None and self._current_time > self._previous_time:
                old = self.locator.evaluate(self._previous, location)[held].reshape(-1, self.dim)
                material += (u - old) / (self._current_time - self._previous_time)
            local[held] = np.column_stack([phi, u, material])
        values = parallel.average_over_holders(local, held, self.fluid.mesh)
        found = ~np.isnan(values[:, 0])       # held by some rank (nan: by none)
        inside = found & (np.nan_to_num(values[:, 0], nan=1.0) < 0)
        if inside.any():
            columns = [0, 2] if self.dim == 2 else [0, 1, 2]
            velocity[np.ix_(inside, columns)] = values[inside, 1:1 + self.dim]
            acceleration[np.ix_(inside, columns)] = values[inside, 1 + self.dim:]
            sources[inside] = SOURCE_CFD
        outside = ~found
        if self.wave is not None and outside.any():
            x, y, z = points[outside, 0], points[outside, 1], points[outside, 2]
            wet = z <= np.asarray(self.wave.elevation(x, y, t), dtype=float)
            rows = np.nonzero(outside)[0][wet]
            if len(rows):
                velocity[rows] = np.asarray(self.wave.velocity(x[wet], y[wet], z[wet], t), dtype=float).reshape(-1, 3)
                acceleration[rows] = np.asarray(self.wave.acceleration(x[wet], y[wet], z[wet], t),
                                                dtype=float).reshape(-1, 3)
                sources[rows] = SOURCE_WAVE
        self.sources = sources
        return velocity, acceleration
