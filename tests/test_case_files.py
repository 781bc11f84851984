"""Case-file validation: clear errors naming key, value and what is allowed; the CLI
exits non-zero and writes nothing; random and malformed files never give a traceback."""

import string
import subprocess
import sys
import tomllib
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from moorfsi.case import CaseError, load_case, load_case_text
from moorfsi.case.loader import load_case_data
from moorfsi.cli import default_case_path, main

BASE = default_case_path().read_text()


def mutate(old: str, new: str) -> str:
    assert old in BASE, old
    return BASE.replace(old, new, 1)


def test_default_case_loads():
    case = load_case(default_case_path())
    assert len(case.mooring.lines) == 3
    assert case.mooring.line_types[0].weight_in_water(case.environment) == pytest.approx(
        (0.0466 - 998.2 * 3.141592653589793 * 0.002675**2 / 4) * 9.81)


@pytest.mark.parametrize("old, new, expected", [
    ("EA = 6029.0", "EA = -6029.0", ["mooring.line_types.0.EA", "-6029.0", "greater than 0"]),
    ("EA = 6029.0", "EA = 0.0", ["mooring.line_types.0.EA", "0.0", "greater than 0"]),
    ("mass_per_length = 0.0466", "mass_per_length = 0.0",
     ["mooring.line_types.0.mass_per_length", "greater than 0"]),
    ("length = 16.71 }]\n\n[[mooring.lines]]\nname = \"2\"",
     "length = -3.0 }]\n\n[[mooring.lines]]\nname = \"2\"",
     ["mooring.lines.0.segments.0.length", "-3.0", "greater than 0"]),
    ("seabed_friction = 0.0", "seabed_fricton = 0.0", ["mooring.seabed_fricton", "unknown key"]),
    ("fairlead = [-0.817, 0.0, -0.28]", "fairlead = [-0.817, 0.0, -4.5]",
     ["mooring.lines.0.fairlead", "below the seabed"]),
    ("anchor = [-16.752, 0.0, -4.0]", "anchor = [-40.0, 0.0, -4.0]",
     ["mooring.lines.0.segments", "cannot reach", "max_strain"]),
    ('segments = [{ type = "chain", length = 16.71 }]\n\n[[mooring.lines]]\nname = "2"',
     'segments = [{ type = "chian", length = 16.71 }]\n\n[[mooring.lines]]\nname = "2"',
     ["mooring.lines.0.segments.0.type", "'chian'", "unknown segment type", "allowed: chain"]),
    ("depth = 4.0", "depth = \"deep\"", ["environment.depth", "'deep'"]),
    ("surge_sweep = { start = -0.5, stop = 0.5, step = 0.01 }",
     "surge_sweep = { start = -0.5, stop = 0.5, step = 0.0 }",
     ["statics.surge_sweep.step", "greater than 0"]),
])
def test_bad_input_names_key_value_and_rule(old, new, expected):
    with pytest.raises(CaseError) as info:
        load_case_text(mutate(old, new), source="case.toml")
    message = str(info.value)
    for fragment in expected:
        assert fragment in message, message


def test_not_toml_is_a_clear_error():
    with pytest.raises(CaseError, match="not valid TOML"):
        load_case_text("name = [unclosed", source="x.toml")


def test_missing_file_is_a_clear_error(tmp_path):
    with pytest.raises(CaseError, match="no such case file"):
        load_case(tmp_path / "nope.toml")


def test_cli_bad_case_exits_nonzero_and_writes_nothing(tmp_path, capsys):
    bad = tmp_path / "bad.toml"
    bad.write_text(mutate("EA = 6029.0", "EA = -1.0"))
    out = tmp_path / "out"
    assert main(["run", str(bad), "--out", str(out)]) == 2
    assert not out.exists()
    err = capsys.readouterr().err
    assert "mooring.line_types.0.EA" in err and "-1.0" in err
    assert main(["check", str(bad)]) == 2


def test_cli_default_run_writes_results(tmp_path):
    out = tmp_path / "run"
    assert main(["run", "--out", str(out)]) == 0
    for name in ("statics.json", "mooring_statics.png", "surge_sweep.csv", "case.toml"):
        assert (out / name).is_file()


def test_console_script_help():
    result = subprocess.run([sys.executable, "-m", "moorfsi.cli", "--help"],
                            capture_output=True, text=True, check=True)
    for word in ("run", "check", "validate"):
        assert word in result.stdout


def test_validate_list_names_the_contract_cases(capsys):
    assert main(["validate", "--list"]) == 0
    listing = capsys.readouterr().out
    for name in ("swmtf-statics", "pretension-tableV8", "oc4-pretension"):
        assert name in listing


# --- property-based: the loader either loads or raises CaseError, never anything else ---
toml_scalars = st.one_of(st.integers(-10**6, 10**6), st.floats(allow_nan=True),
                         st.text(string.printable, max_size=8), st.booleans())


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.text(max_size=300))
def test_random_text_never_crashes(text):
    try:
        load_case_text(text)
    except CaseError:
        pass


def _set_path(data, path, value):
    node = data
    for key in path[:-1]:
        node = node[key]
    node[path[-1]] = value


PATHS = [("environment", "depth"), ("mooring", "seabed_friction"),
         ("mooring", "line_types", 0, "EA"), ("mooring", "line_types", 0, "diameter"),
         ("mooring", "lines", 0, "anchor"), ("mooring", "lines", 1, "segments"),
         ("mooring", "lines", 2, "segments", 0, "length"), ("body", "pose"),
         ("body", "hydrostatics", "displaced_volume"), ("statics", "surge_sweep"),
         ("name",), ("mooring", "lines", 0, "name")]


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.sampled_from(PATHS), st.one_of(toml_scalars, st.lists(toml_scalars, max_size=7),
                                         st.dictionaries(st.text(string.ascii_lowercase,
                                                                 min_size=1, max_size=5),
                                                         toml_scalars, max_size=3)))
def test_malformed_values_load_or_say_why(path, value):
    data = tomllib.loads(BASE)
    _set_path(data, path, value)
    try:
        load_case_data(data)
    except CaseError as exc:
        assert str(exc).strip()


def test_cli_waves_command_writes_plots(tmp_path):
    case = default_case_path().parents[2] / "cases" / "fenton_regular.toml"
    assert main(["waves", str(case), "--out", str(tmp_path)]) == 0
    assert (tmp_path / "waves_elevation.png").is_file()


def test_cli_waves_without_waves_table_is_an_error(tmp_path, capsys):
    assert main(["waves", str(default_case_path()), "--out", str(tmp_path / "x")]) == 2
    assert "no [waves] table" in capsys.readouterr().err


def test_cli_runs_a_moordyn_file_statics(tmp_path):
    import json

    source = default_case_path().parents[2] / "cases" / "oc4_moordyn.dat"
    lines = [line for line in source.read_text().splitlines(keepends=True)
             if "TMax" not in line]
    statics_only = tmp_path / "oc4.dat"
    statics_only.write_text("".join(lines))
    out = tmp_path / "out"
    assert main(["run", str(statics_only), "--out", str(out)]) == 0
    data = json.loads((out / "static.json").read_text())
    assert set(data["lines"]) == {"1", "2", "3"}
    assert not (out / "line_1_tension.csv").exists()  # no TMax: statics only


DYNAMICS_CASE = default_case_path().parents[2] / "cases" / "mooring_dynamics_oc4.toml"


def run_modified_case(source, tmp_path, *replacements):
    """Write ``source`` with each (old, new) text replacement into tmp_path, run it with
    ``moorfsi run``; return the output folder (the exit status must be 0)."""
    text = source.read_text()
    for old, new in replacements:
        assert old in text, old
        text = text.replace(old, new)
    case = tmp_path / "case.toml"
    case.write_text(text)
    out = tmp_path / "out"
    assert main(["run", str(case), "--out", str(out)]) == 0
    return out


def test_cli_runs_ancf_dynamics_case(tmp_path):
    import json

    import numpy as np

    out = run_modified_case(DYNAMICS_CASE, tmp_path, ("duration = 10.0", "duration = 1.0"))
    series = np.loadtxt(out / "fairlead_tension.csv", delimiter=",", skiprows=1)
    assert series[-1, 0] == pytest.approx(1.0)
    summary = json.loads((out / "dynamics.json").read_text())
    statics = json.loads((out / "statics.json").read_text())
    for name in ("1", "2", "3"):
        # the ANCF static equilibrium agrees with the catenary statics
        assert summary["lines"][name]["static_fairlead_tension_N"] == pytest.approx(
            statics["lines"][name]["fairlead_tension_N"], rel=2e-3)
    # lines 2 and 3 mirror each other across the surge direction; the motion moves them
    assert series[:, 2] == pytest.approx(series[:, 3], rel=1e-6)
    assert np.ptp(series[:, 1]) > 0.5 and np.ptp(series[:, 2]) > 0.5
    assert (out / "fairlead_tension.png").is_file()


def test_dynamics_needs_line_mass(tmp_path):
    text = DYNAMICS_CASE.read_text().replace(
        "mass_per_length = 0.0466   # kg/m (Table V.10 prints 0.466, a typo: METHODS.md 25.15)\n"
        "diameter = 0.002675        # m, volume-equivalent diameter\n", "submerged_weight = 0.4\n")
    with pytest.raises(CaseError, match="needs mass_per_length"):
        load_case_text(text)


def test_large_step_against_the_seabed_contact_period_warns(tmp_path, capsys):
    run_modified_case(DYNAMICS_CASE, tmp_path, ("duration = 10.0", "duration = 0.05"),
                      ("time_step = 0.002 ", "time_step = 0.01 "))
    assert "seabed contact period" in " ".join(capsys.readouterr().out.split())


MOORED_BODY_CASE = default_case_path().parents[2] / "cases" / "moored_decay_oc4.toml"


def test_cli_runs_a_free_moored_body(tmp_path):
    import json

    import numpy as np

    out = run_modified_case(MOORED_BODY_CASE, tmp_path, ("duration = 30.0", "duration = 1.0"))
    series = np.loadtxt(out / "body_motion.csv", delimiter=",", skiprows=1)
    statics = json.loads((out / "statics.json").read_text())
    # released 5 cm off the quasi-static equilibrium: the lines pull it back
    assert series[0, 1] == pytest.approx(0.05, abs=1e-3)  # no steady force: equilibrium at 0
    assert series[-1, 1] < series[0, 1]
    # ANCF fairlead tensions near the quasi-static ones of the offset pose
    assert series[1, 7] > statics["lines"]["1"]["fairlead_tension_N"]
    assert np.all(np.isfinite(series[1:, 7:]))
    assert (out / "moored_body.png").is_file()


def test_free_body_and_prescribed_motion_exclude_each_other():
    text = MOORED_BODY_CASE.read_text().replace(
        "element_length = 0.8", "element_length = 0.8\nmotion = { amplitude = 0.1, period = 2.0 }")
    with pytest.raises(CaseError, match="not both"):
        load_case_text(text)


def test_cli_runs_a_fluid_case(tmp_path):
    import numpy as np

    source = default_case_path().parents[2] / "cases" / "fluid_sloshing.toml"
    out = run_modified_case(source, tmp_path, ("duration = 1.87 ", "duration = 0.004 "),
                            ("h_far = 2e-3", "h_far = 5e-3"))
    data = np.loadtxt(out / "gauges.csv", delimiter=",", skiprows=1, ndmin=2)
    assert data[-1, 0] == pytest.approx(0.004)
    # water volume conserved, left-wall crest at +a: the gauge reads about rho g (d/2 + a)
    assert np.ptp(data[:, 3]) < 1e-10 * data[0, 3]
    assert data[0, 4] == pytest.approx(998.2 * 9.81 * (0.025 + 0.005), rel=0.1)
    # third-order initial state (Tadjbakhsh & Keller normalisation: the wall crest is above a)
    from moorfsi.fluid.sloshing import ThirdOrderSloshingMode

    mode = ThirdOrderSloshingMode(tank_length=0.1, depth=0.05, amplitude=0.005)
    assert data[0, 5] == pytest.approx(float(mode.elevation(0.0, 0.0)), abs=5e-5)
    # NGSolve threads by default: the free cores of this machine (moorfsi.runs.threads)
    import json
    import os

    summary = json.loads((out / "fluid.json").read_text())
    assert 1 <= summary["threads_per_process"] <= os.cpu_count()
    assert "cores" in summary["threads_reason"]


CASES = Path(__file__).resolve().parents[1] / "cases"


def test_several_prescribed_motions_add_up_with_their_phases():
    """``[[dynamics.motion]]`` (cases/mooring_uncoupled_oc4.toml): each DOF moves as
    amplitude sin(2 pi t / period + phase) after its ramp, on top of the pose; a single
    ``motion = {...}`` table still reads as before."""
    import math

    from moorfsi.build.mooring import body_pose_function
    case = load_case(CASES / "mooring_uncoupled_oc4.toml")
    pose = body_pose_function(case)
    motions = {m.dof: m for m in case.dynamics.motion}
    assert set(motions) == {"surge", "heave", "pitch"}
    np.testing.assert_allclose(pose(0.0), [0.062, 0, 0, 0, 0, 0], atol=0)
    t = 5.3                                              # after the 3.42 s ramp
    expected = [0.062 + motions["surge"].amplitude * math.sin(2 * math.pi * t / 1.71 + motions["surge"].phase), 0.0,
                motions["heave"].amplitude * math.sin(2 * math.pi * t / 1.71 + motions["heave"].phase), 0.0,
                motions["pitch"].amplitude * math.sin(2 * math.pi * t / 1.71 + motions["pitch"].phase), 0.0]
    np.testing.assert_allclose(pose(t), expected, atol=1e-15)
    single = load_case(CASES / "mooring_dynamics_oc4.toml")
    assert single.dynamics.motion.phase == 0.0
    assert body_pose_function(single)(1.71 * 1.25)[0] == pytest.approx(0.1)


def test_a_motion_with_a_bad_phase_names_the_key():
    text = (CASES / "mooring_uncoupled_oc4.toml").read_text().replace("phase = -0.01902", 'phase = "late"')
    with pytest.raises(CaseError, match="phase"):
        load_case_text(text, source="case.toml")
