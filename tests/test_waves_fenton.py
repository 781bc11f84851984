"""Fenton stream-function waves: the solver, and the comparison with raschii.

raschii (Apache-2.0, a test dependency) implements Rienecker & Fenton (1981) with z from
the seabed, Eulerian current zero (c = B0) and a Newton tolerance of 1e-8 on its
residuals; for infinite depth it uses depth = 25 wavelengths.  We give raschii our
wavelength and compare its period, crest elevation and velocities, so both describe the
same wave; the raschii period-mode wavelength (its secant search stops at 1e-4 m) is
compared in the slow validation case ``fenton-raschii``.
"""

import math

import numpy as np
from wave_checks import assert_derivatives_match_finite_differences
import pytest

from moorfsi.waves import Airy, Fenton, fenton_breaking_height
from moorfsi.waves.fenton import _residual_and_jacobian, _linear_start

raschii = pytest.importorskip("raschii")

# (period s, depth m, H / H_break): deep to shallow, 0.1 to 0.9 of the limit
WAVES = [(8.0, math.inf, 0.9), (6.0, 200.0, 0.5), (8.0, 30.0, 0.7), (10.0, 10.0, 0.9),
         (12.0, 5.0, 0.3), (3.0, 2.0, 0.1), (20.0, 5.0, 0.6)]


def test_jacobian_matches_finite_differences():
    n = 8
    z = _linear_start(n, 0.2, 0.9, 1.3, 0.05)
    z[n + 6:] = 1e-3 * np.arange(1, n)  # a generic point, not the linear solution
    f0, jac = _residual_and_jacobian(z, n, 0.2, 0.9, 1.3, 0.05, "stokes")
    fd = np.empty_like(jac)
    for i in range(z.size):
        h = 1e-7 * max(1.0, abs(z[i]))
        zp, zm = z.copy(), z.copy()
        zp[i] += h
        zm[i] -= h
        fd[:, i] = (_residual_and_jacobian(zp, n, 0.2, 0.9, 1.3, 0.05, "stokes")[0]
                    - _residual_and_jacobian(zm, n, 0.2, 0.9, 1.3, 0.05, "stokes")[0]) / (2 * h)
    assert np.max(np.abs(fd - jac)) < 1e-7


def test_small_wave_tends_to_airy():
    for depth in (10.0, math.inf):
        fenton = Fenton(0.001, 7.0, depth, n_fourier=10)
        airy = Airy(0.001, 7.0, depth)
        # second-order corrections are O((kH)^2) ~ 1e-8
        assert fenton.wavelength == pytest.approx(airy.wavelength, rel=1e-6)
        u_f = fenton.velocity(0.0, 0.0, -2.0, 0.0)
        u_a = airy.velocity(0.0, 0.0, -2.0, 0.0)
        assert u_f[0] == pytest.approx(u_a[0], rel=1e-3)


@pytest.mark.parametrize("period, depth, ratio", WAVES[:3])
def test_surface_conditions_between_collocation_points(period, depth, ratio):
    """Kinematic and dynamic conditions hold between the collocation points too (the
    truncation error of N = 30 terms), and the bottom is impermeable."""
    height = ratio * fenton_breaking_height(period, depth)
    wave = Fenton(height, period, depth, n_fourier=30)
    x = np.linspace(0, wave.wavelength, 97)
    eta = wave.elevation(x, 0.0, 0.0)
    velocity = wave.velocity(x, 0.0, eta, 0.0)
    slope = np.gradient(eta, x, edge_order=2)
    # steady in the wave frame: (u - c) eta_x = w
    kinematic = (velocity[:, 0] - wave.celerity) * slope - velocity[:, 2]
    assert np.max(np.abs(kinematic)) < 1e-3 * wave.celerity * wave.height / wave.wavelength * 10
    # p = 0 on the surface: dynamic pressure = rho g eta
    pressure = wave.dynamic_pressure(x, 0.0, eta, 0.0, water_density=1.0)
    assert np.max(np.abs(pressure - 9.81 * eta)) < 1e-6 * 9.81 * wave.height
    if math.isfinite(depth):
        w_bottom = wave.velocity(x, 0.0, -depth, 0.0)[:, 2]
        assert np.max(np.abs(w_bottom)) < 1e-12


def test_fenton_local_and_material_acceleration_by_finite_differences():
    wave = Fenton(3.0, 8.0, 25.0, n_fourier=20, heading=0.3)
    x = np.linspace(0, 80, 9)
    y = np.linspace(-5, 5, 9)
    z = np.linspace(-20, -1, 9)
    t = np.linspace(0, 4, 9)
    gradient = assert_derivatives_match_finite_differences(wave, x, y, z, t, atol=1e-7)
    assert np.allclose(np.trace(gradient, axis1=-2, axis2=-1), 0.0, atol=1e-12)


def test_current_criteria():
    eulerian = Fenton(2.0, 8.0, 20.0, n_fourier=20, current=0.5)
    assert eulerian.eulerian_current == pytest.approx(0.5, abs=1e-10)
    # the time-mean velocity at a fixed point below the trough is the current
    t = np.linspace(0, 8.0, 64, endpoint=False)
    assert np.mean(eulerian.velocity(0.0, 0.0, -5.0, t)[:, 0]) == pytest.approx(0.5, abs=1e-10)
    stokes = Fenton(2.0, 8.0, 20.0, n_fourier=20, criterion="stokes")
    assert stokes.mass_transport_velocity == pytest.approx(0.0, abs=1e-10)
    assert stokes.eulerian_current < 0  # the return current
    # the depth-integrated mean flux below the surface vanishes: check by quadrature
    x = np.linspace(0, stokes.wavelength, 200, endpoint=False)
    flux = []
    for xi in x:
        eta = stokes.elevation(xi, 0.0, 0.0)
        zs = np.linspace(-20.0, eta, 400)
        flux.append(np.trapezoid(stokes.velocity(xi, 0.0, zs, 0.0)[:, 0], zs))
    assert abs(np.mean(flux)) < 1e-4 * stokes.celerity * 20.0


def test_thesis_coefficients_reproduce_the_series():
    wave = Fenton(2.0, 7.0, 15.0, n_fourier=16)
    k, g = wave.k, 9.81
    x, z = 11.0, -3.0
    j = np.arange(1, 17)
    theta = k * x
    u = (wave.celerity - wave.mean_flow_wave_frame + math.sqrt(g / k) * np.sum(
        j * wave.B_dimensionless * np.cosh(j * k * (z + 15)) / np.cosh(j * k * 15) * np.cos(j * theta)))
    assert wave.velocity(x, 0.0, z, 0.0)[0] == pytest.approx(u, rel=1e-12)
    eta = np.sum(wave.A * np.cos(np.arange(17) * theta))
    assert wave.elevation(x, 0.0, 0.0) == pytest.approx(eta, rel=1e-12)


def test_too_steep_wave_raises():
    from moorfsi.waves import FentonConvergenceError

    with pytest.raises((FentonConvergenceError, ValueError)):
        Fenton(1.6 * fenton_breaking_height(8.0, 30.0), 8.0, 30.0, n_fourier=20)


@pytest.mark.parametrize("period, depth, ratio", WAVES)
def test_against_raschii(period, depth, ratio):
    n = 20
    height = ratio * fenton_breaking_height(period, depth)
    ours = Fenton(height, period, depth, n_fourier=n)
    model, _ = raschii.get_wave_model("Fenton")
    offset = depth if math.isfinite(depth) else 3.0 * ours.wavelength  # z from the bed
    theirs = model(height=height, depth=offset, length=ours.wavelength, N=n)
    tol = 1e-4
    assert theirs.period == pytest.approx(period, rel=tol)
    crest = theirs.surface_elevation(0.0, 0.0) - offset
    assert ours.crest_elevation == pytest.approx(crest, rel=tol)
    xs = np.array([0.0, ours.wavelength / 2])
    zs = np.array([ours.crest_elevation, ours.trough_elevation])
    v_theirs = theirs.velocity(xs, zs + offset, 0.0, all_points_wet=True)
    v_ours = ours.velocity(xs, 0.0, zs, 0.0)
    scale = np.max(np.abs(v_theirs))
    assert np.max(np.abs(v_ours[:, [0, 2]] - v_theirs)) < tol * scale
    assert v_ours[0, 0] == pytest.approx(v_theirs[0, 0], rel=tol)
    assert v_ours[1, 0] == pytest.approx(v_theirs[1, 0], rel=tol)
