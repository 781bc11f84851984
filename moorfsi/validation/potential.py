"""Potential-flow hydrodynamics (issue 17): ``potential-decay``, ``oc4-potential``,
``caisson-rao-potential``.

The coefficients come from Capytaine (the ``potential`` extra); without it these cases
are listed and stop with an error that names the extra (``moorfsi.hydro.coefficients``)."""

from __future__ import annotations

import csv
import json
import math
import time
import tomllib

import numpy as np

from moorfsi.analysis import logarithmic_decrement, mean_period
from moorfsi.bodies import MultibodySystem, RigidBody
from moorfsi.hydro import geometry
from moorfsi.hydro.coefficients import capytaine_coefficients
from moorfsi.hydro.cummins import PotentialFlowLoads
from moorfsi.hydro.frequency import complex_natural_frequency, cummins_root, natural_modes
from moorfsi.io.results import pyplot
from moorfsi.linear_hydrostatics import LinearHydrostatics
from moorfsi.validation.registry import Metric, ValidationContext, validation_case

RHO = 1000.0
G = 9.81


def cylinder_decay(radius=1.0, draft=2.0, panel_size=0.2, omegas=None, steps_per_period=200,
                   periods=12, offset=0.1, memory=30.0, cache_dir=None):
    """Heave free decay of a floating vertical cylinder (CoG at half draft) in the
    multibody system with the Cummins loads, against the linear eigen-analysis of its
    Capytaine coefficients.  Returns a dict of the numbers and the series."""
    omegas = np.linspace(0.1, 8.0, 40) if omegas is None else np.asarray(omegas, float)
    z_cog = -draft / 2
    vertices, faces = geometry.wetted_mesh([geometry.Column(((radius, 1.0, -draft),))],
                                           panel_size)
    start = time.perf_counter()
    c = capytaine_coefficients(vertices, faces, omegas, reference=(0, 0, z_cog), density=RHO,
                               gravity=G, cache_dir=cache_dir)
    bem_wall = time.perf_counter() - start
    mass = RHO * c.volume                      # floating freely: weight = buoyancy
    M = np.diag([mass] * 3 + [mass * radius ** 2] * 3)
    real_axis = [m for m in natural_modes(c, M, free_dofs=[2])][0]
    complex_fd = complex_natural_frequency(c, mass, 2)
    T = complex_fd["period"]
    dt = T / steps_per_period
    loads = PotentialFlowLoads(c, dt, memory=memory)
    root = cummins_root(mass, loads.added_mass_infinite[2, 2], c.stiffness[2, 2],
                        loads.kernel_times, loads.kernel[:, 2, 2], complex_fd["omega"].real
                        * (1j - complex_fd["zeta"]))
    hydrostatics = LinearHydrostatics(c.stiffness, (0, 0, z_cog), displaced_volume=c.volume,
                                      density=RHO, gravity=G)
    body = RigidBody("cylinder", mass, [mass * radius ** 2] * 3, position=(0, 0, z_cog + offset),
                     free_dofs=["heave"], added_mass=loads.added_mass_infinite,
                     added_mass_frame="global", forces=[hydrostatics, loads])
    system = MultibodySystem([body], gravity=(0, 0, -G))
    n = int(round(periods * T / dt))
    t, z = np.empty(n + 1), np.empty(n + 1)
    t[0], z[0] = 0.0, offset
    loads.record(body)
    start = time.perf_counter()
    for k in range(1, n + 1):
        system.step(dt)
        loads.record(body)
        t[k], z[k] = system.time, body.position[2] - z_cog
    td_wall = time.perf_counter() - start
    return {"coefficients": c, "bem_wall_s": bem_wall, "td_wall_s": td_wall, "dt": dt,
            "time": t, "heave": z, "period": mean_period(t, z, direction="both"),
            "decrement": logarithmic_decrement(z), "complex_fd": complex_fd,
            "real_axis": real_axis, "cummins_root": root, "mass": mass,
            "added_mass_infinite": loads.added_mass_infinite[2, 2], "panels": len(faces)}


@validation_case("potential-decay",
                 "Floating vertical cylinder (R 1 m, draft 2 m): heave free decay of the "
                 "Cummins time-domain model in the multibody system vs the linear "
                 "eigen-analysis of its Capytaine coefficients")
def potential_decay(ctx: ValidationContext) -> dict[str, Metric]:
    if ctx.quick:
        r = cylinder_decay(panel_size=0.4, omegas=np.linspace(0.15, 6.0, 24),
                           steps_per_period=120, periods=8, memory=20.0,
                           cache_dir=ctx.out_dir / "bem_cache")
    else:
        r = cylinder_decay(cache_dir=ctx.out_dir / "bem_cache")
    fd, axis, root = r["complex_fd"], r["real_axis"], r["cummins_root"]
    period_error = abs(r["period"] / fd["period"] - 1)
    decrement_error = abs(r["decrement"] / fd["decrement"] - 1)
    with open(ctx.out_dir / "potential_decay.csv", "w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(["quantity", "time_domain", "frequency_domain_complex_root",
                         "frequency_domain_real_axis", "cummins_characteristic_root"])
        writer.writerow(["period_s", r["period"], fd["period"], axis["damped_period"],
                         root["period"]])
        writer.writerow(["decrement", r["decrement"], fd["decrement"], axis["decrement"],
                         root["decrement"]])
    plt = pyplot()
    fig, axes = plt.subplots(2, 1, figsize=(8, 6))
    envelope = 0.1 * np.exp(-fd["decrement"] / fd["period"] * r["time"])
    axes[0].plot(r["time"], r["heave"], label="Cummins, multibody step")
    axes[0].plot(r["time"], envelope, "k--", lw=0.8, label="envelope of the FD root")
    axes[0].plot(r["time"], -envelope, "k--", lw=0.8)
    axes[0].set_xlabel("t (s)")
    axes[0].set_ylabel("heave (m)")
    axes[0].legend()
    c = r["coefficients"]
    axes[1].plot(c.omegas, c.added_mass[:, 2, 2], label="A33 (kg)")
    axes[1].plot(c.omegas, c.damping[:, 2, 2], label="B33 (N s/m)")
    axes[1].axvline(fd["omega"].real, color="k", lw=0.8)
    axes[1].set_xlabel("omega (rad/s)")
    axes[1].legend()
    fig.tight_layout()
    fig.savefig(ctx.out_dir / "potential_decay.png", dpi=110)
    plt.close(fig)
    ctx.note(
        f"Capytaine {c.source}: {r['panels']} panels, {len(c.omegas)} frequencies "
        f"{c.omegas[0]:.3g}-{c.omegas[-1]:.3g} rad/s, deep water, lid against irregular "
        f"frequencies; solve (or cache read) {r['bem_wall_s']:.1f} s.  A33(inf) = "
        f"{r['added_mass_infinite']:.1f} kg (Capytaine), mass {r['mass']:.1f} kg, C33 = "
        f"{c.stiffness[2, 2]:.1f} N/m.  Time domain: RigidBody (heave free) + "
        f"LinearHydrostatics + PotentialFlowLoads (radiation memory, mid-point "
        f"convolution) in MultibodySystem, dt = {r['dt']:.4g} s (T/{round(r['period'] / r['dt'])}), "
        f"released 0.1 m above equilibrium, {r['td_wall_s']:.1f} s.  Period from zero "
        f"crossings, decrement from the least-squares fit of the peak amplitudes "
        f"(moorfsi.analysis).  Reference (the goal): the complex root omega_r - i sigma of "
        f"C - omega^2 (M + A(omega)) - i omega B(omega) = 0 with A, B cubic splines of the "
        f"Capytaine values continued off the real axis by their Taylor series "
        f"(frequency_domain_complex_root).  Also reported: the undamped real-axis "
        f"estimate zeta = B/(2 omega (M + A)) at the fixed point omega = sqrt(C/(M + A)) "
        f"(decrement {axis['decrement']:.5f}; it ignores the frequency dependence of B "
        f"over the decay's bandwidth: {100 * (axis['decrement'] / fd['decrement'] - 1):+.2f} % "
        f"from the complex root), and the root of the Cummins characteristic equation "
        f"with the same discretised retardation function as the time stepping "
        f"(period {root['period']:.5f} s, decrement {root['decrement']:.5f}).")
    return {
        "period_rel_error": Metric(period_error, reference=fd["period"],
                                   source="linear eigen-analysis of the Capytaine "
                                          "coefficients (complex root)",
                                   goal="<= 0.01", met=bool(period_error <= 0.01)),
        "decrement_rel_error": Metric(decrement_error, reference=fd["decrement"],
                                      source="linear eigen-analysis of the Capytaine "
                                             "coefficients (complex root)",
                                      goal="<= 0.01", met=bool(decrement_error <= 0.01)),
        "period_s": Metric(r["period"], reference=fd["period"], source="time domain",
                           goal="reported", unit="s"),
        "decrement": Metric(r["decrement"], reference=fd["decrement"], source="time domain",
                            goal="reported"),
        "decrement_rel_error_real_axis": Metric(
            abs(r["decrement"] / axis["decrement"] - 1), reference=axis["decrement"],
            source="B(omega_n)/(2 omega_n (M + A)) on the real axis", goal="reported"),
        "decrement_rel_error_cummins_root": Metric(
            abs(r["decrement"] / root["decrement"] - 1), reference=root["decrement"],
            source="root of s^2 (M + A_inf) + s K^(s) + C (same kernel)", goal="reported"),
    }


# ------------------------------------------------------------------ OC4-DeepCwind 1:50
#: natural periods of the 1:50 model (s, model scale): the MARIN free-decay tests as
#: tabulated in the OC4 Phase II definition (Robertson et al. 2014, NREL/TP-5000-60601):
#: surge 107 s, heave 17.5 s, pitch 26.8 s at full scale, / sqrt(50).  Quoted from the
#: report, not from the project's reference files: check them before relying on them.
OC4_EXPERIMENT_PERIODS = {"surge": 107.0 / math.sqrt(50), "heave": 17.5 / math.sqrt(50),
                          "pitch": 26.8 / math.sqrt(50)}


def oc4_natural_periods(case, coefficients):
    """Natural periods (s) of surge, heave and pitch: linear eigen-analysis with M + A(omega),
    the case's hydrostatics and the quasi-static mooring stiffness at the equilibrium."""
    from moorfsi.build import system_from_case
    from moorfsi.build.hydro import stiffness_about_cog
    from moorfsi.hydro.frequency import natural_modes

    qs, hydrostatics = system_from_case(case)
    rest = qs.equilibrium(hydrostatics, initial_pose=np.zeros(6))
    cog = np.array(case.body.centre_of_gravity, float)
    K = stiffness_about_cog(qs.stiffness(rest), -cog) + hydrostatics.stiffness
    mass = case.body.mass
    M = np.zeros((6, 6))
    M[:3, :3] = mass * np.eye(3)
    M[3:, 3:] = np.diag(case.body.inertia)
    modes = natural_modes(coefficients, M, free_dofs=[0, 2, 4], stiffness=K)
    out = {}
    for name, dof in (("surge", 0), ("heave", 2), ("pitch", 4)):
        mode = max(modes, key=lambda m: abs(m["shape"][dof]) / np.linalg.norm(m["shape"]))
        out[name] = mode["period"]
    return out, rest, K, M


def _oc4_case_text(quick: bool, cache: str) -> str:
    text = ValidationContext.case_path("oc4_potential_1to50.toml").read_text()
    text = text.replace('\nrestoring = "case"\n', f'\nrestoring = "case"\ncache = "{cache}"\n')
    if quick:
        for old, new in (("duration = 44.5", "duration = 12.0"),
                         ("panel_size = 0.08", "panel_size = 0.16"),
                         ("omega_max = 9.0", "omega_max = 6.0"),
                         ("n_frequencies = 24", "n_frequencies = 12")):
            if old not in text:
                raise RuntimeError(f"oc4_potential_1to50.toml: {old!r} not found")
            text = text.replace(old, new)
    return text


@validation_case("oc4-potential",
                 "OC4-DeepCwind 1:50 with potential-flow body loads (Capytaine + Cummins), "
                 "three ANCF lines, 44.5 s of the thesis V.6 regular wave: wall time, mean "
                 "offset, natural periods, motions and tensions")
def oc4_potential(ctx: ValidationContext) -> dict[str, Metric]:
    from moorfsi.analysis import first_harmonic
    from moorfsi.build import build_wave
    from moorfsi.case.loader import load_case_text
    from moorfsi.hydro.frequency import response_amplitude_operators
    from moorfsi.io.series import read_series
    from moorfsi.runs import run_case

    out = ctx.out_dir
    case_path = out / "oc4_potential.toml"
    case_path.write_text(_oc4_case_text(ctx.quick, str(out / "bem_cache")))
    case = load_case_text(case_path.read_text(), source=str(case_path))
    from rich.console import Console

    start = time.perf_counter()
    with open(out / "run.log", "w") as log:
        status = run_case(case, case_path, out / "run",
                          console=Console(file=log, width=100, force_terminal=False))
    wall = time.perf_counter() - start
    if status != 0:
        raise RuntimeError(f"the OC4 potential-flow run ended with status {status}")
    from moorfsi.build.hydro import build_coefficients
    coefficients = build_coefficients(case, out)          # from the cache
    bem = coefficients.info
    data = read_series(out / "run" / "body_motion.csv")
    with open(out / "run" / "body_motion.csv") as f:
        header = f.readline().strip().split(",")
    t = data[:, 0]
    col = {name: data[:, k] for k, name in enumerate(header)}
    T_wave = case.waves.period
    n_last = 10 if not ctx.quick else 3
    window_start = t[-1] - n_last * T_wave
    harmonics = {name: first_harmonic(t, col[name], T_wave, window_start, n_last)
                 for name in ("surge", "heave", "pitch")}
    tensions = {name: first_harmonic(t, col[name], T_wave, window_start, n_last)
                for name in header if name.startswith("fairlead_tension")}
    # the offset from the still-water equilibrium the run starts from (t = 0, at rest:
    # the shorter upstream line holds it 0.017 m upstream of the pose)
    rest_surge = float(col["surge"][0])
    loads = read_series(out / "run" / "potential_loads.csv")
    with open(out / "run" / "potential_loads.csv") as f:
        load_header = f.readline().strip().split(",")
    in_window = loads[:, 0] >= window_start
    drift_force = float(np.mean(loads[in_window, load_header.index("drift_surge")]))
    drag_force = float(np.mean(loads[in_window, load_header.index("drag_surge")]))
    mean_surge = harmonics["surge"].mean - rest_surge
    # frequency-domain check of the first harmonics: RAO x wave first harmonic
    wave = build_wave(case.waves, case.environment.depth, case.environment.gravity)
    # the wave's first harmonic at the axis over the last period (after the ramp)
    phase = np.linspace(0, 1, 513)[:-1]
    eta = wave.elevation(np.zeros(512), np.zeros(512), t[-1] - T_wave + T_wave * phase)
    eta1 = abs(2 * np.mean(eta * np.exp(2j * math.pi * phase)))
    periods, rest, K, M = oc4_natural_periods(case, coefficients)
    omega = 2 * math.pi / T_wave
    _, rao = response_amplitude_operators(coefficients, M, [omega], free_dofs=[0, 2, 4],
                                          stiffness=K)
    fd_amplitudes = {name: abs(rao[0, dof]) * eta1 for name, dof in
                     (("surge", 0), ("heave", 2), ("pitch", 4))}
    pretension = {"fairlead_tension_1_N": 8.992, "fairlead_tension_2_N": 8.54,
                  "fairlead_tension_3_N": 8.52}
    with open(out / "oc4_potential.csv", "w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(["quantity", "moorfsi_potential", "reference", "reference_source"])
        writer.writerow(["mean_surge_offset_m", mean_surge, 0.062, "thesis V.6.3, experiment"])
        writer.writerow(["mean_surge_offset_m", mean_surge, 0.073, "thesis V.6.3, CFD"])
        for name in ("surge", "heave", "pitch"):
            writer.writerow([f"{name}_first_harmonic_amplitude", harmonics[name].amplitude,
                             fd_amplitudes[name], "frequency-domain RAO x wave first harmonic"])
            writer.writerow([f"{name}_period_s", periods[name], OC4_EXPERIMENT_PERIODS[name],
                             "MARIN free decay (OC4 Phase II report), / sqrt(50)"])
        for name, h in tensions.items():
            writer.writerow([f"{name}_mean", h.mean, pretension[name],
                             "measured pretension (thesis V.6, still water)"])
            writer.writerow([f"{name}_amplitude", h.amplitude, "", ""])
    plt = pyplot()
    fig, axes = plt.subplots(4, 1, figsize=(9, 10), sharex=True)
    for ax, name, unit in ((axes[0], "surge", "m"), (axes[1], "heave", "m"),
                           (axes[2], "pitch", "rad")):
        ax.plot(t, col[name], label=f"moorfsi potential flow")
        ax.set_ylabel(f"{name} ({unit})")
    axes[0].axhline(rest_surge + 0.062, color="k", ls="--", lw=0.8,
                    label="experiment mean offset 0.062 m")
    axes[0].axhline(rest_surge + 0.073, color="r", ls=":", lw=0.8,
                    label="thesis CFD mean offset 0.073 m")
    axes[0].legend(fontsize=8)
    for name in tensions:
        axes[3].plot(t, col[name], label=name.replace("fairlead_tension_", "line ")
                     .replace("_N", ""))
    axes[3].set_ylabel("fairlead tension (N)")
    axes[3].set_xlabel("t (s)")
    axes[3].legend(fontsize=8)
    fig.suptitle("OC4-DeepCwind 1:50, potential flow, H = 0.206 m, T = 1.71 s\n"
                 "(experiment series: thesis Figs. V.40-V.41, not in the text)", fontsize=10)
    fig.tight_layout()
    fig.savefig(out / "oc4_potential.png", dpi=110)
    plt.close(fig)
    ctx.note(
        f"The case file validation/cases/oc4_potential_1to50.toml (= cases/oc4_potential.toml) "
        f"run by moorfsi.runs.run_case like `moorfsi run`: statics, then {case.dynamics.duration} s "
        f"at dt {case.dynamics.time_step} s, three ANCF lines of "
        f"{math.ceil(16.674 / case.dynamics.element_length)} elements, rigid body with "
        f"A_inf, radiation memory ({case.potential.memory} s), linear excitation of the Fenton "
        f"wave's Fourier harmonics at the platform axis, Morison drag on columns and "
        f"pontoons, the case's linear hydrostatics.  Capytaine: {bem.get('panels')} panels "
        f"(braces left out), {len(coefficients.omegas)} frequencies "
        f"{coefficients.omegas[0]:.3g}-{coefficients.omegas[-1]:.3g} rad/s, "
        f"{coefficients.source}; {bem.get('cache', '')}.  Wall time (BEM + run, "
        f"this 2-core machine shared with other work): {wall:.1f} s.  "
        f"Mean surge over the last {n_last} wave periods, from the still-water equilibrium "
        f"(surge {rest_surge:.4f} m at t = 0): {mean_surge:.4f} m (experiment "
        f"0.062 m, thesis CFD 0.073 m).  The mean wave drift force (second order, far "
        f"field: Kochin functions of diffraction and of the RAO-weighted radiation, "
        f"moorfsi.hydro.drift) of the Fenton wave's harmonics is {drift_force:.4f} N, "
        f"{drift_force / K[0, 0]:.4f} m over the lines' linearised surge stiffness "
        f"{K[0, 0]:.3f} N/m; the rest of the offset is the members' quadratic drag "
        f"(mean {drag_force:.4f} N over the window).  "
        f"First-harmonic amplitudes (time domain vs frequency-domain RAO times the "
        f"wave's first harmonic {eta1:.4f} m at the axis): "
        + ", ".join(f"{n} {harmonics[n].amplitude:.4g} vs {fd_amplitudes[n]:.4g}"
                    for n in harmonics)
        + ".  The thesis gives the experimental motion and tension series only in figures "
          "(V.40, V.41), so amplitudes are compared with the frequency-domain model, and "
          "mean tensions with the measured still-water pretensions (a weak reference: "
          "the mean in waves differs).  Natural periods: linear eigen-analysis of "
          "M + A(omega) with the quasi-static mooring stiffness at the equilibrium and "
          "the case's hydrostatics, against the MARIN free-decay periods quoted from the "
          "OC4 Phase II report (full scale 107 / 17.5 / 26.8 s, / sqrt(50); from that "
          "report, not from the project's reference files).")
    metrics = {
        "wall_time_s": Metric(wall, reference=168 * 3600.0,
                              source="thesis V.6: 168 h on 4,800 cores (CFD)",
                              goal="< 300 s including the BEM solve", met=bool(wall < 300),
                              unit="s"),
        "mean_surge_offset_m": Metric(mean_surge, reference=0.062,
                                      source="thesis V.6.3, experiment (CFD 0.073 m)",
                                      goal="within 25 % of the experiment",
                                      met=bool(abs(mean_surge / 0.062 - 1) <= 0.25), unit="m"),
    }
    metrics["mean_drift_force_N"] = Metric(
        drift_force, source="far-field mean drift of the wave's harmonics (moorfsi.hydro.drift)",
        goal="reported", unit="N")
    for name in ("heave", "pitch", "surge"):
        ref = OC4_EXPERIMENT_PERIODS[name]
        metrics[f"{name}_period_s"] = Metric(
            periods[name], reference=ref,
            source="MARIN free decay, OC4 Phase II report (full scale / sqrt(50))",
            goal="within 10 %", met=bool(abs(periods[name] / ref - 1) <= 0.10), unit="s")
    for name in ("surge", "heave", "pitch"):
        # surge (16 s) and pitch (3.9 s) keep the transient of the start from rest for
        # longer than the run, so only heave has a goal against the linear RAO
        value, ref = harmonics[name].amplitude, fd_amplitudes[name]
        metrics[f"{name}_amplitude"] = Metric(
            value, reference=ref, source="frequency-domain RAO x wave first harmonic",
            goal="within 15 %" if name == "heave" else "reported (transient of the start)",
            met=bool(abs(value / ref - 1) <= 0.15) if name == "heave" else None,
            unit="m" if name != "pitch" else "rad")
    for name, h in tensions.items():
        metrics[name.replace("fairlead_tension", "mean_tension").replace("_N", "_N")] = Metric(
            h.mean, reference=pretension[name],
            source="measured pretension, thesis V.6 (still water)", goal="within 10 %",
            met=bool(abs(h.mean / pretension[name] - 1) <= 0.10), unit="N")
        metrics[name.replace("fairlead_tension", "tension_amplitude")] = Metric(
            h.amplitude, source="first harmonic, last periods", goal="reported", unit="N")
    return metrics


# ------------------------------------------------------------------ caisson V.4.3
CAISSON = dict(beam=0.3, width=0.9, height=0.1, draft=0.05, inertia=0.236, depth=0.9,
               density=998.2, omega_n_experiment=6.78)


def caisson_rao(panel_size=0.03, omegas=None, cache_dir=None):
    """Roll (our pitch: rotation about the hinge's y axis) RAO of the hinged caisson."""
    from moorfsi.hydro.frequency import response_amplitude_operators
    from moorfsi.waves.dispersion import wavenumber

    p = CAISSON
    omegas = np.linspace(2.5, 13.0, 36) if omegas is None else np.asarray(omegas, float)
    box = geometry.Box(p["beam"], p["width"], p["height"], (0.0, 0.0, p["height"] / 2 - p["draft"]))
    vertices, faces = geometry.wetted_mesh([box], panel_size)
    mass = p["density"] * p["beam"] * p["width"] * p["draft"]
    start = time.perf_counter()
    c = capytaine_coefficients(vertices, faces, omegas, reference=(0, 0, 0), mass=mass,
                               density=p["density"], gravity=G, depth=p["depth"],
                               cache_dir=cache_dir)
    wall = time.perf_counter() - start
    M = np.diag([mass] * 3 + [p["inertia"]] * 3)
    # natural frequency of the hinged roll; the hinge friction C_d as a linear damper of
    # C_d N m s/rad on the whole caisson (moorfsi.validation.roll_decay says why this reading)
    fd = complex_natural_frequency(c, p["inertia"], 4)
    omega_n = fd["omega"].real
    k = wavenumber(omegas, p["depth"], G)
    raos = {}
    for cd in (0.0, 0.275):
        B = np.zeros((6, 6))
        B[4, 4] = cd
        _, rao = response_amplitude_operators(c, M, omegas, free_dofs=[4], extra_damping=B)
        raos[cd] = np.abs(rao[:, 4]) / k          # phi / (k a)
    return {"coefficients": c, "omegas": omegas, "raos": raos, "omega_n": omega_n,
            "fd": fd, "panels": len(faces), "bem_wall_s": wall, "mass": mass}


def _moorfsi_cfd_rao(ctx: ValidationContext, name: str) -> np.ndarray:
    """A ``roll_rao_moorfsi_cfd_*.csv`` of the data folder as a structured array (columns
    row, T_s, H_m, omega_over_omega_n, cd, phi_rad, rao_phi_over_ka)."""
    lines = [line for line in ctx.reference_path(name).read_text().splitlines()
             if line and not line.startswith("#")]
    return np.atleast_1d(np.genfromtxt(lines, delimiter=",", names=True))


@validation_case("caisson-rao-potential",
                 "Hinged caisson of V.4.2/V.4.3 as a 3D body spanning the 0.9 m tank width: "
                 "linear (Capytaine) roll RAO vs the thesis's CFD (Table V.5)")
def caisson_rao_potential(ctx: ValidationContext) -> dict[str, Metric]:
    if ctx.quick:
        r = caisson_rao(panel_size=0.05, omegas=np.linspace(3.0, 12.6, 14),
                        cache_dir=ctx.out_dir / "bem_cache")
    else:
        r = caisson_rao(cache_dir=ctx.out_dir / "bem_cache")
    lines = [line for line in ctx.reference_path("roll_rao_tableV5.csv").read_text().splitlines()
             if line and not line.startswith("#")]
    rows = list(csv.DictReader(lines))
    table = {key: np.array([float(row[key]) for row in rows]) for key in rows[0]}
    omega_t = table["omega_rad_s"]
    thesis = {0.0: table["phi_Cd0_rad"] / table["ka"],
              0.275: table["phi_Cd0275_rad"] / table["ka"]}
    ours = {cd: np.interp(omega_t, r["omegas"], rao) for cd, rao in r["raos"].items()}
    omega_n = r["omega_n"]
    high = omega_t / CAISSON["omega_n_experiment"] > 1.1
    # moorfsi's own CFD points: roll-rao --quick (2 waves, coarse mesh) and the full
    # roll-rao's runs finished so far (the files say which runs)
    cfd = {version: _moorfsi_cfd_rao(ctx, f"roll_rao_moorfsi_cfd_{version}.csv") for version in ("quick", "full")}
    cfd_rao = {version: {(int(row), float(cd)): rao for row, cd, rao in
                         zip(points["row"], points["cd"], points["rao_phi_over_ka"])}
               for version, points in cfd.items()}
    with open(ctx.out_dir / "caisson_rao.csv", "w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(["case", "T_s", "omega_rad_s", "H_m", "rao_thesis_cfd_cd0",
                         "rao_potential_cd0", "rao_thesis_cfd_cd0275", "rao_potential_cd0275",
                         "rao_moorfsi_cfd_quick_cd0", "rao_moorfsi_cfd_quick_cd0275",
                         "rao_moorfsi_cfd_full_cd0", "rao_moorfsi_cfd_full_cd0275"])
        for i in range(len(omega_t)):
            row = int(table["case"][i])
            writer.writerow([row, table["T_s"][i], omega_t[i], table["H_m"][i],
                             thesis[0.0][i], ours[0.0][i], thesis[0.275][i], ours[0.275][i]]
                            + [cfd_rao[version].get((row, cd), "") for version in ("quick", "full")
                               for cd in (0.0, 0.275)])
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(8, 4.5))
    x = r["omegas"] / CAISSON["omega_n_experiment"]
    ax.plot(x, r["raos"][0.0], "b-", label="moorfsi potential flow, C_d = 0")
    ax.plot(x, r["raos"][0.275], "g-", label="moorfsi potential flow, C_d = 0.275")
    xt = omega_t / CAISSON["omega_n_experiment"]
    ax.plot(xt, thesis[0.0], "bo", mfc="none", label="thesis CFD, C_d = 0 (Table V.5)")
    ax.plot(xt, thesis[0.275], "gs", mfc="none", label="thesis CFD, C_d = 0.275 (Table V.5)")
    for version, fill, label in (("quick", "none", "roll-rao --quick, coarse mesh"),
                                 ("full", None, "roll-rao, case mesh")):
        points = cfd[version]
        for cd, style in ((0.0, "b^"), (0.275, "gv")):
            mask = points["cd"] == cd
            if mask.any():
                ax.plot(points["omega_over_omega_n"][mask], points["rao_phi_over_ka"][mask], style, ms=8,
                        mfc=fill, label=f"moorfsi CFD, C_d = {cd:g} ({label}, {int(mask.sum())} waves)")
    ax.set_xlabel("omega / omega_n (omega_n = 6.78 rad/s, experiment)")
    ax.set_ylabel("roll RAO phi / (k a)")
    ax.set_title("caisson roll RAO: linear potential flow against CFD (thesis and moorfsi)")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(ctx.out_dir / "caisson_rao.png", dpi=110)
    plt.close(fig)
    rel = {cd: np.abs(ours[cd] / thesis[cd] - 1) for cd in ours}
    high_median = {cd: float(np.median(rel[cd][high])) for cd in rel}
    peak_ours = float(np.max(r["raos"][0.275]))
    peak_thesis = float(np.max(thesis[0.275]))
    c = r["coefficients"]
    ctx.note(
        f"Box {CAISSON['beam']} m (x, the beam) x {CAISSON['width']} m (y, the tank width) x "
        f"{CAISSON['height']} m, draft {CAISSON['draft']} m (the thesis states neither the "
        f"draft nor the mass: half the height is assumed, and the resulting natural "
        f"frequency is the first metric), mass rho V = {r['mass']:.3f} kg, hinged at the "
        f"still-water line through the CoM, I = {CAISSON['inertia']} kg m^2 (experiment), "
        f"depth {CAISSON['depth']} m (finite-depth Green function).  Capytaine: "
        f"{r['panels']} panels, {len(c.omegas)} frequencies, {r['bem_wall_s']:.1f} s.  "
        f"A 3D body of the tank's width in open water: Capytaine has no side walls, so the "
        f"tank's 2D flow (walls mirroring the body) is not reproduced; the flow around the "
        f"ends lowers the added mass and the damping relative to the 2D slice.  Linear "
        f"RAO phi/(k a) with only roll free and the hinge friction C_d as a linear damper "
        f"of C_d N m s/rad on the 0.9 m caisson (as the CFD roll-decay validation reads it).  Thesis values: phi/ka of Table "
        f"V.5 (its CFD, both C_d).  This project's CFD (the FSI issue's roll-rao) is on the "
        f"plot and in caisson_rao.csv: the quick version's two waves and the full version's "
        f"{len(cfd['full'])} finished runs.  Median |ours/thesis - 1| for omega/omega_n > 1.1 "
        f"(where the thesis says linear theory and experiment agree): C_d = 0: "
        f"{high_median[0.0]:.3f}, C_d = 0.275: {high_median[0.275]:.3f}.  Peak RAO, "
        f"C_d = 0.275: ours {peak_ours:.3f} vs thesis {peak_thesis:.3f}; with C_d = 0 linear "
        f"theory has only the radiation damping and overshoots at resonance.")
    return {
        "natural_frequency_rad_s": Metric(
            omega_n, reference=CAISSON["omega_n_experiment"],
            source="Jung et al. 2006 via thesis V.4.2 (experiment)", goal="within 5 %",
            met=bool(abs(omega_n / CAISSON["omega_n_experiment"] - 1) <= 0.05), unit="rad/s"),
        "rao_rel_diff_high_frequency_cd0": Metric(
            high_median[0.0], reference=thesis[0.0][high].tolist(),
            source="thesis Table V.5 (CFD), omega/omega_n > 1.1, median", goal="<= 0.25",
            met=bool(high_median[0.0] <= 0.25)),
        "rao_rel_diff_high_frequency_cd0275": Metric(
            high_median[0.275], reference=thesis[0.275][high].tolist(),
            source="thesis Table V.5 (CFD), omega/omega_n > 1.1, median", goal="<= 0.25",
            met=bool(high_median[0.275] <= 0.25)),
        "rao_peak_cd0275": Metric(peak_ours, reference=peak_thesis,
                                  source="thesis Table V.5 (CFD), C_d = 0.275",
                                  goal="reported"),
    }
