"""Wall time per step of the two-phase solver on the thesis's sloshing meshes (V.2.2).

M1 (thesis: 32,404 triangles, 9.44 s/step serial) and M2 (131,796 triangles, 75.02 s/step)
of the 0.1 m x 0.1 m sloshing tank, dt = 1e-3 s, with NGSolve's TaskManager on 1 and 2
threads; and a 3D tank of about 200k tetrahedra.  Medians over the timed steps (after
warm-up steps that also build the forms).

    python benchmarks/twophase.py [--json PATH] [--steps N] [--skip-3d]
"""

from __future__ import annotations

import argparse
import json
import statistics
import time

import numpy as np
import ngsolve

from moorfsi.fluid.mesh import Tank, tank_mesh
from moorfsi.fluid.twophase import FluidProperties, TwoPhaseSolver

THESIS = {"M1": 9.44, "M2": 75.02}
# Netgen maxh giving the thesis's element counts on the 0.1 m x 0.1 m tank
MAXH = {"M1": 8.4e-4, "M2": 4.18e-4}


def time_steps(solver, dt, warmup, steps, threads):
    ngsolve.SetNumThreads(threads)
    times = []
    with ngsolve.TaskManager():
        for i in range(warmup + steps):
            start = time.perf_counter()
            solver.step(dt)
            if i >= warmup:
                times.append(time.perf_counter() - start)
    return statistics.median(times)


def sloshing_solver(h):
    mesh = tank_mesh(Tank(length=0.1, height=0.1, depth=0.05, h_far=h, h_surface=h))
    solver = TwoPhaseSolver(mesh, h, FluidProperties(nu_water=0.0, nu_air=0.0))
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
    args = parser.parse_args()
    results, elements = {}, {}
    for name, threads_list in (("M1", (1, 2)), ("M2", (2,))):
        with ngsolve.TaskManager():
            solver = sloshing_solver(MAXH[name])
        elements[name] = solver.mesh.ne
        for threads in threads_list:
            steps = args.steps if name == "M1" else max(2, args.steps // 2)
            key = f"{name}_{threads}core" + ("s" if threads > 1 else "")
            results[key] = time_steps(solver, 1e-3, 2, steps, threads)
            print(f"{key:22s} {elements[name]:8d} triangles {results[key]:8.3f} s/step "
                  f"(thesis serial {THESIS[name]} s/step)", flush=True)
    if not args.skip_3d:
        with ngsolve.TaskManager():
            solver = tank3d_solver()
        elements["tank3d"] = solver.mesh.ne
        results["tank3d_200k_2cores"] = time_steps(solver, 1e-3, 1, 2, 2)
        print(f"{'tank3d_200k_2cores':22s} {elements['tank3d']:8d} tetrahedra {results['tank3d_200k_2cores']:8.3f} s/step")
    out = {"s_per_step": results, "thesis_s_per_step": THESIS, "elements": elements,
           "notes": "incremental projection, P2/P1/P1, dt = 1e-3 s, median of timed steps"}
    if args.json:
        with open(args.json, "w") as handle:
            json.dump(out, handle, indent=2)


if __name__ == "__main__":
    main()
