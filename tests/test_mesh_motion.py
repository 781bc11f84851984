"""Monitor-function mesh motion (thesis IV.45-60) and the A4 / A5 validation cases.

The A4 numbers (measured on this code: 1st-99th percentile area ratio 40.1, max/min
1184, Pearson correlation of area and target 0.986, no inverted element) are asserted in
bands wide enough for platform rounding and narrow enough to catch a changed method:

- the 1st-99th percentile area ratio within 10 % of the monitor's own 1/eps = 40;
- the max/min ratio, set by six sliver triangles on the inside of the ring (their area
  follows the explicit pseudo-time error, 91 at dt_s = 0.02), only in [40, 3000]: the
  refinement reaches the target contrast, and nothing degenerates;
- the correlation above 0.97 (measured 0.986; the six slivers and the ring's
  under-resolved f = eps band are what keep it from 1).
"""

import numpy as np
import ngsolve
import pytest
from ngsolve.meshes import MakeStructured2DMesh

from moorfsi.fluid import mesh_quality as mq
from moorfsi.fluid import monitor_mesh as mm
from moorfsi.validation.registry import available_cases, run_validation


@pytest.fixture(scope="module")
def square():
    ngsolve.SetNumThreads(1)
    return MakeStructured2DMesh(quads=False, nx=8, ny=8)


def test_ring_monitor_values(square):
    f = mm.ring_monitor(0.025)
    values = f(square(np.array([0.5, 0.75, 0.5 + 0.125, 1.0]), np.array([0.5, 0.5, 0.5, 1.0])))[:, 0]
    np.testing.assert_allclose(values, [1.0, 0.025, 0.5, 1.0])


def test_volumes_and_recovered_gradients(square):
    points, elements = mq.mesh_points_and_elements(square)
    np.testing.assert_allclose(mm.nodal_volumes(points, elements), 1.0 / (2 * 64))
    linear = 3.0 * points[:, 0] - 2.0 * points[:, 1]
    for weights in ("volume", "simple"):
        np.testing.assert_allclose(mm.recovered_gradients(points, elements, linear, weights),
                                   np.tile([3.0, -2.0], (len(points), 1)), atol=1e-12)


def test_boundary_motion_of_the_square(square):
    points, elements = mq.mesh_points_and_elements(square)
    fixed, tangent = mm.boundary_motion(points, elements)
    corners = [tuple(p) for p in points[fixed]]
    assert sorted(corners) == [(0.0, 0.0), (0.0, 1.0), (1.0, 0.0), (1.0, 1.0)]
    on_vertical = np.isclose(points[:, 0], 0) | np.isclose(points[:, 0], 1)
    on_vertical &= ~fixed
    np.testing.assert_allclose(np.abs(tangent[on_vertical]), np.tile([0.0, 1.0], (on_vertical.sum(), 1)))
    interior = ~mq.boundary_vertices(elements)
    assert np.all(tangent[interior] == 0)


def test_constant_monitor_does_not_move_a_uniform_mesh(square):
    motion = mm.move_mesh(square, ngsolve.CF(0.3), deformation=True)
    np.testing.assert_allclose(motion.points, motion.points0, atol=1e-12)
    assert np.abs(mq.vertex_displacements(motion.deformation)).max() < 1e-12
    assert motion.path.shape == (11, square.nv, 2)


def test_monitor_in_x_moves_vertices_in_x_only(square):
    # smaller target areas at the left: vertices move left, rows stay nearly rows (the
    # P1 load of the half hat functions on the top and bottom sides is not y-symmetric
    # on a grid whose diagonals all lean one way: 0.0036 = 3 % of h measured)
    motion = mm.move_mesh(square, 0.2 + ngsolve.x)
    assert np.abs(motion.points[:, 1] - motion.points0[:, 1]).max() < 0.1 / 8
    interior = ~mq.boundary_vertices(motion.elements)
    assert np.all(motion.points[interior, 0] < motion.points0[interior, 0])
    areas = mq.element_volumes(motion.points[motion.elements])
    centroid_x = motion.points[motion.elements].mean(axis=1)[:, 0]
    assert np.corrcoef(areas, 0.2 + centroid_x)[0, 1] > 0.98  # 0.990 measured (8 x 8 cells)
    assert mq.count_inverted(motion.points[motion.elements]) == 0


def test_cases_are_registered():
    cases = available_cases()
    assert "monitor-mesh-A4" in cases and "mesh-quality-A5" in cases


def test_a4_case(tmp_path):
    result = run_validation("monitor-mesh-A4", tmp_path, quick=True)
    metrics = {key: metric["value"] for key, metric in result["metrics"].items()}
    assert metrics["inverted_elements"] == 0
    assert 36.0 <= metrics["area_ratio_p1_p99"] <= 44.0
    assert 40.0 <= metrics["area_ratio_max_min"] <= 3000.0
    assert metrics["correlation_area_target"] > 0.97
    assert metrics["boundary_normal_drift"] < 1e-12
    assert abs(metrics["total_area"] - 1.0) < 1e-12
    for key, metric in result["metrics"].items():
        assert metric["met"] in (True, None), (key, metric)
    assert (tmp_path / "monitor-mesh-A4" / "monitor_mesh_A4.png").stat().st_size > 50_000


def test_a5_case(tmp_path):
    result = run_validation("mesh-quality-A5", tmp_path, quick=True)
    assert all(metric["met"] for metric in result["metrics"].values())
    assert (tmp_path / "mesh-quality-A5" / "mesh_quality_A5.png").exists()
