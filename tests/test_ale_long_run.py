"""`moorfsi validate ale-long-run` (issue 15 item 11): total against updated ALE on a
free box in waves."""

import pytest


@pytest.mark.slow
def test_ale_long_run_validation_quick(tmp_path):
    """The box in waves for 10 periods with total and updated ALE (about 16 core-minutes):
    both finish, total ALE without an inverted element."""
    from moorfsi.validation.registry import run_validation

    metrics = run_validation("ale-long-run", tmp_path, quick=True)["metrics"]
    assert metrics["n_periods"]["met"] and metrics["inverted_elements_total_ale"]["met"]
    assert 0 < metrics["min_quality_total_ale"]["value"] <= 1
