"""Mooring statics validation: thesis Table V.8, SWMTF (V.5.1) and OC4 1:50 pretensions."""

from __future__ import annotations

import csv
import json
import math

import numpy as np

from moorfsi.constants import FRESH_WATER_DENSITY, GRAVITY
from moorfsi.io.results import pyplot, write_csv
from moorfsi.mooring.catenary import Segment, solve_line
from moorfsi.mooring.system import MooredLine, MooringSystem
from moorfsi.validation.registry import Metric, ValidationContext, validation_case


def read_reference_csv(ctx: ValidationContext, filename: str) -> list[dict]:
    """Rows of a reference CSV (comment lines start with #) as dicts of floats/strings."""
    with open(ctx.reference_path(filename)) as handle:
        lines = [line for line in handle if not line.startswith("#")]
    rows = []
    for row in csv.DictReader(lines):
        parsed = {}
        for key, value in row.items():
            try:
                parsed[key] = float(value)
            except ValueError:
                parsed[key] = value
        rows.append(parsed)
    return rows


# --- Table V.8 -------------------------------------------------------------------------
JOHANNING_LINE = dict(length=6.980, weight=1.036, EA=560e3)  # Table V.7: m, N/m, N
JOHANNING_HEIGHT = 2.651  # m, fairlead above the anchor


@validation_case("pretension-tableV8",
                 "Thesis Table V.8: static pretension and lifted fraction of the Johanning "
                 "chain at nine fairlead offsets")
def pretension_table_v8(ctx: ValidationContext) -> dict[str, Metric]:
    rows = read_reference_csv(ctx, "mooring_damping_tableV8.csv")
    segment = Segment(**JOHANNING_LINE)
    table = []
    for row in rows:
        sol = solve_line(row["X0_m"], JOHANNING_HEIGHT, [segment])
        lifted_fraction = 1.0 - sol.grounded_length / segment.length
        table.append([int(row["case"]), row["X0_m"], sol.fairlead_tension_magnitude,
                      row["TA0_num_N"], row["TA0_exp_N"], lifted_fraction, row["Ls_over_L"],
                      sol.configuration])
    write_csv(ctx.out_dir / "pretension_tableV8.csv",
              ["case", "X0_m", "TA0_moorfsi_N", "TA0_thesis_num_N", "TA0_exp_N",
               "Ls_over_L_moorfsi", "Ls_over_L_thesis", "configuration"], table)
    rel_errors = [abs(r[2] - r[3]) / r[3] for r in table]
    ls_errors = [abs(r[5] - r[6]) for r in table]
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(6, 4))
    x0 = np.linspace(5.4, 6.45, 200)
    tension = [solve_line(x, JOHANNING_HEIGHT, [segment]).fairlead_tension_magnitude for x in x0]
    ax.plot(x0, tension, label="moorfsi catenary")
    ax.plot([r[1] for r in table], [r[3] for r in table], "o", label="thesis numerical")
    ax.plot([r[1] for r in table], [r[4] for r in table], "s", mfc="none", label="experiment")
    ax.set_xlabel("X0: anchor-fairlead horizontal distance (m)")
    ax.set_ylabel("fairlead tension (N)")
    ax.legend()
    fig.tight_layout()
    fig.savefig(ctx.out_dir / "pretension_tableV8.png", dpi=110)
    plt.close(fig)
    ctx.note("Elastic catenary, w0 = 1.036 N/m, EA = 560 kN, L = 6.980 m, h = 2.651 m, no "
             "seabed friction. Cases 14-16 are fully lifted (Ls/L = 1). Per-case values in "
             "pretension_tableV8.csv.")
    worst = int(np.argmax(rel_errors))
    return {
        "max_rel_error_TA0": Metric(max(rel_errors), 0.01, "thesis Table V.8, TA0_num",
                                    "<= 0.01", max(rel_errors) <= 0.01),
        "max_error_Ls_over_L": Metric(max(ls_errors), 0.01, "thesis Table V.8, Ls/L",
                                      "<= 0.01", max(ls_errors) <= 0.01),
        "worst_case": Metric(table[worst][0], None, "case number with the largest TA0 error"),
    }


# --- SWMTF (V.5.1) ----------------------------------------------------------------------
SWMTF_DEPTH = 5.95  # m
SWMTF_HEIGHT = 5.486  # m, fairlead above anchor at equilibrium
SWMTF_ANCHOR_RADIUS = 7.083  # m
SWMTF_FAIRLEAD_RADIUS = 0.142  # m


def swmtf_segments(ctx: ValidationContext, order: str = "fairlead-first") -> list[Segment]:
    """Segments of one SWMTF line, anchor -> fairlead.

    Table V.6 does not state the order.  ``fairlead-first`` reads segment 1 (short 8 mm
    chain) as the riser at the buoy and segment 4 (5.672 m chain) as the ground chain at
    the anchor, the usual buoy-chain / rope / ground-chain layout of the SWMTF; w0 is
    printed in kg/m and called submerged weight, so weight = w0 * g.
    """
    rows = read_reference_csv(ctx, "swmtf_segments_tableV6.csv")
    segments = [Segment(r["L_m"], r["w0_kg_per_m"] * GRAVITY, r["EA0_kN"] * 1e3) for r in rows]
    return segments[::-1] if order == "fairlead-first" else segments


def swmtf_system(segments) -> MooringSystem:
    lines = []
    for k, angle in enumerate((180.0, 60.0, -60.0)):  # line 1 at -x
        c, s = math.cos(math.radians(angle)), math.sin(math.radians(angle))
        anchor = [SWMTF_ANCHOR_RADIUS * c, SWMTF_ANCHOR_RADIUS * s, -SWMTF_DEPTH]
        fairlead = [SWMTF_FAIRLEAD_RADIUS * c, SWMTF_FAIRLEAD_RADIUS * s,
                    -SWMTF_DEPTH + SWMTF_HEIGHT]
        lines.append(MooredLine(str(k + 1), anchor, fairlead, segments))
    return MooringSystem(lines, depth=SWMTF_DEPTH)


@validation_case("swmtf-statics",
                 "Thesis V.5.1: SWMTF 1:5 buoy, three four-segment lines; fairlead tension and "
                 "grounded length against surge offset -1..1 m every 1 cm")
def swmtf_statics(ctx: ValidationContext) -> dict[str, Metric]:
    step = 0.05 if ctx.quick else 0.01
    offsets = np.round(np.arange(-1.0, 1.0 + step / 2, step), 10)
    results = {}
    for order in ("fairlead-first", "anchor-first"):
        system = swmtf_system(swmtf_segments(ctx, order))
        rows = []
        for offset in offsets:
            states = system.loads([offset, 0, 0, 0, 0, 0]).lines
            rows.append([float(offset)] + [s.fairlead_tension for s in states]
                        + [s.solution.grounded_length for s in states])
        results[order] = np.array(rows)
    main = results["fairlead-first"]
    header = ["surge_m", "tension_line1_N", "tension_line2_N", "tension_line3_N",
              "grounded_line1_m", "grounded_line2_m", "grounded_line3_m"]
    write_csv(ctx.out_dir / "swmtf_statics.csv", header, main.tolist())
    write_csv(ctx.out_dir / "swmtf_statics_anchor_first_order.csv", header,
              results["anchor-first"].tolist())
    plt = pyplot()
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4.2))
    ax1.plot(main[:, 0], main[:, 1], label="line 1")
    ax1.plot(main[:, 0], main[:, 2], "--", label="lines 2 & 3")
    alt = results["anchor-first"]
    ax1.plot(alt[:, 0], alt[:, 1], ":", color="gray", label="line 1, reversed segment order")
    ax1.set_xlabel("surge offset X (m)")
    ax1.set_ylabel("fairlead tension (N)")
    ax1.legend()
    ax2.plot(main[:, 0], main[:, 4], label="line 1")
    ax2.plot(main[:, 0], main[:, 5], "--", label="lines 2 & 3")
    ax2.set_xlabel("surge offset X (m)")
    ax2.set_ylabel("length on the seabed (m)")
    ax2.legend()
    fig.suptitle("SWMTF quasi-statics (thesis V.5.1)")
    fig.tight_layout()
    fig.savefig(ctx.out_dir / "swmtf_statics.png", dpi=110)
    plt.close(fig)
    at_zero = main[np.argmin(np.abs(main[:, 0]))]
    symmetric = float(np.max(np.abs(main[:, 2] - main[:, 3])))
    monotone = bool(np.all(np.diff(main[:, 1]) > 0) and np.all(np.diff(main[:, 2]) < 0))
    ctx.note("Segment order: Table V.6 does not state it. We read segment 1 (0.259 m, 8 mm "
             "chain) as the riser at the buoy and segment 4 (5.672 m chain) as the ground "
             "chain at the anchor, so the line from the anchor is 4, 3, 2, 1. w0 (printed in "
             "kg/m, called the submerged weight) times g gives the weight in N/m. Line 1's "
             "anchor is at -x, so positive surge loads it. The experimental and OrcaFlex data "
             "of [65] are not available to us (the thesis digitised them), so the thesis's "
             "error norms (0.107 and 0.164) cannot be recomputed; the reversed-order curve "
             "shows how much the unstated order matters.")
    return {
        "pretension_line1_N": Metric(float(at_zero[1]), None,
                                     "thesis V.5.1 (experimental pretension not tabulated)"),
        "pretension_line1_reversed_order_N": Metric(
            float(results["anchor-first"][np.argmin(np.abs(offsets)), 1]), None,
            "same with Table V.6 read anchor-first"),
        "grounded_length_line1_at_zero_m": Metric(float(at_zero[4])),
        "symmetry_lines_2_3_max_diff_N": Metric(symmetric, 0.0, "mirror symmetry of the layout",
                                                "< 1e-9 N", symmetric < 1e-9),
        "monotone_tension": Metric(monotone, True, "line 1 stiffens, lines 2-3 slacken with X",
                                   "monotone", monotone),
        "points": Metric(len(offsets)),
    }


# --- OC4-DeepCwind 1:50 pretension ------------------------------------------------------
def oc4_line(ctx: ValidationContext, length: float | None = None):
    data = json.loads(ctx.reference_path("oc4_deepcwind_1to50.json").read_text())
    m = data["mooring"]
    water_density = FRESH_WATER_DENSITY  # thesis Table V.2 default
    weight = (m["linear_density_kg_per_m"]
              - water_density * math.pi * (m["equivalent_diameter_mm"] * 1e-3) ** 2 / 4) * GRAVITY
    span_x = m["anchor_radius_m"] - m["fairlead_radius_m"]
    span_z = m["anchor_depth_m"] - m["fairlead_depth_m"]
    return data, span_x, span_z, Segment(length or m["length_m"], weight, m["EA_N"])


@validation_case("oc4-pretension",
                 "Thesis V.6: OC4-DeepCwind 1:50 line pretension with L = 16.710 m, and the "
                 "adjusted lengths matching the measured pretensions")
def oc4_pretension(ctx: ValidationContext) -> dict[str, Metric]:
    data, span_x, span_z, segment = oc4_line(ctx)
    pretension = solve_line(span_x, span_z, [segment]).fairlead_tension_magnitude
    reference = data["pretension"]["quasi_static_with_L_16.710_N"]
    metrics = {"pretension_N": Metric(pretension, reference, "thesis V.6 (quasi-statics)",
                                      "within 1 %", abs(pretension / reference - 1) <= 0.01,
                                      unit="N")}
    rows = []
    for line, measured in data["pretension"]["measured_N"].items():
        thesis_length = data["pretension"]["adjusted_lengths_m"][line]
        ours = solve_line(span_x, span_z, [Segment(thesis_length, segment.weight,
                                                   segment.EA)]).fairlead_tension_magnitude
        # our own length for the measured pretension: bisection on L (tension falls with L)
        lo, hi = 16.5, 16.9
        for _ in range(80):
            mid = 0.5 * (lo + hi)
            t = solve_line(span_x, span_z, [Segment(mid, segment.weight, segment.EA)])
            lo, hi = (mid, hi) if t.fairlead_tension_magnitude > measured else (lo, mid)
        our_length = 0.5 * (lo + hi)
        rows.append([line, thesis_length, ours, measured, our_length])
        metrics[f"pretension_{line}_adjusted_length_N"] = Metric(
            ours, measured, "thesis V.6 measured pretension at the thesis's adjusted length",
            "within 1 %", abs(ours / measured - 1) <= 0.01, unit="N")
        metrics[f"length_for_measured_{line}_m"] = Metric(
            our_length, thesis_length, "thesis V.6 adjusted length", "within 0.01 m",
            abs(our_length - thesis_length) <= 0.01, unit="m")
    write_csv(ctx.out_dir / "oc4_pretension.csv",
              ["line", "thesis_adjusted_length_m", "moorfsi_tension_at_that_length_N",
               "measured_pretension_N", "moorfsi_length_for_measured_m"], rows)
    ctx.note(f"Submerged weight {segment.weight:.5f} N/m from 0.0466 kg/m and the 2.675 mm "
             "volume-equivalent diameter in water of 998.2 kg/m^3 (thesis Table V.2); "
             f"horizontal span {span_x:.3f} m, height {span_z:.3f} m, EA 6029 N, no friction.")
    return metrics
