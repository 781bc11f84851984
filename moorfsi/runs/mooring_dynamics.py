"""``moorfsi run`` for a case with ``[dynamics]`` and prescribed body motion: every ANCF
line's fairlead follows the body, the lines step together from one output time to the
next, and each output row is appended to ``fairlead_tension.csv`` (and
``anchor_tension.csv``) as the run goes; a VTK polyline per line every few outputs."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from moorfsi.build import body_pose_function, build_cable, seabed_contact_period
from moorfsi.io.series import read_series
from moorfsi.io.results import pyplot, write_json
from moorfsi.mooring.cable import PrescribedMotion, catenary_state
from moorfsi.mooring.dynamics import (CableSimulation, solve_static, write_vtk_frame,
                                      write_vtk_series_index)
from moorfsi.mooring.system import rotation_matrix

#: about this many VTK frames per line over a run
VTK_FRAMES = 200


class MooringDynamicsRun:
    """The lines of a ``[dynamics]`` case with prescribed body motion (a simulation of
    ``moorfsi.runs.driver``)."""

    def __init__(self, case, base_dir=None):
        dyn = case.dynamics
        self.case = case
        self.duration = dyn.duration
        self.output_interval = dyn.output_interval or dyn.time_step
        count = int(round(dyn.duration / self.output_interval))
        self.output_times = np.linspace(0.0, dyn.duration, count + 1)
        self.warnings = []
        contact_period = seabed_contact_period(case)
        if dyn.time_step > contact_period / 3:
            self.warnings.append(
                f"dynamics.time_step = {dyn.time_step} s is more than a third of the seabed "
                f"contact period {contact_period:.3g} s (2 pi sqrt(m'/(k d))): lines that slap "
                f"the seabed may end in a wrong state; use at most {contact_period / 3:.3g} s "
                "or a softer seabed_stiffness")
        failing = [spec.name for spec in case.mooring.lines if spec.can_fail]
        if failing:
            raise ValueError(f"[[mooring.lines]] {failing}: breaking_load / failure_time need a "
                             "moored body ([body] with mass and inertia, [[bodies]] or "
                             "[fluid.bodies]); a run with a prescribed fairlead motion does not "
                             "release lines")
        pose = body_pose_function(case)
        self.names = [spec.name for spec in case.mooring.lines]
        self.simulations = {}
        wave = None
        if case.waves is not None:
            from moorfsi.build.waves import build_wave

            wave = build_wave(case.waves, case.environment.depth, case.environment.gravity,
                              base_dir)
        for spec in case.mooring.lines:
            cable = build_cable(case, spec, wave)
            anchor = np.array(spec.anchor, dtype=float)
            fairlead_body = np.array(spec.fairlead, dtype=float)

            def fairlead_at(t, fairlead_body=fairlead_body):
                p = pose(t)
                return p[:3] + rotation_matrix(*p[3:]) @ fairlead_body

            cable.fix_node(0, anchor)
            cable.fix_node(-1, fairlead_at(0.0))
            q0, _ = catenary_state(cable, anchor, fairlead_at(0.0))
            q, _ = solve_static(cable, q0)
            cable.prescribe_node(-1, PrescribedMotion.from_function(fairlead_at))
            self.simulations[spec.name] = CableSimulation(cable, q, step=dyn.time_step,
                                                          keep_history=False)
        self.output_every = max(1, round(self.output_interval / dyn.time_step))
        self.vtk_every = max(1, round((dyn.duration / dyn.time_step / self.output_every + 1) / VTK_FRAMES))
        self.extrema = None   # (static, max, min fairlead; max anchor tension) x lines, N
        self.samples = {}     # per line: the last two samples (t, fairlead, anchor tension)
        self.output_index = 0
        self.series = {"fairlead_tension.csv": ["t_s"] + [f"fairlead_tension_{n}_N" for n in self.names],
                       "anchor_tension.csv": ["t_s"] + [f"anchor_tension_{n}_N" for n in self.names]}
        self.vtk_dir = None

    @property
    def time(self) -> float:
        return float(self.output_times[self.output_index])

    def _sample(self, name):
        """(t, fairlead tension, anchor tension) of line ``name`` now; a VTK frame every
        ``vtk_every`` samples."""
        sim = self.simulations[name]
        index = sim._steps // self.output_every
        if self.vtk_dir is not None and index % self.vtk_every == 0:
            write_vtk_frame(self.vtk_dir / f"line_{name}_{index:05d}.vtk",
                            sim.cable.positions(sim.state.q), sim.cable.tension(sim.state.q),
                            f"line_{name} t={sim.state.t:.6f}")
        return np.array([sim.state.t, np.linalg.norm(sim.fairlead_force),
                         np.linalg.norm(sim.anchor_force)])

    def steps(self):
        """Each line steps on its own (a step that fails is retried with half the step, so a
        line's times may leave the output grid); a sample every ``output_every`` steps, and
        each output time's row interpolated linearly between the samples around it."""
        if self.output_index == 0:
            for name in self.names:
                self.samples[name] = np.stack([self._sample(name)] * 2)
        generators = {name: sim.steps(self.duration) for name, sim in self.simulations.items()}
        if self.output_index == 0:
            yield self._rows()
        while self.output_index < len(self.output_times) - 1:
            t_next = self.output_times[self.output_index + 1]
            for name, sim in self.simulations.items():
                samples = self.samples[name]
                while samples[1, 0] < t_next and next(generators[name], None) is not None:
                    if sim._steps % self.output_every == 0:
                        samples[0] = samples[1]
                        samples[1] = self._sample(name)
            self.output_index += 1
            yield self._rows()

    def _rows(self):
        t = self.time
        values = []
        for column in (1, 2):
            values.append([t] + [float(np.interp(t, self.samples[n][:, 0], self.samples[n][:, column]))
                                 for n in self.names])
        fairlead, anchor = np.array(values[0][1:]), np.array(values[1][1:])
        if self.output_index == 0:
            self.extrema = np.stack([fairlead, fairlead, fairlead, anchor])
        # exact (unrounded) static, max and min fairlead and max anchor tension, N
        self.extrema[1] = np.maximum(self.extrema[1], fairlead)
        self.extrema[2] = np.minimum(self.extrema[2], fairlead)
        self.extrema[3] = np.maximum(self.extrema[3], anchor)
        return {"fairlead_tension.csv": [values[0]], "anchor_tension.csv": [values[1]]}

    def snapshot(self) -> dict:
        return {"output_index": self.output_index, "extrema": self.extrema.copy(),
                "samples": {name: self.samples[name].copy() for name in self.names},
                "lines": {name: sim.snapshot() for name, sim in self.simulations.items()}}

    def restore(self, state: dict) -> None:
        self.output_index = int(state["output_index"])
        self.extrema = np.array(state["extrema"], dtype=float)
        for name, sim in self.simulations.items():
            sim.restore(state["lines"][name])
            self.samples[name] = np.array(state["samples"][name], dtype=float)

    def finish(self, out: Path, console) -> dict:
        """dynamics.json, the tension plot and the VTK series index (from the CSV files)."""
        fairlead = read_series(out / "fairlead_tension.csv")
        summary = {"case": self.case.name, "lines": {}, "warnings": self.warnings}
        for k, name in enumerate(self.names):
            static, highest, lowest, anchor_highest = self.extrema[:, k]
            summary["lines"][name] = {
                "static_fairlead_tension_N": float(static),
                "max_fairlead_tension_N": float(highest),
                "min_fairlead_tension_N": float(lowest),
                "max_anchor_tension_N": float(anchor_highest),
                "energy": self.simulations[name].energy_report(),
            }
        write_json(out / "dynamics.json", summary)
        if self.vtk_dir is not None:
            for name in self.names:
                files = [{"name": path.name, "time": _vtk_time(path)}
                         for path in sorted(self.vtk_dir.glob(f"line_{name}_[0-9]*.vtk"))]
                write_vtk_series_index(self.vtk_dir, f"line_{name}", files)
        plt = pyplot()
        fig, ax = plt.subplots(figsize=(8, 4))
        for k, name in enumerate(self.names):
            ax.plot(fairlead[:, 0], fairlead[:, 1 + k], label=f"line {name}")
        ax.set_xlabel("t (s)")
        ax.set_ylabel("fairlead tension (N)")
        ax.set_title(f"{self.case.name}: ANCF mooring dynamics")
        ax.legend()
        fig.tight_layout()
        fig.savefig(out / "fairlead_tension.png", dpi=110)
        plt.close(fig)
        if console is not None:
            for name, line in summary["lines"].items():
                console.print(f"line {name}: static {line['static_fairlead_tension_N']:.6g} N, "
                              f"range {line['min_fairlead_tension_N']:.6g} .. "
                              f"{line['max_fairlead_tension_N']:.6g} N")
            console.print(f"wrote {out / 'fairlead_tension.csv'}, {out / 'fairlead_tension.png'}, "
                          f"{out / 'vtk'}")
        return summary

    def attach(self, out: Path, console) -> None:
        """Where VTK frames go; print the warnings once."""
        self.vtk_dir = Path(out) / "vtk"
        self.vtk_dir.mkdir(parents=True, exist_ok=True)
        if console is not None:
            for warning in self.warnings:
                console.print(f"[yellow]warning[/yellow]: {warning}")


def _vtk_time(path: Path) -> float:
    """The time (s) in a frame's title line (``line_NAME t=...``)."""
    title = path.read_text().split("\n", 2)[1]
    return float(title.rsplit("t=", 1)[1])
