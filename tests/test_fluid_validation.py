"""Quick versions of the fluid validation cases (slow: minutes)."""

import json

import pytest


@pytest.mark.slow
def test_still_water_quick(tmp_path):
    from moorfsi.validation.registry import run_validation
    run_validation("still-water", tmp_path, quick=True)
    metrics = json.loads((tmp_path / "still-water" / "metrics.json").read_text())["metrics"]
    assert metrics["max_spurious_velocity_m_s"]["value"] < 1e-3
    assert metrics["volume_change_rel"]["value"] < 1e-4


@pytest.mark.slow
def test_sloshing_quick(tmp_path):
    """Quick V.2.1 (h = 2.5 mm, dt = 2.4, 1.2, 0.6 ms, 5 periods; 9 min on the 2-core
    machine shared with one other run).  Reference: the third-order standing wave with the
    air's frequency correction (docs/sloshing.md).  The quick mesh meets the correlation
    goal; its period error and amplitude loss are the 2.5 mm mesh's spatial error (the goals
    are asserted on the full validation below), so they are pinned here to their measured
    values of 2026-12-18 (period error 0.135 %, loss 0.67 % per period, order against the
    reference 0.67), each within the stated band."""
    from moorfsi.validation.registry import run_validation
    run_validation("sloshing", tmp_path, quick=True)
    metrics = json.loads((tmp_path / "sloshing" / "metrics.json").read_text())["metrics"]
    value = {name: metric["value"] for name, metric in metrics.items()}
    # the air-corrected reference fits better than the single fluid and the linear wave
    assert value["correlation_error"] < value["correlation_error_single_phase"]
    assert value["correlation_error"] < value["correlation_error_vs_linear"]
    assert value["volume_change_rel"] < 1e-4
    assert value["correlation_error"] <= 4e-4                          # issue 14 goal
    assert value["period_rel_error"] == pytest.approx(1.35e-3, abs=1e-4)
    assert value["amplitude_loss_per_period"] == pytest.approx(6.7e-3, abs=1e-3)
    assert value["temporal_order_vs_reference"] == pytest.approx(0.67, abs=0.05)


@pytest.mark.slow
def test_sloshing_full_meets_the_issue_14_goals(tmp_path):
    """Full V.2.1 (h = 1.25 mm, dt = 2.4, 1.2, 0.6 ms, 5 periods; 32 minutes here), the
    mesh where the spatial error is below the temporal one: every issue-14 goal.  Measured
    2026-12-18: correlation error 0.0074 % (goal 0.04 %), period error 0.041 % (0.1 %),
    order against the reference 0.95 (0.8, the thesis's Fig. V.4 slope), amplitude loss
    0.235 % per period (0.5 %)."""
    from moorfsi.validation.registry import run_validation
    run_validation("sloshing", tmp_path, quick=False)
    metrics = json.loads((tmp_path / "sloshing" / "metrics.json").read_text())["metrics"]
    value = {name: metric["value"] for name, metric in metrics.items()}
    assert value["correlation_error"] <= 4e-4
    assert value["period_rel_error"] < 1e-3
    assert value["temporal_order_vs_reference"] >= 0.8
    assert abs(value["amplitude_loss_per_period"]) <= 5e-3
    assert value["volume_change_rel"] < 1e-4
