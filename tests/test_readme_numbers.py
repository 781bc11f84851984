"""Every number the README's validation tables quote for a non-fluid validation, re-run and
checked (issue 14 item 6): a change that moves a result fails here until the README says so.

Each validation runs once (``run_validation``, in-process), in the mode its README row names:
``--quick`` where the row says so, else the full case.  The numbers are read from the
README row itself and compared

* to the digits printed: |ours - printed| <= half a unit in the last printed digit (e.g.
  ``7.0e-8`` allows 6.95e-8 .. 7.05e-8, ``0.24 %`` 0.235 .. 0.245 %);
* for round-off results the README states a bound ("below 1e-14") and the test the same
  bound;
* the thesis's values the rows quote in brackets against the metric's reference.

The fluid validations (still-water, sloshing, wave-tank, cfd-mooring-loads) take minutes even with ``--quick``
and are checked by their own ``slow`` tests.
"""

from __future__ import annotations

import re
from decimal import Decimal
from pathlib import Path

import pytest

from moorfsi.validation.registry import run_validation

README = (Path(__file__).resolve().parents[1] / "README.md").read_text()
NUMBER = r"([-+]?\d+(?:\.\d+)?(?:e[-+]?\d+)?)"


def row(name: str) -> str:
    rows = [line for line in README.splitlines() if line.startswith(f"| `{name}`")]
    assert len(rows) == 1, f"README: {len(rows)} table rows for {name}"
    return rows[0]


def quoted(name: str, pattern: str) -> list[str]:
    """The numbers ``pattern`` (NUMBER for each) captures in the README row of ``name``."""
    match = re.search(pattern.replace("{N}", NUMBER), row(name))
    assert match, f"README row of {name} no longer says {pattern!r}: {row(name)}"
    return list(match.groups())


def assert_printed(value: float, text: str, what: str) -> None:
    """``value`` rounds to ``text``: within half a unit in its last printed digit."""
    printed = Decimal(text)
    half_unit = Decimal(1).scaleb(printed.as_tuple().exponent) / 2
    assert abs(Decimal(repr(float(value))) - printed) <= half_unit * Decimal("1.000001"), (
        f"{what}: ours {value!r}, README prints {text} (+- {half_unit})")


_RESULTS: dict = {}


def metrics(name: str, tmp_path_factory) -> dict:
    """The metrics of ``name``, run once per session in the README row's mode."""
    if name not in _RESULTS:
        quick = "(`--quick`)" in row(name)
        out = tmp_path_factory.mktemp(name)
        _RESULTS[name] = run_validation(name, out, quick=quick)["metrics"]
    return _RESULTS[name]


def value(m, key, scale=1.0):
    return m[key]["value"] * scale


# name -> list of (README pattern, function of the metrics giving the numbers in order)
CHECKS = {
    "pretension-tableV8": [
        (r"max TA0 error {N} %", lambda m: [value(m, "max_rel_error_TA0", 100)]),
        (r"max Ls/L error {N}", lambda m: [value(m, "max_error_Ls_over_L")]),
    ],
    "oc4-pretension": [
        (r"{N} N \(thesis {N} N\)", lambda m: [value(m, "pretension_N"), m["pretension_N"]["reference"]]),
    ],
    "hanging-chain": [
        (r"layout error {N} L at 100 elements \(thesis < {N} L\)",
         lambda m: [value(m, "layout_error_over_L_100"), m["layout_error_over_L_100"]["reference"]]),
        (r"order {N} \(goal {N}", lambda m: [value(m, "convergence_order"), 3.5]),
        (r"top tension within {N} of the catenary", lambda m: [value(m, "top_tension_rel_error")]),
        (r"agree to {N} L at rest", lambda m: [value(m, "initialisations_layout_diff_before_polish_over_L")]),
    ],
    "mooring-damping": [
        (r"sweep within {N} %", lambda m: [value(m, "pretension_sweep_max_rel_diff", 100)]),
        (r"from experiment {N} \(thesis {N}:",
         lambda m: [value(m, "mean_abs_diff_exp_cases_10_16"), m["mean_abs_diff_exp_cases_10_16"]["reference"]]),
        (r"thesis - 1\\\| {N} %", lambda m: [value(m, "mean_abs_rel_diff_thesis_num", 100)]),
        (r"cases 6-12 within {N} %",
         lambda m: [100 * max(abs(m[f"EL_norm_case_{c}_rel_diff_thesis_num"]["value"]) for c in (6, 8, 10, 12))]),
        (r"case 2 {N} %", lambda m: [value(m, "EL_norm_case_2_rel_diff_thesis_num", 100)]),
        (r"15-16 {N} % and {N} %", lambda m: [value(m, "EL_norm_case_15_rel_diff_thesis_num", 100),
                                            value(m, "EL_norm_case_16_rel_diff_thesis_num", 100)]),
    ],
    "oc4-line-moordyn": [
        (r"static {N} apart", lambda m: [value(m, "static_tension_rel_diff")]),
        (r"correlation {N} / {N}", lambda m: [value(m, "correlation_T20"), value(m, "correlation_T10")]),
        (r"amplitude {N} % / {N} %", lambda m: [value(m, "amplitude_rel_diff_T20", 100),
                                              value(m, "amplitude_rel_diff_T10", 100)]),
    ],
    "oc4-uncoupled": [
        (r"tension amplitude {N} / {N} / {N} \(thesis's two models {N} / {N} / {N}\)",
         lambda m: [value(m, f"quasi_static_over_dynamic_line{i}") for i in (1, 2, 3)]
         + [m[f"quasi_static_over_dynamic_line{i}"]["reference"] for i in (1, 2, 3)]),
        (r"quasi-static lag {N} / {N} / {N} deg \(thesis about {N}\)",
         lambda m: [value(m, f"quasi_static_phase_lag_deg_line{i}") for i in (1, 2, 3)]
         + [m["quasi_static_phase_lag_deg_line1"]["reference"]]),
        (r"dynamic within {N} / {N} / {N} % of MoorDyn",
         lambda m: [value(m, f"dynamic_vs_moordyn_line{i}", 100) for i in (1, 2, 3)]),
    ],
    "stabilisation-1dof": [
        (r"{N} of the 6 thesis thresholds", lambda m: [value(m, "thresholds_met")]),
        (r"thesis/ours {N}, {N}, {N}, {N}, {N}, {N}\)", lambda m: [
            value(m, f"{kind}_1pct_C_am_dt_{dt}_ratio")
            for dt in ("1e-4", "1e-3", "1e-2") for kind in ("gain", "period")]),
        (r"{N} of 6 as a full period", lambda m: [value(m, "thresholds_met_full_period")]),
        (r"ours {N} % per half period, {N} % per full period",
         lambda m: [value(m, "gain_at_C_am_2_dt_1e-2", 100), value(m, "gain_full_period_at_C_am_2_dt_1e-2", 100)]),
    ],
    "floating-box": [
        (r"\| {N} and {N} \(goal", lambda m: [value(m, "heave_period_rel_error"), value(m, "pitch_period_rel_error")]),
        (r"order {N} \(backward Euler\) and {N} \(mid-point\)",
         lambda m: [value(m, "energy_error_order"), value(m, "energy_error_order_midpoint")]),
    ],
    "oc4-moored-static-consistency": [
        (r"offset {N} and tensions {N}", lambda m: [value(m, "offset_rel_diff"), value(m, "tension_rel_diff_max")]),
        (r"periods {N} % and {N} %", lambda m: [value(m, "surge_period_rel_diff", 100),
                                              value(m, "pitch_period_rel_diff", 100)]),
    ],
    "fenton-raschii": [
        (r"max relative difference {N} ", lambda m: [value(m, "max_rel_diff")]),
        (r"; {N} at 1e-12\)", lambda m: [value(m, "crest_rel_diff_raschii_tol_1e-12")]),
    ],
    "jonswap-hs": [
        (r"\| {N} % \(goal 1 %\)", lambda m: [value(m, "hs_rel_error", 100)]),
        (r"level within {N} % of DNV", lambda m: [abs(value(m, "dnv_level_rel_diff", 100))]),
        (r"{N} % high in Hs", lambda m: [value(m, "goda_literal_hs_rel_error", 100)]),
    ],
    "focused-wave-V44": [
        (r"focus at {N} s \(thesis {N} s\)", lambda m: [value(m, "focus_time_group_velocity_s"),
                                                      m["focus_time_group_velocity_s"]["reference"]]),
        (r"is a {N} m shift \(thesis {N} m\)", lambda m: [value(m, "focus_shift_group_velocity_m"),
                                                        m["focus_shift_group_velocity_m"]["reference"]]),
        (r"second-order crest {N} m from the thesis's Hs scale \(thesis {N} m\)",
         lambda m: [value(m, "second_order_crest_m"), m["second_order_crest_m"]["reference"]]),
        (r"crest {N} m \(thesis {N} m\) \|",
         lambda m: [value(m, "second_order_hs_scale_m"), m["second_order_hs_scale_m"]["reference"]]),
    ],
}

#: round-off results: (README pattern of the bound, metric key); ours must be below it
BOUNDS = {
    "jonswap-hs": [(r"equal to DNV's below {N}", "dnv_shape_rel_diff")],
    "focused-wave-V44": [(r"to below {N} m \(by construction\)", "focus_elevation_error_m")],
}


@pytest.mark.parametrize("name", sorted(CHECKS))
def test_readme_numbers(name, tmp_path_factory):
    m = metrics(name, tmp_path_factory)
    for pattern, numbers in CHECKS[name]:
        texts = quoted(name, pattern)
        ours = numbers(m)
        assert len(texts) == len(ours), pattern
        for text, number in zip(texts, ours):
            assert_printed(number, text, f"{name}: {pattern}")
    for pattern, key in BOUNDS.get(name, []):
        (bound,) = quoted(name, pattern)
        assert abs(m[key]["value"]) < float(bound), (name, key, m[key]["value"], bound)


def test_lagged_added_mass_readme_row(tmp_path_factory):
    m = metrics("lagged-added-mass", tmp_path_factory)
    (sequence,) = re.search(r"\[([-\d, ]+)\] exactly", row("lagged-added-mass")).groups()
    assert m["sequence"]["value"] == [float(v) for v in sequence.split(",")]
    # "stabilised spectral radius 1 for dt/T 1e-5..0.3": 1 to the metric's goal, 1e-9
    assert "spectral radius 1 for dt/T 1e-5..0.3" in row("lagged-added-mass")
    assert abs(m["stabilised_spectral_radius_max"]["value"] - 1.0) <= 1e-9


def test_every_non_fluid_validation_row_is_checked():
    """A new validation row in the README gets its numbers checked here too."""
    fluid = {"still-water", "sloshing", "wave-tank", "cfd-mooring-loads"}
    no_numbers = {"swmtf-statics"}                       # "plot + CSV"
    names = set(re.findall(r"^\| `([a-zA-Z0-9-]+)`", README, re.M))
    from moorfsi.validation.registry import available_cases
    names &= set(available_cases())
    assert names - fluid - no_numbers - {"lagged-added-mass"} == set(CHECKS)
    assert "plot + CSV" in row("swmtf-statics")


def test_readme_fenton_wavelength():
    """The waves tour's ``fenton.wavelength  # 4.6544 m``, to the digits printed."""
    from moorfsi.waves import Fenton
    (text,) = re.search(r"fenton\.wavelength\s+# {N} m".replace("{N}", NUMBER), README).groups()
    assert_printed(Fenton(height=0.20608, period=1.71, depth=4.0, n_fourier=30).wavelength, text,
                   "Fenton wavelength")
