"""Linear radiation coefficients of a 2D section (moorfsi.hydro.section2d).

Checks that could fail:
- energy: the damping from the pressure on the body equals the power carried away by the
  two radiated waves, B = 2 (rho g |eta|^2 / 2) c_g (|eta| the far-field amplitude per unit
  velocity, c_g the group velocity): two different integrals of the FE solution;
- the high-frequency limit: heave A33 of a half-immersed circle tends to rho pi a^2 / 2;
- the radiated waves and the near field are symmetric: no surge-heave coupling.
"""

import math

import numpy as np
import pytest

from moorfsi.hydro.section2d import SurfaceCircle, radiation_coefficients
from moorfsi.waves.dispersion import wavenumber

RADIUS, DEPTH, RHO, G = 0.0762, 1.22, 998.2, 9.81


def test_damping_equals_the_radiated_energy_flux():
    import ngsolve
    from netgen import occ

    omega = 10.0
    A, B = radiation_coefficients(SurfaceCircle(RADIUS), [omega], DEPTH, RHO, G)
    # the far-field amplitude from the same problem, solved here once more and read at x = +-1.5 m
    k = wavenumber(omega, DEPTH, G)
    half = max(3 * 2 * math.pi / k, 1.0)
    water = occ.WorkPlane().MoveTo(-half, -DEPTH).Rectangle(2 * half, DEPTH).Face()
    for edge in water.edges:
        c = edge.center
        edge.name = "free" if abs(c.y) < 1e-9 else ("bottom" if abs(c.y + DEPTH) < 1e-9 else "far")
    body = SurfaceCircle(RADIUS).face()
    for edge in body.edges:
        edge.name, edge.maxh = "section", RADIUS / 24
    fluid = water - body
    for edge in fluid.edges:
        if edge.name == "free":
            edge.maxh = 2 * math.pi / k / 20
    mesh = ngsolve.Mesh(occ.OCCGeometry(fluid, dim=2).GenerateMesh(maxh=2 * math.pi / k / 6, grading=0.2))
    mesh.Curve(3)
    space = ngsolve.H1(mesh, order=3, complex=True)
    phi, test = space.TnT()
    form = ngsolve.BilinearForm(space)
    form += (ngsolve.grad(phi) * ngsolve.grad(test) * ngsolve.dx - omega ** 2 / G * phi * test * ngsolve.ds("free")
             + 1j * k * phi * test * ngsolve.ds("far"))
    form.Assemble()
    normal = ngsolve.specialcf.normal(2)
    sign = 1.0 if ngsolve.Integrate(normal * ngsolve.CF((ngsolve.x, ngsolve.y)) * ngsolve.ds("section"),
                                    mesh).real > 0 else -1.0
    source = ngsolve.LinearForm(space)
    source += -(sign * normal[1]) * test * ngsolve.ds("section")
    source.Assemble()
    solution = ngsolve.GridFunction(space)
    solution.vec.data = form.mat.Inverse(space.FreeDofs(), inverse="umfpack") * source.vec
    elevation = [abs(omega / G * solution(mesh(x, 0.0))) for x in (-1.5, 1.5)]   # |eta| = w |phi| / g
    group = omega / (2 * k) * (1 + 2 * k * DEPTH / math.sinh(2 * k * DEPTH))
    flux_damping = RHO * G * group * sum(e ** 2 for e in elevation)
    assert B[0, 2, 2] == pytest.approx(flux_damping, rel=1e-2)
    assert B[0, 2, 2] > 0


def test_high_frequency_heave_added_mass_and_symmetry():
    A, B = radiation_coefficients(SurfaceCircle(RADIUS), [6.0, 25.0], DEPTH, RHO, G)
    half_circle = RHO * math.pi * RADIUS ** 2 / 2
    # classic curves (Ursell 1949): A33 dips to ~0.6 of rho pi a^2/2 near w^2 a/g ~ 1 and
    # tends to it from below at high frequency; at w^2 a/g = 4.9 it is within 25 %
    assert 0.75 < A[1, 2, 2] / half_circle < 1.0
    assert B[1, 2, 2] < B[0, 2, 2]          # radiation damping falls off at high frequency
    assert np.max(np.abs(A[:, 0, 2])) < 1e-6 * half_circle
