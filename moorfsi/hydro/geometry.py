"""Panel meshes of a body's wetted surface from simple shape descriptions (numpy only).

A body is a list of shapes in **global axes at the body's rest pose** (m, z up, still
water at z = 0):

- :class:`Column`: a vertical axisymmetric column centred at ``(x, y)``, a stack of
  ``sections`` ``(radius, z_top, z_bottom)`` from the top down (e.g. an OC4 offset column
  with its heave plate: ``[(0.12, 0.24, -0.28), (0.24, -0.28, -0.40)]``); the profile is
  revolved into quadrilaterals (triangles at the axis), the steps between sections become
  annuli, the bottom a disk.  Only the part below z = 0 is meshed.
- :class:`Box`: a box of ``length`` (x) x ``width`` (y) x ``height`` (z) centred at
  ``centre``, its wetted sides and bottom.

:func:`wetted_mesh` returns ``(vertices, faces)`` (faces: 4 vertex indices, a triangle
repeats its last vertex), normals pointing out of the body, into the water, which is what
Capytaine expects.  Shapes must not overlap (their meshes are joined, not merged).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np


@dataclass(frozen=True)
class Column:
    sections: tuple            # ((radius, z_top, z_bottom), ...) from the top down
    x: float = 0.0
    y: float = 0.0

    def profile(self) -> list[tuple[float, float]]:
        """(r, z) points from the waterline (or the submerged top) down to the axis."""
        points = []
        for k, (radius, top, bottom) in enumerate(self.sections):
            if bottom >= top:
                raise ValueError(f"column section {k}: z_bottom {bottom} must be below z_top {top}")
            top, bottom = min(top, 0.0), min(bottom, 0.0)
            if k == 0:
                if top < 0.0:     # a submerged top: a disk from the axis
                    points.append((0.0, top))
                points.append((radius, top))
            elif points and abs(points[-1][1] - top) > 1e-12:
                raise ValueError(f"column section {k}: z_top {top} must equal the z_bottom of "
                                 "the section above")
            else:
                points.append((radius, top))
            points.append((radius, bottom))
        points.append((0.0, points[-1][1]))
        # drop repeated points (a section entirely above the water)
        clean = [points[0]]
        for p in points[1:]:
            if math.hypot(p[0] - clean[-1][0], p[1] - clean[-1][1]) > 1e-12:
                clean.append(p)
        return clean

    def volume(self) -> float:
        return sum(math.pi * r * r * (min(t, 0.0) - min(b, 0.0)) for r, t, b in self.sections)

    def waterplane(self) -> tuple[float, float, float]:
        """Waterplane area (m^2) and its second moments about x and y axes through the
        global origin (m^4)."""
        for r, t, b in self.sections:
            if t > 0.0 > b:
                area = math.pi * r * r
                own = math.pi * r ** 4 / 4
                return area, own + area * self.y ** 2, own + area * self.x ** 2
        return 0.0, 0.0, 0.0


@dataclass(frozen=True)
class Box:
    length: float
    width: float
    height: float
    centre: tuple = field(default=(0.0, 0.0, 0.0))

    def volume(self) -> float:
        top = min(self.centre[2] + self.height / 2, 0.0)
        bottom = min(self.centre[2] - self.height / 2, 0.0)
        return self.length * self.width * (top - bottom)

    def waterplane(self) -> tuple[float, float, float]:
        if not (self.centre[2] - self.height / 2 < 0.0 < self.centre[2] + self.height / 2):
            return 0.0, 0.0, 0.0
        L, W = self.length, self.width
        area = L * W
        return (area, L * W ** 3 / 12 + area * self.centre[1] ** 2,
                W * L ** 3 / 12 + area * self.centre[0] ** 2)


def _divisions(length: float, panel_size: float) -> int:
    return max(1, int(math.ceil(length / panel_size - 1e-9)))


def _column_mesh(column: Column, panel_size: float):
    profile = column.profile()
    radius_max = max(r for r, _, _ in column.sections)
    n_theta = max(8, 4 * int(math.ceil(2 * math.pi * radius_max / panel_size / 4)))
    theta = np.linspace(0.0, 2 * math.pi, n_theta, endpoint=False)
    # refine the profile
    points = [profile[0]]
    for (r0, z0), (r1, z1) in zip(profile[:-1], profile[1:]):
        n = _divisions(math.hypot(r1 - r0, z1 - z0), panel_size)
        for s in np.linspace(0, 1, n + 1)[1:]:
            points.append((r0 + s * (r1 - r0), z0 + s * (z1 - z0)))
    vertices, faces, index = [], [], {}

    def vertex(i, j):
        r, z = points[i]
        key = (i, 0) if r == 0.0 else (i, j % n_theta)
        if key not in index:
            index[key] = len(vertices)
            vertices.append((column.x + r * math.cos(theta[j % n_theta]),
                             column.y + r * math.sin(theta[j % n_theta]), z))
        return index[key]

    for i in range(len(points) - 1):
        for j in range(n_theta):
            # down the profile, then around +theta: an outward normal
            a, b = vertex(i, j), vertex(i + 1, j)
            c, d = vertex(i + 1, j + 1), vertex(i, j + 1)
            quad = [a, b, c, d]
            unique = list(dict.fromkeys(quad))
            if len(unique) < 3:
                continue
            faces.append(unique + [unique[-1]] * (4 - len(unique)))
    return np.array(vertices, float), np.array(faces, int)


def _box_mesh(box: Box, panel_size: float):
    cx, cy, cz = box.centre
    x0, x1 = cx - box.length / 2, cx + box.length / 2
    y0, y1 = cy - box.width / 2, cy + box.width / 2
    z0, z1 = cz - box.height / 2, min(cz + box.height / 2, 0.0)
    if z1 <= z0:
        raise ValueError(f"box at {box.centre} is entirely above the water")
    vertices, faces = [], []

    def patch(origin, u, v, nu, nv):
        base = len(vertices)
        for i in range(nu + 1):
            for j in range(nv + 1):
                vertices.append(origin + u * i / nu + v * j / nv)
        for i in range(nu):
            for j in range(nv):
                a = base + i * (nv + 1) + j
                faces.append([a, a + nv + 1, a + nv + 2, a + 1])

    o = np.array
    nx, ny, nz = (_divisions(d, panel_size) for d in (x1 - x0, y1 - y0, z1 - z0))
    # each patch is oriented so that u x v points out of the box
    patch(o([x0, y0, z0]), o([0, y1 - y0, 0]), o([x1 - x0, 0, 0]), ny, nx)       # bottom (-z)
    patch(o([x0, y0, z0]), o([x1 - x0, 0, 0]), o([0, 0, z1 - z0]), nx, nz)       # y0 side (-y)
    patch(o([x0, y1, z0]), o([0, 0, z1 - z0]), o([x1 - x0, 0, 0]), nz, nx)       # y1 side (+y)
    patch(o([x0, y0, z0]), o([0, 0, z1 - z0]), o([0, y1 - y0, 0]), nz, ny)       # x0 side (-x)
    patch(o([x1, y0, z0]), o([0, y1 - y0, 0]), o([0, 0, z1 - z0]), ny, nz)       # x1 side (+x)
    return np.array(vertices, float), np.array(faces, int)


def wetted_mesh(shapes, panel_size: float):
    """``(vertices (n, 3), faces (m, 4))`` of the wetted surface of ``shapes``."""
    if not panel_size > 0:
        raise ValueError(f"panel_size must be positive (m), got {panel_size!r}")
    all_vertices, all_faces, offset = [], [], 0
    for shape in shapes:
        if isinstance(shape, Column):
            v, f = _column_mesh(shape, panel_size)
        elif isinstance(shape, Box):
            v, f = _box_mesh(shape, panel_size)
        else:
            raise TypeError(f"unknown shape {shape!r}")
        all_vertices.append(v)
        all_faces.append(f + offset)
        offset += len(v)
    return np.concatenate(all_vertices), np.concatenate(all_faces)


def panel_geometry(vertices, faces):
    """Centres (m), unit normals and areas (m^2) of the panels (quads split in two)."""
    p = vertices[faces]                      # (m, 4, 3)
    t1 = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
    t2 = np.cross(p[:, 2] - p[:, 0], p[:, 3] - p[:, 0])
    a1, a2 = 0.5 * np.linalg.norm(t1, axis=1), 0.5 * np.linalg.norm(t2, axis=1)
    area = a1 + a2
    normal = t1 + t2
    normal /= np.linalg.norm(normal, axis=1)[:, None]
    c1, c2 = p[:, :3].mean(axis=1), p[:, [0, 2, 3]].mean(axis=1)
    centre = (a1[:, None] * c1 + a2[:, None] * c2) / area[:, None]
    return centre, normal, area


def mesh_volume(vertices, faces) -> float:
    """Displaced volume (m^3) of a wetted mesh closed by the waterplane: int z n_z dS
    (n out of the body; the waterplane at z = 0 adds nothing)."""
    centre, normal, area = panel_geometry(vertices, faces)
    return float(np.sum(centre[:, 2] * normal[:, 2] * area))
