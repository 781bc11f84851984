"""Fluid-structure coupling validations (issue 15; thesis V.3.1).

``added-mass-effect``: a body of the fluid's density, 1 m wide and 0.5 m high, fully
submerged at the centre of a 10 m wide tank, heave free, started at 0.001 m/s, stepped by
CSS at dt = 0.001 s.  Without the stabilisation the lagged added-mass reaction makes the
scheme unstable whatever dt (IV.13-14: the acceleration grows as (-A/m)^n); the thesis's
run failed after 43 steps.  With it (C_am = 1, A from the PDE once at the start) the same
run stays bounded.

Differences from the thesis's set-up, kept because our fluid solver is two-phase: the tank
has a free surface 4.75 m above the body's top and 0.5 m of air (the thesis's tank is
closed and single-phase); the 10 m water depth and width are the thesis's.  "Failure" is
the first step at which the run cannot go on: a fluid or multibody divergence, an
inverted mesh element, or a body displacement beyond a tenth of its height (the mesh
motion's validity, not a physical limit); the thesis does not say what stopped its run.
"""

from __future__ import annotations

import csv

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from moorfsi.errors import DivergenceError  # noqa: E402
from moorfsi.validation._plots import finish_figure  # noqa: E402
from moorfsi.validation.registry import Metric, ValidationContext, validation_case  # noqa: E402

WIDTH, HEIGHT = 1.0, 0.5          # m, the body (thesis V.3.1, Fig. V.7)
DENSITY = 998.2                   # kg/m^3, the solver's fresh water (body = fluid density)
TIME_STEP = 0.001                 # s, the thesis's
INITIAL_VELOCITY = 0.001          # m/s, heave
THESIS_STEPS_TO_FAILURE = 43


def _coupled_box(stabilised: bool, quick: bool):
    import ngsolve

    from moorfsi.bodies.multibody import MultibodySystem
    from moorfsi.bodies.rigid_body import RigidBody
    from moorfsi.coupling import FluidStructureCoupling
    from moorfsi.fluid.addedmass import AddedMassBody, AddedMassSolver
    from moorfsi.fluid.ale import MeshMotion
    from moorfsi.fluid.body_mesh import BodyWall, Rectangle, tank_mesh_with_bodies
    from moorfsi.fluid.mesh import Tank

    from moorfsi.fluid.twophase import FluidProperties, TwoPhaseSolver

    h_wall = 0.1 if quick else 0.05
    tank = Tank(length=10.0, height=10.5, depth=10.0, h_far=0.5 if quick else 0.3, h_surface=0.15)
    centre = (5.0, -5.0)
    mesh = tank_mesh_with_bodies(tank, [BodyWall(Rectangle(centre, WIDTH, HEIGHT), h_wall=h_wall)])
    motion = MeshMotion(mesh, {"body": centre}, sliding={0: "left|right", 1: "bottom|top"})
    properties = FluidProperties(rho_water=DENSITY)
    fluid = TwoPhaseSolver(mesh, h_surface=0.15, properties=properties, moving_walls=["body"],
                           mesh_velocity=motion.mesh_velocity)
    mass = DENSITY * WIDTH * HEIGHT
    body = RigidBody("box", mass=mass, inertia=(1.0, mass * (WIDTH ** 2 + HEIGHT ** 2) / 12, 1.0),
                     position=(centre[0], 0.0, centre[1]), velocity=(0.0, 0.0, INITIAL_VELOCITY),
                     free_dofs=("heave",))
    added_mass = AddedMassSolver(mesh, [AddedMassBody("body", centre)])
    coupling = FluidStructureCoupling(fluid, MultibodySystem([body]), {"box": "body"}, motion,
                                      added_mass, added_mass_scale=1.0 if stabilised else 0.0,
                                      added_mass_every=10 ** 9)
    fluid.set_initial(ngsolve.y)
    return coupling, mass, mesh.ne


def fixed_steps(coupling, time_step: float, steps: int):
    """Step a coupling ``steps`` times by ``time_step`` (s), yielding (step number, state,
    None), or (step number, None, what stopped it) once and no more if a step fails."""
    for step in range(1, steps + 1):
        try:
            state = coupling.step(time_step)
        except (DivergenceError, FloatingPointError, RuntimeError) as error:
            yield step, None, f"{type(error).__name__}: {error}"
            return
        yield step, state, None


def _run(stabilised: bool, steps: int, quick: bool):
    coupling, mass, elements = _coupled_box(stabilised, quick)
    rows, failure = [], None
    for step, state, error in fixed_steps(coupling, TIME_STEP, steps):
        if error:
            failure = (step, error)
            break
        body = state.bodies["box"]
        rows.append({"step": step, "time_s": state.time, "heave_m": body["position"][2] + 5.0,
                     "heave_velocity_m_s": body["velocity"][2],
                     "heave_acceleration_m_s2": body["acceleration"][2],
                     "fluid_force_z_N": state.loads["box"][2],
                     "min_volume_ratio": state.mesh_quality["min_volume_ratio"]})
        if state.mesh_quality["inverted_elements"] or abs(rows[-1]["heave_m"]) > HEIGHT / 10:
            failure = (step, "inverted mesh element" if state.mesh_quality["inverted_elements"]
                       else f"heave {rows[-1]['heave_m']:.3g} m beyond a tenth of the body height")
            break
    added_mass = float(coupling.last_added_mass[2, 2])
    return rows, failure, added_mass, mass, elements


@validation_case("added-mass-effect", "Thesis V.3.1: a body of the fluid's density (1 m x 0.5 m, "
                 "dt = 0.001 s) diverges under CSS without the added-mass stabilisation and "
                 "stays stable with it")
def added_mass_effect(ctx: ValidationContext) -> dict[str, Metric]:
    steps = 80 if ctx.quick else 200
    unstable, failure, added_mass, mass, elements = _run(False, steps, ctx.quick)
    stable, stable_failure, _, _, _ = _run(True, steps, ctx.quick)
    for name, rows in (("unstabilised", unstable), ("stabilised", stable)):
        if rows:
            with open(ctx.out_dir / f"added_mass_effect_{name}.csv", "w", newline="") as f:
                writer = csv.DictWriter(f, fieldnames=list(rows[0]))
                writer.writeheader()
                writer.writerows(rows)

    accelerations = np.array([r["heave_acceleration_m_s2"] for r in unstable])
    tail = accelerations[-8:] if len(accelerations) >= 9 else accelerations
    growth = float(np.mean(tail[1:] / tail[:-1])) if len(tail) > 2 else float("nan")
    velocities = np.array([r["heave_velocity_m_s"] for r in stable])
    bounded = stable_failure is None and len(stable) == steps and \
        float(np.max(np.abs(velocities))) < 10 * INITIAL_VELOCITY
    metrics = {
        "steps_to_failure_unstabilised": Metric(
            None if failure is None else failure[0], reference=THESIS_STEPS_TO_FAILURE,
            source="thesis V.3.1 (its run failed after 43 steps; what stopped it is not said)",
            goal="fails (any step count): the instability is unconditional",
            met=failure is not None),
        "stable_with_stabilisation": Metric(
            bool(bounded), reference=True, source="thesis V.3.1-V.3.3 (stable with A >= the true added mass)",
            goal=f"{steps} steps without failure, |heave velocity| < 10 x its initial value",
            met=bool(bounded)),
        "growth_per_step_unstabilised": Metric(
            growth, reference=-added_mass / mass,
            source="the lagged scheme's amplification -A/m (IV.14), A from the PDE",
            goal="reported (negative: alternating sign)"),
        "added_mass_over_mass": Metric(added_mass / mass, source="PDE heave added mass / body mass",
                                       goal="reported (> 1 makes the lagged scheme unstable)"),
        "triangles": Metric(elements, goal="reported"),
    }
    ctx.note(f"Unstabilised run stopped by: {failure[1] if failure else 'nothing (did not fail)'}.  "
             f"Stabilised run: {stable_failure[1] if stable_failure else 'no failure'}.")
    _plot(ctx, unstable, stable)
    return metrics


def _plot(ctx: ValidationContext, unstable, stable) -> None:
    figure, axis = plt.subplots(figsize=(6.5, 4))
    for rows, label in ((unstable, "C_am = 0 (no stabilisation)"), (stable, "C_am = 1 (A from the PDE)")):
        if rows:
            axis.plot([r["step"] for r in rows], [r["fluid_force_z_N"] for r in rows], label=label)
    axis.set_yscale("symlog", linthresh=1.0)
    axis.set_xlabel("step (dt = 0.001 s)")
    axis.set_ylabel("vertical fluid force on the body (N/m)")
    axis.set_title("Added-mass effect (thesis V.3.1)")
    finish_figure(figure, axis, ctx.out_dir / "added_mass_effect.png")
