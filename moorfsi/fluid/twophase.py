"""Variable-density incompressible Navier-Stokes for air and water (thesis III.1, III.2.2).

Discretisation (METHODS.md sections 2-7; choices documented in docs/fluid.md):
- velocity P2 (VectorH1), pressure P1, level set P1 (phi < 0 water);
- rho, mu = water + (air - water) H_eps(phi), eps = 1.5 h_surface (thesis III.23);
- balanced-force pressure split p = p_d + P(phi), P(phi) = -g int_0^phi rho(s) ds, so the
  momentum source is g rho (grad phi - e_z) (zero for still water, exactly);
- incremental pressure-correction (Chorin-Temam-Goda) splitting, backward Euler:
  1. level set: SUPG transport with the corrected velocity, mass correction, redistancing;
  2. predictor: rho (u* - u~)/dt + rho (u~ . grad) u~ - div(2 mu eps(u*)) + relaxation
     = -grad p_d^n + g rho (grad phi - e_z), with rho = rho(phi^{n+1}) (convection=
     "explicit", the default; "skew": ((rho^{n+1} + rho^n)/2 u* - rho^n u~)/dt and the
     implicit skew-symmetric convection, energy-stable, see _build_forms); by default
     (viscous_form="split") the stress form 2 mu eps(u*) : eps(v) is written
     2 mu grad u* : grad v - 2 mu skew(grad u) : grad v with the second part (zero for
     irrotational flow) taken at u~n, so one scalar matrix serves every velocity
     component (see TwoPhaseSolver);
  3. pressure increment: (1/rho grad psi, grad q) = (u*/dt, grad q), psi = 0 at the
     atmosphere; p_d^{n+1} = p_d^n + psi; u~^{n+1} = u* - dt grad(psi)/rho (kept as a
     CoefficientFunction, not projected).
  time_scheme="bdf2" (second order, beyond the thesis): the same three steps with the
  BDF2 derivative (a0 f^{n+1} + a1 f^n + a2 f^{n-1})/dt (variable-step weights; backward
  Euler at the first step) in the level-set transport and the predictor, a0/dt in the
  projection (u~ = u* - (dt/a0) grad(psi)/rho), and the convecting velocity extrapolated
  to t^{n+1}, u_e = (1 + w) u~n - w u~{n-1}, w = dt^{n+1}/dt^n, in the transport, the
  convection and the lagged viscous part; u~{n-1} enters the time derivative exactly
  (u*^{n-1}, psi^{n-1} and rho^{n-1} kept), and at a redistancing phi^n is redistanced
  with phi^{n+1}.  Explicit convection only, no moving walls yet.
  All rho-weighted forms use ONE quadrature rule: then the discrete pressure operator
  dominates B^T M_rho^{-1} B (Cauchy-Schwarz per quadrature point) and the splitting is
  stable; with the default rules (one point for the P1 Laplacian, several for the P2
  mass) the pressure-increment iteration amplifies roundoff in the smoothing band.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Callable, Sequence

import numpy as np
import ngsolve
import ngsolve.krylovspace
from ngsolve import CF, BND, GridFunction, Sym, InnerProduct, grad

from moorfsi.errors import DivergenceError
from moorfsi.constants import (AIR_DENSITY, AIR_KINEMATIC_VISCOSITY, FRESH_WATER_DENSITY, GRAVITY,
                               WATER_KINEMATIC_VISCOSITY)
from moorfsi.fluid import interface, parallel
from moorfsi.fluid.mesh import Tank
from moorfsi.fluid.rigid_fields import wall_normal_sign


@dataclass
class FluidProperties:
    """Thesis Table V.2 defaults: densities kg/m^3, kinematic viscosities m^2/s, g m/s^2."""

    rho_water: float = FRESH_WATER_DENSITY
    rho_air: float = AIR_DENSITY
    nu_water: float = WATER_KINEMATIC_VISCOSITY
    nu_air: float = AIR_KINEMATIC_VISCOSITY
    gravity: float = GRAVITY


@dataclass
class FluidRelaxationZone:
    """Momentum source -rho alpha_b alpha_0 (u - u_target) in x_start < x < x_end (thesis III.64-65).

    The solver's zone (NGSolve CoefficientFunctions); :class:`moorfsi.waves.RelaxationZone`
    is the pointwise NumPy description of a generation/absorption zone.

    boundary_side: "left" or "right", the end where d = 1 (full forcing);
    alpha_0: strength (1/s), 30/T in the thesis;
    target_velocity: callable t -> vector CoefficientFunction (m/s), None for absorption
    (u_target = 0).  The generation zone's target comes from moorfsi.waves.
    water_only: weight the source by 1 - H_eps(phi) (the air in the zone is not relaxed).
    """

    x_start: float
    x_end: float
    boundary_side: str
    alpha_0: float
    target_velocity: Callable[[float], ngsolve.CoefficientFunction] | None = None
    #: relax the water only: the source is weighted by 1 - H_eps(phi) of the solver's
    #: level set, so the air in the zone is left free (moorfsi.fluid.wavemaker air="free")
    water_only: bool = False

    def blending(self):
        """alpha_b = (exp(d^3.5) - 1)/(e - 1) inside the zone, 0 outside (CoefficientFunction)."""
        length = self.x_end - self.x_start
        if self.boundary_side == "left":
            d = (self.x_end - ngsolve.x) / length
        elif self.boundary_side == "right":
            d = (ngsolve.x - self.x_start) / length
        else:
            raise ValueError(f"FluidRelaxationZone.boundary_side must be 'left' or 'right', got {self.boundary_side!r}")
        tol = 1e-12 * length
        inside = (ngsolve.IfPos(ngsolve.x - self.x_start + tol, 1.0, 0.0)
                  * ngsolve.IfPos(self.x_end - ngsolve.x + tol, 1.0, 0.0))
        dpos = ngsolve.IfPos(d, d, 0.0)
        return inside * (ngsolve.exp(dpos ** 3.5) - 1) / (math.e - 1)


@dataclass
class StepInfo:
    time: float
    dt: float
    cfl: float
    max_velocity: float
    water_volume: float
    mass_shift: float


class FluidDivergenceError(DivergenceError):
    """A two-phase step that met a non-finite value; the solver is back at ``state``."""


class TwoPhaseSolver:
    """Air-water flow in a tank with free-slip walls and an atmosphere top.

    mesh: from moorfsi.fluid.mesh.tank_mesh (boundaries left/right/bottom/top, front/back
    in 3D); h_surface: element size at the free surface (m), sets eps = epsilon_factor *
    h_surface; redistance_every: steps between geometric redistancing (0: never);
    air_artificial_viscosity (m^2/s): added to nu_air, weighted by H_eps(phi), so it acts
    in the air and the air side of the smoothing band only.  It damps the air of the band,
    which the water's pressure gradient accelerates (density ratio 830, P1 pressure) and
    which otherwise makes the flow unstable (docs/fluid.md, docs/sloshing.md: what it
    balances).
    rotational_viscosity (m^2/s, default 0) and rotational_smagorinsky (C, default 0): a
    viscosity rho nu_r (curl u, curl v), nu_r = rotational_viscosity + (C h)^2 |curl u~n|
    (h the element size), that acts on the vorticity only, so it leaves irrotational flow
    (a wave, a sloshing mode, still water) alone and damps the grid-scale vorticity that
    the explicit convection piles up in the nearly inviscid water of a long wave-tank run
    (docs/wave_tank.md, "Why the 40-period tank broke down").  The Smagorinsky-like part
    is large only where the vorticity is, and vanishes as h -> 0.  Written like the split
    stress form: rho nu_r grad u* : grad v implicit, rho nu_r (grad u~n)^T : grad v
    lagged (the two cancel on irrotational flow); "full": the curl-curl form implicit.
    compile_forms: compile the form integrands to C++ (``Compile(realcompile=True)``:
    about 3x faster assembly, 5-10 s of compiler time per form, once); None (default)
    does so for meshes of REALCOMPILE_ELEMENTS elements and more, where it pays off.
    viscous_form: "split" (default): the predictor's stress form 2 mu eps(u):eps(v) is
    written 2 mu grad u : grad v - 2 mu skew(grad u) : grad v.  The first part is
    implicit and acts on each component alone; the second, the only coupling of the
    components, is taken at the corrected velocity u~n of the last step.  It vanishes
    for irrotational flow (the water of a wave or a sloshing mode), so there the split is
    the implicit form.  The predictor matrix is one scalar P2 matrix shared by the
    components, each solved by its own CG: a quarter of the element-matrix entries to
    assemble and half the matrix entries read per CG iteration (docs/fluid.md, Speed).  Stability: with D the stress form and A = mu grad :
    grad, 0 <= D <= 2A pointwise (D - 2A is minus 2 mu |skew grad u|^2), so the viscous
    step alone, (M/dt + 2A) u^{n+1} = (M/dt + 2A - D) u^n with mu frozen, has
    amplification factors in (0, 1] at any viscosity.  Implicit A with the transposed
    part lagged (D = A + B, -A <= B <= A) would be only marginally stable (factors down
    to -1 for pure-strain modes), which is why it is not used (docs/fluid.md).  "full": the coupled implicit form (vector matrix, one CG), for
    viscosity-dominated rotational flows, where the lag costs accuracy.
    time_scheme: "euler" (default, the thesis's backward-Euler splitting) or "bdf2" (second
    order; the module docstring; explicit convection and fixed walls only).
    """

    VISCOUS_FORMS = ("split", "full")
    CONVECTIONS = ("explicit", "skew")
    TIME_SCHEMES = ("euler", "bdf2")
    #: BDF2's explicit convection: streamline diffusion of rho delta (c.grad u*, c.grad v)
    #: with delta = dt min(1, BDF2_STREAMLINE_COURANT C^2), C = |c| dt / h.  Extrapolated
    #: explicit convection under BDF2 grows a Fourier mode of |c| k dt = y by about
    #: 0.75 y^4 per step; the smallest delta / dt that keeps every mode up to k h = 2 pi
    #: stable is 30 C^2 at C = 0.01, 42 C^2 at C = 0.1 and 0.88 above C = 0.3 (a root scan
    #: of the one-mode recurrence), so delta is O(dt^3 / h^2): second order at a fixed mesh
    BDF2_STREAMLINE_COURANT = 45.0
    WALL_CONDITIONS = ("no-slip", "slip")
    #: slip walls: the penalty on (u - w).n is SLIP_PENALTY rho h / dt per unit area
    SLIP_PENALTY = 100.0

    REALCOMPILE_ELEMENTS = 20000
    #: CG stop: preconditioned residual / that of the rhs (its effect on the sloshing gauge
    #: signal against the dt-halving difference: docs/fluid.md, Speed)
    VELOCITY_TOLERANCE = 1e-6
    #: velocities u*^n, u*^{n-1}, ... extrapolated in time for the CG's first guess
    EXTRAPOLATION_STATES = 3

    def __init__(self, mesh: ngsolve.Mesh, h_surface: float,
                 properties: FluidProperties | None = None, epsilon_factor: float = 1.5,
                 redistance_every: int = 10, relaxation_zones: list[FluidRelaxationZone] | None = None,
                 quadrature_order: int | None = None, air_artificial_viscosity: float = 1e-2,
                 compile_forms: bool | None = None, viscous_form: str = "split",
                 moving_walls: Sequence[str] = (), mesh_velocity: GridFunction | None = None,
                 wall_condition: str = "no-slip",
                 rotational_viscosity: float = 0.0, rotational_smagorinsky: float = 0.0,
                 convection: str = "explicit", time_scheme: str = "euler"):
        if not h_surface > 0:
            raise ValueError(f"h_surface must be > 0, got {h_surface!r}")
        if viscous_form not in self.VISCOUS_FORMS:
            raise ValueError(f"viscous_form must be one of {self.VISCOUS_FORMS}, got {viscous_form!r}")
        self.viscous_form = viscous_form
        if convection not in self.CONVECTIONS:
            raise ValueError(f"convection must be one of {self.CONVECTIONS}, got {convection!r}")
        self.convection = convection
        if time_scheme not in self.TIME_SCHEMES:
            raise ValueError(f"time_scheme must be one of {self.TIME_SCHEMES}, got {time_scheme!r}")
        if time_scheme == "bdf2" and convection != "explicit":
            raise ValueError(f"time_scheme = 'bdf2' needs convection = 'explicit', got {convection!r}")
        if time_scheme == "bdf2" and (moving_walls or mesh_velocity is not None):
            raise ValueError("time_scheme = 'bdf2' is not available with moving bodies or an ALE mesh "
                             "yet (the history fields would have to move with the mesh); use 'euler'")
        self.time_scheme = time_scheme
        self.mesh = mesh
        self.dim = mesh.dim
        self.props = properties or FluidProperties()
        self.eps = epsilon_factor * h_surface
        self.h_min = h_surface
        self.redistance_every = redistance_every
        self.realcompile = (mesh.ne >= self.REALCOMPILE_ELEMENTS) if compile_forms is None else bool(compile_forms)
        self.velocity_iterations = 0
        self.relaxation_zones = relaxation_zones or []
        #: callables hook(solver, t_new, dt) run after the level-set transport of each step
        #: (e.g. the level-set relaxation of moorfsi.fluid.wavemaker)
        self.level_set_hooks: list[Callable] = []
        #: wave inlet (Table III.2): callable t -> vector CF, the Dirichlet u_x on `left`
        #: (None: a free-slip wall, u_x = 0); set by moorfsi.fluid.wavemaker
        self.inlet_velocity: Callable[[float], ngsolve.CoefficientFunction] | None = None
        #: body walls (boundary names): no-slip walls moving with a body; their velocity
        #: (a vector CF, m/s) is wall_velocities[name], set before each step (default 0)
        unknown = set(moving_walls) - set(mesh.GetBoundaries())
        if unknown:
            raise ValueError(f"moving_walls {sorted(unknown)} are not boundaries of the mesh "
                             f"(boundaries: {sorted(set(mesh.GetBoundaries()))})")
        self.moving_walls = tuple(moving_walls)
        #: "no-slip": u = the wall's velocity (Dirichlet); "slip": only u.n = w.n, by a
        #: penalty on the wall (the tangential velocity and the contact line are free)
        if wall_condition not in self.WALL_CONDITIONS:
            raise ValueError(f"wall_condition must be one of {self.WALL_CONDITIONS}, got {wall_condition!r}")
        if wall_condition == "slip" and viscous_form == "split" and self.moving_walls:
            raise ValueError("wall_condition = 'slip' couples the velocity components on the wall: "
                             "it needs viscous_form = 'full'")
        self.wall_condition = wall_condition
        self.wall_velocities: dict[str, ngsolve.CoefficientFunction] = {}
        #: the mesh velocity w (m/s) of an ALE mesh (moorfsi.fluid.ale.MeshMotion's): the
        #: convection and the level-set transport use u - w (IV.39)
        self.mesh_velocity = mesh_velocity
        element = ngsolve.TRIG if self.dim == 2 else ngsolve.TET
        rule = ngsolve.IntegrationRule(element, quadrature_order or 4)
        self.dx = ngsolve.dx(intrules={element: rule})
        vertical = self.dim - 1
        self.e_z = CF((0, 1)) if self.dim == 2 else CF((0, 0, 1))
        self.z = ngsolve.y if self.dim == 2 else ngsolve.z
        walls = "".join("|" + name for name in self.moving_walls) if wall_condition == "no-slip" else ""
        if self.dim == 2:
            self.V = ngsolve.VectorH1(mesh, order=2, dirichletx="left|right|top" + walls,
                                      dirichlety="bottom" + walls)
        else:
            self.V = ngsolve.VectorH1(mesh, order=2, dirichletx="left|right|top" + walls,
                                      dirichlety="front|back|top" + walls, dirichletz="bottom" + walls)
        del vertical
        self.Q = ngsolve.H1(mesh, order=1, dirichlet="top")
        self.L = ngsolve.H1(mesh, order=1)
        self.velocity = GridFunction(self.V)        # u* of the last step
        self.pressure_d = GridFunction(self.Q)      # p_d = p - P(phi)
        self.increment = GridFunction(self.Q)       # psi of the last step
        self.phi = GridFunction(self.L)
        self._phi_previous = GridFunction(self.L)     # phi^n during a step
        self.time = 0.0
        self.step_count = 0
        self._velocity_history: list = []     # (time s, u* vector), newest last
        self._dt = ngsolve.Parameter(1e-3)
        #: the projection's step dt / a0 of the last step (a0 the BDF weight of u^{n+1}: 1
        #: for backward Euler, 3/2 for BDF2 at a constant step): u~ = u* - it grad(psi) / rho
        self._projection_step = ngsolve.Parameter(1e-3)
        #: BDF2: a restart (backward Euler) is due at the next step (no history yet)
        self._bdf_restart = True
        self.redistancer = interface.GeometricRedistancer(mesh)
        #: the present vertex positions (n_vertices, dim), m, on an ALE mesh (mesh_moved);
        #: None while the mesh has not moved
        self.vertex_coordinates: np.ndarray | None = None
        self.target_volume = None
        #: water volume flux in through the wave inlet (m^3/s; m^2/s in 2D), from the last
        #: step: the mass correction's target grows by dt times it (a wavemaker's inflow is
        #: not a loss of mass to be corrected)
        self.inlet_water_flux = 0.0
        p = self.props
        H = interface.heaviside(self.phi, self.eps)
        self.rho = p.rho_water + (p.rho_air - p.rho_water) * H
        # rho^n at the quadrature points, as in the pressure increment of the last step
        self.rho_previous = self._density(self._phi_previous)
        if air_artificial_viscosity < 0:
            raise ValueError(f"air_artificial_viscosity must be >= 0, got {air_artificial_viscosity!r}")
        nu_air = p.nu_air + air_artificial_viscosity
        if not (rotational_viscosity >= 0 and math.isfinite(rotational_viscosity)):
            raise ValueError(f"rotational_viscosity must be >= 0 (m^2/s), got {rotational_viscosity!r}")
        self.rotational_viscosity = float(rotational_viscosity)
        if not (rotational_smagorinsky >= 0 and math.isfinite(rotational_smagorinsky)):
            raise ValueError(f"rotational_smagorinsky must be >= 0, got {rotational_smagorinsky!r}")
        self.rotational_smagorinsky = float(rotational_smagorinsky)
        self.mu = p.rho_water * p.nu_water + (p.rho_air * nu_air - p.rho_water * p.nu_water) * H
        self.P = interface.hydrostatic_potential(self.phi, self.eps, p.rho_water, p.rho_air, p.gravity)
        self.gravity_force = p.gravity * self.rho * (grad(self.phi) - self.e_z)

    # --- fields -------------------------------------------------------------------------
    def _density(self, level_set):
        """rho_w + (rho_a - rho_w) H_eps(level_set) (kg/m^3), a CoefficientFunction."""
        p = self.props
        return p.rho_water + (p.rho_air - p.rho_water) * interface.heaviside(level_set, self.eps)

    @property
    def corrected_velocity(self):
        """u~ = u* - dt grad(psi)/rho (the discretely divergence-free velocity), m/s."""
        return self.velocity - self._projection_step * grad(self.increment) / self.rho

    @property
    def pressure(self):
        """Physical pressure p = p_d + P(phi) (Pa), a CoefficientFunction."""
        return self.pressure_d + self.P

    def mesh_moved(self, vertex_coordinates) -> None:
        """Tell the solver its mesh was deformed (ALE): the redistancing geometry follows
        the new vertex positions (n_vertices, dim), m, and the mass correction the new
        element areas; ``vertex_coordinates`` keeps them for the level-set hooks (the wave
        maker's zones relax phi towards targets at the vertices' present positions)."""
        self.redistancer.points = np.asarray(vertex_coordinates, dtype=float).reshape(-1, self.dim)
        self.vertex_coordinates = self.redistancer.points
        if hasattr(self, "_mass_correction"):
            self._mass_correction.mesh_moved()

    def water_volume(self) -> float:
        return interface.water_volume(self.phi, self.eps, self.mesh)

    # --- initial state ------------------------------------------------------------------
    def set_initial(self, level_set, velocity=None) -> None:
        """Set phi (CF, < 0 in water), u (vector CF, default 0); then the pressure p_d
        from the projection of the initial acceleration (hydrostatic for still water)."""
        self.phi.Set(level_set)
        self.velocity.Set(velocity if velocity is not None else CF((0,) * self.dim))
        self.increment.vec[:] = 0.0
        self._velocity_history = []
        self._bdf_restart = True
        self.target_volume = self.water_volume()
        p, q = self.Q.TnT()
        a = ngsolve.BilinearForm(self.Q, symmetric=True)
        a += 1 / self.rho * grad(p) * grad(q) * self.dx
        f = ngsolve.LinearForm(self.Q)
        f += self.gravity_force / self.rho * grad(q) * self.dx
        a.Assemble()
        f.Assemble()
        self._set_atmosphere_pressure()
        r = f.vec.CreateVector()
        r.data = f.vec - a.mat * self.pressure_d.vec
        self.pressure_d.vec.data += parallel.inverse(a, self.Q, "sparsecholesky") * r

    def _set_atmosphere_pressure(self) -> None:
        """Dirichlet p_d = -P(phi) on the top, so the physical pressure there is 0."""
        if not hasattr(self, "_top_dofs"):
            self._top_dofs = np.array(~self.Q.FreeDofs(), dtype=bool)
            self._top_values = GridFunction(self.Q)
        self._top_values.Set(-self.P, BND, definedon=self.mesh.Boundaries("top"))
        self.pressure_d.vec.FV().NumPy()[self._top_dofs] = self._top_values.vec.FV().NumPy()[self._top_dofs]

    # --- forms (built once; they read the GridFunctions and Parameters) -------------
    def _build_forms(self) -> None:
        dt = self._dt
        rho, rho_old = self.rho, self.rho_previous
        u, v = self.V.TnT()
        p, q = self.Q.TnT()
        self._advecting = GridFunction(self.V)
        # the advected velocity u~n: the advecting one is u~n - w on a moving (ALE) mesh, so
        # the convection is ((u - w) . grad) u (IV.39), not ((u - w) . grad)(u - w)
        self._advected = GridFunction(self.V) if self.mesh_velocity is not None else self._advecting
        # Set into H1(order 2, dim) is ~3x cheaper than into the compound VectorH1 and gives
        # the same values: one scalar P2 numbering, interleaved (x0 y0 x1 y1 ...) there,
        # component blocks (x0 x1 ... y0 y1 ...) in VectorH1
        self._advecting_interleaved = GridFunction(ngsolve.H1(self.mesh, order=2, dim=self.dim))
        self._previous_dt = ngsolve.Parameter(1e-3)
        bdf2 = self.time_scheme == "bdf2"
        if bdf2:
            # BDF2 (a0 u^{n+1} + a1 u~n + a2 u~{n-1}) / dt, the weights set per step (backward
            # Euler 1, -1, 0 at a restart); u~{n-1} is the last step's advecting field, and the
            # convection and level-set transport use the extrapolation to t^{n+1},
            # u_e = e0 u~n + e1 u~{n-1}
            self._bdf_weights = [ngsolve.Parameter(value) for value in (1.0, -1.0, 0.0)]
            self._previous_projection_step = ngsolve.Parameter(1e-3)
            self._older_projection_step = ngsolve.Parameter(1e-3)
            self._corrected_previous = GridFunction(self.V)      # u~{n-1} interpolated (P2)
            self._extrapolated = GridFunction(self.V)            # u_e
            self._phi_older = GridFunction(self.L)               # phi^{n-1} for the transport
            # u~{n-1} = u*^{n-1} - s grad(psi^{n-1}) / rho(phi^{n-1}) exactly, as u~n: its P2
            # interpolation differs by s x the interpolation error of grad(psi) / rho, O(dt^2)
            # but O(1) in space across the interface, and an O(dt) error once divided by dt
            self._velocity_older = GridFunction(self.V)
            self._increment_older = GridFunction(self.Q)
            self._phi_density_older = GridFunction(self.L)
            self._stash = {"velocity": self.velocity.vec.CreateVector(),
                           "increment": self.increment.vec.CreateVector()}
        self._time_new = ngsolve.Parameter(0.0)
        compiled = lambda cf: interface.compile_cf(cf, self.realcompile)   # noqa: E731
        # relaxation zones (III.64): -rho alpha_b alpha_0 (u - u_target), summed over zones
        relaxation_rate, relaxation_target = CF(0.0), CF((0.0,) * self.dim)
        for zone in self.relaxation_zones:
            rate = zone.alpha_0 * zone.blending()
            if zone.water_only:
                rate = rate * (1 - interface.heaviside(self.phi, self.eps))
            relaxation_rate = relaxation_rate + rate
            if zone.target_velocity is not None:
                # a GridFunction target updated in place (moorfsi.fluid.wavemaker's P1
                # field) enters the form directly; any other CF is interpolated each step
                first = zone.target_velocity(0.0)
                zone._target_in_place = isinstance(first, GridFunction)
                zone._target = first if zone._target_in_place else GridFunction(self.V)
                relaxation_target = relaxation_target + rate * zone._target
        self.relaxation_rate = relaxation_rate     # alpha_0 alpha_b (1/s), summed over zones
        # mass + viscosity + the Taylor-Galerkin streamline diffusion (dt/2)(u.grad u*,
        # u.grad v): it keeps the explicit convection stable (forward Euler alone amplifies
        # by 1 + (|u| k dt)^2 per step: sloshing grew x2 per 0.25 s without it) and the
        # matrix symmetric
        skew = self.convection == "skew"
        if bdf2:
            a0, a1, a2 = self._bdf_weights
            corrected_now = self.velocity - self._previous_projection_step * grad(self.increment) / rho_old
            rho_older = self._density(self._phi_density_older)
            corrected_older = self._velocity_older - self._older_projection_step * grad(self._increment_older) / rho_older
            force = (-rho / dt * (a1 * corrected_now + a2 * corrected_older)
                     - rho * (grad(self._extrapolated) * self._extrapolated)
                     - grad(self.pressure_d) + self.gravity_force)
        elif skew:
            # rho^n u~n = rho^n u*n - dt^n grad psi^n: the 1/rho of the correction cancels
            force = (rho_old / dt * self.velocity - self._previous_dt / dt * grad(self.increment)
                     - grad(self.pressure_d) + self.gravity_force)
        else:
            old_correction = self._previous_dt * grad(self.increment) / rho_old   # u~n = u*n - correction
            force = (rho / dt * (self.velocity - old_correction) - rho * (grad(self._advected) * self._advecting)
                     - grad(self.pressure_d) + self.gravity_force)
        if any(zone.target_velocity is not None for zone in self.relaxation_zones):
            force = force + rho * relaxation_target
        rhs = force * v
        if self.viscous_form == "split":
            # one scalar P2 space for every component (the VectorH1 component numbering);
            # no Dirichlet dofs here: each component's CG masks its own (_solve_components)
            self._component_space = ngsolve.H1(self.mesh, order=2)
            u, v_component = self._component_space.TnT()
            viscous = 2 * self.mu * grad(u) * grad(v_component)
            # 2 mu eps(u):eps(v) - 2 mu grad u : grad v = -2 mu skew(grad u) : grad v, at u~n
            gradient = grad(self._extrapolated if bdf2 else self._advected)
            rhs = rhs + self.mu * InnerProduct(gradient - gradient.trans, grad(v))
            nu_r = self._rotational_nu(gradient)
            if nu_r is not None:
                # rho nu_r curl u . curl v = rho nu_r (grad u - grad u^T) : grad v, the
                # transposed part at u~n (zero in total for irrotational flow)
                viscous = viscous + rho * nu_r * grad(u) * grad(v_component)
                rhs = rhs + rho * nu_r * InnerProduct(gradient.trans, grad(v))
            self._m = ngsolve.BilinearForm(self._component_space, symmetric=not skew)
        else:
            v_component = v
            viscous = 2 * self.mu * InnerProduct(Sym(grad(u)), Sym(grad(v)))
            nu_r = self._rotational_nu(grad(self._extrapolated if bdf2 else self._advected))
            if nu_r is not None:
                viscous = viscous + rho * nu_r * InnerProduct(grad(u) - grad(u).trans, grad(v))
            self._m = ngsolve.BilinearForm(self.V, symmetric=not skew)
        if skew:
            # Guermond-Quartapelle: ((rho^{n+1} + rho^n)/2 u* - rho^n u~n)/dt plus the
            # skew-symmetric convection (1/2)[rho^n (c.grad u*).v - rho^n (c.grad v).u*],
            # c = u~n - w: tested with u* it gives the kinetic energy change
            # (rho^{n+1}|u*|^2 - rho^n|u~n|^2)/(2 dt) + dissipation, whatever the level set
            # did to rho, so no energy enters where the interface moved (docs/fluid.md)
            c = self._advecting
            convective = (grad(u) * c) * v_component - (grad(v_component) * c) * u
            matrix = (rho + rho_old) / (2 * dt) * u * v_component + viscous + rho_old / 2 * convective
        elif bdf2:
            c = self._extrapolated
            courant_squared = (ngsolve.Norm(c) * dt / ngsolve.specialcf.mesh_size) ** 2
            delta = dt * ngsolve.IfPos(1 - self.BDF2_STREAMLINE_COURANT * courant_squared,
                                       self.BDF2_STREAMLINE_COURANT * courant_squared, 1.0)
            matrix = (a0 * rho / dt * u * v_component + viscous
                      + rho * delta * (grad(u) * c) * (grad(v_component) * c))
        else:
            matrix = (rho / dt * u * v_component + viscous
                      + rho * dt / 2 * (grad(u) * self._advecting) * (grad(v_component) * self._advecting))
        if self.relaxation_zones:
            matrix = matrix + rho * relaxation_rate * u * v_component
        self._m += compiled(matrix) * self.dx
        self._f = ngsolve.LinearForm(self.V)
        self._f += compiled(rhs) * self.dx
        self._a = ngsolve.BilinearForm(self.Q, symmetric=True)
        self._a += compiled(1 / rho * grad(p) * grad(q)) * self.dx
        self._g = ngsolve.LinearForm(self.Q)
        # the projection's rate a0 / dt (1 / dt for backward Euler)
        projection_rate = self._bdf_weights[0] / dt if bdf2 else 1 / dt
        self._g += compiled((self.velocity * projection_rate if bdf2 else self.velocity / dt) * grad(q)) * self.dx
        # u~n for the Set of the advecting velocity, compiled (~25 % cheaper Set, same values)
        advecting = self.corrected_velocity
        if self.mesh_velocity is not None:
            advecting = advecting - self.mesh_velocity
        self._corrected_velocity_compiled = compiled(advecting)
        if self.mesh_velocity is not None:
            self._plain_corrected_compiled = compiled(self.corrected_velocity)
        # the Dirichlet values of the velocity (wave inlet, moving walls), lifted out of the solve
        self._inlet_lift = GridFunction(self.V)
        self._wall_velocity = GridFunction(self.V)     # the moving walls' velocity, on the walls
        # the velocity dofs on the moving walls (no-slip: their lift is _wall_velocity's values)
        self._wall_dofs = np.zeros(self.V.ndof, dtype=bool)
        for wall in self.moving_walls:
            for element in self.mesh.Boundaries(wall).Elements():
                self._wall_dofs[[d for d in self.V.GetDofNrs(element) if d >= 0]] = True
        self._has_lift = self.inlet_velocity is not None or (bool(self.moving_walls)
                                                             and self.wall_condition == "no-slip")
        for wall in self.moving_walls:
            # the projection keeps the wall's normal flux: int_wall q u~.n_out, n_out = -n_body
            n_body = wall_normal_sign(self.mesh, wall) * ngsolve.specialcf.normal(self.dim)
            on_wall = ngsolve.ds(definedon=self.mesh.Boundaries(wall))
            self._g += projection_rate * (self._wall_velocity * n_body) * q * on_wall
            if self.wall_condition == "slip":
                penalty = self.SLIP_PENALTY * rho * ngsolve.specialcf.mesh_size / dt
                self._m += penalty * (u * n_body) * (v * n_body) * on_wall
                self._f += penalty * (self._wall_velocity * n_body) * (v * n_body) * on_wall
        if self.inlet_velocity is not None:
            # the projection keeps the inlet's normal flux: (u~, grad q) = int_left q u~.n ds
            # with u~.n = -u_inlet_x; without this term (u~, grad q) = 0 makes the left wall
            # impermeable for u~ and the level set never receives the inflowing water
            self._g += projection_rate * self._inlet_lift[0] * q * ngsolve.ds(definedon=self.mesh.Boundaries("left"))
            # the water part of the inlet's flux (m^2/s in 2D), integrated over `left`
            self._inlet_flux_integrand = (1 - interface.heaviside(self.phi, self.eps)) * self._inlet_lift[0]
        self._scaled_rhs = self.velocity.vec.CreateVector()
        self._velocity_fixed = ~np.array(self.V.FreeDofs(), dtype=bool)
        if self.viscous_form == "split":
            count = self._component_space.ndof
            if self.V.ndof != self.dim * count:
                raise RuntimeError(f"VectorH1 has {self.V.ndof} dofs, not {self.dim} x {count}")
            # component i of the velocity vector: entries i*count ... (i+1)*count - 1
            self._component_slices = [slice(i * count, (i + 1) * count) for i in range(self.dim)]
            self._component_free = [ngsolve.BitArray(list(~self._velocity_fixed[part]))
                                    for part in self._component_slices]
            component = GridFunction(self._component_space).vec   # the space's (parallel) dofs
            self._component_rhs = [component.CreateVector() for _ in range(self.dim)]
            self._component_work = {name: component.CreateVector() for name in ("scaled", "solution", "lift")}
        self._pressure_inverse = None
        self._mass_correction = interface.MassCorrection(self.phi, self.eps)
        self._transport = interface.LevelSetTransport(self.phi, self._extrapolated if bdf2 else self._advecting,
                                                      self.dx, realcompile=self.realcompile, element_tau=True,
                                                      older=self._phi_older if bdf2 else None)

    def _rotational_nu(self, gradient):
        """The rotational viscosity nu_r + (C h)^2 |curl u~n| (m^2/s; h NGSolve's element
        size, ``gradient`` that of u~n) as a CF; None when both parts are zero."""
        c = self.rotational_smagorinsky
        if not self.rotational_viscosity and not c:
            return None
        nu = CF(self.rotational_viscosity)
        if c:
            if self.dim == 2:
                curl_squared = (gradient[2] - gradient[1]) ** 2      # (d u_z/dx - d u_x/dz)^2
            else:
                skew = gradient - gradient.trans
                curl_squared = 0.5 * InnerProduct(skew, skew)
            nu = nu + (c * ngsolve.specialcf.mesh_size) ** 2 * ngsolve.sqrt(curl_squared + 1e-30)
        return nu

    # --- one step -----------------------------------------------------------------------
    def step(self, dt: float) -> StepInfo:
        """Advance by dt (s): level set, predictor, pressure increment.  A step that meets
        a non-finite value restores the state before it and raises
        :class:`FluidDivergenceError` carrying that state."""
        if not hasattr(self, "_m"):
            self._build_forms()
        if self.target_volume is None:
            raise RuntimeError("TwoPhaseSolver.step: call set_initial first")
        good = self.snapshot()
        try:
            return self._step(dt)
        except FloatingPointError as error:
            self.restore(good)
            raise FluidDivergenceError(f"{error}; state restored to the last good step "
                                       f"(t = {good['time']:.6g} s)", state=good, time=good["time"],
                                       diagnosis="lower dt_max or cfl_max, or refine the mesh at "
                                                 "the free surface") from None

    def _step(self, dt: float) -> StepInfo:        # 1. free surface at t + dt, moved by the corrected velocity u~n
        bdf2 = self.time_scheme == "bdf2"
        if bdf2:
            self._corrected_previous.vec.data = self._advecting.vec       # u~{n-1}
        self._advecting_interleaved.Set(self._corrected_velocity_compiled)
        interleaved = self._advecting_interleaved.vec.FV().NumPy()
        self._advecting.vec.FV().NumPy()[:] = interleaved.reshape(-1, self.dim).T.ravel()
        if self.mesh_velocity is not None:
            self._advecting_interleaved.Set(self._plain_corrected_compiled)
            self._advected.vec.FV().NumPy()[:] = interleaved.reshape(-1, self.dim).T.ravel()
        if bdf2:     # u_e = e0 u~n + e1 u~{n-1}: the convecting velocity at t^{n+1}
            weights, (e0, e1) = self._bdf_coefficients(dt)
            self._extrapolated.vec.data = e0 * self._advecting.vec + e1 * self._corrected_previous.vec
            for parameter, value in zip(self._bdf_weights, weights):
                parameter.Set(value)
            self._stash["velocity"].data = self.velocity.vec         # u*^n, psi^n: the next
            self._stash["increment"].data = self.increment.vec       # step's older fields
        self._phi_previous.vec.data = self.phi.vec
        self._transport(dt, weights if bdf2 else None)
        for hook in self.level_set_hooks:
            hook(self, self.time + dt, dt)
        self.step_count += 1
        redistanced = bool(self.redistance_every and self.step_count % self.redistance_every == 0)
        if redistanced:
            self.redistancer(self.phi)
        # the water that came in through the wave inlet (u~n's boundary values) during dt
        self.target_volume += dt * self.inlet_water_flux
        shift, volume = self._mass_correction(self.target_volume)
        self._set_atmosphere_pressure()
        # 2. velocity predictor with rho^{n+1}
        self._previous_dt.Set(self._dt.Get())
        self._dt.Set(dt)
        if bdf2:
            self._older_projection_step.Set(self._previous_projection_step.Get())
            self._previous_projection_step.Set(self._projection_step.Get())
            self._projection_step.Set(dt / weights[0])
        else:
            self._projection_step.Set(dt)
        t_new = self.time + dt
        for zone in self.relaxation_zones:
            if zone.target_velocity is not None:
                target = zone.target_velocity(t_new)
                if not zone._target_in_place:
                    zone._target.Set(target)
                elif target is not zone._target:
                    raise RuntimeError("FluidRelaxationZone.target_velocity returned a new GridFunction; "
                                       "update the first one in place")
        if self.moving_walls:
            # one Set over all the walls: a Set on one boundary zeroes every other dof, so a
            # Set per wall would keep only the last wall's velocity
            zero = CF((0.0,) * self.dim)
            per_wall = self.mesh.BoundaryCF({wall: self.wall_velocities.get(wall, zero)
                                             for wall in self.moving_walls}, default=zero)
            self._wall_velocity.Set(per_wall, BND, definedon=self.mesh.Boundaries("|".join(self.moving_walls)))
        self._m.Assemble()
        self._f.Assemble()
        if self.inlet_velocity is not None:   # lift the inlet values, solve for the rest
            if not hasattr(self, "_inlet_flux_integrand"):
                raise RuntimeError("TwoPhaseSolver.inlet_velocity was set after the first step; "
                                   "set it before (the projection's inlet term is built then)")
            self._inlet_lift.Set(self.inlet_velocity(t_new), BND, definedon=self.mesh.Boundaries("left"))
            self.inlet_water_flux = ngsolve.Integrate(self._inlet_flux_integrand, self.mesh, BND,
                                                      definedon=self.mesh.Boundaries("left"))
        if self.moving_walls and self.wall_condition == "no-slip":
            lift, values = self._inlet_lift.vec.FV().NumPy(), self._wall_velocity.vec.FV().NumPy()
            lift[self._wall_dofs] = values[self._wall_dofs]
        if self._has_lift and self.viscous_form == "full":   # split: per component in _solve_components
            self._f.vec.data -= self._m.mat * self._inlet_lift.vec
        self._solve_predictor()
        if self._has_lift:
            self.velocity.vec.data += self._inlet_lift.vec
        # 3. pressure increment (same quadrature rule), psi = 0 at the atmosphere
        self._a.Assemble()
        self._g.Assemble()
        if parallel.is_distributed(self.mesh):
            self._pressure_inverse = parallel.inverse(self._a, self.Q, "sparsecholesky")
        elif self._pressure_inverse is None:
            self._pressure_inverse = self._a.mat.Inverse(self.Q.FreeDofs(), inverse="sparsecholesky")
        else:
            self._pressure_inverse.Update()    # serial: new values, the ordering and pattern kept
        self.increment.vec.data = self._pressure_inverse * self._g.vec
        self.pressure_d.vec.data += self.increment.vec
        self.time = t_new
        if bdf2:
            # phi^n for the next step's BDF2; redistanced with phi^{n+1}, so that both are
            # distance functions and the time difference sees only the motion
            self._phi_older.vec.data = self._phi_previous.vec
            self._phi_density_older.vec.data = self._phi_previous.vec   # the rho of u~n
            if redistanced:
                self.redistancer(self._phi_older)
            self._velocity_older.vec.data = self._stash["velocity"]
            self._increment_older.vec.data = self._stash["increment"]
            self._bdf_restart = False
        umax = parallel.max_abs(self.velocity.vec, self.mesh)   # all ranks (collective)
        if not np.isfinite(umax):
            raise FloatingPointError(f"TwoPhaseSolver.step: non-finite velocity at t = {t_new:.6g} s")
        return StepInfo(time=self.time, dt=dt, cfl=umax * dt / self.h_min, max_velocity=umax,
                        water_volume=volume, mass_shift=shift)

    def _bdf_coefficients(self, dt: float):
        """BDF2 weights (a0, a1, a2) of u^{n+1}, u^n, u^{n-1} (times 1/dt) and the
        extrapolation weights (e0, e1) of u^n, u^{n-1} to t^{n+1}, for the step dt (s) after
        one of self._dt (variable-step BDF2, omega = dt / dt_previous); backward Euler and
        a constant extrapolation at a restart."""
        if self._bdf_restart:
            return (1.0, -1.0, 0.0), (1.0, 0.0)
        omega = dt / self._dt.Get()
        return ((1 + 2 * omega) / (1 + omega), -(1 + omega), omega ** 2 / (1 + omega)), (1 + omega, -omega)

    # --- the state as a value -------------------------------------------------------
    #: the GridFunctions that make the state (phi^n, u*^n, p_d^n, psi^n)
    STATE_FIELDS = ("velocity", "pressure_d", "increment", "phi")
    #: and with time_scheme = "bdf2" the history (u~n's P2 field, which becomes u~{n-1};
    #: phi^{n-1}; u*^{n-1}, psi^{n-1} and the phi of rho^{n-1})
    BDF_FIELDS = ("advecting", "phi_older", "velocity_older", "increment_older", "phi_density_older")

    def snapshot(self) -> dict:
        """The whole state (copies of this process's vector entries, and scalars): a
        solver built the same way continues from :meth:`restore` of it, to roundoff (its
        pressure matrix is factorised anew, where the running solver refactorises in place:
        1e-14 Pa after three BDF2 steps, tests/test_fluid_bdf2.py).
        Under MPI each rank holds (and saves) its own part."""
        state = {name: getattr(self, name).vec.FV().NumPy().copy() for name in self.STATE_FIELDS}
        history = getattr(self, "_velocity_history", [])
        state["velocity_history_times"] = np.array([t for t, _ in history], dtype=float)
        state["velocity_history"] = np.array([vec.FV().NumPy().copy() for _, vec in history]) \
            if history else np.zeros((0, self.velocity.vec.size))
        previous_dt = self._previous_dt.Get() if hasattr(self, "_previous_dt") else self._dt.Get()
        if self.time_scheme == "bdf2" and hasattr(self, "_bdf_weights") and not self._bdf_restart:
            state.update({"bdf_" + name: getattr(self, "_" + name).vec.FV().NumPy().copy()
                          for name in self.BDF_FIELDS})
            state.update(projection_step=float(self._projection_step.Get()),
                         previous_projection_step=float(self._previous_projection_step.Get()),
                         older_projection_step=float(self._older_projection_step.Get()))
        state.update(time=float(self.time), step_count=int(self.step_count), dt=float(self._dt.Get()),
                     previous_dt=float(previous_dt),
                     target_volume=float(np.nan if self.target_volume is None else self.target_volume),
                     inlet_water_flux=float(self.inlet_water_flux))
        return state

    def restore(self, state: dict) -> None:
        """Set the state from a :meth:`snapshot` (of this solver or one built the same way)."""
        for name in self.STATE_FIELDS:
            values = np.asarray(state[name])
            target = getattr(self, name).vec.FV().NumPy()
            if values.shape != target.shape:
                raise ValueError(f"TwoPhaseSolver.restore: {name} has {values.size} values, the "
                                 f"mesh {target.size}: not a snapshot of this case")
            target[:] = values
        self._velocity_history = []
        for t, values in zip(np.asarray(state["velocity_history_times"]), np.asarray(state["velocity_history"])):
            vec = self.velocity.vec.CreateVector()
            vec.FV().NumPy()[:] = values
            self._velocity_history.append((float(t), vec))
        self.time, self.step_count = float(state["time"]), int(state["step_count"])
        self._dt.Set(float(state["dt"]))
        if not hasattr(self, "_m"):
            self._build_forms()
        self._previous_dt.Set(float(state["previous_dt"]))
        self._projection_step.Set(float(state.get("projection_step", state["dt"])))
        if self.time_scheme == "bdf2":
            self._bdf_restart = "bdf_advecting" not in state
            if not self._bdf_restart:
                for name in self.BDF_FIELDS:
                    getattr(self, "_" + name).vec.FV().NumPy()[:] = np.asarray(state["bdf_" + name])
                self._previous_projection_step.Set(float(state["previous_projection_step"]))
                self._older_projection_step.Set(float(state["older_projection_step"]))
        target = float(state["target_volume"])
        self.target_volume = None if np.isnan(target) else target
        self.inlet_water_flux = float(state["inlet_water_flux"])

    def steps(self, time_step, t_end: float | None = None):
        """Step until ``t_end`` (s; forever when None), yielding the :class:`StepInfo` of
        every step.  ``time_step(solver) -> dt`` chooses each step (e.g. the CFL limit of
        ``moorfsi.fluid.run.stable_time_step``); it is cut to land on ``t_end``."""
        while t_end is None or self.time < t_end - 1e-12:
            dt = time_step(self)
            if t_end is not None:
                dt = min(dt, t_end - self.time)
            yield self.step(dt)

    def _solve_predictor(self) -> None:
        """u*: CG + Jacobi from the extrapolated first guess (_extrapolate_velocity), stopped
        at VELOCITY_TOLERANCE times the preconditioned norm of the rhs (the stop of CG from
        a zero guess, so a better guess means fewer iterations).  Split viscous form: one CG
        per component with the shared scalar matrix (_solve_components)."""
        guess = self.velocity.vec
        self._extrapolate_velocity(self.time + self._dt.Get())
        guess.FV().NumPy()[self._velocity_fixed] = 0.0    # Dirichlet (u.n = 0) entries
        if self.viscous_form == "split":
            self._solve_components()
            return
        jacobi = parallel.jacobi(self._m, self.V)
        self._scaled_rhs.data = jacobi * self._f.vec
        threshold = self.VELOCITY_TOLERANCE * math.sqrt(abs(self._rhs_norm_squared(self._scaled_rhs, self._f.vec)))
        if threshold == 0.0:
            guess[:] = 0.0
            return
        solver = self._krylov(self._m.mat, jacobi, threshold)
        solver.Solve(rhs=self._f.vec, sol=guess, initialize=False)
        self.velocity_iterations = solver.iterations

    def _solve_components(self) -> None:
        """The split predictor: for each component i, K u*_i = f_i - K lift_i on its free
        dofs, K the scalar matrix (mass, 2 mu grad : grad, streamline diffusion,
        relaxation).  The stop is that of the coupled CG: the preconditioned residual of
        all components together below VELOCITY_TOLERANCE times that of the rhs (each
        component gets 1/sqrt(dim) of it).  velocity_iterations: summed over the
        components (the matrix-vector products)."""
        matrix = self._m.mat
        jacobi = [parallel.jacobi(self._m, self._component_space, free) for free in self._component_free]
        rhs_all, velocity_all = self._f.vec.FV().NumPy(), self.velocity.vec.FV().NumPy()
        lift_all = self._inlet_lift.vec.FV().NumPy()
        rhs_status, velocity_status = self._f.vec.GetParallelStatus(), self.velocity.vec.GetParallelStatus()
        scaled, solution, lift = (self._component_work[name] for name in ("scaled", "solution", "lift"))
        # the components' right-hand sides (inlet lift subtracted) and their norms first
        squared_norm = 0.0
        for part, preconditioner, rhs in zip(self._component_slices, jacobi, self._component_rhs):
            rhs.FV().NumPy()[:] = rhs_all[part]
            rhs.SetParallelStatus(rhs_status)
            if self._has_lift:
                lift.FV().NumPy()[:] = lift_all[part]
                lift.SetParallelStatus(velocity_status)
                rhs.data -= matrix * lift
            scaled.data = preconditioner * rhs
            squared_norm += abs(self._rhs_norm_squared(scaled, rhs))
        threshold = self.VELOCITY_TOLERANCE * math.sqrt(squared_norm / self.dim)
        if threshold == 0.0:
            velocity_all[:] = 0.0
            return
        self.velocity_iterations = 0
        for part, preconditioner, rhs in zip(self._component_slices, jacobi, self._component_rhs):
            solution.FV().NumPy()[:] = velocity_all[part]
            solution.SetParallelStatus(velocity_status)
            solver = self._krylov(matrix, preconditioner, threshold)
            solver.Solve(rhs=rhs, sol=solution, initialize=False)
            solution.Cumulate()
            velocity_all[part] = solution.FV().NumPy()
            self.velocity_iterations += solver.iterations

    def _rhs_norm_squared(self, scaled, rhs) -> float:
        """The squared norm the predictor's stop is relative to: <J f, f> for CG (the
        preconditioned norm CG measures), |J f|^2 for GMRES (left-preconditioned: it
        measures the Euclidean norm of J r); J the Jacobi preconditioner."""
        if self.convection == "skew":
            return ngsolve.InnerProduct(scaled, scaled)
        return ngsolve.InnerProduct(scaled, rhs)

    def _krylov(self, matrix, preconditioner, threshold: float):
        """CG for the symmetric predictor (explicit convection), GMRES for the
        non-symmetric one (convection="skew"); both stop at ``threshold`` (absolute)."""
        if self.convection == "skew":
            return ngsolve.krylovspace.GMResSolver(matrix, preconditioner, tol=None, atol=threshold,
                                                   maxiter=2000, restart=50)
        return ngsolve.krylovspace.CGSolver(matrix, preconditioner, tol=None, atol=threshold, maxiter=2000)

    def _extrapolate_velocity(self, t_new: float) -> None:
        """Store u*^n (at self.time) and overwrite self.velocity with the Lagrange
        extrapolation to t_new (s) of the last EXTRAPOLATION_STATES stored u* (fewer after
        set_initial: constant, then linear, then quadratic in time).  Quadratic rather than
        linear because it needs fewer CG iterations (docs/fluid.md, Speed)."""
        history = self._velocity_history
        if len(history) >= self.EXTRAPOLATION_STATES:
            _, stored = history.pop(0)             # reuse the oldest vector
        else:
            stored = self.velocity.vec.CreateVector()
        stored.data = self.velocity.vec
        history.append((self.time, stored))
        times = [t for t, _ in history]
        if any(later <= earlier for earlier, later in zip(times, times[1:])):
            del history[:-1]                        # times not increasing: restart from u*^n
            times = times[-1:]
        guess = self.velocity.vec
        guess[:] = 0.0
        for i, (time_i, state) in enumerate(history):
            weight = math.prod((t_new - t_j) / (time_i - t_j) for j, t_j in enumerate(times) if j != i)
            guess.data += weight * state
