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
    air's frequency correction (docs/sloshing.md).  Every issue-14 goal is asserted; measured
    2026-12-18: correlation error 0.040 % (goal 0.04 %, met), period error 0.135 % (goal
    0.1 %, not met: the spatial error of h = 2.5 mm), order against the reference 0.67 (goal
    0.8, not met), amplitude loss 0.67 % per period (goal 0.5 %, not met), so this test fails
    today (issue 14 items 1-2 open).  The full validation (h = 1.25 mm, 32 minutes) meets
    these four and misses the self-convergence order (docs/sloshing.md)."""
    from moorfsi.validation.registry import run_validation
    run_validation("sloshing", tmp_path, quick=True)
    metrics = json.loads((tmp_path / "sloshing" / "metrics.json").read_text())["metrics"]
    value = {name: metric["value"] for name, metric in metrics.items()}
    # the air-corrected reference fits better than the single fluid and the linear wave
    assert value["correlation_error"] < value["correlation_error_single_phase"]
    assert value["correlation_error"] < value["correlation_error_vs_linear"]
    assert value["volume_change_rel"] < 1e-4
    assert value["temporal_order"] >= 0.8              # self-convergence (measured 1.05)
    assert value["correlation_error"] <= 4e-4
    assert value["period_rel_error"] < 1e-3
    assert value["temporal_order_vs_reference"] >= 0.8
    assert abs(value["amplitude_loss_per_period"]) <= 5e-3
