"""Static equilibrium and implicit time integration of ANCF cables.

Time integration: the generalised-alpha method in the form of Arnold & Bruls (2007), in
which the equations of motion hold exactly at t_{n+1} and a pseudo-acceleration ``a``
carries the numerical dissipation (rho_inf = 1: no dissipation; second order for any
rho_inf):

    (1 - alpha_m) a_{n+1} + alpha_m a_n = (1 - alpha_f) acc_{n+1} + alpha_f acc_n
    q_{n+1} = q_n + h v_n + h^2 (1/2 - beta) a_n + h^2 beta a_{n+1}
    v_{n+1} = v_n + h (1 - gamma) a_n + h gamma a_{n+1}
    R(q_{n+1}, v_{n+1}, acc_{n+1}, t_{n+1}) = 0       (Newton on acc_{n+1})

with the band Jacobian  dR/dacc = M + gamma' D + beta' K,  beta' = h^2 beta (1-alpha_f)/(1-alpha_m),
gamma' = h gamma (1-alpha_f)/(1-alpha_m).  Nodes with prescribed motion are eliminated
(their rows replaced by identities); their reaction is the residual of their rows.

The step is chosen for accuracy; a step whose Newton iteration fails is retried with half
the step (down to ``min_step``), and a run that still fails, or meets a NaN, raises
``CableDivergenceError`` carrying the last good state.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from scipy.linalg import solve_banded  # noqa: F401  (re-exported for users)
from scipy.linalg.lapack import dgbsv as _dgbsv

from moorfsi.errors import DivergenceError
from moorfsi.mooring import _cable_kernels as kern
from moorfsi.mooring.cable import Cable


class CableDivergenceError(DivergenceError):
    """Raised when a cable solve diverges; ``state`` is the last good state (a dict with
    ``t``, ``q``, ``v``, ``acc``; from ``CableSimulation`` the whole ``snapshot()``)."""


def _eliminate(ab, rhs, dofs):
    """Replace rows and columns ``dofs`` of a band matrix by the identity, rhs by 0."""
    kern.eliminate(ab, rhs, np.asarray(dofs, dtype=np.int64))


def _slopes_flipped(q_old, q_new) -> bool:
    """True if any nodal slope turned by more than 90 degrees in one step."""
    return bool(kern.slopes_flipped(np.ascontiguousarray(q_old, float), np.ascontiguousarray(q_new, float)))


def band_solve(ab, rhs):
    """Solve the band system (LAPACK gbsv, partial pivoting) with little overhead."""
    band = kern.BAND
    work = np.zeros((3 * band + 1, ab.shape[1]), order="F")
    work[band:] = ab
    _, _, x, info = _dgbsv(band, band, work, rhs, overwrite_ab=True, overwrite_b=False)
    if info != 0:
        raise np.linalg.LinAlgError(f"singular band matrix (LAPACK dgbsv info = {info})")
    return x


def force_scale(cable: Cable) -> float:
    """A force (N) used to scale the Newton tolerances: the line's total weight."""
    weight = float(np.sum(np.abs(cable.weight) * cable.length)) + float(np.abs(cable.point_force).sum())
    return max(weight, 1e-6 * float(np.max(cable.EA)))


def apply_constraints(cable: Cable, q, v, acc, t):
    for node, motion in cable.constraints.items():
        sl = slice(6 * node, 6 * node + 3)
        q[sl] = motion.position(t)
        if v is not None:
            v[sl] = motion.velocity(t)
        if acc is not None:
            acc[sl] = motion.acceleration(t)


def solve_static(cable: Cable, q0, t: float = 0.0, tol: float = 1e-8, max_iterations: int = 100,
                 raise_on_failure: bool = True):
    """Static equilibrium (Newton with backtracking line search) from the guess ``q0``.

    Returns (q, info) with info = {"iterations", "residual_N", "converged"}.  The guess must
    be in tension (e.g. the catenary, or a straight line between the ends); for a
    compressed start use ``relax`` first.  tol is relative to ``force_scale``.
    """
    q = np.array(q0, dtype=float)
    zero = np.zeros_like(q)
    apply_constraints(cable, q, None, None, t)
    fixed = cable.constrained_dofs()
    scale = force_scale(cable)
    free = cable.free_dofs()

    def residual_norm(x):
        r, _ = cable.assemble(x, zero, zero, t, jacobian=False)
        return float(np.linalg.norm(r[free])), r

    norm, _ = residual_norm(q)
    for it in range(max_iterations):
        r, ab = cable.assemble(q, zero, zero, t, c_mass=0.0, c_damp=0.0, c_stiff=1.0)
        norm = float(np.linalg.norm(r[free]))
        if float(np.max(np.abs(r[free]))) < tol * scale:
            return q, {"iterations": it, "residual_N": norm, "converged": True}
        rhs = -r
        _eliminate(ab, rhs, fixed)
        try:
            dq = band_solve(ab, rhs)
        except (np.linalg.LinAlgError, ValueError):
            break
        if not np.all(np.isfinite(dq)):
            break
        step = 1.0
        for _ in range(30):
            trial = q + step * dq
            trial_norm, _ = residual_norm(trial)
            if np.isfinite(trial_norm) and trial_norm < norm * (1 - 1e-4 * step) + 1e-300:
                break
            step *= 0.5
        q = trial
    if raise_on_failure:
        raise CableDivergenceError(
            f"solve_static: Newton did not converge after {max_iterations} iterations "
            f"(max residual {norm:.3e} N, tolerance {tol * scale:.3e} N); start from a state in "
            f"tension or call relax() first", state={"t": t, "q": q, "v": zero, "acc": zero},
            time=t)
    return q, {"iterations": max_iterations, "residual_N": norm, "converged": False}


@dataclass
class GeneralizedAlpha:
    """Generalised-alpha parameters from the spectral radius at infinite frequency."""

    rho_inf: float = 0.8

    def __post_init__(self):
        if not 0.0 <= self.rho_inf <= 1.0:
            raise ValueError(f"rho_inf must be in [0, 1], got {self.rho_inf}")
        r = self.rho_inf
        self.alpha_m = (2 * r - 1) / (r + 1)
        self.alpha_f = r / (r + 1)
        self.gamma = 0.5 + self.alpha_f - self.alpha_m
        self.beta = 0.25 * (self.gamma + 0.5) ** 2


@dataclass
class CableState:
    t: float
    q: np.ndarray
    v: np.ndarray
    acc: np.ndarray  # true accelerations
    a: np.ndarray  # generalised-alpha pseudo-accelerations


@dataclass
class TimeHistory:
    """Recorded outputs: times (s), end forces (N, the force the cable applies on the
    support; 3 components), energies (J), node positions (m) at the output times."""

    time: list = field(default_factory=list)
    fairlead_force: list = field(default_factory=list)
    anchor_force: list = field(default_factory=list)
    energy: list = field(default_factory=list)
    external_work: list = field(default_factory=list)
    positions: list = field(default_factory=list)
    tension: list = field(default_factory=list)
    newton_iterations: list = field(default_factory=list)

    def arrays(self) -> dict:
        return {k: np.asarray(v) for k, v in self.__dict__.items()}

    @property
    def fairlead_tension(self) -> np.ndarray:
        return np.linalg.norm(np.asarray(self.fairlead_force), axis=1)

    @property
    def anchor_tension(self) -> np.ndarray:
        return np.linalg.norm(np.asarray(self.anchor_force), axis=1)


class CableSimulation:
    """Implicit dynamics of one cable.

    Parameters: cable; q0 (initial unknowns; velocities zero unless v0); step (s);
    rho_inf; tol (Newton residual tolerance relative to the line weight); max_iterations;
    min_step (s); output_every (steps between recorded samples); record_positions;
    failure_path: where the last good state is written (``.npz``) if the run diverges;
    keep_history: append the recorded samples to ``history`` (False for long runs whose
    outputs stream to disk through :meth:`steps`: memory then stays constant).

    The state is a value: :meth:`snapshot` returns everything needed to continue bit for
    bit, :meth:`restore` sets it back, and :meth:`steps` yields after every step.
    """

    def __init__(self, cable: Cable, q0, step: float, v0=None, t0: float = 0.0, rho_inf: float = 0.8,
                 tol: float = 1e-7, max_iterations: int = 25, min_step: float | None = None,
                 output_every: int = 1, record_positions: bool = False, fairlead_node: int = -1,
                 anchor_node: int = 0, failure_path=None, keep_history: bool = True):
        if not step > 0:
            raise ValueError(f"step must be > 0 s, got {step!r}")
        self.cable = cable
        self.step = float(step)
        self.min_step = float(min_step) if min_step is not None else self.step / 64
        self.scheme = GeneralizedAlpha(rho_inf)
        self.tol = tol * force_scale(cable)
        self.max_iterations = max_iterations
        self.backtrack_ratio = 1.0  # backtrack when a Newton iterate raises the residual by this factor
        self.output_every = max(1, int(output_every))
        self.failure_path = failure_path
        self.record_positions = record_positions
        self.fairlead_node = cable._node_index(fairlead_node)
        self.anchor_node = cable._node_index(anchor_node)
        q = np.array(q0, dtype=float)
        v = np.zeros_like(q) if v0 is None else np.array(v0, dtype=float)
        acc = np.zeros_like(q)
        apply_constraints(cable, q, v, acc, t0)
        self.fixed = cable.constrained_dofs()
        self.free = cable.free_dofs()
        self._free_mask = np.zeros(cable.n_dofs, dtype=np.bool_)
        self._free_mask[self.free] = True
        # consistent initial acceleration: M acc = f(q, v) on the free unknowns
        r, ab = cable.assemble(q, v, acc, t0, c_mass=1.0)
        rhs = -r
        _eliminate(ab, rhs, self.fixed)
        acc = acc + band_solve(ab, rhs)
        self.state = CableState(t0, q, v, acc, acc.copy())
        self.keep_history = keep_history
        self.history = TimeHistory()
        self._residual = cable.assemble(q, v, acc, t0, jacobian=False)[0]
        self._work = 0.0
        self._steps = 0
        self._last_iterations = 0
        self._initial_energy = cable.energy(q, v)["total"]
        self._record()

    # -------------------------------------------------------------- one step
    def _prescribed(self, t):
        """Positions, velocities and accelerations of the prescribed unknowns at ``t``, in
        the order of ``self.fixed`` (node by node, x y z)."""
        nodes = sorted(self.cable.constraints)
        if not nodes:
            empty = np.zeros(0)
            return empty, empty, empty
        motions = [self.cable.constraints[n] for n in nodes]
        return (np.concatenate([np.asarray(m.position(t), float).reshape(3) for m in motions]),
                np.concatenate([np.asarray(m.velocity(t), float).reshape(3) for m in motions]),
                np.concatenate([np.asarray(m.acceleration(t), float).reshape(3) for m in motions]))

    def _try_step(self, h):
        """One step of size h; returns (state, residual, iterations) or None on failure."""
        s, p, cable = self.state, self.scheme, self.cable
        t1 = s.t + h
        q_base = s.q + h * s.v + h * h * (0.5 - p.beta) * s.a
        v_base = s.v + h * (1 - p.gamma) * s.a
        prescribed_q, prescribed_v, prescribed_a = self._prescribed(t1)
        acc = s.acc.copy()
        acc[self.fixed] = prescribed_a
        # fluid kinematics once per step, at the predicted node positions
        predicted = q_base + h * h * p.beta * s.a
        fluid = cable.fluid_at_nodes(predicted, t1)
        properties, seabed, gauss = cable.kernel_bundles()
        status, q, v, acc, a_new, r, it = kern.generalized_alpha_newton(
            q_base, v_base, acc, s.acc, s.a, p.alpha_m, p.alpha_f, p.beta, p.gamma, h, self.fixed,
            self._free_mask, prescribed_q, prescribed_v, self.tol, self.max_iterations,
            properties, seabed, gauss, fluid)
        if status != 0 or kern.slopes_flipped(s.q, q):
            return None  # not converged, NaN, zero pivot, or a folded ANCF branch
        a_new[self.fixed] = prescribed_a
        return CableState(t1, q, v, acc, a_new), r, it

    def steps(self, t_end: float | None = None):
        """Step to ``t_end`` (s; forever when None), yielding ``self`` after every step.

        A step whose Newton iteration fails is retried with half the step, down to
        ``min_step``; below it the state stays the last good one and
        :class:`CableDivergenceError` carries its snapshot."""
        while t_end is None or self.state.t < t_end - 1e-12:
            h = self.step if t_end is None else min(self.step, t_end - self.state.t)
            result = None
            while result is None:
                result = self._try_step(h)
                if result is None:
                    h *= 0.5
                    if h < self.min_step:
                        s = self.state
                        if self.failure_path is not None:
                            self.save_state(self.failure_path)
                        raise CableDivergenceError(
                            f"cable dynamics diverged at t = {s.t:.6g} s: Newton failed (or met a NaN) "
                            f"with steps down to {h * 2:.3e} s (min_step {self.min_step:.3e} s); "
                            f"the last good state (t = {s.t:.6g} s) is kept in .state",
                            state=self.snapshot(), time=s.t,
                            diagnosis="try a smaller time step, more elements, a softer seabed "
                                      "or internal damping")
            new_state, residual, iterations = result
            self._accumulate_work(new_state, residual)
            self.state, self._residual = new_state, residual
            self._steps += 1
            self._last_iterations = iterations
            if self._steps % self.output_every == 0:
                self._record(iterations)
            yield self

    def advance(self, t_end: float, callback=None):
        """Integrate to ``t_end`` (s).  callback(sim) after every step, if given."""
        for _ in self.steps(t_end):
            if callback is not None:
                callback(self)
        return self.history

    def snapshot(self) -> dict:
        """The whole integrator state (copies): continuing from :meth:`restore` of it gives
        the same steps bit for bit.  Plain arrays and floats (``np.savez``-able)."""
        s = self.state
        return {"t": float(s.t), "q": s.q.copy(), "v": s.v.copy(), "acc": s.acc.copy(),
                "a": s.a.copy(), "residual": self._residual.copy(), "work": float(self._work),
                "steps": int(self._steps), "last_iterations": int(self._last_iterations),
                "initial_energy": float(self._initial_energy)}

    def restore(self, snapshot: dict) -> None:
        """Set the state from a :meth:`snapshot` (the recorded history is not touched)."""
        self.state = CableState(float(snapshot["t"]), np.array(snapshot["q"], dtype=float),
                                np.array(snapshot["v"], dtype=float),
                                np.array(snapshot["acc"], dtype=float),
                                np.array(snapshot["a"], dtype=float))
        self._residual = np.array(snapshot["residual"], dtype=float)
        self._work = float(snapshot["work"])
        self._steps = int(snapshot["steps"])
        self._last_iterations = int(snapshot["last_iterations"])
        self._initial_energy = float(snapshot["initial_energy"])

    @property
    def fairlead_force(self) -> np.ndarray:
        """Force (N, 3) the cable applies on its fairlead support now."""
        return self.cable.end_force(self._residual, self.fairlead_node)

    @property
    def anchor_force(self) -> np.ndarray:
        """Force (N, 3) the cable applies on its anchor support now."""
        return self.cable.end_force(self._residual, self.anchor_node)

    def _accumulate_work(self, new_state, residual):
        """Work done on the cable by the prescribed ends (trapezoidal rule), J."""
        old_state, old_r = self.state, self._residual
        for node in self.cable.constraints:
            sl = slice(6 * node, 6 * node + 3)
            dx = new_state.q[sl] - old_state.q[sl]
            self._work += 0.5 * float(np.dot(old_r[sl] + residual[sl], dx))

    def _record(self, iterations=0):
        if not self.keep_history:
            return
        s, c, h = self.state, self.cable, self.history
        h.time.append(s.t)
        h.fairlead_force.append(c.end_force(self._residual, self.fairlead_node))
        h.anchor_force.append(c.end_force(self._residual, self.anchor_node))
        h.energy.append(c.energy(s.q, s.v)["total"])
        h.external_work.append(self._work)
        h.newton_iterations.append(iterations)
        if self.record_positions:
            h.positions.append(c.positions(s.q).copy())
            h.tension.append(c.tension(s.q))

    def energy_report(self) -> dict:
        """Energy balance (J): change of mechanical energy, work of the prescribed ends,
        and their difference (dissipated by damping, drag, friction and the scheme)."""
        energy = self.cable.energy(self.state.q, self.state.v)["total"]
        change, work = energy - self._initial_energy, self._work
        return {"energy_change_J": float(change), "end_work_J": float(work),
                "dissipated_J": float(work - change),
                "constraint_drift_m": self.constraint_drift()}

    def constraint_drift(self) -> float:
        """Largest distance (m) between a constrained node and its prescribed position."""
        drift = 0.0
        for node, motion in self.cable.constraints.items():
            drift = max(drift, float(np.linalg.norm(self.state.q[6 * node:6 * node + 3] - motion.position(self.state.t))))
        return drift

    def save_state(self, path):
        s = self.state
        np.savez(path, t=s.t, q=s.q, v=s.v, acc=s.acc, a=s.a)


def relax(cable: Cable, q0, duration: float, step: float, damping_time: float | None = None,
          t0: float = 0.0, rho_inf: float = 0.0):
    """Dynamic relaxation: integrate with strong numerical dissipation (rho_inf = 0) and,
    optionally, extra mass-proportional damping, then return the final q.  Used to reach
    equilibrium from a compressed or straight start before ``solve_static``."""
    sim = CableSimulation(cable, q0, step=step, t0=t0, rho_inf=rho_inf, tol=1e-6)
    sim.advance(t0 + duration)
    return sim.state.q.copy()


def write_vtk_frame(path, points, tension=None, title: str = "cable") -> None:
    """One legacy-VTK polyline: node ``points`` (m, (n, 3)) and node ``tension`` (N)."""
    points = np.asarray(points)
    tension = np.zeros(len(points)) if tension is None else np.asarray(tension)
    lines = ["# vtk DataFile Version 3.0", title, "ASCII", "DATASET POLYDATA",
             f"POINTS {len(points)} double"]
    lines += [f"{p[0]:.9g} {p[1]:.9g} {p[2]:.9g}" for p in points]
    lines += [f"LINES 1 {len(points) + 1}", " ".join([str(len(points))] + [str(i) for i in range(len(points))]),
              f"POINT_DATA {len(points)}", "SCALARS tension_N double 1", "LOOKUP_TABLE default"]
    lines += [f"{x:.9g}" for x in tension]
    Path(path).write_text("\n".join(lines) + "\n")


def write_vtk_series_index(out_dir, name: str, files: list[dict]) -> Path:
    """The ParaView ``NAME.vtk.series`` file: ``files`` = [{"name", "time"}, ...]."""
    path = Path(out_dir) / f"{name}.vtk.series"
    path.write_text(json.dumps({"file-series-version": "1.0", "files": files}))
    return path


def write_vtk_series(cable: Cable, history: TimeHistory, out_dir, name="cable", every: int = 1):
    """Write a legacy-VTK polyline per ``every``-th recorded sample (needs
    ``record_positions=True``) plus a ParaView ``.vtk.series`` file."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    files = []
    for k, (t, pts) in enumerate(zip(history.time, history.positions)):
        if k % every:
            continue
        fname = f"{name}_{k:05d}.vtk"
        write_vtk_frame(out / fname, pts, history.tension[k] if history.tension else None,
                        f"{name} t={t:.6f}")
        files.append({"name": fname, "time": float(t)})
    return write_vtk_series_index(out, name, files)
