"""Sizes estimated before meshing (issue 13 item 5): a mesh or cable discretisation far
too fine is refused by ``check`` and ``run`` at once, the estimate and the key in the
message; a large one is warned about; Ctrl-C ends the process while Netgen meshes."""

import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from moorfsi.build.estimate import case_estimates, size_problems
from moorfsi.case import load_case, load_case_text
from moorfsi.cli import main

ROOT = Path(__file__).resolve().parents[1]
SLOSHING = (ROOT / "cases" / "fluid_sloshing.toml").read_text()
DYNAMICS = (ROOT / "cases" / "mooring_dynamics_oc4.toml").read_text()


def test_the_estimate_matches_netgen_on_the_sloshing_case():
    """5,756 triangles measured (h = 2 mm); the estimate is within 5 %."""
    (estimate,) = case_estimates(load_case(ROOT / "cases" / "fluid_sloshing.toml"))
    assert estimate.elements == pytest.approx(5756, rel=0.05)


def _meshed_elements(name: str) -> int:
    """Netgen's element count of the tank of ``cases/NAME`` with its bodies cut out (the
    mesh ``moorfsi run`` builds)."""
    from moorfsi.build.fluid import body_shape, case_tank
    from moorfsi.fluid.body_mesh import BodyWall, tank_mesh_with_bodies

    fluid = load_case(ROOT / "cases" / name).fluid
    tank = case_tank(fluid)
    walls = [BodyWall(body_shape(b, ROOT / "cases"), name=b.name, h_wall=b.h_wall) for b in fluid.bodies]
    return tank_mesh_with_bodies(tank, walls, grading=fluid.coupling.grading).ne


@pytest.mark.parametrize("name, meshed", [
    ("fluid_heave_decay.toml", None),      # 2D, graded band, a circle cut out (26,237)
    ("fluid_box_heave_3d.toml", None),     # 3D, graded band, a box cut out (23,794)
    # the OC4 tank (3D, band and transition slabs, the column hull): meshed 2026-12-24, 123 s
    ("fluid_oc4_3d.toml", 496_962),
])
def test_the_estimate_is_within_ten_percent_of_the_graded_tanks_with_bodies(name, meshed):
    """The graded layers between the slabs and the 3D bodies' surfaces are counted
    (moorfsi.build.estimate); without them these came out 24-47 % low.  Measured ratios
    1.001 (the heave-decay tank of 2026-12-25; the 6 m one 0.991), 1.094, 0.943."""
    (estimate,) = case_estimates(load_case(ROOT / "cases" / name), ROOT / "cases")
    meshed = _meshed_elements(name) if meshed is None else meshed
    assert estimate.elements == pytest.approx(meshed, rel=0.10)


def test_the_estimate_matches_the_layered_wave_tank():
    """4,160 triangles (cases/fluid_wave_tank.toml header)."""
    (estimate,) = case_estimates(load_case(ROOT / "cases" / "fluid_wave_tank.toml"))
    assert estimate.elements == pytest.approx(4160, rel=0.15)


def test_a_fluid_mesh_a_million_times_too_fine_is_refused_in_seconds(tmp_path):
    case = tmp_path / "fine.toml"
    case.write_text(SLOSHING.replace("h_far = 2e-3", "h_far = 2e-9"))
    out = tmp_path / "out"
    start = time.perf_counter()
    done = subprocess.run([sys.executable, "-m", "moorfsi.cli", "run", str(case), "--out", str(out)],
                          cwd=ROOT, capture_output=True, text=True, timeout=120)
    elapsed = time.perf_counter() - start
    assert done.returncode == 2, done.stderr
    assert "fluid.tank.h_far" in done.stderr and "elements" in done.stderr
    assert " TB of memory" in done.stderr or " PB" in done.stderr
    assert "Traceback" not in done.stderr
    assert not out.exists()
    assert elapsed < 10.0 * 3, elapsed      # < 10 s on an idle machine (loaded CI: x3)


@pytest.mark.parametrize("text, old, new, key", [
    (SLOSHING, "h_far = 2e-3", "h_far = 1e-6", "fluid.tank.h_far"),
    (DYNAMICS, "element_length = ", "element_length = 1e-6 #", "dynamics.element_length"),
])
def test_check_and_run_refuse_a_discretisation_too_fine(tmp_path, capsys, text, old, new, key):
    assert old in text
    case = tmp_path / "fine.toml"
    case.write_text(text.replace(old, new, 1))
    assert main(["check", str(case)]) == 2
    out = tmp_path / "out"
    assert main(["run", str(case), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert key in err and "elements" in err and "memory" in err
    assert not out.exists()


def test_a_large_case_that_fits_is_warned_about():
    case = load_case_text(SLOSHING.replace("h_far = 2e-3", "h_far = 5e-5"))
    errors, warnings = size_problems(case, memory=1e12)
    assert not errors and len(warnings) == 1 and "fluid.tank.h_far" in warnings[0]
    errors, _ = size_problems(case, memory=1e9)
    assert errors and "1 GB" in errors[0]


#: example cases that are large runs by design: warned about, not refused, on 8 GB
LARGE_CASES = {"fluid_oc4_3d.toml"}   # OC4 in the thesis's tank: 497k tetrahedra, 3.7 GB resident


def test_the_example_cases_pass_quietly():
    for path in sorted((ROOT / "cases").glob("*.toml")):
        errors, warnings = size_problems(load_case(path), memory=8e9, base_dir=path.parent)
        if path.name in LARGE_CASES:
            assert not errors and len(warnings) == 1 and "a large run" in warnings[0], (path, errors, warnings)
        else:
            assert not errors and not warnings, (path, errors, warnings)


def test_ctrl_c_ends_the_process_while_meshing(tmp_path, monkeypatch):
    import moorfsi.runs as runs

    seen = {}

    def meshing(*args, **kwargs):
        seen["handler"] = signal.getsignal(signal.SIGINT)
        raise ValueError("stop here")

    monkeypatch.setattr(runs, "simulation_of", meshing)
    case_path = tmp_path / "case.toml"
    case_path.write_text(SLOSHING)
    before = signal.getsignal(signal.SIGINT)
    with pytest.raises(ValueError, match="stop here"):
        runs.run_case(load_case(case_path), case_path, tmp_path / "out")
    assert seen["handler"] is signal.SIG_DFL
    assert signal.getsignal(signal.SIGINT) is before


def test_a_fluid_case_refused_while_building_leaves_nothing(tmp_path, capsys):
    """A pressure gauge outside the tank is found once the mesh exists: still no --out."""
    case = tmp_path / "gauge.toml"
    case.write_text(SLOSHING.replace("pressure_gauges = [[0.0, -0.025]]",
                                     "pressure_gauges = [[5.0, -0.025]]")
                    .replace("h_far = 2e-3", "h_far = 1e-2"))
    out = tmp_path / "out"
    assert main(["run", str(case), "--out", str(out)]) == 1
    err = capsys.readouterr().err
    assert "fluid.pressure_gauges.0" in err and "Traceback" not in err
    assert not out.exists()


def test_check_names_a_missing_body_file_before_meshing(tmp_path, capsys):
    """The estimate reads each 3D body's surface, so ``check`` reports a missing STL (the key,
    the value, where a relative path is taken from) with exit 2, not a traceback."""
    text = (ROOT / "cases" / "fluid_stl_buoy_3d.toml").read_text()
    assert 'file = "bodies/buoy.stl"' in text
    case = tmp_path / "buoy.toml"
    case.write_text(text.replace('file = "bodies/buoy.stl"', 'file = "bodies/missing.stl"'))
    assert main(["check", str(case)]) == 2
    err = capsys.readouterr().err
    assert "fluid.bodies['buoy'].file = 'bodies/missing.stl': no such file" in err
    assert "Traceback" not in err
