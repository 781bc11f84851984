"""Test doubles for the multibody component protocol (moorfsi.bodies.multibody).

Not part of the package: the smallest components that exercise the protocol (a pendulum
bob, a lumped-mass line standing in for an ANCF cable).  Tests import them with
``from doubles import LumpedMassLine, PointMass`` (pytest puts tests/ on sys.path);
benchmarks/multibody.py puts tests/ on sys.path itself.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse

from moorfsi.bodies import ComponentPoint
from moorfsi.constants import GRAVITY


class PointMass:
    """A point mass (3 DOFs) with its weight: the smallest component (a pendulum bob)."""

    def __init__(self, name: str, mass: float, position, velocity=(0.0, 0.0, 0.0),
                 gravity=(0.0, 0.0, -GRAVITY)):
        if mass <= 0:
            raise ValueError(f"mass of PointMass {name!r} must be > 0, got {mass!r}")
        self.name, self.n_dof = name, 3
        self.mass = float(mass)
        self.positions = np.array(position, dtype=float)
        self.velocities = np.array(velocity, dtype=float)
        self.gravity = np.asarray(gravity, dtype=float)

    def mass_matrix(self):
        return self.mass * np.eye(3)

    def forces(self, t):
        return self.mass * self.gravity

    def jacobians(self, t):
        return np.zeros((3, 3)), np.zeros((3, 3))

    def point(self, node: int = 0) -> ComponentPoint:
        return ComponentPoint(self, [0, 1, 2])


class LumpedMassLine:
    """A lumped-mass line: nodes joined by linear axial springs, with wet weight per node.

    A stand-in for an ANCF cable with the same protocol (node i position = DOFs 3i..3i+2).
    ``axial_stiffness`` is EA (N); each segment has stiffness EA / L0.
    """

    def __init__(self, name: str, nodes, mass_per_length: float, axial_stiffness: float,
                 weight_per_length: float = 0.0, damping_ratio: float = 0.0,
                 rest_length_per_segment=None):
        nodes = np.asarray(nodes, dtype=float)
        if nodes.ndim != 2 or nodes.shape[1] != 3 or len(nodes) < 2:
            raise ValueError(f"nodes must be an (n >= 2, 3) array, got shape {nodes.shape}")
        self.name = name
        self.n_nodes = len(nodes)
        self.n_dof = 3 * self.n_nodes
        self.positions = nodes.reshape(-1).copy()
        self.velocities = np.zeros(self.n_dof)
        lengths = np.linalg.norm(np.diff(nodes, axis=0), axis=1)
        self.rest_lengths = lengths if rest_length_per_segment is None else \
            np.broadcast_to(np.asarray(rest_length_per_segment, float), lengths.shape).copy()
        self.segment_stiffness = axial_stiffness / self.rest_lengths
        segment_mass = mass_per_length * self.rest_lengths
        self.node_mass = np.zeros(self.n_nodes)
        self.node_mass[:-1] += 0.5 * segment_mass
        self.node_mass[1:] += 0.5 * segment_mass
        segment_weight = weight_per_length * self.rest_lengths
        self.node_weight = np.zeros(self.n_nodes)
        self.node_weight[:-1] += 0.5 * segment_weight
        self.node_weight[1:] += 0.5 * segment_weight
        # damping as a fraction of the critical damping of one segment: c = 2 z sqrt(k m)
        self.segment_damping = 2 * damping_ratio * np.sqrt(self.segment_stiffness * segment_mass)

    def node_dofs(self, node: int) -> list[int]:
        node = range(self.n_nodes)[node]
        return [3 * node, 3 * node + 1, 3 * node + 2]

    def point(self, node: int) -> ComponentPoint:
        return ComponentPoint(self, self.node_dofs(node))

    def mass_matrix(self):
        return scipy.sparse.diags(np.repeat(self.node_mass, 3)).tocsc()

    def _segments(self):
        p = self.positions.reshape(-1, 3)
        v = self.velocities.reshape(-1, 3)
        d = p[1:] - p[:-1]
        length = np.linalg.norm(d, axis=1)
        e = d / length[:, None]
        rate = np.einsum("ij,ij->i", e, v[1:] - v[:-1])
        tension = self.segment_stiffness * (length - self.rest_lengths) + self.segment_damping * rate
        return e, length, tension

    def tensions(self):
        """Segment tensions (N)."""
        return self._segments()[2]

    def forces(self, t):
        e, _, tension = self._segments()
        f = np.zeros((self.n_nodes, 3))
        f[:-1] += tension[:, None] * e
        f[1:] -= tension[:, None] * e
        f[:, 2] -= self.node_weight
        return f.reshape(-1)

    def jacobians(self, t):
        """Sparse K and C: per segment k e e^T + T/L (I - e e^T) and c e e^T, in the
        pattern [[B, -B], [-B, B]] over the segment's two nodes."""
        e, length, tension = self._segments()
        ee = np.einsum("si,sj->sij", e, e)
        eye = np.eye(3)[None]
        k_blocks = self.segment_stiffness[:, None, None] * ee + (tension / length)[:, None, None] * (eye - ee)
        c_blocks = self.segment_damping[:, None, None] * ee
        n_seg = self.n_nodes - 1
        local = np.arange(3)
        rows_i = (3 * np.arange(n_seg))[:, None, None] + local[None, :, None] + 0 * local[None, None, :]
        cols_i = (3 * np.arange(n_seg))[:, None, None] + 0 * local[None, :, None] + local[None, None, :]
        out = []
        for blocks in (k_blocks, c_blocks):
            rows = np.concatenate([rows_i, rows_i + 3, rows_i, rows_i + 3]).reshape(-1)
            cols = np.concatenate([cols_i, cols_i + 3, cols_i + 3, cols_i]).reshape(-1)
            data = np.concatenate([blocks, blocks, -blocks, -blocks]).reshape(-1)
            out.append(scipy.sparse.csc_matrix((data, (rows, cols)), shape=(self.n_dof, self.n_dof)))
        return out[0], out[1]


def boundary_vertices(mesh, name):
    """Sorted vertex numbers of the boundary ``name`` of an NGSolve mesh."""
    import ngsolve

    vertices = set()
    for element in mesh.Elements(ngsolve.BND):
        if element.mat == name:
            vertices.update(v.nr for v in element.vertices)
    return np.array(sorted(vertices))
