"""ANCF statics against the elastic catenary; the thesis's initialisations."""

import numpy as np
import pytest

from moorfsi.mooring.cable import Cable, CableSegment, LineType, PointLoad, catenary_state
from moorfsi.mooring.catenary import Segment, solve_line
from moorfsi.mooring.dynamics import CableDivergenceError, solve_static
from moorfsi.mooring.seabed import Seabed
from moorfsi.validation import hanging_chain as hc


def test_hanging_chain_top_tension_matches_catenary():
    cable, q, info = hc.equilibrium_catenary(32)
    assert info["converged"]
    r, _ = cable.assemble(q, 0 * q, 0 * q, 0.0, jacobian=False)
    top = np.linalg.norm(cable.end_force(r, -1))
    ref = solve_line(50.0, 0.0, [Segment(100.0, hc.MASS_PER_LENGTH * hc.GRAVITY, hc.EA)], seabed=False)
    assert top == pytest.approx(ref.fairlead_tension_magnitude, rel=1e-5)
    # both end forces together carry the weight
    bottom = cable.end_force(r, 0)
    assert (cable.end_force(r, -1) + bottom)[2] == pytest.approx(-hc.MASS_PER_LENGTH * hc.GRAVITY * 100.0, rel=1e-9)


def test_layout_converges_towards_finer_cable():
    fine, qf, _ = hc.equilibrium_catenary(64)
    errors = []
    for n in (4, 8, 16):
        cable, q, _ = hc.equilibrium_catenary(n)
        errors.append(hc.layout_error(cable, q, fine, qf, 64))
    assert errors[0] > errors[1] > errors[2]
    assert errors[2] / 100.0 < 1e-4


def test_compressed_start_reaches_the_catenary_equilibrium():
    """The compressed start comes to rest on the catenary equilibrium by itself (before the
    Newton polish: 9.4e-9 L at 32 elements after 60 s, thesis V.5.2 threshold 1e-6 L); the
    polish then lands on the same equilibrium to round-off."""
    c3, q3, _ = hc.equilibrium_catenary(32)
    c2, q2, _, at_rest = hc.equilibrium_compressed(32, step=0.05, duration=60.0)
    assert hc.layout_error(c2, at_rest, c3, q3, 32) / 100.0 < 1e-6
    assert hc.layout_error(c2, q2, c3, q3, 32) / 100.0 < 1e-10


def test_grounded_line_on_seabed_matches_catenary():
    lt = LineType(diameter=0.0025, mass_per_length=0.121, EA=560e3, submerged_weight=1.036)
    cable = Cable([CableSegment(lt, 6.98, 40)], seabed=Seabed(depth=2.8, stiffness=3e6), fluid_density=1000.0)
    anchor, fairlead = np.array([0, 0, -2.8]), np.array([6.143, 0, -2.8 + 2.651])
    cable.fix_node(0, anchor)
    cable.fix_node(-1, fairlead)
    q0, sol = catenary_state(cable, anchor, fairlead)
    q, _ = solve_static(cable, q0)
    r, _ = cable.assemble(q, 0 * q, 0 * q, 0.0, jacobian=False)
    force = cable.end_force(r, -1)
    assert np.linalg.norm(force) == pytest.approx(sol.fairlead_tension_magnitude, rel=1e-3)
    assert -force[0] == pytest.approx(sol.fairlead_tension[0], rel=2e-3)
    # grounded nodes rest within a millimetre of the seabed
    z = cable.positions(q)[:, 2]
    assert z.min() > -2.8 - 1e-3


def test_multi_segment_line_with_clump_weight():
    chain = LineType(diameter=0.05, mass_per_length=20.0, EA=1e8)
    rope = LineType(diameter=0.05, mass_per_length=2.0, EA=1e7)
    cable = Cable([CableSegment(chain, 30.0, 10), CableSegment(rope, 30.0, 10)], fluid_density=0.0,
                  point_loads=[PointLoad(node=10, mass=100.0)])
    cable.fix_node(0, [0, 0, 0])
    cable.fix_node(-1, [40, 0, 0])
    q0, _ = catenary_state(cable, [0, 0, 0], [40, 0, 0])  # the catenary without the clump
    q, info = solve_static(cable, q0)
    r, _ = cable.assemble(q, 0 * q, 0 * q, 0.0, jacobian=False)
    total = (cable.end_force(r, 0) + cable.end_force(r, -1))[2]
    assert total == pytest.approx(-9.81 * (20 * 30 + 2 * 30 + 100), rel=1e-9)
    # the clump weight pulls the junction down compared with the same line without it
    bare = Cable([CableSegment(chain, 30.0, 10), CableSegment(rope, 30.0, 10)], fluid_density=0.0)
    bare.fix_node(0, [0, 0, 0])
    bare.fix_node(-1, [40, 0, 0])
    q_bare, _ = solve_static(bare, q0)
    assert cable.positions(q)[10, 2] < bare.positions(q_bare)[10, 2] - 1.0


def test_static_failure_message_and_state():
    lt = LineType(diameter=0.01, mass_per_length=1.0, EA=1e6)
    cable = Cable([CableSegment(lt, 10.0, 4)], fluid_density=0.0)
    cable.fix_node(0, [0, 0, 0])
    cable.fix_node(-1, [5, 0, 0])
    with pytest.raises(CableDivergenceError, match="solve_static") as err:
        solve_static(cable, cable.straight_state([0, 0, 0], [5, 0, 0]), max_iterations=1)
    assert err.value.state is not None
