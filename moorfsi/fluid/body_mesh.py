"""Fluid domains with bodies cut out (Netgen OCC), graded towards each body's wall.

A body is a closed shape in the fluid's coordinates (2D: the vertical x-z plane, NGSolve's
``y`` being z; 3D: x, y, z).  Its wall is the boundary named after the body (``body`` by
default), meshed with ``h_wall``; Netgen lets the element size grow away from it at the
rate set by ``grading`` (0.1 gives a growth of roughly 10 % per element, the thesis's
V.3.2 mesh).  The outer boundaries keep the names of ``moorfsi.fluid.mesh.tank_mesh``
(``left right bottom top``, 3D ``front back``), or ``wall`` for a box domain.

Shapes (all lengths in m, centre = (x, z) in 2D, (x, y, z) in 3D):
- ``Rectangle(centre, width, height)`` (2D), ``Box(centre, size)`` (3D);
- ``Circle(centre, radius)`` (2D), ``Cylinder(centre, radius, length, axis)`` (3D, axis
  "y" across the tank or "z" vertical);
- ``Polygon(vertices)`` (2D, counter-clockwise or not);
- ``Columns(centre, columns)`` (3D): vertical stepped columns joined into one body (a
  semi-submersible's hull; pieces that do not touch stay separate solids of the one wall);
- ``SolidFile(path, centre, scale)`` (3D): a closed surface from a file, STL (ASCII or
  binary: coplanar neighbouring triangles merge into one face, the others stay faces of
  their own, so the wall is the facets exactly) or a CAD solid (STEP, IGES, BREP), scaled
  and moved to ``centre``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import ngsolve
from netgen import occ

from moorfsi.fluid import parallel
from moorfsi.fluid.mesh import Tank, _name_outer


@dataclass(frozen=True)
class Rectangle:
    centre: tuple[float, float]
    width: float
    height: float
    dim = 2

    def shape(self):
        x, z = self.centre
        return occ.WorkPlane().MoveTo(x - self.width / 2, z - self.height / 2).Rectangle(
            self.width, self.height).Face()

    @property
    def area(self) -> float:
        return self.width * self.height


@dataclass(frozen=True)
class Circle:
    centre: tuple[float, float]
    radius: float
    dim = 2

    def shape(self):
        return occ.WorkPlane().Circle(self.centre[0], self.centre[1], self.radius).Face()


@dataclass(frozen=True)
class Polygon:
    vertices: tuple[tuple[float, float], ...]
    dim = 2

    def shape(self):
        plane = occ.WorkPlane().MoveTo(*self.vertices[0])
        for vertex in self.vertices[1:]:
            plane = plane.LineTo(*vertex)
        return plane.Close().Face()


@dataclass(frozen=True)
class Box:
    centre: tuple[float, float, float]
    size: tuple[float, float, float]
    dim = 3

    def shape(self):
        low = [c - s / 2 for c, s in zip(self.centre, self.size)]
        high = [c + s / 2 for c, s in zip(self.centre, self.size)]
        return occ.Box(occ.Pnt(*low), occ.Pnt(*high))


@dataclass(frozen=True)
class Cylinder:
    """A 3D circular cylinder of ``radius`` and ``length`` (m) centred at ``centre``, its axis
    along ``axis``: "y" (horizontal, across a tank) or "z" (vertical)."""

    centre: tuple[float, float, float]
    radius: float
    length: float
    axis: str = "y"
    dim = 3

    def shape(self):
        x, y, z = self.centre
        if self.axis == "y":
            return occ.Cylinder(occ.Pnt(x, y - self.length / 2, z), occ.Y, self.radius, self.length)
        if self.axis == "z":
            return occ.Cylinder(occ.Pnt(x, y, z - self.length / 2), occ.Z, self.radius, self.length)
        raise ValueError(f"Cylinder.axis must be 'y' or 'z', got {self.axis!r}")


@dataclass(frozen=True)
class Columns:
    """Vertical stepped columns, fused into one body: ``columns`` = (((x, y), ((radius, z_top,
    z_bottom), ...)), ...), each column's axis at (x, y) and its sections top to bottom, all
    relative to ``centre`` (m).  A semi-submersible's hull without its braces."""

    centre: tuple[float, float, float]
    columns: tuple[tuple[tuple[float, float], tuple[tuple[float, float, float], ...]], ...]
    dim = 3

    def shape(self):
        x0, y0, z0 = self.centre
        sections = [occ.Cylinder(occ.Pnt(x0 + x, y0 + y, z0 + bottom), occ.Z, radius, top - bottom)
                    for (x, y), column in self.columns for radius, top, bottom in column]
        return sections[0] if len(sections) == 1 else occ.Fuse(sections)

    def volume_below(self, level: float = 0.0) -> float:
        """m^3: the volume of the columns below z = ``level`` (fluid coordinates), the
        sections of a column taken as stacked, the columns as not overlapping."""
        z0 = self.centre[2]
        return sum(math.pi * radius**2 * max(0.0, min(z0 + top, level) - (z0 + bottom))
                   for _, column in self.columns for radius, top, bottom in column)


def read_stl(path) -> tuple[np.ndarray, np.ndarray]:
    """The triangles of an STL file, ASCII or binary: (vertices (n, 3), triangles (m, 3)
    indices), coincident corners merged (to 1e-9 of the model's size).  Raises ValueError
    for a file that is neither."""
    data = Path(path).read_bytes()
    corners = None
    if len(data) >= 84:
        count = int(np.frombuffer(data[80:84], "<u4")[0])
        if len(data) == 84 + 50 * count:
            records = np.frombuffer(data[84:], np.dtype([("normal", "<f4", 3), ("corners", "<f4", (3, 3)),
                                                         ("attribute", "<u2")]), count)
            corners = records["corners"].astype(float)
    if corners is None:
        text = data.decode("ascii", errors="replace")
        if not text.lstrip().lower().startswith("solid"):
            raise ValueError(f"{path}: not an STL file (neither binary nor ASCII 'solid ...')")
        values = [line.split()[1:4] for line in text.splitlines() if line.strip().lower().startswith("vertex")]
        if not values or len(values) % 3:
            raise ValueError(f"{path}: an ASCII STL needs three 'vertex x y z' lines per facet, "
                             f"found {len(values)} vertex lines")
        corners = np.array(values, float).reshape(-1, 3, 3)
    if len(corners) < 4:
        raise ValueError(f"{path}: {len(corners)} triangles cannot close a solid")
    points = corners.reshape(-1, 3)
    size = float(np.ptp(points, axis=0).max()) or 1.0
    keys = np.round(points / (1e-9 * size)).astype(np.int64)
    _, first, inverse = np.unique(keys, axis=0, return_index=True, return_inverse=True)
    return points[first], inverse.reshape(-1, 3)


def planar_loops(vertices: np.ndarray, triangles: np.ndarray, tolerance: float = 1e-9) -> list[list[int]]:
    """The faces of a closed triangulated surface with coplanar neighbours merged: each
    face's boundary as a vertex loop.  Triangles sharing an edge whose planes agree (unit
    normals and offsets to ``tolerance`` relative to the model's size) join one face; a face
    whose boundary is not a single loop (a hole in it) stays as its triangles.  Fewer, larger
    faces let the wall mesh ignore the file's triangulation of flat parts."""
    corners = vertices[triangles]
    normals = np.cross(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0])
    normals /= np.linalg.norm(normals, axis=1)[:, None]
    size = float(np.ptp(vertices, axis=0).max()) or 1.0
    offsets = np.einsum("ij,ij->i", normals, corners[:, 0]) / size
    parent = list(range(len(triangles)))

    def root(k):
        while parent[k] != k:
            parent[k] = parent[parent[k]]
            k = parent[k]
        return k

    by_edge: dict[tuple[int, int], list[int]] = {}
    for k, triangle in enumerate(triangles):
        for a, b in ((0, 1), (1, 2), (2, 0)):
            by_edge.setdefault(tuple(sorted((triangle[a], triangle[b]))), []).append(k)
    for first, second in by_edge.values():
        if (np.abs(normals[first] - normals[second]).max() < tolerance
                and abs(offsets[first] - offsets[second]) < tolerance):
            parent[root(first)] = root(second)
    groups: dict[int, list[int]] = {}
    for k in range(len(triangles)):
        groups.setdefault(root(k), []).append(k)
    loops = []
    for members in groups.values():
        # the group's boundary: its directed edges whose reverse is not in the group
        directed = {(int(triangles[k][a]), int(triangles[k][b])) for k in members
                    for a, b in ((0, 1), (1, 2), (2, 0))}
        following = {a: b for a, b in directed if (b, a) not in directed}
        start = next(iter(following))
        loop, vertex = [start], following[start]
        while vertex != start and len(loop) <= len(following):
            loop.append(vertex)
            vertex = following[vertex]
        if len(members) > 1 and vertex == start and len(loop) == len(following):
            loops.append(loop)
        else:
            loops += [[int(v) for v in triangles[k]] for k in members]
    return loops


@dataclass(frozen=True)
class SolidFile:
    """A closed body surface read from ``path``: STL (its triangles, coplanar neighbours
    merged, become the solid's faces: ``planar_loops``) or STEP/IGES/BREP (the CAD solid), its coordinates times ``scale`` (to m) and moved by
    ``centre`` (m: the file's origin goes there)."""

    path: str
    centre: tuple[float, float, float] = (0.0, 0.0, 0.0)
    scale: float = 1.0
    dim = 3

    def shape(self):
        path = Path(self.path)
        if path.suffix.lower() == ".stl":
            vertices, triangles = read_stl(path)
            triangles = triangles[[len(set(triangle)) == 3 for triangle in triangles]]
            edges = np.sort(triangles[:, [0, 1, 1, 2, 2, 0]].reshape(-1, 2), axis=1)
            _, uses = np.unique(edges, axis=0, return_counts=True)
            if np.any(uses != 2):
                raise ValueError(f"{path}: the surface is not closed ({int(np.sum(uses == 1))} edges belong to "
                                 f"one triangle only, {int(np.sum(uses > 2))} to more than two); a body needs "
                                 "a watertight surface")
            points = [occ.Pnt(*(self.scale * vertex + np.asarray(self.centre, float))) for vertex in vertices]
            faces = [occ.Face(occ.Wire([occ.Segment(points[a], points[b]) for a, b in zip(loop, loop[1:] + loop[:1])]))
                     for loop in planar_loops(vertices, triangles)]
            shell = occ.Sew(faces)
            if shell.type != occ.SHELL:
                raise ValueError(f"{path}: the triangles do not sew into one closed surface "
                                 f"(got a {shell.type.name.lower()}; holes or loose triangles?)")
            solid = occ.Solid(shell)
            if solid.mass < 0:             # an inward-oriented surface
                solid = occ.Solid(shell.Reversed())
            return solid
        if path.suffix.lower() in (".step", ".stp", ".iges", ".igs", ".brep"):
            shape = occ.OCCGeometry(str(path)).shape
            if not shape.solids:
                raise ValueError(f"{path}: no solid in the file")
            solid = shape.solids[0] if len(shape.solids) == 1 else occ.Fuse(list(shape.solids))
            if self.scale != 1.0:
                solid = solid.Scale(occ.Pnt(0, 0, 0), self.scale)
            return solid.Move(occ.Vec(*self.centre))
        raise ValueError(f"{path}: a body file is .stl, .step/.stp, .iges/.igs or .brep, got {path.suffix!r}")


@dataclass(frozen=True)
class BodyWall:
    """A body in the fluid mesh: its shape, the name of its wall and the wall's element
    size ``h_wall`` (m)."""

    shape: object
    name: str = "body"
    h_wall: float = 0.05


def _cut_bodies(domain, bodies: list[BodyWall], dim: int):
    for body in bodies:
        if body.shape.dim != dim:
            raise ValueError(f"body {body.name!r}: a {body.shape.dim}D shape in a {dim}D domain")
        solid = body.shape.shape()
        pieces = solid.edges if dim == 2 else solid.faces
        for piece in pieces:
            piece.name = body.name
            piece.maxh = body.h_wall
        domain = domain - solid
    return domain


def box_domain_with_bodies(lower: tuple[float, ...], upper: tuple[float, ...],
                           bodies: list[BodyWall], h_far: float,
                           grading: float = 0.1, top: str | None = None) -> ngsolve.Mesh:
    """A single-fluid box [lower, upper] (outer boundary ``wall``, region ``fluid``) with the
    bodies cut out; ``h_far`` (m) caps the element size, ``grading`` in (0, 1) sets how
    fast it grows away from the walls (Netgen's mesh grading).  ``top``: a name for the
    box's upper side (z = upper[-1]; in 2D the upper edge), e.g. a still-water plane where
    the added-mass pressure vanishes; by default it is ``wall`` as well."""
    dim = len(lower)
    if dim == 2:
        domain = occ.WorkPlane().MoveTo(*lower).Rectangle(upper[0] - lower[0],
                                                          upper[1] - lower[1]).Face()
        pieces = domain.edges
    else:
        domain = occ.Box(occ.Pnt(*lower), occ.Pnt(*upper))
        pieces = domain.faces
    for piece in pieces:
        piece.name = "wall"
    if top is not None:
        pieces.Max(occ.Y if dim == 2 else occ.Z).name = top
    domain = _cut_bodies(domain, bodies, dim)
    if dim == 2:
        domain.faces.name = "fluid"
    else:
        domain.solids.name = "fluid"
    geometry = occ.OCCGeometry(domain, dim=dim)
    return parallel.distributed_mesh(lambda: geometry.GenerateMesh(maxh=h_far, grading=grading))


def tank_mesh_with_bodies(tank: Tank, bodies: list[BodyWall], grading: float = 0.3) -> ngsolve.Mesh:
    """The two-phase tank of ``moorfsi.fluid.mesh.tank_mesh`` (regions after the x-zones,
    refined band at z = 0) with the bodies cut out."""
    slabs = []
    for region, x0, x1 in tank.x_slabs():
        for z0, z1, maxh in tank.z_slabs():
            if tank.dim == 2:
                shape = occ.WorkPlane().MoveTo(x0, z0).Rectangle(x1 - x0, z1 - z0).Face()
            else:
                shape = occ.Box(occ.Pnt(x0, 0, z0), occ.Pnt(x1, tank.width, z1))
            shape.name = region
            shape.maxh = maxh
            _name_outer(shape, tank)
            slabs.append(shape)
    domain = _cut_bodies(occ.Glue(slabs), bodies, tank.dim)
    geometry = occ.OCCGeometry(domain, dim=tank.dim)
    return parallel.distributed_mesh(lambda: geometry.GenerateMesh(maxh=tank.h_far, grading=grading))
