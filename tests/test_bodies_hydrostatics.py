"""Hydrostatic force models against hand values."""

import numpy as np
import pytest

from moorfsi import rotations
from moorfsi.bodies import RigidBody
from moorfsi.bodies.hydrostatics import (HorizontalCylinderHydrostatics, LinearHydrostatics,
                                         MeshHydrostatics, VerticalCylinderHydrostatics,
                                         circle_section)

RHO, G = 1000.0, 9.81
L, B, H = 2.0, 1.0, 1.0


def body_at(z=0.0, roll=0.0, pitch=0.0, yaw=0.0, x=0.0):
    return RigidBody("b", 1.0, [1, 1, 1], position=(x, 0, z), orientation=rotations.from_euler(roll, pitch, yaw))


def test_box_heave_force_is_exact():
    box = MeshHydrostatics.box(L, B, H)
    for z in (-0.3, 0.0, 0.1, 0.45):
        draft = H / 2 - z
        force = box(body_at(z))
        assert force[:3] == pytest.approx([0, 0, RHO * G * L * B * draft], abs=1e-9)
        assert np.allclose(force[3:], 0, atol=1e-9)
        _, _, volume, centre, _ = box.integrals(body_at(z))
        assert volume == pytest.approx(L * B * draft)
        assert centre[2] == pytest.approx(-draft / 2)


@pytest.mark.parametrize("angle", [0.02, 0.1, 0.3])
def test_box_pitch_and_roll_moments_are_the_wall_sided_formula(angle):
    """Wall-sided body, CoG at the box centre on the waterline (draft H/2): restoring
    moment = -rho g V sin(a) (GM + BM/2 tan^2 a), exact while no edge emerges."""
    box = MeshHydrostatics.box(L, B, H)
    volume = L * B * H / 2
    for moment_index, length_across, euler in ((4, L, (0, angle, 0)), (3, B, (angle, 0, 0))):
        if length_across / 2 * np.tan(angle) >= H / 2:
            continue
        bm = (length_across ** 2 / 12) / (H / 2)
        gm = H / 4 + bm - H / 2
        expected = -RHO * G * volume * np.sin(angle) * (gm + bm / 2 * np.tan(angle) ** 2)
        force = box(body_at(0.0, *euler))
        assert force[moment_index] == pytest.approx(expected, rel=1e-10)
        assert force[2] == pytest.approx(RHO * G * volume, rel=1e-12)


def test_submerged_and_emerged_box():
    box = MeshHydrostatics.box(L, B, H, centre=(0.3, 0.0, 0.0))
    deep = body_at(-5.0, 0.2, 0.3, 0.4)
    force = box(deep)
    total = RHO * G * L * B * H
    assert force[:3] == pytest.approx([0, 0, total], rel=1e-12, abs=1e-6)
    lever = deep.rotation() @ [0.3, 0.0, 0.0]
    assert force[3:] == pytest.approx(np.cross(lever, [0, 0, total]), abs=1e-6)
    assert np.allclose(box(body_at(5.0, 0.3, 0.1)), 0)


def test_potential_energy_gradient_is_the_force():
    box = MeshHydrostatics.box(L, B, H)
    h = 1e-6
    base = body_at(0.05, 0.02, 0.08)
    up, down = body_at(0.05 + h, 0.02, 0.08), body_at(0.05 - h, 0.02, 0.08)
    fz = -(box.potential_energy(up) - box.potential_energy(down)) / (2 * h)
    assert fz == pytest.approx(box(base)[2], rel=1e-6)
    # pitch about the body y axis (= global y here, no roll/yaw)
    plus, minus = body_at(0.05, 0, 0.08 + h), body_at(0.05, 0, 0.08 - h)
    my = -(box.potential_energy(plus) - box.potential_energy(minus)) / (2 * h)
    assert my == pytest.approx(box(body_at(0.05, 0, 0.08))[4], rel=1e-6)


def test_prism_per_unit_width_equals_the_box():
    section = np.array([[-L / 2, -H / 2], [L / 2, -H / 2], [L / 2, H / 2], [-L / 2, H / 2]])
    prism = MeshHydrostatics.prism(section, 1.0)
    box = MeshHydrostatics.box(L, 1.0, H)
    pose = body_at(0.1, 0, 0.15)
    assert np.allclose(prism(pose), box(pose), atol=1e-9)
    with pytest.raises(ValueError, match="counter-clockwise"):
        MeshHydrostatics.prism(section[::-1], 1.0)


def test_open_or_inverted_mesh_is_rejected():
    box = MeshHydrostatics.box(L, B, H)
    with pytest.raises(ValueError, match="outward"):
        MeshHydrostatics(box.vertices, box.triangles[:, ::-1])


def test_vertical_cylinder_closed_form():
    R, bottom, top = 0.5, -1.0, 1.0
    cyl = VerticalCylinderHydrostatics(R, bottom, top)
    upright = body_at(0.3)
    assert cyl.displaced_volume(upright) == pytest.approx(np.pi * R ** 2 * 0.7)
    assert cyl(upright)[2] == pytest.approx(RHO * G * np.pi * R ** 2 * 0.7)
    tilted = body_at(0.2, 0.05, 0.1, 0.3, x=0.1)
    mesh = cyl.fallback(tilted)
    exact = cyl(tilted)
    # the 256-gon fallback differs from the circle by its area defect (~1e-4)
    assert exact[2] == pytest.approx(mesh[2], rel=2e-4)
    assert exact[3:] == pytest.approx(mesh[3:], rel=2e-4, abs=1e-6)
    assert cyl.potential_energy(tilted) == pytest.approx(cyl.fallback.potential_energy(tilted), rel=2e-4)


def test_horizontal_cylinder_segment():
    R, length = 0.5, 2.0
    cyl = HorizontalCylinderHydrostatics(R, length)
    half = body_at(0.0, 0, 0.4)                   # rotation about the axis changes nothing
    assert cyl.displaced_volume(half) == pytest.approx(np.pi * R ** 2 * length / 2)
    force = cyl(half)
    assert force[2] == pytest.approx(RHO * G * np.pi * R ** 2 * length / 2)
    assert np.allclose(force[3:], 0, atol=1e-9)
    _, centre = cyl._volume_centre(half)
    assert centre[2] == pytest.approx(-4 * R / (3 * np.pi))
    for z in (-0.3, 0.2):
        pose = body_at(z)
        assert cyl(pose)[2] == pytest.approx(cyl.fallback(pose)[2], rel=3e-4)


def test_linear_model_from_waterplane_matches_the_exact_box():
    """K33, K44, K55 from waterplane data equal the finite-difference stiffness of the exact
    box (CoG at the box centre, draft H/2)."""
    box = MeshHydrostatics.box(L, B, H)
    linear = LinearHydrostatics.from_waterplane(L * B, L * B ** 3 / 12, B * L ** 3 / 12, L * B * H / 2,
                                                -H / 4, 0.0, (0, 0, 0))
    h = 1e-5
    assert -(box(body_at(h))[2] - box(body_at(-h))[2]) / (2 * h) == pytest.approx(linear.stiffness[2, 2])
    assert -(box(body_at(0, h))[3] - box(body_at(0, -h))[3]) / (2 * h) == pytest.approx(linear.stiffness[3, 3], rel=1e-8)
    assert -(box(body_at(0, 0, h))[4] - box(body_at(0, 0, -h))[4]) / (2 * h) == pytest.approx(linear.stiffness[4, 4], rel=1e-8)
    assert linear(body_at())[2] == pytest.approx(RHO * G * L * B * H / 2)
    assert linear(body_at(0.01))[2] == pytest.approx(RHO * G * L * B * (H / 2 - 0.01))


def test_one_linear_model_for_the_body_and_the_quasi_static_pose():
    """The shared LinearHydrostatics: GM data give the waterplane stiffness, and the
    quasi-static pose force is the body callback plus the weight (small rotations)."""
    import moorfsi.mooring.system as system
    from moorfsi.linear_hydrostatics import LinearHydrostatics as Shared

    assert LinearHydrostatics is Shared and system.LinearHydrostatics is Shared
    volume, z_b, z_g, i_x, i_y = L * B * H / 2, -H / 4, 0.1, L * B ** 3 / 12, B * L ** 3 / 12
    mass = RHO * volume
    full = LinearHydrostatics.from_waterplane(L * B, i_x, i_y, volume, z_b, z_g, (0, 0, 0),
                                              density=RHO, gravity=G, mass=mass)
    gm = LinearHydrostatics.from_metacentric_heights(
        volume, L * B, z_b + i_x / volume - z_g, z_b + i_y / volume - z_g, mass, density=RHO,
        gravity=G)
    assert np.allclose(gm.stiffness, full.stiffness, rtol=1e-12)
    pose = np.array([0.01, -0.02, 0.03, 1e-4, -2e-4, 3e-4])
    body = RigidBody("b", 1.0, [1, 1, 1], position=pose[:3],
                     orientation=rotations.from_euler(*pose[3:]))
    weight = np.array([0, 0, -mass * G, 0, 0, 0])
    assert np.allclose(gm.generalised_force(pose), gm(body) + weight, rtol=0, atol=1e-6 * gm.buoyancy)


def test_circle_section_is_counter_clockwise():
    section = circle_section(1.0, 64)
    x, z = section[:, 0], section[:, 1]
    assert 0.5 * np.sum(x * np.roll(z, -1) - np.roll(x, -1) * z) > 0
