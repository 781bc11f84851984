"""Wave generation and absorption in the two-phase tank (thesis III.2.2, III.64-65).

Relaxation zones act on the velocity as the momentum source of III.64 (assembled by
``TwoPhaseSolver`` from its ``FluidRelaxationZone`` list: -rho alpha_b alpha_0 (u - u_target))
and, optionally, on the level set: after the level-set transport of each step

    phi <- phi + w (phi_target - phi),   w = 1 - exp(-alpha_b alpha_0 dt),

the exact solution over dt of d(phi)/dt = -alpha_b alpha_0 (phi - phi_target), the same
relaxation applied to phi (as Jacobsen et al.'s waves2Foam blends the solution; the thesis
relaxes the velocity only).  Targets:

- generation zone: the wave's velocity below its surface and the signed distance
  phi_target = (z - eta(x, t)) / sqrt(1 + (d eta/dx)^2) of the wave's surface.  The air
  (``air``): ``"free"`` (default) relaxes the water only (the source is weighted by
  1 - H_eps(phi) of the solver's level set) and leaves the air to follow; ``"zero"``
  relaxes the air to rest (the target blended with H_eps(z - eta) to zero above the
  surface), ``"surface"`` to the surface velocity continued upward.  Measured on the quick
  wave tank (docs/wave_tank.md): "zero" holds the air above the generated wave still and
  the wave loses 6-10 % of its height; "surface" pushes a mean wind along the tank;
  "free" gives heights within 1 %;
- absorption zone: u = 0 and the still level phi_target = z.

Both targets are evaluated with numpy at the mesh vertices (any ``moorfsi.waves`` wave,
ramped or not) and handed to the solver as a P1 field: the level set is P1 (its DOFs are
the vertex values) and the velocity target is a P1 vector field, updated in place and
used by the solver's forms as it is.  With ``inlet=True`` (default) and a generation
zone at the left wall, the same target (its air at rest for ``air="free"``) is the
Dirichlet value of u_x on ``left`` (the wave inlet of Table III.2; the wall is otherwise
free-slip, u_x = 0, which contradicts the zone's target where the forcing is strongest);
the solver keeps the inlet's flux through its projection and adds the inflowing water to
the mass correction's target.  2D (x, z) and 3D (x, y, z) tanks; the waves' own heading
(``moorfsi.waves``) sets their direction, along +x for the inlet: in 3D the targets are the
wave's three velocity components and its elevation at each vertex's (x, y).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import ngsolve

from moorfsi.fluid import parallel
from moorfsi.fluid.twophase import FluidRelaxationZone
from moorfsi.waves.base import Wave
from moorfsi.waves.relaxation import ZONE_KINDS, blending_function


@dataclass(frozen=True)
class WaveZone:
    """A relaxation zone x_start < x < x_end (m).  ``kind``: "generation" or "absorption";
    ``boundary_side``: "left" or "right", the end with full forcing (d = 1); ``alpha_0``
    (1/s): strength, 30/T in the thesis; ``relax_level_set``: also relax phi."""

    kind: str
    x_start: float
    x_end: float
    boundary_side: str
    alpha_0: float
    relax_level_set: bool = True

    def __post_init__(self):
        if self.kind not in ZONE_KINDS:
            raise ValueError(f"WaveZone.kind must be one of {ZONE_KINDS}, got {self.kind!r}")
        if self.boundary_side not in ("left", "right"):
            raise ValueError(f"WaveZone.boundary_side must be 'left' or 'right', got {self.boundary_side!r}")
        if not self.x_start < self.x_end:
            raise ValueError(f"WaveZone: need x_start < x_end, got ({self.x_start}, {self.x_end}) m")
        if not (self.alpha_0 > 0 and math.isfinite(self.alpha_0)):
            raise ValueError(f"WaveZone.alpha_0 must be positive (1/s), got {self.alpha_0!r}")

    def scaled_distance(self, x):
        """d = 1 at the boundary side, 0 at the inner end (thesis III.65)."""
        x = np.asarray(x, dtype=float)
        length = self.x_end - self.x_start
        if self.boundary_side == "left":
            return (self.x_end - x) / length
        return (x - self.x_start) / length

    def blending(self, x):
        """alpha_b (III.65) at x, 0 outside the zone."""
        d = self.scaled_distance(x)
        return np.where((d >= 0) & (d <= 1), blending_function(d), 0.0)


def level_set_weight(alpha_b, alpha_0: float, dt: float):
    """w = 1 - exp(-alpha_b alpha_0 dt): the fraction of the way to the target per step."""
    return -np.expm1(-np.asarray(alpha_b, dtype=float) * alpha_0 * dt)


def blend(value, target, weight):
    """value + weight (target - value), elementwise."""
    value = np.asarray(value, dtype=float)
    return value + np.asarray(weight) * (np.asarray(target) - value)


def surface_signed_distance(wave: Wave | None, x, z, t, slope_step: float = 1e-4, y=None):
    """(z - eta) / sqrt(1 + |grad eta|^2) (m): the signed distance to the wave's surface to
    first order (negative in water); the still level z for ``wave=None``.  The slope by
    central differences of width 2 slope_step (m); ``y`` (3D) None: the plane y = 0 and
    eta_x only."""
    x = np.asarray(x, dtype=float)
    z = np.asarray(z, dtype=float)
    if wave is None:
        return z.copy()
    at_y = 0.0 if y is None else np.asarray(y, dtype=float)
    eta = wave.elevation(x, at_y, t)
    slope = (wave.elevation(x + slope_step, at_y, t) - wave.elevation(x - slope_step, at_y, t)) / (2 * slope_step)
    slope_squared = slope ** 2
    if y is not None:
        slope_squared = slope_squared + ((wave.elevation(x, at_y + slope_step, t)
                                          - wave.elevation(x, at_y - slope_step, t)) / (2 * slope_step)) ** 2
    return (z - eta) / np.sqrt(1.0 + slope_squared)


AIR_TARGETS = ("zero", "surface")
#: WaveMaker's treatment of the air in a generation zone: relaxed to zero, relaxed to the
#: wave's surface velocity continued upward, or not relaxed at all (the source weighted
#: by 1 - H_eps(phi); the inlet's air velocity is then zero)
AIR_MODES = ("zero", "surface", "free")


def wave_velocity_2d(wave: Wave | None, x, z, t, air: str = "zero", smoothing: float = 0.0, y=None):
    """(u_x, u_z) (m/s), shape (n, 2), or with ``y`` (3D) (u_x, u_y, u_z), shape (n, 3):
    the wave's velocity below its surface; above it (``air``) zero, or the surface velocity
    continued upward (``"surface"``).  With ``smoothing`` = eps > 0 the water and air
    values are blended with the smoothed Heaviside H_eps(z - eta) of the two-phase solver.
    Zero for ``wave=None``."""
    from moorfsi.fluid.interface import heaviside_numpy

    if air not in AIR_TARGETS:
        raise ValueError(f"air must be one of {AIR_TARGETS}, got {air!r}")
    x = np.asarray(x, dtype=float)
    z = np.asarray(z, dtype=float)
    components = [0, 2] if y is None else [0, 1, 2]
    if wave is None:
        return np.zeros(x.shape + (len(components),))
    at_y = 0.0 if y is None else np.asarray(y, dtype=float)
    eta = wave.elevation(x, at_y, t)
    velocity = wave.velocity(x, at_y, np.minimum(z, eta), t)[..., components]
    if air == "surface":
        return velocity
    if smoothing > 0:
        return velocity * (1.0 - heaviside_numpy(z - eta, smoothing))[..., None]
    return np.where((z <= eta)[..., None], velocity, 0.0)


class WaveMaker:
    """Generation and absorption zones for a 2D or 3D ``TwoPhaseSolver``.

    Build it on the mesh, pass ``relaxation_zones`` to the solver, then ``attach`` it::

        maker = WaveMaker(mesh, wave, [WaveZone("generation", 0, L, "left", 30 / T),
                                       WaveZone("absorption", 4 * L, 6 * L, "right", 30 / T)])
        solver = TwoPhaseSolver(mesh, h, relaxation_zones=maker.relaxation_zones)
        maker.attach(solver)

    ``wave``: any ``moorfsi.waves`` wave (wrap it in ``Ramp`` to start from rest).
    """

    def __init__(self, mesh: ngsolve.Mesh, wave: Wave | None, zones: list[WaveZone],
                 inlet: bool = True, air: str = "free"):
        if mesh.dim not in (2, 3):
            raise ValueError(f"WaveMaker: 2D or 3D meshes, got dimension {mesh.dim}")
        if any(zone.kind == "generation" for zone in zones) and wave is None:
            raise ValueError("WaveMaker: a generation zone needs a wave")
        self.mesh = mesh
        if air not in AIR_MODES:
            raise ValueError(f"WaveMaker.air must be one of {AIR_MODES}, got {air!r}")
        self.wave = wave
        self.air = air
        self.smoothing = 0.0    # the solver's eps, set by attach
        self._solver = None     # set by attach
        self.zones = list(zones)
        # this process's vertices (none on rank 0 of a distributed mesh)
        self.dim = mesh.dim
        points = np.array([v.point for v in mesh.vertices]).reshape(-1, self.dim)
        self.x, self.z = points[:, 0], points[:, -1]
        #: y (m) of this process's vertices in 3D, None in 2D
        self.y = points[:, 1] if self.dim == 3 else None
        x_min = parallel.global_min(self.x.min(initial=np.inf), mesh)
        self._p1 = ngsolve.VectorH1(mesh, order=1)
        self.relaxation_zones = []
        self.inlet = inlet and any(z.kind == "generation" and z.boundary_side == "left"
                                   and abs(z.x_start - x_min) < 1e-9 for z in zones)
        self._inlet_target = None
        self._inside = []      # vertex indices of each zone
        self._alpha_b = []     # blending at those vertices
        for zone in self.zones:
            inside = np.nonzero((self.x >= zone.x_start - 1e-12) & (self.x <= zone.x_end + 1e-12))[0]
            self._inside.append(inside)
            self._alpha_b.append(zone.blending(self.x[inside]))
            generation = zone.kind == "generation"
            zone_air = "surface" if air == "free" else air
            target = self._velocity_target(inside, zone_air) if generation else None
            if target is not None and self.inlet and zone.boundary_side == "left" and self._inlet_target is None:
                # free air: a field of its own, needed on the inlet wall's vertices only
                wall = inside[np.abs(self.x[inside] - x_min) < 1e-9]
                self._inlet_target = target if air != "free" else self._velocity_target(wall, "zero")
            self.relaxation_zones.append(
                FluidRelaxationZone(zone.x_start, zone.x_end, zone.boundary_side, zone.alpha_0, target,
                                    water_only=generation and air == "free"))

    def _velocity_target(self, inside: np.ndarray, air: str):
        field = ngsolve.GridFunction(self._p1)
        values = [component.vec.FV().NumPy() for component in field.components]

        last = [None]

        def target_velocity(t: float):
            if last[0] != t:   # the zone source and the inlet ask for the same time
                x, y, z = self._positions()
                velocity = wave_velocity_2d(self.wave, x[inside], z[inside], t, air, self.smoothing,
                                            y=None if y is None else y[inside])
                for k, value in enumerate(values):
                    value[inside] = velocity[:, k]
                last[0] = t
            return field
        return target_velocity

    def vertex_positions(self, solver=None) -> tuple[np.ndarray, np.ndarray]:
        """x, z (m) of this process's vertices where they are now: those of ``solver``'s
        (or the attached solver's) moved mesh, else where the mesh was made."""
        x, _, z = self._positions(solver)
        return x, z

    def _positions(self, solver=None):
        """(x, y, z) of the vertices now (y None in 2D)."""
        solver = solver if solver is not None else self._solver
        points = getattr(solver, "vertex_coordinates", None)
        if points is None:
            return self.x, self.y, self.z
        return points[:, 0], (points[:, 1] if self.dim == 3 else None), points[:, -1]

    def attach(self, solver) -> None:
        """Relax the solver's level set after each transport step (for zones with
        ``relax_level_set``).  The solver must have been built with ``relaxation_zones``."""
        if solver.relaxation_zones is not self.relaxation_zones and \
                list(solver.relaxation_zones) != self.relaxation_zones:
            raise ValueError("WaveMaker.attach: build the solver with relaxation_zones=maker.relaxation_zones")
        self.smoothing = solver.eps
        self._solver = solver
        if any(zone.relax_level_set for zone in self.zones):
            solver.level_set_hooks.append(self.relax_level_set)
        if self.inlet:
            solver.inlet_velocity = self._inlet_target

    def relax_level_set(self, solver, time: float, dt: float) -> None:
        """phi <- phi + w (phi_target - phi) at the zone vertices (P1 DOFs = vertices).

        On an ALE mesh the target and the blending are taken at the vertices' present
        positions (``solver.vertex_coordinates``): the mesh motion moves the zone's vertices
        too (up to 1.5 mm in the zones of the V.4.1 heave decay, its cylinder 25 mm down;
        docs/fsi.md), and the still level taken at their first positions was offset by that
        much, following the body."""
        phi = solver.phi.vec.FV().NumPy()
        x, y, z = self._positions(solver)
        moved = x is not self.x
        for zone, inside, alpha_b in zip(self.zones, self._inside, self._alpha_b):
            if not zone.relax_level_set:
                continue
            if moved:
                alpha_b = zone.blending(x[inside])
            wave = self.wave if zone.kind == "generation" else None
            target = surface_signed_distance(wave, x[inside], z[inside], time,
                                             y=None if y is None else y[inside])
            phi[inside] = blend(phi[inside], target, level_set_weight(alpha_b, zone.alpha_0, dt))
