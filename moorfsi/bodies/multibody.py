"""Multibody system: rigid bodies + components (cables) + joints, one implicit system.

Time integration (thesis III.3: "backward Euler for all models"; Chrono's linearised
implicit Euler).  Over a sub-step ``h`` the unknowns are the end-of-step velocities ``U`` of
every free body (6 each, ``u = (v, omega_b)``) and every component DOF, and the constraint
impulses ``Lambda``:

    M (U - U0) = h (F_explicit + F_implicit(X(U), U)) + G0^T Lambda
    g(X(U)) / h = 0          (position-level joints, translational DOF locks)
    G_v U = 0                (velocity-level rows: rotational DOF locks, hinge axes)

with positions advanced from the new velocities, ``x = x0 + h v``, ``q = q0 exp(h omega_b/2)``,
``p = p0 + h w``.  ``F_explicit`` (gravity, force callbacks, the external force passed to
:meth:`MultibodySystem.step`, the stabilisation force ``A a(n)``, gyroscopic terms) is
evaluated at the start of the sub-step; ``F_implicit`` (springs, dampers, component internal
forces) enters Newton with its stiffness ``K = -dF/dX`` and damping ``C = -dF/dU``.  The
constraint forces act along the start-of-step constraint Jacobian ``G0`` (as in SHAKE and
Chrono's linearised Euler) while the constraints hold at the end:

    [ M + h C + h^2 K   G0^T ] [ dU      ]   [ -R ]
    [ G                  0   ] [ -dLambda] = [ -r ]

For a body with only explicit forces this is the semi-implicit (symplectic) Euler scheme,
energy-bounded without damping; implicit elements are dissipated as in backward Euler.

``scheme="midpoint"`` is the implicit mid-point rule (second order, no numerical
damping): positions advance with ``(U0 + U)/2``, every force (callbacks and the
gyroscopic term included) is evaluated at the mid-point state, the Newton matrix is
``M + h/2 C + h^2/4 K``, the constraints hold at the end of the sub-step and the end
velocity is then projected onto the constraint tangent (``G U = 0``, mass metric).  Callback
forces have no Jacobian and converge by fixed-point iteration (rate ~ (omega h / 2)^2).

The component protocol (how an ANCF cable joins the system)
-----------------------------------------------------------
A component is any object with

* ``name`` (str) and ``n_dof`` (int): number of generalised coordinates, which are also
  its velocity DOFs (``positions`` advance as ``p + h w``, true for ANCF nodal
  coordinates: positions and slopes);
* ``positions``, ``velocities``: float arrays of shape ``(n_dof,)``, read and written by
  the system (the trial state during Newton, the final state after the sub-step);
* ``mass_matrix() -> (n_dof, n_dof)`` array (constant consistent or lumped mass);
* ``forces(t) -> (n_dof,)``: generalised internal + external force at the current
  ``positions``/``velocities`` (elastic, weight, buoyancy, seabed contact, Morison);
* ``jacobians(t) -> (K, C)``: ``K = -d forces / d positions``, ``C = -d forces / d velocities``
  (dense arrays; an approximate K only slows Newton down, the residual stays exact).

A cable end node is then a :class:`~moorfsi.bodies.rigid_body.ComponentPoint` (the three
DOF indices holding the node position, e.g. ``6 i .. 6 i + 2`` for gradient-deficient ANCF)
and a fairlead is ``PointJoint(ComponentPoint(cable, dofs), BodyPoint(body, r))``; an
anchor is ``PointJoint(ComponentPoint(cable, dofs0), GroundPoint(anchor))``; two lines are
joined with ``PointJoint(ComponentPoint(a, ..), ComponentPoint(b, ..))``.  Joint reaction
forces (fairlead tensions) are in ``joint.reaction`` after each sub-step.
``tests/doubles.py`` has two simple components that test this path (a point mass and a
lumped-mass line).
"""

from __future__ import annotations

from typing import Mapping, Sequence

import numpy as np
import scipy.sparse
import scipy.sparse.linalg

from moorfsi import rotations
from moorfsi.bodies.rigid_body import BodyPoint, DofDamper, GroundPoint, LinearSpring, RigidBody
from moorfsi.constants import GRAVITY
from moorfsi.errors import DivergenceError


class MultibodyDivergenceError(DivergenceError):
    """A multibody step that failed (Newton did not converge, a singular system or a
    non-finite state); the system is back at ``state`` (its last good snapshot)."""


# ---------------------------------------------------------------------- joints
class PointJoint:
    """Spherical joint: two points coincide (3 position-level rows); rotation free.

    ``reaction`` is the force (N, global axes) the joint applies on ``point_a``.

    A joint can fail (a mooring line's fairlead or anchor connection letting go): it is
    released at the end of the first sub-step after which its reaction exceeds
    ``breaking_load`` (N), or at the first sub-step end at or after ``release_time`` (s),
    whichever comes first.  A released joint has no rows and no reaction; its two points
    move apart freely (a cable's end node becomes a free end).  ``broken_time`` (s) and
    ``broken_tension`` (N, the reaction of the sub-step that broke it) are None while it
    holds.  ``name`` labels it in :meth:`MultibodySystem.failures`.
    """

    def __init__(self, point_a, point_b, breaking_load: float | None = None,
                 release_time: float | None = None, name: str | None = None):
        if breaking_load is not None and not breaking_load > 0:
            raise ValueError(f"PointJoint: breaking_load must be > 0 N, got {breaking_load!r}")
        if release_time is not None and not release_time >= 0:
            raise ValueError(f"PointJoint: release_time must be >= 0 s, got {release_time!r}")
        self.points = (point_a, point_b)
        self.reaction = np.zeros(3)
        self.breaking_load, self.release_time, self.name = breaking_load, release_time, name
        self.broken_time: float | None = None
        self.broken_tension: float | None = None
        self.broken_cause: str | None = None

    @property
    def broken(self) -> bool:
        return self.broken_time is not None

    def check_failure(self, t: float, h: float) -> bool:
        """Release the joint if its criterion is met at the end of a sub-step ending at
        ``t`` (s) of length ``h`` (s); True if it broke now."""
        if self.broken or (self.breaking_load is None and self.release_time is None):
            return False
        tension = float(np.linalg.norm(self.reaction))
        overloaded = self.breaking_load is not None and tension > self.breaking_load
        timed = self.release_time is not None and t >= self.release_time - 1e-9 * h
        if not (overloaded or timed):
            return False
        self.broken_time, self.broken_tension = float(t), tension
        self.broken_cause = "breaking_load" if overloaded else "failure_time"
        self.reaction = np.zeros(3)
        return True

    def failure(self) -> dict | None:
        """What broke it (None while it holds): name, time (s), tension (N), cause
        ("breaking_load" or "failure_time")."""
        if not self.broken:
            return None
        return {"name": self.name, "time_s": self.broken_time, "tension_N": self.broken_tension,
                "cause": self.broken_cause, "breaking_load_N": self.breaking_load,
                "failure_time_s": self.release_time}

    def rows(self, t):
        a, b = self.points
        gap = a.position(t) - b.position(t)
        return [(a, a.jacobian(), 1.0), (b, b.jacobian(), -1.0)], gap, "position"

    def set_impulse(self, impulse, h):
        self.reaction = impulse / h


class HingeJoint:
    """Revolute joint: a point of ``body_a`` coincides with a point of ``body_b`` (or the
    ground) and the relative rotation is only about ``axis`` (global axes at set-up,
    then fixed in ``body_a``).  The axis rows are velocity-level for a hinge to the ground
    (exact there) and position-level between two bodies (:meth:`misalignment` = 0 at the
    end of each step, so the alignment cannot drift).  Rows that repeat a body's DOF locks
    (a 2D hinge) are accepted; the impulse is then shared between them.
    """

    def __init__(self, body_a: RigidBody, point, axis, body_b: RigidBody | None = None):
        point = np.asarray(point, dtype=float)
        axis = np.asarray(axis, dtype=float)
        if np.linalg.norm(axis) == 0:
            raise ValueError("hinge axis must be a non-zero vector")
        axis = axis / np.linalg.norm(axis)
        self.body_a, self.body_b = body_a, body_b
        self.point_joint = PointJoint(BodyPoint.at_global(body_a, point),
                                      GroundPoint(point) if body_b is None
                                      else BodyPoint.at_global(body_b, point))
        helper = np.eye(3)[np.argmin(np.abs(axis))]
        n1 = np.cross(axis, helper)
        n1 /= np.linalg.norm(n1)
        n2 = np.cross(axis, n1)
        self.normals_body = np.stack([n1, n2]) @ body_a.rotation()      # rows, body-a axes
        self.reference = self._relative_orientation()
        self.reaction = np.zeros(3)
        self.reaction_moment = np.zeros(2)

    def rows(self, t):
        entries, gap, _ = self.point_joint.rows(t)
        return entries, gap, "position"

    def _relative_orientation(self):
        q_b = rotations.IDENTITY if self.body_b is None else self.body_b.orientation
        return rotations.multiply(rotations.conjugate(self.body_a.orientation), q_b)

    def misalignment(self) -> np.ndarray:
        """The rotation (rad) of body b relative to body a since set-up about the hinge's two
        normals (body-a axes): zero while the relative rotation is about the axis only."""
        change = rotations.multiply(self._relative_orientation(), rotations.conjugate(self.reference))
        return self.normals_body @ rotations.to_rotation_vector(change)

    def velocity_rows(self, t):
        normals = (self.body_a.rotation() @ self.normals_body.T).T       # global
        entries = [(self.body_a, np.hstack([np.zeros((2, 3)), normals @ self.body_a.rotation()]), 1.0)]
        if self.body_b is not None:
            entries.append((self.body_b, np.hstack([np.zeros((2, 3)), normals @ self.body_b.rotation()]), -1.0))
        return entries

    def set_impulse(self, impulse, h):
        self.reaction = impulse[:3] / h
        self.point_joint.reaction = self.reaction
        self.reaction_moment = impulse[3:] / h


DENSE_LIMIT = 200
"""Systems with at most this many unknowns are solved densely, larger ones with SuperLU."""


class _Triplets:
    """COO accumulation of square blocks (duplicates summed)."""

    def __init__(self, n):
        self.n = n
        self.rows, self.cols, self.values = [], [], []

    def add(self, rows, cols, block):
        rows, cols = np.asarray(rows), np.asarray(cols)
        if scipy.sparse.issparse(block):
            block = block.tocoo()
            self.rows.append(rows[block.row])
            self.cols.append(cols[block.col])
            self.values.append(block.data)
        else:
            block = np.asarray(block, dtype=float)
            self.rows.append(np.repeat(rows, len(cols)))
            self.cols.append(np.tile(cols, len(rows)))
            self.values.append(block.reshape(-1))

    def matrix(self):
        """Dense array up to DENSE_LIMIT unknowns (cheaper for a few bodies), else CSC."""
        if self.n <= DENSE_LIMIT:
            dense = np.zeros((self.n, self.n))
            if self.rows:
                np.add.at(dense, (np.concatenate(self.rows), np.concatenate(self.cols)),
                          np.concatenate(self.values))
            return dense
        if not self.rows:
            return scipy.sparse.csc_matrix((self.n, self.n))
        return scipy.sparse.csc_matrix((np.concatenate(self.values),
                                        (np.concatenate(self.rows), np.concatenate(self.cols))),
                                       shape=(self.n, self.n))


def _solve_saddle_point(H, G, residual, residual_c, G_force=None):
    """Solve [[H, Gf^T], [G, 0]] [dU, nu] = -[residual, residual_c] by the Schur complement
    (``Gf`` = ``G_force``, the direction of the constraint forces, default ``G``).

    The constraint block ``S = G H^-1 Gf^T`` is regularised by ``1e-12 max(diag S)``, so
    redundant but consistent constraints (e.g. a hinge-axis row that repeats a body's DOF
    lock) are accepted: they share the impulse (minimum-norm multipliers); the constraint
    error this leaves is ~1e-12 relative and is removed by the next Newton iteration.
    ``H`` is dense or sparse; sparse systems above DENSE_LIMIT unknowns use SuperLU.
    """
    n, m = H.shape[0], G.shape[0]
    G_force = G if G_force is None else G_force
    rhs = np.column_stack([-residual, G_force.T]) if m else -residual[:, None]
    try:
        if scipy.sparse.issparse(H) and n > DENSE_LIMIT:
            solved = scipy.sparse.linalg.splu(H.tocsc()).solve(rhs)
        else:
            solved = np.linalg.solve(H.toarray() if scipy.sparse.issparse(H) else H, rhs)
    except (np.linalg.LinAlgError, RuntimeError) as error:
        raise RuntimeError("singular multibody mass/stiffness matrix: a free component DOF "
                           "without mass?") from error
    free = solved[:, 0]
    if m == 0:
        return free, np.zeros(0)
    H_inv_GT = solved[:, 1:]
    # einsum, not BLAS: these products are tiny (m x n x m) and threaded BLAS on a shared
    # machine made them cost more than the sparse factorisation
    schur = np.einsum("ij,jk->ik", G, H_inv_GT)
    schur[np.diag_indices(m)] += 1e-12 * max(np.max(np.abs(np.diag(schur))), 1e-300)
    try:
        nu = np.linalg.solve(schur, residual_c + np.einsum("ij,j->i", G, free))
    except np.linalg.LinAlgError as error:
        raise RuntimeError("singular constraint system: a joint or lock acts on no free DOF") from error
    return free - np.einsum("ij,j->i", H_inv_GT, nu), nu


# ---------------------------------------------------------------------- the system
def _group_matrix(names, added_mass_global):
    """(names, the 6N x 6N matrix) checked: finite, of the bodies' size, no name twice."""
    names = list(names)
    matrix = np.asarray(added_mass_global, dtype=float)
    if matrix.shape != (6 * len(names), 6 * len(names)) or not np.all(np.isfinite(matrix)):
        raise ValueError(f"added_mass_global must be a finite {6 * len(names)}x{6 * len(names)} "
                         f"matrix for bodies {names}, got shape {matrix.shape}")
    if len(set(names)) != len(names):
        raise ValueError(f"names repeat a body: {names}")
    return names, matrix


class MultibodySystem:
    """Bodies, components, force elements and joints stepped as one implicit system.

    Parameters
    ----------
    bodies : rigid bodies (prescribed-motion bodies follow their motion, not unknowns).
    components : objects following the component protocol (module docstring).
    elements : force elements (LinearSpring, DofDamper), treated implicitly.
    joints : PointJoint, HingeJoint.
    gravity : gravitational acceleration (m/s^2) applied to the bodies.
    substeps : sub-steps per :meth:`step` (the thesis's MBD sub-stepping, dt_s = dt/substeps).
    scheme : "backward-euler" (default, the thesis's; explicit loads at the sub-step start)
        or "midpoint" (implicit mid-point rule, second order: every force, callbacks
        included, at the mid-point state; callbacks enter by fixed-point iteration).
    """

    def __init__(self, bodies: Sequence[RigidBody] = (), components: Sequence = (),
                 elements: Sequence = (), joints: Sequence = (), gravity=(0.0, 0.0, -GRAVITY),
                 substeps: int = 1, scheme: str = "backward-euler",
                 newton_tolerance: float = 1e-9, max_newton: int = 25):
        self.bodies = list(bodies)
        names = [b.name for b in self.bodies]
        if len(set(names)) != len(names):
            raise ValueError(f"body names must be unique, got {names}")
        self.components = list(components)
        self.elements = list(elements)
        self.joints = list(joints)
        self.gravity = np.asarray(gravity, dtype=float)
        if int(substeps) < 1:
            raise ValueError(f"substeps must be >= 1, got {substeps!r}")
        self.substeps = int(substeps)
        if scheme not in ("backward-euler", "midpoint"):
            raise ValueError(f"scheme must be 'backward-euler' or 'midpoint', got {scheme!r}")
        self.scheme = scheme
        self.newton_tolerance = float(newton_tolerance)
        self.max_newton = int(max_newton)
        self.time = 0.0
        self.newton_iterations = 0
        self._columns = {}
        offset = 0
        for body in self.bodies:
            if body.prescribed_motion is None:
                self._columns[id(body)] = np.arange(offset, offset + 6)
                offset += 6
        for component in self.components:
            self._columns[id(component)] = np.arange(offset, offset + component.n_dof)
            offset += component.n_dof
        self.n_unknowns = offset
        self._free_bodies = [b for b in self.bodies if b.prescribed_motion is None]
        #: the mutual blocks C_am A_kl (k != l, global axes) of a coupled stabilisation
        #: added mass (set_coupled_added_mass_estimate): {(name_k, name_l): 6x6}
        self._mutual_estimate: dict[tuple[str, str], np.ndarray] = {}
        #: the mutual blocks A_kl (k != l, global axes) of a physical added mass shared by
        #: several bodies (set_mutual_added_mass): {(name_k, name_l): 6x6}
        self._mutual_physical: dict[tuple[str, str], np.ndarray] = {}

    # -------------------------------------------------------------- public API
    def body(self, name: str) -> RigidBody:
        for body in self.bodies:
            if body.name == name:
                return body
        raise KeyError(f"no body named {name!r}; bodies: {[b.name for b in self.bodies]}")

    def set_coupled_added_mass_estimate(self, names: Sequence[str], added_mass_global,
                                        scale: float = 1.0) -> None:
        """Set the stabilisation added mass of several bodies together (beyond the thesis's
        one body, its VI.3 limitation): the 6N x 6N matrix A (global axes; body k's rows and
        columns 6k..6k+5 in the order of ``names``, each block about the bodies' CoGs; kg,
        kg m, kg m^2) of bodies that move one another's fluid.

        Each body's own block goes to ``RigidBody.set_added_mass_estimate``; the mutual
        blocks A_kl enter the system's mass matrix and the stabilisation force, so the
        step solves (M + C_am A) a(n+1) = f(n+1) + C_am A a(n) + f_e with the whole A.
        Per-body blocks alone (``RigidBody.set_added_mass_estimate`` on each) leave
        the lagged mutual reaction, which can grow (``stabilisation.lagged_radius``).
        ``scale`` is C_am (0 disables).  Prescribed bodies' mutual blocks are ignored.
        """
        names, matrix = _group_matrix(names, added_mass_global)
        if not (np.isfinite(scale) and scale >= 0):
            raise ValueError(f"added-mass scale C_am must be >= 0, got {scale!r}")
        bodies = [self.body(name) for name in names]
        self._mutual_estimate = {}
        for k, body in enumerate(bodies):
            body.set_added_mass_estimate(matrix[6 * k:6 * k + 6, 6 * k:6 * k + 6], scale)
            for l, other in enumerate(bodies):
                if l != k and scale > 0 and body.prescribed_motion is None and other.prescribed_motion is None:
                    self._mutual_estimate[(body.name, other.name)] = \
                        float(scale) * matrix[6 * k:6 * k + 6, 6 * l:6 * l + 6].copy()

    def set_mutual_added_mass(self, names: Sequence[str], added_mass_global) -> None:
        """The mutual blocks of a physical added mass that several bodies share (global
        axes, fixed in space, e.g. the infinite-frequency added mass of bodies solved
        together by potential flow): the 6N x 6N matrix in the order of ``names`` (each
        block about the bodies' CoGs; kg, kg m, kg m^2).  Its off-diagonal blocks A_kl
        enter the mass matrix, so body k feels -A_kl a_l at the new accelerations; the
        diagonal blocks are each body's own ``added_mass`` (give them to the bodies, with
        ``added_mass_frame = "global"``).  Prescribed bodies' blocks are ignored."""
        names, matrix = _group_matrix(names, added_mass_global)
        bodies = [self.body(name) for name in names]
        self._mutual_physical = {}
        for k, body in enumerate(bodies):
            for l, other in enumerate(bodies):
                if l != k and body.prescribed_motion is None and other.prescribed_motion is None:
                    self._mutual_physical[(body.name, other.name)] = \
                        matrix[6 * k:6 * k + 6, 6 * l:6 * l + 6].copy()

    def step(self, dt: float, external_forces: Mapping[str, Sequence[float]] | None = None) -> dict:
        """Advance by ``dt`` (s) in ``substeps`` sub-steps and return the new state.

        ``external_forces`` maps body names to a 6-vector (global axes, moment about the
        CoG), held constant over the step: the fluid force f_f(n) of the CSS scheme.  The
        stabilisation force C_am A a(n) uses each body's mean acceleration over the
        previous step (thesis IV.17).
        """
        if not (np.isfinite(dt) and dt > 0):
            raise ValueError(f"dt must be > 0, got {dt!r}")
        external = {}
        for name, force in (external_forces or {}).items():
            self.body(name)
            force = np.asarray(force, dtype=float)
            if force.shape != (6,) or not np.all(np.isfinite(force)):
                raise ValueError(f"external force on {name!r} must be 6 finite numbers, got {force!r}")
            external[name] = force
        start_velocity = {b.name: np.concatenate([b.velocity, b.angular_velocity]) for b in self.bodies}
        correction = {b.name: b.stabilisation_added_mass_global() @ b.acceleration
                      for b in self._free_bodies}
        for (name, other), block in self._mutual_estimate.items():
            correction[name] = correction[name] + block @ self.body(other).acceleration
        h = dt / self.substeps
        good = self.snapshot()
        try:
            for _ in range(self.substeps):
                self._substep(h, external, correction)
                self.time += h
                for joint in self.joints:
                    if hasattr(joint, "check_failure"):
                        joint.check_failure(self.time, h)
                if not self._state_is_finite():
                    raise FloatingPointError(f"non-finite body or component state at t = {self.time:.6g} s")
        except (RuntimeError, FloatingPointError, np.linalg.LinAlgError) as error:
            if isinstance(error, DivergenceError):
                raise
            self.restore(good)
            raise MultibodyDivergenceError(
                f"multibody step from t = {good['time']:.6g} s failed: {error}", state=good,
                time=good["time"], diagnosis="try a smaller time step, more sub-steps, or check "
                "the joints and the free DOFs") from error
        for body in self.bodies:
            end = np.concatenate([body.velocity, body.angular_velocity])
            body.acceleration = (end - start_velocity[body.name]) / dt
        return self.state()

    def state(self) -> dict:
        """``{"time": t, body name: {position, orientation, velocity, angular_velocity,
        acceleration}}`` (global axes; copies)."""
        out = {"time": self.time}
        for b in self.bodies:
            out[b.name] = {"position": b.position.copy(), "orientation": b.orientation.copy(),
                           "velocity": b.velocity.copy(), "angular_velocity": b.angular_velocity,
                           "acceleration": b.acceleration.copy()}
        return out

    def steps(self, dt: float, t_end: float | None = None, external_forces=None):
        """Step by ``dt`` (s) until ``t_end`` (forever when None), yielding :meth:`state`
        after every step.  ``external_forces`` as for :meth:`step`."""
        while t_end is None or self.time < t_end - 1e-9 * dt:
            yield self.step(dt, external_forces)

    def snapshot(self) -> dict:
        """The whole state (copies; plain arrays and floats): bodies, components, joint
        reactions, time.  :meth:`restore` of it continues bit for bit."""
        bodies = {b.name: {"position": b.position.copy(), "orientation": b.orientation.copy(),
                           "velocity": b.velocity.copy(),
                           "angular_velocity_body": b.angular_velocity_body.copy(),
                           "acceleration": b.acceleration.copy()} for b in self.bodies}
        components = {str(k): {"positions": np.array(c.positions, dtype=float),
                               "velocities": np.array(c.velocities, dtype=float)}
                      for k, c in enumerate(self.components)}
        joints = {str(k): {name: np.array(getattr(joint, name), dtype=float)
                           for name in ("reaction", "reaction_moment") if hasattr(joint, name)}
                  for k, joint in enumerate(self.joints)}
        for k, joint in enumerate(self.joints):
            if getattr(joint, "broken", False):
                joints[str(k)]["broken"] = np.array([joint.broken_time, joint.broken_tension,
                                                     float(joint.broken_cause == "breaking_load")])
        return {"time": float(self.time), "newton_iterations": int(self.newton_iterations),
                "bodies": bodies, "components": components, "joints": joints}

    def restore(self, snapshot: dict) -> None:
        """Set the state from a :meth:`snapshot` of a system built the same way."""
        self.time = float(snapshot["time"])
        self.newton_iterations = int(snapshot["newton_iterations"])
        for body in self.bodies:
            saved = snapshot["bodies"][body.name]
            for name in ("position", "orientation", "velocity", "angular_velocity_body",
                         "acceleration"):
                setattr(body, name, np.array(saved[name], dtype=float))
        for k, component in enumerate(self.components):
            saved = snapshot["components"][str(k)]
            component.positions = np.array(saved["positions"], dtype=float)
            component.velocities = np.array(saved["velocities"], dtype=float)
        for k, joint in enumerate(self.joints):
            saved = dict(snapshot["joints"][str(k)])
            broken = saved.pop("broken", None)
            for name, value in saved.items():
                setattr(joint, name, np.array(value, dtype=float))
            if hasattr(joint, "broken_time"):
                joint.broken_time, joint.broken_tension, joint.broken_cause = (None, None, None) \
                    if broken is None else (float(broken[0]), float(broken[1]),
                                            "breaking_load" if broken[2] else "failure_time")

    def failures(self) -> list[dict]:
        """The joints released so far (:meth:`PointJoint.failure`), in order of time."""
        found = [joint.failure() for joint in self.joints if getattr(joint, "broken", False)]
        return sorted(found, key=lambda failure: failure["time_s"])

    def _state_is_finite(self) -> bool:
        return (all(np.all(np.isfinite(b.position)) and np.all(np.isfinite(b.velocity))
                    and np.all(np.isfinite(b.orientation)) for b in self.bodies)
                and all(np.all(np.isfinite(c.positions)) for c in self.components))

    # -------------------------------------------------------------- the sub-step
    def _substep(self, h, external, correction):
        midpoint = self.scheme == "midpoint"
        t_start, t_end = self.time, self.time + h
        start = [(b.position.copy(), b.orientation.copy()) for b in self._free_bodies]
        start_components = [c.positions.copy() for c in self.components]
        mass = self._mass_matrix()
        if not midpoint:
            loads = self._body_loads(t_start, external, correction)
            # constraint forces act along the start-of-step Jacobian (SHAKE-like): with the
            # end-of-step one the scheme would dissipate constrained motion
            G_force = self._constraints(t_start, self._gather_velocities(), h)[0]
        U0 = self._gather_velocities()
        U = U0.copy()
        impulse = None
        for iteration in range(1, self.max_newton + 1):
            if midpoint:
                # forces at the mid-point state, constraints at the end state
                U_mid = 0.5 * (U0 + U)
                self._set_trial(U_mid, U_mid, 0.5 * h, start, start_components, t_start + 0.5 * h)
                loads = self._body_loads(t_start + 0.5 * h, external, correction)
                if iteration > 1 and self._orientation_dependent_mass:
                    mass = self._mass_matrix()              # added mass at the mid-point pose
                force, stiffness, damping = self._implicit_forces(t_start + 0.5 * h)
                G_force = self._constraints(t_start + 0.5 * h, U_mid, h)[0]
                self._set_trial(U, U_mid, h, start, start_components, t_end)
                H = mass + 0.5 * h * damping + 0.25 * h * h * stiffness
                G, residual_c, joint_slices = self._constraints(t_end, U, 0.5 * h)
            else:
                self._set_trial(U, U, h, start, start_components, t_end)
                force, stiffness, damping = self._implicit_forces(t_end)
                H = mass + h * damping + h * h * stiffness
                G, residual_c, joint_slices = self._constraints(t_end, U, h)
            if impulse is None:
                impulse = np.zeros(len(residual_c))
            residual = mass @ (U - U0) - h * (loads + force) - np.einsum("ij,i->j", G_force, impulse)
            dU, nu = _solve_saddle_point(H, G, residual, residual_c, G_force)
            U += dU
            impulse -= nu
            scale = 1.0 + np.max(np.abs(U), initial=0.0)
            if np.max(np.abs(dU), initial=0.0) <= self.newton_tolerance * scale and iteration > 1:
                break
        else:
            raise RuntimeError(f"multibody Newton did not converge in {self.max_newton} iterations "
                               f"(last |dU| = {np.max(np.abs(dU)):.3e})")
        self.newton_iterations = iteration
        advance = 0.5 * (U0 + U) if midpoint else U
        if midpoint and len(residual_c):
            # project the end velocity onto the constraint tangent (G U = 0): with position
            # constraints alone the mid-point end velocity oscillates about it
            self._set_trial(U, advance, h, start, start_components, t_end)
            G = self._constraints(t_end, U, h)[0]
            dU, nu = _solve_saddle_point(mass, G, np.zeros_like(U), G @ U)
            U = U + dU
            impulse -= nu
        self._set_trial(U, advance, h, start, start_components, t_end)
        for joint, rows in joint_slices:
            joint.set_impulse(impulse[rows], h)

    def _mass_matrix(self):
        """Mass matrix of all unknowns at the current state (bodies rotate their added mass)."""
        triplets = _Triplets(self.n_unknowns)
        for body in self._free_bodies:
            cols = self._columns[id(body)]
            triplets.add(cols, cols, body.mass_matrix())
        mutual = list(self._mutual_estimate.items()) + list(self._mutual_physical.items())
        for (name, other), block in mutual:
            body_k, body_l = self.body(name), self.body(other)
            triplets.add(self._columns[id(body_k)], self._columns[id(body_l)],
                         body_k.velocity_transform().T @ block @ body_l.velocity_transform())
        for component in self.components:
            cols = self._columns[id(component)]
            triplets.add(cols, cols, component.mass_matrix())
        return triplets.matrix()

    @property
    def _orientation_dependent_mass(self):
        return bool(self._mutual_physical) or any(
            b.added_mass is not None or b.added_mass_estimate is not None for b in self._free_bodies)

    def _body_loads(self, t, external, correction):
        """Generalised explicit loads on the free bodies at their current state: force
        callbacks, the step's external force, the stabilisation force, gravity, and the
        gyroscopic term -omega_b x I_b omega_b."""
        loads = np.zeros(self.n_unknowns)
        for body in self._free_bodies:
            load = body.callback_forces(t) + external.get(body.name, 0.0) + correction[body.name]
            load[:3] += body.mass * self.gravity
            generalized = body.global_force_to_generalized(load)
            w = body.angular_velocity_body
            generalized[3:] -= np.cross(w, body.inertia @ w)
            loads[self._columns[id(body)]] = generalized
        return loads

    # -------------------------------------------------------------- helpers
    def _gather_velocities(self):
        U = np.zeros(self.n_unknowns)
        for body in self._free_bodies:
            U[self._columns[id(body)]] = body.generalized_velocity
        for component in self.components:
            U[self._columns[id(component)]] = component.velocities
        return U

    def _set_trial(self, velocity, advance, h, start, start_components, t):
        """Trial state: velocities ``velocity``, positions advanced from the sub-step start
        over ``h`` with the velocities ``advance``; prescribed bodies at time ``t``."""
        for body, (position, orientation) in zip(self._free_bodies, start):
            cols = self._columns[id(body)]
            u, w = velocity[cols], advance[cols]
            body.velocity = u[:3].copy()
            body.angular_velocity_body = u[3:].copy()
            body.position = position + h * w[:3]
            body.orientation = rotations.integrate_body_rate(orientation, w[3:], h)
        for component, positions in zip(self.components, start_components):
            cols = self._columns[id(component)]
            component.velocities = velocity[cols].copy()
            component.positions = positions + h * advance[cols]
        for body in self.bodies:
            if body.prescribed_motion is not None:
                body._apply_prescribed(t)

    def _cols(self, owner):
        return None if owner is None else self._columns.get(id(owner))

    def _implicit_forces(self, t):
        """Implicit generalised forces and their (sparse) stiffness K and damping C."""
        n = self.n_unknowns
        force, K, C = np.zeros(n), _Triplets(n), _Triplets(n)
        for component in self.components:
            cols = self._columns[id(component)]
            force[cols] += component.forces(t)
            k, c = component.jacobians(t)
            K.add(cols, cols, k)
            C.add(cols, cols, c)
        for element in self.elements:
            if isinstance(element, LinearSpring):
                f_a, k_pt, c_pt = element.point_forces(t)
                ends = [(p, self._cols(p.owner), p.jacobian(), sign)
                        for p, sign in zip(element.points, (1.0, -1.0))]
                for point, cols, J, sign in ends:
                    if cols is not None:
                        force[cols] += sign * J.T @ f_a
                for _, cols_i, J_i, s_i in ends:
                    for _, cols_j, J_j, s_j in ends:
                        if cols_i is None or cols_j is None:
                            continue
                        K.add(cols_i, cols_j, s_i * s_j * J_i.T @ k_pt @ J_j)
                        C.add(cols_i, cols_j, s_i * s_j * J_i.T @ c_pt @ J_j)
            elif isinstance(element, DofDamper):
                cols = self._cols(element.body)
                if cols is not None:
                    i = cols[element.dof]
                    u = element.body.generalized_velocity[element.dof]
                    force[i] -= element.coefficient * u
                    C.add([i], [i], [[element.coefficient]])
            else:
                raise TypeError(f"unknown force element {element!r}")
        return force, K.matrix(), C.matrix()

    def _constraints(self, t, U, h):
        rows, values, joint_slices = [], [], []

        def add(entries, value, kind):
            block = np.zeros((len(value), self.n_unknowns))
            for point_or_body, J, sign in entries:
                owner = point_or_body.owner if hasattr(point_or_body, "owner") else point_or_body
                cols = self._cols(owner)
                if cols is not None:
                    block[:, cols] += sign * J
            rows.append(block)
            values.append(value / h if kind == "position" else block @ U)

        for body in self._free_bodies:
            J = body.point_jacobian(body.pivot_body)
            pivot = body.point_position(body.pivot_body)
            for i in np.flatnonzero(~body.free[:3]):
                add([(body, J[i:i + 1], 1.0)], np.array([pivot[i] - body.pivot_reference[i]]), "position")
            for i in np.flatnonzero(~body.free[3:]):
                e = np.zeros((1, 6))
                e[0, 3 + i] = 1.0
                add([(body, e, 1.0)], np.zeros(1), "velocity")
        for joint in self.joints:
            if getattr(joint, "broken", False):
                continue
            first = sum(len(v) for v in values)
            entries, gap, kind = joint.rows(t)
            add(entries, gap, kind)
            if isinstance(joint, HingeJoint):
                if joint.body_b is None:
                    add(joint.velocity_rows(t), np.zeros(2), "velocity")
                else:    # d(misalignment)/dt = -(rows) U: position-level, no drift
                    add(joint.velocity_rows(t), -joint.misalignment(), "position")
            joint_slices.append((joint, slice(first, sum(len(v) for v in values))))
        if not rows:
            return np.zeros((0, self.n_unknowns)), np.zeros(0), joint_slices
        return np.vstack(rows), np.concatenate(values), joint_slices
