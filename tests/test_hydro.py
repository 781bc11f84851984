"""Potential-flow hydrodynamics (issue 17): meshes, Capytaine coefficients and their
conventions, WAMIT files, the Cummins time-domain model, the case key and its runs."""

from __future__ import annotations

import math
import re
import sys
from pathlib import Path

import numpy as np
import pytest

capytaine = pytest.importorskip("capytaine", reason="the `potential` extra")

from moorfsi.hydro import geometry  # noqa: E402
from moorfsi.hydro.coefficients import HydroCoefficients, capytaine_coefficients  # noqa: E402
from moorfsi.hydro.cummins import (LinearExcitation, PotentialFlowLoads,  # noqa: E402
                                   RadiationMemory, retardation_function)
from moorfsi.hydro.frequency import response_amplitude_operators  # noqa: E402
from moorfsi.hydro.wamit import read_wamit, write_wamit  # noqa: E402
from moorfsi.waves.linear import Airy  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
RHO, G = 1000.0, 9.81


@pytest.fixture(scope="module")
def cylinder(tmp_path_factory):
    """A floating cylinder R = 1 m, draft 2 m, coarse (96 panels), about its CoG."""
    vertices, faces = geometry.wetted_mesh([geometry.Column(((1.0, 1.0, -2.0),))], 0.5)
    omegas = np.linspace(0.2, 5.0, 17)
    c = capytaine_coefficients(vertices, faces, omegas, reference=(0, 0, -1.0), density=RHO,
                               gravity=G, cache_dir=tmp_path_factory.mktemp("bem"))
    return vertices, faces, c


def test_column_and_box_meshes_enclose_their_volume():
    # the mesh of a column is a prism on a regular n-gon: its volume is exact
    column = geometry.Column(((0.5, 0.3, -0.7), (0.9, -0.7, -1.2)))
    v, f = geometry.wetted_mesh([column], 0.1)
    n = 4 * math.ceil(2 * math.pi * 0.9 / 0.1 / 4)
    polygon = n / 2 * math.sin(2 * math.pi / n)       # area of the unit-circumradius n-gon
    expected = polygon * (0.5 ** 2 * 0.7 + 0.9 ** 2 * 0.5)
    assert geometry.mesh_volume(v, f) == pytest.approx(expected, rel=1e-12)
    box = geometry.Box(2.0, 1.0, 1.0, (0.3, -0.2, -0.1))
    v, f = geometry.wetted_mesh([box], 0.15)
    assert geometry.mesh_volume(v, f) == pytest.approx(2.0 * 0.6, rel=1e-12)
    centre, normal, area = geometry.panel_geometry(v, f)
    assert area.sum() == pytest.approx(2 * 1.0 + 2 * (2 + 1) * 0.6, rel=1e-12)
    bottom = centre[:, 2] < -0.6 + 1e-9
    assert np.allclose(normal[bottom], [0, 0, -1])      # out of the body, into the water


def test_capytaine_hydrostatics_and_long_wave_limit(cylinder):
    vertices, faces, c = cylinder
    area = geometry.panel_geometry(vertices, faces)[2]
    # heave stiffness rho g A_wp of the 16-gon waterplane; excitation -> rho g A_wp as k -> 0
    n = 16
    waterplane = n / 2 * math.sin(2 * math.pi / n)
    assert c.stiffness[2, 2] == pytest.approx(RHO * G * waterplane, rel=1e-6)
    assert c.volume == pytest.approx(2 * waterplane, rel=1e-6)
    assert abs(c.excitation[0, 0, 2]) == pytest.approx(RHO * G * waterplane, rel=0.02)
    assert area.size == len(faces)
    # symmetric A and B; the translations' damping vanishes towards zero frequency
    assert np.allclose(c.added_mass[5], c.added_mass[5].T, atol=1e-3 * np.abs(c.added_mass[5]).max())
    assert c.damping[0, 2, 2] < 0.05 * c.damping[:, 2, 2].max()


def test_excitation_convention_against_pressure_integration(cylinder):
    """Froude-Krylov of Capytaine, through LinearExcitation with a moorfsi.waves Airy wave
    (phase and heading conventions), equals -int p n dS of that wave's dynamic pressure."""
    vertices, faces, c = cylinder
    fk = HydroCoefficients(omegas=c.omegas, added_mass=c.added_mass, damping=c.damping,
                           excitation=c.froude_krylov, headings=c.headings,
                           stiffness=c.stiffness, reference=c.reference, volume=c.volume,
                           density=RHO, gravity=G, depth=math.inf)
    omega = c.omegas[6]
    wave = Airy(0.3, 2 * math.pi / omega, math.inf, phase=0.7)
    excitation = LinearExcitation(fk, wave)
    centre, normal, area = geometry.panel_geometry(vertices, faces)
    arm = centre - c.reference
    for t in (0.0, 0.37, 1.1):
        p = wave.dynamic_pressure(centre[:, 0], centre[:, 1], centre[:, 2],
                                  np.full(len(area), t), water_density=RHO)
        force = -(p * area)[:, None] * normal
        direct = np.concatenate([force.sum(0), np.cross(arm, force).sum(0)])
        scale = np.abs(direct[:3]).max()
        assert np.allclose(excitation(t)[[0, 2]], direct[[0, 2]], atol=2e-3 * scale)
        assert excitation(t)[4] == pytest.approx(direct[4], abs=2e-3 * scale)


def test_retardation_function_is_exact_for_piecewise_linear_damping():
    omegas = np.linspace(0.5, 4.0, 8)
    B = np.zeros((8, 6, 6))
    B[:, 2, 2] = 100 * np.sin(omegas) ** 2
    t = np.array([0.0, 0.3, 1.7, 6.0])
    K = retardation_function(omegas, B, t, tail=1.0)[:, 2, 2]
    # brute force: the same piecewise-linear B on a fine grid, trapezoidal rule
    w = np.linspace(0, omegas[-1] + 1.0, 400001)
    b = np.interp(w, np.concatenate([[0], omegas, [omegas[-1] + 1.0]]),
                  np.concatenate([[0], B[:, 2, 2], [0]]))
    brute = [2 / math.pi * np.trapezoid(b * np.cos(w * s), w) for s in t]
    assert np.allclose(K, brute, rtol=1e-6, atol=1e-6 * abs(brute[0]))


def test_radiation_memory_reproduces_the_frequency_domain_coefficients(cylinder):
    """Harmonic heave through the convolution: the in-phase force is B(omega) u and the
    quadrature one (A(omega) - A_inf) du/dt, A_inf from Capytaine's infinite frequency
    and K from B alone (Kramers-Kronig: the two sources can disagree)."""
    _, _, c = cylinder
    k = 8
    omega = c.omegas[k]
    dt = 2 * math.pi / omega / 200
    loads = PotentialFlowLoads(c, dt, memory=25.0)
    memory = loads.memory
    n = int(40 * 2 * math.pi / omega / dt)
    force = np.empty(n)
    times = np.empty(n)
    for i in range(n):
        t = i * dt
        memory.record([0, 0, math.cos(omega * t), 0, 0, 0])
        force[i] = memory.force()[2]
        times[i] = t + dt / 2               # the force is at the middle of the next step
    last = times > times[-1] - 10 * 2 * math.pi / omega
    cos, sin = np.cos(omega * times[last]), np.sin(omega * times[last])
    a, b = np.linalg.lstsq(np.column_stack([cos, sin]), force[last], rcond=None)[0]
    # F = -B u - (A - A_inf) du/dt with u = cos, du/dt = -omega sin
    assert -a == pytest.approx(c.damping[k, 2, 2], rel=0.02)
    assert b / omega == pytest.approx(c.added_mass[k, 2, 2] - c.added_mass_infinite[2, 2],
                                      rel=0.05, abs=0.01 * c.added_mass_infinite[2, 2])


def test_radiation_memory_snapshot_restore_continues_exactly():
    kernel = np.random.default_rng(1).normal(size=(7, 6, 6))
    a, b = RadiationMemory(kernel, 0.1), RadiationMemory(kernel, 0.1)
    for i in range(4):
        a.record(np.full(6, i))
    b.restore(a.snapshot())
    for i in range(10):
        a.record(np.arange(6) * i)
        b.record(np.arange(6) * i)
        assert np.array_equal(a.force(), b.force())


def test_heave_rao_matches_the_time_domain_steady_state(cylinder):
    """An Airy wave on the freely floating cylinder (heave only) in the multibody system:
    the steady first harmonic equals the frequency-domain RAO."""
    from moorfsi.analysis import first_harmonic
    from moorfsi.bodies import MultibodySystem, RigidBody
    from moorfsi.linear_hydrostatics import LinearHydrostatics
    from moorfsi.waves.ramp import Ramp

    _, _, c = cylinder
    mass = RHO * c.volume
    T = 2.5
    wave = Ramp(Airy(0.2, T, math.inf), ramp_time=2 * T)
    dt = T / 100
    loads = PotentialFlowLoads(c, dt, memory=20.0, excitation=LinearExcitation(c, wave))
    body = RigidBody("b", mass, [mass] * 3, position=(0, 0, -1.0), free_dofs=["heave"],
                     added_mass=loads.added_mass_infinite, added_mass_frame="global",
                     forces=[LinearHydrostatics(c.stiffness, (0, 0, -1.0), displaced_volume=c.volume,
                                                density=RHO, gravity=G), loads])
    system = MultibodySystem([body], gravity=(0, 0, -G))
    loads.record(body)
    n = int(40 * T / dt)
    t, z = np.empty(n), np.empty(n)
    for i in range(n):
        system.step(dt)
        loads.record(body)
        t[i], z[i] = system.time, body.position[2] + 1.0
    harmonic = first_harmonic(t, z, T, t[-1] - 10 * T, 10)
    _, rao = response_amplitude_operators(c, np.diag([mass] * 6), [2 * math.pi / T],
                                          free_dofs=[2])
    assert harmonic.amplitude == pytest.approx(abs(rao[0, 2]) * 0.1, rel=0.03)


def test_wamit_files_scale_and_round_trip(tmp_path, cylinder):
    _, _, c = cylinder
    write_wamit(c, tmp_path / "cyl", ulen=2.0)
    back = read_wamit(tmp_path / "cyl", density=RHO, gravity=G, ulen=2.0, reference=c.reference)
    assert np.allclose(back.omegas, c.omegas, rtol=1e-7)
    for name in ("added_mass", "damping", "excitation"):
        ref = getattr(c, name)
        assert np.allclose(getattr(back, name), ref, rtol=1e-6, atol=1e-6 * np.abs(ref).max())
    assert np.allclose(back.stiffness, c.stiffness, rtol=1e-6, atol=1e-6)
    assert np.allclose(back.added_mass_infinite, c.added_mass_infinite, rtol=1e-5)
    # one hand-written line of each file, against WAMIT's non-dimensional forms
    (tmp_path / "one.1").write_text("  6.283185307E+00   3   3  5.0E-01  2.5E-01\n"
                                    "  0.0   3   3  4.0E-01\n")
    (tmp_path / "one.3").write_text("  6.283185307E+00  0.0  3  1.0  0.0  0.6  0.8\n")
    (tmp_path / "one.hst").write_text("  3  3  1.5\n  5  5  0.25\n")
    one = read_wamit(tmp_path / "one", density=RHO, gravity=G, ulen=2.0)
    assert one.omegas[0] == pytest.approx(1.0)
    assert one.added_mass[0, 2, 2] == pytest.approx(0.5 * RHO * 2.0 ** 3)
    assert one.damping[0, 2, 2] == pytest.approx(0.25 * RHO * 1.0 * 2.0 ** 3)
    assert one.added_mass_infinite[2, 2] == pytest.approx(0.4 * RHO * 8)
    assert one.excitation[0, 0, 2] == pytest.approx((0.6 - 0.8j) * RHO * G * 4)   # e^{+iwt} -> e^{-iwt}
    assert one.stiffness[2, 2] == pytest.approx(1.5 * RHO * G * 4)
    assert one.stiffness[4, 4] == pytest.approx(0.25 * RHO * G * 16)


def test_the_bem_cache_is_keyed_by_mesh_and_frequencies(tmp_path):
    vertices, faces = geometry.wetted_mesh([geometry.Column(((0.5, 0.5, -0.5),))], 0.4)
    omegas = np.linspace(1.0, 4.0, 4)
    first = capytaine_coefficients(vertices, faces, omegas, cache_dir=tmp_path, density=RHO)
    assert first.info["cache"].startswith("wrote")
    again = capytaine_coefficients(vertices, faces, omegas, cache_dir=tmp_path, density=RHO)
    assert again.info["cache"].startswith("read")
    assert np.array_equal(again.added_mass, first.added_mass)
    other = capytaine_coefficients(vertices, faces, omegas * 1.01, cache_dir=tmp_path, density=RHO)
    assert other.info["cache"].startswith("wrote")
    assert len(list(tmp_path.glob("*.npz"))) == 2


def test_missing_capytaine_names_the_extra(monkeypatch):
    monkeypatch.setitem(sys.modules, "capytaine", None)
    vertices, faces = geometry.wetted_mesh([geometry.Box(1, 1, 1, (0, 0, -0.2))], 0.5)
    with pytest.raises(ImportError, match=r"moorfsi\[potential\]"):
        capytaine_coefficients(vertices, faces, [1.0, 2.0], use_cache=False)


def test_potential_decay_validation_meets_its_goal(tmp_path):
    from moorfsi.validation.registry import run_validation

    result = run_validation("potential-decay", tmp_path, quick=True)
    metrics = result["metrics"]
    assert metrics["period_rel_error"]["met"] and metrics["decrement_rel_error"]["met"], metrics
    # the README's CI numbers (quick version; recorded 2026-12-17): 0.042 % and 0.64 %
    assert metrics["period_rel_error"]["value"] == pytest.approx(4.2e-4, abs=0.5e-4)
    assert metrics["decrement_rel_error"]["value"] == pytest.approx(6.4e-3, abs=0.5e-3)
    # the real-axis estimate ignores the frequency dependence of B: it is measurably off
    assert metrics["decrement_rel_error_real_axis"]["value"] > metrics["decrement_rel_error"]["value"]


# ------------------------------------------------------------------ the case key and runs
def _case_text(**replacements) -> str:
    text = (ROOT / "cases" / "oc4_potential.toml").read_text()
    for key, value in replacements.items():
        text, count = re.subn(rf"(?m)^{re.escape(key)}\s*=.*$", f"{key} = {value}", text)
        assert count == 1, key
    return text


def test_example_case_is_the_validation_case():
    assert ((ROOT / "cases" / "oc4_potential.toml").read_text()
            == (ROOT / "moorfsi" / "validation" / "cases" / "oc4_potential_1to50.toml").read_text())


def test_potential_case_errors_name_the_key():
    from moorfsi.case.loader import CaseError, load_case_text

    case = load_case_text(_case_text())
    assert case.hydrodynamics == "potential" and len(case.potential.shapes) == 4
    with pytest.raises(CaseError, match="panel_size = 0.5 m: too coarse"):
        load_case_text(_case_text(panel_size="0.5"))
    with pytest.raises(CaseError, match="needs a \\[potential\\] table"):
        text = _case_text()
        load_case_text(text[:text.index("[potential]")])
    with pytest.raises(CaseError, match="hydrodynamics"):
        load_case_text(_case_text(hydrodynamics='"bem"'))
    default = (ROOT / "cases" / "moored_decay_oc4.toml").read_text()
    assert load_case_text(default).hydrodynamics == "cfd"


def test_potential_run_snapshot_restore_continues_bit_for_bit(tmp_path):
    """The moored OC4 with potential flow (coarse BEM), 12 steps straight vs 6 steps,
    a checkpoint written and read back, and 6 more in a freshly built run."""
    from moorfsi.case.loader import load_case_text
    from moorfsi.io.checkpoint import read_checkpoint, write_checkpoint
    from moorfsi.runs.moored_body import MooredBodyRun

    text = _case_text(panel_size="0.2", omega_max="5.0", n_frequencies="8", duration="0.24",
                      memory="0.5", element_length="3.4")
    text = text.replace('\nrestoring = "case"\n', f'\nrestoring = "case"\ncache = "{tmp_path}"\n')
    case = load_case_text(text)

    def rows(run, n):
        steps = run.steps()
        return [next(steps) for _ in range(n)]

    straight = rows(MooredBodyRun(case), 13)
    first = MooredBodyRun(case)
    rows(first, 7)
    write_checkpoint(tmp_path / "c.npz", first.snapshot())
    second = MooredBodyRun(case)
    second.restore(read_checkpoint(tmp_path / "c.npz"))
    resumed = rows(second, 6)
    for a, b in zip(straight[7:], resumed):
        assert a["body_motion.csv"] == b["body_motion.csv"]
        assert a["potential_loads.csv"] == b["potential_loads.csv"]
    # the wave moves the body: a run that ignored the potential loads would not
    assert abs(straight[-1]["potential_loads.csv"][0][1]) > 0


def test_ogilvie_infinite_frequency_added_mass_matches_capytaine(cylinder):
    """Without the solver's A(inf) (WAMIT files without PER = 0, finite depth) it comes
    from A(omega) and the retardation function: against Capytaine's own value."""
    import dataclasses

    from moorfsi.hydro.cummins import infinite_frequency_added_mass

    _, _, c = cylinder
    without = dataclasses.replace(c, added_mass_infinite=None)
    estimate = infinite_frequency_added_mass(without, memory=30.0, dt=0.01)
    # heave: B has vanished by the band's end (5 rad/s), the relation holds to 0.1 %
    assert estimate[2, 2] == pytest.approx(c.added_mass_infinite[2, 2], rel=0.001)
    # surge and pitch still radiate there: the truncated B leaves 4 % and 9 % (measured);
    # the band must reach where B vanishes for this estimate
    assert estimate[0, 0] == pytest.approx(c.added_mass_infinite[0, 0], rel=0.06)
    assert estimate[4, 4] == pytest.approx(c.added_mass_infinite[4, 4], rel=0.12)


# ------------------------------------------------------------------ moorfsi rao
def test_the_rao_command_gives_the_hydrostatic_limit_and_the_measured_natural_periods(tmp_path, capsys):
    """``moorfsi rao`` on the OC4 case (coarse BEM: 0.2 m panels, 8 frequencies; the
    restoring of the same mesh).  References that could disagree: in waves much longer than
    the platform the body follows the surface, heave RAO 1 in phase with the wave, less the
    lines' share of the vertical stiffness (K_lines / C_h = 0.6 %, from the quasi-static
    mooring) and the wave's decay down to the heave plates (about 1 % at 20 s in 4 m of
    water); measured 0.995 and -0.0 deg at 20 s, tolerance 2 % and 1 deg.  (With the case's
    own restoring table on this coarse mesh it is 0.895: the mesh's waterplane is smaller
    than the table's, which this check would catch.)  The natural periods against the MARIN
    free decays of the 1:50 model (heave 2.47, pitch 3.79, surge 15.13 s; measured 2.54 /
    4.05 / 16.04 s on this mesh, tolerance 10 %, the oc4-potential goal)."""
    import csv
    import json

    from moorfsi.build import system_from_case
    from moorfsi.build.hydro import build_coefficients
    from moorfsi.case.loader import load_case_text
    from moorfsi.cli import main
    from moorfsi.validation.potential import OC4_EXPERIMENT_PERIODS

    text = _case_text(panel_size="0.2", omega_max="5.0", n_frequencies="8", restoring='"mesh"')
    text = text.replace('\nrestoring = "mesh"\n', f'\nrestoring = "mesh"\ncache = "{tmp_path / "bem"}"\n')
    case = tmp_path / "oc4.toml"
    case.write_text(text)
    out = tmp_path / "rao"
    assert main(["rao", str(case), "--out", str(out), "--periods", "1.5:20:12"]) == 0
    rows = list(csv.DictReader(open(out / "rao.csv")))
    assert len(rows) == 12
    longest = max(rows, key=lambda row: float(row["period_s"]))
    assert float(longest["period_s"]) == pytest.approx(20.0)
    loaded = load_case_text(text)
    hydrostatic = build_coefficients(loaded, tmp_path).stiffness[2, 2]          # from the cache
    quasi_static, hydrostatics = system_from_case(loaded)
    lines = quasi_static.stiffness(quasi_static.equilibrium(hydrostatics, initial_pose=np.zeros(6)))[2, 2]
    assert 0.0 < lines / hydrostatic < 0.01
    assert float(longest["heave_amplitude_m_per_m"]) == pytest.approx(1.0, rel=0.02)
    assert abs(float(longest["heave_phase_deg"])) < 1.0
    assert set(json.loads((out / "rao.json").read_text())["free_dofs"]) == {"surge", "sway", "heave", "roll", "pitch", "yaw"}
    periods = {mode["dof"]: mode["period_s"] for mode in json.loads((out / "rao.json").read_text())["natural_modes"]}
    for dof in ("heave", "pitch", "surge"):
        assert periods[dof] == pytest.approx(OC4_EXPERIMENT_PERIODS[dof], rel=0.10), dof
    assert (out / "rao.png").stat().st_size > 0
    assert "natural period (heave)" in capsys.readouterr().out


@pytest.mark.parametrize("args, message", [
    (["cases/moored_decay_oc4.toml"], 'rao needs hydrodynamics = "potential"'),
    (["cases/oc4_potential.toml", "--periods", "2:1"], "--periods '2:1': expected START:STOP:N"),
    (["cases/oc4_potential.toml", "--periods", "2:2:10"], "START and STOP must be positive and different"),
    (["cases/oc4_potential.toml", "--periods", "1.5:40:12"], "outside the periods the BEM solved, 0.6981 to 20.94 s"),
])
def test_the_rao_command_refuses_what_it_cannot_do(tmp_path, capsys, args, message):
    from moorfsi.cli import main

    assert main(["rao", str(ROOT / args[0]), "--out", str(tmp_path / "out"), *args[1:]]) == 2
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err
    assert not (tmp_path / "out").exists()


# ------------------------------------------------------------------ slow drift in a run
_JONSWAP = """[waves]
type = "jonswap"
hs = 0.08
tp = 1.7
gamma = 3.3
n_components = 60
f_min = 0.3
f_max = 0.9
seed = 11
ramp_time = 3.4
"""


def _irregular_case(tmp_path, slow_drift: str) -> str:
    text = _case_text(panel_size="0.2", omega_max="6.0", n_frequencies="10", duration="12.0",
                      element_length="3.4")
    start = text.index("[waves]")
    end = text.index("\n[", start + 1) + 1
    text = text[:start] + _JONSWAP + "\n" + text[end:]
    return text.replace('\nrestoring = "case"\n',
                        f'\nrestoring = "case"\ncache = "{tmp_path / "bem"}"\nslow_drift = "{slow_drift}"\n')


@pytest.mark.parametrize("slow_drift", ["newman", pytest.param("none", marks=pytest.mark.slow)])
def test_slow_drift_varies_in_an_irregular_sea_and_keeps_the_mean(tmp_path, slow_drift):
    """OC4 1:50 (coarse BEM) in a JONSWAP sea, 12 s: with slow_drift = "newman" the drift
    force of potential_loads.csv varies with the wave groups (over the last 6 s; over the
    last 10 s of a 20 s run, measured 2026-12-25: mean 0.054 N, standard deviation 0.065 N;
    tolerance: a deviation of at least 0.2 of the mean), with "none" it is the constant mean
    drift (0.044 N there: the two means differ by the groups of one window, which average
    out only over many)."""
    import io

    from rich.console import Console

    from moorfsi.case.loader import load_case_text
    from moorfsi.io.series import read_series
    from moorfsi.runs import run_case

    case_path = tmp_path / "oc4.toml"
    case_path.write_text(_irregular_case(tmp_path, slow_drift))
    case = load_case_text(case_path.read_text())
    assert case.potential.slow_drift == slow_drift
    assert run_case(case, case_path, tmp_path / "out", console=Console(file=io.StringIO())) == 0
    header = (tmp_path / "out" / "potential_loads.csv").read_text().splitlines()[0].split(",")
    loads = read_series(tmp_path / "out" / "potential_loads.csv")
    late = loads[:, 0] >= 6.0
    drift = loads[late, header.index("drift_surge")]
    if slow_drift == "newman":
        assert drift.std() > 0.2 * abs(drift.mean())
    else:
        assert drift.std() < 1e-12 * abs(drift.mean())
    assert drift.mean() > 0       # along the waves


def test_slow_drift_needs_the_mean_drift_and_free_components(tmp_path):
    import io

    from rich.console import Console

    from moorfsi.case.loader import CaseError, load_case_text
    from moorfsi.runs import run_case

    with pytest.raises(CaseError, match="slow_drift = 'newman' is built on the mean drift"):
        load_case_text(_irregular_case(tmp_path, "newman").replace('\nslow_drift = "newman"', '\nmean_drift = "none"\nslow_drift = "newman"'))
    text = _case_text(panel_size="0.2", omega_max="6.0", n_frequencies="10", duration="0.1")
    text = text.replace('\nrestoring = "case"\n', f'\nrestoring = "case"\ncache = "{tmp_path / "bem"}"\nslow_drift = "newman"\n')
    case_path = tmp_path / "fenton.toml"
    case_path.write_text(text)
    with pytest.raises(ValueError, match="slow_drift = 'newman' needs a wave of free linear components"):
        run_case(load_case_text(text), case_path, tmp_path / "out", console=Console(file=io.StringIO()))
