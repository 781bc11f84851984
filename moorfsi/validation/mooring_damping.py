"""Thesis V.5.3: static pretension and dynamic line damping of a chain (Johanning
experiments; CASES.md V.5.3, thesis Tables V.7 and V.8).

Chain L = 6.98 m, w0 = 1.036 N/m submerged, EA = 560 kN, d0 = 2.5 mm, C_nd = 2.4,
C_td = 1.15/pi (thesis convention, on d; 1.15/pi^2 in ours, on pi d: see
``moorfsi.mooring.morison``), C_nm = 1.0, C_tm = 0.5; fairlead 2.651 m above the anchor,
anchor on a flat seabed at 2.8 m depth, fluid (fresh water, 1000 kg/m^3) at rest, no seabed
friction, EI = 0.  The mass per length, which the tables do not give, is w0 / (g (1 -
1000/7850)) = 0.121 kg/m (steel); drag and added mass use d0.

(a) The fairlead is dragged from the fully stretched X = 6.457 m to 5.4 m at 5 mm/s and
the fairlead tension compared with the elastic catenary every 0.01 m.
(b) Nine cases: the fairlead moves X(t) = X0 - a (1 - cos(omega t)) with a = 0.14 m (half of
the 0.28 m peak-to-peak).  X0 is read as the initial and outermost position: the motion
X0 +- a would take cases 14-16 past the fully stretched 6.457 m (a strain of 0.7 %, some
3700 N), which Table V.8's tensions exclude.  E_L = integral of T_H dX over the last cycle,
reported as E_L / (w0 h a) with a = 0.14 m.
"""

from __future__ import annotations

import csv
import time

import numpy as np

from moorfsi.constants import GRAVITY, ROUND_WATER_DENSITY
from moorfsi.mooring.cable import Cable, CableSegment, LineType, PrescribedMotion, catenary_state
from moorfsi.mooring.catenary import Segment, solve_line
from moorfsi.mooring.dynamics import CableSimulation, solve_static
from moorfsi.mooring.morison import thesis_tangential_drag
from moorfsi.mooring.seabed import Seabed
from moorfsi.validation.registry import Metric, ValidationContext, validation_case

LENGTH = 6.98
HEIGHT = 2.651
DEPTH = 2.8
WEIGHT = 1.036
EA = 560e3
DIAMETER = 2.5e-3
RHO_WATER = ROUND_WATER_DENSITY  # the fresh water of the experiment, as the thesis gives it
RHO_STEEL = 7850.0
AMPLITUDE = 0.14  # a: half of the peak-to-peak surge 0.1 h_mwl = 0.28 m
X_STRETCHED = float(np.sqrt(LENGTH**2 - HEIGHT**2))
X_SWEEP_END = 5.4
SWEEP_SPEED = 0.005
SEABED_STIFFNESS = 3e6  # Pa/m (the thesis's OC4 value; not given for this case)


def chain_type() -> LineType:
    return LineType(diameter=DIAMETER, mass_per_length=WEIGHT / (GRAVITY * (1 - RHO_WATER / RHO_STEEL)), EA=EA,
                    submerged_weight=WEIGHT, cd_normal=2.4, cd_tangential=thesis_tangential_drag(1.15 / np.pi),
                    ca_normal=1.0, ca_tangential=0.5)


def make_line(n_elements: int) -> Cable:
    return Cable([CableSegment(chain_type(), LENGTH, n_elements)],
                 seabed=Seabed(depth=DEPTH, stiffness=SEABED_STIFFNESS), fluid_density=RHO_WATER, gravity=GRAVITY)


ANCHOR = np.array([0.0, 0.0, -DEPTH])


def fairlead(x: float) -> np.ndarray:
    return np.array([x, 0.0, -DEPTH + HEIGHT])


def static_state(cable: Cable, x: float):
    """Equilibrium with the fairlead at horizontal distance x (m) from the anchor."""
    cable.fix_node(0, ANCHOR)
    cable.fix_node(-1, fairlead(x))
    q0, _ = catenary_state(cable, ANCHOR, fairlead(x))
    q, _ = solve_static(cable, q0)
    return q


def catenary_tension(x: float):
    sol = solve_line(x, HEIGHT, [Segment(LENGTH, WEIGHT, EA)], seabed=True)
    return sol.fairlead_tension, sol


def run_sweep(n_elements: int, step: float, speed: float = SWEEP_SPEED):
    """Quasi-static pretension sweep; returns arrays X (m), T_H, T_V (N) at every step."""
    cable = make_line(n_elements)
    q = static_state(cable, X_STRETCHED)
    duration = (X_STRETCHED - X_SWEEP_END) / speed

    def position(t):
        return fairlead(X_STRETCHED - speed * min(max(t, 0.0), duration))

    def velocity(t):
        return np.array([-speed if 0.0 <= t < duration else 0.0, 0.0, 0.0])

    cable.prescribe_node(-1, PrescribedMotion(position, velocity, lambda t: np.zeros(3)))
    sim = CableSimulation(cable, q, step=step, rho_inf=0.8)
    sim.advance(duration)
    t = np.asarray(sim.history.time)
    force = np.asarray(sim.history.fairlead_force)
    x = X_STRETCHED - speed * np.clip(t, 0.0, duration)
    return x, -force[:, 0], -force[:, 2]


def run_case(n_elements: int, x0: float, omega: float, steps_per_period: int, cycles: int):
    """Sinusoidal surge X(t) = x0 - a (1 - cos(omega t)); returns (t, X, T_H) of the last
    cycle and the normalised energy loss of the last two cycles."""
    cable = make_line(n_elements)
    q = static_state(cable, x0)
    a = AMPLITUDE
    cable.prescribe_node(-1, PrescribedMotion(
        lambda t: fairlead(x0 - a * (1 - np.cos(omega * t))),
        lambda t: np.array([-a * omega * np.sin(omega * t), 0.0, 0.0]),
        lambda t: np.array([-a * omega**2 * np.cos(omega * t), 0.0, 0.0])))
    period = 2 * np.pi / omega
    sim = CableSimulation(cable, q, step=period / steps_per_period, rho_inf=0.8)
    sim.advance(cycles * period)
    t = np.asarray(sim.history.time)
    tension_h = -np.asarray(sim.history.fairlead_force)[:, 0]
    losses = []
    for cycle in (cycles - 2, cycles - 1):
        m = (t >= cycle * period - 1e-9) & (t <= (cycle + 1) * period + 1e-9)
        x_dot = -a * omega * np.sin(omega * t[m])
        losses.append(float(np.trapezoid(tension_h[m] * x_dot, t[m])) / (WEIGHT * HEIGHT * a))
    x = x0 - a * (1 - np.cos(omega * t[m]))
    return t[m], x, tension_h[m], losses


def read_table(ctx: ValidationContext):
    rows = []
    with open(ctx.reference_path("mooring_damping_tableV8.csv")) as fh:
        for row in csv.DictReader(line for line in fh if not line.startswith("#")):
            rows.append({k: float(v) for k, v in row.items()})
    return rows


@validation_case("mooring-damping", "Thesis V.5.3: chain pretension sweep and dynamic line damping (Johanning)")
def mooring_damping(ctx: ValidationContext) -> dict[str, Metric]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    n_elements = 20 if ctx.quick else 100
    steps_per_period = 100 if ctx.quick else 400
    cycles = 3 if ctx.quick else 4
    metrics: dict[str, Metric] = {}

    # (a) quasi-static pretension sweep
    t0 = time.perf_counter()
    # the sweep is run at the thesis's settings (n_E = 100, 5 mm/s) in both modes: near the
    # fully stretched end the tension is so steep in X that coarser runs miss 0.5 %
    sweep_speed = SWEEP_SPEED
    x, th, tv = run_sweep(100, step=0.05, speed=sweep_speed)
    stations = np.round(np.arange(X_SWEEP_END, X_STRETCHED - 0.005, 0.01), 3)
    dyn_t = np.hypot(np.interp(stations, x[::-1], th[::-1]), np.interp(stations, x[::-1], tv[::-1]))
    qs = np.array([catenary_tension(s)[0] for s in stations])
    qs_t = np.hypot(qs[:, 0], qs[:, 1])
    rel = np.abs(dyn_t - qs_t) / qs_t
    sweep_wall = time.perf_counter() - t0
    with open(ctx.out_dir / "pretension_sweep.csv", "w") as fh:
        fh.write("X_m,T_dynamic_N,T_catenary_N,TH_catenary_N,TV_catenary_N,rel_diff\n")
        for row in zip(stations, dyn_t, qs_t, qs[:, 0], qs[:, 1], rel):
            fh.write(",".join(f"{v:.6g}" for v in row) + "\n")
    metrics["pretension_sweep_max_rel_diff"] = Metric(
        value=float(rel.max()), reference=0.0, source="moorfsi.mooring.catenary (quasi-statics)",
        goal="<= 0.005 (issue 4)", met=bool(rel.max() <= 0.005))

    # (b) dynamic damping, nine cases
    rows = read_table(ctx)
    fig, axes = plt.subplots(3, 3, figsize=(12, 10))
    results = []
    for ax, row in zip(axes.flat, rows):
        case = int(row["case"])
        tt, xx, thh, losses = run_case(n_elements, row["X0_m"], row["omega_rad_s"], steps_per_period, cycles)
        loss = losses[-1]
        results.append((case, row, loss, losses))
        xs = np.linspace(row["X0_m"] - 2 * AMPLITUDE, row["X0_m"], 30)
        ax.plot(xx, thh, label="moorfsi ANCF")
        ax.plot(xs, [catenary_tension(s)[0][0] for s in xs], "k--", label="quasi-statics")
        ax.set_title(f"case {case}: E_L/(w0 h a) = {loss:.3f} (exp {row['EL_exp_norm']:.3f})", fontsize=9)
        ax.set_xlabel("X (m)")
        ax.set_ylabel("T_H (N)")
        metrics[f"EL_norm_case_{case}"] = Metric(
            value=loss, reference=row["EL_exp_norm"],
            source=f"thesis Table V.8, experiment (thesis numerical: {row['EL_num_norm']})")
    axes.flat[0].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(ctx.out_dir / "indicator_diagrams.png", dpi=110)
    plt.close(fig)

    # against the thesis's numerical E_L (Table V.8, Chrono ANCF): the same model in another
    # code, so the closest evidence we have; printed to 3 decimals (0.003 is +-17 %)
    for case, row, loss, _ in results:
        metrics[f"EL_norm_case_{case}_rel_diff_thesis_num"] = Metric(
            value=loss / row["EL_num_norm"] - 1.0, reference=0.0,
            source=f"thesis Table V.8, numerical E_L/(w0 h a) = {row['EL_num_norm']}",
            goal="reported", met=None)
    rel_num = np.array([loss / row["EL_num_norm"] - 1.0 for _, row, loss, _ in results])
    metrics["mean_abs_rel_diff_thesis_num"] = Metric(
        value=float(np.mean(np.abs(rel_num))), reference=0.0,
        source="thesis Table V.8 numerical E_L column, all nine cases",
        goal="reported (no goal set; compare the thesis's own mean |num/exp - 1|, "
             "mean_abs_rel_diff_thesis_num_vs_exp)", met=None)
    metrics["mean_abs_rel_diff_thesis_num_vs_exp"] = Metric(
        value=float(np.mean([abs(row["EL_num_norm"] / row["EL_exp_norm"] - 1.0) for _, row, _, _ in results])),
        reference=0.0, source="thesis Table V.8: its numerical against its experimental column",
        goal="reported", met=None)

    sel = [r for r in results if r[0] >= 10]
    ours = float(np.mean([abs(loss - row["EL_exp_norm"]) for _, row, loss, _ in sel]))
    thesis = float(np.mean([abs(row["EL_num_norm"] - row["EL_exp_norm"]) for _, row, _, _ in sel]))
    metrics["mean_abs_diff_exp_cases_10_16"] = Metric(
        value=ours, reference=thesis, source="thesis Table V.8 (experiment); reference = the thesis's own difference",
        goal="<= thesis's own mean absolute difference", met=bool(ours <= thesis))
    with open(ctx.out_dir / "damping.csv", "w") as fh:
        fh.write("case,X0_m,omega_rad_s,EL_norm_moorfsi,EL_norm_previous_cycle,EL_exp_norm,EL_num_norm_thesis\n")
        for case, row, loss, losses in results:
            fh.write(f"{case},{row['X0_m']},{row['omega_rad_s']},{loss:.5f},{losses[0]:.5f},"
                     f"{row['EL_exp_norm']},{row['EL_num_norm']}\n")
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.semilogy([r[1]["TA0_num_N"] for r in results], [r[2] for r in results], "o-", label="moorfsi")
    ax.semilogy([r[1]["TA0_exp_N"] for r in results], [r[1]["EL_exp_norm"] for r in results], "s", label="experiment")
    ax.semilogy([r[1]["TA0_num_N"] for r in results], [r[1]["EL_num_norm"] for r in results], "^", label="thesis numerical")
    ax.set_xlabel("pretension T_A0 (N)")
    ax.set_ylabel("E_L / (w0 h a)")
    ax.legend()
    fig.tight_layout()
    fig.savefig(ctx.out_dir / "damping_vs_pretension.png", dpi=110)
    plt.close(fig)
    # spatial convergence on case 16 (thesis Fig. V.32: order 1.9 at dt = 1e-4 s)
    counts = [10, 20, 40] if ctx.quick else [10, 20, 40, 80]
    finest = 80 if ctx.quick else 160
    row16 = next(r for r in rows if int(r["case"]) == 16)
    losses16 = {n: run_case(n, row16["X0_m"], row16["omega_rad_s"], 200, 3)[3][-1] for n in counts + [finest]}
    errors16 = np.array([abs(losses16[n] - losses16[finest]) for n in counts])
    order16 = float(-np.polyfit(np.log(counts), np.log(errors16), 1)[0])
    metrics["spatial_order_case_16"] = Metric(
        value=order16, reference=1.9, source="thesis V.5.3.3 (Fig. V.32)",
        goal="reported (thesis: 1.9)")
    ctx.note("Case 16, E_L/(w0 h a) against n_E (200 steps per period, 3 cycles): "
             + ", ".join(f"{n}: {v:.5f}" for n, v in losses16.items()) + f"; fitted order {order16:.2f}.")
    cycle_change = max(abs(l[1] - l[0]) / max(abs(l[1]), 1e-12) for _, _, _, l in results)
    ctx.note(f"n_E = {n_elements}, {steps_per_period} generalised-alpha steps per period (rho_inf = 0.8), "
             f"{cycles} cycles, E_L from the last; largest relative change of E_L between the last two "
             f"cycles {cycle_change:.2%}.  Sweep at {sweep_speed} m/s: {sweep_wall:.1f} s wall.")
    ctx.note("Definition: a = 0.14 m, the surge amplitude (half of the 0.28 m peak-to-peak); h = 2.651 m; "
             "w0 = 1.036 N/m.  Motion X(t) = X0 - a (1 - cos omega t) (see module docstring for why X0 is the "
             "outermost position).")
    ctx.note(f"Mean |E_L - E_L^exp| over cases 10-16: moorfsi {ours:.4f}, thesis {thesis:.4f}.")
    ctx.note("Against the thesis's numerical E_L (ours / thesis - 1): "
             + ", ".join(f"case {c}: {loss / row['EL_num_norm'] - 1:+.1%}" for c, row, loss, _ in results)
             + f"; mean |.| {float(np.mean(np.abs(rel_num))):.1%} (the thesis's numerical against its "
             f"experiment: {metrics['mean_abs_rel_diff_thesis_num_vs_exp'].value:.1%}).")
    return metrics
