"""moorfsi.waves.second_order against Stokes's second-order wave (an independent formula)."""

import math

import numpy as np
import pytest

from moorfsi.waves import Airy
from moorfsi.waves.second_order import sum_frequency_coefficients, sum_frequency_elevation


@pytest.mark.parametrize("kd", [0.5, 1.0, 1.717, 3.0, 10.0])
def test_one_component_is_stokes_second_order(kd):
    """B+_ii = (k/4) cosh kd (2 + cosh 2kd) / sinh^3 kd (Stokes 1847; e.g. Dean &
    Dalrymple 1991, eq. 11.49), to 1e-12 relative."""
    k = 1.3
    b = sum_frequency_coefficients([k], kd / k)[0, 0]
    stokes = k / 4 * math.cosh(kd) * (2 + math.cosh(2 * kd)) / math.sinh(kd) ** 3
    assert b == pytest.approx(stokes, rel=1e-12)


def test_deep_water_limit_and_symmetry():
    k = np.array([0.5, 1.0, 2.0])
    B = sum_frequency_coefficients(k, math.inf)
    assert np.diag(B) == pytest.approx(k / 2, rel=1e-12)      # deep-water Stokes: k a^2 / 2
    assert B == pytest.approx(B.T, rel=1e-12)
    # 1 km of depth is deep water for these wavenumbers
    assert sum_frequency_coefficients(k, 1000.0) == pytest.approx(B, rel=1e-9)


def test_elevation_of_one_airy_wave():
    wave = Airy(height=0.1, period=1.2, depth=0.5)
    x, t = np.linspace(0, 3, 7), 0.37
    kd = wave.wavenumbers[0] * wave.depth
    a, k = wave.amplitudes[0], wave.wavenumbers[0]
    psi = k * x - wave.omegas[0] * t + wave.phases[0]
    expected = a**2 * k / 4 * math.cosh(kd) * (2 + math.cosh(2 * kd)) / math.sinh(kd) ** 3 * np.cos(2 * psi)
    assert sum_frequency_elevation(wave, x, t) == pytest.approx(expected, rel=1e-10, abs=1e-15)
