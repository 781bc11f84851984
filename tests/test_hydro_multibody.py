"""Several bodies solved together by potential flow (issue 17): the mutual added mass in
the multibody step, the shared radiation memory and excitation, against the 12-DOF
frequency-domain response (cases/two_cylinders_potential.toml)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from moorfsi.bodies import MultibodySystem, RigidBody

ROOT = Path(__file__).resolve().parents[1]


def test_mutual_added_mass_enters_the_mass_matrix():
    """Two free bodies, no gravity, a constant force on the first: with the mutual blocks
    A_12 the accelerations are (M + A)^-1 F of the whole 12 x 12 system (both move)."""
    mass = 2.0
    A = np.zeros((12, 12))
    A[:6, :6] = A[6:, 6:] = np.diag([1.0, 1.0, 1.5, 0.2, 0.2, 0.1])
    A[0, 6] = A[6, 0] = -0.4
    A[2, 8] = A[8, 2] = 0.3
    bodies = [RigidBody(name, mass, [0.5, 0.5, 0.5], position=[x, 0, 0], added_mass=A[k * 6:k * 6 + 6, k * 6:k * 6 + 6],
                        added_mass_frame="global", forces=[(lambda body, t: np.array([3.0, 0, 1.0, 0, 0, 0]))
                                                           if k == 0 else (lambda body, t: np.zeros(6))])
              for k, (name, x) in enumerate((("a", 0.0), ("b", 2.0)))]
    system = MultibodySystem(bodies, gravity=(0, 0, 0))
    system.set_mutual_added_mass(["a", "b"], A)
    dt = 1e-3
    system.step(dt)
    M = np.diag([mass, mass, mass, 0.5, 0.5, 0.5] * 2) + A
    expected = np.linalg.solve(M, np.r_[3.0, 0, 1.0, 0, 0, 0, np.zeros(6)])
    velocity = np.r_[bodies[0].velocity, bodies[0].angular_velocity, bodies[1].velocity, bodies[1].angular_velocity]
    assert velocity / dt == pytest.approx(expected, rel=1e-9, abs=1e-12)
    assert abs(expected[6]) > 0.05            # the second body is pushed through the fluid
    with pytest.raises(ValueError, match="12x12"):
        system.set_mutual_added_mass(["a", "b"], np.zeros((6, 6)))


@pytest.fixture(scope="module")
def two_cylinders(tmp_path_factory):
    """The example case on a coarser mesh, run through `moorfsi run`'s driver."""
    pytest.importorskip("capytaine", reason="the `potential` extra")
    from moorfsi.case.loader import load_case_text
    from moorfsi.runs import run_case

    out = tmp_path_factory.mktemp("two_cylinders")
    text = (ROOT / "cases" / "two_cylinders_potential.toml").read_text()
    for old, new in (("panel_size = 0.2 ", "panel_size = 0.25 "), ("n_frequencies = 40", "n_frequencies = 25")):
        assert old in text
        text = text.replace(old, new)
    text = text.replace("lid = true ", f'cache = "{out / "bem"}"\nlid = true ')
    case_path = out / "case.toml"
    case_path.write_text(text)
    case = load_case_text(text, source=str(case_path))
    assert run_case(case, case_path, out / "run") == 0
    data = np.genfromtxt(out / "run" / "body_motion.csv", delimiter=",", names=True)
    return case, out, data


def _system_matrices(case):
    from moorfsi.build.bodies import linear_stiffness

    M, K, B = np.zeros((12, 12)), np.zeros((12, 12)), np.zeros((12, 12))
    for k, spec in enumerate(case.bodies):
        rows = slice(6 * k, 6 * k + 6)
        M[rows, rows] = np.diag([spec.mass] * 3 + list(spec.inertia))
        K[rows, rows] = linear_stiffness(spec.hydrostatics, spec.mass, case.environment)
        K[6 * k, 6 * k] += case.springs[k].stiffness          # the surge springs and dampers
        B[6 * k, 6 * k] += case.springs[k].damping
    return M, K, B


def test_two_bodies_in_waves_follow_their_coupled_frequency_response(two_cylinders):
    """First harmonics over the last 10 wave periods against the 12-DOF response
    H(omega) x = X of the same radiation kernel: A(omega) = A_inf - int K(t) sin(omega t)
    dt / omega, B(omega) = int K(t) cos(omega t) dt (the time-domain model's own
    frequency response, so the comparison tests the coupling, not the band's
    truncation).  Measured: within 0.8 % on the example mesh, 1 % here."""
    from moorfsi.analysis import first_harmonic
    from moorfsi.build.hydro import build_shared_potential_loads

    case, out, data = two_cylinders
    coefficients, loads = build_shared_potential_loads(case, out)
    assert coefficients.body_names == ["front", "back"]
    M, K, B = _system_matrices(case)
    omega, amplitude = 2 * math.pi / case.waves.period, case.waves.height / 2
    shared = loads.shared
    t, kernel = shared.kernel_times, shared.kernel
    weights = np.full(t.size, shared.dt)
    weights[[0, -1]] *= 0.5
    A = shared.added_mass_infinite - np.einsum("t,tij->ij", weights * np.sin(omega * t), kernel) / omega
    B_radiation = np.einsum("t,tij->ij", weights * np.cos(omega * t), kernel)
    free = np.array([0, 2, 4, 6, 8, 10])
    H = -omega ** 2 * (M + A) - 1j * omega * (B_radiation + B) + K
    response = np.zeros(12, complex)
    response[free] = np.linalg.solve(H[np.ix_(free, free)], coefficients.excitation_at([omega])[0][free])
    time = data["t_s"]
    period = case.waves.period
    for k, body in enumerate(("front", "back")):
        for i, dof in ((0, "surge"), (2, "heave"), (4, "pitch")):
            h = first_harmonic(time, data[f"{body}_{dof}"], period, time[-1] - 10 * period, 10)
            assert h.amplitude / (abs(response[6 * k + i]) * amplitude) == pytest.approx(1.0, abs=0.015), \
                f"{body} {dof}"


def test_the_bodies_interact(two_cylinders):
    """The back cylinder, in the front one's lee, moves 20-30 % differently from a cylinder
    alone (measured: 1.29 / 1.30 / 1.28 times in surge / heave / pitch); the coupled
    added mass is symmetric (reciprocity) to the panels' error."""
    from moorfsi.build.hydro import _global_shape, build_shared_potential_loads
    from moorfsi.hydro import geometry
    from moorfsi.hydro.coefficients import capytaine_coefficients
    from moorfsi.hydro.frequency import response_amplitude_operators

    case, out, _ = two_cylinders
    coefficients, _ = build_shared_potential_loads(case, out)
    A = coefficients.added_mass
    # to the panels' error: 0.8 % of the largest entry at worst over the band on this mesh
    assert np.abs(A - np.transpose(A, (0, 2, 1))).max() < 0.02 * np.abs(A).max()
    M, K, B = _system_matrices(case)
    omega = 2 * math.pi / case.waves.period
    _, coupled = response_amplitude_operators(coefficients, M, [omega], free_dofs=[0, 2, 4, 6, 8, 10],
                                              stiffness=K, extra_damping=B)
    spec = case.bodies[1]
    vertices, faces = geometry.wetted_mesh([_global_shape(s) for s in case.potential.shapes
                                            if s.body == spec.name], case.potential.panel_size)
    alone = capytaine_coefficients(vertices, faces, coefficients.omegas, reference=spec.cog, mass=spec.mass,
                                   density=case.environment.water_density, cache_dir=out / "bem")
    rows = slice(6, 12)
    _, single = response_amplitude_operators(alone, M[rows, rows], [omega], free_dofs=[0, 2, 4],
                                             stiffness=K[rows, rows], extra_damping=B[rows, rows])
    ratios = np.abs(single[0, [0, 2, 4]]) / np.abs(coupled[0, [6, 8, 10]])
    assert np.all(ratios > 1.15), ratios


@pytest.mark.parametrize("change, words", [
    ('body = "back"\ntype = "column"', ["potential.shapes.1.body", "'nowhere'", "front, back"]),
    ('lid = true ', ["restoring = 'mesh'", "allowed: restoring = 'case'"]),
    ('memory = 12.0 ', ["mean_drift = 'far-field'", "allowed with [[bodies]]: 'none'"]),
])
def test_multibody_potential_case_errors_name_the_key(change, words):
    from moorfsi.case.loader import CaseError, load_case_text

    text = (ROOT / "cases" / "two_cylinders_potential.toml").read_text()
    assert change in text
    replacement = {'body = "back"\ntype = "column"': 'body = "nowhere"\ntype = "column"',
                   'lid = true ': 'restoring = "mesh"\nlid = true ',
                   'memory = 12.0 ': 'mean_drift = "far-field"\nmemory = 12.0 '}[change]
    with pytest.raises(CaseError) as error:
        load_case_text(text.replace(change, replacement, 1), source="test")
    for word in words:
        assert word in str(error.value)
