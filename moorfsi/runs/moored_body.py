"""``moorfsi run`` for free moored bodies: the single ``[body]`` (its reference point's six
DOFs in columns ``surge`` .. ``yaw``) or the ``[[bodies]]`` of a case (columns
``<body>_surge`` .. ``<body>_yaw`` for each), their hydrostatics, joints and ANCF lines
stepped as one implicit multibody system.  Each step appends the DOFs and the fairlead
tensions to ``body_motion.csv``; the plot and ``moored_body.json`` (with, for
``[[joints]]``, the largest joint gap and hinge misalignment of the run) are made at the
end."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from moorfsi.build import build_moored_body, build_multibody
from moorfsi.hydro.cummins import LOAD_PARTS
from moorfsi.io.series import read_series
from moorfsi.io.results import pyplot, write_json
from moorfsi.mooring.system import DOF_NAMES


def line_failures(system) -> list[dict]:
    """The mooring lines released in a run (``MultibodySystem.failures`` of the joints
    named "line <name> <end>"): line, end, time (s), tension (N) when released, cause."""
    found = []
    for failure in system.failures():
        prefix, _, end = (failure["name"] or "").rpartition(" ")
        if prefix.startswith("line ") and end in ("fairlead", "anchor"):
            found.append({"line": prefix[len("line "):], "end": end,
                          **{key: value for key, value in failure.items() if key != "name"}})
    return found


def failure_text(failure: dict) -> str:
    reason = (f"tension {failure['tension_N']:.4g} N > breaking load {failure['breaking_load_N']:.4g} N"
              if failure["cause"] == "breaking_load" else
              f"failure_time {failure['failure_time_s']:.4g} s; tension then {failure['tension_N']:.4g} N")
    return f"line {failure['line']}: its {failure['end']} let go at t = {failure['time_s']:.6g} s ({reason})"


class MooredBodyRun:
    """A simulation of ``moorfsi.runs.driver``: the multibody model of the case, stepped
    by ``dynamics.time_step`` (backward Euler, L-stable: unlike the generalised-alpha cable
    runs, steps longer than the seabed contact period damp the contact out)."""

    def __init__(self, case, base_dir=None, log=None):
        dyn = case.dynamics
        self.case = case
        self.duration = dyn.duration
        self.time_step = dyn.time_step
        self.n_steps = int(round(dyn.duration / dyn.time_step))
        self.multibody = bool(case.bodies)
        self.model = (build_multibody(case, base_dir, log) if self.multibody
                      else build_moored_body(case, base_dir, log))
        self.hydro = self.model.hydro
        self.body_names = list(self.model.bodies)
        self.names = [name for name, _ in self.model.line_joints]
        self.joint_names = list(self.model.joints)
        self.step_index = 0
        self.extrema = None
        #: per joint, the largest gap (m) and hinge misalignment (rad) so far
        self.joint_extrema = np.zeros((len(self.joint_names), 2))
        dofs = ([f"{body}_{dof}" for body in self.body_names for dof in DOF_NAMES]
                if self.multibody else list(DOF_NAMES))
        self.series = {"body_motion.csv": ["t_s"] + dofs
                       + [f"fairlead_tension_{n}_N" for n in self.names]}
        if self.hydro is not None:
            self.series["potential_loads.csv"] = (
                ["t_s"] + [f"{prefix}{part}_{dof}" for prefix in self._load_prefixes()
                           for part in LOAD_PARTS for dof in DOF_NAMES])

    @property
    def time(self) -> float:
        return float(self.model.system.time)

    def _row(self, tensions):
        poses = [value for body in self.body_names for value in self.model.reference_pose(body)]
        return [self.time] + poses + list(tensions)

    def _track_joints(self):
        for k, name in enumerate(self.joint_names):
            misalignment = (self.model.hinge_misalignment(name)
                            if hasattr(self.model.joints[name], "misalignment") else 0.0)
            self.joint_extrema[k] = np.fmax(self.joint_extrema[k],
                                            [self.model.joint_gap(name), misalignment])

    def _track(self, row):
        """Keep the exact final row and the pose and tension extrema for the summary."""
        row = np.array(row, dtype=float)
        if self.extrema is None:
            self.extrema = np.stack([row, row, row])    # final, min, max
        self.extrema[0] = row
        self.extrema[1] = np.fmin(self.extrema[1], row)
        self.extrema[2] = np.fmax(self.extrema[2], row)
        return row.tolist()

    def _load_prefixes(self):
        """'' for the single [body]; 'name_' per body of a shared potential-flow model."""
        names = getattr(self.hydro, "body_names", None)
        return [""] if names is None else [f"{name}_" for name in names]

    def _loads_row(self):
        names = getattr(self.hydro, "body_names", None)
        lasts = [self.hydro.last] if names is None else [self.hydro.last[n] for n in names]
        return [[self.time] + [float(v) for last in lasts for part in LOAD_PARTS for v in last[part]]]

    def steps(self):
        system = self.model.system
        body = next(iter(self.model.bodies.values()))
        if self.step_index == 0:
            # joint reactions exist after the first step
            rows = {"body_motion.csv": [self._track(self._row([np.nan] * len(self.names)))]}
            if self.hydro is not None:
                self.hydro.record(body)          # the velocity at t = 0
                rows["potential_loads.csv"] = [[0.0] + [0.0] * (6 * len(LOAD_PARTS)
                                                                 * len(self._load_prefixes()))]
            yield rows
        while self.step_index < self.n_steps:
            system.step(self.time_step)
            self.step_index += 1
            self._track_joints()
            rows = {"body_motion.csv": [self._track(self._row(self.model.fairlead_tensions()))]}
            if self.hydro is not None:
                rows["potential_loads.csv"] = self._loads_row()   # loads of this step
                self.hydro.record(body)
            yield rows

    def snapshot(self) -> dict:
        state = {"step_index": self.step_index, "system": self.model.system.snapshot(),
                 "extrema": self.extrema.copy()}
        if self.joint_names:
            state["joint_extrema"] = self.joint_extrema.copy()
        if self.hydro is not None:
            state["hydro"] = self.hydro.snapshot()
        return state

    def restore(self, state: dict) -> None:
        self.step_index = int(state["step_index"])
        self.extrema = np.array(state["extrema"], dtype=float)
        self.model.system.restore(state["system"])
        if self.joint_names:
            self.joint_extrema = np.array(state["joint_extrema"], dtype=float)
        if self.hydro is not None:
            self.hydro.restore(state["hydro"])

    def attach(self, out: Path, console) -> None:
        pass

    def finish(self, out: Path, console) -> dict:
        data = read_series(out / "body_motion.csv")
        n = 6 * len(self.body_names)
        time, poses, tension = data[:, 0], data[:, 1:1 + n], data[:, 1 + n:]
        final, lowest, highest = self.extrema      # exact values (the CSV has 10 digits)
        if self.multibody:
            def per_body(row):
                return {body: row[1 + 6 * k:7 + 6 * k] for k, body in enumerate(self.body_names)}
        else:
            def per_body(row):
                return row[1:7]
        summary = {"case": self.case.name, "final_pose": per_body(final),
                   "pose_min": per_body(lowest), "pose_max": per_body(highest),
                   "fairlead_tension_max_N": dict(zip(self.names, highest[1 + n:])),
                   "fairlead_tension_final_N": dict(zip(self.names, final[1 + n:]))}
        if self.joint_names:
            summary["joint_gap_max_m"] = dict(zip(self.joint_names, self.joint_extrema[:, 0]))
            summary["hinge_misalignment_max_rad"] = {
                name: value for name, value in zip(self.joint_names, self.joint_extrema[:, 1])
                if hasattr(self.model.joints[name], "misalignment")}
        summary["line_failures"] = line_failures(self.model.system)
        write_json(out / "moored_body.json", summary)
        plt = pyplot()
        fig, axes = plt.subplots(3, 1, figsize=(8, 7), sharex=True)
        for k, body in enumerate(self.body_names):
            pose = poses[:, 6 * k:6 * k + 6]
            prefix = f"{body} " if self.multibody else ""
            for i, name in ((0, "surge"), (2, "heave")):
                axes[0].plot(time, pose[:, i], label=f"{prefix}{name} (m)")
            axes[1].plot(time, np.degrees(pose[:, 4]), label=f"{prefix}pitch (deg)")
            axes[1].plot(time, np.degrees(pose[:, 3]), label=f"{prefix}roll (deg)")
        axes[0].legend()
        axes[1].legend()
        for j, name in enumerate(self.names):
            axes[2].plot(time, tension[:, j], label=f"line {name}")
        axes[2].set_ylabel("fairlead tension (N)")
        axes[2].set_xlabel("t (s)")
        if self.names:
            axes[2].legend()
        else:
            axes[2].text(0.5, 0.5, "no mooring lines", ha="center", va="center",
                         transform=axes[2].transAxes)
        fig.suptitle(f"{self.case.name}: moored " + ("bodies" if self.multibody else "body"))
        fig.tight_layout()
        fig.savefig(out / "moored_body.png", dpi=110)
        plt.close(fig)
        if console is not None:
            for k, body in enumerate(self.body_names):
                label = f"final pose of {body}: " if self.multibody else "final pose: "
                console.print(label + ", ".join(f"{name} {v:.5g}" for name, v
                                                in zip(DOF_NAMES, poses[-1, 6 * k:6 * k + 6])))
            for failure in summary["line_failures"]:
                console.print(failure_text(failure))
            console.print(f"wrote {out / 'body_motion.csv'}, {out / 'moored_body.png'}")
        return summary
