"""The wave-tank case file: cases/fluid_wave_tank.toml loads, builds and runs a few steps;
bad [fluid] keys for wave tanks give errors naming the key."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import ngsolve  # noqa: F401  (a hard dependency: a broken install fails, it is not skipped)

from moorfsi.case import CaseError, load_case_text
from moorfsi.build.fluid import build_solver
from moorfsi.case.fluid import fluid_wave_problems
from moorfsi.cli import main

CASE = Path(__file__).resolve().parents[1] / "cases" / "fluid_wave_tank.toml"
TEXT = CASE.read_text()


def mutate(*replacements):
    text = TEXT
    for old, new in replacements:
        assert old in text, old
        text = text.replace(old, new, 1)
    return text


def test_wave_tank_case_builds_a_generating_solver():
    case = load_case_text(TEXT)
    assert fluid_wave_problems(case.fluid, case.waves, case.environment) == []
    solver = build_solver(case.fluid, case.waves, case.environment)
    assert solver.inlet_velocity is not None and len(solver.level_set_hooks) == 1
    zones = solver.relaxation_zones
    assert [z.target_velocity is not None for z in zones] == [True, False]
    assert zones[0].alpha_0 == pytest.approx(30 / 0.8)
    assert set(solver.mesh.GetMaterials()) == {"generation", "tank", "absorption"}
    assert zones[0].water_only and not zones[1].water_only     # generation_air = "free" (default)
    solver = build_solver(load_case_text(mutate(('generation_air = "free"', 'generation_air = "zero"'))).fluid,
                          case.waves, case.environment)
    assert not solver.relaxation_zones[0].water_only
    assert solver.viscous_form == "split"                     # the default
    assert case.fluid.rotational_viscosity == 1e-4 and solver.rotational_viscosity == 1e-4
    assert solver.rotational_smagorinsky == 0.0
    text = mutate(('generation_air = "free"', 'generation_air = "free"\nviscous_form = "full"'))
    assert build_solver(load_case_text(text).fluid, case.waves, case.environment).viscous_form == "full"


def test_cli_runs_the_wave_tank_case(tmp_path):
    text = mutate(("duration = 9.6 ", "duration = 0.006 "))
    path = tmp_path / "case.toml"
    path.write_text(text)
    out = tmp_path / "out"
    assert main(["run", str(path), "--out", str(out)]) == 0
    data = np.loadtxt(out / "gauges.csv", delimiter=",", skiprows=1, ndmin=2)
    assert data[-1, 0] == pytest.approx(0.006)
    assert np.all(np.abs(data[:, 4:7]) < 1e-3)     # still level at the gauges (ramp from rest)


@pytest.mark.parametrize("replacements, expected", [
    ((('mesh = "layered"', 'mesh = "netgen"'),), ["fluid.tank.dx", "layered"]),
    ((("dx = 0.0626 ", "# dx"),), ["fluid.tank.dx", "column width"]),
    ((("band_half_width = 0.050082", "band_half_width = 0.2"),), ["band_half_width", "air height"]),
    ((('kind = "absorption"', 'kind = "damping"'),), ["fluid.zones.1.kind"]),
    ((("x_start = 3.0050", "x_start = 0.5"),), ["overlap"]),
    ((('name = "absorption"', 'name = "generation"'),), ["unique"]),
    ((("relax_level_set = false", "relax_level_set = 1.5"),),
     ["relax_level_set"]),
    ((("[fluid.tank]", "[fluid.tank]\nwidth = 0.2"),), ["2D only"]),
    ((('generation_air = "free"', 'generation_air = "wind"'),), ["generation_air", "free"]),
    ((("rotational_viscosity = 1e-4", "rotational_viscosity = -1e-4"),), ["rotational_viscosity"]),
    ((("rotational_viscosity = 1e-4", "rotational_smagorinsky = 2.0"),), ["rotational_smagorinsky"]),
    ((('generation_air = "free"', 'generation_air = "free"\nviscous_form = "lagged"'),),
     ["viscous_form", "split", "full", "lagged"]),
])
def test_bad_wave_tank_keys(replacements, expected):
    with pytest.raises(CaseError) as info:
        load_case_text(mutate(*replacements))
    for word in expected:
        assert word in str(info.value)


def test_generation_needs_waves_and_the_tank_depth():
    text = mutate(("[waves]", "[other]"))
    head, tail = text.split("[other]")
    tail = tail.split("[fluid]")[1]
    # the root Case validator reports both at load time (nothing runs)
    with pytest.raises(CaseError, match=r"fluid.zones\['generation'\].*needs a \[waves\]"):
        load_case_text(head + "[fluid]" + tail)
    with pytest.raises(CaseError, match=r"environment.depth = 0.5 m differs"):
        load_case_text(mutate(("depth = 0.4             # m: must", "depth = 0.5   # m: must")))
    case = load_case_text(mutate())
    assert fluid_wave_problems(case.fluid, case.waves, case.environment) == []
    case = load_case_text(mutate(('kind = "generation"     # the', 'kind = "absorption"     # the')))
    no_waves = case.model_copy(update={"waves": None})
    problems = fluid_wave_problems(no_waves.fluid, None, no_waves.environment)
    assert problems and "alpha_0" in problems[0]
