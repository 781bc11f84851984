"""The potential-flow model of a case (``hydrodynamics = "potential"``, ``[potential]``):
coefficients (Capytaine on the mesh of ``[[potential.shapes]]``, cached, or WAMIT files)
and the Cummins loads of ``moorfsi.hydro`` on the single ``[body]``, with the mean wave
drift force of the motions' RAOs."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from moorfsi.hydro import geometry
from moorfsi.hydro.coefficients import (HydroCoefficients, capytaine_coefficients,
                                        capytaine_multibody_coefficients)
from moorfsi.hydro.cummins import (LinearExcitation, PotentialFlowLoads, SharedPotentialFlowLoads,
                                   wave_components)
from moorfsi.hydro.drag import MemberDrag
from moorfsi.hydro.drift import MeanDriftLoad, far_field_mean_drift
from moorfsi.hydro.frequency import response_amplitude_operators
from moorfsi.hydro.wamit import read_wamit


def potential_shapes(case):
    """The shapes of ``[[potential.shapes]]`` in global axes at the body's pose."""
    x0, y0, z0 = case.body.pose[:3]
    shapes = []
    for spec in case.potential.shapes:
        if spec.type == "column":
            shapes.append(geometry.Column(tuple((r, top + z0, bottom + z0)
                                                for r, top, bottom in spec.sections),
                                          spec.centre[0] + x0, spec.centre[1] + y0))
        else:
            shapes.append(geometry.Box(spec.length, spec.width, spec.height,
                                       (spec.centre[0] + x0, spec.centre[1] + y0,
                                        spec.centre[2] + z0)))
    return shapes


def rest_cog(case) -> np.ndarray:
    """The CoG (m, global) at the body's pose: the point the coefficients are about."""
    return np.array(case.body.pose[:3], float) + np.array(case.body.centre_of_gravity, float)


def frequencies(case) -> np.ndarray:
    p = case.potential
    return np.linspace(p.omega_min, p.omega_max, p.n_frequencies)


def headings(case) -> list[float]:
    return [0.0 if case.waves is None else float(case.waves.heading)]


def _bem_depth(case) -> float:
    """Deep water where the depth exceeds half the longest wave of the band (Capytaine then
    also gives A(inf)); the case's depth (finite-depth Green function) otherwise."""
    p, env = case.potential, case.environment
    longest = 2 * math.pi * env.gravity / p.omega_min ** 2
    return math.inf if env.depth > longest / 2 else env.depth


def _cache_dir(case, base_dir):
    p = case.potential
    if p.cache is None:
        return None
    cache = Path(p.cache)
    return Path(base_dir) / cache if not cache.is_absolute() and base_dir is not None else cache


def _global_shape(spec):
    """A ``[[potential.shapes]]`` entry of a ``[[bodies]]`` case: global axes as given."""
    if spec.type == "column":
        return geometry.Column(tuple(tuple(section) for section in spec.sections),
                               spec.centre[0], spec.centre[1])
    return geometry.Box(spec.length, spec.width, spec.height, tuple(spec.centre))


def build_shared_potential_loads(case, base_dir=None, log=None):
    """(coefficients, SharedPotentialFlowLoads) of the ``[[bodies]]`` that have shapes,
    solved together by Capytaine (cached), with the case's wave and each body's member
    drag."""
    from moorfsi.build.waves import build_wave
    from moorfsi.rotations import from_euler, to_matrix

    p, env = case.potential, case.environment
    specs = [spec for spec in case.bodies if any(s.body == spec.name for s in p.shapes)]
    parts = []
    for spec in specs:
        vertices, faces = geometry.wetted_mesh([_global_shape(s) for s in p.shapes
                                                if s.body == spec.name], p.panel_size)
        parts.append((spec.name, vertices, faces, np.asarray(spec.cog, float), spec.mass))
    options = dict(headings=headings(case), density=env.water_density, gravity=env.gravity,
                   depth=_bem_depth(case), cache_dir=_cache_dir(case, base_dir), lid=p.lid, log=log)
    if len(parts) == 1:
        name, vertices, faces, cog, mass = parts[0]
        coefficients = capytaine_coefficients(vertices, faces, frequencies(case), reference=cog,
                                              mass=mass, **options)
        coefficients.body_names = [name]
    else:
        coefficients = capytaine_multibody_coefficients(parts, frequencies(case), **options)
    wave = None if case.waves is None else build_wave(case.waves, env.depth, env.gravity, base_dir)
    drags = {}
    for spec in specs:
        members = [(m.end_a, m.end_b, m.diameter, m.cd) for m in p.drag_members if m.body == spec.name]
        if members:
            drags[spec.name] = MemberDrag(members, spec.cog, to_matrix(from_euler(*spec.orientation)),
                                          env.water_density, wave=wave,
                                          strip_length=p.drag_strip_length, wetting=p.drag_wetting)
    excitation = None if wave is None else LinearExcitation(coefficients, wave)
    return coefficients, SharedPotentialFlowLoads(coefficients, case.dynamics.time_step,
                                                  memory=p.memory, excitation=excitation,
                                                  drags=drags)


def build_coefficients(case, base_dir=None, log=None) -> HydroCoefficients:
    """Capytaine (cached) or WAMIT coefficients of the case's body about its CoG."""
    p, env = case.potential, case.environment
    depth = env.depth
    if p.wamit is not None:
        prefix = Path(p.wamit)
        if not prefix.is_absolute() and base_dir is not None:
            prefix = Path(base_dir) / prefix
        return read_wamit(prefix, density=env.water_density, gravity=env.gravity,
                          ulen=p.wamit_length, depth=depth, reference=rest_cog(case),
                          volume=case.body.hydrostatics.displaced_volume)
    vertices, faces = geometry.wetted_mesh(potential_shapes(case), p.panel_size)
    return capytaine_coefficients(vertices, faces, frequencies(case), headings=headings(case),
                                  reference=rest_cog(case), mass=case.body.mass,
                                  density=env.water_density, gravity=env.gravity,
                                  depth=_bem_depth(case), cache_dir=_cache_dir(case, base_dir),
                                  lid=p.lid, log=log)


def stiffness_about_cog(stiffness, reference_minus_cog) -> np.ndarray:
    """A 6x6 stiffness given about a reference point, expressed about the CoG:
    ``T^T K T`` with ``x_ref = x_cog + theta x d``, ``d`` = reference - CoG (m, global)."""
    from moorfsi.rotations import skew

    T = np.eye(6)
    T[:3, 3:] = -skew(np.asarray(reference_minus_cog, float))
    return T.T @ np.asarray(stiffness, float) @ T


def body_mass_matrix(case) -> np.ndarray:
    """The 6x6 rigid-body mass matrix of ``[body]`` about its CoG, global axes at the pose."""
    from moorfsi.rotations import from_euler, to_matrix

    M = np.zeros((6, 6))
    M[:3, :3] = case.body.mass * np.eye(3)
    R = to_matrix(from_euler(*case.body.pose[3:]))
    M[3:, 3:] = R @ np.diag(case.body.inertia) @ R.T
    return M


def mean_drift_enabled(case) -> bool:
    p = case.potential
    return p.mean_drift == "far-field" or (p.mean_drift is None and p.wamit is None)


def mean_drift_load(case, coefficients: HydroCoefficients, wave, stiffness) -> MeanDriftLoad:
    """The mean drift of ``wave`` on the body moving with its linear RAOs: mass matrix of
    ``[body]``, A(omega), B(omega), ``stiffness`` (6x6 about the CoG: hydrostatics and the
    lines' linearised stiffness), the body's free DOFs."""
    from moorfsi.rotations import DOF_NAMES

    free = [DOF_NAMES.index(d) for d in case.body.free_dofs]
    heading = headings(case)[0]
    _, rao = response_amplitude_operators(coefficients, body_mass_matrix(case), heading=heading,
                                          free_dofs=free, stiffness=stiffness)
    drift = far_field_mean_drift(coefficients, rao, heading)
    omegas, amplitudes, _, ramp, kind = wave_components(wave, coefficients.gravity, coefficients.depth)
    slow = case.potential.slow_drift == "newman"
    if slow and kind != "linear components":
        raise ValueError(f"[potential] slow_drift = 'newman' needs a wave of free linear components "
                         f"(irregular, focused, airy); this [waves] gives {kind}, bound to one "
                         "another: use slow_drift = 'none' (its mean drift is kept)")
    return MeanDriftLoad(coefficients.omegas, drift, omegas, amplitudes, ramp=ramp, slow_drift=slow)


def build_potential_loads(case, coefficients: HydroCoefficients, wave=None,
                          stiffness=None) -> PotentialFlowLoads:
    """The Cummins loads on the case's body, stepped by ``dynamics.time_step``; the mean
    drift (``[potential] mean_drift``) with the RAOs of ``stiffness`` (6x6 about the CoG,
    default the coefficients' hydrostatics)."""
    p = case.potential
    excitation = None if wave is None else LinearExcitation(coefficients, wave)
    drag = None
    if p.drag_members:
        drag = MemberDrag([(m.end_a, m.end_b, m.diameter, m.cd) for m in p.drag_members],
                          rest_cog(case), np.eye(3), case.environment.water_density,
                          wave=wave, strip_length=p.drag_strip_length, wetting=p.drag_wetting)
    drift = None
    if wave is not None and mean_drift_enabled(case):
        drift = mean_drift_load(case, coefficients, wave,
                                coefficients.stiffness if stiffness is None else stiffness)
    return PotentialFlowLoads(coefficients, case.dynamics.time_step, memory=p.memory,
                              excitation=excitation, drag=drag, drift=drift)
