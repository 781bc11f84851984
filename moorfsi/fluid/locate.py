"""Particle localisation: which element of the present (possibly deformed) mesh holds a point.

The thesis finds the fluid velocity at the mooring's nodes by walking through the mesh from
the element a node was in at the last step (METHODS.md, fluid-to-mooring coupling).  The
walk here is the usual barycentric one: in the current element, compute the barycentric
coordinates of the point; if one is negative the point lies beyond the face opposite that
vertex, so step to the neighbour across it (the most negative one first) and repeat.  A
point that moved a little since the last step is found in 0-2 steps.

NGSolve's own ``mesh(x, z)`` searches the UNDEFORMED mesh, so on an ALE mesh
(``mesh.SetDeformation``) it returns the element that held the point before the mesh
moved; :class:`PointLocator` works on the vertex positions of the deformed mesh
(straight-sided simplices: an order-1 deformation), and its located points evaluate any
CoefficientFunction on that mesh (:meth:`PointLocator.evaluate`).

A walk ends on the mesh boundary when the point is outside the mesh, or when a hole (a
body) lies between the start and the point; such points are looked for among all elements
(vectorised), so the answer does not depend on the start.  On a distributed mesh (MPI)
each process locates in its own piece (rank 0's holds no element: nothing found there);
``moorfsi.fluid.probes`` reduces the values over the processes.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import ngsolve

from moorfsi.fluid import mesh_quality

#: a point counts as inside an element when no barycentric coordinate is below -TOLERANCE
TOLERANCE = 1e-10


@dataclass
class Location:
    """Where points are: ``elements`` (n,) element numbers (-1: outside the mesh),
    ``barycentric`` (n, dim + 1) coordinates in them (NGSolve's vertex order),
    ``walk_steps`` (n,) the steps each walk took (-1: found by the search of all elements)."""

    elements: np.ndarray
    barycentric: np.ndarray
    walk_steps: np.ndarray

    @property
    def found(self) -> np.ndarray:
        return self.elements >= 0


def face_neighbours(elements: np.ndarray) -> np.ndarray:
    """(n_elements, dim + 1): the element across the face opposite each local vertex, -1
    on the boundary.  ``elements``: (n_elements, dim + 1) vertex numbers of a conforming
    simplex mesh."""
    elements = np.asarray(elements)
    n, corners = elements.shape
    faces = []
    for k in range(corners):
        faces.append(np.sort(np.delete(elements, k, axis=1), axis=1))
    faces = np.concatenate(faces).astype(np.int64)      # face of (element e, vertex k) at k*n + e
    owner = np.tile(np.arange(n), corners)
    # one integer key per face (its sorted vertex numbers in base n_vertices): a 1D sort
    # instead of np.unique over rows (8x faster on 1M tetrahedra)
    base = int(faces.max()) + 1
    if base ** faces.shape[1] >= 2 ** 63:
        raise ValueError(f"face_neighbours: {base} vertices is too many for int64 face keys")
    key = faces[:, 0].copy()
    for column in range(1, faces.shape[1]):
        key = key * base + faces[:, column]
    order = np.argsort(key, kind="stable")
    sorted_key = key[order]
    same = sorted_key[1:] == sorted_key[:-1]
    if np.any(same[1:] & same[:-1]):
        raise ValueError("face_neighbours: a face is shared by more than two elements (not a conforming mesh)")
    neighbours = np.full(n * corners, -1, dtype=np.int64)
    pair = np.nonzero(same)[0]
    first, second = order[pair], order[pair + 1]
    neighbours[first] = owner[second]
    neighbours[second] = owner[first]
    return neighbours.reshape(corners, n).T.copy()


def barycentric_coordinates(vertices: np.ndarray, points: np.ndarray) -> np.ndarray:
    """Barycentric coordinates (n, dim + 1) of ``points`` (n, dim) in the simplices
    ``vertices`` (n, dim + 1, dim), in the simplex's vertex order (the last one is
    1 - the others)."""
    last = vertices[:, -1, :]
    matrix = np.transpose(vertices[:, :-1, :] - last[:, None, :], (0, 2, 1))   # columns P_i - P_last
    first = np.linalg.solve(matrix, (points - last)[..., None])[..., 0]
    return np.column_stack([first, 1.0 - first.sum(axis=1)])


class PointLocator:
    """Locate points in ``mesh`` as moved by ``deformation`` (an order-1 vector H1
    GridFunction, the ALE mesh displacement, m; None: the mesh as it is).

    ``locate(points, start)`` walks from ``start`` (element numbers, e.g. the last
    location's) or, without one, from the element whose centroid is nearest.
    """

    def __init__(self, mesh: ngsolve.Mesh, deformation: ngsolve.GridFunction | None = None):
        self.mesh, self.dim, self.deformation = mesh, mesh.dim, deformation
        self._initial_points, self.elements = mesh_quality.mesh_points_and_elements(mesh)
        self.empty = len(self.elements) == 0     # rank 0 of a distributed mesh holds no element
        self.neighbours = face_neighbours(self.elements) if not self.empty else self.elements
        self._centroid_tree = None
        # the NGSolve MeshPoint record of this mesh, to build located points from
        self._template = None if self.empty else \
            mesh(*[np.array([c]) for c in self._initial_points[self.elements[0]].mean(axis=0)])

    def vertex_coordinates(self) -> np.ndarray:
        """Present vertex positions (n_vertices, dim), m."""
        if self.deformation is None:
            return self._initial_points
        return self._initial_points + mesh_quality.vertex_displacements(self.deformation)

    def locate(self, points, start=None, max_steps: int = 200) -> Location:
        """The elements of the present mesh that hold ``points`` (n, dim), m."""
        points = np.atleast_2d(np.asarray(points, dtype=float))
        if points.shape[1] != self.dim:
            raise ValueError(f"PointLocator.locate: points need {self.dim} coordinates, got shape {points.shape}")
        if self.empty:
            return Location(np.full(len(points), -1, dtype=np.int64), np.zeros((len(points), self.dim + 1)),
                            np.full(len(points), -1, dtype=np.int64))
        coordinates = self.vertex_coordinates()
        if start is None:
            current = self._nearest_centroid(coordinates, points)
        else:
            current = np.asarray(start, dtype=np.int64).copy()
            lost = current < 0
            if lost.any():
                current[lost] = self._nearest_centroid(coordinates, points[lost])
        count = len(points)
        barycentric = np.zeros((count, self.dim + 1))
        steps = np.zeros(count, dtype=np.int64)
        active = np.arange(count)
        stuck = []
        for step in range(max_steps + 1):
            if not len(active):
                break
            weights = barycentric_coordinates(coordinates[self.elements[current[active]]], points[active])
            barycentric[active] = weights
            worst = np.argmin(weights, axis=1)
            inside = weights[np.arange(len(active)), worst] >= -TOLERANCE
            leaving = active[~inside]
            across = self.neighbours[current[leaving], worst[~inside]]
            boundary = across < 0
            stuck.append(leaving[boundary])
            moving = leaving[~boundary]
            current[moving] = across[~boundary]
            steps[moving] += 1
            active = moving
        stuck.append(active)            # walks longer than max_steps
        stuck = np.concatenate(stuck)
        if len(stuck):
            found, weights = self._search_all(coordinates, points[stuck])
            current[stuck] = found
            barycentric[stuck] = weights
            steps[stuck] = -1
        return Location(current, barycentric, steps)

    def _nearest_centroid(self, coordinates, points) -> np.ndarray:
        """The element whose centroid is nearest to each point (a k-d tree of the present
        centroids; kept while the mesh does not move)."""
        from scipy.spatial import cKDTree

        if self.deformation is not None or self._centroid_tree is None:
            self._centroid_tree = cKDTree(coordinates[self.elements].mean(axis=1))
        return self._centroid_tree.query(points)[1].astype(np.int64)

    def _search_all(self, coordinates, points) -> tuple[np.ndarray, np.ndarray]:
        """For each point the element whose smallest barycentric coordinate is largest (-1
        where even that one is below -TOLERANCE: outside the mesh)."""
        vertices = coordinates[self.elements]
        # only elements whose bounding box (padded far beyond the barycentric tolerance)
        # holds the point can hold it: the same answer as testing all, without the cost
        # (on a piece of a distributed mesh most points are someone else's)
        lower, upper = vertices.min(axis=1), vertices.max(axis=1)
        pad = 1e-8 * (upper - lower).max(axis=1, keepdims=True)
        lower, upper = lower - pad, upper + pad
        elements = np.full(len(points), -1, dtype=np.int64)
        weights = np.zeros((len(points), self.dim + 1))
        for i, point in enumerate(points):
            candidates = np.nonzero(np.all((lower <= point) & (point <= upper), axis=1))[0]
            if not len(candidates):
                continue
            all_weights = barycentric_coordinates(vertices[candidates],
                                                  np.broadcast_to(point, (len(candidates), self.dim)))
            best = int(np.argmax(all_weights.min(axis=1)))
            if all_weights[best].min() >= -TOLERANCE:
                elements[i], weights[i] = candidates[best], all_weights[best]
        return elements, weights

    def mesh_points(self, location: Location):
        """NGSolve MeshPoints (a structured array) of the found points, for
        ``field(mesh_points)``: element number and reference coordinates (the first dim
        barycentric coordinates, NGSolve's reference-element convention)."""
        found = location.found
        records = np.repeat(self._template, int(found.sum()))
        records["nr"] = location.elements[found]
        for axis, name in enumerate("xyz"[:self.dim]):
            records[name] = location.barycentric[found, axis]
        if self.dim == 2:
            records["z"] = 0.0
        return records

    def evaluate(self, field, location: Location) -> np.ndarray:
        """Values of a CoefficientFunction at located points: (n,) or (n, field.dim); nan
        for points outside the mesh."""
        width = field.dim if hasattr(field, "dim") else 1
        values = np.full((len(location.elements), width), np.nan)
        if location.found.any():
            values[location.found] = np.asarray(field(self.mesh_points(location))).reshape(-1, width)
        return values[:, 0] if width == 1 else values
