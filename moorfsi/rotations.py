"""Rotations and the pose convention: unit quaternions, Euler angles, rotation matrices.

The one rotations module of the package (below ``moorfsi.mooring`` and ``moorfsi.bodies``,
which both use it).  Quaternions are stored scalar first, ``q = (w, x, y, z)``, and always
rotate a vector from the body frame to the global frame: ``x_global = R(q) @ x_body``.
Euler angles are the intrinsic roll (about x), pitch (about y), yaw (about z) sequence of
thesis III.66-68, ``R = Rz(yaw) @ Ry(pitch) @ Rx(roll)`` (z-y'-x'').  A pose is the
6-vector ``(surge, sway, heave, roll, pitch, yaw)`` (m, rad) named by ``DOF_NAMES``.
"""

from __future__ import annotations

import math

import numpy as np

#: names of the six rigid-body DOFs, in pose order (translations m, rotations rad)
DOF_NAMES = ("surge", "sway", "heave", "roll", "pitch", "yaw")

IDENTITY = np.array([1.0, 0.0, 0.0, 0.0])


def rotation_matrix(roll: float, pitch: float, yaw: float) -> np.ndarray:
    """3x3 ``Rz(yaw) @ Ry(pitch) @ Rx(roll)``: body-frame vectors into the global frame
    (angles in rad); the closed form of ``to_matrix(from_euler(roll, pitch, yaw))``."""
    cr, sr = math.cos(roll), math.sin(roll)
    cp, sp = math.cos(pitch), math.sin(pitch)
    cy, sy = math.cos(yaw), math.sin(yaw)
    return np.array([
        [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
        [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
        [-sp, cp * sr, cp * cr],
    ])


def normalize(q):
    """Return ``q / |q|``; raise for a zero quaternion."""
    q = np.asarray(q, dtype=float)
    norm = np.linalg.norm(q)
    if not np.isfinite(norm) or norm == 0.0:
        raise ValueError(f"quaternion {q!r} has zero or non-finite norm")
    return q / norm


def multiply(p, q):
    """Hamilton product ``p * q`` (apply q first, then p)."""
    pw, px, py, pz = p
    qw, qx, qy, qz = q
    return np.array([
        pw * qw - px * qx - py * qy - pz * qz,
        pw * qx + px * qw + py * qz - pz * qy,
        pw * qy - px * qz + py * qw + pz * qx,
        pw * qz + px * qy - py * qx + pz * qw,
    ])


def conjugate(q):
    return np.array([q[0], -q[1], -q[2], -q[3]])


def to_matrix(q):
    """3x3 rotation matrix of a unit quaternion."""
    w, x, y, z = q
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
    ])


def from_rotation_vector(rotation_vector):
    """Quaternion of a rotation by ``|v|`` radians about ``v / |v|``."""
    v = np.asarray(rotation_vector, dtype=float)
    angle = np.linalg.norm(v)
    if angle < 1e-12:
        # second-order accurate near zero, exactly normalised
        return normalize(np.array([1.0, 0.5 * v[0], 0.5 * v[1], 0.5 * v[2]]))
    axis = v / angle
    return np.concatenate([[np.cos(0.5 * angle)], np.sin(0.5 * angle) * axis])


def to_rotation_vector(q):
    """Rotation vector (axis times angle, angle in [0, pi]) of a unit quaternion."""
    q = normalize(q)
    if q[0] < 0:
        q = -q
    s = np.linalg.norm(q[1:])
    if s < 1e-12:
        return 2.0 * q[1:]
    return 2.0 * np.arctan2(s, q[0]) * q[1:] / s


def from_euler(roll, pitch, yaw):
    """Quaternion of ``Rz(yaw) @ Ry(pitch) @ Rx(roll)`` (angles in radians)."""
    qx = np.array([np.cos(roll / 2), np.sin(roll / 2), 0.0, 0.0])
    qy = np.array([np.cos(pitch / 2), 0.0, np.sin(pitch / 2), 0.0])
    qz = np.array([np.cos(yaw / 2), 0.0, 0.0, np.sin(yaw / 2)])
    return multiply(qz, multiply(qy, qx))


def to_euler(q):
    """(roll, pitch, yaw) in radians of a unit quaternion, pitch in [-pi/2, pi/2]."""
    R = to_matrix(q)
    pitch = np.arcsin(np.clip(-R[2, 0], -1.0, 1.0))
    roll = np.arctan2(R[2, 1], R[2, 2])
    yaw = np.arctan2(R[1, 0], R[0, 0])
    return np.array([roll, pitch, yaw])


def skew(v):
    """Cross-product matrix: ``skew(a) @ b == np.cross(a, b)``."""
    return np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])


def integrate_body_rate(q, angular_velocity_body, dt):
    """Quaternion after turning for ``dt`` at the constant body-frame rate ``omega_b``.

    ``q(t + dt) = q(t) * exp(dt omega_b / 2)``, exact for a constant body rate.
    """
    return normalize(multiply(q, from_rotation_vector(np.asarray(angular_velocity_body) * dt)))
