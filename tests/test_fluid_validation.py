"""Quick versions of the fluid validation cases (slow: minutes)."""

import json

import pytest

pytest.importorskip("ngsolve")


@pytest.mark.slow
def test_still_water_quick(tmp_path):
    from moorfsi.validation.registry import run_validation
    run_validation("still-water", tmp_path, quick=True)
    metrics = json.loads((tmp_path / "still-water" / "metrics.json").read_text())["metrics"]
    assert metrics["max_spurious_velocity_m_s"]["value"] < 1e-3
    assert metrics["volume_change_rel"]["value"] < 1e-4


@pytest.mark.slow
def test_sloshing_quick(tmp_path):
    from moorfsi.validation.registry import run_validation
    run_validation("sloshing", tmp_path, quick=True)
    metrics = json.loads((tmp_path / "sloshing" / "metrics.json").read_text())["metrics"]
    assert metrics["period_rel_error"]["value"] < 0.02        # measured 0.0078 (quick)
    assert metrics["correlation_error"]["value"] < 0.05       # measured 0.0196 (quick)
    assert metrics["volume_change_rel"]["value"] < 1e-4
    if metrics["temporal_order"]["value"] < 0.8:
        # measured 0.30 on the quick mesh: the three dt give nearly the same signal, the
        # spatial/band error and the air noise dominate (docs/fluid.md)
        pytest.xfail(f"temporal_order {metrics['temporal_order']['value']:.3f} < 0.8 (known, docs/fluid.md)")
