"""The two-phase tank of a case's ``[fluid]`` table: mesh, zones, wave maker, solver and
its initial state."""

from __future__ import annotations

from moorfsi.build.waves import build_wave
from moorfsi.case.fluid import Fluid, fluid_wave_problems


def wave_period(waves) -> float:
    """T (s) of a [waves] table: period, or tp for spectra (for alpha_0 = 30/T)."""
    if waves.period is not None:
        return waves.period
    if waves.tp is not None:
        return waves.tp
    raise ValueError(f"waves (type {waves.type!r}): give fluid.zones alpha_0, no period to derive 30/T from")


def case_tank(fluid: Fluid):
    """The ``moorfsi.fluid.mesh.Tank`` of a ``[fluid]`` table: its box, sizes and zones."""
    from moorfsi.fluid.mesh import Tank

    t = fluid.tank
    return Tank(length=t.length, height=t.height, depth=t.depth, width=t.width, h_far=t.h_far,
                h_surface=t.h_surface, band_half_width=t.band_half_width,
                h_transition=t.h_transition, transition_half_width=t.transition_half_width,
                zones=[(z.name, z.x_start, z.x_end) for z in fluid.zones])


def build_solver(fluid: Fluid, waves=None, environment=None, base_dir=None, *,
                 compile_forms: bool | None = None, mesh=None, moving_walls=(), mesh_velocity=None,
                 wall_condition: str = "no-slip"):
    """Mesh and TwoPhaseSolver with its initial state from a ``Fluid`` section.

    ``waves`` (the case's ``WavesSection``) and ``environment`` are needed by generation
    zones (and by zones without alpha_0); ``ValueError`` names the key otherwise.
    ``compile_forms``: ``TwoPhaseSolver``'s (None: C++ integrands on large meshes only);
    how to compute, not what, so a keyword and not a case key (the wave-tank validation
    compiles its 4,160-triangle mesh: ~1 min of compiler, then ~2x faster steps)."""
    import math

    import ngsolve

    from moorfsi.fluid.layered_mesh import layered_tank_mesh
    from moorfsi.fluid.mesh import tank_mesh
    from moorfsi.fluid.twophase import FluidProperties, TwoPhaseSolver
    from moorfsi.fluid.wavemaker import WaveMaker, WaveZone

    t = fluid.tank
    if environment is None:
        from types import SimpleNamespace
        environment = SimpleNamespace(depth=t.depth, gravity=9.81)
    problems = fluid_wave_problems(fluid, waves, environment)
    if problems:
        raise ValueError("; ".join(problems))
    tank = case_tank(fluid)
    if mesh is not None:
        pass
    elif t.mesh == "layered":
        mesh = layered_tank_mesh(t.length, t.height, t.depth, t.dx, tank.h_surface, tank.band_half_width,
                                 zones=tank.zones, growth=t.growth, dz_far=t.h_far)
    else:
        mesh = tank_mesh(tank)
    wave = None
    if any(z.kind == "generation" for z in fluid.zones):
        wave = build_wave(waves, t.depth, environment.gravity, base_dir=base_dir)
    zones = [WaveZone(z.kind, z.x_start, z.x_end, z.boundary_side,
                      z.alpha_0 if z.alpha_0 is not None else 30.0 / wave_period(waves),
                      z.relax_level_set) for z in fluid.zones]
    if any(z.kind == "generation" for z in zones) or any(z.relax_level_set for z in zones):
        maker = WaveMaker(mesh, wave, zones, inlet=fluid.wave_inlet, air=fluid.generation_air)
    else:
        maker = None
    if maker is not None:
        relaxation = maker.relaxation_zones
    else:
        from moorfsi.fluid.twophase import FluidRelaxationZone
        relaxation = [FluidRelaxationZone(z.x_start, z.x_end, z.boundary_side, z.alpha_0) for z in zones]
    # compile the forms to C++ only where the run is long enough to pay the compiler back
    # (the compiled forms are cached across runs: moorfsi.fluid.compile_cache)
    from moorfsi.fluid.compile_cache import compiling_pays

    compile_forms = compiling_pays(mesh.ne, fluid.duration / fluid.dt_max)
    solver = TwoPhaseSolver(mesh, tank.h_surface,
                            FluidProperties(fluid.rho_water, fluid.rho_air, fluid.nu_water, fluid.nu_air,
                                            environment.gravity),
                            epsilon_factor=fluid.epsilon_factor, redistance_every=fluid.redistance_every,
                            relaxation_zones=relaxation, air_artificial_viscosity=fluid.air_artificial_viscosity_value,
                            viscous_form=fluid.viscous_form, compile_forms=compile_forms,
                            moving_walls=moving_walls, mesh_velocity=mesh_velocity,
                            wall_condition=wall_condition,
                            rotational_viscosity=fluid.rotational_viscosity,
                            rotational_smagorinsky=fluid.rotational_smagorinsky,
                            convection=fluid.convection, time_scheme=fluid.time_scheme)
    if maker is not None:
        maker.attach(solver)
    _set_initial_state(solver, fluid)
    return solver


def _set_initial_state(solver, fluid: Fluid) -> None:
    """The level set and velocity of ``[fluid.initial]`` on the solver's (present) mesh."""
    import math

    import ngsolve

    t = fluid.tank
    vertical = ngsolve.y if solver.dim == 2 else ngsolve.z
    if fluid.initial.kind == "still":
        solver.set_initial(vertical - fluid.initial.level)
    elif fluid.initial.kind == "sloshing_third_order":
        from moorfsi.fluid.sloshing import ThirdOrderSloshingMode, third_order_initial_state

        mode = ThirdOrderSloshingMode(tank_length=t.length, depth=t.depth,
                                      amplitude=fluid.initial.amplitude,
                                      gravity=solver.props.gravity, rho_water=fluid.rho_water)
        solver.set_initial(*third_order_initial_state(mode, dim=solver.dim))
    else:
        solver.set_initial(vertical - fluid.initial.amplitude
                           * ngsolve.cos(fluid.initial.mode * math.pi / t.length * ngsolve.x))


def body_shape(body, base_dir=None):
    """The moorfsi.fluid.body_mesh shape of a ``[[fluid.bodies]]`` entry (``base_dir``: the
    case file's folder, where a relative ``file`` is looked for)."""
    from pathlib import Path

    from moorfsi.fluid.body_mesh import Box, Circle, Columns, Cylinder, Polygon, Rectangle, SolidFile

    centre = tuple(body.centre)
    if body.shape == "file":
        path = Path(body.file)
        if not path.is_absolute() and base_dir is not None:
            path = Path(base_dir) / path
        if not path.is_file():
            raise ValueError(f"fluid.bodies[{body.name!r}].file = {body.file!r}: no such file ({path}; a "
                             "relative path is taken from the case file's folder)")
        return SolidFile(str(path), centre, body.scale if body.scale is not None else 1.0)
    if body.shape == "columns":
        return Columns(centre, tuple((tuple(column.centre), tuple(tuple(section) for section in column.sections))
                                     for column in body.columns))
    if body.shape == "box":
        return Box(centre, tuple(body.size))
    if body.shape == "cylinder":
        return Cylinder(centre, body.radius, body.length, axis=body.axis)
    if body.shape == "rectangle":
        return Rectangle(centre, body.width, body.height)
    if body.shape == "circle":
        return Circle(centre, body.radius)
    return Polygon(tuple(tuple(vertex) for vertex in body.vertices))


#: m, the length of the line of a body's surge_stiffness spring (its anchor is this far
#: up-tank, so the spring's force is horizontal to within displacement / length)
SURGE_SPRING_LENGTH = 1000.0


def body_position(fluid_point) -> tuple[float, float, float]:
    """A point of the fluid's coordinates as a 3D position (m): 2D (x, z) at y = 0."""
    return (fluid_point[0], 0.0, fluid_point[1]) if len(fluid_point) == 2 else tuple(fluid_point)


def build_coupling(fluid: Fluid, waves=None, environment=None, base_dir=None, case=None):
    """The coupled run of a ``[fluid]`` table with ``[[fluid.bodies]]``: the tank meshed
    with the bodies cut out, its ALE mesh motion, the solver with the bodies' walls, the
    bodies (2D: per metre of span, at y = 0; 3D: in the tank's axes) in a multibody system, the added-mass PDE
    and the CSS coupling (moorfsi.coupling)."""
    import math

    import numpy as np

    from moorfsi import rotations
    from moorfsi.bodies.multibody import MultibodySystem
    from moorfsi.bodies.rigid_body import BodyPoint, DofDamper, GroundPoint, LinearSpring, RigidBody
    from moorfsi.coupling import FluidStructureCoupling
    from moorfsi.fluid.addedmass import AddedMassBody, AddedMassSolver
    from moorfsi.fluid.ale import MeshMotion
    from moorfsi.fluid.body_mesh import BodyWall, tank_mesh_with_bodies

    tank = case_tank(fluid)
    walls = [BodyWall(body_shape(body, base_dir), name=body.name, h_wall=body.h_wall) for body in fluid.bodies]
    mesh = tank_mesh_with_bodies(tank, walls, grading=fluid.coupling.grading)
    centres = {body.name: tuple(body.centre_of_gravity or body.centre) for body in fluid.bodies}
    # tank walls slide along themselves (their normal component held)
    sliding = ({0: "left|right", 1: "bottom|top"} if mesh.dim == 2 else
               {0: "left|right", 1: "front|back", 2: "bottom|top"})
    motion = MeshMotion(mesh, centres, sliding=sliding, mode=fluid.coupling.mesh_motion)
    solver = build_solver(fluid, waves, environment, base_dir, mesh=mesh,
                          moving_walls=[body.name for body in fluid.bodies],
                          mesh_velocity=motion.mesh_velocity,
                          wall_condition=fluid.coupling.wall_condition)
    lines = case.mooring.lines if case is not None and case.mooring is not None else []
    fairleads = {}          # line name: the fairlead point on its body (at the meshed pose)
    bodies, dampers = [], []
    for entry in fluid.bodies:
        # 2D: the x-z plane at y = 0, per metre of span; 3D: the tank's coordinates
        position = body_position(centres[entry.name])
        pivot = None if entry.pivot is None else (entry.pivot[0], 0.0, entry.pivot[1])
        pitch = math.radians(entry.initial_pitch_deg)
        inertia = (entry.pitch_inertia,) * 3 if entry.dim == 2 else tuple(entry.inertia)
        body = RigidBody(entry.name, mass=entry.mass, inertia=inertia,
                         position=position, free_dofs=entry.free_dofs, pivot=pivot)
        for line in lines:
            if (line.body or fluid.bodies[0].name) == entry.name:
                fairleads[line.name] = BodyPoint.at_global(body, np.array(line.fairlead, dtype=float))
        if pitch:   # a rotation about the pivot (or the CoG): the CoG moves with it
            about = np.array(pivot if pivot is not None else body.position)
            rotation = rotations.to_matrix(rotations.from_rotation_vector((0.0, pitch, 0.0)))
            body.position = about + rotation @ (body.position - about)
            body.orientation = rotations.from_rotation_vector((0.0, pitch, 0.0))
        body.position = body.position + np.array([entry.initial_surge, 0.0, entry.initial_heave])
        bodies.append(body)
        if entry.pitch_damping:
            dampers.append(DofDamper(body, "pitch", entry.pitch_damping))
        if entry.surge_stiffness:
            # a horizontal line to an anchor far up-tank: along x to within (motion / 1 km)
            anchor = GroundPoint(body.position - np.array([SURGE_SPRING_LENGTH, 0.0, 0.0]))
            dampers.append(LinearSpring(anchor, BodyPoint(body, (0.0, 0.0, 0.0)), entry.surge_stiffness))
    components, line_joints, cable_kinematics = [], [], []
    if lines:
        from moorfsi.bodies.cable_component import CableComponent
        from moorfsi.build.bodies import line_end_joints
        from moorfsi.build.mooring import build_cable
        from moorfsi.build.waves import build_wave
        from moorfsi.coupling.mooring_kinematics import CfdKinematics
        from moorfsi.mooring.cable import catenary_state

        wave = None if waves is None else build_wave(waves, environment.depth, environment.gravity)
        for line in lines:
            cable = build_cable(case, line)
            if case.mooring.line_kinematics == "waves":
                # the line's Morison loads from the CFD where its nodes are in the tank's
                # water, from the inlet's wave theory outside the tank, still water elsewhere
                kinematics = CfdKinematics(solver, wave=wave, deformation=motion.deformation,
                                           mesh_velocity=motion.mesh_velocity)
                cable.kinematics = kinematics
                cable_kinematics.append(kinematics)
            anchor, fairlead = GroundPoint(np.array(line.anchor, dtype=float)), fairleads[line.name]
            q0, _ = catenary_state(cable, anchor.position(0.0), fairlead.position(0.0))
            component = CableComponent(f"line {line.name}", cable, q0, sparse=True)
            components.append(component)
            anchor_joint, fairlead_joint = line_end_joints(line, component, anchor, fairlead)
            line_joints += [anchor_joint, fairlead_joint]
    multibody = MultibodySystem(bodies, components=components, joints=line_joints, elements=dampers,
                                gravity=(0.0, 0.0, -solver.props.gravity))
    coupling = fluid.coupling
    added_mass = None
    if coupling.added_mass_scale > 0:
        added_mass = AddedMassSolver(mesh, [AddedMassBody(name, centres[name]) for name in centres])
    options = dict(added_mass_scale=coupling.added_mass_scale, added_mass_every=coupling.added_mass_every,
                   added_mass_coupling=coupling.added_mass_coupling, cable_kinematics=cable_kinematics)
    if coupling.scheme == "iss":
        from moorfsi.coupling.iss import ImprovedSerialStaggeredCoupling

        coupled = ImprovedSerialStaggeredCoupling(solver, multibody, {name: name for name in centres}, motion,
                                                  added_mass, predictor=coupling.iss_predictor, **options)
    else:
        coupled = FluidStructureCoupling(solver, multibody, {name: name for name in centres}, motion,
                                         added_mass, **options)
    #: (line name, the joint whose reaction is the fairlead tension), for motions.csv
    coupled.fairlead_joints = [(line.name, joint) for line, joint in zip(lines, line_joints[1::2])]
    # the mesh has moved to the bodies' initial poses: the initial state again, on it
    _set_initial_state(solver, fluid)
    return coupled
