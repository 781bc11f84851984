"""focused-wave (thesis V.4.4, issue 15 item 6): the peak-frequency estimate on signals whose
answer is known, and the two runs' case texts.  The coupled runs are the slow test."""

from __future__ import annotations

import numpy as np
import pytest

from moorfsi.case.loader import load_case
from moorfsi.validation import focused_wave
from moorfsi.validation.registry import ValidationContext


@pytest.mark.parametrize("frequency", [0.93, 0.97, 1.0, 1.23])
def test_peak_frequency_of_a_ringing_response(frequency):
    # a 20 s record, uneven steps, a decaying ringing plus a slower drift and noise
    rng = np.random.default_rng(1)
    t = np.cumsum(rng.uniform(2e-3, 3e-3, 8000))
    t = t[t < 20.0]
    signal = (np.exp(-0.15 * np.abs(t - 12.0)) * np.cos(2 * np.pi * frequency * t)
              + 0.2 * np.sin(2 * np.pi * 0.1 * t) + 0.01 * rng.standard_normal(len(t)))
    # the record's resolution is 1/20 = 0.05 Hz; the padded, refined peak is far finer
    assert focused_wave.peak_frequency(t, signal) == pytest.approx(frequency, abs=0.005)


def test_the_two_runs_differ_in_the_stabilisation_and_duration_only(tmp_path):
    text = ValidationContext.case_path("fluid_focused_wave.toml").read_text()
    texts = focused_wave._texts(text, quick=False)
    cases = {}
    for label, body in texts.items():
        (tmp_path / f"{label}.toml").write_text(body)
        cases[label] = load_case(tmp_path / f"{label}.toml")
    stabilised, unstabilised = cases["stabilised"], cases["unstabilised"]
    assert stabilised.fluid.coupling.added_mass_scale == 1.0
    assert unstabilised.fluid.coupling.added_mass_scale == 0.0
    assert unstabilised.fluid.duration == focused_wave.UNSTABILISED_DURATION
    assert stabilised.fluid.duration == 20.0
    assert stabilised.fluid.bodies == unstabilised.fluid.bodies and stabilised.waves == unstabilised.waves
    body = stabilised.fluid.bodies[0]
    # the case's mass floats the hull 0.100 m deep (50.0 kg/m on a 0.5 m hull)
    assert body.mass / (998.2 * 0.5) == pytest.approx(0.100, abs=2e-4)
    quick = load_case_text(tmp_path, focused_wave._texts(text, quick=True)["stabilised"])
    assert quick.fluid.tank.h_surface == 0.025 and quick.fluid.bodies[0].h_wall == 0.0125


def load_case_text(folder, text):
    (folder / "quick.toml").write_text(text)
    return load_case(folder / "quick.toml")


@pytest.mark.slow
def test_focused_wave_quick_runs_and_is_scored(tmp_path):
    """The quick validation (coarse mesh, the whole 20 s record): the unstabilised run fails,
    the stabilised one finishes; the numbers are in docs/fsi.md."""
    from moorfsi.validation.registry import run_validation

    metrics = run_validation("focused-wave", tmp_path, quick=True)["metrics"]
    assert metrics["stable_unstabilised"]["value"] is False
    assert 0.5 < metrics["heave_peak_hz"]["value"] < 1.5
