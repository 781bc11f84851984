"""Linear (Airy) waves and sums of linear components (thesis III.46-50, III.57-60).

eta = sum_i a_i cos(k_i (x cos theta_i + y sin theta_i) - omega_i t + phi_i), with the
potential-flow kinematics of each component:
u_h = a omega cosh(k(z+d))/sinh(kd) cos(.), w = a omega sinh(k(z+d))/sinh(kd) sin(.),
p_d = rho (omega^2/k) a cosh(k(z+d))/sinh(kd) cos(.) = rho g a cosh(k(z+d))/cosh(kd) cos(.).
(The thesis measures x3 from the seabed; here z = x3 - d.)
"""

from __future__ import annotations

import math

import numpy as np

from moorfsi.constants import GRAVITY
from moorfsi.waves import _kernels
from moorfsi.waves.base import Wave
from moorfsi.waves.dispersion import wavenumber

STRETCHING = ("none", "wheeler")


class LinearWaveSum(Wave):
    """A sum of linear components; the base of Airy, Irregular, Focused and
    :class:`TimeSeriesWave`.

    Parameters (arrays of one value per component): ``amplitudes`` (m),
    ``frequencies`` (Hz), ``phases`` (rad), ``headings`` (rad from +x).  ``depth`` (m) or
    ``math.inf``.  ``stretching``:

    - ``"none"``: the linear formulas at the point itself, also above z = 0 (where they
      grow exponentially); valid to first order in the amplitude.
    - ``"wheeler"``: Wheeler stretching, the kinematics at z are those of the linear
      field at z' = d (z - eta) / (d + eta) (z' = z - eta in deep water), so the surface
      value is the one at z = 0; zero above the free surface.  Derivatives include the
      chain rule through eta(x, y, t).
    """

    def __init__(self, amplitudes, frequencies, phases, headings, depth: float,
                 gravity: float = GRAVITY, stretching: str = "none"):
        if stretching not in STRETCHING:
            raise ValueError(f"stretching must be one of {STRETCHING}, got {stretching!r}")
        if not depth > 0:
            raise ValueError(f"depth must be positive (m) or math.inf, got {depth!r}")
        self.depth = float(depth)
        self.gravity = float(gravity)
        self.stretching = stretching
        arrays = np.broadcast_arrays(*(np.atleast_1d(np.asarray(v, dtype=float))
                                       for v in (amplitudes, frequencies, phases, headings)))
        self.amplitudes, self.frequencies, self.phases, self.headings = (
            np.ascontiguousarray(a) for a in arrays)
        if np.any(self.frequencies <= 0):
            raise ValueError("component frequencies must be positive (Hz)")
        #: angular frequencies (rad/s) and wavenumbers (1/m) of the components
        self.omegas = 2 * math.pi * self.frequencies
        self.wavenumbers = wavenumber(self.omegas, self.depth, self.gravity)
        self._cos = np.cos(self.headings)
        self._sin = np.sin(self.headings)
        if math.isinf(self.depth):
            self._e2d = np.zeros_like(self.wavenumbers)
        else:
            self._e2d = np.exp(-2.0 * self.wavenumbers * self.depth)
        with np.errstate(divide="ignore", over="ignore"):
            # 1 / (1 - e^{-2kd}), accurate also for small k d
            self._inv_den = (np.ones_like(self.wavenumbers) if math.isinf(self.depth)
                             else 1.0 / -np.expm1(-2.0 * self.wavenumbers * self.depth))
        if not np.all(np.isfinite(self._inv_den)):
            raise ValueError(f"k d is too small to evaluate (depth {self.depth} m)")

    @property
    def n_components(self) -> int:
        return self.amplitudes.size

    def _args(self):
        return (self.amplitudes, self.omegas, self.wavenumbers, self._cos, self._sin,
                self.phases)

    def _elevation(self, x, y, t):
        eta = np.empty(x.size)
        _kernels.elevation(np.ascontiguousarray(x), np.ascontiguousarray(y),
                           np.ascontiguousarray(t), *self._args(), eta)
        return eta

    def _surface(self, x, y, t):
        eta, eta_t, eta_x, eta_y = (np.empty(x.size) for _ in range(4))
        _kernels.surface(x, y, t, *self._args(), eta, eta_t, eta_x, eta_y)
        return eta, eta_t, eta_x, eta_y

    def _field(self, x, y, z, t, need_gradient):
        velocity, local, gradient, pressure = _kernels.empty_outputs(x.size)
        _kernels.kinematics(x, y, z, t, *self._args(), self._e2d, self._inv_den,
                            velocity, local, gradient, pressure, need_gradient)
        return velocity, local, gradient, pressure

    def _velocity(self, x, y, z, t):
        x, y, z, t = (np.ascontiguousarray(a) for a in (x, y, z, t))
        if self.stretching == "none":
            return self._field(x, y, z, t, False)[0]
        eta = self._elevation(x, y, t)
        dry = z > eta
        velocity = self._field(x, y, np.where(dry, 0.0, self._stretch(z, eta)), t, False)[0]
        velocity[dry] = 0.0
        return velocity

    def _stretch(self, z, eta):
        """Wheeler's z' = d (z - eta) / (d + eta) (z - eta in deep water)."""
        if math.isinf(self.depth):
            return z - eta
        return self.depth * (z - eta) / (self.depth + eta)

    def _kinematics(self, x, y, z, t, need_gradient):
        x, y, z, t = (np.ascontiguousarray(a) for a in (x, y, z, t))
        if self.stretching == "none":
            return self._field(x, y, z, t, need_gradient)
        return self._wheeler(x, y, z, t, need_gradient)

    def _wheeler(self, x, y, z, t, need_gradient):
        eta, eta_t, eta_x, eta_y = self._surface(x, y, t)
        z_stretched = self._stretch(z, eta)
        if math.isinf(self.depth):
            dzs_deta = -np.ones_like(z)
            dzs_dz = np.ones_like(z)
        else:
            d = self.depth
            dzs_deta = -d * (d + z) / (d + eta) ** 2
            dzs_dz = d / (d + eta)
        dry = z > eta
        z_stretched = np.where(dry, 0.0, z_stretched)
        velocity, local, gradient, pressure = self._field(x, y, z_stretched, t, True)
        du_dzs = gradient[:, :, 2].copy()
        # chain rule: d/dq at fixed z = d/dq at fixed z' + d/dz' * dz'/deta * deta/dq
        local = local + du_dzs * (dzs_deta * eta_t)[:, None]
        gradient[:, :, 0] += du_dzs * (dzs_deta * eta_x)[:, None]
        gradient[:, :, 1] += du_dzs * (dzs_deta * eta_y)[:, None]
        gradient[:, :, 2] = du_dzs * dzs_dz[:, None]
        for array in (velocity, local, gradient):
            array[dry] = 0.0
        pressure = np.where(dry, 0.0, pressure)
        return velocity, local, gradient, pressure

    def _describe(self) -> str:
        return (f"{self.n_components} components, depth={self.depth}, "
                f"stretching={self.stretching!r}")


class Airy(LinearWaveSum):
    """A linear regular wave: eta = (H/2) cos(k (x cos b + y sin b) - omega t + phase).

    ``height`` H (m, crest to trough), ``period`` T (s), ``depth`` d (m, ``math.inf`` for
    deep water), ``heading`` b (rad from +x), ``phase`` (rad).  ``wavelength`` (m) is
    from the dispersion relation (III.50) solved to 1e-12.
    """

    def __init__(self, height: float, period: float, depth: float, heading: float = 0.0,
                 phase: float = 0.0, *, gravity: float = GRAVITY, stretching: str = "none"):
        if not height > 0:
            raise ValueError(f"height must be positive (m), got {height!r}")
        if not period > 0:
            raise ValueError(f"period must be positive (s), got {period!r}")
        super().__init__(height / 2, 1.0 / period, phase, heading, depth, gravity,
                         stretching)
        self.height = float(height)
        self.period = float(period)
        self.heading = float(heading)
        self.phase = float(phase)
        self.amplitude = self.height / 2
        self.omega = float(self.omegas[0])
        self.k = float(self.wavenumbers[0])
        self.wavelength = 2 * math.pi / self.k
        self.celerity = self.wavelength / self.period

    def _describe(self) -> str:
        return f"height={self.height}, period={self.period}, depth={self.depth}"
