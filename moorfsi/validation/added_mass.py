"""Added mass from the pressure-differential PDE (issue 15 item 2; thesis V.3.2).

``added-mass-square``: a square of side D = 1 m, rho = 1000 kg/m^3, single phase, the PDE
solved for the three in-plane DOFs (moorfsi.fluid.addedmass).  The thesis's names are kept
for the metrics: A22 is its "sway" (our surge, along x in the x-z plane), A33 heave, A44
its "roll" (our pitch, the in-plane rotation).

Two domains, because they answer two questions:
- the thesis's 10 m x 10 m tank (walls at 4.5 D from the body): our value beside the
  thesis's finest 1213.641 kg / 45.232 kg m^2 (the same quantity, same tank);
- an "open" box of 160 m (80 D from the body to a wall), graded so it costs little more, to compare with
  Newman's unbounded-fluid values 4.754 rho (D/2)^2 = 1188.5 kg and 0.725 rho (D/2)^4 =
  45.3125 kg m^2 (Newman 1977, as the thesis quotes them, four digits).  The walls of the
  10 m tank raise sway/heave by about 2 %, which is the thesis's "2.1 % error".

Each domain is solved on a ladder of wall element sizes h = D/20 ... (graded ~10 % per
element, Netgen grading 0.1, P2 pressure); the observed order of convergence comes from
three successive sizes (p = log2 of the ratio of successive differences), and a Richardson
extrapolation with that order is reported beside the finest value.
"""

from __future__ import annotations

import csv
import json
import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from moorfsi.validation.registry import Metric, ValidationContext, validation_case  # noqa: E402

DENSITY = 1000.0          # kg/m^3
SIDE = 1.0                # m
THESIS_TANK = 10.0        # m, thesis V.3.2
OPEN_TANK = 160.0         # m: the walls' effect on A22 is below 1e-4 there (measured)
#: (thesis name, our DOF index pair) of the in-plane entries
ENTRIES = {"A22": (0, 0), "A33": (2, 2), "A44": (4, 4)}


def square_added_mass(tank_size: float, h_wall: float, order: int = 2) -> tuple[np.ndarray, int]:
    """The 6x6 added mass of the unit square at the centre of a closed square tank of side
    ``tank_size`` (m), wall element size ``h_wall`` (m); and the number of triangles."""
    from moorfsi.fluid.addedmass import AddedMassBody, AddedMassSolver
    from moorfsi.fluid.body_mesh import BodyWall, Rectangle, box_domain_with_bodies

    half = tank_size / 2
    mesh = box_domain_with_bodies((-half, -half), (half, half),
                                  [BodyWall(Rectangle((0.0, 0.0), SIDE, SIDE), h_wall=h_wall)],
                                  h_far=tank_size / 5, grading=0.1)
    solver = AddedMassSolver(mesh, [AddedMassBody("body", (0.0, 0.0))], order=order)
    return solver.matrix(DENSITY), mesh.ne


def observed_order(values: list[float]) -> float:
    """Order p from three values at h, h/2, h/4: p = log2((v1 - v0)/(v2 - v1))."""
    first, second = values[-2] - values[-3], values[-1] - values[-2]
    if first == 0 or second == 0 or first * second < 0:
        return float("nan")
    return math.log2(first / second)


def richardson(values: list[float], order: float) -> float:
    """The limit h -> 0 from the two finest values and the order p."""
    if not math.isfinite(order):
        return float("nan")
    return values[-1] + (values[-1] - values[-2]) / (2 ** order - 1)


@validation_case("added-mass-square", "Thesis V.3.2: added mass of a 1 m square from the "
                 "pressure-differential PDE, against Newman (unbounded fluid) and the thesis "
                 "(its 10 m tank), with the convergence order")
def added_mass_square(ctx: ValidationContext) -> dict[str, Metric]:
    reference = json.loads(ctx.reference_path("added_mass_square_V32.json").read_text())
    newman = reference["analytical"]
    thesis = reference["thesis_finest"]
    divisions = [20, 40, 80] if ctx.quick else [20, 40, 80, 160, 320]
    sizes = [SIDE / k for k in divisions]

    rows, series = [], {}
    for tank in (THESIS_TANK, OPEN_TANK):
        for h in sizes:
            added, elements = square_added_mass(tank, h)
            row = {"tank_m": tank, "h_wall_m": h, "triangles": elements}
            row.update({name: float(added[i, j]) for name, (i, j) in ENTRIES.items()})
            row["A22_A33_coupling"] = float(added[0, 2])
            rows.append(row)
            for name in ENTRIES:
                series.setdefault((tank, name), []).append(row[name])
    with open(ctx.out_dir / "added_mass_square.csv", "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)

    metrics: dict[str, Metric] = {}
    goals = {"A22": 0.01, "A33": 0.01, "A44": 0.005}      # the goals
    for name, goal in goals.items():
        open_values = series[(OPEN_TANK, name)]
        error = abs(open_values[-1] / newman[f"{name}_kg" if name != "A44" else "A44_kgm2"] - 1)
        metrics[f"{name}_rel_error"] = Metric(
            error, reference=newman[f"{name}_kg" if name != "A44" else "A44_kgm2"],
            source="Newman (1977) via the thesis V.3.2, unbounded fluid; ours in a 160 m box, "
                   f"finest h = D/{divisions[-1]}",
            goal=f"<= {goal:.1%} (issue 15; the thesis reached 2.1 % / 0.2 %)",
            met=error <= goal)
    for name in ENTRIES:
        unit_key = f"{name}_kg" if name != "A44" else "A44_kgm2"
        open_values, tank_values = series[(OPEN_TANK, name)], series[(THESIS_TANK, name)]
        order = observed_order(open_values)
        metrics[f"{name}_order"] = Metric(
            order, reference=reference["thesis_convergence_order"]["roll" if name == "A44" else "sway_heave"],
            source="observed order of the three finest sizes (open box) vs the thesis's Fig. V.9",
            goal="reported (the square's corners limit it to about 4/3)")
        metrics[f"{name}_extrapolated"] = Metric(
            richardson(open_values, order), reference=newman[unit_key],
            source="Richardson extrapolation of the open box with the observed order, vs Newman",
            unit="kg" if name != "A44" else "kg m^2")
        metrics[f"{name}_thesis_tank"] = Metric(
            tank_values[-1], reference=thesis[unit_key],
            source="the thesis's 10 m tank: ours at the finest h vs the thesis's finest (Eq. V.7)",
            goal="reported", unit="kg" if name != "A44" else "kg m^2")
        metrics[f"{name}_tank_wall_effect"] = Metric(
            tank_values[-1] / open_values[-1] - 1,
            source="10 m tank over the 160 m box at the same h: the walls' share of the "
                   "thesis's difference from Newman", goal="reported")

    _plot(ctx, sizes, series, newman)
    ctx.note(
        "A22/A33/A44 are the thesis's sway/heave/roll: our surge, heave and pitch in the x-z "
        "plane.  The thesis compared its 10 m tank with Newman's unbounded-fluid value; the "
        f"tank's walls alone raise A22 by {metrics['A22_tank_wall_effect'].value:.2%} here, "
        "so the open-box values are the ones scored against Newman.")
    return metrics


def _plot(ctx: ValidationContext, sizes, series, newman) -> None:
    figure, axis = plt.subplots(figsize=(6, 4.5))
    for (tank, name), values in series.items():
        exact = newman[f"{name}_kg" if name != "A44" else "A44_kgm2"]
        errors = [abs(v / exact - 1) for v in values]
        axis.loglog(sizes, errors, "o-" if tank == OPEN_TANK else "s--",
                    label=f"{name}, {tank:g} m tank")
    axis.set_xlabel("wall element size h (m)")
    axis.set_ylabel("|A / A_Newman - 1|")
    axis.set_title("Added mass of a 1 m square (thesis V.3.2)")
    axis.grid(True, which="both", alpha=0.3)
    axis.legend(fontsize=8)
    figure.tight_layout()
    figure.savefig(ctx.out_dir / "added_mass_square.png", dpi=120)
    plt.close(figure)
