"""Linear radiation coefficients of a 2D section at the free surface (strip theory), by
finite elements in the frequency domain.

The radiation potential phi_j of unit velocity amplitude in DOF j (time factor e^{i w t})
solves, in the water below z = 0 with the section cut out,

    Laplace phi = 0,   d phi/dz = K phi on z = 0 (K = w^2/g),   d phi/dn = 0 on the bottom,
    d phi/dn_b = psi_j . n_b on the section (n_b out of the body),
    d phi/dx = -/+ i k phi at x = +/- L (outgoing waves, k the finite-depth wavenumber),

and the force on DOF i is F_i = i w rho int phi_j psi_i . n_b = -(i w A_ij + B_ij), so
A_ij = -rho Re(int phi_j psi_i.n_b) and B_ij = w rho Im(int phi_j psi_i.n_b) per metre of
span.  The far boundaries are placed ``far_wavelengths`` wavelengths away (at least 1 m)
so the evanescent modes have decayed there.  P3 elements on a curved mesh; the element
size is wavelength/20 on the free surface and ``h_wall`` on the section.

This is linear potential theory solved on its own: the reference for the Navier-Stokes
decay of a floating section (``moorfsi validate heave-decay``), not a part of the fluid
solver.  DOFs: surge (0), heave (2), pitch (4) about ``reference_point``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class SurfaceCircle:
    """A circular section of ``radius`` (m) whose centre is ``centre_depth`` (m, >= 0)
    below the still-water line (0: half immersed)."""

    radius: float
    centre_depth: float = 0.0

    def face(self):
        from netgen import occ

        return occ.WorkPlane().Circle(0.0, -self.centre_depth, self.radius).Face()


@dataclass(frozen=True)
class SurfaceRectangle:
    """A rectangular section ``width`` (m) wide with ``draft`` (m) below the still water."""

    width: float
    draft: float

    def face(self):
        from netgen import occ

        return occ.WorkPlane().MoveTo(-self.width / 2, -self.draft).Rectangle(self.width, 2 * self.draft).Face()


def radiation_coefficients(section, omegas, depth: float, rho: float = 998.2, gravity: float = 9.81,
                           h_wall: float | None = None, reference_point=(0.0, 0.0),
                           far_wavelengths: float = 3.0, order: int = 3) -> tuple[np.ndarray, np.ndarray]:
    """A(w) and B(w), arrays (len(omegas), 6, 6) per metre of span (kg/m, N s/m^2, ...; the
    surge, heave and pitch rows and columns filled) of ``section`` at the frequencies
    ``omegas`` (rad/s), water ``depth`` (m)."""
    import ngsolve
    from netgen import occ

    from moorfsi.waves.dispersion import wavenumber

    size = getattr(section, "radius", None) or getattr(section, "width") / 2
    h_wall = h_wall or size / 24
    rx, rz = reference_point
    added, damping = [], []
    for omega in np.atleast_1d(np.asarray(omegas, dtype=float)):
        K = omega ** 2 / gravity
        k = wavenumber(omega, depth, gravity)
        wavelength = 2 * math.pi / k
        half = max(far_wavelengths * wavelength, 1.0, 4 * size)
        water = occ.WorkPlane().MoveTo(-half, -depth).Rectangle(2 * half, depth).Face()
        for edge in water.edges:
            c = edge.center
            edge.name = "free" if abs(c.y) < 1e-9 else ("bottom" if abs(c.y + depth) < 1e-9 else "far")
        body = section.face()
        for edge in body.edges:
            edge.name, edge.maxh = "section", h_wall
        fluid = water - body
        for edge in fluid.edges:
            if edge.name == "free":
                edge.maxh = min(wavelength / 20, depth / 4)
        mesh = ngsolve.Mesh(occ.OCCGeometry(fluid, dim=2).GenerateMesh(maxh=min(wavelength / 6, depth / 4),
                                                                          grading=0.2))
        mesh.Curve(order)
        space = ngsolve.H1(mesh, order=order, complex=True)
        phi, test = space.TnT()
        form = ngsolve.BilinearForm(space)
        form += (ngsolve.grad(phi) * ngsolve.grad(test) * ngsolve.dx - K * phi * test * ngsolve.ds("free")
                 + 1j * k * phi * test * ngsolve.ds("far"))
        form.Assemble()
        inverse = form.mat.Inverse(space.FreeDofs(), inverse="umfpack")
        normal = ngsolve.specialcf.normal(2)
        position = ngsolve.CF((ngsolve.x, ngsolve.y))
        sign = 1.0 if ngsolve.Integrate(normal * position * ngsolve.ds("section"), mesh).real > 0 else -1.0
        n_body = sign * normal
        fields = {0: ngsolve.CF((1, 0)), 2: ngsolve.CF((0, 1)),
                  4: ngsolve.CF((ngsolve.y - rz, -(ngsolve.x - rx)))}
        A, B = np.zeros((6, 6)), np.zeros((6, 6))
        for j, field in fields.items():
            source = ngsolve.LinearForm(space)
            # int grad phi . grad v = int dphi/dn_out v; on the section dphi/dn_out = -psi.n_b
            source += -(field * n_body) * test * ngsolve.ds("section")
            source.Assemble()
            solution = ngsolve.GridFunction(space)
            solution.vec.data = inverse * source.vec
            for i, other in fields.items():
                integral = ngsolve.Integrate(solution * (other * n_body) * ngsolve.ds("section"), mesh)
                A[i, j] = -rho * integral.real
                B[i, j] = omega * rho * integral.imag
        added.append(A)
        damping.append(B)
    return np.array(added), np.array(damping)
