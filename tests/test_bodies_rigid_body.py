"""RigidBody: inputs, mass matrix and frames (IV.25), point kinematics, force elements."""

import numpy as np
import pytest

from moorfsi import rotations
from moorfsi.bodies import BodyPoint, DofDamper, LinearSpring, GroundPoint, RigidBody


def make_body(**kwargs):
    return RigidBody("b", 2.0, [1.0, 2.0, 3.0], **kwargs)


@pytest.mark.parametrize("kwargs, match", [
    (dict(mass=-1.0), "mass"),
    (dict(inertia=[1.0, -1.0, 1.0]), "inertia"),
    (dict(free_dofs=["heave", "bob"]), "dof 'bob'"),
    (dict(position=(0.0, 1.0)), "position"),
    (dict(added_mass=np.eye(3)), "added_mass"),
    (dict(added_mass_frame="local"), "added_mass_frame"),
])
def test_bad_input_names_the_argument(kwargs, match):
    args = dict(name="b", mass=1.0, inertia=[1.0, 1.0, 1.0])
    args.update(kwargs)
    with pytest.raises(ValueError, match=match):
        RigidBody(**args)


def test_mass_matrix_without_added_mass_is_block_diagonal():
    body = make_body(orientation=rotations.from_euler(0.3, 0.2, 0.1))
    M = body.mass_matrix()
    assert np.allclose(M[:3, :3], 2.0 * np.eye(3))
    assert np.allclose(M[3:, 3:], np.diag([1.0, 2.0, 3.0]))
    assert np.allclose(M[:3, 3:], 0)


def test_added_mass_frames_follow_iv25():
    """A global-axes added mass is seen in u = (v, omega_b) as T^T A T, T = diag(I, R);
    the kinetic energy of a motion is the same whatever the coordinates."""
    rng = np.random.default_rng(3)
    B = rng.normal(size=(6, 6))
    A_global = B @ B.T
    q = rotations.from_euler(0.4, -0.3, 1.2)
    R = rotations.to_matrix(q)
    body_g = make_body(orientation=q, added_mass=A_global, added_mass_frame="global")
    body_b = make_body(orientation=q, added_mass=np.kron(np.eye(2), R.T) @ A_global @ np.kron(np.eye(2), R),
                       added_mass_frame="body")
    assert np.allclose(body_g.mass_matrix(), body_b.mass_matrix())
    u = rng.normal(size=6)                      # (v, omega_b)
    s_dot = np.concatenate([u[:3], R @ u[3:]])  # (v, omega_global)
    rigid = 0.5 * (2.0 * u[:3] @ u[:3] + u[3:] @ np.diag([1.0, 2.0, 3.0]) @ u[3:])
    assert np.isclose(0.5 * u @ body_g.mass_matrix() @ u, rigid + 0.5 * s_dot @ A_global @ s_dot)


def test_stabilisation_estimate_scaled_and_excluded_from_kinetic_energy():
    body = make_body(velocity=(0.0, 0.0, 1.0))
    body.set_added_mass_estimate(np.diag([0, 0, 5.0, 0, 0, 0]), scale=4.0)
    assert np.isclose(body.mass_matrix()[2, 2], 2.0 + 20.0)
    assert np.isclose(body.mass_matrix(include_stabilisation=False)[2, 2], 2.0)
    assert np.isclose(body.kinetic_energy(), 0.5 * 2.0)
    with pytest.raises(ValueError, match="C_am"):
        body.set_added_mass_estimate(np.eye(6), scale=-1.0)


def test_point_jacobian_matches_finite_difference():
    body = make_body(orientation=rotations.from_euler(0.2, 0.5, -0.4), position=(1, 2, 3))
    r = np.array([0.3, -0.7, 1.1])
    J = body.point_jacobian(r)
    u = np.array([0.1, -0.2, 0.3, 0.5, -0.4, 0.7])
    h = 1e-7
    moved = body.position + h * u[:3] + rotations.to_matrix(
        rotations.integrate_body_rate(body.orientation, u[3:], h)) @ r
    assert np.allclose((moved - body.point_position(r)) / h, J @ u, atol=1e-6)


def test_generalized_force_moment_in_body_axes():
    q = rotations.from_euler(0, 0, np.pi / 2)
    body = make_body(orientation=q)
    f = body.global_force_to_generalized([1, 0, 0, 0, 0, 2.0])
    assert np.allclose(f, [1, 0, 0, 0, 0, 2.0])          # yaw axis unchanged
    f = body.global_force_to_generalized([0, 0, 0, 1.0, 0, 0])
    assert np.allclose(f[3:], [0, -1.0, 0])               # global x = body -y after 90 deg yaw


def test_critical_damper_coefficient():
    body = RigidBody("c", 3.0, [0.236, 0.236, 0.236], added_mass=np.diag([0, 0, 0, 0.1, 0, 0]))
    damper = DofDamper.from_critical_fraction(body, "roll", 0.275, stiffness=10.0)
    assert np.isclose(damper.coefficient, 2 * 0.275 * np.sqrt(10.0 * 0.336))
    with pytest.raises(ValueError, match="stiffness"):
        DofDamper.from_critical_fraction(body, "roll", 0.275, stiffness=0.0)


def test_linear_spring_force_and_stiffness():
    body = make_body(position=(0, 0, -2.0))
    spring = LinearSpring(GroundPoint((0, 0, 0)), BodyPoint(body, (0, 0, 0.5)), 100.0, rest_length=1.0)
    force_on_ground, K, C = spring.point_forces(0.0)
    assert np.isclose(spring.tension(), 100.0 * 0.5)
    assert np.allclose(force_on_ground, [0, 0, -50.0])    # pulls the ground end towards the body
    assert np.allclose(K, np.diag([50.0 / 1.5, 50.0 / 1.5, 100.0]))
    assert np.allclose(C, 0)


def test_prescribed_motion_velocities():
    motion = lambda t: ((0.1 * np.sin(t), 0, 0), rotations.from_euler(0, 0.2 * t, 0))
    body = make_body(prescribed_motion=motion)
    body._apply_prescribed(0.5)
    assert np.allclose(body.velocity, [0.1 * np.cos(0.5), 0, 0], atol=1e-8)
    assert np.allclose(body.angular_velocity, [0, 0.2, 0], atol=1e-8)


def test_force_about_cog_from_a_pivot_moment():
    body = make_body(position=(1.0, 0.0, -0.5))
    # a vertical force applied at the pivot (0, 0, 0): no moment about the pivot,
    # a moment (p - x) x F about the CoG
    out = body.force_about_cog([0, 0, 10.0, 0, 0, 0], point=(0, 0, 0))
    assert np.allclose(out, [0, 0, 10.0, 0, 10.0, 0])
