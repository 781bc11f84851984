"""The ``[fluid]`` case-file section (pydantic); ``moorfsi.build.fluid`` builds the solver.

Units SI.  The root Case model holds it as ``fluid: Fluid | None``.
"""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field, model_validator

from moorfsi.case.types import (Count, Depth, FiniteFloat, Flag, GasDensity, KinematicViscosity,
                                LiquidDensity, NonNegativeFloat, Number, PositiveFloat, Strict,
                                column_sections_error)


class FluidTank(Strict):
    """Tank box: x in [0, length], z in [-depth, height - depth], y in [0, width] (3D).

    ``mesh = "netgen"`` (default): isotropic Netgen triangles/tetrahedra, ``h_surface`` in
    the band |z| <= band_half_width, ``h_far`` elsewhere; with ``h_transition`` and
    ``transition_half_width``, elements ``h_transition`` in band_half_width < |z| <=
    transition_half_width (resolve the velocity of short waves, which decays over 1/k
    below the surface, without the band's cost).  ``mesh = "layered"`` (2D only,
    for wave tanks): a structured mesh of columns ``dx`` wide and rows ``h_surface`` high in
    the band, growing by ``growth`` per row up to ``h_far`` outside it
    (``moorfsi.fluid.layered_mesh``)."""

    length: PositiveFloat
    height: PositiveFloat
    depth: Depth
    width: PositiveFloat | None = None
    h_far: PositiveFloat
    h_surface: PositiveFloat | None = None
    band_half_width: PositiveFloat | None = None
    h_transition: PositiveFloat | None = None
    transition_half_width: PositiveFloat | None = None
    mesh: Literal["netgen", "layered"] = "netgen"
    dx: PositiveFloat | None = None
    growth: Number(1.0, 3.0) = 1.3

    @model_validator(mode="after")
    def _depth_inside(self):
        if self.depth >= self.height:
            raise ValueError(f"fluid.tank.depth ({self.depth} m) must be below fluid.tank.height ({self.height} m)")
        if (self.h_transition is None) != (self.transition_half_width is None):
            raise ValueError("fluid.tank.h_transition and fluid.tank.transition_half_width go together "
                             f"(got h_transition = {self.h_transition}, transition_half_width = "
                             f"{self.transition_half_width})")
        if self.h_transition is not None:
            if self.mesh != "netgen":
                raise ValueError("fluid.tank.h_transition applies to mesh = 'netgen' only (the layered "
                                 f"mesh grows its rows by fluid.tank.growth; mesh is {self.mesh!r})")
            h_surface = self.h_surface if self.h_surface is not None else self.h_far
            band = self.band_half_width if self.band_half_width is not None else 3 * h_surface
            if not self.transition_half_width > band:
                raise ValueError(f"fluid.tank.transition_half_width ({self.transition_half_width} m) must "
                                 f"exceed the band half width ({band} m)")
            if not h_surface <= self.h_transition <= self.h_far:
                raise ValueError(f"fluid.tank.h_transition ({self.h_transition} m) must lie between "
                                 f"h_surface ({h_surface} m) and h_far ({self.h_far} m)")
        if self.mesh == "layered":
            if self.width is not None:
                raise ValueError(f"fluid.tank.mesh = 'layered' is 2D only: remove fluid.tank.width ({self.width} m)")
            if self.dx is None:
                raise ValueError("fluid.tank.mesh = 'layered' needs fluid.tank.dx (column width, m)")
            if self.h_surface is None:
                raise ValueError("fluid.tank.mesh = 'layered' needs fluid.tank.h_surface (row height in the band, m)")
            band = self.band_half_width if self.band_half_width is not None else 3 * self.h_surface
            if not band < min(self.depth, self.height - self.depth):
                raise ValueError(f"fluid.tank.band_half_width ({band} m) must be below the depth "
                                 f"({self.depth} m) and the air height ({self.height - self.depth} m)")
        else:
            for key in ("dx",):
                if getattr(self, key) is not None:
                    raise ValueError(f"fluid.tank.{key} applies to mesh = 'layered' only (mesh is {self.mesh!r})")
            if "growth" in self.model_fields_set:
                raise ValueError(f"fluid.tank.growth applies to mesh = 'layered' only (mesh is {self.mesh!r})")
        return self


class FluidZone(Strict):
    """A relaxation zone (thesis III.64-65) over x_start < x < x_end.

    ``kind = "absorption"``: u -> 0 (and phi -> z with ``relax_level_set``);
    ``kind = "generation"``: u -> the wave of the case's ``[waves]`` table (and phi -> its
    surface).  ``alpha_0`` (1/s) defaults to 30/T of that wave (period, or tp)."""

    name: Annotated[str, Field(min_length=1)]
    kind: Literal["absorption", "generation"]
    x_start: NonNegativeFloat
    x_end: PositiveFloat
    boundary_side: Literal["left", "right"]
    alpha_0: PositiveFloat | None = None
    relax_level_set: Flag = True


class FluidInitial(Strict):
    """Initial state: still water, or the first sloshing mode of amplitude ``amplitude`` (m),
    linear or third order (Tadjbakhsh & Keller 1960, fluid at rest at t = 0).  With
    ``kind = "sloshing_linear"``, ``mode`` n picks the standing wave of n half wavelengths
    across the tank, eta = amplitude cos(n pi x / length) (a short standing wave measures
    the fluid's own damping at a chosen wavelength: docs/fsi.md, V.4.1).  ``level`` (m,
    kind "still" only): the water surface at t = 0 above the still-water level z = 0.  A
    body released below its rest position in a closed tank displaces water that the tank's
    surface holds until it is let go: start the water that much higher and it settles at
    z = 0, where the body's rest position and the zones' targets are (docs/fsi.md, V.4.1)."""

    kind: Literal["still", "sloshing_linear", "sloshing_third_order"] = "still"
    amplitude: NonNegativeFloat = 0.0
    mode: Count(1) = 1
    level: FiniteFloat = 0.0

    @model_validator(mode="after")
    def _mode_is_linear(self):
        if self.mode != 1 and self.kind != "sloshing_linear":
            raise ValueError(f"fluid.initial.mode = {self.mode} applies to kind = 'sloshing_linear' only "
                             f"(kind is {self.kind!r})")
        if self.level != 0.0 and self.kind != "still":
            raise ValueError(f"fluid.initial.level = {self.level} m applies to kind = 'still' only "
                             f"(kind is {self.kind!r})")
        return self


PLANAR_DOFS = ("surge", "heave", "pitch")


#: the DOFs a body may have free: 2D (the x-z plane) and 3D
PLANAR_DOF_NAMES = ("surge", "heave", "pitch")
DOF_NAMES_3D = ("surge", "sway", "heave", "roll", "pitch", "yaw")
#: shapes of a 2D tank and of a 3D one
PLANAR_SHAPES = ("rectangle", "circle", "polygon")
SOLID_SHAPES = ("box", "cylinder", "columns", "file")


class FluidColumn(Strict):
    """One column of a ``shape = "columns"`` body: its axis at ``centre`` = [x, y] and its
    ``sections`` = [[radius, z_top, z_bottom], ...] top to bottom, relative to the body's
    ``centre`` (m)."""

    centre: Annotated[list[FiniteFloat], Field(min_length=2, max_length=2)] = [0.0, 0.0]
    sections: Annotated[list[Annotated[list[FiniteFloat], Field(min_length=3, max_length=3)]],
                        Field(min_length=1, max_length=20)]

    @model_validator(mode="after")
    def _stacked(self):
        problem = column_sections_error(self.sections)
        if problem:
            raise ValueError(problem)
        return self


class FluidBody(Strict):
    """A rigid body in the tank.

    2D tanks (the x-z plane; masses and inertias per metre of span): ``shape =
    "rectangle"`` with ``width`` and ``height``, ``"circle"`` with ``radius``, ``"polygon"``
    with ``vertices`` [[x, z], ...], cut out of the fluid mesh at rest about ``centre`` =
    (x, z), m; ``mass`` (kg/m) and ``pitch_inertia`` (kg m^2/m).  3D tanks
    (``fluid.tank.width`` given): ``shape = "box"`` with ``size`` [x, y, z],
    ``"cylinder"`` with ``radius``, ``length`` and ``axis`` ("z" vertical, "y" across the
    tank) or ``"columns"`` with ``columns`` (``[[fluid.bodies.columns]]``: vertical stepped
    columns fused into one hull, FluidColumn) or ``"file"`` with ``file`` (a closed STL
    surface, or a STEP/IGES/BREP solid; relative to the case file's folder) whose
    coordinates times ``scale`` (default 1: the file in m) are placed with their origin at
    ``centre`` = (x, y, z); ``mass`` (kg) and ``inertia`` [I_xx, I_yy, I_zz] (kg m^2,
    principal axes along x, y, z).

    Its wall is meshed with ``h_wall`` (m).  The inertias are about the centre of gravity
    ``centre_of_gravity`` (default the shape's centre).  ``free_dofs``: a subset of surge,
    heave, pitch (2D) or of surge, sway, heave, roll, pitch, yaw (3D).  ``pivot`` (x, z;
    2D): locked translations act there (a hinge with only pitch free).  ``pitch_damping``:
    a linear damper on the pitch rate (N m s/rad, per metre in 2D).  ``surge_stiffness``:
    a horizontal spring on the centre of gravity (N/m, per metre in 2D; a soft mooring that
    keeps a free body from drifting off).  The run starts displaced by ``initial_surge``,
    ``initial_heave`` (m) and ``initial_pitch_deg`` (degrees, about +y) from where the body
    was meshed."""

    name: Annotated[str, Field(min_length=1, pattern=r"^[A-Za-z][A-Za-z0-9_]*$")]
    shape: Literal["rectangle", "circle", "polygon", "box", "cylinder", "columns", "file"]
    centre: Annotated[list[FiniteFloat], Field(min_length=2, max_length=3)]
    width: PositiveFloat | None = None
    height: PositiveFloat | None = None
    radius: PositiveFloat | None = None
    vertices: list[Annotated[list[FiniteFloat], Field(min_length=2, max_length=2)]] | None = None
    size: Annotated[list[PositiveFloat], Field(min_length=3, max_length=3)] | None = None
    length: PositiveFloat | None = None
    axis: Literal["y", "z"] | None = None
    columns: Annotated[list[FluidColumn], Field(min_length=1)] | None = None
    file: Annotated[str, Field(min_length=1)] | None = None
    scale: PositiveFloat | None = None
    h_wall: PositiveFloat
    mass: PositiveFloat
    pitch_inertia: PositiveFloat | None = None
    inertia: Annotated[list[PositiveFloat], Field(min_length=3, max_length=3)] | None = None
    centre_of_gravity: Annotated[list[FiniteFloat], Field(min_length=2, max_length=3)] | None = None
    free_dofs: Annotated[list[Literal["surge", "sway", "heave", "roll", "pitch", "yaw"]],
                         Field(min_length=1)] = ["heave"]
    pivot: Annotated[list[FiniteFloat], Field(min_length=2, max_length=2)] | None = None
    pitch_damping: NonNegativeFloat = 0.0
    surge_stiffness: NonNegativeFloat = 0.0
    initial_surge: FiniteFloat = 0.0
    initial_heave: FiniteFloat = 0.0
    initial_pitch_deg: Number(-90.0, 90.0) = 0.0

    @property
    def dim(self) -> int:
        """2 for the shapes of a 2D tank, 3 for solids."""
        return 3 if self.shape in SOLID_SHAPES else 2

    @model_validator(mode="after")
    def _shape_keys(self):
        needs = {"rectangle": ("width", "height"), "circle": ("radius",), "polygon": ("vertices",),
                 "box": ("size",), "cylinder": ("radius", "length", "axis"), "columns": ("columns",), "file": ("file",)}
        where = f"fluid.bodies[{self.name!r}]"
        for key in needs[self.shape]:
            if getattr(self, key) is None:
                raise ValueError(f"{where}: shape {self.shape!r} needs {key}")
        for key in ("width", "height", "radius", "vertices", "size", "length", "axis", "columns", "file", "scale"):
            if key not in needs[self.shape] + (("scale",) if self.shape == "file" else ()) \
                    and getattr(self, key) is not None:
                raise ValueError(f"{where}.{key} does not apply to shape "
                                 f"{self.shape!r} (it takes {', '.join(needs[self.shape])})")
        if self.shape == "polygon" and len(self.vertices) < 3:
            raise ValueError(f"{where}.vertices: a polygon needs >= 3 vertices, "
                             f"got {len(self.vertices)}")
        dim = self.dim
        for key in ("centre", "centre_of_gravity"):
            value = getattr(self, key)
            if value is not None and len(value) != dim:
                raise ValueError(f"{where}.{key} = {value}: a {self.shape} is a {dim}D shape and needs "
                                 f"{'(x, z)' if dim == 2 else '(x, y, z)'} coordinates (2D tanks take "
                                 f"{', '.join(PLANAR_SHAPES)}; 3D tanks {', '.join(SOLID_SHAPES)})")
        inertia_key, other = ("pitch_inertia", "inertia") if dim == 2 else ("inertia", "pitch_inertia")
        if getattr(self, inertia_key) is None:
            raise ValueError(f"{where}: a {self.shape} ({dim}D) needs {inertia_key}"
                             + (" (kg m^2 per metre)" if dim == 2 else " [I_xx, I_yy, I_zz] (kg m^2)"))
        if getattr(self, other) is not None:
            raise ValueError(f"{where}.{other} does not apply to a {self.shape} ({dim}D): give "
                             f"{inertia_key}")
        allowed = PLANAR_DOF_NAMES if dim == 2 else DOF_NAMES_3D
        outside = [dof for dof in self.free_dofs if dof not in allowed]
        if outside:
            raise ValueError(f"{where}.free_dofs = {self.free_dofs}: {outside} not a DOF of a {dim}D "
                             f"body (allowed: {', '.join(allowed)})")
        if dim == 3 and self.pivot is not None:
            raise ValueError(f"{where}.pivot: hinges are 2D only for now (a 3D body's locked DOFs "
                             "act at its centre of gravity)")
        if len(set(self.free_dofs)) != len(self.free_dofs):
            raise ValueError(f"{where}.free_dofs repeats a DOF: {self.free_dofs}")
        for key, dof in (("initial_surge", "surge"), ("initial_heave", "heave"), ("initial_pitch_deg", "pitch"),
                         ("surge_stiffness", "surge"), ("pitch_damping", "pitch")):
            if getattr(self, key) != 0 and dof not in self.free_dofs:
                raise ValueError(f"{where}.{key} = {getattr(self, key)}: {dof} is "
                                 f"not in free_dofs {self.free_dofs}")
        return self


class FluidCoupling(Strict):
    """How the bodies and the fluid are coupled (thesis IV.2): ``scheme`` "css" (Algorithm
    4, the default) or "iss" (Algorithm 5: the fluid at the half steps, the bodies' poses
    predicted by IV.9 with ``iss_predictor`` = (alpha_0, alpha_1));
    ``added_mass_scale`` C_am of the stabilisation (0: none, 1: the PDE's A);
    ``added_mass_every``: steps between added-mass PDE solves; ``mesh_motion``: "total"
    (from the initial mesh every step) or "updated" (the thesis); ``grading``: Netgen's mesh
    grading away from the walls (0-1, smaller grows slower)."""

    scheme: Literal["css", "iss"] = "css"
    iss_predictor: tuple[FiniteFloat, FiniteFloat] = (1.0, 0.5)
    added_mass_scale: NonNegativeFloat = 1.0
    added_mass_every: Count(1) = 1
    mesh_motion: Literal["total", "updated"] = "total"
    #: several bodies: the stabilisation takes the PDE's coupled 6N x 6N added mass
    #: ("coupled", beyond the thesis) or each body's own 6x6 block ("per-body")
    added_mass_coupling: Literal["coupled", "per-body"] = "coupled"
    grading: Number(0, 1, low_open=True) = 0.3
    #: body walls: "no-slip" (u = the body's velocity) or "slip" (u.n only, by a penalty:
    #: the contact line slides; needs fluid.viscous_form = "full")
    wall_condition: Literal["no-slip", "slip"] = "no-slip"

    @model_validator(mode="after")
    def _predictor_with_iss(self):
        if "iss_predictor" in self.model_fields_set and self.scheme != "iss":
            raise ValueError(f"fluid.coupling.iss_predictor = {list(self.iss_predictor)} is for "
                             f"scheme = 'iss' (scheme is {self.scheme!r})")
        return self


class Fluid(Strict):
    """Two-phase flow settings (thesis Table V.2 defaults)."""

    tank: FluidTank
    rho_water: LiquidDensity = 998.2
    rho_air: GasDensity = 1.205
    nu_water: KinematicViscosity = 1.004e-6
    nu_air: KinematicViscosity = 1.5e-5
    air_artificial_viscosity: KinematicViscosity = 1e-2
    #: m/s: when set, the air artificial viscosity is this speed times the surface element
    #: size, speed x h_surface (m^2/s), instead of the fixed air_artificial_viscosity, so it
    #: vanishes as the mesh is refined (docs/sloshing.md, refinement study: with 2 m/s,
    #: 1e-2 m^2/s at h = 5 mm, the sloshing amplitude and period converge; with the fixed
    #: 1e-2 they stall below h = 2.5 mm)
    air_artificial_viscosity_speed: PositiveFloat | None = None
    #: m^2/s: viscosity acting on the vorticity only (TwoPhaseSolver.rotational_viscosity):
    #: zero effect on irrotational flow; damps the grid-scale vorticity that grows in the
    #: water of long wave-tank runs (docs/wave_tank.md)
    rotational_viscosity: KinematicViscosity = 0.0
    #: C of the Smagorinsky-like rotational viscosity (C h)^2 |curl u| added to it
    #: (TwoPhaseSolver.rotational_smagorinsky; 0: none)
    rotational_smagorinsky: Number(0, 1.0) = 0.0
    epsilon_factor: PositiveFloat = 1.5
    redistance_every: Count(0) = 10
    duration: PositiveFloat
    dt_max: PositiveFloat
    cfl_max: Number(0, 1.0, low_open=True) = 0.5
    #: the gravity-wave step limit, omega_max dt (omega_max = sqrt(g pi / h_surface), the
    #: fastest gravity wave the surface mesh resolves; moorfsi.fluid.run.stable_time_step).
    #: 0.11, the default, is what the wave tank needs: a sloshing tank stays sound up to 0.3
    #: with every predictor, but the relaxation-zone wave tank misses its goals at 0.3
    #: (docs/fluid.md, "Time-step limit"; benchmarks/gravity_wave_step.py)
    gravity_wave_omega_dt: Number(0, 2.0, low_open=True) = 0.11
    output_every: Count(0) = 0
    threads: Count(1, 4096) | None = None   # NGSolve threads; default: the free cores
    zones: list[FluidZone] = []
    wave_inlet: Flag = True
    #: the air in generation zones (moorfsi.fluid.wavemaker.AIR_MODES): "free" (not
    #: relaxed; the inlet's air is still), "zero" (relaxed to rest), "surface" (to the
    #: wave's surface velocity continued upward)
    generation_air: Literal["free", "zero", "surface"] = "free"
    #: the predictor's stress form (TwoPhaseSolver.viscous_form): "split" (one scalar
    #: matrix for all components, the skew part lagged; exact for irrotational flow) or
    #: "full" (coupled implicit; for viscosity-dominated rotational flows)
    viscous_form: Literal["split", "full"] = "split"
    #: the predictor's convection (TwoPhaseSolver.convection): "explicit" (at the last
    #: step's velocity, with Taylor-Galerkin streamline diffusion; symmetric matrix, CG) or
    #: "skew" (Guermond-Quartapelle: implicit skew-symmetric convection and the time
    #: derivative ((rho^{n+1} + rho^n)/2 u - rho^n u^n)/dt, energy-stable however the
    #: interface moves; non-symmetric matrix, GMRES)
    convection: Literal["explicit", "skew"] = "explicit"
    #: the time scheme (TwoPhaseSolver.time_scheme): "euler" (backward Euler, the
    #: thesis's first-order splitting) or "bdf2" (second order: BDF2 in the predictor,
    #: the projection and the level-set transport, the convection extrapolated to
    #: t^{n+1}; explicit convection only, no moving bodies yet)
    time_scheme: Literal["euler", "bdf2"] = "euler"
    initial: FluidInitial = FluidInitial()
    pressure_gauges: list[list[FiniteFloat]] = []
    #: x (m) of the free-surface gauges; in a 3D tank on its centre line y = width / 2
    elevation_gauges: list[FiniteFloat] = []
    #: rigid bodies in the fluid (2D or 3D, netgen mesh); with them the run is coupled
    bodies: list[FluidBody] = []
    coupling: FluidCoupling = FluidCoupling()

    @model_validator(mode="after")
    def _bodies_fit(self):
        if not self.bodies:
            return self
        dim = 2 if self.tank.width is None else 3
        for body in self.bodies:
            if body.dim != dim:
                allowed = PLANAR_SHAPES if dim == 2 else SOLID_SHAPES
                raise ValueError(f"fluid.bodies[{body.name!r}].shape = {body.shape!r}: a {body.dim}D shape in "
                                 f"a {dim}D tank (fluid.tank.width {'not ' if dim == 2 else ''}given); "
                                 f"allowed: {', '.join(allowed)}")
        if self.tank.mesh != "netgen":
            raise ValueError("fluid.bodies need fluid.tank.mesh = 'netgen' (the body is cut out of "
                             f"the Netgen mesh), got {self.tank.mesh!r}")
        names = [body.name for body in self.bodies]
        if len(set(names)) != len(names):
            raise ValueError(f"fluid.bodies: names must be unique, got {names}")
        if self.coupling.wall_condition == "slip" and self.viscous_form != "full":
            raise ValueError("fluid.coupling.wall_condition = 'slip' needs fluid.viscous_form = 'full' "
                             f"(the slip condition couples the velocity components), got {self.viscous_form!r}")
        z_low, z_high = -self.tank.depth, self.tank.height - self.tank.depth
        for body in self.bodies:
            x, z = body.centre[0], body.centre[-1]
            inside = 0 < x < self.tank.length and z_low < z < z_high
            if dim == 3:
                inside = inside and 0 < body.centre[1] < self.tank.width
            if not inside:
                ranges = f"x in (0, {self.tank.length}), " + (f"y in (0, {self.tank.width}), " if dim == 3 else "")
                raise ValueError(f"fluid.bodies[{body.name!r}].centre = {body.centre}: outside the "
                                 f"tank ({ranges}z in ({z_low}, {z_high}) m)")
        return self

    @property
    def air_artificial_viscosity_value(self) -> float:
        """The air artificial viscosity the solver gets (m^2/s)."""
        if self.air_artificial_viscosity_speed is None:
            return self.air_artificial_viscosity
        h_surface = self.tank.h_surface if self.tank.h_surface is not None else self.tank.h_far
        return self.air_artificial_viscosity_speed * h_surface

    @model_validator(mode="after")
    def _one_air_viscosity(self):
        if self.air_artificial_viscosity_speed is not None and "air_artificial_viscosity" in self.model_fields_set:
            raise ValueError(f"fluid.air_artificial_viscosity ({self.air_artificial_viscosity} m^2/s) and "
                             f"fluid.air_artificial_viscosity_speed ({self.air_artificial_viscosity_speed} m/s) "
                             "both given: give one (the speed sets the viscosity to speed x h_surface)")
        return self

    @model_validator(mode="after")
    def _time_scheme_fits(self):
        if self.time_scheme != "bdf2":
            return self
        if self.convection != "explicit":
            raise ValueError(f"fluid.time_scheme = 'bdf2' needs fluid.convection = 'explicit', "
                             f"got {self.convection!r}")
        if self.bodies:
            raise ValueError("fluid.time_scheme = 'bdf2' is not available with fluid.bodies yet "
                             "(moving walls and the ALE mesh); use 'euler'")
        return self

    @model_validator(mode="after")
    def _zones_inside(self):
        for zone in self.zones:
            if not zone.x_start < zone.x_end <= self.tank.length:
                raise ValueError(f"fluid.zones[{zone.name!r}]: need x_start < x_end <= tank.length "
                                 f"({self.tank.length} m), got ({zone.x_start}, {zone.x_end})")
        names = [zone.name for zone in self.zones]
        if len(set(names)) != len(names):
            raise ValueError(f"fluid.zones: names must be unique, got {names}")
        ordered = sorted(self.zones, key=lambda zone: zone.x_start)
        for a, b in zip(ordered[:-1], ordered[1:]):
            if b.x_start < a.x_end:
                raise ValueError(f"fluid.zones[{a.name!r}] ({a.x_start}, {a.x_end}) and "
                                 f"fluid.zones[{b.name!r}] ({b.x_start}, {b.x_end}) overlap")
        return self


def fluid_wave_problems(fluid: Fluid, waves, environment) -> list[str]:
    """Problems of the ``[fluid]`` zones with the case's ``[waves]`` table and
    ``[environment]`` (empty when consistent).  For the root Case validator."""
    problems = []
    generation = [zone for zone in fluid.zones if zone.kind == "generation"]
    needs_period = [zone for zone in fluid.zones if zone.alpha_0 is None]
    if generation and waves is None:
        problems.append(f"fluid.zones[{generation[0].name!r}]: kind 'generation' needs a [waves] "
                        "table at the case root (the wave it generates)")
    elif needs_period and waves is None:
        problems.append(f"fluid.zones[{needs_period[0].name!r}]: give alpha_0 (1/s): the default "
                        "30/T needs a [waves] table")
    if generation and waves is not None and abs(environment.depth - fluid.tank.depth) > 1e-9:
        problems.append(f"environment.depth = {environment.depth} m differs from fluid.tank.depth = "
                        f"{fluid.tank.depth} m: the generated wave needs the tank's depth")
    return problems
