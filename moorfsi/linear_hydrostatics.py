"""Linear hydrostatics of a floating body: one model for the quasi-static mooring
equilibrium (``moorfsi.mooring.system``) and the rigid-body force callback
(``moorfsi.bodies``).

It sits below both packages (it needs only :mod:`moorfsi.rotations` and
:mod:`moorfsi.constants`); ``moorfsi.bodies.hydrostatics`` lists it with the exact
(mesh and cylinder) models.
"""

from __future__ import annotations

import numpy as np

from moorfsi import rotations
from moorfsi.constants import GRAVITY, ROUND_WATER_DENSITY, SEAWATER_DENSITY


class LinearHydrostatics:
    """Linear restoring model ``F = rho g V0 e_z - K (s - s0)`` (global axes).

    ``stiffness`` K is 6x6 (N/m, N, N m/rad) about the body's reference point (the CoG for
    a :class:`~moorfsi.bodies.RigidBody`); its roll and pitch terms (rho g V GM) already
    hold the moment of the weight, so the weight acts at the reference point's vertical.
    ``s - s0`` is the displacement of that point from ``equilibrium_position`` and the
    rotation from ``equilibrium_orientation`` (a quaternion).  Two evaluations, one per use:

    * ``model(body, t)``: the force callback of a rigid body (buoyancy and restoring only,
      the multibody system applies the weight); the rotation is the rotation vector of
      ``q q0^-1``.
    * ``generalised_force(pose)``: the quasi-static equilibrium of a moored body, ``pose``
      the 6-vector (surge, sway, heave, roll, pitch, yaw) in m and rad (small angles:
      Euler angles minus those of ``equilibrium_orientation``); the weight ``mass *
      gravity`` (``mass`` in kg, 0 by default) is included, acting down.
    """

    def __init__(self, stiffness, equilibrium_position=(0.0, 0.0, 0.0), displaced_volume=0.0,
                 equilibrium_orientation=rotations.IDENTITY, density=ROUND_WATER_DENSITY,
                 gravity=GRAVITY, mass=0.0):
        self.stiffness = np.asarray(stiffness, dtype=float)
        if self.stiffness.shape != (6, 6):
            raise ValueError(f"stiffness must be 6x6, got shape {self.stiffness.shape}")
        self.equilibrium_position = np.asarray(equilibrium_position, dtype=float)
        self.equilibrium_orientation = rotations.normalize(equilibrium_orientation)
        self.displaced_volume = float(displaced_volume)
        #: rho g V0 (N), acting up
        self.buoyancy = density * gravity * float(displaced_volume)
        self.density, self.gravity = float(density), float(gravity)
        self.mass = float(mass)

    @classmethod
    def from_waterplane(cls, waterplane_area, waterplane_inertia_x, waterplane_inertia_y,
                        displaced_volume, centre_of_buoyancy_z, centre_of_gravity_z,
                        equilibrium_position, waterplane_centroid=(0.0, 0.0),
                        density=ROUND_WATER_DENSITY, gravity=GRAVITY, **kwargs):
        """Stiffness from waterplane data (m^2, m^4 about the waterplane centroid, m^3, m).

        K33 = rho g A, K44 = rho g (I_x + V (z_B - z_G)), K55 = rho g (I_y + V (z_B - z_G)),
        K35 = K53 = -rho g A x_f, K34 = K43 = rho g A y_f, with (x_f, y_f) the waterplane
        centroid relative to the CoG (I_x, I_y then taken about the CoG's vertical).
        ``kwargs`` (``equilibrium_orientation``, ``mass``) go to the constructor.
        """
        rg = density * gravity
        x_f, y_f = waterplane_centroid
        K = np.zeros((6, 6))
        K[2, 2] = rg * waterplane_area
        lever = displaced_volume * (centre_of_buoyancy_z - centre_of_gravity_z)
        K[3, 3] = rg * (waterplane_inertia_x + waterplane_area * y_f ** 2 + lever)
        K[4, 4] = rg * (waterplane_inertia_y + waterplane_area * x_f ** 2 + lever)
        K[2, 4] = K[4, 2] = -rg * waterplane_area * x_f
        K[2, 3] = K[3, 2] = rg * waterplane_area * y_f
        return cls(K, equilibrium_position, displaced_volume, density=density, gravity=gravity,
                   **kwargs)

    @classmethod
    def from_metacentric_heights(cls, displaced_volume, waterplane_area, metacentric_height_roll,
                                 metacentric_height_pitch, mass=0.0, density=SEAWATER_DENSITY,
                                 gravity=GRAVITY, **kwargs):
        """Diagonal stiffness from the displaced volume (m^3), waterplane area (m^2) and
        GM values (m): K33 = rho g A, K44 = rho g V GM_roll, K55 = rho g V GM_pitch.
        ``mass`` (kg) is the body's, for :meth:`generalised_force`; ``kwargs``
        (``equilibrium_position``, ``equilibrium_orientation``) go to the constructor."""
        rho_g = density * gravity
        K = np.zeros((6, 6))
        K[2, 2] = rho_g * waterplane_area
        K[3, 3] = rho_g * displaced_volume * metacentric_height_roll
        K[4, 4] = rho_g * displaced_volume * metacentric_height_pitch
        return cls(K, displaced_volume=displaced_volume, density=density, gravity=gravity,
                   mass=mass, **kwargs)

    # ------------------------------------------------------------ rigid-body callback
    def displacement(self, body):
        """s - s0 of a rigid body: CoG displacement and rotation vector of q q0^-1."""
        rotation = rotations.to_rotation_vector(
            rotations.multiply(body.orientation, rotations.conjugate(self.equilibrium_orientation)))
        return np.concatenate([body.position - self.equilibrium_position, rotation])

    def __call__(self, body, t=0.0):
        force = -self.stiffness @ self.displacement(body)
        force[2] += self.buoyancy
        return force

    def potential_energy(self, body) -> float:
        s = self.displacement(body)
        return 0.5 * s @ self.stiffness @ s - self.buoyancy * s[2]

    # ------------------------------------------------------------ quasi-static pose
    def generalised_force(self, pose) -> np.ndarray:
        """Hydrostatic force and weight (N, N m) at ``pose`` (6,)."""
        pose = np.asarray(pose, dtype=float)
        s = pose - np.concatenate([self.equilibrium_position,
                                   rotations.to_euler(self.equilibrium_orientation)])
        force = -self.stiffness @ s
        force[2] += self.buoyancy - self.mass * self.gravity
        return force
