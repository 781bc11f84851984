"""Sizes of a case estimated before anything is built: elements and memory of the fluid
mesh and of the ANCF cables, from the case keys alone (no meshing, no physics objects),
so that ``moorfsi check`` and ``moorfsi run`` refuse a case that cannot fit the machine
in a second instead of allocating many GB (issue 13 item 5).

Element counts: Netgen's isotropic triangles of size h cover an area A with about
``2.31 A / h^2`` triangles (equilateral, side h; 5,756 measured against 5,775 estimated on
cases/fluid_sloshing.toml), tetrahedra a volume V with about ``8.5 V / h^3``; the layered
mesh is two triangles per column and row; a cable segment has
``ceil(length / element_length)`` elements.  Memory per element: measured peak resident
growth of a fluid run (P2 velocity, P1 pressure and level set, their matrices and CG
vectors): about 2.3 kB per triangle (sloshing, 1,418 to 15,988 triangles), taken as
3 kB; tetrahedra (P2 in 3D couple ~4x the dofs per element) as 15 kB; ANCF elements
(band Jacobian, state, history) as 3 kB.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass

#: bytes per element (see the module docstring)
BYTES_PER_TRIANGLE = 3.0e3
BYTES_PER_TETRAHEDRON = 15.0e3
BYTES_PER_CABLE_ELEMENT = 3.0e3
#: the resident memory of a fluid process before its mesh (NGSolve, numba, numpy)
BASE_BYTES = 350e6
#: warn above this estimate (or above half the machine's memory, if that is less)
WARN_BYTES = 4e9
#: warn above this many fluid elements (the run's time, even if it fits the memory)
WARN_ELEMENTS = 2_000_000


@dataclass
class SizeEstimate:
    what: str          #: "fluid mesh" or "ANCF cables"
    elements: float
    bytes: float
    keys: str          #: the case keys that set the size

    def describe(self) -> str:
        return (f"{self.what}: about {self.elements:.3g} elements and "
                f"{format_bytes(self.bytes)} of memory (set by {self.keys})")


def format_bytes(value: float) -> str:
    for unit, size in (("TB", 1e12), ("GB", 1e9), ("MB", 1e6)):
        if value >= size:
            return f"{value / size:.3g} {unit}"
    return f"{value / 1e3:.3g} kB"


def machine_memory() -> float:
    """Physical memory of this machine (bytes); inf when unknown."""
    try:
        return float(os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES"))
    except (ValueError, OSError, AttributeError):
        return math.inf


def _rows(extent: float, dz: float, growth: float, dz_far: float) -> float:
    """Rows of a graded stack from dz growing by ``growth`` to at most dz_far over extent."""
    if growth <= 1.0 or dz >= dz_far:
        return extent / max(dz, dz_far if growth > 1.0 else dz)
    n_grow = max(0.0, math.log(dz_far / dz) / math.log(growth))
    grown = dz * (growth ** n_grow - 1.0) / (growth - 1.0)
    if grown >= extent:
        return math.log(1.0 + extent * (growth - 1.0) / dz) / math.log(growth)
    return n_grow + (extent - grown) / dz_far


def fluid_estimate(fluid) -> SizeEstimate:
    """Elements and memory of the ``[fluid]`` tank mesh (estimated from the keys)."""
    t = fluid.tank
    h_surface = t.h_surface if t.h_surface is not None else t.h_far
    band = t.band_half_width if t.band_half_width is not None else 3.0 * h_surface
    if t.mesh == "layered":
        columns = t.length / t.dx
        rows = 2.0 * band / h_surface
        dz_far = t.h_far if t.h_far is not None else 20 * h_surface
        rows += _rows(max(t.depth - band, 0.0), h_surface, t.growth, dz_far)
        rows += _rows(max(t.height - t.depth - band, 0.0), h_surface, t.growth, dz_far)
        elements = 2.0 * columns * rows
        keys = "fluid.tank.dx, fluid.tank.h_surface, fluid.tank.h_far"
        return SizeEstimate("fluid mesh", elements, BASE_BYTES + elements * BYTES_PER_TRIANGLE, keys)
    keys = "fluid.tank.h_far" + (", fluid.tank.h_surface" if t.h_surface is not None else "")
    # (height of the slabs, element size): band, transition, the rest
    band_height = min(2.0 * band, t.height)
    layers = [(band_height, h_surface)]
    if t.h_transition is not None:
        transition_height = min(2.0 * t.transition_half_width, t.height) - band_height
        layers.append((max(transition_height, 0.0), t.h_transition))
        keys += ", fluid.tank.h_transition"
    layers.append((t.height - sum(height for height, _ in layers), t.h_far))
    if t.width is None:
        elements = 2.31 * sum(t.length * height / size**2 for height, size in layers)
        per = BYTES_PER_TRIANGLE
    else:
        elements = 8.5 * sum(t.length * t.width * height / size**3 for height, size in layers)
        per = BYTES_PER_TETRAHEDRON
    return SizeEstimate("fluid mesh", elements, BASE_BYTES + elements * per, keys)


def cable_estimate(case) -> SizeEstimate:
    """ANCF elements and memory of the ``[dynamics]`` lines."""
    length = case.dynamics.element_length
    elements = sum(max(1.0, math.ceil(seg.length / length)) if seg.length / length < 1e18
                   else seg.length / length
                   for line in (case.mooring.lines if case.mooring is not None else [])
                   for seg in line.segments)
    return SizeEstimate("ANCF cables", elements, elements * BYTES_PER_CABLE_ELEMENT,
                        "dynamics.element_length")


def case_estimates(case) -> list[SizeEstimate]:
    """The size estimates of what ``moorfsi run`` would build for ``case``."""
    estimates = []
    kind = case.run_kind()
    if kind == "fluid":
        estimates.append(fluid_estimate(case.fluid))
    if kind in ("mooring-dynamics", "moored-body") and case.dynamics is not None:
        estimates.append(cable_estimate(case))
    return estimates


def size_problems(case, memory: float | None = None) -> tuple[list[str], list[str]]:
    """(errors, warnings): an estimate above the machine's memory is an error, one above
    WARN_BYTES (or half the memory) or WARN_ELEMENTS a warning; each names the keys."""
    memory = machine_memory() if memory is None else memory
    errors, warnings = [], []
    for estimate in case_estimates(case):
        if estimate.bytes > memory:
            errors.append(f"{estimate.describe()}: more than this machine's "
                          f"{format_bytes(memory)}; coarsen {estimate.keys}")
        elif estimate.bytes > min(WARN_BYTES, memory / 2) or (
                estimate.what == "fluid mesh" and estimate.elements > WARN_ELEMENTS):
            warnings.append(f"{estimate.describe()}: a large run (this machine has "
                            f"{format_bytes(memory)}); check {estimate.keys}")
    return errors, warnings
