"""The statics validation cases run and meet their goals (issue 2 items 2-4)."""

import json

import pytest

from moorfsi.validation.registry import run_validation


@pytest.mark.parametrize("name", ["pretension-tableV8", "oc4-pretension", "swmtf-statics"])
def test_statics_validation_meets_goals(name, tmp_path):
    result = run_validation(name, tmp_path, quick=True)
    written = json.loads((tmp_path / name / "metrics.json").read_text())
    assert written["case"] == name
    assert (tmp_path / name / "report.md").is_file()
    failed = {k: m for k, m in result["metrics"].items() if m["met"] is False}
    assert not failed, failed


def test_table_v8_contract_metrics(tmp_path):
    metrics = run_validation("pretension-tableV8", tmp_path)["metrics"]
    assert metrics["max_rel_error_TA0"]["value"] <= 0.01
    assert metrics["max_error_Ls_over_L"]["value"] <= 0.01


def test_oc4_pretension_close_to_thesis(tmp_path):
    metrics = run_validation("oc4-pretension", tmp_path)["metrics"]
    assert metrics["pretension_N"]["value"] == pytest.approx(8.33, rel=0.01)
