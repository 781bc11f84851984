"""MultibodySystem: DOF locks and pivots, joints, springs and dampers, the component protocol."""

import numpy as np
import pytest

from doubles import LumpedMassLine, PointMass
from moorfsi import rotations
from moorfsi.bodies import (BodyPoint, DofDamper, GroundPoint, HingeJoint, LinearSpring,
                            MultibodySystem, PointJoint, RigidBody)
from moorfsi.bodies.hydrostatics import LinearHydrostatics
from moorfsi.analysis import log_increment_per_swing, mean_period

G = 9.81


def spring_callback(stiffness, dof=2, reference=0.0):
    def force(body, t):
        f = np.zeros(6)
        f[dof] = -stiffness * (body.position[dof] - reference)
        return f
    return force


def test_physical_pendulum_about_a_pivot():
    """Pitch-only body hinged at a pivot 0.8 m above its CoG: T = 2 pi sqrt(I_p / (m g d))."""
    m, d, i_cg = 2.0, 0.8, 0.05
    theta0 = 0.02
    R = rotations.to_matrix(rotations.from_euler(0, theta0, 0))
    body = RigidBody("p", m, [i_cg] * 3, position=R @ [0, 0, -d],
                     orientation=rotations.from_euler(0, theta0, 0), free_dofs=["pitch"], pivot=(0, 0, 0))
    system = MultibodySystem([body])
    expected = 2 * np.pi * np.sqrt((i_cg + m * d * d) / (m * G * d))
    dt = expected / 400
    n = 800
    theta = np.empty(n)
    pivot_drift = 0.0
    for k in range(n):
        system.step(dt)
        theta[k] = body.euler_angles[1]
        pivot_drift = max(pivot_drift, np.linalg.norm(body.point_position(body.pivot_body)))
    assert mean_period(dt * np.arange(1, n + 1), theta, direction="both") == pytest.approx(expected, rel=2e-3)
    assert pivot_drift < 1e-12
    assert np.max(np.abs(theta)) == pytest.approx(theta0, rel=1e-3)


def test_heave_only_body_keeps_locked_dofs():
    body = RigidBody("h", 10.0, [1, 1, 1], position=(0, 0, 0.1), free_dofs=["heave"],
                     forces=[spring_callback(1000.0, reference=-10.0 * G / 1000.0),
                             lambda b, t: [5.0, -3.0, 0, 1.0, 2.0, -1.0]])
    system = MultibodySystem([body])
    for _ in range(200):
        system.step(1e-3)
    assert np.allclose(body.position[:2], 0, atol=1e-14)
    assert np.allclose(body.angular_velocity, 0, atol=1e-14)
    assert abs(body.position[2]) > 0


def test_critical_damping_fraction_gives_the_log_decrement():
    """Heave oscillator with a DofDamper at zeta = 0.1: decrement per swing pi zeta / sqrt(1 - zeta^2)."""
    m, k, zeta = 5.0, 2000.0, 0.1
    body = RigidBody("d", m, [1, 1, 1], position=(0, 0, 0.05), free_dofs=["heave"],
                     forces=[spring_callback(k)])
    damper = DofDamper.from_critical_fraction(body, "heave", zeta, stiffness=k)
    system = MultibodySystem([body], elements=[damper], gravity=(0, 0, 0))
    period = 2 * np.pi * np.sqrt(m / k)
    dt = period / 500
    z = []
    for _ in range(int(2 * period / dt)):
        system.step(dt)
        z.append(body.position[2])
    expected = -np.pi * zeta / np.sqrt(1 - zeta ** 2)
    assert log_increment_per_swing(np.array(z)) == pytest.approx(expected, rel=0.02)


def test_free_rotation_conserves_angular_momentum():
    body = RigidBody("r", 1.0, [1.0, 2.0, 3.0], angular_velocity=(0.01, 0.02, 2.0))
    system = MultibodySystem([body], gravity=(0, 0, 0))
    L0 = body.rotation() @ body.inertia @ body.angular_velocity_body
    for _ in range(1000):
        system.step(1e-3)
    L = body.rotation() @ body.inertia @ body.angular_velocity_body
    assert np.linalg.norm(L - L0) / np.linalg.norm(L0) < 2e-3
    assert np.isclose(np.linalg.norm(body.orientation), 1.0)


def test_substeps_equal_repeated_small_steps():
    def make():
        body = RigidBody("s", 3.0, [1, 1, 1], position=(0, 0, 0.2),
                         forces=[spring_callback(300.0)], angular_velocity=(0, 0.1, 0))
        return body
    a, b = make(), make()
    sa = MultibodySystem([a], substeps=10)
    sb = MultibodySystem([b])
    for _ in range(20):
        sa.step(1e-2)
    for _ in range(200):
        sb.step(1e-3)
    assert np.allclose(a.position, b.position, atol=1e-12)
    assert np.allclose(a.orientation, b.orientation, atol=1e-12)


def test_hinge_on_a_heaving_rod():
    """Thesis V.4.4 layout: a hull hinged 20.4 mm above its CoG to a heaving rod of its own
    mass, the rod on a vertical spring.  Upright, the heave period is that of the total mass."""
    m_hull, m_rod, k = 14.5, 0.276, 5000.0
    hinge = np.array([0.0, 0.0, 0.0204])
    rod = RigidBody("rod", m_rod, [1e-3] * 3, position=hinge, free_dofs=["heave"])
    hull = RigidBody("hull", m_hull, [0.1, 14.5 * 0.01535 ** 2, 0.1], position=(0, 0, 0),
                     free_dofs=["surge", "heave", "pitch"])
    joint = HingeJoint(hull, hinge, (0, 1, 0), body_b=rod)
    rest = (m_hull + m_rod) * G / k
    spring = LinearSpring(GroundPoint((0, 0, hinge[2] - 1.0)), BodyPoint(rod, (0, 0, 0)), k,
                          rest_length=0.99 + rest)       # released 1 cm above equilibrium
    system = MultibodySystem([rod, hull], elements=[spring], joints=[joint])
    period = 2 * np.pi * np.sqrt((m_hull + m_rod) / k)
    dt = period / 200
    z = []
    for _ in range(int(2 * period / dt)):
        system.step(dt)
        z.append(rod.position[2])
        assert np.allclose(hull.point_position(joint.point_joint.points[0].local),
                           rod.point_position(joint.point_joint.points[1].local), atol=1e-9)
    z = np.array(z) - np.mean(z)
    assert mean_period(dt * np.arange(len(z)), z, direction="both") == pytest.approx(period, rel=2e-3)
    assert abs(hull.position[0]) < 1e-9 and abs(hull.euler_angles[1]) < 1e-9
    # the joint force on the hull carries its weight and its inertia force
    assert joint.reaction[2] == pytest.approx(m_hull * (G + hull.acceleration[2]), rel=1e-2)


def test_hinged_hull_swings_about_the_hinge():
    m_hull = 14.5
    i_cg = 14.5 * 0.01535 ** 2
    d = 0.0204
    theta0 = 0.05
    R = rotations.to_matrix(rotations.from_euler(0, theta0, 0))
    hull = RigidBody("hull", m_hull, [0.1, i_cg, 0.1], position=R @ [0, 0, -d],
                     orientation=rotations.from_euler(0, theta0, 0), free_dofs=["surge", "heave", "pitch"])
    system = MultibodySystem([hull], joints=[HingeJoint(hull, (0, 0, 0), (0, 1, 0))])
    expected = 2 * np.pi * np.sqrt((i_cg + m_hull * d * d) / (m_hull * G * d))
    dt = expected / 400
    theta = []
    for _ in range(800):
        system.step(dt)
        theta.append(hull.euler_angles[1])
    assert mean_period(dt * np.arange(800), theta, direction="both") == pytest.approx(expected, rel=3e-3)


def test_point_mass_on_a_spherical_joint_conserves_momentum():
    body = RigidBody("b", 4.0, [0.5, 0.6, 0.7], velocity=(0.3, 0.0, -0.1), angular_velocity=(0.2, 1.0, 0.1))
    attach = np.array([0.5, 0.2, -0.3])
    bob = PointMass("bob", 1.5, body.point_position(attach), velocity=body.point_velocity(attach),
                    gravity=(0, 0, 0))
    joint = PointJoint(bob.point(), BodyPoint(body, attach))
    system = MultibodySystem([body], components=[bob], joints=[joint], gravity=(0, 0, 0))
    p0 = 4.0 * body.velocity + 1.5 * bob.velocities
    for _ in range(500):
        system.step(2e-3)
        assert np.linalg.norm(bob.positions - body.point_position(attach)) < 1e-9
    assert np.allclose(4.0 * body.velocity + 1.5 * bob.velocities, p0, atol=1e-12)


def test_pendulum_rod_with_a_point_mass_bob():
    """A light rod pivoted at the origin (translations locked at the pivot) carries a point
    mass on a spherical joint at its tip: compound pendulum period."""
    m_rod, length, m_bob = 0.2, 1.0, 1.0
    i_rod = m_rod * length ** 2 / 12
    theta0 = 0.03
    R = rotations.to_matrix(rotations.from_euler(0, theta0, 0))
    rod = RigidBody("rod", m_rod, [i_rod, i_rod, 1e-4], position=R @ [0, 0, -length / 2],
                    orientation=rotations.from_euler(0, theta0, 0),
                    free_dofs=["roll", "pitch", "yaw"], pivot=(0, 0, 0))
    bob = PointMass("bob", m_bob, R @ [0, 0, -length])
    joint = PointJoint(bob.point(), BodyPoint(rod, (0, 0, -length / 2)))
    system = MultibodySystem([rod], components=[bob], joints=[joint])
    inertia = i_rod + m_rod * (length / 2) ** 2 + m_bob * length ** 2
    expected = 2 * np.pi * np.sqrt(inertia / ((m_rod * length / 2 + m_bob * length) * G))
    dt = expected / 400
    x = []
    for _ in range(800):
        system.step(dt)
        x.append(bob.positions[0])
    assert mean_period(dt * np.arange(800), x, direction="both") == pytest.approx(expected, rel=3e-3)
    # the force on the bob (point a) holds it up against its weight
    assert joint.reaction[2] == pytest.approx(m_bob * G, rel=0.01)


def test_taut_line_between_anchor_and_floating_body_statics():
    """Component protocol with two joints: a LumpedMassLine from an anchor to the fairlead
    of a heave-only body on a linear hydrostatic spring.  Backward Euler at large dt
    converges to the static balance K33 dz = -k_line (L + dz - L0)."""
    depth, stretch, EA = 10.0, 0.1, 1e5
    K33 = 2e4
    body = RigidBody("buoy", 500.0, [100.0] * 3, free_dofs=["heave"])
    hydro = LinearHydrostatics(np.diag([0, 0, K33, 0, 0, 0]), (0, 0, 0), displaced_volume=0.5)
    body.forces.append(hydro)
    nodes = np.column_stack([np.zeros(11), np.zeros(11), np.linspace(-depth, 0, 11)])
    line = LumpedMassLine("line", nodes, mass_per_length=1.0, axial_stiffness=EA,
                          rest_length_per_segment=(depth - stretch) / 10, damping_ratio=0.5)
    anchor = PointJoint(line.point(0), GroundPoint(nodes[0]))
    fairlead = PointJoint(line.point(-1), BodyPoint(body, (0, 0, 0)))
    system = MultibodySystem([body], components=[line], joints=[anchor, fairlead])
    for _ in range(600):
        system.step(0.05)
    k_line = EA / (depth - stretch)
    dz = -k_line * stretch / (K33 + k_line)
    assert body.position[2] == pytest.approx(dz, rel=1e-6)
    tension = k_line * (depth + dz - (depth - stretch))
    # reactions are the forces on the line ends: pulled up at the fairlead, down at the anchor
    assert fairlead.reaction == pytest.approx([0, 0, tension], rel=1e-6, abs=1e-9)
    assert anchor.reaction == pytest.approx([0, 0, -tension], rel=1e-6, abs=1e-9)
    assert np.allclose(line.tensions(), tension, rtol=1e-6)


def test_prescribed_body_drags_a_spring_mass():
    speed = 0.5
    carrier = RigidBody("carrier", 1.0, [1, 1, 1],
                        prescribed_motion=lambda t: ((speed * t, 0, 0), rotations.IDENTITY))
    towed = RigidBody("towed", 2.0, [1, 1, 1], position=(-1.0, 0, 0), free_dofs=["surge"])
    spring = LinearSpring(BodyPoint(carrier, (0, 0, 0)), BodyPoint(towed, (0, 0, 0)), 50.0, damping=20.0)
    system = MultibodySystem([carrier, towed], elements=[spring], gravity=(0, 0, 0))
    for _ in range(500):
        system.step(2e-2)
    assert carrier.position[0] == pytest.approx(speed * 10.0)
    assert towed.velocity[0] == pytest.approx(speed, rel=1e-4)


def test_bad_inputs_are_named():
    body = RigidBody("a", 1.0, [1, 1, 1])
    with pytest.raises(ValueError, match="unique"):
        MultibodySystem([body, RigidBody("a", 1.0, [1, 1, 1])])
    system = MultibodySystem([body])
    with pytest.raises(KeyError, match="no body named 'b'"):
        system.step(0.1, {"b": np.zeros(6)})
    with pytest.raises(ValueError, match="external force on 'a'"):
        system.step(0.1, {"a": np.zeros(5)})
    with pytest.raises(ValueError, match="dt"):
        system.step(-1.0)
    body.forces.append(lambda b, t: [0, 0, 1])
    with pytest.raises(ValueError, match="force callback"):
        system.step(0.1)


def _oscillator(scheme, dt, n_periods=3):
    m, k = 2.0, 800.0
    body = RigidBody("o", m, [1, 1, 1], position=(0, 0, 0.1), free_dofs=["heave"],
                     forces=[spring_callback(k)])
    system = MultibodySystem([body], gravity=(0, 0, 0), scheme=scheme)
    period = 2 * np.pi * np.sqrt(m / k)
    z, energy = [], []
    for _ in range(int(round(n_periods * period / dt))):
        system.step(dt)
        z.append(body.position[2])
        energy.append(body.kinetic_energy() + 0.5 * k * body.position[2] ** 2)
    return period, np.array(z), np.array(energy)


def test_midpoint_scheme_is_second_order_and_conserves_quadratic_energy():
    """Global error of z(t) against 0.1 cos(omega t): first order for the (semi-implicit)
    backward Euler, second order for the mid-point rule, which also keeps the quadratic
    energy of a linear oscillator exactly."""
    omega = np.sqrt(800.0 / 2.0)
    period = 2 * np.pi / omega
    errors = {}
    for scheme in ("backward-euler", "midpoint"):
        for n in (50, 100):
            dt = period / n
            _, z, energy = _oscillator(scheme, dt, n_periods=2)
            t = dt * np.arange(1, len(z) + 1)
            errors[scheme, n] = np.max(np.abs(z - 0.1 * np.cos(omega * t)))
            if scheme == "midpoint":
                assert np.max(np.abs(energy / (0.5 * 800.0 * 0.01) - 1)) < 1e-8
    assert errors["backward-euler", 50] / errors["backward-euler", 100] == pytest.approx(2.0, rel=0.1)
    assert errors["midpoint", 50] / errors["midpoint", 100] == pytest.approx(4.0, rel=0.1)


def test_midpoint_pendulum_with_constraints():
    m, d, i_cg, theta0 = 2.0, 0.8, 0.05, 0.02
    R = rotations.to_matrix(rotations.from_euler(0, theta0, 0))
    body = RigidBody("p", m, [i_cg] * 3, position=R @ [0, 0, -d],
                     orientation=rotations.from_euler(0, theta0, 0), free_dofs=["pitch"], pivot=(0, 0, 0))
    system = MultibodySystem([body], scheme="midpoint")
    expected = 2 * np.pi * np.sqrt((i_cg + m * d * d) / (m * G * d))
    dt = expected / 100
    theta = []
    for _ in range(300):
        system.step(dt)
        theta.append(body.euler_angles[1])
        assert np.linalg.norm(body.point_position(body.pivot_body)) < 1e-10
    assert mean_period(dt * np.arange(1, 301), theta, direction="both") == pytest.approx(expected, rel=1e-3)
    assert max(np.abs(theta)) == pytest.approx(theta0, rel=1e-3)
    with pytest.raises(ValueError, match="scheme"):
        MultibodySystem([body], scheme="rk4")


@pytest.mark.parametrize("scheme, bound", [("backward-euler", 0.04), ("midpoint", 1e-6)])
def test_constrained_pendulum_energy(scheme, bound):
    """No numerical dissipation of constrained motion: the constraint forces act along the
    start-of-step (Euler) or mid-point Jacobian.  Euler: O(h) bounded energy error without
    drift; mid-point: O(h^2) and tiny."""
    m, d, i_cg, theta0 = 2.0, 0.8, 0.05, 0.02
    R = rotations.to_matrix(rotations.from_euler(0, theta0, 0))
    body = RigidBody("p", m, [i_cg] * 3, position=R @ [0, 0, -d],
                     orientation=rotations.from_euler(0, theta0, 0),
                     free_dofs=["surge", "heave", "pitch"])
    joint = PointJoint(BodyPoint.at_global(body, (0, 0, 0)), GroundPoint((0, 0, 0)))
    system = MultibodySystem([body], joints=[joint], scheme=scheme)
    period = 2 * np.pi * np.sqrt((i_cg + m * d * d) / (m * G * d))
    energy_scale = m * G * d * (1 - np.cos(theta0))
    deviation = []
    for _ in range(300):
        system.step(period / 100)
        deviation.append((body.kinetic_energy() + m * G * body.position[2] + m * G * d * np.cos(theta0))
                         / energy_scale)
    deviation = np.array(deviation)
    assert np.max(np.abs(deviation)) < bound
    assert abs(deviation[-100:].mean() - deviation[:100].mean()) < 0.1 * bound


def _hanging_line(n_seg=100, length=20.0, weight=5.0):
    nodes = np.column_stack([np.zeros(n_seg + 1), np.zeros(n_seg + 1), np.linspace(0, -length, n_seg + 1)])
    line = LumpedMassLine("line", nodes, mass_per_length=1.0, axial_stiffness=1e6,
                          weight_per_length=weight, damping_ratio=1.0)
    top = PointJoint(line.point(0), GroundPoint((0, 0, 0)))
    return line, top, MultibodySystem([], components=[line], joints=[top])


def test_hanging_line_statics_on_the_sparse_path():
    """A 100-segment line (303 DOFs: the sparse SuperLU path) hanging from an anchor point
    settles to segment tensions equal to the weight below it."""
    n_seg, length, weight = 100, 20.0, 5.0
    line, top, system = _hanging_line(n_seg, length, weight)
    for _ in range(60):
        system.step(0.2)
    below = weight * length * (1 - np.arange(n_seg) / n_seg) - 0.5 * weight * length / n_seg
    assert np.allclose(line.tensions(), below, rtol=1e-6)
    assert top.reaction == pytest.approx([0, 0, weight * length], rel=1e-6, abs=1e-9)


def test_sparse_and_dense_paths_agree(monkeypatch):
    import moorfsi.bodies.multibody as multibody
    sparse_line, _, sparse = _hanging_line()
    for _ in range(3):
        sparse.step(0.01)
    monkeypatch.setattr(multibody, "DENSE_LIMIT", 10_000)
    dense_line, _, dense = _hanging_line()
    for _ in range(3):
        dense.step(0.01)
    assert np.allclose(sparse_line.positions, dense_line.positions, rtol=0, atol=1e-12)


def test_spring_between_two_free_bodies():
    """Two surge-only bodies on a spring: momentum conserved, relative period 2 pi sqrt(mu/k)."""
    m1, m2, k = 2.0, 3.0, 500.0
    a = RigidBody("a", m1, [1, 1, 1], position=(0, 0, 0), velocity=(0.3, 0, 0), free_dofs=["surge"])
    b = RigidBody("b", m2, [1, 1, 1], position=(1, 0, 0), free_dofs=["surge"])
    spring = LinearSpring(BodyPoint(a, (0, 0, 0)), BodyPoint(b, (0, 0, 0)), k)
    system = MultibodySystem([a, b], elements=[spring], gravity=(0, 0, 0))
    period = 2 * np.pi * np.sqrt(m1 * m2 / (m1 + m2) / k)
    dt = period / 300
    gap = []
    for _ in range(600):
        system.step(dt)
        gap.append(b.position[0] - a.position[0] - 1.0)
        assert m1 * a.velocity[0] + m2 * b.velocity[0] == pytest.approx(0.6, abs=1e-12)
    assert mean_period(dt * np.arange(600), gap, direction="both") == pytest.approx(period, rel=1e-3)


def test_shared_line_between_two_bodies_conserves_momentum():
    """A line joining two free bodies (a shared mooring): bodies + line momentum conserved."""
    a = RigidBody("a", 10.0, [1, 2, 3], position=(0, 0, 0), velocity=(0.5, 0.1, 0.0))
    b = RigidBody("b", 20.0, [2, 2, 2], position=(10, 0, 0), angular_velocity=(0, 0, 0.3))
    nodes = np.column_stack([np.linspace(1, 9, 9), np.zeros(9), np.zeros(9)])
    line = LumpedMassLine("shared", nodes, mass_per_length=2.0, axial_stiffness=1e4)
    joints = [PointJoint(line.point(0), BodyPoint.at_global(a, (1, 0, 0))),
              PointJoint(line.point(-1), BodyPoint.at_global(b, (9, 0, 0)))]
    line.velocities[:] = 0.0
    line.velocities[:3] = a.point_velocity(a.local_point((1, 0, 0)))
    line.velocities[-3:] = b.point_velocity(b.local_point((9, 0, 0)))
    system = MultibodySystem([a, b], components=[line], joints=joints, gravity=(0, 0, 0))

    def momentum():
        masses = np.repeat(line.node_mass, 3).reshape(-1, 3)
        return 10.0 * a.velocity + 20.0 * b.velocity + np.sum(masses * line.velocities.reshape(-1, 3), axis=0)

    p0 = momentum()
    for _ in range(100):
        system.step(1e-3)
    assert np.allclose(momentum(), p0, atol=1e-10)
    assert np.linalg.norm(line.positions[-3:] - b.point_position(joints[1].points[1].local)) < 1e-9


def test_line_to_line_joint_statics():
    """Two lines joined end to end by a PointJoint hang like one line: the junction carries
    the weight of the lower line."""
    weight, length = 4.0, 5.0
    upper_nodes = np.column_stack([np.zeros(11), np.zeros(11), np.linspace(0, -length, 11)])
    lower_nodes = upper_nodes - np.array([0, 0, length])
    upper = LumpedMassLine("upper", upper_nodes, 1.0, 1e6, weight_per_length=weight, damping_ratio=1.0)
    lower = LumpedMassLine("lower", lower_nodes, 1.0, 1e6, weight_per_length=weight, damping_ratio=1.0)
    joint = PointJoint(upper.point(-1), lower.point(0))
    top = PointJoint(upper.point(0), GroundPoint((0, 0, 0)))
    system = MultibodySystem([], components=[upper, lower], joints=[top, joint])
    for _ in range(60):
        system.step(0.1)
    assert top.reaction == pytest.approx([0, 0, 2 * weight * length], rel=1e-6, abs=1e-9)
    # the joint pulls the upper line's last node down by the whole weight of the lower line
    assert -joint.reaction[2] == pytest.approx(weight * length, rel=1e-6)
