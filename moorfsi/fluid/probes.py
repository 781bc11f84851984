"""Gauges: point probes (pressure, velocity), free-surface elevation, water volume.

Point lookup uses NGSolve's ``mesh(x, z)``, which searches the UNDEFORMED mesh: on a
moving mesh (SetDeformation) locate points yourself.
"""

from __future__ import annotations

import numpy as np
import ngsolve


class PointProbe:
    """Value of a CoefficientFunction at fixed points.  points: (n, dim) array in m."""

    def __init__(self, mesh: ngsolve.Mesh, points):
        self.points = np.atleast_2d(np.asarray(points, dtype=float))
        self._mapped = [mesh(*p) for p in self.points]
        for p, mp in zip(self.points, self._mapped):
            if mp.nr < 0:
                raise ValueError(f"PointProbe: point {tuple(p)} lies outside the mesh")

    def __call__(self, field) -> np.ndarray:
        return np.array([field(mp) for mp in self._mapped])


class ElevationGauge:
    """Free-surface elevation eta (m) at horizontal positions, from the zero of phi along
    a vertical line sampled at ``samples`` points between z_bottom and z_top."""

    def __init__(self, mesh: ngsolve.Mesh, horizontal_positions, z_bottom: float, z_top: float,
                 samples: int = 200):
        self.z = np.linspace(z_bottom, z_top, samples)
        positions = np.atleast_2d(np.asarray(horizontal_positions, dtype=float).reshape(len(horizontal_positions), -1))
        self.positions = positions
        self._lines = []
        for pos in positions:
            self._lines.append([mesh(*pos, zz) for zz in self.z])

    def __call__(self, phi) -> np.ndarray:
        out = np.full(len(self._lines), np.nan)
        for i, line in enumerate(self._lines):
            values = np.array([phi(mp) for mp in line])
            change = np.nonzero((values[:-1] < 0) & (values[1:] >= 0))[0]
            if len(change):
                k = change[-1]   # highest water-to-air crossing
                t = values[k] / (values[k] - values[k + 1])
                out[i] = self.z[k] + t * (self.z[k + 1] - self.z[k])
        return out
