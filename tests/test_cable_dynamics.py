"""Generalised-alpha dynamics: energy, convergence, prescribed motion, divergence."""

import numpy as np
import pytest

from moorfsi.mooring.cable import Cable, CableSegment, LineType, PrescribedMotion
from moorfsi.mooring.dynamics import CableDivergenceError, CableSimulation, GeneralizedAlpha, solve_static


def _swinging_chain(n=10, EA=1e6):
    lt = LineType(diameter=0.01, mass_per_length=2.0, EA=EA)
    cable = Cable([CableSegment(lt, 20.0, n)], fluid_density=0.0)
    cable.fix_node(0, [-5, 0, 0])
    cable.fix_node(-1, [5, 0, 0])
    s = cable.arc_length / 20.0
    q0 = cable.state_from_points(np.stack([-5 + 10 * s, 0 * s, -8 * np.sin(np.pi * s)], 1))
    q, _ = solve_static(cable, q0)
    pts, slopes = cable.positions(q).copy(), cable.slopes(q).copy()
    angle = 0.4  # rotate the hanging chain about the x axis and let it swing
    rot = np.array([[1, 0, 0], [0, np.cos(angle), -np.sin(angle)], [0, np.sin(angle), np.cos(angle)]])
    return cable, cable.state_from_points(pts @ rot.T, slopes @ rot.T)


def test_generalized_alpha_parameters():
    p = GeneralizedAlpha(1.0)
    assert (p.alpha_m, p.alpha_f, p.gamma, p.beta) == pytest.approx((0.5, 0.5, 0.5, 0.25))
    with pytest.raises(ValueError, match="rho_inf"):
        GeneralizedAlpha(1.5)


def test_undamped_swing_conserves_energy():
    cable, q0 = _swinging_chain()
    sim = CableSimulation(cable, q0, step=0.02, rho_inf=1.0, tol=1e-10)
    sim.advance(3.0)
    energy = np.asarray(sim.history.energy)
    assert np.ptp(energy) / abs(energy[0]) < 1e-3
    report = sim.energy_report()
    assert report["constraint_drift_m"] == 0.0
    assert abs(report["end_work_J"]) < 1e-9


def test_swing_converges_in_time_step():
    cable, q0 = _swinging_chain(EA=1e4)  # axial modes resolved by the steps below
    ends = []
    for h in (0.02, 0.01, 0.0025):
        sim = CableSimulation(cable, q0, step=h, rho_inf=0.9, tol=1e-10)
        sim.advance(2.0)
        ends.append(cable.positions(sim.state.q)[5])
    e1 = np.linalg.norm(ends[0] - ends[2])
    e2 = np.linalg.norm(ends[1] - ends[2])
    assert e2 < e1 / 2.5  # second order: 4x expected against the finest, at least 2.5x


def test_prescribed_table_motion_and_end_work():
    lt = LineType(diameter=0.02, mass_per_length=2.0, EA=1e6, damping=1e3, cd_normal=1.2, cd_tangential=0.1,
                  ca_normal=1.0)
    cable = Cable([CableSegment(lt, 20.0, 8)], fluid_density=1025.0)
    cable.fix_node(0, [0, 0, -20])
    times = np.linspace(0, 4, 41)
    pos = np.stack([12 + 0.5 * np.sin(np.pi * times), 0 * times, -4 + 0 * times], 1)
    cable.prescribe_node(-1, PrescribedMotion.from_table(times, pos))
    s = cable.arc_length / 20
    q0 = cable.state_from_points(np.stack([12 * s, 0 * s, -20 + 16 * s - 3 * np.sin(np.pi * s)], 1))
    cable.fix_node(-1, pos[0])
    q, _ = solve_static(cable, q0)
    cable.prescribe_node(-1, PrescribedMotion.from_table(times, pos))
    sim = CableSimulation(cable, q, step=0.05)
    sim.advance(4.0)
    assert np.allclose(cable.positions(sim.state.q)[-1], pos[-1], atol=1e-12)
    rep = sim.energy_report()
    assert rep["dissipated_J"] > 0  # drag and material damping take energy out


def test_divergence_keeps_last_good_state(tmp_path):
    cable, q0 = _swinging_chain(4)
    sim = CableSimulation(cable, q0, step=0.5, max_iterations=1, min_step=0.2,
                          failure_path=tmp_path / "last.npz")
    with pytest.raises(CableDivergenceError, match="last good state") as err:
        sim.advance(1.0)
    t, q, v, acc = (err.value.state[k] for k in ("t", "q", "v", "acc"))
    assert t == sim.state.t and np.all(np.isfinite(q))
    saved = np.load(tmp_path / "last.npz")
    assert np.array_equal(saved["q"], q)


def test_component_protocol_matches_the_residual():
    from moorfsi.bodies import CableComponent

    cable, q0 = _swinging_chain(4)
    cable.constraints.clear()
    comp = CableComponent("line", cable, q0)
    comp.velocities[:] = 0.1
    f0 = comp.forces(0.0)
    k, c = comp.jacobians(0.0)
    dq = np.zeros(cable.n_dofs)
    dq[7] = 1e-6
    comp.positions += dq
    f1 = comp.forces(0.0)
    assert np.allclose((f1 - f0) / 1e-6, -k[:, 7], rtol=1e-4, atol=1e-3)
    m = comp.mass_matrix()
    assert m.shape == (cable.n_dofs, cable.n_dofs)
    assert np.sum(m[0::6, 0::6]) == pytest.approx(2.0 * 20.0, rel=1e-12)  # total mass
    assert comp.node_dofs(-1) == [24, 25, 26]
