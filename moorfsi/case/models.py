"""Pydantic models of the case file.  Every key is checked; unknown keys are errors.

Units are SI throughout: m, kg, s, N.  z is up, still water at z = 0, seabed at -depth.
"""

from __future__ import annotations

import math
from typing import Annotated, Literal

from pydantic import Discriminator, Field, Tag, model_validator

from moorfsi.case.bodies import MultibodySections
from moorfsi.case.fluid import Fluid
from moorfsi.case.potential import Potential
from moorfsi.case.types import (DOF, Count, Depth, FiniteFloat, Flag, Gravity,  # noqa: F401
                                Length, LiquidDensity, Mass, NonNegativeFloat, Number,
                                PositiveFloat, Strict, Vector3, Vector6)
from moorfsi.case.waves import WavesSection
from moorfsi.constants import GRAVITY, SEAWATER_DENSITY


class Environment(Strict):
    """Water depth (m), gravity (m/s^2) and water density (kg/m^3, sea water by default)."""

    depth: Depth = 200.0
    gravity: Gravity = GRAVITY
    water_density: LiquidDensity = SEAWATER_DENSITY


class LineTypeSpec(Strict):
    """A ``[[mooring.line_types]]`` entry: a line material (the schema; the physics
    object built from it is :class:`moorfsi.mooring.cable.LineType`).  Give either ``submerged_weight`` (N/m, negative = buoyant) or
    ``mass_per_length`` (kg/m in air) with the volume-equivalent ``diameter`` (m), from
    which the submerged weight is (m - rho_w pi d^2/4) g."""

    name: Annotated[str, Field(min_length=1)]
    EA: PositiveFloat
    submerged_weight: FiniteFloat | None = None
    mass_per_length: PositiveFloat | None = None
    diameter: PositiveFloat | None = None
    max_strain: Number(0, 1.0, low_open=True) = 0.2
    # dynamics only (ANCF cables, [dynamics]): Morison coefficients, internal damping, bending
    cd_normal: NonNegativeFloat = 0.0
    cd_tangential: NonNegativeFloat = 0.0
    ca_normal: NonNegativeFloat = 0.0
    ca_tangential: NonNegativeFloat = 0.0
    internal_damping: NonNegativeFloat = 0.0
    EI: NonNegativeFloat = 0.0

    @model_validator(mode="after")
    def _weight_given_once(self):
        if self.submerged_weight is None and self.mass_per_length is None:
            raise ValueError(f"line type {self.name!r}: give submerged_weight (N/m) or "
                             "mass_per_length (kg/m) with diameter (m)")
        if self.submerged_weight is not None and self.mass_per_length is not None:
            raise ValueError(f"line type {self.name!r}: give submerged_weight or "
                             "mass_per_length, not both")
        if self.mass_per_length is not None and self.diameter is None:
            raise ValueError(f"line type {self.name!r}: mass_per_length needs the "
                             "volume-equivalent diameter (m) to compute buoyancy")
        return self

    def weight_in_water(self, environment: Environment) -> float:
        """Submerged weight per unit length (N/m)."""
        if self.submerged_weight is not None:
            return self.submerged_weight
        displaced = environment.water_density * math.pi * self.diameter**2 / 4.0
        return (self.mass_per_length - displaced) * environment.gravity


class SegmentSpec(Strict):
    """A length (m) of one line type.  Segments are listed from anchor to fairlead."""

    type: Annotated[str, Field(min_length=1)]
    length: Length


class LineSpec(Strict):
    """A mooring line: anchor in the global frame (m), fairlead in the body frame (m,
    relative to the body reference point, at zero pose), segments anchor -> fairlead."""

    name: Annotated[str, Field(min_length=1)]
    anchor: Vector3
    fairlead: Vector3
    segments: Annotated[list[SegmentSpec], Field(min_length=1)]
    # with [[bodies]] (points global at the given poses): the fairlead's body (default the
    # only one) and, for a line between two bodies, the anchor end's body (default ground)
    body: Annotated[str, Field(min_length=1)] | None = None
    anchor_body: Annotated[str, Field(min_length=1)] | None = None
    # line failure, in runs with moored bodies ([body], [[bodies]], [fluid.bodies]): the
    # connection at ``failure_end`` lets go when its tension exceeds ``breaking_load`` (N)
    # or at ``failure_time`` (s), whichever comes first; the line stays in the run with
    # that end free (its weight, drag and seabed contact), its pull on the body gone
    breaking_load: PositiveFloat | None = None
    failure_time: NonNegativeFloat | None = None
    failure_end: Literal["fairlead", "anchor"] = "fairlead"

    @model_validator(mode="after")
    def _failure_end_needs_a_criterion(self):
        if "failure_end" in self.model_fields_set and self.breaking_load is None and self.failure_time is None:
            raise ValueError(f"line {self.name!r}: failure_end = {self.failure_end!r} has no effect "
                             "without breaking_load (N) or failure_time (s)")
        return self

    @property
    def can_fail(self) -> bool:
        return self.breaking_load is not None or self.failure_time is not None


class Mooring(Strict):
    seabed_friction: NonNegativeFloat = 0.0
    #: the water the lines' Morison loads (drag, added mass, Froude-Krylov) see: "waves",
    #: the kinematics of the case's [waves] at the nodes (none above the wave's surface;
    #: in a CFD run the CFD's own where a node is in the tank's water, the wave theory
    #: outside the tank), or "still", water at rest (as MoorDyn without wave kinematics)
    line_kinematics: Literal["waves", "still"] = "waves"
    line_types: Annotated[list[LineTypeSpec], Field(min_length=1)]
    lines: Annotated[list[LineSpec], Field(min_length=1)]


class Sweep(Strict):
    """A range of offsets (m): start, stop (inclusive) and step."""

    start: FiniteFloat
    stop: FiniteFloat
    step: PositiveFloat

    @model_validator(mode="after")
    def _sane(self):
        count = abs(self.stop - self.start) / self.step
        if count > 1e6:
            raise ValueError(f"sweep from {self.start} to {self.stop} by {self.step} has "
                             f"{count:.0f} points; at most 1e6 allowed")
        return self


class Hydrostatics(Strict):
    """Linear hydrostatics of the body: displaced volume (m^3) at zero pose, and either the
    6x6 restoring matrix (N/m, N/rad, N m/rad; row-major, 36 values) or the waterplane
    data from which heave/roll/pitch terms are built."""

    displaced_volume: PositiveFloat
    waterplane_area: PositiveFloat | None = None
    metacentric_height_roll: FiniteFloat | None = None
    metacentric_height_pitch: FiniteFloat | None = None
    stiffness: Annotated[list[FiniteFloat], Field(min_length=36, max_length=36)] | None = None


class Body(Strict):
    """The floating body carrying the fairleads.  ``pose`` = surge, sway, heave (m),
    roll, pitch, yaw (rad) of the reference point, where the statics are evaluated."""

    pose: Vector6 = Field(default_factory=lambda: [0.0] * 6)
    mass: Mass | None = None
    hydrostatics: Hydrostatics | None = None
    external_force: Vector6 = Field(default_factory=lambda: [0.0] * 6)
    # a free body in [dynamics] (moored rigid body): inertia about the CoG in body axes
    # (kg m^2), the CoG in the body frame (m, from the reference point), free DOFs, the
    # release offset from ``pose`` (m, rad) and linear damping per DOF (N s/m, N m s/rad)
    inertia: Annotated[list[PositiveFloat], Field(min_length=3, max_length=3)] | None = None
    centre_of_gravity: Vector3 = Field(default_factory=lambda: [0.0, 0.0, 0.0])
    free_dofs: list[DOF] = Field(default_factory=lambda: ["surge", "sway", "heave", "roll",
                                                           "pitch", "yaw"])
    initial_offset: Vector6 = Field(default_factory=lambda: [0.0] * 6)
    damping: Annotated[list[NonNegativeFloat], Field(min_length=6, max_length=6)] | None = None


class Statics(Strict):
    """What ``moorfsi run`` computes for a mooring case."""

    surge_sweep: Sweep | None = None
    solve_equilibrium: Flag = False
    profile_points: Count(2, 100000) = 50


class Motion(Strict):
    """Prescribed sinusoidal body motion on one DOF, amplitude sin(2 pi t / period + phase):
    amplitude (m or rad), period (s), phase (rad, default 0), switched on over
    ``ramp_time`` (s, default one period) by a half-cosine ramp.  ``[dynamics] motion`` is
    one such table, or a list of them (``[[dynamics.motion]]``: several DOFs, or several
    periods on one DOF, added together)."""

    dof: DOF = "surge"
    amplitude: FiniteFloat
    period: PositiveFloat
    phase: FiniteFloat = 0.0
    ramp_time: NonNegativeFloat | None = None


#: ``motion = {...}`` (one table) or ``[[dynamics.motion]]`` (a list), told apart by the
#: input's type so that an error names only the form that was written; the tags carry "["
#: so the error formatter leaves them out of the key path (moorfsi.case.loader)
OneOrMoreMotions = Annotated[
    Annotated[Motion, Tag("table[Motion]")] | Annotated[list[Motion], Tag("list[Motion]")],
    Discriminator(lambda value: "list[Motion]" if isinstance(value, list) else "table[Motion]")]


class Dynamics(Strict):
    """ANCF mooring dynamics with the fairleads moved by the body motion.

    duration and time_step in s; element_length (m): each segment gets
    ceil(length / element_length) elements; ``motion``: one ``Motion`` or a list of them;
    seabed contact stiffness (Pa/m) and damping (Pa s/m); outputs every
    ``output_interval`` s."""

    duration: PositiveFloat
    time_step: PositiveFloat
    element_length: PositiveFloat
    motion: OneOrMoreMotions | None = None
    seabed_stiffness: PositiveFloat = 3.0e6
    seabed_damping: NonNegativeFloat = 0.0
    output_interval: PositiveFloat | None = None

    @model_validator(mode="after")
    def _steps(self):
        steps = self.duration / self.time_step
        if steps > 1e7:
            raise ValueError(f"dynamics: {steps:.3g} steps (duration / time_step); at most 1e7")
        return self


class Output(Strict):
    """Checkpoints of time-stepped runs: every ``checkpoint_every`` seconds of wall-clock
    time (``checkpoint_clock = "wall"``, default every 5 minutes) or of simulated time
    (``"simulated"``); ``moorfsi run --checkpoint-every`` overrides it (wall seconds)."""

    checkpoint_every: PositiveFloat = 300.0
    checkpoint_clock: Literal["wall", "simulated"] = "wall"


#: what ``moorfsi run`` does with a case, and the sections each kind needs
RUN_KINDS = {"statics": ("mooring",), "mooring-dynamics": ("mooring", "dynamics"),
             "moored-body": ("mooring", "dynamics"), "fluid": ("fluid",)}


class Case(MultibodySections):
    name: str = "case"
    description: str = ""
    #: the run kind; inferred from the sections when absent (see :meth:`run_kind`)
    kind: Literal["statics", "mooring-dynamics", "moored-body", "fluid"] | None = None
    output: Output = Field(default_factory=Output)
    environment: Environment = Field(default_factory=Environment)
    mooring: Mooring | None = None
    waves: WavesSection | None = None
    fluid: Fluid | None = None
    #: body loads of a moored-body run: "cfd" (the fluid solver; without [fluid], none
    #: beyond the hydrostatics) or "potential" (linear radiation-diffraction, [potential])
    hydrodynamics: Literal["cfd", "potential"] = "cfd"
    potential: Potential | None = None
    body: Body = Field(default_factory=Body)
    statics: Statics = Field(default_factory=Statics)
    dynamics: Dynamics | None = None

    def run_kind(self) -> str | None:
        """``kind`` if given, else inferred: "fluid" with [fluid], "moored-body" with
        [dynamics] and body.inertia, "mooring-dynamics" with [dynamics], "statics" with
        [mooring]; None when there is nothing to run."""
        if self.kind is not None:
            return self.kind
        if self.fluid is not None:
            return "fluid"
        if self.dynamics is not None:
            free = self.body.inertia is not None or self.bodies
            return "moored-body" if free else "mooring-dynamics"
        if self.mooring is not None:
            return "statics"
        return None

    def _moored_fluid_problems(self) -> list[str]:
        """[mooring] lines on the bodies of a [fluid] run: each line's ``body`` a fluid body,
        anchored on the ground, in a 3D tank as deep as the environment, discretised by
        [dynamics]."""
        fluid, problems = self.fluid, []
        names = [body.name for body in fluid.bodies]
        if not names:
            return ["[mooring] in a [fluid] run moors its [[fluid.bodies]]; the case has none"]
        if fluid.tank.width is None:
            problems.append("[mooring] with [fluid]: moored bodies need a 3D tank (fluid.tank.width): "
                            "a 2D body is per metre of span, a line is not")
        if self.dynamics is None:
            problems.append("[mooring] with [fluid] needs [dynamics] for the lines' element_length "
                            "and seabed (its duration and step are the fluid's)")
        if abs(self.environment.depth - fluid.tank.depth) > 1e-9 * fluid.tank.depth:
            problems.append(f"environment.depth = {self.environment.depth} m but fluid.tank.depth = "
                            f"{fluid.tank.depth} m: the lines' seabed is the tank's floor; make them equal")
        for i, line in enumerate(self.mooring.lines):
            if line.body is None and len(names) > 1:
                problems.append(f"mooring.lines.{i}.body: required with several [[fluid.bodies]]; "
                                f"allowed: {', '.join(names)}")
            elif line.body is not None and line.body not in names:
                problems.append(f"mooring.lines.{i}.body = {line.body!r}: not one of the [[fluid.bodies]] "
                                f"({', '.join(names)})")
            if line.anchor_body is not None:
                problems.append(f"mooring.lines.{i}.anchor_body: lines between fluid bodies are not "
                                "supported yet; anchor the line on the ground (omit anchor_body)")
        return problems

    def _potential_problems(self) -> list[str]:
        if self.hydrodynamics != "potential":
            if self.potential is not None:
                return ["[potential] is used with hydrodynamics = 'potential' only; add it or "
                        "remove the table"]
            return []
        problems = []
        if self.potential is None:
            problems.append("hydrodynamics = 'potential' needs a [potential] table "
                            "([[potential.shapes]] with panel_size, or wamit = 'prefix')")
        else:
            problems += self.potential.frequency_problems(self.environment.gravity)
        if self.fluid is not None:
            problems.append("hydrodynamics = 'potential' replaces [fluid]; remove the [fluid] "
                            "table or use hydrodynamics = 'cfd'")
        if self.bodies:
            return problems + self._potential_bodies_problems()
        if self.potential is not None:
            named = [f"potential.shapes.{i}" for i, shape in enumerate(self.potential.shapes or [])
                     if shape.body is not None]
            named += [f"potential.drag_members.{i}" for i, member in
                      enumerate(self.potential.drag_members) if member.body is not None]
            if named:
                problems.append(f"{', '.join(named)}: body = ... names one of [[bodies]]; with the "
                                "single [body] leave it out")
        if self.dynamics is None or self.body.inertia is None:
            problems.append("hydrodynamics = 'potential' runs a free body: it needs [dynamics] "
                            "and body.inertia (kind = 'moored-body')")
        if any(self.body.pose[3:]):
            problems.append(f"body.pose = {self.body.pose}: hydrodynamics = 'potential' "
                            "meshes the body at zero roll, pitch and yaw")
        return problems

    def _potential_bodies_problems(self) -> list[str]:
        """[[bodies]] with potential flow: shapes and drag members name existing bodies."""
        p = self.potential
        if p is None:
            return []
        problems = []
        names = [b.name for b in self.bodies]
        if p.wamit is not None:
            problems.append("potential.wamit: WAMIT files hold one body; [[bodies]] need "
                            "[[potential.shapes]] with body = ... (Capytaine solves them together)")
        if p.restoring == "mesh":
            problems.append("potential.restoring = 'mesh': with [[bodies]] each body's restoring is "
                            "its own hydrostatics table; allowed: restoring = 'case'")
        if p.mean_drift == "far-field":
            problems.append("potential.mean_drift = 'far-field': the far field gives the whole "
                            "group's mean force, not each body's; allowed with [[bodies]]: 'none'")
        for i, shape in enumerate(p.shapes or []):
            if shape.body not in names:
                problems.append(f"potential.shapes.{i}.body = {shape.body!r}: with [[bodies]] every "
                                f"shape names its body; allowed: {', '.join(names)}")
        for i, member in enumerate(p.drag_members):
            if member.body not in names:
                problems.append(f"potential.drag_members.{i}.body = {member.body!r}: with [[bodies]] "
                                f"every member names its body; allowed: {', '.join(names)}")
        if self.dynamics is None:
            problems.append("hydrodynamics = 'potential' with [[bodies]] needs [dynamics]")
        return problems

    @model_validator(mode="after")
    def _consistent(self):
        problems = []
        if self.kind is not None:
            missing = [f"[{name}]" for name in RUN_KINDS[self.kind] if getattr(self, name) is None]
            if missing:
                problems.append(f"kind = {self.kind!r} needs {' and '.join(missing)}")
            if self.kind == "moored-body" and self.body.inertia is None and not self.bodies:
                problems.append("kind = 'moored-body' needs body.inertia (a free body)")
            if self.kind == "mooring-dynamics" and self.body.inertia is not None:
                problems.append("kind = 'mooring-dynamics' moves the fairleads by dynamics.motion; "
                                "remove body.inertia or use kind = 'moored-body'")
        if self.fluid is not None and self.dynamics is not None and self.kind is None:
            problems.append("the case has both [fluid] and [dynamics]: say which to run with "
                            "kind = 'fluid', 'mooring-dynamics' or 'moored-body'")
        problems += self._potential_problems()
        if self.waves is not None:
            problems += self.waves.environment_problems(self.environment.depth,
                                                        self.environment.gravity)
        if self.fluid is not None:
            from moorfsi.case.fluid import fluid_wave_problems

            problems += fluid_wave_problems(self.fluid, self.waves, self.environment)
            if self.mooring is not None and self.run_kind() == "fluid":
                problems += self._moored_fluid_problems()
        if self.mooring is None:
            if problems:
                raise ValueError("\n".join(problems))
            return self
        types = {t.name: t for t in self.mooring.line_types}
        if len(types) != len(self.mooring.line_types):
            problems.append("mooring.line_types: names must be unique")
        depth = self.environment.depth
        for i, line in enumerate(self.mooring.lines):
            where = f"mooring.lines.{i}"
            for j, seg in enumerate(line.segments):
                if seg.type not in types:
                    problems.append(f"{where}.segments.{j}.type = {seg.type!r}: unknown segment "
                                    f"type; allowed: {', '.join(sorted(types))}")
            if line.anchor[2] < -depth - 1e-9:
                problems.append(f"{where}.anchor = {line.anchor}: below the seabed "
                                f"(z = {-depth} m)")
            fairlead_z = line.fairlead[2] + self.body.pose[2]
            if fairlead_z < -depth:
                problems.append(f"{where}.fairlead = {line.fairlead}: below the seabed "
                                f"(z = {-depth} m) at the body pose")
            if problems:
                continue
            # can the line reach the fairlead without straining beyond its limit?
            reach = sum(seg.length * (1.0 + types[seg.type].max_strain) for seg in line.segments)
            fx = line.fairlead[0] + self.body.pose[0] - line.anchor[0]
            fy = line.fairlead[1] + self.body.pose[1] - line.anchor[1]
            fz = fairlead_z - line.anchor[2]
            distance = math.sqrt(fx * fx + fy * fy + fz * fz)
            if distance > reach:
                length = sum(seg.length for seg in line.segments)
                problems.append(f"{where}.segments: total length {length:.6g} m cannot reach "
                                f"the fairlead {distance:.6g} m away even stretched to its "
                                "line types' max_strain")
        if self.dynamics is not None and self.body.inertia is not None:
            if self.dynamics.motion is not None:
                problems.append("dynamics.motion: a body with inertia moves freely under its "
                                "loads; give either body.inertia (a free body) or "
                                "dynamics.motion (prescribed motion), not both")
            if self.body.mass is None or self.body.hydrostatics is None:
                problems.append("body: a free body in [dynamics] needs mass and hydrostatics")
        if self.dynamics is not None:
            for k, line_type in enumerate(self.mooring.line_types):
                if line_type.mass_per_length is None:
                    problems.append(f"mooring.line_types.{k} ({line_type.name!r}): [dynamics] "
                                    "needs mass_per_length (kg/m) and diameter (m), not only "
                                    "submerged_weight")
        if problems:
            raise ValueError("\n".join(problems))
        return self
