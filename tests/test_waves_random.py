"""Spectra, irregular, focused and time-series waves, ramp-in and relaxation zones."""

import math

import numpy as np
import pytest

from moorfsi.waves import (
    JONSWAP,
    Airy,
    Focused,
    Irregular,
    PiersonMoskowitz,
    Ramp,
    RelaxationZone,
    TimeSeriesWave,
    blending_function,
    component_frequencies,
    default_relaxation_strength,
    goda_beta,
    relaxation_acceleration,
    tank_zones,
    zone_length,
)


@pytest.mark.parametrize("gamma", [1.0, 2.0, 3.3, 5.0, 7.0])
def test_jonswap_hs_from_m0_of_discretised_spectrum(gamma):
    spectrum = JONSWAP(2.5, 9.0, gamma)
    wave = Irregular(spectrum, 60.0, 200, 0.3 / 9.0, 4.0 / 9.0, seed=1)
    assert abs(wave.significant_height() / 2.5 - 1.0) < 0.01


@pytest.mark.parametrize("gamma", [1.0, 3.3, 7.0])
def test_jonswap_peak_at_tp(gamma):
    spectrum = JONSWAP(1.0, 10.0, gamma)
    f = np.linspace(0.05, 0.3, 250001)
    assert f[np.argmax(spectrum(f))] == pytest.approx(0.1, abs=2e-6)


def test_goda_literal_normalisation_and_pm_limit():
    # Goda's beta_J (III.56) is fitted to H_1/3: 4 sqrt(m0) is 3.4 % above Hs at gamma 3.3
    literal = JONSWAP(1.0, 10.0, 3.3, normalisation="goda")
    assert literal.beta == goda_beta(3.3)
    assert literal.significant_height() == pytest.approx(1.0336, abs=2e-4)
    # gamma = 1 has the Pierson-Moskowitz shape
    f = np.linspace(0.05, 0.5, 50)
    assert np.allclose(JONSWAP(1.0, 10.0, 1.0)(f), PiersonMoskowitz(1.0, 10.0)(f), rtol=1e-10)
    assert PiersonMoskowitz(3.0, 12.0).significant_height() == pytest.approx(3.0, rel=1e-10)


def test_spectrum_errors_name_the_argument():
    with pytest.raises(ValueError, match="hs"):
        JONSWAP(-1.0, 10.0)
    with pytest.raises(ValueError, match="gamma"):
        JONSWAP(1.0, 10.0, gamma=0.5)
    with pytest.raises(ValueError, match="f_min"):
        Irregular(JONSWAP(1, 10), 50.0, 10, 0.5, 0.1, seed=0)


def test_irregular_is_reproducible_and_seeded():
    spectrum = JONSWAP(2.0, 10.0)
    a = Irregular(spectrum, 50.0, 50, 0.05, 0.4, seed=7)
    b = Irregular(spectrum, 50.0, 50, 0.05, 0.4, seed=7)
    c = Irregular(spectrum, 50.0, 50, 0.05, 0.4, seed=8)
    t = np.linspace(0, 100, 11)
    assert np.array_equal(a.elevation(0, 0, t), b.elevation(0, 0, t))
    assert not np.allclose(a.elevation(0, 0, t), c.elevation(0, 0, t))
    # the elevation is the sum of the components (III.57)
    x = 13.0
    expected = np.sum(a.amplitudes[:, None] * np.cos(a.wavenumbers[:, None] * x - a.omegas[:, None] * t + a.phases[:, None]), axis=0)
    assert np.allclose(a.elevation(x, 0.0, t), expected, atol=1e-13)


def test_directional_spreading_cos2s():
    wave = Irregular(JONSWAP(2.0, 10.0), 50.0, 4000, 0.05, 0.4, seed=3, heading=0.5,
                     spreading=10.0)
    spread = wave.headings - 0.5
    # cos^{2s}(theta/2) ~ exp(-s theta^2 / 4): standard deviation sqrt(2/s) ~ 0.447 rad
    assert abs(np.mean(spread)) < 0.03
    assert np.std(spread) == pytest.approx(math.sqrt(2 / 10.0), rel=0.1)
    # same phases with and without spreading for the same seed
    plain = Irregular(JONSWAP(2.0, 10.0), 50.0, 4000, 0.05, 0.4, seed=3, heading=0.5)
    assert np.array_equal(plain.phases, wave.phases)


def test_focused_elevation_equals_focus_amplitude():
    for depth in (0.4, math.inf):
        wave = Focused(JONSWAP(0.0365, 1.0), depth, 29, 0.6, 1.6, focus_x=7.0,
                       focus_time=20.0, focus_amplitude=0.06)
        assert abs(wave.elevation(7.0, 0.0, 20.0) - 0.06) < 1e-10
        assert wave.amplitudes.sum() == pytest.approx(0.06, rel=1e-14)
        assert wave.frequencies[0] == 0.6 and wave.frequencies[-1] == pytest.approx(1.6)
        # elsewhere the elevation is lower
        t = np.linspace(10, 30, 2001)
        assert np.max(wave.elevation(7.0, 0.0, t)) <= 0.06 + 1e-12


def test_focus_shift_moves_linear_focus_V16():
    wave = Focused(JONSWAP(0.0365, 1.0), 0.4, 29, 0.6, 1.6, 7.0, 20.0, 0.06, focus_shift=0.5)
    assert abs(wave.elevation(6.5, 0.0, 20.0) - 0.06) < 1e-10
    assert wave.elevation(7.0, 0.0, 20.0) < 0.06 - 1e-3


def test_timeseries_wave_reproduces_the_record():
    rng = np.random.default_rng(0)
    t = np.arange(512) * 0.05 + 3.0
    record = 0.01 + 0.1 * np.sin(2 * math.pi * 0.4 * t) + 0.02 * rng.standard_normal(t.size)
    wave = TimeSeriesWave(t, record, 5.0, gauge_x=2.0)
    assert wave.mean_level == pytest.approx(np.mean(record))
    assert np.allclose(wave.elevation(2.0, 0.0, t), record - np.mean(record), atol=1e-12)
    # away from the gauge each component travels with its own celerity
    band = TimeSeriesWave(t, record, 5.0, gauge_x=2.0, f_min=0.3, f_max=0.5)
    assert band.n_components < wave.n_components
    with pytest.raises(ValueError, match="uniformly"):
        TimeSeriesWave(np.r_[t[:-1], t[-1] + 0.01], record, 5.0)


def test_ramp_starts_at_rest_and_reaches_the_wave():
    wave = Airy(1.0, 8.0, 30.0)
    ramped = Ramp(wave, 16.0)
    assert ramped.wavelength == wave.wavelength
    x = np.linspace(0, 100, 5)
    assert np.all(ramped.elevation(x, 0.0, 0.0) == 0.0)
    assert np.all(ramped.velocity(x, 0.0, -1.0, 0.0) == 0.0)
    assert np.allclose(ramped.velocity(x, 0.0, -1.0, 20.0), wave.velocity(x, 0.0, -1.0, 20.0))
    t = 5.0
    dt = 1e-5
    fd = (ramped.velocity(x, 0.0, -1.0, t + dt) - ramped.velocity(x, 0.0, -1.0, t - dt)) / (2 * dt)
    assert np.allclose(ramped.acceleration(x, 0.0, -1.0, t, kind="local"), fd, atol=1e-8)


def test_blending_function_III65():
    assert blending_function(0.0) == 0.0
    assert blending_function(1.0) == pytest.approx(1.0, abs=1e-15)
    d = np.linspace(0, 1, 101)
    values = blending_function(d)
    assert np.all(np.diff(values) >= 0)
    assert values[50] == pytest.approx((math.exp(0.5**3.5) - 1) / (math.e - 1))


def test_relaxation_zones():
    wave = Airy(0.1, 2.0, 1.0)
    assert default_relaxation_strength(2.0) == 15.0
    zones = tank_zones(0.0, 20.0, 2.0, wave.wavelength)
    generation, absorption = zones
    assert generation.length == pytest.approx(wave.wavelength)
    assert absorption.length == pytest.approx(2 * wave.wavelength)
    assert generation.blending(0.0) == pytest.approx(1.0)
    assert generation.blending(wave.wavelength) == 0.0
    assert absorption.blending(20.0) == pytest.approx(1.0)
    assert generation.blending(10.0) == 0.0
    x = np.array([0.2, 10.0, 19.9])
    z = np.full(3, -0.3)
    u = np.zeros((3, 3))
    forcing = relaxation_acceleration(zones, u, wave, x, 0.0, z, 1.0)
    target = wave.velocity(x, 0.0, z, 1.0)
    # generation zone pulls towards the wave, absorption towards rest, interior nothing
    assert np.allclose(forcing[0], 15.0 * generation.blending(0.2) * target[0])
    assert np.all(forcing[1] == 0.0)
    moving = np.ones((3, 3))
    assert np.all(absorption.relaxation_acceleration(moving, wave, x, 0.0, z, 1.0)[2] < 0)
    assert zone_length(9.0, "m") == 9.0
    assert zone_length(2.0, "wavelengths", 3.0) == 6.0
    with pytest.raises(ValueError, match="unit"):
        zone_length(1.0, "feet")
    with pytest.raises(ValueError, match="fit"):
        tank_zones(0.0, 5.0, 2.0, wave.wavelength)
    with pytest.raises(ValueError, match="kind"):
        RelaxationZone("sponge", 0.0, 1.0, 1.0)


def test_component_frequencies():
    f, df = component_frequencies(4, 0.1, 0.5)
    assert np.allclose(f, [0.15, 0.25, 0.35, 0.45]) and np.allclose(df, 0.1)
    f, df = component_frequencies(29, 0.6, 1.6, "endpoints")
    assert f.size == 29 and f[-1] == pytest.approx(1.6) and df[0] == pytest.approx(1 / 28)
