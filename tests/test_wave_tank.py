"""Wave tank pieces: two-gauge reflection analysis, gauges, layered mesh, wave-maker
targets and blending, the solver hooks, and (slow) the quick ``wave-tank`` validation."""

from __future__ import annotations

import math

import numpy as np
import pytest

import ngsolve  # a hard dependency: a broken install fails, it is not skipped

from moorfsi import analysis  # noqa: E402
from moorfsi.fluid.probes import VerticalLineGauge  # noqa: E402
from moorfsi.fluid.layered_mesh import layered_tank_mesh, row_levels  # noqa: E402
from moorfsi.fluid.wavemaker import (WaveMaker, WaveZone, blend, level_set_weight,  # noqa: E402
                                     surface_signed_distance, wave_velocity_2d)
from moorfsi.waves import Airy, Fenton  # noqa: E402


def _standing_mix(x, t, incident, reflected, k, omega):
    """Re[(a_I e^{ikx} + a_R e^{-ikx}) e^{-i w t}] plus a bound second harmonic."""
    return np.real((incident * np.exp(1j * k * x) + reflected * np.exp(-1j * k * x))
                   * np.exp(-1j * omega * t)) + 0.1 * abs(incident) * np.cos(2 * (k * x - omega * t))


@pytest.mark.parametrize("spacing", [0.1, 0.25, 0.4])
def test_two_gauge_method_recovers_incident_and_reflected_waves(spacing):
    period, wavelength = 0.8, 1.0
    k, omega = 2 * math.pi / wavelength, 2 * math.pi / period
    incident, reflected = 0.025 * np.exp(0.3j), 0.0021 * np.exp(-1.9j)   # K_r = 0.084
    t = np.linspace(0.0, 6 * period, 6 * 97 + 1)
    x1, x2 = 1.7, 1.7 + spacing * wavelength
    eta1 = _standing_mix(x1, t, incident, reflected, k, omega)
    eta2 = _standing_mix(x2, t, incident, reflected, k, omega)
    result = analysis.reflection_coefficient(t, [eta1, eta2], [x1, x2], period, k, 2 * period, 4)
    assert result["reflection_coefficient"] == pytest.approx(abs(reflected) / abs(incident), rel=1e-9)
    assert result["incident_amplitude_m"] == pytest.approx(0.025, rel=1e-9)
    a_i, a_r = analysis.two_gauge_reflection(analysis.first_harmonic(t, eta1, period, 0.0, 6).complex_amplitude,
                                             analysis.first_harmonic(t, eta2, period, 0.0, 6).complex_amplitude,
                                             k, x1, x2)
    assert a_i == pytest.approx(incident, abs=1e-12)
    assert a_r == pytest.approx(reflected, abs=1e-12)


def test_two_gauge_method_refuses_half_wavelength_spacing():
    with pytest.raises(ValueError, match="multiple of pi"):
        analysis.two_gauge_reflection(1.0, 1.0, 2 * math.pi, 0.0, 0.5)


def test_first_harmonic_and_zero_crossing_heights_of_a_fenton_record():
    wave = Fenton(0.05, 0.8, 0.4)
    t = np.linspace(0.0, 8.0, 4001)
    eta = wave.elevation(0.3, 0.0, t)
    amplitude = analysis.first_harmonic(t, eta, 0.8, 1.6, 5).amplitude
    assert amplitude == pytest.approx(wave.A[1], rel=1e-6)
    heights = analysis.zero_crossing_heights(t, eta)
    assert len(heights) >= 8
    assert heights == pytest.approx(wave.height, rel=2e-3)   # sampling of the crest: dt = 2 ms
    with pytest.raises(ValueError, match="does not cover"):
        analysis.first_harmonic(t, eta, 0.8, 5.0, 5)


def test_layered_mesh_regions_boundaries_and_rows():
    levels = row_levels(0.4, 0.1, 0.01, 0.03, growth=1.3)
    assert levels[0] == -0.4 and levels[-1] == pytest.approx(0.1)
    band = levels[(levels >= -0.03 - 1e-12) & (levels <= 0.03 + 1e-12)]
    assert np.allclose(np.diff(band), 0.01)
    mesh = layered_tank_mesh(2.0, 0.5, 0.4, 0.1, 0.01, 0.03,
                             zones=[("generation", 0.0, 0.5), ("absorption", 1.2, 2.0)])
    assert set(mesh.GetMaterials()) == {"generation", "tank", "absorption"}
    assert ngsolve.Integrate(1, mesh) == pytest.approx(1.0)
    assert ngsolve.Integrate(1, mesh, definedon=mesh.Materials("absorption")) == pytest.approx(0.4)
    for name, size in (("left", 0.5), ("right", 0.5), ("top", 2.0), ("bottom", 2.0)):
        assert ngsolve.Integrate(1, mesh, ngsolve.BND, definedon=mesh.Boundaries(name)) == pytest.approx(size)
    with pytest.raises(ValueError, match="band_half_width"):
        row_levels(0.4, 0.1, 0.01, 0.2)


def test_vertical_line_gauge_is_exact_for_a_linear_level_set():
    mesh = layered_tank_mesh(1.0, 0.3, 0.2, 0.05, 0.01, 0.04)
    phi = ngsolve.GridFunction(ngsolve.H1(mesh, order=1))
    phi.Set(ngsolve.y - (0.013 + 0.01 * ngsolve.x))
    gauge = VerticalLineGauge(mesh, [0.26, 0.74])
    assert np.allclose(gauge.x, [0.25, 0.75])     # snapped to the column lines
    assert np.allclose(gauge(phi), 0.013 + 0.01 * gauge.x, atol=1e-12)


def test_relaxation_weight_blend_and_targets():
    assert level_set_weight(0.0, 30.0, 0.01) == 0.0
    assert level_set_weight(1.0, 30.0, 0.01) == pytest.approx(1 - math.exp(-0.3))
    # two half steps = one full step (exact integration of the relaxation ODE)
    w_half = level_set_weight(0.7, 30.0, 0.005)
    once = blend(blend(1.0, 0.0, w_half), 0.0, w_half)
    assert once == pytest.approx(blend(1.0, 0.0, level_set_weight(0.7, 30.0, 0.01)))
    wave = Airy(0.02, 1.0, 0.5)
    x = np.linspace(0, 1.5, 7)
    assert np.allclose(surface_signed_distance(None, x, 0.3 * x, 0.0), 0.3 * x)
    eta = wave.elevation(x, 0.0, 0.2)
    slope = -wave.k * 0.01 * np.sin(wave.k * x - wave.omega * 0.2)
    expected = (0.05 - eta) / np.sqrt(1 + slope ** 2)
    assert np.allclose(surface_signed_distance(wave, x, 0.05, 0.2), expected, rtol=1e-6)
    below = wave_velocity_2d(wave, x, -0.1, 0.2)
    assert np.allclose(below, wave.velocity(x, 0.0, -0.1, 0.2)[:, [0, 2]])
    assert np.all(wave_velocity_2d(wave, x, 0.05, 0.2) == 0.0)            # air: zero
    above = wave_velocity_2d(wave, x, 0.05, 0.2, air="surface")
    assert np.allclose(above, wave.velocity(x, 0.0, eta, 0.2)[:, [0, 2]])
    assert np.all(wave_velocity_2d(None, x, -0.1, 0.2) == 0.0)
    with pytest.raises(ValueError, match="air"):
        wave_velocity_2d(wave, x, 0.0, 0.0, air="wind")


def test_wave_zone_checks_and_blending():
    zone = WaveZone("generation", 0.0, 1.0, "left", 37.5)
    assert zone.blending(0.0) == pytest.approx(1.0)
    assert zone.blending(1.0) == pytest.approx(0.0)
    assert zone.blending(1.5) == 0.0
    with pytest.raises(ValueError, match="kind"):
        WaveZone("damping", 0.0, 1.0, "left", 1.0)
    with pytest.raises(ValueError, match="x_start < x_end"):
        WaveZone("absorption", 1.0, 1.0, "right", 1.0)
    with pytest.raises(ValueError, match="alpha_0"):
        WaveZone("absorption", 0.0, 1.0, "right", 0.0)


def _small_tank(relax=True, inlet=True, air="zero", wrap_target=False):
    from moorfsi.fluid.twophase import TwoPhaseSolver
    from moorfsi.waves import Ramp
    wave = Ramp(Airy(0.01, 0.6, 0.2), 0.6)
    length = 3 * wave.wavelength
    mesh = layered_tank_mesh(length, 0.3, 0.2, wave.wavelength / 10, 0.004, 0.02,
                             zones=[("generation", 0.0, wave.wavelength),
                                    ("absorption", 2 * wave.wavelength, length)])
    zones = [WaveZone("generation", 0.0, wave.wavelength, "left", 50.0, relax),
             WaveZone("absorption", 2 * wave.wavelength, length, "right", 50.0, relax)]
    maker = WaveMaker(mesh, wave, zones, inlet=inlet, air=air)
    if wrap_target:   # a CF, not the GridFunction: the solver interpolates it into P2 each step
        zone = maker.relaxation_zones[0]
        field_of = zone.target_velocity
        zone.target_velocity = lambda t: 1.0 * field_of(t)
    solver = TwoPhaseSolver(mesh, 0.004, relaxation_zones=maker.relaxation_zones)
    maker.attach(solver)
    solver.set_initial(ngsolve.y)
    return wave, maker, solver


def test_wave_maker_relaxes_the_level_set_in_the_zones_only():
    wave, maker, solver = _small_tank()
    assert solver.level_set_hooks == [maker.relax_level_set]
    assert solver.inlet_velocity is not None
    before = solver.phi.vec.FV().NumPy().copy()
    maker.relax_level_set(solver, 0.9, 0.01)      # ramp over: the full wave
    after = solver.phi.vec.FV().NumPy()
    in_tank = (maker.x > wave.wavelength + 1e-9) & (maker.x < 2 * wave.wavelength - 1e-9)
    assert np.array_equal(after[in_tank], before[in_tank])
    at_wall = np.abs(maker.x) < 1e-12
    target = surface_signed_distance(wave, maker.x[at_wall], maker.z[at_wall], 0.9)
    expected = blend(before[at_wall], target, level_set_weight(1.0, 50.0, 0.01))
    assert np.allclose(after[at_wall], expected)
    absorbing = maker.x > 2 * wave.wavelength + 1e-9
    assert np.allclose(after[absorbing], before[absorbing])   # still level: already the target
    with pytest.raises(ValueError, match="relaxation_zones"):
        from moorfsi.fluid.twophase import TwoPhaseSolver
        maker.attach(TwoPhaseSolver(maker.mesh, 0.004))


def test_wave_maker_targets_follow_a_moved_mesh():
    """On an ALE mesh (solver.mesh_moved) the zones relax phi towards the still level and
    the wave at the vertices' present positions: phi = z there is left alone.  Taken at
    the vertices' first positions, a mesh moved 2 mm down pulled the still water 2 mm up."""
    wave, maker, solver = _small_tank()
    shift = -0.002 * np.sin(np.pi * maker.x / maker.x.max())        # m, vertical, smooth in x
    points = np.column_stack([maker.x, maker.z + shift])
    solver.mesh_moved(points)
    phi = solver.phi.vec.FV().NumPy()
    phi[:] = points[:, 1]                        # still water on the moved mesh
    before = phi.copy()
    maker.relax_level_set(solver, 0.0, 0.01)     # the ramp at 0: the generation target is still
    np.testing.assert_allclose(phi, before, atol=1e-12)
    x, z = maker.vertex_positions()
    np.testing.assert_array_equal(z, points[:, 1])
    velocity = maker.relaxation_zones[0].target_velocity(0.9)
    inside = maker._inside[0]
    expected = wave_velocity_2d(wave, points[inside, 0], points[inside, 1], 0.9, "zero", maker.smoothing)
    np.testing.assert_allclose(velocity.components[0].vec.FV().NumPy()[inside], expected[:, 0], atol=1e-14)


def test_wave_tank_steps_with_inlet_and_zones():
    wave, maker, solver = _small_tank()
    for _ in range(5):
        info = solver.step(2e-3)
    assert np.isfinite(info.max_velocity) and info.max_velocity < 0.05
    # the inlet: u_x on the left boundary equals the (blended) wave target there
    mesh = solver.mesh
    for z in (-0.15, -0.05):
        expected = wave_velocity_2d(wave, 0.0, z, solver.time, "zero", solver.eps)[0]
        assert solver.velocity(mesh(0.0, z))[0] == pytest.approx(expected, rel=1e-3, abs=1e-7)
    # without the inlet the left wall is free-slip
    _, _, wall = _small_tank(inlet=False)
    wall.step(2e-3)
    assert wall.inlet_velocity is None
    assert abs(wall.velocity(mesh(0.0, -0.05))[0]) < 1e-12


@pytest.fixture(scope="module")
def quick_wave_tank(tmp_path_factory):
    from moorfsi.validation.registry import run_validation
    out = tmp_path_factory.mktemp("wave_tank")
    result = run_validation("wave-tank", out, quick=True)
    assert (out / "wave-tank" / "wave_tank_gauges.csv").is_file()
    return result["metrics"]


@pytest.mark.slow
def test_quick_wave_tank_heights_within_3_percent(quick_wave_tank):
    assert quick_wave_tank["height_rel_error_max"]["value"] < 0.03


@pytest.mark.slow
def test_quick_wave_tank_reflection_below_5_percent(quick_wave_tank):
    assert quick_wave_tank["reflection_coefficient"]["value"] < 0.05


@pytest.mark.slow
def test_quick_wave_tank_mean_level_steady(quick_wave_tank):
    metric = quick_wave_tank["mean_level_drift_m"]
    assert metric["value"] < metric["reference"]


def test_in_place_p1_target_equals_the_interpolated_one():
    """The P1 target used directly in the form = the same target interpolated into P2."""
    _, _, direct = _small_tank(relax=False)
    _, _, wrapped = _small_tank(relax=False, wrap_target=True)
    for _ in range(3):
        direct.step(2e-3)
        wrapped.step(2e-3)
    assert direct.relaxation_zones[0]._target_in_place
    assert not wrapped.relaxation_zones[0]._target_in_place
    a, b = direct.velocity.vec.FV().NumPy(), wrapped.velocity.vec.FV().NumPy()
    assert np.max(np.abs(a - b)) < 1e-9 * np.max(np.abs(a))   # roundoff of the P2 Set
    assert np.max(np.abs(a)) > 1e-5      # the ramped wave has started (8e-5 m/s)


def test_free_air_leaves_the_air_of_the_generation_zone_unforced():
    """air="free": the zone source is weighted by 1 - H_eps(phi), the inlet's air is still."""
    wave, free_maker, free = _small_tank(relax=False, air="free")
    _, _, surface = _small_tank(relax=False, air="surface")
    assert free_maker.relaxation_zones[0].water_only and not free_maker.relaxation_zones[1].water_only
    with pytest.raises(ValueError, match="air"):
        WaveMaker(free_maker.mesh, wave, free_maker.zones, air="wind")
    for _ in range(3):
        free.step(2e-3)
        surface.step(2e-3)
    mesh = free.mesh
    zone = free_maker.relaxation_zones[0]
    in_zone = ngsolve.IfPos(zone.x_end - ngsolve.x, 1.0, 0.0)
    air = in_zone * ngsolve.IfPos(ngsolve.y - 2 * free.eps, 1.0, 0.0)
    water = in_zone * ngsolve.IfPos(-ngsolve.y - 2 * free.eps, 1.0, 0.0)
    rate = lambda solver, region: ngsolve.Integrate(solver.relaxation_rate * region, mesh)  # noqa: E731
    assert rate(free, air) == 0.0 < rate(surface, air)           # the air is not relaxed
    assert rate(free, water) == pytest.approx(rate(surface, water), rel=1e-12)
    # the inlet: the wave's velocity in the water, zero in the air
    assert free.velocity(mesh(0.0, 0.08))[0] == pytest.approx(0.0, abs=1e-12)
    expected = wave_velocity_2d(wave, 0.0, -0.05, free.time, "zero", free.eps)[0]
    assert free.velocity(mesh(0.0, -0.05))[0] == pytest.approx(expected, rel=1e-3, abs=1e-7)


def test_inlet_inflow_reaches_the_level_set_and_the_volume_target():
    """The projection keeps the inlet's normal flux, so the transported level set gains
    the inflowing water, and the mass correction's target follows the inflow (it does
    not take the wavemaker's water away again)."""
    wave, _, solver = _small_tank(relax=False)
    start = solver.target_volume
    inflow, shifts = 0.0, []
    for _ in range(60):    # 0.12 s of the ramp: water flows in at the left wall
        inflow += 2e-3 * solver.inlet_water_flux
        shifts.append(solver.step(2e-3).mass_shift)
    assert inflow > 5e-6                                         # m^2 (per unit width)
    assert solver.target_volume - start == pytest.approx(inflow, rel=1e-12)
    # the uniform shifts the correction still makes, against the inflow spread over the
    # tank: measured 0.6 %; 113 % without the boundary term in the projection (the level
    # set then gained nothing and the correction added all of it)
    length = 3 * wave.wavelength
    assert abs(sum(shifts)) < 0.1 * inflow / length


def test_wave_maker_in_3d_relaxes_to_the_wave_at_each_vertex():
    """A 3D tank (netgen, 0.6 x 0.2 x 0.3 m) and an Airy wave at 0.3 rad to the x axis: the
    generation zone's velocity target is the wave's three components at each vertex's
    (x, y, z) below the surface, and the level set relaxes towards the signed distance to
    eta(x, y, t) with both slopes."""
    from moorfsi.fluid.mesh import Tank, tank_mesh
    from moorfsi.fluid.twophase import TwoPhaseSolver

    wave = Airy(0.01, 0.6, 0.2, heading=0.3)
    tank = Tank(length=0.6, height=0.3, depth=0.2, width=0.2, h_far=0.08, h_surface=0.04,
                band_half_width=0.04, zones=[("generation", 0.0, 0.3)])
    mesh = tank_mesh(tank)
    assert mesh.dim == 3
    # air "surface": the target is the wave's velocity at min(z, eta), no smoothing
    maker = WaveMaker(mesh, wave, [WaveZone("generation", 0.0, 0.3, "left", 50.0, True)], air="surface")
    solver = TwoPhaseSolver(mesh, 0.04, relaxation_zones=maker.relaxation_zones)
    maker.attach(solver)
    solver.set_initial(ngsolve.z)
    inside = maker._inside[0]
    assert maker.y is not None and np.ptp(maker.y[inside]) > 0.1
    field = maker.relaxation_zones[0].target_velocity(0.25)
    x, y, z = maker.x[inside], maker.y[inside], maker.z[inside]
    eta = wave.elevation(x, y, 0.25)
    water = z < eta - 1e-9
    expected = wave.velocity(x, y, np.minimum(z, eta), 0.25)
    for k in range(3):
        values = field.components[k].vec.FV().NumPy()[inside]
        np.testing.assert_allclose(values, expected[:, k], atol=1e-14)
    assert np.abs(expected[water, 1]).max() > 0.1 * np.abs(expected[water, 0]).max()   # y flow
    before = solver.phi.vec.FV().NumPy().copy()
    maker.relax_level_set(solver, 0.25, 0.01)
    after = solver.phi.vec.FV().NumPy()
    # the exact gradient of eta = a cos(k (x cos b + y sin b) - omega t + p): its size is
    # a k |sin(...)| = k sqrt(a^2 - eta^2), along the heading (the y slope is 30 % of it)
    slope = wave.k * np.sqrt(np.maximum(wave.amplitude ** 2 - eta ** 2, 0.0))
    target = (z - eta) / np.sqrt(1 + slope ** 2)
    weight = level_set_weight(maker.zones[0].blending(x), 50.0, 0.01)
    np.testing.assert_allclose(after[inside], before[inside] + weight * (target - before[inside]), atol=1e-9)
