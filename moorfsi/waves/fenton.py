"""Fenton's stream-function (Fourier) theory of steady regular waves (thesis III.51-53).

Our own solver (Rienecker & Fenton 1981; Fenton 1988, "The numerical solution of steady
water wave problems").  In the frame moving with the crest at celerity c, with z up from
still water (the mean level) and X = x - c t, the stream function is

    psi(X, z) = -Ubar z + sum_{j=1..N} B_j S_j(z) cos(j k X),
    S_j(z) = sinh(j k (d + z)) / cosh(j k d),  C_j(z) = cosh(j k (d + z)) / cosh(j k d)

(both e^{j k z} in deep water), so u = -Ubar + sum j k B_j C_j cos, w = sum j k B_j S_j sin
in that frame.  The unknowns are k, Ubar, Q, R, the surface elevations eta_m at
X_m = m lambda / (2N), m = 0..N, and B_1..B_N.  The equations are

    psi(X_m, eta_m) = -Q                      (the surface is a streamline, N+1)
    (u^2 + w^2)/2 + g eta_m = R               (Bernoulli at the surface, N+1)
    mean(eta) = 0 (trapezoidal rule), eta_0 - eta_N = H
    c - Ubar = u1           (Eulerian mean current u1: "current" criterion), or
    c - Ubar - Q/d = u2     (depth-mean mass transport u2: "stokes" criterion),

with c = omega / k.  Newton's method with the analytic Jacobian, non-dimensional with
the linear wavenumber and g, the height raised in steps with the previous two solutions
extrapolated as the next start.  The earth-frame velocity is then
u = u1 + sum j k B_j C_j(z) cos(j theta), w = sum j k B_j S_j(z) sin(j theta),
theta = k x - omega t + phase (the thesis writes sqrt(g/k) i B_i for our j k B_j).
"""

from __future__ import annotations

import math

import numpy as np

from moorfsi.constants import GRAVITY
from moorfsi.waves.base import Wave
from moorfsi.waves.dispersion import fenton_breaking_height, wavenumber

CRITERIA = ("eulerian", "stokes")


class FentonConvergenceError(RuntimeError):
    """Newton's method did not converge (wave too close to breaking, or N too small)."""


def _depth_factors(jk, level, depth, need_k_derivative=False):
    """S_j, C_j at ``level`` (z from the mean level), arrays (..., N) for jk = j k.

    With ``need_k_derivative`` also d S / d k and d C / d k (for j k = j * k, the
    returned values are the derivatives divided by j)."""
    e = np.exp(jk * level)
    if math.isinf(depth):
        s = c = e
        extra = 0.0
    else:
        e2d = np.exp(-2.0 * jk * depth)  # (N,); 0 where j k d > ~370: deep there
        # e^{-2jk(d+z)} e^{jkz} = e2d / e (no second exponential; 0 where e2d is 0)
        if np.all(e2d > 0.0):
            tail = e2d / e
        else:
            with np.errstate(divide="ignore", invalid="ignore"):
                tail = np.where(e2d > 0.0, e2d / e, 0.0)
        inverse = 1.0 / (1.0 + e2d)
        s = (e - tail) * inverse
        c = (e + tail) * inverse
        extra = 4.0 * depth * e2d / (1.0 + e2d) ** 2  # d / cosh^2(j k d)
    if not need_k_derivative:
        return s, c
    # d S/dk = j [eta C + d cosh(jk eta)/cosh^2(jkd)], d C/dk = j [eta S + d sinh/cosh^2]
    ds = level * c + extra * np.cosh(jk * level)
    dc = level * s + extra * np.sinh(jk * level)
    return s, c, ds, dc


def _residual_and_jacobian(z, n, height, omega, depth, current, criterion):
    """Residuals of the 2N+5 equations and their Jacobian (non-dimensional)."""
    k, ubar, q, r = z[0], z[1], z[2], z[3]
    eta = z[4:n + 5]
    b = z[n + 5:]
    j = np.arange(1, n + 1, dtype=float)
    angle = np.outer(np.arange(n + 1), j) * (math.pi / n)  # (N+1, N): j m pi / N
    cos, sin = np.cos(angle), np.sin(angle)
    s, c, ds, dc = _depth_factors(j * k, eta[:, None], depth, need_k_derivative=True)
    jb = j * b
    u = -ubar + k * (c * cos) @ jb
    w = k * (s * sin) @ jb
    size = 2 * n + 5
    f = np.empty(size)
    jac = np.zeros((size, size))
    rows_k = np.arange(n + 1)
    rows_d = rows_k + n + 1
    eta_cols = rows_k + 4
    b_cols = slice(n + 5, size)
    # kinematic condition
    f[rows_k] = -ubar * eta + (s * cos) @ b + q
    jac[rows_k, 0] = (ds * cos) @ jb
    jac[rows_k, 1] = -eta
    jac[rows_k, 2] = 1.0
    jac[rows_k, eta_cols] = u
    jac[rows_k, b_cols] = s * cos
    # dynamic condition
    f[rows_d] = 0.5 * (u * u + w * w) + eta - r
    du_dk = ((c + k * j * dc) * cos) @ jb
    dw_dk = ((s + k * j * ds) * sin) @ jb
    jac[rows_d, 0] = u * du_dk + w * dw_dk
    jac[rows_d, 1] = -u
    jac[rows_d, 3] = -1.0
    jjkk = (j * k) ** 2 * b
    jac[rows_d, eta_cols] = u * ((s * cos) @ jjkk) + w * ((c * sin) @ jjkk) + 1.0
    jac[rows_d, b_cols] = (u[:, None] * c * cos + w[:, None] * s * sin) * (j * k)
    # mean level, height, current criterion
    weights = np.full(n + 1, 1.0 / n)
    weights[[0, -1]] = 0.5 / n
    f[2 * n + 2] = weights @ eta
    jac[2 * n + 2, eta_cols] = weights
    f[2 * n + 3] = eta[0] - eta[-1] - height
    jac[2 * n + 3, 4] = 1.0
    jac[2 * n + 3, n + 4] = -1.0
    f[2 * n + 4] = omega / k - ubar - current
    jac[2 * n + 4, 0] = -omega / k**2
    jac[2 * n + 4, 1] = -1.0
    if criterion == "stokes" and not math.isinf(depth):
        f[2 * n + 4] -= q / depth
        jac[2 * n + 4, 2] = -1.0 / depth
    return f, jac


def _linear_start(n, height, omega, depth, current):
    """The linear wave (Doppler-shifted by ``current``) as a Newton start."""
    k = 1.0
    for _ in range(100):  # omega = k U + sqrt(k tanh(kd))
        t = 1.0 if math.isinf(depth) else math.tanh(k * depth)
        sigma = math.sqrt(k * t)
        dt = 0.0 if math.isinf(depth) else depth * (1 - t * t)
        g = k * current + sigma - omega
        dg = current + (t + k * dt) / (2 * sigma)
        if dg <= 0:
            raise FentonConvergenceError("the current blocks the wave: no linear solution "
                                         f"for current {current:.4g} (non-dimensional)")
        step = g / dg
        k = max(k - step, 0.1 * k)
        if abs(step) < 1e-14:
            break
    ubar = omega / k - current
    tanh_kd = 1.0 if math.isinf(depth) else math.tanh(k * depth)
    eta = 0.5 * height * np.cos(np.arange(n + 1) * math.pi / n)
    b = np.zeros(n)
    b[0] = ubar * 0.5 * height / tanh_kd
    return np.concatenate([[k, ubar, 0.0, 0.5 * ubar**2], eta, b])


def solve_fenton(height, omega, depth, n, current=0.0, criterion="eulerian",
                 height_steps=None, tolerance=1e-12, residual_tolerance=1e-13,
                 stall_tolerance=1e-9, max_iterations=60):
    """Solve the non-dimensional problem (g = 1).  Returns (z, iterations per step).

    Converged when the largest residual is below ``residual_tolerance`` or the largest
    Newton correction below ``tolerance`` (both non-dimensional, equations of order 1;
    the Jacobian's condition number reaches 1e13 at N = 30 in deep water, so the
    corrections stall at ~1e-11 while the residuals are at rounding level).  A residual
    below ``stall_tolerance`` that has not halved in three iterations is accepted as the
    rounding floor (large N in deep water)."""
    start = _linear_start(n, height / max(height_steps or 1, 1), omega, depth, current)
    steps = max(int(height_steps or 1), 1)
    with np.errstate(all="ignore"):
        return _solve_steps(start, n, height, omega, depth, current, criterion, steps,
                            tolerance, residual_tolerance, stall_tolerance, max_iterations)


def _solve_steps(start, n, height, omega, depth, current, criterion, steps, tolerance,
                 residual_tolerance, stall_tolerance, max_iterations):
    history = []
    iterations = []
    for step in range(1, steps + 1):
        target = height * step / steps
        if len(history) >= 2:
            z = 2.0 * history[-1] - history[-2]
        elif history:
            z = history[-1].copy()
            z[4:n + 5] *= step / (step - 1)
            z[n + 5:] *= step / (step - 1)
        else:
            z = start.copy()
        best = math.inf
        stalled = 0
        for iteration in range(1, max_iterations + 1):
            f, jac = _residual_and_jacobian(z, n, target, omega, depth, current, criterion)
            residual = np.max(np.abs(f))
            if residual < residual_tolerance:
                break
            # rounding floor: for large N in deep water the e^{j k eta} terms limit the
            # attainable residual; accept a small residual that has stopped decreasing
            stalled = stalled + 1 if residual > 0.5 * best else 0
            best = min(best, residual)
            if best < stall_tolerance and stalled >= 3:
                break
            try:
                delta = np.linalg.solve(jac, -f)
            except np.linalg.LinAlgError:
                raise FentonConvergenceError("singular Jacobian in Fenton's Newton "
                                             "iterations") from None
            z = z + delta
            if not np.all(np.isfinite(z)) or z[0] <= 0:
                raise FentonConvergenceError(
                    f"Fenton's Newton iterations diverged at height step {step}/{steps}; "
                    "the wave is probably too close to breaking (try more height_steps "
                    "or a larger n_fourier)")
            if np.max(np.abs(delta)) < tolerance:
                break
        else:
            raise FentonConvergenceError(
                f"Fenton's Newton iterations did not converge in {max_iterations} "
                f"iterations at height step {step}/{steps} (residual {residual:.3g}); "
                "try more height_steps or another n_fourier")
        history.append(z)
        iterations.append(iteration)
    return history[-1], iterations


class Fenton(Wave):
    """A steady nonlinear regular wave by Fenton's stream-function method.

    ``height`` H (m), ``period`` T (s, in the earth frame), ``depth`` d (m or
    ``math.inf``), ``n_fourier`` N (number of Fourier terms, default 20; up to ~60).
    ``current`` (m/s) with ``criterion``: ``"eulerian"`` (default: the time-mean
    velocity at a fixed point is ``current``) or ``"stokes"`` (the depth-mean mass
    transport velocity is ``current``; a return current appears).  ``height_steps``:
    number of steps to raise H (default ceil(12 H / H_break)).  ``heading`` (rad from +x)
    and ``phase`` (rad): theta = k (x cos b + y sin b) - omega t + phase, so ``phase``
    shifts the whole profile (III.51 writes i(k x - omega t) + phi, which for i > 1 would
    change the wave's shape; we read phi as a shift).  The crest is at theta = 0.

    Attributes: ``wavelength``, ``wavenumber`` k, ``celerity`` c, ``A`` (elevation
    Fourier coefficients A_0..A_N, m: eta = sum A_j cos(j theta), III.51), ``B``
    (stream-function coefficients B_1..B_N, m^2/s, such that the thesis's
    sqrt(g/k) i B_i = j k B_j), ``B_dimensionless`` (the thesis's B_i), ``eulerian_current``
    u1 and ``mass_transport_velocity`` u2 (m/s), ``mean_flow_wave_frame`` Ubar (m/s),
    ``Q`` (m^2/s) and ``R`` (m^2/s^2) (both relative to the mean level), and
    ``surface_elevations`` eta_m (m) at X_m = m lambda/(2N).
    """

    def __init__(self, height: float, period: float, depth: float, n_fourier: int = 20,
                 *, current: float = 0.0, criterion: str = "eulerian",
                 heading: float = 0.0, phase: float = 0.0, gravity: float = GRAVITY,
                 height_steps: int | None = None):
        if not (height > 0 and math.isfinite(height)):
            raise ValueError(f"height must be positive (m), got {height!r}")
        if not (period > 0 and math.isfinite(period)):
            raise ValueError(f"period must be positive (s), got {period!r}")
        if not depth > 0:
            raise ValueError(f"depth must be positive (m) or math.inf, got {depth!r}")
        if int(n_fourier) != n_fourier or not 2 <= n_fourier <= 200:
            raise ValueError(f"n_fourier must be an integer from 2 to 200, got {n_fourier!r}")
        if criterion not in CRITERIA:
            raise ValueError(f"criterion must be one of {CRITERIA}, got {criterion!r}")
        self.height = float(height)
        self.period = float(period)
        self.depth = float(depth)
        self.gravity = float(gravity)
        self.heading = float(heading)
        self.phase = float(phase)
        self.n_fourier = n = int(n_fourier)
        self.criterion = criterion
        self.omega = 2 * math.pi / self.period
        #: the highest-wave height (m) of :func:`~moorfsi.waves.fenton_breaking_height`
        self.breaking_height = fenton_breaking_height(self.period, self.depth, self.gravity)
        if height_steps is None:
            height_steps = max(1, math.ceil(12 * self.height / self.breaking_height))
        self.height_steps = int(height_steps)

        # non-dimensional with the linear wavenumber k0 and g
        k0 = float(wavenumber(self.omega, self.depth, self.gravity))
        g = self.gravity
        length_scale, velocity_scale = 1.0 / k0, math.sqrt(g / k0)
        z, self.iterations = solve_fenton(
            self.height / length_scale, self.omega * length_scale / velocity_scale,
            self.depth / length_scale, n, current / velocity_scale, criterion,
            self.height_steps)

        self.wavenumber = k = z[0] / length_scale
        self.k = k
        self.wavelength = 2 * math.pi / k
        self.celerity = self.omega / k
        self.mean_flow_wave_frame = z[1] * velocity_scale
        self.Q = z[2] * velocity_scale * length_scale
        self.R = z[3] * velocity_scale**2
        self.surface_elevations = z[4:n + 5] * length_scale
        self.B = z[n + 5:] * velocity_scale * length_scale
        self.B_dimensionless = self.B * k / math.sqrt(g / k)
        self.eulerian_current = self.celerity - self.mean_flow_wave_frame
        if math.isinf(self.depth):
            self.mass_transport_velocity = self.eulerian_current
        else:
            self.mass_transport_velocity = self.eulerian_current - self.Q / self.depth
        # cosine series of the surface through the collocation points (exact there)
        m = np.arange(n + 1)
        w = np.ones(n + 1)
        w[[0, -1]] = 0.5
        self.A = (2.0 * w / n) * (np.cos(np.outer(m, m) * math.pi / n) @ (w * self.surface_elevations))
        self.crest_elevation = float(self.surface_elevations[0])
        self.trough_elevation = float(self.surface_elevations[-1])
        self._j = np.arange(1, n + 1, dtype=float)

    # -- evaluation ---------------------------------------------------------------------
    def _theta(self, x, y, t):
        return (self.k * (x * math.cos(self.heading) + y * math.sin(self.heading))
                - self.omega * t + self.phase)

    def _elevation(self, x, y, t):
        theta = self._theta(x, y, t)
        j = np.arange(self.n_fourier + 1)
        return np.cos(theta[:, None] * j) @ self.A

    def _velocity(self, x, y, z, t):
        theta = self._theta(x, y, t)[:, None] * self._j
        jk = self._j * self.k
        s, c = _depth_factors(jk, z[:, None], self.depth)
        jkb = jk * self.B
        u_h = self.eulerian_current + (c * np.cos(theta)) @ jkb
        w = (s * np.sin(theta)) @ jkb
        return np.stack([u_h * math.cos(self.heading), u_h * math.sin(self.heading), w],
                        axis=-1)

    def _kinematics(self, x, y, z, t, need_gradient):
        theta = self._theta(x, y, t)[:, None] * self._j
        jk = self._j * self.k
        s, c = _depth_factors(jk, z[:, None], self.depth)
        cos, sin = np.cos(theta), np.sin(theta)
        jkb = jk * self.B
        u_h = self.eulerian_current + (c * cos) @ jkb
        w = (s * sin) @ jkb
        jw = self._j * self.omega
        du_dt = (c * sin) @ (jkb * jw)
        dw_dt = -(s * cos) @ (jkb * jw)
        ch, sh = math.cos(self.heading), math.sin(self.heading)
        velocity = np.stack([u_h * ch, u_h * sh, w], axis=-1)
        local = np.stack([du_dt * ch, du_dt * sh, dw_dt], axis=-1)
        pressure = self.R - 0.5 * ((u_h - self.celerity) ** 2 + w**2)
        gradient = None
        if need_gradient:
            jjkb = jk * jkb
            du_ds = -(c * sin) @ jjkb
            du_dz = (s * cos) @ jjkb
            dw_dz = (c * sin) @ jjkb
            gradient = np.empty((x.size, 3, 3))
            gradient[:, 0, 0] = du_ds * ch * ch
            gradient[:, 0, 1] = gradient[:, 1, 0] = du_ds * ch * sh
            gradient[:, 1, 1] = du_ds * sh * sh
            gradient[:, 0, 2] = gradient[:, 2, 0] = du_dz * ch
            gradient[:, 1, 2] = gradient[:, 2, 1] = du_dz * sh
            gradient[:, 2, 2] = dw_dz
        return velocity, local, gradient, pressure

    def _describe(self) -> str:
        return (f"height={self.height}, period={self.period}, depth={self.depth}, "
                f"n_fourier={self.n_fourier}")
