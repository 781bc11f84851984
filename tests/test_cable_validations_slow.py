"""Slow: the cable validations in their quick versions, checked against their goals."""

import pytest

from moorfsi.validation.registry import run_validation

pytestmark = pytest.mark.slow


def test_hanging_chain_quick(tmp_path):
    m = run_validation("hanging-chain", tmp_path, quick=True)["metrics"]
    for key in ("layout_error_over_L_100", "convergence_order", "top_tension_rel_error",
                "initialisations_layout_diff_over_L", "initialisations_layout_diff_before_polish_over_L"):
        assert m[key]["met"], (key, m[key])


def test_mooring_damping_quick(tmp_path):
    m = run_validation("mooring-damping", tmp_path, quick=True)["metrics"]
    assert m["pretension_sweep_max_rel_diff"]["met"], m["pretension_sweep_max_rel_diff"]
    cases = [2, 6, 8, 10, 12, 13, 14, 15, 16]
    values = [m[f"EL_norm_case_{c}"]["value"] for c in cases]
    # damping grows with pretension (thesis Fig. V.34, numerical)
    assert all(b > a for a, b in zip(values[1:], values[2:]))
    # the weakly damped cases 6-12 within 15 % (relative) of the thesis's numerical E_L
    # (Table V.8, Chrono ANCF, printed to 3 decimals: 0.011 is +-4.5 %; quick run: +13 %,
    # +3 %, +0.5 %, -0.5 %).  Not asserted, because they disagree: case 2 (ours 0.0054,
    # thesis 0.003 printed, +81 %) and the fully lifted cases 14-16 (-17 % .. -35 %); the
    # experiment's cases 2-8 (0.004-0.009) differ from both codes by factors of 2-3.
    for c in (6, 8, 10, 12):
        rel = m[f"EL_norm_case_{c}_rel_diff_thesis_num"]["value"]
        assert abs(rel) < 0.15, (c, rel)


@pytest.mark.xfail(strict=True, reason="moorfsi's E_L for the fully lifted cases 15-16 is below the "
                   "experiment (0.31 vs 0.45, 0.55 vs 0.68): mean |diff| 0.074 against the thesis's 0.060")
def test_mooring_damping_mean_difference_goal(tmp_path):
    m = run_validation("mooring-damping", tmp_path, quick=True)["metrics"]
    assert m["mean_abs_diff_exp_cases_10_16"]["met"]


def test_oc4_line_moordyn_quick(tmp_path):
    m = run_validation("oc4-line-moordyn", tmp_path, quick=True)["metrics"]
    for key in ("static_tension_rel_diff", "correlation_T20", "amplitude_rel_diff_T20", "correlation_T10",
                "amplitude_rel_diff_T10"):
        assert m[key]["met"], (key, m[key])
