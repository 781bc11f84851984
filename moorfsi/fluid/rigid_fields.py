"""Rigid-body unit fields and wall orientation, shared by the added-mass PDE and the wall
loads.  DOFs are surge, sway, heave, roll, pitch, yaw (indices 0-5); a 2D mesh is the
vertical x-z plane (NGSolve's y is z) and has surge, heave and pitch.
"""

from __future__ import annotations

from typing import Sequence

import ngsolve
from ngsolve import CF

from moorfsi.fluid import parallel

DOF_NAMES = ("surge", "sway", "heave", "roll", "pitch", "yaw")
PLANAR_DOFS = (0, 2, 4)     # the DOFs of a 2D (x-z) mesh: surge, heave, pitch


def unit_fields(dim: int, reference_point: Sequence[float]) -> dict[int, CF]:
    """The unit rigid-body acceleration (or velocity) field of each DOF, by DOF index.

    3D: translations e_k and rotations e_k x (x - r).  2D (x-z plane): surge (1, 0),
    heave (0, 1) and pitch e_y x (x - r) = (z - r_z, -(x - r_x)).
    """
    if dim == 2:
        dx_, dz_ = ngsolve.x - reference_point[0], ngsolve.y - reference_point[1]
        return {0: CF((1, 0)), 2: CF((0, 1)), 4: CF((dz_, -dx_))}
    d = [ngsolve.x - reference_point[0], ngsolve.y - reference_point[1],
         ngsolve.z - reference_point[2]]
    return {0: CF((1, 0, 0)), 1: CF((0, 1, 0)), 2: CF((0, 0, 1)),
            3: CF((0, -d[2], d[1])), 4: CF((d[2], 0, -d[0])), 5: CF((-d[1], d[0], 0))}


def wall_normal_sign(mesh: ngsolve.Mesh, wall: str) -> float:
    """+1 if NGSolve's normal on ``wall`` points out of the body (into the fluid), else -1."""
    position = CF((ngsolve.x, ngsolve.y)) if mesh.dim == 2 else CF((ngsolve.x, ngsolve.y, ngsolve.z))
    flux = parallel.boundary_integral(ngsolve.specialcf.normal(mesh.dim) * position, mesh, wall)
    if abs(flux) < 1e-14:
        raise ValueError(f"wall {wall!r} encloses no volume: is it a closed body wall?")
    return 1.0 if flux > 0 else -1.0
