"""Unit tests of the free-surface pieces and the balanced-force identity."""

import math

import numpy as np
import pytest

import ngsolve

from moorfsi.fluid import interface  # noqa: E402
from moorfsi.fluid.mesh import Tank, tank_mesh  # noqa: E402
from moorfsi.analysis import correlation_error, mean_period  # noqa: E402
from moorfsi.fluid.sloshing import LinearSloshingMode  # noqa: E402

EPS = 0.01


@pytest.fixture(scope="module")
def mesh():
    return tank_mesh(Tank(length=0.2, height=0.1, depth=0.05, h_far=0.01, h_surface=0.004))


def _values(cf, mesh, zs, x=0.1):
    return np.array([cf(mesh(x, z)) for z in zs])


def test_heaviside_integral_is_antiderivative(mesh):
    phi = ngsolve.GridFunction(ngsolve.H1(mesh, order=1))
    phi.Set(ngsolve.y)
    zs = np.linspace(-0.03, 0.03, 121)
    G = _values(interface.heaviside_integral(phi, EPS), mesh, zs)
    H = _values(interface.heaviside(phi, EPS), mesh, zs)
    dG = np.gradient(G, zs)
    assert np.max(np.abs(dG - H)[1:-1]) < 2e-3          # central differences, dz = 5e-4
    assert abs(_values(interface.heaviside_integral(phi, EPS), mesh, [0.0])[0]) < 1e-12
    np.testing.assert_allclose(H, interface.heaviside_numpy(zs, EPS), atol=1e-12)


def test_balanced_force_identity(mesh):
    """-dP/dphi = g rho(phi): so -grad p + rho g_vec = -grad p_d + g rho (grad phi - e_z)."""
    rho_w, rho_a, g = 998.2, 1.205, 9.81
    phi = ngsolve.GridFunction(ngsolve.H1(mesh, order=1))
    phi.Set(ngsolve.y)
    zs = np.linspace(-0.03, 0.03, 241)
    P = _values(interface.hydrostatic_potential(phi, EPS, rho_w, rho_a, g), mesh, zs)
    rho = rho_w + (rho_a - rho_w) * interface.heaviside_numpy(zs, EPS)
    dP = np.gradient(P, zs)
    rel = np.abs(dP + g * rho)[1:-1] / (g * rho_w)
    assert rel.max() < 1e-3
    # far from the band P is the exact hydrostatic pressure of each phase (up to a constant)
    assert abs((P[0] - P[10]) - rho_w * g * (zs[10] - zs[0])) < 1e-9 * rho_w
    assert abs((P[-1] - P[-11]) + rho_a * g * (zs[-1] - zs[-11])) < 1e-9 * rho_w


def test_mass_correction_restores_volume(mesh):
    phi = ngsolve.GridFunction(ngsolve.H1(mesh, order=1))
    phi.Set(ngsolve.y - 0.004 * ngsolve.cos(math.pi * ngsolve.x / 0.2))
    target = interface.water_volume(phi, EPS, mesh)
    phi.vec.data += 0.003 * interface._ones(phi)
    assert abs(interface.water_volume(phi, EPS, mesh) - target) > 1e-4
    shift = interface.correct_mass(phi, target, EPS)
    assert abs(shift + 0.003) < 1e-9
    assert abs(interface.water_volume(phi, EPS, mesh) - target) < 1e-12 * target


def test_redistancing_recovers_signed_distance(mesh):
    space = ngsolve.H1(mesh, order=1)
    phi = ngsolve.GridFunction(space)
    phi.Set(3.0 * (ngsolve.y - 0.01))                 # right contour, wrong slope
    interface.GeometricRedistancer(mesh)(phi)
    exact = ngsolve.GridFunction(space)
    exact.Set(ngsolve.y - 0.01)
    assert np.max(np.abs(phi.vec.FV().NumPy() - exact.vec.FV().NumPy())) < 1e-12
    # a circle of radius 0.02: distance to the polygonal contour, error O(h^2 / R)
    r = ngsolve.sqrt((ngsolve.x - 0.1) ** 2 + (ngsolve.y + 0.01) ** 2)
    phi.Set(5 * (r ** 2 - 0.02 ** 2))
    interface.GeometricRedistancer(mesh)(phi)
    pts = np.array([v.point for v in mesh.vertices])
    d = np.hypot(pts[:, 0] - 0.1, pts[:, 1] + 0.01) - 0.02
    near = np.abs(d) < 0.02
    assert np.max(np.abs(phi.vec.FV().NumPy()[near] - d[near])) < 1e-3


def test_redistancing_in_3d_is_the_distance_to_the_iso_surface():
    """3D: a plane level set with the wrong slope comes back to z - z0 exactly (the old
    distance to the edge-crossing points moved still water's phi by up to 0.4 h near the
    surface), and a sphere's to within O(h^2 / R)."""
    tank = Tank(length=0.4, height=0.2, depth=0.1, width=0.2, h_far=0.04, h_surface=0.02,
                band_half_width=0.03)
    mesh3 = tank_mesh(tank)
    space = ngsolve.H1(mesh3, order=1)
    phi = ngsolve.GridFunction(space)
    phi.Set(3.0 * (ngsolve.z - 0.003))
    interface.GeometricRedistancer(mesh3)(phi)
    pts = np.array([v.point for v in mesh3.vertices])
    np.testing.assert_allclose(phi.vec.FV().NumPy()[: len(pts)], pts[:, 2] - 0.003, atol=1e-12)
    centre, radius = np.array([0.2, 0.1, 0.0]), 0.06
    phi.Set(4 * ((ngsolve.x - 0.2) ** 2 + (ngsolve.y - 0.1) ** 2 + ngsolve.z ** 2 - radius ** 2))
    interface.GeometricRedistancer(mesh3)(phi)
    d = np.linalg.norm(pts - centre, axis=1) - radius
    near = np.abs(d) < 0.03
    assert np.max(np.abs(phi.vec.FV().NumPy()[: len(pts)][near] - d[near])) < 0.15 * 0.02 ** 2 / radius * 10


def test_point_triangle_distance_against_sampling():
    rng = np.random.default_rng(3)
    triangles = rng.normal(size=(50, 3, 3))
    points = rng.normal(size=(50, 3)) * 2
    exact = interface.point_triangle_distance(points, triangles)
    s, t = np.meshgrid(np.linspace(0, 1, 301), np.linspace(0, 1, 301))
    keep = s + t <= 1
    s, t = s[keep], t[keep]
    for k in range(50):
        a, b, c = triangles[k]
        samples = a + s[:, None] * (b - a) + t[:, None] * (c - a)
        sampled = np.linalg.norm(samples - points[k], axis=1).min()
        assert exact[k] <= sampled + 1e-12
        assert sampled - exact[k] < 0.02 * np.linalg.norm(b - a + c - a)


def test_linear_sloshing_mode_satisfies_free_surface_conditions():
    mode = LinearSloshingMode(tank_length=0.1, depth=0.05, amplitude=0.005)
    assert abs(mode.period - 0.3739) < 1e-3          # CASES.md V.2.1: T ~ 0.374 s
    t, x = 0.37 * mode.period, np.linspace(0, 0.1, 11)
    # kinematic condition at z = 0: d eta / dt = w (finite differences in t)
    dt = 1e-6
    deta = (mode.elevation(x, t + dt) - mode.elevation(x, t - dt)) / (2 * dt)
    np.testing.assert_allclose(deta, mode.velocity(x, 0.0, t)[1], atol=1e-6)
    # dynamic condition (linearised): p(x, 0, t) = rho g eta
    np.testing.assert_allclose(mode.pressure(x, 0.0, t), mode.rho_water * 9.81 * mode.elevation(x, t), atol=1e-9)
    # walls: u = 0 at x = 0 and x = L
    assert abs(mode.velocity(0.0, -0.02, t)[0]) < 1e-15 and abs(mode.velocity(0.1, -0.02, t)[0]) < 1e-12
    tt = np.linspace(0, 5 * mode.period, 5001)
    signal = mode.pressure(0.0, -0.025, tt)
    assert abs(mean_period(tt, signal, band=0.5, remove_mean=True) - mode.period) < 1e-6
    assert correlation_error(signal, signal) < 1e-12


def test_fluid_case_section_parses_and_rejects_bad_input():
    import tomllib
    from pathlib import Path

    from pydantic import ValidationError

    from moorfsi.case.fluid import Fluid
    data = tomllib.loads((Path(__file__).parents[1] / "cases" / "fluid_sloshing.toml").read_text())
    fluid = Fluid(**data["fluid"])
    assert fluid.tank.length == 0.1 and fluid.initial.kind == "sloshing_third_order"
    with pytest.raises(ValidationError, match="threads"):
        Fluid(**dict(data["fluid"], threads=0))
    bad = dict(data["fluid"], tank=dict(data["fluid"]["tank"], depth=0.2))
    with pytest.raises(ValidationError, match="depth"):
        Fluid(**bad)
    with pytest.raises(ValidationError, match="unknown_key|Extra inputs"):
        Fluid(**dict(data["fluid"], unknown_key=1))


def test_air_artificial_viscosity_speed_scales_with_the_surface_mesh():
    """air_artificial_viscosity_speed (m/s) x h_surface is the viscosity the solver gets;
    both keys at once are refused, naming both."""
    import tomllib
    from pathlib import Path

    from pydantic import ValidationError

    from moorfsi.build.fluid import build_solver
    from moorfsi.case.loader import load_case_data
    data = tomllib.loads((Path(__file__).parents[1] / "cases" / "fluid_sloshing.toml").read_text())
    data["fluid"].pop("air_artificial_viscosity", None)
    data["fluid"]["tank"].update(h_far=0.01, h_surface=0.01)
    data["fluid"]["air_artificial_viscosity_speed"] = 2.0
    case = load_case_data(data, "test")
    assert case.fluid.air_artificial_viscosity_value == pytest.approx(0.02)
    solver = build_solver(case.fluid, case.waves, case.environment)
    props = solver.props
    # in the air (H = 1) mu = rho_air (nu_air + nu_art)
    assert solver.mu(solver.mesh(0.05, 0.04)) == pytest.approx(props.rho_air * (props.nu_air + 0.02), rel=1e-12)
    data["fluid"]["air_artificial_viscosity"] = 1e-2
    with pytest.raises(Exception, match="air_artificial_viscosity .*air_artificial_viscosity_speed"):
        load_case_data(data, "test")
    with pytest.raises(ValidationError, match="air_artificial_viscosity_speed"):
        from moorfsi.case.fluid import Fluid
        Fluid(**dict(data["fluid"], air_artificial_viscosity_speed=-1.0))


def test_level_set_transport_gmres_matches_direct_solve(mesh):
    """The persistent SUPG transport (GMRES + Jacobi from phi^n) equals the direct solve."""
    space = ngsolve.H1(mesh, order=1)
    phi = ngsolve.GridFunction(space)
    phi.Set(ngsolve.y - 0.004 * ngsolve.cos(math.pi * ngsolve.x / 0.2))
    velocity = ngsolve.GridFunction(ngsolve.VectorH1(mesh, order=2))
    velocity.Set(ngsolve.CF((0.05 * ngsolve.sin(math.pi * ngsolve.x / 0.2), 0.02)))
    rule = ngsolve.dx(intrules={ngsolve.TRIG: ngsolve.IntegrationRule(ngsolve.TRIG, 4)})
    transport = interface.LevelSetTransport(phi, velocity, rule)
    for dt in (2e-3, 1e-3):                    # the dt Parameter is re-read every call
        direct = ngsolve.GridFunction(space)
        direct.vec.data = phi.vec
        a = ngsolve.BilinearForm(space)
        u, w = space.TnT()
        tau = 1.0 / ngsolve.sqrt((2.0 / dt) ** 2 + (2.0 * ngsolve.Norm(velocity) / ngsolve.specialcf.mesh_size) ** 2)
        weight = w + tau * velocity * ngsolve.grad(w)
        a += (u / dt + velocity * ngsolve.grad(u)) * weight * rule
        f = ngsolve.LinearForm(space)
        f += direct / dt * weight * rule
        a.Assemble()
        f.Assemble()
        direct.vec.data = a.mat.Inverse(space.FreeDofs(), inverse="umfpack") * f.vec
        before = phi.vec.FV().NumPy().copy()
        transport(dt)
        moved = np.abs(phi.vec.FV().NumPy() - before).max()
        assert moved > 1e-5                                       # it did transport
        # GMRES stops at 1e-12 of the preconditioned rhs (phi / dt): 1e-10 of |phi| here
        assert np.abs(phi.vec.FV().NumPy() - direct.vec.FV().NumPy()).max() < 1e-10 * np.abs(before).max()
        assert 0 < transport.iterations < 100


def test_mass_correction_band_integral_equals_whole_mesh(mesh):
    phi = ngsolve.GridFunction(ngsolve.H1(mesh, order=1))
    phi.Set(ngsolve.y - 0.004 * ngsolve.cos(math.pi * ngsolve.x / 0.2))
    correction = interface.MassCorrection(phi, EPS)
    volume, slope = correction.volume_and_slope()
    assert 0 < correction.band.NumSet() < 0.75 * mesh.ne       # eps = 1 cm of a 10 cm tank
    assert abs(volume - interface.water_volume(phi, EPS, mesh)) < 1e-14
    assert abs(slope - ngsolve.Integrate(interface.heaviside_derivative(phi, EPS), mesh, order=6)) < 1e-12
    target = volume
    phi.vec.data += -0.002 * interface._ones(phi)
    shift, corrected = correction(target)
    assert abs(shift - 0.002) < 1e-9
    assert abs(corrected - target) < 1e-13 * target
    assert abs(interface.water_volume(phi, EPS, mesh) - target) < 1e-13 * target


def test_still_water_in_3d_stays_at_rest_through_a_redistancing():
    """A 3D tank of still water: 11 steps, the 10th redistances.  With the distance to the
    edge-crossing points (before 2026-12-18) the velocity jumped from 1e-15 to 1.5 mm/s
    at the first redistancing and grew from there."""
    from moorfsi.fluid.twophase import TwoPhaseSolver

    tank = Tank(length=0.4, height=0.2, depth=0.1, width=0.1, h_far=0.05, h_surface=0.025,
                band_half_width=0.03)
    solver = TwoPhaseSolver(tank_mesh(tank), 0.025, redistance_every=10)
    solver.set_initial(ngsolve.z)
    for _ in range(11):
        solver.step(0.002)
    speeds = np.abs(np.concatenate([c.vec.FV().NumPy() for c in solver.velocity.components]))
    assert speeds.max() < 1e-10
