"""MoorDyn v2 input files: parsing, statics, static.json, dynamics output."""

import json

import numpy as np
import pytest

from moorfsi.mooring.catenary import Segment, solve_line
from moorfsi.mooring.moordyn_input import is_moordyn_file, line_type_from, read_moordyn
from moorfsi.runs.moordyn import run_moordyn_file
from moorfsi.validation.oc4_moordyn import INTERNAL_DAMPING, oc4_input


def test_read_oc4_file(tmp_path):
    path = oc4_input(tmp_path / "oc4.dat", n_segments=20, dtm=1e-3, n_lines=3)
    model = read_moordyn(path)
    assert sorted(model.lines) == ["1", "2", "3"]
    assert model.depth == 200.0 and model.fluid_density == 1025.0
    line = model.lines["2"]
    assert line.length == 835.5 and line.n_segments == 20
    lt = line_type_from(model, line)
    assert lt.damping == pytest.approx(INTERNAL_DAMPING, rel=1e-5)
    # BA = -zeta: zeta * (L / N) * sqrt(EA m) with MoorDyn's segment length
    path.write_text(path.read_text().replace(f"{INTERNAL_DAMPING:.6g}", "-0.8"))
    model = read_moordyn(path)
    lt = line_type_from(model, model.lines["2"])
    assert lt.damping == pytest.approx(0.8 * 835.5 / 20 * np.sqrt(753.6e6 * 116.6))
    assert lt.cd_tangential == 0.213 and lt.ca_normal == 0.865


def test_static_json_matches_catenary(tmp_path):
    path = oc4_input(tmp_path / "oc4.dat", n_segments=20, dtm=1e-3, n_lines=3)
    result = run_moordyn_file(path, tmp_path / "out")
    data = json.loads((tmp_path / "out" / "static.json").read_text())
    assert set(data["lines"]) == {"1", "2", "3"}
    w = (116.6 - 1025 * np.pi / 4 * 0.13376**2) * 9.81
    ref = solve_line(837.6 - 40.868, 186.0, [Segment(835.5, w, 753.6e6)])
    for lid in "123":
        assert data["lines"][lid]["fairlead_tension_N"] == pytest.approx(ref.fairlead_tension_magnitude, rel=2e-3)
        assert data["lines"][lid]["anchor_tension_N"] == pytest.approx(ref.anchor_tension_magnitude, rel=5e-3)
    assert result["lines"]["1"]["fairlead_tension_N"] == data["lines"]["1"]["fairlead_tension_N"]


def test_dynamics_when_file_asks(tmp_path):
    path = oc4_input(tmp_path / "oc4.dat", n_segments=10, dtm=1e-3, n_lines=1)
    text = path.read_text().replace("200      WtrDpth", "200      WtrDpth\n2.0      TMax\n0.5      moorfsi_dt")
    path.write_text(text)
    result = run_moordyn_file(path, tmp_path / "out")
    series = np.loadtxt(tmp_path / "out" / "line_1_tension.csv", delimiter=",", skiprows=1)
    assert series[-1, 0] == pytest.approx(2.0)
    # held still at its static equilibrium: the tension stays put
    assert np.ptp(series[:, 1]) / series[0, 1] < 1e-3
    assert (tmp_path / "out" / "vtk" / "line_1.vtk.series").exists()
    assert (tmp_path / "out" / "line_1_tension.png").exists()
    assert "energy" in result["lines"]["1"]


def test_bad_files_name_the_problem(tmp_path):
    path = oc4_input(tmp_path / "oc4.dat", n_segments=10, dtm=1e-3)
    bad = tmp_path / "bad.dat"
    bad.write_text(path.read_text().replace("1  chain  1  2", "1  rope  1  2"))
    with pytest.raises(ValueError, match="LineType 'rope'"):
        read_moordyn(bad)
    free = tmp_path / "free.dat"
    free.write_text(path.read_text().replace("Coupled", "Free"))
    with pytest.raises(ValueError, match="free points are not"):
        run_moordyn_file(free, tmp_path / "o2")


def test_is_moordyn_file(tmp_path):
    path = oc4_input(tmp_path / "oc4.dat", n_segments=10, dtm=1e-3)
    assert is_moordyn_file(path)
    toml = tmp_path / "case.toml"
    toml.write_text("[mooring]\nlines = 3\n")
    assert not is_moordyn_file(toml)
    assert not is_moordyn_file(tmp_path / "missing.dat")


V1_FILE = """--------------------- MoorDyn Input File ------------------------------------
v1 layout
---------------------- LINE DICTIONARY ---------------------------------------------
LineType  Diam    MassDenInAir   EA        BA/-zeta    Can     Cat    Cdn     Cdt
(-)       (m)       (kg/m)       (N)       (Pa-s/-)    (-)     (-)    (-)     (-)
main     0.13376   116.6      7.536E8      -0.8        0.865  0.269  1.08    0.213
---------------------- NODE PROPERTIES ----------------------------------------------
Node      Type      X        Y         Z        M        V        FX       FY      FZ     CdA   CA
(-)       (-)      (m)      (m)       (m)      (kg)     (m^3)    (kN)     (kN)    (kN)   (m^2)  (-)
1         Fixed   -837.6     0.0     -200.0     0        0        0        0       0       0      0
2         Vessel  -40.868    0.0     -14.0      0        0        0        0       0       0      0
---------------------- LINE PROPERTIES -----------------------------------------------
Line     LineType  UnstrLen  NumSegs   NodeAnch  NodeFair  Flags/Outputs
(-)      (-)       (m)         (-)       (-)       (-)       (-)
1         main     835.5        20        1         2         -
---------------------- SOLVER OPTIONS-----------------------------------------
0.001    dtM
200      WtrDpth
3.0e6    kBot
3.0e5    cBot
--------------------- need this line ------------------
"""


def test_read_v1_layout(tmp_path):
    path = tmp_path / "v1.dat"
    path.write_text(V1_FILE)
    model = read_moordyn(path)
    lt = model.line_types["main"]
    assert (lt.Cd, lt.Ca, lt.CdAx, lt.CaAx, lt.EI) == (1.08, 0.865, 0.213, 0.269, 0.0)
    line = model.lines["1"]
    assert (line.attach_a, line.attach_b, line.length, line.n_segments) == ("1", "2", 835.5, 20)
    data = run_moordyn_file(path, tmp_path / "out")
    assert data["lines"]["1"]["fairlead_tension_N"] == pytest.approx(1.0366e6, rel=2e-3)
