"""Mesh motion and mesh quality demonstrations of the thesis (IV.3.2.2, IV.3.3).

- ``monitor-mesh-A4`` (CASES.md A4, Fig. IV.7): the unit square, a structured grid of
  33 x 33 vertices (2048 triangles), moved by ``moorfsi.fluid.monitor_mesh.move_mesh``
  towards the ring monitor IV.61 with eps = 0.025, ten pseudo-steps of dt_s = 0.1.  The
  thesis shows the moved mesh only; its numbers here are measured against the monitor
  function's own targets (an area ratio of 1/eps = 40, areas proportional to f) and
  against the mesh-validity conditions (no inverted element, boundary vertices on the
  boundary).  The quick run is the same run (it takes well under a second).
- ``mesh-quality-A5`` (CASES.md A5, Fig. IV.8): the metrics of one triangle while its
  vertex (1, 0) moves about its ideal position; a figure, with identity checks of the
  metrics (values that hold by construction) named as such.
"""

from __future__ import annotations

import time

import numpy as np

from moorfsi.io.results import pyplot, write_csv
from moorfsi.validation.registry import Metric, ValidationContext, validation_case

#: CASES.md A4: 32 x 32 squares of two triangles, eps of IV.61, the pseudo-time step
A4_CELLS = 32
A4_EPS = 0.025
A4_TIME_STEP = 0.1


def a4_mesh():
    """The A4 mesh: unit square, 33 x 33 vertices, 2048 right triangles (NGSolve)."""
    from ngsolve.meshes import MakeStructured2DMesh

    return MakeStructured2DMesh(quads=False, nx=A4_CELLS, ny=A4_CELLS)


def a4_measures(mesh, motion, monitor) -> dict:
    """Numbers of a moved A4 mesh: element areas against the normalised targets
    f(centroid) x (total area / sum f(centroids)), quality, inverted elements, boundary."""
    from moorfsi.fluid import mesh_quality as mq

    vertices = motion.points[motion.elements]
    reference = motion.points0[motion.elements]
    areas = mq.element_volumes(vertices)
    centroids = vertices.mean(axis=1)
    f = monitor(mesh(centroids[:, 0], centroids[:, 1]))[:, 0]
    target = f * areas.sum() / f.sum()
    ratio = areas / target
    p1, p99 = np.quantile(areas, [0.01, 0.99])
    x, y = motion.points[:, 0], motion.points[:, 1]
    on_boundary = mq.boundary_vertices(motion.elements)
    x0, y0 = motion.points0[on_boundary, 0], motion.points0[on_boundary, 1]
    side_x, side_y = np.isclose(x0, 0) | np.isclose(x0, 1), np.isclose(y0, 0) | np.isclose(y0, 1)
    drift = max(np.abs(x[on_boundary][side_x] - x0[side_x]).max(initial=0.0),
                np.abs(y[on_boundary][side_y] - y0[side_y]).max(initial=0.0))
    return {
        "areas": areas, "target": target, "centroids": centroids, "f": f,
        "area_ratio": float(areas.max() / areas.min()),
        "area_ratio_p1_p99": float(p99 / p1),
        "correlation": float(np.corrcoef(areas, target)[0, 1]),
        "log_correlation": float(np.corrcoef(np.log(areas), np.log(target))[0, 1]),
        "area_over_target_p5_p50_p95": [float(v) for v in np.quantile(ratio, [0.05, 0.5, 0.95])],
        "inverted": mq.count_inverted(vertices, reference),
        "min_mean_ratio": float(np.min(1.0 / mq.distortion(vertices))),
        "min_mean_ratio_initial": float(np.min(1.0 / mq.distortion(reference))),
        "max_imr_vs_initial": float(np.max(mq.inverse_mean_ratio(vertices, reference))),
        "total_area": float(areas.sum()),
        "boundary_normal_drift": float(drift),
        "inside_square": bool(np.all((x >= 0) & (x <= 1) & (y >= 0) & (y <= 1))),
    }


def run_a4(time_step: float = A4_TIME_STEP, eps: float = A4_EPS) -> tuple:
    """(mesh, motion, monitor, measures, seconds of ``move_mesh``) of case A4."""
    import ngsolve

    from moorfsi.fluid.monitor_mesh import move_mesh, ring_monitor

    ngsolve.SetNumThreads(1)
    mesh = a4_mesh()
    monitor = ring_monitor(eps)
    start = time.perf_counter()
    motion = move_mesh(mesh, monitor, time_step=time_step)
    seconds = time.perf_counter() - start
    return mesh, motion, monitor, a4_measures(mesh, motion, monitor), seconds


def plot_a4(path, motion, measures, eps: float = A4_EPS) -> None:
    """Initial and moved mesh (Fig. IV.7), and element area against the target."""
    plt = pyplot()
    fig, axes = plt.subplots(1, 3, figsize=(17, 5.8))
    circle = np.linspace(0.0, 2 * np.pi, 400)
    for ax, points, title in ((axes[0], motion.points0, "initial mesh (t_s = 0)"),
                              (axes[1], motion.points, "moved mesh (t_s = 1)")):
        ax.triplot(points[:, 0], points[:, 1], motion.elements, color="k", lw=0.35)
        ax.plot(0.5 + 0.25 * np.cos(circle), 0.5 + 0.25 * np.sin(circle), "C0-", lw=0.6,
                label="r = 0.25 (f = eps)")
        ax.set_aspect("equal")
        ax.set_xlim(0, 1)
        ax.set_ylim(0, 1)
        ax.set_title(f"{title}, {len(motion.elements)} triangles")
    axes[1].legend(loc="upper right", fontsize=8)
    ax = axes[2]
    ax.loglog(measures["target"], measures["areas"], ".", ms=2.5, alpha=0.6)
    line = np.array([measures["target"].min(), measures["target"].max()])
    ax.loglog(line, line, "k-", lw=0.8, label="area = target")
    ax.set_xlabel("target area f(centroid) x |Omega| / sum f")
    ax.set_ylabel("achieved element area")
    ax.set_title(f"area ratio: max/min {measures['area_ratio']:.0f}, 1st-99th percentile "
                 f"{measures['area_ratio_p1_p99']:.1f}\n(the monitor's target 1/eps = {1 / eps:.0f})")
    ax.legend()
    fig.suptitle(f"Monitor-function mesh motion (IV.45-60), ring monitor IV.61, eps = {eps}, "
                 f"dt_s = {A4_TIME_STEP}")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


@validation_case("monitor-mesh-A4", "Monitor-function mesh motion on the unit square (thesis "
                 "A4, Fig. IV.7): area ratio against 1/eps = 40, areas against the monitor, "
                 "no inverted element")
def monitor_mesh_a4(ctx: ValidationContext) -> dict[str, Metric]:
    mesh, motion, monitor, m, seconds = run_a4()
    fine = run_a4(time_step=0.02)[3]
    plot_a4(ctx.out_dir / "monitor_mesh_A4.png", motion, m)
    write_csv(ctx.out_dir / "elements.csv", ["centroid_x", "centroid_y", "f", "target_area", "area"],
              np.column_stack([m["centroids"], m["f"], m["target"], m["areas"]]).tolist())
    write_csv(ctx.out_dir / "vertices.csv", ["x0", "y0", "x", "y"],
              np.column_stack([motion.points0, motion.points]).tolist())
    target_ratio = 1.0 / A4_EPS
    own = "the monitor IV.61's own target (1/eps); the thesis gives only Fig. IV.7"
    ctx.note(
        f"{len(motion.points0)} vertices, {len(motion.elements)} triangles, ten explicit "
        f"Euler pseudo-steps (dt_s = {A4_TIME_STEP}), nodal area function (IV.48), "
        f"area-weighted gradient recovery (IV.57), w from the pure-Neumann problem with "
        f"int w = 0 (Lagrange multiplier).  move_mesh took {seconds:.2f} s (one thread).  "
        "The thesis reports no number for this case (Fig. IV.7, 'virtually the same' as its "
        "ref [61]), so every reference here is the monitor function's own target or a "
        "validity condition.  The max/min area ratio is set by a few sliver triangles on "
        "the inside of the ring along the grid's diagonal (where two vertex rows nearly "
        "merge); it depends on the pseudo-time step (max/min "
        f"{m['area_ratio']:.0f} at dt_s = 0.1, {fine['area_ratio']:.0f} at dt_s = 0.02), "
        "while the 1st-99th percentile ratio, the bulk of the mesh, is "
        f"{m['area_ratio_p1_p99']:.1f} against 40 (46.9 at dt_s = 0.005, so part of the "
        "match at dt_s = 0.1 is the pseudo-time error).  At dt_s = 0.1 the case is near "
        "tangling: a bonus quadrature order of 2 for f~ instead of 6 inverts four of those "
        "slivers.  Target areas: f at the element centroid "
        "scaled so that they add up to the square's area; the correlation is Pearson's of "
        "area and target (log-log: "
        f"{m['log_correlation']:.3f}).  The f = eps band (|r - 0.25| < 0.00625) is "
        "thinner than one initial element (1/32 = 0.031); the quadrature of f~ (bonus "
        "order 6) and its evaluation at the moved points carry it, and the elements that "
        "end up on the ring reach areas near the smallest target (the scatter plot).")
    p5, p50, p95 = m["area_over_target_p5_p50_p95"]
    return {
        "area_ratio_p1_p99": Metric(m["area_ratio_p1_p99"], reference=target_ratio, source=own,
                                    goal="within 40 +- 25 %",
                                    met=0.75 * target_ratio <= m["area_ratio_p1_p99"] <= 1.25 * target_ratio),
        "area_ratio_max_min": Metric(m["area_ratio"], reference=target_ratio, source=own + "; "
                                     "set by a few slivers, depends on dt_s (see notes)",
                                     goal="reported", met=None),
        "area_ratio_max_min_dt_0.02": Metric(fine["area_ratio"], reference=target_ratio, source=own,
                                             goal="reported (pseudo-time step sensitivity)", met=None),
        "correlation_area_target": Metric(m["correlation"], reference=1.0,
                                          source="areas proportional to f (IV.50)",
                                          goal="> 0.95", met=m["correlation"] > 0.95),
        "area_over_target_median": Metric(p50, reference=1.0, source="areas proportional to f (IV.50)",
                                          goal=f"reported (5th-95th percentile {p5:.2f}-{p95:.2f})",
                                          met=None),
        "inverted_elements": Metric(m["inverted"], reference=0, source="mesh validity",
                                    goal="0", met=m["inverted"] == 0),
        "boundary_normal_drift": Metric(m["boundary_normal_drift"], reference=0.0, unit="m",
                                        source="boundary vertices slide along the sides, corners fixed",
                                        goal="< 1e-12", met=m["boundary_normal_drift"] < 1e-12
                                        and m["inside_square"]),
        "total_area": Metric(m["total_area"], reference=1.0, unit="m^2",
                             source="identity check: the vertices stay in the square and the "
                                    "mesh untangled, so the areas add up to 1",
                             goal="abs(x - 1) < 1e-12", met=abs(m["total_area"] - 1.0) < 1e-12),
        "min_mean_ratio": Metric(m["min_mean_ratio"], reference=m["min_mean_ratio_initial"],
                                 source="the initial mesh (right isosceles triangles, sqrt(3)/2); "
                                        "1 / beta_E of IV.62, 1 = equilateral",
                                 goal="reported", met=None),
        "max_imr_vs_initial": Metric(m["max_imr_vs_initial"], reference=1.0,
                                     source="q_IMR (IV.68) against the initial element; 1 = a "
                                            "similarity of it",
                                     goal="reported", met=None),
    }


@validation_case("mesh-quality-A5", "Quality metrics of one triangle as its vertex (1, 0) "
                 "moves about its ideal position (thesis A5, Fig. IV.8): figure and identity "
                 "checks")
def mesh_quality_a5(ctx: ValidationContext) -> dict[str, Metric]:
    from moorfsi.fluid import mesh_quality as mq

    mq.plot_triangle_vertex_metrics(ctx.out_dir / "mesh_quality_A5.png")
    ideal = mq.triangle_vertex_metrics(1.0, 0.0)
    worst_ideal = max(abs(float(ideal[key])) for key in ("beta_p", "mu_p", "q_alpha", "imr"))
    doubled = float(mq.triangle_vertex_metrics(2.0, 0.0)["mu_p"])
    angle = 0.9
    rotation = np.array([[np.cos(angle), -np.sin(angle)], [np.sin(angle), np.cos(angle)]])
    triangle = mq.IDEAL_TRIANGLE[None]
    rotated_imr = float(mq.inverse_mean_ratio(triangle @ rotation.T, triangle)[0])
    inverted = bool(mq.triangle_vertex_metrics(0.0, 1.5)["inverted"])
    ctx.note("Figure only in the thesis (Fig. IV.8, no numbers).  The ideal element is the "
             "equilateral triangle with unit edges, which is also the reference element of "
             "the dilation and of q_IMR; the panels clip the metrics to [0, 1] and grey out "
             "the vertex positions that invert the triangle.  The metrics below are identity "
             "checks: values that hold by construction of IV.62-68.")
    return {
        "identity_ideal_position_metrics": Metric(worst_ideal, reference=0.0,
                                                  source="identity check: beta_p, mu_p, q_alpha, "
                                                         "min(1, q_IMR - 1) vanish at the ideal position",
                                                  goal="< 1e-12", met=worst_ideal < 1e-12),
        "identity_doubled_area_mu_p": Metric(doubled, reference=1.0,
                                             source="identity check: vertex at (2, 0) doubles the "
                                                    "area, mu_p saturates (IV.65)",
                                             goal="abs(x - 1) < 1e-12", met=abs(doubled - 1) < 1e-12),
        "identity_rotation_imr": Metric(rotated_imr, reference=1.0,
                                        source="identity check: q_IMR of a rigid rotation (IV.68)",
                                        goal="abs(x - 1) < 1e-12", met=abs(rotated_imr - 1) < 1e-12),
        "identity_inverted_detected": Metric(inverted, reference=True,
                                             source="identity check: vertex across the opposite "
                                                    "edge inverts the triangle", goal="true",
                                             met=inverted),
    }
