"""Reference solutions for the first sloshing mode in a closed rectangular tank (thesis V.2.1).

``LinearSloshingMode``: the linear standing wave, eta = a cos(k x) cos(omega t),
k = pi / L, omega^2 = g k tanh(k h).

``ThirdOrderSloshingMode``: the third-order finite-depth standing wave of Tadjbakhsh &
Keller (1960), the thesis's reference [119], derived again in docs/sloshing.md and
docs/sloshing_derivation.py (sympy).  eps = k a; omega = sqrt(g k) (w + eps^2 omega_2),
w = sqrt(tanh k h); eta, the potential Phi and the pressure p (Bernoulli, truncated at
eps^3) are sums of cos(j k x) cos(m omega t) and cos(j k x) cosh(j k (z + h)) sin(m omega t)
terms with the coefficients of ``third_order_coefficients``.  For the thesis case
(k a = 0.157, kh = pi/2) the initial surface has cos 2kx and cos 3kx components of
0.47 mm and 0.066 mm (9.4 % and 1.3 % of a), the gauge pressure (left wall, mid-depth)
swings 266.9 / 216.1 Pa against 270.7 / 219.0 Pa linear, and the period is 0.24 %
longer than the linear one.

The fluid starts at rest (Phi = 0 at t = 0): ``third_order_initial_state`` gives the
level set and the (zero) velocity for ``TwoPhaseSolver.set_initial``.
"""

from __future__ import annotations

from dataclasses import dataclass
import math

import numpy as np

from moorfsi.constants import FRESH_WATER_DENSITY, GRAVITY


@dataclass
class LinearSloshingMode:
    """First (n = 1) sloshing mode; SI units, z = 0 at the still-water level."""

    tank_length: float
    depth: float
    amplitude: float
    gravity: float = GRAVITY
    rho_water: float = FRESH_WATER_DENSITY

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


def two_layer_frequency_ratio(wavenumber: float, depth: float, air_height: float, rho_water: float,
                              rho_air: float) -> float:
    """omega_two / omega_one: the linear frequency of a wave of ``wavenumber`` k (1/m) on
    the interface between water of ``depth`` d (m) and a gas layer of ``air_height`` h_a
    (m, up to a rigid lid; math.inf: unbounded), against the frequency with no gas.
    Lamb (1932), Hydrodynamics, art. 231:
    omega_two^2 = g k (rho_w - rho_a) / (rho_w coth(k d) + rho_a coth(k h_a)),
    omega_one^2 = g k tanh(k d).  Densities in kg/m^3; 1 when rho_air = 0."""
    if not (wavenumber > 0 and depth > 0 and air_height > 0 and 0 <= rho_air < rho_water):
        raise ValueError("two_layer_frequency_ratio: needs wavenumber, depth, air_height > 0 and "
                         f"0 <= rho_air < rho_water; got k = {wavenumber!r}, d = {depth!r}, "
                         f"h_a = {air_height!r}, rho_w = {rho_water!r}, rho_a = {rho_air!r}")
    coth_water = 1.0 / math.tanh(wavenumber * depth)
    coth_air = 1.0 if math.isinf(air_height) else 1.0 / math.tanh(wavenumber * air_height)
    ratio_squared = (rho_water - rho_air) * coth_water / (rho_water * coth_water + rho_air * coth_air)
    return math.sqrt(ratio_squared)


# --- third-order standing wave (Tadjbakhsh & Keller 1960) ---------------------------------

NORMALISATIONS = ("tadjbakhsh_keller", "first_harmonic")


def third_order_coefficients(kh: float) -> dict[str, float]:
    """Dimensionless coefficients of the third-order standing wave at depth kh (> 0).

    Keys (docs/sloshing.md; n = order in eps = k a):
      ``eta{n}[j,m]``   coefficient of cos(j x) cos(m tau) in eta_n,
      ``phi{n}[j,m]``   coefficient of cos(j x) cosh(j (z + h)) / cosh(j h) sin(m tau) in Phi_n,
      ``uniform{n}[m]`` coefficient of cos(m tau) in d f_n / d tau (f_n: the x-independent
                        part of Phi_n, which sets the Bernoulli constant so that p = 0 on
                        the free surface),
      ``beta{n}``       constant part of d f_n / d tau (Phi_n contains beta_n tau),
      ``omega{n}``      frequency corrections, omega = w + eps omega1 + eps^2 omega2,
    in units where lengths are scaled by k, time by sqrt(g k), Phi by sqrt(k^3 / g);
    x = k x_dim, z = k z_dim (z = 0 still water), tau = omega t.  Normalisation
    ``first_harmonic``: eta3 has no cos(x) cos(tau) term (a = amplitude of the
    cos(k x) cos(omega t) part of eta up to O(eps^4)).  Checked against the sympy
    derivation by docs/sloshing_derivation.py.
    """
    if not kh > 0:
        raise ValueError(f"kh must be > 0, got {kh!r}")
    w = math.sqrt(math.tanh(kh))
    w4 = w ** 4
    return {
        "eta1[1,1]": 1.0,
        "phi1[1,1]": -1 / w,
        "beta1": 0.0,
        "eta2[1,1]": 0.0,
        "eta2[2,0]": (w4 + 1) / (8 * w ** 2),
        "eta2[2,2]": (3 - w4) / (8 * w ** 6),
        "phi2[2,2]": 3 * (w4 ** 2 - 1) / (16 * w ** 7),
        "uniform2[2]": (3 * w4 + 1) / (8 * w ** 3),
        "beta2": (w4 - 1) / (8 * w ** 3),
        "eta3[1,1]": 0.0,
        "eta3[1,3]": (5 * w4 ** 2 - 18 * w4 - 3) / (256 * w ** 8),
        "eta3[3,1]": 3 * (2 * w4 ** 4 + w4 ** 3 - 15 * w4 ** 2 + 27 * w4 + 9) / (256 * w ** 8),
        "eta3[3,3]": -3 * (w4 - 3) * (w4 ** 2 + 3) / (256 * w ** 12),
        "phi3[1,1]": (2 * w4 ** 3 - 5 * w4 ** 2 + 6 * w4 + 3) / (64 * w ** 9),
        "phi3[1,3]": -(31 * w4 ** 2 - 62 * w4 - 9) / (256 * w ** 9),
        "phi3[3,1]": -(w4 - 1) * (3 * w4 + 1) * (2 * w4 ** 2 - 3 * w4 - 3) / (256 * w ** 9),
        "phi3[3,3]": -(w4 - 1) * (3 * w4 + 1) * (13 * w4 - 9) / (256 * w ** 13),
        "beta3": 0.0,
        "omega1": 0.0,
        "omega2": -(2 * w4 ** 3 + 3 * w4 ** 2 + 12 * w4 - 9) / (64 * w ** 7),
    }


@dataclass
class ThirdOrderSloshingMode:
    """First sloshing mode to third order in eps = k a (Tadjbakhsh & Keller 1960).

    tank_length L (m; k = pi / L, the wavelength is 2 L), depth h (m), amplitude a (m),
    crest at the left wall (x = 0) at t = 0, fluid at rest at t = 0.  normalisation:
    ``tadjbakhsh_keller`` (default; TK's and Proteus's choice: the potential's first
    harmonic has no eps^3 correction, so eta carries eps^3 c cos(k x) cos(omega t),
    c = w phi3[1,1]) or ``first_harmonic`` (eta's cos(k x) cos(omega t) amplitude is a).
    """

    tank_length: float
    depth: float
    amplitude: float
    gravity: float = GRAVITY
    rho_water: float = FRESH_WATER_DENSITY
    normalisation: str = "tadjbakhsh_keller"
    #: the gas above the water (kg/m^3) and the lid's height above the still water (m):
    #: rho_air > 0 scales the frequency by ``two_layer_frequency_ratio`` (the air's
    #: inertia, absent from Tadjbakhsh & Keller's single-fluid problem; +0.12 % on the
    #: period of the thesis tank).  The pressure keeps the single-fluid amplitude (its
    #: O(rho_air / rho_water) change is not modelled).
    rho_air: float = 0.0
    air_height: float = math.inf

    def __post_init__(self):
        for name in ("tank_length", "depth", "gravity", "rho_water", "air_height"):
            if not getattr(self, name) > 0:
                raise ValueError(f"ThirdOrderSloshingMode.{name} must be > 0, got {getattr(self, name)!r}")
        if not 0 <= self.rho_air < self.rho_water:
            raise ValueError(f"ThirdOrderSloshingMode.rho_air must be in [0, rho_water = {self.rho_water}), "
                             f"got {self.rho_air!r}")
        if not self.amplitude >= 0:
            raise ValueError(f"ThirdOrderSloshingMode.amplitude must be >= 0, got {self.amplitude!r}")
        if self.normalisation not in NORMALISATIONS:
            raise ValueError(f"ThirdOrderSloshingMode.normalisation must be one of {NORMALISATIONS}, "
                             f"got {self.normalisation!r}")
        if self.steepness > 0.5:
            raise ValueError(f"ThirdOrderSloshingMode: k a = {self.steepness:.3g} > 0.5, outside the "
                             "range of a small-amplitude expansion")
        c = third_order_coefficients(self.wavenumber * self.depth)
        if self.normalisation == "tadjbakhsh_keller":
            shift = math.sqrt(math.tanh(self.wavenumber * self.depth)) * c["phi3[1,1]"]
            c["eta3[1,1]"] += shift
            c["phi3[1,1]"] = 0.0             # = phi3[1,1] + shift * phi1[1,1]
        self.coefficients = c

    # --- scalars -----------------------------------------------------------------------
    @property
    def wavenumber(self) -> float:
        return math.pi / self.tank_length

    @property
    def steepness(self) -> float:
        """eps = k a."""
        return self.wavenumber * self.amplitude

    @property
    def angular_frequency(self) -> float:
        """omega (rad/s) = sqrt(g k) (w + eps^2 omega_2), times the air's
        ``two_layer_frequency_ratio`` when rho_air > 0."""
        k, eps = self.wavenumber, self.steepness
        w = math.sqrt(math.tanh(k * self.depth))
        air = two_layer_frequency_ratio(k, self.depth, self.air_height, self.rho_water, self.rho_air)
        return math.sqrt(self.gravity * k) * (w + eps ** 2 * self.coefficients["omega2"]) * air

    @property
    def period(self) -> float:
        return 2 * math.pi / self.angular_frequency

    @property
    def linear_period(self) -> float:
        k = self.wavenumber
        return 2 * math.pi / math.sqrt(self.gravity * k * math.tanh(k * self.depth))

    # --- terms -------------------------------------------------------------------------
    def _terms(self, prefix):
        out = []
        for key, value in self.coefficients.items():
            if key.startswith(prefix) and "[" in key and value != 0.0:
                order = int(key[len(prefix)])
                j, m = (int(v) for v in key[key.index("[") + 1:-1].split(","))
                out.append((order, j, m, value))
        return out

    def _phase(self, t):
        return self.angular_frequency * np.asarray(t, dtype=float)

    def elevation(self, x, t, order: int = 3):
        """Free-surface elevation eta (m) up to eps^order."""
        k, eps = self.wavenumber, self.steepness
        X, tau = k * np.asarray(x, dtype=float), self._phase(t)
        out = np.zeros(np.broadcast(X, tau).shape)
        for n, j, m, c in self._terms("eta"):
            if n <= order:
                out = out + eps ** n * c * np.cos(j * X) * np.cos(m * tau)
        return out / k

    def initial_elevation_terms(self, order: int = 3) -> list[tuple[int, float]]:
        """eta(x, 0) = sum of amplitude_m * cos(j k x): [(j, amplitude_m), ...]."""
        eps, k = self.steepness, self.wavenumber
        acc: dict[int, float] = {}
        for n, j, m, c in self._terms("eta"):
            if n <= order:
                acc[j] = acc.get(j, 0.0) + eps ** n * c / k
        return sorted(acc.items())

    def _potential_orders(self, x, z, t):
        """Per order n = 1..3: dimensionless (Phi_n, dPhi_n/dtau, dPhi_n/dx, dPhi_n/dz)."""
        k, h = self.wavenumber, self.wavenumber * self.depth
        X, Z, tau = k * np.asarray(x, dtype=float), k * np.asarray(z, dtype=float), self._phase(t)
        shape = np.broadcast(X, Z, tau).shape
        orders = {n: [np.zeros(shape) for _ in range(4)] for n in (1, 2, 3)}
        for n, j, m, c in self._terms("phi"):
            vertical = np.cosh(j * (Z + h)) / math.cosh(j * h)
            vertical_z = j * np.sinh(j * (Z + h)) / math.cosh(j * h)
            o = orders[n]
            o[0] = o[0] + c * np.cos(j * X) * vertical * np.sin(m * tau)
            o[1] = o[1] + c * m * np.cos(j * X) * vertical * np.cos(m * tau)
            o[2] = o[2] - c * j * np.sin(j * X) * vertical * np.sin(m * tau)
            o[3] = o[3] + c * np.cos(j * X) * vertical_z * np.sin(m * tau)
        for n in (1, 2, 3):
            beta = self.coefficients[f"beta{n}"]
            orders[n][0] = orders[n][0] + beta * tau
            orders[n][1] = orders[n][1] + beta
            for m in range(1, 4):
                q = self.coefficients.get(f"uniform{n}[{m}]", 0.0)
                if q:
                    orders[n][0] = orders[n][0] + q / m * np.sin(m * tau)
                    orders[n][1] = orders[n][1] + q * np.cos(m * tau)
        return orders

    def potential(self, x, z, t):
        """Velocity potential Phi (m^2/s) up to eps^3, with p = 0 on the free surface."""
        eps, k, g = self.steepness, self.wavenumber, self.gravity
        orders = self._potential_orders(x, z, t)
        return sum(eps ** n * orders[n][0] for n in orders) * math.sqrt(g / k ** 3)

    def velocity(self, x, z, t):
        """(u, w) in m/s: the gradient of the potential, up to eps^3."""
        eps, k, g = self.steepness, self.wavenumber, self.gravity
        orders = self._potential_orders(x, z, t)
        scale = math.sqrt(g / k)
        u = sum(eps ** n * orders[n][2] for n in orders) * scale
        w = sum(eps ** n * orders[n][3] for n in orders) * scale
        return u, w

    def pressure(self, x, z, t):
        """Pressure (Pa, zero on the free surface) from Bernoulli truncated at eps^3:
        p = -rho (Phi_t + |grad Phi|^2 / 2 + g z), Phi_t = omega Phi_tau with omega to eps^2."""
        eps, k, g = self.steepness, self.wavenumber, self.gravity
        w = math.sqrt(math.tanh(k * self.depth))
        omega2 = self.coefficients["omega2"]
        o = self._potential_orders(x, z, t)
        phi_t = (eps * w * o[1][1] + eps ** 2 * w * o[2][1]
                 + eps ** 3 * (w * o[3][1] + omega2 * o[1][1]))
        kinetic = (eps ** 2 * (o[1][2] ** 2 + o[1][3] ** 2) / 2
                   + eps ** 3 * (o[1][2] * o[2][2] + o[1][3] * o[2][3]))
        Z = k * np.asarray(z, dtype=float)
        return -self.rho_water * g / k * (phi_t + kinetic + Z)


def third_order_initial_state(mode: ThirdOrderSloshingMode, dim: int = 2):
    """(level_set, velocity) NGSolve CoefficientFunctions for ``TwoPhaseSolver.set_initial``.

    level_set = (z - eta(x, 0)) / sqrt(1 + eta_x^2): negative in water, the signed distance
    to first order in the slope (the solver redistances later); velocity = 0 (the
    standing wave starts at rest: Phi(x, z, 0) = 0 to all orders here).  dim = 2: x-z
    plane (ngsolve.y vertical); dim = 3: ngsolve.z vertical, uniform in y.
    """
    import ngsolve
    if dim not in (2, 3):
        raise ValueError(f"dim must be 2 or 3, got {dim!r}")
    k = mode.wavenumber
    vertical = ngsolve.y if dim == 2 else ngsolve.z
    eta = 0
    slope = 0
    for j, amplitude in mode.initial_elevation_terms():
        eta = eta + amplitude * ngsolve.cos(j * k * ngsolve.x)
        slope = slope - amplitude * j * k * ngsolve.sin(j * k * ngsolve.x)
    level_set = (vertical - eta) / ngsolve.sqrt(1 + slope * slope)
    return level_set, ngsolve.CF((0,) * dim)
