"""Particle localisation: 300 cable nodes that move a little each step, located in a 3D mesh
of about 1M tetrahedra (issue 16 item 1), three ways in one run:

- moorfsi: ``moorfsi.fluid.locate.PointLocator``, the barycentric walk from each node's
  element of the last step;
- ngsolve: NGSolve's own point lookup, vectorised (``mesh(x, y, z)`` with arrays: its
  fastest form), from scratch every step (it keeps no start);
- kdtree: a SciPy k-d tree on the element centroids (built once, not timed), the nearest
  centroid's element tested for containment, then the 32 nearest ones where that fails.

Every answer of every method is checked for containment by its barycentric coordinates
(computed here, independently of the methods: the smallest barycentric coordinate must be
>= -1e-10); the table gives each method's fraction contained and its worst coordinate,
and ``all_contained`` is moorfsi's.  Nodes on a face shared by two elements may be given
either one (``element_disagreements`` counts the differences).
Medians over the steps; the machine is shared, so ratios are what to read.

The mesh: a structured tetrahedral mesh of a 10 m x 2 m x 6 m box (the OC4 tank's
shape, depth 4 m below z = 0), 55^3 x 6 = 998,250 tetrahedra.  The nodes: three catenary-like
lines of 100 nodes from a fairlead near (5, 1, -0.1) to anchors on the bottom, the
fairleads surging 0.05 m at T = 1.71 s, dt = 0.01 s.

    python benchmarks/locate.py [--json PATH] [--cells N] [--steps N]
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

import numpy as np
import ngsolve
from ngsolve.meshes import MakeStructured3DMesh
from scipy.spatial import cKDTree

from moorfsi.fluid.locate import TOLERANCE, PointLocator, barycentric_coordinates

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _timing import write_json  # noqa: E402

LINES, NODES_PER_LINE = 3, 100
#: the k-d tree peer tests this many nearest centroids' elements first (on this mesh the
#: nearest centroid's element holds the point for about half the nodes; 8 catch ~99 %)
KDTREE_CANDIDATES = 8
PERIOD, AMPLITUDE, DT = 1.71, 0.05, 0.01


def cable_nodes(time_s: float) -> np.ndarray:
    """(300, 3) node positions (m) of three lines at time t (s)."""
    surge = AMPLITUDE * np.sin(2 * np.pi * time_s / PERIOD)
    s = np.linspace(0.0, 1.0, NODES_PER_LINE)
    nodes = []
    for k in range(LINES):
        angle = 2 * np.pi * k / LINES + 0.3
        fairlead = np.array([5.0 + surge + 0.2 * np.cos(angle), 1.0 + 0.2 * np.sin(angle), -0.1])
        anchor = np.array([5.0 + 3.9 * np.cos(angle), 1.0 + 0.95 * np.sin(angle), -3.999])
        line = fairlead + s[:, None] * (anchor - fairlead)
        line[:, 2] -= 0.3 * np.sin(np.pi * s) * (1 - 0.5 * s)       # sag
        line[:, 2] = np.maximum(line[:, 2], -3.999)
        nodes.append(line)
    return np.concatenate(nodes)


def contains(points_xyz, elements_vertices, tolerance=TOLERANCE) -> np.ndarray:
    """Per point: inside its element (barycentric coordinates >= -tolerance)."""
    return barycentric_coordinates(elements_vertices, points_xyz).min(axis=1) >= -tolerance


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--json", help="write the results here")
    parser.add_argument("--cells", type=int, default=55, help="cubes per side (6 tetrahedra each)")
    parser.add_argument("--steps", type=int, default=50)
    args = parser.parse_args()
    ngsolve.SetNumThreads(1)

    start = time.perf_counter()
    mesh = MakeStructured3DMesh(hexes=False, nx=args.cells, ny=args.cells, nz=args.cells,
                                mapping=lambda x, y, z: (10.0 * x, 2.0 * y, 6.0 * z - 4.0))
    mesh_s = time.perf_counter() - start
    start = time.perf_counter()
    locator = PointLocator(mesh)
    setup_s = time.perf_counter() - start
    vertices = locator.vertex_coordinates()[locator.elements]          # (ne, 4, 3)
    tree = cKDTree(vertices.mean(axis=1))
    print(f"mesh: {mesh.ne:,} tetrahedra, {mesh.nv:,} vertices ({mesh_s:.1f} s); "
          f"PointLocator set-up (face neighbours) {setup_s:.1f} s")

    def ngsolve_lookup(points):
        found = mesh(points[:, 0], points[:, 1], points[:, 2])
        return np.asarray(found["nr"], dtype=np.int64)

    def kdtree_lookup(points):
        """The first containing element among the KDTREE_CANDIDATES nearest centroids,
        all points at once (vectorised), then 8x more for any still missing."""
        elements = np.full(len(points), -1, dtype=np.int64)
        missing = np.arange(len(points))
        for k in (KDTREE_CANDIDATES, 8 * KDTREE_CANDIDATES):
            if not len(missing):
                break
            _, candidates = tree.query(points[missing], k=k)
            repeated = np.repeat(points[missing], k, axis=0)
            inside = contains(repeated, vertices[candidates.ravel()]).reshape(len(missing), k)
            hit = inside.any(axis=1)
            elements[missing[hit]] = candidates[hit, np.argmax(inside[hit], axis=1)]
            missing = missing[~hit]
        return elements

    times = {"moorfsi": [], "ngsolve": [], "kdtree": []}
    contained = {name: 0 for name in times}
    worst = {name: 0.0 for name in times}
    disagreements, walk_steps = 0, []
    location = locator.locate(cable_nodes(0.0))          # the first, from nearest centroids
    for step in range(1, args.steps + 1):
        points = cable_nodes(step * DT)
        tic = time.perf_counter()
        location = locator.locate(points, start=location.elements)
        times["moorfsi"].append(time.perf_counter() - tic)
        tic = time.perf_counter()
        by_ngsolve = ngsolve_lookup(points)
        times["ngsolve"].append(time.perf_counter() - tic)
        tic = time.perf_counter()
        by_kdtree = kdtree_lookup(points)
        times["kdtree"].append(time.perf_counter() - tic)
        walk_steps.append(location.walk_steps)
        for name, elements in (("moorfsi", location.elements), ("ngsolve", by_ngsolve), ("kdtree", by_kdtree)):
            weights = barycentric_coordinates(vertices[np.maximum(elements, 0)], points).min(axis=1)
            weights[elements < 0] = -np.inf
            contained[name] += int(np.sum(weights >= -TOLERANCE))
            worst[name] = min(worst[name], float(weights.min()))
        disagreements += int(np.sum((location.elements != by_ngsolve) | (location.elements != by_kdtree)))
    count = len(cable_nodes(0.0))
    per_point = {name: statistics.median(values) / count * 1e6 for name, values in times.items()}
    walks = np.concatenate(walk_steps)
    all_contained = contained["moorfsi"] == count * args.steps
    result = {"us_per_point": per_point,
              "ratio_ngsolve_over_moorfsi": per_point["ngsolve"] / per_point["moorfsi"],
              "ratio_kdtree_over_moorfsi": per_point["kdtree"] / per_point["moorfsi"],
              "all_contained": all_contained, "element_disagreements": disagreements,
              "contained_fraction": {name: n / (count * args.steps) for name, n in contained.items()},
              "worst_barycentric": worst,
              "tetrahedra": mesh.ne, "points": count, "steps": args.steps,
              "walk_steps_max": int(walks.max()), "walk_steps_mean": float(walks[walks >= 0].mean()),
              "searched_all": int(np.sum(walks < 0)), "mesh_s": mesh_s, "locator_setup_s": setup_s}
    print(f"{'method':10s} {'us/point':>10s} {'x moorfsi':>10s} {'contained':>10s} {'worst bary.':>12s}")
    for name, value in per_point.items():
        print(f"{name:10s} {value:10.2f} {value / per_point['moorfsi']:10.1f} "
              f"{result['contained_fraction'][name]:10.4f} {worst[name]:12.2e}")
    print(f"moorfsi's answers all contained: {all_contained}; element disagreements (nodes on shared faces): {disagreements}; "
          f"walk steps per node per step: mean {result['walk_steps_mean']:.2f}, max {result['walk_steps_max']}")
    write_json(args.json, result)


if __name__ == "__main__":
    main()
