"""``moorfsi run`` for a free moored body: the rigid body, its linear hydrostatics and its
ANCF lines stepped as one implicit multibody system.  Each step appends the six DOFs of the
reference point and the fairlead tensions to ``body_motion.csv``; the plot and
``moored_body.json`` are made from that file at the end."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from moorfsi.build import build_moored_body
from moorfsi.io.results import pyplot, write_json
from moorfsi.mooring.system import DOF_NAMES


class MooredBodyRun:
    """A simulation of ``moorfsi.runs.driver``: the multibody model of the case, stepped
    by ``dynamics.time_step`` (backward Euler, L-stable: unlike the generalised-alpha cable
    runs, steps longer than the seabed contact period damp the contact out)."""

    def __init__(self, case):
        dyn = case.dynamics
        self.case = case
        self.duration = dyn.duration
        self.time_step = dyn.time_step
        self.n_steps = int(round(dyn.duration / dyn.time_step))
        self.model = build_moored_body(case)
        self.body_name = next(iter(self.model.bodies))
        self.names = [name for name, _ in self.model.line_joints]
        self.step_index = 0
        self.extrema = None
        self.series = {"body_motion.csv": ["t_s"] + list(DOF_NAMES)
                       + [f"fairlead_tension_{n}_N" for n in self.names]}

    @property
    def time(self) -> float:
        return float(self.model.system.time)

    def _row(self, tensions):
        return [self.time] + list(self.model.reference_pose(self.body_name)) + list(tensions)

    def _track(self, row):
        """Keep the exact final row and the pose and tension extrema for the summary."""
        row = np.array(row, dtype=float)
        if self.extrema is None:
            self.extrema = np.stack([row, row, row])    # final, min, max
        self.extrema[0] = row
        self.extrema[1] = np.fmin(self.extrema[1], row)
        self.extrema[2] = np.fmax(self.extrema[2], row)
        return row.tolist()

    def steps(self):
        system = self.model.system
        if self.step_index == 0:
            # joint reactions exist after the first step
            yield {"body_motion.csv": [self._track(self._row([np.nan] * len(self.names)))]}
        while self.step_index < self.n_steps:
            system.step(self.time_step)
            self.step_index += 1
            yield {"body_motion.csv": [self._track(self._row(self.model.fairlead_tensions()))]}

    def snapshot(self) -> dict:
        return {"step_index": self.step_index, "system": self.model.system.snapshot(),
                "extrema": self.extrema.copy()}

    def restore(self, state: dict) -> None:
        self.step_index = int(state["step_index"])
        self.extrema = np.array(state["extrema"], dtype=float)
        self.model.system.restore(state["system"])

    def attach(self, out: Path, console) -> None:
        pass

    def finish(self, out: Path, console) -> dict:
        data = np.loadtxt(out / "body_motion.csv", delimiter=",", skiprows=1, ndmin=2)
        time, pose, tension = data[:, 0], data[:, 1:7], data[:, 7:]
        final, lowest, highest = self.extrema      # exact values (the CSV has 10 digits)
        summary = {"case": self.case.name, "final_pose": final[1:7],
                   "pose_min": lowest[1:7], "pose_max": highest[1:7],
                   "fairlead_tension_max_N": dict(zip(self.names, highest[7:])),
                   "fairlead_tension_final_N": dict(zip(self.names, final[7:]))}
        write_json(out / "moored_body.json", summary)
        plt = pyplot()
        fig, axes = plt.subplots(3, 1, figsize=(8, 7), sharex=True)
        for i, name in ((0, "surge"), (2, "heave")):
            axes[0].plot(time, pose[:, i], label=f"{name} (m)")
        axes[0].legend()
        axes[1].plot(time, np.degrees(pose[:, 4]), label="pitch (deg)")
        axes[1].plot(time, np.degrees(pose[:, 3]), label="roll (deg)")
        axes[1].legend()
        for j, name in enumerate(self.names):
            axes[2].plot(time, tension[:, j], label=f"line {name}")
        axes[2].set_ylabel("fairlead tension (N)")
        axes[2].set_xlabel("t (s)")
        axes[2].legend()
        fig.suptitle(f"{self.case.name}: moored body")
        fig.tight_layout()
        fig.savefig(out / "moored_body.png", dpi=110)
        plt.close(fig)
        if console is not None:
            console.print("final pose: " + ", ".join(f"{n} {v:.5g}" for n, v in zip(DOF_NAMES, pose[-1])))
            console.print(f"wrote {out / 'body_motion.csv'}, {out / 'moored_body.png'}")
        return summary
