"""Potential-flow hydrodynamics (issue 17): ``potential-decay``, ``oc4-potential``,
``caisson-rao-potential``.

The coefficients come from Capytaine (the ``potential`` extra); without it these cases
are not registered (``AVAILABLE``)."""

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

try:
    import capytaine  # noqa: F401
    AVAILABLE = True
except ImportError:         # the `potential` extra is not installed
    AVAILABLE = False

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


if AVAILABLE:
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
