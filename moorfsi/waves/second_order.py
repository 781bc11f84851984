"""Second-order (sum-frequency) free-surface elevation of a long-crested linear wave sum.

The bound sum-frequency waves of Dean & Sharma (1981) in the form of Forristall (2000,
J. Phys. Oceanogr. 30, eqs. 10-13), for components travelling along one heading:

    eta2(x, t) = sum_i sum_j a_i a_j B+_ij cos(psi_i + psi_j),
    psi_i = k_i x - omega_i t + phi_i,   R_i = k_i tanh(k_i d) = omega_i^2 / g,
    B+_ij = 1/4 [(D+_ij - (k_i k_j - R_i R_j)) / sqrt(R_i R_j) + (R_i + R_j)],
    D+_ij = [(sqrt R_i + sqrt R_j)(sqrt R_j (k_i^2 - R_i^2) + sqrt R_i (k_j^2 - R_j^2))
             + 2 (sqrt R_i + sqrt R_j)^2 (k_i k_j - R_i R_j)]
            / [(sqrt R_i + sqrt R_j)^2 - (k_i + k_j) tanh((k_i + k_j) d)].

For one component the double sum is Stokes's second-order term
(k a^2 / 4) cosh(kd) (2 + cosh 2kd) / sinh^3(kd) cos 2 psi (checked in the tests).  The
difference-frequency terms (the set-down under a group, whose i = j part is a mean level
that depends on the return flow of the tank) are not included: the sum-frequency terms are
what raise a crest and lift the troughs beside it.
"""

from __future__ import annotations

import math

import numpy as np

from moorfsi.constants import GRAVITY


def sum_frequency_coefficients(wavenumbers, depth: float, gravity: float = GRAVITY):
    """The matrix B+_ij (1/m) of the components' wavenumbers k_i (1/m) in ``depth`` (m)."""
    k = np.asarray(wavenumbers, dtype=float)
    if math.isinf(depth):
        R = k.copy()
    else:
        R = k * np.tanh(k * depth)
    ki, kj = k[:, None], k[None, :]
    Ri, Rj = R[:, None], R[None, :]
    si, sj = np.sqrt(Ri), np.sqrt(Rj)
    kplus = ki + kj
    tanh_plus = 1.0 if math.isinf(depth) else np.tanh(kplus * depth)
    numerator = ((si + sj) * (sj * (ki**2 - Ri**2) + si * (kj**2 - Rj**2))
                 + 2.0 * (si + sj) ** 2 * (ki * kj - Ri * Rj))
    denominator = (si + sj) ** 2 - kplus * tanh_plus
    with np.errstate(invalid="ignore", divide="ignore"):
        D = np.where(np.abs(numerator) > 0, numerator / denominator, 0.0)
    return 0.25 * ((D - (ki * kj - Ri * Rj)) / np.sqrt(Ri * Rj) + (Ri + Rj))


def sum_frequency_elevation(wave, x, t):
    """eta2 (m) of a long-crested :class:`~moorfsi.waves.LinearWaveSum` (one heading,
    along x) at points ``x`` (m) and times ``t`` (s), broadcast together."""
    headings = np.atleast_1d(np.asarray(wave.headings, dtype=float))
    if np.ptp(headings) > 0 or abs(float(headings[0])) > 0:
        raise ValueError("sum_frequency_elevation needs a long-crested wave along +x")
    B = sum_frequency_coefficients(wave.wavenumbers, wave.depth, wave.gravity)
    x, t = np.broadcast_arrays(np.asarray(x, dtype=float), np.asarray(t, dtype=float))
    psi = (np.multiply.outer(x, wave.wavenumbers) - np.multiply.outer(t, wave.omegas)
           + wave.phases)
    # sum_ij a_i a_j B_ij cos(psi_i + psi_j) = Re(z^T B z), z_i = a_i exp(i psi_i)
    z = wave.amplitudes * np.exp(1j * psi)
    return np.real(np.einsum("...i,ij,...j->...", z, B, z))
