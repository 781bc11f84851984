"""Morison loads, kinematics callables and the seabed model."""

import numpy as np
import pytest

from moorfsi.mooring.cable import Cable, CableSegment, LineType
from moorfsi.mooring.dynamics import solve_static
from moorfsi.mooring.morison import as_kinematics, morison_force, still_water, thesis_tangential_drag
from moorfsi.mooring.seabed import Seabed


def test_morison_drag_split_and_conventions():
    t = np.array([[1.0, 0.0, 0.0]])
    zero = np.zeros((1, 3))
    normal = morison_force(t, [[0, 0, 2.0]], zero, zero, 0.1, 1000.0, 1.2, 0.5, 1.0, 0.5)
    assert normal[0] == pytest.approx([0, 0, 0.5 * 1000 * 1.2 * 0.1 * 4.0])
    axial = morison_force(t, [[2.0, 0, 0]], zero, zero, 0.1, 1000.0, 1.2, 0.5, 1.0, 0.5)
    assert axial[0] == pytest.approx([0.5 * 1000 * 0.5 * np.pi * 0.1 * 4.0, 0, 0])
    area = np.pi * 0.01 / 4
    inertia = morison_force(t, zero, [[1.0, 0, 1.0]], [[0.0, 0, 0.0]], 0.1, 1000.0, 0, 0, 1.0, 0.5)
    assert inertia[0] == pytest.approx([1000 * area * 0.5, 0, 1000 * area * 1.0])
    assert thesis_tangential_drag(1.15 / np.pi) == pytest.approx(1.15 / np.pi**2)


def test_kinematics_helpers():
    pts = np.zeros((4, 3))
    u, du = still_water(pts, 0.0)
    assert u.shape == (4, 3) and not u.any() and not du.any()

    class Wave:
        def velocity(self, p, t):
            return np.ones_like(p) * t

        def acceleration(self, p, t):
            return np.ones_like(p)

    u, du = as_kinematics(Wave())(pts, 2.0)
    assert np.all(u == 2.0) and np.all(du == 1.0)


def test_current_drags_a_taut_line_downstream():
    lt = LineType(diameter=0.1, mass_per_length=10.0, EA=1e8, cd_normal=1.2, submerged_weight=0.0)
    current = lambda p, t: (np.tile([0.0, 1.0, 0.0], (len(p), 1)), np.zeros((len(p), 3)))
    cable = Cable([CableSegment(lt, 9.99, 10)], fluid_density=1000.0, kinematics=current)
    cable.fix_node(0, [0, 0, -10])
    cable.fix_node(-1, [0, 0, 0])
    q = cable.straight_state([0, 0, -10], [0, 0, 0])  # 0.1 % stretch: 1e5 N of pretension
    # steady drag is not a static load: integrate to rest instead
    from moorfsi.mooring.dynamics import CableSimulation

    sim = CableSimulation(cable, q, step=0.05)
    sim.advance(10.0)
    r = sim._residual
    total_y = cable.end_force(r, 0)[1] + cable.end_force(r, -1)[1]
    drag = 0.5 * 1000 * 1.2 * 0.1 * 1.0 * 9.99  # fully normal flow, |u| = 1 m/s
    assert total_y == pytest.approx(drag, rel=0.02)
    assert cable.positions(sim.state.q)[5, 1] > 0.0


def test_seabed_parameters_and_normal():
    sb = Seabed(depth=100.0, slope_x=0.1)
    assert sb.height_at(10.0, 0.0) == pytest.approx(-99.0)
    assert np.dot(sb.normal, [1.0, 0.0, 0.1]) == pytest.approx(0.0)
    with pytest.raises(ValueError, match="Seabed.depth"):
        Seabed(depth=-1.0)
    with pytest.raises(ValueError, match="friction_velocity"):
        Seabed(depth=1.0, friction_velocity=0.0)


def test_line_lying_on_seabed_carries_its_weight_and_friction_opposes_sliding():
    lt = LineType(diameter=0.1, mass_per_length=20.0, EA=1e7, submerged_weight=150.0)
    sb = Seabed(depth=10.0, stiffness=1e5, friction_axial=0.5, friction_transverse=0.8, friction_velocity=0.01)
    cable = Cable([CableSegment(lt, 10.0, 5)], seabed=sb, fluid_density=1025.0)
    q = cable.straight_state([0, 0, -10.0], [10, 0, -10.0])
    v = np.zeros_like(q)
    v[1::6][:] = 0.0
    v.reshape(-1, 6)[:, 0] = 1.0  # slide along the line
    r, _ = cable.assemble(q, v, 0 * q, 0.0, jacobian=False)
    # at the equilibrium penetration the contact carries the weight; here sum the nodal forces
    q_eq = q.copy()
    pen = 150.0 / (0.1 * 1e5) + 0.5 * cable.contact_smoothing
    q_eq.reshape(-1, 6)[:, 2] -= pen
    r0, _ = cable.assemble(q_eq, 0 * q, 0 * q, 0.0, jacobian=False)
    assert np.sum(r0[2::6]) == pytest.approx(0.0, abs=1e-6 * 1500)
    r1, _ = cable.assemble(q_eq, v, 0 * q, 0.0, jacobian=False)
    friction_x = -np.sum(r1[0::6] - r0[0::6])
    assert friction_x == pytest.approx(-0.5 * 150.0 * 10.0, rel=1e-6)
    v.reshape(-1, 6)[:, 0] = 0.0
    v.reshape(-1, 6)[:, 1] = 1.0  # slide sideways
    r2, _ = cable.assemble(q_eq, v, 0 * q, 0.0, jacobian=False)
    assert -np.sum(r2[1::6] - r0[1::6]) == pytest.approx(-0.8 * 150.0 * 10.0, rel=1e-6)


def test_as_kinematics_accepts_the_waves_api():
    class XYZWave:  # the moorfsi.waves signature: velocity(x, y, z, t), elevation(x, y, t)
        def velocity(self, x, y, z, t):
            return np.stack([np.ones_like(x), 0 * x, 0 * x], -1)

        def acceleration(self, x, y, z, t, kind="material"):
            return np.stack([0 * x, 0 * x, np.ones_like(x)], -1)

        def elevation(self, x, y, t):
            return np.zeros_like(x)

    pts = np.array([[0.0, 0, -1.0], [0.0, 0, 0.5]])
    u, du = as_kinematics(XYZWave())(pts, 0.0)
    assert np.allclose(u, [[1, 0, 0], [0, 0, 0]]) and np.allclose(du, [[0, 0, 1], [0, 0, 0]])


def test_airy_wave_drives_a_line():
    from moorfsi.mooring.cable import Cable, CableSegment, LineType
    from moorfsi.mooring.dynamics import CableSimulation
    from moorfsi.waves import Airy

    wave = Airy(height=4.0, period=8.0, depth=50.0)
    kin = as_kinematics(wave)
    pts = np.array([[0.0, 0.0, -1.0], [0.0, 0.0, 10.0]])
    u, du = kin(pts, 0.0)
    assert np.allclose(u[0], wave.velocity(0.0, 0.0, -1.0, 0.0)) and not u[1].any()
    lt = LineType(diameter=0.1, mass_per_length=20.0, EA=1e8, cd_normal=1.2, ca_normal=1.0)
    still = Cable([CableSegment(lt, 50.0, 10)], fluid_density=1025.0)
    waves = Cable([CableSegment(lt, 50.0, 10)], fluid_density=1025.0, kinematics=kin)
    tips = []
    for cable in (still, waves):
        cable.fix_node(0, [0, 0, -50.0])
        cable.fix_node(-1, [0, 0, -0.01])
        q = cable.straight_state([0, 0, -50.0], [0, 0, -0.01])
        q.reshape(-1, 6)[:, 5] *= 1.0005
        sim = CableSimulation(cable, q, step=0.1)
        sim.advance(4.0)
        tips.append(cable.positions(sim.state.q)[8, 0])
    assert abs(tips[0]) < 1e-6 and abs(tips[1]) > 1e-3  # the wave moves the line in x
