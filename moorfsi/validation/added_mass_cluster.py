"""Beyond the thesis (its VI.3 limitation): the stabilisation with the coupled added mass of
several bodies, in the coupled Navier-Stokes run (issue 15 item 10, second half).

Three light circles (radius 0.25 m, 0.02 of the water's density, 2.5 cm apart, at the
corners of an equilateral triangle) deep in a 4 m tank, free in surge and heave, released
at rest (the first with a 1 cm/s surge, so that every mode is excited): buoyancy lifts
them.  The fluid's reaction reaches the bodies one step late under CSS (IV.14), and the
stabilisation (IV.17) cancels the lag only where its estimate E is the added mass A; per
body, E keeps each body's own block of A and drops the mutual ones.  Linear algebra gives
the growth factor per step of the lagged error, |eig((M + E)^-1 (E - A))|
(``moorfsi.bodies.stabilisation.lagged_radius``): 0 with the coupled matrix, and with
per-body blocks below 1 for any two bodies (a proof, in that function's docstring) but
1.17 for this triangle (the 'breathing' mode, the circles moving apart and together).

The runs: the triangle with per-body blocks, with the coupled 6N x 6N matrix of the PDE,
and the pair (the first two circles) with per-body blocks.  The lagged error shows as a
step-to-step zigzag of the accelerations, |a(n) - 2 a(n-1) + a(n-2)| / 4 (a physical
acceleration is smooth).  What the runs measure against the linear-algebra prediction is
in docs/fsi.md: the Navier-Stokes step damps the breathing mode more than the lagged
model says, so the per-body triangle zigzags without blowing up at these resolutions, and
the coupled matrix removes the zigzag.  "Failure": a zigzag beyond g, a body drifting from
the cluster's mean motion by a third of the gap, an inverted element, or a divergence.
"""

from __future__ import annotations

import csv

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from moorfsi.validation._plots import finish_figure  # noqa: E402
from moorfsi.validation.fsi import fixed_steps  # noqa: E402
from moorfsi.validation.registry import Metric, ValidationContext, validation_case  # noqa: E402

RADIUS = 0.25           # m
GAP = 0.025             # m, between neighbouring walls (0.05 D)
DENSITY_RATIO = 0.02    # body / water
WATER = 998.2           # kg/m^3
TIME_STEP = 1e-3        # s
CENTRE = (2.0, -2.0)    # m, the triangle's centroid
ZIGZAG_LIMIT = 9.81     # m/s^2: a zigzag of the accelerations beyond g is a divergence
INITIAL_VELOCITY = 0.01  # m/s, surge of the first circle


def triangle_centres(count: int = 3) -> list[tuple[float, float]]:
    """Centres (x, z) of the cluster's circles: an equilateral triangle of side 2a + gap."""
    side = 2 * RADIUS + GAP
    height = side * np.sqrt(3) / 2
    corners = [(-side / 2, -height / 3), (side / 2, -height / 3), (0.0, 2 * height / 3)]
    return [(CENTRE[0] + x, CENTRE[1] + z) for x, z in corners[:count]]


def _coupled_cluster(count: int, coupling_mode: str, quick: bool):
    import ngsolve

    from moorfsi.bodies.multibody import MultibodySystem
    from moorfsi.bodies.rigid_body import RigidBody
    from moorfsi.coupling import FluidStructureCoupling
    from moorfsi.fluid.addedmass import AddedMassBody, AddedMassSolver
    from moorfsi.fluid.ale import MeshMotion
    from moorfsi.fluid.body_mesh import BodyWall, Circle, tank_mesh_with_bodies
    from moorfsi.fluid.mesh import Tank
    from moorfsi.fluid.twophase import FluidProperties, TwoPhaseSolver

    h_wall = 0.01 if quick else 0.006
    centres = triangle_centres(count)
    names = [f"circle{k}" for k in range(count)]
    tank = Tank(length=4.0, height=4.5, depth=4.0, h_far=0.4 if quick else 0.3, h_surface=0.2)
    mesh = tank_mesh_with_bodies(tank, [BodyWall(Circle(c, RADIUS), name=n, h_wall=h_wall)
                                        for c, n in zip(centres, names)], grading=0.2)
    motion = MeshMotion(mesh, dict(zip(names, centres)), sliding={0: "left|right", 1: "bottom|top"})
    fluid = TwoPhaseSolver(mesh, h_surface=0.2, properties=FluidProperties(rho_water=WATER),
                           moving_walls=names, mesh_velocity=motion.mesh_velocity)
    mass = DENSITY_RATIO * WATER * np.pi * RADIUS ** 2
    bodies = [RigidBody(n, mass=mass, inertia=(1.0, mass * RADIUS ** 2 / 2, 1.0), position=(x, 0.0, z),
                        free_dofs=("surge", "heave")) for n, (x, z) in zip(names, centres)]
    # a nudge that excites every mode (buoyancy alone, equal on all, misses the triangle's
    # 'breathing' mode, the unstable one)
    bodies[0].velocity = np.array([INITIAL_VELOCITY, 0.0, 0.0])
    added_mass = AddedMassSolver(mesh, [AddedMassBody(n, c) for n, c in zip(names, centres)])
    coupling = FluidStructureCoupling(fluid, MultibodySystem(bodies), dict(zip(names, names)), motion,
                                      added_mass, added_mass_scale=1.0, added_mass_every=10 ** 9,
                                      added_mass_coupling=coupling_mode)
    fluid.set_initial(ngsolve.y)
    return coupling, names, centres, mass, mesh.ne


def _run(count: int, coupling_mode: str, steps: int, quick: bool) -> dict:
    coupling, names, centres, mass, elements = _coupled_cluster(count, coupling_mode, quick)
    rows, failure, history = [], None, []
    for step, state, error in fixed_steps(coupling, TIME_STEP, steps):
        if error:
            failure = (step, error)
            break
        positions = np.array([[state.bodies[n]["position"][0], state.bodies[n]["position"][2]] for n in names])
        accelerations = np.array([[state.bodies[n]["acceleration"][0], state.bodies[n]["acceleration"][2]]
                                  for n in names])
        displacement = positions - np.array(centres)
        relative = displacement - displacement.mean(axis=0)
        mutual = accelerations - accelerations.mean(axis=0)
        history.append(accelerations)
        # the step-to-step zigzag of the accelerations (|a(n) - 2 a(n-1) + a(n-2)| / 4): the
        # lagged instability alternates in sign; a physical acceleration is smooth
        zigzag = float(np.abs(history[-1] - 2 * history[-2] + history[-3]).max() / 4) if len(history) > 2 else 0.0
        rows.append({"step": step, "time_s": state.time,
                     "mean_heave_m": float(displacement[:, 1].mean()),
                     "max_relative_displacement_m": float(np.abs(relative).max()),
                     "mutual_acceleration_m_s2": float(np.linalg.norm(mutual)),
                     "mean_heave_acceleration_m_s2": float(accelerations[:, 1].mean()),
                     "acceleration_zigzag_m_s2": zigzag,
                     "inverted_elements": int(state.mesh_quality["inverted_elements"])})
        if rows[-1]["inverted_elements"]:
            failure = (step, "inverted mesh element")
        elif zigzag > ZIGZAG_LIMIT:
            failure = (step, f"acceleration zigzag {zigzag:.3g} m/s^2 beyond {ZIGZAG_LIMIT} m/s^2 (g)")
        elif rows[-1]["max_relative_displacement_m"] > GAP / 3:
            failure = (step, f"relative displacement {rows[-1]['max_relative_displacement_m']:.3g} m "
                       "beyond a third of the gap")
        if failure:
            break
    planar = [6 * k + d for k in range(count) for d in (0, 2)]
    added = coupling.last_added_mass[np.ix_(planar, planar)]
    return {"rows": rows, "failure": failure, "added": added, "mass": mass, "elements": elements}


def _growth(rows, first: int, last: int) -> float:
    """Geometric mean growth per step of the acceleration zigzag from step ``first`` to
    ``last`` (1-based, inclusive; the last available if the run stopped earlier)."""
    values = np.array([r["acceleration_zigzag_m_s2"] for r in rows])
    last = min(last, len(values))
    if last - first < 2 or values[first - 1] <= 0 or values[last - 1] <= 0:
        return float("nan")
    return float((values[last - 1] / values[first - 1]) ** (1 / (last - first)))


def effective_reaction_fraction(mass_matrix, added_mass, estimate, growth: float) -> float:
    """The fraction gamma of A (0.5-1.5) for which the lagged model with reaction gamma A,
    |eig((M + E)^-1 (E - gamma A))|, grows by ``growth`` per step: how strongly the
    Navier-Stokes step's one-step reaction carries the added mass (the single-body runs of
    added-mass-effect measure 0.77-0.87 of it; 1 is the lagged model).  NaN when no gamma
    in the range fits."""
    from moorfsi.bodies.stabilisation import lagged_radius

    if not np.isfinite(growth):
        return float("nan")
    gammas = np.linspace(0.5, 1.5, 1001)
    radii = np.array([lagged_radius(mass_matrix, g * added_mass, estimate) for g in gammas])
    # the branch where the radius rises through the measured growth with gamma (gamma > the
    # radius's minimum, where E - gamma A changes sign)
    rising = gammas >= gammas[np.argmin(radii)]
    candidates = gammas[rising][np.abs(radii[rising] - growth) < 0.01]
    return float(np.median(candidates)) if len(candidates) else float("nan")


@validation_case("added-mass-cluster", "Beyond the thesis (VI.3): three light bodies close together "
                 "under CSS, the added-mass stabilisation per body against the coupled 6N x 6N matrix; "
                 "a pair cannot diverge")
def added_mass_cluster(ctx: ValidationContext) -> dict[str, Metric]:
    from moorfsi.bodies.stabilisation import lagged_radius, per_body_blocks
    from moorfsi.validation.added_mass import multipole_added_mass

    # 0.04-0.06 s: the circles rise about 1 cm together, and apart by under a third of the gap
    steps = 40 if ctx.quick else 60
    runs = {"triangle, per-body": _run(3, "per-body", steps, ctx.quick),
            "triangle, coupled": _run(3, "coupled", steps, ctx.quick),
            "pair, per-body": _run(2, "per-body", steps, ctx.quick)}
    predicted = {}
    for label, run in runs.items():
        size = run["added"].shape[0]
        estimate = per_body_blocks(run["added"], 2) if "per-body" in label else run["added"]
        predicted[label] = lagged_radius(run["mass"] * np.eye(size), run["added"], estimate)
        with open(ctx.out_dir / f"{label.replace(', ', '_').replace('-', '_')}.csv", "w", newline="") as f:
            writer = csv.DictWriter(f, fieldnames=list(run["rows"][0]))
            writer.writeheader()
            writer.writerows(run["rows"])
    potential = {count: multipole_added_mass(RADIUS, triangle_centres(count), density=WATER) for count in (2, 3)}
    mass = runs["pair, per-body"]["mass"]
    potential_radius = {count: lagged_radius(mass * np.eye(2 * count), matrix, per_body_blocks(matrix, 2))
                        for count, matrix in potential.items()}

    figure, axis = plt.subplots(figsize=(7, 4))
    for label, run in runs.items():
        axis.semilogy([r["step"] for r in run["rows"]][2:],
                      [max(r["acceleration_zigzag_m_s2"], 1e-9) for r in run["rows"]][2:],
                      label=f"{label} (lagged radius {predicted[label]:.3f})")
    axis.set_xlabel(f"step (dt = {TIME_STEP} s)")
    axis.set_ylabel("|a(n) - 2a(n-1) + a(n-2)| / 4 (m/s^2)")
    axis.set_title("Added-mass stabilisation of bodies close together")
    finish_figure(figure, axis, ctx.out_dir / "added_mass_cluster.png")

    per_body, coupled, pair = runs["triangle, per-body"], runs["triangle, coupled"], runs["pair, per-body"]
    stable_coupled = coupled["failure"] is None and len(coupled["rows"]) == steps
    stable_pair = pair["failure"] is None and len(pair["rows"]) == steps
    # growth of the zigzag: the triangle's after the first ten steps' start-up; the pair's
    # over its decay from the start (after some ten steps it is at the 1e-4 m/s^2 noise of
    # the redistancing steps)
    window, pair_window = (10, steps), (3, 11)
    final = {label: run["rows"][-1]["acceleration_zigzag_m_s2"] for label, run in runs.items()}
    ctx.note("Per-body triangle stopped by: "
             f"{per_body['failure'][1] if per_body['failure'] else 'nothing (did not fail)'}.  Coupled "
             f"triangle: {coupled['failure'][1] if coupled['failure'] else 'no failure'}.  Pair: "
             f"{pair['failure'][1] if pair['failure'] else 'no failure'}.  "
             f"{per_body['elements']} triangles (three circles).  PDE mutual heave added mass of "
             f"neighbours: {coupled['added'][1, 3]:.2f} kg/m beside the own {coupled['added'][1, 1]:.2f} "
             f"(multipole: {potential[3][1, 3]:.2f}, {potential[3][1, 1]:.2f}); body mass {mass:.3f} kg/m.")
    return {
        "steps_to_failure_per_body": Metric(
            None if per_body["failure"] is None else per_body["failure"][0],
            source="lagged radius > 1 (linear algebra on the PDE's A) predicts a divergence",
            goal="reported (None: no failure within the run)"),
        "stable_coupled": Metric(bool(stable_coupled), reference=True,
                                 source="lagged radius 0 with the coupled matrix",
                                 goal=f"{steps} steps without failure", met=bool(stable_coupled)),
        "zigzag_final_per_body_m_s2": Metric(final["triangle, per-body"], goal="reported", unit="m/s^2",
                                             source="|a(n) - 2 a(n-1) + a(n-2)| / 4, worst body and DOF"),
        "zigzag_final_coupled_m_s2": Metric(final["triangle, coupled"], reference=final["triangle, per-body"],
                                            unit="m/s^2", source="the per-body run's (beside it)",
                                            goal="below 1 % of the per-body run's",
                                            met=final["triangle, coupled"] < 0.01 * final["triangle, per-body"]),
        "stable_pair_per_body": Metric(bool(stable_pair), reference=True,
                                       source="two bodies: per-body blocks always stable (proof)",
                                       goal=f"{steps} steps without failure", met=bool(stable_pair)),
        "growth_per_step_per_body": Metric(_growth(per_body["rows"], *window),
                                           reference=predicted["triangle, per-body"],
                                           source="lagged radius of the PDE's 6x6 planar A, per-body blocks",
                                           goal="reported"),
        "effective_reaction_fraction": Metric(
            effective_reaction_fraction(per_body["mass"] * np.eye(6), per_body["added"],
                                        per_body_blocks(per_body["added"], 2),
                                        _growth(per_body["rows"], *window)),
            reference=1.0, source="the lagged model (1); added-mass-effect's single body: 0.77 (quick) "
            "and 0.87 (full) of -A/m", goal="reported"),
        "lagged_radius_per_body_multipole": Metric(potential_radius[3], reference=predicted["triangle, per-body"],
                                                   source="the same from the multipole potential-flow A "
                                                   "(unbounded fluid; ours: the PDE in the tank)",
                                                   goal="> 1 (unstable)", met=potential_radius[3] > 1),
        "growth_per_step_pair": Metric(_growth(pair["rows"], *pair_window), reference=predicted["pair, per-body"],
                                       source="lagged radius of the pair's PDE A, per-body blocks",
                                       goal="reported"),
        "lagged_radius_pair_multipole": Metric(potential_radius[2], source="multipole A of the pair",
                                               goal="< 1 (stable)", met=potential_radius[2] < 1),
    }
