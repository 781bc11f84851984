"""Mean wave drift forces (moorfsi.hydro.drift): the far-field formula on Capytaine's Kochin
functions against the exact near-field drift on a bottom-mounted cylinder (MacCamy-Fuchs),
the optical theorem, Capytaine's own implementation where it is right (deep water), and
the time-domain load."""

from __future__ import annotations

import math

import numpy as np
import pytest

capytaine = pytest.importorskip("capytaine", reason="the `potential` extra")

from moorfsi.hydro import geometry  # noqa: E402
from moorfsi.hydro.coefficients import capytaine_coefficients  # noqa: E402
from moorfsi.hydro.drift import (MeanDriftLoad, _fourier_at, bottom_mounted_cylinder_drift,  # noqa: E402
                                 drift_factors, far_field_mean_drift)
from moorfsi.hydro.frequency import response_amplitude_operators  # noqa: E402

RHO, G = 1000.0, 9.81
RADIUS, DEPTH = 1.0, 1.5


def cylinder_wall(n_around: int, n_down: int, depth: float):
    """Panels of a vertical cylinder's wall from the surface to the seabed (no bottom: it
    stands on the seabed), rows finer near the surface; normals out of the body."""
    theta = np.arange(n_around) * 2 * math.pi / n_around
    z = -depth * np.linspace(0, 1, n_down + 1) ** 1.5
    z[-1] = -0.99 * depth          # keep the last row off the seabed's image sources
    vertices = np.array([[RADIUS * math.cos(t), RADIUS * math.sin(t), zz] for zz in z for t in theta])
    faces = [[j * n_around + i, (j + 1) * n_around + i, (j + 1) * n_around + (i + 1) % n_around,
              j * n_around + (i + 1) % n_around] for j in range(n_down) for i in range(n_around)]
    return vertices, np.array(faces)


def wave_omega(ka: float, depth: float) -> float:
    k = ka / RADIUS
    return math.sqrt(G * k * (1.0 if math.isinf(depth) else math.tanh(k * depth)))


@pytest.fixture(scope="module")
def fixed_cylinder(tmp_path_factory):
    """kh = 0.75 and 1.5 (ka = 0.5 and 1), 512 panels."""
    vertices, faces = cylinder_wall(32, 16, DEPTH)
    omegas = np.array([wave_omega(0.5, DEPTH), wave_omega(1.0, DEPTH)])
    return capytaine_coefficients(vertices, faces, omegas, depth=DEPTH, density=RHO, gravity=G,
                                  mass=1.0, cache_dir=tmp_path_factory.mktemp("bem"))


def test_the_exact_cylinder_drift_tends_to_the_short_wave_limit():
    # geometric optics for a reflecting circular cylinder in deep water: (2/3) rho g a
    short = bottom_mounted_cylinder_drift(RADIUS, math.inf, wave_omega(30.0, math.inf), RHO, G)
    assert short / (2 / 3 * RHO * G * RADIUS) == pytest.approx(1.0, abs=0.01)
    # long waves: Havelock's (1940) leading term (5 pi^2 / 16) (ka)^3 rho g a
    long = bottom_mounted_cylinder_drift(RADIUS, math.inf, wave_omega(0.05, math.inf), RHO, G)
    assert long / (5 * math.pi ** 2 / 16 * 0.05 ** 3 * RHO * G * RADIUS) == pytest.approx(1.0, abs=0.02)


def test_fixed_cylinder_drift_matches_the_exact_near_field_value(fixed_cylinder):
    c = fixed_cylinder
    drift = far_field_mean_drift(c, np.zeros((c.omegas.size, 6)))
    exact = np.array([bottom_mounted_cylinder_drift(RADIUS, DEPTH, w, RHO, G) for w in c.omegas])
    # 512 panels: +4.3 % and +3.1 % (+2.6 / +2.0 % at 1,152 panels: the constant-panel
    # error, of the size it has in deep water, +3.4 / +1.6 % at ka = 0.5 / 1 on 1,152)
    assert drift[:, 0] / exact == pytest.approx([1.0, 1.0], abs=0.05)
    # the README quotes these two numbers
    assert drift[:, 0] / exact == pytest.approx([1.043, 1.031], abs=0.0015)
    # symmetric about the wave direction: no sway force, no yaw moment
    assert np.abs(drift[:, 1:]).max() < 1e-6 * np.abs(drift[:, 0]).max()


def test_fixed_body_far_field_satisfies_the_optical_theorem(fixed_cylinder):
    """Energy: on a fixed body the scattered wave's energy flux equals what it takes from
    the incident wave, c1 Im H(beta) = -c2 int |H|^2: a check of the finite-depth factors."""
    c = fixed_cylinder
    for i, omega in enumerate(c.omegas):
        H = 1j * c.kochin_diffraction[i, 0]
        H_beta, _ = _fourier_at(H, c.kochin_angles, 0.0)
        coef1, coef2 = drift_factors(omega, c.wavenumbers[i], DEPTH, RHO)
        scattered = coef2 * np.sum(np.abs(H) ** 2) * 2 * math.pi / H.size
        assert -coef1 * H_beta.imag / scattered == pytest.approx(1.0, abs=0.015)


def test_capytaine_finite_depth_drift_is_the_known_deviation(fixed_cylinder):
    """Capytaine 3.0's far_field_mean_drift_force in finite depth (what drift_factors
    corrects): 43 % low at kh = 0.75 (0.574 of the exact value here; 0.912 at kh = 1.5,
    where ours is 1.031).  If this fails, Capytaine changed: revisit
    drift_factors."""
    import xarray as xr
    from capytaine.post_pro.mean_drift_force import far_field_mean_drift_force

    c = fixed_cylinder
    theta = np.linspace(-0.3, 2 * math.pi + 0.3, 481)
    i = 0
    # the Kochin function on Capytaine's grid from our periodic samples (trigonometric interpolation)
    H = np.array([_fourier_at(c.kochin_diffraction[i, 0], c.kochin_angles, t)[0] for t in theta])
    ds = xr.Dataset(
        {"kochin_diffraction": (("omega", "wave_direction", "theta"), H[None, None]),
         "kochin_radiation": (("omega", "radiating_dof", "theta"), np.zeros((1, 1, theta.size), complex))},
        coords={"omega": [c.omegas[i]], "wave_direction": [0.0], "theta": theta,
                "radiating_dof": ["Surge"], "wavenumber": ("omega", [c.wavenumbers[i]]),
                "water_depth": DEPTH, "rho": RHO, "g": G})
    X = xr.DataArray(np.zeros((1, 1, 1), complex), dims=("omega", "wave_direction", "radiating_dof"),
                     coords={"omega": [c.omegas[i]], "wave_direction": [0.0], "radiating_dof": ["Surge"]})
    theirs = float(np.real(far_field_mean_drift_force(X, ds)["drift_force_surge"].values.ravel()[0]))
    exact = bottom_mounted_cylinder_drift(RADIUS, DEPTH, c.omegas[i], RHO, G)
    assert theirs / exact == pytest.approx(0.574, abs=0.005)    # the README quotes 0.57


def test_floating_body_drift_agrees_with_capytaine_in_deep_water(tmp_path):
    """Deep water, where the two formulas coincide: a floating cylinder free in surge,
    heave and pitch, our RAOs and our numpy formula against Capytaine's RAOs and its
    xarray implementation."""
    import capytaine as cpt
    import xarray as xr
    from capytaine.post_pro.mean_drift_force import far_field_mean_drift_force

    vertices, faces = geometry.wetted_mesh([geometry.Column(((1.0, 1.0, -1.5),))], 0.3)
    cog = (0.0, 0.0, -0.5)
    omegas = np.array([1.5, 2.5, 3.5])
    mass = RHO * geometry.mesh_volume(vertices, faces)
    c = capytaine_coefficients(vertices, faces, omegas, reference=cog, mass=mass, density=RHO,
                               gravity=G, cache_dir=tmp_path, lid=False)
    M = np.diag([mass, mass, mass, 0.4 * mass, 0.4 * mass, 0.4 * mass])
    _, rao = response_amplitude_operators(c, M, free_dofs=[0, 2, 4])
    ours = far_field_mean_drift(c, rao)[:, 0]

    mesh = cpt.Mesh(vertices=vertices, faces=faces)
    body = cpt.FloatingBody(mesh, dofs=cpt.rigid_body_dofs(rotation_center=cog), center_of_mass=cog,
                            mass=mass)
    body.inertia_matrix = body.add_dofs_labels_to_matrix(M)
    body.hydrostatic_stiffness = body.add_dofs_labels_to_matrix(c.stiffness)
    theta = np.linspace(-0.3, 2 * math.pi + 0.3, 481)
    problems = xr.Dataset(coords={"omega": omegas, "wave_direction": [0.0], "theta": theta,
                                  "radiating_dof": list(body.dofs), "water_depth": [math.inf],
                                  "rho": [RHO], "g": [G]})
    ds = cpt.BEMSolver().fill_dataset(problems, body, progress_bar=False)
    locked = [d for d in body.dofs if d not in ("Surge", "Heave", "Pitch")]
    from capytaine.post_pro.rao import rao as capytaine_rao
    X = capytaine_rao(ds)
    X = X.where(~X.radiating_dof.isin(locked), 0.0)
    # (Capytaine's rao solves all six DOFs; surge, heave, pitch decouple from the rest here)
    theirs = np.real(far_field_mean_drift_force(X, ds)["drift_force_surge"].values.reshape(len(omegas), -1)[:, 0])
    assert ours == pytest.approx(theirs, rel=0.01)
    assert np.all(ours > 0)          # along the waves


def test_mean_drift_load_sums_components_and_ramps_with_the_square():
    omegas = np.array([1.0, 2.0, 3.0])
    drift = np.array([[10.0, 1.0, 0.5], [20.0, 2.0, 1.0], [40.0, 0.0, 0.0]])
    load = MeanDriftLoad(omegas, drift, omegas=[2.0, 2.5], amplitudes=[0.1, 0.2j], ramp=(4.0, 0.0))
    expected = 0.1 ** 2 * drift[1] + 0.2 ** 2 * 0.5 * (drift[1] + drift[2])
    assert load(None, 10.0)[[0, 1, 5]] == pytest.approx(expected)
    assert load(None, 10.0)[2:5] == pytest.approx([0, 0, 0])
    assert load(None, 2.0)[0] == pytest.approx(expected[0] * 0.25)     # ramp 1/2, squared
    assert load(None, 0.0)[0] == 0.0
    outside = MeanDriftLoad(omegas, drift, omegas=[5.0], amplitudes=[1.0])
    assert outside(None, 0.0)[0] == 0.0


# ------------------------------------------------------------------ slow drift (Newman)
def test_newman_slow_drift_of_two_components_is_the_textbook_bichromatic_force():
    """Two components c_j = a_j e^{i phi_j}: Newman's approximation with the arithmetic-mean
    QTF gives a1^2 D1 + a2^2 D2 + a1 a2 (D1 + D2) cos((w1 - w2) t - (phi1 - phi2)), the
    mean plus a beat at the difference frequency (the formula written out by hand: a check
    of the implementation's O(n) product form against the double sum)."""
    omegas = np.array([0.5, 1.0, 1.5])
    drift = np.array([[3.0, 0.3, 0.1], [5.0, -0.2, 0.2], [9.0, 0.1, -0.1]])
    a, phi, w = np.array([0.3, 0.2]), np.array([0.4, -1.1]), np.array([0.9, 1.1])
    load = MeanDriftLoad(omegas, drift, omegas=w, amplitudes=a * np.exp(1j * phi), slow_drift=True)
    coefficients = np.stack([np.interp(w, omegas, drift[:, c]) for c in range(3)], axis=1)
    for t in (0.0, 3.7, 12.5, 31.4):
        beat = math.cos((w[0] - w[1]) * t - (phi[0] - phi[1]))
        expected = (a[0] ** 2 * coefficients[0] + a[1] ** 2 * coefficients[1]
                    + a[0] * a[1] * (coefficients[0] + coefficients[1]) * beat)
        assert load(None, t)[[0, 1, 5]] == pytest.approx(expected, rel=1e-12)
        assert load(None, t)[2:5] == pytest.approx([0, 0, 0])


def test_newman_slow_drift_averages_to_the_mean_drift_and_is_it_for_one_component():
    """An irregular sea of 50 components at a common spacing dw: over the record's repeat
    period 2 pi / dw every difference frequency averages out, so the time average is the
    mean drift (to the quadrature's round-off); one component alone is its mean drift at
    every instant (identity checks of the construction)."""
    rng = np.random.default_rng(7)
    omegas = np.linspace(0.2, 3.0, 30)
    drift = np.stack([5 * omegas ** 2, 0.2 * omegas, 0.05 * omegas], axis=1)
    w = 0.5 + 0.02 * np.arange(50)
    c = 0.05 * rng.random(50) * np.exp(2j * math.pi * rng.random(50))
    slow = MeanDriftLoad(omegas, drift, omegas=w, amplitudes=c, slow_drift=True)
    mean = MeanDriftLoad(omegas, drift, omegas=w, amplitudes=c)
    times = np.arange(4000) * (2 * math.pi / 0.02) / 4000
    series = np.array([slow(None, t) for t in times])
    np.testing.assert_allclose(series.mean(axis=0), mean(None, 0.0), rtol=1e-9, atol=1e-15)
    assert series[:, 0].std() > 0.3 * mean(None, 0.0)[0]          # it does vary, slowly
    single = MeanDriftLoad(omegas, drift, omegas=[1.2], amplitudes=[0.1 * np.exp(0.7j)], slow_drift=True)
    for t in (0.0, 1.0, 17.0):
        assert single(None, t) == pytest.approx(MeanDriftLoad(omegas, drift, omegas=[1.2], amplitudes=[0.1])(None, 0.0))
