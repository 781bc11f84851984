"""Quadratic (Morison) drag on the slender members of a body, the viscous load that
linear potential flow leaves out.

A member is a cylinder from ``end_a`` to ``end_b`` (m, global axes at the rest pose) of
``diameter`` (m) with a normal drag coefficient ``cd``; it is cut into strips, and each
submerged strip centre gets
``f = 1/2 rho cd D ds |u_n| u_n`` with ``u_n`` the component normal to the member of the
relative velocity (the incident wave's, from ``moorfsi.waves``, minus the strip's).  The
load is returned as a force and a moment about the CoG (global axes), the convention of
a ``RigidBody`` force callback.

Submerged means below the still-water level z = 0 at the current pose (``wetting =
"still-water"``) or below the incident wave's elevation there (``"wave-surface"``): then
the strips of a column piercing the surface are wetted up to the crest and dry in the
trough, and the drag of the splash zone has a mean along the waves, the viscous drift
force (for a fixed column in a linear deep-water wave of amplitude a,
``(2 / (3 pi)) rho cd D omega^2 a^3``), which the still-water rule leaves out.  Above z = 0
the velocity is the wave theory's own (Fenton's stream function holds up to the surface;
an Airy wave's is its exponential profile continued).
"""

from __future__ import annotations

import math

import numpy as np


class MemberDrag:
    def __init__(self, members, body_position, body_rotation, density: float, wave=None,
                 strip_length: float = 0.05, wetting: str = "still-water"):
        """``members``: iterable of ``(end_a, end_b, diameter, cd)``; ``body_position``
        (CoG, m) and ``body_rotation`` (3x3) at the rest pose, to fix the strips in body
        axes."""
        points, axes, factors = [], [], []
        R0 = np.asarray(body_rotation, float)
        for end_a, end_b, diameter, cd in members:
            a, b = np.asarray(end_a, float), np.asarray(end_b, float)
            length = float(np.linalg.norm(b - a))
            if length == 0:
                raise ValueError(f"member from {end_a} to {end_b} has zero length")
            n = max(1, int(math.ceil(length / strip_length)))
            s = (np.arange(n) + 0.5) / n
            for centre in a[None, :] + s[:, None] * (b - a)[None, :]:
                points.append(R0.T @ (centre - np.asarray(body_position, float)))
                axes.append(R0.T @ ((b - a) / length))
                factors.append(0.5 * density * cd * diameter * length / n)
        self.points = np.array(points).reshape(-1, 3)      # body axes, from the CoG
        self.axes = np.array(axes).reshape(-1, 3)
        self.factors = np.array(factors)
        self.wave = wave
        if wetting not in ("still-water", "wave-surface"):
            raise ValueError(f"wetting must be 'still-water' or 'wave-surface', got {wetting!r}")
        self.wetting = wetting

    def __call__(self, body, t):
        if not len(self.factors):
            return np.zeros(6)
        R = body.rotation()
        arms = self.points @ R.T                              # global lever arms
        where = body.position + arms
        axes = self.axes @ R.T
        velocity = body.velocity + np.cross(body.angular_velocity, arms)
        if self.wetting == "wave-surface" and self.wave is not None:
            surface = self.wave.elevation(where[:, 0], where[:, 1], np.full(len(where), t))
        else:
            surface = 0.0
        wet = where[:, 2] < surface
        fluid = np.zeros_like(where)
        if self.wave is not None and np.any(wet):
            x, y, z = where[wet].T
            fluid[wet] = self.wave.velocity(x, y, z, np.full(x.size, t))
        relative = fluid - velocity
        normal = relative - np.sum(relative * axes, axis=1)[:, None] * axes
        speed = np.linalg.norm(normal, axis=1)
        force = (self.factors * wet * speed)[:, None] * normal
        return np.concatenate([force.sum(axis=0), np.cross(arms, force).sum(axis=0)])
