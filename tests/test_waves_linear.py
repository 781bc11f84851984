"""Linear waves: dispersion, and the boundary-value problem checked numerically.

Finite differences with step h have truncation error O(h^2); the tolerances below are
set from that (h = 1e-3 wavelength-relative, errors ~1e-6 relative) with margin.
"""

import math

import numpy as np
from wave_checks import assert_derivatives_match_finite_differences
import pytest

from moorfsi.waves import Airy, LinearWaveSum, wavenumber

G = 9.81


@pytest.mark.parametrize("depth", [0.4, 5.0, 30.0, 200.0, 5000.0, math.inf])
def test_dispersion_residual_below_1e12(depth):
    omega = np.geomspace(0.05, 40.0, 200)
    k = wavenumber(omega, depth, G)
    tanh = 1.0 if math.isinf(depth) else np.tanh(k * depth)
    residual = G * k * tanh / omega**2 - 1.0
    assert np.max(np.abs(residual)) < 1e-12


def test_dispersion_rejects_bad_input():
    with pytest.raises(ValueError, match="omega"):
        wavenumber(-1.0, 10.0)
    with pytest.raises(ValueError, match="depth"):
        wavenumber(1.0, 0.0)


def test_airy_wavelength_matches_III50():
    wave = Airy(1.0, 8.0, 30.0)
    lam = wave.wavelength
    expected = G * 8.0**2 / (2 * math.pi) * math.tanh(2 * math.pi * 30.0 / lam)
    assert abs(lam - expected) < 1e-10 * lam
    assert abs(Airy(1.0, 8.0, math.inf).wavelength - G * 64 / (2 * math.pi)) < 1e-9


CASES = [(1.0, 8.0, 30.0, 0.0), (0.5, 3.0, math.inf, 0.0), (0.02, 1.2, 0.4, 0.7),
         (2.0, 12.0, 15.0, -2.0)]


def _points(wave, rng, n=40):
    lam = wave.wavelength
    depth = min(wave.depth, lam)
    x = rng.uniform(0, lam, n)
    y = rng.uniform(-lam, lam, n)
    z = rng.uniform(-0.95 * depth, 0.0, n)
    t = rng.uniform(0, wave.period, n)
    return x, y, z, t


@pytest.mark.parametrize("height, period, depth, heading", CASES)
def test_airy_laplace_and_irrotational(height, period, depth, heading):
    wave = Airy(height, period, depth, heading=heading, phase=0.3)
    rng = np.random.default_rng(1)
    x, y, z, t = _points(wave, rng)
    h = 1e-4 * wave.wavelength  # truncation error 2 (k h)^2 / 6 = 1.3e-7 of the gradient
    gradient = np.empty(x.shape + (3, 3))
    for axis in range(3):
        shift = [np.zeros_like(x) for _ in range(3)]
        shift[axis] = np.full_like(x, h)
        plus = wave.velocity(x + shift[0], y + shift[1], z + shift[2], t)
        minus = wave.velocity(x - shift[0], y - shift[1], z - shift[2], t)
        gradient[..., axis] = (plus - minus) / (2 * h)
    divergence = np.trace(gradient, axis1=-2, axis2=-1)
    curl = gradient - np.swapaxes(gradient, -1, -2)
    reference = np.max(np.abs(gradient))
    assert np.max(np.abs(divergence)) < 1e-6 * reference
    assert np.max(np.abs(curl)) < 1e-6 * reference
    # the analytic gradient agrees with the finite differences
    analytic = wave.velocity_gradient(x, y, z, t)
    assert np.max(np.abs(analytic - gradient)) < 1e-6 * reference


@pytest.mark.parametrize("height, period, depth, heading", CASES)
def test_airy_free_surface_and_bottom_conditions(height, period, depth, heading):
    wave = Airy(height, period, depth, heading=heading, phase=-1.1)
    rng = np.random.default_rng(2)
    x, y, _, t = _points(wave, rng)
    zero = np.zeros_like(x)
    # kinematic (linearised at z = 0): d eta / dt = w
    dt = 1e-4 * wave.period
    deta_dt = (wave.elevation(x, y, t + dt) - wave.elevation(x, y, t - dt)) / (2 * dt)
    w_surface = wave.velocity(x, y, zero, t)[..., 2]
    scale = wave.omega * wave.amplitude
    assert np.max(np.abs(deta_dt - w_surface)) < 1e-6 * scale
    # dynamic (linearised): p_d(z=0) = rho g eta, i.e. d phi/dt + g eta = 0
    rho = 1000.0
    pressure = wave.dynamic_pressure(x, y, zero, t, water_density=rho)
    assert np.max(np.abs(pressure - rho * G * wave.elevation(x, y, t))) < 1e-9 * rho * G * wave.amplitude
    # dynamic pressure is -rho d phi/dt: its time derivative is -rho d2 phi/dt2 and
    # d p / dx = -rho du/dt (linear momentum)
    h = 1e-3 * wave.wavelength
    zlev = np.full_like(x, -0.2 * min(wave.depth, wave.wavelength))
    dp_dx = (wave.dynamic_pressure(x + h, y, zlev, t, rho) - wave.dynamic_pressure(x - h, y, zlev, t, rho)) / (2 * h)
    du_dt = wave.acceleration(x, y, zlev, t, kind="local")[..., 0]
    assert np.max(np.abs(dp_dx + rho * du_dt)) < 1e-5 * rho * scale * wave.omega
    # bottom: w = 0 at z = -d
    if math.isfinite(depth):
        w_bottom = wave.velocity(x, y, np.full_like(x, -depth), t)[..., 2]
        assert np.max(np.abs(w_bottom)) < 1e-13 * scale
    else:
        deep = wave.velocity(x, y, np.full_like(x, -3 * wave.wavelength), t)
        assert np.max(np.abs(deep)) < 1e-8 * scale


def test_airy_local_and_material_acceleration():
    wave = Airy(1.5, 7.0, 20.0, heading=0.4)
    rng = np.random.default_rng(3)
    x, y, z, t = _points(wave, rng)
    dt = 1e-4 * wave.period
    fd = (wave.velocity(x, y, z, t + dt) - wave.velocity(x, y, z, t - dt)) / (2 * dt)
    local = wave.acceleration(x, y, z, t, kind="local")
    assert np.max(np.abs(local - fd)) < 1e-6 * wave.omega**2 * wave.amplitude
    material = wave.acceleration(x, y, z, t)
    gradient = wave.velocity_gradient(x, y, z, t)
    expected = local + np.einsum("...ij,...j->...i", gradient, wave.velocity(x, y, z, t))
    assert np.allclose(material, expected, rtol=0, atol=1e-14)
    with pytest.raises(ValueError, match="kind"):
        wave.acceleration(x, y, z, t, kind="eulerian")


def test_airy_formulas_III46_to_III49():
    height, period, depth = 1.0, 6.0, 12.0
    wave = Airy(height, period, depth, phase=0.2)
    x, z, t = 3.0, -2.0, 1.3
    a, k, w = height / 2, wave.k, wave.omega
    arg = k * x - w * t + 0.2
    assert wave.elevation(x, 0.0, t) == pytest.approx(a * math.cos(arg), abs=1e-15)
    u = wave.velocity(x, 0.0, z, t)
    assert u[0] == pytest.approx(w * a * math.cosh(k * (z + depth)) / math.sinh(k * depth) * math.cos(arg), rel=1e-13)
    assert u[2] == pytest.approx(w * a * math.sinh(k * (z + depth)) / math.sinh(k * depth) * math.sin(arg), rel=1e-13)
    assert u[1] == 0.0


def test_broadcasting_shapes():
    wave = Airy(1.0, 8.0, 30.0)
    x = np.linspace(0, 100, 7)[:, None]
    t = np.linspace(0, 8, 5)[None, :]
    assert wave.elevation(x, 0.0, t).shape == (7, 5)
    assert wave.velocity(x, 0.0, -1.0, t).shape == (7, 5, 3)
    assert wave.acceleration(x, 0.0, -1.0, t).shape == (7, 5, 3)
    assert wave.dynamic_pressure(x, 0.0, -1.0, t).shape == (7, 5)
    assert wave.velocity(1.0, 2.0, -1.0, 0.0).shape == (3,)


def test_heading_rotates_the_field():
    base = Airy(1.0, 8.0, 30.0)
    turned = Airy(1.0, 8.0, 30.0, heading=math.pi / 2)
    assert turned.elevation(0.0, 17.0, 2.0) == pytest.approx(base.elevation(17.0, 0.0, 2.0), abs=1e-14)
    u_base = base.velocity(17.0, 0.0, -3.0, 2.0)
    u_turned = turned.velocity(0.0, 17.0, -3.0, 2.0)
    assert np.allclose(u_turned, [0.0, u_base[0], u_base[2]], atol=1e-14)


def test_wheeler_stretching_surface_value_and_chain_rule():
    sum_wave = LinearWaveSum([0.5, 0.3], [0.12, 0.2], [0.0, 1.0], [0.0, 0.3], 25.0,
                             stretching="wheeler")
    plain = LinearWaveSum([0.5, 0.3], [0.12, 0.2], [0.0, 1.0], [0.0, 0.3], 25.0)
    x = np.linspace(0, 50, 11)
    y = np.zeros_like(x)
    t = np.full_like(x, 3.0)
    eta = sum_wave.elevation(x, y, t)
    # at the free surface the stretched velocity is the linear one at z = 0
    assert np.allclose(sum_wave.velocity(x, y, eta, t), plain.velocity(x, y, 0 * x, t), atol=1e-14)
    # at the seabed stretching leaves the field unchanged
    assert np.allclose(sum_wave.velocity(x, y, -25.0 + 0 * x, t), plain.velocity(x, y, -25.0 + 0 * x, t), atol=1e-14)
    # above the surface: zero
    assert np.all(sum_wave.velocity(x, y, eta + 0.01, t) == 0.0)
    # chain rule: local acceleration and gradient against finite differences
    z = 0.5 * eta - 3.0
    assert_derivatives_match_finite_differences(sum_wave, x, y, z, t, atol=1e-8)
