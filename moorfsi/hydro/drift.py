"""Mean (second-order) wave drift forces: the steady push of regular waves on a body that
linear theory leaves out.

- :func:`far_field_mean_drift`: the horizontal mean drift force and yaw moment per unit
  wave amplitude squared, ``D(omega)`` (N/m^2, N m/m^2), from the far-field momentum
  balance (Maruo 1960; Newman 1967) of the body's Kochin functions: those of the
  diffraction problem and of the six radiation problems weighted by the motion RAOs.
  A regular wave of amplitude ``a`` gives the mean force ``a^2 D(omega)``.  The formula
  and the Kochin normalisation are Capytaine's (``capytaine.post_pro.mean_drift_force``,
  Capytaine 3.0) in deep water; in finite depth its two factors are corrected
  (:func:`drift_factors`: Capytaine 3.0's break energy conservation); evaluated here in
  numpy on a periodic angle grid (the trapezoid rule is spectrally accurate for periodic integrands, and
  ``H(beta)``, ``dH/dtheta(beta)`` come from the grid's Fourier series).
- :class:`MeanDriftLoad`: the body force callback of a run: ``sum_j |c_j|^2 D(omega_j)``
  over the wave's components (a regular wave has one, Fenton's wave its harmonics, an
  irregular sea its spectral lines: the mean of Newman's approximation), times the square
  of the wave's ramp.  No slow drift (the difference-frequency part) is modelled.
- :func:`bottom_mounted_cylinder_drift`: the exact mean drift force on a fixed vertical
  cylinder standing on the seabed (MacCamy & Fuchs's linear diffraction solution), by
  direct integration of the second-order pressure over the wetted surface and the
  waterline (the near-field route): a reference independent of the far-field formula.
"""

from __future__ import annotations

import math

import numpy as np


def _fourier_at(values: np.ndarray, angles: np.ndarray, at: float) -> tuple[complex, complex]:
    """(f(at), f'(at)) of a periodic function sampled at the uniform ``angles``: the
    trigonometric interpolant and its derivative."""
    n = values.size
    coefficients = np.fft.fft(values) / n
    modes = np.fft.fftfreq(n, 1.0 / n)
    if n % 2 == 0:
        coefficients = coefficients.copy()
        coefficients[n // 2] *= 0.0          # the unpaired Nyquist mode: no derivative
    phase = np.exp(1j * modes * (at - angles[0]))
    return complex(np.sum(coefficients * phase)), complex(np.sum(1j * modes * coefficients * phase))


def far_field_mean_drift(coefficients, rao: np.ndarray, heading: float = 0.0) -> np.ndarray:
    """Mean drift ``(n_omega, 3)``: surge force, sway force (N per m^2 of wave amplitude)
    and yaw moment about the coefficients' reference (N m/m^2) at ``coefficients.omegas``
    for waves of ``heading`` (rad, one of the solved headings), the body moving with
    ``rao`` (``(n_omega, 6)`` complex, m/m and rad/m, Capytaine's e^{-i omega t}
    convention, e.g. :func:`moorfsi.hydro.frequency.response_amplitude_operators`; zeros
    for a fixed body).  Needs the Kochin functions a Capytaine solve stores."""
    if coefficients.kochin_diffraction is None:
        raise ValueError("mean drift needs the Kochin functions of a Capytaine solve; these "
                         f"coefficients ({coefficients.source or 'no source'}) have none: "
                         "WAMIT files give no far-field data here, set [potential] "
                         "mean_drift = 'none'")
    rao = np.asarray(rao, complex)
    if rao.shape != (coefficients.omegas.size, 6):
        raise ValueError(f"rao: shape {rao.shape}, expected ({coefficients.omegas.size}, 6)")
    diff = np.angle(np.exp(1j * (coefficients.headings - heading)))
    j = int(np.argmin(np.abs(diff)))
    if abs(diff[j]) > 1e-9:
        raise ValueError(f"heading {heading} rad was not solved (solved: "
                         f"{coefficients.headings.tolist()})")
    theta = coefficients.kochin_angles
    dtheta = 2 * math.pi / theta.size
    rho, g, h = coefficients.density, coefficients.gravity, coefficients.depth
    out = np.zeros((coefficients.omegas.size, 3))
    for i, omega in enumerate(coefficients.omegas):
        m = coefficients.wavenumbers[i]
        # the total far-field amplitude, Capytaine's e^{i pi/2} (H_diffraction + sum H_d X_d)
        H = 1j * (coefficients.kochin_diffraction[i, j] + rao[i] @ coefficients.kochin_radiation[i])
        H_beta, dH_beta = _fourier_at(H, theta, heading)
        modes = np.fft.fftfreq(theta.size, 1.0 / theta.size)
        if theta.size % 2 == 0:
            modes[theta.size // 2] = 0.0          # the unpaired Nyquist mode
        dH = np.fft.ifft(1j * modes * np.fft.fft(H))
        coef1, coef2 = drift_factors(omega, m, h, rho)
        power = np.abs(H) ** 2
        out[i, 0] = (-coef1 * math.cos(heading) * H_beta.imag
                     - coef2 * np.sum(power * np.cos(theta)) * dtheta)
        out[i, 1] = (-coef1 * math.sin(heading) * H_beta.imag
                     - coef2 * np.sum(power * np.sin(theta)) * dtheta)
        out[i, 2] = (coef1 / m * dH_beta.real
                     - coef2 / m * np.sum(np.imag(np.conj(H) * dH)) * dtheta)
    return out


def drift_factors(omega: float, wavenumber: float, depth: float, density: float) -> tuple[float, float]:
    """(c1, c2) of ``D_x = -c1 cos(beta) Im H(beta) - c2 int |H|^2 cos(theta) dtheta``.

    Deep water: Capytaine's ``2 pi rho omega`` and ``2 pi rho k^2``.  Finite depth: both
    divided by ``tanh(kh)``, and ``c2`` by ``1 + 2kh / sinh(2kh)`` (= 2 C_g / C) as well.
    Capytaine 3.0 has ``c1`` unchanged and ``c2 = 2 pi rho k^2 tanh(kh) / (1 + 2kh /
    sinh 2kh)``; on a fixed body that breaks the optical theorem (energy: ``c1 Im H(beta)
    = -c2 int |H|^2``) by a factor ``tanh(kh)`` (1.100 measured at kh = 1.5 against
    0.9988 in deep water, the panels' own error) and gives 0.90 and 0.56 of the exact
    drift on a bottom-mounted cylinder at kh = 1.5 and 0.75 (1,152 panels); the factors
    here satisfy the theorem to 0.5 % and give 1.020 and 1.026 of it, the panels' error
    in deep water (tests/test_hydro_drift.py).  The extra ``1 / tanh(kh)``: the Kochin function is
    normalised by the velocity potential (``cosh k(z + h) / cosh kh``), whose amplitude
    per metre of elevation is ``g / omega = omega / (k tanh kh)``."""
    coef1, coef2 = 2 * math.pi * density * omega, 2 * math.pi * density * wavenumber ** 2
    if math.isinf(depth):
        return coef1, coef2
    kh = wavenumber * depth
    tanh = math.tanh(kh)
    group = 1.0 + (2 * kh / math.sinh(2 * kh) if kh < 350 else 0.0)
    return coef1 / tanh, coef2 / (tanh * group)


class MeanDriftLoad:
    """The drift force of a wave on the body, a ``(body, t) -> 6-vector`` callback (N, N m,
    global axes, moment about the CoG; surge, sway and yaw), for the wave's components
    ``c_j`` (complex amplitudes, m, ``Re(c_j e^{-i omega_j t})`` at x = y = 0) at ``omegas``
    (rad/s); ``drift`` the ``(n, 3)`` coefficients D of :func:`far_field_mean_drift` at
    ``coefficient_omegas``, interpolated linearly in frequency (zero outside the band).

    - ``slow_drift=False``: the mean, ``ramp(t)^2 sum_j |c_j|^2 D(omega_j)``.
    - ``slow_drift=True``: Newman's approximation of the difference-frequency force,
      ``ramp(t)^2 Re sum_j sum_k c_j conj(c_k) (D_j + D_k) / 2 e^{-i (omega_j - omega_k) t}``
      ``= ramp(t)^2 Re(Z_D(t) conj(Z(t)))`` with ``Z = sum_j c_j e^{-i omega_j t}``,
      ``Z_D = sum_j D_j c_j e^{-i omega_j t}`` (O(n) a step); its time average is the
      mean, and for one component it is the mean.  Meant for free linear components
      (irregular, focused waves), not for the bound harmonics of a periodic wave."""

    def __init__(self, coefficient_omegas, drift, omegas, amplitudes, ramp=None, slow_drift: bool = False):
        coefficient_omegas = np.asarray(coefficient_omegas, float)
        drift = np.asarray(drift, float)
        self.omegas = np.atleast_1d(np.asarray(omegas, float))
        self.amplitudes = np.atleast_1d(np.asarray(amplitudes, complex))
        #: D(omega_j), (n, 3): surge, sway, yaw per m^2 of wave amplitude
        self.coefficients = np.stack(
            [np.interp(self.omegas, coefficient_omegas, drift[:, c], left=0.0, right=0.0)
             for c in range(3)], axis=1)
        self.per_component = self.coefficients * np.abs(self.amplitudes)[:, None] ** 2
        mean = self.per_component.sum(axis=0)
        self.mean = np.array([mean[0], mean[1], 0.0, 0.0, 0.0, mean[2]])
        self.ramp = ramp
        self.slow_drift = bool(slow_drift)

    def force(self, t: float) -> np.ndarray:
        """The 6-vector at time ``t`` (s) without the ramp."""
        if not self.slow_drift:
            return self.mean.copy()
        components = self.amplitudes * np.exp(-1j * self.omegas * t)
        surge, sway, yaw = np.real((self.coefficients * components[:, None]).sum(axis=0)
                                   * np.conj(components.sum()))
        return np.array([surge, sway, 0.0, 0.0, 0.0, yaw])

    def __call__(self, body, t: float) -> np.ndarray:
        if self.ramp is None:
            return self.force(t)
        ramp_time, start = self.ramp
        s = min(max((t - start) / ramp_time, 0.0), 1.0)
        return self.force(t) * (0.5 * (1 - math.cos(math.pi * s))) ** 2


def bottom_mounted_cylinder_drift(radius: float, depth: float, omega: float,
                                  density: float = 1000.0, gravity: float = 9.81,
                                  n_angles: int = 1024) -> float:
    """Mean drift force (N per m^2 of wave amplitude, along the waves) on a fixed vertical
    cylinder of ``radius`` (m) from the seabed at ``depth`` (m; ``math.inf``: deep water,
    an infinitely long cylinder) through the surface, in a regular wave of ``omega``
    (rad/s): MacCamy & Fuchs's diffraction potential on the cylinder,
    ``psi(theta) = sum_n eps_n i^n 2i / (pi k a H_n'(k a)) cos(n theta)`` (elevation
    ``A psi``), and the mean second-order force of the near field,
    ``F = -1/2 rho g oint <eta^2> n_x dl + 1/2 rho int int <|grad phi|^2> n_x dS``
    (n out of the body).  Tends to (2/3) rho g a for short deep-water waves."""
    from scipy.special import h1vp

    from moorfsi.waves.dispersion import wavenumber

    k = omega ** 2 / gravity if math.isinf(depth) else float(wavenumber(omega, depth, gravity))
    ka = k * radius
    n = np.arange(int(ka) + 30)
    eps = np.where(n == 0, 1.0, 2.0)
    c = eps * (1j) ** n * 2j / (math.pi * ka * h1vp(n, ka))
    theta = np.arange(n_angles) * 2 * math.pi / n_angles
    psi = c @ np.cos(np.outer(n, theta))
    psi_theta = (-n * c) @ np.sin(np.outer(n, theta))
    if math.isinf(depth):
        f2, df2 = 1 / (2 * k), k / 2          # int f^2 dz, int f'^2 dz, f = e^{kz}
    else:                                     # f = cosh k(z + h) / cosh kh
        ch2 = math.cosh(k * depth) ** 2
        f2 = (depth / 2 + math.sinh(2 * k * depth) / (4 * k)) / ch2
        df2 = k * k * (math.sinh(2 * k * depth) / (4 * k) - depth / 2) / ch2
    dtheta = 2 * math.pi / n_angles
    waterline = -(density * gravity * radius / 4) * np.sum(np.abs(psi) ** 2 * np.cos(theta)) * dtheta
    # |Phi| = g A / omega |f psi|: <|grad phi|^2> = 1/2 (g A / omega)^2 (f^2 |psi_theta / a|^2 + f'^2 |psi|^2)
    wetted = (density * gravity ** 2 * radius / (4 * omega ** 2)) * np.sum(
        (f2 * np.abs(psi_theta) ** 2 / radius ** 2 + df2 * np.abs(psi) ** 2) * np.cos(theta)) * dtheta
    return float(waterline + wetted)
