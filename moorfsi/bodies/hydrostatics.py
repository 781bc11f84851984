"""Hydrostatic force models for floating bodies (still water at z = 0, z up).

Each model is a force callback ``model(body, t) -> (Fx, Fy, Fz, Mx, My, Mz)`` (global axes,
moment about the body's CoG) giving the buoyancy only; gravity is applied by the
multibody system.  Models:

* :class:`MeshHydrostatics`: a closed triangulated surface (body axes).  The hydrostatic
  pressure ``p = -rho g z`` is integrated over the triangles clipped at z = 0; pressure is
  linear on a flat triangle, so the force and moment are **exact** for any polyhedron in
  any pose (boxes: heave, pitch, roll, any angle up to submergence of the deck).
  ``box`` and ``prism`` (a 2D section extruded over a width, e.g. a 2D case per unit
  width) build meshes.
* :class:`VerticalCylinderHydrostatics`, :class:`HorizontalCylinderHydrostatics`:
  closed-form wetted volume and centre of buoyancy, exact while the free surface cuts only
  the side wall (vertical) or while the axis stays horizontal (horizontal); otherwise they
  use a fine polygonal mesh.
* :class:`LinearHydrostatics` (defined in :mod:`moorfsi.linear_hydrostatics`, shared with
  the quasi-static mooring system): ``F = rho g V0 e_z - K (s - s0)`` from a 6x6 stiffness
  about the CoG; :meth:`LinearHydrostatics.from_waterplane` builds K from waterplane data.

``potential_energy(body)`` gives the buoyancy potential ``-rho g * integral(z dV)`` (J), so
that with gravity ``E = KE + m g z_G + potential_energy`` is conserved.
"""

from __future__ import annotations

import numpy as np

from moorfsi.constants import GRAVITY, ROUND_WATER_DENSITY
from moorfsi.linear_hydrostatics import LinearHydrostatics  # noqa: F401  (listed here with the others)


# ---------------------------------------------------------------------- meshes
def box_mesh(length: float, width: float, height: float, centre=(0.0, 0.0, 0.0)):
    """Vertices (8, 3) and outward triangles (12, 3) of a box centred at ``centre``."""
    for name, value in (("length", length), ("width", width), ("height", height)):
        if not value > 0:
            raise ValueError(f"box {name} must be > 0 m, got {value!r}")
    return prism_mesh(np.array([[-length / 2, -height / 2], [length / 2, -height / 2],
                                [length / 2, height / 2], [-length / 2, height / 2]]),
                      width, centre)


def prism_mesh(section_xz, width: float, centre=(0.0, 0.0, 0.0)):
    """Extrude a counter-clockwise (x, z) polygon over ``width`` along y (centred on y = 0).

    Returns vertices (2n, 3) and outward triangles.  The section is fanned from its first
    vertex, so it must be convex (boxes, circles, wedges).
    """
    section = np.asarray(section_xz, dtype=float)
    if section.ndim != 2 or section.shape[1] != 2 or len(section) < 3:
        raise ValueError(f"section_xz must be an (n >= 3, 2) array, got shape {section.shape}")
    x, z = section[:, 0], section[:, 1]
    if 0.5 * np.sum(x * np.roll(z, -1) - np.roll(x, -1) * z) <= 0:
        raise ValueError("section_xz must be counter-clockwise in the (x, z) plane")
    n = len(section)
    front = np.column_stack([x, np.full(n, -width / 2), z])   # y = -w/2: outward normal -y
    back = np.column_stack([x, np.full(n, width / 2), z])
    vertices = np.vstack([front, back]) + np.asarray(centre, dtype=float)
    triangles = []
    for i in range(1, n - 1):
        triangles.append([0, i, i + 1])
        triangles.append([n, n + i + 1, n + i])
    for i in range(n):
        j = (i + 1) % n
        triangles.append([i, n + i, n + j])
        triangles.append([i, n + j, j])
    triangles = np.array(triangles)
    # orient every triangle outward (the section is convex, the centroid is inside)
    centroid = vertices.mean(axis=0)
    tri = vertices[triangles]
    normal = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    inward = np.einsum("ij,ij->i", normal, tri.mean(axis=1) - centroid) < 0
    triangles[inward] = triangles[inward][:, ::-1]
    return vertices, triangles


def circle_section(radius: float, n: int = 256):
    """Counter-clockwise polygon (n, 2) inscribed in a circle (x, z)."""
    angle = np.linspace(0.0, 2 * np.pi, n, endpoint=False)
    return radius * np.column_stack([np.cos(angle), np.sin(angle)])


# ---------------------------------------------------------------------- clipping
def clip_below_waterline(triangles):
    """Parts of triangles (m, 3, 3) with z <= 0, as triangles (k, 3, 3), same orientation."""
    z = triangles[:, :, 2]
    below = z < 0.0
    count = below.sum(axis=1)
    pieces = [triangles[count == 3]]
    for n_below, odd_is_below in ((1, True), (2, False)):
        tri = triangles[count == n_below]
        if len(tri) == 0:
            continue
        flags = below[count == n_below]
        odd = np.argmax(flags if odd_is_below else ~flags, axis=1)
        order = (odd[:, None] + np.arange(3)[None, :]) % 3
        tri = np.take_along_axis(tri, order[:, :, None], axis=1)
        a, b, c = tri[:, 0], tri[:, 1], tri[:, 2]
        p_ab = a + (a[:, 2] / (a[:, 2] - b[:, 2]))[:, None] * (b - a)
        p_ac = a + (a[:, 2] / (a[:, 2] - c[:, 2]))[:, None] * (c - a)
        if odd_is_below:
            pieces.append(np.stack([a, p_ab, p_ac], axis=1))
        else:
            pieces.append(np.stack([p_ab, b, c], axis=1))
            pieces.append(np.stack([p_ab, c, p_ac], axis=1))
    return np.concatenate(pieces, axis=0) if pieces else np.zeros((0, 3, 3))


def wetted_integrals(triangles_global, reference_point, density=ROUND_WATER_DENSITY, gravity=GRAVITY):
    """Exact hydrostatic integrals over the wetted part of a closed surface.

    Returns ``(force, moment, volume, centre_of_buoyancy, first_moment_z)`` with the force
    and moment (about ``reference_point``) of the pressure ``-rho g z`` on the body,
    the displaced volume, its centroid and ``integral(z dV)``.
    """
    wet = clip_below_waterline(triangles_global)
    if len(wet) == 0:
        return np.zeros(3), np.zeros(3), 0.0, np.full(3, np.nan), 0.0
    a, b, c = wet[:, 0], wet[:, 1], wet[:, 2]
    area = 0.5 * np.cross(b - a, c - a)                  # outward normal times area
    mids = np.stack([(a + b) / 2, (b + c) / 2, (c + a) / 2], axis=1)
    pressure = -density * gravity * mids[:, :, 2]        # (k, 3), exact for quadratics
    force = -np.sum(area * pressure.mean(axis=1)[:, None], axis=0)
    lever = mids - np.asarray(reference_point)[None, None, :]
    moment = -np.sum(np.cross(lever, area[:, None, :]) * pressure[:, :, None], axis=(0, 1)) / 3
    volume = np.sum(area[:, 2] * mids[:, :, 2].mean(axis=1))
    first = np.array([np.sum(area[:, i] * (mids[:, :, i] ** 2 / 2).mean(axis=1)) for i in range(3)])
    centre = first / volume if volume > 0 else np.full(3, np.nan)
    return force, moment, volume, centre, first[2]


# ---------------------------------------------------------------------- models
class MeshHydrostatics:
    """Exact buoyancy of a closed triangulated surface given in body axes about the CoG."""

    def __init__(self, vertices, triangles, density: float = ROUND_WATER_DENSITY, gravity: float = GRAVITY):
        self.vertices = np.asarray(vertices, dtype=float)
        self.triangles = np.asarray(triangles, dtype=int)
        if self.vertices.ndim != 2 or self.vertices.shape[1] != 3:
            raise ValueError(f"vertices must be (n, 3), got shape {self.vertices.shape}")
        if self.triangles.ndim != 2 or self.triangles.shape[1] != 3 or \
                self.triangles.min() < 0 or self.triangles.max() >= len(self.vertices):
            raise ValueError("triangles must be (m, 3) indices into vertices")
        self.density, self.gravity = float(density), float(gravity)
        tri = self.vertices[self.triangles]
        enclosed = np.sum(np.cross(tri[:, 1], tri[:, 2]) * tri[:, 0]) / 6
        if enclosed <= 0:
            raise ValueError("mesh must be closed with outward-oriented triangles (volume > 0)")
        self.enclosed_volume = enclosed

    @classmethod
    def box(cls, length, width, height, centre=(0.0, 0.0, 0.0), **kwargs):
        """Box of ``length`` (x) x ``width`` (y) x ``height`` (z) m, centred at ``centre``
        relative to the CoG (body axes)."""
        return cls(*box_mesh(length, width, height, centre), **kwargs)

    @classmethod
    def prism(cls, section_xz, width, centre=(0.0, 0.0, 0.0), **kwargs):
        """2D section (x, z relative to the CoG) extruded over ``width``: a 2D body per
        ``width`` metres (use width = 1 for per-unit-width forces)."""
        return cls(*prism_mesh(section_xz, width, centre), **kwargs)

    def _global_triangles(self, body):
        vertices = body.position + self.vertices @ body.rotation().T
        return vertices[self.triangles]

    def integrals(self, body):
        return wetted_integrals(self._global_triangles(body), body.position, self.density, self.gravity)

    def __call__(self, body, t=0.0):
        force, moment, *_ = self.integrals(body)
        return np.concatenate([force, moment])

    def displaced_volume(self, body) -> float:
        return self.integrals(body)[2]

    def potential_energy(self, body) -> float:
        return -self.density * self.gravity * self.integrals(body)[4]


class _AnalyticBuoyancy:
    """Shared part: buoyancy rho g V e_z at the centre of buoyancy, or a mesh fallback."""

    def __call__(self, body, t=0.0):
        volume, centre = self._volume_centre(body)
        if volume is None:
            return self.fallback(body, t)
        force = np.array([0.0, 0.0, self.density * self.gravity * volume])
        if volume == 0.0:
            return np.zeros(6)
        return np.concatenate([force, np.cross(centre - body.position, force)])

    def potential_energy(self, body) -> float:
        volume, centre = self._volume_centre(body)
        if volume is None:
            return self.fallback.potential_energy(body)
        return 0.0 if volume == 0.0 else -self.density * self.gravity * volume * centre[2]

    def displaced_volume(self, body) -> float:
        volume, _ = self._volume_centre(body)
        return self.fallback.displaced_volume(body) if volume is None else volume


class VerticalCylinderHydrostatics(_AnalyticBuoyancy):
    """Cylinder of ``radius`` with its axis along body z, bottom at ``bottom`` and top at
    ``top`` (body z relative to the CoG, m).  Exact (closed form) while the free surface
    cuts the side wall only: volume ``pi R^2 l0`` with ``l0`` the wetted axis length, centre
    of buoyancy shifted by ``s R^2 / (4 l0)`` across and ``l0/2 + s^2 R^2 / (8 l0)`` along
    the axis, ``s`` the slope of the free surface in the section.
    """

    def __init__(self, radius, bottom, top, density=ROUND_WATER_DENSITY, gravity=GRAVITY, n_fallback=256):
        if not (radius > 0 and top > bottom):
            raise ValueError(f"need radius > 0 and top > bottom, got {radius!r}, {bottom!r}, {top!r}")
        self.radius, self.bottom, self.top = float(radius), float(bottom), float(top)
        self.density, self.gravity = float(density), float(gravity)
        section = circle_section(radius, n_fallback)
        vertices, triangles = prism_mesh(np.column_stack([section[:, 0], section[:, 1]]), top - bottom)
        # prism extrudes along y: rotate y -> z and shift to [bottom, top]
        vertices = vertices[:, [0, 2, 1]]
        vertices[:, 2] += 0.5 * (top + bottom)
        triangles = triangles[:, ::-1]   # the axis swap mirrors the mesh
        self.fallback = MeshHydrostatics(vertices, triangles, density, gravity)

    def _volume_centre(self, body):
        R = body.rotation()
        axis = R[:, 2]
        base = body.position + axis * self.bottom
        length = self.top - self.bottom
        if axis[2] <= 1e-9:
            return None, None
        across = np.array([0.0, 0.0, 1.0]) - axis[2] * axis
        sin_tilt = np.linalg.norm(across)
        direction = across / sin_tilt if sin_tilt > 1e-14 else np.zeros(3)
        wet_axis = -base[2] / axis[2]                         # wetted length on the axis
        slope = -sin_tilt / axis[2]
        low, high = wet_axis - abs(slope) * self.radius, wet_axis + abs(slope) * self.radius
        if high <= 0.0:
            return 0.0, np.full(3, np.nan)
        if low < 0.0 or high > length:
            return None, None                                 # a cap is cut: use the mesh
        volume = np.pi * self.radius ** 2 * wet_axis
        shift_across = slope * self.radius ** 2 / (4 * wet_axis)
        along = wet_axis / 2 + slope ** 2 * self.radius ** 2 / (8 * wet_axis)
        return volume, base + shift_across * direction + along * axis


class HorizontalCylinderHydrostatics(_AnalyticBuoyancy):
    """Cylinder of ``radius`` and ``length`` with its axis along body y through
    ``axis_point`` (body axes relative to the CoG).  Exact (circular segment) while the
    axis is horizontal, the case of a 2D heaving/rolling cylinder (thesis V.4.1)."""

    def __init__(self, radius, length, axis_point=(0.0, 0.0, 0.0), density=ROUND_WATER_DENSITY,
                 gravity=GRAVITY, n_fallback=256):
        if not (radius > 0 and length > 0):
            raise ValueError(f"need radius > 0 and length > 0, got {radius!r}, {length!r}")
        self.radius, self.length = float(radius), float(length)
        self.axis_point = np.asarray(axis_point, dtype=float)
        self.density, self.gravity = float(density), float(gravity)
        self.fallback = MeshHydrostatics.prism(circle_section(radius, n_fallback), length,
                                               self.axis_point, density=density, gravity=gravity)

    def _volume_centre(self, body):
        R = body.rotation()
        if abs(R[2, 1]) > 1e-9:
            return None, None
        centre = body.point_position(self.axis_point)
        d = centre[2]                                         # axis height above water
        r = self.radius
        if d >= r:
            return 0.0, np.full(3, np.nan)
        d = max(d, -r)
        area = r * r * np.arccos(d / r) - d * np.sqrt(r * r - d * d)
        drop = 2 * (r * r - d * d) ** 1.5 / (3 * area)
        return area * self.length, centre - np.array([0.0, 0.0, drop])
