"""Thesis V.5.2: static convergence of the ANCF cable on a hanging chain (CASES.md V.5.2).

L = 100 m chain between two points at the same height 50 m apart, no seabed, no fluid;
m_L = 21.9 d0^2 t/m = 2.19 kg/m (d0 = 0.01 m), EI = 0 and EA = 1.01e8 d0^2 read in kN,
i.e. 1.01e7 N (the DNV studlink formula is in kN; the literal 1.01e4 N would stretch the
chain by 10 % and is not a chain).  Metrics: the layout error against the finest cable
(Eq. V.18), its convergence order, the top tension against ``moorfsi.mooring.catenary``,
and the agreement of the three initialisations of the thesis.
"""

from __future__ import annotations

import time

import numpy as np

from moorfsi.constants import GRAVITY
from moorfsi.mooring.cable import Cable, CableSegment, LineType, PrescribedMotion, catenary_state
from moorfsi.mooring.catenary import Segment, solve_line
from moorfsi.mooring.dynamics import CableSimulation, solve_static
from moorfsi.validation.registry import Metric, ValidationContext, validation_case

LENGTH = 100.0
SPAN = 50.0
D0 = 0.01
MASS_PER_LENGTH = 21.9e3 * D0**2  # kg/m
EA = 1.01e8 * D0**2 * 1e3  # N (kN reading, see module docstring)

RELAXATION_DAMPING = 1.0  # 1/s, mass-proportional, only while coming to rest
RELAXATION_STRAIN_DAMPING = 1e-3  # s: material damping EA * 1e-3 s, only while coming to rest


def make_chain(n_elements: int, relaxing: bool = False, no_compression: bool = False) -> Cable:
    """The V.5.2 chain; ``relaxing`` adds mass-proportional damping used only to bring the
    dynamic initialisations to rest (it vanishes at rest: same equilibrium)."""
    lt = LineType(diameter=D0, mass_per_length=MASS_PER_LENGTH, EA=EA,
                  submerged_weight=MASS_PER_LENGTH * GRAVITY, no_compression=no_compression,
                  damping=RELAXATION_STRAIN_DAMPING * EA if relaxing else 0.0)
    return Cable([CableSegment(lt, LENGTH, n_elements)], seabed=None, fluid_density=0.0, gravity=GRAVITY,
                 mass_damping=RELAXATION_DAMPING if relaxing else 0.0)


def ends(span=SPAN):
    return np.array([-span / 2, 0.0, 0.0]), np.array([span / 2, 0.0, 0.0])


def equilibrium_catenary(n_elements: int):
    """Initialisation 3: nodes on the elastic catenary, then Newton on the statics."""
    cable = make_chain(n_elements)
    anchor, fairlead = ends()
    cable.fix_node(0, anchor)
    cable.fix_node(-1, fairlead)
    q0, _ = catenary_state(cable, anchor, fairlead)
    q, info = solve_static(cable, q0)
    return cable, q, info


def equilibrium_extended(n_elements: int, speed: float, step: float):
    """Initialisation 1: straight, fully extended (ends at -L/2, +L/2), both ends moved
    at ``speed`` (m/s) to -L/4 and +L/4, then held until at rest; Newton polish.
    Returns (cable, polished q, Newton info, q at rest before the polish)."""
    cable = make_chain(n_elements, relaxing=True)
    start_a, start_b = np.array([-LENGTH / 2, 0, 0.0]), np.array([LENGTH / 2, 0, 0.0])
    travel = (LENGTH - SPAN) / 2
    duration = travel / speed

    def end_motion(sign):
        def position(t):
            x = sign * (LENGTH / 2 - speed * min(max(t, 0.0), duration))
            return np.array([x, 0.0, 0.0])

        def velocity(t):
            return np.array([-sign * speed if 0.0 <= t < duration else 0.0, 0.0, 0.0])

        return PrescribedMotion(position, velocity, lambda t: np.zeros(3))

    cable.prescribe_node(0, end_motion(-1.0))
    cable.prescribe_node(-1, end_motion(1.0))
    q0 = cable.straight_state(start_a, start_b)
    # a straight line at zero tension has no transverse stiffness: give it a 1e-4 stretch
    q0.reshape(-1, 6)[:, 3:] *= 1.0 + 1e-4
    # the release of the straight chain is a snap: resolve its first seconds finely
    sim = CableSimulation(cable, q0, step=0.01, rho_inf=0.0, tol=1e-6, output_every=10)
    sim.advance(10.0)
    sim.step = step
    sim.advance(duration + 60.0)
    return _polish(n_elements, sim.state.q) + (sim.state.q.copy(),)


def equilibrium_compressed(n_elements: int, step: float, duration: float):
    """Initialisation 2: ends at their final positions, nodes equidistant on the 50 m chord
    (the cable compressed to half its length), released without compression stiffness
    until at rest; Newton polish.  Returns (cable, polished q, Newton info, q at rest
    before the polish)."""
    cable = make_chain(n_elements, relaxing=True, no_compression=True)
    anchor, fairlead = ends()
    cable.fix_node(0, anchor)
    cable.fix_node(-1, fairlead)
    q0 = cable.straight_state(anchor, fairlead)
    # break the symmetry of the straight state so the chain falls downwards
    s = cable.arc_length / LENGTH
    q0.reshape(-1, 6)[:, 2] -= 1e-3 * np.sin(np.pi * s)
    sim = CableSimulation(cable, q0, step=step, rho_inf=0.0, tol=1e-6, output_every=10)
    sim.advance(duration)
    return _polish(n_elements, sim.state.q) + (sim.state.q.copy(),)


def _polish(n_elements, q):
    cable = make_chain(n_elements)
    anchor, fairlead = ends()
    cable.fix_node(0, anchor)
    cable.fix_node(-1, fairlead)
    q, info = solve_static(cable, q)
    return cable, q, info


def layout_error(cable, q, reference_cable, reference_q, n_stations):
    """Eq. V.18: mean distance (m) between two layouts at n_stations + 1 equidistant
    unstretched arc lengths, positions from the ANCF shape functions."""
    s = np.linspace(0.0, LENGTH, n_stations + 1)
    return float(np.mean(np.linalg.norm(cable.evaluate(q, s) - reference_cable.evaluate(reference_q, s), axis=1)))


@validation_case("hanging-chain", "Thesis V.5.2: ANCF hanging chain static convergence")
def hanging_chain(ctx: ValidationContext) -> dict[str, Metric]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    finest = 256 if ctx.quick else 1024
    counts = [4, 8, 16, 32, 64, 100, 128] if ctx.quick else [4, 8, 16, 32, 64, 100, 128, 256, 512]
    ref_cable, ref_q, _ = equilibrium_catenary(finest)
    errors, tensions, timings = [], [], []
    for n in counts:
        t0 = time.perf_counter()
        cable, q, info = equilibrium_catenary(n)
        timings.append(time.perf_counter() - t0)
        errors.append(layout_error(cable, q, ref_cable, ref_q, finest) / LENGTH)
        r, _ = cable.assemble(q, np.zeros_like(q), np.zeros_like(q), 0.0, jacobian=False)
        tensions.append(float(np.linalg.norm(cable.end_force(r, -1))))
    errors = np.array(errors)
    counts_arr = np.array(counts, dtype=float)
    fit = errors > 0
    order = float(-np.polyfit(np.log(counts_arr[fit]), np.log(errors[fit]), 1)[0])
    i100 = counts.index(100)
    sol = solve_line(SPAN, 0.0, [Segment(LENGTH, MASS_PER_LENGTH * GRAVITY, EA)], seabed=False)
    top_ref = sol.fairlead_tension_magnitude
    top_err = abs(tensions[i100] - top_ref) / top_ref

    # the three initialisations, compared after reaching rest
    n_init = 32 if ctx.quick else 100
    speed = 0.25 if ctx.quick else 0.01
    c3, q3, _ = equilibrium_catenary(n_init)
    c1, q1, _, q1_rest = equilibrium_extended(n_init, speed=speed, step=0.5 if ctx.quick else 1.0)
    c2, q2, _, q2_rest = equilibrium_compressed(n_init, step=0.05, duration=60.0)
    # before the Newton polish: what the dynamic initialisations reach on their own (the
    # thesis's comparison); after it: the same static equations, so the same equilibrium
    raw_diffs = (layout_error(c1, q1_rest, c3, q3, n_init) / LENGTH,
                 layout_error(c2, q2_rest, c3, q3, n_init) / LENGTH,
                 layout_error(c1, q1_rest, c2, q2_rest, n_init) / LENGTH)
    raw_diff = max(raw_diffs)
    init_diff = max(layout_error(c1, q1, c3, q3, n_init), layout_error(c2, q2, c3, q3, n_init)) / LENGTH

    with open(ctx.out_dir / "convergence.csv", "w") as fh:
        fh.write("n_elements,layout_error_over_L,top_tension_N,solve_s\n")
        for n, e, t, w in zip(counts, errors, tensions, timings):
            fh.write(f"{n},{e:.6e},{t:.9g},{w:.4f}\n")
    fig, ax = plt.subplots(1, 2, figsize=(10, 4))
    ax[0].loglog(counts, errors, "o-", label=f"moorfsi ANCF (fitted order {order:.2f})")
    ax[0].axhline(1e-6, color="k", ls=":", label="thesis: < 1e-6 at n_E = 100")
    ax[0].set_xlabel("n_E")
    ax[0].set_ylabel("|r|_2 / L")
    ax[0].legend()
    for n in [4, 8, 16, 32]:
        cable, q, _ = equilibrium_catenary(n)
        p = cable.evaluate(q, np.linspace(0, LENGTH, 200))
        ax[1].plot(p[:, 0], p[:, 2], label=f"n_E = {n}")
    ax[1].set_xlabel("x (m)")
    ax[1].set_ylabel("z (m)")
    ax[1].legend()
    fig.tight_layout()
    fig.savefig(ctx.out_dir / "hanging_chain.png", dpi=120)
    plt.close(fig)

    ctx.note(f"Chain: L = {LENGTH} m, span {SPAN} m, m = {MASS_PER_LENGTH:.3f} kg/m, w = "
             f"{MASS_PER_LENGTH * GRAVITY:.4f} N/m, EA = {EA:.3g} N (1.01e8 d0^2 read in kN; the "
             f"literal 1.01e4 N is a 10 % stretch, not a chain), EI = 0, engineering strain. "
             f"Finest cable n_E = {finest}; stations every L/{finest}.")
    ctx.note(f"Initialisations at n_E = {n_init}: (1) fully extended, ends moved at {speed} m/s "
             f"to +-L/4, (2) compressed to the 50 m chord and released (no compression stiffness), "
             f"(3) on the catenary. (1) and (2) are brought to rest dynamically (generalised-alpha, "
             f"rho_inf = 0, mass-proportional damping 1/s and material damping 1e-3 EA s, both vanishing at rest) and polished by the static Newton; "
             f"layout differences before the polish: (1)-(3) {raw_diffs[0]:.3e} L, (2)-(3) "
             f"{raw_diffs[1]:.3e} L, (1)-(2) {raw_diffs[2]:.3e} L; after it (the same static "
             f"equations from three starts) {init_diff:.3e} L.")
    ctx.note(f"Top tension at n_E = 100: {tensions[i100]:.6f} N; elastic catenary {top_ref:.6f} N.")
    return {
        "layout_error_over_L_100": Metric(value=float(errors[i100]), reference=1e-6, source="thesis V.5.2 (Fig. V.29)",
                                          goal="< 1e-6", met=bool(errors[i100] < 1e-6)),
        "convergence_order": Metric(value=order, reference=4.0,
                                    source="cubic Hermite elements: O(h^4) positions (the thesis's "
                                           "Chrono cable reports order 1, V.5.2)",
                                    goal=">= 3.5", met=bool(order >= 3.5)),
        "top_tension_rel_error": Metric(value=float(top_err), reference=0.0,
                                        source="moorfsi.mooring.catenary elastic catenary",
                                        goal="< 1e-4", met=bool(top_err < 1e-4)),
        "initialisations_layout_diff_over_L": Metric(value=float(init_diff), reference=0.0,
                                                     source="after the Newton polish: one static "
                                                            "equilibrium from three starts (uniqueness check)",
                                                     goal="< 1e-6", met=bool(init_diff < 1e-6)),
        "initialisations_layout_diff_before_polish_over_L": Metric(
            value=float(raw_diff), reference=0.0,
            source="thesis V.5.2: the three initialisations give identical results (at rest, "
                   "before any static solve)",
            goal="< 1e-6 (the thesis's accuracy at n_E >= 100)", met=bool(raw_diff < 1e-6)),
        "top_tension_N": Metric(value=tensions[i100], reference=top_ref, source="elastic catenary", unit="N"),
    }
