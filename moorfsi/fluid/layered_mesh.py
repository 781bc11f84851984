"""Structured, anisotropic 2D tank meshes for wave propagation (x-z plane).

A wave tank needs many elements per wave height across the free surface but far fewer
along a wavelength: Netgen's isotropic triangles in a refined band would cost
(L/dz) x (band rows) elements.  ``layered_tank_mesh`` builds columns of width ``dx`` and
rows whose height is ``dz_surface`` in the band |z| <= band_half_width and grows
geometrically (ratio ``growth``, capped at ``dz_far``) towards the bottom and the top;
each rectangle is split into two triangles along alternating diagonals.

Names follow ``moorfsi.fluid.mesh.tank_mesh``: boundaries ``left right bottom top``,
regions named after the x-zones (``generation``, ``tank``, ``absorption``, ...); zone
ends are snapped to column lines.  Coordinates: x in [0, length], z (NGSolve's ``y``)
in [-depth, height - depth], still water at z = 0.  Lengths in m.
"""

from __future__ import annotations

import math

import numpy as np
import ngsolve
from netgen.meshing import Element1D, Element2D, Mesh, MeshPoint
from netgen.csg import Pnt


def _graded(distance: float, first: float, growth: float, largest: float) -> np.ndarray:
    """Cell sizes covering ``distance`` from the band outwards: first, first*growth, ...
    capped at ``largest``, the last cells scaled so they add up exactly."""
    sizes, total = [], 0.0
    size = first
    while total < distance - 1e-12:
        size = min(size * growth, largest)
        sizes.append(size)
        total += size
    sizes = np.asarray(sizes)
    return sizes * (distance / sizes.sum()) if len(sizes) else sizes


def row_levels(depth: float, z_top: float, dz_surface: float, band_half_width: float,
               growth: float = 1.3, dz_far: float | None = None) -> np.ndarray:
    """The z coordinates of the row lines (m), bottom to top."""
    if not (0 < band_half_width < min(depth, z_top)):
        raise ValueError(f"band_half_width must be in (0, min(depth, z_top)) = (0, "
                         f"{min(depth, z_top)}) m, got {band_half_width!r}")
    if not dz_surface > 0:
        raise ValueError(f"dz_surface must be > 0 (m), got {dz_surface!r}")
    if not growth >= 1:
        raise ValueError(f"growth must be >= 1, got {growth!r}")
    dz_far = dz_far if dz_far is not None else 20 * dz_surface
    n_band = max(1, math.ceil(2 * band_half_width / dz_surface - 1e-9))
    band = np.linspace(-band_half_width, band_half_width, n_band + 1)
    dz = band[1] - band[0]
    below = -band_half_width - np.cumsum(_graded(depth - band_half_width, dz, growth, dz_far))
    above = band_half_width + np.cumsum(_graded(z_top - band_half_width, dz, growth, dz_far))
    levels = np.concatenate([below[::-1], band, above])
    levels[0], levels[-1] = -depth, z_top
    return levels


def layered_tank_mesh(length: float, height: float, depth: float, dx: float, dz_surface: float,
                      band_half_width: float, zones: list[tuple[str, float, float]] = (),
                      growth: float = 1.3, dz_far: float | None = None) -> ngsolve.Mesh:
    """The structured mesh described in the module docstring (2D only); under ``mpirun``
    rank 0 builds it and distributes the pieces (``moorfsi.fluid.parallel``)."""
    from moorfsi.fluid import parallel

    return parallel.distributed_mesh(lambda: layered_netgen_mesh(
        length, height, depth, dx, dz_surface, band_half_width, zones, growth, dz_far))


def layered_netgen_mesh(length: float, height: float, depth: float, dx: float, dz_surface: float,
                        band_half_width: float, zones: list[tuple[str, float, float]] = (),
                        growth: float = 1.3, dz_far: float | None = None) -> Mesh:
    """The netgen mesh of ``layered_tank_mesh`` (one process)."""
    if not (length > 0 and height > depth > 0):
        raise ValueError(f"need length > 0 and height > depth > 0 (m), got {length}, {height}, {depth}")
    if not dx > 0:
        raise ValueError(f"dx must be > 0 (m), got {dx!r}")
    columns = max(1, round(length / dx))
    xs = np.linspace(0.0, length, columns + 1)
    zs = row_levels(depth, height - depth, dz_surface, band_half_width, growth, dz_far)
    centres = 0.5 * (xs[:-1] + xs[1:])
    region_names = ["tank"]
    region_of_column = np.zeros(columns, dtype=int)
    for name, x0, x1 in zones:
        if not (0 <= x0 < x1 <= length):
            raise ValueError(f"zone {name!r}: need 0 <= x_start < x_end <= length, got ({x0}, {x1})")
        if name not in region_names:
            region_names.append(name)
        region_of_column[(centres > x0) & (centres < x1)] = region_names.index(name)

    mesh = Mesh(dim=2)
    region_index = [mesh.AddRegion(name, dim=2) for name in region_names]
    nz = len(zs)
    point_ids = np.empty((columns + 1, nz), dtype=object)
    for i, x in enumerate(xs):
        for j, z in enumerate(zs):
            point_ids[i, j] = mesh.Add(MeshPoint(Pnt(x, z, 0)))
    for i in range(columns):
        index = region_index[int(region_of_column[i])]
        for j in range(nz - 1):
            a, b = point_ids[i, j], point_ids[i + 1, j]
            c, d = point_ids[i + 1, j + 1], point_ids[i, j + 1]
            if (i + j) % 2 == 0:
                mesh.Add(Element2D(index, [a, b, c]))
                mesh.Add(Element2D(index, [a, c, d]))
            else:
                mesh.Add(Element2D(index, [a, b, d]))
                mesh.Add(Element2D(index, [b, c, d]))
    boundaries = {name: mesh.AddRegion(name, dim=1) for name in ("bottom", "right", "top", "left")}
    for i in range(columns):
        mesh.Add(Element1D([point_ids[i, 0], point_ids[i + 1, 0]], index=boundaries["bottom"]))
        mesh.Add(Element1D([point_ids[i + 1, -1], point_ids[i, -1]], index=boundaries["top"]))
    for j in range(nz - 1):
        mesh.Add(Element1D([point_ids[-1, j], point_ids[-1, j + 1]], index=boundaries["right"]))
        mesh.Add(Element1D([point_ids[0, j + 1], point_ids[0, j]], index=boundaries["left"]))
    return mesh
