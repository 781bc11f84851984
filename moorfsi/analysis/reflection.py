"""Separation of incident and reflected regular waves from gauge records.

eta(x, t) = Re[(a_I e^{i k x} + a_R e^{-i k x}) e^{-i omega t}] (incident along +x): the
complex amplitudes a_I, a_R (m) refer to x = 0, gauge positions x_j in m, the wavenumber
k in rad/m.  Each gauge's first harmonic A_j (:func:`moorfsi.analysis.first_harmonic`)
gives one equation A_j = a_I e^{i k x_j} + a_R e^{-i k x_j}.
"""

from __future__ import annotations

import math

import numpy as np

from moorfsi.analysis.harmonics import first_harmonic

# smallest admissible |sin k dx| of a gauge pair (Goda & Suzuki keep
# 0.05 < dx / lambda < 0.45, i.e. |sin k dx| > 0.31); the least-squares method uses the
# same bound on its normal matrix (see least_squares_reflection)
MIN_SEPARATION = 0.15


def two_gauge_reflection(amplitude_1: complex, amplitude_2: complex, wavenumber: float,
                         x_1: float, x_2: float) -> tuple[complex, complex]:
    """Incident and reflected complex amplitudes (a_I, a_R) (m) at x = 0 from the first
    harmonics A_1, A_2 (m) at gauges x_1, x_2 (m) (Goda & Suzuki 1976): solve
    A_j = a_I e^{i k x_j} + a_R e^{-i k x_j}.  Ill-posed when k |x_2 - x_1| is a multiple
    of pi: raises ValueError when |sin k (x_2 - x_1)| < 0.15; Goda & Suzuki keep
    0.05 < |x_2 - x_1| / lambda < 0.45."""
    spacing = wavenumber * (x_2 - x_1)
    if abs(math.sin(spacing)) < MIN_SEPARATION:
        raise ValueError(f"two-gauge method: k (x_2 - x_1) = {spacing:.4g} rad is too close to a "
                         f"multiple of pi (gauge spacing {abs(x_2 - x_1):.4g} m, wavelength "
                         f"{2 * math.pi / wavenumber:.4g} m)")
    matrix = np.array([[np.exp(1j * wavenumber * x_1), np.exp(-1j * wavenumber * x_1)],
                       [np.exp(1j * wavenumber * x_2), np.exp(-1j * wavenumber * x_2)]])
    incident, reflected = np.linalg.solve(matrix, np.array([amplitude_1, amplitude_2]))
    return complex(incident), complex(reflected)


def least_squares_reflection(amplitudes, wavenumber: float, positions) -> tuple[complex, complex]:
    """Incident and reflected complex amplitudes (a_I, a_R) (m) at x = 0 from the first
    harmonics A_j (m) at three or more gauges x_j (m): the least-squares solution of
    A_j = a_I e^{i k x_j} + a_R e^{-i k x_j} (Mansard & Funke 1980, there for three
    gauges; any number >= 2 here, two giving the two-gauge solution).  Less sensitive than
    one gauge pair to noise and to a spacing near a multiple of half a wavelength.

    Ill-posed when every spacing k (x_j - x_1) is a multiple of pi: with
    S = sum_j e^{-2 i k x_j} / n, raises ValueError when sqrt(1 - |S|^2) < 0.15 (for two
    gauges that is |sin k (x_2 - x_1)| < 0.15, the bound of :func:`two_gauge_reflection`).
    Mansard & Funke recommend x_2 - x_1 ~ lambda / 10, lambda / 6 < x_3 - x_1 < lambda / 3
    and x_3 - x_1 not lambda / 5 or 3 lambda / 10.
    """
    a = np.asarray(amplitudes, dtype=complex).ravel()
    x = np.asarray(positions, dtype=float).ravel()
    if len(a) != len(x) or len(x) < 2:
        raise ValueError(f"least-squares reflection: need as many amplitudes as gauge positions, "
                         f"at least 2 (got {len(a)} amplitudes, {len(x)} positions)")
    coherence = abs(np.mean(np.exp(-2j * wavenumber * x)))
    if math.sqrt(max(0.0, 1.0 - coherence ** 2)) < MIN_SEPARATION:
        raise ValueError(f"least-squares reflection: the gauges at x = {x.tolist()} m are (nearly) "
                         f"multiples of half a wavelength ({math.pi / wavenumber:.4g} m) apart")
    matrix = np.column_stack([np.exp(1j * wavenumber * x), np.exp(-1j * wavenumber * x)])
    (incident, reflected), *_ = np.linalg.lstsq(matrix, a, rcond=None)
    return complex(incident), complex(reflected)


def reflection_coefficient(time, elevations, positions, period: float, wavenumber: float,
                           start: float, n_periods: int) -> dict:
    """Reflection coefficient K_r = |a_R| / |a_I| (dimensionless) of the fundamental from
    gauge records over the whole periods [start, start + n_periods period] (s).

    time: (n,) s; elevations: one record (n,) in m per gauge (a sequence, or an array of
    shape (n_gauges, n)); positions: the gauges' x (m); period (s), wavenumber (rad/m) of
    the wave.  Two gauges: :func:`two_gauge_reflection` (Goda & Suzuki 1976); three or
    more: :func:`least_squares_reflection` (Mansard & Funke 1980).  Returns a dict with
    ``reflection_coefficient``, ``incident_amplitude_m``, ``reflected_amplitude_m``."""
    if len(elevations) != len(positions) or len(positions) < 2:
        raise ValueError(f"reflection_coefficient: need one record per gauge position, at least 2 "
                         f"(got {len(elevations)} records, {len(positions)} positions)")
    amplitudes = [first_harmonic(time, eta, period, start, n_periods).complex_amplitude for eta in elevations]
    if len(positions) == 2:
        incident, reflected = two_gauge_reflection(amplitudes[0], amplitudes[1], wavenumber, *positions)
    else:
        incident, reflected = least_squares_reflection(amplitudes, wavenumber, positions)
    return {"reflection_coefficient": abs(reflected) / abs(incident),
            "incident_amplitude_m": abs(incident), "reflected_amplitude_m": abs(reflected)}
