"""The run driver and the integrators' state API (issue 12, items 2-4): snapshot/restore
continue bit for bit, a failing step leaves the integrator at its last good state and
raises DivergenceError, and the driver keeps the rows and writes that state."""

from __future__ import annotations

import json

import numpy as np
import pytest

from moorfsi.bodies import MultibodySystem, RigidBody
from moorfsi.bodies.multibody import MultibodyDivergenceError
from moorfsi.errors import DivergenceError
from moorfsi.io.checkpoint import read_checkpoint, write_checkpoint
from moorfsi.io.series import SeriesWriter
from moorfsi.mooring.cable import Cable, CableSegment, LineType, PrescribedMotion, catenary_state
from moorfsi.mooring.dynamics import CableSimulation, solve_static
from moorfsi.runs.driver import EXIT_DIVERGED, drive


def swinging_line():
    chain = LineType(diameter=0.01, mass_per_length=1.0, EA=1e5, damping=10.0,
                     cd_normal=1.0, ca_normal=1.0)
    cable = Cable([CableSegment(chain, 10.0, 10)])
    anchor, fairlead = np.array([0.0, 0.0, -8.0]), np.array([6.0, 0.0, -1.0])
    cable.fix_node(0, anchor)
    cable.fix_node(-1, fairlead)
    q, _ = solve_static(cable, catenary_state(cable, anchor, fairlead)[0])
    cable.prescribe_node(-1, PrescribedMotion.from_function(
        lambda t: fairlead + [0.5 * np.sin(2.0 * t), 0.0, 0.0]))
    return cable, q


def test_cable_simulation_continues_bit_for_bit_from_a_snapshot(tmp_path):
    cable, q = swinging_line()
    straight = CableSimulation(cable, q, step=0.05)
    straight.advance(1.0)
    snapshot = straight.snapshot()
    straight.advance(2.0)
    path = write_checkpoint(tmp_path / "c.npz", {"line": snapshot})     # through the file
    other = CableSimulation(cable, q, step=0.05)
    other.restore(read_checkpoint(path)["line"])
    other.advance(2.0)
    assert other.state.t == straight.state.t
    assert np.array_equal(other.state.q, straight.state.q)
    assert np.array_equal(other.fairlead_force, straight.fairlead_force)
    assert other.energy_report() == straight.energy_report()


def falling_box(**kwargs):
    box = RigidBody("box", mass=10.0, inertia=[1.0, 2.0, 3.0], position=(0, 0, 1.0),
                    angular_velocity=(0.1, 0.2, 0.3))
    return MultibodySystem([box], **kwargs)


def test_multibody_system_continues_bit_for_bit_from_a_snapshot():
    system = falling_box()
    for _ in range(5):
        system.step(0.01)
    snapshot = system.snapshot()
    for _ in range(5):
        system.step(0.01)
    other = falling_box()
    other.restore(snapshot)
    for _ in range(5):
        other.step(0.01)
    assert other.time == system.time
    for name in ("position", "orientation", "velocity", "angular_velocity_body"):
        assert np.array_equal(getattr(other.bodies[0], name), getattr(system.bodies[0], name))


def test_a_failing_multibody_step_restores_the_last_good_state():
    system = falling_box(max_newton=1)      # Newton cannot converge in one iteration
    before = system.snapshot()
    with pytest.raises(MultibodyDivergenceError) as error:
        system.step(0.01)
    assert isinstance(error.value, DivergenceError) and isinstance(error.value, RuntimeError)
    assert error.value.state["time"] == 0.0 and error.value.diagnosis
    after = system.snapshot()
    assert after["time"] == before["time"]
    for name, value in before["bodies"]["box"].items():
        assert np.array_equal(after["bodies"]["box"][name], value), name


class Counting:
    """A toy simulation: x(n + 1) = 2 x(n); diverges at step ``fail_at``."""

    series = {"x.csv": ["t_s", "x"]}

    def __init__(self, duration=10, fail_at=None):
        self.duration, self.fail_at = float(duration), fail_at
        self.n, self.x = 0, 1.0

    @property
    def time(self):
        return float(self.n)

    def steps(self):
        if self.n == 0:
            yield {"x.csv": [[0.0, self.x]]}
        while self.n < self.duration:
            if self.n == self.fail_at:
                raise DivergenceError(f"x exploded at step {self.n}", state=self.snapshot(),
                                      time=self.time, diagnosis="use a smaller factor")
            self.n, self.x = self.n + 1, 2.0 * self.x
            yield {"x.csv": [[self.time, self.x]]}

    def snapshot(self):
        return {"n": self.n, "x": self.x}

    def restore(self, state):
        self.n, self.x = int(state["n"]), float(state["x"])

    def finish(self, out, console):
        (out / "done").write_text("yes")


def test_a_diverged_run_keeps_its_rows_and_writes_the_last_good_state(tmp_path):
    status = drive(Counting(fail_at=4), tmp_path, checkpoint_every=1e9)
    assert status == EXIT_DIVERGED
    rows = (tmp_path / "x.csv").read_text().splitlines()
    assert rows == ["t_s,x", "0,1", "1,2", "2,4", "3,8", "4,16"]
    last_good = read_checkpoint(tmp_path / "checkpoints" / "diverged.npz")
    assert last_good["simulation"] == {"n": 4, "x": 16.0}
    run = json.loads((tmp_path / "run.json").read_text())
    assert run["complete"] is False and "exploded" in run["diverged"]
    assert run["diagnosis"] == "use a smaller factor"
    assert not (tmp_path / "done").exists()


def test_checkpoints_keep_the_last_two_and_resume_appends(tmp_path):
    assert drive(Counting(duration=6), tmp_path / "straight") == 0
    out = tmp_path / "resumed"
    simulation = Counting(duration=6, fail_at=5)
    assert drive(simulation, out, checkpoint_every=1.0, checkpoint_clock="simulated") == EXIT_DIVERGED
    assert [p.name for p in sorted((out / "checkpoints").glob("checkpoint-*.npz"))] == \
        ["checkpoint-000004.npz", "checkpoint-000005.npz"]
    assert drive(Counting(duration=6), out, resume=True) == 0
    assert (out / "x.csv").read_text() == (tmp_path / "straight" / "x.csv").read_text()
    assert json.loads((out / "run.json").read_text())["complete"] is True


def test_series_writer_truncates_to_the_checkpoint_length(tmp_path):
    writer = SeriesWriter(tmp_path / "s.csv", ["t", "v"]).open()
    writer.append([0.0, 1.5])
    size = writer.sync()
    writer.append([1.0, 2.5])
    writer.close()
    resumed = SeriesWriter(tmp_path / "s.csv", ["t", "v"]).open(resume_bytes=size)
    resumed.append([1.0, 3.5])
    resumed.close()
    assert (tmp_path / "s.csv").read_text().splitlines() == ["t,v", "0,1.5", "1,3.5"]


def test_read_series_keeps_at_most_max_rows_and_the_last(tmp_path):
    from moorfsi.io.series import read_series

    writer = SeriesWriter(tmp_path / "s.csv", ["t", "v"]).open()
    for k in range(12345):
        writer.append([float(k), 2.0 * k])
    writer.close()
    data = read_series(tmp_path / "s.csv", max_rows=1000)
    assert len(data) <= 1001
    assert data[0].tolist() == [0.0, 0.0] and data[-1].tolist() == [12344.0, 24688.0]
    assert np.all(np.diff(data[:, 0]) > 0)
