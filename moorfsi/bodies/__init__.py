"""Rigid bodies, the multibody system and simple force models (thesis III.3, IV.2.3, IV.4.1).

``RigidBody`` (6x6 mass incl. added mass, DOF mask, pivot), force elements
(``LinearSpring``, ``DofDamper``), joints (``PointJoint``, ``HingeJoint``), the implicit
``MultibodySystem`` with the component protocol for cables (``CableComponent``: an ANCF
``moorfsi.mooring.cable.Cable`` as a component), and hydrostatics.  Rotations
live in :mod:`moorfsi.rotations`; ``from moorfsi.bodies import rotations`` gives that same
module, for existing code.
"""

from moorfsi import rotations  # noqa: F401  (the one rotations module, see the docstring)
from moorfsi.bodies.rigid_body import (DOF_NAMES, BodyPoint, ComponentPoint, DofDamper,
                                       ExternalForce, GroundPoint, LinearSpring, RigidBody)
from moorfsi.bodies.multibody import HingeJoint, MultibodySystem, PointJoint
from moorfsi.bodies.cable_component import CableComponent

__all__ = ["DOF_NAMES", "BodyPoint", "ComponentPoint", "DofDamper", "ExternalForce",
           "GroundPoint", "LinearSpring", "RigidBody", "HingeJoint", "MultibodySystem",
           "PointJoint", "CableComponent"]
