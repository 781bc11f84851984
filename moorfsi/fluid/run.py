"""Time loop for the two-phase solver: adaptive step, gauges, VTK output, clean stop.

The step is dt = min(dt_max, cfl_max h / max|u|, gravity_wave_limit), with
gravity_wave_limit = omega_dt_max / sqrt(g pi / h): on still water the splitting was
measured stable for omega_max dt <= 0.11 (h = 1e-2 m, dt = 2e-3 s) and unstable (x1.145
per step) for omega_max dt = 0.55, omega_max = sqrt(g pi / h) the fastest resolved
gravity wave.  On a non-finite state or a step below dt_min the run stops, keeping the
last good state (written to VTK when an output path is set).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

import ngsolve

from moorfsi.fluid import parallel
from moorfsi.fluid.twophase import FluidDivergenceError, TwoPhaseSolver


@dataclass
class RunResult:
    time: list = field(default_factory=list)
    dt: list = field(default_factory=list)
    water_volume: list = field(default_factory=list)
    gauges: dict = field(default_factory=dict)
    stopped_early: str | None = None


def stable_time_step(solver: TwoPhaseSolver, dt_max: float, cfl_max: float = 0.5,
                     omega_dt_max: float = 0.11) -> float:
    """Largest step allowed by the CFL number and the gravity-wave limit (s)."""
    umax = parallel.max_abs(solver.velocity.vec, solver.mesh)   # all ranks (collective)
    dt = dt_max
    if umax > 0:
        dt = min(dt, cfl_max * solver.h_min / umax)
    omega_max = math.sqrt(solver.props.gravity * math.pi / solver.h_min)
    return min(dt, omega_dt_max / omega_max)


def simulate(solver: TwoPhaseSolver, duration: float, dt_max: float, *, cfl_max: float = 0.5,
             dt_min: float = 1e-7, gauges: dict[str, Callable[[TwoPhaseSolver], float]] | None = None,
             vtk_path: str | Path | None = None, vtk_every: int = 0,
             progress: Callable[[float, float, float], None] | None = None) -> RunResult:
    """Advance solver to solver.time + duration (s).

    gauges: name -> callable(solver) -> value, recorded every step; vtk_path: file stem of
    a VTK series (NGSolve writes .vtu files and a .pvd collection); progress(t, dt, cfl).
    """
    result = RunResult(gauges={name: [] for name in (gauges or {})})
    vtk = None
    if vtk_path is not None:
        vtk = ngsolve.VTKOutput(solver.mesh, coefs=[solver.velocity, solver.pressure, solver.phi],
                                names=["velocity", "pressure", "phi"], filename=str(vtk_path), subdivision=1)
        vtk.Do(time=solver.time)
    end = solver.time + duration
    while solver.time < end - 1e-12:
        dt = min(stable_time_step(solver, dt_max, cfl_max), end - solver.time)
        if dt < dt_min:
            result.stopped_early = f"time step {dt:.3g} s below dt_min {dt_min:.3g} s at t = {solver.time:.6g} s"
            break
        try:
            info = solver.step(dt)
        except FluidDivergenceError as error:   # the solver is back at its last good state
            result.stopped_early = str(error)
            break
        result.time.append(info.time)
        result.dt.append(dt)
        result.water_volume.append(info.water_volume)
        for name, gauge in (gauges or {}).items():
            result.gauges[name].append(gauge(solver))
        if progress is not None:
            progress(info.time, dt, info.cfl)
        if vtk is not None and vtk_every and solver.step_count % vtk_every == 0:
            vtk.Do(time=solver.time)
    if vtk is not None:
        vtk.Do(time=solver.time)
    return result
