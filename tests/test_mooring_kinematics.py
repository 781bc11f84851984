"""Fluid-to-mooring kinematics at cable nodes (moorfsi.coupling.mooring_kinematics): CFD
inside the water of the mesh, the wave theory outside, still water elsewhere."""

import numpy as np
import ngsolve
import pytest
from ngsolve import CF, exp, x, y

from moorfsi.coupling.mooring_kinematics import SOURCE_CFD, SOURCE_STILL, SOURCE_WAVE, CfdKinematics
from moorfsi.fluid.mesh import Tank, tank_mesh
from moorfsi.fluid.twophase import TwoPhaseSolver
from moorfsi.waves import Airy


def _solver():
    h = 0.02
    mesh = tank_mesh(Tank(length=1.0, height=0.4, depth=0.3, h_far=h, h_surface=h))
    solver = TwoPhaseSolver(mesh, h)
    solver.set_initial(y)                      # still level z = 0, water below
    return solver


def test_cfd_velocity_and_material_acceleration_at_nodes():
    """A linear, divergence-free velocity field u = (a x + b z, c x - a z) is exact in P2:
    at nodes in the water the kinematics are u and (grad u) u exactly; after a "step" to
    twice the field dt later the acceleration adds (2u - u)/dt.  The node's y coordinate is
    ignored (2D: the x-z plane) and its y velocity is zero."""
    a, b, c, dt = 0.3, -0.2, 0.5, 0.01
    solver = _solver()
    field = CF((a * x + b * y, c * x - a * y))
    solver.velocity.Set(field)
    kinematics = CfdKinematics(solver)
    nodes = np.array([[0.3, 0.7, -0.1], [0.55, -2.0, -0.25], [0.8, 0.0, -0.05]])
    u_exact = np.column_stack([a * nodes[:, 0] + b * nodes[:, 2], c * nodes[:, 0] - a * nodes[:, 2]])
    gradient = np.array([[a, b], [c, -a]])
    velocity, acceleration = kinematics(nodes, 0.0)
    assert (kinematics.sources == SOURCE_CFD).all()
    np.testing.assert_allclose(velocity[:, [0, 2]], u_exact, atol=1e-12)
    np.testing.assert_allclose(velocity[:, 1], 0.0, atol=0)
    np.testing.assert_allclose(acceleration[:, [0, 2]], u_exact @ gradient.T, atol=1e-12)
    solver.velocity.Set(2 * field)
    solver.time = dt
    kinematics.fluid_stepped()
    velocity, acceleration = kinematics(nodes, dt)
    np.testing.assert_allclose(velocity[:, [0, 2]], 2 * u_exact, atol=1e-12)
    expected = (2 * u_exact - u_exact) / dt + (2 * u_exact) @ (2 * gradient).T
    np.testing.assert_allclose(acceleration[:, [0, 2]], expected, atol=1e-9)


def test_recovered_gradient_is_exact_for_quadratic_fields_and_filters_element_noise():
    """The convective term's grad u recovered into continuous P2.  Reference: the analytic
    (grad u) u of the field set.  (a) A quadratic divergence-free field is in P2 and its
    gradient is linear, so both gradients give (grad u) u to round-off.  (b) A deep-water
    wave's velocity u = grad(A e^{kz} cos kx), interpolated on h = 2 cm: both within 1 % rms
    (measured 0.27 % each).  (c) The same with random noise of 0.2 % of its largest value
    added to every degree of freedom (element-scale noise, as a CFD field carries): the
    element gradient's rms error was 9.4 %, the recovered one's 3.3 %; asked: the recovered
    below 5 % and at most half the element one's."""
    solver = _solver()
    solver.velocity.Set(CF((0.2 * x * y, -0.1 * y * y + 0.3 * x * x)))
    nodes = np.array([[0.3, 0.0, -0.1], [0.55, 0.0, -0.25], [0.8, 0.0, -0.05]])
    X, Z = nodes[:, 0], nodes[:, 2]
    u = np.column_stack([0.2 * X * Z, -0.1 * Z ** 2 + 0.3 * X ** 2])
    gradient = np.stack([np.column_stack([0.2 * Z, 0.2 * X]), np.column_stack([0.6 * X, -0.2 * Z])], axis=1)
    for recovered in (True, False):
        _, acceleration = CfdKinematics(solver, recovered_gradient=recovered)(nodes, 0.0)
        np.testing.assert_allclose(acceleration[:, [0, 2]], np.einsum("nij,nj->ni", gradient, u), atol=1e-12)

    k, amplitude = 2 * np.pi / 0.6, 0.1
    solver.velocity.Set(CF((-amplitude * k * exp(k * y) * ngsolve.sin(k * x),
                            amplitude * k * exp(k * y) * ngsolve.cos(k * x))))
    rng = np.random.default_rng(1)
    nodes = np.column_stack([rng.uniform(0.05, 0.95, 400), np.zeros(400), rng.uniform(-0.28, -0.02, 400)])
    X, Z = nodes[:, 0], nodes[:, 2]
    # (grad u) u of the potential flow = grad(|u|^2 / 2) = (0, A^2 k^3 e^{2kz})
    exact = np.column_stack([np.zeros(400), amplitude ** 2 * k ** 3 * np.exp(2 * k * Z)])

    def rms_error(recovered):
        _, acceleration = CfdKinematics(solver, recovered_gradient=recovered)(nodes, 0.0)
        return np.sqrt(((acceleration[:, [0, 2]] - exact) ** 2).mean() / (exact ** 2).mean())

    assert rms_error(True) < 0.01 and rms_error(False) < 0.01
    values = solver.velocity.vec.FV().NumPy()
    values += 0.002 * np.abs(values).max() * np.random.default_rng(2).standard_normal(len(values))
    recovered, element = rms_error(True), rms_error(False)
    assert recovered < 0.05 and recovered < 0.5 * element, (recovered, element)


def test_wave_theory_outside_the_mesh_and_rest_in_air():
    """A node beyond the tank (x = 1.5 m) takes the wave's kinematics; one beyond the tank
    above the wave's surface, and one inside the tank in the CFD's air, are at rest."""
    solver = _solver()
    solver.velocity.Set(CF((0.1, 0.0)))
    wave = Airy(height=0.02, period=1.0, depth=0.3)
    kinematics = CfdKinematics(solver, wave=wave)
    t = 0.37
    nodes = np.array([[1.5, 0.0, -0.1], [1.5, 0.0, 0.2], [0.5, 0.0, 0.05], [0.5, 0.0, -0.1]])
    velocity, acceleration = kinematics(nodes, t)
    np.testing.assert_array_equal(kinematics.sources, [SOURCE_WAVE, SOURCE_STILL, SOURCE_STILL, SOURCE_CFD])
    u = np.asarray(wave.velocity(nodes[:1, 0], nodes[:1, 1], nodes[:1, 2], t)).reshape(-1, 3)
    du = np.asarray(wave.acceleration(nodes[:1, 0], nodes[:1, 1], nodes[:1, 2], t)).reshape(-1, 3)
    np.testing.assert_allclose(velocity[0], u[0], atol=1e-15)
    np.testing.assert_allclose(acceleration[0], du[0], atol=1e-15)
    assert np.abs(u[0]).max() > 1e-3
    np.testing.assert_array_equal(velocity[1:3], 0.0)
    np.testing.assert_allclose(velocity[3], [0.1, 0.0, 0.0], atol=1e-12)


def test_a_node_resting_on_the_seabed_takes_the_cfd_velocity():
    """A node 1e-5 m below the tank floor (a cable resting on the seabed penetrates it) is
    looked up on the floor and takes the CFD's velocity; one 1 cm below is outside the
    mesh and takes the wave theory's."""
    solver = _solver()
    solver.velocity.Set(CF((0.1 + 0.2 * x, -0.2 * y)))
    wave = Airy(height=0.02, period=1.0, depth=0.3)
    kinematics = CfdKinematics(solver, wave=wave)
    nodes = np.array([[0.4, 0.0, -0.3 - 1e-5], [0.4, 0.0, -0.31]])
    velocity, _ = kinematics(nodes, 0.2)
    np.testing.assert_array_equal(kinematics.sources, [SOURCE_CFD, SOURCE_WAVE])
    np.testing.assert_allclose(velocity[0], [0.1 + 0.2 * 0.4, 0.0, -0.2 * -0.3], atol=1e-12)
    with pytest.raises(ValueError, match="floor_tolerance"):
        CfdKinematics(solver, floor_tolerance=-1.0)
