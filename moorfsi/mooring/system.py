"""Quasi-static mooring system: catenary lines between fixed anchors and body fairleads.

Thesis III.4.1 and 9.5 of METHODS.md.  Given the body pose (surge, sway, heave in m; roll,
pitch, yaw in rad, of the body reference point) each line is solved as an elastic
catenary in the vertical plane through its anchor and fairlead, and its fairlead tension
is applied to the body.  The system gives the line tensions, the total force and moment
on the body, the 6x6 mooring stiffness and the static equilibrium of a floating body.

Rotations: R = Rz(yaw) Ry(pitch) Rx(roll) (intrinsic z-y'-x'', ``moorfsi.rotations``),
applied to body-frame vectors.  Moments are about the body reference point, in the global
frame.  Hydrostatics and weight: ``moorfsi.linear_hydrostatics.LinearHydrostatics``
(``generalised_force(pose)``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from moorfsi.linear_hydrostatics import LinearHydrostatics
from moorfsi.mooring.catenary import LineSolution, Segment, as_segments, solve_line
from moorfsi.rotations import DOF_NAMES, rotation_matrix  # noqa: F401  (DOF_NAMES: pose order)


@dataclass
class MooredLine:
    """One line: ``anchor`` in the global frame (m), ``fairlead`` in the body frame (m,
    relative to the body reference point), ``segments`` ordered anchor -> fairlead."""

    name: str
    anchor: np.ndarray
    fairlead: np.ndarray
    segments: list[Segment]

    def __post_init__(self):
        self.anchor = np.asarray(self.anchor, dtype=float).reshape(3)
        self.fairlead = np.asarray(self.fairlead, dtype=float).reshape(3)
        self.segments = as_segments(self.segments)

    @property
    def length(self) -> float:
        return sum(seg.length for seg in self.segments)


@dataclass
class LineState:
    """A line at one pose: its catenary solution and the force it puts on the fairlead."""

    name: str
    fairlead_position: np.ndarray  # global (m)
    solution: LineSolution
    fairlead_force: np.ndarray  # force on the body at the fairlead, global (N)

    @property
    def fairlead_tension(self) -> float:
        """Total fairlead tension (N)."""
        return self.solution.fairlead_tension_magnitude

    @property
    def anchor_tension(self) -> float:
        """Total anchor tension (N)."""
        return self.solution.anchor_tension_magnitude


@dataclass
class MooringLoads:
    """Total mooring load on the body: ``force`` (N) and ``moment`` (N m, about the body
    reference point) in the global frame, and each line's state."""

    force: np.ndarray
    moment: np.ndarray
    lines: list[LineState]

    @property
    def generalised_force(self) -> np.ndarray:
        """(Fx, Fy, Fz, Mx, My, Mz)."""
        return np.concatenate([self.force, self.moment])


@dataclass
class MooringSystem:
    """Lines between fixed anchors and one body.  A line whose anchor lies on the seabed
    (``anchor z == -depth``, or any anchor when ``depth`` is None) rests on a flat
    seabed through its anchor; others hang freely."""

    lines: list[MooredLine]
    depth: float | None = None
    seabed_friction: float = 0.0
    _last: dict = field(default_factory=dict, repr=False)

    def fairlead_positions(self, pose) -> np.ndarray:
        """Global fairlead positions (n_lines, 3) at ``pose``."""
        pose = np.asarray(pose, dtype=float)
        R = rotation_matrix(*pose[3:6])
        return np.array([pose[:3] + R @ line.fairlead for line in self.lines])

    def _on_seabed(self, line: MooredLine) -> bool:
        return self.depth is None or abs(line.anchor[2] + self.depth) <= 1e-9 * max(
            1.0, self.depth)

    def loads(self, pose) -> MooringLoads:
        """Line tensions and the total mooring force and moment on the body at ``pose``."""
        pose = np.asarray(pose, dtype=float)
        positions = self.fairlead_positions(pose)
        force = np.zeros(3)
        moment = np.zeros(3)
        states = []
        for line, fairlead in zip(self.lines, positions):
            offset = fairlead - line.anchor
            span_x = math.hypot(offset[0], offset[1])
            seabed = self._on_seabed(line)
            solution = solve_line(span_x, offset[2], line.segments,
                                  seabed_friction=self.seabed_friction if seabed else 0.0,
                                  seabed=seabed)
            H, V = solution.fairlead_tension
            direction = offset[:2] / span_x if span_x > 0 else np.zeros(2)
            line_force = np.array([-H * direction[0], -H * direction[1], -V])
            force += line_force
            moment += np.cross(fairlead - pose[:3], line_force)
            states.append(LineState(line.name, fairlead, solution, line_force))
        return MooringLoads(force, moment, states)

    def generalised_force(self, pose) -> np.ndarray:
        return self.loads(pose).generalised_force

    def stiffness(self, pose, translation_step: float = 1e-4,
                  rotation_step: float = 1e-5) -> np.ndarray:
        """6x6 mooring stiffness K = -dF/dpose at ``pose`` (central differences with
        steps in m and rad; the catenary is solved to 1e-12 relative, so the differences
        are accurate to about 1e-6 relative)."""
        pose = np.asarray(pose, dtype=float)
        K = np.zeros((6, 6))
        for j in range(6):
            step = translation_step if j < 3 else rotation_step
            plus = pose.copy()
            minus = pose.copy()
            plus[j] += step
            minus[j] -= step
            K[:, j] = -(self.generalised_force(plus) - self.generalised_force(minus)) / (2 * step)
        return K

    def equilibrium(self, hydrostatics: LinearHydrostatics | None = None,
                    external_force=None, initial_pose=None, free_dofs=None,
                    tolerance: float = 1e-9, max_iterations: int = 50) -> np.ndarray:
        """Pose (6,) at which mooring + hydrostatics + weight + ``external_force`` balance.

        ``free_dofs``: indices of the DOFs to solve for (default all six; the others stay
        at ``initial_pose``).  Newton's method with the mooring stiffness; ``tolerance``
        is on the residual force relative to the largest force involved.
        """
        pose = np.zeros(6) if initial_pose is None else np.asarray(initial_pose, float).copy()
        external = np.zeros(6) if external_force is None else np.asarray(external_force, float)
        free = np.arange(6) if free_dofs is None else np.asarray(free_dofs, dtype=int)

        def residual(p):
            total = self.generalised_force(p) + external
            if hydrostatics is not None:
                total = total + hydrostatics.generalised_force(p)
            return total

        r = residual(pose)
        scale = max(np.abs(r).max(), np.abs(external).max(),
                    hydrostatics.buoyancy if hydrostatics is not None else 0.0, 1.0)
        for _ in range(max_iterations):
            if np.abs(r[free]).max() <= tolerance * scale:
                return pose
            K = self.stiffness(pose)
            if hydrostatics is not None:
                K = K + hydrostatics.stiffness
            step = np.linalg.solve(K[np.ix_(free, free)], r[free])
            factor = 1.0
            norm = np.linalg.norm(r[free])
            for _ in range(30):
                trial = pose.copy()
                trial[free] += factor * step
                try:
                    r_trial = residual(trial)
                except (ValueError, RuntimeError):
                    factor *= 0.5
                    continue
                if np.linalg.norm(r_trial[free]) < norm:
                    break
                factor *= 0.5
            pose, r = trial, r_trial
        raise RuntimeError(f"mooring equilibrium not found in {max_iterations} iterations; "
                           f"residual {r[free]}")
