"""Numba kernels: sums of linear wave components at many points.

Component i has amplitude a_i (m), angular frequency w_i (rad/s), wavenumber k_i (1/m),
direction (c_i, s_i) = (cos, sin) of its heading and phase p_i (rad):
eta = sum a_i cos(k_i (x c_i + y s_i) - w_i t + p_i).
The depth factors use the overflow-free forms
cosh(k(z+d))/sinh(kd) = e^{kz} (1 + e^{-2k(z+d)}) / (1 - e^{-2kd}) and the same with
a minus sign for sinh; in deep water (``deep=True``) both are e^{kz}.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit


@njit(cache=True, fastmath=True)
def surface(x, y, t, a, w, k, c, s, p, eta, eta_t, eta_x, eta_y):
    """eta and its derivatives d/dt, d/dx, d/dy at each point (written in place)."""
    n = x.size
    m = a.size
    for j in range(n):
        e = 0.0
        et = 0.0
        ex = 0.0
        ey = 0.0
        for i in range(m):
            phase = k[i] * (x[j] * c[i] + y[j] * s[i]) - w[i] * t[j] + p[i]
            cp = math.cos(phase)
            sp = math.sin(phase)
            e += a[i] * cp
            et += a[i] * w[i] * sp
            ex -= a[i] * k[i] * c[i] * sp
            ey -= a[i] * k[i] * s[i] * sp
        eta[j] = e
        eta_t[j] = et
        eta_x[j] = ex
        eta_y[j] = ey


@njit(cache=True, fastmath=True)
def elevation(x, y, t, a, w, k, c, s, p, eta):
    """eta only (written in place)."""
    for j in range(x.size):
        e = 0.0
        for i in range(a.size):
            e += a[i] * math.cos(k[i] * (x[j] * c[i] + y[j] * s[i]) - w[i] * t[j] + p[i])
        eta[j] = e


@njit(cache=True, fastmath=True)
def kinematics(x, y, z, t, a, w, k, c, s, p, e2d, inv_den, velocity, local, gradient,
               pressure, need_gradient):
    """Velocity, local acceleration, gradient (if ``need_gradient``) and dynamic pressure
    per unit density at points (x, y, z, t), z being the (possibly stretched) level.

    ``e2d[i] = exp(-2 k_i d)`` and ``inv_den[i] = 1 / (1 - e2d[i])``; both 0 and 1 in deep
    water (or where k_i d is so large that e2d underflows)."""
    n = x.size
    m = a.size
    for j in range(n):
        ux = 0.0
        uy = 0.0
        uz = 0.0
        ax = 0.0
        ay = 0.0
        az = 0.0
        pr = 0.0
        gxx = 0.0
        gxy = 0.0
        gxz = 0.0
        gyy = 0.0
        gyz = 0.0
        gzz = 0.0
        for i in range(m):
            ki = k[i]
            phase = ki * (x[j] * c[i] + y[j] * s[i]) - w[i] * t[j] + p[i]
            cp = math.cos(phase)
            sp = math.sin(phase)
            ekz = math.exp(ki * z[j])
            if e2d[i] == 0.0:
                ch = ekz
                sh = ekz
            else:
                e2 = e2d[i] / (ekz * ekz)  # exp(-2 k (z + d))
                ch = (ekz + ekz * e2) * inv_den[i]
                sh = (ekz - ekz * e2) * inv_den[i]
            amp = a[i] * w[i]
            uh = amp * ch * cp
            ux += uh * c[i]
            uy += uh * s[i]
            uz += amp * sh * sp
            ah = amp * w[i] * ch * sp
            ax += ah * c[i]
            ay += ah * s[i]
            az -= amp * w[i] * sh * cp
            pr += a[i] * w[i] * w[i] / ki * ch * cp
            if need_gradient:
                hh = -amp * ki * ch * sp  # d u_h / d(direction)
                hz = amp * ki * sh * cp  # d u_h / dz = d w / d(direction)
                gxx += hh * c[i] * c[i]
                gxy += hh * c[i] * s[i]
                gyy += hh * s[i] * s[i]
                gxz += hz * c[i]
                gyz += hz * s[i]
                gzz += amp * ki * ch * sp
        velocity[j, 0] = ux
        velocity[j, 1] = uy
        velocity[j, 2] = uz
        local[j, 0] = ax
        local[j, 1] = ay
        local[j, 2] = az
        pressure[j] = pr
        if need_gradient:
            # irrotational: the gradient is symmetric
            gradient[j, 0, 0] = gxx
            gradient[j, 0, 1] = gxy
            gradient[j, 0, 2] = gxz
            gradient[j, 1, 0] = gxy
            gradient[j, 1, 1] = gyy
            gradient[j, 1, 2] = gyz
            gradient[j, 2, 0] = gxz
            gradient[j, 2, 1] = gyz
            gradient[j, 2, 2] = gzz


def empty_outputs(n: int):
    return (np.empty((n, 3)), np.empty((n, 3)), np.zeros((n, 3, 3)), np.empty(n))
