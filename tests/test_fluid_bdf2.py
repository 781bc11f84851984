"""The second-order time scheme of the two-phase solver (time_scheme = "bdf2", issue 14)."""

import math

import numpy as np
import pytest

import ngsolve

from moorfsi.fluid import interface
from moorfsi.fluid.mesh import Tank, tank_mesh
from moorfsi.fluid.twophase import FluidProperties, TwoPhaseSolver


def _transported_front_error(dt: float, bdf2: bool) -> float:
    """phi = x - X(t) moved by the uniform velocity (U cos(w t), 0): P1 and SUPG are exact
    for it in space, so the error of the front position X(t_end) is the time scheme's."""
    mesh = ngsolve.Mesh(ngsolve.unit_square.GenerateMesh(maxh=0.25))
    space = ngsolve.H1(mesh, order=1)
    phi, older = ngsolve.GridFunction(space), ngsolve.GridFunction(space)
    velocity = ngsolve.GridFunction(ngsolve.VectorH1(mesh, order=1))
    speed, omega, start, t_end = 0.2, 2 * math.pi, 0.3, 0.4
    phi.Set(ngsolve.x - start)
    transport = interface.LevelSetTransport(phi, velocity, ngsolve.dx, older=older if bdf2 else None)
    t, restart = 0.0, True
    for _ in range(round(t_end / dt)):
        velocity.Set(ngsolve.CF((speed * math.cos(omega * (t + dt)), 0.0)))
        coefficients = (1.0, -1.0, 0.0) if restart else (1.5, -2.0, 0.5)
        now = phi.vec.CreateVector()
        now.data = phi.vec
        transport(dt, coefficients if bdf2 else None)
        older.vec.data = now
        t, restart = t + dt, False
    front = 0.5 - phi(mesh(0.5, 0.5))
    return abs(front - (start + speed / omega * math.sin(omega * t_end)))


def test_bdf2_level_set_transport_is_second_order_and_euler_first():
    steps = [0.05, 0.025, 0.0125]
    euler = [_transported_front_error(dt, bdf2=False) for dt in steps]
    bdf2 = [_transported_front_error(dt, bdf2=True) for dt in steps]
    euler_order = math.log(euler[1] / euler[2]) / math.log(2)
    bdf2_order = math.log(bdf2[1] / bdf2[2]) / math.log(2)
    assert 0.9 < euler_order < 1.1, euler
    assert 1.8 < bdf2_order < 2.2, bdf2
    assert bdf2[-1] < 0.1 * euler[-1]


def test_level_set_transport_refuses_bdf_weights_without_the_older_level_set():
    mesh = ngsolve.Mesh(ngsolve.unit_square.GenerateMesh(maxh=0.5))
    phi = ngsolve.GridFunction(ngsolve.H1(mesh, order=1))
    transport = interface.LevelSetTransport(phi, ngsolve.CF((0.0, 0.0)), ngsolve.dx)
    with pytest.raises(ValueError, match="older"):
        transport(0.1, (1.5, -2.0, 0.5))


def _tank_solver(time_scheme="bdf2", h=0.01):
    mesh = tank_mesh(Tank(length=0.2, height=0.1, depth=0.05, h_far=h, h_surface=h))
    solver = TwoPhaseSolver(mesh, h, FluidProperties(nu_water=0, nu_air=0), redistance_every=3,
                            time_scheme=time_scheme)
    return solver


def test_bdf2_keeps_still_water_at_rest():
    solver = _tank_solver()
    solver.set_initial(ngsolve.y)
    for _ in range(10):
        info = solver.step(0.01)
    assert info.max_velocity < 1e-10
    assert abs(info.water_volume / solver.target_volume - 1) < 1e-12


def test_bdf2_restore_continues_the_run():
    """A snapshot carries the BDF2 history (u~^{n-1}, phi^{n-1}, u*^{n-1}, psi^{n-1}): a
    solver built the same way continues from it, across a redistancing step (every 3rd),
    to roundoff (the fresh solver factorises the pressure matrix anew where the first one
    refactorises it in place: differences of 1e-14 Pa).  Without the history (a restart
    with backward Euler) the velocity differs by 3.5 % of its maximum (checked below)."""
    initial = ngsolve.y - 0.005 * ngsolve.cos(math.pi / 0.2 * ngsolve.x)
    first = _tank_solver()
    first.set_initial(initial)
    for _ in range(4):
        first.step(0.004)
    state = first.snapshot()
    assert all("bdf_" + name in state for name in TwoPhaseSolver.BDF_FIELDS)
    for dt in (0.004, 0.003, 0.003):        # a step change too: variable-step BDF2
        first.step(dt)
    second = _tank_solver()
    second.set_initial(initial)
    second.restore(state)
    for dt in (0.004, 0.003, 0.003):
        second.step(dt)
    for name in TwoPhaseSolver.STATE_FIELDS:
        values = getattr(first, name).vec.FV().NumPy()
        np.testing.assert_allclose(getattr(second, name).vec.FV().NumPy(), values,
                                   rtol=0, atol=1e-10 * np.abs(values).max())
    # the same restore without the history restarts with backward Euler: visibly different
    third = _tank_solver()
    third.set_initial(initial)
    third.restore({key: value for key, value in state.items() if not key.startswith("bdf_")})
    for dt in (0.004, 0.003, 0.003):
        third.step(dt)
    velocity = first.velocity.vec.FV().NumPy()
    assert np.abs(third.velocity.vec.FV().NumPy() - velocity).max() > 1e-6 * np.abs(velocity).max()


def test_bdf2_variable_step_weights():
    """The variable-step BDF2 weights differentiate a quadratic exactly and extrapolate a
    line exactly; a restart is backward Euler."""
    solver = _tank_solver()
    assert solver._bdf_coefficients(0.01) == ((1.0, -1.0, 0.0), (1.0, 0.0))
    solver._bdf_restart = False
    solver._dt.Set(0.02)                    # the previous step
    (a0, a1, a2), (e0, e1) = solver._bdf_coefficients(0.01)
    times = np.array([0.03, 0.02, 0.0])     # t^{n+1}, t^n, t^{n-1}
    for f, df in ((lambda t: 1 + 0 * t, 0.0), (lambda t: t, 1.0), (lambda t: t ** 2, 2 * 0.03)):
        assert (a0 * f(times[0]) + a1 * f(times[1]) + a2 * f(times[2])) / 0.01 == pytest.approx(df, abs=1e-12)
    assert e0 * 0.02 + e1 * 0.0 == pytest.approx(0.03)


def test_bdf2_bad_combinations_are_clear_errors():
    mesh = tank_mesh(Tank(length=0.2, height=0.1, depth=0.05, h_far=0.02, h_surface=0.02))
    with pytest.raises(ValueError, match="time_scheme must be one of"):
        TwoPhaseSolver(mesh, 0.02, time_scheme="bdf3")
    with pytest.raises(ValueError, match="convection = 'explicit'"):
        TwoPhaseSolver(mesh, 0.02, time_scheme="bdf2", convection="skew")
    from moorfsi.case.loader import CaseError, load_case_text
    text = """
name = "x"
[fluid]
duration = 0.1
dt_max = 1e-3
time_scheme = "bdf2"
convection = "skew"
[fluid.tank]
length = 0.2
height = 0.1
depth = 0.05
h_far = 0.01
"""
    with pytest.raises(CaseError, match="time_scheme"):
        load_case_text(text)
    with pytest.raises(CaseError, match="time_scheme"):
        load_case_text(text.replace('"skew"', '"explicit"').replace('"bdf2"', '"bdf3"'))


def test_bdf2_sloshing_free_surface_is_second_order_without_redistancing():
    """The validation's sloshing tank (h = 5 mm), a quarter period (0.1152 s) with no
    redistancing (which is what limits both schemes to about first order over whole
    periods: docs/sloshing.md): the RMS difference of the wall elevation between dt and
    dt/2 falls as dt^2 with bdf2 and as dt with euler.  Measured 2026-12-18: orders 2.24
    and 1.11 (dt 4.8, 2.4, 1.2 ms)."""
    from moorfsi.validation.fluid import run_sloshing
    steps = [4.8e-3, 2.4e-3, 1.2e-3]
    orders = {}
    for scheme in ("euler", "bdf2"):
        elevations = []
        for dt in steps:
            _, _, _, eta, _ = run_sloshing(5e-3, dt, 0.1152 + 1e-9, scheme, redistance_interval=0)
            elevations.append(eta[::round(steps[0] / dt)][:25])
        first, second = (np.sqrt(np.mean((a - b) ** 2)) for a, b in zip(elevations, elevations[1:]))
        orders[scheme] = math.log2(first / second)
    assert orders["bdf2"] > 1.8, orders
    assert 0.8 < orders["euler"] < 1.5, orders
