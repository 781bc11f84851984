"""Short runs of the two-phase solver (coarse meshes)."""

import numpy as np
import pytest

ngsolve = pytest.importorskip("ngsolve")

from moorfsi.fluid.mesh import Tank, tank_mesh  # noqa: E402
from moorfsi.fluid.twophase import FluidProperties, RelaxationZone, TwoPhaseSolver  # noqa: E402


def test_tank_mesh_names():
    tank = Tank(length=0.3, height=0.1, depth=0.05, h_far=0.02, h_surface=0.005,
                zones=[("generation", 0.0, 0.1), ("absorption", 0.2, 0.3)])
    mesh = tank_mesh(tank)
    assert set(mesh.GetMaterials()) == {"generation", "tank", "absorption"}
    assert {"left", "right", "bottom", "top"} <= set(mesh.GetBoundaries())
    # the band is refined: smaller elements near z = 0
    sizes = ngsolve.Integrate(ngsolve.specialcf.mesh_size, mesh, element_wise=True).NumPy()
    centres = np.array([np.mean([mesh[v].point[1] for v in el.vertices]) for el in mesh.Elements()])
    areas = ngsolve.Integrate(1, mesh, element_wise=True).NumPy()
    assert np.sqrt(areas[np.abs(centres) < 0.01].mean()) < 0.5 * np.sqrt(areas[centres < -0.03].mean())
    del sizes
    with pytest.raises(ValueError, match="depth"):
        Tank(length=1, height=0.5, depth=0.6)


def test_still_water_stays_at_rest():
    h = 0.01
    mesh = tank_mesh(Tank(length=0.2, height=0.1, depth=0.05, h_far=h, h_surface=h))
    solver = TwoPhaseSolver(mesh, h, FluidProperties())
    solver.set_initial(ngsolve.y)
    for _ in range(20):
        info = solver.step(0.01)
    assert info.max_velocity < 1e-10
    assert abs(info.water_volume / solver.target_volume - 1) < 1e-12
    p = solver.pressure(mesh(0.1, -0.03))
    expected = 998.2 * 9.81 * 0.03 + 1.205 * 9.81 * 0.05     # water column + the air above
    assert abs(p - expected) < 1e-9 * expected


def test_sloshing_pressure_oscillates():
    """A quarter period of the first mode: the gauge pressure falls towards hydrostatic."""
    h = 0.005
    mesh = tank_mesh(Tank(length=0.1, height=0.1, depth=0.05, h_far=h, h_surface=h))
    solver = TwoPhaseSolver(mesh, h, FluidProperties(nu_water=0, nu_air=0))
    solver.set_initial(ngsolve.y - 0.005 * ngsolve.cos(np.pi / 0.1 * ngsolve.x))
    gauge = mesh(0.0, -0.025)
    hydrostatic = 998.2 * 9.81 * 0.025
    p0 = solver.pressure(gauge)
    assert p0 - hydrostatic > 15.0                  # linear theory: 25.9 Pa
    for _ in range(47):                             # 0.094 s ~ T/4
        solver.step(0.002)
    assert abs(solver.pressure(gauge) - hydrostatic) < 0.3 * (p0 - hydrostatic)
    assert abs(solver.water_volume() / solver.target_volume - 1) < 1e-10


def test_relaxation_zone_blending_and_errors():
    zone = RelaxationZone(0.0, 1.0, "left", alpha_0=10.0)
    mesh = tank_mesh(Tank(length=2.0, height=0.5, depth=0.25, h_far=0.1))
    b = zone.blending()
    assert abs(b(mesh(0.0, 0.0)) - 1.0) < 1e-12
    assert abs(b(mesh(1.0, 0.0))) < 1e-12
    assert abs(b(mesh(1.5, 0.0))) < 1e-12
    with pytest.raises(ValueError, match="boundary_side"):
        RelaxationZone(0.0, 1.0, "top", alpha_0=1.0).blending()
    with pytest.raises(ValueError, match="h_surface"):
        TwoPhaseSolver(mesh, 0.0)


def test_simulate_records_gauges_and_writes_vtk(tmp_path):
    from moorfsi.fluid.run import simulate, stable_time_step
    h = 0.01
    mesh = tank_mesh(Tank(length=0.2, height=0.1, depth=0.05, h_far=h, h_surface=h))
    solver = TwoPhaseSolver(mesh, h, FluidProperties())
    solver.set_initial(ngsolve.y)
    assert stable_time_step(solver, 1.0) == pytest.approx(0.11 / np.sqrt(9.81 * np.pi / h))
    gauge = mesh(0.1, -0.02)
    result = simulate(solver, 0.02, 5e-3, gauges={"p": lambda s: s.pressure(gauge)},
                      vtk_path=tmp_path / "tank", vtk_every=2)
    assert result.stopped_early is None
    assert solver.time == pytest.approx(0.02)
    assert len(result.gauges["p"]) == len(result.time) >= 4
    assert list(tmp_path.glob("tank*.pvd")) and list(tmp_path.glob("tank*.vtu"))
