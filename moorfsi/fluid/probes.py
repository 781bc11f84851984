"""Gauges: point probes (pressure, velocity), free-surface elevation, water volume.

Point lookup uses NGSolve's ``mesh(x, z)``, which searches the UNDEFORMED mesh.  On a
moving (ALE) mesh give the probes the mesh ``deformation``: they then find their points on
the present mesh at every call, by the walk of :mod:`moorfsi.fluid.locate` from the
elements of the last call (on a distributed mesh, each process in its own piece).

On a distributed mesh (mpirun) each point lives on one process (or a few, on the
boundary between pieces): it is evaluated where found and the values are reduced over
all processes (``moorfsi.fluid.parallel.evaluate_at``), so every call is collective.
"""

from __future__ import annotations

import numpy as np
import ngsolve

from moorfsi.fluid import parallel


class PointProbe:
    """Value of a CoefficientFunction at fixed points.  points: (n, dim) array in m."""

    def __init__(self, mesh: ngsolve.Mesh, points, deformation: ngsolve.GridFunction | None = None):
        self.mesh = mesh
        self.points = np.atleast_2d(np.asarray(points, dtype=float))
        self._moving = _MovingPoints(mesh, self.points, deformation) if deformation is not None else None
        if self._moving is not None:
            found = self._moving.found
        else:
            self._mapped, self._found = parallel.locate(mesh, self.points)
            found = parallel.found_anywhere(self._found, mesh)
        for p, inside in zip(self.points, found):
            if not inside:
                raise ValueError(f"PointProbe: point {tuple(p)} lies outside the mesh")

    def __call__(self, field) -> np.ndarray:
        if self._moving is not None:
            return self._moving(field)
        return parallel.evaluate_at(field, self._mapped, self._found, self.mesh)


class _MovingPoints:
    """Fixed points (n, dim), m, on a moving mesh: located again at every call from the
    last call's elements (nan where a point is outside the present mesh, e.g. inside a
    body that moved over it)."""

    def __init__(self, mesh, points, deformation):
        from moorfsi.fluid.locate import PointLocator

        self.points = np.asarray(points, dtype=float)
        self.locator = PointLocator(mesh, deformation)
        self.location = self.locator.locate(self.points)
        self.found = parallel.found_anywhere(self.location.found, mesh)

    def __call__(self, field) -> np.ndarray:
        self.location = self.locator.locate(self.points, start=self.location.elements)
        values = self.locator.evaluate(field, self.location)
        return parallel.average_over_holders(values, self.location.found, self.locator.mesh)


class ElevationGauge:
    """Free-surface elevation eta (m) at horizontal positions, from the zero of phi along
    a vertical line sampled at ``samples`` points between z_bottom and z_top."""

    def __init__(self, mesh: ngsolve.Mesh, horizontal_positions, z_bottom: float, z_top: float,
                 samples: int = 200, deformation: ngsolve.GridFunction | None = None):
        self.z = np.linspace(z_bottom, z_top, samples)
        positions = np.atleast_2d(np.asarray(horizontal_positions, dtype=float).reshape(len(horizontal_positions), -1))
        self.positions = positions
        self.mesh = mesh
        points = [(*pos, zz) for pos in positions for zz in self.z]
        if deformation is not None:
            self._moving = _MovingPoints(mesh, points, deformation)
        else:
            self._moving = None
            self._lines, self._found = parallel.locate(mesh, points)

    def __call__(self, phi) -> np.ndarray:
        out = np.full(len(self.positions), np.nan)
        if self._moving is not None:
            samples = self._moving(phi)
        else:
            samples = parallel.evaluate_at(phi, self._lines, self._found, self.mesh)
        samples = np.asarray(samples).reshape(len(self.positions), -1)
        for i, values in enumerate(samples):
            change = np.nonzero((values[:-1] < 0) & (values[1:] >= 0))[0]
            if len(change):
                k = change[-1]   # highest water-to-air crossing
                t = values[k] / (values[k] - values[k + 1])
                out[i] = self.z[k] + t * (self.z[k + 1] - self.z[k])
        return out


class VerticalLineGauge:
    """Free-surface elevation (m) on the vertical mesh lines x = const of a structured
    (layered) mesh: the highest water-to-air zero of the P1 level set along the line,
    which is exact for P1 (phi is linear between the line's vertices).  ``x``: requested
    positions (m), snapped to the nearest line of vertices (``self.x`` holds the result)."""

    def __init__(self, mesh, x_positions):
        points = np.array([v.point for v in mesh.vertices])
        lines = np.unique(np.round(points[:, 0], 12))
        self.x = np.array([lines[np.argmin(np.abs(lines - x))] for x in np.atleast_1d(x_positions)])
        self._vertices, self._z = [], []
        for x in self.x:
            on_line = np.nonzero(np.abs(points[:, 0] - x) < 1e-9)[0]
            order = np.argsort(points[on_line, 1])
            self._vertices.append(on_line[order])
            self._z.append(points[on_line[order], 1])

    def __call__(self, phi) -> np.ndarray:
        values = phi.vec.FV().NumPy()
        out = np.full(len(self.x), np.nan)
        for i, (vertices, z) in enumerate(zip(self._vertices, self._z)):
            v = values[vertices]
            change = np.nonzero((v[:-1] < 0) & (v[1:] >= 0))[0]
            if len(change):
                k = change[-1]
                out[i] = z[k] + v[k] / (v[k] - v[k + 1]) * (z[k + 1] - z[k])
        return out
