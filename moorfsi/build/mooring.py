"""The mooring of a case: the quasi-static line system (with the body's linear
hydrostatics), the ANCF cable of each line, and the prescribed body motion that moves the
fairleads in a ``[dynamics]`` run."""

from __future__ import annotations

import math

import numpy as np

from moorfsi.mooring.cable import Cable, CableSegment, LineType
from moorfsi.mooring.catenary import Segment
from moorfsi.mooring.seabed import Seabed
from moorfsi.linear_hydrostatics import LinearHydrostatics
from moorfsi.mooring.system import MooredLine, MooringSystem
from moorfsi.rotations import DOF_NAMES


def system_from_case(case) -> tuple[MooringSystem, LinearHydrostatics | None]:
    """Build the quasi-static system (and linear hydrostatics, if given) of a Case."""
    env = case.environment
    types = {t.name: t for t in case.mooring.line_types}
    lines = []
    for spec in case.mooring.lines:
        segments = [Segment(seg.length, types[seg.type].weight_in_water(env),
                            types[seg.type].EA) for seg in spec.segments]
        lines.append(MooredLine(spec.name, spec.anchor, spec.fairlead, segments))
    system = MooringSystem(lines, depth=env.depth, seabed_friction=case.mooring.seabed_friction)
    hydro = None
    hs = case.body.hydrostatics
    if hs is not None:
        if case.body.mass is None:
            raise ValueError("body.mass is required with body.hydrostatics")
        if hs.stiffness is not None:
            hydro = LinearHydrostatics(np.array(hs.stiffness).reshape(6, 6),
                                       displaced_volume=hs.displaced_volume,
                                       density=env.water_density, gravity=env.gravity,
                                       mass=case.body.mass)
        else:
            missing = [k for k in ("waterplane_area", "metacentric_height_roll",
                                   "metacentric_height_pitch") if getattr(hs, k) is None]
            if missing:
                raise ValueError(f"body.hydrostatics: give stiffness (36 values) or all of "
                                 f"{', '.join(missing)}")
            hydro = LinearHydrostatics.from_metacentric_heights(
                hs.displaced_volume, hs.waterplane_area, hs.metacentric_height_roll,
                hs.metacentric_height_pitch, case.body.mass, env.water_density, env.gravity)
    return system, hydro


def body_pose_function(case):
    """pose(t) (6,) of the body: the case's pose plus the ramped sinusoidal motions
    (``[dynamics] motion``: one table or a list, added together)."""
    base = np.array(case.body.pose, dtype=float)
    motion = case.dynamics.motion
    if motion is None:
        return lambda t: base
    motions = motion if isinstance(motion, list) else [motion]
    terms = [(DOF_NAMES.index(m.dof), m.amplitude, m.period, m.phase,
              m.period if m.ramp_time is None else m.ramp_time) for m in motions]

    def pose(t):
        p = base.copy()
        for index, amplitude, period, phase, ramp in terms:
            factor = 1.0 if t >= ramp or ramp == 0 else 0.5 * (1 - math.cos(math.pi * t / ramp))
            p[index] += factor * amplitude * math.sin(2 * math.pi * t / period + phase)
        return p

    return pose


def build_cable(case, spec, wave=None) -> Cable:
    """The ANCF cable of one ``[[mooring.lines]]`` entry, anchor = node 0; its Morison loads
    see the kinematics of ``wave`` (a ``moorfsi.waves`` wave, the case's ``[waves]``) unless
    ``mooring.line_kinematics = "still"``, still water without a wave."""
    env, dyn = case.environment, case.dynamics
    types = {t.name: t for t in case.mooring.line_types}
    segments = []
    for seg in spec.segments:
        t = types[seg.type]
        line_type = LineType(diameter=t.diameter, mass_per_length=t.mass_per_length, EA=t.EA,
                             EI=t.EI, damping=t.internal_damping, cd_normal=t.cd_normal,
                             cd_tangential=t.cd_tangential, ca_normal=t.ca_normal,
                             ca_tangential=t.ca_tangential)
        segments.append(CableSegment(line_type, seg.length,
                                     max(1, math.ceil(seg.length / dyn.element_length))))
    seabed = None
    if abs(spec.anchor[2] + env.depth) < 1e-6 * env.depth:
        mu = case.mooring.seabed_friction
        seabed = Seabed(depth=env.depth, stiffness=dyn.seabed_stiffness,
                        damping=dyn.seabed_damping, friction_axial=mu, friction_transverse=mu)
    cable = Cable(segments, seabed=seabed, fluid_density=env.water_density, gravity=env.gravity)
    if wave is not None and case.mooring.line_kinematics == "waves":
        from moorfsi.mooring.morison import as_kinematics

        cable.kinematics = as_kinematics(wave)
    return cable


def seabed_contact_period(case) -> float:
    """Shortest period (s) of a line bouncing on the penalty seabed,
    2 pi sqrt(m' / (k d)), with m' the mass plus normal added mass per length (kg/m), k the
    seabed stiffness (Pa/m) and d the diameter (m)."""
    env, dyn = case.environment, case.dynamics
    periods = []
    for t in case.mooring.line_types:
        added = t.ca_normal * env.water_density * math.pi * t.diameter**2 / 4
        periods.append(2 * math.pi * math.sqrt((t.mass_per_length + added)
                                               / (dyn.seabed_stiffness * t.diameter)))
    return min(periods)
