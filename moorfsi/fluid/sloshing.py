"""Reference solution for the first sloshing mode in a closed rectangular tank (thesis V.2.1).

LINEAR standing wave (first order in a k), NOT the third-order Tadjbakhsh & Keller (1960)
solution the thesis uses: eta = a cos(k x) cos(omega t), k = pi / L, omega^2 = g k tanh(k h),
velocity potential Phi = -(a omega / (k sinh kh)) cosh(k (z + h)) cos(k x) sin(omega t), and
pressure p = rho g a cosh(k (z + h)) / cosh(k h) cos(k x) cos(omega t) - rho g z.
For the thesis case (a/h = 0.1, k a = 0.157) the neglected terms are O((k a)^2) ~ 2.5 %
of the dynamic pressure amplitude, and the nonlinear frequency shift is O((k a)^2) too.
"""

from __future__ import annotations

from dataclasses import dataclass
import math

import numpy as np


@dataclass
class LinearSloshingMode:
    """First (n = 1) sloshing mode; SI units, z = 0 at the still-water level."""

    tank_length: float
    depth: float
    amplitude: float
    gravity: float = 9.81
    rho_water: float = 998.2

    @property
    def wavenumber(self) -> float:
        return math.pi / self.tank_length

    @property
    def angular_frequency(self) -> float:
        k = self.wavenumber
        return math.sqrt(self.gravity * k * math.tanh(k * self.depth))

    @property
    def period(self) -> float:
        return 2 * math.pi / self.angular_frequency

    def elevation(self, x, t):
        return self.amplitude * np.cos(self.wavenumber * np.asarray(x)) * np.cos(self.angular_frequency * np.asarray(t))

    def velocity(self, x, z, t):
        """(u, w) in m/s from the potential."""
        k, w, h, a = self.wavenumber, self.angular_frequency, self.depth, self.amplitude
        c = a * w / math.sinh(k * h) * np.sin(w * np.asarray(t))
        u = c * np.cosh(k * (z + h)) * np.sin(k * x)
        v = -c * np.sinh(k * (z + h)) * np.cos(k * x)
        return u, v

    def pressure(self, x, z, t):
        """Pressure (Pa, zero at the still-water level when the tank is at rest)."""
        k, w, h, a = self.wavenumber, self.angular_frequency, self.depth, self.amplitude
        g, rho = self.gravity, self.rho_water
        return (rho * g * a * np.cosh(k * (np.asarray(z) + h)) / math.cosh(k * h)
                * np.cos(k * np.asarray(x)) * np.cos(w * np.asarray(t)) - rho * g * np.asarray(z))


def mean_period(time: np.ndarray, signal: np.ndarray) -> float:
    """Mean period (s) from the up-crossings of signal - mean(signal), linearly interpolated."""
    s = signal - signal.mean()
    idx = np.nonzero((s[:-1] < 0) & (s[1:] >= 0))[0]
    if len(idx) < 2:
        return float("nan")
    crossings = time[idx] - s[idx] * (time[idx + 1] - time[idx]) / (s[idx + 1] - s[idx])
    return float((crossings[-1] - crossings[0]) / (len(crossings) - 1))


def correlation_error(a: np.ndarray, b: np.ndarray) -> float:
    """1 - Pearson correlation coefficient of two signals on the same times."""
    return float(1.0 - np.corrcoef(a, b)[0, 1])
