"""Tank geometry and meshing (Netgen OCC) for the two-phase solver.

Coordinates: x along the tank (waves travel along +x), vertical z up with the still-water
level at z = 0 and the bottom at z = -depth.  In 2D NGSolve's second coordinate ``y`` is
the vertical z; in 3D the tank spans y in [0, width] and z is vertical.

Boundaries are named ``left`` (x = 0, the wave inlet side), ``right``, ``bottom``, ``top``
(the atmosphere) and, in 3D, ``front`` (y = 0) and ``back`` (y = width).  Regions
(materials) are named after the x-zones (e.g. ``generation``, ``tank``, ``absorption``);
a horizontal band of half-width ``band_half_width`` around z = 0 is meshed with
``h_surface``, the rest with ``h_far``.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import ngsolve
from netgen.occ import Box, Glue, OCCGeometry, Pnt, WorkPlane

from moorfsi.fluid import parallel

_TOL = 1e-9


@dataclass
class Tank:
    """A rectangular tank.  All lengths in m.

    length, height: extent in x and in z (bottom to top); depth: still-water depth;
    width: extent in y (3D only, None for 2D); h_far, h_surface: element sizes away from
    and around the free surface; band_half_width: half-height of the refined band
    (default 3 h_surface); h_transition, transition_half_width: an optional slab of elements
    h_transition on each side of the band, out to |z| = transition_half_width, between the
    band and h_far (a short wave's velocity decays over 1/k below the surface: the slab
    resolves it without the band's cost, docs/fsi.md, V.4.1); zones: list
    of (name, x_start, x_end) regions, the rest of the tank is the region ``tank``.
    """

    length: float
    height: float
    depth: float
    width: float | None = None
    h_far: float = 0.01
    h_surface: float | None = None
    band_half_width: float | None = None
    zones: list[tuple[str, float, float]] = field(default_factory=list)
    h_transition: float | None = None
    transition_half_width: float | None = None

    def __post_init__(self):
        for name in ("length", "height", "depth", "h_far"):
            value = getattr(self, name)
            if not value > 0:
                raise ValueError(f"Tank.{name} must be > 0, got {value!r}")
        if not self.depth < self.height:
            raise ValueError(f"Tank.depth ({self.depth}) must be below Tank.height ({self.height})")
        if self.width is not None and not self.width > 0:
            raise ValueError(f"Tank.width must be > 0 or None (2D), got {self.width!r}")
        if self.h_surface is None:
            self.h_surface = self.h_far
        if self.band_half_width is None:
            self.band_half_width = 3.0 * self.h_surface
        if (self.h_transition is None) != (self.transition_half_width is None):
            raise ValueError("Tank.h_transition and Tank.transition_half_width go together, got "
                             f"{self.h_transition!r} and {self.transition_half_width!r}")
        if self.h_transition is not None:
            if not self.h_transition > 0:
                raise ValueError(f"Tank.h_transition must be > 0, got {self.h_transition!r}")
            if not self.transition_half_width > self.band_half_width:
                raise ValueError(f"Tank.transition_half_width ({self.transition_half_width}) must exceed "
                                 f"band_half_width ({self.band_half_width})")
        for name, x0, x1 in self.zones:
            if not (0 <= x0 < x1 <= self.length):
                raise ValueError(f"zone {name!r}: need 0 <= x_start < x_end <= length, got ({x0}, {x1})")

    @property
    def dim(self) -> int:
        return 2 if self.width is None else 3

    @property
    def z_top(self) -> float:
        return self.height - self.depth

    def x_slabs(self) -> list[tuple[str, float, float]]:
        """The x-intervals of the regions, left to right, gaps filled with ``tank``."""
        slabs, x = [], 0.0
        for name, x0, x1 in sorted(self.zones, key=lambda zone: zone[1]):
            if x0 > x + _TOL:
                slabs.append(("tank", x, x0))
            slabs.append((name, x0, x1))
            x = x1
        if x < self.length - _TOL:
            slabs.append(("tank", x, self.length))
        return slabs

    def z_slabs(self) -> list[tuple[float, float, float]]:
        """(z_start, z_end, maxh) of the horizontal slabs, bottom to top: water, the
        transition slab (if any), the refined band, the transition slab, air."""
        # (half width, size) from the surface outwards; h_far beyond the last
        layers = [(self.band_half_width, self.h_surface)]
        if self.h_transition is not None:
            layers.append((self.transition_half_width, self.h_transition))
        sizes = [size for _, size in layers] + [self.h_far]
        levels = sorted({-self.depth, self.z_top}
                        | {z for half, _ in layers for z in (-half, half) if -self.depth < z < self.z_top})
        slabs = []
        for z0, z1 in zip(levels[:-1], levels[1:]):
            middle = abs(0.5 * (z0 + z1))
            size = next((sizes[i] for i, (half, _) in enumerate(layers) if middle < half), self.h_far)
            slabs.append((z0, z1, size))
        return slabs


def _name_outer(shape, tank: Tank):
    """Name the faces/edges of one slab that lie on the tank's outer boundary."""
    vertical = 1 if tank.dim == 2 else 2
    pieces = shape.edges if tank.dim == 2 else shape.faces
    for piece in pieces:
        c = piece.center
        coords = (c.x, c.y, c.z)
        if abs(coords[vertical] + tank.depth) < _TOL:
            piece.name = "bottom"
        elif abs(coords[vertical] - tank.z_top) < _TOL:
            piece.name = "top"
        elif abs(c.x) < _TOL:
            piece.name = "left"
        elif abs(c.x - tank.length) < _TOL:
            piece.name = "right"
        elif tank.dim == 3 and abs(c.y) < _TOL:
            piece.name = "front"
        elif tank.dim == 3 and abs(c.y - tank.width) < _TOL:
            piece.name = "back"
        else:
            piece.name = "interior"


def tank_mesh(tank: Tank) -> ngsolve.Mesh:
    """Mesh the tank: named boundaries and regions, refined band at the free surface."""
    slabs = []
    for region, x0, x1 in tank.x_slabs():
        for z0, z1, maxh in tank.z_slabs():
            if tank.dim == 2:
                shape = WorkPlane().MoveTo(x0, z0).Rectangle(x1 - x0, z1 - z0).Face()
            else:
                shape = Box(Pnt(x0, 0, z0), Pnt(x1, tank.width, z1))
            shape.name = region
            shape.maxh = maxh
            _name_outer(shape, tank)
            slabs.append(shape)
    geometry = OCCGeometry(Glue(slabs), dim=tank.dim)
    # serial: the mesh; under mpirun: rank 0 meshes and distributes (moorfsi.fluid.parallel)
    return parallel.distributed_mesh(lambda: geometry.GenerateMesh(maxh=tank.h_far))
