"""``moorfsi run`` for a case with ``[fluid]``: the two-phase tank, stepped with the CFL and
gravity-wave limits, a row of ``gauges.csv`` per step, VTK fields every
``fluid.output_every`` steps.  With ``[[fluid.bodies]]`` the step is the coupled CSS step
(moorfsi.coupling) and each step also writes a row of ``motions.csv``: each body's pose,
velocity, fluid load, added mass in use and the worst element of the moved mesh.

Under ``mpirun -n N`` every process runs this on its piece of the mesh (gauge and volume
evaluations are collective); only rank 0 writes the series, run.json and plots, and every
rank writes its own part of each checkpoint (``checkpoint-NNNNNN.rankK.npz``), so a resume
needs the same number of processes.  VTK fields in parallel: NGSolve writes one piece per
process holding elements and one ``.pvd`` collection that ParaView opens whole; a resumed
run writes its fields as a new collection (``fields_resumed_K``)."""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np

from moorfsi.build import build_coupling, build_fluid_solver
from moorfsi.build.fluid import body_position
from moorfsi.fluid.twophase import FluidDivergenceError
from moorfsi.io.series import read_series
from moorfsi.io.results import pyplot, write_json

#: the smallest time step (s) before a run is declared diverged
DT_MIN = 1e-7
#: per body in motions.csv: CoG surge and heave from where it was meshed (m), pitch (deg),
#: their rates, the fluid's load (N/m, N m/m, about the CoG) and the added mass in use
MOTION_COLUMNS = ("surge_m", "heave_m", "pitch_deg", "surge_velocity_m_s", "heave_velocity_m_s",
                  "pitch_rate_deg_s", "force_x_N", "force_z_N", "moment_y_Nm",
                  "added_mass_surge_kg", "added_mass_heave_kg", "added_mass_pitch_kgm2")
#: a 3D tank's body adds its other three DOFs (N and N m, not per metre there); the roll,
#: pitch and yaw columns are the rotation vector's components
MOTION_COLUMNS_3D = ("sway_m", "roll_deg", "yaw_deg", "sway_velocity_m_s", "roll_rate_deg_s",
                     "yaw_rate_deg_s", "force_y_N", "moment_x_Nm", "moment_z_Nm",
                     "added_mass_sway_kg", "added_mass_roll_kgm2", "added_mass_yaw_kgm2")


class FluidRun:
    """A simulation of ``moorfsi.runs.driver``: the TwoPhaseSolver of the case with its
    gauges."""

    def __init__(self, case, base_dir: Path, threads: int):
        from moorfsi.fluid import parallel
        from moorfsi.fluid.probes import ElevationGauge, PointProbe

        fluid = case.fluid
        self.case, self.fluid, self.threads = case, fluid, threads
        self.duration = fluid.duration
        if fluid.bodies:
            self.coupling = build_coupling(fluid, case.waves, case.environment, base_dir=base_dir, case=case)
            self.solver = solver = self.coupling.fluid
        else:
            self.coupling = None
            self.solver = solver = build_fluid_solver(fluid, case.waves, case.environment,
                                                      base_dir=base_dir)
        self.distributed = parallel.is_distributed(solver.mesh)
        tank = fluid.tank
        # on an ALE mesh the gauges find their points on the moved mesh at every step
        motion = getattr(self.coupling, "mesh_motion", None)
        deformation = None if motion is None else motion.deformation
        self.gauges = {}
        for k, point in enumerate(fluid.pressure_gauges):
            try:
                probe = PointProbe(solver.mesh, [point], deformation=deformation)
            except ValueError:
                raise ValueError(f"fluid.pressure_gauges.{k} = {point}: outside the tank") from None
            self.gauges[f"pressure_{k}_Pa"] = lambda s, probe=probe: probe(s.pressure)[0]
        if fluid.elevation_gauges:
            # a 3D tank's gauges stand on its centre line, y = width / 2
            positions = (fluid.elevation_gauges if solver.dim == 2 else
                         [(x, tank.width / 2) for x in fluid.elevation_gauges])
            elevation = ElevationGauge(solver.mesh, positions, -tank.depth + 1e-9,
                                       tank.height - tank.depth - 1e-9, deformation=deformation)
            # one evaluation per step for all the gauges' columns (a moving mesh's gauge
            # locates its points again on every call)
            last = {"step": None, "values": None}

            def elevation_at(s, k):
                if last["step"] != s.step_count:
                    last["step"], last["values"] = s.step_count, elevation(s.phi)
                return last["values"][k]

            for k, _ in enumerate(fluid.elevation_gauges):
                self.gauges[f"elevation_{k}_m"] = lambda s, k=k: elevation_at(s, k)
        self.series = {"gauges.csv": ["t_s", "dt_s", "cfl", "water_volume_m3"] + list(self.gauges)}
        if self.coupling is not None:
            columns = ["t_s"]
            for body in fluid.bodies:
                columns += [f"{body.name}_{key}" for key in MOTION_COLUMNS]
                if solver.dim == 3:
                    columns += [f"{body.name}_{key}" for key in MOTION_COLUMNS_3D]
            self.series["motions.csv"] = columns + ["min_volume_ratio", "max_inverse_mean_ratio",
                                                    "inverted_elements"] + [
                f"line_{name}_fairlead_tension_N" for name, _ in self.coupling.fairlead_joints]
        self.vtk = None
        self.resumed = 0
        self.vtk_path = None
        self.last_volume = None

    @property
    def time(self) -> float:
        """The run's time (s): the bodies' under ISS, whose fluid is half a step behind."""
        return float(self.solver.time if self.coupling is None else self.coupling.time)

    def attach(self, out: Path, console) -> None:
        self.console = console
        if self.fluid.output_every:
            self.vtk_path = Path(out) / "fields"

    def _open_vtk(self):
        import ngsolve

        s = self.solver
        name = self.vtk_path if not self.resumed else self.vtk_path.with_name(f"fields_resumed_{self.resumed}")
        self.vtk = ngsolve.VTKOutput(s.mesh, coefs=[s.velocity, s.pressure, s.phi],
                                     names=["velocity", "pressure", "phi"], filename=str(name),
                                     subdivision=1)
        self.vtk.Do(time=s.time)

    def steps(self):
        from moorfsi.fluid.run import stable_time_step

        fluid, solver = self.fluid, self.solver
        if self.vtk_path is not None:
            self._open_vtk()
        def limit(s):
            dt = stable_time_step(s, fluid.dt_max, fluid.cfl_max, fluid.gravity_wave_omega_dt)
            if dt < DT_MIN and s.time + dt < fluid.duration - 1e-12:
                raise FluidDivergenceError(
                    f"time step {dt:.3g} s below {DT_MIN:.3g} s at t = {s.time:.6g} s",
                    state=s.snapshot(), time=s.time,
                    diagnosis="the velocity grew until the CFL limit collapsed the step")
            return dt

        console = getattr(self, "console", None)
        compiling = solver.realcompile      # the forms are built (compiled) by this process's first step
        if compiling and console is not None:
            from moorfsi.fluid import compile_cache

            compile_cache.clear_log()
            console.print("compiling the forms to C++ before the first step: 1-3 minutes the "
                          "first time; later runs load them from the cache "
                          f"({compile_cache.cache_root() / 'forms'}) in seconds ...")
        start = time.perf_counter()
        stepper = (solver.steps(limit, fluid.duration) if self.coupling is None else
                   self.coupling.steps(lambda c: limit(c.fluid), fluid.duration))
        for info in stepper:
            rows = {}
            if self.coupling is not None:
                rows["motions.csv"] = [self._motion_row(info)]
                info = info.fluid
            if compiling and console is not None:
                stats = compile_cache.statistics()
                console.print(f"forms ready and first step done in {time.perf_counter() - start:.1f} s "
                              f"({stats['hit']} of {stats['hit'] + stats['miss']} compiled forms "
                              "from the cache)")
                compiling = False
            self.last_volume = info.water_volume
            # t, gauges 10 digits; the volume 12 (its changes are small); dt 6, CFL 4.  The
            # volume is the mass correction's integral of the new phi (over the smoothing band
            # plus the all-water elements: the whole-mesh integral to roundoff, at a tenth of
            # its cost; a whole-mesh integral here was 13 % of a coupled step)
            row = [f"{info.time:.10g}", f"{info.dt:.6g}", f"{info.cfl:.4g}",
                   f"{info.water_volume:.12g}"]
            row += [f"{gauge(solver):.10g}" for gauge in self.gauges.values()]
            if self.vtk is not None and fluid.output_every and solver.step_count % fluid.output_every == 0:
                self.vtk.Do(time=solver.time)
            rows["gauges.csv"] = [row]
            yield rows
        if self.vtk is not None:
            self.vtk.Do(time=solver.time)

    def _motion_row(self, state) -> list[str]:
        import math

        from moorfsi import rotations

        row = [f"{state.time:.10g}"]
        for body in self.fluid.bodies:
            rigid = self.coupling.multibody.body(body.name)
            meshed = body_position(body.centre_of_gravity or body.centre)
            angles = rotations.to_rotation_vector(rigid.orientation)
            omega = rigid.rotation() @ rigid.angular_velocity_body
            load = state.loads[body.name]
            added = state.added_mass_diagonal.get(body.name, np.zeros(6))
            values = [rigid.position[0] - meshed[0], rigid.position[2] - meshed[2], math.degrees(angles[1]),
                      rigid.velocity[0], rigid.velocity[2], math.degrees(omega[1]),
                      load[0], load[2], load[4], added[0], added[2], added[4]]
            if self.solver.dim == 3:
                values += [rigid.position[1] - meshed[1], math.degrees(angles[0]), math.degrees(angles[2]),
                           rigid.velocity[1], math.degrees(omega[0]), math.degrees(omega[2]),
                           load[1], load[3], load[5], added[1], added[3], added[5]]
            row += [f"{value:.10g}" for value in values]
        quality = state.mesh_quality or {"min_volume_ratio": 1.0, "max_inverse_mean_ratio": 1.0,
                                         "inverted_elements": 0}
        tensions = [f"{np.linalg.norm(joint.reaction):.10g}" for _, joint in self.coupling.fairlead_joints]
        return row + [f"{quality['min_volume_ratio']:.6g}", f"{quality['max_inverse_mean_ratio']:.6g}",
                      str(quality["inverted_elements"])] + tensions

    def _plot_motions(self, out: Path, plt) -> None:
        motions = read_series(out / "motions.csv")
        if not len(motions):
            return
        columns = self.series["motions.csv"]
        fig, axes = plt.subplots(3, 1, figsize=(8, 6.6), sharex=True)
        for body in self.fluid.bodies:
            for ax, key, label in zip(axes, ("heave_m", "pitch_deg", "force_z_N"),
                                      ("heave (m)", "pitch (deg)", "fluid force z (N/m)")):
                ax.plot(motions[:, 0], motions[:, columns.index(f"{body.name}_{key}")], label=body.name)
                ax.set_ylabel(label)
        axes[0].legend(fontsize=8)
        axes[-1].set_xlabel("t (s)")
        fig.tight_layout()
        fig.savefig(out / "motions.png", dpi=110)
        plt.close(fig)

    def snapshot(self) -> dict:
        state = self.solver.snapshot() if self.coupling is None else self.coupling.snapshot()
        return {"solver": state, "resumed": self.resumed,
                "last_volume": np.nan if self.last_volume is None else self.last_volume}

    def restore(self, state: dict) -> None:
        if self.coupling is None:
            self.solver.restore(state["solver"])
        else:
            self.coupling.restore(state["solver"])
        self.resumed = int(state["resumed"]) + 1
        self.last_volume = None if np.isnan(state["last_volume"]) else float(state["last_volume"])

    def finish(self, out: Path, console) -> dict:
        data = read_series(out / "gauges.csv")
        summary = {"case": self.case.name, "steps": int(self.solver.step_count),
                   "end_time_s": float(data[-1, 0]) if len(data) else 0.0,
                   "stopped_early": None,
                   "water_volume_change_rel": float(abs(self.last_volume / self.solver.target_volume - 1))
                   if self.last_volume is not None else 0.0, "threads_per_process": self.threads,
                   "threads_reason": getattr(self, "threads_reason", None)}
        if self.distributed:
            summary["mpi_processes"] = self.solver.mesh.comm.size
        if self.coupling is not None and getattr(self.coupling, "fairlead_joints", None):
            from moorfsi.runs.moored_body import line_failures

            summary["line_failures"] = line_failures(self.coupling.multibody)
        write_json(out / "fluid.json", summary)
        if self.gauges and len(data):
            plt = pyplot()
            fig, axes = plt.subplots(len(self.gauges), 1, figsize=(8, 2.2 * len(self.gauges)),
                                     sharex=True, squeeze=False)
            for ax, (k, name) in zip(axes[:, 0], enumerate(self.gauges)):
                ax.plot(data[:, 0], data[:, 4 + k])
                ax.set_ylabel(name)
            axes[-1, 0].set_xlabel("t (s)")
            fig.tight_layout()
            fig.savefig(out / "gauges.png", dpi=110)
            plt.close(fig)
        if self.coupling is not None:
            self._plot_motions(out, plt if (self.gauges and len(data)) else pyplot())
        if console is not None:
            console.print(f"{summary['steps']} steps to t = {summary['end_time_s']:.6g} s; water "
                          f"volume change {summary['water_volume_change_rel']:.2e}; wrote "
                          f"{out / 'gauges.csv'}")
            from moorfsi.runs.moored_body import failure_text

            for failure in summary.get("line_failures", []):
                console.print(failure_text(failure))
        return summary
