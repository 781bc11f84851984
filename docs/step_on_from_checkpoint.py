"""Step a fluid run on from one of its checkpoints under a changed case: one change at a time.

    python docs/step_on_from_checkpoint.py CASE.toml RUN/checkpoints/checkpoint-NNNNNN.npz [WALL_SECONDS]

CASE.toml is the run's own case file with the one key under test changed (for example
``[fluid] convection = "skew"`` in place of the explicit predictor); the mesh keys must stay
as they were, since the checkpoint holds the fields on the run's mesh.  Builds the run as
``moorfsi run`` does on one thread, restores the checkpoint and steps on until the case's
duration or WALL_SECONDS of wall time (default 1800), printing every 25 steps the time, the
step, the CFL number, the fastest velocity at element centroids (m/s) and the first body's
pitch (deg).  Nothing is written.  docs/fsi.md (V.4.3) quotes it: the roll-RAO run that lost
its step under the caisson with the explicit predictor, stepped on from its last checkpoint
with the skew predictor.
"""

import sys
import time
from pathlib import Path

import ngsolve
import numpy as np

from moorfsi.case.loader import load_case
from moorfsi.io.checkpoint import read_checkpoint
from moorfsi.runs import simulation_of


def main(case_file: str, checkpoint: str, wall_limit: float = 1800.0, every: int = 25) -> None:
    ngsolve.SetNumThreads(1)
    case = load_case(case_file)
    with ngsolve.TaskManager():
        simulation = simulation_of(case, Path(case_file), 1)
        simulation.restore(read_checkpoint(checkpoint)["simulation"])
        print(f"restored t = {simulation.time:.6g} s; convection {case.fluid.convection!r}", flush=True)
        centroids = simulation.solver.mesh.MapToAllElements(
            ngsolve.IntegrationRule([(1 / 3, 1 / 3)], [0.5]), ngsolve.VOL)
        start = time.perf_counter()
        for count, rows in enumerate(simulation.steps(), start=1):
            if count % every == 0:
                t, dt, cfl = rows["gauges.csv"][0][:3]
                velocity = simulation.solver.velocity(centroids).reshape(-1, simulation.solver.dim)
                pitch = rows["motions.csv"][0][3] if "motions.csv" in rows else "-"
                print(f"step {count}: t {t} s, dt {dt} s, CFL {cfl}, fastest "
                      f"{np.linalg.norm(velocity, axis=1).max():.3g} m/s, pitch {pitch} deg, "
                      f"wall {time.perf_counter() - start:.0f} s", flush=True)
            if time.perf_counter() - start > wall_limit:
                print(f"stopped after {wall_limit:g} s of wall time")
                break


if __name__ == "__main__":
    if len(sys.argv) not in (3, 4):
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2], *(float(a) for a in sys.argv[3:]))
