"""The issue-3 validation cases in their quick versions (slow: raschii period solves)."""

import pytest

from moorfsi.validation.registry import available_cases, run_validation

CASES = {"fenton-raschii": "max_rel_diff", "jonswap-hs": "hs_rel_error",
         "focused-wave-V44": "focus_elevation_error_m"}


def test_cases_are_registered():
    cases = available_cases()
    for name in CASES:
        assert name in cases


@pytest.mark.slow
@pytest.mark.parametrize("name", sorted(CASES))
def test_validation_quick_meets_goals(name, tmp_path):
    result = run_validation(name, tmp_path, quick=True)
    metrics = result["metrics"]
    assert CASES[name] in metrics
    for key, metric in metrics.items():
        assert metric["met"] in (True, None), (key, metric)
    assert (tmp_path / name / "report.md").exists()
    assert list((tmp_path / name).glob("*.png"))
