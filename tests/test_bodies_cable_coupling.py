"""The ANCF cable (moorfsi.bodies.cable_component.CableComponent) in the implicit multibody system."""

import numpy as np
import pytest

from moorfsi.bodies import BodyPoint, CableComponent, GroundPoint, MultibodySystem, PointJoint, RigidBody
from moorfsi.bodies.hydrostatics import LinearHydrostatics
from moorfsi.mooring import cable as cable_module

G, RHO = 9.81, 1000.0


def test_taut_ancf_line_holds_a_buoy_down():
    """A vertical ANCF line (10 elements) from an anchor 50 m down to a heave-only buoy
    whose buoyancy exceeds its weight.  Backward Euler relaxes to the static balance:
    line tension T(s) = T0 + w s, stretched height L + (T0 L + w L^2 / 2) / EA, and
    buoy K33 dz = F_net - (T0 + w L)."""
    depth, length, EA, w = 50.0, 49.9, 1e7, 50.0
    line_type = cable_module.LineType(diameter=0.05, mass_per_length=10.0, EA=EA, submerged_weight=w)
    cable = cable_module.Cable([cable_module.CableSegment(line_type, length, 10)], fluid_density=0.0,
                               mass_damping=0.5)
    q0 = cable.straight_state((0, 0, -depth), (0, 0, 0))
    line = CableComponent("line", cable, q0)
    K33, net_up = 5e4, 2e4                                   # N/m; buoyancy - weight (N)
    mass = 2000.0
    body = RigidBody("buoy", mass, [1e3] * 3, free_dofs=["heave"],
                     forces=[LinearHydrostatics(np.diag([0, 0, K33, 0, 0, 0]), (0, 0, 0),
                                                displaced_volume=(mass * G + net_up) / (RHO * G))])
    anchor = PointJoint(line.point(0), GroundPoint((0, 0, -depth)))
    fairlead = PointJoint(line.point(-1), BodyPoint(body, (0, 0, 0)))
    system = MultibodySystem([body], components=[line], joints=[anchor, fairlead])
    for _ in range(300):
        system.step(0.05)
    # static balance: unknowns T0 (tension at the anchor) and dz (buoy heave)
    A = np.array([[length / EA, -1.0], [1.0, K33]])
    b = np.array([depth - length - w * length ** 2 / (2 * EA), net_up - w * length])
    T0, dz = np.linalg.solve(A, b)
    assert body.position[2] == pytest.approx(dz, rel=1e-8)
    assert fairlead.reaction[2] == pytest.approx(T0 + w * length, rel=1e-8)   # force on the line end
    assert anchor.reaction[2] == pytest.approx(-T0, rel=1e-8)


def test_buoy_on_an_ancf_line_heave_period():
    """Free heave of the buoy on the taut ANCF line: the period matches the linear estimate
    2 pi sqrt((m + m_line/3) / (K33 + EA/L)) (line mass lumped by the 1/3 rule; the axial
    line modes are ~50x faster)."""
    depth, length, EA, w = 50.0, 49.9, 1e7, 50.0
    line_type = cable_module.LineType(diameter=0.05, mass_per_length=10.0, EA=EA, submerged_weight=w)
    cable = cable_module.Cable([cable_module.CableSegment(line_type, length, 10)], fluid_density=0.0)
    K33, net_up, mass = 5e4, 2e4, 2000.0
    A = np.array([[length / EA, -1.0], [1.0, K33]])
    T0, dz = np.linalg.solve(A, [depth - length - w * length ** 2 / (2 * EA), net_up - w * length])
    # start 2 cm above the static position, line stretched uniformly to it
    top = dz + 0.02
    line = CableComponent("line", cable, cable.straight_state((0, 0, -depth), (0, 0, top)))
    body = RigidBody("buoy", mass, [1e3] * 3, position=(0, 0, top), free_dofs=["heave"],
                     forces=[LinearHydrostatics(np.diag([0, 0, K33, 0, 0, 0]), (0, 0, 0),
                                                displaced_volume=(mass * G + net_up) / (RHO * G))])
    joints = [PointJoint(line.point(0), GroundPoint((0, 0, -depth))),
              PointJoint(line.point(-1), BodyPoint(body, (0, 0, 0)))]
    system = MultibodySystem([body], components=[line], joints=joints, scheme="midpoint")
    period = 2 * np.pi * np.sqrt((mass + 10.0 * length / 3) / (K33 + EA / length))
    dt = period / 200
    z = []
    for _ in range(400):
        system.step(dt)
        z.append(body.position[2] - dz)
    from moorfsi.analysis import mean_period
    assert mean_period(dt * np.arange(400), np.array(z), direction="both") == pytest.approx(period, rel=2e-3)
    assert np.max(np.abs(z[-100:])) == pytest.approx(0.02, rel=0.02)    # mid-point: no decay
