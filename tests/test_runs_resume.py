"""Runs that survive being stopped (issue 12, items 2-3): kill -9, SIGINT and SIGTERM at a
random moment after the first checkpoint, then ``--resume``; every time series equals the
uninterrupted run's row for row.  The comparison is of the CSV text itself (10 significant
digits per value), which is stricter than the 1e-10 relative the issue asks for: the
restored state is bit for bit the state that was saved, so the rows after a resume are the
same numbers.

The mooring-dynamics and moored-body cases are shortened copies of the example cases in
``cases/`` (a few simulated seconds); the fluid case (a shortened sloshing tank) is slow.
"""

from __future__ import annotations

import json
import os
import random
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]
CASES = ROOT / "cases"


def shortened(tmp_path: Path, name: str, replacements: dict[str, str],
              added: dict[str, str] | None = None) -> Path:
    """A copy of ``cases/NAME`` with ``key = value`` lines replaced (by key), and ``added``
    lines (``{"[table]": "key = value"}``) put right after their table's header."""
    text = (CASES / name).read_text()
    for key, value in replacements.items():
        text, count = re.subn(rf"(?m)^{re.escape(key)}\s*=.*$", f"{key} = {value}", text)
        assert count == 1, f"{name}: key {key!r} not found once"
    for table, line in (added or {}).items():
        text, count = re.subn(rf"(?m)^{re.escape(table)}\s*$", f"{table}\n{line}", text)
        assert count == 1, f"{name}: table {table} not found once"
    path = tmp_path / name
    path.write_text(text)
    return path


def moorfsi(*args, **kwargs) -> subprocess.Popen:
    env = dict(os.environ, PYTHONUNBUFFERED="1", COLUMNS="100")
    return subprocess.Popen([sys.executable, "-m", "moorfsi.cli", *map(str, args)], cwd=ROOT,
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=env,
                            **kwargs)


def finished(process: subprocess.Popen, timeout: float = 600) -> tuple[int, str]:
    output, _ = process.communicate(timeout=timeout)
    return process.returncode, output


def series(out: Path) -> dict[str, list[str]]:
    """Every time-series CSV that run.json lists, as lines of text."""
    run = json.loads((out / "run.json").read_text())
    assert run["series"], "run.json lists no time series"
    return {name: (out / name).read_text().splitlines() for name in run["series"]}


def interrupted(case: Path, out: Path, how: signal.Signals, checkpoint_every: float,
                timeout: float = 600) -> tuple[int, str]:
    """Start the run, wait for its first checkpoint, wait a random moment, send ``how``."""
    process = moorfsi("run", case, "--out", out, "--checkpoint-every", checkpoint_every)
    deadline = time.monotonic() + timeout
    checkpoints = out / "checkpoints"
    while not (checkpoints.exists() and any(checkpoints.glob("checkpoint-*.npz"))):
        assert process.poll() is None, f"the run ended before its first checkpoint:\n{finished(process)[1]}"
        assert time.monotonic() < deadline, "no checkpoint in time"
        time.sleep(0.05)
    time.sleep(random.uniform(0.0, 1.5 * checkpoint_every))
    assert process.poll() is None, "the run ended before it could be interrupted; make it longer"
    process.send_signal(how)
    return finished(process, timeout)


def check_kill_and_resume(tmp_path: Path, case: Path, how: signal.Signals,
                          checkpoint_every: float = 0.3, timeout: float = 600) -> None:
    reference = tmp_path / "uninterrupted"
    status, output = finished(moorfsi("run", case, "--out", reference), timeout)
    assert status == 0, output
    assert json.loads((reference / "run.json").read_text())["complete"] is True
    expected = series(reference)

    out = tmp_path / f"stopped-{how.name}"
    status, output = interrupted(case, out, how, checkpoint_every, timeout)
    run = json.loads((out / "run.json").read_text())
    assert run["complete"] is False
    if how == signal.SIGKILL:
        assert status == -signal.SIGKILL
    else:
        assert status == {signal.SIGINT: 130, signal.SIGTERM: 143}[how], output
        assert "--resume" in output, output           # the command that resumes
        assert "Traceback" not in output, output
    kept = series(out)
    for name, lines in kept.items():                 # every row written so far is kept ...
        assert len(lines) >= 2, f"{name}: no rows kept after {how.name}"
        complete_lines = lines if how != signal.SIGKILL else lines[:-1]  # (a torn last line)
        assert complete_lines == expected[name][:len(complete_lines)], name   # ... and right

    status, output = finished(moorfsi("run", case, "--out", out, "--resume"), timeout)
    assert status == 0, output
    assert json.loads((out / "run.json").read_text())["complete"] is True
    resumed = series(out)
    assert resumed.keys() == expected.keys()
    for name in expected:
        assert len(resumed[name]) == len(expected[name]), name
        assert resumed[name] == expected[name], f"{name}: the resumed series differs"


# long enough (several wall seconds) to be stopped after a 0.3 s checkpoint interval
MOORING_DYNAMICS = {"duration": "3.0"}
MOORED_BODY = {"duration": "10.0"}


@pytest.mark.parametrize("how", [signal.SIGKILL, signal.SIGINT, signal.SIGTERM])
def test_mooring_dynamics_run_resumes_after_a_stop(tmp_path, how):
    case = shortened(tmp_path, "mooring_dynamics_oc4.toml", MOORING_DYNAMICS)
    check_kill_and_resume(tmp_path, case, how)


@pytest.mark.parametrize("how", [signal.SIGKILL, signal.SIGINT, signal.SIGTERM])
def test_moored_body_run_resumes_after_a_stop(tmp_path, how):
    case = shortened(tmp_path, "moored_decay_oc4.toml", MOORED_BODY)
    check_kill_and_resume(tmp_path, case, how)


@pytest.mark.parametrize("how", [signal.SIGKILL, signal.SIGTERM])
def test_moordyn_file_run_resumes_after_a_stop(tmp_path, how):
    text = (CASES / "oc4_moordyn.dat").read_text()
    text, count = re.subn(r"(?m)^30\.0(\s+TMax)", r"150.0\1", text)
    assert count == 1
    case = tmp_path / "oc4_moordyn.dat"
    case.write_text(text)
    check_kill_and_resume(tmp_path, case, how)


@pytest.mark.slow
@pytest.mark.parametrize("how", [signal.SIGKILL, signal.SIGINT, signal.SIGTERM])
def test_fluid_run_resumes_after_a_stop(tmp_path, how):
    case = shortened(tmp_path, "fluid_sloshing.toml", {"duration": "0.08"},
                     added={"[fluid]": "threads = 1"})
    check_kill_and_resume(tmp_path, case, how, checkpoint_every=5.0, timeout=1800)


#: the V.4.1 heave decay on a coarse mesh (about 2,000 triangles): a coupled run's series
#: (gauges.csv and motions.csv) after kill -9 and --resume (issue 15 item 9)
COUPLED = {"duration": "0.12", "h_far": "0.3", "h_surface": "0.03", "band_half_width": "0.08",
           "h_wall": "0.015", "added_mass_every": "4"}


@pytest.mark.parametrize("how", [signal.SIGKILL])
def test_coupled_fluid_body_run_resumes_after_a_stop(tmp_path, how):
    case = shortened(tmp_path, "fluid_heave_decay.toml", COUPLED, added={"[fluid]": "threads = 1"})
    check_kill_and_resume(tmp_path, case, how, checkpoint_every=2.0, timeout=900)


def test_resume_with_a_changed_case_is_refused(tmp_path):
    case = shortened(tmp_path, "mooring_dynamics_oc4.toml", {"duration": "0.2"})
    out = tmp_path / "run"
    status, output = finished(moorfsi("run", case, "--out", out, "--checkpoint-every", "0.01"))
    assert status == 0, output
    changed = shortened(tmp_path / "changed", "mooring_dynamics_oc4.toml",
                        {"duration": "0.2", "time_step": "0.001"}) \
        if (tmp_path / "changed").mkdir() is None else None
    status, output = finished(moorfsi("run", changed, "--out", out, "--resume"))
    assert status == 2, output
    assert "dynamics.time_step" in output and "refused" in output, output
    assert "Traceback" not in output


@pytest.mark.parametrize("name, short, long", [
    ("mooring_dynamics_oc4.toml", "0.4", "0.8"),
    pytest.param("moored_decay_oc4.toml", "2.0", "4.0", marks=pytest.mark.slow),   # the same driver
])
def test_a_complete_run_is_extended_by_resuming_with_a_longer_duration(tmp_path, name, short, long):
    """Run to ``short`` s, then ``--resume`` the same folder with ``long``: it continues
    from the final state and every series equals that of a run straight to ``long``: the
    same rows and times, the values to the Newton tolerance (not bit for bit: the short
    run's last step lands on its end time exactly, where the straight run's clock carries
    the rounding of its sum of steps, ~1e-16 s, which Newton's stopping test then
    amplifies to the 10th digit; measured 2026-12-25: 1.3e-10 of the largest anchor
    tension, 0 elsewhere; tolerance 1e-8 of each series' largest value); the stored
    case becomes the longer one (a further resume compares with it)."""
    straight = tmp_path / "straight"
    case_long = shortened(tmp_path, name, {"duration": long})
    status, output = finished(moorfsi("run", case_long, "--out", straight))
    assert status == 0, output
    (tmp_path / "short").mkdir()
    case_short = shortened(tmp_path / "short", name, {"duration": short})
    out = tmp_path / "extended"
    status, output = finished(moorfsi("run", case_short, "--out", out))
    assert status == 0, output
    status, output = finished(moorfsi("run", case_long, "--out", out, "--resume"))
    assert status == 0, output
    assert "extending the run" in output and "Traceback" not in output, output
    assert json.loads((out / "run.json").read_text())["complete"] is True
    expected, extended = series(straight), series(out)
    assert extended.keys() == expected.keys()
    for series_name in expected:
        assert extended[series_name][0] == expected[series_name][0]          # header
        assert len(extended[series_name]) == len(expected[series_name]), series_name
        assert extended[series_name][:len(expected[series_name]) // 2] == \
            expected[series_name][:len(expected[series_name]) // 2]           # the short run
        got = np.array([line.split(",") for line in extended[series_name][1:]], dtype=float)
        want = np.array([line.split(",") for line in expected[series_name][1:]], dtype=float)
        np.testing.assert_array_equal(got[:, 0], want[:, 0])                  # times
        scale = np.nanmax(np.abs(want[:, 1:]), axis=0)
        np.testing.assert_allclose(got[:, 1:], want[:, 1:], rtol=0, atol=1e-8 * scale.max(),
                                   err_msg=f"{series_name}: the extended series differs")
    assert (out / "case.toml").read_text() == case_long.read_text()
    # complete at the new duration: a resume with it again does nothing
    status, output = finished(moorfsi("run", case_long, "--out", out, "--resume"))
    assert status == 0 and "already complete" in output, output


@pytest.mark.slow
def test_a_complete_fluid_run_is_extended(tmp_path):
    """A sloshing tank run to 0.04 s, then resumed with 0.08 s: it continues from its end;
    the rows of the short run are kept as they were, the times keep rising to 0.08 s, and
    the water volume stays that of the start (the extension is the same flow, not a
    restart from rest)."""
    case_short = shortened(tmp_path, "fluid_sloshing.toml", {"duration": "0.04"},
                           added={"[fluid]": "threads = 1"})
    out = tmp_path / "extended"
    status, output = finished(moorfsi("run", case_short, "--out", out), 1800)
    assert status == 0, output
    short = series(out)["gauges.csv"]
    (tmp_path / "long").mkdir()
    case_long = shortened(tmp_path / "long", "fluid_sloshing.toml", {"duration": "0.08"},
                          added={"[fluid]": "threads = 1"})
    status, output = finished(moorfsi("run", case_long, "--out", out, "--resume"), 1800)
    assert status == 0, output
    assert "extending the run" in output, output
    extended = series(out)["gauges.csv"]
    assert extended[:len(short)] == short
    header = extended[0].split(",")
    rows = np.array([line.split(",") for line in extended[1:]], dtype=float)
    times = rows[:, header.index("t_s")]
    assert np.all(np.diff(times) > 0) and times[-1] == pytest.approx(0.08, abs=1e-12)
    volume = rows[:, header.index("water_volume_m3")]
    assert np.abs(volume / volume[0] - 1).max() < 1e-10


def test_resume_with_a_shorter_duration_is_refused(tmp_path):
    case = shortened(tmp_path, "mooring_dynamics_oc4.toml", {"duration": "0.2"})
    out = tmp_path / "run"
    status, output = finished(moorfsi("run", case, "--out", out))
    assert status == 0, output
    (tmp_path / "shorter").mkdir()
    shorter = shortened(tmp_path / "shorter", "mooring_dynamics_oc4.toml", {"duration": "0.1"})
    status, output = finished(moorfsi("run", shorter, "--out", out, "--resume"))
    assert status == 2, output
    assert "dynamics.duration = 0.1 s is shorter than the 0.2 s" in output.replace("\n", " "), output
    assert "Traceback" not in output


def test_resume_without_a_checkpoint_is_refused(tmp_path):
    case = shortened(tmp_path, "mooring_dynamics_oc4.toml", {"duration": "0.2"})
    status, output = finished(moorfsi("run", case, "--out", tmp_path / "empty", "--resume"))
    assert status == 2, output
    assert "Traceback" not in output


@pytest.mark.slow
def test_moored_3d_body_run_resumes_after_a_stop(tmp_path):
    """cases/fluid_moored_box_3d.toml (3D box, two ANCF lines with CFD kinematics), 0.05 s
    (15 steps): kill -9 after a checkpoint and --resume give the uninterrupted series row
    for row (the lines' CFD kinematics, two velocity fields, are in the checkpoint)."""
    text = (CASES / "fluid_moored_box_3d.toml").read_text()
    text = text.replace("duration = 2.8\n", "duration = 0.05\nthreads = 1\n", 1)
    case = tmp_path / "fluid_moored_box_3d.toml"
    case.write_text(text)
    check_kill_and_resume(tmp_path, case, signal.SIGKILL, checkpoint_every=3.0, timeout=1800)
