"""Cummins' time-domain body equation from frequency-domain coefficients.

    (M + A_inf) xdd + int_0^t K(t - tau) xd(tau) dtau + C x = F_exc(t) + F_other

with the retardation (memory) function of the radiation damping

    K(t) = 2/pi int_0^inf B(omega) cos(omega t) d omega

(:func:`retardation_function`: B interpolated linearly between the solved frequencies and
integrated exactly per interval, so K is exact for the piecewise-linear B; B is taken
to fall linearly to zero over ``tail`` rad/s beyond the last frequency), and the
infinite-frequency added mass from Ogilvie's relation
``A_inf = A(omega) + 1/omega int_0^inf K(t) sin(omega t) dt`` averaged over the band when
the solver did not give it (:func:`infinite_frequency_added_mass`).

:class:`PotentialFlowLoads` is the force callback of a ``moorfsi.bodies.RigidBody`` (global
axes, moment about the CoG) that adds the radiation memory (a mid-point convolution over
the velocity history recorded after every step, truncated at ``memory``), the linear
excitation of a ``moorfsi.waves`` wave (:class:`LinearExcitation`) and, optionally,
quadratic drag (``moorfsi.hydro.drag``); A_inf goes into the body's mass matrix
(``RigidBody.added_mass``, global frame: linear theory about the rest pose) and the
hydrostatic restoring is the ``LinearHydrostatics`` callback the body already carries.
The convolution is explicit (it uses velocities up to the start of the step), like the
body's other callbacks in the multibody step; :meth:`snapshot`/:meth:`restore` carry its
history, so checkpoints and resume work as for every integrator.
"""

from __future__ import annotations

import math

import numpy as np


def _cos_integral(omega0, omega1, b0, b1, t):
    """Exact int_{w0}^{w1} (linear from b0 to b1) cos(w t) dw for an array of t."""
    t = np.asarray(t, float)
    dw = omega1 - omega0
    slope = (b1 - b0) / dw
    out = np.empty(np.broadcast(t, b0).shape)
    small = np.abs(t) * dw < 1e-4
    ts = np.where(small, 1.0, t)
    s1, s0 = np.sin(omega1 * ts), np.sin(omega0 * ts)
    c1, c0 = np.cos(omega1 * ts), np.cos(omega0 * ts)
    exact = (b1 * s1 - b0 * s0) / ts + slope * (c1 - c0) / ts ** 2
    mid = 0.5 * (omega0 + omega1)
    approx = 0.5 * (b0 + b1) * dw * np.cos(mid * t)
    return np.where(small, approx, exact)


def retardation_function(omegas, damping, times, tail: float | None = None) -> np.ndarray:
    """K(t) (len(times), d, d) from B(omega) (n, d, d) at ``omegas`` (rad/s): B linear
    between the frequencies, from B(omega_0) linearly down to B(0) = 0 (radiation
    vanishes at zero frequency; the lowest frequency should be low enough that this
    interval carries little damping) and falling linearly to zero over ``tail`` rad/s (default
    the last frequency step times 3) above the last one."""
    omegas = np.asarray(omegas, float)
    B = np.asarray(damping, float)
    d = B.shape[-1]
    B = B.reshape(len(omegas), d * d)
    tail = 3 * (omegas[-1] - omegas[-2]) if tail is None else float(tail)
    w = np.concatenate([[0.0], omegas, [omegas[-1] + tail]])
    b = np.concatenate([np.zeros((1, d * d)), B, np.zeros((1, d * d))])   # B(0) = 0
    t = np.asarray(times, float)[:, None]
    K = np.zeros((t.shape[0], d * d))
    for i in range(len(w) - 1):
        K += _cos_integral(w[i], w[i + 1], b[i][None, :], b[i + 1][None, :], t)
    return (2.0 / math.pi) * K.reshape(-1, d, d)


def infinite_frequency_added_mass(coefficients, memory: float, dt: float) -> np.ndarray:
    """A_inf by Ogilvie's relation, averaged over the upper half of the band (the
    coefficients' own A_inf when the solver gave one).  It needs a band that reaches the
    frequencies where B has vanished: on a cylinder solved to 5 rad/s it gives heave to
    0.04 % but surge 4 % and pitch 9 % high, where B is still large at 5 rad/s."""
    if coefficients.added_mass_infinite is not None:
        return np.asarray(coefficients.added_mass_infinite, float)
    t = np.arange(0.0, memory + dt / 2, dt)
    K = retardation_function(coefficients.omegas, coefficients.damping, t)
    weights = np.full(len(t), dt)
    weights[[0, -1]] *= 0.5
    estimates = []
    for omega, A in zip(coefficients.omegas, coefficients.added_mass):
        sine = np.einsum("t,tij->ij", weights * np.sin(omega * t), K)
        estimates.append(A + sine / omega)
    half = len(estimates) // 2
    return np.mean(estimates[half:], axis=0)


class RadiationMemory:
    """The radiation force ``-int_0^t K(t - tau) u(tau) dtau`` on a uniform grid of step
    ``dt`` (s), ``u`` the body velocities (6 per body, global axes, angular velocity in rad/s),
    truncated at ``len(kernel) dt``.  :meth:`record` appends the velocity after each step.

    :meth:`force` is the force at the middle of the coming step, ``t_n + dt/2``, by the
    mid-point rule over intervals centred on the recorded velocities (``kernel`` sampled at
    ``(m + 1/2) dt``): with the body's explicit (symplectic Euler) step this is second
    order in ``dt``, where a trapezoidal rule at ``t_n`` loses ~0.2 omega dt of the damping
    (measured: 1.3 % of the decrement at 200 steps per period, 0.05 % with this rule)."""

    def __init__(self, kernel, dt: float):
        self.dt = float(dt)
        kernel = np.asarray(kernel, float)[::-1]                          # oldest first
        d = kernel.shape[-1]
        # (d, n*d): the convolution is one matrix-vector product
        self.kernel = np.ascontiguousarray(kernel.transpose(1, 0, 2).reshape(d, -1))
        self.history = np.zeros((len(kernel), d))             # u(t - (n-1) dt) .. u(t)
        self.count = 0

    def record(self, velocity) -> None:
        self.history[:-1] = self.history[1:]
        self.history[-1] = velocity
        self.count += 1

    def force(self) -> np.ndarray:
        if self.count == 0:
            return np.zeros(self.history.shape[1])
        n = len(self.history)
        weights = np.full(n, self.dt)
        if self.count <= n:
            weights[:n - self.count] = 0.0                   # before t = 0: no motion
            weights[n - self.count] *= 0.5                   # u(0): half an interval
        return -(self.kernel @ (weights[:, None] * self.history).reshape(-1))

    def snapshot(self) -> dict:
        return {"history": self.history.copy(), "count": self.count}

    def restore(self, state) -> None:
        self.history = np.array(state["history"], float)
        self.count = int(state["count"])


def wave_components(wave, gravity: float, depth: float, origin=(0.0, 0.0), max_harmonics: int = 8):
    """(omegas (rad/s), complex amplitudes (m), headings (rad), ramp, kind): a
    ``moorfsi.waves`` wave as linear components ``Re(c e^{i(k x - omega t)})`` referred to
    x = y = 0 (see :class:`LinearExcitation`); ``ramp`` is ``(ramp_time, start_time)`` or
    None."""
    ramp = None
    if hasattr(wave, "ramp_time") and hasattr(wave, "wave"):
        ramp = (wave.ramp_time, wave.start_time)
        wave = wave.wave
    if hasattr(wave, "amplitudes") and hasattr(wave, "omegas"):
        omegas = np.asarray(wave.omegas, float)
        amplitude = wave.amplitudes * np.exp(1j * wave.phases)
        headings = np.asarray(wave.headings, float)
        kind = "linear components"
    elif hasattr(wave, "period"):
        T = float(wave.period)
        n = 256
        t = np.arange(n) * T / n
        eta = wave.elevation(np.full(n, origin[0]), np.full(n, origin[1]), t)
        spectrum = np.fft.fft(eta) / n
        # eta = Re(sum_m c_m e^{-i m omega t}) with c_m = 2 conj(spectrum[m])
        m = np.arange(1, max_harmonics + 1)
        amplitude = 2 * np.conj(spectrum[m])
        omegas = 2 * math.pi * m / T
        headings = np.full(m.size, float(getattr(wave, "heading", 0.0)))
        # the harmonics are referred to ``origin``; the coefficients to x = y = 0
        k = omegas ** 2 / gravity if not math.isfinite(depth) else None
        if k is not None and (origin[0] or origin[1]):
            amplitude = amplitude * np.exp(-1j * k * (origin[0] * np.cos(headings)
                                                      + origin[1] * np.sin(headings)))
        kind = f"{max_harmonics} Fourier harmonics of a periodic wave"
    else:
        raise TypeError(f"no linear excitation for wave {wave!r}")
    return omegas, amplitude, headings, ramp, kind


class LinearExcitation:
    """The first-order wave force ``F(t) = sum_j Re(c_j X(omega_j) e^{-i omega_j t})`` of a
    ``moorfsi.waves`` wave (global axes, moment about the coefficients' reference).

    - a linear sum (Airy, irregular, focused, time series): each component
      ``a cos(k x - omega t + phi)`` is ``c = a e^{i phi}`` at its frequency and heading;
    - any other periodic wave (Fenton's stream function): the Fourier harmonics of its
      elevation at ``origin`` over one period, each taken as a free linear wave of its
      frequency (a linear model of a nonlinear wave: the bound harmonics get the transfer
      function of free waves);
    - a ``Ramp`` multiplies the force by its ramp factor.
    """

    def __init__(self, coefficients, wave, origin=(0.0, 0.0), max_harmonics: int = 8):
        omegas, amplitude, headings, self.ramp, self.kind = wave_components(
            wave, coefficients.gravity, coefficients.depth, origin, max_harmonics)
        self.omegas = omegas
        X = np.zeros((omegas.size, coefficients.n_dofs), complex)
        for heading in np.unique(headings):
            mask = headings == heading
            X[mask] = coefficients.excitation_at(omegas[mask], heading)
        self.coefficients_times_amplitude = X * amplitude[:, None]
        self.outside_band = float(np.sum(np.abs(amplitude)[omegas > coefficients.omegas[-1]] ** 2))
        self.inside_band = float(np.sum(np.abs(amplitude) ** 2))

    def __call__(self, t: float) -> np.ndarray:
        phase = np.exp(-1j * self.omegas * t)
        force = np.real(phase @ self.coefficients_times_amplitude)
        if self.ramp is not None:
            ramp_time, start = self.ramp
            s = min(max((t - start) / ramp_time, 0.0), 1.0)
            force = force * 0.5 * (1 - math.cos(math.pi * s))
        return force


#: the parts of :class:`PotentialFlowLoads`, the columns of ``potential_loads.csv``
LOAD_PARTS = ("excitation", "radiation", "drag", "drift")


class PotentialFlowLoads:
    """Force callback ``(body, t) -> 6-vector`` of the Cummins equation: radiation memory,
    linear excitation (``excitation``: a callable of t, or None), quadratic drag
    (``drag``: ``(body, t) -> 6-vector`` or None) and the mean wave drift (``drift``, the
    same, e.g. ``moorfsi.hydro.drift.MeanDriftLoad``).  Call :meth:`record` with the body
    after every step (``moorfsi.runs`` does)."""

    def __init__(self, coefficients, dt: float, memory: float = 20.0, excitation=None,
                 drag=None, drift=None):
        self.coefficients = coefficients
        self.dt = float(dt)
        n = max(2, int(round(memory / dt)) + 1)
        #: K(t) on the grid (for analysis) and at the half steps the convolution uses
        self.kernel_times = np.arange(n) * self.dt
        self.kernel = retardation_function(coefficients.omegas, coefficients.damping,
                                           self.kernel_times)
        half = retardation_function(coefficients.omegas, coefficients.damping,
                                    self.kernel_times + 0.5 * self.dt)
        self.memory = RadiationMemory(half, self.dt)
        self.added_mass_infinite = infinite_frequency_added_mass(coefficients, memory, dt)
        self.excitation = excitation
        self.drag = drag
        self.drift = drift
        self.last = {part: np.zeros(6) for part in LOAD_PARTS}

    @staticmethod
    def velocity(body) -> np.ndarray:
        return np.concatenate([body.velocity, body.angular_velocity])

    def record(self, body) -> None:
        self.memory.record(self.velocity(body))

    def __call__(self, body, t):
        if self.memory.count == 0:
            self.record(body)           # the initial velocity, at t = 0
        radiation = self.memory.force()
        excitation = np.zeros(6) if self.excitation is None else self.excitation(t)
        drag = np.zeros(6) if self.drag is None else self.drag(body, t)
        drift = np.zeros(6) if self.drift is None else self.drift(body, t)
        self.last = {"radiation": radiation, "excitation": excitation, "drag": drag,
                     "drift": drift}
        return radiation + excitation + drag + drift

    def snapshot(self) -> dict:
        return {"memory": self.memory.snapshot()}

    def restore(self, state) -> None:
        self.memory.restore(state["memory"])


class SharedPotentialFlowLoads:
    """The Cummins loads of several bodies solved together (``coefficients`` with six DOFs
    per body, ``coefficients.body_names``): one radiation memory over all their velocities,
    so each body's motion radiates onto the others, and one excitation, each body's part
    with the others' diffraction in it.  :meth:`bind` gives it the bodies (``{name:
    RigidBody}``); :meth:`force_on` is a body's force callback (its slice of the shared
    loads plus its own quadratic drag, ``drags[name]``); :meth:`record` after every step
    records all velocities.  ``added_mass_infinite`` is 6N x 6N: its diagonal blocks are
    the bodies' own added mass, the others ``MultibodySystem.set_mutual_added_mass``."""

    def __init__(self, coefficients, dt: float, memory: float = 20.0, excitation=None,
                 drags=None):
        self.shared = PotentialFlowLoads(coefficients, dt, memory=memory, excitation=excitation)
        self.coefficients = coefficients
        self.body_names = list(coefficients.body_names)
        self.drags = dict(drags or {})
        unknown = sorted(set(self.drags) - set(self.body_names))
        if unknown:
            raise ValueError(f"drag on {unknown}: not among the bodies {self.body_names}")
        self.added_mass_infinite = self.shared.added_mass_infinite
        self.bodies = []
        self.last = {name: {part: np.zeros(6) for part in LOAD_PARTS} for name in self.body_names}

    def bind(self, bodies) -> None:
        self.bodies = [bodies[name] for name in self.body_names]

    def record(self, *_) -> None:
        if not self.bodies:
            raise RuntimeError("SharedPotentialFlowLoads.bind(bodies) first")
        self.shared.memory.record(np.concatenate([PotentialFlowLoads.velocity(b) for b in self.bodies]))

    def force_on(self, name: str):
        k = self.body_names.index(name)
        rows = slice(6 * k, 6 * k + 6)
        drag_of = self.drags.get(name)

        def force(body, t):
            if self.shared.memory.count == 0:
                self.record()           # the initial velocities, at t = 0
            radiation = self.shared.memory.force()[rows]
            excitation = (np.zeros(6) if self.shared.excitation is None
                          else self.shared.excitation(t)[rows])
            drag = np.zeros(6) if drag_of is None else drag_of(body, t)
            self.last[name] = {"radiation": radiation, "excitation": excitation, "drag": drag,
                               "drift": np.zeros(6)}
            return radiation + excitation + drag

        return force

    def snapshot(self) -> dict:
        return self.shared.snapshot()

    def restore(self, state) -> None:
        self.shared.restore(state)
