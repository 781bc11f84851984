"""Frequency-domain analysis of a linear body: RAOs and natural modes.

- :func:`response_amplitude_operators`: ``x(omega) = H(omega)^-1 X(omega)`` with
  ``H = -omega^2 (M + A(omega)) - i omega (B(omega) + B_ext) + C + C_ext`` (the Capytaine
  e^{-i omega t} convention): the complex motion per metre of wave amplitude (m/m, rad/m),
  on the free DOFs only.
- :func:`natural_modes`: the undamped natural frequencies of ``C - omega^2 (M + A(omega))``
  solved as a fixed point in omega per mode, with each mode's damping ratio
  ``zeta = phi^T B phi / (2 omega phi^T (M + A) phi)``, damped period and logarithmic
  decrement per cycle ``2 pi zeta / sqrt(1 - zeta^2)``: the linear eigen-analysis of
  the frequency-domain coefficients.
- :func:`cummins_root`: the complex root ``s`` of the one-DOF Cummins equation
  ``s^2 (M + A_inf) + s K^(s) + C = 0`` with ``K^(s)`` the Laplace transform of the
  retardation function (the analytic continuation of the coefficients off the real
  frequency axis): period ``2 pi / Im s`` and decrement ``-2 pi Re s / Im s``.
"""

from __future__ import annotations

import math

import numpy as np


def _free(free_dofs, n: int = 6):
    free = np.zeros(n, bool)
    free[list(free_dofs)] = True
    return np.flatnonzero(free)


def response_amplitude_operators(coefficients, mass_matrix, omegas=None, heading: float = 0.0,
                                 free_dofs=range(6), extra_stiffness=None, extra_damping=None,
                                 stiffness=None) -> tuple[np.ndarray, np.ndarray]:
    """(omegas, RAO (n, n_dofs) complex): locked DOFs are zero."""
    omegas = coefficients.omegas if omegas is None else np.asarray(omegas, float)
    d = coefficients.n_dofs
    idx = _free(free_dofs, d)
    C = coefficients.stiffness if stiffness is None else np.asarray(stiffness, float)
    C = C + (0 if extra_stiffness is None else np.asarray(extra_stiffness, float))
    Bx = 0 if extra_damping is None else np.asarray(extra_damping, float)
    X = coefficients.excitation_at(omegas, heading)
    out = np.zeros((omegas.size, d), complex)
    for k, w in enumerate(omegas):
        H = (-w * w * (mass_matrix + coefficients.added_mass_at(w))
             - 1j * w * (coefficients.damping_at(w) + Bx) + C)
        out[k, idx] = np.linalg.solve(H[np.ix_(idx, idx)], X[k, idx])
    return omegas, out


def natural_modes(coefficients, mass_matrix, free_dofs=range(6), stiffness=None,
                  extra_damping=None, iterations: int = 60, tolerance: float = 1e-10) -> list[dict]:
    """One dict per mode with a positive stiffness: ``dof`` (index of its largest
    component), ``omega`` (rad/s), ``period`` (undamped, s), ``zeta``, ``damped_period``
    (s), ``decrement`` (per cycle), ``shape`` (6,)."""
    idx = _free(free_dofs)
    C = (coefficients.stiffness if stiffness is None else np.asarray(stiffness, float))
    C = C[np.ix_(idx, idx)]
    Bx = 0 if extra_damping is None else np.asarray(extra_damping, float)[np.ix_(idx, idx)]
    M = np.asarray(mass_matrix, float)[np.ix_(idx, idx)]
    modes = []
    for start in range(len(idx)):
        omega = None
        A = coefficients.added_mass_at(coefficients.omegas[len(coefficients.omegas) // 2])[np.ix_(idx, idx)]
        values, vectors = np.linalg.eig(np.linalg.solve(M + A, C))
        order = np.argsort(values.real)
        value = values[order[start]].real
        if value <= 0:
            continue
        shape = vectors[:, order[start]].real
        dof = int(np.argmax(np.abs(shape)))
        omega = math.sqrt(value)
        for _ in range(iterations):
            A = coefficients.added_mass_at(omega)[np.ix_(idx, idx)]
            values, vectors = np.linalg.eig(np.linalg.solve(M + A, C))
            # follow the mode whose shape is closest to the previous one
            overlap = np.abs(vectors.real.T @ shape) / np.linalg.norm(vectors.real, axis=0)
            j = int(np.argmax(overlap))
            if values[j].real <= 0:
                break
            new = math.sqrt(values[j].real)
            shape = vectors[:, j].real / np.linalg.norm(vectors[:, j].real)
            if abs(new - omega) <= tolerance * new:
                omega = new
                break
            omega = new
        A = coefficients.added_mass_at(omega)[np.ix_(idx, idx)]
        B = coefficients.damping_at(omega)[np.ix_(idx, idx)] + Bx
        zeta = float(shape @ B @ shape / (2 * omega * shape @ (M + A) @ shape))
        full = np.zeros(6)
        full[idx] = shape
        modes.append({"dof": int(idx[int(np.argmax(np.abs(shape)))]), "omega": omega,
                      "period": 2 * math.pi / omega, "zeta": zeta,
                      "damped_period": 2 * math.pi / (omega * math.sqrt(max(1 - zeta ** 2, 1e-300))),
                      "decrement": 2 * math.pi * zeta / math.sqrt(max(1 - zeta ** 2, 1e-300)),
                      "shape": full})
    # the same mode may be reached from two starts: keep distinct frequencies
    unique = []
    for mode in sorted(modes, key=lambda m: m["omega"]):
        if not unique or abs(mode["omega"] - unique[-1]["omega"]) > 1e-6 * mode["omega"]:
            unique.append(mode)
    return unique


def cummins_root(mass: float, added_mass_infinite: float, stiffness: float, kernel_times,
                 kernel, guess: complex, iterations: int = 50) -> dict:
    """Complex root of the one-DOF Cummins characteristic equation (secant method);
    ``kernel`` the scalar K(t) sampled at ``kernel_times`` (uniform)."""
    t = np.asarray(kernel_times, float)
    K = np.asarray(kernel, float)
    dt = t[1] - t[0]
    weights = np.full(t.size, dt)
    weights[[0, -1]] *= 0.5

    def f(s):
        laplace = np.sum(weights * K * np.exp(-s * t))
        return s * s * (mass + added_mass_infinite) + s * laplace + stiffness

    s0, s1 = complex(guess), complex(guess) * (1 + 1e-3)
    f0, f1 = f(s0), f(s1)
    for _ in range(iterations):
        if f1 == f0:
            break
        s2 = s1 - f1 * (s1 - s0) / (f1 - f0)
        s0, f0, s1, f1 = s1, f1, s2, f(s2)
        if abs(s1 - s0) < 1e-13 * abs(s1):
            break
    return {"s": s1, "period": 2 * math.pi / s1.imag, "decrement": -2 * math.pi * s1.real / s1.imag,
            "zeta": -s1.real / abs(s1)}


def complex_natural_frequency(coefficients, mass: float, dof: int, stiffness: float | None = None,
                              iterations: int = 50) -> dict:
    """The damped natural frequency of one DOF from the frequency-domain coefficients: the
    complex root ``omega = omega_r - i sigma`` of
    ``Z(omega) = C - omega^2 (M + A(omega)) - i omega B(omega)`` (free motion
    ``~ e^{-i omega t}``), with Z continued off the real axis by its second-order Taylor
    series about ``omega_r`` (A and B as cubic splines of the solved frequencies).
    Period ``2 pi / omega_r``, decrement per cycle ``2 pi sigma / omega_r``."""
    from scipy.interpolate import CubicSpline

    w = coefficients.omegas
    A = CubicSpline(w, coefficients.added_mass[:, dof, dof])
    B = CubicSpline(w, coefficients.damping[:, dof, dof])
    C = coefficients.stiffness[dof, dof] if stiffness is None else float(stiffness)

    def Z(x, derivative=0):
        # Z and its first two derivatives on the real axis
        a, a1, a2 = A(x), A(x, 1), A(x, 2)
        b, b1, b2 = B(x), B(x, 1), B(x, 2)
        values = (C - x * x * (mass + a) - 1j * x * b,
                  -2 * x * (mass + a) - x * x * a1 - 1j * (b + x * b1),
                  -2 * (mass + a) - 4 * x * a1 - x * x * a2 - 1j * (2 * b1 + x * b2))
        return values

    omega = complex(math.sqrt(C / (mass + A(w[len(w) // 2]))))
    for _ in range(iterations):
        x = omega.real
        z0, z1, z2 = Z(x)
        d = omega - x
        value = z0 + d * z1 + 0.5 * d * d * z2
        slope = z1 + d * z2
        step = value / slope
        omega -= step
        if abs(step) < 1e-14 * abs(omega):
            break
    sigma = -omega.imag
    return {"omega": omega, "period": 2 * math.pi / omega.real,
            "decrement": 2 * math.pi * sigma / omega.real, "zeta": sigma / abs(omega)}
