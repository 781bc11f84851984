"""Irregular, focused and measured (time-series) linear waves: sums of linear components.

- :class:`Irregular`: random phases (thesis III.57-60), a_i = sqrt(2 S(f_i) df).
- :class:`Focused`: all components in phase at (x_f, t_f) (thesis III.61-63), with the
  optional V.16 shift of the focus point.
- :class:`TimeSeriesWave`: the linear wave whose elevation at a gauge is a measured record.
"""

from __future__ import annotations

import math

import numpy as np

from moorfsi.constants import GRAVITY
from moorfsi.waves.linear import LinearWaveSum
from moorfsi.waves.spectra import Spectrum

SPACINGS = ("centres", "endpoints")


def component_frequencies(n_components: int, f_min: float, f_max: float,
                          spacing: str = "centres"):
    """Frequencies f_i (Hz) and widths df_i (Hz) of ``n_components`` in [f_min, f_max].

    ``"centres"``: n equal bins, f_i at the bin centres (the midpoint rule of the spectrum
    integral).  ``"endpoints"``: n frequencies from f_min to f_max inclusive, spacing
    (f_max - f_min)/(n - 1) (as the V.4.4 wavemaker: 29 frequencies 0.6 to 1.6 Hz).
    """
    if int(n_components) != n_components or n_components < 1:
        raise ValueError(f"n_components must be a positive integer, got {n_components!r}")
    n_components = int(n_components)
    if not (0 < f_min < f_max and math.isfinite(f_max)):
        raise ValueError(f"need 0 < f_min < f_max (Hz), got f_min={f_min!r}, "
                         f"f_max={f_max!r}")
    if spacing == "centres":
        width = (f_max - f_min) / n_components
        freqs = f_min + (np.arange(n_components) + 0.5) * width
    elif spacing == "endpoints":
        if n_components < 2:
            raise ValueError("spacing='endpoints' needs n_components >= 2")
        width = (f_max - f_min) / (n_components - 1)
        freqs = np.linspace(f_min, f_max, n_components)
    else:
        raise ValueError(f"spacing must be one of {SPACINGS}, got {spacing!r}")
    return freqs, np.full(n_components, width)


def sample_cos2s_directions(rng: np.random.Generator, n: int, mean_heading: float,
                            s: float):
    """n headings (rad) drawn from D(theta) ~ cos^{2s}((theta - mean)/2) on (-pi, pi)
    around ``mean_heading`` (inverse CDF on a 20001-point grid)."""
    if not s > 0:
        raise ValueError(f"spreading exponent s must be positive, got {s!r}")
    grid = np.linspace(-math.pi, math.pi, 20001)
    density = np.cos(grid / 2) ** (2 * s)
    cdf = np.concatenate([[0.0], np.cumsum(0.5 * (density[1:] + density[:-1]))])
    cdf /= cdf[-1]
    return mean_heading + np.interp(rng.uniform(size=n), cdf, grid)


class Irregular(LinearWaveSum):
    """A random sea from a spectrum.

    ``spectrum`` (e.g. :class:`~moorfsi.waves.JONSWAP`), ``depth`` (m or ``math.inf``),
    ``n_components`` frequencies in [``f_min``, ``f_max``] (Hz, ``spacing`` as in
    :func:`component_frequencies`), amplitudes a_i = sqrt(2 S(f_i) df), phases uniform
    in [0, 2 pi) from ``numpy.random.default_rng(seed)``.  ``spreading``: the exponent s
    of a cos-2s directional spreading (``None``: long-crested along ``heading``), one
    random direction per frequency (single summation, drawn after the phases).
    ``stretching``: ``"wheeler"`` (default) or ``"none"``.
    """

    def __init__(self, spectrum: Spectrum, depth: float, n_components: int, f_min: float,
                 f_max: float, seed: int, *, heading: float = 0.0,
                 spreading: float | None = None, gravity: float = GRAVITY,
                 stretching: str = "wheeler", spacing: str = "centres"):
        freqs, widths = component_frequencies(n_components, f_min, f_max, spacing)
        rng = np.random.default_rng(seed)
        phases = rng.uniform(0.0, 2 * math.pi, size=freqs.size)
        if spreading is None:
            headings = np.full(freqs.size, float(heading))
        else:
            headings = sample_cos2s_directions(rng, freqs.size, heading, spreading)
        amplitudes = np.sqrt(2.0 * spectrum(freqs) * widths)
        super().__init__(amplitudes, freqs, phases, headings, depth, gravity, stretching)
        self.spectrum = spectrum
        self.seed = seed
        self.bandwidths = widths
        self.heading = float(heading)
        self.spreading = spreading

    def significant_height(self) -> float:
        """4 sqrt(m0) of the discretised spectrum, m0 = sum a_i^2 / 2 (m)."""
        return 4.0 * math.sqrt(0.5 * float(np.sum(self.amplitudes**2)))


class Focused(LinearWaveSum):
    """A focused wave group (thesis III.61-63).

    eta = sum_i a_i cos(k_i (x - x_f) - omega_i (t - t_f)) along ``heading``, with
    a_i = a_f sqrt(2 S_i df) / sum_j sqrt(2 S_j df), so that eta(x_f, t_f) = a_f
    (``focus_amplitude``, m).  ``focus_x`` (m), ``focus_time`` (s).

    ``focus_shift`` (m, default 0): the V.16 correction phi_i = -k_i (x_f - shift)
    + omega_i t_f, which moves the linear focus to x_f - shift (V.4.4 uses 0.5 m) while
    ``focus_x`` stays the point of interest.  Frequencies default to ``"endpoints"``
    spacing (n frequencies f_min..f_max inclusive, as the V.4.4 wavemaker).
    """

    def __init__(self, spectrum: Spectrum, depth: float, n_components: int, f_min: float,
                 f_max: float, focus_x: float, focus_time: float, focus_amplitude: float,
                 *, focus_shift: float = 0.0, focus_y: float = 0.0, heading: float = 0.0,
                 gravity: float = GRAVITY, stretching: str = "wheeler",
                 spacing: str = "endpoints"):
        if not (focus_amplitude > 0 and math.isfinite(focus_amplitude)):
            raise ValueError(f"focus_amplitude must be positive (m), got {focus_amplitude!r}")
        freqs, widths = component_frequencies(n_components, f_min, f_max, spacing)
        weights = np.sqrt(2.0 * spectrum(freqs) * widths)
        if not np.sum(weights) > 0:
            raise ValueError("the spectrum is zero over [f_min, f_max]")
        amplitudes = focus_amplitude * weights / np.sum(weights)
        super().__init__(amplitudes, freqs, 0.0, heading, depth, gravity, stretching)
        c, s = math.cos(heading), math.sin(heading)
        along = (focus_x - focus_shift * c) * c + (focus_y - focus_shift * s) * s
        self.phases = np.ascontiguousarray(-self.wavenumbers * along
                                           + self.omegas * focus_time)
        self.spectrum = spectrum
        self.focus_x = float(focus_x)
        self.focus_y = float(focus_y)
        self.focus_time = float(focus_time)
        self.focus_amplitude = float(focus_amplitude)
        self.focus_shift = float(focus_shift)
        self.heading = float(heading)
        self.bandwidths = widths

    def equivalent_significant_height(self) -> float:
        """The Hs (m) of ``spectrum``'s shape whose a_i = sqrt(2 S_i df) sum to a_f:
        a_f / sum_i sqrt(2 S_i df / Hs^2) (the "analytical Hs" of thesis V.4.4)."""
        unit = np.sqrt(2.0 * self.spectrum(self.frequencies) * self.bandwidths) / self.spectrum.hs
        return self.focus_amplitude / float(np.sum(unit))


class TimeSeriesWave(LinearWaveSum):
    """The linear wave whose elevation at the gauge (``gauge_x``, ``gauge_y``) is a
    measured record ``elevation`` (m) at uniformly spaced ``times`` (s).

    The record's mean (``mean_level``) is removed, its FFT gives one component per
    positive frequency k/(N dt) (Hz) within [``f_min``, ``f_max``] (default: all up to
    Nyquist), travelling along ``heading``; at the gauge and the record times the
    reconstruction repeats the de-meaned record (periodic with the record length).
    """

    def __init__(self, times, elevation, depth: float, *, gauge_x: float = 0.0,
                 gauge_y: float = 0.0, heading: float = 0.0, f_min: float | None = None,
                 f_max: float | None = None, gravity: float = GRAVITY,
                 stretching: str = "wheeler"):
        times = np.asarray(times, dtype=float)
        elevation = np.asarray(elevation, dtype=float)
        if times.ndim != 1 or times.shape != elevation.shape or times.size < 4:
            raise ValueError("times and elevation must be 1-D arrays of the same length "
                             f">= 4, got shapes {times.shape} and {elevation.shape}")
        if not (np.all(np.isfinite(times)) and np.all(np.isfinite(elevation))):
            raise ValueError("times and elevation must be finite")
        steps = np.diff(times)
        dt = float(np.mean(steps)) if steps.size else 0.0
        if not dt > 0 or np.max(np.abs(steps - dt)) > 1e-6 * dt:
            raise ValueError("times must be increasing and uniformly spaced "
                             f"(steps from {steps.min()!r} to {steps.max()!r} s)")
        n = times.size
        self.mean_level = float(np.mean(elevation))
        spectrum = np.fft.rfft(elevation - self.mean_level)
        freqs = np.fft.rfftfreq(n, dt)
        amplitudes = 2.0 * np.abs(spectrum) / n
        if n % 2 == 0:
            amplitudes[-1] /= 2.0  # the Nyquist term is not doubled
        keep = freqs > 0
        if f_min is not None:
            keep &= freqs >= f_min
        if f_max is not None:
            keep &= freqs <= f_max
        if not np.any(keep):
            raise ValueError(f"no FFT frequency within [f_min, f_max] = [{f_min}, {f_max}]")
        freqs, amplitudes, angle = freqs[keep], amplitudes[keep], np.angle(spectrum[keep])
        super().__init__(amplitudes, freqs, 0.0, heading, depth, gravity, stretching)
        c, s = math.cos(heading), math.sin(heading)
        along = gauge_x * c + gauge_y * s
        self.phases = np.ascontiguousarray(-self.wavenumbers * along
                                           + self.omegas * times[0] - angle)
        self.time_step = dt
        self.record_duration = n * dt
        self.gauge_x = float(gauge_x)
        self.gauge_y = float(gauge_y)
