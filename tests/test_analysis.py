"""moorfsi.analysis against analytic signals.

Tolerances are stated per check: "exact" checks are rounding-level (1e-9 .. 1e-12);
sampled extrema and interpolated crossings carry the sampling error of the grid
(dt = T/1000 unless stated); noisy records use a fixed seed and a bound of about five
standard errors of the estimator.
"""

import math

import numpy as np
import pytest

from moorfsi import analysis

RNG_SEED = 20240612


def damped_cosine(t, amplitude, zeta, period_natural):
    """x0 e^{-zeta w_n t} cos(w_d t): extrema and zeros are exactly pi / w_d apart."""
    wn = 2 * math.pi / period_natural
    wd = wn * math.sqrt(1 - zeta ** 2)
    return amplitude * np.exp(-zeta * wn * t) * np.cos(wd * t), 2 * math.pi / wd


# ---------------------------------------------------------------------- periods, decrement
@pytest.mark.parametrize("zeta", [0.0, 0.01, 0.05])
def test_damped_sinusoid_decrement_period_and_damping_ratio(zeta):
    t = np.linspace(0.0, 12.0, 12001)               # T_n = 1 s, dt = T/1000
    x, damped_period = damped_cosine(t, 0.3, zeta, 1.0)
    delta = 2 * math.pi * zeta / math.sqrt(1 - zeta ** 2)
    # sampled extrema: |x| off by at most (w dt / 2)^2 / 2 = 5e-6 relative
    assert analysis.logarithmic_decrement(x) == pytest.approx(delta, abs=2e-6)
    assert analysis.log_increment_per_swing(x) == pytest.approx(-delta / 2, abs=1e-6)
    if zeta > 0:
        assert analysis.damping_ratio(analysis.logarithmic_decrement(x)) == pytest.approx(zeta, rel=1e-4)
    # zeros of cos(w_d t), linearly interpolated: error O(dt^2 zeta w), here < 1e-7 T
    for direction in ("up", "down", "both"):
        assert analysis.mean_period(t, x, direction=direction) == pytest.approx(damped_period, rel=1e-7)


def test_damping_ratio_inverts_the_decrement_exactly():
    for zeta in (0.001, 0.1, 0.5):
        delta = 2 * math.pi * zeta / math.sqrt(1 - zeta ** 2)
        assert analysis.damping_ratio(delta) == pytest.approx(zeta, rel=1e-12)


def test_zero_crossings_directions_and_interpolation():
    period = 0.8
    t = np.linspace(0.05, 4.05, 4001)               # 5 periods, the first sample off zero
    x = np.sin(2 * math.pi * t / period)
    up = analysis.zero_crossings(t, x, "up")
    down = analysis.zero_crossings(t, x, "down")
    both = analysis.zero_crossings(t, x, "both")
    # linear interpolation of a sine at its zero: error ~ (w dt)^3 / 12 / w, < 1e-9 s here
    np.testing.assert_allclose(up, period * np.arange(1, 6), atol=1e-9)
    np.testing.assert_allclose(down, period * (np.arange(0, 5) + 0.5), atol=1e-9)
    np.testing.assert_array_equal(both, np.sort(np.concatenate([up, down])))
    # a sample exactly at zero (+0.0 or -0.0) is a crossing at that sample
    assert analysis.zero_crossings([0.0, 1.0, 2.0], [-1.0, 0.0, 1.0], "up").tolist() == [1.0]
    assert analysis.zero_crossings([0.0, 1.0, 2.0], [-1.0, -0.0, 1.0], "up").tolist() == [1.0]
    with pytest.raises(ValueError, match="direction"):
        analysis.zero_crossings(t, x, "sideways")
    assert math.isnan(analysis.mean_period(t[:300], x[:300]))   # less than one period


def test_banded_up_crossings_on_a_noisy_offset_sinusoid():
    """band = 0.5, mean removed: step-to-step noise of 5 % of the amplitude does not add
    crossings; the period comes within 1e-3 (about 5 standard errors of the flank fits)."""
    rng = np.random.default_rng(RNG_SEED)
    period = 0.374
    t = np.linspace(0.0, 8 * period, 4001)
    p = 250.0 + 270.0 * np.cos(2 * math.pi * t / period) + 13.5 * rng.standard_normal(t.size)
    crossings = analysis.zero_crossings(t, p - p.mean(), "up", band=0.5)
    assert len(crossings) == 8
    assert analysis.mean_period(t, p, band=0.5, remove_mean=True) == pytest.approx(period, rel=1e-3)
    assert analysis.mean_period(t, p, "both", band=0.5, remove_mean=True) == pytest.approx(period, rel=1e-3)
    # without the band the noise adds spurious crossings
    assert len(analysis.zero_crossings(t, p - p.mean(), "up")) > 8


def test_peaks_troughs_and_swing_amplitudes_of_a_sinusoid():
    period, a = 2.0, 0.7
    t = np.linspace(0.0, 3 * period, 3001)           # dt = T/1000
    x = a * np.sin(2 * math.pi * t / period)
    peak_t, peak_x = analysis.peaks(t, x)
    trough_t, trough_x = analysis.troughs(t, x)
    # extrema at sample resolution: times within dt/2, values within a (w dt/2)^2/2
    np.testing.assert_allclose(peak_t, period * (np.arange(3) + 0.25), atol=1e-3)
    np.testing.assert_allclose(trough_t, period * (np.arange(3) + 0.75), atol=1e-3)
    np.testing.assert_allclose(peak_x, a, rtol=5e-6)
    np.testing.assert_allclose(trough_x, -a, rtol=5e-6)
    np.testing.assert_allclose(analysis.swing_amplitudes(x), a, rtol=5e-6)
    assert len(analysis.extrema(x)) == 6
    assert math.isnan(analysis.log_increment_per_swing(x[:1200]))   # two extrema only


# ---------------------------------------------------------------------- first harmonic
@pytest.mark.parametrize("resample", [None, 320])
def test_first_harmonic_of_a_clean_sinusoid_is_exact(resample):
    """80 samples per period; resample = 320 over 4 periods falls on the samples (other
    counts add the error of the linear interpolation)."""
    period, amplitude, phase, mean = 0.8, 0.025, 1.1, -0.003
    omega = 2 * math.pi / period
    t = np.linspace(0.0, 6 * period, 6 * 80 + 1)
    y = mean + amplitude * np.cos(omega * t - phase) + 0.3 * amplitude * np.cos(2 * (omega * t - phase))
    h = analysis.first_harmonic(t, y, period, 1.0 * period, 4, resample=resample)
    # uniform samples over whole periods: the trapezoid / rectangle rule is exact for the
    # harmonics below the Nyquist frequency (rounding only)
    assert h.amplitude == pytest.approx(amplitude, rel=1e-10)
    assert h.phase == pytest.approx(phase, abs=1e-10)
    assert h.mean == pytest.approx(mean, abs=1e-12)
    assert h.complex_amplitude == pytest.approx(amplitude * np.exp(1j * phase), abs=1e-12)



def test_first_harmonic_when_the_sampling_does_not_divide_the_period():
    """Samples every 0.02 s of a 1.71 s period (85.5 per period), a window starting between
    samples: the window's ends are interpolated, so a large mean does not leak into the
    harmonic.  Without them (the samples' own span, 0.02 s short of 3 periods) the
    constant 8.3 gave an amplitude of about 0.1 (found on a mooring tension,
    tests/test_line_wave_kinematics.py).  Bounds: the trapezoid error of the uneven end
    intervals (measured 2.3e-6 of the constant; bound 1e-5)."""
    period, amplitude, phase, mean = 1.71, 0.02, 0.4, 8.3
    omega = 2 * math.pi / period
    t = np.arange(0.0, 10.0, 0.02)
    y = mean + amplitude * np.cos(omega * t - phase)
    h = analysis.first_harmonic(t, y, period, 1.005, 3)
    # measured: 1.9e-5 (0.1 % of the amplitude), the constant's leak of 2.3e-6 x the mean
    assert abs(h.complex_amplitude - amplitude * np.exp(1j * phase)) < 1e-5 * mean
    assert h.mean == pytest.approx(mean, rel=1e-6)
    constant = analysis.first_harmonic(t, np.full_like(t, mean), period, 1.005, 3)
    assert constant.amplitude < 1e-5 * mean
    assert constant.mean == pytest.approx(mean, rel=1e-12)

def test_first_harmonic_of_a_noisy_sinusoid():
    """White noise of std sigma = 0.2 a on n = 4000 samples: the standard error of the
    amplitude and mean is sigma sqrt(2 / n) = 0.0045 a (phase: 0.0045 rad); bounds 0.025."""
    rng = np.random.default_rng(RNG_SEED)
    period, amplitude, phase, mean = 20.0, 1.0e6, -2.3, 3.0e5
    omega = 2 * math.pi / period
    t = np.linspace(0.0, 10 * period, 4001)
    y = mean + amplitude * np.cos(omega * t - phase) + 0.2 * amplitude * rng.standard_normal(t.size)
    for resample in (None, 4000):
        h = analysis.first_harmonic(t, y, period, 0.0, 10, resample=resample)
        assert h.amplitude == pytest.approx(amplitude, rel=0.025)
        assert h.phase == pytest.approx(phase, abs=0.025)
        assert h.mean == pytest.approx(mean, abs=0.025 * amplitude)
        assert h.period == period


def test_first_harmonic_needs_a_covering_record():
    t = np.linspace(0.0, 4.0, 401)
    with pytest.raises(ValueError, match="does not cover"):
        analysis.first_harmonic(t, np.sin(t), 1.0, 1.0, 4)
    with pytest.raises(ValueError, match="n_periods"):
        analysis.analysis_window(t, 0.0, 1.0, 0)
    mask = analysis.analysis_window(t, 1.0, 1.0, 2)
    assert t[mask][0] == pytest.approx(1.0) and t[mask][-1] == pytest.approx(3.0)


# ---------------------------------------------------------------------- wave heights
def test_zero_crossing_heights_of_a_sinusoid():
    t = np.linspace(0.0, 8.0, 8001)                  # T = 0.8 s, dt = T/800
    eta = 0.1 + 0.02 * np.cos(2 * math.pi * t / 0.8 + 0.4)
    heights = analysis.zero_crossing_heights(t, eta)
    assert len(heights) == 9                          # whole waves between 10 up-crossings
    np.testing.assert_allclose(heights, 0.04, rtol=2e-5)   # crest/trough sampling
    # explicit level: the same waves
    np.testing.assert_allclose(analysis.zero_crossing_heights(t, eta, mean_level=0.1), heights)


# ---------------------------------------------------------------------- reflection
PERIOD, WAVELENGTH = 0.8, 1.0
K, OMEGA = 2 * math.pi / WAVELENGTH, 2 * math.pi / PERIOD
INCIDENT, REFLECTED = 0.025 * np.exp(0.3j), 0.0021 * np.exp(-1.9j)      # K_r = 0.084


def partial_standing_wave(x, t, noise=0.0, rng=None):
    """Re[(a_I e^{ikx} + a_R e^{-ikx}) e^{-i w t}] + a bound second harmonic (+ noise)."""
    eta = (np.real((INCIDENT * np.exp(1j * K * x) + REFLECTED * np.exp(-1j * K * x)) * np.exp(-1j * OMEGA * t))
           + 0.1 * abs(INCIDENT) * np.cos(2 * (K * x - OMEGA * t)))
    if noise:
        eta = eta + noise * rng.standard_normal(np.shape(t))
    return eta


def test_two_gauge_reflection_recovers_the_reflection_coefficient():
    t = np.linspace(0.0, 6 * PERIOD, 6 * 97 + 1)
    x = [1.7, 1.95]                                  # lambda / 4 apart
    result = analysis.reflection_coefficient(t, [partial_standing_wave(xj, t) for xj in x], x,
                                             PERIOD, K, 2 * PERIOD, 4)
    # noise-free: exact to rounding (1e-9 relative)
    assert result["reflection_coefficient"] == pytest.approx(abs(REFLECTED) / abs(INCIDENT), rel=1e-9)
    assert result["incident_amplitude_m"] == pytest.approx(abs(INCIDENT), rel=1e-9)
    assert result["reflected_amplitude_m"] == pytest.approx(abs(REFLECTED), rel=1e-9)


def test_three_gauge_least_squares_reflection_recovers_the_reflection_coefficient():
    """Mansard & Funke spacing: x_12 = lambda/10, x_13 = lambda/4."""
    t = np.linspace(0.0, 6 * PERIOD, 6 * 97 + 1)
    x = [1.7, 1.8, 1.95]
    records = [partial_standing_wave(xj, t) for xj in x]
    result = analysis.reflection_coefficient(t, records, x, PERIOD, K, 2 * PERIOD, 4)
    assert result["reflection_coefficient"] == pytest.approx(abs(REFLECTED) / abs(INCIDENT), rel=1e-9)
    amplitudes = [analysis.first_harmonic(t, r, PERIOD, 0.0, 6).complex_amplitude for r in records]
    a_i, a_r = analysis.least_squares_reflection(amplitudes, K, x)
    assert a_i == pytest.approx(INCIDENT, abs=1e-12)
    assert a_r == pytest.approx(REFLECTED, abs=1e-12)
    # two gauges: the least-squares solution is the two-gauge one
    two = analysis.two_gauge_reflection(amplitudes[0], amplitudes[2], K, x[0], x[2])
    lsq = analysis.least_squares_reflection([amplitudes[0], amplitudes[2]], K, [x[0], x[2]])
    assert lsq == pytest.approx(two, abs=1e-14)


def test_least_squares_reflection_with_noise_and_a_poor_pair():
    """Noise of 10 % of a_I on each gauge (n = 388 samples per record: standard error of
    each first harmonic 0.1 a_I sqrt(2/n) = 0.0072 a_I, of K_r about 0.01): five gauges
    give K_r within 0.03, and a pair 0.45 lambda apart with five more gauges is fine."""
    rng = np.random.default_rng(RNG_SEED)
    t = np.linspace(0.0, 6 * PERIOD, 6 * 97 + 1)
    x = [1.7, 1.8, 1.95, 2.05, 2.15]
    records = [partial_standing_wave(xj, t, noise=0.1 * abs(INCIDENT), rng=rng) for xj in x]
    result = analysis.reflection_coefficient(t, records, x, PERIOD, K, 2 * PERIOD, 4)
    assert result["reflection_coefficient"] == pytest.approx(abs(REFLECTED) / abs(INCIDENT), abs=0.03)
    assert result["incident_amplitude_m"] == pytest.approx(abs(INCIDENT), rel=0.03)


def test_reflection_methods_refuse_half_wavelength_spacings():
    with pytest.raises(ValueError, match="multiple of pi"):
        analysis.two_gauge_reflection(1.0, 1.0, K, 0.0, 0.5 * WAVELENGTH)
    with pytest.raises(ValueError, match="half a wavelength"):
        analysis.least_squares_reflection([1.0, 1.0, 1.0], K, [0.0, 0.5, 1.0])
    with pytest.raises(ValueError, match="at least 2"):
        analysis.least_squares_reflection([1.0], K, [0.0])
    t = np.linspace(0.0, 4.0, 401)
    with pytest.raises(ValueError, match="one record per gauge"):
        analysis.reflection_coefficient(t, [np.sin(t)], [0.0], PERIOD, K, 0.0, 2)


# ---------------------------------------------------------------------- correlation
def test_correlation_error():
    t = np.linspace(0.0, 2.0, 2001)                  # two whole periods of T = 1 s
    s = np.sin(2 * math.pi * t)
    assert analysis.correlation_error(s, 3.0 * s + 7.0) == pytest.approx(0.0, abs=1e-12)
    assert analysis.correlation_error(s, -s) == pytest.approx(2.0, abs=1e-12)
    # quarter-period shift: uncorrelated over whole periods (up to the endpoint sample)
    assert analysis.correlation_error(s, np.cos(2 * math.pi * t)) == pytest.approx(1.0, abs=1e-3)
    assert analysis.correlation(s, s) == pytest.approx(1.0, abs=1e-12)


def test_the_package_imports_nothing_else_of_moorfsi():
    import ast
    from pathlib import Path
    for path in Path(analysis.__file__).parent.glob("*.py"):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.ImportFrom) and node.module and node.module.startswith("moorfsi"):
                assert node.module.startswith("moorfsi.analysis"), (path.name, node.module)
            if isinstance(node, ast.Import):
                for alias in node.names:
                    assert alias.name.split(".")[0] in ("numpy", "scipy", "math"), (path.name, alias.name)
