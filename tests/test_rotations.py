"""Quaternion and rotation helpers (moorfsi.rotations)."""

import numpy as np
import pytest

from moorfsi import rotations


def test_euler_round_trip_and_matrix_orthonormal():
    rng = np.random.default_rng(1)
    for roll, pitch, yaw in rng.uniform([-3, -1.5, -3], [3, 1.5, 3], size=(20, 3)):
        q = rotations.from_euler(roll, pitch, yaw)
        R = rotations.to_matrix(q)
        assert np.allclose(R @ R.T, np.eye(3), atol=1e-14)
        assert np.isclose(np.linalg.det(R), 1.0)
        assert np.allclose(rotations.to_euler(q), [roll, pitch, yaw], atol=1e-12)


def test_euler_sequence_is_z_y_x():
    roll, pitch, yaw = 0.3, -0.2, 0.7
    c, s = np.cos, np.sin
    Rx = np.array([[1, 0, 0], [0, c(roll), -s(roll)], [0, s(roll), c(roll)]])
    Ry = np.array([[c(pitch), 0, s(pitch)], [0, 1, 0], [-s(pitch), 0, c(pitch)]])
    Rz = np.array([[c(yaw), -s(yaw), 0], [s(yaw), c(yaw), 0], [0, 0, 1]])
    assert np.allclose(rotations.to_matrix(rotations.from_euler(roll, pitch, yaw)), Rz @ Ry @ Rx)
    assert np.allclose(rotations.rotation_matrix(roll, pitch, yaw), Rz @ Ry @ Rx, atol=1e-15)


def test_closed_form_matrix_matches_the_quaternion_path():
    rng = np.random.default_rng(3)
    for roll, pitch, yaw in rng.uniform(-3, 3, size=(20, 3)):
        assert np.allclose(rotations.rotation_matrix(roll, pitch, yaw),
                           rotations.to_matrix(rotations.from_euler(roll, pitch, yaw)), atol=1e-14)


def test_pitch_positive_moves_bow_down():
    # z up, x forward: a positive rotation about +y sends +x towards -z
    R = rotations.to_matrix(rotations.from_euler(0, 0.1, 0))
    assert (R @ [1.0, 0, 0])[2] < 0


def test_product_matches_matrix_product_and_rotation_vector_round_trip():
    rng = np.random.default_rng(2)
    for _ in range(10):
        p = rotations.normalize(rng.normal(size=4))
        q = rotations.normalize(rng.normal(size=4))
        assert np.allclose(rotations.to_matrix(rotations.multiply(p, q)),
                           rotations.to_matrix(p) @ rotations.to_matrix(q))
        v = rng.normal(size=3)
        v *= 2.5 / np.linalg.norm(v)
        assert np.allclose(rotations.to_rotation_vector(rotations.from_rotation_vector(v)), v)


def test_integrate_body_rate_is_exact_for_constant_rate():
    q0 = rotations.from_euler(0.1, 0.2, 0.3)
    omega_b = np.array([0.0, 0.4, 0.0])
    q = q0
    for _ in range(1000):
        q = rotations.integrate_body_rate(q, omega_b, 1e-3)
    expected = rotations.multiply(q0, rotations.from_rotation_vector(omega_b * 1.0))
    assert np.allclose(rotations.to_matrix(q), rotations.to_matrix(expected), atol=1e-12)


def test_skew_is_cross_product():
    a, b = np.array([1.0, -2.0, 0.5]), np.array([0.3, 0.2, -1.0])
    assert np.allclose(rotations.skew(a) @ b, np.cross(a, b))


def test_zero_quaternion_rejected():
    with pytest.raises(ValueError, match="quaternion"):
        rotations.normalize([0, 0, 0, 0])
