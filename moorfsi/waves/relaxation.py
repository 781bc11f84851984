"""Relaxation zones for wave generation and absorption (thesis III.2.2, III.64-65).

Pure functions of position for the fluid solver: the zone geometry (slabs normal to x),
the blending function alpha_b(d) of III.65, the strength alpha_0 = 30/T, the target
velocity (the wave in generation zones, zero in absorption zones) and the relaxation
acceleration  -alpha_b alpha_0 (u - u_t)  (m/s^2; times rho it is the source term of
III.64 moved to the right-hand side with the dissipative sign, METHODS.md 7 [impl]).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from moorfsi.waves.base import Wave

ZONE_KINDS = ("generation", "absorption")
LENGTH_UNITS = ("m", "wavelengths")


def blending_function(d):
    """alpha_b = (exp(d^3.5) - 1) / (e - 1) (III.65) of the scaled distance d, clipped to
    [0, 1]: 1 at the domain boundary (d = 1), 0 at the inner end of the zone (d = 0)."""
    d = np.clip(np.asarray(d, dtype=float), 0.0, 1.0)
    return np.expm1(d**3.5) / (math.e - 1.0)


def default_relaxation_strength(period: float) -> float:
    """alpha_0 = 30 / T (1/s) (ref [99] of the thesis; T the wave or peak period, s)."""
    if not period > 0:
        raise ValueError(f"period must be positive (s), got {period!r}")
    return 30.0 / period


@dataclass(frozen=True)
class RelaxationZone:
    """A slab boundary_x <-> inner_x (m) along x.  ``kind``: ``"generation"`` (target =
    the wave's velocity) or ``"absorption"`` (target = 0).  ``alpha_0`` in 1/s."""

    kind: str
    boundary_x: float
    inner_x: float
    alpha_0: float

    def __post_init__(self):
        if self.kind not in ZONE_KINDS:
            raise ValueError(f"zone kind must be one of {ZONE_KINDS}, got {self.kind!r}")
        if self.boundary_x == self.inner_x:
            raise ValueError("a relaxation zone needs a positive length")
        if not self.alpha_0 > 0:
            raise ValueError(f"alpha_0 must be positive (1/s), got {self.alpha_0!r}")

    @property
    def length(self) -> float:
        return abs(self.boundary_x - self.inner_x)

    def scaled_distance(self, x):
        """d = 1 at the boundary, 0 at the inner end; outside the zone d < 0 or > 1."""
        return (np.asarray(x, dtype=float) - self.inner_x) / (self.boundary_x - self.inner_x)

    def contains(self, x):
        d = self.scaled_distance(x)
        return (d >= 0.0) & (d <= 1.0)

    def blending(self, x):
        """alpha_b at x (0 outside the zone)."""
        d = self.scaled_distance(x)
        return np.where((d >= 0.0) & (d <= 1.0), blending_function(d), 0.0)

    def target_velocity(self, wave: Wave | None, x, y, z, t):
        """u_t (m/s, shape (..., 3)): the wave's velocity (generation) or zero."""
        shape = np.broadcast_shapes(*(np.shape(a) for a in (x, y, z, t)))
        if self.kind == "absorption" or wave is None:
            return np.zeros(shape + (3,))
        return wave.velocity(x, y, z, t)

    def relaxation_acceleration(self, velocity, wave: Wave | None, x, y, z, t):
        """-alpha_b alpha_0 (u - u_t) (m/s^2, shape (..., 3)) at the points."""
        velocity = np.asarray(velocity, dtype=float)
        weight = self.alpha_0 * self.blending(np.broadcast_to(x, velocity.shape[:-1]))
        target = self.target_velocity(wave, x, y, z, t)
        return -weight[..., None] * (velocity - target)


def zone_length(length: float, unit: str = "m", wavelength: float | None = None) -> float:
    """A zone length in m from ``length`` in ``unit`` ("m" or "wavelengths")."""
    if unit not in LENGTH_UNITS:
        raise ValueError(f"length unit must be one of {LENGTH_UNITS}, got {unit!r}")
    if not (length > 0 and math.isfinite(length)):
        raise ValueError(f"zone length must be positive, got {length!r}")
    if unit == "m":
        return float(length)
    if wavelength is None or not wavelength > 0:
        raise ValueError("a length in wavelengths needs the (positive) wavelength in m")
    return float(length * wavelength)


def tank_zones(x_min: float, x_max: float, period: float, wavelength: float,
               generation_length: float = 1.0, absorption_length: float = 2.0,
               unit: str = "wavelengths", alpha_0: float | None = None):
    """The usual numerical tank: a generation zone at x_min and an absorption zone at
    x_max (defaults L_gen = 1 lambda, L_abs = 2 lambda, alpha_0 = 30/T).  A length of 0
    omits that zone."""
    alpha_0 = default_relaxation_strength(period) if alpha_0 is None else alpha_0
    zones = []
    if generation_length:
        length = zone_length(generation_length, unit, wavelength)
        zones.append(RelaxationZone("generation", x_min, x_min + length, alpha_0))
    if absorption_length:
        length = zone_length(absorption_length, unit, wavelength)
        zones.append(RelaxationZone("absorption", x_max, x_max - length, alpha_0))
    if sum(z.length for z in zones) > x_max - x_min:
        raise ValueError(f"the relaxation zones ({sum(z.length for z in zones):.4g} m) do "
                         f"not fit in the tank [{x_min}, {x_max}] m")
    return zones


def relaxation_acceleration(zones, velocity, wave: Wave | None, x, y, z, t):
    """Sum of the zones' -alpha_b alpha_0 (u - u_t) (m/s^2) at the points."""
    total = np.zeros(np.shape(velocity))
    for zone in zones:
        total = total + zone.relaxation_acceleration(velocity, wave, x, y, z, t)
    return total
