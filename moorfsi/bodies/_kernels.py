"""numba kernels for moorfsi.bodies (1-DOF studies of the added-mass stabilisation)."""

from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True)
def one_dof_lagged_heave(mass, added_mass, estimate, stiffness, dt, n_steps, offset):
    """Heave history of the thesis V.3.3 1-DOF body (Eq. V.10), semi-implicit Euler.

    (m + A) a(n+1) = -k x(n) - m_a a(n) + A a(n);  v(n+1) = v(n) + dt a(n+1);
    x(n+1) = x(n) + dt v(n+1), from rest at x(0) = offset with a(0) = 0.
    ``estimate`` is A = C_am m_a (kg); ``-m_a a(n)`` is the lagged hydrodynamic reaction.
    Returns x(0..n_steps) (m).  This is the update MultibodySystem performs for one heave
    body with an explicit restoring force (checked in tests/test_bodies_stabilisation.py).
    """
    x = np.empty(n_steps + 1)
    x[0] = offset
    position, velocity, acceleration = offset, 0.0, 0.0
    inverse_mass = 1.0 / (mass + estimate)
    for n in range(n_steps):
        acceleration = (-stiffness * position - added_mass * acceleration
                        + estimate * acceleration) * inverse_mass
        velocity += dt * acceleration
        position += dt * velocity
        x[n + 1] = position
    return x
