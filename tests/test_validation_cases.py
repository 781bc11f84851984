"""Validation case files and the example cases describe the same models (issue 12: a case
file and its validation must not silently disagree)."""

from pathlib import Path

import pytest

from moorfsi.case import load_case
from moorfsi.validation.registry import ValidationContext

CASES = Path(__file__).resolve().parents[1] / "cases"


def test_the_oc4_validation_model_is_the_example_case():
    validation = load_case(ValidationContext.case_path("oc4_moored_1to50.toml")).model_dump()
    example = load_case(CASES / "moored_decay_oc4.toml").model_dump()
    statics = load_case(CASES / "mooring_statics_oc4.toml").model_dump()
    dynamics = load_case(CASES / "mooring_dynamics_oc4.toml").model_dump()
    assert (validation["environment"] == example["environment"] == statics["environment"]
            == dynamics["environment"])
    # the OC4 1:50 model was tested in fresh water (thesis Table V.2): 998.2 kg/m^3
    # everywhere (1025 is the prototype's sea water, oc4_moordyn.dat)
    assert validation["environment"]["water_density"] == 998.2
    assert validation["mooring"] == example["mooring"]
    for key in ("mass", "inertia", "centre_of_gravity", "hydrostatics", "pose"):
        assert validation["body"][key] == example["body"][key], key
    assert validation["dynamics"]["seabed_stiffness"] == example["dynamics"]["seabed_stiffness"]


# --- the fluid validations: their case files and the example cases of the same tanks ---

def assert_same(a, b, rel=1e-4, where="case"):
    """Equal dumps, floats to ``rel`` (the files round the validations' exact numbers)."""
    if isinstance(a, dict):
        assert set(a) == set(b), f"{where}: keys {sorted(set(a) ^ set(b))}"
        for key in a:
            assert_same(a[key], b[key], rel, f"{where}.{key}")
    elif isinstance(a, list):
        assert len(a) == len(b), where
        for k, (x, y) in enumerate(zip(a, b)):
            assert_same(x, y, rel, f"{where}[{k}]")
    elif isinstance(a, float) and not isinstance(b, bool):
        assert a == pytest.approx(b, rel=rel, abs=1e-12), where
    else:
        assert a == b, where


def fluid_cases():
    from moorfsi.validation.fluid import case_data
    return {name: case_data(name) for name in ("still_water.toml", "sloshing.toml", "wave_tank.toml")}


def test_every_fluid_validation_case_file_loads():
    from moorfsi.case.loader import load_case_data
    for name, data in fluid_cases().items():
        case = load_case_data(data, name)
        assert case.run_kind() == "fluid", name


def test_the_wave_tank_validation_case_is_the_example_case():
    validation = load_case(ValidationContext.case_path("wave_tank.toml")).model_dump()
    example = load_case(CASES / "fluid_wave_tank.toml").model_dump()
    for key in ("name", "description"):
        validation.pop(key), example.pop(key)
    v_tank, e_tank = validation["fluid"]["tank"], example["fluid"]["tank"]
    # known differences, kept explicit: the example's h_far = 0.1 m grades the rows below
    # the band faster than the validation's 20 rows (the same 27 rows, other levels) ...
    assert e_tank.pop("h_far") == 0.1
    assert v_tank.pop("h_far") == pytest.approx(20 * v_tank["h_surface"], rel=1e-4)
    # ... and its gauges are rounded to the same vertical mesh lines
    dx = v_tank["dx"]
    lines = [[round(x / dx) for x in case["fluid"].pop("elevation_gauges")] for case in (validation, example)]
    assert lines[0] == lines[1]
    # ... and it runs 12 periods (a first look), the validation 40 (two round trips of the
    # tank before its 5-period window)
    assert example["fluid"].pop("duration") == pytest.approx(12 * 0.8)
    assert validation["fluid"].pop("duration") == pytest.approx(40 * 0.8)
    assert_same(validation, example, rel=2e-4)


def test_the_wave_tank_validation_sets_its_case_file_tank():
    """wave_tank_case(quick_setup()) is wave_tank.toml with the exact numbers."""
    from moorfsi.validation.wave_tank import full_setup, quick_setup, wave_tank_case
    case, wave = wave_tank_case(quick_setup())
    assert case.waves.height == wave.height and case.fluid.tank.h_far == 20 * case.fluid.tank.h_surface
    assert_same(case.model_dump(), load_case(ValidationContext.case_path("wave_tank.toml")).model_dump())
    full, _ = wave_tank_case(full_setup())
    assert full.fluid.tank.dx == pytest.approx(case.fluid.tank.dx / 2)
    assert full.fluid.dt_max == 1e-3 and full.fluid.duration == pytest.approx(32.0)


def test_the_sloshing_validation_case_is_the_example_case():
    from moorfsi.validation.fluid import GAUGE, REDISTANCE_INTERVAL, SLOSHING_MESH, SLOSHING_STEPS, sloshing_case, sloshing_mode
    validation = sloshing_case().model_dump()
    example = load_case(CASES / "fluid_sloshing.toml").model_dump()
    # the refinement ladder's keys (h, dt, duration, redistancing), here its first quick run
    ladder = {"dt_max": SLOSHING_STEPS[0], "redistance_every": round(REDISTANCE_INTERVAL / SLOSHING_STEPS[0])}
    for key, value in ladder.items():
        assert validation["fluid"].pop(key) == value, key
        example["fluid"].pop(key)
    assert validation["fluid"]["tank"].pop("h_far") == SLOSHING_MESH["quick"]
    example["fluid"]["tank"].pop("h_far")
    mode = sloshing_mode(sloshing_case())
    assert validation["fluid"].pop("duration") == pytest.approx(5 * mode.period, rel=1e-4)
    example["fluid"].pop("duration")
    assert tuple(validation["fluid"]["pressure_gauges"][0]) == GAUGE
    assert validation["fluid"].pop("elevation_gauges") == []   # it records the pressure only
    example["fluid"].pop("elevation_gauges")
    for key in ("name", "description"):
        validation.pop(key), example.pop(key)
    assert_same(validation, example, rel=0.0)


def test_the_still_water_validation_case():
    from moorfsi.validation.fluid import STILL_WATER_FULL, still_water_case
    quick = still_water_case(True)
    assert quick.model_dump() == load_case(ValidationContext.case_path("still_water.toml")).model_dump()
    assert (quick.fluid.tank.length, quick.fluid.tank.height, quick.fluid.tank.depth) == (0.2, 0.1, 0.05)
    assert (quick.fluid.tank.h_far, quick.fluid.dt_max, quick.fluid.duration) == (1e-2, 2e-3, 5.0)
    full = still_water_case(False).fluid
    assert (full.tank.length, full.tank.height, full.tank.depth, full.tank.h_far, full.dt_max) == (
        STILL_WATER_FULL["length"], STILL_WATER_FULL["height"], 0.1, STILL_WATER_FULL["h"], STILL_WATER_FULL["dt"])


def test_fixed_steps_takes_n_steps_and_reports_a_divergence():
    from moorfsi.fluid.twophase import FluidDivergenceError
    from moorfsi.validation.fluid import fixed_steps

    class Solver:      # steps() as TwoPhaseSolver's: a generator; the 4th step diverges
        def steps(self, time_step, t_end=None):
            assert t_end is None
            for n in range(1, 10):
                if n == 4:
                    raise FluidDivergenceError("non-finite velocity at t = 0.008 s", time=0.006)
                yield (n, time_step(self))

    records = []
    assert fixed_steps(Solver(), 2e-3, 3, records.append) is None
    assert records == [(1, 2e-3), (2, 2e-3), (3, 2e-3)]
    records.clear()
    assert "non-finite" in fixed_steps(Solver(), 2e-3, 6, records.append)
    assert len(records) == 3


def test_the_heave_decay_validation_case_is_the_example_case():
    """`moorfsi validate heave-decay` runs the same coupled model as cases/fluid_heave_decay.toml."""
    validation = load_case(ValidationContext.case_path("fluid_heave_decay.toml")).model_dump()
    example = load_case(CASES / "fluid_heave_decay.toml").model_dump()
    assert_same(validation, example)


def test_the_mpi_consistency_box_is_the_example_case():
    """`moorfsi validate mpi-consistency` distributes the model of cases/fluid_box_heave_3d.toml."""
    validation = load_case(ValidationContext.case_path("fluid_box_heave_3d.toml")).model_dump()
    example = load_case(CASES / "fluid_box_heave_3d.toml").model_dump()
    assert_same(validation, example)


def test_the_mpi_consistency_moored_box_is_the_example_case():
    validation = load_case(ValidationContext.case_path("fluid_moored_box_3d.toml")).model_dump()
    example = load_case(CASES / "fluid_moored_box_3d.toml").model_dump()
    assert_same(validation, example)


def test_in_process_fluid_steps_show_progress_under_the_validate_command(monkeypatch):
    """``fixed_steps`` (the fluid validations' loop) draws a progress bar on the console the
    ``moorfsi validate`` command sets, and nothing without one."""
    import io

    from rich.console import Console

    from moorfsi.validation import registry
    from moorfsi.validation.fluid import fixed_steps

    class Solver:
        def steps(self, dt_of):
            t = 0.0
            while True:
                t += dt_of(self)
                yield t

    recorded = []
    assert fixed_steps(Solver(), 0.01, 5, recorded.append) is None
    assert recorded == pytest.approx([0.01, 0.02, 0.03, 0.04, 0.05])
    screen = io.StringIO()
    monkeypatch.setattr(registry, "PROGRESS_CONSOLE", Console(file=screen, force_terminal=True, width=100))
    recorded.clear()
    assert fixed_steps(Solver(), 0.01, 5, recorded.append) is None
    assert len(recorded) == 5
    assert "5 fluid steps of 0.01 s" in screen.getvalue() and "5/5" in screen.getvalue()
