"""A mooring line in a CFD wave (issue 16 item 2, moorfsi.validation.cfd_mooring): the
Morison loads from the CFD's kinematics at the cable nodes against the wave theory's, the
line built for the tank, and (slow) the quick ``cfd-mooring-loads`` validation."""

from __future__ import annotations

import numpy as np
import pytest

from ngsolve import CF, cos, exp, sin, x, y

from moorfsi.coupling.mooring_kinematics import SOURCE_CFD, CfdKinematics
from moorfsi.fluid.mesh import Tank, tank_mesh
from moorfsi.fluid.twophase import TwoPhaseSolver
from moorfsi.mooring.morison import as_kinematics
from moorfsi.validation.cfd_mooring import MooringLineSetup, build_line, node_morison_force
from moorfsi.waves import Airy


def _airy_velocity(wave, t):
    """The Airy velocity field (u_x, u_z) as an NGSolve CoefficientFunction of (x, z=y)."""
    a, k, omega, d = 0.5 * wave.height, float(wave.wavenumbers[0]), float(wave.omegas[0]), wave.depth
    s = k * (y + d)
    cosh, sinh = 0.5 * (exp(s) + exp(-s)), 0.5 * (exp(s) - exp(-s))
    phase = k * x - omega * t
    scale = a * omega / np.sinh(k * d)
    return CF((scale * cosh * cos(phase), scale * sinh * sin(phase)))


def test_cfd_morison_loads_equal_the_wave_theorys_for_the_wave_field():
    """The fluid's velocity set to an Airy wave's at t - dt and t (P2, h = 2 cm): the Morison
    force per unit length at the nodes of a line in the water, from CfdKinematics (located
    nodes, P2 velocity, backward-difference material acceleration), equals the one from the
    wave theory at the same nodes within 1 % of its largest value (the backward difference
    is O(omega dt / 2) = 0.3 % off at dt = 1 ms; interpolation adds less)."""
    h, dt, t = 0.02, 1e-3, 0.43
    wave = Airy(height=0.02, period=1.0, depth=0.3)
    mesh = tank_mesh(Tank(length=1.5, height=0.4, depth=0.3, h_far=h, h_surface=h))
    solver = TwoPhaseSolver(mesh, h)
    solver.set_initial(y)
    kinematics = CfdKinematics(solver, wave=wave)
    for time in (t - dt, t):
        solver.velocity.Set(_airy_velocity(wave, time))
        solver.time = time
        kinematics.fluid_stepped()
    line = MooringLineSetup(anchor=(0.2, 0.0, -0.3), fairlead=(1.2, 0.0, -0.05), length=1.15, n_elements=12)
    cable, q = build_line(line, 0.3, kinematics, 1000.0, 9.81)
    from moorfsi.mooring.dynamics import CableState
    state = CableState(t, q, np.zeros_like(q), np.zeros_like(q), np.zeros_like(q))
    points = cable.positions(q)
    cfd = node_morison_force(cable, state, *kinematics(points, t), line)
    assert (kinematics.sources == SOURCE_CFD).all()
    theory = node_morison_force(cable, state, *as_kinematics(wave)(points, t), line)
    scale = np.abs(theory).max()
    assert scale > 1e-3                                  # the wave loads the line (N/m)
    np.testing.assert_allclose(cfd, theory, atol=0.01 * scale)
    np.testing.assert_allclose(cfd[:, 1], 0.0, atol=0)   # the tank's plane: no y load
    wave_kinematics = as_kinematics(wave)(points, t)
    parts = [node_morison_force(cable, state, *wave_kinematics, line, part) for part in ("drag", "inertia")]
    np.testing.assert_allclose(parts[0] + parts[1], theory, atol=1e-15)   # the two parts add up
    assert np.abs(parts[0]).max() > 0.1 * scale and np.abs(parts[1]).max() > 0.1 * scale


def test_the_analysis_scores_known_amplitude_and_phase_errors():
    """analyse_cfd_mooring_loads on synthetic records: every CFD series is the theory's
    times (1 + 0.1) e^{0.2 i} (a 10 % amplitude error and a 0.2 rad phase lead), so every
    relative difference is |1.1 e^{0.2 i} - 1|, the horizontal velocity's per-node ratio
    is 1.1 and every phase lag is -0.2 rad."""
    from types import SimpleNamespace

    from moorfsi.validation.cfd_mooring import analyse_cfd_mooring_loads
    from moorfsi.validation.wave_tank import WaveTankSetup

    period, nodes, steps = 0.8, 5, 400
    t = np.arange(0, 6 * period, period / steps)
    omega, gain, lead = 2 * np.pi / period, 1.1, 0.2
    x_phase = np.linspace(0.0, 2.0, nodes)[None, :, None]

    def series(scale, shift):                    # (steps, nodes, 3)
        base = np.cos(omega * t[:, None, None] - x_phase + shift + np.array([0.0, 0.0, 0.5]))
        return scale * base * np.array([1.0, 0.0, 0.5])

    run = {"time": t, "cfd_nodes": np.full(len(t), nodes),
           "tension_cfd": 0.2 + series(gain, lead)[:, 0, 0], "tension_wave": 0.2 + series(1.0, 0.0)[:, 0, 0],
           "elevation": np.zeros((len(t), 1)), "gauge_x": [0.0],
           "theory": SimpleNamespace(elevation=lambda x, y, times: 0.01 * np.cos(omega * times)),
           "wave": SimpleNamespace(period=period, height=0.02)}
    run["elevation"][:, 0] = 0.01 * np.cos(omega * t)
    for name in ("force", "velocity", "acceleration"):
        run[f"{name}_cfd"], run[f"{name}_wave"] = series(gain, lead), series(1.0, 0.0)
    run["drag_cfd"], run["drag_wave"] = 0.5 * run["force_cfd"], 0.5 * run["force_wave"]   # inertia: the other half
    result = analyse_cfd_mooring_loads(run, WaveTankSetup(analysis_periods=4))
    expected = abs(gain * np.exp(1j * lead) - 1)
    for key in ("morison_rel_diff", "drag_rel_diff", "inertia_rel_diff", "velocity_rel_diff",
                "acceleration_rel_diff", "tension_rel_diff"):
        assert result[key] == pytest.approx(expected, rel=1e-6), key
    np.testing.assert_allclose(result["velocity_x_ratio"], gain, rtol=1e-6)
    # a lead is a negative lag
    np.testing.assert_allclose(result["velocity_x_phase_lag_rad"], -lead, rtol=1e-6)
    assert result["morison_phase_lag_rad"] == pytest.approx(-lead, rel=1e-6)
    assert result["tension_phase_lag_rad"] == pytest.approx(-lead, rel=1e-6)
    assert result["tension_amplitude_N"]["cfd"] / result["tension_amplitude_N"]["wave"] == pytest.approx(gain)


def test_the_validation_line_rests_on_the_floor_and_hangs_below_the_troughs():
    """The still-water line of the validation: its lower part on the seabed (the tank
    floor), its fairlead below the quick wave's troughs, in the working section."""
    line = MooringLineSetup()
    cable, q = build_line(line, 0.4, None, 998.2, 9.81)
    z = cable.positions(q)[:, 2]
    assert np.sum(z < -0.399) >= 10 and z.max() <= -0.08 + 1e-12
    assert 0.05 < cable.tension(q)[-1] < 0.5             # N: a slack line in tension


@pytest.fixture(scope="module")
def quick_cfd_mooring(tmp_path_factory):
    from moorfsi.validation.registry import run_validation
    out = tmp_path_factory.mktemp("cfd_mooring")
    result = run_validation("cfd-mooring-loads", out, quick=True)
    assert (out / "cfd-mooring-loads" / "cfd_mooring_loads.csv").is_file()
    return result["metrics"]


@pytest.mark.slow
def test_quick_cfd_morison_loads_within_5_percent_of_the_wave_theory(quick_cfd_mooring):
    assert quick_cfd_mooring["morison_rel_diff"]["value"] < 0.05


@pytest.mark.slow
def test_quick_cfd_line_tension_within_5_percent_of_the_wave_driven_line(quick_cfd_mooring):
    assert quick_cfd_mooring["tension_rel_diff"]["value"] < 0.05
