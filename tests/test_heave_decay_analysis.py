"""The heave-decay analysis (``moorfsi.validation.heave_decay``): period and crest
decrement of a decaying record, whole and over the window above the noise floor, on
closed-form damped oscillations."""

from __future__ import annotations

import math

import numpy as np
import pytest

from moorfsi.validation.heave_decay import analysis_window, decay_measures, window_measures

RELEASE = -0.0254


def damped(t, period, decrement, release=RELEASE):
    """A decay from a trough at t = 0: release cos(w t) e^(-decrement t / period)."""
    return release * np.cos(2 * math.pi * t / period) * np.exp(-decrement * t / period)


def test_the_whole_record_gives_the_period_and_the_decrement():
    t = np.arange(0.0, 4.0, 1e-4)
    measures = decay_measures(t, damped(t, 0.6, 1.0))
    assert measures["period"] == pytest.approx(0.6, rel=1e-3)
    # crests of e^(-t/T) cos: the ratio per cycle is e^1 exactly (the cosine's peaks shift
    # by the same amount in every cycle)
    assert measures["decrement"] == pytest.approx(1.0, rel=1e-3)


def test_the_window_keeps_the_crests_above_five_percent_of_the_release():
    t = np.arange(0.0, 4.0, 1e-4)
    reference = decay_measures(t, damped(t, 0.6, 1.0))
    # crests 0.61 x 25.4 mm e^-n: 15.4, 5.7, 2.1, 0.77 mm; 5 % of the release is 1.27 mm
    assert analysis_window(reference, RELEASE) == (6, 3)
    assert analysis_window(reference, RELEASE, floor_fraction=0.02) == (8, 4)


def test_noise_below_the_floor_moves_the_whole_record_not_the_window():
    """A residual motion of 0.3 mm (a sinusoid at another period) ruins the whole-record
    period but leaves the windowed one within 1 %, and the decrement within the issue's 10 %
    (measured: +7 %; 0.3 mm is 14 % of the third crest, 2.1 mm, the window's smallest)."""
    t = np.arange(0.0, 4.0, 1e-4)
    clean = decay_measures(t, damped(t, 0.6, 1.0))
    noisy = decay_measures(t, damped(t, 0.6, 1.0) + 3e-4 * np.sin(2 * math.pi * t / 0.83))
    crossings, crests = analysis_window(clean, RELEASE)
    window = window_measures(noisy, crossings, crests)
    assert abs(noisy["period"] / clean["period"] - 1) > 0.05
    assert window["period"] == pytest.approx(0.6, rel=0.01)
    assert window["decrement"] == pytest.approx(1.0, rel=0.10)


def test_a_record_too_short_for_the_window_gives_nan():
    t = np.arange(0.0, 1.0, 1e-4)
    assert math.isnan(window_measures(decay_measures(t, damped(t, 0.6, 1.0)), 6, 3)["period"])
    with pytest.raises(ValueError, match="crest"):
        analysis_window(decay_measures(t, damped(t, 0.6, 4.0)), RELEASE)


def test_replace_keys_sets_a_dotted_key_in_its_table_only():
    from moorfsi.validation._side_by_side import replace_keys

    text = ("[fluid]\nduration = 4.0\n[fluid.tank]\nh_surface = 0.012\n"
            "[[fluid.zones]]\nname = \"left\"\nh_surface = 0.04\n[[fluid.zones]]\nh_surface = 0.05\n")
    assert replace_keys(text, {"fluid.tank.h_surface": "0.02", "duration": "1.25"}) == text.replace(
        "0.012", "0.02").replace("4.0", "1.25")
    assert replace_keys(text, {"fluid.zones.h_surface": "0.06"}).count("h_surface = 0.06") == 2
    assert replace_keys(text, {"h_surface": "0.03"}).count("h_surface = 0.03") == 3


def test_the_level_given_is_the_one_the_crossings_are_about():
    """A decay about +0.5 mm: measured about +0.5 mm it is the clean decay; about z = 0
    its crossings move (by 0.5 / (2 pi / 0.6 x crest) s each)."""
    t = np.arange(0.0, 2.0, 1e-4)
    shifted = damped(t, 0.6, 1.0) + 5e-4
    about_level = decay_measures(t, shifted, level=5e-4)
    clean = decay_measures(t, damped(t, 0.6, 1.0))
    np.testing.assert_allclose(about_level["crossings"], clean["crossings"], atol=1e-6)
    assert not np.allclose(decay_measures(t, shifted, level=0.0)["crossings"], clean["crossings"], atol=1e-3)


def test_the_fine_mesh_case_is_the_case_with_smaller_cells_over_the_window():
    """The full validation's finer mesh: the example case with 2/3 of its band and wall
    sizes and a record that still holds the analysis window of the reference (six zero
    crossings, the last at 1.71 s), the physics keys unchanged."""
    from moorfsi.case.loader import load_case_text
    from moorfsi.validation._side_by_side import replace_keys
    from moorfsi.validation.heave_decay import FINE_MESH
    from moorfsi.validation.registry import ValidationContext

    text = ValidationContext.case_path("fluid_heave_decay.toml").read_text()
    case, fine = load_case_text(text).fluid, load_case_text(replace_keys(text, FINE_MESH)).fluid
    assert fine.tank.h_surface == pytest.approx(case.tank.h_surface * 2 / 3)
    assert fine.bodies[0].h_wall == pytest.approx(case.bodies[0].h_wall * 2 / 3)
    assert 1.71 < fine.duration < case.duration
    assert fine.initial == case.initial and fine.zones == case.zones and fine.coupling == case.coupling
    assert fine.bodies[0].mass == case.bodies[0].mass
