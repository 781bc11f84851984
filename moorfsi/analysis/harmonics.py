"""First harmonic of a record at a known period over a window of whole periods."""

from __future__ import annotations

from dataclasses import dataclass
import math

import numpy as np


def analysis_window(time, start: float, period: float, n_periods: int) -> np.ndarray:
    """Boolean mask of the samples of ``time`` (s) in [start, start + n_periods period]
    (s; whole periods, both ends included to 1e-9 s).  Raises ValueError when the record
    does not cover the window."""
    time = np.asarray(time, dtype=float)
    if n_periods < 1:
        raise ValueError(f"n_periods must be >= 1, got {n_periods!r}")
    end = start + n_periods * period
    if time[0] > start + 1e-9 or time[-1] < end - 1e-9 * max(1.0, end):
        raise ValueError(f"the record [{time[0]:.6g}, {time[-1]:.6g}] s does not cover the "
                         f"window [{start:.6g}, {end:.6g}] s")
    return (time >= start - 1e-9) & (time <= end + 1e-9)


def _window_samples(time: np.ndarray, signal: np.ndarray, mask: np.ndarray, start: float,
                    end: float) -> tuple[np.ndarray, np.ndarray]:
    """The samples in ``mask`` with the window's ``start`` and ``end`` (s) added, linearly
    interpolated, where the first or last sample is more than 1e-9 s inside them."""
    t, y = time[mask], signal[mask]
    if t[0] > start + 1e-9:
        t = np.concatenate(([start], t))
        y = np.concatenate(([np.interp(start, time, signal)], y))
    if t[-1] < end - 1e-9:
        t = np.concatenate((t, [end]))
        y = np.concatenate((y, [np.interp(end, time, signal)]))
    return t, y


@dataclass(frozen=True)
class Harmonic:
    """First harmonic of a signal y over a window: y(t) ~ mean + Re(A e^{-i omega t})
    = mean + amplitude cos(omega t - phase), omega = 2 pi / period.

    complex_amplitude: A (signal's unit); mean: the window mean (signal's unit);
    period: s."""

    complex_amplitude: complex
    mean: float
    period: float

    @property
    def amplitude(self) -> float:
        """|A| (signal's unit)."""
        return abs(self.complex_amplitude)

    @property
    def phase(self) -> float:
        """arg A (rad, -pi .. pi): the signal peaks at t = phase / omega (mod the period)."""
        return math.atan2(self.complex_amplitude.imag, self.complex_amplitude.real)


def first_harmonic(time, signal, period: float, start: float, n_periods: int,
                   resample: int | None = None) -> Harmonic:
    """First harmonic (amplitude, phase, mean) of ``signal`` at the known ``period`` (s)
    over the whole periods [start, start + n_periods period] (s):
    A = (2 / T_w) integral y e^{i omega t} dt, mean = (1 / T_w) integral y dt,
    T_w = n_periods period.

    resample None: trapezoid rule on the record's own samples in the window (need not be
    uniform), the window's ends added by linear interpolation where no sample falls on
    them (to 1e-9 s), so that T_w is whole periods even when the sampling interval does not
    divide the period (without the ends a constant signal would leak into A by about
    two sampling intervals over T_w).  resample N: the record is linearly
    interpolated at N equally spaced times start + j T_w / N, j = 0 .. N-1, and the
    integrals are their means (the rectangle rule, exact for the harmonics below N/2
    of a periodic signal).  Raises ValueError when the record does not cover the window.
    """
    mask = analysis_window(time, start, period, n_periods)
    omega = 2 * math.pi / period
    if resample is None:
        t, y = _window_samples(np.asarray(time, dtype=float), np.asarray(signal, dtype=float),
                               mask, start, start + n_periods * period)
        span = t[-1] - t[0]
        amplitude = 2.0 / span * np.trapezoid(y * np.exp(1j * omega * t), t)
        mean = np.trapezoid(y, t) / span
    else:
        if resample < 2:
            raise ValueError(f"resample must be >= 2 samples, got {resample!r}")
        t = np.linspace(start, start + n_periods * period, resample + 1)[:-1]
        y = np.interp(t, np.asarray(time, dtype=float), np.asarray(signal, dtype=float))
        amplitude = 2 * np.mean(y * np.exp(1j * omega * t))
        mean = np.mean(y)
    return Harmonic(complex(amplitude), float(mean), float(period))
