"""The tank mesh's transition slab (``h_transition``, ``transition_half_width``): slabs,
element sizes in the mesh, case-file checks.  Why it exists: docs/fsi.md, V.4.1."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from moorfsi.case import CaseError, load_case_text
from moorfsi.fluid.mesh import Tank, tank_mesh
from moorfsi.validation._side_by_side import replace_keys

HEAVE_CASE = (Path(__file__).resolve().parents[1] / "cases" / "fluid_heave_decay.toml").read_text()


def test_slabs_without_a_transition_are_the_band_between_two_far_slabs():
    tank = Tank(6.0, 1.62, 1.22, h_far=0.12, h_surface=0.012, band_half_width=0.05)
    assert tank.z_slabs() == [(-1.22, -0.05, 0.12), (-0.05, 0.05, 0.012), (0.05, pytest.approx(0.40), 0.12)]


def test_slabs_with_a_transition_on_both_sides_and_cut_at_the_top():
    tank = Tank(6.0, 1.62, 1.22, h_far=0.12, h_surface=0.012, band_half_width=0.05,
                h_transition=0.03, transition_half_width=0.25)
    assert tank.z_slabs() == [(-1.22, -0.25, 0.12), (-0.25, -0.05, 0.03), (-0.05, 0.05, 0.012),
                              (0.05, 0.25, 0.03), (0.25, pytest.approx(0.40), 0.12)]
    tall = Tank(6.0, 1.62, 1.22, h_far=0.12, h_surface=0.012, band_half_width=0.05,
                h_transition=0.03, transition_half_width=0.5)     # above the air's 0.4 m
    assert tall.z_slabs()[-1] == (0.05, pytest.approx(0.40), 0.03)
    assert len(tall.z_slabs()) == 4


def test_the_mesh_has_the_transition_sizes():
    """Triangles whose centroid lies in the transition slab have a median longest edge
    of at most h_transition, and those below it are larger: the slab is meshed finer."""
    tank = Tank(1.0, 1.0, 0.6, h_far=0.2, h_surface=0.02, band_half_width=0.04,
                h_transition=0.05, transition_half_width=0.2)
    mesh = tank_mesh(tank)
    sizes, depths = [], []
    for element in mesh.Elements():
        points = np.array([mesh[v].point for v in element.vertices])
        edges = [np.linalg.norm(points[i] - points[j]) for i, j in ((0, 1), (1, 2), (2, 0))]
        sizes.append(max(edges))
        depths.append(points[:, 1].mean())
    sizes, depths = np.array(sizes), np.array(depths)
    in_slab = (depths < -0.06) & (depths > -0.18)
    far = depths < -0.35
    assert in_slab.sum() > 20 and far.sum() > 5
    assert np.median(sizes[in_slab]) <= 0.05            # longest edges: Netgen's maxh is a target
    assert np.median(sizes[far]) > 1.5 * np.median(sizes[in_slab])


@pytest.mark.parametrize("extra, expected", [
    ("h_transition = 0.03", ["h_transition", "transition_half_width", "together"]),
    ("h_transition = 0.03\ntransition_half_width = 0.04", ["transition_half_width", "0.04", "band half width", "0.05"]),
    ("h_transition = 0.2\ntransition_half_width = 0.25", ["h_transition", "0.2", "h_far", "0.12"]),
    ("h_transition = 0.005\ntransition_half_width = 0.25", ["h_transition", "0.005", "h_surface", "0.012"]),
])
def test_bad_transition_keys_name_the_key_and_the_value(extra, expected):
    text = HEAVE_CASE.replace("band_half_width = 0.05", "band_half_width = 0.05\n" + extra, 1)
    assert text != HEAVE_CASE
    with pytest.raises(CaseError) as info:
        load_case_text(text)
    for word in expected:
        assert word in str(info.value)


def test_the_layered_mesh_refuses_a_transition():
    text = (Path(__file__).resolve().parents[1] / "cases" / "fluid_wave_tank.toml").read_text()
    text = text.replace("[fluid.tank]", "[fluid.tank]\nh_transition = 0.02\ntransition_half_width = 0.3", 1)
    with pytest.raises(CaseError) as info:
        load_case_text(text)
    assert "netgen" in str(info.value) and "h_transition" in str(info.value)


def test_a_linear_standing_wave_of_any_mode():
    """``[fluid.initial] mode = n``: eta = a cos(n pi x / L) at t = 0 (phi = z - eta at the
    vertices of the P1 level set), fluid at rest; a mode with another kind is refused."""
    from moorfsi.build.fluid import build_solver

    text = (Path(__file__).resolve().parents[1] / "cases" / "fluid_sloshing_short.toml").read_text()
    text = text.replace('kind = "sloshing_third_order"   # or "sloshing_linear", "still"',
                        'kind = "sloshing_linear"\nmode = 3', 1)
    case = load_case_text(text)
    solver = build_solver(case.fluid)
    for x in (0.01, 0.03, 0.05, 0.08):
        expected = -0.005 * np.cos(3 * np.pi * x / 0.1)         # phi(x, 0) = 0 - eta(x)
        assert solver.phi(solver.mesh(x, 0.0)) == pytest.approx(expected, abs=1e-4)   # P1 interpolation
    assert np.max(np.abs(solver.velocity.vec.FV().NumPy())) == 0.0
    with pytest.raises(CaseError) as info:
        load_case_text(text.replace('kind = "sloshing_linear"', 'kind = "sloshing_third_order"', 1))
    assert "fluid.initial.mode" in str(info.value) and "sloshing_linear" in str(info.value)


def test_the_fluid_own_damping_run_is_a_standing_wave_at_the_heave_period():
    """`heave-decay`'s item-8 run (``fluid_own_damping``): a closed tank of three
    wavelengths of the given period, no body, the case's vertical mesh.  On the quick
    validation's mesh (h_surface 2 cm) over one period: the amplitude at the antinodes starts at 5 mm and crosses zero at a
    quarter of the linear period (within 5 %: the standing wave is the intended mode)."""
    from moorfsi.validation.heave_decay import STANDING_AMPLITUDE, fluid_own_damping

    text = replace_keys(HEAVE_CASE, {"fluid.tank.h_surface": "0.02", "h_far": "0.2",
                                     "dt_max": "5e-3"})
    fluid = load_case_text(text).fluid
    own = fluid_own_damping(fluid, heave_period=0.6, periods=1)
    assert own["length"] == pytest.approx(3 * 0.56207, rel=1e-4)    # 2 pi / k(0.6 s, 1.22 m) = 0.56207 m
    assert own["amplitude"][0] == STANDING_AMPLITUDE
    time, amplitude = own["time"], own["amplitude"]
    first = np.nonzero(amplitude < 0)[0][0]
    crossing = time[first - 1] - amplitude[first - 1] * (time[first] - time[first - 1]) / (
        amplitude[first] - amplitude[first - 1])
    assert crossing == pytest.approx(own["period"] / 4, rel=0.05)
    assert len(own["decrements"]) == 1 and np.isfinite(own["decrements"][0])
