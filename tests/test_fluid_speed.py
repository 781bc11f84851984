"""The speed-ups of TwoPhaseSolver.step against the slower paths they replace (coarse meshes)."""

import numpy as np
import pytest

import ngsolve

from moorfsi.fluid.mesh import Tank, tank_mesh  # noqa: E402
from moorfsi.fluid.twophase import FluidProperties, TwoPhaseSolver  # noqa: E402


def sloshing_solver(h: float = 0.005, viscous_form: str = "split", nu: float = 0.0) -> TwoPhaseSolver:
    """First-mode sloshing (0.1 m tank, 5 mm amplitude; inviscid by default), at rest."""
    mesh = tank_mesh(Tank(length=0.1, height=0.1, depth=0.05, h_far=h, h_surface=h))
    solver = TwoPhaseSolver(mesh, h, FluidProperties(nu_water=nu, nu_air=nu), viscous_form=viscous_form)
    solver.set_initial(ngsolve.y - 0.005 * ngsolve.cos(np.pi / 0.1 * ngsolve.x))
    return solver


def test_compiled_corrected_velocity_gives_the_same_advecting_velocity():
    """The Set of u~ = u* - dt grad(psi)/rho uses a compiled CF: same values (1e-13)."""
    solver = sloshing_solver()
    for _ in range(3):
        solver.step(0.002)
    space = solver._advecting_interleaved.space
    symbolic, compiled = ngsolve.GridFunction(space), ngsolve.GridFunction(space)
    symbolic.Set(solver.corrected_velocity)
    compiled.Set(solver._corrected_velocity_compiled)
    reference = symbolic.vec.FV().NumPy()
    assert np.abs(reference).max() > 1e-3
    assert np.abs(compiled.vec.FV().NumPy() - reference).max() <= 1e-13 * np.abs(reference).max()


def test_velocity_extrapolation_is_exact_for_quadratics_in_time():
    """The CG's first guess: constant, linear, then quadratic Lagrange extrapolation of the
    stored u* (uneven steps), exact (roundoff) for u* quadratic in t; vectors reused."""
    solver = sloshing_solver(0.02)
    solver._build_forms()
    rng = np.random.default_rng(1)
    coefficients = rng.normal(size=(3, solver.V.ndof))

    def state(t):
        return coefficients[0] + coefficients[1] * t + coefficients[2] * t * t

    times = [0.0, 1e-3, 2.5e-3, 3e-3, 4.2e-3]
    guesses = []
    for t, t_new in zip(times, times[1:]):
        solver.time = t
        solver.velocity.vec.FV().NumPy()[:] = state(t)
        solver._extrapolate_velocity(t_new)
        guesses.append(solver.velocity.vec.FV().NumPy().copy())
    scale = np.abs(state(times[-1])).max()
    assert np.abs(guesses[0] - state(times[0])).max() < 1e-15 * scale           # constant
    t0, t1, t2 = times[:3]
    linear = state(t1) + (state(t1) - state(t0)) * (t2 - t1) / (t1 - t0)
    assert np.abs(guesses[1] - linear).max() < 1e-12 * scale
    for k in (2, 3):                                                              # quadratic
        assert np.abs(guesses[k] - state(times[k + 1])).max() < 1e-11 * scale
    assert len(solver._velocity_history) == solver.EXTRAPOLATION_STATES
    # a time that does not increase (e.g. a reset clock) restarts from u*^n
    solver.time = 0.0
    solver.velocity.vec.FV().NumPy()[:] = state(0.0)
    solver._extrapolate_velocity(1e-3)
    assert np.abs(solver.velocity.vec.FV().NumPy() - state(0.0)).max() == 0.0
    assert len(solver._velocity_history) == 1
    solver.set_initial(ngsolve.y)
    assert solver._velocity_history == []


def gauge_signal(dt: float, steps: int, velocity_tolerance: float | None = None,
                 viscous_form: str = "split") -> np.ndarray:
    solver = sloshing_solver(viscous_form=viscous_form)
    if velocity_tolerance is not None:
        solver.VELOCITY_TOLERANCE = velocity_tolerance
    gauge = solver.mesh(0.0, -0.025)
    signal = []
    for _ in range(steps):
        solver.step(dt)
        signal.append(solver.pressure(gauge))
    return np.array(signal)


def test_velocity_tolerance_error_is_small_against_the_time_step_error():
    """The CG stop VELOCITY_TOLERANCE (1e-6) against 1e-10: the left-wall gauge pressure
    over 0.05 s moves by under 1 % of the change from halving dt (measured 0.1 %; over 5
    periods at h = 5 mm, dt = 1.2 ms: 1.2 %, docs/fluid.md)."""
    default = gauge_signal(2e-3, 25)
    tight = gauge_signal(2e-3, 25, velocity_tolerance=1e-10)
    halved = gauge_signal(1e-3, 50, velocity_tolerance=1e-10)[1::2]
    time_step_difference = np.sqrt(np.mean((tight - halved) ** 2))
    tolerance_difference = np.sqrt(np.mean((default - tight) ** 2))
    assert time_step_difference > 1e-3       # Pa: the comparison is not against zero
    assert tolerance_difference < 0.01 * time_step_difference


def test_split_viscous_form_is_close_to_the_full_one():
    """The split stress form (one scalar matrix, the skew part lagged) against the coupled
    implicit one: the left-wall gauge pressure over 0.05 s differs by under 10 % of the
    change from halving dt (measured 1.3 %; over 0.4 s: 2.2 %).  The lagged part vanishes
    for irrotational flow, the water here; the air has the artificial viscosity."""
    full = gauge_signal(2e-3, 25, viscous_form="full")
    split = gauge_signal(2e-3, 25, viscous_form="split")
    halved = gauge_signal(1e-3, 50, viscous_form="full")[1::2]
    time_step_difference = np.sqrt(np.mean((full - halved) ** 2))
    assert time_step_difference > 1e-3       # Pa: the comparison is not against zero
    assert np.sqrt(np.mean((split - full) ** 2)) < 0.1 * time_step_difference


def test_split_viscous_form_is_stable_when_viscosity_dominates():
    """nu = 1 m^2/s in both phases, dt nu / h^2 = 80: the split step stays bounded and the
    flow dies away (measured: max |u*| peaks at 5.0 mm/s and falls to 1.9 mm/s after 30
    steps; the full form: 0.7 mm/s).  The split with only the transposed part lagged grew
    to 55 m/s in the same 30 steps (and at nu = 1e-2 too), which this test would catch."""
    solver = sloshing_solver(viscous_form="split", nu=1.0)
    peaks = []
    for _ in range(30):
        solver.step(2e-3)
        peaks.append(np.abs(solver.velocity.vec.FV().NumPy()).max())
    assert max(peaks) < 0.02
    assert peaks[-1] < 0.6 * max(peaks)
    assert all(later <= earlier for earlier, later in zip(peaks[-10:], peaks[-9:]))


def test_element_mean_tau_transport_is_close_to_the_pointwise_one():
    """The solver's level-set transport takes the element mean of the SUPG tau.  With a
    velocity of Courant number up to 0.2 (h = 5 mm, dt = 2 ms, |u| <= 0.5 m/s) one step
    moves phi to within 1e-5 of the pointwise-tau step's displacement (measured 8e-8)."""
    from moorfsi.fluid import interface
    solver = sloshing_solver()
    solver._build_forms()
    assert solver._transport.element_tau is not None
    x, y = ngsolve.x, ngsolve.y
    velocity = ngsolve.GridFunction(solver.V)
    velocity.Set(ngsolve.CF((0.5 * ngsolve.sin(np.pi * x / 0.1) * ngsolve.cos(20 * y),
                             0.3 * ngsolve.cos(np.pi * x / 0.1))))
    start = solver.phi.vec.FV().NumPy().copy()
    results, taus = [], []
    for element_tau in (False, True):
        solver.phi.vec.FV().NumPy()[:] = start
        transport = interface.LevelSetTransport(solver.phi, velocity, solver.dx, element_tau=element_tau)
        transport(0.002)
        results.append(solver.phi.vec.FV().NumPy().copy())
        taus.append(transport.element_tau)
    pointwise, element = results
    displacement = np.abs(pointwise - start).max()
    assert displacement > 1e-4
    assert np.abs(element - pointwise).max() < 1e-5 * displacement
    tau = taus[1].vec.FV().NumPy()                   # dt/2 / sqrt(1 + C^2), C <= 0.2
    assert np.all(tau > 0.001 / np.sqrt(1 + 0.25 ** 2)) and np.all(tau <= 0.001 + 1e-15)
    assert tau.min() < 0.999 * 0.001                 # the velocity enters tau


def test_heaviside_polynomial_sine_equals_sin():
    """H_eps uses a Taylor-polynomial sine on [-pi, pi]: equal to sin (and H to the
    formula with sin, and to heaviside_numpy) within 1e-15 over and beyond the band."""
    import math
    from moorfsi.fluid import interface
    mesh = tank_mesh(Tank(length=0.1, height=0.1, depth=0.05, h_far=0.02, h_surface=0.02))
    point = mesh(0.05, -0.01)
    eps = 0.003
    for value in np.linspace(-2 * eps, 2 * eps, 401):
        x = math.pi * value / eps
        if abs(x) <= math.pi:
            assert abs(interface.sine_on_half_period(ngsolve.CF(x))(point) - math.sin(x)) < 1e-15
        else:
            assert abs(interface.sine_on_half_period(ngsolve.CF(x))(point) - math.sin(math.copysign(math.pi, x))) < 1e-15
        h = interface.heaviside(ngsolve.CF(value), eps)(point)
        assert abs(h - interface.heaviside_numpy(np.array([value]), eps)[0]) < 1e-15
