"""MPI: the sloshing case on 1 and on 3 processes (``mpirun``) gives the same gauges; the
serial helpers of moorfsi.fluid.parallel return what the serial code computed before."""

import importlib.util
import json
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import ngsolve  # noqa: F401  (a hard dependency: a broken import fails here)

CASE = Path(__file__).resolve().parents[1] / "cases" / "fluid_sloshing.toml"


def _mpi_env():
    # Open MPI refuses root and more processes than cores unless told (CI runs as root
    # on 2 cores); other MPIs ignore these variables
    from moorfsi.validation.mpi_consistency import mpi_environment

    return mpi_environment()


def _run(processes: int, case: Path, out: Path, solver: str = "iterative") -> np.ndarray:
    command = [shutil.which("mpirun"), "-n", str(processes), sys.executable, "-m", "moorfsi.cli",
               "run", str(case), "--out", str(out)]
    env = dict(_mpi_env(), MOORFSI_MPI_SOLVER=solver)
    done = subprocess.run(command, env=env, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, f"{' '.join(command)}\n{done.stdout[-3000:]}\n{done.stderr[-3000:]}"
    return np.loadtxt(out / "gauges.csv", delimiter=",", skiprows=1, ndmin=2)


@pytest.mark.skipif(shutil.which("mpirun") is None,
                    reason="mpirun not found (Debian: apt-get install openmpi-bin libopenmpi-dev)")
@pytest.mark.skipif(importlib.util.find_spec("mpi4py") is None,
                    reason="mpi4py not installed (pip install mpi4py, or the 'mpi' extra)")
@pytest.mark.parametrize("solver", ["iterative", pytest.param("masterinverse", marks=pytest.mark.slow)])
def test_sloshing_gauges_same_on_1_and_3_processes(tmp_path, solver):
    # 30 steps of 1 ms on the 5 mm mesh (about 900 triangles), redistancing at steps 10,
    # 20, 30: exercises the distributed mesh, masterinverse, the parallel Jacobi-CG, the
    # gathered contour, the global CFL maximum and the reduced point/elevation gauges
    text = CASE.read_text()
    for old, new in (("duration = 1.87 ", "duration = 0.03 "), ("h_far = 2e-3", "h_far = 5e-3"),
                     ("dt_max = 1e-3", "dt_max = 1e-3\noutput_every = 15")):
        assert old in text, old
        text = text.replace(old, new, 1)
    case = tmp_path / "sloshing_short.toml"
    case.write_text(text)
    serial = _run(1, case, tmp_path / "one")
    parallel = _run(3, case, tmp_path / "three", solver)
    header = (tmp_path / "three" / "gauges.csv").read_text().splitlines()[0].split(",")
    assert header == (tmp_path / "one" / "gauges.csv").read_text().splitlines()[0].split(",")
    # written once (rank 0 only): same rows, same times and steps
    assert parallel.shape == serial.shape and serial.shape[0] == 30
    np.testing.assert_array_equal(parallel[:, :2], serial[:, :2])
    summary = json.loads((tmp_path / "three" / "fluid.json").read_text())
    assert summary["mpi_processes"] == 3 and "mpi_processes" not in json.loads(
        (tmp_path / "one" / "fluid.json").read_text())
    column = {name: k for k, name in enumerate(header)}
    # tolerances: the gauges are written with 10 significant digits; the distributed run
    # differs by roundoff and by the iterative solvers' tolerance (1e-12 relative):
    # measured difference 0 Pa and <= 1e-12 m (iterative), <= 1e-15 m (masterinverse),
    # i.e. the printing resolution
    pressure = column["pressure_0_Pa"]
    np.testing.assert_allclose(parallel[:, pressure], serial[:, pressure], rtol=0, atol=1e-6)
    elevations = [k for name, k in column.items() if name.startswith("elevation_")]
    np.testing.assert_allclose(parallel[:, elevations], serial[:, elevations], rtol=0, atol=1e-9)
    volume = column["water_volume_m3"]
    np.testing.assert_allclose(parallel[:, volume], serial[:, volume], rtol=1e-12)
    # VTK: per output time one piece per rank holding elements (ranks 1 and 2; rank 0
    # holds none), all in one .pvd collection
    def datasets(folder):
        lines = (tmp_path / folder / "fields.pvd").read_text().splitlines()
        return [line for line in lines if "<DataSet" in line]

    pieces = datasets("three")
    assert len(pieces) == 2 * len(datasets("one")) > 0
    assert sorted({line.split('part="')[1].split('"')[0] for line in pieces}) == ["1", "2"]
    assert all((tmp_path / "three" / line.split('file="')[1].split('"')[0]).is_file() for line in pieces)
    # the signal is not trivial: the left-wall pressure moves by Pascals over 30 steps
    assert np.ptp(serial[:, pressure]) > 1.0


def test_mpirun_without_mpi4py_is_a_clear_error(monkeypatch):
    from moorfsi.fluid import parallel

    monkeypatch.setenv("OMPI_COMM_WORLD_SIZE", "3")
    monkeypatch.setitem(sys.modules, "mpi4py", None)     # import mpi4py -> ImportError
    monkeypatch.delitem(sys.modules, "mpi4py.MPI", raising=False)
    monkeypatch.setattr(parallel, "_WORLD", [])
    with pytest.raises(RuntimeError, match="3 processes.*mpi4py is not installed"):
        parallel.world()


def test_serial_helpers_return_the_serial_computation(monkeypatch):
    import ngsolve
    from netgen.occ import unit_square

    from moorfsi.fluid import parallel

    for name in parallel.LAUNCHER_SIZE_VARIABLES:
        monkeypatch.delenv(name, raising=False)
    monkeypatch.setattr(parallel, "_WORLD", [])
    assert parallel.world() is None and parallel.is_root()
    mesh = parallel.distributed_mesh(lambda: unit_square.GenerateMesh(maxh=0.25))
    assert not parallel.is_distributed(mesh)
    space = ngsolve.H1(mesh, order=1, dirichlet="left")
    field = ngsolve.GridFunction(space)
    field.Set(ngsolve.x - 2 * ngsolve.y)
    values = field.vec.FV().NumPy()
    assert parallel.max_abs(field.vec, mesh) == np.abs(values).max()
    rows = np.arange(6.0).reshape(3, 2)
    assert parallel.allgather_rows(rows, mesh) is rows
    mapped, found = parallel.locate(mesh, [(0.3, 0.2), (0.9, 0.7)])
    assert found.all() and parallel.found_anywhere(found, mesh).all()
    np.testing.assert_array_equal(parallel.evaluate_at(field, mapped, found, mesh),
                                  [field(mp) for mp in mapped])
    u, v = space.TnT()
    form = ngsolve.BilinearForm(space)
    form += u * v * ngsolve.dx
    form.Assemble()
    rhs = form.mat.CreateColVector()
    rhs.FV().NumPy()[:] = 1.0
    expected = rhs.CreateVector()
    expected.data = form.mat.CreateSmoother(space.FreeDofs()) * rhs
    got = rhs.CreateVector()
    got.data = parallel.jacobi(form, space) * rhs
    np.testing.assert_array_equal(got.FV().NumPy(), expected.FV().NumPy())
    expected.data = form.mat.Inverse(space.FreeDofs(), inverse="umfpack") * rhs
    got.data = parallel.inverse(form, space, "umfpack") * rhs
    np.testing.assert_array_equal(got.FV().NumPy(), expected.FV().NumPy())


_TANK_3D = """
import json, sys
import numpy as np, ngsolve
from moorfsi.fluid import parallel
from moorfsi.fluid.mesh import Tank, tank_mesh
from moorfsi.fluid.probes import ElevationGauge, PointProbe
from moorfsi.fluid.run import simulate
from moorfsi.fluid.twophase import FluidProperties, TwoPhaseSolver
mesh = tank_mesh(Tank(length=0.1, height=0.1, depth=0.05, width=0.05, h_far=0.01, h_surface=0.01))
solver = TwoPhaseSolver(mesh, 0.01, FluidProperties(nu_water=0.0, nu_air=0.0), redistance_every=2)
solver.set_initial(ngsolve.z - 0.005 * ngsolve.cos(np.pi / 0.1 * ngsolve.x))
probe = PointProbe(mesh, [(0.0, 0.025, -0.025), (0.05, 0.01, 0.01)])
elevation = ElevationGauge(mesh, [(0.0, 0.025), (0.1, 0.025)], -0.05 + 1e-9, 0.05 - 1e-9)
gauges = {"pressure": lambda s: probe(s.pressure)[0], "velocity_x": lambda s: probe(s.velocity)[1][0],
          "elevation_0": lambda s: elevation(s.phi)[0], "elevation_1": lambda s: elevation(s.phi)[1]}
result = simulate(solver, 0.008, 1e-3, gauges=gauges)
if parallel.is_root():
    json.dump(dict(result.gauges, volume=result.water_volume), open(sys.argv[1], "w"))
"""


@pytest.mark.slow
@pytest.mark.skipif(shutil.which("mpirun") is None or importlib.util.find_spec("mpi4py") is None,
                    reason="needs mpirun and mpi4py")
def test_3d_tank_same_on_1_and_3_processes(tmp_path):
    # 3D path of the redistancer (gathered edge crossings), 2610 tetrahedra, 8 steps,
    # redistancing every 2; measured differences 1.6e-9 Pa, 5e-13 m/s, 5e-13 m
    series = {}
    for processes in (1, 3):
        out = tmp_path / f"gauges_{processes}.json"
        command = [shutil.which("mpirun"), "-n", str(processes), sys.executable, "-c", _TANK_3D, str(out)]
        done = subprocess.run(command, env=_mpi_env(), capture_output=True, text=True, timeout=600)
        assert done.returncode == 0, done.stderr[-3000:]
        series[processes] = json.loads(out.read_text())
    one, three = series[1], series[3]
    assert len(one["pressure"]) == len(three["pressure"]) == 8
    np.testing.assert_allclose(three["pressure"], one["pressure"], rtol=0, atol=1e-6)
    np.testing.assert_allclose(three["velocity_x"], one["velocity_x"], rtol=0, atol=1e-9)
    np.testing.assert_allclose(three["elevation_0"], one["elevation_0"], rtol=0, atol=1e-9)
    np.testing.assert_allclose(three["elevation_1"], one["elevation_1"], rtol=0, atol=1e-9)
    np.testing.assert_allclose(three["volume"], one["volume"], rtol=1e-12)


_FAIL_ON_RANK_1 = """
import sys
from mpi4py import MPI
from moorfsi.fluid import parallel
with parallel.abort_on_error():
    if MPI.COMM_WORLD.rank == 1:
        raise ValueError("only rank 1 fails")
    MPI.COMM_WORLD.barrier()     # the others wait here: without the abort, for ever
"""


@pytest.mark.skipif(shutil.which("mpirun") is None or importlib.util.find_spec("mpi4py") is None,
                    reason="needs mpirun and mpi4py")
def test_an_error_on_one_rank_stops_all_ranks():
    command = [shutil.which("mpirun"), "-n", "3", sys.executable, "-c", _FAIL_ON_RANK_1]
    done = subprocess.run(command, env=_mpi_env(), capture_output=True, text=True, timeout=120)
    assert done.returncode != 0
    assert "error on MPI rank 1 of 3" in done.stderr and "only rank 1 fails" in done.stderr


WAVE_TANK = Path(__file__).resolve().parents[1] / "cases" / "fluid_wave_tank.toml"


@pytest.mark.skipif(shutil.which("mpirun") is None or importlib.util.find_spec("mpi4py") is None,
                    reason="needs mpirun and mpi4py")
def test_wave_tank_gauges_same_on_1_and_3_processes(tmp_path):
    # the layered mesh distributed, the generation zone's P1 targets and inlet, the
    # absorption zone's level-set relaxation: 0.04 s with a 0.1 s ramp (23 steps of 1.7 ms,
    # the gravity-wave limit of the H/6 rows), gauges in the generation zone (4,160 triangles)
    text = WAVE_TANK.read_text()
    for old, new in (("ramp_time = 1.6 ", "ramp_time = 0.1 "), ("duration = 9.6 ", "duration = 0.04 "),
                     ("elevation_gauges = [1.75, 2.0, 2.5]",
                      "elevation_gauges = [0.05, 0.3]\npressure_gauges = [[0.0, -0.1], [0.3, -0.05]]")):
        assert old in text, old
        text = text.replace(old, new, 1)
    case = tmp_path / "wave_tank_short.toml"
    case.write_text(text)
    serial = _run(1, case, tmp_path / "one")
    parallel = _run(3, case, tmp_path / "three")
    header = (tmp_path / "one" / "gauges.csv").read_text().splitlines()[0].split(",")
    assert parallel.shape == serial.shape and serial.shape[0] >= 20
    column = {name: k for k, name in enumerate(header)}
    pressures = [k for name, k in column.items() if name.startswith("pressure_")]
    elevations = [k for name, k in column.items() if name.startswith("elevation_")]
    # the wave has started: measured 171 Pa of range at the inlet gauge, 4.3e-4 m of
    # elevation; measured 1-vs-3 differences 0 Pa and 1e-14 m
    assert np.ptp(serial[:, pressures[0]]) > 1.0 and np.abs(serial[:, elevations]).max() > 1e-6
    # tolerances as for the sloshing case: the iterative solvers' 1e-12 and the CSV digits
    np.testing.assert_allclose(parallel[:, pressures], serial[:, pressures], rtol=0, atol=1e-6)
    np.testing.assert_allclose(parallel[:, elevations], serial[:, elevations], rtol=0, atol=1e-9)


@pytest.mark.skipif(shutil.which("mpirun") is None or importlib.util.find_spec("mpi4py") is None,
                    reason="needs mpirun and mpi4py")
def test_coupled_heave_decay_same_on_1_and_3_processes(tmp_path):
    # issue 16 item 5 on the coupled 2D step: the V.4.1 case, coarse, 20 steps (ALE by
    # total elastostatics, wall loads, the added-mass PDE at steps 0 and 10, gauges on the
    # moved mesh), the mesh in two pieces.  Before the wall integrals were summed over the
    # ranks this run stopped at the added-mass solver ("wall encloses no volume" on rank 0).
    from moorfsi.validation.mpi_consistency import CASES, relative_differences, run_on

    build_text, columns = CASES["coupled-2d"]
    case = tmp_path / "case.toml"
    case.write_text(build_text())
    run_on(1, case, tmp_path / "one", timeout=600)
    run_on(3, case, tmp_path / "three", timeout=600)
    differences = relative_differences(tmp_path / "one", tmp_path / "three", columns)
    motions = np.loadtxt(tmp_path / "one" / "motions.csv", delimiter=",", skiprows=1)
    assert motions.shape[0] == 20
    # the body moved (released 2.54 cm down): a comparison of something that changes
    heave = np.loadtxt(tmp_path / "one" / "motions.csv", delimiter=",", skiprows=1, usecols=2)
    assert np.ptp(heave) > 1e-4
    # measured 2026-12-18: 0 for the motions, loads and added mass (10 written digits);
    # elevations of 2e-6 m differ by 2e-15 m, 7e-14 of the 3 cm surface elements
    assert max(differences.values()) <= 1e-8, differences


_KINEMATICS = """
import json, sys
import numpy as np, ngsolve
from moorfsi.coupling.mooring_kinematics import CfdKinematics
from moorfsi.fluid import parallel
from moorfsi.fluid.mesh import Tank, tank_mesh
from moorfsi.fluid.twophase import TwoPhaseSolver
mesh = tank_mesh(Tank(length=1.0, height=0.4, depth=0.3, h_far=0.03, h_surface=0.03))
solver = TwoPhaseSolver(mesh, 0.03)
solver.set_initial(ngsolve.y)
solver.velocity.Set(ngsolve.CF((0.2 * ngsolve.x * ngsolve.y, -0.1 * ngsolve.y * ngsolve.y + 0.3 * ngsolve.x * ngsolve.x)))
rng = np.random.default_rng(3)
nodes = np.column_stack([rng.uniform(0.02, 0.98, 60), np.zeros(60), rng.uniform(-0.28, -0.02, 60)])
velocity, acceleration = CfdKinematics(solver)(nodes, 0.0)
if parallel.is_root():
    json.dump({"nodes": nodes.tolist(), "velocity": velocity.tolist(), "acceleration": acceleration.tolist()},
              open(sys.argv[1], "w"))
"""


@pytest.mark.skipif(shutil.which("mpirun") is None or importlib.util.find_spec("mpi4py") is None,
                    reason="needs mpirun and mpi4py")
def test_cfd_kinematics_recovered_gradient_on_a_distributed_mesh(tmp_path):
    """The mooring nodes' CFD kinematics with the recovered gradient (a Set into continuous
    P2, whose shared degrees of freedom meet at the pieces' borders): a quadratic velocity
    field u = (0.2 x z, -0.1 z^2 + 0.3 x^2) gives u and (grad u) u exactly (analytic) at 60
    nodes, on 1 process and on 3 (the mesh in two pieces)."""
    script = tmp_path / "kinematics.py"
    script.write_text(_KINEMATICS)
    for processes in (1, 3):
        out = tmp_path / f"kinematics_{processes}.json"
        command = [shutil.which("mpirun"), "-n", str(processes), sys.executable, str(script), str(out)]
        done = subprocess.run(command, env=_mpi_env(), capture_output=True, text=True, timeout=300)
        assert done.returncode == 0, done.stderr[-3000:]
        result = json.loads(out.read_text())
        nodes = np.array(result["nodes"])
        X, Z = nodes[:, 0], nodes[:, 2]
        u = np.column_stack([0.2 * X * Z, -0.1 * Z ** 2 + 0.3 * X ** 2])
        gradient = np.stack([np.column_stack([0.2 * Z, 0.2 * X]), np.column_stack([0.6 * X, -0.2 * Z])], axis=1)
        np.testing.assert_allclose(np.array(result["velocity"])[:, [0, 2]], u, atol=1e-12)
        np.testing.assert_allclose(np.array(result["acceleration"])[:, [0, 2]],
                                   np.einsum("nij,nj->ni", gradient, u), atol=1e-11)
