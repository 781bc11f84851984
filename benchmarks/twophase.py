"""Wall time per step of the two-phase solver on the thesis's sloshing meshes (V.2.2).

M1 (thesis: 32,404 triangles, 9.44 s/step serial) and M2 (131,796 triangles, 75.02 s/step)
of the 0.1 m x 0.1 m sloshing tank, dt = 1e-3 s, with NGSolve's TaskManager on 1 and 2
threads; and a 3D tank of about 200k tetrahedra.  Medians over the timed steps (after
warm-up steps that also build the forms; on these meshes the forms are compiled to C++,
TwoPhaseSolver(compile_forms=None), and the first step's wall time, compiler included,
is reported as "first_step_s").  The coupled implicit stress form that the default split
one replaced (TwoPhaseSolver(viscous_form="full")) is timed beside it on M1 with 2 threads
("baseline_full_viscous_form"; --skip-baseline leaves it out).  --profile H: single-thread CPU-time profile of 4 steps
on the sloshing tank with element size H (m), grouped by NGSolve call.  --parts H:
single-thread CPU time (process time) of each part of the step (the form assemblies, the
level-set transport, the velocity CG, ...), medians over --steps steps after 2 warm-up
steps.

    python benchmarks/twophase.py [--json PATH] [--steps N] [--skip-3d] [--skip-baseline]
                                  [--profile H] [--parts H]
"""

from __future__ import annotations

import argparse
import collections
import cProfile
import json
import pstats
import statistics
import time

import numpy as np
import ngsolve

from moorfsi.fluid.mesh import Tank, tank_mesh
from moorfsi.fluid.twophase import FluidProperties, TwoPhaseSolver

THESIS = {"M1": 9.44, "M2": 75.02}
# Netgen maxh giving the thesis's element counts on the 0.1 m x 0.1 m tank
MAXH = {"M1": 8.4e-4, "M2": 4.18e-4}


def time_steps(solver, dt, warmup, steps, threads, first_step=None):
    ngsolve.SetNumThreads(threads)
    times = []
    with ngsolve.TaskManager():
        for i in range(warmup + steps):
            start = time.perf_counter()
            solver.step(dt)
            if i == 0 and first_step is not None:
                first_step.append(time.perf_counter() - start)
            if i >= warmup:
                times.append(time.perf_counter() - start)
    return statistics.median(times)


def profile(h, steps=4):
    """CPU time per step on one thread, by NGSolve call (cProfile with process time)."""
    ngsolve.SetNumThreads(1)
    solver = sloshing_solver(h)
    for _ in range(2):
        solver.step(1e-3)
    profiler = cProfile.Profile(timer=time.process_time)
    start = time.process_time()
    profiler.enable()
    for _ in range(steps):
        solver.step(1e-3)
    profiler.disable()
    total = (time.process_time() - start) / steps
    print(f"h = {h} m, {solver.mesh.ne} triangles, {solver.V.ndof} velocity dofs, "
          f"realcompile {solver.realcompile}: {total:.3f} s CPU per step; velocity CG "
          f"{solver.velocity_iterations} iterations, level-set GMRES {solver._transport.iterations}")
    stats = pstats.Stats(profiler).stats
    rows = sorted(((value[2] / steps, f"{key[0].split('/')[-1]}:{key[2]}") for key, value in stats.items()),
                  reverse=True)
    for seconds, name in rows[:10]:
        print(f"  {seconds:8.4f} s/step  {100 * seconds / total:5.1f} %  {name}")


class _TimedForm:
    """A form whose Assemble() adds its process time to timers[name]; the rest delegated."""

    def __init__(self, form, name, timers):
        self._form, self._name, self._timers = form, name, timers

    def Assemble(self):   # noqa: N802 (NGSolve's name)
        start = time.process_time()
        self._form.Assemble()
        self._timers[self._name].append(time.process_time() - start)

    def __getattr__(self, name):
        return getattr(self._form, name)


def _timed(function, name, timers):
    def timed(*args, **kwargs):
        start = time.process_time()
        result = function(*args, **kwargs)
        timers[name].append(time.process_time() - start)
        return result
    return timed


def parts(h, steps=8):
    """CPU time (1 thread) per part of TwoPhaseSolver.step on the sloshing tank, s/step."""
    ngsolve.SetNumThreads(1)
    timers = collections.defaultdict(list)
    iterations = []
    with ngsolve.TaskManager():
        solver = sloshing_solver(h)
        for _ in range(2):
            solver.step(1e-3)
        transport = solver._transport
        for name in ("_m", "_f", "_a", "_g"):
            setattr(solver, name, _TimedForm(getattr(solver, name), name, timers))
        transport.matrix = _TimedForm(transport.matrix, "level-set matrix", timers)
        transport.rhs = _TimedForm(transport.rhs, "level-set rhs", timers)
        solver._transport = _timed(transport, "level-set transport (all)", timers)
        solver._solve_predictor = _timed(solver._solve_predictor, "velocity CG", timers)
        solver._mass_correction = _timed(solver._mass_correction, "mass correction", timers)
        solver.redistancer = _timed(solver.redistancer, "redistancing (when done)", timers)
        advecting = solver._advecting_interleaved
        solver._advecting_interleaved = _TimedSet(advecting, timers)
        for _ in range(steps):
            start = time.process_time()
            solver.step(1e-3)
            timers["step"].append(time.process_time() - start)
            iterations.append(solver.velocity_iterations)
    names = {"_m": "velocity matrix", "_f": "velocity rhs", "_a": "pressure matrix", "_g": "pressure rhs"}
    print(f"h = {h} m, {solver.mesh.ne} triangles, {solver.V.ndof} velocity dofs, realcompile "
          f"{solver.realcompile}; CPU s (1 thread), median over {steps} steps")
    for name, values in timers.items():
        print(f"  {names.get(name, name):28s} {statistics.median(values):8.4f}  ({len(values)} calls)")
    print(f"  velocity CG iterations {iterations}, level-set GMRES {transport.iterations}")
    return {names.get(k, k): statistics.median(v) for k, v in timers.items()}


class _TimedSet:
    """The advecting-velocity GridFunction with a timed Set(); the rest delegated."""

    def __init__(self, gridfunction, timers):
        self._gridfunction, self._timers = gridfunction, timers

    def Set(self, *args, **kwargs):   # noqa: N802
        start = time.process_time()
        self._gridfunction.Set(*args, **kwargs)
        self._timers["advecting-velocity Set"].append(time.process_time() - start)

    def __getattr__(self, name):
        return getattr(self._gridfunction, name)


def sloshing_solver(h, viscous_form="split"):
    mesh = tank_mesh(Tank(length=0.1, height=0.1, depth=0.05, h_far=h, h_surface=h))
    solver = TwoPhaseSolver(mesh, h, FluidProperties(nu_water=0.0, nu_air=0.0), viscous_form=viscous_form)
    solver.set_initial(ngsolve.y - 0.005 * ngsolve.cos(np.pi / 0.1 * ngsolve.x))
    return solver


def tank3d_solver(h=2.2e-3):   # about 200k tetrahedra (2.5e-3 gave 138k)
    mesh = tank_mesh(Tank(length=0.1, height=0.1, depth=0.05, width=0.05, h_far=h, h_surface=h))
    solver = TwoPhaseSolver(mesh, h, FluidProperties(nu_water=0.0, nu_air=0.0))
    solver.set_initial(ngsolve.z - 0.005 * ngsolve.cos(np.pi / 0.1 * ngsolve.x))
    return solver


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", help="write the results as JSON to this path")
    parser.add_argument("--steps", type=int, default=5, help="timed steps per configuration")
    parser.add_argument("--skip-3d", action="store_true")
    parser.add_argument("--skip-baseline", action="store_true",
                        help="do not time the coupled (viscous_form='full') predictor beside the split one")
    parser.add_argument("--profile", type=float, metavar="H", help="only profile one mesh of element size H (m)")
    parser.add_argument("--parts", type=float, metavar="H",
                        help="only time the parts of the step on one mesh of element size H (m), 1 thread CPU")
    args = parser.parse_args()
    if args.profile:
        profile(args.profile)
        return
    if args.parts:
        result = parts(args.parts, max(args.steps, 3))
        if args.json:
            with open(args.json, "w") as handle:
                json.dump({"h": args.parts, "cpu_s_per_step_1thread": result}, handle, indent=2)
        return
    results, elements, first_step, iterations = {}, {}, {}, {}
    for name, threads_list in (("M1", (1, 2)), ("M2", (2,))):
        with ngsolve.TaskManager():
            solver = sloshing_solver(MAXH[name])
        elements[name] = solver.mesh.ne
        for threads in threads_list:
            steps = args.steps if name == "M1" else max(2, args.steps // 2)
            key = f"{name}_{threads}core" + ("s" if threads > 1 else "")
            first = []
            results[key] = time_steps(solver, 1e-3, 2, steps, threads, first)
            if threads == threads_list[0]:
                first_step[name] = first[0]
            iterations[key] = {"velocity_cg": solver.velocity_iterations,
                               "level_set_gmres": solver._transport.iterations}
            print(f"{key:22s} {elements[name]:8d} triangles {results[key]:8.3f} s/step "
                  f"(thesis serial {THESIS[name]} s/step)", flush=True)
    baseline = {}
    if not args.skip_baseline:
        with ngsolve.TaskManager():
            solver = sloshing_solver(MAXH["M1"], viscous_form="full")
        baseline["M1_2cores"] = time_steps(solver, 1e-3, 2, args.steps, 2)
        baseline["M1_2cores_ratio_full_to_split"] = baseline["M1_2cores"] / results["M1_2cores"]
        print(f"{'M1_2cores, full form':22s} {elements['M1']:8d} triangles {baseline['M1_2cores']:8.3f} s/step "
              f"({baseline['M1_2cores_ratio_full_to_split']:.2f}x the split form's)", flush=True)
    if not args.skip_3d:
        with ngsolve.TaskManager():
            solver = tank3d_solver()
        elements["tank3d"] = solver.mesh.ne
        first = []
        results["tank3d_200k_2cores"] = time_steps(solver, 1e-3, 1, 2, 2, first)
        first_step["tank3d"] = first[0]
        iterations["tank3d_200k_2cores"] = {"velocity_cg": solver.velocity_iterations,
                                            "level_set_gmres": solver._transport.iterations}
        print(f"{'tank3d_200k_2cores':22s} {elements['tank3d']:8d} tetrahedra {results['tank3d_200k_2cores']:8.3f} s/step")
    print("first step (form build, compiler) s:", {k: round(v, 1) for k, v in first_step.items()})
    out = {"s_per_step": results, "thesis_s_per_step": THESIS, "elements": elements,
           "first_step_s": first_step, "iterations_last_step": iterations,
           "baseline_full_viscous_form": baseline,
           "notes": "incremental projection, P2/P1/P1, dt = 1e-3 s, median of timed steps; "
                    "forms compiled to C++ (compile_forms=None: meshes >= 20000 elements); split stress "
                    "form (viscous_form='split'), the coupled one in baseline_full_viscous_form"}
    if args.json:
        with open(args.json, "w") as handle:
            json.dump(out, handle, indent=2)


if __name__ == "__main__":
    main()
