"""Linear dispersion relation omega^2 = g k tanh(k d), solved to 1e-12 (relative).

Units: omega in rad/s, depth in m (``math.inf`` for deep water), g in m/s^2, k in 1/m.
"""

from __future__ import annotations

import math

import numpy as np

from moorfsi.constants import GRAVITY

#: Relative tolerance on k d (or on k in deep water) of :func:`wavenumber`.
DISPERSION_TOLERANCE = 1e-12


def wavenumber(omega, depth: float, gravity: float = GRAVITY):
    """Wavenumber k (1/m) of linear waves of angular frequency ``omega`` (rad/s).

    Solves ``omega**2 = gravity * k * tanh(k * depth)`` by Newton's method on
    ``y = k d`` from Fenton & McKee's explicit start, until the relative change of ``y``
    is below 1e-14 (the residual is then below 1e-12 relative).  ``depth = math.inf``
    gives the deep-water ``k = omega**2 / g``.  Vectorised over ``omega``.
    """
    omega = np.asarray(omega, dtype=float)
    if np.any(omega <= 0) or not np.all(np.isfinite(omega)):
        raise ValueError(f"omega must be positive and finite, got {omega!r}")
    if not depth > 0:
        raise ValueError(f"depth must be positive (m) or math.inf, got {depth!r}")
    with np.errstate(all="ignore"):
        k_deep = omega**2 / gravity
        alpha = k_deep * (1.0 if math.isinf(depth) else depth)  # omega^2 d / g
    if not (np.all(np.isfinite(alpha)) and np.all(alpha > 1e-250)):
        raise ValueError(f"omega = {omega!r} rad/s in depth {depth!r} m is outside the range "
                         "the dispersion relation can be evaluated in (omega^2 d / g, or "
                         "omega^2 / g in deep water, must lie between 1e-250 and 1e308)")
    if math.isinf(depth):
        return k_deep
    with np.errstate(all="ignore"):
        y = alpha / np.tanh(alpha**0.75) ** (2.0 / 3.0)
        y = np.where(alpha > 50.0, alpha, y)  # tanh(y) = 1 to double precision
        for _ in range(60):
            t = np.tanh(y)
            f = y * t - alpha
            df = t + y * (1.0 - t * t)
            step = f / df
            y = y - step
            if np.all(np.abs(step) <= 1e-14 * y):
                break
    if not (np.all(np.isfinite(y)) and np.all(y > 0)):  # pragma: no cover
        raise ValueError(f"the dispersion relation did not converge for omega = {omega!r}")
    return y / depth


def angular_frequency(k, depth: float, gravity: float = GRAVITY):
    """omega (rad/s) of linear waves of wavenumber k (1/m) in ``depth`` (m)."""
    k = np.asarray(k, dtype=float)
    if math.isinf(depth):
        return np.sqrt(gravity * k)
    return np.sqrt(gravity * k * np.tanh(k * depth))


def linear_wavelength(period: float, depth: float, gravity: float = GRAVITY) -> float:
    """Wavelength (m) of linear waves of ``period`` (s) in ``depth`` (m)."""
    return float(2 * math.pi / wavenumber(2 * math.pi / period, depth, gravity))


def miche_breaking_height(period: float, depth: float, gravity: float = GRAVITY) -> float:
    """Miche's limiting height H_b = 0.142 lambda tanh(k d) (m), with the linear
    wavelength of ``period``.  (Deep water: 0.142 lambda; shallow: 0.89 d.)  The
    nonlinear wave is longer than the linear one, so this is conservative: the
    highest wave of Fenton's theory for the same period is 10-20 % higher."""
    length = linear_wavelength(period, depth, gravity)
    factor = 1.0 if math.isinf(depth) else math.tanh(2 * math.pi * depth / length)
    return 0.142 * length * factor


def fenton_breaking_height(period: float, depth: float, gravity: float = GRAVITY) -> float:
    """Height (m) of the highest steady wave, Fenton's (1990) fit to Williams' results:
    H_max/d = (0.141063 L + 0.0095721 L^2 + 0.0077829 L^3)
              / (1 + 0.0788340 L + 0.0317567 L^2 + 0.0093407 L^3),  L = lambda/d,
    evaluated with the linear wavelength of ``period`` (deep water: 0.141063 lambda).
    The nonlinear wave is longer and H_max/d grows with lambda/d, so this is a
    conservative limit: the true highest wave of that period is higher."""
    length = linear_wavelength(period, depth, gravity)
    if math.isinf(depth):
        return 0.141063 * length
    ratio = length / depth
    return depth * ((0.141063 * ratio + 0.0095721 * ratio**2 + 0.0077829 * ratio**3)
                    / (1 + 0.0788340 * ratio + 0.0317567 * ratio**2 + 0.0093407 * ratio**3))
