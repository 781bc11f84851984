"""Rigid bodies (thesis III.3, IV.2.3.1) and the force elements that act on them.

A :class:`RigidBody` is stepped by :class:`moorfsi.bodies.multibody.MultibodySystem`.  Its
generalised velocity is the *mixed-frame* vector used by Chrono,

    u = (v, omega_b)

with ``v`` the velocity of the centre of gravity (CoG) in global axes (m/s) and ``omega_b``
the angular velocity in body axes (rad/s).  Its 6x6 mass matrix in these coordinates is

    M_u = diag(m I, I_b) + T^T A_g T,    T = diag(I, R)

where ``I_b`` is the inertia tensor about the CoG in body axes, ``A_g`` an added mass about
the CoG in global axes and ``R`` the body-to-global rotation.  ``T^T A_g T`` is thesis IV.25
applied to the frame each block of ``u`` is written in (IV.25 with ``diag(R, R)`` is the same
rule for equations written entirely in body axes).

Generalised forces are ``(force, moment)`` with the moment about the CoG; callbacks and
external forces are given in **global axes** (N, N m) and converted with ``T^T``.

DOFs are named surge, sway, heave, roll, pitch, yaw (0..5).  A locked translation fixes the
global x, y or z coordinate of the body's ``pivot`` (default: the CoG); a locked rotation
fixes the body-axis angular velocity component.  With a pivot away from the CoG this is a
hinge (thesis V.4.2, V.4.4).
"""

from __future__ import annotations

from typing import Callable, Iterable, Sequence

import numpy as np

from moorfsi import rotations
from moorfsi.rotations import DOF_NAMES

ForceCallback = Callable[["RigidBody", float], Sequence[float]]
"""``callback(body, t) -> (Fx, Fy, Fz, Mx, My, Mz)`` in global axes, moment about the CoG."""


def dof_index(dof) -> int:
    """Index 0..5 of a DOF given by name ('heave') or index."""
    if isinstance(dof, (int, np.integer)) and 0 <= int(dof) < 6:
        return int(dof)
    if isinstance(dof, str) and dof.lower() in DOF_NAMES:
        return DOF_NAMES.index(dof.lower())
    raise ValueError(f"dof {dof!r} is not one of {DOF_NAMES} or an index 0..5")


def _vector(name, value, size):
    array = np.asarray(value, dtype=float)
    if array.shape != (size,) or not np.all(np.isfinite(array)):
        raise ValueError(f"{name} must be {size} finite numbers, got {value!r}")
    return array.copy()


def _matrix(name, value, size):
    array = np.asarray(value, dtype=float)
    if array.shape != (size, size) or not np.all(np.isfinite(array)):
        raise ValueError(f"{name} must be a finite {size}x{size} matrix, got shape {array.shape}")
    return array.copy()


class RigidBody:
    """A rigid body: mass, inertia about the CoG, pose, velocities, DOF mask, forces.

    Parameters
    ----------
    name : str
    mass : float, kg (> 0).
    inertia : 3x3 inertia tensor about the CoG in body axes (kg m^2), or 3 principal values.
    position : CoG position in global axes (m).
    orientation : unit quaternion (w, x, y, z), body to global.
    velocity : CoG velocity, global axes (m/s).
    angular_velocity : angular velocity in **global** axes (rad/s).
    free_dofs : names or indices of the free DOFs (default: all six).
    pivot : point (global axes, at the initial pose) at which locked translations are
        applied, e.g. a hinge; default the CoG.
    added_mass : optional 6x6 *physical* added mass about the CoG (kg, kg m, kg m^2); it
        only enters the mass matrix (use it when no fluid force carries the added-mass
        reaction, e.g. a constant potential-flow added mass with hydrostatics).
    added_mass_frame : "body" (default, moves with the body) or "global" (fixed in space).
    prescribed_motion : optional ``f(t) -> (position, quaternion)``; the body then follows
        it exactly and is not an unknown of the system (velocities by central differences).
    forces : callbacks ``(body, t) -> 6-vector`` (global axes, moment about the CoG).
    """

    def __init__(self, name: str, mass: float, inertia, position=(0.0, 0.0, 0.0),
                 orientation=rotations.IDENTITY, velocity=(0.0, 0.0, 0.0),
                 angular_velocity=(0.0, 0.0, 0.0), free_dofs: Iterable = DOF_NAMES,
                 pivot=None, added_mass=None, added_mass_frame: str = "body",
                 prescribed_motion: Callable | None = None,
                 forces: Iterable[ForceCallback] = ()):
        self.name = str(name)
        if not (np.isfinite(mass) and mass > 0):
            raise ValueError(f"mass of body {name!r} must be > 0 kg, got {mass!r}")
        self.mass = float(mass)
        inertia = np.asarray(inertia, dtype=float)
        if inertia.shape == (3,):
            inertia = np.diag(inertia)
        self.inertia = _matrix("inertia", inertia, 3)
        if not np.allclose(self.inertia, self.inertia.T) or np.any(np.linalg.eigvalsh(self.inertia) <= 0):
            raise ValueError(f"inertia of body {name!r} must be symmetric positive definite")
        self.position = _vector("position", position, 3)
        self.orientation = rotations.normalize(_vector("orientation", orientation, 4))
        self.velocity = _vector("velocity", velocity, 3)
        self.angular_velocity_body = self.rotation().T @ _vector("angular_velocity", angular_velocity, 3)
        self.free = np.zeros(6, dtype=bool)
        for dof in free_dofs:
            self.free[dof_index(dof)] = True
        pivot = self.position if pivot is None else _vector("pivot", pivot, 3)
        self.pivot_body = self.rotation().T @ (pivot - self.position)
        self.pivot_reference = pivot.copy()
        self.added_mass = None if added_mass is None else _matrix("added_mass", added_mass, 6)
        if added_mass_frame not in ("body", "global"):
            raise ValueError(f"added_mass_frame must be 'body' or 'global', got {added_mass_frame!r}")
        self.added_mass_frame = added_mass_frame
        self.added_mass_estimate = None      # stabilisation A (global axes), set_added_mass_estimate
        self.added_mass_scale = 1.0          # C_am
        self.prescribed_motion = prescribed_motion
        self.forces = list(forces)
        self.acceleration = np.zeros(6)      # global (a, alpha) averaged over the last step
        if prescribed_motion is not None:
            self._apply_prescribed(0.0)

    # ------------------------------------------------------------------ kinematics
    def rotation(self) -> np.ndarray:
        """Body-to-global rotation matrix R (cached for the current orientation)."""
        key = self.orientation.tobytes()
        cache = getattr(self, "_rotation_cache", None)
        if cache is None or cache[0] != key:
            cache = (key, rotations.to_matrix(self.orientation))
            self._rotation_cache = cache
        return cache[1]

    @property
    def angular_velocity(self) -> np.ndarray:
        """Angular velocity in global axes (rad/s)."""
        return self.rotation() @ self.angular_velocity_body

    @property
    def euler_angles(self) -> np.ndarray:
        """(roll, pitch, yaw) in radians."""
        return rotations.to_euler(self.orientation)

    def point_position(self, local_point) -> np.ndarray:
        """Global position of a point given in body axes relative to the CoG."""
        return self.position + self.rotation() @ np.asarray(local_point, dtype=float)

    def point_velocity(self, local_point) -> np.ndarray:
        return self.velocity + self.rotation() @ np.cross(self.angular_velocity_body, local_point)

    def point_jacobian(self, local_point) -> np.ndarray:
        """3x6 map from u = (v, omega_b) to the velocity of a body point: [I, -R skew(r)]."""
        R = self.rotation()
        return np.hstack([np.eye(3), -R @ rotations.skew(np.asarray(local_point, dtype=float))])

    def local_point(self, global_point) -> np.ndarray:
        """Body-axes coordinates (relative to the CoG) of a global point at the current pose."""
        return self.rotation().T @ (np.asarray(global_point, dtype=float) - self.position)

    @property
    def generalized_velocity(self) -> np.ndarray:
        return np.concatenate([self.velocity, self.angular_velocity_body])

    # ------------------------------------------------------------------ mass
    def set_added_mass_estimate(self, added_mass_global, scale: float = 1.0) -> None:
        """Set the stabilisation added mass A (thesis IV.17), global axes, about the CoG.

        The system then solves (M + C_am A) a(n+1) = f(n) + C_am A a(n) + f_e, with a(n) the
        body acceleration over the previous step.  ``scale`` is C_am (0 disables).
        """
        self.added_mass_estimate = None if added_mass_global is None else _matrix(
            "added_mass_global", added_mass_global, 6)
        if not (np.isfinite(scale) and scale >= 0):
            raise ValueError(f"added-mass scale C_am must be >= 0, got {scale!r}")
        self.added_mass_scale = float(scale)

    def physical_added_mass_global(self) -> np.ndarray:
        if self.added_mass is None:
            return np.zeros((6, 6))
        if self.added_mass_frame == "global":
            return self.added_mass
        R6 = np.kron(np.eye(2), self.rotation())
        return R6 @ self.added_mass @ R6.T

    def stabilisation_added_mass_global(self) -> np.ndarray:
        if self.added_mass_estimate is None or self.added_mass_scale == 0.0:
            return np.zeros((6, 6))
        return self.added_mass_scale * self.added_mass_estimate

    def velocity_transform(self) -> np.ndarray:
        """T with (v, omega_global) = T u, u = (v, omega_b): identity and the rotation."""
        T = np.eye(6)
        T[3:, 3:] = self.rotation()
        return T

    def to_generalized(self, matrix_global) -> np.ndarray:
        """Rotate a 6x6 global-axes matrix into u = (v, omega_b) coordinates: T^T A T."""
        T = self.velocity_transform()
        return T.T @ matrix_global @ T

    def mass_matrix(self, include_stabilisation: bool = True) -> np.ndarray:
        """6x6 mass matrix in u coordinates (rigid + physical added + stabilisation A)."""
        M = np.zeros((6, 6))
        M[:3, :3] = self.mass * np.eye(3)
        M[3:, 3:] = self.inertia
        A = self.physical_added_mass_global()
        if include_stabilisation:
            A = A + self.stabilisation_added_mass_global()
        return M + self.to_generalized(A)

    def kinetic_energy(self) -> float:
        """Kinetic energy with the rigid and physical added mass (J)."""
        u = self.generalized_velocity
        return 0.5 * u @ self.mass_matrix(include_stabilisation=False) @ u

    # ------------------------------------------------------------------ forces
    def global_force_to_generalized(self, force6) -> np.ndarray:
        """(F, M) in global axes, moment about the CoG -> (F, R^T M)."""
        force6 = np.asarray(force6, dtype=float)
        return np.concatenate([force6[:3], self.rotation().T @ force6[3:]])

    def force_about_cog(self, force6, point) -> np.ndarray:
        """(F, M_point) with the moment about a global ``point`` (e.g. the pivot, as the
        thesis integrates IV.5) -> (F, M_cog), global axes."""
        force6 = np.asarray(force6, dtype=float)
        lever = np.asarray(point, dtype=float) - self.position
        return np.concatenate([force6[:3], force6[3:] + np.cross(lever, force6[:3])])

    def callback_forces(self, t: float) -> np.ndarray:
        """Sum of the force callbacks at time t, global axes (6,)."""
        total = np.zeros(6)
        for callback in self.forces:
            value = np.asarray(callback(self, t), dtype=float)
            if value.shape != (6,) or not np.all(np.isfinite(value)):
                raise ValueError(f"force callback {callback!r} on body {self.name!r} returned "
                                 f"{value!r}; expected 6 finite numbers (Fx, Fy, Fz, Mx, My, Mz)")
            total += value
        return total

    # ------------------------------------------------------------------ prescribed motion
    def _apply_prescribed(self, t: float, h: float = 1e-6) -> None:
        position, quaternion = self.prescribed_motion(t)
        position_plus, q_plus = self.prescribed_motion(t + h)
        position_minus, q_minus = self.prescribed_motion(t - h)
        self.position = _vector("prescribed position", position, 3)
        self.orientation = rotations.normalize(_vector("prescribed quaternion", quaternion, 4))
        self.velocity = (np.asarray(position_plus) - np.asarray(position_minus)) / (2 * h)
        dq = rotations.multiply(rotations.conjugate(rotations.normalize(q_minus)),
                                rotations.normalize(q_plus))
        self.angular_velocity_body = rotations.to_rotation_vector(dq) / (2 * h)

    def __repr__(self) -> str:
        free = ",".join(n for n, f in zip(DOF_NAMES, self.free) if f)
        return f"RigidBody({self.name!r}, mass={self.mass:g}, free={free})"


# ---------------------------------------------------------------------- points
class BodyPoint:
    """A point fixed on a body, given in body axes relative to the CoG (m)."""

    def __init__(self, body: RigidBody, local_point):
        self.body = body
        self.local = _vector("local_point", local_point, 3)

    @classmethod
    def at_global(cls, body: RigidBody, global_point) -> "BodyPoint":
        return cls(body, body.local_point(global_point))

    owner = property(lambda self: self.body)

    def position(self, t=None):
        return self.body.point_position(self.local)

    def velocity(self, t=None):
        return self.body.point_velocity(self.local)

    def jacobian(self):
        return self.body.point_jacobian(self.local)


class GroundPoint:
    """A point fixed in space, or moving as ``motion(t) -> position`` (m)."""

    owner = None

    def __init__(self, position=None, motion: Callable | None = None):
        if (position is None) == (motion is None):
            raise ValueError("GroundPoint needs exactly one of position or motion")
        self._position = None if position is None else _vector("position", position, 3)
        self.motion = motion

    def position(self, t=0.0):
        return self._position if self.motion is None else np.asarray(self.motion(t), dtype=float)

    def velocity(self, t=0.0, h=1e-6):
        if self.motion is None:
            return np.zeros(3)
        return (np.asarray(self.motion(t + h)) - np.asarray(self.motion(t - h))) / (2 * h)

    def jacobian(self):
        return np.zeros((3, 0))


class ComponentPoint:
    """A point of a component (e.g. a cable end node): three of its position DOFs."""

    def __init__(self, component, dofs: Sequence[int]):
        dofs = np.asarray(dofs, dtype=int)
        if dofs.shape != (3,) or dofs.min() < 0 or dofs.max() >= component.n_dof:
            raise ValueError(f"dofs must be 3 indices in 0..{component.n_dof - 1}, got {dofs!r}")
        self.component = component
        self.dofs = dofs

    owner = property(lambda self: self.component)

    def position(self, t=None):
        return self.component.positions[self.dofs]

    def velocity(self, t=None):
        return self.component.velocities[self.dofs]

    def jacobian(self):
        J = np.zeros((3, self.component.n_dof))
        J[np.arange(3), self.dofs] = 1.0
        return J


# ---------------------------------------------------------------------- elements
class LinearSpring:
    """Axial spring-damper between two points (body, ground or component points).

    Tension ``k (L - rest_length) + c dL/dt`` (N) acts along the line, pulling the ends
    together when positive.  ``rest_length`` defaults to the initial distance.
    Treated implicitly (its stiffness and damping enter the Newton matrix).
    """

    def __init__(self, point_a, point_b, stiffness: float, damping: float = 0.0,
                 rest_length: float | None = None):
        if stiffness < 0 or damping < 0:
            raise ValueError(f"stiffness and damping must be >= 0, got {stiffness!r}, {damping!r}")
        self.points = (point_a, point_b)
        self.stiffness = float(stiffness)
        self.damping = float(damping)
        if rest_length is None:
            rest_length = float(np.linalg.norm(point_b.position(0.0) - point_a.position(0.0)))
        self.rest_length = float(rest_length)

    def tension(self, t=0.0) -> float:
        a, b = self.points
        d = b.position(t) - a.position(t)
        length = np.linalg.norm(d)
        e = d / length
        return self.stiffness * (length - self.rest_length) + self.damping * e @ (b.velocity(t) - a.velocity(t))

    def point_forces(self, t):
        """Force on point a (global, N) and its 3x3 stiffness / damping w.r.t. (P_b - P_a)."""
        a, b = self.points
        d = b.position(t) - a.position(t)
        length = np.linalg.norm(d)
        if length < 1e-12:
            raise ValueError("LinearSpring ends coincide: the line direction is undefined")
        e = d / length
        rate = e @ (b.velocity(t) - a.velocity(t))
        tension = self.stiffness * (length - self.rest_length) + self.damping * rate
        stiffness = self.stiffness * np.outer(e, e) + tension / length * (np.eye(3) - np.outer(e, e))
        damping = self.damping * np.outer(e, e)
        return tension * e, stiffness, damping

    def potential_energy(self, t=0.0) -> float:
        a, b = self.points
        length = np.linalg.norm(b.position(t) - a.position(t))
        return 0.5 * self.stiffness * (length - self.rest_length) ** 2


class DofDamper:
    """Linear damper on one body DOF: generalised force ``-c u_dof`` (N s/m or N m s/rad).

    For a rotation the rate is the body-axis angular velocity component.
    """

    def __init__(self, body: RigidBody, dof, coefficient: float):
        if not (np.isfinite(coefficient) and coefficient >= 0):
            raise ValueError(f"damping coefficient must be >= 0, got {coefficient!r}")
        self.body = body
        self.dof = dof_index(dof)
        self.coefficient = float(coefficient)

    @classmethod
    def from_critical_fraction(cls, body: RigidBody, dof, ratio: float, stiffness: float,
                               inertia: float | None = None) -> "DofDamper":
        """Damper giving ``ratio`` of critical damping (thesis V.4.2 hinge friction, V.14).

        ``c = 2 ratio sqrt(k M)`` with ``k`` the restoring stiffness of the DOF (N/m or
        N m/rad) and ``M`` its mass or inertia incl. physical added mass (default: the
        diagonal term of the body's mass matrix without the stabilisation estimate).
        """
        if not (np.isfinite(ratio) and ratio >= 0):
            raise ValueError(f"critical-damping ratio must be >= 0, got {ratio!r}")
        if not (np.isfinite(stiffness) and stiffness > 0):
            raise ValueError(f"stiffness for a critical-damping fraction must be > 0, got {stiffness!r}")
        i = dof_index(dof)
        if inertia is None:
            inertia = body.mass_matrix(include_stabilisation=False)[i, i]
        return cls(body, i, 2.0 * ratio * np.sqrt(stiffness * inertia))


class ExternalForce:
    """Wraps a plain function ``f(t) -> 6-vector`` as a body force callback."""

    def __init__(self, function: Callable[[float], Sequence[float]]):
        self.function = function

    def __call__(self, body, t):
        return self.function(t)
