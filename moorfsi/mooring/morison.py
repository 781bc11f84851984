"""Morison loads on a cable per unit length (thesis IV.70-75, METHODS.md section 20).

Convention used throughout moorfsi (identical to MoorDyn's, so MoorDyn line types carry
over unchanged), for relative velocity ``u_r = u_f - r_dot`` split on the unit tangent t
into ``u_t = (u_r . t) t`` and ``u_n = u_r - u_t``:

    f_drag = 1/2 rho (C_dn d |u_n| u_n + C_dt pi d |u_t| u_t)
    f_mass = rho (pi d^2 / 4) (C_an du_n + C_at du_t + du_f/dt),   du = du_f/dt - r_ddot
    f_buoy = submerged weight (mass_per_length - rho pi d^2/4) g along -z

The normal drag is on the projected area d, the tangential drag on the wetted surface
pi d.  The thesis (IV.73) writes both with a diameter and states that its code uses
``d_t = d_n / pi``; its Table V.7 lists C_td = 1.15/pi.  We read the thesis's tangential
term as 1/2 rho C_td d |u_t| u_t with C_td = 1.15/pi (the Proteus code's axial term), which
in our convention is C_dt = C_td / pi = 1.15 / pi^2 = 0.1165 (see
``thesis_tangential_drag``).  The Froude-Krylov term is rho A du_f/dt; added mass acts on
the relative acceleration.  The kernel evaluates these at the nodes (tangent = normalised
ANCF slope) and distributes them linearly along each element (Fig. IV.10), integrating
against the Hermite shapes exactly by Gauss quadrature.
"""

from __future__ import annotations

from typing import Callable

import numpy as np

FluidKinematics = Callable[[np.ndarray, float], tuple[np.ndarray, np.ndarray]]


def still_water(points: np.ndarray, t: float) -> tuple[np.ndarray, np.ndarray]:
    """Fluid at rest: zero velocity and acceleration at every point (n, 3)."""
    zero = np.zeros_like(np.asarray(points, dtype=float))
    return zero, zero.copy()


def as_kinematics(wave) -> FluidKinematics:
    """The ``(points (n,3), t) -> (velocity, acceleration)`` callable of a wave.

    Accepts a ``moorfsi.waves`` wave (methods ``velocity(x, y, z, t)``,
    ``acceleration(x, y, z, t, kind="material")`` and ``elevation(x, y, t)``; points above
    the free surface get zero kinematics), an object with ``velocity(points, t)`` and
    ``acceleration(points, t)``, or such a callable itself (returned as is).
    """
    import inspect

    if callable(wave) and not hasattr(wave, "velocity"):
        return wave
    n_args = len(inspect.signature(wave.velocity).parameters)
    if n_args >= 4:  # moorfsi.waves API: velocity(x, y, z, t)
        def kinematics(points, t):
            p = np.asarray(points, float)
            x, y, z = p[:, 0], p[:, 1], p[:, 2]
            u = np.asarray(wave.velocity(x, y, z, t), float).reshape(-1, 3)
            du = np.asarray(wave.acceleration(x, y, z, t), float).reshape(-1, 3)
            if hasattr(wave, "elevation"):
                dry = z > np.asarray(wave.elevation(x, y, t), float)
                u[dry] = 0.0
                du[dry] = 0.0
            return u, du

        return kinematics

    def kinematics(points, t):
        return np.asarray(wave.velocity(points, t), float), np.asarray(wave.acceleration(points, t), float)

    return kinematics


def thesis_tangential_drag(c_td_thesis: float) -> float:
    """Convert the thesis's tangential drag coefficient (applied on the diameter d, e.g.
    Table V.7's 1.15/pi) to moorfsi's (applied on the surface pi d)."""
    return c_td_thesis / np.pi


def morison_force(tangent, relative_velocity, relative_acceleration, fluid_acceleration,
                  diameter, rho, cd_normal, cd_tangential, ca_normal, ca_tangential):
    """Morison force per unit length (N/m) at points (n, 3), same formula as the kernel.

    tangent: (n, 3) (normalised here), relative_velocity u_f - r_dot (m/s),
    relative_acceleration du_f/dt - r_ddot (m/s^2), fluid_acceleration du_f/dt (m/s^2).
    """
    t = np.asarray(tangent, float)
    t = t / np.linalg.norm(t, axis=-1, keepdims=True)
    u = np.asarray(relative_velocity, float)
    du = np.asarray(relative_acceleration, float)
    ut = np.sum(u * t, axis=-1, keepdims=True)
    un = u - ut * t
    dut = np.sum(du * t, axis=-1, keepdims=True)
    area = 0.25 * np.pi * diameter**2
    drag = 0.5 * rho * (cd_normal * diameter * np.linalg.norm(un, axis=-1, keepdims=True) * un
                        + cd_tangential * np.pi * diameter * np.abs(ut) * ut * t)
    inertia = rho * area * (ca_normal * (du - dut * t) + ca_tangential * dut * t
                            + np.asarray(fluid_acceleration, float))
    return drag + inertia
