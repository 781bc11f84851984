"""Stability of the lagged added-mass coupling and of its stabilised form (thesis
IV.14-IV.17, V.3.3).

A body of mass m (kg) coupled to a fluid whose reaction lags one step, -m_a a(n)
(m_a: the physical added mass, kg), is unstable for m_a > m whatever the step (IV.14:
a(n+1) = (f - m_a a(n)) / m grows as (-m_a/m)^n).  The stabilisation (IV.17) adds an
estimate A (kg) on both sides, (m + A) a(n+1) = f - m_a a(n) + A a(n), which moves the
lagged eigenvalue to (A - m_a) / (m + A): |.| < 1 for every A > (m_a - m) / 2, and 0 at
A = m_a.

:func:`amplification_matrix` is the one-step map of the state (x, v, a) of such a body
on a spring k = (2 pi / T)^2 (m + m_a) (period T with the physical added mass) under the
semi-implicit Euler update of ``moorfsi.bodies._kernels.one_dof_lagged_heave`` (and of
``MultibodySystem`` for one heave body with an explicit restoring force):

    a(n+1) = (-k x(n) + (A - m_a) a(n)) / (m + A)
    v(n+1) = v(n) + dt a(n+1)
    x(n+1) = x(n) + dt v(n+1)

Its spectral radius is <= 1 for a stable scheme; A = 0 gives the unstabilised IV.14.
"""

from __future__ import annotations

import numpy as np


def amplification_matrix(mass: float, added_mass: float, estimate: float, dt: float,
                         period: float = 1.0) -> np.ndarray:
    """3x3 one-step map G with (x, v, a)(n+1) = G (x, v, a)(n) of the lagged 1-DOF body.

    mass m, added_mass m_a (the lagged physical added mass) and estimate A (the
    stabilisation added mass, 0 for none) in kg; dt and period T (the spring's period
    with the added mass, k = (2 pi / T)^2 (m + m_a)) in s."""
    k = (2 * np.pi / period) ** 2 * (mass + added_mass)
    inverse = 1.0 / (mass + estimate)
    row_a = np.array([-k * inverse, 0.0, (estimate - added_mass) * inverse])
    row_v = np.array([0.0, 1.0, 0.0]) + dt * row_a
    row_x = np.array([1.0, 0.0, 0.0]) + dt * row_v
    return np.vstack([row_x, row_v, row_a])


def spectral_radius(mass: float, added_mass: float, estimate: float, dt: float,
                    period: float = 1.0) -> float:
    """Largest |eigenvalue| (dimensionless) of :func:`amplification_matrix`: the growth
    factor per step of the worst mode (> 1: unstable)."""
    return float(np.max(np.abs(np.linalg.eigvals(amplification_matrix(mass, added_mass, estimate, dt, period)))))


def lagged_radius(mass_matrix, added_mass, estimate) -> float:
    """Growth factor per step (dimensionless, > 1: unstable) of the lagged added-mass
    reaction of several DOFs or bodies, the acceleration part of IV.14-17 in matrix form:
    (M + E) a(n+1) = f - A a(n) + E a(n), so the error in a is multiplied by
    (M + E)^-1 (E - A) every step.

    mass_matrix M, added_mass A (the fluid's, lagged) and estimate E (the stabilisation's
    C_am A, 0 for none) are square matrices over the same DOFs (kg, kg m, kg m^2).  E = A
    gives 0.  With E the bodies' own blocks of A only (per-body stabilisation), two bodies
    are always stable: flipping the sign of the second body's DOFs turns M + 2E - A into
    M + A, positive definite, which is the condition (the eigenvalues of (M + E)^-1 (E - A)
    lie in (-1, 1) when M + 2E - A and M + A are positive definite).  Three or more
    mutually coupled bodies (a triangle) can be unstable with per-body blocks
    (docs/fsi.md, validation ``added-mass-cluster``).
    """
    mass_matrix, added_mass, estimate = (np.atleast_2d(np.asarray(m, dtype=float))
                                         for m in (mass_matrix, added_mass, estimate))
    if estimate.shape != added_mass.shape:
        estimate = np.zeros_like(added_mass) + estimate
    iteration = np.linalg.solve(mass_matrix + estimate, estimate - added_mass)
    return float(np.max(np.abs(np.linalg.eigvals(iteration))))


def per_body_blocks(matrix, block_size: int) -> np.ndarray:
    """The block diagonal of ``matrix`` (square blocks of ``block_size``): what per-body
    stabilisation keeps of a coupled added-mass matrix."""
    matrix = np.asarray(matrix, dtype=float)
    out = np.zeros_like(matrix)
    for start in range(0, matrix.shape[0], block_size):
        block = slice(start, start + block_size)
        out[block, block] = matrix[block, block]
    return out
