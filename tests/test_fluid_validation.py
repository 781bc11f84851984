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
    """Quick V.2.1 (h = 5 mm, dt = 2.4, 1.2, 0.6 ms, 5 periods; 5 min on the 2-core
    machine alone, 12-14 min shared).  Reference: the third-order standing wave (docs/sloshing.md)."""
    from moorfsi.validation.registry import run_validation
    run_validation("sloshing", tmp_path, quick=True)
    metrics = json.loads((tmp_path / "sloshing" / "metrics.json").read_text())["metrics"]
    assert metrics["period_rel_error"]["value"] < 0.01          # measured 0.0051 (quick)
    assert metrics["correlation_error"]["value"] < 0.02         # measured 0.0065 (quick; 0.0191 vs linear)
    # the third-order reference fits better than the linear one
    assert metrics["correlation_error"]["value"] < metrics["correlation_error_vs_linear"]["value"]
    assert metrics["volume_change_rel"]["value"] < 1e-4
    # the contract's goal, asserted (measured 0.7995 before the solver speed-up, 0.878 after;
    # docs/sloshing.md): self-convergence of the gauge signal over the three dt
    assert metrics["temporal_order"]["value"] >= 0.8
    assert "amplitude_loss_per_period" in metrics
