"""Issue 16 item 5: a run distributed over MPI processes gives the serial run's results to
the solvers' tolerance.

Each case runs through ``mpirun -n P python -m moorfsi.cli run CASE`` for P = 1 (the serial
code path: one process holds the whole mesh) and for every P of ``PROCESSES``, and the
series the runs write (``motions.csv``, ``gauges.csv``) are compared column by column:

    relative difference of a column = max_t |x_P(t) - x_1(t)| / max_t |x_1(t)|,

(for free-surface elevations the scale is at least the surface element size h_surface:
a few steps into a run they are microns, and the level set's solver tolerance is relative
to the tank's size, not to them),
``max_rel_diff`` the largest over the compared columns, cases and process counts.  The
compared columns are the ones that carry the physics (a free DOF's motion and velocity,
the fluid load on it, the added mass in use, elevations, pressures and the water volume);
a locked DOF's series is roundoff about zero and has no scale to be relative to.

NGSolve's distributed meshes keep rank 0 free of elements, so 2 processes are one piece
of mesh (every distributed code path, one worker) and 3 processes split the mesh in two.
The cases:

- ``coupled-2d``: the V.4.1 heave decay (CSS, total ALE, the added-mass PDE every 10
  steps, elevation gauges on the moving mesh) on a coarse mesh, 0.04 s (20 steps of
  2 ms): the distributed mesh motion, wall loads, added mass and the bodies stepped on
  every rank;
- ``coupled-2d-iss`` (full version): the same under ISS;
- ``coupled-3d`` (full version): the floating box of ``cases/fluid_box_heave_3d.toml``,
  3 steps (about 20k tetrahedra): the 3D mesh motion, wall loads and added mass;
- ``moored-3d`` (full version): the same box moored by two ANCF chains
  (``cases/fluid_moored_box_3d.toml``), 3 steps: the lines' CFD kinematics located on
  each rank's piece and reduced, the fairlead tensions;
- ``fluid-3d`` (full version): the sloshing tank made 3D (0.1 x 0.05 x 0.1 m, h = 1 cm,
  8 steps of 1 ms, redistancing every 2): the 3D redistancing and pressure gauges.

The goal is the solvers' tolerance: the distributed Krylov solves stop at 1e-12 relative
(``moorfsi.fluid.parallel``), the series are written with 10 significant digits, so a
difference up to 1e-8 relative is roundoff and the tolerance's, not a different answer.
"""

from __future__ import annotations

import csv
import importlib.util
import os
import shutil
import subprocess
import sys
import time
import tomllib
from pathlib import Path

import numpy as np

from moorfsi.validation.registry import Metric, ValidationContext, validation_case

#: the distributed runs: 2 processes (one piece, rank 0 empty) and 3 (two pieces)
PROCESSES = (2, 3)
#: relative difference up to which a distributed run agrees with the serial one
TOLERANCE = 1e-8


def _heave_case_text(scheme: str) -> str:
    text = ValidationContext.case_path("fluid_heave_decay.toml").read_text(encoding="utf-8")
    replacements = [("duration = 4.0", "duration = 0.04"), ("h_far = 0.12", "h_far = 0.2"),
                    ("h_surface = 0.012", "h_surface = 0.03"), ("h_wall = 0.006", "h_wall = 0.015")]
    if scheme == "iss":
        replacements.append(('mesh_motion = "total"', 'mesh_motion = "total"\nscheme = "iss"'))
    for old, new in replacements:
        if old not in text:
            raise RuntimeError(f"mpi-consistency: {old!r} is no longer in fluid_heave_decay.toml")
        text = text.replace(old, new, 1)
    return text


def _box_3d_text(filename: str = "fluid_box_heave_3d.toml") -> str:
    text = ValidationContext.case_path(filename).read_text(encoding="utf-8")
    if "duration = 2.8\n" not in text:
        raise RuntimeError(f"mpi-consistency: 'duration = 2.8' is no longer in {filename}")
    return text.replace("duration = 2.8\n", "duration = 0.007\n", 1)


def _tank_3d_text() -> str:
    return """name = "mpi-consistency-3d"
description = "The sloshing tank made 3D, coarse, 8 steps: serial against distributed"

[fluid]
duration = 0.008
dt_max = 1e-3
nu_water = 0.0
nu_air = 0.0
redistance_every = 2
pressure_gauges = [[0.0, 0.025, -0.025], [0.05, 0.01, -0.01]]

[fluid.tank]
length = 0.1
width = 0.05
height = 0.1
depth = 0.05
h_far = 0.01

[fluid.initial]
kind = "sloshing_linear"
amplitude = 0.005
"""


#: name: (case text builder, the columns compared per file)
CASES = {
    "coupled-2d": (lambda: _heave_case_text("css"),
                   {"motions.csv": ["cylinder_heave_m", "cylinder_heave_velocity_m_s", "cylinder_force_z_N",
                                    "cylinder_added_mass_heave_kg"],
                    "gauges.csv": ["elevation_0_m", "elevation_1_m", "water_volume_m3"]}),
    "coupled-2d-iss": (lambda: _heave_case_text("iss"),
                       {"motions.csv": ["cylinder_heave_m", "cylinder_heave_velocity_m_s", "cylinder_force_z_N",
                                        "cylinder_added_mass_heave_kg"],
                        "gauges.csv": ["elevation_0_m", "elevation_1_m", "water_volume_m3"]}),
    "coupled-3d": (lambda: _box_3d_text(),
                   {"motions.csv": ["box_heave_m", "box_heave_velocity_m_s", "box_force_z_N",
                                    "box_added_mass_heave_kg", "min_volume_ratio"],
                    "gauges.csv": ["elevation_0_m", "elevation_1_m", "water_volume_m3"]}),
    "moored-3d": (lambda: _box_3d_text("fluid_moored_box_3d.toml"),
                  {"motions.csv": ["box_heave_m", "box_heave_velocity_m_s", "box_force_z_N",
                                   "line_upstream_fairlead_tension_N", "line_downstream_fairlead_tension_N"],
                   "gauges.csv": ["elevation_0_m", "elevation_1_m", "water_volume_m3"]}),
    "fluid-3d": (_tank_3d_text,
                 {"gauges.csv": ["pressure_0_Pa", "pressure_1_Pa", "water_volume_m3"]}),
}
QUICK_CASES = ("coupled-2d",)


def mpi_environment() -> dict:
    """The environment for ``mpirun``: Open MPI allowed as root and oversubscribed (CI runs
    as root on 2 cores), one thread per process, waiting ranks yielding the core."""
    env = dict(os.environ)
    env.update(OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
               OMPI_MCA_rmaps_base_oversubscribe="1", OMPI_MCA_mpi_yield_when_idle="1",
               OMP_NUM_THREADS="1")
    for name in ("OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "MV2_COMM_WORLD_SIZE"):
        env.pop(name, None)
    return env


def check_mpi_available() -> None:
    """A clear error when ``mpirun`` or mpi4py is missing."""
    if shutil.which("mpirun") is None:
        raise RuntimeError("mpi-consistency needs mpirun (Debian/Ubuntu: apt-get install openmpi-bin "
                           "libopenmpi-dev)")
    if importlib.util.find_spec("mpi4py") is None:
        raise RuntimeError("mpi-consistency needs mpi4py (pip install 'moorfsi[mpi]')")


def run_on(processes: int, case: Path, out: Path, timeout: float = 1800) -> float:
    """``moorfsi run case --out out`` under ``mpirun -n processes``; returns the wall time (s)."""
    command = [shutil.which("mpirun"), "-n", str(processes), sys.executable, "-m", "moorfsi.cli",
               "run", str(case), "--out", str(out)]
    start = time.perf_counter()
    done = subprocess.run(command, env=mpi_environment(), capture_output=True, text=True, timeout=timeout)
    if done.returncode != 0:
        raise RuntimeError(f"{' '.join(command)} failed ({done.returncode}):\n{done.stderr[-3000:]}")
    return time.perf_counter() - start


def read_columns(path: Path) -> dict[str, np.ndarray]:
    with open(path, newline="") as handle:
        rows = list(csv.reader(handle))
    header, values = rows[0], np.array(rows[1:], dtype=float)
    return {name: values[:, k] for k, name in enumerate(header)}


def relative_differences(serial_dir: Path, parallel_dir: Path, columns: dict[str, list[str]],
                         elevation_scale: float = 0.0) -> dict[str, float]:
    """Per compared column (``file:column``), max |parallel - serial| / scale, the scale the
    column's largest |serial| value, for free-surface elevations at least
    ``elevation_scale`` (m; the surface element size: an elevation a few steps into a run
    is microns, and the level set's solver tolerance is relative to the tank, not to it).
    Raises when the two runs wrote different times or row counts, or nan in other places
    (a gauge on a body's line has none; where both have nan the rows are skipped)."""
    out = {}
    for filename, names in columns.items():
        serial, parallel = read_columns(serial_dir / filename), read_columns(parallel_dir / filename)
        if len(serial["t_s"]) != len(parallel["t_s"]) or not np.array_equal(serial["t_s"], parallel["t_s"]):
            raise RuntimeError(f"{parallel_dir / filename}: other times or rows than the serial run's")
        for name in names:
            a, b = serial[name], parallel[name]
            if not np.array_equal(np.isnan(a), np.isnan(b)):
                raise RuntimeError(f"{parallel_dir / filename}: {name} is nan in other rows than the serial run's")
            a, b = a[~np.isnan(a)], b[~np.isnan(b)]
            if not len(a):
                raise RuntimeError(f"{serial_dir / filename}: {name} has no value (nan in every row)")
            scale = float(np.max(np.abs(a)))
            if name.startswith("elevation_"):
                scale = max(scale, elevation_scale)
            difference = float(np.max(np.abs(b - a)))
            out[f"{filename}:{name}"] = difference / scale if scale > 0 else difference
    return out


@validation_case("mpi-consistency", "Issue 16 item 5: coupled fluid-body runs (2D, CSS and ISS) and a 3D "
                 "tank on 1, 2 and 3 MPI processes: the same series to the solvers' tolerance")
def mpi_consistency(ctx: ValidationContext) -> dict[str, Metric]:
    check_mpi_available()
    names = QUICK_CASES if ctx.quick else tuple(CASES)
    rows, walls, worst = [], {}, 0.0
    for name in names:
        build_text, columns = CASES[name]
        folder = ctx.out_dir / name
        folder.mkdir(parents=True, exist_ok=True)
        case = folder / "case.toml"
        case.write_text(build_text(), encoding="utf-8")
        walls[(name, 1)] = run_on(1, case, folder / "processes_1")
        for processes in PROCESSES:
            walls[(name, processes)] = run_on(processes, case, folder / f"processes_{processes}")
            surface = tomllib.loads(case.read_text(encoding="utf-8"))["fluid"]["tank"]
            differences = relative_differences(folder / "processes_1", folder / f"processes_{processes}", columns,
                                               elevation_scale=surface.get("h_surface", surface["h_far"]))
            for column, value in differences.items():
                rows.append((name, processes, column, value))
                worst = max(worst, value)
    ctx.processes = max(PROCESSES)
    with open(ctx.out_dir / "differences.csv", "w", newline="") as handle:
        writer = csv.writer(handle)
        writer.writerow(["case", "processes", "column", "relative_difference"])
        writer.writerows([(n, p, c, f"{v:.3e}") for n, p, c, v in rows])
    lines = ["| case | processes | column | max \\|x_P - x_1\\| / max \\|x_1\\| |", "|---|---|---|---|"]
    lines += [f"| {n} | {p} | {c} | {v:.2e} |" for n, p, c, v in rows]
    ctx.note("Series of the distributed runs against the serial run (one process):\n\n" + "\n".join(lines))
    ctx.note("Wall times (s) on this machine: " + ", ".join(
        f"{n} on {p}: {w:.0f}" for (n, p), w in walls.items()) + ".  Rank 0 holds no elements, so 2 "
        "processes are one piece of mesh and 3 processes two; on a 2-core machine the distributed "
        "runs are slower than the serial one (the Krylov solves' reductions between oversubscribed "
        "processes): this case checks the answers, not the speed.")
    return {
        "max_rel_diff": Metric(worst, reference=0.0, source="the serial run of the same case",
                               goal=f"<= {TOLERANCE:g} (solver tolerance 1e-12, 10 written digits)",
                               met=worst <= TOLERANCE),
        "cases": Metric(list(names)),
        "process_counts": Metric([1, *PROCESSES]),
    }
