"""The [waves] case-file section: clear errors, never a traceback."""

import math
import tomllib
from pathlib import Path

import numpy as np
import pydantic
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from moorfsi.build.waves import WaveInputError, build_wave
from moorfsi.case.waves import ALLOWED, WavesSection

CASES_DIR = Path(__file__).resolve().parents[1] / "cases"


def load(data, depth=30.0):
    section = WavesSection.model_validate(data)
    return build_wave(section, depth)


def test_each_type_builds():
    assert math.isclose(load({"type": "airy", "height": 1.0, "period": 8.0}).wavelength,
                        96.05398, rel_tol=1e-6)
    assert load({"type": "fenton", "height": 5.0, "period": 8.0, "n_fourier": 24}).wavelength > 96.05
    random = load({"type": "jonswap", "hs": 2.0, "tp": 9.0, "n_components": 100, "seed": 4})
    assert random.n_components == 100 and random.stretching == "wheeler"
    load({"type": "pierson-moskowitz", "hs": 2.0, "tp": 9.0, "n_components": 50})
    focused = load({"type": "focused", "tp": 1.0, "n_components": 29, "f_min": 0.6,
                    "f_max": 1.6, "focus_x": 7.0, "focus_time": 20.0,
                    "focus_amplitude": 0.06}, depth=0.4)
    assert abs(focused.elevation(7.0, 0.0, 20.0) - 0.06) < 1e-10
    t = np.arange(64) * 0.1
    record = 0.1 * np.sin(2 * np.pi * 0.5 * t)
    series = load({"type": "timeseries", "times": t.tolist(), "elevation": record.tolist()},
                  depth=2.0)
    assert np.allclose(series.elevation(0.0, 0.0, t), record - record.mean(), atol=1e-12)
    ramped = load({"type": "airy", "height": 1.0, "period": 8.0, "ramp_time": 16.0})
    assert ramped.elevation(0.0, 0.0, 0.0) == 0.0
    deep = load({"type": "airy", "height": 1.0, "period": 8.0, "deep_water": True})
    assert math.isinf(deep.depth)


@pytest.mark.parametrize("data, words", [
    ({"type": "airy", "height": 1.0}, ["needs", "period"]),
    ({"type": "airy", "height": 1.0, "period": 8.0, "hs": 2.0}, ["hs", "does not apply"]),
    ({"type": "storm"}, ["type"]),
    ({"type": "airy", "height": -1.0, "period": 8.0}, ["height"]),
    ({"type": "airy", "height": 1.0, "period": 8.0, "colour": "blue"}, ["colour"]),
    ({"type": "jonswap", "hs": 1.0, "tp": 8.0, "n_components": 10, "f_min": 0.3,
      "f_max": 0.2}, ["f_min"]),
    ({"type": "jonswap", "hs": 1.0, "tp": 8.0, "n_components": 10, "f_min": 0.2,
      "f_max": 0.3}, ["peak frequency"]),
    ({"type": "timeseries", "times": [0, 1, 2, 3]}, ["elevation"]),
])
def test_schema_errors_name_the_key(data, words):
    with pytest.raises(pydantic.ValidationError) as info:
        WavesSection.model_validate(data)
    text = str(info.value)
    for word in words:
        assert word in text


@pytest.mark.parametrize("data, depth, words", [
    ({"type": "fenton", "height": 20.0, "period": 8.0}, 30.0,
     ["waves.height = 20.0", "breaking limit", "Fenton 1990", "Miche", "H/H_max"]),
    ({"type": "airy", "height": 20.0, "period": 8.0}, 30.0, ["breaking limit"]),
    ({"type": "airy", "height": 1.0, "period": 20.0}, 5.0, ["waves.period", "Ursell"]),
    ({"type": "fenton", "height": 0.1, "period": 30.0}, 1.0, ["waves.period", "lambda/d"]),
    ({"type": "jonswap", "hs": 9.0, "tp": 6.0, "n_components": 10}, 10.0, ["waves.hs"]),
    ({"type": "timeseries", "file": "no_such_file.csv"}, 10.0, ["waves.file"]),
])
def test_environment_errors_name_the_key_and_value(data, depth, words):
    section = WavesSection.model_validate(data)
    with pytest.raises(WaveInputError) as info:
        build_wave(section, depth)
    for word in words:
        assert word in str(info.value)


def test_example_case_files_load_and_build():
    files = sorted(CASES_DIR.glob("*.toml"))
    waves_files = [p for p in files if "waves" in tomllib.loads(p.read_text())]
    assert len(waves_files) >= 2
    for path in waves_files:
        data = tomllib.loads(path.read_text())
        if "mooring" not in data and "bodies" not in data:
            # a waves (or fluid) case; a moored one or one of [[bodies]] has more
            assert set(data) <= {"name", "description", "environment", "waves", "fluid"}
        assert set(data["environment"]) <= {"depth", "gravity", "water_density"}
        section = WavesSection.model_validate(data["waves"])
        build_wave(section, data["environment"]["depth"],
                   data["environment"].get("gravity", 9.81), base_dir=path.parent)


KEYS = sorted(set().union(*ALLOWED.values()) | {"type", "heading", "deep_water", "stretching",
                                                "ramp_time", "gauges_x", "duration",
                                                "allow_out_of_range", "bogus"})
VALUES = st.one_of(
    st.none(), st.booleans(), st.integers(-5, 200),
    st.floats(allow_nan=True, allow_infinity=True, width=64),
    st.floats(0.01, 30.0), st.text(max_size=8),
    st.sampled_from(["airy", "fenton", "jonswap", "pierson-moskowitz", "focused",
                     "timeseries", "wheeler", "none", "stokes", "m0", "goda",
                     "endpoints"]),
    st.lists(st.floats(-1.0, 10.0), min_size=0, max_size=6),
)
TYPES = st.sampled_from(["airy", "fenton", "jonswap", "pierson-moskowitz", "focused",
                         "timeseries"])


@settings(max_examples=250, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(kind=TYPES, data=st.dictionaries(st.sampled_from(KEYS), VALUES, max_size=8),
       depth=st.floats(0.05, 500.0))
def test_loader_never_crashes(kind, data, depth):
    data = {"type": kind, **data} if "type" not in data else data
    if isinstance(data.get("n_components"), int) and data["n_components"] > 300:
        data["n_components"] = 300
    try:
        section = WavesSection.model_validate(data)
    except pydantic.ValidationError:
        return
    try:
        wave = build_wave(section, depth)
    except WaveInputError as exc:
        assert str(exc)
        return
    eta = wave.elevation(np.array([0.0, 1.0]), 0.0, 0.5)
    assert eta.shape == (2,)


@settings(max_examples=60, deadline=None)
@given(height=st.floats(0.01, 15.0), period=st.floats(2.0, 16.0), depth=st.floats(2.0, 300.0))
def test_regular_waves_either_build_or_explain(height, period, depth):
    for kind in ("airy", "fenton"):
        data = {"type": kind, "height": height, "period": period}
        if kind == "fenton":
            data["n_fourier"] = 12
        section = WavesSection.model_validate(data)
        try:
            wave = build_wave(section, depth)
        except WaveInputError as exc:
            assert "waves" in str(exc)
            continue
        assert np.isfinite(wave.wavelength)


def test_waves_command_writes_the_plots(tmp_path):
    from moorfsi.runs.waves_run import waves_command

    data = tomllib.loads((CASES_DIR / "focused_wave_V44.toml").read_text())
    section = WavesSection.model_validate(data["waves"])
    paths = waves_command(section, data["environment"]["depth"], tmp_path)
    names = {p.name for p in paths}
    assert names == {"waves_elevation.png", "waves_spectrum.png", "waves_profile.png",
                     "waves_velocity_profile.png"}
    assert all(p.stat().st_size > 1000 for p in paths)
    regular = WavesSection.model_validate({"type": "airy", "height": 1.0, "period": 8.0})
    paths = waves_command(regular, 30.0, tmp_path / "airy", gauges_x=[0.0, 10.0])
    assert {p.name for p in paths} == {"waves_elevation.png", "waves_profile.png",
                                       "waves_velocity_profile.png"}


def test_wave_plots_take_plain_arguments(tmp_path):
    """moorfsi.waves.plots needs a wave object, not a case."""
    from moorfsi.waves import Airy, Ramp
    from moorfsi.waves.plots import default_duration, plot_wave

    wave = Ramp(Airy(1.0, 8.0, 30.0), 16.0)
    assert default_duration(wave) == pytest.approx(10 * 8.0 + 16.0)
    paths = plot_wave(wave, tmp_path, gauges_x=[5.0], duration=40.0)
    assert {p.name for p in paths} == {"waves_elevation.png", "waves_profile.png",
                                       "waves_velocity_profile.png"}


EXTREMES = [1e-300, 1e-12, 1e-3, 1.0, 8.0, 1e3, 1e12, 1e300]


@pytest.mark.parametrize("kind", ["airy", "fenton", "jonswap"])
def test_extreme_values_give_clear_errors(kind):
    """Absurd but finite numbers: either a wave or a WaveInputError, never another error."""
    for a in EXTREMES:
        for period in EXTREMES:
            for depth in (1e-12, 1.0, 1e300):
                if kind == "jonswap":
                    data = {"type": kind, "hs": a, "tp": period, "n_components": 5}
                else:
                    data = {"type": kind, "height": a, "period": period}
                try:
                    build_wave(WavesSection.model_validate(data), depth)
                except pydantic.ValidationError:
                    pass
                except WaveInputError as exc:
                    assert "waves" in str(exc)
