"""``moorfsi run`` for a case with ``[fluid]``: the two-phase tank, stepped with the CFL and
gravity-wave limits, gauges written as the run goes, VTK fields, a clean stop.

Under ``mpirun -n N`` every process runs this function on its piece of the mesh (all
gauge and volume evaluations are collective); only rank 0 writes files and prints.
VTK fields in parallel: NGSolve writes one piece per process holding elements
(``fields_proc1.vtu`` ...) and one ``fields.pvd`` collection that ParaView opens whole."""

from __future__ import annotations

import contextlib
import csv
import os
import shutil
from pathlib import Path

import numpy as np

from moorfsi.io.results import prepare_folder, pyplot, write_json


def run_fluid(case, case_path: Path, out_dir: Path, console) -> dict:
    """Run the ``[fluid]`` section on NGSolve's threads (``fluid.threads``; default all
    cores, one per process under ``mpirun``); returns a summary (also in ``fluid.json``)."""
    import ngsolve

    from moorfsi.fluid import parallel

    threads = case.fluid.threads or (1 if parallel.launched_size() > 1 else os.cpu_count() or 1)
    ngsolve.SetNumThreads(threads)
    with parallel.abort_on_error(), ngsolve.TaskManager():
        return _run_fluid(case, case_path, out_dir, console, threads)


def _run_fluid(case, case_path: Path, out_dir: Path, console, threads: int) -> dict:
    from rich.progress import BarColumn, Progress, TextColumn, TimeRemainingColumn

    from moorfsi.case.fluid import build_solver
    from moorfsi.fluid import parallel
    from moorfsi.fluid.probes import ElevationGauge, PointProbe
    from moorfsi.fluid.run import simulate

    fluid = case.fluid
    root = parallel.is_root()       # True in serial; rank 0 under mpirun
    out = Path(out_dir)
    if root:
        out = prepare_folder(out_dir)
        shutil.copyfile(case_path, out / "case.toml")
    with console.status("meshing and initialising the tank ...") if root else contextlib.nullcontext():
        solver = build_solver(fluid, case.waves, case.environment, base_dir=Path(case_path).parent)
    # (rank 0 made the folder before the mesh was distributed: the other ranks' VTK
    # pieces have somewhere to go)
    distributed = parallel.is_distributed(solver.mesh)
    tank = fluid.tank
    gauges = {}
    for k, point in enumerate(fluid.pressure_gauges):
        try:
            probe = PointProbe(solver.mesh, [point])
        except ValueError:
            raise ValueError(f"fluid.pressure_gauges.{k} = {point}: outside the tank") from None
        gauges[f"pressure_{k}_Pa"] = lambda s, probe=probe: probe(s.pressure)[0]
    if fluid.elevation_gauges:
        elevation = ElevationGauge(solver.mesh, fluid.elevation_gauges, -tank.depth + 1e-9,
                                   tank.height - tank.depth - 1e-9)
        for k, x in enumerate(fluid.elevation_gauges):
            gauges[f"elevation_{k}_m"] = lambda s, k=k: elevation(s.phi)[k]
    series_path = out / "gauges.csv"
    handle = series_path.open("w", newline="") if root else open(os.devnull, "w")
    writer = csv.writer(handle)
    writer.writerow(["t_s", "dt_s", "cfl", "water_volume_m3"] + list(gauges))
    with Progress(TextColumn("two-phase flow"), BarColumn(),
                  TextColumn("t = {task.completed:.4f} / {task.total:.4f} s"),
                  TextColumn("dt {task.fields[dt]:.2e} s  CFL {task.fields[cfl]:.2f}"),
                  TimeRemainingColumn(), console=console, disable=not root) as progress:
        task = progress.add_task("run", total=fluid.duration, dt=0.0, cfl=0.0)

        def report(t, dt, cfl):
            # written and flushed every step: a crash loses nothing already computed
            writer.writerow([f"{t:.10g}", f"{dt:.6g}", f"{cfl:.4g}",
                             f"{solver.water_volume():.12g}"]
                            + [f"{gauge(solver):.10g}" for gauge in gauges.values()])
            handle.flush()
            progress.update(task, completed=t, dt=dt, cfl=cfl)

        try:
            result = simulate(solver, fluid.duration, fluid.dt_max, cfl_max=fluid.cfl_max,
                              vtk_path=out / "fields" if fluid.output_every else None,
                              vtk_every=fluid.output_every, progress=report)
        finally:
            handle.close()
    volumes = np.asarray(result.water_volume)
    summary = {"case": case.name, "steps": len(result.time),
               "end_time_s": result.time[-1] if result.time else 0.0,
               "stopped_early": result.stopped_early,
               "water_volume_change_rel": float(abs(volumes[-1] / solver.target_volume - 1))
               if len(volumes) else 0.0, "threads_per_process": threads}
    if distributed:
        summary["mpi_processes"] = solver.mesh.comm.size
    if not root:
        return summary
    write_json(out / "fluid.json", summary)
    if gauges and result.time:
        data = np.loadtxt(series_path, delimiter=",", skiprows=1, ndmin=2)
        plt = pyplot()
        fig, axes = plt.subplots(len(gauges), 1, figsize=(8, 2.2 * len(gauges)), sharex=True,
                                 squeeze=False)
        for ax, (k, name) in zip(axes[:, 0], enumerate(gauges)):
            ax.plot(data[:, 0], data[:, 4 + k])
            ax.set_ylabel(name)
        axes[-1, 0].set_xlabel("t (s)")
        fig.tight_layout()
        fig.savefig(out / "gauges.png", dpi=110)
        plt.close(fig)
    if result.stopped_early:
        console.print(f"[red]stopped early[/red]: {result.stopped_early}")
    console.print(f"{summary['steps']} steps to t = {summary['end_time_s']:.6g} s; water volume "
                  f"change {summary['water_volume_change_rel']:.2e}; wrote {series_path}")
    return summary
