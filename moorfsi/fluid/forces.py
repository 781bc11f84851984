"""Hydrodynamic force and moment on a body's wall (thesis IV.4-5, METHODS 12).

The fluid's traction on the body is t = sigma n_b, with sigma = -p I + mu (grad u + grad u^T)
and n_b the wall normal out of the body (into the fluid).  NGSolve's boundary normal follows
the orientation of the boundary's edges or faces, which for a body cut out of an OCC
domain may point either way, so ``wall_normal_sign`` measures it (int n . x dGamma is
+dim x volume for the outward normal of a closed wall).  The volume gradient of u is
taken on the wall with ``BoundaryFromVolumeCF`` (a plain ``grad(u)`` on a boundary
integral is the tangential gradient only).  The generalised force on
DOF i is

    Q_i = int_wall psi_i . t dGamma,

psi_i the unit rigid-body field of the DOF about the reference point r
(``moorfsi.fluid.addedmass.unit_fields``): the force components for translations and
(x - r) x t for rotations, since (e_k x d) . t = e_k . (d x t).  Returned as a 6-vector
(surge, sway, heave, roll, pitch, yaw; N and N m, per metre of span in 2D where only
surge, heave and pitch are filled), in the global frame.
"""

from __future__ import annotations

from typing import Sequence

import numpy as np
import ngsolve
from ngsolve import BoundaryFromVolumeCF, Id, grad

from moorfsi.fluid import parallel
from moorfsi.fluid.rigid_fields import PLANAR_DOFS, unit_fields, wall_normal_sign


def wall_traction(mesh: ngsolve.Mesh, wall: str, pressure, velocity=None, dynamic_viscosity=None):
    """The traction sigma n_b (Pa) the fluid exerts on the body wall ``wall``, as a
    CoefficientFunction on that boundary.

    pressure: p (Pa); velocity: u (m/s, a vector GridFunction), with dynamic_viscosity
    mu (Pa s, number or CoefficientFunction), or None for the pressure part only.
    """
    n_body = wall_normal_sign(mesh, wall) * ngsolve.specialcf.normal(mesh.dim)
    stress = -pressure * Id(mesh.dim)
    if velocity is not None:
        if dynamic_viscosity is None:
            raise ValueError("wall_traction: a velocity needs its dynamic_viscosity (Pa s)")
        gradient = BoundaryFromVolumeCF(grad(velocity))
        stress = stress + dynamic_viscosity * (gradient + gradient.trans)
    return stress * n_body


def wall_load(mesh: ngsolve.Mesh, wall: str, reference_point: Sequence[float], pressure,
              velocity=None, dynamic_viscosity=None) -> np.ndarray:
    """Force and moment (about ``reference_point``, m) of the fluid on the boundary ``wall``:
    a 6-vector (N, N m) in the global frame; see the module docstring."""
    if wall not in set(mesh.GetBoundaries()):
        raise ValueError(f"wall {wall!r} is not a boundary of the mesh "
                         f"(boundaries: {sorted(set(mesh.GetBoundaries()))})")
    traction = wall_traction(mesh, wall, pressure, velocity, dynamic_viscosity)
    fields = unit_fields(mesh.dim, reference_point)
    dofs = PLANAR_DOFS if mesh.dim == 2 else range(6)
    load = np.zeros(6)
    for i in dofs:
        load[i] = parallel.boundary_integral(fields[i] * traction, mesh, wall)
    return load
