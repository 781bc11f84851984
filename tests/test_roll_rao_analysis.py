"""roll-rao (thesis V.4.3, issue 15 item 5): the per-wave case texts and the analysis of one
run folder, on synthetic records whose answer is known; the side-by-side runner's resume.
The coupled runs themselves are the slow test at the end."""

from __future__ import annotations

import csv
import json
import math

import numpy as np
import pytest

from moorfsi.case.loader import load_case
from moorfsi.validation import roll_rao
from moorfsi.validation._side_by_side import replace_in_table, run_side_by_side
from moorfsi.validation.registry import ValidationContext


def _text():
    return ValidationContext.case_path("fluid_roll_rao.toml").read_text()


def test_wave_case_scales_the_tank_with_the_wavelength(tmp_path):
    table = roll_rao.table_v5()
    for row in (2, 19):
        entry = table[row]
        text = roll_rao.wave_case_text(_text(), entry["H_m"], entry["T_s"], 0.275, 20, quick=False)
        (tmp_path / "case.toml").write_text(text)
        case = load_case(tmp_path / "case.toml")
        wavelength = roll_rao.wave_geometry(entry["H_m"], entry["T_s"])["wavelength"]
        # the Fenton wavelength against the thesis's (2 decimals): the same wave
        assert wavelength == pytest.approx(entry["wavelength_m"], abs=0.01)
        fluid = case.fluid
        assert fluid.tank.length == pytest.approx(5 * wavelength, abs=1e-3)
        assert fluid.zones[0].x_end == pytest.approx(wavelength, abs=1e-3)
        assert (fluid.zones[1].x_start, fluid.zones[1].x_end) == pytest.approx((3 * wavelength, 5 * wavelength),
                                                                               abs=1e-3)
        assert fluid.bodies[0].centre[0] == pytest.approx(2 * wavelength, abs=1e-3)
        assert fluid.bodies[0].pivot == fluid.bodies[0].centre
        assert fluid.bodies[0].pitch_damping == pytest.approx(0.275 / 0.9, rel=1e-5)
        assert fluid.duration == pytest.approx(20 * entry["T_s"])
        assert case.waves.height == entry["H_m"] and case.waves.period == entry["T_s"]
        assert fluid.elevation_gauges == pytest.approx([g * wavelength for g in (1.2, 1.3, 1.45)], abs=1e-3)
        # the surface cells: the example case's 1.5 cm for the short wave; for row 19 as
        # coarse as keeps row 10's cells per wavelength (90.4) and per wave height (2.13)
        if row == 2:
            assert fluid.tank.h_surface == 0.015
        else:
            assert wavelength / fluid.tank.h_surface >= 1.3554 / 0.015 - 0.1
            assert entry["H_m"] / fluid.tank.h_surface == pytest.approx(0.032 / 0.015, rel=1e-3)
            assert fluid.tank.h_surface == pytest.approx(0.015 * 0.062 / 0.032, rel=1e-3)


def test_replace_in_table_names_what_is_missing():
    with pytest.raises(KeyError, match="no key"):
        replace_in_table(_text(), "[waves]", {"no_such_key": "1"})
    with pytest.raises(KeyError, match="2 table"):
        replace_in_table(_text(), "[[fluid.zones]]", {"x_end": "1"}, occurrence=2)


def _write(path, columns: dict) -> None:
    with open(path, "w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(list(columns))
        writer.writerows(zip(*columns.values()))


def test_response_recovers_a_known_roll_and_incident_wave(tmp_path):
    period, wavenumber = 0.93, 2 * math.pi / 1.3554
    omega = 2 * math.pi / period
    t = np.arange(1, 20 * 372 + 1) * (period / 372)       # 20 periods, motions.csv starts after step 1
    roll, incident, reflected = 0.2, 0.016, 0.004         # rad, m, m
    # a transient at omega_n = 1.1 omega decaying with e^{-t/1 s}: gone by the analysed window
    pitch = roll * np.cos(omega * t - 0.7) + 0.1 * np.exp(-t) * np.sin(1.1 * omega * t)
    _write(tmp_path / "motions.csv", {"t_s": t, "caisson_pitch_deg": np.degrees(pitch)})
    gauges_x = [1.6265, 1.762, 1.9653]
    elevations = {f"elevation_{j}_m": incident * np.cos(wavenumber * x - omega * t)
                  + reflected * np.cos(-wavenumber * x - omega * t + 1.0) for j, x in enumerate(gauges_x)}
    _write(tmp_path / "gauges.csv", {"t_s": t, **elevations})
    result = roll_rao.response(tmp_path, period, wavenumber, gauges_x, n_analysed=8)
    assert result["amplitude"] == pytest.approx(roll, rel=1e-4)
    assert abs(result["drift"]) < 1e-4
    assert result["incident"] == pytest.approx(incident, rel=1e-4)
    assert result["reflected"] == pytest.approx(reflected, rel=1e-3)


def test_per_period_follows_a_growing_incident_wave(tmp_path):
    """One-period windows see what the analysed window's average hides: an incident wave
    growing linearly from 0.016 to 0.020 m over 20 periods under a steady reflected wave and
    roll (the build-up of docs/fsi.md, V.4.3), each period's values within 1e-3 relative of
    the signal's at the window's middle (a linear growth moves a one-period first harmonic
    by its mean)."""
    period, wavenumber = 0.93, 2 * math.pi / 1.3554
    omega = 2 * math.pi / period
    t = np.arange(1, 20 * 372 + 1) * (period / 372)
    incident = 0.016 + 0.004 * t / (20 * period)
    gauges_x = [1.6265, 1.762, 1.9653]
    _write(tmp_path / "motions.csv", {"t_s": t, "caisson_pitch_deg": np.degrees(0.2 * np.cos(omega * t - 0.7))})
    _write(tmp_path / "gauges.csv", {"t_s": t, **{
        f"elevation_{j}_m": incident * np.cos(wavenumber * x - omega * t) + 0.004 * np.cos(-wavenumber * x - omega * t)
        for j, x in enumerate(gauges_x)}})
    result = roll_rao.response(tmp_path, period, wavenumber, gauges_x, n_analysed=8)
    periods = result["per_period"]
    np.testing.assert_array_equal(periods["period_index"], np.arange(1, 20))
    middle = (periods["period_index"] + 0.5) / 20
    np.testing.assert_allclose(periods["incident"], 0.016 + 0.004 * middle, rtol=1e-3)
    np.testing.assert_allclose(periods["reflected"], 0.004, rtol=2e-2)
    np.testing.assert_allclose(periods["roll_amplitude"], 0.2, rtol=1e-4)
    # the analysed window (periods 12-19) averages between its first and last period
    assert periods["incident"][11] < result["incident"] < periods["incident"][-1]      # k = 12 and 19


def test_response_drift_sees_a_growing_roll(tmp_path):
    period = 0.93
    omega = 2 * math.pi / period
    t = np.arange(1, 12 * 200 + 1) * (period / 200)
    growth = 1 - np.exp(-t / 5.0)                          # still growing towards 0.2 rad
    _write(tmp_path / "motions.csv", {"t_s": t, "caisson_pitch_deg": np.degrees(0.2 * growth * np.cos(omega * t))})
    _write(tmp_path / "gauges.csv", {"t_s": t, **{f"elevation_{j}_m": 0.01 * np.cos(j - omega * t) for j in range(3)}})
    result = roll_rao.response(tmp_path, period, 2 * math.pi / 1.3554, [1.6265, 1.762, 1.9653], n_analysed=4)
    # the analysed window is periods 8-12: halves 8-10 and 10-12
    expected = (np.mean(1 - np.exp(-np.arange(10, 12, 0.001) * period / 5.0))
                / np.mean(1 - np.exp(-np.arange(8, 10, 0.001) * period / 5.0)) - 1)
    assert result["drift"] == pytest.approx(expected, rel=0.02)
    assert result["drift"] > 0.05


def test_side_by_side_resume_skips_complete_runs(tmp_path):
    text = "[fluid]\nduration = 1.0\n"
    folder = tmp_path / "done"
    (folder / "run").mkdir(parents=True)
    (folder / "case.toml").write_text(text.replace("[fluid]\n", "[fluid]\nthreads = 1\n", 1))
    (folder / "run" / "run.json").write_text(json.dumps({"complete": True}))
    # nothing is started for a complete run of the same text: no process, status 0, no log
    assert run_side_by_side({"done": text}, tmp_path, max_parallel=1, resume=True) == {"done": 0}
    assert not (folder / "run.log").exists()


def test_side_by_side_resume_continues_a_stopped_run_from_its_checkpoint(tmp_path):
    """A run stopped half-way (its run.json not complete, checkpoints there) is continued
    with ``moorfsi run --resume`` rather than started again, and its series end as those of
    the uninterrupted run, byte for byte.  The run: one OC4 chain held still in a wave
    (tests/test_line_wave_kinematics.py; a mooring case, so it takes seconds), checkpointed
    every 0.5 s of simulated time; "stopped" by marking it incomplete, removing its final
    checkpoint and cutting its series at 3.25 s, past its checkpoint at 3 s (what a kill at
    3.25 s leaves)."""
    from test_line_wave_kinematics import _case_text

    text = _case_text(None, duration=3.42).replace(
        "[dynamics]", '[output]\ncheckpoint_every = 0.5\ncheckpoint_clock = "simulated"\n\n[dynamics]')
    assert run_side_by_side({"line": text}, tmp_path, max_parallel=1) == {"line": 0}
    run = tmp_path / "line" / "run"
    whole = (run / "fairlead_tension.csv").read_bytes()
    rows = whole.decode().splitlines(keepends=True)
    kept = [row for row in rows[1:] if float(row.split(",")[0]) <= 3.25]
    (run / "fairlead_tension.csv").write_text(rows[0] + "".join(kept))
    (run / "run.json").write_text(json.dumps({"complete": False}))
    from moorfsi.runs.driver import checkpoint_paths
    final = checkpoint_paths(run)[-1]            # a complete run's final state (t = 3.42 s)
    final.unlink()
    resumed, skipped = [], []
    assert run_side_by_side({"line": text}, tmp_path, max_parallel=1, resume=True,
                            resumed=resumed, skipped=skipped) == {"line": 0}
    assert resumed == ["line"] and skipped == []
    assert (run / "fairlead_tension.csv").read_bytes() == whole
    assert json.loads((run / "run.json").read_text())["complete"] is True


@pytest.mark.slow
def test_roll_rao_quick_runs_and_is_scored(tmp_path):
    """The quick validation (rows 6 and 10, both C_d, 12 periods each): every run finishes,
    the metrics are finite and the contract keys are there.  The numbers are in docs/fsi.md."""
    from moorfsi.validation.registry import run_validation

    metrics = run_validation("roll-rao", tmp_path, quick=True)["metrics"]
    assert metrics["n_waves"]["value"] == 2
    assert np.isfinite(metrics["max_rel_diff_vs_thesis"]["value"])
    assert all(0.5 < ratio < 1.5 for ratio in metrics["incident_height_ratio"]["value"])


def test_side_by_side_resume_keeps_a_diverged_run_diverged(tmp_path):
    # a diverged serial run diverges again: skipped on a rerun, with the diverged status 1
    text = "[fluid]\nduration = 1.0\n"
    folder = tmp_path / "diverged"
    (folder / "run").mkdir(parents=True)
    (folder / "case.toml").write_text(text.replace("[fluid]\n", "[fluid]\nthreads = 1\n", 1))
    (folder / "run" / "run.json").write_text(json.dumps({"complete": False, "diverged": "step collapsed"}))
    assert run_side_by_side({"diverged": text}, tmp_path, max_parallel=1, resume=True) == {"diverged": 1}
    assert not (folder / "run.log").exists()


def test_replace_in_table_reads_past_a_multiline_array():
    # the focused-wave case's vertices run over two lines, the second starting with "["
    text = ValidationContext.case_path("fluid_focused_wave.toml").read_text()
    changed = replace_in_table(text, "[[fluid.bodies]]", {"pivot": "[4.0, 0.01]", "h_wall": "0.01"})
    assert "pivot = [4.0, 0.01]" in changed and "h_wall = 0.01" in changed
    assert changed.count("[3.9, 0.273]") == 1          # the array's second line is kept
