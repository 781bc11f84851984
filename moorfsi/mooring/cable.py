"""Gradient-deficient ANCF cable (thesis III.4.2, METHODS.md section 10.3).

A line is a chain of cubic Hermite elements; every node carries its position ``r`` (m)
and its slope ``r' = dr/ds`` with respect to the unstretched arc length ``s`` (so
``|r'|`` is the local stretch).  Segments of different line types share their junction
node.  The equation of motion is

    M a + f_int(q, v) = f_ext(q, v, a, t)

with the consistent mass ``M``, the axial force (elastic + material damping) and optional
bending ``EI``, and external loads: submerged weight, Morison drag and added mass with
Froude-Krylov (``morison``), seabed contact and friction (``seabed``), point masses/buoys.

Conventions: node 0 is the anchor end, the last node the fairlead end; z up, still water
at z = 0.  All loads per unit unstretched length.

Coupling interface (for a rigid body joined by a spherical joint, or a larger system):
``Cable.node_position_dofs(i)`` gives the three global indices of node i's position,
``Cable.assemble(q, v, a, t, c_mass, c_damp, c_stiff)`` returns the residual and Jacobian
of all 6 n_nodes unknowns (band or scipy.sparse), and the reaction at a joined node is the
residual restricted to that node's position rows (the force the cable applies to the body
is minus that residual; see ``Cable.end_force``).  The adapter to the multibody system is
``moorfsi.bodies.cable_component.CableComponent`` (the bodies layer sits above this one).

The numba kernels read the cable through ``Cable.kernel_bundles()``: NamedTuples of its
arrays and scalars built once and rebuilt only when a parameter is reassigned.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable, NamedTuple, Sequence

import numpy as np
import scipy.sparse

from moorfsi.mooring import _cable_kernels as kern
from moorfsi.mooring.morison import FluidKinematics, still_water
from moorfsi.mooring.seabed import Seabed

GRAVITY = 9.81
WATER_DENSITY = 1025.0


@dataclass
class LineType:
    """Cross-section properties of a line segment.

    diameter: volume-equivalent (hydrodynamic) diameter d (m); drag uses d for the normal
        term and pi d for the tangential term (MoorDyn convention, docs/mooring_dynamics.md).
    mass_per_length: kg/m in air.  EA: axial stiffness (N).  EI: bending stiffness (N m^2),
        0 for chains.  damping: internal damping, tension per unit strain rate (N s).
    cd_normal, cd_tangential, ca_normal, ca_tangential: Morison coefficients (-).
    submerged_weight: N/m; when None it is (mass_per_length - rho_f pi d^2/4) g.
    no_compression: drop the elastic axial force where the strain is negative.
    """

    diameter: float
    mass_per_length: float
    EA: float
    EI: float = 0.0
    damping: float = 0.0
    cd_normal: float = 0.0
    cd_tangential: float = 0.0
    ca_normal: float = 0.0
    ca_tangential: float = 0.0
    submerged_weight: float | None = None
    no_compression: bool = False

    def __post_init__(self):
        for name in ("diameter", "mass_per_length", "EA"):
            value = getattr(self, name)
            if not np.isfinite(value) or value <= 0.0:
                raise ValueError(f"LineType.{name} must be a positive finite number, got {value!r}")
        for name in ("EI", "damping", "cd_normal", "cd_tangential", "ca_normal", "ca_tangential"):
            value = getattr(self, name)
            if not np.isfinite(value) or value < 0.0:
                raise ValueError(f"LineType.{name} must be >= 0, got {value!r}")

    def weight_in(self, fluid_density: float, gravity: float) -> float:
        """Submerged weight per unit length (N/m)."""
        if self.submerged_weight is not None:
            return float(self.submerged_weight)
        return (self.mass_per_length - fluid_density * 0.25 * np.pi * self.diameter**2) * gravity


@dataclass
class CableSegment:
    """A stretch of line of one type: unstretched length (m) and number of elements."""

    line_type: LineType
    length: float
    n_elements: int

    def __post_init__(self):
        if not np.isfinite(self.length) or self.length <= 0.0:
            raise ValueError(f"CableSegment.length must be > 0 m, got {self.length!r}")
        if int(self.n_elements) != self.n_elements or self.n_elements < 1:
            raise ValueError(f"CableSegment.n_elements must be an integer >= 1, got {self.n_elements!r}")


@dataclass
class PointLoad:
    """A clump weight or buoy at a node: mass (kg) and displaced volume (m^3)."""

    node: int
    mass: float = 0.0
    volume: float = 0.0


class PrescribedMotion:
    """Position of a node as a function of time, with velocity and acceleration.

    Build with ``PrescribedMotion.fixed(point)``, ``.from_function(f, velocity=None,
    acceleration=None)`` (f(t) -> (3,) in m; missing derivatives by central differences)
    or ``.from_table(times, positions)`` (cubic spline through the samples; held constant
    outside the table).
    """

    def __init__(self, position, velocity, acceleration):
        self.position = position
        self.velocity = velocity
        self.acceleration = acceleration

    @classmethod
    def fixed(cls, point):
        p = np.asarray(point, dtype=float).reshape(3)
        zero = np.zeros(3)
        return cls(lambda t: p.copy(), lambda t: zero.copy(), lambda t: zero.copy())

    @classmethod
    def from_function(cls, f: Callable[[float], Sequence[float]], velocity=None, acceleration=None,
                      step: float = 1e-4):
        def pos(t):
            return np.asarray(f(t), dtype=float).reshape(3)

        vel = velocity or (lambda t: (pos(t + step) - pos(t - step)) / (2 * step))
        acc = acceleration or (lambda t: (pos(t + step) - 2 * pos(t) + pos(t - step)) / step**2)
        return cls(pos, lambda t: np.asarray(vel(t), float).reshape(3),
                   lambda t: np.asarray(acc(t), float).reshape(3))

    @classmethod
    def from_table(cls, times, positions):
        from scipy.interpolate import CubicSpline

        times = np.asarray(times, dtype=float)
        positions = np.asarray(positions, dtype=float)
        if times.ndim != 1 or positions.shape != (times.size, 3) or times.size < 2:
            raise ValueError(f"from_table needs times (n,) and positions (n, 3), n >= 2; "
                             f"got {times.shape} and {positions.shape}")
        if np.any(np.diff(times) <= 0):
            raise ValueError("from_table: times must be strictly increasing")
        spline = CubicSpline(times, positions, axis=0)
        t0, t1 = times[0], times[-1]

        def clip(t):
            return min(max(t, t0), t1)

        def inside(t):
            return t0 <= t <= t1

        return cls(lambda t: spline(clip(t)),
                   lambda t: spline(t, 1) if inside(t) else np.zeros(3),
                   lambda t: spline(t, 2) if inside(t) else np.zeros(3))


class CableKernelBundles(NamedTuple):
    """What the cable kernels read of one cable (see ``Cable.kernel_bundles``)."""

    properties: kern.CableProperties
    seabed: kern.SeabedParameters
    gauss: kern.GaussRule


class Cable:
    """One mooring line of ANCF elements (multi-segment), with its loads and end conditions.

    Parameters
    ----------
    segments: CableSegment list ordered from node 0 (anchor) to the last node (fairlead).
    seabed: a ``Seabed`` or None (no contact).
    fluid_density: kg/m^3 (drag, added mass, buoyancy); 0 switches hydrodynamics off.
    gravity: m/s^2.
    kinematics: ``(points (n,3), t) -> (velocity (n,3), acceleration (n,3))``; still water
        by default.  A ``moorfsi.waves`` object with ``velocity``/``acceleration`` methods of
        ``(points, t)`` can be passed through ``morison.as_kinematics``.
    point_loads: clump weights / buoys.
    strain_measure: "engineering" (tension EA (|r'| - 1), as the catenary statics and
        MoorDyn) or "green-lagrange" (thesis III.125: EA (|r'|^2 - 1)/2 on r').
    mass_damping: mass-proportional damping (1/s), a force -mass_damping m v per unit
        length; not physical, meant for dynamic relaxation towards equilibrium.
    """

    def __init__(self, segments: Sequence[CableSegment], seabed: Seabed | None = None,
                 fluid_density: float = WATER_DENSITY, gravity: float = GRAVITY,
                 kinematics: FluidKinematics | None = None, point_loads: Sequence[PointLoad] = (),
                 strain_measure: str = "engineering", mass_damping: float = 0.0):
        if not segments:
            raise ValueError("Cable needs at least one CableSegment")
        if strain_measure not in ("engineering", "green-lagrange"):
            raise ValueError(f"strain_measure must be 'engineering' or 'green-lagrange', got {strain_measure!r}")
        self.segments = list(segments)
        self.seabed = seabed
        self.fluid_density = float(fluid_density)
        self.gravity = float(gravity)
        self.kinematics = kinematics or still_water
        self.strain_measure = strain_measure
        if not mass_damping >= 0:
            raise ValueError(f"mass_damping must be >= 0 (1/s), got {mass_damping!r}")
        self.mass_damping = float(mass_damping)
        self._strain_code = (kern.STRAIN_ENGINEERING if strain_measure == "engineering"
                             else kern.STRAIN_GREEN_LAGRANGE)
        props = []
        for seg in self.segments:
            lt = seg.line_type
            n = int(seg.n_elements)
            props.append(dict(
                length=np.full(n, seg.length / n), EA=np.full(n, lt.EA), EI=np.full(n, lt.EI),
                damping=np.full(n, lt.damping), no_compression=np.full(n, lt.no_compression),
                weight=np.full(n, lt.weight_in(self.fluid_density, self.gravity)),
                mass_per_length=np.full(n, lt.mass_per_length), diameter=np.full(n, lt.diameter),
                cd_normal=np.full(n, lt.cd_normal), cd_tangential=np.full(n, lt.cd_tangential),
                ca_normal=np.full(n, lt.ca_normal), ca_tangential=np.full(n, lt.ca_tangential)))
        for key in props[0]:
            setattr(self, key, np.ascontiguousarray(np.concatenate([p[key] for p in props])))
        self.no_compression = self.no_compression.astype(np.bool_)
        self.n_elements = self.length.size
        self.n_nodes = self.n_elements + 1
        self.n_dofs = 6 * self.n_nodes
        self.arc_length = np.concatenate([[0.0], np.cumsum(self.length)])  # unstretched, m
        self.point_mass = np.zeros(self.n_nodes)
        self.point_force = np.zeros((self.n_nodes, 3))
        for pl in point_loads:
            if not 0 <= pl.node < self.n_nodes:
                raise ValueError(f"PointLoad.node must be in 0..{self.n_nodes - 1}, got {pl.node}")
            self.point_mass[pl.node] += pl.mass
            self.point_force[pl.node, 2] += (self.fluid_density * pl.volume - pl.mass) * self.gravity
        self.contact_smoothing = 1.0
        if seabed is not None:
            if seabed.contact_smoothing is not None:
                self.contact_smoothing = float(seabed.contact_smoothing)
            else:  # a quarter of the typical static penetration w / (d k)
                pen = np.abs(self.weight) / (self.diameter * seabed.stiffness)
                self.contact_smoothing = max(0.25 * float(np.median(pen)), 1e-9)
        self.constraints: dict[int, PrescribedMotion] = {}
        self._fluid_zero = np.zeros((self.n_nodes, 3))
        self._still_fluid = kern.FluidKinematicsAtNodes(self._fluid_zero, self._fluid_zero)

    # ------------------------------------------------------------------ kernel bundles
    # attributes read by kernel_bundles(): assigning any of them drops the cached bundles
    _BUNDLE_INPUTS = frozenset((
        "length", "EA", "EI", "damping", "no_compression", "_strain_code", "weight", "mass_per_length",
        "point_mass", "point_force", "diameter", "cd_normal", "cd_tangential", "ca_normal",
        "ca_tangential", "fluid_density", "mass_damping", "seabed", "contact_smoothing"))

    def __setattr__(self, name, value):
        if name in Cable._BUNDLE_INPUTS:
            self.__dict__.pop("_kernel_bundles", None)
        object.__setattr__(self, name, value)

    def _seabed_key(self):
        sb = self.seabed
        if sb is None:
            return None
        return (sb.stiffness, sb.damping, sb.friction_axial, sb.friction_transverse, sb.friction_velocity)

    def kernel_bundles(self) -> CableKernelBundles:
        """The cable as the kernels read it: ``(properties, seabed, gauss)`` with
        ``properties`` a ``_cable_kernels.CableProperties``, ``seabed`` a
        ``SeabedParameters`` (inactive without seabed) and ``gauss`` the ``GaussRule``.

        Built on first use and kept; rebuilt when one of the cable's parameter attributes is
        reassigned or a scalar of its ``Seabed`` changes.  The bundles share the cable's
        arrays, so in-place changes of those arrays are seen without a rebuild.
        """
        cached = self.__dict__.get("_kernel_bundles")
        if cached is not None and cached[0] == self._seabed_key():
            return cached[1]
        properties = kern.CableProperties(
            element_length=self.length, EA=self.EA, EI=self.EI, damping=self.damping,
            no_compression=self.no_compression, strain_measure=int(self._strain_code), weight=self.weight,
            mass_per_length=self.mass_per_length, point_mass=self.point_mass, point_force=self.point_force,
            diameter=self.diameter, cd_normal=self.cd_normal, cd_tangential=self.cd_tangential,
            ca_normal=self.ca_normal, ca_tangential=self.ca_tangential,
            fluid_density=float(self.fluid_density), mass_damping=float(self.mass_damping))
        for name, value in zip(properties._fields, properties):
            if isinstance(value, np.ndarray) and not value.flags.c_contiguous:
                raise ValueError(f"Cable.{name} must be a C-contiguous array")
        sb = self.seabed
        if sb is None:
            seabed = kern.NO_SEABED
        else:
            seabed = kern.SeabedParameters(
                active=True, point=np.ascontiguousarray(sb.point, dtype=float),
                normal=np.ascontiguousarray(sb.normal, dtype=float), stiffness=float(sb.stiffness),
                damping=float(sb.damping), smoothing=float(self.contact_smoothing),
                friction_axial=float(sb.friction_axial), friction_transverse=float(sb.friction_transverse),
                friction_velocity=float(sb.friction_velocity))
        bundles = CableKernelBundles(properties, seabed, kern.GAUSS_RULE)
        self.__dict__["_kernel_bundles"] = (self._seabed_key(), bundles)
        return bundles

    # ------------------------------------------------------------------ ends
    def fix_node(self, node: int, point) -> None:
        """Pin node ``node`` (negative counts from the end) at ``point`` (m): an anchor."""
        self.prescribe_node(node, PrescribedMotion.fixed(point))

    def prescribe_node(self, node: int, motion: PrescribedMotion) -> None:
        """Prescribe the position of a node (a fairlead on a moving vessel). The slope stays
        free: the joint is spherical."""
        node = self._node_index(node)
        if not isinstance(motion, PrescribedMotion):
            raise TypeError(f"motion must be a PrescribedMotion, got {type(motion).__name__}")
        self.constraints[node] = motion

    def release_node(self, node: int) -> None:
        """Remove the prescribed motion of a node (e.g. to join it to a body instead)."""
        self.constraints.pop(self._node_index(node), None)

    def _node_index(self, node: int) -> int:
        idx = node + self.n_nodes if node < 0 else node
        if not 0 <= idx < self.n_nodes:
            raise ValueError(f"node must be in -{self.n_nodes}..{self.n_nodes - 1}, got {node}")
        return idx

    def node_position_dofs(self, node: int) -> np.ndarray:
        """Global indices (3,) of the position unknowns of a node."""
        i = self._node_index(node)
        return np.arange(6 * i, 6 * i + 3)

    def constrained_dofs(self) -> np.ndarray:
        return np.array(sorted(d for n in self.constraints for d in range(6 * n, 6 * n + 3)), dtype=np.int64)

    def free_dofs(self) -> np.ndarray:
        mask = np.ones(self.n_dofs, dtype=bool)
        mask[self.constrained_dofs()] = False
        return np.flatnonzero(mask)

    # ------------------------------------------------------------------ state helpers
    def state_from_points(self, points, slopes=None) -> np.ndarray:
        """Unknown vector q from node positions (n_nodes, 3) in m; slopes default to the
        chord directions scaled by the chord stretch (central differences inside)."""
        points = np.asarray(points, dtype=float)
        if points.shape != (self.n_nodes, 3):
            raise ValueError(f"points must have shape ({self.n_nodes}, 3), got {points.shape}")
        if slopes is None:
            chords = np.diff(points, axis=0) / self.length[:, None]
            slopes = np.empty_like(points)
            slopes[0] = chords[0]
            slopes[-1] = chords[-1]
            w0, w1 = self.length[1:], self.length[:-1]
            slopes[1:-1] = (chords[:-1] * w0[:, None] + chords[1:] * w1[:, None]) / (w0 + w1)[:, None]
        q = np.empty((self.n_nodes, 6))
        q[:, :3] = points
        q[:, 3:] = slopes
        return q.reshape(-1).copy()

    def straight_state(self, start, end) -> np.ndarray:
        """Nodes equidistant on the straight segment start -> end (stretched or compressed)."""
        start = np.asarray(start, float)
        end = np.asarray(end, float)
        frac = self.arc_length / self.arc_length[-1]
        points = start[None, :] + frac[:, None] * (end - start)[None, :]
        slope = (end - start) / self.arc_length[-1]
        return self.state_from_points(points, np.tile(slope, (self.n_nodes, 1)))

    @staticmethod
    def positions(q) -> np.ndarray:
        return np.asarray(q).reshape(-1, 6)[:, :3]

    @staticmethod
    def slopes(q) -> np.ndarray:
        return np.asarray(q).reshape(-1, 6)[:, 3:]

    def evaluate(self, q, arc_length) -> np.ndarray:
        """Positions (m) at unstretched arc lengths from node 0, with the ANCF shapes."""
        s = np.clip(np.asarray(arc_length, float), 0.0, self.arc_length[-1])
        element = np.clip(np.searchsorted(self.arc_length, s, side="right") - 1, 0, self.n_elements - 1)
        xi = (s - self.arc_length[element]) / self.length[element]
        return kern.evaluate_points(np.ascontiguousarray(q, dtype=float), self.length,
                                    element.astype(np.int64), xi)

    def tension(self, q) -> np.ndarray:
        """Tension (N) at the nodes (elastic part, from the nodal stretch)."""
        return kern.node_tension(np.ascontiguousarray(q, float), self.kernel_bundles().properties)

    def energy(self, q, v) -> dict:
        """Kinetic, elastic and gravity/buoyancy potential energy (J)."""
        bundles = self.kernel_bundles()
        kinetic, elastic, potential = kern.cable_energy(
            np.ascontiguousarray(q, float), np.ascontiguousarray(v, float), bundles.properties, bundles.gauss)
        return {"kinetic": kinetic, "elastic": elastic, "potential": potential,
                "total": kinetic + elastic + potential}

    # ------------------------------------------------------------------ assembly
    def fluid_at_nodes(self, q, t) -> kern.FluidKinematicsAtNodes:
        """Fluid velocity (m/s) and acceleration (m/s^2) at the node positions of ``q`` at
        time ``t`` (s): a ``FluidKinematicsAtNodes`` (a tuple ``(velocity, acceleration)``,
        both (n_nodes, 3))."""
        if self.kinematics is still_water or self.fluid_density == 0.0:
            return self._still_fluid
        u, du = self.kinematics(self.positions(q), t)
        return kern.FluidKinematicsAtNodes(np.ascontiguousarray(u, float).reshape(self.n_nodes, 3),
                                           np.ascontiguousarray(du, float).reshape(self.n_nodes, 3))

    def assemble(self, q, v, a, t, c_mass=1.0, c_damp=0.0, c_stiff=0.0, jacobian=True, sparse=False):
        """Residual R = M a + f_int - f_ext (N, all 6 n_nodes rows, no constraint forces)
        and, if asked, J = c_mass dR/da + c_damp dR/dv + c_stiff dR/dq in LAPACK band
        storage (23, n_dofs) (``sparse=True``: a scipy.sparse CSR matrix)."""
        q = np.ascontiguousarray(q, float)
        v = np.ascontiguousarray(v, float)
        a = np.ascontiguousarray(a, float)
        fluid = self.fluid_at_nodes(q, t)
        residual = np.empty(self.n_dofs)
        ab = np.zeros((2 * kern.BAND + 1, self.n_dofs))
        properties, seabed, gauss = self.kernel_bundles()
        kern.assemble_cable(q, v, a, properties, seabed, gauss, fluid, float(c_mass), float(c_damp),
                            float(c_stiff), bool(jacobian), residual, ab)
        if not jacobian:
            return residual, None
        if sparse:
            return residual, band_to_sparse(ab)
        return residual, ab

    def end_force(self, residual, node: int) -> np.ndarray:
        """Force (N, 3) the cable applies to whatever holds node ``node``: minus the
        unbalanced residual of its position rows."""
        return -residual[self.node_position_dofs(node)]


def band_to_sparse(ab: np.ndarray) -> scipy.sparse.csr_matrix:
    """Convert LAPACK band storage (2 BAND + 1, n) to a CSR matrix."""
    n = ab.shape[1]
    offsets = np.arange(kern.BAND, -kern.BAND - 1, -1)
    diagonals = []
    for row, off in enumerate(offsets):
        if off >= 0:
            diagonals.append(ab[row, off:])
        else:
            diagonals.append(ab[row, : n + off])
    return scipy.sparse.diags(diagonals, offsets, shape=(n, n), format="csr")


def catenary_state(cable: Cable, anchor, fairlead, seabed_friction: float = 0.0, n_profile: int = 4001):
    """Unknowns q on the elastic catenary between ``anchor`` and ``fairlead`` (m, 3D),
    from ``moorfsi.mooring.catenary.solve_line`` (thesis V.5.2 initialisation 3).

    The line lies in the vertical plane through both points, node 0 at the anchor.  The
    seabed is taken into account when the cable has one and the anchor lies on it.
    Positions and slopes (dr/ds, stretch included) are interpolated from a profile of
    ``n_profile`` points.  Returns (q, solution).
    """
    from moorfsi.mooring.catenary import Segment, solve_line

    anchor = np.asarray(anchor, float)
    fairlead = np.asarray(fairlead, float)
    delta = fairlead - anchor
    span_x = float(np.hypot(delta[0], delta[1]))
    span_z = float(delta[2])
    segments = [Segment(seg.length, seg.line_type.weight_in(cable.fluid_density, cable.gravity), seg.line_type.EA)
                for seg in cable.segments]
    on_seabed = cable.seabed is not None and abs(cable.seabed.height_at(anchor[0], anchor[1]) - anchor[2]) < 1e-6
    solution = solve_line(span_x, span_z, segments, seabed_friction=seabed_friction, seabed=on_seabed)
    profile = solution.profile(n_profile)
    direction = delta[:2] / span_x if span_x > 0 else np.array([1.0, 0.0])
    dx = np.gradient(profile.x, profile.arc_length)
    dz = np.gradient(profile.z, profile.arc_length)
    s = cable.arc_length
    x = np.interp(s, profile.arc_length, profile.x)
    z = np.interp(s, profile.arc_length, profile.z)
    points = np.stack([anchor[0] + direction[0] * x, anchor[1] + direction[1] * x, anchor[2] + z], axis=1)
    sx = np.interp(s, profile.arc_length, dx)
    slopes = np.stack([direction[0] * sx, direction[1] * sx, np.interp(s, profile.arc_length, dz)], axis=1)
    return cable.state_from_points(points, slopes), solution
