"""The stabilisation with the coupled added mass of several bodies (issue 15 item 10).

A fluid whose reaction lags one step, -A a(n) with A the coupled (body, DOF) added-mass
matrix, acting on free bodies in the multibody system: the accelerations must reach
(M + A) a = f.  References: the exact solve of (M + A) a = f, and the growth factor of
the lagged iteration (M + E)^-1 (E - A) from linear algebra (stabilisation.lagged_radius).
A is the potential-flow added mass of circles from the multipole series (the added-mass-pair
validation's reference, its own solver).
"""

import numpy as np
import pytest

from moorfsi.bodies.multibody import MultibodySystem
from moorfsi.bodies.rigid_body import RigidBody
from moorfsi.bodies.stabilisation import lagged_radius, per_body_blocks
from moorfsi.validation.added_mass import multipole_added_mass

RADIUS = 0.5
TRIANGLE = [(0.0, 0.0), (1.05, 0.0), (0.525, 0.909)]   # three circles 5 cm apart
PAIR = TRIANGLE[:2]


def planar_to_six(matrix2):
    """(2N, 2N) over (body, x or z) -> (6N, 6N) over (body, 6 DOFs), other DOFs zero."""
    n = matrix2.shape[0] // 2
    out = np.zeros((6 * n, 6 * n))
    index = [6 * k + d for k in range(n) for d in (0, 2)]
    out[np.ix_(index, index)] = matrix2
    return out


def lagged_run(centres, density, coupled: bool, steps=40, dt=1e-3):
    """Accelerations of circles of ``density`` x water under a constant force on the first,
    the fluid reaction lagged one step; the stabilisation per body or coupled."""
    added2 = multipole_added_mass(RADIUS, centres)
    added = planar_to_six(added2)
    mass = density * 998.2 * np.pi * RADIUS ** 2
    bodies = [RigidBody(f"b{k}", mass=mass, inertia=(1.0, 1.0, 1.0), position=(x, 0.0, z),
                        free_dofs=("surge", "heave")) for k, (x, z) in enumerate(centres)]
    system = MultibodySystem(bodies, gravity=(0.0, 0.0, 0.0))
    names = [b.name for b in bodies]
    if coupled:
        system.set_coupled_added_mass_estimate(names, added)
    else:
        for k, body in enumerate(bodies):
            body.set_added_mass_estimate(added[6 * k:6 * k + 6, 6 * k:6 * k + 6])
    force = np.zeros(6 * len(bodies))
    force[0], force[2] = 1.0, 0.5        # N, on the first body
    history = []
    for _ in range(steps):
        previous = np.concatenate([b.acceleration for b in bodies])
        reaction = -added @ previous
        loads = {b.name: force[6 * k:6 * k + 6] + reaction[6 * k:6 * k + 6] for k, b in enumerate(bodies)}
        system.step(dt, external_forces=loads)
        history.append(np.concatenate([b.acceleration for b in bodies]))
    exact_mass = mass * np.eye(2 * len(bodies)) + added2
    planar = [6 * k + d for k in range(len(bodies)) for d in (0, 2)]
    exact = np.linalg.solve(exact_mass, force[planar])
    return np.array(history)[:, planar], exact, mass, added2


def test_coupled_estimate_gives_the_exact_accelerations_at_once():
    """E = A: the lagged term cancels, (M + A) a(n+1) = f from the first step (1e-9)."""
    history, exact, *_ = lagged_run(TRIANGLE, 0.1, coupled=True, steps=5)
    for row in history:
        assert np.allclose(row, exact, rtol=1e-9, atol=1e-12)


def test_per_body_stabilisation_of_three_coupled_light_bodies_diverges():
    """Per-body blocks of a triangle of light circles: the error grows by the lagged
    radius per step (linear algebra: 1.14 at density 0.1); the coupled matrix converges."""
    history, exact, mass, added2 = lagged_run(TRIANGLE, 0.1, coupled=False, steps=60)
    radius = lagged_radius(mass * np.eye(6), added2, per_body_blocks(added2, 2))
    assert radius > 1.1
    error = np.linalg.norm(history - exact, axis=1)
    growth = (error[-1] / error[-21]) ** (1 / 20)
    assert growth == pytest.approx(radius, rel=0.01)


def test_per_body_stabilisation_of_a_pair_converges_at_the_lagged_rate():
    """Two bodies: per-body stabilisation cannot diverge (the sign flip argument of
    lagged_radius); the error shrinks by the lagged radius per step (0.42 at density 0.1)."""
    history, exact, mass, added2 = lagged_run(PAIR, 0.1, coupled=False, steps=30)
    radius = lagged_radius(mass * np.eye(4), added2, per_body_blocks(added2, 2))
    assert 0.3 < radius < 1.0
    error = np.linalg.norm(history - exact, axis=1)
    growth = (error[20] / error[10]) ** (1 / 10)
    assert growth == pytest.approx(radius, rel=0.02)
    assert error[-1] < 1e-6 * error[0]


@pytest.mark.parametrize("density", [0.01, 0.1, 0.3, 1.0, 3.0])
@pytest.mark.parametrize("gap", [0.02, 0.1, 0.5])
def test_two_bodies_never_diverge_with_per_body_blocks(density, gap):
    """The pair's lagged radius with per-body blocks stays below 1 whatever the density
    and gap (the proof in lagged_radius; this checks it on the multipole matrices)."""
    centres = [(0.0, 0.0), (2 * RADIUS + gap, 0.3 * gap)]
    added2 = multipole_added_mass(RADIUS, centres)
    mass = density * 998.2 * np.pi * RADIUS ** 2
    assert lagged_radius(mass * np.eye(4), added2, per_body_blocks(added2, 2)) < 1.0


def test_coupled_estimate_validates_its_input():
    bodies = [RigidBody(f"b{k}", mass=1.0, inertia=(1.0, 1.0, 1.0)) for k in range(2)]
    system = MultibodySystem(bodies)
    with pytest.raises(ValueError, match="12x12"):
        system.set_coupled_added_mass_estimate(["b0", "b1"], np.eye(6))
    with pytest.raises(ValueError, match="repeat"):
        system.set_coupled_added_mass_estimate(["b0", "b0"], np.eye(12))
    with pytest.raises(KeyError, match="no body named"):
        system.set_coupled_added_mass_estimate(["b0", "x"], np.eye(12))
