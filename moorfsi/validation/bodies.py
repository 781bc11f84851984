"""Validation cases for moorfsi.bodies (issue 5): added-mass stabilisation and floating box.

* ``lagged-added-mass``: thesis IV.14 / Fig. IV.4 (CASES.md A2).
* ``stabilisation-1dof``: thesis V.3.3 / Fig. V.11 (CASES.md V.3.3).
* ``floating-box``: free-floating box with exact hydrostatics (issue 5, item 3).
"""

from __future__ import annotations

import csv
import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from moorfsi.analysis import log_increment_per_swing, mean_period  # noqa: E402
from moorfsi import rotations  # noqa: E402
from moorfsi.bodies import MultibodySystem, RigidBody  # noqa: E402
from moorfsi.bodies._kernels import one_dof_lagged_heave  # noqa: E402
from moorfsi.bodies.hydrostatics import LinearHydrostatics, MeshHydrostatics  # noqa: E402
from moorfsi.bodies.stabilisation import spectral_radius  # noqa: E402
from moorfsi.validation.registry import Metric, ValidationContext, validation_case  # noqa: E402


# ---------------------------------------------------------------------- lagged-added-mass
def lagged_sequence(mass=1.0, added_mass=2.0, force=1.0, n_steps=6, dt=0.01, estimate=0.0):
    """Normalised accelerations m a(n)/f of a heave body under a constant force and the
    lagged reaction -m_a a(n) (thesis IV.14), stepped by :class:`MultibodySystem`, with the
    stabilisation estimate A (IV.17; 0 = none)."""
    body = RigidBody("body", mass, [1.0, 1.0, 1.0], free_dofs=["heave"])
    body.set_added_mass_estimate(np.diag([0, 0, estimate, 0, 0, 0]), scale=1.0)
    system = MultibodySystem([body], gravity=(0, 0, 0))
    out = []
    for _ in range(n_steps):
        fluid = force - added_mass * body.acceleration[2]        # f(n) - m_a a(n)
        system.step(dt, {"body": [0, 0, fluid, 0, 0, 0]})
        out.append(mass * body.acceleration[2] / force)
    return np.array(out)


def lagged_oscillator_amplitude(dt_over_period, estimate_over_added, n_periods=20,
                                mass=1.0, added_mass=2.0):
    """Max |x| / x0 of a lagged heave oscillator (T = 1 s) over n_periods."""
    stiffness = (2 * np.pi) ** 2 * (mass + added_mass)
    n_steps = int(round(n_periods / dt_over_period))
    with np.errstate(over="ignore", invalid="ignore"):
        x = one_dof_lagged_heave(mass, added_mass, estimate_over_added * added_mass,
                                 stiffness, dt_over_period, n_steps, 1.0)
    finite = np.isfinite(x)
    return float(np.max(np.abs(x[finite]))) if finite.all() else math.inf


@validation_case("lagged-added-mass",
                 "Thesis IV.14 / Fig. IV.4: lagged added mass m_a = 2m grows as (-2)^n; "
                 "the stabilised scheme (IV.17) with A = m_a is stable for any dt")
def lagged_added_mass(ctx: ValidationContext) -> dict[str, Metric]:
    expected = np.array([1.0, -1.0, 3.0, -5.0, 11.0, -21.0])
    sequence = lagged_sequence(n_steps=6)
    twenty = lagged_sequence(n_steps=20)
    closed_form = (1.0 - (-2.0) ** np.arange(1, 21)) / 3.0       # m a(n)/f = (1 - (-2)^n)/3
    closed_form_error = float(np.max(np.abs(twenty / closed_form - 1.0)))
    dts = [1e-6, 1e-3, 1.0, 1e3]
    stabilised_constant = [lagged_sequence(n_steps=20, dt=dt, estimate=2.0) for dt in dts]
    constant_error = max(float(np.max(np.abs(s - 1.0 / 3.0))) for s in stabilised_constant)
    # spring-mass (T = 1 s): spectral radius of the one-step map, below the explicit-spring
    # limit omega dt < 2 (dt/T < 1/pi)
    radius_dts = np.geomspace(1e-5, 0.3, 25)
    stabilised_radius = max(spectral_radius(1.0, 2.0, 2.0, d) for d in radius_dts)
    unstabilised_radius = min(spectral_radius(1.0, 2.0, 0.0, d) for d in radius_dts)
    oscillator_dts = [1e-4, 1e-3, 1e-2, 0.1] if not ctx.quick else [1e-3, 1e-2, 0.1]
    stabilised_amp = [lagged_oscillator_amplitude(d, 1.0) for d in oscillator_dts]
    unstabilised_amp = [lagged_oscillator_amplitude(d, 0.0, n_periods=1) for d in oscillator_dts]

    with open(ctx.out_dir / "lagged_sequence.csv", "w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(["step", "m_a_over_f_unstabilised", "m_a_over_f_stabilised_A_eq_ma"])
        for n, (u, s) in enumerate(zip(twenty, stabilised_constant[1]), start=1):
            writer.writerow([n, f"{u:.17g}", f"{s:.17g}"])
    with open(ctx.out_dir / "lagged_oscillator.csv", "w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(["dt_over_T", "max_amplitude_ratio_stabilised_20T", "max_amplitude_ratio_unstabilised_1T"])
        for d, s, u in zip(oscillator_dts, stabilised_amp, unstabilised_amp):
            writer.writerow([d, f"{s:.6g}", f"{u:.6g}"])
    fig, ax = plt.subplots(figsize=(6, 3.5))
    steps = np.arange(1, 21)
    ax.plot(steps, twenty, "o-", label="lagged, no stabilisation")
    ax.plot(steps, stabilised_constant[1], "s-", label="stabilised, A = m_a")
    ax.set_yscale("symlog")
    ax.set_xlabel("step n")
    ax.set_ylabel("m r''(n) / f")
    ax.legend()
    ax.set_title("IV.14: m_a = 2m, constant force")
    fig.tight_layout()
    fig.savefig(ctx.out_dir / "lagged_sequence.png", dpi=120)
    plt.close(fig)
    ctx.note("The lagged scheme m a(n+1) = f - m_a a(n) is stepped by MultibodySystem with the "
             "'fluid' force f - m_a a(n) passed to step(), as a fluid solver would.  The thesis "
             "prints +10f and -19f for steps 5 and 6; the recurrence gives +11f and -21f "
             "(METHODS.md 25.4).  With the stabilisation A = m_a the acceleration is f/(m + m_a) "
             "from the first step for every dt tried (1e-6 s to 1e3 s): the recurrence no longer "
             "involves dt.  With a restoring spring (T = 1 s) the stabilised amplitude stays at "
             "the release offset (up to the semi-implicit Euler ellipse factor) for dt/T = "
             + ", ".join(f"{d:g}" for d in oscillator_dts) + " and the spectral radius of the "
             "one-step map is 1 for dt/T from 1e-5 to 0.3 (the remaining limit is the explicit-"
             "spring limit omega dt < 2, dt/T < 1/pi, not the added mass), while without "
             "stabilisation the radius is 2 at every dt and the run grows within one period.")
    return {
        "sequence": Metric(value=sequence.tolist(), reference=expected.tolist(),
                           source="thesis IV.14 (corrected, METHODS.md 25.4)",
                           goal="equal to rounding (1e-12)",
                           met=bool(np.allclose(sequence, expected, rtol=0, atol=1e-12)),
                           unit="f/m"),
        "sequence_20_closed_form_error": Metric(
            value=closed_form_error, reference=0.0, source="(1 - (-2)^n)/3, n = 1..20",
            goal="< 1e-12 (relative)", met=closed_form_error < 1e-12),
        "stabilised_constant_force_error": Metric(
            value=constant_error, reference=0.0, source="IV.17 with A = m_a: a = f/(m + m_a)",
            goal="< 1e-12 for dt = 1e-6 .. 1e3 s", met=constant_error < 1e-12, unit="f/m"),
        "stabilised_spectral_radius_max": Metric(
            value=stabilised_radius, reference=1.0, source="A = m_a: no added-mass growth",
            goal="<= 1 + 1e-9 for dt/T = 1e-5 .. 0.3", met=stabilised_radius <= 1 + 1e-9),
        "unstabilised_spectral_radius_min": Metric(
            value=unstabilised_radius, reference=2.0, source="IV.14: |(-m_a/m)| = 2",
            goal=">= 2 - 1e-6 for dt/T = 1e-5 .. 0.3", met=unstabilised_radius >= 2 - 1e-6),
        "stabilised_oscillator_max_amplitude_ratio": Metric(
            value=max(stabilised_amp), reference=1.0, source="undamped oscillator, released at rest",
            goal="<= 1.06 over 20 periods (semi-implicit Euler ellipse: 1.053 at dt = 0.1 T)",
            met=max(stabilised_amp) <= 1.06),
        "unstabilised_oscillator_min_amplitude_ratio": Metric(
            value=min(unstabilised_amp), reference=None, source="IV.14 instability",
            goal="> 10 within one period for each dt/T", met=min(unstabilised_amp) > 10),
    }


# ---------------------------------------------------------------------- stabilisation-1dof
# thesis V.3.3.2 thresholds for m = m_a: dt/T -> (C_am bound for < 1 % amplitude gain per
# swing, C_am bound for < 1 % period error)
THESIS_THRESHOLDS = {1e-4: (20.0, 300.0), 1e-3: (3.0, 40.0), 1e-2: (1.2, 5.0)}
THRESHOLD_FACTOR = 1.5


def one_dof_response(mass_ratio, dt_over_period, scale, added_mass=1000.0, t_sim=50.0, offset=0.1):
    """(log increment per swing, mean period) of the V.3.3 body, T = 1 s."""
    mass = mass_ratio * added_mass
    stiffness = (2 * np.pi) ** 2 * (mass + added_mass)     # V.12 with the sign fixed (25.10)
    n_steps = int(round(t_sim / dt_over_period))
    with np.errstate(over="ignore", invalid="ignore"):
        x = one_dof_lagged_heave(mass, added_mass, scale * added_mass, stiffness,
                                 dt_over_period, n_steps, offset)
    time = dt_over_period * np.arange(n_steps + 1)
    return log_increment_per_swing(x), mean_period(time, x, direction="both")


def first_crossing(scales, values, level):
    """Smallest C where ``values`` first reaches ``level``, log-interpolated (NaN if never)."""
    values = np.asarray(values, dtype=float)
    above = np.flatnonzero(np.nan_to_num(values, nan=np.inf) >= level)
    if len(above) == 0:
        return math.nan
    i = above[0]
    if i == 0:
        return float(scales[0])
    x0, x1 = np.log(scales[i - 1]), np.log(scales[i])
    y0, y1 = values[i - 1], values[i]
    if not np.isfinite(y1):
        return float(scales[i])
    return float(np.exp(x0 + (level - y0) * (x1 - x0) / (y1 - y0)))


@validation_case("stabilisation-1dof",
                 "Thesis V.3.3 / Fig. V.11: amplitude gain per swing and period error of the "
                 "stabilised 1-DOF body vs the added-mass overestimation C_am (1 .. 2^19)")
def stabilisation_1dof(ctx: ValidationContext) -> dict[str, Metric]:
    step = 0.5 if ctx.quick else 0.25
    scales = np.unique(np.concatenate([2.0 ** np.arange(0, 19 + 1e-9, step),
                                       [1.1, 1.2, 1.5, 3, 5, 20, 40, 300]]))
    mass_ratios = [1.0, 0.1, 0.01]
    dts = [1e-4, 1e-3, 1e-2]
    rows, results = [], {}
    for ratio in mass_ratios:
        for dt in dts:
            base_increment, base_period = one_dof_response(ratio, dt, 1.0)
            gains, errors = [], []
            for scale in scales:
                increment, period = one_dof_response(ratio, dt, scale)
                gain = math.expm1(increment - base_increment)
                error = period / base_period - 1.0
                gains.append(gain)
                errors.append(error)
                rows.append([ratio, dt, scale, gain, error, base_period])
            results[ratio, dt] = (np.array(gains), np.array(errors))

    with open(ctx.out_dir / "stabilisation_1dof.csv", "w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(["m_over_ma", "dt_over_T", "C_am", "amplitude_gain_per_swing",
                         "period_error", "period_C_am_1_s"])
        for row in rows:
            writer.writerow([f"{v:.10g}" for v in row])
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    styles = {1.0: "-", 0.1: "--", 0.01: ":"}
    colours = {1e-4: "C0", 1e-3: "C1", 1e-2: "C2"}
    for (ratio, dt), (gains, errors) in results.items():
        label = f"dt = {dt:g} T, m = {ratio:g} m_a"
        axes[0].loglog(scales[1:], np.abs(gains[1:]), styles[ratio], color=colours[dt], label=label)
        axes[1].loglog(scales[1:], np.abs(errors[1:]), styles[ratio], color=colours[dt], label=label)
    for ax, title in zip(axes, ["|amplitude gain per swing| vs C_am = 1", "|period error| vs C_am = 1"]):
        ax.axhline(0.01, color="k", lw=0.6)
        ax.set_xlabel("C_am")
        ax.set_title(title)
        ax.grid(True, which="both", lw=0.3)
    axes[0].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(ctx.out_dir / "stabilisation_1dof.png", dpi=120)
    plt.close(fig)

    # Two readings of "swing": half a period (extremum to extremum, as the thesis defines
    # it for the roll decay of V.4.2, Fig. V.16b) and a full period; the full-period gain
    # is (1 + g_half)^2 - 1.  Each threshold is scored by the ratio thesis / ours of C_am
    # and, since C_am >= 1 (a factor band on C_am cannot fail from below near 1), counted
    # as met when the overestimation C_am - 1 is within a factor THRESHOLD_FACTOR.
    readings = {"half": lambda g: g, "full": lambda g: (1.0 + g) ** 2 - 1.0}
    metrics, counts, lines = {}, {"half": 0, "full": 0}, []
    for dt, (gain_bound, period_bound) in THESIS_THRESHOLDS.items():
        gains, errors = results[1.0, dt]
        for reading, convert in readings.items():
            for kind, values, bound in (("gain", convert(gains), gain_bound), ("period", errors, period_bound)):
                if kind == "period" and reading == "full":
                    continue            # the period error does not depend on the reading
                ours = first_crossing(scales, values, 0.01)
                ok = bool(np.isfinite(ours) and ours > 1.0
                          and abs(math.log((ours - 1.0) / (bound - 1.0))) <= math.log(THRESHOLD_FACTOR))
                counts[reading] += ok
                if kind == "period":
                    counts["full"] += ok
                name = f"{kind}_1pct_C_am_dt_{dt:.0e}".replace("-0", "-")
                if reading == "full":
                    name = name.replace("gain_", "gain_full_period_")
                metrics[name] = Metric(
                    value=ours, reference=bound, source="thesis V.3.3.2 (m = m_a)"
                    + ("; gain per full period" if reading == "full" else
                       ("; gain per half period (swing)" if kind == "gain" else "")),
                    goal=(f"C_am - 1 within a factor {THRESHOLD_FACTOR} of the thesis's"
                          if reading == "half" else "reported (counted in thresholds_met_full_period)"),
                    met=ok if reading == "half" else None)
                metrics[name + "_ratio"] = Metric(
                    value=bound / ours if np.isfinite(ours) else math.nan, reference=1.0,
                    source="thesis / ours, C_am of the 1 % crossing", goal="reported", met=None)
                lines.append(f"dt = {dt:g} T, {kind}" + (f" ({reading} period)" if kind == "gain" else "")
                             + f": ours {ours:.3g}, thesis {bound:g}, thesis/ours {bound / ours:.3f}")
    plateau = float(np.nanmax(results[1.0, 1e-4][0]))
    metrics = {"thresholds_met": Metric(value=counts["half"], reference=6,
                                        source="thesis V.3.3.2, swing = half period",
                                        goal="6 of 6", met=counts["half"] == 6),
               "thresholds_met_full_period": Metric(value=counts["full"], reference=6,
                                                    source="thesis V.3.3.2, swing = full period",
                                                    goal="reported", met=None),
               **metrics}
    gain_half = float(np.interp(2.0, scales, results[1.0, 1e-2][0]))
    gain_full = (1.0 + gain_half) ** 2 - 1.0
    metrics["gain_at_C_am_2_dt_1e-2"] = Metric(
        value=gain_half, reference=0.10,
        source="thesis V.3.3.2 ('approximately 10 % per swing'), swing = half period",
        goal="reported", met=None)
    metrics["gain_at_C_am_2_dt_1e-2_ratio"] = Metric(
        value=0.10 / gain_half, reference=1.0, source="thesis / ours, swing = half period",
        goal="reported", met=None)
    metrics["gain_full_period_at_C_am_2_dt_1e-2"] = Metric(
        value=gain_full, reference=0.10,
        source="thesis V.3.3.2 ('approximately 10 % per swing'), swing = full period",
        goal="reported", met=None)
    metrics["gain_full_period_at_C_am_2_dt_1e-2_ratio"] = Metric(
        value=0.10 / gain_full, reference=1.0, source="thesis / ours, swing = full period",
        goal="reported", met=None)
    metrics["gain_plateau_dt_1e-4"] = Metric(value=plateau, reference=5.0,
                                             source="thesis V.3.3.2 (plateau eps ~ 5)",
                                             goal="reported", met=None)
    ctx.note("Set-up as thesis V.8-V.12: (m + C_am m_a) a(n+1) = -k x(n) - m_a a(n) + C_am m_a a(n), "
             "k = (2 pi)^2 (m + m_a) (T = 1 s, sign of V.12 fixed, METHODS.md 25.10), m_a = 1000 kg, "
             "released from rest at x0 = 0.1 m (the thesis gives no offset; the problem is linear), "
             "a(0) = 0, T_sim = 50 s.  Integrator: Chrono's linearised implicit Euler with the "
             "hydrodynamic force applied as an external load computed from the state at t(n), i.e. "
             "v(n+1) = v(n) + dt a(n+1), x(n+1) = x(n) + dt v(n+1) (semi-implicit Euler; the thesis "
             "states backward Euler for all models, V.1, and V.10 evaluates the force at x(n)).  "
             "This reading gives a constant amplitude at C_am = 1, as the thesis expects; a fully "
             "implicit spring would damp 18 % per period at dt = 1e-2 T.  'Swing' = half period "
             "(extremum to extremum; the thesis's definition in V.4.2), gain = exp(log increment "
             "- log increment at C_am = 1) - 1; the full-period reading is (1 + gain)^2 - 1.  "
             "At C_am = 2, dt = 1e-2 T the thesis's 'approximately 10 % per swing' compares with "
             f"{gain_half:.4f} per half period (thesis/ours {0.1 / gain_half:.2f}) and "
             f"{gain_full:.4f} per full period (thesis/ours {0.1 / gain_full:.2f}).  "
             "A threshold counts as reproduced when our overestimation C_am - 1 at the 1 % "
             f"crossing is within a factor {THRESHOLD_FACTOR} of the thesis's (the thesis reads "
             "them off a log plot; a band on C_am itself could not fail from below for the "
             "thresholds near 1); the ratio thesis/ours of C_am is reported for each.  "
             + "; ".join(lines) + f".  Gain plateau at large C_am (dt = 1e-4 T): {plateau:.2f} "
             "(thesis: eps ~ 5).  C_am grid: 2^k, k step " f"{step}, plus 1.1, 1.2, 1.5, 3, 5, 20, 40, 300.")
    return metrics


# ---------------------------------------------------------------------- floating-box
BOX = dict(length=2.0, width=1.0, height=1.0, draft=0.5, cog_z=-0.2, density=1000.0,
           gravity=9.81, inertia=(150.0, 350.0, 400.0), added_heave=500.0, added_roll=50.0,
           added_pitch=100.0)
"""Box 2 m (x) x 1 m (y) x 1 m (z) at draft 0.5 m; CoG 0.2 m below the waterline (so that
it is stable in roll as well as pitch), inertia about the CoG (kg m^2), constant added mass."""


def floating_box_system(dimension=3, heave=0.0, pitch=0.0, scheme="backward-euler", roll=0.0):
    """The BOX with exact mesh hydrostatics and a constant added mass in global axes (the
    linear-seakeeping convention; a body-axes added mass would make the kinetic energy
    orientation-dependent, and the Munk terms that balance this are not modelled).
    ``heave`` is the CoG offset from equilibrium (m), ``pitch``/``roll`` initial angles."""
    p = BOX
    mass = p["density"] * p["length"] * p["width"] * p["draft"]
    added = np.diag([0, 0, p["added_heave"], p["added_roll"], p["added_pitch"], 0])
    free = ("surge", "sway", "heave", "roll", "pitch", "yaw") if dimension == 3 else ("surge", "heave", "pitch")
    # box centre relative to the CoG: the waterline is at mid-height at equilibrium
    centre = (0.0, 0.0, p["height"] / 2 - p["draft"] - p["cog_z"])
    hydro = MeshHydrostatics.box(p["length"], p["width"], p["height"], centre=centre,
                                 density=p["density"], gravity=p["gravity"])
    body = RigidBody("box", mass, p["inertia"], position=(0, 0, p["cog_z"] + heave),
                     orientation=rotations.from_euler(roll, pitch, 0), free_dofs=free,
                     added_mass=added, added_mass_frame="global", forces=[hydro])
    # tight Newton tolerance: the mid-point energy error is ~1e-7 and must not be masked by
    # the fixed-point iteration of the hydrostatic callback
    system = MultibodySystem([body], gravity=(0, 0, -p["gravity"]), scheme=scheme,
                             newton_tolerance=1e-13)
    return system, body, hydro


def floating_box_linear():
    """Linear hydrostatic model of the BOX and its heave, roll and pitch periods (s)."""
    p = BOX
    mass = p["density"] * p["length"] * p["width"] * p["draft"]
    volume = p["length"] * p["width"] * p["draft"]
    linear = LinearHydrostatics.from_waterplane(
        p["length"] * p["width"], p["length"] * p["width"] ** 3 / 12, p["width"] * p["length"] ** 3 / 12,
        volume, -p["draft"] / 2, p["cog_z"], (0, 0, p["cog_z"]), density=p["density"], gravity=p["gravity"])
    K = linear.stiffness
    heave = 2 * np.pi * np.sqrt((mass + p["added_heave"]) / K[2, 2])
    roll = 2 * np.pi * np.sqrt((p["inertia"][0] + p["added_roll"]) / K[3, 3])
    pitch = 2 * np.pi * np.sqrt((p["inertia"][1] + p["added_pitch"]) / K[4, 4])
    return linear, heave, roll, pitch


def run_floating_box(dimension, heave, pitch, dt, n_periods, period, scheme="backward-euler", roll=0.0):
    """Time (s), heave offset (m), roll and pitch (rad) and total energy (J) histories."""
    system, body, hydro = floating_box_system(dimension, heave, pitch, scheme, roll)
    n_steps = int(round(n_periods * period / dt))
    time = np.zeros(n_steps + 1)
    z, phi, theta, energy = (np.zeros(n_steps + 1) for _ in range(4))
    g = BOX["gravity"]

    def record(k):
        time[k] = system.time
        z[k] = body.position[2] - BOX["cog_z"]
        phi[k], theta[k] = body.euler_angles[:2]
        energy[k] = body.kinetic_energy() + body.mass * g * body.position[2] + hydro.potential_energy(body)

    record(0)
    for k in range(1, n_steps + 1):
        system.step(dt)
        record(k)
    return time, z, phi, theta, energy


@validation_case("floating-box",
                 "Free-floating box with exact hydrostatics: heave and pitch periods vs linear "
                 "theory incl. a constant added mass; energy conservation without damping")
def floating_box(ctx: ValidationContext) -> dict[str, Metric]:
    linear, heave_linear, roll_linear, pitch_linear = floating_box_linear()
    n_periods = 4 if ctx.quick else 10
    steps_per_period = 100 if ctx.quick else 200
    results = {}
    for dimension in (2, 3):
        dt = heave_linear / steps_per_period
        t, z, _, _, _ = run_floating_box(dimension, 0.01, 0.0, dt, n_periods, heave_linear)
        dt = pitch_linear / steps_per_period
        t2, _, _, theta, e_pitch = run_floating_box(dimension, 0.0, 0.02, dt, n_periods, pitch_linear)
        results[dimension] = (mean_period(t, z, direction="both"), mean_period(t2, theta, direction="both"),
                              t, z, t2, theta, e_pitch)
    dt = roll_linear / steps_per_period
    t3, _, phi, _, _ = run_floating_box(3, 0.0, 0.0, dt, n_periods, roll_linear, roll=0.02)
    roll_period = mean_period(t3, phi, direction="both")
    # energy, 3D, heave + pitch + roll released together, at dt and dt/2, both schemes
    errors, drifts = {}, []
    for scheme in ("backward-euler", "midpoint"):
        for factor in (1, 2):
            dt = heave_linear / (steps_per_period * factor)
            _, _, _, _, energy = run_floating_box(3, 0.01, 0.02, dt, n_periods, pitch_linear, scheme, roll=0.02)
            deviation = (energy - energy[0]) / _oscillation_energy(linear)
            errors[scheme, factor] = float(np.max(np.abs(deviation)))
            if scheme == "backward-euler":
                quarter = len(deviation) // 4
                drifts.append(float(np.mean(deviation[-quarter:]) - np.mean(deviation[:quarter])))
    order = math.log(errors["backward-euler", 1] / errors["backward-euler", 2], 2)
    midpoint_order = math.log(errors["midpoint", 1] / errors["midpoint", 2], 2)

    heave_error = max(abs(results[d][0] / heave_linear - 1) for d in (2, 3))
    pitch_error = max(abs(results[d][1] / pitch_linear - 1) for d in (2, 3))
    roll_error = abs(roll_period / roll_linear - 1)
    with open(ctx.out_dir / "floating_box_periods.csv", "w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(["dimension", "dof", "period_s", "linear_period_s", "rel_error"])
        for d in (2, 3):
            writer.writerow([d, "heave", results[d][0], heave_linear, results[d][0] / heave_linear - 1])
            writer.writerow([d, "pitch", results[d][1], pitch_linear, results[d][1] / pitch_linear - 1])
        writer.writerow([3, "roll", roll_period, roll_linear, roll_period / roll_linear - 1])
    fig, axes = plt.subplots(3, 1, figsize=(7, 7))
    _, _, t, z, t2, theta, e_pitch = results[3]
    axes[0].plot(t, z)
    axes[0].set_ylabel("heave (m)")
    axes[1].plot(t2, theta)
    axes[1].set_ylabel("pitch (rad)")
    axes[2].plot(t2, (e_pitch - e_pitch[0]) / _oscillation_energy(linear, 0.0, 0.02, 0.0))
    axes[2].set_ylabel("(E - E0)/E_osc, pitch run")
    axes[2].set_xlabel("t (s)")
    fig.tight_layout()
    fig.savefig(ctx.out_dir / "floating_box.png", dpi=120)
    plt.close(fig)
    p = BOX
    ctx.note(f"Box {p['length']} m (x) x {p['width']} m (y) x {p['height']} m (z), draft "
             f"{p['draft']} m, m = rho L B d = 1000 kg, CoG {-p['cog_z']} m below the waterline, "
             f"inertia about the CoG {p['inertia']} kg m^2, constant added mass A33 = "
             f"{p['added_heave']} kg, A44 = {p['added_roll']} kg m^2, A55 = {p['added_pitch']} kg m^2 "
             f"(global axes, physical: mass matrix only).  Hydrostatics: exact pressure "
             f"integration over the clipped box mesh (MeshHydrostatics).  Linear periods "
             f"2 pi sqrt((M + A)/K), K from waterplane data (K33 = rho g A_wp, K44/55 = rho g "
             f"(I_wp + V (z_B - z_G))): heave {heave_linear:.6f} s, roll {roll_linear:.6f} s, "
             f"pitch {pitch_linear:.6f} s.  Released at heave 0.01 m, pitch 0.02 rad or roll "
             f"0.02 rad, {steps_per_period} steps per period, {n_periods} periods; 2D = surge/"
             f"heave/pitch free, 3D = all six free.  Measured (2D, 3D): heave "
             f"{results[2][0]:.6f}, {results[3][0]:.6f} s; pitch {results[2][1]:.6f}, "
             f"{results[3][1]:.6f} s; roll (3D) {roll_period:.6f} s.  Energy E = KE + m g z_G - "
             f"rho g int(z dV), all three released together, max |E - E0| / E_osc: backward "
             f"Euler {errors['backward-euler', 1]:.3g} at dt = T_heave/{steps_per_period}, "
             f"{errors['backward-euler', 2]:.3g} at dt/2 (order {order:.2f}; the semi-implicit "
             f"Euler energy error oscillates at O(dt) without secular drift: last vs first "
             f"quarter {drifts[0]:.2g}, {drifts[1]:.2g}); mid-point {errors['midpoint', 1]:.3g}, "
             f"{errors['midpoint', 2]:.3g} (order {midpoint_order:.2f}).")
    return {
        "heave_period_rel_error": Metric(value=heave_error, reference=0.0,
                                         source="linear theory incl. A33", goal="< 0.005",
                                         met=bool(heave_error < 0.005)),
        "pitch_period_rel_error": Metric(value=pitch_error, reference=0.0,
                                         source="linear theory incl. A55", goal="< 0.005",
                                         met=bool(pitch_error < 0.005)),
        "roll_period_rel_error": Metric(value=roll_error, reference=0.0,
                                        source="linear theory incl. A44", goal="< 0.005",
                                        met=bool(roll_error < 0.005)),
        "energy_error_max_rel": Metric(value=errors["backward-euler", 1], reference=0.0,
                                       source="undamped system", goal="< 0.1 (O(dt))",
                                       met=bool(errors["backward-euler", 1] < 0.1)),
        "energy_error_order": Metric(value=order, reference=1.0,
                                     source="semi-implicit Euler is first order",
                                     goal="0.8 .. 1.2", met=bool(0.8 <= order <= 1.2)),
        "energy_drift_rel": Metric(value=max(abs(d) for d in drifts), reference=0.0,
                                   source="symplectic scheme: no secular drift",
                                   goal="< 0.2 x the max error",
                                   met=bool(max(abs(d) for d in drifts) < 0.2 * errors["backward-euler", 1])),
        "energy_error_max_rel_midpoint": Metric(
            value=errors["midpoint", 1], reference=0.0, source="undamped system, mid-point scheme",
            goal="< 1e-3", met=bool(errors["midpoint", 1] < 1e-3)),
        "energy_error_order_midpoint": Metric(
            value=midpoint_order, reference=2.0, source="implicit mid-point is second order",
            goal="1.7 .. 2.5", met=bool(1.7 <= midpoint_order <= 2.5)),
    }


def _oscillation_energy(linear, heave=0.01, pitch=0.02, roll=0.02):
    """Linear potential energy of the release offsets, 0.5 s^T K s (J)."""
    s = np.array([0.0, 0.0, heave, roll, pitch, 0.0])
    return 0.5 * s @ linear.stiffness @ s
