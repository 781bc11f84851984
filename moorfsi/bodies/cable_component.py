"""The ANCF cable (``moorfsi.mooring.cable.Cable``) as a component of the multibody system.

This adapter lives in the bodies layer because bodies sit above mooring: bodies may import
mooring, mooring never imports bodies.
"""

from __future__ import annotations

import numpy as np

from moorfsi.bodies.rigid_body import ComponentPoint
from moorfsi.mooring.cable import Cable, band_to_sparse


class CableComponent:
    """A cable in the multibody system's component protocol (``moorfsi.bodies.multibody``):
    ``name``, ``n_dof``, ``positions``/``velocities`` (the ANCF unknowns, advanced as
    ``p + h w``), ``mass_matrix()``, ``forces(t)``, ``jacobians(t) -> (K, C)``.

    The cable's own prescribed nodes are ignored here (``cable.constraints`` should be
    empty): anchors and fairleads become joints on ``point(node)``, whose DOFs are
    ``6 i .. 6 i + 2``.  Added mass acts on the acceleration, so ``mass_matrix()`` is the
    consistent structural mass plus the Morison added mass and point masses at the current
    state (constant without added mass); ``forces(t)`` is everything else (N).
    Matrices are scipy.sparse CSR when ``sparse`` is true, dense arrays otherwise.
    """

    def __init__(self, name: str, cable: Cable, q0, v0=None, sparse: bool = False):
        self.name = name
        self.cable = cable
        self.n_dof = cable.n_dofs
        self.positions = np.array(q0, dtype=float)
        self.velocities = np.zeros(self.n_dof) if v0 is None else np.array(v0, dtype=float)
        self.sparse = sparse
        self._zero = np.zeros(self.n_dof)

    def node_dofs(self, node: int) -> list[int]:
        return [int(i) for i in self.cable.node_position_dofs(node)]

    def point(self, node: int) -> ComponentPoint:
        return ComponentPoint(self, self.node_dofs(node))

    def _matrix(self, ab):
        m = band_to_sparse(ab)
        return m if self.sparse else m.toarray()

    def mass_matrix(self):
        _, ab = self.cable.assemble(self.positions, self.velocities, self._zero, 0.0, c_mass=1.0)
        return self._matrix(ab)

    def forces(self, t):
        r, _ = self.cable.assemble(self.positions, self.velocities, self._zero, t, jacobian=False)
        return -r

    def jacobians(self, t):
        q, v = self.positions, self.velocities
        _, k = self.cable.assemble(q, v, self._zero, t, c_mass=0.0, c_damp=0.0, c_stiff=1.0)
        _, c = self.cable.assemble(q, v, self._zero, t, c_mass=0.0, c_damp=1.0, c_stiff=0.0)
        return self._matrix(k), self._matrix(c)

    def tension(self):
        """Nodal tensions (N) at the current positions."""
        return self.cable.tension(self.positions)
