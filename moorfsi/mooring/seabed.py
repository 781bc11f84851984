"""Seabed contact for cables: penalty normal force with damping and regularised Coulomb
friction with separate axial and transverse coefficients (METHODS.md section 19).

Per unit length of cable of diameter d, at a point of penetration p > 0 below the plane
and normal velocity v_n:

    f_n = d (k g(p) - c v_n r(p))   (clipped at 0: the seabed only pushes), k in Pa/m, c in Pa s/m
    g(p) = p^2/(2 delta), r(p) = p/delta for p < delta; g = p - delta/2, r = 1 beyond
    f_friction = - f_n (mu_a sat(v_a / v_c) t_a + mu_t sat(v_t / v_c) t_t)

with t_a the cable tangent projected on the seabed, t_t = n x t_a, and sat(x) = clip(x, -1, 1)
(Coulomb friction made linear below the creep velocity v_c, as MoorDyn's ``cv``).  The
kernel evaluates this at the Gauss points of every element.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


@dataclass
class Seabed:
    """Plane seabed at z = -depth, optionally sloped.

    depth: m (> 0).  slope_x, slope_y: dz/dx and dz/dy of the plane (rise per metre), the
    plane passing through (0, 0, -depth).  stiffness: Pa/m.  damping: Pa s/m.
    friction_axial, friction_transverse: Coulomb coefficients (-).  friction_velocity: the
    creep velocity (m/s) below which friction grows linearly with slip.
    contact_smoothing: penetration (m) over which the penalty force is blended in
    quadratically (C1 contact onset, which keeps Newton from cycling at the touchdown);
    default a quarter of the line's static penetration w / (d k).
    """

    depth: float
    stiffness: float = 3.0e6
    damping: float = 0.0
    friction_axial: float = 0.0
    friction_transverse: float = 0.0
    friction_velocity: float = 0.01
    slope_x: float = 0.0
    slope_y: float = 0.0
    contact_smoothing: float | None = None
    point: np.ndarray = field(init=False, repr=False)
    normal: np.ndarray = field(init=False, repr=False)

    def __post_init__(self):
        if not np.isfinite(self.depth) or self.depth <= 0:
            raise ValueError(f"Seabed.depth must be > 0 m, got {self.depth!r}")
        if self.stiffness <= 0:
            raise ValueError(f"Seabed.stiffness must be > 0 Pa/m, got {self.stiffness!r}")
        for name in ("damping", "friction_axial", "friction_transverse"):
            if getattr(self, name) < 0:
                raise ValueError(f"Seabed.{name} must be >= 0, got {getattr(self, name)!r}")
        if self.friction_velocity <= 0:
            raise ValueError(f"Seabed.friction_velocity must be > 0 m/s, got {self.friction_velocity!r}")
        self.point = np.array([0.0, 0.0, -float(self.depth)])
        n = np.array([-self.slope_x, -self.slope_y, 1.0])
        self.normal = n / np.linalg.norm(n)

    def height_at(self, x, y):
        """Seabed elevation z (m) at horizontal positions."""
        return -self.depth + self.slope_x * np.asarray(x) + self.slope_y * np.asarray(y)
