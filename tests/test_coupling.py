"""The coupled CSS step (moorfsi.coupling): a light box (density 0.5) half immersed in a 2D
two-phase tank, released 2 cm below its (mesh) equilibrium, heave free.

What can disagree here:
- with the stabilisation (C_am = 1, A from the PDE), the box's steady acceleration after the
  first steps follows from Newton's law with the fluid's own added-mass reaction; it equals
  (F_0 - W) / (m + A_PDE) only if the pressure the Navier-Stokes step builds around the
  accelerating wall carries the same added mass as the separate PDE solve (F_0: the fluid
  force at rest, W the weight);
- without it (C_am = 0) a body lighter than its added mass must diverge with alternating
  sign (thesis IV.14, V.3.1), the growth per step near -A/m.
"""

import numpy as np
import ngsolve
import pytest

from moorfsi.bodies.multibody import MultibodySystem
from moorfsi.bodies.rigid_body import RigidBody
from moorfsi.coupling import FluidStructureCoupling
from moorfsi.coupling.iss import ImprovedSerialStaggeredCoupling
from moorfsi.fluid.addedmass import AddedMassBody, AddedMassSolver
from moorfsi.fluid.ale import MeshMotion
from moorfsi.fluid.body_mesh import BodyWall, Rectangle, tank_mesh_with_bodies
from moorfsi.fluid.mesh import Tank
from moorfsi.fluid.twophase import TwoPhaseSolver

WIDTH, HEIGHT, GRAVITY = 0.3, 0.2, 9.81
MASS = 0.5 * 1000.0 * WIDTH * HEIGHT        # kg per metre of span
DT = 0.002


def _coupled(scale: float, scheme: str = "css", predictor=(1.0, 0.5)) -> FluidStructureCoupling:
    tank = Tank(length=2.0, height=1.0, depth=0.5, h_far=0.06, h_surface=0.02)
    mesh = tank_mesh_with_bodies(tank, [BodyWall(Rectangle((1.0, 0.0), WIDTH, HEIGHT), h_wall=0.02)])
    motion = MeshMotion(mesh, {"body": (1.0, 0.0)}, sliding={0: "left|right", 1: "bottom|top"})
    fluid = TwoPhaseSolver(mesh, h_surface=0.02, moving_walls=["body"], mesh_velocity=motion.mesh_velocity)
    body = RigidBody("box", mass=MASS, inertia=(1.0, MASS * (WIDTH ** 2 + HEIGHT ** 2) / 12, 1.0),
                     position=(1.0, 0.0, -0.02), free_dofs=("heave",))
    added_mass = AddedMassSolver(mesh, [AddedMassBody("body", (1.0, -0.02))])
    if scheme == "iss":
        coupling = ImprovedSerialStaggeredCoupling(fluid, MultibodySystem([body]), {"box": "body"}, motion,
                                                   added_mass, added_mass_scale=scale, predictor=predictor)
    else:
        coupling = FluidStructureCoupling(fluid, MultibodySystem([body]), {"box": "body"}, motion,
                                          added_mass, added_mass_scale=scale)
    fluid.set_initial(ngsolve.y)      # on the mesh moved to the body's initial pose
    return coupling


def test_stabilised_release_follows_the_pde_added_mass():
    coupling = _coupled(1.0)
    states = [coupling.step(DT) for _ in range(10)]
    force_at_rest = states[0].loads["box"][2]
    added_mass = states[0].added_mass_diagonal["box"][2]
    expected = (force_at_rest - MASS * GRAVITY) / (MASS + added_mass)
    accelerations = [s.bodies["box"]["acceleration"][2] for s in states[2:]]
    # measured: mean 0.673 m/s^2 against 0.683 (1.4 %); the step after the first
    # redistancing (step 10) is 4.6 % high
    assert np.mean(accelerations) == pytest.approx(expected, rel=0.02)
    assert np.max(np.abs(np.array(accelerations) / expected - 1)) < 0.1
    assert added_mass > MASS                  # a case where the stabilisation is needed
    assert states[-1].mesh_quality["inverted_elements"] == 0


def test_unstabilised_light_body_diverges_with_alternating_sign():
    coupling = _coupled(0.0)
    accelerations = []
    for _ in range(14):
        state = coupling.step(DT)
        accelerations.append(state.bodies["box"]["acceleration"][2])
    late = np.array(accelerations[-6:])
    ratios = late[1:] / late[:-1]
    assert np.all(ratios < 0)                 # the sign alternates every step
    # measured -1.65 per step; the lagged scheme with the PDE's A predicts -A/m = -1.86
    assert 1.3 < np.mean(np.abs(ratios)) < 2.0
    assert abs(accelerations[-1]) > 100 * abs(accelerations[0])


@pytest.mark.parametrize("scheme", ["css", "iss"])
def test_resume_from_a_snapshot_is_bit_identical(scheme):
    """A snapshot restored continues bit for bit (ISS: with the predictor's t(n-1)
    velocities and the walls' fluid-time poses); under ISS the first fluid step is dt/2 and
    the later ones dt, so the fluid sits at t(n) - dt/2."""
    coupling = _coupled(1.0, scheme)
    for _ in range(3):
        coupling.step(DT)
    assert coupling.time == pytest.approx(3 * DT)
    assert coupling.fluid.time == pytest.approx((2.5 if scheme == "iss" else 3) * DT)
    state = coupling.snapshot()
    first = [coupling.step(DT).bodies["box"]["position"][2] for _ in range(2)]
    coupling.restore(state)
    second = [coupling.step(DT).bodies["box"]["position"][2] for _ in range(2)]
    assert first == second


def test_walls_must_be_moving_walls_of_the_fluid():
    coupling = _coupled(1.0)
    with pytest.raises(ValueError, match="is not one of the fluid's moving_walls"):
        FluidStructureCoupling(coupling.fluid, coupling.multibody, {"box": "left"})


def test_added_mass_effect_validation_quick(tmp_path):
    """`moorfsi validate added-mass-effect --quick` (thesis V.3.1): measured 22 steps to
    failure (thesis 43), growth -1.65 per step against -A/m = -2.14, stable with C_am = 1."""
    from moorfsi.validation.registry import run_validation

    metrics = run_validation("added-mass-effect", tmp_path, quick=True)["metrics"]
    assert metrics["stable_with_stabilisation"]["value"] is True
    assert 10 <= metrics["steps_to_failure_unstabilised"]["value"] <= 60
    assert -2.5 < metrics["growth_per_step_unstabilised"]["value"] < -1.3
    assert metrics["added_mass_over_mass"]["value"] > 1.5
    # the digits README.md quotes
    assert metrics["steps_to_failure_unstabilised"]["value"] == 22
    assert round(metrics["growth_per_step_unstabilised"]["value"], 2) == -1.65
    assert round(metrics["added_mass_over_mass"]["value"], 2) == 2.14


def test_the_mass_correction_follows_the_moved_mesh():
    """Moving the mesh changes the areas of the all-water elements; the mass correction
    (which sums them instead of integrating) must take them again after the move
    (TwoPhaseSolver.mesh_moved), or it "corrects" a volume error that is not there.
    Measured: without it the V.4.1 heave decay raised the free surface by 20 mm over half
    a period and the body gained energy (first crest 1.3 of the release instead of 0.6)."""
    from moorfsi.coupling.css import wall_pose
    from moorfsi.fluid import interface

    tank = Tank(length=2.0, height=1.0, depth=0.5, h_far=0.06, h_surface=0.02)
    mesh = tank_mesh_with_bodies(tank, [BodyWall(Rectangle((1.0, 0.0), WIDTH, HEIGHT), h_wall=0.02)])
    motion = MeshMotion(mesh, {"body": (1.0, 0.0)}, sliding={0: "left|right", 1: "bottom|top"})
    fluid = TwoPhaseSolver(mesh, h_surface=0.02, moving_walls=["body"], mesh_velocity=motion.mesh_velocity)
    fluid.set_initial(ngsolve.y)
    fluid.step(DT)                                       # builds the forms on the initial mesh
    body = RigidBody("box", mass=MASS, inertia=(1.0, 1.0, 1.0), position=(1.0, 0.0, 0.03),
                     free_dofs=("heave",))
    motion.move({"body": wall_pose(body, 2)})            # the body 3 cm up
    def summed_minus_integrated():
        summed = fluid._mass_correction.volume_and_slope()[0]
        return summed - interface.water_volume(fluid.phi, fluid.eps, mesh)
    stale = summed_minus_integrated()
    fluid.mesh_moved(motion.vertex_coordinates())
    fresh = summed_minus_integrated()
    assert abs(stale) > 1e-5                             # m^2: the stale areas' error
    assert abs(fresh) < 1e-12


def _accelerations(coupling, steps: int) -> np.ndarray:
    return np.array([coupling.step(DT).bodies["box"]["acceleration"][2] for _ in range(steps)])


def test_iss_predictor_weakens_the_added_mass_stabilisation():
    """The thesis rejected ISS partly because its interface predictor (IV.9) is less stable
    than CSS under strong added mass (A/m = 2.1 here).  Measured on the light box of this
    file, 12 steps of 2 ms:
    - stabilised (C_am = 1), predictor (1, 1/2): the acceleration alternates 0.38-0.88 m/s^2
      about the right mean, step after step (CSS: within 5 % of it from step 3);
      predictor (1, 0): the alternation decays (within 5 % after ~5 steps);
    - unstabilised: growth -3.5 per step with (1, 1/2), -2.8 with (1, 0), against CSS's
      -1.65 (the IV.14 model with A/m predicts -1.86 for CSS)."""
    css = _accelerations(_coupled(1.0), 12)
    second_order = _accelerations(_coupled(1.0, "iss"), 12)
    first_order = _accelerations(_coupled(1.0, "iss", predictor=(1.0, 0.0)), 12)
    mean = css[2:].mean()
    assert np.max(np.abs(css[2:] / mean - 1)) < 0.1
    assert second_order[2:].mean() == pytest.approx(mean, rel=0.05)
    assert np.min(np.abs(second_order[-4:] / mean - 1)) > 0.15       # still alternating
    assert np.max(np.abs(first_order[-4:] / mean - 1)) < 0.1          # settled
    growth = {}
    for name, coupling in (("css", _coupled(0.0)), ("iss", _coupled(0.0, "iss"))):
        late = _accelerations(coupling, 9)[-5:]
        growth[name] = np.mean(late[1:] / late[:-1])
    assert -2.0 < growth["css"] < -1.3
    assert growth["iss"] < -2.8
