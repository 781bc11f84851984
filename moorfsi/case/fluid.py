"""The ``[fluid]`` case-file section (pydantic), and the solver built from it.

Units SI.  The root Case model holds it as ``fluid: Fluid | None``.
"""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field, model_validator

from moorfsi.case.types import FiniteFloat, NonNegativeFloat, PositiveFloat, Strict


class FluidTank(Strict):
    """Tank box: x in [0, length], z in [-depth, height - depth], y in [0, width] (3D)."""

    length: PositiveFloat
    height: PositiveFloat
    depth: PositiveFloat
    width: PositiveFloat | None = None
    h_far: PositiveFloat
    h_surface: PositiveFloat | None = None
    band_half_width: PositiveFloat | None = None

    @model_validator(mode="after")
    def _depth_inside(self):
        if self.depth >= self.height:
            raise ValueError(f"fluid.tank.depth ({self.depth} m) must be below fluid.tank.height ({self.height} m)")
        return self


class FluidZone(Strict):
    """A relaxation zone (thesis III.64-65) over x_start < x < x_end."""

    name: Annotated[str, Field(min_length=1)]
    kind: Literal["absorption", "generation"]
    x_start: NonNegativeFloat
    x_end: PositiveFloat
    boundary_side: Literal["left", "right"]
    alpha_0: PositiveFloat


class FluidInitial(Strict):
    """Initial state: still water, or the first sloshing mode of amplitude ``amplitude`` (m)."""

    kind: Literal["still", "sloshing_linear"] = "still"
    amplitude: NonNegativeFloat = 0.0


class Fluid(Strict):
    """Two-phase flow settings (thesis Table V.2 defaults)."""

    tank: FluidTank
    rho_water: PositiveFloat = 998.2
    rho_air: PositiveFloat = 1.205
    nu_water: NonNegativeFloat = 1.004e-6
    nu_air: NonNegativeFloat = 1.5e-5
    air_artificial_viscosity: NonNegativeFloat = 1e-2
    epsilon_factor: PositiveFloat = 1.5
    redistance_every: Annotated[int, Field(ge=0)] = 10
    duration: PositiveFloat
    dt_max: PositiveFloat
    cfl_max: Annotated[float, Field(gt=0, le=1)] = 0.5
    output_every: Annotated[int, Field(ge=0)] = 0
    zones: list[FluidZone] = []
    initial: FluidInitial = FluidInitial()
    pressure_gauges: list[list[FiniteFloat]] = []
    elevation_gauges: list[FiniteFloat] = []

    @model_validator(mode="after")
    def _zones_inside(self):
        for zone in self.zones:
            if not zone.x_start < zone.x_end <= self.tank.length:
                raise ValueError(f"fluid.zones[{zone.name!r}]: need x_start < x_end <= tank.length "
                                 f"({self.tank.length} m), got ({zone.x_start}, {zone.x_end})")
            if zone.kind == "generation":
                raise ValueError(f"fluid.zones[{zone.name!r}]: kind 'generation' needs moorfsi.waves "
                                 "(not wired yet); use 'absorption'")
        return self


def build_solver(fluid: Fluid):
    """Mesh and TwoPhaseSolver with its initial state from a ``Fluid`` section."""
    import math

    import ngsolve

    from moorfsi.fluid.mesh import Tank, tank_mesh
    from moorfsi.fluid.twophase import FluidProperties, RelaxationZone, TwoPhaseSolver

    t = fluid.tank
    tank = Tank(length=t.length, height=t.height, depth=t.depth, width=t.width, h_far=t.h_far,
                h_surface=t.h_surface, band_half_width=t.band_half_width,
                zones=[(z.name, z.x_start, z.x_end) for z in fluid.zones])
    mesh = tank_mesh(tank)
    zones = [RelaxationZone(z.x_start, z.x_end, z.boundary_side, z.alpha_0) for z in fluid.zones]
    solver = TwoPhaseSolver(mesh, tank.h_surface,
                            FluidProperties(fluid.rho_water, fluid.rho_air, fluid.nu_water, fluid.nu_air),
                            epsilon_factor=fluid.epsilon_factor, redistance_every=fluid.redistance_every,
                            relaxation_zones=zones, air_artificial_viscosity=fluid.air_artificial_viscosity)
    vertical = ngsolve.y if tank.dim == 2 else ngsolve.z
    if fluid.initial.kind == "still":
        solver.set_initial(vertical)
    else:
        solver.set_initial(vertical - fluid.initial.amplitude * ngsolve.cos(math.pi / t.length * ngsolve.x))
    return solver
