"""Sizes of a case estimated before anything is built: elements and memory of the fluid
mesh and of the ANCF cables, from the case keys alone (no meshing, no physics objects),
so that ``moorfsi check`` and ``moorfsi run`` refuse a case that cannot fit the machine
in a second instead of allocating many GB (issue 13 item 5).

Element counts: Netgen's isotropic triangles of size h cover an area A with about
``2.31 A / h^2`` triangles (equilateral, side h; 5,756 measured against 5,775 estimated on
cases/fluid_sloshing.toml), tetrahedra a volume V with about ``8.5 V / h^3``.  Where a
slab of fine elements (the band at the free surface, the transition slab) meets a coarser
one, Netgen grows the size from the fine h1 at the rate g per unit distance (its
``grading`` 0.3 measured as an effective g = 0.4 on the example tanks), so the coarse slab's
first ``(h2 - h1) / g`` hold more elements than its h2 gives: per unit area of the face
``c / (2 g) (1 / h1^2 - 1 / h(d)^2) - c d / h2^3`` in 3D (``c / g (1 / h1 - 1 / h(d))
- c d / h2^2`` in 2D), d the graded thickness.  Without that layer the tanks came out 24-30 %
low (2D: heave decay 11,088 estimated against 15,908 meshed; 3D box tank 15,664 against
21,508); with it they are within 10 % (``test_inputs_sizes.py``).  A 3D body adds about
``9 S / h_wall^2`` elements (S its surface area; measured 8.9 and 8.3 on the box and the STL
buoy; the OC4 hull, 3.08 m^2 at 0.04 m, comes out 468k against 497k meshed); a 2D body
changes the count by less than 2 % (its hole offsets its refinement) and is left out.  The
layered mesh is two triangles per column and row; a cable segment has
``ceil(length / element_length)`` elements.  Memory per element: measured peak resident
growth of a fluid run (P2 velocity, P1 pressure and level set, their matrices and CG
vectors): about 2.3 kB per triangle (sloshing, 1,418 to 15,988 triangles), taken as
3 kB; tetrahedra about 6.7 kB (the OC4 tank with its hull and lines: 3.7 GB resident on
496,962), taken as 10 kB; ANCF elements (band Jacobian, state, history) as 3 kB.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass

#: bytes per element (see the module docstring)
BYTES_PER_TRIANGLE = 3.0e3
BYTES_PER_TETRAHEDRON = 10.0e3
BYTES_PER_CABLE_ELEMENT = 3.0e3
#: Netgen's effective size growth per unit distance away from a finer slab (its grading 0.3)
EFFECTIVE_GRADING = 0.4
#: extra tetrahedra per (surface area / h_wall^2) of a 3D body
BODY_ELEMENTS_PER_AREA = 9.0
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


def _graded_layer(fine: float, coarse: float, thickness: float, dim: int) -> float:
    """Extra elements per unit face (m^2 in 3D, m in 2D) where a slab of size ``fine`` (m)
    meets one of size ``coarse`` with ``thickness`` (m) of it on that side."""
    if coarse <= fine or thickness <= 0.0:
        return 0.0
    g = EFFECTIVE_GRADING
    depth = min((coarse - fine) / g, thickness)
    end = fine + g * depth
    if dim == 3:
        return 8.5 / (2 * g) * (1 / fine**2 - 1 / end**2) - 8.5 * depth / coarse**3
    return 2.31 / g * (1 / fine - 1 / end) - 2.31 * depth / coarse**2


def _graded_layers(t, band: float, h_surface: float, dim: int) -> float:
    """Extra elements of the graded layers above and below the band (and the transition
    slab) of an unstructured tank ``t`` (``[fluid.tank]``)."""
    air, water = t.height - t.depth, t.depth          # the room on each side of z = 0
    face = t.length * (t.width if dim == 3 else 1.0)
    extra = 0.0
    for side in (air, water):
        if t.h_transition is not None:
            extra += _graded_layer(h_surface, t.h_transition, min(t.transition_half_width, side) - band, dim)
            extra += _graded_layer(t.h_transition, t.h_far, side - t.transition_half_width, dim)
        else:
            extra += _graded_layer(h_surface, t.h_far, side - band, dim)
    return face * extra


def body_surface_area(body, base_dir=None) -> float:
    """m^2: the surface of a 3D ``[[fluid.bodies]]`` entry (its Netgen solid's faces)."""
    from moorfsi.build.fluid import body_shape

    return float(sum(face.mass for face in body_shape(body, base_dir).shape().faces))


def fluid_estimate(fluid, base_dir=None) -> SizeEstimate:
    """Elements and memory of the ``[fluid]`` tank mesh (estimated from the keys; the 3D
    bodies' surfaces from their shapes, files relative to ``base_dir``)."""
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
    dim = 2 if t.width is None else 3
    if t.h_surface is not None:
        elements += _graded_layers(t, min(band, t.height), h_surface, dim)
    if dim == 3 and fluid.bodies:
        elements += sum(BODY_ELEMENTS_PER_AREA * body_surface_area(body, base_dir) / body.h_wall**2
                        for body in fluid.bodies)
        keys += ", fluid.bodies.h_wall"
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


def case_estimates(case, base_dir=None) -> list[SizeEstimate]:
    """The size estimates of what ``moorfsi run`` would build for ``case`` (its files
    relative to ``base_dir``)."""
    estimates = []
    kind = case.run_kind()
    if kind == "fluid":
        estimates.append(fluid_estimate(case.fluid, base_dir))
    if kind in ("mooring-dynamics", "moored-body") and case.dynamics is not None:
        estimates.append(cable_estimate(case))
    return estimates


def size_problems(case, memory: float | None = None, base_dir=None) -> tuple[list[str], list[str]]:
    """(errors, warnings): an estimate above the machine's memory is an error, one above
    WARN_BYTES (or half the memory) or WARN_ELEMENTS a warning; each names the keys."""
    memory = machine_memory() if memory is None else memory
    errors, warnings = [], []
    for estimate in case_estimates(case, base_dir):
        if estimate.bytes > memory:
            errors.append(f"{estimate.describe()}: more than this machine's "
                          f"{format_bytes(memory)}; coarsen {estimate.keys}")
        elif estimate.bytes > min(WARN_BYTES, memory / 2) or (
                estimate.what == "fluid mesh" and estimate.elements > WARN_ELEMENTS):
            warnings.append(f"{estimate.describe()}: a large run (this machine has "
                            f"{format_bytes(memory)}); check {estimate.keys}")
    return errors, warnings
