"""Short runs of the two-phase solver (coarse meshes)."""

import numpy as np
import pytest

import ngsolve

from moorfsi.fluid.mesh import Tank, tank_mesh  # noqa: E402
from moorfsi.fluid.twophase import FluidProperties, FluidRelaxationZone, TwoPhaseSolver  # noqa: E402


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


def test_a_lost_free_surface_is_a_divergence_with_the_state_restored():
    """The mass correction finds no element within the smoothing band (here: phi moved
    far into the air by a level-set hook): the step restores its last good state and
    raises FluidDivergenceError, which a run reports as a stopped run with its rows kept
    (a 40-period wave tank ended this way with a bare RuntimeError, 2026-12-17)."""
    from moorfsi.fluid.twophase import FluidDivergenceError
    h = 0.01
    mesh = tank_mesh(Tank(length=0.2, height=0.1, depth=0.05, h_far=h, h_surface=h))
    solver = TwoPhaseSolver(mesh, h, FluidProperties())
    solver.set_initial(ngsolve.y)
    solver.step(0.01)
    before = solver.snapshot()
    solver.level_set_hooks.append(lambda s, t, dt: s.phi.vec.FV().NumPy().__iadd__(1.0))
    with pytest.raises(FluidDivergenceError, match="no free surface") as raised:
        solver.step(0.01)
    assert raised.value.time == pytest.approx(0.01)
    after = solver.snapshot()
    assert after["time"] == before["time"]
    np.testing.assert_array_equal(after["phi"], before["phi"])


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
    zone = FluidRelaxationZone(0.0, 1.0, "left", alpha_0=10.0)
    mesh = tank_mesh(Tank(length=2.0, height=0.5, depth=0.25, h_far=0.1))
    b = zone.blending()
    assert abs(b(mesh(0.0, 0.0)) - 1.0) < 1e-12
    assert abs(b(mesh(1.0, 0.0))) < 1e-12
    assert abs(b(mesh(1.5, 0.0))) < 1e-12
    with pytest.raises(ValueError, match="boundary_side"):
        FluidRelaxationZone(0.0, 1.0, "top", alpha_0=1.0).blending()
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


def stepped_sloshing_solver(steps: int, h: float = 0.005, viscous_form: str = "split",
                            convection: str = "explicit"):
    """Inviscid first-mode sloshing (0.1 m tank, 5 mm amplitude) after `steps` steps of 2 ms."""
    mesh = tank_mesh(Tank(length=0.1, height=0.1, depth=0.05, h_far=h, h_surface=h))
    solver = TwoPhaseSolver(mesh, h, FluidProperties(nu_water=0, nu_air=0), viscous_form=viscous_form,
                            convection=convection)
    solver.set_initial(ngsolve.y - 0.005 * ngsolve.cos(np.pi / 0.1 * ngsolve.x))
    for _ in range(steps):
        solver.step(0.002)
    return solver


@pytest.mark.parametrize("viscous_form, convection",
                         [("split", "explicit"), ("full", "explicit"), ("split", "skew"), ("full", "skew")])
def test_predictor_iterative_solve_matches_direct_solve(viscous_form, convection):
    """CG (GMRES for the non-symmetric skew predictor) + Jacobi from the extrapolated guess
    reaches the direct solution of the predictor (split: of each component's system with
    the shared scalar matrix)."""
    solver = stepped_sloshing_solver(3, viscous_form=viscous_form, convection=convection)
    direct_inverse = "sparsecholesky" if convection == "explicit" else "umfpack"
    captured = {}
    solve = solver._solve_predictor

    def capture():
        solve()
        if viscous_form == "full":
            inverse = solver._m.mat.Inverse(solver.V.FreeDofs(), inverse=direct_inverse)
            captured["direct"] = (inverse * solver._f.vec).Evaluate().FV().NumPy().copy()
        else:
            captured["direct"] = np.concatenate([
                (solver._m.mat.Inverse(free, inverse=direct_inverse) * rhs).Evaluate().FV().NumPy()
                for free, rhs in zip(solver._component_free, solver._component_rhs)])
        captured["iterative"] = solver.velocity.vec.FV().NumPy().copy()
    solver._solve_predictor = capture
    solver.step(0.002)
    direct, iterative = captured["direct"], captured["iterative"]
    assert np.abs(direct).max() > 1e-3
    # CG stops at a preconditioned residual of VELOCITY_TOLERANCE (1e-6) times that of the
    # rhs: measured max error 7.2e-5 of max |u*| (full; in the air, where the artificial
    # viscosity makes the block Laplacian-like); 1e-8 gave < 1e-6
    assert np.abs(iterative - direct).max() < 300 * solver.VELOCITY_TOLERANCE * np.abs(direct).max()
    assert 0 < solver.velocity_iterations < 2000


def test_bad_viscous_form_is_a_clear_error():
    mesh = tank_mesh(Tank(length=0.1, height=0.1, depth=0.05, h_far=0.02, h_surface=0.02))
    with pytest.raises(ValueError, match="viscous_form must be one of .*'split'.*got 'lagged'"):
        TwoPhaseSolver(mesh, 0.02, viscous_form="lagged")
    with pytest.raises(ValueError, match="convection must be one of .*'skew'.*got 'upwind'"):
        TwoPhaseSolver(mesh, 0.02, convection="upwind")


def _vortex_kinetic_energies(convection: str, steps: int = 60):
    """Kinetic energy 1/2 int rho |u~|^2 (J/m) after each step of an inviscid air-water
    vortex without gravity: stream function A sin^2(pi x/L) sin^2(pi (z + D)/H), zero on
    every wall, which winds the interface z = 0 up (0.2 m x 0.1 m tank, h = 1 cm, CFL 0.5)."""
    import math
    from ngsolve import CF, sin, x, y
    L, H, D, h, A = 0.2, 0.1, 0.05, 0.01, 0.02
    mesh = tank_mesh(Tank(length=L, height=H, depth=D, h_far=h, h_surface=h))
    solver = TwoPhaseSolver(mesh, h, FluidProperties(nu_water=0.0, nu_air=0.0, gravity=0.0),
                            air_artificial_viscosity=0.0, convection=convection)
    sx, sz = sin(math.pi * x / L), sin(math.pi * (y + D) / H)
    solver.set_initial(y, CF((A * math.pi / H * sx * sx * sin(2 * math.pi * (y + D) / H),
                              -A * math.pi / L * sin(2 * math.pi * x / L) * sz * sz)))
    dt = 0.5 * h / (A * math.pi / H)
    energies = []
    for _ in range(steps):
        solver.step(dt)
        energies.append(0.5 * ngsolve.Integrate(solver.rho * solver.corrected_velocity ** 2, mesh, order=6))
    return np.array(energies)


def test_skew_convection_never_adds_kinetic_energy():
    """convection="skew" (Guermond-Quartapelle): with no gravity and no viscosity, the
    kinetic energy may only fall, step by step, however the interface moves (the scheme's
    energy inequality; measured: falls every step, to 0.14 of the first after 60 steps,
    the backward-Euler dissipation of a flow that turns over in ~20 steps).  The explicit
    convection with rho^{n+1} in the time derivative adds energy where the interface moves
    into the air's fast velocity field (measured x1e10 in 60 steps): the same test fails
    for it, and that is the instability of the coupled runs (docs/fluid.md)."""
    skew = _vortex_kinetic_energies("skew")
    assert np.all(np.diff(skew) <= 1e-12 * skew[0])
    assert skew[-1] > 0.05 * skew[0]
    explicit = _vortex_kinetic_energies("explicit")
    assert explicit.max() > 10 * explicit[0]


@pytest.mark.slow
def test_realcompiled_forms_give_the_same_step():
    """compile_forms=True (C++ compiled integrands, ~1 min of compiler time) = interpreted."""
    h = 0.01
    mesh = tank_mesh(Tank(length=0.1, height=0.1, depth=0.05, h_far=h, h_surface=h))
    states = []
    for compile_forms in (False, True):
        solver = TwoPhaseSolver(mesh, h, FluidProperties(nu_water=0, nu_air=0), compile_forms=compile_forms)
        solver.set_initial(ngsolve.y - 0.005 * ngsolve.cos(np.pi / 0.1 * ngsolve.x))
        for dt in (2e-3, 1e-3, 1e-3):
            solver.step(dt)
        states.append([gf.vec.FV().NumPy().copy() for gf in (solver.velocity, solver.pressure_d, solver.phi)])
    for interpreted, compiled in zip(*states):
        assert np.abs(compiled - interpreted).max() <= 1e-9 * np.abs(interpreted).max()


@pytest.mark.parametrize("dim", [2, 3])
def test_interleaved_set_equals_vector_space_set(dim):
    """The advecting velocity is Set in H1(order 2, dim) and reordered into VectorH1."""
    h = 0.05
    tank = Tank(length=0.2, height=0.1, depth=0.05, h_far=h, h_surface=h, **({"width": 0.1} if dim == 3 else {}))
    mesh = tank_mesh(tank)
    solver = TwoPhaseSolver(mesh, h, FluidProperties())
    solver._build_forms()
    field = ngsolve.CF(tuple(ngsolve.sin(3 * ngsolve.x + k) * ngsolve.y for k in range(dim)))
    reference = ngsolve.GridFunction(solver.V)
    reference.Set(field)
    solver._advecting_interleaved.Set(field)
    reordered = solver._advecting_interleaved.vec.FV().NumPy().reshape(-1, dim).T.ravel()
    assert np.abs(reordered - reference.vec.FV().NumPy()).max() < 1e-13


def test_refactorised_pressure_inverse_matches_a_fresh_one():
    """The pressure Cholesky is factorised once and Update()d: same increment as a new one."""
    solver = stepped_sloshing_solver(4)
    fresh = solver._a.mat.Inverse(solver.Q.FreeDofs(), inverse="sparsecholesky")
    expected = (fresh * solver._g.vec).Evaluate().FV().NumPy()
    increment = solver.increment.vec.FV().NumPy()
    assert np.abs(expected).max() > 1e-3
    assert np.abs(increment - expected).max() < 1e-12 * np.abs(expected).max()


def _rotational_runs(velocity, steps=20, dt=0.01, **keywords):
    """Water enstrophy and solver after ``steps`` steps from ``velocity`` in a 0.2 x 0.1 m
    tank (h = 1 cm, still surface)."""
    from ngsolve import IfPos, y
    h = 0.01
    mesh = tank_mesh(Tank(length=0.2, height=0.15, depth=0.1, h_far=h, h_surface=h))
    solver = TwoPhaseSolver(mesh, h, FluidProperties(), **keywords)
    solver.set_initial(y, velocity)
    for _ in range(steps):
        solver.step(dt)
    gradient = ngsolve.grad(solver.velocity)
    curl = gradient[2] - gradient[1]
    return ngsolve.Integrate(IfPos(-y, 1.0, 0.0) * curl * curl, mesh, order=4), solver


def test_rotational_viscosity_damps_vorticity_and_leaves_potential_flow():
    """rho nu_r (curl u, curl v) (docs/wave_tank.md, "Why the 40-period tank broke down"):
    a vortex cell in the water (stream function sin(pi x/L) sin(2 pi (z + D)/D), air at
    rest) loses at least the Stokes-eigenmode factor exp(-2 nu_r k^2 t) of its enstrophy
    to a fixed nu_r (measured 0.27 against 0.43: the surface shear layer decays faster);
    the Smagorinsky-like part (C h)^2 |curl u| damps a stronger cell relatively more and
    leaves a potential (sloshing) start alone (measured 6e-5 relative change in 20 steps;
    a fixed nu_r = 1e-4 changes it by 3.7 %)."""
    import math
    from ngsolve import CF, IfPos, cos, cosh, sin, sinh, x, y
    L, D, t = 0.2, 0.1, 0.2
    kx, kz = math.pi / L, 2 * math.pi / D
    water = IfPos(-y, 1.0, 0.0)

    def cell(a):
        return water * CF((a * sin(kx * x) * cos(kz * (y + D)), -a * kx / kz * cos(kx * x) * sin(kz * (y + D))))

    nu = 5e-4
    free, _ = _rotational_runs(cell(1e-3))
    damped, _ = _rotational_runs(cell(1e-3), rotational_viscosity=nu)
    assert 0.1 < damped / free < math.exp(-2 * nu * (kx**2 + kz**2) * t)
    weak = _rotational_runs(cell(1e-3), rotational_smagorinsky=0.2)[0] / free
    strong = _rotational_runs(cell(1e-2), rotational_smagorinsky=0.2)[0] / _rotational_runs(cell(1e-2))[0]
    assert strong < 0.98 and strong < weak < 1.0       # measured 0.947 and 0.994
    potential = CF((-sin(kx * x) * cosh(kx * (y + D)), cos(kx * x) * sinh(kx * (y + D)))) * (1e-3 / math.cosh(kx * D))
    _, plain = _rotational_runs(potential)
    _, smagorinsky = _rotational_runs(potential, rotational_smagorinsky=0.2)
    change = ngsolve.Integrate(water * (smagorinsky.velocity - plain.velocity) ** 2, plain.mesh)
    assert math.sqrt(change / ngsolve.Integrate(water * plain.velocity ** 2, plain.mesh)) < 1e-3
    for key in ("rotational_viscosity", "rotational_smagorinsky"):
        with pytest.raises(ValueError, match=key):
            TwoPhaseSolver(plain.mesh, 0.01, **{key: -1.0})


def test_the_case_gravity_wave_limit_sets_the_step_of_a_run(tmp_path):
    """`[fluid] gravity_wave_omega_dt` reaches `moorfsi run`'s step: with dt_max and the
    CFL limit out of the way (the sloshing tank starts at rest) each step is
    omega_dt / sqrt(g pi / h_surface); a value out of (0, 2] is refused by name."""
    from pathlib import Path

    from moorfsi.case.loader import load_case_text
    from moorfsi.runs import run_case

    text = (Path(__file__).parents[1] / "cases" / "fluid_sloshing.toml").read_text()
    text = (text.replace("duration = 1.87 ", "duration = 0.02 ").replace("dt_max = 1e-3", "dt_max = 1.0\nthreads = 1\n"
                                                                   "gravity_wave_omega_dt = 0.3")
            .replace("h_far = 2e-3", "h_far = 1e-2"))
    path = tmp_path / "case.toml"
    path.write_text(text)
    case = load_case_text(text, source="sloshing")
    assert case.fluid.gravity_wave_omega_dt == 0.3
    assert run_case(case, path, tmp_path / "out") == 0
    lines = (tmp_path / "out" / "gauges.csv").read_text().splitlines()
    times = np.array([float(line.split(",")[0]) for line in lines[1:]])
    steps = np.diff(np.concatenate([[0.0], times]))        # the rows start after the first step
    expected = 0.3 / np.sqrt(9.81 * np.pi / 1e-2)        # 5.39 ms (0.11 would be 1.98 ms)
    assert steps[:-1] == pytest.approx(expected, rel=1e-9)   # the last one lands on t = 0.02 s
    assert steps[-1] <= expected * (1 + 1e-9)
    with pytest.raises(Exception, match="gravity_wave_omega_dt"):
        load_case_text(text.replace("gravity_wave_omega_dt = 0.3", "gravity_wave_omega_dt = 3"), source="sloshing")
