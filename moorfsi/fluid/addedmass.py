"""Added mass of rigid bodies from the pressure-differential PDE (thesis IV.2.3.2, METHODS 15).

Two flows with the same velocity but different accelerations differ by
du/dt = -(1/rho) grad p~; with div u = 0 the pressure difference obeys

    div((1/rho) grad p~) = 0                          in the fluid (IV.20, rho = rho(x)),
    (1/rho) dp~/dn = -alpha . n                       on a body's wall (IV.21, n out of the body),
    dp~/dn = 0 on other walls (IV.22),  p~ = 0 on open (atmosphere) boundaries if any,

where alpha is a unit rigid-body acceleration of one DOF j about the body's reference
point r (the centre of gravity or the pivot), in signed form (METHODS 15, the printed
norms are a typo): translations e_k, rotations e_k x (x - r).  The generalised force of
p~_j on DOF i is the added-mass entry

    A_ij = int_wall p~_j psi_i . n dGamma,   psi_i = the unit field of DOF i  (IV.23-24),

i.e. rows 1-3 are int p~ n and rows 4-6 int (x - r) x (p~ n) (psi_i . n = (e_k x d) . n =
e_k . (d x n)).  The matrix is in the global frame, DOFs surge, sway, heave, roll, pitch,
yaw (kg, kg m, kg m^2).  A 2D mesh is the vertical x-z plane (NGSolve's y is z): surge,
heave and pitch are solved (3 solves), the other rows and columns are zero; per unit span.

Beyond the thesis: several bodies at once.  Accelerating body k with the others held still
(zero normal acceleration on their walls) and integrating p~ on every wall gives block
column k of the coupled 6N x 6N matrix, so bodies that accelerate each other's fluid are
coupled (the thesis's VI.3 limitation).  All 3N (2D) or 6N (3D) solves share one
factorisation of the density-weighted Laplacian.

With no open boundary the problem is pure Neumann; the constant is fixed by a Lagrange
multiplier (mean of p~ zero), which does not change A (int psi_i . n over a closed wall is 0).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence

import numpy as np
import ngsolve
from ngsolve import dx, ds, grad

from moorfsi.fluid import parallel
from moorfsi.fluid.rigid_fields import DOF_NAMES, PLANAR_DOFS, unit_fields, wall_normal_sign  # noqa: F401



@dataclass(frozen=True)
class AddedMassBody:
    """A body for the added-mass solve: the boundary name of its wall in the fluid mesh and
    its reference point (m; (x, z) in 2D, (x, y, z) in 3D) for the rotational DOFs."""

    wall: str
    reference_point: tuple[float, ...]


class AddedMassSolver:
    """The added-mass PDE on a fixed fluid mesh, for one or several bodies.

    mesh: the fluid mesh (bodies cut out, their walls named); bodies: the AddedMassBody
    list; order: polynomial order of p~ (2 by default; the wall's corner singularity, not
    the order, limits convergence: order ~1.3 in h for a square, the thesis's V.3.2);
    zero_pressure_boundaries: boundary names where p~ = 0 (an open atmosphere), or None for
    a closed domain (pure Neumann).
    """

    def __init__(self, mesh: ngsolve.Mesh, bodies: Sequence[AddedMassBody], order: int = 2,
                 zero_pressure_boundaries: str | None = None):
        if not bodies:
            raise ValueError("AddedMassSolver needs at least one body")
        names = set(mesh.GetBoundaries())
        for body in bodies:
            if body.wall not in names:
                raise ValueError(f"body wall {body.wall!r} is not a boundary of the mesh "
                                 f"(boundaries: {sorted(names)})")
            if len(body.reference_point) != mesh.dim:
                raise ValueError(f"body {body.wall!r}: reference_point needs {mesh.dim} "
                                 f"coordinates, got {body.reference_point!r}")
        self.mesh, self.bodies = mesh, list(bodies)
        self.dofs = PLANAR_DOFS if mesh.dim == 2 else tuple(range(6))
        # the wall normal out of each body (into the fluid)
        self.body_normals = [wall_normal_sign(mesh, body.wall) * ngsolve.specialcf.normal(mesh.dim)
                             for body in self.bodies]
        pressure_space = ngsolve.H1(mesh, order=order, dirichlet=zero_pressure_boundaries or "")
        # pure Neumann: serial, the constant fixed by a Lagrange multiplier; under MPI the
        # singular system is solved as it is by CG (its right-hand side is consistent, the
        # flux of a rigid field through a closed wall being zero, and the constant the
        # iteration leaves in p~ does not change A)
        if zero_pressure_boundaries or parallel.is_distributed(mesh):
            self.space = pressure_space
        else:
            self.space = pressure_space * ngsolve.NumberSpace(mesh)
        self.pressure_fields: dict[tuple[int, int], ngsolve.GridFunction] = {}

    def matrix(self, density=1000.0, reference_points: Sequence[Sequence[float]] | None = None) -> np.ndarray:
        """The 6N x 6N added-mass matrix (global frame) for the density ``density``
        (kg/m^3: a number, or a CoefficientFunction such as a two-phase solver's rho),
        about each body's reference point, or about ``reference_points`` (m, one per body:
        the present centres of gravity of moving bodies).

        Block (k, l) is the load on body k of body l's unit accelerations.
        """
        points = [body.reference_point for body in self.bodies] if reference_points is None \
            else [tuple(float(c) for c in point) for point in reference_points]
        if len(points) != len(self.bodies) or any(len(point) != self.mesh.dim for point in points):
            raise ValueError(f"reference_points: need {len(self.bodies)} points of {self.mesh.dim} "
                             f"coordinates, got {reference_points!r}")
        space, normals = self.space, self.body_normals
        neumann_only = isinstance(space, ngsolve.comp.ProductSpace)
        if neumann_only:
            (p, multiplier), (q, test_multiplier) = space.TnT()
        else:
            p, q = space.TnT()
        form = ngsolve.BilinearForm(space, symmetric=True)
        form += 1.0 / density * grad(p) * grad(q) * dx
        if neumann_only:
            form += (p * test_multiplier + q * multiplier) * dx
        form.Assemble()
        inverse = (form.mat.Inverse(space.FreeDofs(), inverse="umfpack") if neumann_only
                   else parallel.inverse(form, space, serial="sparsecholesky"))

        fields = [unit_fields(self.mesh.dim, point) for point in points]
        size = 6 * len(self.bodies)
        added_mass = np.zeros((size, size))
        for l, body in enumerate(self.bodies):
            for j in self.dofs:
                source = ngsolve.LinearForm(space)
                # weak form: (1/rho) dp/dn out of the fluid = -(1/rho) dp/dn_body = alpha . n_body
                source += (fields[l][j] * normals[l]) * q * ds(body.wall)
                source.Assemble()
                solution = ngsolve.GridFunction(space)
                solution.vec.data = inverse * source.vec
                pressure = solution.components[0] if neumann_only else solution
                self.pressure_fields[(l, j)] = pressure
                for k, other in enumerate(self.bodies):
                    for i in self.dofs:
                        load = parallel.boundary_integral(pressure * (fields[k][i] * normals[k]),
                                                          self.mesh, other.wall)
                        added_mass[6 * k + i, 6 * l + j] = load
        return added_mass


def to_body_frame(added_mass: np.ndarray, rotation: np.ndarray) -> np.ndarray:
    """A 6x6 matrix from the global frame to a body frame of rotation ``rotation`` (3x3,
    body to global): R6^T A R6 with R6 = diag(R, R) (IV.25-26)."""
    rotation_6 = np.zeros((6, 6))
    rotation_6[:3, :3] = rotation_6[3:, 3:] = rotation
    return rotation_6.T @ added_mass @ rotation_6


def symmetry_defect(added_mass: np.ndarray) -> float:
    """max |A - A^T| / max |A|: an identity check (the exact operator is symmetric), in
    the discrete solve it is the quadrature's and the wall integral's consistency."""
    scale = np.max(np.abs(added_mass))
    return float(np.max(np.abs(added_mass - added_mass.T)) / scale) if scale else 0.0
