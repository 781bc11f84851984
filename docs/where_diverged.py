"""Where a fluid run blew up: restore a run's ``diverged.npz`` and list the fastest points.

    python docs/where_diverged.py RUN_FOLDER/case.toml RUN_FOLDER/run/checkpoints/diverged.npz

Builds the coupled run of the case as ``moorfsi run`` does, restores the last good state
the run kept, and prints the 15 largest velocities at element centroids (m/s) with their
position (m) and level-set value phi (m; < 0 water, |phi| < eps the smoothing band), and
the median speed in the water and in the air.  docs/fsi.md quotes its output for the
V.4.2, box-in-waves and focused-wave blow-ups.
"""

import sys
from pathlib import Path

import ngsolve
import numpy as np

from moorfsi.build.fluid import build_coupling
from moorfsi.case.loader import load_case
from moorfsi.io.checkpoint import read_checkpoint


def main(case_file: str, checkpoint: str, count: int = 15) -> None:
    ngsolve.SetNumThreads(1)
    case = load_case(case_file)
    coupling = build_coupling(case.fluid, case.waves, case.environment, Path(case_file).parent)
    state = read_checkpoint(checkpoint)["simulation"]["solver"]
    coupling.restore(state)
    fluid = coupling.fluid
    points = fluid.mesh.MapToAllElements(ngsolve.IntegrationRule([(1 / 3, 1 / 3)], [0.5]), ngsolve.VOL)
    velocity = fluid.velocity(points).reshape(-1, 2)
    phi = fluid.phi(points).ravel()
    position = ngsolve.CF((ngsolve.x, ngsolve.y))(points).reshape(-1, 2)
    speed = np.hypot(velocity[:, 0], velocity[:, 1])
    print(f"t = {fluid.time:.6g} s, {fluid.mesh.ne} triangles, eps = {fluid.eps:.4g} m")
    for name, body in state["multibody"]["bodies"].items():
        print(f"body {name}: position {np.round(body['position'], 4)} m")
    for i in np.argsort(speed)[::-1][:count]:
        print(f"|u| {speed[i]:9.3g} m/s at x {position[i, 0]:.4f} z {position[i, 1]:.4f} m, phi {phi[i]:+.4f} m")
    print(f"median |u|: water {np.median(speed[phi < -fluid.eps]):.3g} m/s, air {np.median(speed[phi > fluid.eps]):.3g} m/s")


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
