"""``moorfsi sweep`` (issue 17): variants of a case as independent, resumable jobs; a
failed job is reported without losing the others; results in CSV and netCDF."""

from __future__ import annotations

import csv
import json
from pathlib import Path

import pytest

from moorfsi.runs.sweep import SweepError, combinations, parse_over, set_key

ROOT = Path(__file__).resolve().parents[1]


def test_over_parses_both_spellings():
    one = parse_over(["waves.height=0.1,0.2,waves.period=1.5,2"])
    two = parse_over(["waves.height=0.1,0.2", "waves.period=1.5,2"])
    assert one == two == [("waves.height", ["0.1", "0.2"]), ("waves.period", ["1.5", "2"])]
    assert len(combinations(one)) == 4
    assert combinations(one, zipped=True) == [{"waves.height": "0.1", "waves.period": "1.5"},
                                              {"waves.height": "0.2", "waves.period": "2"}]
    with pytest.raises(SweepError, match="same number"):
        combinations(parse_over(["a.b=1,2", "a.c=1"]), zipped=True)
    with pytest.raises(SweepError, match="given twice"):
        parse_over(["a.b=1", "a.b=2"])
    with pytest.raises(SweepError, match="start with KEY=VALUE"):
        parse_over(["1,2"])


def test_set_key_replaces_in_its_table_and_keeps_the_rest():
    text = "name = \"a\"\n# comment\n[waves]\nheight = 0.1  # m\nperiod = 1.0\n[dynamics]\nperiod = 9\n"
    out = set_key(text, "waves.period", "2.5")
    assert "period = 2.5" in out and "period = 9" in out and "# comment" in out
    assert set_key(text, "waves.phase", "0.3").index("phase = 0.3") < out.index("[dynamics]")
    assert set_key(text, "name", '"b"').startswith('name = "b"')
    with pytest.raises(SweepError, match="no \\[fluid\\] table"):
        set_key(text, "fluid.dt_max", "1")
    with pytest.raises(SweepError, match="list of tables"):
        set_key("[[mooring.lines]]\nname = 1\n", "mooring.lines.name", "2")


def _case(tmp_path) -> Path:
    """A short moored-body case (no potential flow: the sweep machinery only)."""
    text = (ROOT / "cases" / "moored_decay_oc4.toml").read_text()
    text = set_key(text, "dynamics.duration", "0.2")
    text = set_key(text, "dynamics.element_length", "3.4")
    path = tmp_path / "case.toml"
    path.write_text(text)
    return path


def test_serial_sweep_reports_a_failed_job_and_resumes(tmp_path):
    from moorfsi.runs.sweep import run_sweep

    out = tmp_path / "sweep"
    # the third variant is refused by the case schema (a negative duration)
    over = ["dynamics.duration=0.1,0.2,-1.0"]
    summary = run_sweep(_case(tmp_path), out, over, serial=True, periods=1)
    assert summary["jobs"] == 3 and summary["failed"] == 1 and summary["ran"] == 2
    rows = list(csv.DictReader(open(out / "sweep.csv")))
    assert [r["status"] for r in rows] == ["ran", "ran", "failed"]
    assert "dynamics.duration" in rows[2]["message"]
    lengths = [len((out / "jobs" / j / "body_motion.csv").read_text().splitlines())
               for j in ("job-0000", "job-0001")]
    assert lengths == [4, 6]          # header, t = 0 and 2 or 4 steps of 0.05 s: its own variant
    for job in ("job-0000", "job-0001"):
        assert json.loads((out / "jobs" / job / "run.json").read_text())["complete"]
    # rerun: the complete jobs are skipped, the failed one is tried again
    again = run_sweep(_case(tmp_path), out, over, serial=True, periods=1)
    assert again["skipped"] == 2 and again["ran"] == 0 and again["failed"] == 1
    xarray = pytest.importorskip("xarray")
    ds = xarray.open_dataset(out / "sweep.nc", engine="scipy")
    assert list(ds["failed"].values) == [0, 0, 1]
    # another sweep in the same folder is refused
    with pytest.raises(SweepError, match="holds another sweep"):
        run_sweep(_case(tmp_path), out, ["dynamics.time_step=0.05"], serial=True)


def test_dask_sweep_runs_jobs_on_a_local_cluster(tmp_path):
    pytest.importorskip("dask.distributed")
    from moorfsi.runs.sweep import run_sweep

    out = tmp_path / "sweep"
    summary = run_sweep(_case(tmp_path), out, ["dynamics.time_step=0.05,0.1"], workers=2,
                        periods=1)
    assert summary == {**summary, "jobs": 2, "failed": 0, "ran": 2}
    rows = list(csv.DictReader(open(out / "sweep.csv")))
    assert [r["dynamics.time_step"] for r in rows] == ["0.05", "0.1"]
