"""The multibody sections of a case file: ``[[bodies]]``, ``[[joints]]``, ``[[springs]]``,
``[[dampers]]`` (pydantic); ``moorfsi.build.bodies.build_multibody`` builds the system.

Units SI, z up, still water at z = 0.  Every point (CoG, pivot, joint and spring points,
the fairleads and anchors of ``[[mooring.lines]]``) is in **global axes at the bodies'
given poses** (``centre_of_gravity`` and ``orientation``, before ``initial_offset``).

The root Case model inherits :class:`MultibodySections`; its validator checks the cross
references (body names of joints, springs, dampers and lines) and that ``[[bodies]]`` is
not mixed with the single ``[body]`` table.
"""

from __future__ import annotations

from typing import Annotated, Literal

import numpy as np
from pydantic import Field, model_validator

from moorfsi.case.types import (DOF, FiniteFloat, NonNegativeFloat, PositiveFloat, Strict,
                                Vector3, Vector6)

ALL_DOFS = ["surge", "sway", "heave", "roll", "pitch", "yaw"]


class BoxShape(Strict):
    """A box of ``length`` (body x) x ``width`` (y) x ``height`` (z) m, its centre at
    ``centre`` (m, body axes, relative to the CoG): exact buoyancy in any pose."""

    length: PositiveFloat
    width: PositiveFloat
    height: PositiveFloat
    centre: Vector3 = Field(default_factory=lambda: [0.0, 0.0, 0.0])


class BodyHydrostatics(Strict):
    """Either the linear model of ``[body.hydrostatics]`` (``displaced_volume`` (m^3) at the
    given pose with ``waterplane_area`` (m^2) and the metacentric heights (m), or the 6x6
    ``stiffness`` about the CoG, row-major) or the exact ``box``."""

    displaced_volume: PositiveFloat | None = None
    waterplane_area: PositiveFloat | None = None
    metacentric_height_roll: FiniteFloat | None = None
    metacentric_height_pitch: FiniteFloat | None = None
    stiffness: Annotated[list[FiniteFloat], Field(min_length=36, max_length=36)] | None = None
    box: BoxShape | None = None

    @model_validator(mode="after")
    def _one_model(self):
        linear = [k for k in ("displaced_volume", "waterplane_area", "metacentric_height_roll",
                              "metacentric_height_pitch", "stiffness")
                  if getattr(self, k) is not None]
        if self.box is not None:
            if linear:
                raise ValueError(f"give box (exact) or the linear keys, not both: remove "
                                 f"{', '.join(linear)}")
            return self
        if self.displaced_volume is None:
            raise ValueError("give box = {length, width, height} or displaced_volume with "
                             "stiffness or waterplane_area and both metacentric heights")
        if self.stiffness is None:
            missing = [k for k in ("waterplane_area", "metacentric_height_roll",
                                   "metacentric_height_pitch") if getattr(self, k) is None]
            if missing:
                raise ValueError(f"give stiffness (36 values) or all of {', '.join(missing)}")
        return self


class BodySpec(Strict):
    """One rigid body of ``[[bodies]]``.

    ``centre_of_gravity`` (or its synonym ``position``): the CoG (m, global) at the given
    pose; ``orientation``: roll, pitch, yaw (rad, ``R = Rz Ry Rx``); ``inertia``: 3
    principal values or a 3x3 tensor about the CoG in body axes (kg m^2); ``pivot``: the
    point (global) where locked translations apply, and about which ``initial_offset``
    rotates the body (default the CoG); ``initial_offset``: surge, sway, heave (m), roll,
    pitch, yaw (rad) added to the pose at the release; ``velocity``, ``angular_velocity``:
    initial CoG velocity (m/s) and angular velocity (rad/s), global axes; ``damping``:
    linear damping per DOF (N s/m, N m s/rad); ``external_force``: a constant force and
    moment about the CoG (N, N m, global axes)."""

    name: Annotated[str, Field(min_length=1)]
    mass: PositiveFloat
    inertia: Vector3 | Annotated[list[Vector3], Field(min_length=3, max_length=3)]
    centre_of_gravity: Vector3 | None = None
    position: Vector3 | None = None
    orientation: Vector3 = Field(default_factory=lambda: [0.0, 0.0, 0.0])
    free_dofs: list[DOF] = Field(default_factory=lambda: list(ALL_DOFS))
    pivot: Vector3 | None = None
    initial_offset: Vector6 = Field(default_factory=lambda: [0.0] * 6)
    velocity: Vector3 = Field(default_factory=lambda: [0.0, 0.0, 0.0])
    angular_velocity: Vector3 = Field(default_factory=lambda: [0.0, 0.0, 0.0])
    damping: Annotated[list[NonNegativeFloat], Field(min_length=6, max_length=6)] | None = None
    external_force: Vector6 = Field(default_factory=lambda: [0.0] * 6)
    hydrostatics: BodyHydrostatics | None = None

    @model_validator(mode="after")
    def _sane(self):
        if (self.centre_of_gravity is None) == (self.position is None):
            raise ValueError(f"body {self.name!r}: give centre_of_gravity (the CoG, m, global) "
                             "or its synonym position, exactly one of them")
        tensor = np.array(self.inertia, dtype=float)
        tensor = np.diag(tensor) if tensor.ndim == 1 else tensor
        if not np.allclose(tensor, tensor.T) or np.any(np.linalg.eigvalsh(tensor) <= 0):
            raise ValueError(f"body {self.name!r}: inertia = {self.inertia} must be symmetric "
                             "positive definite (kg m^2)")
        for i, dof in enumerate(ALL_DOFS[:3]):
            if dof not in self.free_dofs and self.initial_offset[i] != 0.0:
                raise ValueError(f"body {self.name!r}: initial_offset moves the locked DOF "
                                 f"{dof!r} by {self.initial_offset[i]}; locked translations "
                                 "hold the pivot where it is given")
        return self

    @property
    def cog(self) -> list[float]:
        return self.centre_of_gravity if self.centre_of_gravity is not None else self.position


class JointSpec(Strict):
    """A joint of ``body_a`` to ``body_b`` (omitted: the ground) at ``point`` (m, global):
    ``type = "spherical"`` (the points coincide) or ``"hinge"`` (and the relative rotation
    is about ``axis`` only, global axes at the given poses)."""

    name: Annotated[str, Field(min_length=1)] | None = None
    type: Literal["hinge", "spherical"]
    body_a: Annotated[str, Field(min_length=1)]
    body_b: Annotated[str, Field(min_length=1)] | None = None
    point: Vector3
    axis: Vector3 | None = None

    @model_validator(mode="after")
    def _axis(self):
        if self.type == "hinge" and (self.axis is None or not any(self.axis)):
            raise ValueError(f"a hinge needs a non-zero axis (3 values, global), got {self.axis}")
        if self.type == "spherical" and self.axis is not None:
            raise ValueError("a spherical joint has no axis; remove it or use type = 'hinge'")
        return self


class SpringSpec(Strict):
    """An axial spring-damper from ``point_a`` (on ``body_a``; omitted: the ground) to
    ``point_b`` (on ``body_b``): ``stiffness`` (N/m), ``damping`` (N s/m), ``rest_length``
    (m, default the distance at the given poses)."""

    name: Annotated[str, Field(min_length=1)] | None = None
    body_a: Annotated[str, Field(min_length=1)] | None = None
    point_a: Vector3
    body_b: Annotated[str, Field(min_length=1)] | None = None
    point_b: Vector3
    stiffness: NonNegativeFloat
    damping: NonNegativeFloat = 0.0
    rest_length: NonNegativeFloat | None = None

    @model_validator(mode="after")
    def _ends(self):
        if self.body_a is None and self.body_b is None:
            raise ValueError("a spring needs a body at one end at least (body_a or body_b)")
        if np.linalg.norm(np.subtract(self.point_b, self.point_a)) < 1e-9:
            raise ValueError(f"point_a = point_b = {self.point_a}: the spring direction is "
                             "undefined")
        return self


class DamperSpec(Strict):
    """A linear damper on one DOF of ``body``: ``coefficient`` (N s/m, N m s/rad), or
    ``critical_fraction`` of critical damping with the DOF's restoring ``stiffness``
    (N/m, N m/rad): ``c = 2 fraction sqrt(k M)``."""

    body: Annotated[str, Field(min_length=1)]
    dof: DOF
    coefficient: NonNegativeFloat | None = None
    critical_fraction: NonNegativeFloat | None = None
    stiffness: PositiveFloat | None = None

    @model_validator(mode="after")
    def _one(self):
        if (self.coefficient is None) == (self.critical_fraction is None):
            raise ValueError("give coefficient or critical_fraction (with stiffness), exactly one")
        if self.critical_fraction is not None and self.stiffness is None:
            raise ValueError("critical_fraction needs the DOF's restoring stiffness")
        if self.coefficient is not None and self.stiffness is not None:
            raise ValueError("stiffness goes with critical_fraction only; remove it")
        return self


def _allowed(names) -> str:
    return ", ".join(repr(n) for n in names)


class MultibodySections(Strict):
    """The root-level multibody keys of a case (inherited by ``Case``)."""

    bodies: Annotated[list[BodySpec], Field(min_length=1)] | None = None
    joints: list[JointSpec] = Field(default_factory=list)
    springs: list[SpringSpec] = Field(default_factory=list)
    dampers: list[DamperSpec] = Field(default_factory=list)

    def body_names(self) -> list[str]:
        return [b.name for b in self.bodies or ()]

    def line_bodies(self, line) -> tuple[str, str | None]:
        """(fairlead body, anchor body or None = ground) of a ``[[mooring.lines]]`` entry."""
        return line.body or self.bodies[0].name, line.anchor_body

    @model_validator(mode="after")
    def _references(self):
        problems = []
        mooring = getattr(self, "mooring", None)
        lines = mooring.lines if mooring is not None else []
        if not self.bodies:
            for key in ("joints", "springs", "dampers"):
                if getattr(self, key):
                    problems.append(f"{key}: [[{key}]] join bodies of [[bodies]]; the case has "
                                    "none (the single [body] has free_dofs, pivot and damping)")
            fluid = getattr(self, "fluid", None)
            fluid_bodies = fluid is not None and bool(fluid.bodies)
            for i, line in enumerate(lines):
                for key in ("body", "anchor_body"):
                    if fluid_bodies:
                        continue    # [[fluid.bodies]]: checked by the Case (moored fluid bodies)
                    if getattr(line, key) is not None:
                        problems.append(f"mooring.lines.{i}.{key} = {getattr(line, key)!r}: "
                                        "names a body of [[bodies]]; the case has none")
            if problems:
                raise ValueError("\n".join(problems))
            return self
        if "body" in self.model_fields_set:
            problems.append("body: give either the single [body] table or the [[bodies]] list, "
                            "not both")
        names = self.body_names()
        duplicates = sorted({n for n in names if names.count(n) > 1})
        if duplicates:
            problems.append(f"bodies.name = {', '.join(map(repr, duplicates))}: duplicate body "
                            "names; each body needs its own name")
        known = set(names)

        def check(where, value, ground_allowed):
            if value is None:
                return
            if value not in known:
                problems.append(f"{where} = {value!r}: unknown body; allowed: {_allowed(names)}"
                                + (" (or omit it for the ground)" if ground_allowed else ""))

        for i, joint in enumerate(self.joints):
            check(f"joints.{i}.body_a", joint.body_a, False)
            check(f"joints.{i}.body_b", joint.body_b, True)
            if joint.body_b == joint.body_a:
                problems.append(f"joints.{i}.body_b = {joint.body_b!r}: a joint of a body to "
                                f"itself; allowed: another of {_allowed(names)}, or omit "
                                "body_b for the ground")
        for i, spring in enumerate(self.springs):
            check(f"springs.{i}.body_a", spring.body_a, True)
            check(f"springs.{i}.body_b", spring.body_b, True)
        for i, damper in enumerate(self.dampers):
            check(f"dampers.{i}.body", damper.body, False)
        for i, line in enumerate(lines):
            if line.body is None and len(names) > 1:
                problems.append(f"mooring.lines.{i}.body: required with several [[bodies]] "
                                f"(the fairlead's body); allowed: {_allowed(names)}")
            check(f"mooring.lines.{i}.body", line.body, False)
            check(f"mooring.lines.{i}.anchor_body", line.anchor_body, True)
            if line.anchor_body is not None and line.anchor_body == self.line_bodies(line)[0]:
                problems.append(f"mooring.lines.{i}.anchor_body = {line.anchor_body!r}: the "
                                "line would join its fairlead's body to itself; allowed: "
                                f"another of {_allowed(names)}, or omit it for an anchor")
        kind = getattr(self, "kind", None)
        if kind not in (None, "moored-body"):
            problems.append(f"kind = {kind!r}: a case with [[bodies]] runs as kind = "
                            "'moored-body' (or omit kind)")
        if getattr(self, "dynamics", None) is None:
            problems.append("bodies: [[bodies]] are stepped in time; add a [dynamics] table "
                            "(duration, time_step, element_length)")
        elif self.dynamics.motion is not None:
            problems.append("dynamics.motion: prescribed motion moves the single [body]; "
                            "[[bodies]] move freely under their loads")
        if problems:
            raise ValueError("\n".join(problems))
        return self
