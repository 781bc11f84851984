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

``added-mass-pair`` (beyond the thesis, its VI.3 limitation): two circles of radius 0.5 m
side by side, gaps 0.25-4 D, the coupled 12 x 12 matrix of the PDE (in a 100 m box)
against an independent multipole solution of 2D potential flow in unbounded fluid
(``multipole_added_mass``: 40 circular harmonics per body, least squares at 256 points
per circle; exact for one circle, rho pi a^2, and matching the far-field mutual term
-2 pi rho a^4 / d^2).  The error is normalised by the single-circle value rho pi a^2 (the
mutual terms vanish as the gap grows).

Each domain of the square is solved on a ladder of wall element sizes h = D/20 ... (graded ~10 % per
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

from moorfsi.validation._plots import finish_figure  # noqa: E402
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


def multipole_added_mass(radius: float, centres, density: float = DENSITY, terms: int = 40,
                         points: int = 256) -> np.ndarray:
    """Translational added mass of circles of one ``radius`` (m) at ``centres`` ((x, z), m)
    in unbounded 2D potential flow: a (2N, 2N) matrix over (body, x or z) in kg per metre.

    Each body's complex potential is sum_n alpha_n (a / (z - c))^n; the wall condition
    d phi / dn = U . n on every circle is met by least squares at ``points`` points per
    circle, and A_(k i),(l j) = -rho int_k phi_(l j) n_i ds (n out of the body).
    """
    centres = [complex(*centre) for centre in centres]
    angles = 2 * np.pi * (np.arange(points) + 0.5) / points
    normals = np.exp(1j * angles)
    walls = [centre + radius * normals for centre in centres]
    powers = np.arange(1, terms + 1)

    def basis(z, centre):
        distance = (z - centre)[:, None]
        potential = (radius / distance) ** powers
        return potential, -powers * potential / distance      # w and dw/dz

    # unknowns per body: Re alpha_n, Im alpha_n;  Re((p + i q) g) = p Re g - q Im g
    def normal_derivatives(k):
        blocks = []
        for centre in centres:
            derivative = basis(walls[k], centre)[1] * normals[:, None]
            blocks.append(np.hstack([derivative.real, -derivative.imag]))
        return np.hstack(blocks)
    system = np.vstack([normal_derivatives(k) for k in range(len(centres))])
    size = 2 * len(centres)
    added = np.zeros((size, size))
    arc = radius * 2 * np.pi / points
    for l in range(len(centres)):
        for j, direction in enumerate((1.0, 1j)):
            rhs = np.concatenate([np.real(np.conj(direction) * normals) if k == l else np.zeros(points)
                                  for k in range(len(centres))])
            coefficients = np.linalg.lstsq(system, rhs, rcond=None)[0].reshape(len(centres), 2, terms)
            alphas = coefficients[:, 0] + 1j * coefficients[:, 1]
            for k in range(len(centres)):
                potential = sum(np.real(basis(walls[k], centres[m])[0] @ alphas[m])
                                for m in range(len(centres)))
                for i, component in enumerate((normals.real, normals.imag)):
                    added[2 * k + i, 2 * l + j] = -density * np.sum(potential * component) * arc
    return added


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


PAIR_RADIUS = 0.5       # m
PAIR_BOX = 100.0        # m


def pair_added_mass_fe(gap: float, h_wall: float) -> np.ndarray:
    """The PDE's coupled 12 x 12 matrix of two circles ``gap`` (m) apart in a 100 m box."""
    from moorfsi.fluid.addedmass import AddedMassBody, AddedMassSolver
    from moorfsi.fluid.body_mesh import BodyWall, Circle, box_domain_with_bodies

    x0 = PAIR_RADIUS + gap / 2
    half = PAIR_BOX / 2
    mesh = box_domain_with_bodies((-half, -half), (half, half),
                                  [BodyWall(Circle((-x0, 0.0), PAIR_RADIUS), "left_body", h_wall),
                                   BodyWall(Circle((x0, 0.0), PAIR_RADIUS), "right_body", h_wall)],
                                  h_far=PAIR_BOX / 5, grading=0.1)
    mesh.Curve(3)
    solver = AddedMassSolver(mesh, [AddedMassBody("left_body", (-x0, 0.0)),
                                    AddedMassBody("right_body", (x0, 0.0))])
    return solver.matrix(DENSITY)


@validation_case("added-mass-pair", "Beyond the thesis (VI.3): the coupled added mass of two "
                 "circles side by side from the PDE, against a multipole potential-flow solution")
def added_mass_pair(ctx: ValidationContext) -> dict[str, Metric]:
    diameter = 2 * PAIR_RADIUS
    gaps = [0.25 * diameter, 1.0 * diameter] if ctx.quick else [0.1 * diameter, 0.25 * diameter,
                                                               0.5 * diameter, 1.0 * diameter, 4.0 * diameter]
    h_wall = PAIR_RADIUS / (16 if ctx.quick else 32)
    single = DENSITY * math.pi * PAIR_RADIUS ** 2
    planar = [0, 2, 6, 8]                 # surge, heave of the left body, then the right
    rows, worst = [], 0.0
    for gap in gaps:
        x0 = PAIR_RADIUS + gap / 2
        ours = pair_added_mass_fe(gap, h_wall)[np.ix_(planar, planar)]
        reference = multipole_added_mass(PAIR_RADIUS, [(-x0, 0.0), (x0, 0.0)])
        error = float(np.max(np.abs(ours - reference)) / single)
        worst = max(worst, error)
        rows.append({"gap_m": gap, "self_surge_kg": ours[0, 0], "self_surge_reference_kg": reference[0, 0],
                     "mutual_surge_kg": ours[0, 2], "mutual_surge_reference_kg": reference[0, 2],
                     "self_heave_kg": ours[1, 1], "self_heave_reference_kg": reference[1, 1],
                     "mutual_heave_kg": ours[1, 3], "mutual_heave_reference_kg": reference[1, 3],
                     "max_error_over_single": error})
    with open(ctx.out_dir / "added_mass_pair.csv", "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    figure, axis = plt.subplots(figsize=(6, 4))
    g = [r["gap_m"] / diameter for r in rows]
    for key, label in (("self_surge", "own, surge"), ("mutual_surge", "mutual, surge"),
                       ("mutual_heave", "mutual, heave")):
        axis.plot(g, [r[f"{key}_kg"] / single for r in rows], "o", label=f"{label}: PDE")
        axis.plot(g, [r[f"{key}_reference_kg"] / single for r in rows], "-", label=f"{label}: multipole")
    axis.set_xscale("log")
    axis.set_xlabel("gap / D")
    axis.set_ylabel("A / (rho pi a^2)")
    axis.set_title("Two circles: coupled added mass")
    finish_figure(figure, axis, ctx.out_dir / "added_mass_pair.png", legend_size=7)
    return {
        "coupled_rel_error_max": Metric(
            worst, reference=0.0, source="multipole series of 2D potential flow (unbounded fluid); "
            "error over rho pi a^2, all gaps, own and mutual surge and heave terms",
            goal="<= 1 % (the issue's goal for the single-body added mass)", met=worst <= 0.01),
        "own_surge_excess_closest": Metric(
            rows[0]["self_surge_kg"] / single - 1, reference=rows[0]["self_surge_reference_kg"] / single - 1,
            source="how much the neighbour raises a body's own added mass at the smallest gap (multipole)",
            goal="reported"),
        "own_surge_excess_widest": Metric(
            rows[-1]["self_surge_kg"] / single - 1, reference=rows[-1]["self_surge_reference_kg"] / single - 1,
            source="the same at the widest gap: tends to the single body (0)", goal="reported"),
    }
