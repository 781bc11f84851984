"""The potential-flow model of a case (``hydrodynamics = "potential"``, ``[potential]``):
coefficients (Capytaine on the mesh of ``[[potential.shapes]]``, cached, or WAMIT files)
and the Cummins loads of ``moorfsi.hydro`` on the single ``[body]``."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from moorfsi.hydro import geometry
from moorfsi.hydro.coefficients import HydroCoefficients, capytaine_coefficients
from moorfsi.hydro.cummins import LinearExcitation, PotentialFlowLoads
from moorfsi.hydro.drag import MemberDrag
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
    # deep water where the depth exceeds half the longest wave: Capytaine then also gives
    # A(inf); the finite-depth Green function otherwise
    longest = 2 * math.pi * env.gravity / p.omega_min ** 2
    bem_depth = math.inf if depth > longest / 2 else depth
    cache = None
    if p.cache is not None:
        cache = Path(p.cache)
        if not cache.is_absolute() and base_dir is not None:
            cache = Path(base_dir) / cache
    return capytaine_coefficients(vertices, faces, frequencies(case), headings=headings(case),
                                  reference=rest_cog(case), mass=case.body.mass,
                                  density=env.water_density, gravity=env.gravity,
                                  depth=bem_depth, cache_dir=cache, lid=p.lid, log=log)


def build_potential_loads(case, coefficients: HydroCoefficients, wave=None) -> PotentialFlowLoads:
    """The Cummins loads on the case's body, stepped by ``dynamics.time_step``."""
    p = case.potential
    excitation = None if wave is None else LinearExcitation(coefficients, wave)
    drag = None
    if p.drag_members:
        drag = MemberDrag([(m.end_a, m.end_b, m.diameter, m.cd) for m in p.drag_members],
                          rest_cog(case), np.eye(3), case.environment.water_density,
                          wave=wave, strip_length=p.drag_strip_length)
    return PotentialFlowLoads(coefficients, case.dynamics.time_step, memory=p.memory,
                              excitation=excitation, drag=drag)
