"""The CFD roll-RAO points that ``caisson-rao-potential`` plots beside the linear RAO
(``moorfsi/validation/data/roll_rao_moorfsi_cfd_*.csv``): consistent with Table V.5 and
with themselves (identity checks of the files, not of the physics), and the CSV writer
that makes them from a roll-rao folder."""

import math

import numpy as np
import pytest

from moorfsi.validation import roll_rao
from moorfsi.validation.potential import _moorfsi_cfd_rao
from moorfsi.validation.registry import ValidationContext


@pytest.mark.parametrize("version", ["quick", "full"])
def test_cfd_points_match_table_v5(version):
    points = _moorfsi_cfd_rao(ValidationContext, f"roll_rao_moorfsi_cfd_{version}.csv")
    table = roll_rao.table_v5()
    rows = roll_rao.ROWS_QUICK if version == "quick" else roll_rao.ROWS
    assert len(points) >= 1
    for point in points:
        row = int(point["row"])
        assert row in rows and float(point["cd"]) in roll_rao.SCENARIOS
        assert point["T_s"] == pytest.approx(table[row]["T_s"], abs=5e-3)
        assert point["H_m"] == pytest.approx(table[row]["H_m"], abs=5e-4)
        assert point["omega_over_omega_n"] == pytest.approx(2 * math.pi / table[row]["T_s"] / roll_rao.OMEGA_N,
                                                            abs=2e-3)
        # phi / (k a) with the nominal ka of the Fenton wave in the tank's depth
        ka = roll_rao.wave_geometry(table[row]["H_m"], table[row]["T_s"])["wavenumber"] * table[row]["H_m"] / 2
        assert point["rao_phi_over_ka"] == pytest.approx(point["phi_rad"] / ka, rel=2e-3)


def test_finished_rows_csv_skips_unfinished_runs(tmp_path):
    """Only runs whose run.json says complete are analysed (none here: the header only)."""
    unfinished = tmp_path / "row2_cd_0" / "run"
    unfinished.mkdir(parents=True)
    (unfinished / "run.json").write_text('{"complete": false}')
    text = roll_rao.finished_rows_csv(tmp_path)
    assert text.strip() == "row,T_s,H_m,omega_over_omega_n,cd,phi_rad,rao_phi_over_ka"
    assert np.all([line.count(",") == 6 for line in text.splitlines()])


def _synthetic_run(tmp_path, run_json: str, end_periods: float = 20):
    """Row 2 (T = 0.6 s) for ``end_periods`` periods: pitch 0.5 degrees at the wave period
    about a 0.1 degree mean, the nominal wave at the gauges."""
    row, period = 2, 0.6
    table = roll_rao.table_v5()
    geometry = roll_rao.wave_geometry(table[row]["H_m"], period)
    out = tmp_path / "row2_cd_0" / "run"
    out.mkdir(parents=True)
    (out / "run.json").write_text(run_json)
    t = np.arange(0, end_periods * period + 1e-9, 2.5e-3)
    omega = 2 * math.pi / period
    np.savetxt(out / "motions.csv", np.column_stack([t, 0.1 + 0.5 * np.sin(omega * t + 0.3)]), delimiter=",",
               header="t_s,caisson_pitch_deg", comments="")
    gauges_x = [g * geometry["wavelength"] for g in roll_rao.GAUGES_PER_LAMBDA]
    elevations = [table[row]["H_m"] / 2 * np.cos(geometry["wavenumber"] * x - omega * t) for x in gauges_x]
    np.savetxt(out / "gauges.csv", np.column_stack([t] + elevations), delimiter=",",
               header="t_s,elevation_0_m,elevation_1_m,elevation_2_m", comments="")
    return out


def test_a_run_that_diverged_in_its_last_period_is_analysed_and_an_earlier_one_is_not(tmp_path):
    """A run whose step collapsed 0.2 periods before the end of its 20 (roll-rao row 6,
    C_d = 0.275, 2026-12-25: at 15.84 of 16 s, in the air) is analysed over the whole
    periods before; one that stopped 1.5 periods short is not (DIVERGED_PERIODS_SHORT = 1)."""
    late = _synthetic_run(tmp_path / "late", '{"complete": false, "diverged": true}', end_periods=19.8)
    assert roll_rao.analysable(late, 0.6, 20) is True
    lines = roll_rao.finished_rows_csv(tmp_path / "late").splitlines()
    assert len(lines) == 2 and float(lines[1].split(",")[5]) == pytest.approx(math.radians(0.5), rel=1e-3)
    early = _synthetic_run(tmp_path / "early", '{"complete": false, "diverged": true}', end_periods=18.5)
    assert roll_rao.analysable(early, 0.6, 20) is False
    assert len(roll_rao.finished_rows_csv(tmp_path / "early").splitlines()) == 1
    running = _synthetic_run(tmp_path / "running", '{"complete": false}', end_periods=19.8)
    assert roll_rao.analysable(running, 0.6, 20) is None


def test_finished_rows_csv_reads_a_finished_run(tmp_path):
    """A synthetic finished run of row 2 (T = 0.6 s): pitch 0.5 degrees at the wave period
    about a 0.1 degree mean; the written amplitude is the first harmonic, 0.5 degrees."""
    row, period = 2, 0.6
    table = roll_rao.table_v5()
    geometry = roll_rao.wave_geometry(table[row]["H_m"], period)
    out = tmp_path / "row2_cd_0" / "run"
    out.mkdir(parents=True)
    (out / "run.json").write_text('{"complete": true}')
    t = np.arange(0, 20 * period + 1e-9, 2.5e-3)
    omega = 2 * math.pi / period
    pitch = 0.1 + 0.5 * np.sin(omega * t + 0.3)
    np.savetxt(out / "motions.csv", np.column_stack([t, pitch]), delimiter=",",
               header="t_s,caisson_pitch_deg", comments="")
    gauges_x = [g * geometry["wavelength"] for g in roll_rao.GAUGES_PER_LAMBDA]
    amplitude = table[row]["H_m"] / 2
    elevations = [amplitude * np.cos(geometry["wavenumber"] * x - omega * t) for x in gauges_x]
    np.savetxt(out / "gauges.csv", np.column_stack([t] + elevations), delimiter=",",
               header="t_s,elevation_0_m,elevation_1_m,elevation_2_m", comments="")
    lines = roll_rao.finished_rows_csv(tmp_path).splitlines()
    assert len(lines) == 2
    fields = lines[1].split(",")
    assert fields[0] == "2" and fields[4] == "0"
    assert float(fields[5]) == pytest.approx(math.radians(0.5), rel=1e-3)
    ka = geometry["wavenumber"] * amplitude
    assert float(fields[6]) == pytest.approx(math.radians(0.5) / ka, rel=1e-3)


def test_per_period_text_reads_a_running_run(tmp_path):
    """``--per-period`` reads a run still going (run.json not complete, 12.5 of its 20
    periods of row 2): one line per whole period 1-11, the nominal wave (incident height
    over the nominal 1, nothing reflected) and the 0.5 degree roll in each."""
    _synthetic_run(tmp_path, '{"complete": false}', end_periods=12.5)
    block = roll_rao.per_period_text(tmp_path).strip().splitlines()
    assert block[0].startswith("row2_cd_0 (T = 0.6 s") and block[1] == \
        "k,incident_H_over_nominal,reflected_over_incident,roll_rad"
    rows = np.array([[float(v) for v in line.split(",")] for line in block[2:]])
    np.testing.assert_array_equal(rows[:, 0], np.arange(1, 12))
    np.testing.assert_allclose(rows[:, 1], 1.0, atol=1e-3)
    assert np.all(rows[:, 2] < 1e-3)
    np.testing.assert_allclose(rows[:, 3], math.radians(0.5), rtol=1e-3)
