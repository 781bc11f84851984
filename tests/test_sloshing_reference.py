"""The third-order standing wave (Tadjbakhsh & Keller 1960) used as the V.2.1 reference.

Every free-surface check evaluates the exact (untruncated) boundary conditions at
z = eta with finite differences, so a wrong coefficient shows up as a residual of
lower order in eps = k a than eps^4.
"""

import math

import numpy as np
import pytest

from moorfsi.analysis import correlation_error, mean_period
from moorfsi.fluid.sloshing import LinearSloshingMode, ThirdOrderSloshingMode, third_order_coefficients

L, DEPTH, A = 0.1, 0.05, 0.005          # thesis V.2.1
G = 9.81


def _mode(amplitude=A, depth=DEPTH, **kw):
    return ThirdOrderSloshingMode(tank_length=L, depth=depth, amplitude=amplitude, gravity=G, **kw)


def _surface_residuals(mode):
    """Max over x in [0, L], t in one period of the kinematic and dynamic residuals at
    z = eta, made dimensionless by sqrt(g/k) (velocity) and g/k (potential per time)."""
    k = mode.wavenumber
    x = np.linspace(0.0, L, 41)[:, None]
    t = np.linspace(0.0, mode.period, 37)[None, :]
    dt, dx = 1e-6 * mode.period, 1e-6 * L
    eta = mode.elevation(x, t)
    eta_t = (mode.elevation(x, t + dt) - mode.elevation(x, t - dt)) / (2 * dt)
    eta_x = (mode.elevation(x + dx, t) - mode.elevation(x - dx, t)) / (2 * dx)
    u, w = mode.velocity(x, eta, t)
    phi_t = (mode.potential(x, eta, t + dt) - mode.potential(x, eta, t - dt)) / (2 * dt)
    kinematic = (eta_t + u * eta_x - w) / math.sqrt(G / k)
    dynamic = (phi_t + (u ** 2 + w ** 2) / 2 + G * eta) / (G / k)
    pressure = mode.pressure(x, eta, t) / (mode.rho_water * G / k)
    return np.abs(kinematic).max(), np.abs(dynamic).max(), np.abs(pressure).max()


@pytest.mark.parametrize("depth", [DEPTH, 0.02, 0.2])
@pytest.mark.parametrize("normalisation", ["tadjbakhsh_keller", "first_harmonic"])
def test_free_surface_residuals_are_fourth_order(depth, normalisation):
    amplitudes = [A, A / 2, A / 4] if depth >= DEPTH else [A / 2, A / 4, A / 8]
    residuals = np.array([_surface_residuals(_mode(a, depth, normalisation=normalisation))
                          for a in amplitudes])
    orders = np.log2(residuals[:-1] / residuals[1:])
    # kinematic, dynamic, and the truncated-Bernoulli pressure on the surface: all O(eps^4)
    assert np.all(orders >= 3.5), (residuals, orders)
    if depth == DEPTH:      # thesis case, eps = 0.157: measured max 7.5e-4 = 1.23 eps^4
        assert np.all(residuals[0] < 2 * _mode().steepness ** 4), residuals


def test_linear_solution_fails_the_same_check_at_second_order():
    """The check has teeth: the linear standing wave leaves an O(eps^2) residual."""
    def residual(a):
        lin = LinearSloshingMode(tank_length=L, depth=DEPTH, amplitude=a, gravity=G)
        k, x, t = lin.wavenumber, np.linspace(0, L, 41)[:, None], np.linspace(0, lin.period, 37)[None, :]
        dt = 1e-6 * lin.period
        eta = lin.elevation(x, t)
        eta_t = (lin.elevation(x, t + dt) - lin.elevation(x, t - dt)) / (2 * dt)
        u, w = lin.velocity(x, eta, t)
        return np.abs(eta_t + u * (lin.elevation(x + 1e-7, t) - lin.elevation(x - 1e-7, t)) / 2e-7 - w).max() \
            / math.sqrt(G / k)
    order = math.log2(residual(A) / residual(A / 2))
    assert 1.8 < order < 2.2


def test_laplace_bottom_and_walls_exact():
    mode = _mode()
    k = mode.wavenumber
    x = np.linspace(0.01, 0.09, 9)[:, None]
    z = np.linspace(-0.045, -0.005, 5)[None, :]
    t, d = 0.3 * mode.period, 1e-4 / k
    phi = lambda xx, zz: mode.potential(xx, zz, t)  # noqa: E731
    laplacian = (phi(x + d, z) + phi(x - d, z) + phi(x, z + d) + phi(x, z - d) - 4 * phi(x, z)) / d ** 2
    scale = np.abs(mode.velocity(x, z, t)[0]).max() * k
    assert np.abs(laplacian).max() < 1e-5 * scale        # central differences: O(d^2) ~ 1e-8
    # velocity is the gradient of the potential
    u, w = mode.velocity(x, z, t)
    np.testing.assert_allclose((phi(x + d, z) - phi(x - d, z)) / (2 * d), u, rtol=1e-6, atol=1e-9)
    np.testing.assert_allclose((phi(x, z + d) - phi(x, z - d)) / (2 * d), w, rtol=1e-6, atol=1e-9)
    tt = np.linspace(0, mode.period, 11)
    assert np.abs(mode.velocity(np.linspace(0, L, 11)[:, None], -DEPTH, tt)[1]).max() < 1e-15
    assert np.abs(mode.velocity(0.0, z, tt[:, None])[0]).max() < 1e-15
    assert np.abs(mode.velocity(L, z, tt[:, None])[0]).max() < 1e-12


def test_mass_conserved_and_fluid_at_rest_initially():
    mode = _mode()
    x = (np.arange(4000) + 0.5) * L / 4000
    for t in np.linspace(0, mode.period, 7):
        assert abs(mode.elevation(x, t).mean()) < 1e-12 * A
    z = np.linspace(-DEPTH, 0, 5)[None, :]
    u, w = mode.velocity(x[::400, None], z, 0.0)
    assert np.abs(u).max() == 0 and np.abs(w).max() == 0
    # crest at the left wall at t = 0, symmetric half-period later (trough of the same
    # first harmonic at the left wall), period T
    assert mode.elevation(0.0, 0.0) > 0.99 * A
    np.testing.assert_allclose(mode.elevation(x, mode.period), mode.elevation(x, 0.0), atol=1e-15)


def test_reduces_to_linear_solution():
    x = np.linspace(0, L, 21)[:, None]
    differences = []
    for a in (1e-4, 5e-5):
        mode, lin = _mode(a, normalisation="first_harmonic"), LinearSloshingMode(L, DEPTH, a, gravity=G)
        t = np.linspace(0, 2 * lin.period, 50)[None, :]
        tau_lin = t / lin.period * mode.period       # compare at the same phase
        diff = [np.abs(mode.elevation(x, tau_lin) - lin.elevation(x, t)).max() / a,
                np.abs(mode.pressure(x, -0.025, tau_lin) - lin.pressure(x, -0.025, t)).max() / (998.2 * G * a),
                np.abs(mode.velocity(x, -0.025, tau_lin)[0] - lin.velocity(x, -0.025, t)[0]).max()
                / (a * lin.angular_frequency)]
        differences.append(diff)
    differences = np.array(differences)
    assert np.all(differences[0] < 5 * mode.steepness * 2)       # relative difference O(k a)
    np.testing.assert_allclose(differences[0] / differences[1], 2.0, rtol=0.05)   # linear in a
    lin = LinearSloshingMode(L, DEPTH, 1e-6, gravity=G)
    assert abs(_mode(1e-6).period / lin.period - 1) < 1e-9        # eps^2 omega2 / w = 1e-10


def test_frequency_correction_literature_limits():
    # deep water: omega = sqrt(g k) (1 - eps^2 / 8), i.e. omega^2 = g k (1 - eps^2 / 4)
    # (Rayleigh 1915; Penney & Price 1952; Tadjbakhsh & Keller 1960 as kh -> infinity)
    assert abs(third_order_coefficients(20.0)["omega2"] + 1 / 8) < 1e-12
    # Tadjbakhsh & Keller's critical depth: the frequency correction changes sign at
    # kh = 1.058 (h / lambda = 0.168; h / L_tank = 0.337 for the first sloshing mode)
    kh = np.linspace(0.9, 1.2, 30001)
    omega2 = np.array([third_order_coefficients(v)["omega2"] for v in kh])
    root = kh[np.argmin(np.abs(omega2))]
    assert abs(root - 1.058) < 1e-3
    assert third_order_coefficients(0.5)["omega2"] > 0 > third_order_coefficients(math.pi / 2)["omega2"]
    # thesis case: kh = pi / 2, eps = 0.157: the period is 0.24 % longer than linear
    mode = _mode()
    assert 0.0023 < mode.period / mode.linear_period - 1 < 0.0025


def test_tadjbakhsh_keller_normalisation():
    """TK (and Proteus) fix eps by the potential: no eps^3 cos(x) sin(tau) term in Phi,
    which puts eps^3 w phi3[1,1] cos(k x) cos(omega t) into eta; the two normalisations
    are the same wave with k a_first_harmonic = eps (1 + eps^2 c)."""
    tk, fh = _mode(normalisation="tadjbakhsh_keller"), _mode(normalisation="first_harmonic")
    assert tk.coefficients["phi3[1,1]"] == 0.0
    c = tk.coefficients["eta3[1,1]"]
    assert 0.12 < c < 0.13                         # 0.1259 at kh = pi/2
    same = _mode(amplitude=A * (1 + tk.steepness ** 2 * c), normalisation="first_harmonic")
    t = np.linspace(0, 2 * tk.period, 200)
    scale = np.abs(tk.pressure(0.0, -0.025, t) + 998.2 * G * -0.025).max()
    assert np.abs(tk.pressure(0.0, -0.025, t) - same.pressure(0.0, -0.025, t)).max() < 2e-3 * scale
    assert np.abs(tk.pressure(0.0, -0.025, t) - fh.pressure(0.0, -0.025, t)).max() > 1e-3 * scale


def test_gauge_signal_helpers_and_bad_input():
    mode = _mode()
    t = np.linspace(0, 5 * mode.period, 5001)
    p = mode.pressure(0.0, -0.025, t)
    assert abs(mean_period(t, p, band=0.5, remove_mean=True) - mode.period) < 1e-5 * mode.period
    lin = LinearSloshingMode(L, DEPTH, A, gravity=G)
    # the third-order signal is not the linear one: crest/trough asymmetry and the period
    assert correlation_error(p, lin.pressure(0.0, -0.025, t)) > 1e-3
    with pytest.raises(ValueError, match="normalisation"):
        _mode(normalisation="stokes")
    with pytest.raises(ValueError, match="amplitude"):
        _mode(amplitude=-1.0)
    with pytest.raises(ValueError, match="k a"):
        _mode(amplitude=0.02)
    with pytest.raises(ValueError, match="kh"):
        third_order_coefficients(0.0)


def test_initial_state_for_the_solver():
    import ngsolve
    from netgen.occ import OCCGeometry, Rectangle
    from moorfsi.fluid.sloshing import third_order_initial_state
    mode = _mode()
    shape = Rectangle(L, 0.1).Face().Move((0, -DEPTH, 0))
    mesh = ngsolve.Mesh(OCCGeometry(shape, dim=2).GenerateMesh(maxh=0.02))
    level_set, velocity = third_order_initial_state(mode)
    for x in (0.0, 0.013, 0.05, 0.08, 0.1):
        eta = float(mode.elevation(x, 0.0))
        assert abs(level_set(mesh(x, eta))) < 1e-12
        assert level_set(mesh(x, eta - 0.01)) < 0 < level_set(mesh(x, eta + 0.01))
        # signed distance to first order in the slope (max slope k a = 0.16)
        assert abs(level_set(mesh(x, eta + 0.002)) - 0.002) < 0.002 * 0.02
    assert np.allclose(velocity(mesh(0.05, 0.0)), 0.0)
    with pytest.raises(ValueError, match="dim"):
        third_order_initial_state(mode, dim=1)


def test_sloshing_convergence_measures_on_synthetic_signals():
    """A first-order phase error c dt: the self-convergence order is 1, and the
    correlation error (1 - Pearson, quadratic in a small phase error) has slope 2."""
    from moorfsi.validation.fluid import GAUGE, sloshing_convergence
    mode, lin = _mode(), LinearSloshingMode(L, DEPTH, A, gravity=G)
    steps = [2.4e-3, 1.2e-3, 6e-4]
    runs = {}
    for dt in steps:
        t = np.arange(0, 5.2 * mode.period, dt)
        # the elevation decays by 1 % per period at the coarsest step, 0.25 % at the finest;
        # the pressure keeps its amplitude
        decay = np.exp(np.log(1 - 0.01 * dt / steps[0]) * t / mode.period)
        runs[dt] = dict(t=t, p=mode.pressure(*GAUGE, t * (1 - 2.0 * dt)),
                        eta=decay * mode.elevation(GAUGE[0], t * (1 - 2.0 * dt)))
    c = sloshing_convergence(runs, steps, mode, lin)
    # the loss is that of the first harmonic; the phase error does not enter it
    np.testing.assert_allclose(c["elevation_loss_per_period"], [0.01, 0.005, 0.0025], rtol=0.02)
    assert np.all(np.abs(c["amplitude_loss_per_period"]) < 1e-3)
    assert abs(c["self_order"] - 1) < 0.05
    assert np.all(np.abs(np.array(c["self_order_per_period"]) - 1) < 0.1)
    assert abs(c["order_vs_reference"] - 2) < 0.1
    np.testing.assert_allclose(c["period"], [mode.period / (1 - 2.0 * dt) for dt in steps], rtol=1e-4)
    assert c["correlation_error_linear"][-1] > c["correlation_error"][-1]
    runs[1e-3] = dict(t=np.arange(0, 5.2 * mode.period, 1e-3))
    runs[1e-3]["p"] = runs[1e-3]["eta"] = mode.pressure(*GAUGE, runs[1e-3]["t"])
    with pytest.raises(ValueError, match="divide"):
        sloshing_convergence(runs, [2.4e-3, 1e-3], mode, lin)


def test_air_frequency_ratio_against_an_energy_quotient():
    """two_layer_frequency_ratio against Rayleigh's quotient computed by quadrature: for
    the interface eta = a cos(k x) sin(omega t), each layer's potential satisfies Laplace,
    no flow through the bed or the lid and phi_z = eta_t on the interface; omega^2 is
    the potential energy (rho_w - rho_a) g a^2 / 4 per unit length over the kinetic energy
    per omega^2, here integrated numerically over the two layers' velocity fields."""
    from scipy.integrate import dblquad

    from moorfsi.fluid.sloshing import two_layer_frequency_ratio

    k, depth, air_height, rho_w, rho_a = math.pi / L, DEPTH, 0.05, 998.2, 1.205

    def kinetic_per_omega_squared(layer_depth, density):
        # phi = a cosh(k s) / (k sinh(k layer_depth)) cos(k x), s the distance from the wall
        # of that layer (bed or lid); velocity amplitude for unit omega
        def integrand(s, x):
            c = 1.0 / (k * math.sinh(k * layer_depth))
            u = -k * c * math.cosh(k * s) * math.sin(k * x)
            w = k * c * math.sinh(k * s) * math.cos(k * x)
            return 0.5 * density * (u * u + w * w)
        return dblquad(integrand, 0.0, L, 0.0, layer_depth)[0] / L

    potential = (rho_w - rho_a) * G / 4          # per unit amplitude^2 and length
    omega_two = math.sqrt(potential / (kinetic_per_omega_squared(depth, rho_w)
                                       + kinetic_per_omega_squared(air_height, rho_a)))
    omega_one = math.sqrt(G * k * math.tanh(k * depth))
    ratio = two_layer_frequency_ratio(k, depth, air_height, rho_w, rho_a)
    assert ratio == pytest.approx(omega_two / omega_one, rel=1e-9)
    # the thesis tank: the air lengthens the period by 0.12 %
    assert 1 / ratio - 1 == pytest.approx(1.208e-3, rel=1e-3)


def test_air_frequency_ratio_limits_and_mode():
    """No air: ratio 1; deep layers: the classical interfacial wave sqrt((1 - r)/(1 + r));
    ThirdOrderSloshingMode with rho_air scales omega (and so the signals' time) only."""
    from moorfsi.fluid.sloshing import two_layer_frequency_ratio

    k = math.pi / L
    assert two_layer_frequency_ratio(k, DEPTH, 0.05, 998.2, 0.0) == 1.0
    r = 0.3
    assert two_layer_frequency_ratio(k, 50.0, math.inf, 1.0, r) == pytest.approx(math.sqrt((1 - r) / (1 + r)))
    single, air = _mode(), _mode(rho_air=1.205, air_height=0.05)
    factor = air.angular_frequency / single.angular_frequency
    assert factor == pytest.approx(two_layer_frequency_ratio(k, DEPTH, 0.05, single.rho_water, 1.205))
    t = np.linspace(0, 2 * single.period, 50)
    np.testing.assert_allclose(air.pressure(0.0, -0.025, t / factor), single.pressure(0.0, -0.025, t), atol=1e-9)
    np.testing.assert_allclose(air.initial_elevation_terms(), single.initial_elevation_terms())
    with pytest.raises(ValueError, match="rho_air"):
        _mode(rho_air=2000.0)
    with pytest.raises(ValueError, match="air_height"):
        _mode(air_height=0.0)
