"""Snap loads (the thesis lists their verification among its limits, METHODS.md 23.4): a
mass falling on a slack ANCF rope that snaps taut, against the energy balance of a light
linear-elastic rope.

A rope of length L, axial stiffness EA (no compression), hangs straight and unstretched
from a fixed point; a mass M at its end moves down at v0 (it has fallen 1.27 m).  For a
rope much lighter than the mass, energy gives the largest stretch x and tension

    (1/2) M_eff v0^2 + M g x = (1/2) (EA / L) x^2,   T_max = M g + sqrt((M g)^2 + (EA / L) M_eff v0^2),

M_eff = M + m_rope / 3 (the rope's kinetic energy, Rayleigh; m_rope / M = 1e-3); here
T_max = 6.2 M g.  The rope's axial wave crosses it in 3 ms, the snap lasts 0.3 s, so the
rope's tension is uniform to well below 1e-3 of T_max.  In air: no buoyancy or drag.
"""

import numpy as np
import pytest

from moorfsi.bodies import BodyPoint, CableComponent, GroundPoint, MultibodySystem, PointJoint, RigidBody
from moorfsi.mooring import cable as cable_module

G, LENGTH, EA, MASS, SPEED, ROPE_MASS_PER_LENGTH = 9.81, 10.0, 1e6, 1000.0, 5.0, 0.1


def _snap_load() -> float:
    effective_mass = MASS + ROPE_MASS_PER_LENGTH * LENGTH / 3
    return MASS * G + np.sqrt((MASS * G) ** 2 + EA / LENGTH * effective_mass * SPEED ** 2)


def _fall(scheme: str, dt: float, elements: int = 10):
    """The mass on the rope from the moment it is taut until it comes back up to where the
    rope goes slack: (times, mid-rope tension N, mass heave m, mass vertical velocity m/s)."""
    rope = cable_module.LineType(diameter=0.01, mass_per_length=ROPE_MASS_PER_LENGTH, EA=EA, no_compression=True)
    cable = cable_module.Cable([cable_module.CableSegment(rope, LENGTH, elements)], fluid_density=0.0)
    velocities = np.zeros(cable.n_dofs)
    for node in range(elements + 1):        # the taut rope's first mode: 0 at the top, -v0 at the mass
        velocities[cable.node_position_dofs(node)[2]] = -SPEED * node / elements
    line = CableComponent("rope", cable, cable.straight_state((0, 0, 0), (0, 0, -LENGTH)), v0=velocities)
    mass = RigidBody("mass", MASS, [10.0] * 3, position=(0, 0, -LENGTH), velocity=(0, 0, -SPEED))
    joints = [PointJoint(line.point(0), GroundPoint((0, 0, 0))), PointJoint(line.point(-1), BodyPoint(mass, (0, 0, 0)))]
    system = MultibodySystem([mass], components=[line], joints=joints, scheme=scheme, gravity=(0, 0, -G))
    rows = []
    while not rows or rows[-1][2] <= -LENGTH:
        system.step(dt)
        tension = line.tension()
        rows.append((system.time, tension[len(tension) // 2], mass.position[2], mass.velocity[2]))
        assert system.time < 1.0, "the mass did not come back up"
    return np.array(rows).T


def test_the_snap_load_of_a_mass_on_a_rope_matches_the_energy_balance():
    """Mid-point rule (no numerical damping), 10 elements, dt = 1.6 ms (the snap's quarter
    period 0.16 s in 100 steps): the largest mid-rope tension within 0.5 % of T_max
    (measured +0.04 %; 20 elements +0.02 %), and the mass leaves the taut rope upwards at
    v0 within 0.5 % (measured +0.19 %: energy kept through the snap), after the taut phase
    of the linear spring's motion (to one step)."""
    times, tension, heave, velocity = _fall("midpoint", 1.6e-3)
    reference = _snap_load()
    assert reference / (MASS * G) == pytest.approx(6.2, abs=0.01)   # a snap (README: 6.2 times the weight)
    assert tension.max() == pytest.approx(reference, rel=5e-3)
    stretch = -LENGTH - heave.min()
    assert EA / LENGTH * stretch == pytest.approx(reference, rel=5e-3)
    # the taut phase of x = x_s + A sin(w t - p), x(0) = 0, x'(0) = v0: (pi + 2 asin(x_s / A)) / w
    omega = np.sqrt(EA / LENGTH / (MASS + ROPE_MASS_PER_LENGTH * LENGTH / 3))
    sag = MASS * G / (EA / LENGTH)
    taut = (np.pi + 2 * np.arcsin(sag / np.hypot(sag, SPEED / omega))) / omega
    assert times[-1] == pytest.approx(taut, abs=2e-3)       # one step
    assert velocity[-1] == pytest.approx(SPEED, rel=5e-3)


def test_backward_euler_snap_load_converges_at_first_order():
    """Backward Euler (the moored-body runs' scheme) damps the snap: measured -1.16 % of
    T_max at dt = 1.6 ms and -0.28 % at 0.4 ms, an observed order of 1.0; asked: below
    T_max, within 2 % at 1.6 ms, and the error ratio of the two steps between 3 and 5."""
    reference = _snap_load()
    coarse = _fall("backward-euler", 1.6e-3)[1].max() / reference - 1
    fine = _fall("backward-euler", 0.4e-3)[1].max() / reference - 1
    assert -0.02 < coarse < 0 and fine < 0
    assert 3 < coarse / fine < 5
