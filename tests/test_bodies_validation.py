"""Slow: run the bodies validation cases (quick versions) and check their goals."""

import json

import pytest

from moorfsi.validation.registry import available_cases, run_validation

CASES = {
    "lagged-added-mass": ["sequence"],
    "stabilisation-1dof": ["thresholds_met"],
    "floating-box": ["heave_period_rel_error", "pitch_period_rel_error"],
}


def test_cases_are_registered():
    assert set(CASES) <= set(available_cases())


@pytest.mark.slow
@pytest.mark.parametrize("name", sorted(CASES))
def test_validation_case_meets_its_goals(name, tmp_path):
    result = run_validation(name, tmp_path, quick=True)
    metrics = result["metrics"]
    for key in CASES[name]:
        assert key in metrics, key
    failed = {k: m for k, m in metrics.items() if m["met"] is False}
    assert not failed, json.dumps(failed, indent=1)
    assert (tmp_path / name / "metrics.json").exists()
    assert list((tmp_path / name).glob("*.png")) and list((tmp_path / name).glob("*.csv"))
    if name == "lagged-added-mass":
        assert metrics["sequence"]["value"] == [1.0, -1.0, 3.0, -5.0, 11.0, -21.0]
    if name == "stabilisation-1dof":
        assert metrics["thresholds_met"]["value"] == 6


@pytest.mark.slow
def test_oc4_moored_static_meets_its_goals(tmp_path):
    """A consistency check (moorfsi's ANCF multibody path against its quasi-static system)."""
    metrics = run_validation("oc4-moored-static-consistency", tmp_path, quick=True)["metrics"]
    for key in ("offset_rel_diff", "tension_rel_diff_max", "surge_period_rel_diff", "pitch_period_rel_diff"):
        assert metrics[key]["met"] is True, (key, metrics[key])
