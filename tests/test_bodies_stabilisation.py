"""The added-mass stabilisation (thesis IV.13-IV.17, IV.25) and the V.3.3 1-DOF algebra."""

import math

import numpy as np
import pytest

from moorfsi import rotations
from moorfsi.bodies import MultibodySystem, RigidBody
from moorfsi.bodies._kernels import one_dof_lagged_heave
from moorfsi.analysis import log_increment_per_swing, mean_period
from moorfsi.bodies.stabilisation import amplification_matrix
from moorfsi.validation.bodies import first_crossing, lagged_sequence, one_dof_response


def test_multibody_system_reproduces_the_v33_kernel():
    """One heave body, explicit spring callback, lagged fluid reaction -m_a a(n) passed to
    step(), estimate A = C_am m_a: the same update as the numba kernel, step by step."""
    m, m_a, scale, dt = 1000.0, 1000.0, 3.0, 1e-3
    k = (2 * np.pi) ** 2 * (m + m_a)
    body = RigidBody("b", m, [1, 1, 1], position=(0, 0, 0.1), free_dofs=["heave"],
                     forces=[lambda b, t: [0, 0, -k * b.position[2], 0, 0, 0]])
    body.set_added_mass_estimate(np.diag([0, 0, m_a, 0, 0, 0]), scale=scale)
    system = MultibodySystem([body], gravity=(0, 0, 0))
    z = [0.1]
    for _ in range(300):
        system.step(dt, {"b": [0, 0, -m_a * body.acceleration[2], 0, 0, 0]})
        z.append(body.position[2])
    expected = one_dof_lagged_heave(m, m_a, scale * m_a, k, dt, 300, 0.1)
    assert np.allclose(z, expected, rtol=0, atol=1e-13)


@pytest.mark.parametrize("estimate, grows", [(0.0, True), (0.4, True), (0.6, False), (2.0, False), (8.0, False)])
def test_stability_boundary_of_the_lagged_recurrence(estimate, grows):
    """m = 1, m_a = 2: the acceleration error is multiplied by (A - m_a)/(m + A) per step,
    unstable for A < (m_a - m)/2 = 0.5 (A >= m_a damps, as the thesis states)."""
    sequence = lagged_sequence(mass=1.0, added_mass=2.0, n_steps=60, estimate=estimate)
    limit = 1.0 / (1.0 + 2.0)
    error = np.abs(sequence - limit)
    assert (error[-1] > 1e3) == grows
    if not grows:
        factor = abs(estimate - 2.0) / (1.0 + estimate)
        assert error[-1] <= error[0] * factor ** 59 * 1.0001 + 1e-15


def test_c_am_zero_is_no_stabilisation():
    body = RigidBody("b", 1.0, [1, 1, 1], free_dofs=["heave"])
    body.set_added_mass_estimate(np.diag([0, 0, 2.0, 0, 0, 0]), scale=0.0)
    assert np.allclose(body.mass_matrix(), np.diag([1, 1, 1, 1, 1, 1.0]))
    assert np.allclose(lagged_sequence(n_steps=6, estimate=0.0), [1, -1, 3, -5, 11, -21])


def test_global_added_mass_is_rotated_into_the_body_equations():
    """IV.25: a body yawed by 90 deg with an anisotropic *global* added mass A_g and the
    lagged fluid reaction -A_g s''(n) formed in global axes: with the estimate A = A_g the
    global acceleration is f / (M + A_g) from the first step, whatever the orientation."""
    A_g = np.diag([3.0, 1.0, 0.0, 5.0, 1.0, 0.0])
    body = RigidBody("b", 2.0, [1.0, 2.0, 3.0], orientation=rotations.from_euler(0, 0, np.pi / 2),
                     free_dofs=["surge", "sway"])
    body.set_added_mass_estimate(A_g)
    system = MultibodySystem([body], gravity=(0, 0, 0))
    force = np.array([1.0, 1.0, 0.0, 0.0, 0.0, 0.0])        # global axes
    for _ in range(5):
        fluid = -A_g @ body.acceleration
        system.step(1e-3, {"b": force + fluid})
    assert body.acceleration[0] == pytest.approx(1.0 / (2.0 + 3.0), rel=1e-9)
    assert body.acceleration[1] == pytest.approx(1.0 / (2.0 + 1.0), rel=1e-9)


def test_global_rotational_added_mass_in_body_axes():
    A_g = np.diag([0.0, 0.0, 0.0, 5.0, 1.0, 0.0])
    body = RigidBody("b", 2.0, [1.0, 2.0, 3.0], orientation=rotations.from_euler(0, 0, np.pi / 2),
                     free_dofs=["pitch"])                    # body y = global -x after the yaw
    body.set_added_mass_estimate(A_g)
    system = MultibodySystem([body], gravity=(0, 0, 0))
    for _ in range(3):
        fluid = -A_g @ body.acceleration
        system.step(1e-4, {"b": np.array([0, 0, 0, 0.7, 0, 0]) + fluid})
    # about global x the rigid inertia is body I_yy = 2 and the added inertia A_g[3, 3] = 5
    assert body.acceleration[3] == pytest.approx(0.7 / (2.0 + 5.0), rel=1e-6)


def test_measured_gain_and_period_match_the_eigenvalues():
    """The per-swing gain and period measured from the time series equal the ones from
    the eigenvalues of the one-step map (m = m_a, dt = 1e-3 T, C_am = 5)."""
    def eigen(scale):
        lam = np.linalg.eigvals(amplification_matrix(1000.0, 1000.0, scale * 1000.0, 1e-3))
        l = lam[np.argmax(np.abs(lam.imag))]
        period = 2 * np.pi * 1e-3 / abs(np.angle(l))
        return np.log(abs(l)) / 1e-3 * period / 2, period   # log increment per half period
    inc1, p1 = eigen(1.0)
    inc5, p5 = eigen(5.0)
    m_inc1, m_p1 = one_dof_response(1.0, 1e-3, 1.0)
    m_inc5, m_p5 = one_dof_response(1.0, 1e-3, 5.0)
    assert math.expm1(m_inc5 - m_inc1) == pytest.approx(math.expm1(inc5 - inc1), rel=0.02)
    assert m_p5 / m_p1 - 1 == pytest.approx(p5 / p1 - 1, rel=0.02)
    assert m_p1 == pytest.approx(1.0, rel=1e-5)           # C_am = 1: T = 1 s


def test_signal_helpers_on_a_known_signal():
    t = np.linspace(0, 10, 20001)
    x = np.exp(0.05 * t) * np.cos(2 * np.pi * t / 1.25)
    assert mean_period(t, x, direction="both") == pytest.approx(1.25, rel=1e-4)
    assert log_increment_per_swing(x) == pytest.approx(0.05 * 1.25 / 2, rel=1e-3)
    scales = np.array([1.0, 2.0, 4.0, 8.0])
    assert first_crossing(scales, [0.0, 0.005, 0.015, 0.03], 0.01) == pytest.approx(2 * np.sqrt(2))
    assert math.isnan(first_crossing(scales, [0, 0, 0, 0], 0.01))


def test_stabilisation_force_is_held_over_substeps():
    """With sub-steps the correction C_am A a(n) uses the mean acceleration of the previous
    fluid step and stays constant over its sub-steps: A = m_a still gives f/(m + m_a)."""
    body = RigidBody("b", 1.0, [1, 1, 1], free_dofs=["heave"])
    body.set_added_mass_estimate(np.diag([0, 0, 2.0, 0, 0, 0]))
    system = MultibodySystem([body], gravity=(0, 0, 0), substeps=7)
    for _ in range(10):
        system.step(0.01, {"b": [0, 0, 1.0 - 2.0 * body.acceleration[2], 0, 0, 0]})
        assert body.acceleration[2] == pytest.approx(1.0 / 3.0, rel=1e-12)
