"""``moorfsi run FILE.dat``: a MoorDyn v2 input file, its statics and (with ``TMax``) the
ANCF dynamics of every line through the run driver (series written as they go,
checkpoints, resume, a clean stop on SIGINT/SIGTERM)."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from moorfsi.io.series import read_series
from moorfsi.io.results import pyplot
from moorfsi.mooring.dynamics import CableSimulation, write_vtk_frame, write_vtk_series_index
from moorfsi.mooring.moordyn_input import build_cables, line_ends, read_moordyn, static_lines
from moorfsi.runs.driver import EXIT_COMPLETE, ResumeRefused, drive, write_run_json


class MoorDynRun:
    """The lines of a MoorDyn file stepped to ``t_end`` (s), each on its own step sequence;
    a row of ``line_<id>_tension.csv`` (t, fairlead and anchor tension, N, full precision)
    per step of that line, a VTK frame every ``vtk_every`` steps."""

    def __init__(self, model, cables: dict, statics: dict, t_end: float, step: float,
                 motion: dict | None = None):
        self.model, self.cables, self.duration = model, cables, float(t_end)
        self.vtk_every = max(1, int(round(0.5 / step)))
        self.simulations = {}
        for lid, cable in cables.items():
            line = model.lines[lid]
            for node, pid in ((0, line.attach_a), (-1, line.attach_b)):
                if motion and pid in motion:
                    cable.prescribe_node(node, motion[pid])
            anchor, fairlead = line_ends(model, line)
            self.simulations[lid] = CableSimulation(cable, statics[lid][0], step=step,
                                                    fairlead_node=fairlead, anchor_node=anchor,
                                                    keep_history=False)
        self.series = {f"line_{lid}_tension.csv": ["t_s", "fairlead_tension_N", "anchor_tension_N"]
                       for lid in cables}
        self.float_format = ".18e"      # as np.savetxt wrote these files
        self.started = False
        self.vtk_dir = None

    @property
    def time(self) -> float:
        return min(sim.state.t for sim in self.simulations.values())

    def attach(self, out: Path, console) -> None:
        self.out = Path(out)
        self.vtk_dir = self.out / "vtk"
        self.vtk_dir.mkdir(parents=True, exist_ok=True)

    def _row(self, lid):
        sim = self.simulations[lid]
        if sim._steps % self.vtk_every == 0:
            write_vtk_frame(self.vtk_dir / f"line_{lid}_{sim._steps:05d}.vtk",
                            sim.cable.positions(sim.state.q), sim.cable.tension(sim.state.q),
                            f"line_{lid} t={sim.state.t:.6f}")
        return [sim.state.t, float(np.linalg.norm(sim.fairlead_force)),
                float(np.linalg.norm(sim.anchor_force))]

    def steps(self):
        if not self.started:
            self.started = True
            yield {f"line_{lid}_tension.csv": [self._row(lid)] for lid in self.simulations}
        generators = {lid: sim.steps(self.duration) for lid, sim in self.simulations.items()}
        while generators:
            rows = {}
            for lid in list(generators):
                try:
                    next(generators[lid])
                except StopIteration:
                    del generators[lid]
                    continue
                rows[f"line_{lid}_tension.csv"] = [self._row(lid)]
            if rows:
                yield rows

    def snapshot(self) -> dict:
        return {"started": self.started,
                "lines": {lid: sim.snapshot() for lid, sim in self.simulations.items()}}

    def restore(self, state: dict) -> None:
        self.started = bool(state["started"])
        for lid, sim in self.simulations.items():
            sim.restore(state["lines"][lid])

    def save_states(self) -> None:
        """``line_<id>_last_state.npz``: each line's state now (also after a divergence)."""
        for lid, sim in self.simulations.items():
            sim.save_state(self.out / f"line_{lid}_last_state.npz")

    def finish(self, out: Path, console) -> None:
        self.save_states()
        for lid, sim in self.simulations.items():
            data = read_series(out / f"line_{lid}_tension.csv")
            files = []
            for path in sorted(self.vtk_dir.glob(f"line_{lid}_[0-9]*.vtk")):
                title = path.read_text().split("\n", 2)[1]
                files.append({"name": path.name, "time": float(title.rsplit("t=", 1)[1])})
            write_vtk_series_index(self.vtk_dir, f"line_{lid}", files)
            plt = pyplot()
            fig, ax = plt.subplots(figsize=(7, 3.5))
            ax.plot(data[:, 0], data[:, 1] / 1e3, label="fairlead")
            ax.plot(data[:, 0], data[:, 2] / 1e3, label="anchor")
            ax.set_xlabel("t (s)")
            ax.set_ylabel("tension (kN)")
            ax.set_title(f"line {lid}")
            ax.legend()
            fig.tight_layout()
            fig.savefig(out / f"line_{lid}_tension.png", dpi=100)
            plt.close(fig)


def run_moordyn_file(path, out_dir, motion: dict | None = None, t_end: float | None = None,
                     step: float | None = None, elements: int | None = None, *, console=None,
                     resume: bool = False, checkpoint_every: float = 300.0) -> dict:
    """Statics (and dynamics if asked) of a MoorDyn v2 input file.

    Writes ``out_dir/static.json``: ``{"lines": {"<id>": {"fairlead_tension_N",
    "anchor_tension_N"}}}`` at the initial static equilibrium.  Dynamics run over
    [0, t_end] (default: the file's ``TMax`` option; none if absent) with the implicit
    step ``step`` (default ``moorfsi_dt`` or 0.05 s); ``motion`` maps point IDs to
    ``PrescribedMotion`` for Vessel/Coupled points (held still otherwise).  The
    dynamics write ``out_dir/line_<id>_tension.csv`` (t, fairlead and anchor tension, N)
    row by row, ``line_<id>_tension.png``, a VTK polyline series per line
    (``vtk/line_<id>.vtk.series``, node tensions included), the last state
    (``line_<id>_last_state.npz``, also when the run diverges or stops), checkpoints and
    ``run.json``.  Returns the static.json dictionary, with ``"exit_status"`` and each
    line's ``"energy"`` after dynamics.
    """
    model = read_moordyn(path)
    out = Path(out_dir)
    text = Path(path).read_text()
    stored = out / "input.dat"
    if resume and (not stored.exists() or stored.read_text() != text):
        raise ResumeRefused(f"--resume refused: {path} differs from the input of the run in {out} "
                            f"({stored}); run it in a new folder")
    cables = build_cables(model, elements)
    statics = static_lines(model, cables)
    out.mkdir(parents=True, exist_ok=True)     # only once the file is known to be usable
    stored.write_text(text)
    result = {"source": str(model.path), "lines": {}}
    for lid, (q, fair, anchor) in statics.items():
        result["lines"][lid] = {"fairlead_tension_N": float(np.linalg.norm(fair)),
                                "anchor_tension_N": float(np.linalg.norm(anchor)),
                                "fairlead_force_N": [float(v) for v in fair],
                                "anchor_force_N": [float(v) for v in anchor]}
    (out / "static.json").write_text(json.dumps(result, indent=2) + "\n")
    t_end = t_end if t_end is not None else model.option("TMax", "tmax")
    if t_end is None:
        write_run_json(out, complete=True, series=[], kind="moordyn-statics")
        result["exit_status"] = EXIT_COMPLETE
        return result
    write_run_json(out, kind="moordyn-dynamics")
    step = float(step or model.option("moorfsi_dt", default=0.05))
    run = MoorDynRun(model, cables, statics, float(t_end), step, motion)
    run.attach(out, console)
    try:
        status = drive(run, out, resume=resume, checkpoint_every=checkpoint_every,
                       console=console, description="MoorDyn lines",
                       resume_command=f"moorfsi run {path} --out {out} --resume")
    finally:
        run.save_states()
    result["exit_status"] = status
    for lid, sim in run.simulations.items():
        result["lines"][lid]["energy"] = sim.energy_report()
    return result
