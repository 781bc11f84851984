"""Ramp-in: a wave multiplied by r(t), rising smoothly from 0 to 1.

r = 0 before ``start_time``, (1 - cos(pi (t - start)/ramp_time))/2 during the ramp, then 1.
The kinematics are those of the field r(t) u(x, t): local acceleration r du/dt + r' u,
gradient r grad u, so the material derivative is r du/dt + r' u + r^2 (u . grad) u.
"""

from __future__ import annotations

import math

import numpy as np

from moorfsi.waves.base import Wave


def ramp_factor(t, ramp_time: float, start_time: float = 0.0):
    """r(t) and dr/dt (1/s) of the half-cosine ramp."""
    s = np.clip((np.asarray(t, dtype=float) - start_time) / ramp_time, 0.0, 1.0)
    value = 0.5 * (1.0 - np.cos(math.pi * s))
    rate = np.where((s > 0) & (s < 1), 0.5 * math.pi / ramp_time * np.sin(math.pi * s), 0.0)
    return value, rate


class Ramp(Wave):
    """``wave`` ramped in over ``ramp_time`` (s) starting at ``start_time`` (s)."""

    def __init__(self, wave: Wave, ramp_time: float, start_time: float = 0.0):
        if not (ramp_time > 0 and math.isfinite(ramp_time)):
            raise ValueError(f"ramp_time must be positive (s), got {ramp_time!r}")
        self.wave = wave
        self.ramp_time = float(ramp_time)
        self.start_time = float(start_time)
        self.depth = wave.depth
        self.gravity = wave.gravity

    def __getattr__(self, name):  # wavelength, period, spectrum, ... of the wrapped wave
        if name == "wave":
            raise AttributeError(name)
        return getattr(self.wave, name)

    def _elevation(self, x, y, t):
        return ramp_factor(t, self.ramp_time, self.start_time)[0] * self.wave._elevation(x, y, t)

    def _velocity(self, x, y, z, t):
        r = ramp_factor(t, self.ramp_time, self.start_time)[0]
        return r[:, None] * self.wave._velocity(x, y, z, t)

    def _kinematics(self, x, y, z, t, need_gradient):
        velocity, local, gradient, pressure = self.wave._kinematics(x, y, z, t, need_gradient)
        r, dr = ramp_factor(t, self.ramp_time, self.start_time)
        local = r[:, None] * local + dr[:, None] * velocity
        velocity = r[:, None] * velocity
        if gradient is not None:
            gradient = r[:, None, None] * gradient
        return velocity, local, gradient, r * pressure

    def _describe(self) -> str:
        return f"{self.wave!r}, ramp_time={self.ramp_time}"
